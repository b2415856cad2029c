//! The true-model backend on the kitchen truth.

use nao_exec::backend::TrueModelBackend;
use nao_exec::exec::{
    ActionDispatch, Backend, Executor, ExecutorConfig, FeedbackStatus, KeyValue, StaticKnowledge,
    TaskOutcome,
};

use crate::support::{domain_at, problem_at};

fn grip(stand: &str) -> ActionDispatch {
    let parameters = [
        ("r", "nao"),
        ("obj", "redcup"),
        ("waypoint1", stand),
        ("waypoint2", "wp1"),
        ("g", "grp"),
    ]
    .into_iter()
    .map(|(key, value)| KeyValue {
        key: key.into(),
        value: value.into(),
    })
    .collect();
    ActionDispatch {
        action_id: 7,
        plan_id: 0,
        name: "grip".into(),
        parameters,
    }
}

fn goto(to: &str) -> ActionDispatch {
    let parameters = [("r", "nao"), ("from", "wp0"), ("to", to)]
        .into_iter()
        .map(|(key, value)| KeyValue {
            key: key.into(),
            value: value.into(),
        })
        .collect();
    ActionDispatch {
        action_id: 6,
        plan_id: 0,
        name: "goto".into(),
        parameters,
    }
}

#[test]
fn a_grip_beyond_the_true_reach_fails_and_reports_the_distance() {
    let mut robot = TrueModelBackend::new(
        domain_at("faults/truth-domain.pddl"),
        problem_at("faults/distance-truth.pddl"),
    )
    .unwrap();
    assert_eq!(
        robot.dispatch(&goto("wp2")).unwrap().status,
        FeedbackStatus::Achieved
    );
    let feedback = robot.dispatch(&grip("wp2")).unwrap();
    assert_eq!(feedback.action_id, 7);
    assert_eq!(feedback.status, FeedbackStatus::Failed);
    let observed: Vec<String> = feedback
        .observed
        .iter()
        .map(|(key, value)| format!("{key}={value}"))
        .collect();
    // The left-hand sides of grip's comparisons; never the bounds.
    assert_eq!(observed, ["(dist_to wp2 wp1)=25", "(hwangle nao)=-10"]);
    let causes: Vec<String> = feedback.causes.iter().map(ToString::to_string).collect();
    assert_eq!(causes, ["(dist_to wp2 wp1)"]);
}

#[test]
fn the_collective_truth_blames_the_angle() {
    let mut robot = TrueModelBackend::new(
        domain_at("faults/truth-domain.pddl"),
        problem_at("faults/collective-truth.pddl"),
    )
    .unwrap();
    robot.dispatch(&goto("wp2")).unwrap();
    let feedback = robot.dispatch(&grip("wp2")).unwrap();
    assert_eq!(feedback.status, FeedbackStatus::Failed);
    let causes: Vec<String> = feedback.causes.iter().map(ToString::to_string).collect();
    assert_eq!(causes, ["(hwangle nao)"]);
}

#[test]
fn the_faulty_plan_fails_on_the_truth_and_the_true_plan_succeeds() {
    let mut faulty = TrueModelBackend::new(
        domain_at("faults/truth-domain.pddl"),
        problem_at("faults/distance-truth.pddl"),
    )
    .unwrap();
    let mut knowledge = StaticKnowledge {
        domain: domain_at("domain.pddl"),
        problem: problem_at("faults/distance.pddl"),
    };
    let config = ExecutorConfig {
        max_replans: 0,
        ..ExecutorConfig::default()
    };
    let report = Executor::new(&mut faulty, None, config.clone())
        .run_task(&mut knowledge)
        .unwrap();
    assert_eq!(report.outcome, TaskOutcome::GaveUp);
    assert_eq!(report.failures().count(), 1);

    // p01's world under the true bounds (maxdis 23): wp4 at 20 cm works.
    let mut truth_problem = problem_at("p01.pddl");
    crate::support::set_init(&mut truth_problem, "maxdis", &["grp"], 23.0);
    let mut robot = TrueModelBackend::new(domain_at("domain.pddl"), truth_problem.clone()).unwrap();
    let mut knowledge = StaticKnowledge {
        domain: domain_at("domain.pddl"),
        problem: truth_problem,
    };
    let report = Executor::new(&mut robot, None, config)
        .run_task(&mut knowledge)
        .unwrap();
    assert_eq!(report.outcome, TaskOutcome::Achieved);
    assert!(robot.state().holds_atom("carry", &["nao", "redcup", "grp"]));
}
