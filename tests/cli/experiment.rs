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
