//! What only a store on a server has: a database of another program, the
//! header table, read-only sessions, credentials kept out of messages.

use std::collections::BTreeMap;
use std::path::PathBuf;

use super::test_server::{fresh_database, server_url, with_database};
use super::*;
use crate::experience::ExecutionId;

/// The test server, or `None` (the PostgreSQL tests skip, outside CI).
fn server() -> Option<&'static str> {
    server_url()
}

fn admin(url: &Path) -> postgres::Client {
    postgres::Client::connect(url.to_str().unwrap(), postgres::NoTls).unwrap()
}

/// The rows of `executions`, counted on the server.
fn n_executions(url: &Path) -> i64 {
    admin(url)
        .query_one("SELECT COUNT(*) FROM executions", &[])
        .unwrap()
        .get(0)
}

#[test]
fn a_database_of_another_application_is_refused_and_left_alone() {
    if server().is_none() {
        return;
    }
    let url = fresh_database();
    admin(&url)
        .batch_execute("CREATE TABLE invoices (id BIGINT PRIMARY KEY, total DOUBLE PRECISION)")
        .unwrap();
    let err = ExperienceStore::open(&url).err().expect("refused");
    assert_eq!(
        err.to_string(),
        format!(
            "not an experience store: {}: it is a PostgreSQL database of another application (tables: invoices)",
            redact(url.to_str().unwrap())
        )
    );
    let n_tables: i64 = admin(&url)
        .query_one(
            "SELECT COUNT(*) FROM pg_tables WHERE schemaname = current_schema()",
            &[],
        )
        .unwrap()
        .get(0);
    assert_eq!(n_tables, 1, "nothing was created");
}

#[test]
fn a_newer_store_on_a_server_is_refused() {
    if server().is_none() {
        return;
    }
    let url = fresh_database();
    let store = ExperienceStore::open(&url).unwrap();
    assert_eq!(store.schema_version().unwrap(), schema::LATEST_VERSION);
    drop(store);
    admin(&url)
        .batch_execute("UPDATE store_identity SET version = version + 5")
        .unwrap();
    let err = ExperienceStore::open(&url).err().expect("refused");
    assert!(matches!(err, StoreError::TooNew { .. }), "{err:?}");
    assert!(
        err.to_string().contains(&format!(
            "has schema version {}, newer than the {}",
            schema::LATEST_VERSION + 5,
            schema::LATEST_VERSION
        )),
        "{err}"
    );
}

#[test]
fn an_old_store_on_a_server_is_migrated() {
    if server().is_none() {
        return;
    }
    let url = fresh_database();
    {
        let mut client = admin(&url);
        client.batch_execute(&server_schema::migration(0)).unwrap();
        client
            .batch_execute(&format!(
                "CREATE TABLE store_identity (application_id BIGINT NOT NULL, version BIGINT NOT NULL);
                 INSERT INTO store_identity VALUES ({}, 1);
                 INSERT INTO executions (id, action, args, outcome, time) VALUES (1, 'grip', '[\"nao\"]', 'succeeded', 5.0);
                 INSERT INTO observations VALUES (1, '(hwangle nao)', -4.0);",
                schema::APPLICATION_ID
            ))
            .unwrap();
    }
    let mut store = ExperienceStore::open(&url).unwrap();
    assert_eq!(store.schema_version().unwrap(), schema::LATEST_VERSION);
    let mut out = Vec::new();
    store.export_jsonl(&mut out).unwrap();
    assert_eq!(
        String::from_utf8(out).unwrap(),
        "{\"id\":1,\"action\":\"grip\",\"args\":[\"nao\"],\"outcome\":\"succeeded\",\"observed\":{\"(hwangle nao)\":-4.0},\"time\":5.0}\n"
    );
    store
        .create_kb_version(None, &BTreeMap::new(), "after migration")
        .unwrap();
    store.check_integrity().unwrap();
}

#[test]
fn a_store_on_a_server_opened_to_read_refuses_writes() {
    if server().is_none() {
        return;
    }
    let url = fresh_database();
    drop(ExperienceStore::open(&url).unwrap());
    let mut reader = ExperienceStore::open_read_only(&url).unwrap();
    let line = r#"{"action": "grip", "args": ["nao"], "outcome": "succeeded", "observed": {}}"#;
    let err = reader
        .insert_execution(&crate::experience::parse_json_line(line).unwrap())
        .unwrap_err();
    assert!(err.to_string().contains("read-only transaction"), "{err}");
    assert_eq!(reader.stats().unwrap(), Stats::default());
}

#[test]
fn a_wrong_password_is_an_error_that_does_not_show_it() {
    let Some(base) = server() else {
        return;
    };
    let secret = "not-the-password-1f3a";
    let url = base.replacen(
        &base[base.find("://").unwrap() + 3..base.find('@').unwrap()],
        &format!("postgres:{secret}"),
        1,
    );
    let err = ExperienceStore::open(&url).err().expect("refused");
    let message = format!("{err} {err:?}");
    assert!(!message.contains(secret), "{message}");
    assert!(message.contains("postgres:***@"), "{message}");
    assert!(
        message.contains("password authentication failed"),
        "{message}"
    );
}

