//! The paper's four fault scenarios on the NAO kitchen corpus, for every
//! learner: refined PDDL as written, and the refinement log.

use adkra::apply::Change;
use adkra::{Config, DetectorKind, LearnerKind};

use crate::{grip_line, noisy_kitchen_config, report_lines, run, workspace};

const LEARNERS: [(LearnerKind, &str); 3] = [
    (LearnerKind::Paper, "paper"),
    (LearnerKind::Safe, "safe"),
    (LearnerKind::VersionSpace, "version-space"),
];

fn corpus(path: &str) -> String {
    std::fs::read_to_string(workspace().join("corpus/nao-kitchen").join(path)).unwrap()
}

fn data(name: &str) -> String {
    std::fs::read_to_string(workspace().join("crates/adkra/tests/data").join(name)).unwrap()
}

/// Runs a scenario with every learner; returns the final bound values per learner.
fn scenario(fault: &str, detector: DetectorKind) -> Vec<(LearnerKind, Vec<Change>)> {
    let domain = corpus("domain.pddl");
    let problem = corpus(&format!("faults/{fault}.pddl"));
    let jsonl = data(&format!("{fault}.jsonl"));
    let mut res = Vec::new();
    for (learner, learner_name) in LEARNERS {
        let config = Config {
            detector,
            learner,
            ..Config::default()
        };
        let run = run(&domain, &problem, &jsonl, config);
        insta::assert_snapshot!(format!("{fault}-{learner_name}"), snapshot_of(&run));
        // The refined files parse and keep everything else byte for byte.
        crate::parse(&run.domain, &run.problem);
        res.push((learner, run.engine.changes()));
    }
    res
}

/// What a fixture's snapshot shows: the refinement log, then the refined files.
fn snapshot_of(run: &crate::Run) -> String {
    format!(
        "--- refinements\n{}--- domain\n{}--- problem\n{}",
        report_lines(&run.engine),
        run.domain,
        run.problem
    )
}

fn bound(changes: &[Change], name: &str) -> Option<f64> {
    changes.iter().find_map(|it| match it {
        Change::Bound(change) if change.target.to_string() == name => Some(change.new),
        _ => None,
    })
}

#[test]
fn distance_fault_is_refined_towards_the_truth() {
    for (learner, changes) in scenario("distance", DetectorKind::Paper) {
        let maxdis = bound(&changes, "(maxdis grp)").unwrap();
        // Truth 23 (strict); the highest success is 22.
        assert!((22.0..=23.0).contains(&maxdis), "{learner:?}: {maxdis}");
    }
}

#[test]
fn angle_fault_is_refined_towards_the_truth() {
    for (learner, changes) in scenario("angle", DetectorKind::Paper) {
        let minhwangle = bound(&changes, "(minhwangle nao)").unwrap();
        assert!(
            (-25.0..=-24.0).contains(&minhwangle),
            "{learner:?}: {minhwangle}"
        );
        assert_eq!(bound(&changes, "(maxdis grp)"), None, "{learner:?}");
    }
}

#[test]
fn group_fault_refines_both_bounds() {
    for (learner, changes) in scenario("group", DetectorKind::Paper) {
        let maxdis = bound(&changes, "(maxdis grp)").unwrap();
        let minhwangle = bound(&changes, "(minhwangle nao)").unwrap();
        assert!((22.0..=23.0).contains(&maxdis), "{learner:?}: {maxdis}");
        assert!(
            (-25.0..=-24.0).contains(&minhwangle),
            "{learner:?}: {minhwangle}"
        );
    }
}

