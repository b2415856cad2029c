//! Applying one plan step: argument checks, the precondition, and effects
//! with PDDL 2.1 semantics as VAL enacts them. Every right-hand side and
//! every `when` condition reads the pre-state; deletes are applied first,
//! then adds (so an atom both deleted and added ends true), then numeric
//! updates.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

use pddl_parse::ast::{self, AssignOp, EffectKind};

use super::eval::{self, EvalError};
use super::explain::{self, FailedCondition};
use super::print;
use super::state::{GroundAtom, State};
use super::temporal::HappeningKind;
use super::world::{print_type, Bindings, World};
use crate::plan::PlanStep;

/// Why a step cannot be applied.
#[derive(Clone, Debug, PartialEq)]
pub enum StepFailure {
    /// No action of that name.
    UnknownAction {
        /// The name in the plan.
        action: String,
    },
    /// The name is a durative action, process, event or derived predicate.
    NotAnAction {
        /// The name in the plan.
        action: String,
        /// What it is instead.
        kind: &'static str,
    },
    /// The step has the wrong number of arguments.
    WrongArity {
        /// The action.
        action: String,
        /// Parameters of the action.
        expected: usize,
        /// Arguments in the step.
        found: usize,
    },
    /// An argument is not a declared object or constant.
    UnknownObject {
        /// The argument.
        object: String,
    },
    /// An argument does not have the parameter's type.
    WrongType {
        /// The argument.
        object: String,
        /// The parameter, with its `?`.
        parameter: String,
        /// The parameter's type, e.g. `robot` or `(either a b)`.
        expected: String,
    },
    /// The precondition does not hold; the failing ground sub-conditions.
    PreconditionFalse {
        /// At least one entry.
        failures: Vec<FailedCondition>,
    },
    /// A precondition or effect divides by zero.
    DivisionByZero {
        /// The division, printed with objects substituted.
        expression: String,
    },
    /// An effect reads or updates an undefined fluent.
    UndefinedInEffect {
        /// The fluent.
        fluent: GroundAtom,
    },
    /// Strict reading: an `increase`, `decrease` or `scale-*` of a fluent
    /// with no value (PDDL 2.1 calls its result undefined; VAL starts it
    /// from 0).
    UpdateOfUnset {
        /// The fluent.
        fluent: GroundAtom,
    },
    /// One step writes a fluent in ways that do not commute (assigned
    /// twice, or assigned and updated, or increased and scaled). The domain
    /// is at fault, not the plan.
    ConflictingEffects {
        /// The fluent.
        fluent: GroundAtom,
    },
    /// An update produced an infinite or NaN value.
    NonFiniteValue {
        /// The fluent.
        fluent: GroundAtom,
    },
    /// The action uses a construct the validator does not evaluate.
    Unsupported {
        /// What it is.
        construct: String,
    },
    /// A step of a temporal plan names a durative action but lacks a start
    /// time or a duration.
    MissingTiming {
        /// The durative action.
        action: String,
    },
    /// An instantaneous step of a temporal plan has no time.
    MissingTime,
    /// The step's duration does not satisfy the action's `:duration`
    /// (evaluated in the state before the start).
    DurationViolated {
        /// The duration in the plan.
        duration: f64,
        /// The failing parts of the duration constraint.
        failures: Vec<FailedCondition>,
    },
    /// A durative step's start and end fall into one happening set (less
    /// than epsilon / 2 apart).
    TooShort {
        /// The duration in the plan.
        duration: f64,
        /// The world's epsilon.
        epsilon: f64,
    },
    /// An `at start`, `over all` or `at end` condition does not hold.
    TimedConditionFalse {
        /// Which condition.
        spec: ast::TimeSpec,
        /// When: the happening's time, or for `over all` the time of the
        /// happening set after which the condition fails.
        time: f64,
        /// The failing ground sub-conditions.
        failures: Vec<FailedCondition>,
    },
    /// A happening of this step and one of another step are in one
    /// happening set and interfere (VAL's mutex rule): one writes what the
    /// other reads or writes.
    Interference {
        /// This step's happening.
        kind: HappeningKind,
        /// 0-based index of the other step in the plan, as written.
        other_step_idx: usize,
        /// The other step.
        other_step: PlanStep,
        /// The other step's happening.
        other_kind: HappeningKind,
        /// The time of this step's happening.
        time: f64,
        /// What both touch, e.g. `` `(handfree)` is read by one and deleted
        /// by the other ``.
        reason: String,
    },
    /// A happening of this step is in one happening set with timed
    /// initial literals (less than epsilon / 2 from their time) and
    /// interferes with them (VAL's mutex rule).
    TimedLiteralInterference {
        /// This step's happening.
        kind: HappeningKind,
        /// Its time.
        time: f64,
        /// The literals' time.
        literal_time: f64,
        /// What both touch.
        reason: String,
    },
    /// A failure at one happening of a step in a temporal plan (a false
    /// precondition of an instantaneous step, an effect that cannot be
    /// applied).
    At {
        /// Which happening.
        kind: HappeningKind,
        /// Its time.
        time: f64,
        /// What failed.
        failure: Box<StepFailure>,
    },
}