#[test]
fn a_server_that_is_not_there_is_an_open_error() {
    // A port nothing listens on: bound, then released.
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    // It is waited for (a restart), for the URL's `connect_timeout`.
    let url = format!("postgres://robot:s3cret@127.0.0.1:{port}/kitchen?connect_timeout=1");
    let started = std::time::Instant::now();
    let err = ExperienceStore::open(&url).err().expect("refused");
    assert!(started.elapsed() >= std::time::Duration::from_secs(1));
    assert!(matches!(err, StoreError::OpenServer { .. }), "{err:?}");
    let message = err.to_string();
    assert!(
        message.starts_with(&format!(
            "cannot open experience store postgres://robot:***@127.0.0.1:{port}/kitchen?connect_timeout=1: "
        )),
        "{message}"
    );
    assert!(!message.contains("s3cret"), "{message}");
}

#[test]
fn the_password_comes_from_pgpassword_when_the_url_has_none() {
    let Some(base) = server() else {
        return;
    };
    let password = &base[base.find(':').unwrap() + 3..];
    let password = &password[password.find(':').unwrap() + 1..password.find('@').unwrap()];
    let without = base.replacen(&format!(":{password}@"), "@", 1);
    let database = fresh_database();
    let url = with_database(&without, database.file_name().unwrap().to_str().unwrap());
    let config = ServerUrl::from_store_arg(Path::new(&url)).unwrap();
    // The environment is the process's; set it only for this config.
    std::env::set_var("PGPASSWORD", password);
    let built = config.config();
    std::env::remove_var("PGPASSWORD");
    let built = built.unwrap();
    assert_eq!(built.get_password(), Some(password.as_bytes()));
    built.connect(postgres::NoTls).unwrap();
}

/// Ends every other session on the store's database, as an operator's
/// `pg_terminate_backend` or a failover would.
fn terminate_store_sessions(url: &Path) {
    admin(url)
        .batch_execute(
            "SELECT pg_terminate_backend(pid) FROM pg_stat_activity
             WHERE datname = current_database() AND pid <> pg_backend_pid()",
        )
        .unwrap();
}

#[test]
fn a_dropped_connection_is_opened_again_and_nothing_is_lost_or_doubled() {
    if server().is_none() {
        return;
    }
    let url = fresh_database();
    let mut store = ExperienceStore::open(&url).unwrap();
    let line = |n: usize| {
        crate::experience::parse_json_line(&format!(
            r#"{{"action": "grip", "args": ["nao", "e{n}"], "outcome": "succeeded", "observed": {{}}}}"#
        ))
        .unwrap()
    };
    store.insert_execution(&line(0)).unwrap();
    terminate_store_sessions(&url);
    // A write: its transaction starts on a new connection.
    store.insert_execution(&line(1)).unwrap();
    terminate_store_sessions(&url);
    // A read.
    assert_eq!(store.stats().unwrap().per_action[0].succeeded, 2);
    terminate_store_sessions(&url);
    // The engine's step.
    let snapshot = store.snapshot().unwrap();
    store
        .commit(&[StoreOp::CreateKbVersion {
            id: snapshot.next_kb_version,
            parent: None,
            bounds: BTreeMap::from([("(maxdis grp)".to_owned(), 27.0)]),
            note: "input".to_owned(),
        }])
        .unwrap();
    let executions = store.executions(&ExecutionFilter::default()).unwrap();
    let args: Vec<_> = executions.iter().map(|it| it.args[1].clone()).collect();
    assert_eq!(args, ["e0", "e1"]);
    assert_eq!(store.kb_versions().unwrap().len(), 1);
}

#[test]
fn a_connection_lost_inside_a_batch_is_an_error_and_leaves_nothing() {
    if server().is_none() {
        return;
    }
    let url = fresh_database();
    let mut store = ExperienceStore::open(&url).unwrap();
    store.begin_batch().unwrap();
    store
        .create_kb_version(
            None,
            &BTreeMap::from([("(maxdis grp)".to_owned(), 27.0)]),
            "input",
        )
        .unwrap();
    terminate_store_sessions(&url);
    let err = store
        .create_kb_version(None, &BTreeMap::new(), "second")
        .unwrap_err();
    assert!(matches!(err, StoreError::Server(_)), "{err:?}");
    drop(store);
    let store = ExperienceStore::open(&url).unwrap();
    assert!(store.kb_versions().unwrap().is_empty());
}

/// A cluster of this test's own (it is stopped and started), and its data
/// directory.
fn own_cluster(label: &str) -> (String, PathBuf) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let data_dir =
        std::env::temp_dir().join(format!("adkra-test-pg-{label}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&data_dir);
    let output = std::process::Command::new("bash")
        .arg(root.join("scripts/pg/throwaway.sh"))
        .arg(&data_dir)
        .arg(port.to_string())
        .arg(std::process::id().to_string())
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let url = String::from_utf8_lossy(&output.stdout).trim().to_owned();
    (url, data_dir)
}

fn ctl(action: &str, data_dir: &Path) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let status = std::process::Command::new("bash")
        .arg(root.join("scripts/pg/ctl.sh"))
        .arg(action)
        .arg(data_dir)
        .status()
        .unwrap();
    assert!(status.success(), "pg_ctl {action}");
}

