//! The dispatch loop against a scripted backend.

use std::collections::VecDeque;

use nao_exec::exec::{
    ActionDispatch, ActionFeedback, Backend, BackendError, ExecError, Executor, ExecutorConfig,
    FeedbackStatus, Knowledge, Learning, Preferring, StaticKnowledge, TaskOutcome,
};
use pddl_parse::{Domain, Problem};
use planner::trace::{Execution, GroundAtom, Outcome};

use crate::support::{domain_at, kitchen, problem_at, set_init, Recorded};

/// Answers dispatches from a script of statuses, logging what it got.
struct Scripted {
    script: VecDeque<FeedbackStatus>,
    log: Vec<ActionDispatch>,
}

impl Backend for Scripted {
    fn dispatch(&mut self, dispatch: &ActionDispatch) -> Result<ActionFeedback, BackendError> {
        self.log.push(dispatch.clone());
        let status = self.script.pop_front().unwrap_or(FeedbackStatus::Achieved);
        Ok(ActionFeedback::new(dispatch.action_id, status))
    }
}

/// Learns maxdis 23 from the first failure, like a perfect ADKRA would.
struct FixOnFailure {
    domain: Domain,
    problem: Problem,
    seen: Vec<Execution>,
}

impl Knowledge for FixOnFailure {
    fn domain(&self) -> &Domain {
        &self.domain
    }
    fn problem(&self) -> &Problem {
        &self.problem
    }
    fn observe(&mut self, execution: &Execution) -> Result<Learning, ExecError> {
        self.seen.push(execution.clone());
        let mut learning = Learning::default();
        if execution.outcome == Outcome::Failed {
            set_init(&mut self.problem, "maxdis", &["grp"], 23.0);
            learning.changed = true;
            learning
                .blamed
                .push("(dist_to ?waypoint1 ?waypoint2)".into());
        }
        Ok(learning)
    }
}

fn scripted(statuses: &[FeedbackStatus]) -> Scripted {
    Scripted {
        script: statuses.iter().copied().collect(),
        log: Vec::new(),
    }
}

#[test]
fn dispatches_carry_parameter_names_and_ids() {
    let mut backend = scripted(&[]);
    let mut knowledge = StaticKnowledge {
        domain: domain_at("domain.pddl"),
        problem: problem_at("p01.pddl"),
    };
    let mut executor = Executor::new(&mut backend, None, ExecutorConfig::default());
    let report = executor.run_task(&mut knowledge).unwrap();
    assert_eq!(report.outcome, TaskOutcome::Achieved);
    let names: Vec<&str> = backend.log.iter().map(|it| it.name.as_str()).collect();
    assert_eq!(names, ["goto", "grip"]);
    let grip = &backend.log[1];
    assert_eq!(grip.action_id, 1);
    let keys: Vec<&str> = grip.parameters.iter().map(|it| it.key.as_str()).collect();
    assert_eq!(keys, ["r", "obj", "waypoint1", "waypoint2", "g"]);
    assert_eq!(grip.parameter("?obj"), Some("redcup"));
    assert_eq!(grip.parameter("waypoint1"), backend.log[0].parameter("to"));
}

