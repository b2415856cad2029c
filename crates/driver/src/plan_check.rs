//! The plan a search found, judged by the independent validator under the
//! same semantics before any front end hands it out: a plan our own
//! `validate` would reject is a planner bug, reported as one instead of
//! given to a robot.

use std::time::Duration;

/// The validator's word on a plan found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PlanCheck {
    /// Valid; the note says when it relied on VAL's reading of an update of
    /// an unset fluent.
    Valid { note: Option<String> },
    /// The validator cannot judge this plan (a construct it does not
    /// evaluate, a task it refuses): `the validator cannot check this plan:
    /// ...`. The plan goes out with this warning.
    CannotJudge(String),
    /// Not judged within the budget.
    OutOfTime,
    /// The validator's thread died (a panic): nothing was judged.
    ValidatorFailed,
    /// Rejected: the report (first failing step and condition).
    Rejected(String),
}

/// Judges `plan` within `budget`. The validator evaluates the lifted task
/// (heavy derived predicates take it seconds where the search took
/// milliseconds), so it runs on its own thread and is abandoned, not
/// waited for, when the budget runs out.
pub fn check_plan(
    domain: &pddl_parse::Domain,
    problem: &pddl_parse::Problem,
    plan: &planner::Plan,
    epsilon: f64,
    budget: Option<Duration>,
) -> PlanCheck {
    use planner::validate::{Outcome, StepFailure, World};
    use std::sync::mpsc::RecvTimeoutError;
    let (domain, problem, plan) = (domain.clone(), problem.clone(), plan.clone());
    let (sender, receiver) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let report = World::new(&domain, &problem)
            .with_epsilon(epsilon)
            .validate(&plan);
        let _ = sender.send(report);
    });
    let report = match budget {
        Some(budget) => receiver.recv_timeout(budget),
        None => receiver.recv().map_err(|_| RecvTimeoutError::Disconnected),
    };
    let report = match report {
        Ok(report) => report,
        Err(RecvTimeoutError::Timeout) => return PlanCheck::OutOfTime,
        Err(RecvTimeoutError::Disconnected) => return PlanCheck::ValidatorFailed,
    };
    match report.outcome() {
        Outcome::Valid { .. } => PlanCheck::Valid {
            note: report.lenient_note(),
        },
        Outcome::BadTask(error) => {
            PlanCheck::CannotJudge(format!("the validator cannot check this plan: {error}"))
        }
        Outcome::StepFailed {
            failure: StepFailure::Unsupported { construct },
            ..
        } => PlanCheck::CannotJudge(format!(
            "the validator cannot check this plan: it does not evaluate {construct}"
        )),
        _ => PlanCheck::Rejected(report.to_string()),
    }
}
