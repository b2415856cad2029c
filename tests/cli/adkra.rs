//! `refine`, `attributes`, `experience`, `history` and `revert`.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use adkra::store::ExperienceStore;

use crate::{root, run_in, scratch};

fn corpus(path: &str) -> PathBuf {
    root().join("corpus/nao-kitchen").join(path)
}

fn data(name: &str) -> PathBuf {
    root().join("crates/adkra/tests/data").join(name)
}

/// A scratch directory with the kitchen domain, a fault problem and its experience imported.
fn kitchen(name: &str, fault: &str) -> PathBuf {
    let dir = scratch(name);
    std::fs::copy(corpus("domain.pddl"), dir.join("domain.pddl")).unwrap();
    std::fs::copy(
        corpus(&format!("faults/{fault}.pddl")),
        dir.join("problem.pddl"),
    )
    .unwrap();
    let jsonl = data(&format!("{fault}.jsonl"));
    let run = run_in(
        &dir,
        &["experience", "import", "exp.db", jsonl.to_str().unwrap()],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    dir
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn attributes_lists_comparisons_and_bounds() {
    let dir = kitchen("attributes", "distance");
    let run = run_in(
        &dir,
        &[
            "attributes",
            "domain.pddl",
            "problem.pddl",
            "--experience",
            "exp.db",
        ],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    insta::assert_snapshot!(run.stdout);
}

#[test]
fn refine_distance_fault_writes_refined_files_next_to_the_inputs() {
    let dir = kitchen("refine-distance", "distance");
    let run = run_in(
        &dir,
        &[
            "refine",
            "domain.pddl",
            "problem.pddl",
            "--experience",
            "exp.db",
        ],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    insta::assert_snapshot!("refine-distance-stdout", run.stdout);
    // Only the refined number differs; the inputs are untouched.
    assert_eq!(
        read(&dir.join("domain.refined.pddl")),
        read(&dir.join("domain.pddl"))
    );
    assert_eq!(
        read(&dir.join("problem.refined.pddl")),
        read(&dir.join("problem.pddl")).replace("(= (maxdis grp) 27)", "(= (maxdis grp) 22.5)")
    );
    assert_eq!(
        read(&dir.join("problem.pddl")),
        read(&corpus("faults/distance.pddl"))
    );
    let history = run_in(&dir, &["history", "exp.db"]);
    assert_eq!(history.code, 0, "{}", history.stderr);
    insta::assert_snapshot!("refine-distance-history", history.stdout);
}

/// The default learner's `--json` gives each changed bound the 95%
/// interval of the fit behind it, the one `history` prints (issue 25):
/// exact readings of the distance fault, successes up to 22 and failures
/// from 23, put `maxdis` in the middle of the gap with an interval that
/// holds both.
#[test]
fn refine_json_gives_the_estimate_interval() {
    let dir = kitchen("refine-json-interval", "distance");
    let run = run_in(
        &dir,
        &[
            "refine",
            "domain.pddl",
            "problem.pddl",
            "--experience",
            "exp.db",
            "--out-dir",
            "out",
            "--json",
        ],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    let json: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    insta::assert_snapshot!(serde_json::to_string_pretty(&json["changes"]).unwrap());
    let interval = &json["changes"][0]["interval"];
    let (lo, hi) = (interval[0].as_f64().unwrap(), interval[1].as_f64().unwrap());
    assert!(lo < 22.0 && 23.0 < hi, "{interval}");
    let history = run_in(&dir, &["history", "exp.db"]);
    assert!(
        history
            .stdout
            .contains(&format!("95% interval {lo:.3} to {hi:.3}")),
        "{}",
        history.stdout
    );
}

#[test]
fn refine_json_and_out_dir() {
    let dir = kitchen("refine-json", "group");
    let run = run_in(
        &dir,
        &[
            "refine",
            "domain.pddl",
            "problem.pddl",
            "--experience",
            "exp.db",
            "--learner",
            "version-space",
            "--out-dir",
            "out",
            "--json",
        ],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    let json: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    insta::assert_snapshot!(serde_json::to_string_pretty(&json["changes"]).unwrap());
    assert_eq!(json["problem"], "out/problem.pddl");
    let refined = read(&dir.join("out/problem.pddl"));
    // Strict `dist < maxdis`: 23 excludes the failure at 23 exactly and
    // admits the success at 22 (no float slack admits 23 any more).
    assert!(refined.contains("(= (maxdis grp) 23)"), "{refined}");
    assert!(refined.contains("(= (minhwangle nao) -24.5)"), "{refined}");
    // The refined files are valid input themselves.
    let check = run_in(&dir, &["check", "out/domain.pddl", "out/problem.pddl"]);
    assert_eq!(check.code, 0, "{}", check.stderr);
}

#[test]
fn refine_never_overwrites_an_input_unless_in_place() {
    let dir = kitchen("refine-in-place", "angle");
    let run = run_in(
        &dir,
        &[
            "refine",
            "domain.pddl",
            "problem.pddl",
            "--experience",
            "exp.db",
            "--out-dir",
            ".",
        ],
    );
    assert_eq!(run.code, 2);
    assert_eq!(
        run.stderr,
        "error: refusing to write ./domain.pddl: it is the input domain.pddl, which would be lost; write to another file\n"
    );
    let run = run_in(
        &dir,
        &[
            "refine",
            "domain.pddl",
            "problem.pddl",
            "--experience",
            "exp.db",
            "--in-place",
        ],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(read(&dir.join("problem.pddl")).contains("(= (minhwangle nao) -25)"));
}

/// The default detector learns the collective fault (each value normal
/// alone, the pair outside the successes) that the paper's detector, kept
/// for reproducing the paper, misses.
#[test]
fn refine_without_flags_learns_the_collective_fault_the_paper_detector_misses() {
    for (detector, learns) in [
        (None, true),
        (Some("collective"), true),
        (Some("paper"), false),
    ] {
        let dir = kitchen(
            &format!("refine-collective-{}", detector.unwrap_or("default")),
            "collective",
        );
        let mut args = vec![
            "refine",
            "domain.pddl",
            "problem.pddl",
            "--experience",
            "exp.db",
        ];
        if let Some(detector) = detector {
            args.extend(["--detector", detector]);
        }
        let run = run_in(&dir, &args);
        assert_eq!(run.code, 0, "{detector:?}: {}", run.stderr);
        let refined = dir.join("domain.refined.pddl");
        let domain = if refined.exists() {
            read(&refined)
        } else {
            read(&dir.join("domain.pddl"))
        };
        assert_eq!(
            domain.contains("(grip_hwangle_c1 ?r - robot)"),
            learns,
            "{detector:?}:\n{}\n{domain}",
            run.stdout
        );
        if learns {
            let check = run_in(
                &dir,
                &["check", "domain.refined.pddl", "problem.refined.pddl"],
            );
            assert_eq!(check.code, 0, "{}", check.stderr);
        }
    }
}

#[test]
fn experience_stats_aligns_names_left_and_counts_right() {
    let dir = scratch("experience-stats-columns");
    let line = |action: &str, outcome: &str| {
        format!("{{\"action\": \"{action}\", \"args\": [], \"outcome\": \"{outcome}\", \"observed\": {{}}}}\n")
    };
    let mut text = String::new();
    for _ in 0..12 {
        text.push_str(&line("goto", "succeeded"));
    }
    text.push_str(&line("goto", "failed"));
    text.push_str(&line("handover_to_person", "failed-unknown"));
    for _ in 0..105 {
        text.push_str(&line("grip", "failed"));
    }
    std::fs::write(dir.join("mixed.jsonl"), text).unwrap();
    let import = run_in(&dir, &["experience", "import", "exp.db", "mixed.jsonl"]);
    assert_eq!(import.code, 0, "{}", import.stderr);
    let stats = run_in(&dir, &["experience", "stats", "exp.db"]);
    assert_eq!(stats.code, 0, "{}", stats.stderr);
    insta::assert_snapshot!(stats.stdout);
}

#[test]
fn experience_stats_export_and_revert() {
    let dir = kitchen("experience", "distance");
    let stats = run_in(&dir, &["experience", "stats", "exp.db"]);
    assert_eq!(stats.code, 0, "{}", stats.stderr);
    insta::assert_snapshot!(stats.stdout, @r"
    action  succeeded  failed  failed-unknown
    grip           41      19               0
    KB versions: 0, refinements: 0, relationships: 0
    ");
    let export = run_in(&dir, &["experience", "export", "exp.db"]);
    assert_eq!(export.stdout.lines().count(), 60);
    let run = run_in(
        &dir,
        &[
            "refine",
            "domain.pddl",
            "problem.pddl",
            "--experience",
            "exp.db",
        ],
    );
    assert_eq!(run.code, 0, "{}", run.stderr);
    let revert = run_in(&dir, &["revert", "exp.db", "--to", "1"]);
    assert_eq!(revert.code, 0, "{}", revert.stderr);
    let store = ExperienceStore::open(dir.join("exp.db")).unwrap();
    let latest = store.latest_kb_version().unwrap().unwrap();
    assert_eq!(latest.reverts_to.map(|it| it.0), Some(1));
    assert_eq!(latest.bounds["(maxdis grp)"], 27.0);
    let missing = run_in(&dir, &["revert", "exp.db", "--to", "999"]);
    assert_eq!(
        (missing.code, missing.stderr.as_str()),
        (1, "error: no KB version 999 in the experience store\n")
    );
}

fn refine_with(dir: &Path, jsonl: &str) -> crate::Run {
    std::fs::write(dir.join("bad.jsonl"), jsonl).unwrap();
    let _ = std::fs::remove_file(dir.join("bad.db"));
    let import = run_in(dir, &["experience", "import", "bad.db", "bad.jsonl"]);
    assert_eq!(import.code, 0, "{}", import.stderr);
    run_in(
        dir,
        &[
            "refine",
            "domain.pddl",
            "problem.pddl",
            "--experience",
            "bad.db",
        ],
    )
}

#[test]
fn bad_experience_gets_clear_errors() {
    let dir = kitchen("bad-experience", "distance");
    let grip = r#"{"action": "grip", "args": ["nao", "redcup", "wp2", "wp1", "grp"], "outcome": "succeeded", "observed": {"(dist_to wp2 wp1)": 18}}"#;
    let run = refine_with(
        &dir,
        &format!(
            "{grip}\n{}\n",
            r#"{"action": "pour", "args": ["nao"], "outcome": "failed", "observed": {}}"#
        ),
    );
    // One execution the domain cannot have does not stop the others.
    assert_eq!(
        (run.code, run.stderr.as_str()),
        (
            0,
            "warning: skipped execution 2: the domain has no action `pour`\n"
        )
    );
    let run = refine_with(
        &dir,
        r#"{"action": "grip", "args": ["nao"], "outcome": "succeeded", "observed": {}}"#,
    );
    assert_eq!(
        (run.code, run.stderr.as_str()),
        (1, "warning: skipped execution 1: `grip` takes 5 arguments, 1 given\nerror: bad.db: none of the 1 stored executions fits the domain\n")
    );
    let run = refine_with(
        &dir,
        r#"{"action": "grip", "args": ["nao", "redcup", "wp2", "wp1", "grp"], "outcome": "failed", "observed": {"(dist_to wp2 wp1)": 25}}"#,
    );
    assert_eq!(run.code, 1);
    assert_eq!(
        run.stderr,
        "error: bad.db: `grip` failed but never succeeded: the training data of `grip` is empty, so there is nothing to compare its failures with\n"
    );
    std::fs::write(
        dir.join("corrupt.db"),
        "this is not a database, just text that is long enough to look like a header..........",
    )
    .unwrap();
    let run = run_in(
        &dir,
        &[
            "refine",
            "domain.pddl",
            "problem.pddl",
            "--experience",
            "corrupt.db",
        ],
    );
    assert_eq!(run.code, 1);
    assert!(
        run.stderr
            .starts_with("error: not an experience store: corrupt.db"),
        "{}",
        run.stderr
    );
    let run = run_in(
        &dir,
        &[
            "refine",
            "domain.pddl",
            "problem.pddl",
            "--experience",
            "absent.db",
        ],
    );
    assert_eq!(run.code, 1);
    assert!(
        run.stderr.contains("no experience store there"),
        "{}",
        run.stderr
    );
}

/// Experience that keeps the engine writing: each failure refines `maxdis`
/// down to the highest success so far (the safe learner), and the next,
/// slightly higher success contradicts that bound, which goes back to 27.
fn churning_experience(n_cycles: usize) -> String {
    let line = |distance: f64, ok: bool| {
        format!(
            "{{\"action\": \"grip\", \"args\": [\"nao\", \"redcup\", \"wp2\", \"wp1\", \"grp\"], \"outcome\": \"{}\", \"observed\": {{\"(dist_to wp2 wp1)\": {distance}, \"(hwangle nao)\": -10}}}}\n",
            if ok { "succeeded" } else { "failed" }
        )
    };
    let mut res: String = (16..=20).map(|it| line(f64::from(it), true)).collect();
    for cycle in 0..n_cycles {
        let success = 20.0 + 4.0 * cycle as f64 / n_cycles as f64;
        res.push_str(&line(success, true));
        res.push_str(&line(success + 2.0, false));
    }
    res
}

#[test]
fn killing_a_refining_process_leaves_the_store_and_files_whole() {
    let dir = kitchen("crash", "distance");
    std::fs::write(dir.join("churn.jsonl"), churning_experience(2000)).unwrap();
    let import = run_in(&dir, &["experience", "import", "churn.db", "churn.jsonl"]);
    assert_eq!(import.code, 0, "{}", import.stderr);
    std::fs::create_dir_all(dir.join("out")).unwrap();
    let old_problem = "; an earlier refinement\n";
    std::fs::write(dir.join("out/problem.pddl"), old_problem).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_pddl-refine"))
        .args([
            "refine",
            "domain.pddl",
            "problem.pddl",
            "--experience",
            "churn.db",
            "--learner",
            "safe",
            "--out-dir",
            "out",
        ])
        .current_dir(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Wait until the child has written some KB versions, then kill it.
    let mut killed_mid_run = false;
    loop {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        let n_versions = ExperienceStore::open(dir.join("churn.db"))
            .and_then(|store| store.kb_versions())
            .map_or(0, |it| it.len());
        if n_versions >= 10 {
            child.kill().unwrap();
            killed_mid_run = true;
            break;
        }
        std::thread::yield_now();
    }
    let _ = child.wait();
    if !killed_mid_run {
        eprintln!("notice: the refining process finished before it could be killed");
    }
    let store = ExperienceStore::open(dir.join("churn.db")).unwrap();
    store.check_integrity().unwrap();
    let history = store.history().unwrap();
    assert_eq!(
        store.executions(&Default::default()).unwrap().len(),
        5 + 4000
    );
    // No half refinement: every version a refinement made has that refinement.
    for version in history
        .versions
        .iter()
        .filter(|it| it.note.starts_with("refine "))
    {
        assert!(
            history
                .refinements
                .iter()
                .any(|it| it.kb_version == Some(version.id)),
            "KB version {} without its refinement",
            version.id
        );
    }
    // The output is the old file or a whole new one, never a part.
    let problem = read(&dir.join("out/problem.pddl"));
    if problem != old_problem {
        assert!(
            problem.ends_with("(:goal (carry nao redcup grp)))\n"),
            "{problem}"
        );
    }
    drop(store);
    // The learner of the killed run (the estimate learner refits every
    // bound at every one of the 4000 executions: minutes unoptimised).
    let rerun = run_in(
        &dir,
        &[
            "refine",
            "domain.pddl",
            "problem.pddl",
            "--experience",
            "churn.db",
            "--learner",
            "safe",
            "--out-dir",
            "out",
        ],
    );
    assert_eq!(rerun.code, 0, "{}", rerun.stderr);
    let check = run_in(&dir, &["check", "out/domain.pddl", "out/problem.pddl"]);
    assert_eq!(check.code, 0, "{}", check.stderr);
}

/// Refining the refined files over the same experience changes nothing,
/// for every fault fixture and learner: the bounds the input now has
/// already exclude the failures, and so do the lines it now states.
#[test]
fn refining_the_refined_files_again_learns_nothing_new() {
    let fixtures = [
        ("distance", "distance"),
        ("angle", "angle"),
        ("collective", "collective"),
        ("group", "group"),
        ("collective", "collective-bent"),
    ];
    for (fault, experience) in fixtures {
        let dir = scratch(&format!("refine-twice-{experience}"));
        std::fs::copy(corpus("domain.pddl"), dir.join("domain.pddl")).unwrap();
        std::fs::copy(
            corpus(&format!("faults/{fault}.pddl")),
            dir.join("problem.pddl"),
        )
        .unwrap();
        let jsonl = data(&format!("{experience}.jsonl"));
        let import = run_in(
            &dir,
            &["experience", "import", "exp.db", jsonl.to_str().unwrap()],
        );
        assert_eq!(import.code, 0, "{}", import.stderr);
        for learner in ["paper", "safe", "version-space"] {
            let refine = |input: &str, output: &str| {
                run_in(
                    &dir,
                    &[
                        "refine",
                        &format!("{input}/domain.pddl"),
                        &format!("{input}/problem.pddl"),
                        "--experience",
                        "exp.db",
                        "--detector",
                        "collective",
                        "--learner",
                        learner,
                        "--out-dir",
                        output,
                    ],
                )
            };
            let (once, twice) = (format!("once-{learner}"), format!("twice-{learner}"));
            let first = refine(".", &once);
            assert_eq!(first.code, 0, "{}", first.stderr);
            let second = refine(&once, &twice);
            assert_eq!(second.code, 0, "{}", second.stderr);
            for file in ["domain.pddl", "problem.pddl"] {
                assert_eq!(
                    read(&dir.join(&once).join(file)),
                    read(&dir.join(&twice).join(file)),
                    "{experience} {learner} {file}"
                );
            }
            if experience == "collective-bent" {
                assert!(read(&dir.join(&once).join("domain.pddl")).contains("(imply"));
                assert!(
                    second.stdout.contains(
                        "not refined: the input knowledge already excludes this failure: (imply"
                    ),
                    "{}",
                    second.stdout
                );
            }
        }
    }
}
