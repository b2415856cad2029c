use crate::{run, scratch};

#[test]
fn a_small_experiment_writes_the_report_and_its_files() {
    let dir = scratch("experiment");
    let out = dir.join("out");
    let res = run(&[
        "experiment",
        "--scenario",
        "distance",
        "--episodes",
        "8",
        "--noise",
        "off",
        "--seed",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    assert!(res.stdout.contains("Table 1"), "{}", res.stdout);
    assert!(res.stdout.contains("  paper"), "{}", res.stdout);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["scenarios"][0]["name"], "distance");
    assert_eq!(report["scenarios"][0]["episodes"], 8);
    let scenario_dir = out.join("noise-off/distance");
    for file in [
        "experience.db",
        "refined-domain.pddl",
        "refined-problem.pddl",
        "failures.svg",
        "failures.png",
    ] {
        assert!(scenario_dir.join(file).is_file(), "{file} missing");
    }
    let png = std::fs::read(scenario_dir.join("failures.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

#[test]
fn an_unknown_scenario_is_a_usage_error() {
    let res = run(&["experiment", "--scenario", "speed", "--out", "/nonexistent"]);
    assert_eq!(res.code, 2);
    assert!(
        res.stderr.contains("unknown scenario `speed`"),
        "{}",
        res.stderr
    );
}

/// The true-model backend on a benchmark with an injected fault: the
/// paper learner repairs delivery's non-strict `load <= limit` (it used to
/// refuse the learned 3 as "already in the training data") and the repeat
/// pass does not fail.
#[test]
fn the_benchmark_fault_is_repaired_by_the_paper_learner() {
    let Some(benchmarks) = crate::benchmarks() else {
        return;
    };
    let dir = scratch("experiment-benchmark");
    let out = dir.join("out");
    let res = run(&[
        "experiment",
        "--scenario",
        "benchmark:delivery",
        "--benchmarks",
        benchmarks.to_str().unwrap(),
        "--learner",
        "paper",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    assert!(!res.stdout.contains("== kitchen"), "{}", res.stdout);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let row = &report["scenarios"][0];
    assert_eq!(row["name"], "benchmark:delivery", "{report}");
    assert!(row["failures_without"].as_u64().unwrap() > 0, "{row}");
    assert_eq!(row["failures_repeat"], 0, "{row}");
    assert!(row.get("truth_undecided").is_some(), "{row}");
    let refined =
        std::fs::read_to_string(out.join("benchmark-delivery/refined-problem.pddl")).unwrap();
    assert!(refined.contains("(= (load_limit bot1) 3)"), "{refined}");
}

#[test]
fn the_noise_margin_is_a_setting_and_a_bad_one_is_a_usage_error() {
    let res = run(&["experiment", "--margin-sd=-1", "--out", "/nonexistent"]);
    assert_eq!(res.code, 2, "{}", res.stderr);
    assert!(res.stderr.contains("not a number >= 0"), "{}", res.stderr);
    let dir = scratch("experiment-margin");
    let out = dir.join("out");
    let res = run(&[
        "experiment",
        "--scenario",
        "angle",
        "--episodes",
        "5",
        "--noise",
        "nao",
        "--margin-sd",
        "1.5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["settings"]["margin_sd"], 1.5, "{report}");
}
