//! `sslmode` against a throwaway cluster with TLS on and a self-signed
//! certificate for host `localhost` (`test_server::tls_server`).

use std::path::Path;

use super::server_url::ServerUrl;
use super::test_server::{server_url, tls_server};
use super::*;

/// The TLS server's URL with `parameters` added, on `host` instead of
/// 127.0.0.1.
fn url_with(host: &str, parameters: &str) -> String {
    let (url, _) = tls_server().expect("a TLS server");
    let url = url.replacen("@127.0.0.1:", &format!("@{host}:"), 1);
    format!("{url}?{parameters}")
}

/// Whether a session opened with `url` is encrypted, as the server sees it.
fn encrypted(url: &str) -> bool {
    let (config, connector) = ServerUrl::from_store_arg(Path::new(url))
        .unwrap()
        .connection()
        .unwrap();
    let mut client = connector.connect(&config).unwrap();
    client
        .query_one(
            "SELECT ssl FROM pg_stat_ssl WHERE pid = pg_backend_pid()",
            &[],
        )
        .unwrap()
        .get(0)
}

/// The message of a refused open, checked free of the password.
fn open_error(url: &str) -> String {
    let err = ExperienceStore::open(url).err().expect("refused");
    let message = err.to_string();
    let password = &url[url.find("postgres:").unwrap() + 9..url.find('@').unwrap()];
    assert!(!message.contains(password), "{message}");
    message
}

#[test]
fn require_encrypts_without_checking_the_certificate() {
    let Some((_, _)) = tls_server() else {
        return;
    };
    let url = url_with("127.0.0.1", "sslmode=require");
    assert!(encrypted(&url));
    let mut store = ExperienceStore::open(&url).unwrap();
    let line = r#"{"action": "grip", "args": ["nao"], "outcome": "succeeded", "observed": {"(hwangle nao)": -5}}"#;
    store
        .insert_execution(&crate::experience::parse_json_line(line).unwrap())
        .unwrap();
    assert_eq!(store.executions_after(None).unwrap().len(), 1);
    // prefer (libpq's default) takes TLS where the server offers it;
    // disable never does.
    assert!(encrypted(&url_with("127.0.0.1", "sslmode=prefer")));
    assert!(encrypted(&url_with("127.0.0.1", "connect_timeout=10")));
    assert!(!encrypted(&url_with("127.0.0.1", "sslmode=disable")));
}

#[test]
fn verify_full_checks_the_host_name_and_verify_ca_only_the_signature() {
    let Some((_, certificate)) = tls_server() else {
        return;
    };
    let root = format!("sslrootcert={}", certificate.display());
    assert!(encrypted(&url_with(
        "localhost",
        &format!("sslmode=verify-full&{root}")
    )));
    assert!(encrypted(&url_with(
        "127.0.0.1",
        &format!("sslmode=verify-ca&{root}")
    )));
    // require with a root certificate checks it, as libpq's does.
    assert!(encrypted(&url_with(
        "127.0.0.1",
        &format!("sslmode=require&{root}")
    )));
    let message = open_error(&url_with(
        "127.0.0.1",
        &format!("sslmode=verify-full&{root}"),
    ));
    assert!(
        message.contains(
            "sslmode=verify-full: the server's certificate does not name host `127.0.0.1`"
        ),
        "{message}"
    );
}

#[test]
fn a_certificate_signed_by_another_root_is_refused() {
    let Some((_, _)) = tls_server() else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("adkra-test-other-root-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let other = dir.join("other.crt");
    let made = std::process::Command::new("openssl")
        .args([
            "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "2",
        ])
        .args(["-subj", "/CN=localhost"])
        .arg("-keyout")
        .arg(dir.join("other.key"))
        .arg("-out")
        .arg(&other)
        .output()
        .unwrap();
    assert!(made.status.success());
    let message = open_error(&url_with(
        "localhost",
        &format!("sslmode=verify-ca&sslrootcert={}", other.display()),
    ));
    assert!(
        message.contains(
            "sslmode=verify-ca: the server's certificate is not signed by the root certificate"
        ),
        "{message}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_tls_settings_are_clear_errors() {
    let Some((_, _)) = tls_server() else {
        return;
    };
    let message = open_error(&url_with("localhost", "sslmode=always"));
    assert!(
        message.contains("sslmode `always` (in the URL) is not one of disable, allow, prefer, require, verify-ca, verify-full"),
        "{message}"
    );
    let message = open_error(&url_with(
        "localhost",
        "sslmode=verify-full&sslrootcert=/nonexistent/root.crt",
    ));
    assert!(
        message
            .contains("root certificate file /nonexistent/root.crt (sslrootcert): cannot read it"),
        "{message}"
    );
    let not_pem = std::env::temp_dir().join(format!("adkra-test-not-pem-{}", std::process::id()));
    std::fs::write(&not_pem, "not a certificate\n").unwrap();
    let message = open_error(&url_with(
        "localhost",
        &format!("sslmode=verify-ca&sslrootcert={}", not_pem.display()),
    ));
    assert!(
        message.contains("holds no certificate") || message.contains("not PEM"),
        "{message}"
    );
    let _ = std::fs::remove_file(&not_pem);
    // Without a root certificate a verifying mode cannot verify.
    let has_default = std::env::var_os("HOME")
        .is_some_and(|home| Path::new(&home).join(".postgresql/root.crt").exists());
    if !has_default {
        let message = open_error(&url_with("localhost", "sslmode=verify-full"));
        assert!(
            message.contains("sslmode=verify-full needs a root certificate"),
            "{message}"
        );
    }
}

#[test]
fn require_against_a_server_without_tls_says_so() {
    let Some(base) = server_url() else {
        return;
    };
    // The plain test server (ssl off), unless one was named that has it on.
    if base.contains("sslmode") {
        return;
    }
    let url = format!("{base}?sslmode=require");
    let err = ExperienceStore::open(&url).err();
    let Some(err) = err else {
        return; // a named server with TLS on
    };
    let message = err.to_string();
    assert!(
        message.contains("sslmode=require needs TLS, which the server does not offer"),
        "{message}"
    );
}
