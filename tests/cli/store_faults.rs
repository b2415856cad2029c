//! Faults a fleet's store meets, through the binary: writers killed with
//! SIGKILL at points spread over their run, and sessions terminated on the
//! server while writers import. Each writer is one `experience import`
//! process (one transaction): it either committed all its executions or
//! none, and whatever a writer was told it stored is there exactly once.
//! CI keeps this short (a few points); the load figures are in the note.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

use crate::server_store::password_of;
use crate::{run, scratch};

/// Executions per writer: enough that a kill lands inside the import.
const N_EACH: usize = 40;

/// Writer `writer_idx`'s executions: every one says in its args who wrote
/// it and which it was.
fn writer_file(dir: &Path, writer_idx: usize) -> std::path::PathBuf {
    executions_file(dir, writer_idx, 0..N_EACH)
}

/// A file of writer `writer_idx`'s executions numbered `range`, each saying
/// in its args who wrote it and which it was.
pub(crate) fn executions_file(
    dir: &Path,
    writer_idx: usize,
    range: std::ops::Range<usize>,
) -> std::path::PathBuf {
    let mut text = String::new();
    let path = dir.join(format!("w{writer_idx}-{}.jsonl", range.start));
    for execution_idx in range {
        text.push_str(&format!(
            "{{\"action\": \"grip\", \"args\": [\"w{writer_idx}\", \"e{execution_idx}\"], \"outcome\": \"succeeded\", \"observed\": {{\"(n w{writer_idx})\": {execution_idx}}}}}\n"
        ));
    }
    std::fs::write(&path, text).unwrap();
    path
}

/// How many executions of each writer the store holds, checking that no
/// execution and no id is there twice.
fn stored_per_writer(store: &str) -> BTreeMap<String, usize> {
    let exported = run(&["experience", "export", store]);
    assert_eq!(exported.code, 0, "{}", exported.stderr);
    let mut seen = std::collections::BTreeSet::new();
    let mut ids = std::collections::BTreeSet::new();
    let mut res = BTreeMap::new();
    for line in exported.stdout.lines() {
        let value: serde_json::Value = serde_json::from_str(line).unwrap();
        assert!(
            ids.insert(value["id"].as_i64().unwrap()),
            "id twice: {line}"
        );
        assert!(
            seen.insert(value["args"].to_string()),
            "stored twice: {line}"
        );
        *res.entry(value["args"][0].as_str().unwrap().to_owned())
            .or_insert(0) += 1;
    }
    res
}

/// 20 writers killed with SIGKILL at points spread over an import's run
/// on this machine (from its start to a little after one uncontested
/// import took), shifted a little each run: some before they open the
/// store, some mid-transaction, some after they finished.
fn killed_writers_lose_and_double_nothing(store: &str, dir: &Path) {
    const N_WRITERS: usize = 20;
    // One writer left alone first, so the run is known to store something
    // and the kill points fit the machine's speed.
    let first = writer_file(dir, N_WRITERS);
    let started = std::time::Instant::now();
    let res = run(&["experience", "import", store, first.to_str().unwrap()]);
    let one_import = started.elapsed();
    assert_eq!(res.code, 0, "{}", res.stderr);
    let mut finished = vec![format!("w{N_WRITERS}")];
    let shift = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |it| f64::from(it.subsec_nanos() % 1000) / 1000.0);
    let mut n_finished_before_kill = 0;
    for writer_idx in 0..N_WRITERS {
        let path = writer_file(dir, writer_idx);
        let mut child = Command::new(env!("CARGO_BIN_EXE_pddl-refine"))
            .args(["experience", "import", store, path.to_str().unwrap()])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let point = (writer_idx as f64 + shift) / N_WRITERS as f64 * 1.2;
        std::thread::sleep(one_import.mul_f64(point));
        let _ = child.kill();
        let status = child.wait().unwrap();
        if status.success() {
            finished.push(format!("w{writer_idx}"));
            n_finished_before_kill += 1;
        }
    }
    eprintln!(
        "{n_finished_before_kill} of {N_WRITERS} killed writers had finished (one import: {:.0} ms)",
        one_import.as_secs_f64() * 1000.0
    );
    let stored = stored_per_writer(store);
    for (writer, n_stored) in &stored {
        assert_eq!(*n_stored, N_EACH, "{writer} stored in part");
    }
    for writer in &finished {
        assert_eq!(stored.get(writer), Some(&N_EACH), "{writer} finished, lost");
    }
    let integrity = run(&["experience", "stats", store]);
    assert_eq!(integrity.code, 0, "{}", integrity.stderr);
}