#[test]
fn collective_fault_learns_a_relationship() {
    for (learner, changes) in scenario("collective", DetectorKind::Collective) {
        let precondition = changes.iter().find_map(|it| match it {
            Change::Precondition(new) => Some(new.text()),
            Change::Bound(_) => None,
        });
        assert_eq!(
            precondition.as_deref(),
            Some("(> (hwangle ?r) (+ (grip_hwangle_c0 ?r) (* (grip_hwangle_c1 ?r) (dist_to ?waypoint1 ?waypoint2))))"),
            "{learner:?}"
        );
        // The slope is positive: the angle's lower limit rises with the distance.
        let slope = bound(&changes, "(grip_hwangle_c1 nao)").unwrap();
        assert!(slope > 0.0, "{learner:?}: {slope}");
    }
}

#[test]
fn table_1_metrics_of_the_distance_fault() {
    let run = run(
        &corpus("domain.pddl"),
        &corpus("faults/distance.pddl"),
        &data("distance.jsonl"),
        Config::default(),
    );
    let cause = "(dist_to ?waypoint1 ?waypoint2)";
    let observations: Vec<_> =
        adkra::metrics::found_per_failure(&run.events, adkra::metrics::Found::Detected)
            .into_iter()
            .map(|(_, found)| adkra::metrics::FailureObservation {
                found,
                causes: [cause.to_owned()].into(),
            })
            .collect();
    let metrics = adkra::metrics::detection_metrics(&observations);
    // Every failure's distance is beyond what succeeded, so the paper's test
    // finds it each time; the angle is sometimes reported too, which Table 1
    // does not count against a found cause.
    assert_eq!(
        (
            metrics.observations,
            metrics.true_positives,
            metrics.false_negatives
        ),
        (19, 19, 0)
    );
}

#[test]
fn density_detector_sees_through_a_noisy_success() {
    // One success at 25 cm, a sensing error, among the kitchen's experience:
    // the paper's exact test then finds nothing wrong with later failures at
    // 25 cm, the density detector still does.
    let mut jsonl = data("distance.jsonl");
    let noisy = r#"{"action": "grip", "args": ["nao", "redcup", "wp2", "wp1", "grp"], "outcome": "succeeded", "observed": {"(dist_to wp2 wp1)": 25, "(hwangle nao)": -10}}"#;
    jsonl.insert_str(0, &format!("{noisy}\n"));
    let detected_25 = |detector: DetectorKind| {
        let config = Config {
            detector,
            ..Config::default()
        };
        let run = run(
            &corpus("domain.pddl"),
            &corpus("faults/distance.pddl"),
            &jsonl,
            config,
        );
        run.events.iter().any(|event| match event {
            adkra::Event::Detected { anomalies, .. } => anomalies
                .iter()
                .any(|it| it.attribute == "(dist_to ?waypoint1 ?waypoint2)" && it.value == 25.0),
            _ => false,
        })
    };
    assert!(!detected_25(DetectorKind::Paper));
    assert!(detected_25(DetectorKind::Density));
}

/// Rule "line support": the noisy seed-17 angle experiment's learning pass
/// (distance planned at 18 cm, readings scattering by the placement and
/// camera noise) once fitted a 51 deg/cm line whose 2 cm distance margin
/// moved it past every success at 18 cm, so the refined KB refused every
/// task. With every failure of the replay counted against the candidate
/// lines, a line the successes' spread resolves is learned instead (rule
/// "line support" refused the steep one before), and the KB still admits
/// the experiment's planned 18 cm at an angle that succeeded.
#[test]
fn the_noisy_angle_replay_learns_no_line_steeper_than_its_spread_resolves() {
    let domain = corpus("domain.pddl");
    let problem = corpus("faults/angle.pddl");
    let jsonl = data("angle-noisy-seed17.jsonl");
    let run = run(&domain, &problem, &jsonl, noisy_kitchen_config());
    let bounds = run.engine.kb_bounds();
    let bound = |name: &str| bounds.get(name).copied();
    let slope = bound("(grip_hwangle_c1 nao)").unwrap_or(0.0);
    assert!(slope.abs() < 10.0, "a steep line was learned: {bounds:?}");
    // -10 deg at 18 cm succeeded in the replay.
    let line_at_18 =
        bound("(grip_hwangle_c0 nao)").map_or(f64::NEG_INFINITY, |c0| c0 + slope * 18.0);
    let lower = bound("(minhwangle nao)").unwrap_or(-29.0).max(line_at_18);
    assert!(lower < -10.0, "18 cm at -10 deg is refused: {bounds:?}");
}

