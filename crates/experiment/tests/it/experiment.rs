//! The paper's procedure, small: the repeat pass improves on the pass
//! without ADKRA, and report.json has the issue's shape.

use crate::support::run_kitchen_collective;
use experiment::report::{kitchen_targets, report_json};
use experiment::{KitchenConfig, KitchenRobot, KitchenScenario, ScenarioResult};

use serde_json::Value;

fn run(scenario: KitchenScenario, robot: KitchenRobot, episodes: usize) -> ScenarioResult {
    let config = KitchenConfig {
        episodes,
        seed: 7,
        robot,
        ..KitchenConfig::default()
    };
    let mut n_episodes = 0;
    let result = run_kitchen_collective(scenario, &config, &mut |_, _| n_episodes += 1);
    assert_eq!(n_episodes, 3 * episodes);
    result
}

#[test]
fn on_the_simulator_the_repeat_pass_fails_less_than_the_faulty_kb() {
    let result = run(KitchenScenario::Distance, KitchenRobot::Sim, 30);
    assert_eq!(result.without.failed.len(), 30);
    assert!(result.without.failures > 0);
    assert!(
        result.repeat.failures < result.without.failures,
        "without {} repeat {}",
        result.without.failures,
        result.repeat.failures
    );
    // Every learning-pass failure is one Table 1 observation.
    assert_eq!(result.detection().obs as usize, result.learning.failures);
    let refined = pddl_parse::print_problem(result.refined_problem.as_ref().unwrap());
    assert!(!refined.contains("(= (maxdis grp) 27)"), "{refined}");
}

#[test]
fn on_the_true_model_the_repeat_pass_fails_less_than_the_faulty_kb() {
    let result = run(KitchenScenario::Distance, KitchenRobot::TrueModel, 30);
    assert!(result.without.failures > 0);
    let refined = pddl_parse::print_problem(result.refined_problem.as_ref().unwrap());
    // Noise-free, the refined KB fails no more. (It used to fail 5 of 30
    // with seed 7: the learning pass started with an empty TD, a success
    // past a refined bound reset it to 27, and a step of eta from a failure
    // closer than eta to the last success was rejected, so maxdis stayed
    // above 23. Now the pass without ADKRA provides the TD and the step
    // stops halfway to the nearest success.)
    assert_eq!(
        result.repeat.failures, 0,
        "without {} repeat {}: {refined}",
        result.without.failures, result.repeat.failures
    );
    // The paper learner puts the bound one learning-rate step (0.1) below
    // the failure it learns from; with strict comparisons exact, the
    // failures are at or beyond the true reach of 23 cm.
    let maxdis: f64 = refined
        .split("(= (maxdis grp) ")
        .nth(1)
        .and_then(|rest| rest.split(')').next())
        .and_then(|value| value.parse().ok())
        .unwrap_or_else(|| panic!("no maxdis in {refined}"));
    assert!(
        (22.9 - 1e-9..=23.0 + 1e-9).contains(&maxdis),
        "maxdis {maxdis}: {refined}"
    );
}

/// Each value replaced by its JSON type, so the snapshot pins the schema,
/// not ADKRA's numbers.
fn schema(value: &Value) -> Value {
    match value {
        Value::Object(map) => map
            .iter()
            .map(|(key, value)| (key.clone(), schema(value)))
            .collect::<serde_json::Map<_, _>>()
            .into(),
        Value::Array(items) => items.iter().take(1).map(schema).collect::<Vec<_>>().into(),
        Value::Number(_) => "number".into(),
        Value::String(_) => "string".into(),
        Value::Bool(_) => "bool".into(),
        Value::Null => "null".into(),
    }
}

#[test]
fn report_json_has_the_issues_keys() {
    let results = vec![run(KitchenScenario::Angle, KitchenRobot::Sim, 10)];
    let targets = kitchen_targets(&results, false);
    let report = report_json(&results, &targets, serde_json::json!({"seed": 7}));
    let scenario = &report["scenarios"][0];
    assert_eq!(scenario["name"], "angle");
    assert_eq!(scenario["episodes"], 10);
    // Rates are fractions or null (no observation to divide by).
    for rate in ["precision", "accuracy", "fnr", "tpr"] {
        assert!(
            scenario[rate].is_null() || (0.0..=1.0).contains(&scenario[rate].as_f64().unwrap()),
            "{rate}: {}",
            scenario[rate]
        );
    }
    // With one scenario of four the run cannot tell whether a target is met.
    assert!(report["targets"]
        .as_array()
        .unwrap()
        .iter()
        .all(|it| it["met"].is_null()));
    insta::assert_snapshot!(serde_json::to_string_pretty(&schema(&report)).unwrap());
}