#[test]
fn writers_killed_at_points_through_their_run_lose_and_double_nothing_on_sqlite() {
    let dir = scratch("store-faults-sqlite");
    let store = dir.join("exp.db");
    killed_writers_lose_and_double_nothing(store.to_str().unwrap(), &dir);
}

#[test]
fn writers_killed_at_points_through_their_run_lose_and_double_nothing_on_postgresql() {
    let Some(url) = crate::server_store::fresh_database("killed") else {
        return;
    };
    let dir = scratch("store-faults-server");
    killed_writers_lose_and_double_nothing(&url, &dir);
}

#[test]
fn sessions_terminated_while_writers_import_lose_and_double_nothing() {
    let Some(url) = crate::server_store::fresh_database("terminated") else {
        return;
    };
    let dir = scratch("store-faults-terminate");
    let database = url.rsplit('/').next().unwrap().to_owned();
    let admin_url = std::env::var("PDDL_REFINE_TEST_POSTGRES").unwrap();
    // The store's tables first (an empty import), so every read below
    // finds a store; a migration cut short is the opening's fault, tested
    // at library level.
    let empty = dir.join("empty.jsonl");
    std::fs::write(&empty, "").unwrap();
    let res = run(&["experience", "import", &url, empty.to_str().unwrap()]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    // One termination that cannot miss, whatever the machine's speed: the
    // first writer's import is held on a table lock inside its transaction
    // and its session is ended there.
    let mut n_terminated = terminate_an_import_mid_transaction(&url, &database, &dir);
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let terminator = {
        let stop = stop.clone();
        std::thread::spawn(move || {
            let mut admin = postgres::Client::connect(&admin_url, postgres::NoTls).unwrap();
            // A few rounds, not a storm: each import must get through once
            // the terminations stop.
            let mut n_terminated = 0;
            for _ in 0..8 {
                if stop.load(std::sync::atomic::Ordering::Relaxed) {
                    break;
                }
                let rows = admin
                    .query(
                        "SELECT pg_terminate_backend(pid) FROM pg_stat_activity \
                         WHERE datname = $1 AND pid <> pg_backend_pid()",
                        &[&database],
                    )
                    .unwrap();
                n_terminated += rows.len();
                std::thread::sleep(Duration::from_millis(200));
            }
            n_terminated
        })
    };
    // A writer whose import fails imports the same file again, as a robot
    // would, without looking first: it stored all or nothing, and when its
    // COMMIT landed with only the reply lost (the outcome unknown to the
    // writer) the second import finds every line stored under its key.
    const N_WRITERS: usize = 6;
    let mut n_failed = 0;
    for writer_idx in 0..N_WRITERS {
        let path = writer_file(&dir, writer_idx);
        let mut attempts = 0;
        loop {
            attempts += 1;
            let res = run(&["experience", "import", &url, path.to_str().unwrap()]);
            assert!(!res.stderr.contains(&admin_password()), "password shown");
            if res.code == 0 {
                break;
            }
            n_failed += 1;
            assert!(attempts < 50, "never got through: {}", res.stderr);
        }
    }
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    n_terminated += terminator.join().unwrap();
    let stored = stored_per_writer(&url);
    assert_eq!(stored.len(), N_WRITERS + 1, "{stored:?}");
    assert!(stored.values().all(|it| *it == N_EACH), "{stored:?}");
    eprintln!("{n_terminated} sessions terminated, {n_failed} imports failed and were made again");
}

/// Runs one import while a table lock holds its first insert and ends its
/// session there: the import reconnects, says so, and imports the whole
/// file once (the server rolled the first attempt back). Returns the
/// sessions ended (one).
fn terminate_an_import_mid_transaction(url: &str, database: &str, dir: &Path) -> usize {
    let mut holder = postgres::Client::connect(url, postgres::NoTls).unwrap();
    let mut lock = holder.transaction().unwrap();
    // EXCLUSIVE lets the import read and open its transaction; its first
    // insert waits.
    lock.batch_execute("LOCK TABLE executions IN EXCLUSIVE MODE")
        .unwrap();
    let path = writer_file(dir, 99);
    let url_for_writer = url.to_owned();
    let writer = std::thread::spawn(move || {
        run(&[
            "experience",
            "import",
            &url_for_writer,
            path.to_str().unwrap(),
        ])
    });
    let mut admin = postgres::Client::connect(url, postgres::NoTls).unwrap();
    let mut n_terminated = 0;
    for _ in 0..600 {
        let rows = admin
            .query(
                "SELECT pg_terminate_backend(pid) FROM pg_stat_activity \
                 WHERE datname = $1 AND wait_event_type = 'Lock' AND pid <> pg_backend_pid()",
                &[&database],
            )
            .unwrap();
        n_terminated += rows.len();
        if n_terminated > 0 {
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(n_terminated > 0, "the import never waited on the lock");
    // Nothing of the ended attempt is there, while the retry waits.
    assert_eq!(stored_when_readable(url, "w99"), 0, "stored in part");
    lock.rollback().unwrap();
    let res = writer.join().unwrap();
    assert_eq!(res.code, 0, "{}", res.stderr);
    assert!(res.stderr.contains("connection lost"), "{}", res.stderr);
    assert!(!res.stderr.contains(&admin_password()), "password shown");
    assert_eq!(stored_when_readable(url, "w99"), N_EACH, "stored in part");
    n_terminated
}

/// How many of `writer`'s executions the store holds, reading again while
/// the server is ending sessions.
fn stored_when_readable(store: &str, writer: &str) -> usize {
    let mut last_error = String::new();
    for _ in 0..50 {
        let exported = run(&["experience", "export", store]);
        if exported.code != 0 {
            last_error = exported.stderr;
            std::thread::sleep(Duration::from_millis(50));
            continue;
        }
        return exported
            .stdout
            .lines()
            .filter(|line| line.contains(&format!("[\"{writer}\",")))
            .count();
    }
    panic!("the store stayed unreadable: {last_error}");
}

fn admin_password() -> String {
    password_of(&std::env::var("PDDL_REFINE_TEST_POSTGRES").unwrap_or_default())
}

/// Two `refine` runs on one store at once: each holds the store's write
/// lock for its whole batch, so the second reads what the first committed;
/// replaying the same experience from the same inputs, it finds all of it
/// stored and stores nothing again. Neither is applied on a state it did
/// not see, and the history is one run's.
fn racing_refines_make_one_history(store: &str, dir: &Path) {
    let corpus = crate::root().join("corpus/nao-kitchen");
    let data = crate::root().join("crates/adkra/tests/data/distance.jsonl");
    let res = run(&["experience", "import", store, data.to_str().unwrap()]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    let refiners: Vec<_> = (0..2)
        .map(|idx| {
            Command::new(env!("CARGO_BIN_EXE_pddl-refine"))
                .arg("refine")
                .arg(corpus.join("domain.pddl"))
                .arg(corpus.join("faults/distance.pddl"))
                .args(["--experience", store, "--out-dir"])
                .arg(dir.join(format!("out{idx}")))
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    for refiner in refiners {
        let output = refiner.wait_with_output().unwrap();
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    let dump = dir.join("all.jsonl");
    let res = run(&[
        "experience",
        "export",
        store,
        dump.to_str().unwrap(),
        "--all",
    ]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    let text = std::fs::read_to_string(&dump).unwrap();
    let versions: Vec<(i64, Option<i64>, String)> = text
        .lines()
        .filter_map(|line| serde_json::from_str::<serde_json::Value>(line).ok())
        .filter(|it| it["table"] == "kb_versions")
        .map(|it| {
            (
                it["row"][0].as_i64().unwrap(),
                it["row"][1].as_i64(),
                it["row"][4].as_str().unwrap().to_owned(),
            )
        })
        .collect();
    let inputs: Vec<&(i64, Option<i64>, String)> = versions
        .iter()
        .filter(|(_, _, note)| note.starts_with("input knowledge"))
        .collect();
    assert_eq!(inputs.len(), 1, "{versions:?}");
    assert!(versions.len() > 1, "{versions:?}");
    for name in ["domain.pddl", "distance.pddl"] {
        let read = |idx: usize| std::fs::read_to_string(dir.join(format!("out{idx}")).join(name));
        assert_eq!(read(0).unwrap(), read(1).unwrap(), "{name}");
    }
    let ids: Vec<i64> = versions.iter().map(|it| it.0).collect();
    assert_eq!(ids, (1..=ids.len() as i64).collect::<Vec<_>>());
    assert!(versions
        .iter()
        .all(|(id, parent, _)| parent.is_none_or(|it| it < *id)));
}

#[test]
fn racing_refines_on_sqlite_make_one_history() {
    let dir = scratch("store-faults-race-sqlite");
    let store = dir.join("exp.db");
    racing_refines_make_one_history(store.to_str().unwrap(), &dir);
}

#[test]
fn racing_refines_on_postgresql_make_one_history() {
    let Some(url) = crate::server_store::fresh_database("race") else {
        return;
    };
    let dir = scratch("store-faults-race-server");
    racing_refines_make_one_history(&url, &dir);
}

/// A cluster of the test's own (it is stopped and started), with its data
/// directory; it goes when the test binary exits.
fn own_cluster(label: &str) -> Option<(String, std::path::PathBuf)> {
    // Its server binaries are the test server's.
    crate::server_store::test_server()?;
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let data_dir = scratch(label).join("cluster");
    let output = Command::new("bash")
        .arg(crate::root().join("scripts/pg/throwaway.sh"))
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
    Some((
        String::from_utf8_lossy(&output.stdout).trim().to_owned(),
        data_dir,
    ))
}

fn pg_ctl(action: &str, data_dir: &Path) {
    let status = Command::new("bash")
        .arg(crate::root().join("scripts/pg/ctl.sh"))
        .arg(action)
        .arg(data_dir)
        .status()
        .unwrap();
    assert!(status.success(), "pg_ctl {action}");
}

/// 16 writers import their executions in chunks (one `experience import`
/// process and one transaction each) while the server is stopped and
/// started twice: every import waits for the server, reconnects and says
/// so, and exits 0; the store ends with every execution once.
/// `PDDL_REFINE_LOAD_EXECUTIONS` sets the executions per writer (the
/// issue's figure is 5000; the default keeps the suite quick).
#[test]
fn a_server_restarted_twice_while_sixteen_writers_import_loses_and_doubles_nothing() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    const N_WRITERS: usize = 16;
    const CHUNK: usize = 25;
    let n_each: usize = std::env::var("PDDL_REFINE_LOAD_EXECUTIONS")
        .ok()
        .and_then(|it| it.parse().ok())
        .unwrap_or(200);
    let Some((url, data_dir)) = own_cluster("server-restart") else {
        return;
    };
    let dir = scratch("server-restart-writers");
    let n_imports = N_WRITERS * n_each.div_ceil(CHUNK);
    let n_done = std::sync::Arc::new(AtomicUsize::new(0));
    let restarter = {
        let (n_done, data_dir) = (n_done.clone(), data_dir.clone());
        std::thread::spawn(move || {
            // Each restart lands while imports are still to come.
            let mut done_at_stops = Vec::new();
            for third in 1..=2 {
                while n_done.load(Ordering::SeqCst) < n_imports * third / 3 {
                    std::thread::sleep(Duration::from_millis(5));
                }
                pg_ctl("stop", &data_dir);
                done_at_stops.push(n_done.load(Ordering::SeqCst));
                std::thread::sleep(Duration::from_secs(1));
                pg_ctl("start", &data_dir);
            }
            done_at_stops
        })
    };
    let writers: Vec<_> = (0..N_WRITERS)
        .map(|writer_idx| {
            let (dir, url, n_done) = (dir.clone(), url.clone(), n_done.clone());
            std::thread::spawn(move || {
                let mut n_reconnects = 0;
                for chunk_start in (0..n_each).step_by(CHUNK) {
                    let range = chunk_start..(chunk_start + CHUNK).min(n_each);
                    let path = executions_file(&dir, writer_idx, range);
                    let res = run(&["experience", "import", &url, path.to_str().unwrap()]);
                    assert_eq!(res.code, 0, "{}", res.stderr);
                    assert!(!res.stderr.contains(&password_of(&url)), "password shown");
                    if res.stderr.contains("trying again") {
                        n_reconnects += 1;
                    }
                    n_done.fetch_add(1, Ordering::SeqCst);
                }
                n_reconnects
            })
        })
        .collect();
    let n_reconnects: usize = writers.into_iter().map(|it| it.join().unwrap()).sum();
    let done_at_stops = restarter.join().unwrap();
    assert!(
        done_at_stops.iter().all(|it| *it < n_imports),
        "a restart came after the last import: {done_at_stops:?} of {n_imports}"
    );
    assert!(n_reconnects > 0, "no import met a restart");
    let stored = stored_per_writer(&url);
    assert_eq!(stored.len(), N_WRITERS, "{stored:?}");
    assert!(stored.values().all(|it| *it == n_each), "{stored:?}");
    eprintln!(
        "{} executions by {N_WRITERS} writers, server stopped after {done_at_stops:?} of {n_imports} imports; {n_reconnects} imports reconnected",
        N_WRITERS * n_each
    );
}