/// Rule "local line": the successes of the noise-free collective
/// experiment at seed 9 and its two failures inside their convex hull (the
/// simulator's lower angle edge bends the wrong way between 20 and 22 cm).
/// No line over all distances excludes them; a line on an interval of the
/// distance does, written as an `imply`, and the planner refuses the failed
/// grips and still makes the grip just above them.
#[test]
fn failures_inside_the_hull_of_the_successes_get_local_lines() {
    let domain = corpus("domain.pddl");
    let problem = corpus("faults/collective.pddl");
    let jsonl = data("collective-bent.jsonl");
    let config = Config {
        detector: DetectorKind::Collective,
        learner: LearnerKind::Paper,
        ..Config::default()
    };
    let run = run(&domain, &problem, &jsonl, config);
    insta::assert_snapshot!("collective-bent-paper", snapshot_of(&run));
    assert!(run.domain.contains("(imply"), "{}", run.domain);
    assert!(run.domain.contains(":disjunctive-preconditions"));
    let grips = |distance: f64, angle: f64| {
        let problem = run
            .problem
            .replace(
                "(= (dist_to wp2 wp1) 21)",
                &format!("(= (dist_to wp2 wp1) {distance})"),
            )
            .replace(
                "(= (hwangle nao) -20)",
                &format!("(= (hwangle nao) {angle})"),
            );
        let (domain, problem) = crate::parse(&run.domain, &problem);
        let outcome = planner::solve(&domain, &problem, &planner::Config::default());
        match outcome.status {
            planner::Status::Solved { .. } => true,
            planner::Status::Unsolvable => false,
            other => panic!("({distance}, {angle}): {other:?}"),
        }
    };
    assert!(!grips(20.8, -7.8) && !grips(22.0, -4.8));
    assert!(grips(20.8, -7.0) && grips(22.3, -3.5));
}

/// A bound refined with a noise margin is confirmed by a success read
/// within that margin beyond it: the success was planned inside the bound
/// (it was in force), and the margin is what lies between a planned value
/// and a reading. Noisy seed 18's collective experiment rejected `mindis`
/// 16.73 by a success read at 15.5 and repeated two placement-short grips.
#[test]
fn a_success_read_within_the_noise_margin_confirms_a_refined_bound() {
    let domain = corpus("domain.pddl");
    let problem = corpus("faults/distance.pddl");
    let grip = |distance: f64, outcome: &str| grip_line(distance, -10.0, outcome);
    let lines = |last_success: f64| {
        let mut res: Vec<String> = [16.0, 17.5, 19.0, 20.5, 22.0]
            .iter()
            .map(|it| grip(*it, "succeeded"))
            .collect();
        res.push(grip(14.7, "failed"));
        res.push(grip(last_success, "succeeded"));
        res.join("\n") + "\n"
    };
    let status_of_mindis = |last_success: f64| {
        let run = run(
            &domain,
            &problem,
            &lines(last_success),
            noisy_kitchen_config(),
        );
        let statuses: Vec<String> = run
            .engine
            .reports()
            .iter()
            .filter(|it| it.bound == "(mindis grp)")
            .map(|it| format!("{} {}", it.new_value, it.status))
            .collect();
        statuses.join(", ")
    };
    // Read 1.2 cm below the refined 16.7: within the 2 cm margin.
    assert_eq!(status_of_mindis(15.5), "16.7 temporary, 16.7 confirmed");
    // Read 2.7 cm below it: beyond the margin, the refinement was wrong.
    assert_eq!(status_of_mindis(14.0), "16.7 temporary, 16.7 rejected");
}

