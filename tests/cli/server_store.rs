//! The store on a PostgreSQL server, through the binary: a whole store
//! moved between back ends, and many writers at once. The server is the one
//! `PDDL_REFINE_TEST_POSTGRES` names (`.ci/run` starts it); without it these
//! tests print that they skip, except in CI, where that is a failure.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use crate::{root, run_in, scratch};

/// The test server's URL; `None` (with a notice) outside CI when none is
/// set, a failure in CI.
pub(crate) fn test_server() -> Option<String> {
    let Ok(base) = std::env::var("PDDL_REFINE_TEST_POSTGRES") else {
        if std::env::var("CI").is_ok_and(|it| it == "true") {
            panic!("CI runs the store's PostgreSQL tests: set PDDL_REFINE_TEST_POSTGRES");
        }
        eprintln!("notice: PDDL_REFINE_TEST_POSTGRES is not set; skipping");
        return None;
    };
    Some(base)
}

/// The password in a PostgreSQL URL, or a text no output holds when it
/// has none (so checking that output does not show it is always safe).
pub(crate) fn password_of(url: &str) -> String {
    url.split_once("://")
        .and_then(|(_, rest)| rest.split_once('@'))
        .and_then(|(user, _)| user.split_once(':'))
        .map(|(_, password)| password.to_owned())
        .filter(|it| !it.is_empty())
        .unwrap_or_else(|| "\u{0}no password\u{0}".to_owned())
}

/// The URL of a new, empty database on the test server.
pub(crate) fn fresh_database(label: &str) -> Option<String> {
    let base = test_server()?;
    let name = format!("cli_{label}_{}", std::process::id());
    let mut admin = postgres::Client::connect(&base, postgres::NoTls).expect("the test server");
    admin
        .batch_execute(&format!("CREATE DATABASE {name}"))
        .unwrap();
    let head = &base[..base.rfind('/').expect("a database in the URL")];
    Some(format!("{head}/{name}"))
}

fn corpus(path: &str) -> PathBuf {
    root().join("corpus/nao-kitchen").join(path)
}

fn ok(dir: &Path, args: &[&str]) -> String {
    let run = run_in(dir, args);
    assert_eq!(run.code, 0, "{args:?}: {}", run.stderr);
    run.stdout
}

#[test]
fn a_refined_store_moves_to_the_server_and_back_whole() {
    let Some(url) = fresh_database("move") else {
        return;
    };
    let dir = scratch("server-move");
    std::fs::copy(corpus("domain.pddl"), dir.join("domain.pddl")).unwrap();
    std::fs::copy(corpus("faults/distance.pddl"), dir.join("problem.pddl")).unwrap();
    let data = root().join("crates/adkra/tests/data/distance.jsonl");
    ok(
        &dir,
        &["experience", "import", "exp.db", data.to_str().unwrap()],
    );
    let refine = [
        "refine",
        "domain.pddl",
        "problem.pddl",
        "--experience",
        "exp.db",
        "--out-dir",
        "out",
    ];
    ok(&dir, &refine);
    ok(&dir, &["experience", "delete", "exp.db", "--id", "3"]);
    ok(
        &dir,
        &["experience", "export", "exp.db", "all.jsonl", "--all"],
    );

    let restored = ok(&dir, &["experience", "import", &url, "all.jsonl"]);
    assert!(restored.starts_with("restored "), "{restored}");
    assert!(
        !restored.contains(&url),
        "the password is shown: {restored}"
    );
    ok(
        &dir,
        &["experience", "export", &url, "from-server.jsonl", "--all"],
    );
    assert_eq!(
        std::fs::read(dir.join("from-server.jsonl")).unwrap(),
        std::fs::read(dir.join("all.jsonl")).unwrap()
    );
    assert_eq!(
        ok(&dir, &["history", &url]),
        ok(&dir, &["history", "exp.db"])
    );
    assert_eq!(
        ok(&dir, &["experience", "stats", &url]),
        ok(&dir, &["experience", "stats", "exp.db"])
    );

    ok(
        &dir,
        &["experience", "import", "back.db", "from-server.jsonl"],
    );
    ok(
        &dir,
        &["experience", "export", "back.db", "back.jsonl", "--all"],
    );
    assert_eq!(
        std::fs::read(dir.join("back.jsonl")).unwrap(),
        std::fs::read(dir.join("all.jsonl")).unwrap()
    );
    // A store that holds data is never overwritten by a restore.
    let again = run_in(&dir, &["experience", "import", &url, "all.jsonl"]);
    assert_eq!(again.code, 1, "{}", again.stderr);
    assert!(
        again.stderr.contains("only into an empty one"),
        "{}",
        again.stderr
    );
}

/// Writers x executions each; `PDDL_REFINE_LOAD_EXECUTIONS` sets the
/// second (the figure is 5000; the default keeps the suite quick).
#[test]
fn many_writers_at_once_lose_and_duplicate_no_execution() {
    const N_WRITERS: usize = 16;
    let n_each: usize = std::env::var("PDDL_REFINE_LOAD_EXECUTIONS")
        .ok()
        .and_then(|it| it.parse().ok())
        .unwrap_or(200);
    let Some(url) = fresh_database("load") else {
        return;
    };
    let dir = scratch("server-load");
    // Each writer imports its executions in chunks, one process and one
    // transaction each, so the 16 writers interleave; every execution says
    // in its args who wrote it and which it was.
    const CHUNK: usize = 25;
    let writers: Vec<_> = (0..N_WRITERS)
        .map(|writer_idx| {
            let (dir, url) = (dir.clone(), url.clone());
            std::thread::spawn(move || {
                for chunk_start in (0..n_each).step_by(CHUNK) {
                    let range = chunk_start..(chunk_start + CHUNK).min(n_each);
                    let path = crate::store_faults::executions_file(&dir, writer_idx, range);
                    let output = Command::new(env!("CARGO_BIN_EXE_pddl-refine"))
                        .args(["experience", "import", &url, path.to_str().unwrap()])
                        .stdout(Stdio::null())
                        .stderr(Stdio::piped())
                        .output()
                        .unwrap();
                    assert!(
                        output.status.success(),
                        "{}",
                        String::from_utf8_lossy(&output.stderr)
                    );
                }
            })
        })
        .collect();
    for writer in writers {
        writer.join().unwrap();
    }
    let exported = ok(&dir, &["experience", "export", &url]);
    let mut seen = std::collections::BTreeSet::new();
    let mut ids = std::collections::BTreeSet::new();
    for line in exported.lines() {
        let value: serde_json::Value = serde_json::from_str(line).unwrap();
        assert!(
            ids.insert(value["id"].as_i64().unwrap()),
            "id twice: {line}"
        );
        let args = value["args"].to_string();
        assert!(seen.insert(args), "stored twice: {line}");
    }
    assert_eq!(seen.len(), N_WRITERS * n_each, "executions lost");
    assert_eq!(
        ids.iter().copied().collect::<Vec<_>>(),
        (1..=(N_WRITERS * n_each) as i64).collect::<Vec<_>>()
    );
}
