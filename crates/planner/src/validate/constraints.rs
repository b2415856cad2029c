//! PDDL 3 state-trajectory constraints (`:constraints` of the domain and of
//! the problem, all of which apply) over a sequential plan.
//!
//! The trajectory is S0 (the initial state, derived predicates closed),
//! S1 ... Sn (the state after each step, in execution order). φ and ψ are
//! ordinary conditions, three-valued as everywhere in the validator (see
//! `eval`): unknown counts as false.
//!
//! - `(always φ)`: φ holds in every Si;
//! - `(sometime φ)`: φ holds in some Si;
//! - `(at end φ)`: φ holds in Sn;
//! - `(at-most-once φ)`: the states where φ holds form one contiguous run,
//!   possibly empty: never φ in Si, not in Sj, φ again in Sk with i < j < k;
//! - `(sometime-after φ ψ)`: whenever φ holds in Si, ψ holds in some Sj with
//!   j >= i (the same state counts);
//! - `(sometime-before φ ψ)`: whenever φ holds in Si, ψ holds in some Sj with
//!   j < i (strictly earlier: the same state does not count);
//! - `(and C ...)` needs every C, `(forall (?x - t) C)` needs C for every
//!   object of type t.
//!
//! A condition that cannot be evaluated in some state (a division by zero)
//! makes its constraint fail there, as it makes a goal fail. Anything else
//! at the constraint level is refused, so that the validator says it cannot
//! validate rather than give a verdict it has not checked: the temporal
//! operators `within`, `always-within`, `hold-during` and `hold-after`
//! (sequential plans have no time to measure them by), `preference` (a
//! soft constraint belongs to the metric, which cannot read `is-violated`
//! either), a bare condition, and a modal operator nested inside φ.

use std::fmt;

use pddl_parse::ast::{Gd, GdKind, ModalOp};

use super::eval::{self, EvalError};
use super::explain;
use super::print;
use super::state::State;
use super::world::{Bindings, World};

/// A state of the trajectory, as messages name it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrajectoryState {
    /// S0, the initial state.
    Initial,
    /// The state right after a step: the step's 0-based index in
    /// [`crate::plan::Plan::steps`], i.e. as written.
    AfterStep(usize),
}

impl fmt::Display for TrajectoryState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrajectoryState::Initial => write!(f, "the initial state"),
            TrajectoryState::AfterStep(step_idx) => {
                write!(f, "the state after step {}", step_idx + 1)
            }
        }
    }
}

/// One ground state-trajectory constraint the plan violates, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct FailedConstraint {
    /// The constraint in PDDL, `forall` variables replaced by their
    /// objects, e.g. `(always (safe wp1))`.
    pub constraint: String,
    /// The state that shows the violation; `None` when no single state
    /// does (a `sometime` whose condition never holds, or the count of a
    /// `forall`'s further failing instances).
    pub state: Option<TrajectoryState>,
    /// Why, e.g. `` `(safe wp1)`: is false ``.
    pub reason: String,
}

impl fmt::Display for FailedConstraint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.state {
            Some(state) => write!(
                f,
                "constraint `{}` fails in {state}: {}",
                self.constraint, self.reason
            ),
            None => write!(f, "constraint `{}`: {}", self.constraint, self.reason),
        }
    }
}

/// The states a plan passes through.
pub(crate) struct Trajectory<'s> {
    /// S0 ... Sn (never empty).
    pub(crate) states: &'s [State],
    /// The written index of the step leading from S(i) to S(i+1).
    pub(crate) order: &'s [usize],
}

impl Trajectory<'_> {
    fn name(&self, state_idx: usize) -> TrajectoryState {
        match state_idx.checked_sub(1) {
            None => TrajectoryState::Initial,
            Some(step) => TrajectoryState::AfterStep(self.order[step]),
        }
    }
}

/// Whether the domain or the problem has `:constraints`.
pub(crate) fn any(world: &World<'_>) -> bool {
    world.domain.constraints.is_some() || world.problem.constraints.is_some()
}

/// The constraints of the domain and the problem that `trajectory`
/// violates; `Err` (always [`EvalError::Unsupported`]) for a constraint
/// this validator does not check.
pub(crate) fn violations(
    world: &World<'_>,
    trajectory: &Trajectory<'_>,
) -> Result<Vec<FailedConstraint>, EvalError> {
    let mut res = Vec::new();
    let no_bindings = Bindings::default();
    let constraints = world.domain.constraints.iter();
    for constraint in constraints.chain(&world.problem.constraints) {
        collect(world, trajectory, constraint, &no_bindings, &mut res)?;
    }
    Ok(res)
}

fn collect(
    world: &World<'_>,
    trajectory: &Trajectory<'_>,
    constraint: &Gd,
    bindings: &Bindings,
    out: &mut Vec<FailedConstraint>,
) -> Result<(), EvalError> {
    match &constraint.kind {
        GdKind::And(parts) => {
            for part in parts {
                collect(world, trajectory, part, bindings, out)?;
            }
        }
        GdKind::Forall(variables, body) => explain::list_instances(
            &world.instantiations(variables, bindings),
            out,
            |instance, found| collect(world, trajectory, body, instance, found),
            |n_more| FailedConstraint {
                constraint: print::gd(constraint, bindings),
                state: None,
                reason: format!("{n_more} more instances fail"),
            },
        )?,
        GdKind::Modal(op, _, args) => match modal(world, trajectory, *op, args, bindings) {
            Ok(()) => {}
            Err(Unmet::Violated(Violation { state_idx, reason })) => out.push(FailedConstraint {
                constraint: print::gd(constraint, bindings),
                state: state_idx.map(|it| trajectory.name(it)),
                reason,
            }),
            Err(Unmet::Unchecked(error)) => return Err(error),
        },
        GdKind::Preference(..) => {
            return Err(EvalError::Unsupported(
                "`preference` in `:constraints`".to_string(),
            ))
        }
        _ => {
            return Err(EvalError::Unsupported(format!(
                "`{}` in `:constraints` (not a modal operator such as `always`)",
                print::gd(constraint, bindings)
            )))
        }
    }
    Ok(())
}

