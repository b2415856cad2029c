//! `experiment --fleet N`: robots sharing one store, through the binary,
//! on a SQLite file and on the PostgreSQL test server.

use std::path::Path;

use crate::{run, scratch};

fn report(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap()
}

/// The fleet's learning-pass record in `report.json`.
fn learning(report: &serde_json::Value) -> &serde_json::Value {
    &report["fleet"][0]["failures"][1]
}

fn fleet_run(out: &Path, extra: &[&str]) -> crate::Run {
    let mut args = vec![
        "experiment",
        "--scenario",
        "distance",
        "--episodes",
        "12",
        "--noise",
        "off",
        "--fleet",
        "3",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    run(&args)
}

#[test]
fn a_fleet_pays_for_the_fault_once_and_draws_its_learning_curve() {
    let dir = scratch("fleet");
    let out = dir.join("out");
    let res = fleet_run(&out, &[]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    assert!(
        res.stdout
            .contains("== fleet of 3 sharing one store, noise-free"),
        "{}",
        res.stdout
    );
    let report = report(&out);
    let learning = learning(&report);
    assert_eq!(learning["pass"], "learning");
    // The fleet replays one history: it fails where one robot does, and
    // its failures are spread over its robots.
    assert_eq!(learning["fleet"], learning["single"]);
    let per_robot: Vec<u64> = learning["fleet_per_robot"]
        .as_array()
        .unwrap()
        .iter()
        .map(|it| it.as_u64().unwrap())
        .collect();
    assert_eq!(per_robot.len(), 3);
    assert_eq!(
        per_robot.iter().sum::<u64>(),
        learning["fleet"].as_u64().unwrap()
    );
    // Alone, each robot meets the fault itself.
    assert!(
        learning["alone"].as_u64().unwrap() > learning["fleet"].as_u64().unwrap(),
        "{learning}"
    );
    let scenario_dir = out.join("noise-off/distance");
    assert!(scenario_dir.join("fleet.db").is_file());
    assert!(
        std::fs::read_to_string(scenario_dir.join("fleet-learning.svg"))
            .unwrap()
            .contains("fleet of 3 (one store)")
    );
    assert_eq!(
        &std::fs::read(scenario_dir.join("fleet-learning.png")).unwrap()[1..4],
        b"PNG"
    );
}

#[test]
fn a_fleet_store_is_used_once_and_never_added_to() {
    let dir = scratch("fleet-store");
    let store = dir.join("shared.db");
    let store_arg = store.to_str().unwrap();
    let first = fleet_run(&dir.join("out1"), &["--store", store_arg]);
    assert_eq!(first.code, 0, "{}", first.stderr);
    let stats = run(&["experience", "stats", store_arg]);
    assert_eq!(stats.code, 0, "{}", stats.stderr);
    let again = fleet_run(&dir.join("out2"), &["--store", store_arg]);
    assert_ne!(again.code, 0);
    assert!(
        again.stderr.contains("the store already holds")
            && again.stderr.contains("never adds to one"),
        "{}",
        again.stderr
    );
    assert_eq!(
        run(&["experience", "stats", store_arg]).stdout,
        stats.stdout
    );
}

#[test]
fn a_fleet_store_holds_one_run() {
    let dir = scratch("fleet-one-run");
    let res = run(&[
        "experiment",
        "--fleet",
        "2",
        "--store",
        dir.join("s.db").to_str().unwrap(),
        "--out",
        dir.join("out").to_str().unwrap(),
    ]);
    assert_eq!(res.code, 2, "{}", res.stderr);
    assert!(
        res.stderr
            .contains("--store holds one fleet run, but 4 scenario(s) x 2 noise setting(s)"),
        "{}",
        res.stderr
    );
    assert!(!dir.join("s.db").exists());
    let ros = run(&["experiment", "--fleet", "2", "--ros", "--out", "x"]);
    assert_eq!(ros.code, 2, "{}", ros.stderr);
}

#[test]
fn a_fleet_shares_a_postgresql_store() {
    let Some(url) = crate::server_store::fresh_database("fleet") else {
        return;
    };
    let dir = scratch("fleet-server");
    let out = dir.join("out");
    let res = run(&[
        "experiment",
        "--scenario",
        "angle",
        "--episodes",
        "12",
        "--noise",
        "nao",
        "--fleet",
        "2",
        "--store",
        &url,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    let password = crate::server_store::password_of(&url);
    assert!(!res.stdout.contains(&password) && !res.stderr.contains(&password));
    let report = report(&out);
    let learning = learning(&report);
    assert_eq!(learning["fleet"], learning["single"], "{learning}");
    // The server holds the fleet's run, each execution once: as many as
    // the one robot's SQLite store beside it.
    let count = |store: &str| -> String {
        let stats = run(&["experience", "stats", store]);
        assert_eq!(stats.code, 0, "{}", stats.stderr);
        stats.stdout
    };
    let single_store = out.join("noise-nao/angle/experience.db");
    assert_eq!(count(&url), count(single_store.to_str().unwrap()));
    let again = run(&[
        "experiment",
        "--scenario",
        "angle",
        "--episodes",
        "2",
        "--noise",
        "nao",
        "--fleet",
        "2",
        "--store",
        &url,
        "--out",
        dir.join("out2").to_str().unwrap(),
    ]);
    assert_ne!(again.code, 0);
    assert!(
        again.stderr.contains("the store already holds"),
        "{}",
        again.stderr
    );
}
