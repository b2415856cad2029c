//! Re-applies a plan on a ground [`Task`]: a cheap self-check for the
//! planner's own plans. (The lifted validator in `validate` is the
//! independent check; this one shares the task with the search, so it only
//! catches search bugs, not grounding bugs. Operators grounding dropped as
//! effect-free cannot be replayed.)

use crate::plan::Plan;
use crate::search::plan_cost;
use crate::state::{apply, is_applicable, is_goal, ApplyScratch, State};
use crate::task::{OpId, Task};

/// Why a plan does not replay.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReplayError {
    /// No ground operator with this name and arguments is applicable.
    #[error("step {step}: no applicable ground action `{action}`")]
    NotApplicable {
        /// 0-based step index.
        step: usize,
        /// `(name args)`.
        action: String,
    },
    /// All steps applied but the goal does not hold.
    #[error("the goal does not hold after the plan")]
    GoalNotReached,
}

/// Applies `plan` from the initial state; returns the operators used and
/// the plan's cost under the task's cost model.
pub fn replay(task: &Task, plan: &Plan) -> Result<(Vec<OpId>, f64), ReplayError> {
    let mut state = State::initial(task);
    let mut next = state.clone();
    let mut scratch = ApplyScratch::default();
    let mut used = Vec::new();
    for (step, plan_step) in plan.steps.iter().enumerate() {
        let found =
            task.ops.iter().enumerate().find(|(_, op)| {
                task.action_names[op.action as usize].eq_ignore_ascii_case(&plan_step.action)
                    && op.args.len() == plan_step.args.len()
                    && op.args.iter().zip(&plan_step.args).all(|(&arg, name)| {
                        task.object_names[arg as usize].eq_ignore_ascii_case(name)
                    })
                    && is_applicable(task, op, &state)
                    && apply(task, op, &state, &mut next, &mut scratch)
            });
        let Some((idx, _)) = found else {
            return Err(ReplayError::NotApplicable {
                step,
                action: format!("({} {})", plan_step.action, plan_step.args.join(" ")),
            });
        };
        used.push(OpId(idx as u32));
        std::mem::swap(&mut state, &mut next);
    }
    if !is_goal(task, &state) {
        return Err(ReplayError::GoalNotReached);
    }
    let cost = plan_cost(task, &used);
    Ok((used, cost))
}