/// Where and why a modal constraint fails: `state_idx` indexes the
/// trajectory.
struct Violation {
    state_idx: Option<usize>,
    reason: String,
}

/// Why a modal constraint is not satisfied.
enum Unmet {
    /// The plan violates it.
    Violated(Violation),
    /// The validator cannot check it ([`EvalError::Unsupported`]).
    Unchecked(EvalError),
}

impl Unmet {
    /// A condition that cannot be evaluated in the state `state_idx`:
    /// refused when unsupported, otherwise failing there.
    fn in_state(state_idx: usize, error: EvalError) -> Unmet {
        match error {
            EvalError::Unsupported(_) => Unmet::Unchecked(error),
            _ => Unmet::Violated(Violation {
                state_idx: Some(state_idx),
                reason: error.to_string(),
            }),
        }
    }
}

/// `Ok` when the trajectory satisfies the modal constraint `(op args...)`.
fn modal(
    world: &World<'_>,
    trajectory: &Trajectory<'_>,
    op: ModalOp,
    args: &[Gd],
    bindings: &Bindings,
) -> Result<(), Unmet> {
    let truths = |gd: &Gd| truths(world, trajectory, gd, bindings);
    let violated = |state_idx: Option<usize>, reason: String| {
        Err(Unmet::Violated(Violation { state_idx, reason }))
    };
    // The blamed parts of `gd`, false in the state `state_idx`.
    let false_in = |state_idx: usize, gd: &Gd| {
        let state = &trajectory.states[state_idx];
        match explain::failures(world, state, gd, bindings) {
            Ok(failures) => violated(Some(state_idx), print::joined(&failures)),
            Err(error) => Err(Unmet::in_state(state_idx, error)),
        }
    };
    let last_idx = trajectory.states.len() - 1;
    match (op, args) {
        (ModalOp::Always, [phi]) => match truths(phi)?.iter().position(|it| !it) {
            Some(state_idx) => false_in(state_idx, phi),
            None => Ok(()),
        },
        (ModalOp::AtEnd, [phi]) => {
            if truths(phi)?[last_idx] {
                Ok(())
            } else {
                false_in(last_idx, phi)
            }
        }
        (ModalOp::Sometime, [phi]) => {
            if truths(phi)?.contains(&true) {
                Ok(())
            } else {
                let phi = print::gd(phi, bindings);
                violated(
                    None,
                    format!("`{phi}` holds neither initially nor after any step"),
                )
            }
        }
        (ModalOp::AtMostOnce, [phi]) => {
            let phi_truths = truths(phi)?;
            let first_true = |from: usize| (from..phi_truths.len()).find(|it| phi_truths[*it]);
            let run_end = first_true(0)
                .and_then(|start| (start..phi_truths.len()).find(|it| !phi_truths[*it]));
            match run_end.and_then(|end| Some((end, first_true(end)?))) {
                Some((end, again)) => violated(
                    Some(again),
                    format!(
                        "`{}` holds again, after it stopped holding in {}",
                        print::gd(phi, bindings),
                        trajectory.name(end)
                    ),
                ),
                None => Ok(()),
            }
        }
        (ModalOp::SometimeAfter | ModalOp::SometimeBefore, [phi, psi]) => {
            let psi_truths = truths(psi)?;
            let n_states = psi_truths.len();
            // The states in which φ would be answered form a range: up to
            // the last ψ (`after`, the same state counting), or from the
            // state after the first ψ on (`before`, strictly earlier).
            let (answered, missing) = if op == ModalOp::SometimeAfter {
                let last_psi = psi_truths.iter().rposition(|it| *it);
                (
                    0..last_psi.map_or(0, |it| it + 1),
                    "holds neither then nor later",
                )
            } else {
                let first_psi = psi_truths.iter().position(|it| *it);
                (
                    first_psi.map_or(n_states, |it| it + 1)..n_states,
                    "held in no earlier state",
                )
            };
            let phi_truths = truths(phi)?;
            let unanswered = (0..n_states).find(|it| phi_truths[*it] && !answered.contains(it));
            match unanswered {
                Some(state_idx) => violated(
                    Some(state_idx),
                    format!(
                        "`{}` holds and `{}` {missing}",
                        print::gd(phi, bindings),
                        print::gd(psi, bindings)
                    ),
                ),
                None => Ok(()),
            }
        }
        (ModalOp::Within | ModalOp::AlwaysWithin | ModalOp::HoldDuring | ModalOp::HoldAfter, _) => {
            Err(Unmet::Unchecked(EvalError::Unsupported(format!(
                "the temporal constraint `{}`",
                op.keyword()
            ))))
        }
        _ => Err(Unmet::Unchecked(EvalError::Unsupported(format!(
            "`{}` with {} conditions",
            op.keyword(),
            args.len()
        )))),
    }
}

/// Whether `gd` holds in each state of the trajectory.
fn truths(
    world: &World<'_>,
    trajectory: &Trajectory<'_>,
    gd: &Gd,
    bindings: &Bindings,
) -> Result<Vec<bool>, Unmet> {
    let states = trajectory.states.iter().enumerate();
    states
        .map(|(state_idx, state)| {
            eval::holds(world, state, gd, bindings)
                .map_err(|error| Unmet::in_state(state_idx, error))
        })
        .collect()
}