#[test]
fn a_server_restarted_twice_mid_run_loses_nothing() {
    if server().is_none() {
        return;
    }
    let (url, data_dir) = own_cluster("restart");
    let mut store = ExperienceStore::open(&url).unwrap();
    let line = |n: usize| {
        crate::experience::parse_json_line(&format!(
            r#"{{"action": "grip", "args": ["nao", "e{n}"], "outcome": "succeeded", "observed": {{"(d nao)": {n}}}}}"#
        ))
        .unwrap()
    };
    let mut n_written = 0;
    for _restart in 0..2 {
        for _ in 0..20 {
            store.insert_execution(&line(n_written)).unwrap();
            n_written += 1;
        }
        // Down for a second, as a restart or failover is: the next write
        // waits, reconnecting with backoff, and goes in once it is back.
        ctl("stop", &data_dir);
        let restarter = {
            let data_dir = data_dir.clone();
            std::thread::spawn(move || {
                std::thread::sleep(std::time::Duration::from_secs(1));
                ctl("start", &data_dir);
            })
        };
        store.insert_execution(&line(n_written)).unwrap();
        n_written += 1;
        restarter.join().unwrap();
    }
    let executions = store.executions(&ExecutionFilter::default()).unwrap();
    let args: Vec<String> = executions.iter().map(|it| it.args[1].clone()).collect();
    let expected: Vec<String> = (0..n_written).map(|n| format!("e{n}")).collect();
    assert_eq!(args, expected, "each execution once, in order");
    store.check_integrity().unwrap();
}

#[test]
fn a_store_opened_while_its_server_is_down_is_opened_once_it_is_back() {
    if server().is_none() {
        return;
    }
    let (url, data_dir) = own_cluster("open-down");
    drop(ExperienceStore::open(&url).unwrap());
    ctl("stop", &data_dir);
    let restarter = {
        let data_dir = data_dir.clone();
        std::thread::spawn(move || {
            std::thread::sleep(std::time::Duration::from_secs(2));
            ctl("start", &data_dir);
        })
    };
    let mut store = ExperienceStore::open(&url).expect("waited for the server");
    restarter.join().unwrap();
    store
        .import_jsonl(
            r#"{"action": "grip", "args": ["nao", "e0"], "outcome": "succeeded", "observed": {}}"#
                .as_bytes(),
        )
        .unwrap();
    assert_eq!(
        store.executions(&ExecutionFilter::default()).unwrap().len(),
        1
    );
}

#[test]
fn a_commit_whose_reply_is_lost_is_matched_by_its_key_not_stored_twice() {
    if server().is_none() {
        return;
    }
    let url = fresh_database();
    let mut store = ExperienceStore::open(&url).unwrap();
    let execution = crate::experience::parse_json_line(
        r#"{"action": "grip", "args": ["nao", "cup", "wp2", "wp1", "grp"], "outcome": "failed", "observed": {"(dist_to wp2 wp1)": 26}}"#,
    )
    .unwrap();
    db::LOSE_NEXT_COMMIT_REPLY.set(true);
    let id = store.insert_execution(&execution).unwrap();
    assert!(
        !db::LOSE_NEXT_COMMIT_REPLY.get(),
        "the COMMIT's reply was lost"
    );
    assert_eq!(id, ExecutionId(1));
    // The next one is new.
    assert_eq!(store.insert_execution(&execution).unwrap(), ExecutionId(2));
    assert_eq!(n_executions(&url), 2, "stored once each");
}

#[test]
fn an_import_whose_commit_reply_is_lost_is_made_again_and_stored_once() {
    if server().is_none() {
        return;
    }
    let url = fresh_database();
    let mut store = ExperienceStore::open(&url).unwrap();
    let text = concat!(
        r#"{"action": "grip", "args": ["nao", "e0"], "outcome": "succeeded", "observed": {}}"#,
        "\n",
        r#"{"action": "grip", "args": ["nao", "e1"], "outcome": "failed", "observed": {}}"#,
        "\n",
    );
    db::LOSE_NEXT_COMMIT_REPLY.set(true);
    let imported = store
        .import_jsonl_checked(text.as_bytes(), "log.jsonl", |_| Ok(()))
        .unwrap();
    assert!(
        !db::LOSE_NEXT_COMMIT_REPLY.get(),
        "the COMMIT's reply was lost"
    );
    // The lines are this import's, though the second attempt found them.
    assert_eq!(
        imported,
        crate::store::Imported {
            stored: 2,
            already_stored: 0
        }
    );
    assert_eq!(n_executions(&url), 2, "stored once each");
    // A second import of the same text is an earlier import's.
    let again = store
        .import_jsonl_checked(text.as_bytes(), "log.jsonl", |_| Ok(()))
        .unwrap();
    assert_eq!(
        again,
        crate::store::Imported {
            stored: 0,
            already_stored: 2
        }
    );
}