impl fmt::Display for StepFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepFailure::UnknownAction { action } => write!(f, "unknown action `{action}`"),
            StepFailure::NotAnAction { action, kind } => {
                write!(
                    f,
                    "`{action}` is a {kind}, expected an instantaneous action"
                )
            }
            StepFailure::WrongArity {
                action,
                expected,
                found,
            } => write!(
                f,
                "action `{action}` takes {expected} arguments, the step gives {found}"
            ),
            StepFailure::UnknownObject { object } => write!(f, "unknown object `{object}`"),
            StepFailure::WrongType {
                object,
                parameter,
                expected,
            } => write!(
                f,
                "object `{object}` is not of type `{expected}` required by parameter `{parameter}`"
            ),
            StepFailure::PreconditionFalse { failures } => {
                write!(f, "precondition fails: {}", print::joined(failures))
            }
            StepFailure::DivisionByZero { expression } => {
                write!(f, "division by zero in `{expression}`")
            }
            StepFailure::UndefinedInEffect { fluent } => {
                write!(f, "effect reads undefined fluent `{fluent}`")
            }
            StepFailure::ConflictingEffects { fluent } => write!(
                f,
                "effects write fluent `{fluent}` more than once in ways that do not commute"
            ),
            StepFailure::UpdateOfUnset { fluent } => write!(
                f,
                "effect updates `{fluent}`, which has no value (undefined in PDDL 2.1 and unified-planning; VAL would start it from 0)"
            ),
            StepFailure::NonFiniteValue { fluent } => {
                write!(f, "effect makes fluent `{fluent}` infinite or NaN")
            }
            StepFailure::Unsupported { construct } => {
                write!(
                    f,
                    "{construct} is not supported by the sequential validator"
                )
            }
            StepFailure::MissingTiming { action } => write!(
                f,
                "durative action `{action}` needs a start time and a duration, \
                 expected `TIME: (...) [DURATION]`"
            ),
            StepFailure::MissingTime => write!(
                f,
                "a step of a temporal plan needs a start time, expected `TIME: (...)`"
            ),
            StepFailure::DurationViolated { duration, failures } => write!(
                f,
                "duration {} violates the duration constraint: {}",
                print::value(*duration),
                print::joined(failures)
            ),
            StepFailure::TooShort { duration, epsilon } => write!(
                f,
                "duration {} is too short: its start and end fall into one happening \
                 (less than epsilon/2 = {} apart)",
                print::value(*duration),
                print::value(epsilon / 2.0)
            ),
            StepFailure::TimedConditionFalse {
                spec,
                time,
                failures,
            } => write!(
                f,
                "{} condition fails at time {}: {}",
                print::time_spec(*spec),
                print::value(*time),
                print::joined(failures)
            ),
            StepFailure::Interference {
                kind,
                other_step_idx,
                other_step,
                other_kind,
                time,
                reason,
            } => {
                let subject = match kind {
                    HappeningKind::Start => "its start",
                    HappeningKind::End => "its end",
                    HappeningKind::Instant => "it",
                };
                let object = match other_kind {
                    HappeningKind::Start => "the start of ",
                    HappeningKind::End => "the end of ",
                    HappeningKind::Instant => "",
                };
                write!(
                    f,
                    "{subject} and {object}step {} `{}` interfere at time {}: {reason}",
                    other_step_idx + 1,
                    other_step.to_pddl(),
                    print::value(*time)
                )
            }
            StepFailure::TimedLiteralInterference {
                kind,
                time,
                literal_time,
                reason,
            } => {
                let subject = match kind {
                    HappeningKind::Start => "its start",
                    HappeningKind::End => "its end",
                    HappeningKind::Instant => "it",
                };
                write!(
                    f,
                    "{subject} at time {} and the timed initial literals at {} interfere: {reason}",
                    print::value(*time),
                    print::value(*literal_time)
                )
            }
            StepFailure::At {
                kind,
                time,
                failure,
            } => {
                let time = print::value(*time);
                match kind {
                    HappeningKind::Start => write!(f, "at its start (time {time}): {failure}"),
                    HappeningKind::End => write!(f, "at its end (time {time}): {failure}"),
                    HappeningKind::Instant => write!(f, "at time {time}: {failure}"),
                }
            }
        }
    }
}

