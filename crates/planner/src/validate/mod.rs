//! An independent plan validator working on the lifted AST.
//!
//! It deliberately shares nothing with the grounder (`Task`): it exists to
//! catch grounding and search bugs, so it re-derives every action instance
//! from the domain text. Temporal plans of durative actions have their own
//! rules (happenings, epsilon separation, `over all` conditions; see
//! `temporal`), used when the domain has durative actions and the plan has
//! times or durative steps. Semantics follow PDDL 2.1 as VAL implements
//! them for sequential plans:
//!
//! - every right-hand side and every `when` condition reads the pre-state;
//!   deletes are applied before adds, then numeric updates;
//! - comparisons decide by [`crate::numeric`]: exact up to float rounding
//!   by default, VAL's absolute slack with [`World::with_tolerance`];
//! - a condition reading an undefined fluent is false; conditions are
//!   three-valued so that `(not (> (f) 0))` with `(f)` undefined is false
//!   too (see [`holds`]);
//! - division by zero, in a precondition or an effect, makes the step
//!   inapplicable; so does reading an undefined fluent. An `increase`,
//!   `decrease` or `scale-*` of a fluent with no value starts it from 0,
//!   as VAL and the planner read it, and the report names each such
//!   fluent ([`ValidationReport::lenient_starts`]); a world built
//!   [`World::with_strict`] fails the step instead, as PDDL 2.1 and
//!   unified-planning do. `(total-cost)` starts at 0 when `:init` omits
//!   it, in both readings (IPC-2008);
//! - derived predicates (`:derived`) are recomputed in every state,
//!   stratum by stratum (see `derived`);
//! - writing one fluent twice in one step in ways that do not commute is an
//!   error in the domain;
//! - PDDL 3 state-trajectory constraints (`:constraints` of the domain
//!   and of the problem) are checked over every state the plan passes
//!   through, the initial one included, once every step applied and the
//!   goal holds; the temporal ones (`within`, ...) and preferences are
//!   refused (see `constraints`);
//! - `:metric` is evaluated in the final state, with `total-time` equal to
//!   the number of steps (sequential plans, as IPC-3 did; the makespan in
//!   temporal plans);
//! - steps run by time stamp when every step has one, steps with equal
//!   times in the order written ([`Plan::execution_order`]); reading the
//!   plan already refused negative, NaN and infinite times and durations.
//!
//! ```
//! # use planner::validate::{GroundAtom, State};
//! let mut state = State::default();
//! state.set_value(GroundAtom::new("battery", &["nao"]), 80.0);
//! assert_eq!(state.fluent("BATTERY", &["Nao"]), Some(80.0));
//! ```

mod apply;
mod constraints;
mod derived;
mod durative;
mod eval;
mod explain;
mod footprint;
mod print;
mod state;
mod temporal;
mod witness;
mod world;

#[cfg(test)]
mod tests;

use std::fmt;

use pddl_parse::ast::{Domain, InitKind, Problem};

pub use apply::StepFailure;
pub use constraints::{FailedConstraint, TrajectoryState};
pub use eval::{eval_num_expr, holds, EvalError};
pub use explain::FailedCondition;
pub use state::{is_pddl_name, GroundAtom, GroundAtomError, State};
pub use temporal::{HappeningKind, DEFAULT_EPSILON};
pub use world::{Bindings, World};

use crate::plan::{Plan, PlanStep};

/// Why a problem cannot be evaluated: its initial state cannot be built,
/// or its constraints cannot be checked.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// An `:init` entry the sequential validator does not support.
    #[error("unsupported `:init` entry: {0}")]
    UnsupportedInit(String),
    /// An `:init` value that cannot be computed.
    #[error("`:init` value of `{fluent}` cannot be computed: {source}")]
    InitValue {
        /// The fluent.
        fluent: String,
        /// Why.
        source: EvalError,
    },
    /// The derived predicates cannot be evaluated in the initial state.
    #[error("derived predicates: {0}")]
    Derived(EvalError),
    /// An `:init` entry with a `?variable`.
    #[error("`:init` entry `{0}` is not ground")]
    NotGround(String),
    /// A `:constraints` entry the validator does not check (always
    /// [`EvalError::Unsupported`]).
    #[error("`:constraints`: {0}")]
    Constraints(EvalError),
    /// Something a temporal plan uses that the validator does not check,
    /// e.g. continuous effects (`#t`) in a durative action it names.
    #[error("the temporal validator does not support {0}")]
    Temporal(String),
}