#[test]
fn a_failure_is_recorded_learned_from_and_replanned_from_the_state_reached() {
    let mut backend = scripted(&[FeedbackStatus::Achieved, FeedbackStatus::Failed]);
    let mut problem = problem_at("p01.pddl");
    // wp2 (25 cm) and wp3 (21 cm) pass the faulty maxdis 27; only wp3
    // passes the learned 23.
    set_init(&mut problem, "dist_to", &["wp4", "wp1"], 40.0);
    set_init(&mut problem, "dist_to", &["wp3", "wp1"], 21.0);
    let mut knowledge = FixOnFailure {
        domain: domain_at("domain.pddl"),
        problem,
        seen: Vec::new(),
    };
    let mut recorded = Recorded::default();
    let config = ExecutorConfig {
        max_replans: 1,
        ..ExecutorConfig::default()
    };
    let mut executor = Executor::new(&mut backend, Some(&mut recorded), config);
    let report = executor.run_task(&mut knowledge).unwrap();
    assert_eq!(report.outcome, TaskOutcome::Achieved);
    assert_eq!(report.plans.len(), 2);
    assert_eq!(report.records[1].execution.outcome, Outcome::Failed);
    assert_eq!(report.records[1].learning.blamed.len(), 1);
    let first_stand = backend.log[0].parameter("to").unwrap().to_owned();
    // The replan starts where the first goto ended: either it grips from
    // there or it walks away from there.
    let replan_first = &backend.log[2];
    match replan_first.name.as_str() {
        "grip" => assert_eq!(
            replan_first.parameter("waypoint1"),
            Some(first_stand.as_str())
        ),
        _ => assert_eq!(replan_first.parameter("from"), Some(first_stand.as_str())),
    }
    let last = backend.log.last().unwrap();
    assert_eq!(last.name, "grip");
    assert_eq!(last.parameter("waypoint1"), Some("wp3"));
    assert_eq!(knowledge.seen.len(), backend.log.len());
    let stored = &recorded.executions;
    assert_eq!(stored.len(), backend.log.len());
    assert_eq!(stored[1].outcome, Outcome::Failed);
    assert!(report.records.iter().all(|it| it.execution.id.is_some()));
}

#[test]
fn the_replan_budget_bounds_the_attempts() {
    let always_fail = [FeedbackStatus::Failed; 10];
    let mut backend = scripted(&always_fail);
    let mut knowledge = StaticKnowledge {
        domain: domain_at("domain.pddl"),
        problem: problem_at("p01.pddl"),
    };
    let config = ExecutorConfig {
        max_replans: 2,
        ..ExecutorConfig::default()
    };
    let mut executor = Executor::new(&mut backend, None, config);
    let report = executor.run_task(&mut knowledge).unwrap();
    assert_eq!(report.outcome, TaskOutcome::GaveUp);
    assert_eq!(report.plans.len(), 3);
    assert_eq!(report.failures().count(), 3);
}

#[test]
fn unknown_outcomes_are_recorded_and_retried() {
    let mut backend = scripted(&[FeedbackStatus::Achieved, FeedbackStatus::FailedUnknown]);
    let mut knowledge = StaticKnowledge {
        domain: domain_at("domain.pddl"),
        problem: problem_at("p01.pddl"),
    };
    let mut recorded = Recorded::default();
    let mut executor = Executor::new(&mut backend, Some(&mut recorded), ExecutorConfig::default());
    let report = executor.run_task(&mut knowledge).unwrap();
    assert_eq!(report.outcome, TaskOutcome::Achieved);
    let outcomes: Vec<Outcome> = recorded.executions.iter().map(|it| it.outcome).collect();
    assert_eq!(
        outcomes,
        [
            Outcome::Succeeded,
            Outcome::FailedUnknown,
            Outcome::Succeeded
        ]
    );
}

#[test]
fn an_unsolvable_task_dispatches_nothing() {
    let mut backend = scripted(&[]);
    let mut problem = problem_at("p01.pddl");
    set_init(&mut problem, "maxdis", &["grp"], 16.0);
    let mut knowledge = StaticKnowledge {
        domain: domain_at("domain.pddl"),
        problem,
    };
    let mut executor = Executor::new(&mut backend, None, ExecutorConfig::default());
    let report = executor.run_task(&mut knowledge).unwrap();
    assert_eq!(report.outcome, TaskOutcome::Unsolvable);
    assert!(backend.log.is_empty());
}

/// The waypoint the task's `goto` went to.
fn goto_target(knowledge: &mut dyn Knowledge) -> String {
    let mut backend = scripted(&[]);
    let mut executor = Executor::new(&mut backend, None, ExecutorConfig::default());
    let report = executor.run_task(knowledge).unwrap();
    assert_eq!(report.outcome, TaskOutcome::Achieved);
    assert_eq!(report.plans.len(), 1);
    let goto = backend.log.iter().find(|it| it.name == "goto").unwrap();
    goto.parameter("to").unwrap().to_owned()
}

fn preferring(in_force: f64, preferred: f64) -> Preferring<StaticKnowledge> {
    let preferred = kitchen(preferred);
    Preferring {
        knowledge: kitchen(in_force),
        preferred: Some((preferred.domain, preferred.problem)),
    }
}