impl From<EvalError> for StepFailure {
    fn from(error: EvalError) -> StepFailure {
        match error {
            EvalError::Undefined(fluent) => StepFailure::UndefinedInEffect { fluent },
            EvalError::DivisionByZero(expression) => StepFailure::DivisionByZero { expression },
            EvalError::UnboundVariable(variable) => StepFailure::Unsupported {
                construct: format!("unbound variable `{variable}`"),
            },
            EvalError::Unsupported(construct) => StepFailure::Unsupported { construct },
        }
    }
}

/// What one step changes, computed in the pre-state.
#[derive(Default)]
pub(super) struct EffectRecord {
    pub(super) adds: Vec<GroundAtom>,
    pub(super) deletes: Vec<GroundAtom>,
    pub(super) updates: Vec<(GroundAtom, AssignOp, f64)>,
}

/// What a plan step names: an instantaneous or a durative action.
#[derive(Clone, Copy, Debug)]
pub(super) enum Operator<'a> {
    /// `:action`.
    Instant(&'a ast::Action),
    /// `:durative-action`.
    Durative(&'a ast::DurativeAction),
}

impl<'a> World<'a> {
    /// Checks the step's action and arguments and binds its parameters.
    fn bind_step(&self, step: &PlanStep) -> Result<(&'a ast::Action, Bindings), StepFailure> {
        let action = match self.find_operator(&step.action)? {
            Operator::Instant(action) => action,
            Operator::Durative(_) => {
                return Err(StepFailure::NotAnAction {
                    action: step.action.clone(),
                    kind: "durative action",
                })
            }
        };
        let bindings = self.bind_parameters(&action.name, &action.parameters, step)?;
        Ok((action, bindings))
    }

    /// Binds `parameters` of the action `name` to the step's arguments,
    /// checking their number, that they exist and their types.
    pub(super) fn bind_parameters(
        &self,
        name: &ast::Name,
        parameters: &[ast::TypedName],
        step: &PlanStep,
    ) -> Result<Bindings, StepFailure> {
        if parameters.len() != step.args.len() {
            return Err(StepFailure::WrongArity {
                action: name.text.clone(),
                expected: parameters.len(),
                found: step.args.len(),
            });
        }
        let mut bindings = Bindings::default();
        for (parameter, object) in parameters.iter().zip(&step.args) {
            if !self.has_object(object) {
                return Err(StepFailure::UnknownObject {
                    object: object.clone(),
                });
            }
            if !self.has_type(object, parameter.ty.as_ref()) {
                return Err(StepFailure::WrongType {
                    object: object.clone(),
                    parameter: parameter.name.text.clone(),
                    expected: print_type(parameter.ty.as_ref()),
                });
            }
            bindings.bind(&parameter.name.text, object);
        }
        Ok(bindings)
    }

    /// The action or durative action called `name`; an `:action` wins over
    /// a `:durative-action` of the same name.
    pub(super) fn find_operator(&self, name: &str) -> Result<Operator<'a>, StepFailure> {
        let mut durative = None;
        let mut other_kind = None;
        for structure in &self.domain.structures {
            match structure {
                ast::Structure::Action(action) if action.name.is(name) => match action.kind {
                    ast::ActionKind::Action => return Ok(Operator::Instant(action)),
                    ast::ActionKind::Process => other_kind = Some("process"),
                    ast::ActionKind::Event => other_kind = Some("event"),
                },
                ast::Structure::Durative(action) if action.name.is(name) => {
                    durative = durative.or(Some(action));
                }
                _ => {}
            }
        }
        if let Some(action) = durative {
            return Ok(Operator::Durative(action));
        }
        Err(match other_kind {
            Some(kind) => StepFailure::NotAnAction {
                action: name.to_string(),
                kind,
            },
            None => StepFailure::UnknownAction {
                action: name.to_string(),
            },
        })
    }

    /// Whether `step` can be applied in `state`: `Ok` or the reason why not
    /// (checked like [`World::apply`], including the effects).
    pub fn applicable(&self, state: &State, step: &PlanStep) -> Result<(), StepFailure> {
        self.apply(state, step).map(drop)
    }

    /// The successor of `state` under `step`.
    pub fn apply(&self, state: &State, step: &PlanStep) -> Result<State, StepFailure> {
        self.apply_noting(state, step, &mut LenientStarts::default())
    }

    /// [`World::apply`], adding to `lenient` each fluent an update started
    /// from 0 because it had no value (VAL's reading; see [`World::strict`]).
    pub(super) fn apply_noting(
        &self,
        state: &State,
        step: &PlanStep,
        lenient: &mut LenientStarts,
    ) -> Result<State, StepFailure> {
        let (action, bindings) = self.bind_step(step)?;
        if let Some(precondition) = &action.precondition {
            if !eval::truth(self, state, precondition, &bindings)?.is_true() {
                let failures = explain::failures(self, state, precondition, &bindings)?;
                return Err(StepFailure::PreconditionFalse { failures });
            }
        }
        let mut record = EffectRecord::default();
        if let Some(effect) = &action.effect {
            self.collect_effects(state, effect, &bindings, &mut record)?;
        }
        let mut next = self.enact(state, record, lenient)?;
        super::derived::close(self, &mut next)?;
        Ok(next)
    }

    /// Adds to `record` what `effect` changes, every right-hand side and
    /// `when` condition read in `state`.
    pub(super) fn collect_effects(
        &self,
        state: &State,
        effect: &ast::Effect,
        bindings: &Bindings,
        record: &mut EffectRecord,
    ) -> Result<(), StepFailure> {
        match &effect.kind {
            EffectKind::Add(atom) => record.adds.push(eval::ground_atom(atom, bindings)?),
            EffectKind::Delete(atom) => record.deletes.push(eval::ground_atom(atom, bindings)?),
            EffectKind::And(parts) => {
                for part in parts {
                    self.collect_effects(state, part, bindings, record)?;
                }
            }
            EffectKind::Forall(variables, body) => {
                for instance in self.instantiations(variables, bindings) {
                    self.collect_effects(state, body, &instance, record)?;
                }
            }
            EffectKind::When(condition, body) => {
                // An unknown condition (undefined fluent) is false, as in
                // preconditions.
                if eval::truth(self, state, condition, bindings)?.is_true() {
                    self.collect_effects(state, body, bindings, record)?;
                }
            }
            EffectKind::Assign(op, fluent, expr) => {
                let target = eval::ground_fluent(fluent, bindings)?;
                let value = eval::eval_num_expr(state, expr, bindings)?;
                // An update of an unset fluent starts from 0, as in VAL (its
                // state map default-inserts 0) and in the planner; the
                // issue asks for VAL's semantics, and the IPC-2023 sugar
                // files rely on it (`in-storage` is not initialised).
                record.updates.push((target, *op, value));
            }
            EffectKind::AssignObject(..) => {
                return Err(StepFailure::Unsupported {
                    construct: "object fluent assignment".to_string(),
                })
            }
            EffectKind::Timed(..) => {
                return Err(StepFailure::Unsupported {
                    construct: "timed effect".to_string(),
                })
            }
        }
        Ok(())
    }
}

