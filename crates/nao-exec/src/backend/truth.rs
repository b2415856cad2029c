//! A robot that is a PDDL model: a hidden, correct domain and problem (the
//! truth) decide whether a dispatched step succeeds, and supply the values
//! the robot "senses".
//!
//! - Success: the step is applicable in the truth state (the truth's
//!   preconditions hold); the truth state then advances by its effects.
//! - Observations: the fluents the action's numeric preconditions compare,
//!   evaluated in the truth state before the step. By default these are the
//!   fluents on the left-hand side of each comparison (`(< (dist_to ?a ?b)
//!   (maxdis ?g))` observes `dist_to`, not the bound `maxdis`), which is
//!   how the kitchen and the benchmark domains write attribute-versus-bound
//!   conditions; [`TrueModelBackend::observing`] names the functions
//!   explicitly instead.
//! - Causes: for a failure, the observed fluents of the comparisons that
//!   are false in the truth (used only to score detection).
//!
//! The truth must use the same action names, parameters and objects as the
//! knowledge; it may have extra functions and preconditions (the kitchen
//! truth has the distance/angle relationship the knowledge lacks).

use std::collections::{BTreeMap, BTreeSet};

use pddl_parse::ast::{Domain, GdKind, Problem};
use planner::trace::GroundAtom;
use planner::validate::{self, Bindings, State, StepFailure, World};
use planner::PlanStep;

use super::walk::{conjunct_comparisons, ground_fluents};
use crate::exec::{ActionDispatch, ActionFeedback, Backend, BackendError, FeedbackStatus};

/// Which fluents the robot reports.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum ObservedFunctions {
    /// The fluents on the left-hand side of each numeric precondition.
    #[default]
    ComparedSide,
    /// Every fluent with one of these function names (lower case) that a
    /// numeric precondition reads, on either side.
    Named(BTreeSet<String>),
}

/// See the module documentation.
#[derive(Debug, Clone)]
pub struct TrueModelBackend {
    domain: Domain,
    problem: Problem,
    state: State,
    initial: State,
    observed: ObservedFunctions,
}

impl TrueModelBackend {
    /// A robot whose world is `problem` of `domain`.
    pub fn new(domain: Domain, problem: Problem) -> Result<TrueModelBackend, BackendError> {
        let state = validate::initial_state(&domain, &problem)
            .map_err(|error| BackendError::Unsupported(format!("truth model: {error}")))?;
        Ok(TrueModelBackend {
            domain,
            problem,
            initial: state.clone(),
            state,
            observed: ObservedFunctions::default(),
        })
    }

    /// Reports the fluents named by `observed` instead of the default.
    pub fn observing(mut self, observed: ObservedFunctions) -> TrueModelBackend {
        self.observed = observed;
        self
    }

    /// The truth state now.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Puts the world back into the problem's initial state.
    pub fn reset(&mut self) {
        self.state = self.initial.clone();
    }

    /// What dispatching `step` in the current state would report, without
    /// changing the state.
    pub fn evaluate(&self, action_id: u64, step: &PlanStep) -> (ActionFeedback, Option<State>) {
        let world = World::new(&self.domain, &self.problem);
        let mut feedback = ActionFeedback::new(action_id, FeedbackStatus::Failed);
        let Some(action) = self.domain.action(&step.action) else {
            return (feedback, None);
        };
        let mut bindings = Bindings::default();
        for (parameter, arg) in action.parameters.iter().zip(&step.args) {
            bindings.bind(&parameter.name.text, arg);
        }
        let comparisons = action
            .precondition
            .as_ref()
            .map(conjunct_comparisons)
            .unwrap_or_default();
        let mut observed = BTreeMap::new();
        let mut causes = Vec::new();
        for comparison in comparisons {
            let GdKind::Compare(_, lhs, rhs) = &comparison.kind else {
                continue;
            };
            let read = match &self.observed {
                ObservedFunctions::ComparedSide => ground_fluents(lhs, &bindings),
                ObservedFunctions::Named(names) => {
                    let mut fluents = ground_fluents(lhs, &bindings);
                    fluents.extend(ground_fluents(rhs, &bindings));
                    fluents.retain(|it| names.contains(it.name()));
                    fluents
                }
            };
            for fluent in &read {
                if let Some(value) = self.value(fluent) {
                    observed.insert(fluent.clone(), value);
                }
            }
            let holds =
                validate::holds(&world, &self.state, comparison, &bindings).unwrap_or(false);
            if !holds {
                for fluent in read {
                    if !causes.contains(&fluent) {
                        causes.push(fluent);
                    }
                }
            }
        }
        feedback.observed = observed;
        match world.apply(&self.state, step) {
            Ok(next) => {
                feedback.status = FeedbackStatus::Achieved;
                (feedback, Some(next))
            }
            Err(StepFailure::PreconditionFalse { .. }) => {
                feedback.causes = causes;
                (feedback, None)
            }
            Err(_) => (feedback, None),
        }
    }

    fn value(&self, fluent: &GroundAtom) -> Option<f64> {
        self.state.value(fluent)
    }
}

impl Backend for TrueModelBackend {
    fn dispatch(&mut self, dispatch: &ActionDispatch) -> Result<ActionFeedback, BackendError> {
        if self.domain.action(&dispatch.name).is_none() {
            return Err(BackendError::Unsupported(dispatch.name.clone()));
        }
        let step = PlanStep::new(dispatch.name.clone(), dispatch.args());
        let (feedback, next) = self.evaluate(dispatch.action_id, &step);
        if let Some(next) = next {
            self.state = next;
        }
        Ok(feedback)
    }
}
