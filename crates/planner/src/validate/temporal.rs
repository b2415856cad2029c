//! Temporal plans of PDDL 2.1 durative actions, validated as VAL does for
//! plans whose steps all have a start time (and, for durative actions, a
//! duration): `t: (action args) [d]`.
//!
//! [`World::validate`] comes here when the domain has durative actions and
//! the plan is not an untimed sequence of instantaneous actions (some step
//! has a time or names a durative action); every other plan is validated
//! sequentially as before. The rules:
//!
//! - A durative step is two *happenings*: its start at `t` and its end at
//!   `t + d`. An instantaneous step (`:action`) is one happening at its
//!   time; its duration, if written, is ignored. A durative step without a
//!   time or a duration, or an instantaneous one without a time, fails.
//! - Happenings are taken in time order and grouped into *happening sets*:
//!   a set opens at its first happening and takes every happening less than
//!   epsilon / 2 later ([`World::with_epsilon`], default
//!   [`DEFAULT_EPSILON`], VAL's). A step whose start and end fall into one
//!   set is too short.
//! - Within a set, two happenings of different steps must not interfere
//!   (see `footprint`: one writes what the other reads or writes; this is
//!   VAL's mutex rule). Interfering happenings must be at least epsilon / 2
//!   apart, which puts them into different sets, applied in time order.
//! - Every condition of a set is checked in the state before it: the
//!   duration constraint (`:duration`, with `?duration` = `d`, comparisons
//!   judged by the world's [`crate::numeric::Tolerance`]) and the `at start`
//!   conditions of a start, the `at end` conditions of an end, the
//!   precondition of an instantaneous step. Then every effect of the set is
//!   applied at once: right-hand sides and `when` conditions read the state
//!   before the set; deletes, then adds, then numeric updates; then derived
//!   predicates are recomputed.
//! - `over all` conditions hold on the open interval `(t, t + d)`: they are
//!   checked in the state after the start's set and after every set
//!   strictly between start and end, which are all the states inside the
//!   interval. A change at the end's time does not break them.
//! - `?duration` stands for `d` in conditions and effects too.
//! - The goal is checked in the state after the last set. In `:metric`,
//!   `total-time` is the makespan, the time of the last happening.
//!
//! Refused, so that the answer is "cannot validate" rather than a verdict
//! on semantics not implemented: continuous effects (`#t`), durations other
//! than `?duration` compared with an expression free of it (or a
//! conjunction of such comparisons), `when` effects whose condition and
//! effect lie at different time points, conditions or effects without a
//! time, and state-trajectory constraints (see `durative`). Processes,
//! events and timed initial literals are refused as in sequential plans.

use std::collections::BTreeSet;

use pddl_parse::ast::{self, TimeSpec};

use super::apply::{EffectRecord, Operator, StepFailure};
use super::durative::{self, Scope, TimedEffect, Timeline};
use super::eval::{self, EvalError};
use super::explain::{self, FailedCondition};
use super::footprint::{self, DerivedReads, Footprint};
use super::print;
use super::state::State;
use super::world::{Bindings, World};
use super::{ModelError, Outcome, ValidationReport};
use crate::plan::Plan;

/// VAL's default separation of happenings in temporal plans.
pub const DEFAULT_EPSILON: f64 = 0.001;

/// Which happening of a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum HappeningKind {
    /// The start of a durative step.
    Start,
    /// The end of a durative step.
    End,
    /// An instantaneous step.
    Instant,
}

/// A step of a temporal plan, bound and taken apart.
struct Scheduled<'a> {
    body: Body<'a>,
    /// The parameters, and `?duration` for a durative step.
    bindings: Bindings,
    start: f64,
    /// `start` for an instantaneous step.
    end: f64,
}

