//! The back ends the store's tests run on: SQLite always, and a PostgreSQL
//! server started once per test binary (a throwaway cluster from
//! `scripts/pg/throwaway.sh`, stopped when the binary exits), or the one
//! `PDDL_REFINE_TEST_POSTGRES` names (`.ci/run` sets it). A test on the
//! server gets a database of its own. Without a server the PostgreSQL tests
//! print that they skip, except in CI (`CI=true`), where that is a failure.

use std::cell::Cell;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::OnceLock;

use super::ExperienceStore;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Backend {
    Sqlite,
    Postgres,
}

thread_local! {
    static CURRENT: Cell<Backend> = const { Cell::new(Backend::Sqlite) };
}

/// Runs `test` with `backend` as the one [`fresh_store`] opens.
pub(crate) fn run(backend: Backend, test: fn()) {
    if backend == Backend::Postgres && server_url().is_none() {
        return;
    }
    CURRENT.set(backend);
    test();
}

pub(crate) fn current() -> Backend {
    CURRENT.get()
}

/// A new, empty store on the back end under test (SQLite: in memory).
pub(crate) fn fresh_store() -> ExperienceStore {
    match current() {
        Backend::Sqlite => ExperienceStore::open_in_memory().unwrap(),
        Backend::Postgres => ExperienceStore::open(fresh_database()).unwrap(),
    }
}

/// Where a new store goes: `dir/name` on SQLite, a new database on the server.
pub(crate) fn fresh_location(dir: &Path, name: &str) -> PathBuf {
    match current() {
        Backend::Sqlite => dir.join(name),
        Backend::Postgres => fresh_database(),
    }
}

/// The URL of a new, empty database on the test server.
pub(crate) fn fresh_database() -> PathBuf {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let base = server_url().expect("a PostgreSQL server");
    let name = format!(
        "store_{}_{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    );
    let mut admin = postgres::Client::connect(base, postgres::NoTls).unwrap();
    admin
        .batch_execute(&format!("CREATE DATABASE {name}"))
        .unwrap();
    PathBuf::from(with_database(base, &name))
}

/// `url` with its database (the path after the host) replaced.
pub(crate) fn with_database(url: &str, database: &str) -> String {
    let authority_start = url.find("://").map_or(0, |it| it + 3);
    let (head, query) = match url.find('?') {
        Some(query_idx) => url.split_at(query_idx),
        None => (url, ""),
    };
    let head = match head[authority_start..].find('/') {
        Some(slash) => &head[..authority_start + slash],
        None => head,
    };
    format!("{head}/{database}{query}")
}

/// The test server's URL (an administrator's, to create databases).
pub(crate) fn server_url() -> Option<&'static str> {
    static SERVER: OnceLock<Option<String>> = OnceLock::new();
    SERVER.get_or_init(start_server).as_deref()
}

fn start_server() -> Option<String> {
    if let Ok(url) = std::env::var("PDDL_REFINE_TEST_POSTGRES") {
        return Some(url);
    }
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/pg/throwaway.sh");
    let port = match std::net::TcpListener::bind("127.0.0.1:0").and_then(|it| it.local_addr()) {
        Ok(address) => address.port(),
        Err(err) => return missing(&format!("no free loopback port: {err}")),
    };
    let data_dir = std::env::temp_dir().join(format!("adkra-test-pg-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&data_dir);
    let output = std::process::Command::new("bash")
        .arg(&script)
        .arg(&data_dir)
        .arg(port.to_string())
        .arg(std::process::id().to_string())
        .output();
    match output {
        Ok(output) if output.status.success() => {
            Some(String::from_utf8_lossy(&output.stdout).trim().to_owned())
        }
        Ok(output) => missing(String::from_utf8_lossy(&output.stderr).trim()),
        Err(err) => missing(&format!("cannot run {}: {err}", script.display())),
    }
}

/// A second throwaway cluster with TLS on, for the `sslmode` tests: its
/// URL (on 127.0.0.1) and the PEM file of its certificate, self-signed for
/// host `localhost` (so it is its own root certificate). Started once per
/// test binary, stopped when the binary exits.
pub(crate) fn tls_server() -> Option<&'static (String, PathBuf)> {
    static SERVER: OnceLock<Option<(String, PathBuf)>> = OnceLock::new();
    SERVER.get_or_init(start_tls_server).as_ref()
}

fn start_tls_server() -> Option<(String, PathBuf)> {
    let dir = std::env::temp_dir().join(format!("adkra-test-pg-tls-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    if let Err(err) = std::fs::create_dir_all(&dir) {
        return missing(&format!("cannot create {}: {err}", dir.display()));
    }
    let certificate = dir.join("server.crt");
    let made = std::process::Command::new("openssl")
        .args([
            "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "2",
        ])
        .args([
            "-subj",
            "/CN=localhost",
            "-addext",
            "subjectAltName=DNS:localhost",
        ])
        .arg("-keyout")
        .arg(dir.join("server.key"))
        .arg("-out")
        .arg(&certificate)
        .output();
    match made {
        Ok(output) if output.status.success() => {}
        Ok(output) => {
            return missing(&format!(
                "openssl made no certificate: {}",
                String::from_utf8_lossy(&output.stderr).trim()
            ))
        }
        Err(err) => return missing(&format!("cannot run openssl: {err}")),
    }
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/pg/throwaway.sh");
    let port = match std::net::TcpListener::bind("127.0.0.1:0").and_then(|it| it.local_addr()) {
        Ok(address) => address.port(),
        Err(err) => return missing(&format!("no free loopback port: {err}")),
    };
    let output = std::process::Command::new("bash")
        .arg(&script)
        .arg(dir.join("data"))
        .arg(port.to_string())
        .arg(std::process::id().to_string())
        .env("THROWAWAY_SSL_DIR", &dir)
        .output();
    match output {
        Ok(output) if output.status.success() => Some((
            String::from_utf8_lossy(&output.stdout).trim().to_owned(),
            certificate,
        )),
        Ok(output) => missing(String::from_utf8_lossy(&output.stderr).trim()),
        Err(err) => missing(&format!("cannot run {}: {err}", script.display())),
    }
}

fn missing<T>(reason: &str) -> Option<T> {
    if std::env::var("CI").is_ok_and(|it| it == "true") {
        panic!("the store's PostgreSQL tests need a server in CI: {reason}");
    }
    eprintln!("skipping the store's PostgreSQL tests: {reason}");
    None
}

/// Makes each named test function (no `#[test]` of its own) a test on
/// each back end: `sqlite::NAME` and `postgres::NAME`.
macro_rules! on_both_back_ends {
    ($($name:ident),* $(,)?) => {
        mod sqlite {
            $(
                #[test]
                fn $name() {
                    $crate::store::test_server::run($crate::store::test_server::Backend::Sqlite, super::$name)
                }
            )*
        }
        mod postgres {
            $(
                #[test]
                fn $name() {
                    $crate::store::test_server::run($crate::store::test_server::Backend::Postgres, super::$name)
                }
            )*
        }
    };
}
pub(crate) use on_both_back_ends;

#[test]
fn a_database_replaces_the_urls_path() {
    assert_eq!(
        with_database("postgres://u:p@127.0.0.1:5/postgres", "store_1"),
        "postgres://u:p@127.0.0.1:5/store_1"
    );
    assert_eq!(
        with_database("postgres://h?sslmode=disable", "s"),
        "postgres://h/s?sslmode=disable"
    );
}