/// Rule "line support", on its own: the distance is planned at 18 cm and
/// scatters by a few millimetres only, so the hull edge that excludes the
/// failure is steep (5.5 deg/cm); the distance's 2 cm margin, seen through
/// that slope, would move the line by some 11 degrees, past most of the
/// successes. The line is not learned.
#[test]
fn a_line_whose_margin_band_holds_most_successes_is_not_learned() {
    let domain = corpus("domain.pddl");
    let problem = corpus("faults/angle.pddl");
    let grip = grip_line;
    let successes = [
        (17.75, -14.0),
        (18.3, -11.0),
        (18.0, -9.0),
        (17.8, -6.0),
        (18.2, -3.0),
        (17.9, -1.0),
        (18.0, -5.0),
        (17.9, -10.0),
    ];
    let mut lines: Vec<String> = successes
        .iter()
        .map(|(d, a)| grip(*d, *a, "succeeded"))
        .collect();
    lines.push(grip(18.25, -13.0, "failed"));
    let jsonl = lines.join("\n") + "\n";
    let config = Config {
        detector: DetectorKind::Collective,
        learner: LearnerKind::Paper,
        ..Config::default()
    };
    let run_with = |config: Config| run(&domain, &problem, &jsonl, config);
    // Without a margin the line is learned: the failure is a pair anomaly.
    let plain = run_with(config.clone());
    assert!(
        plain
            .engine
            .changes()
            .iter()
            .any(|it| matches!(it, Change::Precondition(_))),
        "{:#?}",
        plain.events
    );
    let noisy = run_with(noisy_kitchen_config());
    assert!(
        !noisy
            .engine
            .changes()
            .iter()
            .any(|it| matches!(it, Change::Precondition(_))),
        "{:?}",
        noisy.engine.changes()
    );
    assert!(noisy.events.iter().any(|it| {
        matches!(it, adkra::Event::NotRefined { reason, .. }
            if reason.contains("excludes most of the successes"))
    }));
}

/// Rule "execution margin" for a failure that is no anomaly: with noise,
/// the successes' readings reach past the failures' near a bound (noisy
/// seed 23: a success read at 23.6 cm, failures at 22.2 and 23.3 under
/// `maxdis` 22.1), so a failure read just past a bound is inside the
/// successes' range. It was planned inside the bound all the same, and the
/// bound moves to the reading minus the margin.
#[test]
fn a_failure_read_just_past_a_bound_moves_it_even_among_successes() {
    let domain = corpus("domain.pddl");
    let problem = corpus("faults/distance.pddl");
    let grip = |distance: f64, outcome: &str| grip_line(distance, -2.0, outcome);
    let mut lines: Vec<String> = [16.0, 17.5, 19.0, 20.5, 22.0, 23.6]
        .iter()
        .map(|it| grip(*it, "succeeded"))
        .collect();
    lines.push(grip(24.6, "failed"));
    lines.push(grip(18.0, "succeeded"));
    lines.push(grip(22.2, "failed"));
    let jsonl = lines.join("\n") + "\n";
    let run = run(&domain, &problem, &jsonl, noisy_kitchen_config());
    let maxdis: Vec<String> = run
        .engine
        .reports()
        .iter()
        .filter(|it| it.bound == "(maxdis grp)")
        .map(|it| format!("{} {}", it.new_value, it.status))
        .collect();
    // 24.6 is the outlier: one eta below it, less the margin. 22.2 lies
    // inside the successes' range, 0.6 past the bound.
    assert_eq!(
        maxdis,
        ["21.6 temporary", "21.6 confirmed", "20.2 temporary"],
        "{:#?}",
        run.events
    );
    // The refinement blames the distance, so Table 1 counts it as found.
    let found = adkra::metrics::found_per_failure(&run.events, adkra::metrics::Found::Detected);
    let last = found.last().map(|(_, attributes)| attributes.clone());
    assert_eq!(
        last,
        Some(["(dist_to ?waypoint1 ?waypoint2)".to_owned()].into()),
        "{found:?}"
    );
}