#[test]
fn targets_have_a_verdict_only_when_all_four_scenarios_ran() {
    let all: Vec<_> = [
        KitchenScenario::Distance,
        KitchenScenario::Angle,
        KitchenScenario::Collective,
        KitchenScenario::Group,
    ]
    .into_iter()
    .map(|scenario| run(scenario, KitchenRobot::Sim, 10))
    .collect();
    let targets = kitchen_targets(&all, false);
    assert_eq!(targets.len(), 3, "repeat, precision, TPR");
    for target in &targets {
        let met = target.met.expect("four scenarios give a verdict");
        assert!(
            target.name.ends_with("in all four scenarios"),
            "{}",
            target.name
        );
        // The verdict is the conjunction of the numbers in the detail.
        if target.name.contains("repeat-pass") {
            assert_eq!(met, all.iter().all(|it| it.repeat.failures == 0));
        }
    }
    let one = kitchen_targets(&all[..1], false);
    assert!(one
        .iter()
        .all(|it| it.met.is_none() && it.name.contains("1 of 4")));
}

/// The repeat bar is a rate: 14 failures in 1,000 tasks are 1.4 per 100,
/// under the noisy bar of 3, and 4 in 100 are over it.
#[test]
fn the_repeat_target_is_failures_per_hundred_tasks() {
    let scenario = |episodes: usize, failures: usize| {
        let mut result = ScenarioResult::new("toy", episodes);
        result.repeat.failures = failures;
        result
    };
    let verdict = |results: Vec<ScenarioResult>| {
        kitchen_targets(&results, true)
            .into_iter()
            .find(|it| it.name.contains("repeat-pass"))
            .and_then(|it| it.met)
    };
    let long = || (0..4).map(|_| scenario(1000, 14)).collect::<Vec<_>>();
    assert_eq!(verdict(long()), Some(true));
    let mut over = long();
    over[3] = scenario(100, 4);
    assert_eq!(verdict(over), Some(false));
    let mut at_the_bar = long();
    at_the_bar[0] = scenario(100, 3);
    assert_eq!(verdict(at_the_bar), Some(true));
}

/// Over-caution counts the repeat pass's refusals of episodes the true
/// robot can do, and only those: a refusal of an impossible episode is
/// right, and an undecided truth is neither.
#[test]
fn over_caution_counts_refusals_of_feasible_episodes_only() {
    use nao_exec::exec::{TaskOutcome, TaskReport};
    let mut result = ScenarioResult::new("toy", 4);
    for outcome in [
        TaskOutcome::Unsolvable,
        TaskOutcome::Unsolvable,
        TaskOutcome::Achieved,
        TaskOutcome::Unsolvable,
    ] {
        result.repeat.add(&TaskReport {
            outcome,
            records: Vec::new(),
            plans: Vec::new(),
            reapproaches: 0,
        });
    }
    result.set_truth(&[Some(true), Some(false), Some(true), None]);
    assert_eq!(result.truly_feasible, Some(2));
    assert_eq!(result.truly_unsolvable, Some(1));
    assert_eq!(result.truth_undecided, Some(1));
    assert_eq!(result.over_cautious, Some(1));
    assert_eq!(result.over_caution(), Some(0.5));
    assert_eq!(result.to_json()["over_caution"], 0.5);
}

/// A long run's over-caution where learning has settled: the learning
/// pass's last 100 episodes, refusals of feasible ones only.
#[test]
fn the_learning_tail_counts_the_last_hundred_episodes() {
    use nao_exec::exec::{TaskOutcome, TaskReport};
    let mut result = ScenarioResult::new("toy", 150);
    // The first 50 refuse everything, then every third is refused.
    for idx in 0..150 {
        let outcome = if idx < 50 || idx % 3 == 0 {
            TaskOutcome::Unsolvable
        } else {
            TaskOutcome::Achieved
        };
        result.learning.add(&TaskReport {
            outcome,
            records: Vec::new(),
            plans: Vec::new(),
            reapproaches: 0,
        });
        result.repeat.add(&TaskReport {
            outcome: TaskOutcome::Achieved,
            records: Vec::new(),
            plans: Vec::new(),
            reapproaches: 0,
        });
    }
    // Every even episode is feasible, the odd ones impossible.
    let truth: Vec<Option<bool>> = (0..150).map(|idx| Some(idx % 2 == 0)).collect();
    result.set_truth(&truth);
    // Episodes 50..150: 50 even ones, of which those divisible by 6 (from
    // 54 to 144: 16) are refused.
    assert_eq!(result.learning_tail, Some((50, 16)));
    let json = result.to_json();
    assert_eq!(json["learning_tail"]["truly_feasible"], 50);
    assert_eq!(json["learning_tail"]["over_cautious"], 16);
    assert_eq!(json["learning_tail"]["episodes"], 100);
}