impl<'a> World<'a> {
    /// The state described by the problem's `:init`.
    pub fn initial_state(&self) -> Result<State, ModelError> {
        self.initial_state_but(false)
    }

    /// [`World::initial_state`]; `timed_literals_apart`: without the timed
    /// initial literals, which the temporal validator applies at their
    /// times, rather than refusing them.
    pub(crate) fn initial_state_but(
        &self,
        timed_literals_apart: bool,
    ) -> Result<State, ModelError> {
        let mut res = State::default();
        let no_bindings = Bindings::default();
        for element in &self.problem.init {
            match &element.kind {
                InitKind::Atom(atom) => {
                    let ground = eval::ground_atom(atom, &no_bindings)
                        .map_err(|_| ModelError::NotGround(atom.predicate.text.clone()))?;
                    res.insert_atom(ground);
                }
                // Closed world: a negative literal only restates the default.
                InitKind::Not(_) => {}
                InitKind::Assign(fluent, expr) => {
                    let ground = eval::ground_fluent(fluent, &no_bindings)
                        .map_err(|_| ModelError::NotGround(fluent.function.text.clone()))?;
                    let value =
                        eval::eval_num_expr(&res, expr, &no_bindings).map_err(|source| {
                            ModelError::InitValue {
                                fluent: ground.to_string(),
                                source,
                            }
                        })?;
                    res.set_value(ground, value);
                }
                InitKind::AssignObject(fluent, _) => {
                    return Err(ModelError::UnsupportedInit(format!(
                        "object fluent `{}`",
                        fluent.function.text
                    )))
                }
                // The temporal validator applies them at their times
                // (`timed_literals`); a sequential plan has no times.
                InitKind::At(..) if timed_literals_apart => {}
                InitKind::At(..) => {
                    return Err(ModelError::UnsupportedInit(
                        "timed initial literal".to_string(),
                    ))
                }
            }
        }
        // IPC-2008 action costs fix `(total-cost)` at 0 initially, and
        // generators often leave it out of `:init` (fo-counters p02); VAL and
        // ENHSP both start it at 0. Other fluents stay undefined.
        let total_cost = GroundAtom::new("total-cost", &[]);
        let declares_total_cost = self
            .domain
            .function("total-cost")
            .is_some_and(|it| it.skeleton.params.is_empty());
        if declares_total_cost && res.value(&total_cost).is_none() {
            res.set_value(total_cost, 0.0);
        }
        derived::close(self, &mut res).map_err(ModelError::Derived)?;
        Ok(res)
    }

    /// The goal conjuncts that do not hold in `state` (empty when the goal
    /// holds).
    pub(crate) fn goal_failures(&self, state: &State) -> Result<Vec<FailedCondition>, EvalError> {
        match &self.problem.goal {
            None => Ok(Vec::new()),
            Some(goal) => explain::failures(self, state, goal, &Bindings::default()),
        }
    }

    /// The `:metric` expression's value in `state` with `total-time` equal
    /// to `total_time`, `None` without a metric.
    fn metric_at(&self, state: &State, total_time: f64) -> Option<Result<f64, EvalError>> {
        let metric = self.problem.metric.as_ref()?;
        Some(eval::eval_num(
            state,
            &metric.expr,
            &Bindings::default(),
            Some(total_time),
        ))
    }

    /// [`Outcome::GoalNotSatisfied`] when the goal fails in `state`.
    fn goal_outcome(&self, state: &State) -> Option<Outcome> {
        let failures = match self.goal_failures(state) {
            Ok(failures) => failures,
            Err(error) => vec![FailedCondition {
                condition: "goal".to_string(),
                reason: error.to_string(),
            }],
        };
        (!failures.is_empty()).then_some(Outcome::GoalNotSatisfied { failures })
    }

    /// The verdict for a plan of `n_steps` steps that reaches `state` and
    /// satisfies everything: its cost, `total-time` being `total_time`.
    fn valid(&self, state: &State, n_steps: usize, total_time: f64) -> Outcome {
        match self.metric_at(state, total_time) {
            None => Outcome::Valid {
                cost: n_steps as f64,
                metric_error: None,
            },
            Some(Ok(value)) => Outcome::Valid {
                cost: value,
                metric_error: None,
            },
            Some(Err(error)) => Outcome::Valid {
                cost: n_steps as f64,
                metric_error: Some(error),
            },
        }
    }