#[test]
fn the_preferred_knowledge_chooses_among_the_plans_in_force() {
    // Without a preference the planner goes to the waypoint at the edge.
    assert_eq!(goto_target(&mut kitchen(27.0)), "wp2");
    assert_eq!(goto_target(&mut preferring(27.0, 22.0)), "wp4");
}

#[test]
fn without_a_preferred_plan_the_knowledge_in_force_plans() {
    // No waypoint is within 10 cm: the task is not refused for it.
    assert_eq!(goto_target(&mut preferring(27.0, 10.0)), "wp2");
}

#[test]
fn a_preferred_plan_the_knowledge_in_force_rejects_is_not_run() {
    // Stale preferred knowledge (looser than what was learned since) plans
    // wp2, which maxdis 23 forbids.
    assert_eq!(goto_target(&mut preferring(23.0, 27.0)), "wp4");
}

/// Achieves everything; each walk reports the next distance of `arrivals`
/// as its reading of `(dist_to <to> wp1)` (none once they run out).
struct Arriving {
    arrivals: VecDeque<f64>,
    log: Vec<ActionDispatch>,
}

impl Backend for Arriving {
    fn dispatch(&mut self, dispatch: &ActionDispatch) -> Result<ActionFeedback, BackendError> {
        self.log.push(dispatch.clone());
        let mut feedback = ActionFeedback::new(dispatch.action_id, FeedbackStatus::Achieved);
        if dispatch.name == "goto" {
            if let Some(distance) = self.arrivals.pop_front() {
                let stand = dispatch.parameter("to").unwrap();
                let key = GroundAtom::checked("dist_to", &[stand, "wp1"]).unwrap();
                feedback.observed.insert(key, distance);
            }
        }
        Ok(feedback)
    }
}

/// The actions dispatched for p01 under maxdis 27 (the plan walks to wp2,
/// 25 cm) when the walks read `arrivals`, with `reapproaches` allowed; and
/// how many re-approaches the report counts.
fn dispatched_on_arrival(arrivals: &[f64], reapproaches: usize) -> (Vec<String>, usize) {
    let mut backend = Arriving {
        arrivals: arrivals.iter().copied().collect(),
        log: Vec::new(),
    };
    let config = ExecutorConfig {
        max_reapproaches: reapproaches,
        ..ExecutorConfig::default()
    };
    let mut knowledge = kitchen(27.0);
    let report = Executor::new(&mut backend, None, config)
        .run_task(&mut knowledge)
        .unwrap();
    assert_eq!(report.outcome, TaskOutcome::Achieved);
    assert_eq!(report.records.len(), backend.log.len());
    let names = backend
        .log
        .iter()
        .map(|it| format!("{} {}", it.name, it.parameter("to").unwrap_or("")))
        .collect();
    (names, report.reapproaches)
}

#[test]
fn a_walk_read_beyond_the_bound_is_walked_again_before_the_grip() {
    // 27.4 cm read on arrival: maxdis 27 forbids the grip from there.
    let (names, reapproaches) = dispatched_on_arrival(&[27.4, 25.6], 2);
    assert_eq!(names, ["goto wp2", "goto wp2", "grip "]);
    assert_eq!(reapproaches, 1);
}

#[test]
fn a_walk_read_inside_the_bound_is_not_repeated() {
    let (names, reapproaches) = dispatched_on_arrival(&[26.9], 2);
    assert_eq!(names, ["goto wp2", "grip "]);
    assert_eq!(reapproaches, 0);
}

#[test]
fn once_the_reapproaches_are_spent_the_grip_is_dispatched_all_the_same() {
    let (names, reapproaches) = dispatched_on_arrival(&[28.0, 27.5, 27.2, 25.0], 2);
    assert_eq!(names, ["goto wp2", "goto wp2", "goto wp2", "grip "]);
    assert_eq!(reapproaches, 2);
}

#[test]
fn without_reapproaches_the_reading_is_not_acted_on() {
    let (names, reapproaches) = dispatched_on_arrival(&[28.0], 0);
    assert_eq!(names, ["goto wp2", "grip "]);
    assert_eq!(reapproaches, 0);
}