/// The estimate learner on the four fault fixtures (exact readings): it
/// refines each faulty bound between the last success and the first
/// failure (its fit is the version space's midpoint there) and reports the
/// fit's interval, which holds the learned boundary.
#[test]
fn the_estimate_learner_refines_every_fault_and_reports_its_interval() {
    let domain = corpus("domain.pddl");
    for (fault, detector, name, range) in [
        ("distance", DetectorKind::Paper, "(maxdis grp)", 22.0..=23.0),
        (
            "angle",
            DetectorKind::Paper,
            "(minhwangle nao)",
            -25.0..=-24.0,
        ),
        ("group", DetectorKind::Paper, "(maxdis grp)", 22.0..=23.0),
    ] {
        let config = Config {
            detector,
            learner: LearnerKind::Estimate,
            ..Config::default()
        };
        let run = run(
            &domain,
            &corpus(&format!("faults/{fault}.pddl")),
            &data(&format!("{fault}.jsonl")),
            config,
        );
        let value = bound(&run.engine.changes(), name).unwrap();
        assert!(range.contains(&value), "{fault}: {name} = {value}");
        let fitted = run
            .engine
            .reports()
            .iter()
            .rev()
            .filter(|it| it.bound == name)
            .find_map(|it| it.estimate.as_deref())
            .unwrap_or_else(|| panic!("{fault}: no fit reported for {name}"));
        assert!(
            fitted.interval.0 <= fitted.value && fitted.value <= fitted.interval.1,
            "{fault}: {fitted:?}"
        );
        // The fit is stored with its refinement (schema 5).
        let history = run.store.history().unwrap();
        assert!(
            history.refinements.iter().any(|it| it.spec.fit.is_some()),
            "{fault}: no stored fit"
        );
    }
}

/// The estimate learner on the noisy seed-17 angle replay, told the NAO's
/// noise: it keeps 18 cm at -10 deg (a grip that succeeded) admitted, as the
/// paper learner with its margins does, and its bounds stay within the
/// input's.
#[test]
fn the_estimate_learner_on_the_noisy_angle_replay_refuses_no_success() {
    let domain = corpus("domain.pddl");
    let problem = corpus("faults/angle.pddl");
    let jsonl = data("angle-noisy-seed17.jsonl");
    let mut config = noisy_kitchen_config();
    config.learner = LearnerKind::Estimate;
    config.sensor_noise.insert("dist_to".into(), 1.0);
    config.sensor_noise.insert("hwangle".into(), 0.2);
    let run = run(&domain, &problem, &jsonl, config);
    let bounds = run.engine.kb_bounds();
    let bound = |name: &str| bounds.get(name).copied();
    let slope = bound("(grip_hwangle_c1 nao)").unwrap_or(0.0);
    let line_at_18 =
        bound("(grip_hwangle_c0 nao)").map_or(f64::NEG_INFINITY, |c0| c0 + slope * 18.0);
    let lower = bound("(minhwangle nao)").unwrap_or(-29.0).max(line_at_18);
    assert!(lower < -10.0, "18 cm at -10 deg is refused: {bounds:?}");
    assert!(
        bound("(minhwangle nao)").unwrap_or(-29.0) >= -29.0,
        "{bounds:?}"
    );
    assert!(bound("(maxdis grp)").unwrap_or(23.0) > 18.0, "{bounds:?}");
}