enum Body<'a> {
    Instant(&'a ast::Action),
    Durative(Timeline<'a>),
}

#[derive(Clone, Copy, Debug)]
struct Happening {
    step_idx: usize,
    kind: HappeningKind,
    time: f64,
}

/// Happenings that count as simultaneous.
struct HappeningSet {
    /// The time of the earliest.
    time: f64,
    /// Ordered by step as written, then kind.
    happenings: Vec<Happening>,
}

/// Why validation stopped early.
enum Stop {
    /// A step failed (boxed: failures are large, and stops are rare).
    Step {
        step_idx: usize,
        failure: Box<StepFailure>,
    },
    /// Something the validator does not check (a phrase for
    /// [`ModelError::Temporal`]).
    Unsupported(String),
}

impl Stop {
    fn step(step_idx: usize, failure: StepFailure) -> Stop {
        match failure {
            StepFailure::Unsupported { construct } => Stop::Unsupported(construct),
            failure => Stop::Step {
                step_idx,
                failure: Box::new(failure),
            },
        }
    }

    /// `failure` at the happening `at`.
    fn at(at: &Happening, failure: StepFailure) -> Stop {
        match failure {
            StepFailure::Unsupported { construct } => Stop::Unsupported(construct),
            failure => Stop::step(
                at.step_idx,
                StepFailure::At {
                    kind: at.kind,
                    time: at.time,
                    failure: Box::new(failure),
                },
            ),
        }
    }
}

impl<'a> World<'a> {
    /// Whether `plan` is validated as a temporal plan (see the module doc).
    pub(super) fn is_temporal(&self, plan: &Plan) -> bool {
        let has_durative = self
            .domain
            .structures
            .iter()
            .any(|it| matches!(it, ast::Structure::Durative(_)));
        has_durative
            && plan.steps.iter().any(|step| {
                step.time.is_some()
                    || matches!(self.find_operator(&step.action), Ok(Operator::Durative(_)))
            })
    }

    /// Validates a temporal plan by its happenings (see the module doc).
    pub(super) fn validate_temporal(&self, plan: &Plan) -> ValidationReport {
        let mut state = match self.initial_state_but(true) {
            Ok(state) => state,
            Err(error) => return ValidationReport::new(Outcome::BadTask(error), 0),
        };
        let tils = match self.timed_literals() {
            Ok(tils) => tils,
            Err(error) => return ValidationReport::new(Outcome::BadTask(error), 0),
        };
        let mut pending_tils = tils.into_iter().peekable();
        if super::constraints::any(self) {
            let error =
                ModelError::Temporal("state-trajectory constraints (`:constraints`)".into());
            return ValidationReport::new(Outcome::BadTask(error), 0);
        }
        let steps = match self.schedule(plan) {
            Ok(steps) => steps,
            Err(stop) => return stopped(plan, stop, 0),
        };
        let derived = DerivedReads::of(self);
        let mut active: BTreeSet<usize> = BTreeSet::new();
        let mut lenient = super::apply::LenientStarts::default();
        let mut n_steps_done = 0;
        for set in happening_sets(&steps, self.epsilon) {
            // Timed literals before the set happen first; those in the set
            // (less than epsilon / 2 away) must not interfere with it.
            while let Some((time, _)) = pending_tils.peek() {
                if *time - set.time >= self.epsilon / 2.0 {
                    break;
                }
                let (time, record) = pending_tils.next().expect("peeked");
                let applied = self
                    .coincide(&state, &set, &steps, &record, time, &derived)
                    .and_then(|()| self.apply_literals(&state, record, &mut lenient, &set))
                    .and_then(|next| {
                        self.check_over_all(&next, &active, &steps, time)?;
                        Ok(next)
                    });
                match applied {
                    Ok(next) => state = next,
                    Err(stop) => return stopped(plan, stop, n_steps_done),
                }
            }
            let next = self
                .happen(plan, &state, &set, &steps, &derived, &mut lenient)
                .and_then(|next| {
                    for happening in &set.happenings {
                        match happening.kind {
                            HappeningKind::Start => active.insert(happening.step_idx),
                            HappeningKind::End => active.remove(&happening.step_idx),
                            HappeningKind::Instant => false,
                        };
                    }
                    self.check_over_all(&next, &active, &steps, set.time)?;
                    Ok(next)
                });
            match next {
                Ok(next) => state = next,
                Err(stop) => return stopped(plan, stop, n_steps_done),
            }
            n_steps_done += set
                .happenings
                .iter()
                .filter(|it| it.kind != HappeningKind::Start)
                .count();
        }
        // VAL applies every timed literal, those after the plan's last
        // happening too, before it checks the goal.
        let last = HappeningSet {
            time: f64::INFINITY,
            happenings: Vec::new(),
        };
        for (_, record) in pending_tils {
            match self.apply_literals(&state, record, &mut lenient, &last) {
                Ok(next) => state = next,
                Err(stop) => return stopped(plan, stop, n_steps_done),
            }
        }
        let makespan = steps.iter().map(|it| it.end).fold(0.0, f64::max);
        let n_steps = plan.steps.len();
        let outcome = self
            .goal_outcome(&state)
            .unwrap_or_else(|| self.valid(&state, n_steps, makespan));
        let mut report = ValidationReport::new(outcome, n_steps);
        report.final_state = Some(state);
        report.lenient_starts = lenient.into_iter().collect();
        report
    }

    /// The timed initial literals and fluents of `:init`, one record per
    /// time, in time order.
    fn timed_literals(&self) -> Result<Vec<(f64, EffectRecord)>, ModelError> {
        let no_bindings = Bindings::default();
        let mut res: Vec<(f64, EffectRecord)> = Vec::new();
        for element in &self.problem.init {
            let ast::InitKind::At(time, inner) = &element.kind else {
                continue;
            };
            let idx = match res.iter().position(|it| it.0 == time.value) {
                Some(idx) => idx,
                None => {
                    res.push((time.value, EffectRecord::default()));
                    res.len() - 1
                }
            };
            let record = &mut res[idx].1;
            match &inner.kind {
                ast::InitKind::Atom(atom) | ast::InitKind::Not(atom) => {
                    let ground = eval::ground_atom(atom, &no_bindings)
                        .map_err(|_| ModelError::NotGround(atom.predicate.text.clone()))?;
                    if matches!(inner.kind, ast::InitKind::Atom(_)) {
                        record.adds.push(ground);
                    } else {
                        record.deletes.push(ground);
                    }
                }
                ast::InitKind::Assign(fluent, expr) => {
                    let ground = eval::ground_fluent(fluent, &no_bindings)
                        .map_err(|_| ModelError::NotGround(fluent.function.text.clone()))?;
                    let value = eval::eval_num_expr(&State::default(), expr, &no_bindings)
                        .map_err(|source| ModelError::InitValue {
                            fluent: ground.to_string(),
                            source,
                        })?;
                    record.updates.push((ground, ast::AssignOp::Assign, value));
                }
                _ => {
                    return Err(ModelError::UnsupportedInit(
                        "this timed initial literal".to_string(),
                    ))
                }
            }
        }
        res.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(res)
    }

    /// Fails when a happening of `set` interferes with the timed literals
    /// `record` at `time` (they are in one happening set).
    fn coincide(
        &self,
        state: &State,
        set: &HappeningSet,
        steps: &[Scheduled<'_>],
        record: &EffectRecord,
        time: f64,
        derived: &DerivedReads,
    ) -> Result<(), Stop> {
        if (set.time - time).abs() >= self.epsilon / 2.0 {
            return Ok(());
        }
        let mut literals = Footprint::default();
        literals.add_writes(record);
        for happening in &set.happenings {
            let step = &steps[happening.step_idx];
            let Ok(effects) = self.effects(state, step, happening.kind) else {
                continue;
            };
            let print = self.footprint(state, step, happening.kind, &effects);
            if let Some(reason) = footprint::interference(&print, &literals, derived) {
                return Err(Stop::step(
                    happening.step_idx,
                    StepFailure::TimedLiteralInterference {
                        kind: happening.kind,
                        time: happening.time,
                        literal_time: time,
                        reason,
                    },
                ));
            }
        }
        Ok(())
    }

    /// The state after the timed literals `record` (the next set is `set`,
    /// whose first happening a failure is reported at).
    fn apply_literals(
        &self,
        state: &State,
        record: EffectRecord,
        lenient: &mut super::apply::LenientStarts,
        set: &HappeningSet,
    ) -> Result<State, Stop> {
        let fail = |failure: StepFailure| match set.happenings.first() {
            Some(first) => Stop::at(first, failure),
            None => Stop::Unsupported(format!("timed initial literals that fail: {failure}")),
        };
        let mut next = self.enact(state, record, lenient).map_err(fail)?;
        super::derived::close(self, &mut next).map_err(|error| fail(error.into()))?;
        Ok(next)
    }

    /// Binds every step and takes its durative action apart.
    fn schedule(&self, plan: &Plan) -> Result<Vec<Scheduled<'a>>, Stop> {
        let mut res = Vec::with_capacity(plan.steps.len());
        for (step_idx, step) in plan.steps.iter().enumerate() {
            let fail = |failure| Stop::step(step_idx, failure);
            let scheduled = match self.find_operator(&step.action).map_err(fail)? {
                Operator::Instant(action) => {
                    let bindings = self
                        .bind_parameters(&action.name, &action.parameters, step)
                        .map_err(fail)?;
                    let time = step.time.ok_or_else(|| fail(StepFailure::MissingTime))?;
                    Scheduled {
                        body: Body::Instant(action),
                        bindings,
                        start: time,
                        end: time,
                    }
                }
                Operator::Durative(action) => {
                    let bindings = self
                        .bind_parameters(&action.name, &action.parameters, step)
                        .map_err(fail)?;
                    let (Some(time), Some(duration)) = (step.time, step.duration) else {
                        return Err(fail(StepFailure::MissingTiming {
                            action: action.name.text.clone(),
                        }));
                    };
                    Scheduled {
                        body: Body::Durative(durative::split(action).map_err(Stop::Unsupported)?),
                        bindings: bindings.with_duration(duration),
                        start: time,
                        end: time + duration,
                    }
                }
            };
            res.push(scheduled);
        }
        Ok(res)
    }

    /// The state after the happening set `set` in `state`.
    fn happen(
        &self,
        plan: &Plan,
        state: &State,
        set: &HappeningSet,
        steps: &[Scheduled<'_>],
        derived: &DerivedReads,
        lenient: &mut super::apply::LenientStarts,
    ) -> Result<State, Stop> {
        let happenings = &set.happenings;
        // Effects are computed first: whether two happenings interfere
        // depends on what they would write, and an interference explains a
        // failing condition better than the condition does.
        let records: Vec<Result<EffectRecord, StepFailure>> = happenings
            .iter()
            .map(|it| self.effects(state, &steps[it.step_idx], it.kind))
            .collect();
        let footprints: Vec<Option<Footprint>> = happenings
            .iter()
            .zip(&records)
            .map(|(happening, record)| {
                let record = record.as_ref().ok()?;
                Some(self.footprint(state, &steps[happening.step_idx], happening.kind, record))
            })
            .collect();
        for (left_idx, left) in happenings.iter().enumerate() {
            for (right_idx, right) in happenings.iter().enumerate().skip(left_idx + 1) {
                let (Some(left_print), Some(right_print)) =
                    (&footprints[left_idx], &footprints[right_idx])
                else {
                    continue;
                };
                if left.step_idx == right.step_idx {
                    continue;
                }
                if let Some(reason) = footprint::interference(left_print, right_print, derived) {
                    return Err(Stop::step(
                        left.step_idx,
                        StepFailure::Interference {
                            kind: left.kind,
                            other_step_idx: right.step_idx,
                            other_step: plan.steps[right.step_idx].clone(),
                            other_kind: right.kind,
                            time: left.time,
                            reason,
                        },
                    ));
                }
            }
        }
        let mut next = state.clone();
        for (happening, record) in happenings.iter().zip(records) {
            self.check_happening(state, set, happening, &steps[happening.step_idx])?;
            let record = record.map_err(|failure| Stop::at(happening, failure))?;
            // Happenings that do not interfere write disjoint atoms and
            // fluents, or add to the same fluents: one after the other is
            // the same as all at once.
            next = self
                .enact(&next, record, lenient)
                .map_err(|failure| Stop::at(happening, failure))?;
        }
        if let Err(error) = super::derived::close(self, &mut next) {
            return Err(Stop::at(&happenings[0], error.into()));
        }
        Ok(next)
    }

    /// Checks the conditions of one happening in `state`, the state before
    /// its set.
    fn check_happening(
        &self,
        state: &State,
        set: &HappeningSet,
        happening: &Happening,
        step: &Scheduled<'_>,
    ) -> Result<(), Stop> {
        let step_idx = happening.step_idx;
        let timeline = match &step.body {
            Body::Instant(action) => {
                let Some(precondition) = &action.precondition else {
                    return Ok(());
                };
                let failures = self
                    .condition_failures(state, &Scope::default(), precondition, &step.bindings)
                    .map_err(Stop::Unsupported)?;
                if failures.is_empty() {
                    return Ok(());
                }
                return Err(Stop::at(
                    happening,
                    StepFailure::PreconditionFalse { failures },
                ));
            }
            Body::Durative(timeline) => timeline,
        };
        let spec = if happening.kind == HappeningKind::Start {
            if let Some(constraint) = timeline.duration {
                let failures = self
                    .condition_failures(state, &Scope::default(), constraint, &step.bindings)
                    .map_err(Stop::Unsupported)?;
                if !failures.is_empty() {
                    let duration = step.end - step.start;
                    let failure = StepFailure::DurationViolated { duration, failures };
                    return Err(Stop::step(step_idx, failure));
                }
            }
            let ends_here = set
                .happenings
                .iter()
                .any(|it| it.step_idx == step_idx && it.kind == HappeningKind::End);
            if ends_here {
                let failure = StepFailure::TooShort {
                    duration: step.end - step.start,
                    epsilon: self.epsilon,
                };
                return Err(Stop::step(step_idx, failure));
            }
            TimeSpec::AtStart
        } else {
            TimeSpec::AtEnd
        };
        let failures = self
            .timed_failures(state, timeline, spec, &step.bindings)
            .map_err(Stop::Unsupported)?;
        if failures.is_empty() {
            return Ok(());
        }
        let failure = StepFailure::TimedConditionFalse {
            spec,
            time: happening.time,
            failures,
        };
        Err(Stop::step(step_idx, failure))
    }

    /// Checks the `over all` conditions of the steps running after a set at
    /// `time`, in `state`, the state after it.
    fn check_over_all(
        &self,
        state: &State,
        active: &BTreeSet<usize>,
        steps: &[Scheduled<'_>],
        time: f64,
    ) -> Result<(), Stop> {
        for &step_idx in active {
            let step = &steps[step_idx];
            let Body::Durative(timeline) = &step.body else {
                continue;
            };
            let failures = self
                .timed_failures(state, timeline, TimeSpec::OverAll, &step.bindings)
                .map_err(Stop::Unsupported)?;
            if !failures.is_empty() {
                let failure = StepFailure::TimedConditionFalse {
                    spec: TimeSpec::OverAll,
                    time,
                    failures,
                };
                return Err(Stop::step(step_idx, failure));
            }
        }
        Ok(())
    }

    /// The failing parts of the conditions of `timeline` at `spec`.
    fn timed_failures(
        &self,
        state: &State,
        timeline: &Timeline<'_>,
        spec: TimeSpec,
        bindings: &Bindings,
    ) -> Result<Vec<FailedCondition>, String> {
        let mut res = Vec::new();
        for condition in timeline.conditions(spec) {
            res.extend(self.condition_failures(state, &condition.scope, condition.gd, bindings)?);
        }
        Ok(res)
    }

    /// The failing parts of `gd` in `state`, once per binding of `scope`.
    /// A condition that cannot be evaluated fails with the reason; `Err`
    /// names a construct the validator does not evaluate.
    fn condition_failures(
        &self,
        state: &State,
        scope: &Scope<'_>,
        gd: &ast::Gd,
        bindings: &Bindings,
    ) -> Result<Vec<FailedCondition>, String> {
        let mut res = Vec::new();
        for instance in scope.instances(self, bindings) {
            let failures = eval::truth(self, state, gd, &instance).and_then(|truth| {
                if truth.is_true() {
                    Ok(Vec::new())
                } else {
                    explain::failures(self, state, gd, &instance)
                }
            });
            match failures {
                Ok(failures) => res.extend(failures),
                Err(EvalError::Unsupported(construct)) => return Err(construct),
                Err(error) => res.push(FailedCondition {
                    condition: print::gd(gd, &instance),
                    reason: error.to_string(),
                }),
            }
        }
        Ok(res)
    }

    /// What one happening changes, computed in `state`.
    fn effects(
        &self,
        state: &State,
        step: &Scheduled<'_>,
        kind: HappeningKind,
    ) -> Result<EffectRecord, StepFailure> {
        let mut res = EffectRecord::default();
        match &step.body {
            Body::Instant(action) => {
                if let Some(effect) = &action.effect {
                    self.collect_effects(state, effect, &step.bindings, &mut res)?;
                }
            }
            Body::Durative(timeline) => {
                for timed in timed_effects(timeline, kind) {
                    for instance in timed.scope.instances(self, &step.bindings) {
                        if self.guards_hold(state, timed, &instance)? {
                            self.collect_effects(state, timed.effect, &instance, &mut res)?;
                        }
                    }
                }
            }
        }
        Ok(res)
    }

    /// Whether the `when` conditions around `timed` hold in `state`.
    fn guards_hold(
        &self,
        state: &State,
        timed: &TimedEffect<'_>,
        bindings: &Bindings,
    ) -> Result<bool, EvalError> {
        for guard in &timed.guards {
            if !eval::truth(self, state, guard, bindings)?.is_true() {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// What one happening reads and writes; `record` holds its effects.
    fn footprint(
        &self,
        state: &State,
        step: &Scheduled<'_>,
        kind: HappeningKind,
        record: &EffectRecord,
    ) -> Footprint {
        let mut res = Footprint::default();
        res.add_writes(record);
        let bindings = &step.bindings;
        let timeline = match &step.body {
            Body::Instant(action) => {
                if let Some(precondition) = &action.precondition {
                    res.add_condition(self, precondition, bindings);
                }
                if let Some(effect) = &action.effect {
                    res.add_effect_reads(self, state, effect, bindings);
                }
                return res;
            }
            Body::Durative(timeline) => timeline,
        };
        let spec = if kind == HappeningKind::Start {
            if let Some(constraint) = timeline.duration {
                res.add_condition(self, constraint, bindings);
            }
            TimeSpec::AtStart
        } else {
            TimeSpec::AtEnd
        };
        for condition in timeline.conditions(spec) {
            for instance in condition.scope.instances(self, bindings) {
                res.add_condition(self, condition.gd, &instance);
            }
        }
        for timed in timed_effects(timeline, kind) {
            for instance in timed.scope.instances(self, bindings) {
                for guard in &timed.guards {
                    res.add_condition(self, guard, &instance);
                }
                if self.guards_hold(state, timed, &instance).unwrap_or(false) {
                    res.add_effect_reads(self, state, timed.effect, &instance);
                }
            }
        }
        res
    }
}

/// The effects of `timeline` at its start or its end.
fn timed_effects<'t, 'a>(timeline: &'t Timeline<'a>, kind: HappeningKind) -> &'t [TimedEffect<'a>] {
    if kind == HappeningKind::Start {
        &timeline.start_effects
    } else {
        &timeline.end_effects
    }
}

/// The happenings of `steps` grouped into sets, in time order.
fn happening_sets(steps: &[Scheduled<'_>], epsilon: f64) -> Vec<HappeningSet> {
    let mut happenings: Vec<Happening> = Vec::with_capacity(2 * steps.len());
    for (step_idx, step) in steps.iter().enumerate() {
        let happening = |kind, time| Happening {
            step_idx,
            kind,
            time,
        };
        match step.body {
            Body::Instant(_) => happenings.push(happening(HappeningKind::Instant, step.start)),
            Body::Durative(_) => {
                happenings.push(happening(HappeningKind::Start, step.start));
                happenings.push(happening(HappeningKind::End, step.end));
            }
        }
    }
    happenings.sort_by(|left, right| left.time.total_cmp(&right.time));
    let mut res: Vec<HappeningSet> = Vec::new();
    for happening in happenings {
        match res.last_mut() {
            Some(set)
                if happening.time == set.time || happening.time - set.time < epsilon / 2.0 =>
            {
                set.happenings.push(happening)
            }
            _ => res.push(HappeningSet {
                time: happening.time,
                happenings: vec![happening],
            }),
        }
    }
    for set in &mut res {
        set.happenings.sort_by_key(|it| (it.step_idx, it.kind));
    }
    res
}

/// The report for validation stopped by `stop` after `n_steps_done` steps.
fn stopped(plan: &Plan, stop: Stop, n_steps_done: usize) -> ValidationReport {
    let outcome = match stop {
        Stop::Step { step_idx, failure } => Outcome::StepFailed {
            step_idx,
            step: plan.steps[step_idx].clone(),
            failure: *failure,
        },
        Stop::Unsupported(construct) => Outcome::BadTask(ModelError::Temporal(construct)),
    };
    ValidationReport::new(outcome, n_steps_done)
}