/// The fluents that an `increase`, `decrease` or `scale-*` found unset
/// and started from 0, in the order of their names.
pub(super) type LenientStarts = BTreeSet<GroundAtom>;

impl World<'_> {
    /// Applies deletes, then adds, then numeric updates. An update of a
    /// fluent with no value starts from 0 and is noted in `lenient`, or,
    /// when the world is [`World::strict`], fails the step as PDDL 2.1
    /// says.
    pub(super) fn enact(
        &self,
        pre_state: &State,
        record: EffectRecord,
        lenient: &mut LenientStarts,
    ) -> Result<State, StepFailure> {
        for (fluent, op, _) in &record.updates {
            if *op != AssignOp::Assign && pre_state.value(fluent).is_none() {
                if self.strict {
                    return Err(StepFailure::UpdateOfUnset {
                        fluent: fluent.clone(),
                    });
                }
                lenient.insert(fluent.clone());
            }
        }
        enact(pre_state, record)
    }
}

/// Applies deletes, then adds, then numeric updates.
fn enact(pre_state: &State, record: EffectRecord) -> Result<State, StepFailure> {
    let mut res = pre_state.clone();
    for atom in &record.deletes {
        res.remove_atom(atom);
    }
    for atom in record.adds {
        res.insert_atom(atom);
    }
    let mut by_fluent: BTreeMap<GroundAtom, Vec<(AssignOp, f64)>> = BTreeMap::new();
    for (fluent, op, value) in record.updates {
        by_fluent.entry(fluent).or_default().push((op, value));
    }
    for (fluent, updates) in by_fluent {
        let value = combine(pre_state.value(&fluent), &updates, &fluent)?;
        if !value.is_finite() {
            return Err(StepFailure::NonFiniteValue { fluent });
        }
        res.set_value(fluent, value);
    }
    Ok(res)
}