    /// Applies the plan step by step, in [`Plan::execution_order`] (by
    /// time stamp when the plan has them), and checks the goal, then the
    /// state-trajectory constraints. A temporal plan (the domain has
    /// durative actions and some step a time or a durative action) is
    /// validated by its happenings instead (see `temporal`).
    pub fn validate(&self, plan: &Plan) -> ValidationReport {
        if self.is_temporal(plan) {
            return self.validate_temporal(plan);
        }
        let mut state = match self.initial_state() {
            Ok(state) => state,
            Err(error) => return ValidationReport::new(Outcome::BadTask(error), 0),
        };
        // Only constraints read past states; without them none is kept.
        let mut trajectory = constraints::any(self).then(|| vec![state.clone()]);
        let order = plan.execution_order();
        let mut lenient = apply::LenientStarts::default();
        for (n_applied, &step_idx) in order.iter().enumerate() {
            let step = &plan.steps[step_idx];
            match self.apply_noting(&state, step, &mut lenient) {
                Ok(next) => {
                    if let Some(states) = &mut trajectory {
                        states.push(next.clone());
                    }
                    state = next;
                }
                Err(failure) => {
                    let outcome = Outcome::StepFailed {
                        step_idx,
                        step: step.clone(),
                        failure,
                    };
                    return ValidationReport::new(outcome, n_applied);
                }
            }
        }
        let n_steps = plan.steps.len();
        let trajectory = trajectory.as_deref().map(|states| constraints::Trajectory {
            states,
            order: &order,
        });
        let outcome = self.goal_outcome(&state).unwrap_or_else(|| {
            match trajectory.map(|it| constraints::violations(self, &it)) {
                Some(Err(error)) => Outcome::BadTask(ModelError::Constraints(error)),
                Some(Ok(failures)) if !failures.is_empty() => {
                    Outcome::ConstraintViolated { failures }
                }
                _ => self.valid(&state, n_steps, n_steps as f64),
            }
        });
        let mut report = ValidationReport::new(outcome, n_steps);
        report.final_state = Some(state);
        report.lenient_starts = lenient.into_iter().collect();
        report
    }
}

/// What validating a plan found.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Every step applies and the goal holds.
    Valid {
        /// The `:metric` value in the final state, or the number of steps
        /// without a metric (or when the metric cannot be evaluated).
        cost: f64,
        /// Why the metric could not be evaluated, if it could not.
        metric_error: Option<EvalError>,
    },
    /// A step cannot be applied.
    StepFailed {
        /// 0-based index of the step in [`Plan::steps`], i.e. as written
        /// (the step that failed first in execution order).
        step_idx: usize,
        /// The step.
        step: PlanStep,
        /// Why.
        failure: StepFailure,
    },
    /// Every step applies but the goal does not hold.
    GoalNotSatisfied {
        /// The failing goal conjuncts.
        failures: Vec<FailedCondition>,
    },
    /// Every step applies and the goal holds, but the plan violates
    /// state-trajectory constraints.
    ConstraintViolated {
        /// The violated ground constraints.
        failures: Vec<FailedConstraint>,
    },
    /// The problem itself cannot be evaluated.
    BadTask(ModelError),
}

/// The result of [`validate`], printable as a one-paragraph message.
#[derive(Clone, Debug, PartialEq)]
pub struct ValidationReport {
    outcome: Outcome,
    n_steps_applied: usize,
    final_state: Option<State>,
    /// Fluents an update found with no value and started from 0 (VAL's
    /// reading, not PDDL 2.1's; empty in a strict world).
    lenient_starts: Vec<GroundAtom>,
}

impl ValidationReport {
    fn new(outcome: Outcome, n_steps_applied: usize) -> ValidationReport {
        ValidationReport {
            outcome,
            n_steps_applied,
            final_state: None,
            lenient_starts: Vec::new(),
        }
    }

    /// The fluents an `increase`, `decrease` or `scale-*` found with no
    /// value and started from 0, as VAL reads it. PDDL 2.1 and
    /// unified-planning call a plan that does this invalid; a world
    /// built [`World::with_strict`] fails it instead.
    pub fn lenient_starts(&self) -> &[GroundAtom] {
        &self.lenient_starts
    }