/// Figure 18 plots failures per 10 tasks, each point at its block's last
/// task; a short last block keeps its own length.
#[test]
fn figure_points_are_failures_per_block_of_ten() {
    use experiment::report::failure_curves;
    let mut result = ScenarioResult::new("toy", 23);
    result.without.failed = (0..23).map(|it| it % 4 == 0).collect();
    let curves = failure_curves(&result);
    assert_eq!(curves[0].0, "without ADKRA");
    assert_eq!(curves[0].1, vec![(10.0, 3.0), (20.0, 2.0), (23.0, 1.0)]);
    assert!(
        curves[2].1.is_empty(),
        "a pass that never ran has no points"
    );
}

/// The summary names the walks repeated on the reading at arrival, per
/// pass, and says nothing of them when there were none.
#[test]
fn the_summary_counts_repeated_walks_only_when_there_were_some() {
    use experiment::report::summary_table;
    use nao_exec::exec::{TaskOutcome, TaskReport};
    let report = |reapproaches| TaskReport {
        outcome: TaskOutcome::Achieved,
        records: Vec::new(),
        plans: Vec::new(),
        reapproaches,
    };
    let mut result = ScenarioResult::new("toy", 2);
    for walks in [0, 0] {
        result.learning.add(&report(walks));
    }
    assert!(!summary_table(&[result.clone()], &[]).contains("walks repeated"));
    result.learning.add(&report(2));
    result.repeat.add(&report(1));
    let text = summary_table(&[result], &[]);
    assert!(
        text.contains("(without/learning/repeat): toy 0/2/1"),
        "{text}"
    );
}

/// Once a learned limit of the angle holds, the angle's lower bound
/// decides nothing the limit does not and may be given back to the
/// input's value: its curve stops there (the limit's goes on), while the
/// distance's bound and the angle's upper one are drawn throughout.
#[test]
fn the_angles_bound_is_drawn_until_a_limit_of_the_angle_holds() {
    use experiment::kitchen::{parse_domain_text, parse_problem_text};
    let domain = std::sync::Arc::new(
        parse_domain_text(include_str!("../../../../corpus/nao-kitchen/domain.pddl")).unwrap(),
    );
    let problem = |limit: bool| {
        let piece = if limit {
            "(= (grip_hwangle_p1_c0 nao) -40)"
        } else {
            ""
        };
        parse_problem_text(&format!(
            "(define (problem p) (:domain NAO) (:objects nao - robot) \
             (:init (= (minhwangle nao) -20) {piece}) (:goal (and)))"
        ))
        .unwrap()
    };
    let mut result = ScenarioResult::new("toy", 4);
    result.true_bounds = [
        ("(minhwangle nao)".to_owned(), -15.0),
        ("(maxdis grp)".to_owned(), 23.0),
        ("(maxhwangle nao)".to_owned(), 0.0),
    ]
    .into();
    for (minhwangle, maxdis, maxhwangle, limit) in [
        (-29.0, 25.0, 2.0, false),
        (-16.0, 24.0, 1.0, false),
        (-29.0, 23.5, 1.0, true),
        (-29.0, 23.2, 0.5, true),
    ] {
        result.bound_trajectory.push(
            [
                ("(minhwangle nao)".to_owned(), minhwangle),
                ("(maxdis grp)".to_owned(), maxdis),
                ("(maxhwangle nao)".to_owned(), maxhwangle),
            ]
            .into(),
        );
        result
            .knowledge_trajectory
            .push((std::sync::Arc::clone(&domain), problem(limit)));
    }
    let curves: std::collections::BTreeMap<String, Vec<(f64, f64)>> =
        result.bound_error_curves().into_iter().collect();
    assert_eq!(
        curves["(minhwangle nao) until a limit holds"],
        vec![(1.0, 14.0), (2.0, 1.0)]
    );
    assert_eq!(curves["(maxdis grp)"].len(), 4);
    // The limit is the angle's least value: its greatest is still the
    // bound's to say.
    assert_eq!(curves["(maxhwangle nao)"].len(), 4);
}
