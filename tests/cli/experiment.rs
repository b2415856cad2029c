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

#[test]
fn benchmarks_without_the_shared_folder_name_it_and_the_flag() {
    let dir = scratch("experiment-no-benchmarks");
    let res = crate::run_in(
        &dir,
        &["experiment", "--scenario", "benchmarks", "--out", "out"],
    );
    assert_eq!(res.code, 1, "{}", res.stderr);
    assert_eq!(
        res.stderr,
        "error: benchmark folder ../shared/benchmarks/numeric/delivery not found (benchmark:delivery reads its domain.pddl and p*.pddl); pass --benchmarks DIR, the folder holding delivery/\n"
    );
    assert!(!dir.join("out").exists(), "nothing is written");
}

#[test]
fn the_summary_names_each_column_once_and_aligns_the_counts_under_it() {
    let dir = scratch("experiment-columns");
    let out = dir.join("out");
    let res = run(&[
        "experiment",
        "--scenario",
        "distance,angle",
        "--episodes",
        "4",
        "--noise",
        "off",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    let lines: Vec<&str> = res.stdout.lines().collect();
    let header_idx = lines
        .iter()
        .position(|it| it.starts_with("scenario "))
        .unwrap_or_else(|| panic!("no header: {}", res.stdout));
    let header = lines[header_idx];
    let columns = ["episodes", "without-ADKRA", "learning", "repeat"];
    let names: Vec<&str> = header.split_whitespace().take(5).collect();
    assert_eq!(names[0], "scenario");
    assert_eq!(names[1..], columns, "{header}");
    // Each count ends where its header ends.
    let ends: Vec<usize> = columns
        .iter()
        .map(|name| header.find(&format!(" {name} ")).unwrap() + 1 + name.len())
        .collect();
    for row in &lines[header_idx + 1..header_idx + 3] {
        for &end in &ends {
            let cell = &row[..end];
            assert!(
                cell.ends_with(|c: char| c.is_ascii_digit()) && row[end..].starts_with(' '),
                "{row:?} is not aligned under {header:?}"
            );
        }
    }
}

#[test]
fn reapproaching_is_ours_by_default_not_the_papers_nor_over_ros() {
    let res = run(&[
        "experiment",
        "--ros",
        "--reapproach",
        "1",
        "--out",
        "/nonexistent",
    ]);
    assert_eq!(res.code, 2, "{}", res.stderr);
    assert!(
        res.stderr.contains("--reapproach with --ros"),
        "{}",
        res.stderr
    );
    let dir = scratch("experiment-reapproach");
    for (learner, expected) in [("estimate", 2), ("paper", 0)] {
        let out = dir.join(learner);
        let res = run(&[
            "experiment",
            "--scenario",
            "distance",
            "--episodes",
            "5",
            "--noise",
            "nao",
            "--learner",
            learner,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(res.code, 0, "{}", res.stderr);
        let report: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap())
                .unwrap();
        assert_eq!(report["settings"]["reapproach"], expected, "{report}");
        let row = &report["scenarios"][0];
        assert!(row["reapproaches_repeat"].is_u64(), "{row}");
    }
}