/// A noisy distance fault: grips planned from 16 to 26.5 cm, placed with
/// `goto`'s error (0.8 cm sd) and read with the sensor's (0.25 cm sd); a
/// grip succeeds when the robot really is within 23 cm.
fn noisy_distance_experience() -> String {
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut normal = move || {
        // Irwin-Hall with 12 uniforms: close enough to a normal here.
        (0..12)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64
            })
            .sum::<f64>()
            - 6.0
    };
    (0..120)
        .map(|idx| {
            let planned = 16.0 + (idx as f64 * 7.31) % 10.5;
            let actual = planned + 0.8 * normal();
            let reading = actual + 0.25 * normal();
            let outcome = if actual <= 23.0 {
                "succeeded"
            } else {
                "failed"
            };
            grip_line((reading * 100.0).round() / 100.0, -2.0, outcome)
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The estimate learner's preferred knowledge draws a fitted bound in
/// from the safe one (room for the execution noise), and a probe's
/// knowledge moves it out; neither is the bound in force.
#[test]
fn preferred_knowledge_lies_inside_the_safe_bound_and_probes_outside() {
    let mut config = noisy_kitchen_config();
    config.learner = LearnerKind::Estimate;
    config.sensor_noise.insert("dist_to".into(), 0.5);
    config.sensor_noise.insert("hwangle".into(), 0.2);
    let run = run(
        &corpus("domain.pddl"),
        &corpus("faults/distance.pddl"),
        &noisy_distance_experience(),
        config,
    );
    let maxdis = |problem: &pddl_parse::Problem| {
        problem
            .init
            .iter()
            .find_map(|element| match &element.kind {
                pddl_parse::ast::InitKind::Assign(term, expr) if term.function.is("maxdis") => {
                    match &expr.kind {
                        pddl_parse::ast::NumExprKind::Number(number) => Some(number.value),
                        _ => None,
                    }
                }
                _ => None,
            })
            .unwrap()
    };
    let safe = run.engine.kb_bounds()["(maxdis grp)"];
    assert!((21.0..23.0).contains(&safe), "safe bound {safe}");
    let (_, preferred) = run
        .engine
        .preferred_knowledge(adkra::PREFERRED_RISK)
        .unwrap();
    let (_, probe) = run.engine.probe_knowledge(0.3).unwrap();
    let (preferred, probe) = (maxdis(&preferred), maxdis(&probe));
    assert!(
        preferred < safe - 0.2 && probe > safe,
        "preferred {preferred}, safe {safe}, probe {probe}"
    );
    // A risk the safe bound already meets moves nothing inward.
    assert!(run.engine.preferred_knowledge(0.45).is_none());
}

/// With exact readings a plan at the bound has no noise to fail on: no
/// preferred knowledge, so the learning is as without it (the noise-free
/// experiment's distance seed 25 refused a feasible task when it was
/// drawn in by the boundary's interval alone).
#[test]
fn exact_readings_have_no_preferred_knowledge() {
    let config = Config {
        learner: LearnerKind::Estimate,
        ..Config::default()
    };
    let run = run(
        &corpus("domain.pddl"),
        &corpus("faults/distance.pddl"),
        &data("distance.jsonl"),
        config,
    );
    assert!(run.engine.kb_bounds()["(maxdis grp)"] < 27.0);
    assert!(run
        .engine
        .preferred_knowledge(adkra::PREFERRED_RISK)
        .is_none());
}

/// A noisy experiment's `jsonl` (of the kitchen `fault`) replayed with the
/// estimate learner, its first 100 grips as the robot's history and the
/// rest learned from: what each failure learned from was found on.
fn found_after_history(
    fault: &str,
    jsonl: &str,
) -> Vec<(Option<i64>, std::collections::BTreeSet<String>)> {
    let (domain, problem) = crate::parse(
        &corpus("domain.pddl"),
        &corpus(&format!("faults/{fault}.pddl")),
    );
    let mut config = noisy_kitchen_config();
    config.learner = LearnerKind::Estimate;
    config.sensor_noise.insert("dist_to".into(), 1.0);
    config.sensor_noise.insert("hwangle".into(), 0.2);
    let mut store = adkra::store::ExperienceStore::open_in_memory().unwrap();
    store.import_jsonl(jsonl.as_bytes()).unwrap();
    let executions = store
        .executions(&adkra::store::ExecutionFilter::default())
        .unwrap();
    let (mut engine, start) =
        adkra::Adkra::over_store(domain, problem, config, store.snapshot().unwrap()).unwrap();
    store.commit(&start).unwrap();
    let (history, learned) = executions.split_at(100);
    for execution in history {
        engine.record(execution).unwrap();
    }
    let mut events = Vec::new();
    for execution in learned {
        let step = engine.observe(execution).unwrap();
        store.commit(&step.ops).unwrap();
        events.extend(step.events);
    }
    adkra::metrics::found_per_failure(&events, adkra::metrics::Found::Detected)
}

/// What the failed grip `execution` (its line in the replayed `file`) was
/// found on ([`found_after_history`]).
fn found_on(fault: &str, file: &str, execution: i64) -> std::collections::BTreeSet<String> {
    let found = found_after_history(fault, &data(file));
    found
        .iter()
        .find(|(id, _)| *id == Some(execution))
        .unwrap_or_else(|| panic!("grip {execution} is no failure learned from: {found:?}"))
        .1
        .clone()
}

/// The pair a learned limit of the kitchen's grip blames.
fn the_pair() -> std::collections::BTreeSet<String> {
    [
        "(dist_to ?waypoint1 ?waypoint2)".to_owned(),
        "(hwangle ?r)".to_owned(),
    ]
    .into()
}

/// Seed 11: the last failure, a grip read at 19.4 cm and -11.8 deg, failed
/// 2.5 deg inside the learned limit's end piece, which the few readings
/// there had left flat where the arm's reach rises. The detection sees no
/// anomaly, but fitted again with that failure the limit accounts for it,
/// so the failure is found on the pair.
#[test]
fn a_failure_the_refitted_limit_accounts_for_is_found_on_the_pair() {
    let found = found_after_history("angle", &data("angle-noisy-seed11.jsonl"));
    let (_, last) = found.last().expect("failures");
    assert_eq!(*last, the_pair(), "{found:?}");
}

/// Seed 40: the last failure, a grip read at 17.4 cm and -15.2 deg, lies
/// inside the learned limit by more than the execution noise across it but
/// within the limit's own uncertainty there, which planning weighs its
/// risk with: the limit accounts for it.
#[test]
fn a_failure_within_the_limits_uncertainty_is_found_on_the_pair() {
    let found = found_after_history("angle", &data("angle-noisy-seed40.jsonl"));
    let (_, last) = found.last().expect("failures");
    assert_eq!(*last, the_pair(), "{found:?}");
}

/// Seed 15: the grip read at 19.4 cm and -11.1 deg (the history's 111th)
/// failed 5 deg inside the learned `minhwangle` before the pair had a
/// limit; the arm's reach rises there. No detector calls it an anomaly,
/// and as a point it is far beyond the bound's spread: the limit of the
/// angle against the distance, fitted with it, accounts for it, so it is
/// written and the failure is found on the pair.
#[test]
fn a_failure_inside_a_learned_bound_is_found_on_the_limit_it_fits() {
    assert_eq!(
        found_on("angle", "angle-noisy-seed15.jsonl", 111),
        the_pair()
    );
}

/// Collective seed 34: the first grip learned from, read at 21.0 cm and
/// -6.9 deg, failed where the arm's reach has risen with the distance.
/// With it the estimate moves `minhwangle` from the input's -25 to -16,
/// and the failure still lies 9 deg inside: the bound as this failure
/// left it does not account for it, so the limit is fitted, and the
/// failure is found on the pair.
#[test]
fn a_failure_inside_the_bound_it_moved_is_found_on_the_limit_it_fits() {
    assert_eq!(
        found_on("collective", "collective-noisy-seed34.jsonl", 101),
        the_pair()
    );
}
