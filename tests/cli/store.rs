//! Nothing the user had is lost or half-written: outputs that are inputs,
//! failed writes, symlinks, read-only stores, interrupted runs, executions
//! that do not fit the domain.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::{root, run_in, scratch, Run};

fn corpus(path: &str) -> PathBuf {
    root().join("corpus/nao-kitchen").join(path)
}

fn jsonl(name: &str) -> PathBuf {
    root().join("crates/adkra/tests/data").join(name)
}

/// A scratch directory with the kitchen domain, the distance fault problem
/// and its experience in `exp.db`.
fn kitchen(name: &str) -> PathBuf {
    let dir = scratch(name);
    std::fs::copy(corpus("domain.pddl"), dir.join("domain.pddl")).unwrap();
    std::fs::copy(corpus("faults/distance.pddl"), dir.join("problem.pddl")).unwrap();
    let data = jsonl("distance.jsonl");
    let run = run_in(
        &dir,
        &["experience", "import", "exp.db", data.to_str().unwrap()],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    dir
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap()
}

fn refine(dir: &Path, extra: &[&str]) -> Run {
    let mut args = vec![
        "refine",
        "domain.pddl",
        "problem.pddl",
        "--experience",
        "exp.db",
    ];
    args.extend(extra);
    run_in(dir, &args)
}

fn history(dir: &Path) -> String {
    let run = run_in(dir, &["history", "exp.db"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    run.stdout
}

/// Names in `dir` other than `keep`.
fn leftovers(dir: &Path, keep: &[&str]) -> Vec<String> {
    let mut res: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|it| it.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| !keep.contains(&name.as_str()))
        .collect();
    res.sort();
    res
}

#[test]
fn an_output_that_is_an_input_is_refused_and_the_input_kept() {
    let dir = kitchen("output-is-input");
    std::os::unix::fs::symlink("exp.db", dir.join("link.db")).unwrap();
    std::fs::hard_link(dir.join("domain.pddl"), dir.join("hard.pddl")).unwrap();
    let store = read(&dir.join("exp.db"));
    let domain = read(&dir.join("domain.pddl"));
    let cases: &[&[&str]] = &[
        &["experience", "export", "exp.db", "exp.db"],
        &["experience", "export", "exp.db", "link.db"],
        &["experience", "export", "exp.db", "./sub/../exp.db"],
        &["experience", "import", "exp.db", "exp.db"],
        &[
            "plan",
            "domain.pddl",
            "problem.pddl",
            "--plan-file",
            "domain.pddl",
        ],
        &[
            "plan",
            "domain.pddl",
            "problem.pddl",
            "--plan-file",
            "hard.pddl",
        ],
        &[
            "plan",
            "domain.pddl",
            "problem.pddl",
            "--plan-file",
            "problem.pddl",
        ],
        // The default output of `domain.pddl` is `domain.refined.pddl`.
        &[
            "refine",
            "domain.pddl",
            "problem.pddl",
            "--experience",
            "domain.refined.pddl",
        ],
        &[
            "refine",
            "domain.pddl",
            "problem.pddl",
            "--experience",
            "exp.db",
            "--out-dir",
            ".",
        ],
    ];
    std::fs::create_dir(dir.join("sub")).unwrap();
    std::fs::write(dir.join("domain.refined.pddl"), "not a store").unwrap();
    for args in cases {
        let run = run_in(&dir, args);
        assert_eq!(run.code, 2, "{args:?}: {}", run.stderr);
        assert!(
            run.stderr.starts_with("error: refusing to write ")
                && run.stderr.contains(": it is the input "),
            "{args:?}: {}",
            run.stderr
        );
        assert_eq!(read(&dir.join("exp.db")), store, "{args:?}");
        assert_eq!(read(&dir.join("domain.pddl")), domain, "{args:?}");
    }
    assert_eq!(read(&dir.join("domain.refined.pddl")), b"not a store");
    let run = run_in(
        &dir,
        &[
            "plan",
            "domain.pddl",
            "problem.pddl",
            "--plan-file",
            "hard.pddl",
        ],
    );
    assert_eq!(
        run.stderr,
        "error: refusing to write hard.pddl: it is the input domain.pddl, which would be lost; write to another file\n"
    );
}

#[test]
fn refine_into_an_unusable_place_stores_nothing() {
    let dir = kitchen("refine-bad-out");
    std::fs::write(dir.join("a-file"), "mine").unwrap();
    let run = refine(&dir, &["--out-dir", "a-file"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert_eq!(run.stderr, "error: --out-dir a-file: not a directory\n");
    assert_eq!(read(&dir.join("a-file")), b"mine");
    // A place the refined domain cannot go: found only when writing, after
    // the engine ran, and still nothing is stored.
    std::fs::create_dir_all(dir.join("out/domain.pddl")).unwrap();
    let run = refine(&dir, &["--out-dir", "out"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(
        run.stderr.contains("is a directory; nothing stored"),
        "{}",
        run.stderr
    );
    assert_eq!(history(&dir), "no KB versions\n");
    assert_eq!(leftovers(&dir.join("out"), &[]), ["domain.pddl"]);
    let run = refine(&dir, &["--out-dir", "out2"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(history(&dir).starts_with("KB version 1 [confirmed]"));
}

#[test]
fn refine_in_place_writes_through_a_symlink() {
    let dir = kitchen("refine-symlink");
    std::fs::create_dir(dir.join("real")).unwrap();
    std::fs::rename(dir.join("problem.pddl"), dir.join("real/problem.pddl")).unwrap();
    std::os::unix::fs::symlink("real/problem.pddl", dir.join("problem.pddl")).unwrap();
    let run = refine(&dir, &["--in-place"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let link = std::fs::symlink_metadata(dir.join("problem.pddl")).unwrap();
    assert!(link.file_type().is_symlink());
    let refined = String::from_utf8(read(&dir.join("real/problem.pddl"))).unwrap();
    assert!(refined.contains("(= (maxdis grp) 23)"), "{refined}");
    assert_eq!(
        leftovers(&dir.join("real"), &["problem.pddl"]),
        Vec::<String>::new()
    );
}

const NOBODY: u32 = 65534;

fn is_root() -> bool {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata("/proc/self").is_ok_and(|it| it.uid() == 0)
}

/// Whether a user who is neither owner nor in the group may enter every
/// directory down to `dir`.
fn others_can_reach(dir: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    dir.ancestors()
        .all(|it| std::fs::metadata(it).is_ok_and(|meta| meta.permissions().mode() & 0o001 != 0))
}

/// The binary to run as the unprivileged user, or `None` (with a notice)
/// when that user could not run it in `dir`. As root the build's own
/// binary will not do: a clone made in a private directory (root's home,
/// any `mktemp -d`, mode 700) keeps every other user out of
/// `target/`, so the binary is copied once into a fresh world-readable
/// directory under the temp dir.
fn unprivileged_binary(dir: &Path) -> Option<PathBuf> {
    static COPY: std::sync::OnceLock<Option<PathBuf>> = std::sync::OnceLock::new();
    if !is_root() {
        return Some(PathBuf::from(env!("CARGO_BIN_EXE_pddl-refine")));
    }
    let copy = COPY.get_or_init(|| {
        use std::os::unix::fs::PermissionsExt;
        // In the run's scratch folder, which the next run sweeps away (a
        // folder of its own was left behind by every run: 265 MB each).
        let bin_dir = crate::scratch("unprivileged-bin");
        for dir in [bin_dir.parent()?, &bin_dir] {
            std::fs::set_permissions(dir, std::fs::Permissions::from_mode(0o755)).ok()?;
        }
        let copy = bin_dir.join("pddl-refine");
        std::fs::copy(env!("CARGO_BIN_EXE_pddl-refine"), &copy).ok()?;
        std::fs::set_permissions(&copy, std::fs::Permissions::from_mode(0o755)).ok()?;
        Some(copy)
    });
    match copy {
        Some(copy) if others_can_reach(copy.parent()?) && others_can_reach(dir) => {
            Some(copy.clone())
        }
        _ => {
            eprintln!(
                "notice: uid {NOBODY} cannot reach a copy of the binary and {} (set TMPDIR to a directory every user may enter); skipping",
                dir.display()
            );
            None
        }
    }
}

/// Runs `binary` as an unprivileged user when the tests run as root
/// (root writes through any permission bits, so read-only would not be).
fn run_unprivileged(binary: &Path, dir: &Path, args: &[&str]) -> Run {
    use std::os::unix::process::CommandExt;
    let mut command = Command::new(binary);
    command.args(args).current_dir(dir).env("NO_COLOR", "1");
    if is_root() {
        command.uid(NOBODY).gid(NOBODY);
    }
    let output = command.output().expect("the binary runs");
    Run {
        code: output.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    }
}

#[test]
fn a_read_only_store_is_read_and_left_as_it_was() {
    use std::os::unix::fs::PermissionsExt;
    let dir = kitchen("read-only-store");
    let refined = refine(&dir, &[]);
    assert_eq!(refined.code, 0, "{}", refined.stderr);
    let expected_history = history(&dir);
    let store_dir = dir.join("ro");
    std::fs::create_dir(&store_dir).unwrap();
    std::fs::rename(dir.join("exp.db"), store_dir.join("exp.db")).unwrap();
    let before = read(&store_dir.join("exp.db"));
    let set_mode = |path: &Path, mode: u32| {
        std::fs::set_permissions(path, std::fs::Permissions::from_mode(mode)).unwrap()
    };
    let Some(binary) = unprivileged_binary(&store_dir) else {
        return;
    };
    set_mode(&store_dir.join("exp.db"), 0o444);
    set_mode(&store_dir, 0o555);
    let stats = run_unprivileged(&binary, &store_dir, &["experience", "stats", "exp.db"]);
    let export = run_unprivileged(&binary, &store_dir, &["experience", "export", "exp.db"]);
    let history = run_unprivileged(&binary, &store_dir, &["history", "exp.db"]);
    set_mode(&store_dir, 0o755);
    assert_eq!(stats.code, 0, "{}", stats.stderr);
    assert!(
        stats
            .stdout
            .starts_with("action  succeeded  failed  failed-unknown\n"),
        "{}",
        stats.stdout
    );
    assert_eq!(export.code, 0, "{}", export.stderr);
    assert_eq!(export.stdout.lines().count(), 60);
    assert_eq!(history.code, 0, "{}", history.stderr);
    assert_eq!(history.stdout, expected_history);
    assert_eq!(leftovers(&store_dir, &["exp.db"]), Vec::<String>::new());
    assert_eq!(read(&store_dir.join("exp.db")), before);
    // Reading a writable store leaves no -wal or -shm either.
    set_mode(&store_dir.join("exp.db"), 0o644);
    for args in [["experience", "stats"], ["experience", "export"]] {
        let run = run_in(&store_dir, &[args[0], args[1], "exp.db"]);
        assert_eq!(run.code, 0, "{}", run.stderr);
    }
    assert_eq!(leftovers(&store_dir, &["exp.db"]), Vec::<String>::new());
}

#[test]
fn a_refine_killed_between_its_renames_is_finished_by_the_next() {
    let dir = kitchen("refine-killed");
    let clean = kitchen("refine-not-killed");
    let run = refine(&clean, &[]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let output = Command::new(env!("CARGO_BIN_EXE_pddl-refine"))
        .args([
            "refine",
            "domain.pddl",
            "problem.pddl",
            "--experience",
            "exp.db",
        ])
        .current_dir(&dir)
        .env("PDDL_REFINE_TEST_ABORT_BETWEEN_RENAMES", "1")
        .output()
        .unwrap();
    assert!(!output.status.success());
    // Half done: the domain is in place, the problem still a temporary.
    assert!(dir.join("domain.refined.pddl").exists());
    assert!(!dir.join("problem.refined.pddl").exists());
    let run = refine(&dir, &[]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stderr
            .contains("/problem.refined.pddl: an earlier run was interrupted"),
        "{}",
        run.stderr
    );
    for name in ["domain.refined.pddl", "problem.refined.pddl"] {
        assert_eq!(read(&dir.join(name)), read(&clean.join(name)), "{name}");
    }
    let keep = [
        "domain.pddl",
        "problem.pddl",
        "exp.db",
        "domain.refined.pddl",
        "problem.refined.pddl",
    ];
    assert_eq!(leftovers(&dir, &keep), Vec::<String>::new());
}

#[test]
fn a_refine_killed_before_storing_leaves_no_temporary_behind() {
    let dir = kitchen("refine-stale-temporary");
    std::fs::write(dir.join(".problem.refined.pddl.tmp999999999"), "half").unwrap();
    let run = refine(&dir, &[]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stderr.contains("left behind by an interrupted run"),
        "{}",
        run.stderr
    );
    assert!(!dir.join(".problem.refined.pddl.tmp999999999").exists());
}

/// The distance experience with two executions the kitchen domain cannot have.
fn with_misfits(dir: &Path) -> PathBuf {
    let mut text = std::fs::read_to_string(jsonl("distance.jsonl")).unwrap();
    text.push_str(r#"{"action": "fly", "args": ["nao"], "outcome": "failed", "observed": {}}"#);
    text.push('\n');
    text.push_str(
        r#"{"action": "grip", "args": ["nao", "redcup"], "outcome": "succeeded", "observed": {}}"#,
    );
    text.push('\n');
    let path = dir.join("misfits.jsonl");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn import_with_the_domain_refuses_executions_it_cannot_have() {
    let dir = scratch("import-domain");
    let path = with_misfits(&dir);
    let domain = corpus("domain.pddl");
    let import = || {
        run_in(
            &dir,
            &[
                "experience",
                "import",
                "exp.db",
                path.to_str().unwrap(),
                "--domain",
                domain.to_str().unwrap(),
            ],
        )
    };
    let run = import();
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(
        run.stderr
            .contains("misfits.jsonl: line 61: the domain has no action `fly`"),
        "{}",
        run.stderr
    );
    let lines = std::fs::read_to_string(&path).unwrap();
    let without_fly: String = lines
        .lines()
        .filter(|it| !it.contains("fly"))
        .map(|it| format!("{it}\n"))
        .collect();
    std::fs::write(&path, without_fly).unwrap();
    let run = import();
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(
        run.stderr
            .contains("line 61: `grip` takes 5 arguments, 2 given"),
        "{}",
        run.stderr
    );
    let stats = run_in(&dir, &["experience", "stats", "exp.db"]);
    assert!(stats.stdout.contains("KB versions: 0"), "{}", stats.stdout);
    assert!(!stats.stdout.contains("grip"), "{}", stats.stdout);
}

#[test]
fn refine_skips_executions_that_do_not_fit_and_delete_removes_them_on_record() {
    let dir = scratch("refine-skips");
    std::fs::copy(corpus("domain.pddl"), dir.join("domain.pddl")).unwrap();
    std::fs::copy(corpus("faults/distance.pddl"), dir.join("problem.pddl")).unwrap();
    let path = with_misfits(&dir);
    let run = run_in(
        &dir,
        &["experience", "import", "exp.db", path.to_str().unwrap()],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    let run = refine(&dir, &[]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(
        run.stderr,
        "warning: skipped execution 61: the domain has no action `fly`\n\
         warning: skipped execution 62: `grip` takes 5 arguments, 2 given\n"
    );
    assert!(
        run.stdout.contains("(maxdis grp) 27 -> 23"),
        "{}",
        run.stdout
    );

    let run = run_in(
        &dir,
        &["experience", "delete", "exp.db", "--id", "61", "62"],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(run.stdout, "deleted execution 61\ndeleted execution 62\n");
    let shown = history(&dir);
    assert!(
        shown.contains(
            "execution 61 deleted: {\"id\":61,\"action\":\"fly\",\"args\":[\"nao\"],\"outcome\":\"failed\",\"observed\":{}}"
        ),
        "{shown}"
    );
    let export = run_in(&dir, &["experience", "export", "exp.db"]);
    assert_eq!(export.stdout.lines().count(), 60);
    // A deleted id is not given out again.
    let more = dir.join("more.jsonl");
    std::fs::write(
        &more,
        "{\"action\": \"grip\", \"args\": [\"nao\", \"redcup\", \"wp2\", \"wp1\", \"grp\"], \"outcome\": \"succeeded\", \"observed\": {}}\n",
    )
    .unwrap();
    let run = run_in(&dir, &["experience", "import", "exp.db", "more.jsonl"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let export = run_in(&dir, &["experience", "export", "exp.db"]);
    assert!(
        export
            .stdout
            .lines()
            .last()
            .unwrap()
            .starts_with("{\"id\":63,"),
        "{}",
        export.stdout
    );
    // The failure a refinement was learned from stays.
    let run = run_in(&dir, &["experience", "delete", "exp.db", "--id", "6"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(
        run.stderr.contains("refinement 1 was learned from it"),
        "{}",
        run.stderr
    );
    let run = run_in(&dir, &["experience", "delete", "exp.db", "--id", "1000"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert_eq!(
        run.stderr,
        "error: no execution 1000 in the experience store\n"
    );
}

#[test]
fn experiment_refuses_an_out_dir_holding_its_inputs() {
    let dir = scratch("experiment-out-is-input");
    let inputs = dir.join("bench/delivery");
    std::fs::create_dir_all(&inputs).unwrap();
    std::fs::write(inputs.join("domain.pddl"), "(define (domain delivery))").unwrap();
    let run = run_in(
        &dir,
        &[
            "experiment",
            "--scenario",
            "benchmark:delivery",
            "--benchmarks",
            "bench",
            "--out",
            "bench",
        ],
    );
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert_eq!(
        run.stderr,
        "error: refusing to write into --out bench: it holds the input bench/delivery; write the results elsewhere\n"
    );
    assert_eq!(leftovers(&dir.join("bench"), &[]), ["delivery"]);
}

#[test]
fn refine_into_a_directory_it_may_not_write_stores_nothing() {
    use std::os::unix::fs::PermissionsExt;
    let dir = kitchen("refine-unwritable-out");
    let set_mode = |path: &Path, mode: u32| {
        std::fs::set_permissions(path, std::fs::Permissions::from_mode(mode)).unwrap()
    };
    // The store stays writable (for the unprivileged user too); only the
    // output directory is not.
    set_mode(&dir, 0o777);
    set_mode(&dir.join("exp.db"), 0o666);
    std::fs::create_dir(dir.join("out")).unwrap();
    set_mode(&dir.join("out"), 0o555);
    let args = [
        "refine",
        "domain.pddl",
        "problem.pddl",
        "--experience",
        "exp.db",
        "--out-dir",
        "out",
    ];
    let Some(binary) = unprivileged_binary(&dir) else {
        set_mode(&dir.join("out"), 0o755);
        return;
    };
    let run = run_unprivileged(&binary, &dir, &args);
    set_mode(&dir.join("out"), 0o755);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(
        run.stderr
            .starts_with("error: out/domain.pddl: Permission denied"),
        "{}",
        run.stderr
    );
    assert_eq!(history(&dir), "no KB versions\n");
    assert_eq!(leftovers(&dir.join("out"), &[]), Vec::<String>::new());
}

/// A probe (issue 25: an execution exploration tried beyond the safe
/// knowledge) keeps its mark through `experience export` and `import`:
/// exported as `"probe":true`, imported as a probe again, exported to the
/// same bytes, and an ordinary execution carries no mark.
#[test]
fn a_probe_round_trips_through_experience_export_and_import() {
    let dir = scratch("probe-round-trip");
    let lines = [
        r#"{"action": "grip", "args": ["nao", "redcup", "wp2", "wp1", "grp"], "outcome": "succeeded", "observed": {"(dist_to wp2 wp1)": 20.1, "(hwangle nao)": -2}}"#,
        r#"{"action": "grip", "args": ["nao", "redcup", "wp2", "wp1", "grp"], "outcome": "failed", "observed": {"(dist_to wp2 wp1)": 23.4, "(hwangle nao)": -2}, "probe": true}"#,
    ];
    std::fs::write(dir.join("in.jsonl"), lines.join("\n") + "\n").unwrap();
    let run = run_in(&dir, &["experience", "import", "a.db", "in.jsonl"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let first = run_in(&dir, &["experience", "export", "a.db"]);
    assert_eq!(first.code, 0, "{}", first.stderr);
    let exported: Vec<&str> = first.stdout.lines().collect();
    assert_eq!(exported.len(), 2, "{}", first.stdout);
    assert!(!exported[0].contains("probe"), "{}", exported[0]);
    assert!(exported[1].contains(r#""probe":true"#), "{}", exported[1]);
    std::fs::write(dir.join("out.jsonl"), &first.stdout).unwrap();
    let run = run_in(&dir, &["experience", "import", "b.db", "out.jsonl"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let second = run_in(&dir, &["experience", "export", "b.db"]);
    assert_eq!(second.code, 0, "{}", second.stderr);
    assert_eq!(second.stdout, first.stdout);
}

#[test]
fn importing_a_file_again_stores_nothing_twice_and_says_so() {
    let dir = scratch("import-again");
    let line = r#"{"action": "grip", "args": ["nao", "redcup", "wp1", "wp1", "grp"], "outcome": "succeeded", "observed": {"(dist_to wp1 wp1)": 10}}"#;
    std::fs::write(dir.join("a.jsonl"), format!("{line}\n{line}\n")).unwrap();
    // The same line in another file is another execution.
    std::fs::write(dir.join("b.jsonl"), format!("{line}\n")).unwrap();
    let import = |file: &str| {
        let res = run_in(&dir, &["experience", "import", "exp.db", file]);
        assert_eq!(res.code, 0, "{}", res.stderr);
        res.stdout
    };
    assert_eq!(import("a.jsonl"), "imported 2 executions into exp.db\n");
    assert_eq!(
        import("a.jsonl"),
        "imported 0 executions into exp.db; 2 were stored already by an earlier import of this file, and are not stored twice\n"
    );
    assert_eq!(import("b.jsonl"), "imported 1 executions into exp.db\n");
    // A robot's log that grew since: its new line only.
    let grown = format!("{line}\n{line}\n{}\n", line.replace("succeeded", "failed"));
    std::fs::write(dir.join("a.jsonl"), grown).unwrap();
    assert_eq!(
        import("a.jsonl"),
        "imported 1 executions into exp.db; 2 were stored already by an earlier import of this file, and are not stored twice\n"
    );
    // The same file named from another folder is the same file.
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let res = run_in(
        &dir.join("sub"),
        &["experience", "import", "../exp.db", "../a.jsonl"],
    );
    assert!(
        res.stdout.starts_with("imported 0 executions"),
        "{}",
        res.stdout
    );
    let exported = run_in(&dir, &["experience", "export", "exp.db"]);
    assert_eq!(exported.stdout.lines().count(), 4, "{}", exported.stdout);
}