/// The new value of one fluent from all of one step's updates to it.
/// Additive updates commute with each other, and so do scalings; any other
/// mix is order-dependent and rejected, as VAL rejects assigning twice.
fn combine(
    current: Option<f64>,
    updates: &[(AssignOp, f64)],
    fluent: &GroundAtom,
) -> Result<f64, StepFailure> {
    let conflict = || StepFailure::ConflictingEffects {
        fluent: fluent.clone(),
    };
    let is_additive = |op: AssignOp| matches!(op, AssignOp::Increase | AssignOp::Decrease);
    let is_scaling = |op: AssignOp| matches!(op, AssignOp::ScaleUp | AssignOp::ScaleDown);
    if let [(AssignOp::Assign, value)] = updates {
        return Ok(*value);
    }
    let all_additive = updates.iter().all(|(op, _)| is_additive(*op));
    let all_scaling = updates.iter().all(|(op, _)| is_scaling(*op));
    if !(all_additive || all_scaling) {
        return Err(conflict());
    }
    let mut value = current.unwrap_or(0.0);
    for (op, amount) in updates {
        match op {
            AssignOp::Increase => value += amount,
            AssignOp::Decrease => value -= amount,
            AssignOp::ScaleUp => value *= amount,
            AssignOp::ScaleDown if *amount == 0.0 => {
                return Err(StepFailure::DivisionByZero {
                    expression: format!("(scale-down {fluent} 0)"),
                })
            }
            AssignOp::ScaleDown => value /= amount,
            AssignOp::Assign => return Err(conflict()),
        }
    }
    Ok(value)
}