    /// For a valid plan that relied on VAL's reading, the sentence that
    /// says so (`None` otherwise).
    pub fn lenient_note(&self) -> Option<String> {
        if !self.is_valid() || self.lenient_starts.is_empty() {
            return None;
        }
        let fluents: Vec<String> = self
            .lenient_starts
            .iter()
            .map(|it| format!("`{it}`"))
            .collect();
        Some(format!(
            "valid as VAL reads it: an update of {} started from 0 because `:init` gives no value; PDDL 2.1 and unified-planning call such a plan invalid (`validate --strict` judges as they do)",
            fluents.join(", ")
        ))
    }

    /// What was found.
    pub fn outcome(&self) -> &Outcome {
        &self.outcome
    }

    /// Whether the plan is valid.
    pub fn is_valid(&self) -> bool {
        matches!(self.outcome, Outcome::Valid { .. })
    }

    /// The plan's cost when it is valid (see [`Outcome::Valid`]).
    pub fn cost(&self) -> Option<f64> {
        match self.outcome {
            Outcome::Valid { cost, .. } => Some(cost),
            _ => None,
        }
    }

    #[cfg(test)]
    /// The 0-based index of the first step that cannot be applied.
    pub(crate) fn failing_step(&self) -> Option<usize> {
        match self.outcome {
            Outcome::StepFailed { step_idx, .. } => Some(step_idx),
            _ => None,
        }
    }

    #[cfg(test)]
    /// The goal conjuncts that fail after the last step.
    pub(crate) fn goal_failures(&self) -> &[FailedCondition] {
        match &self.outcome {
            Outcome::GoalNotSatisfied { failures } => failures,
            _ => &[],
        }
    }

    #[cfg(test)]
    /// The state-trajectory constraints the plan violates.
    pub(crate) fn constraint_failures(&self) -> &[FailedConstraint] {
        match &self.outcome {
            Outcome::ConstraintViolated { failures } => failures,
            _ => &[],
        }
    }

    #[cfg(test)]
    /// How many steps were applied successfully (in a temporal plan, the
    /// steps whose last happening was applied).
    pub(crate) fn n_steps_applied(&self) -> usize {
        self.n_steps_applied
    }

    #[cfg(test)]
    /// The state after the last step, when every step applied.
    pub(crate) fn final_state(&self) -> Option<&State> {
        self.final_state.as_ref()
    }
}

impl fmt::Display for ValidationReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.outcome {
            Outcome::Valid { cost, metric_error } => {
                write!(f, "valid, cost {}", print::value(*cost))?;
                if let Some(error) = metric_error {
                    write!(f, " (plan length; the metric cannot be evaluated: {error})")?;
                }
                Ok(())
            }
            Outcome::StepFailed {
                step_idx,
                step,
                failure,
            } => write!(f, "step {} `{}`: {failure}", step_idx + 1, step.to_pddl()),
            Outcome::GoalNotSatisfied { failures } => write!(
                f,
                "goal does not hold after {} steps: {}",
                self.n_steps_applied,
                print::joined(failures)
            ),
            Outcome::ConstraintViolated { failures } => write!(f, "{}", print::joined(failures)),
            Outcome::BadTask(error) => write!(f, "cannot validate: {error}"),
        }
    }
}

/// Validates `plan` for `problem` of `domain` (exact comparisons).
pub fn validate(domain: &Domain, problem: &Problem, plan: &Plan) -> ValidationReport {
    World::new(domain, problem).validate(plan)
}

#[cfg(test)]
/// [`validate`] with comparisons judged by `tolerance`.
pub(crate) fn validate_with(
    domain: &Domain,
    problem: &Problem,
    plan: &Plan,
    tolerance: crate::numeric::Tolerance,
) -> ValidationReport {
    World::new(domain, problem)
        .with_tolerance(tolerance)
        .validate(plan)
}

/// The initial state of `problem`.
pub fn initial_state(domain: &Domain, problem: &Problem) -> Result<State, ModelError> {
    World::new(domain, problem).initial_state()
}

/// The successor of `state` under `step`. Builds the object table on each
/// call; keep a [`World`] to apply many steps.
pub fn apply(
    domain: &Domain,
    problem: &Problem,
    state: &State,
    step: &PlanStep,
) -> Result<State, StepFailure> {
    World::new(domain, problem).apply(state, step)
}

/// Whether `step` can be applied in `state`, or why not.
pub fn applicable(
    domain: &Domain,
    problem: &Problem,
    state: &State,
    step: &PlanStep,
) -> Result<(), StepFailure> {
    World::new(domain, problem).applicable(state, step)
}
