//! Algorithm 1 on a success: confirming or rejecting temporary
//! refinements, dropping refined bounds a success contradicts, and
//! Algorithm 4's revert to the last confirmed knowledge.

use std::collections::BTreeSet;

use super::verdict::{widened_handle, Contradiction, PendingCheck};
use super::*;

impl Adkra {
    /// On a success: confirm the temporary refinements of this action whose
    /// refined constraint admits the success, reject (and revert) the ones it
    /// contradicts.
    pub(super) fn validate_pending(
        &mut self,
        action: ActionId,
        execution: &Execution,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let table = self.attributes[action].clone();
        let values = self.values(&table, execution);
        let values_by_id: BTreeMap<AttributeId, f64> = table
            .attribute_names
            .iter()
            .zip(&values)
            .filter_map(|(name, value)| Some((self.attribute_ids.get(name)?, (*value)?)))
            .collect();
        let value_of = |id: &AttributeId| values_by_id.get(id).copied();
        let mut contradicted = false;
        let mut idx = 0;
        while idx < self.pending.len() {
            if self.pending[idx].action != action {
                idx += 1;
                continue;
            }
            let pending = &self.pending[idx];
            let Some(value) = value_of(&pending.attribute) else {
                idx += 1;
                continue;
            };
            let master = pending.check.master().and_then(|it| value_of(&it));
            let Some(admitted) = pending.check.admits(value, master) else {
                idx += 1;
                continue;
            };
            let pending = self.pending.remove(idx);
            let status = if admitted {
                RefinementStatus::Confirmed
            } else {
                contradicted = true;
                RefinementStatus::Rejected
            };
            if let Some(ledger) = &mut self.ledger {
                for id in &pending.refinement_ids {
                    ledger.set_status(*id, status);
                }
            }
            let mut report = pending.report.clone();
            report.status = status;
            report.reason = if admitted {
                format!(
                    "confirmed by the success of execution {}",
                    describe_id(execution.id)
                )
            } else {
                format!(
                    "rejected: execution {} succeeded with `{}` = {value}, outside the refined bound",
                    describe_id(execution.id),
                    self.attribute_ids.name(pending.attribute)
                )
            };
            if admitted {
                self.confirm(&pending);
            }
            self.reports.push(report.clone());
            events.push(Event::Refinement(report));
        }
        if contradicted {
            self.revert(events)?;
        }
        Ok(())
    }

    /// A success that a refined bound excludes (by more than the resolution)
    /// shows the refinement went too far, even a confirmed one (experience
    /// recorded under other knowledge arrives in any order): the bound goes
    /// back to its input value, its refinements are rejected, and the result
    /// is stored as a new confirmed KB version. Learned coefficients are left
    /// alone: the line was fitted with a margin from all successes then known.
    pub(super) fn drop_contradicted(
        &mut self,
        action: ActionId,
        execution: &Execution,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let table = self.attributes[action].clone();
        let values = self.values(&table, execution);
        let grounding = Grounding::new(&table, &execution.args)?;
        let state = self.execution_state(execution);
        let learned_targets = self.learned_init_targets();
        let mut dropped = Vec::new();
        for constraint in &table.constraints {
            let Some(value) = values[constraint.attribute.0] else {
                continue;
            };
            let Some(ground) = constraint.ground_bound(&table.action, &grounding, &state) else {
                continue;
            };
            if !self.knowledge.bounds.contains_key(&ground.target)
                || learned_targets.contains(&ground.target)
            {
                continue;
            }
            let attribute = &table.attribute_names[constraint.attribute.0];
            let noise = if self.config.learner == LearnerKind::Paper {
                self.noise_margin(&table, constraint.attribute)
            } else {
                0.0
            };
            let contradiction = Contradiction {
                kind: constraint.kind(),
                bound: ground.bound_value,
                value,
                resolution: self.config.resolution_of(attribute),
                noise,
            };
            if let Some(widened) = contradiction.widened() {
                dropped.push((
                    ground,
                    value,
                    attribute.clone(),
                    constraint.describe(attribute),
                    widened,
                    constraint.kind(),
                ));
            }
        }
        if dropped.is_empty() {
            return Ok(());
        }
        for (ground, value, attribute, constraint, widened, kind) in dropped {
            let Some(input_value) = apply::bound_value(
                &self.original_domain,
                &self.original_problem,
                &ground.target,
            ) else {
                continue;
            };
            let new_handle = widened_handle(
                kind,
                ground.handle_value,
                ground.bound_value,
                widened,
                input_value,
            );
            if new_handle == input_value {
                self.knowledge.bounds.remove(&ground.target);
                self.confirmed.bounds.remove(&ground.target);
            } else {
                self.knowledge
                    .bounds
                    .insert(ground.target.clone(), new_handle);
                self.confirmed
                    .bounds
                    .insert(ground.target.clone(), new_handle);
            }
            self.pending
                .retain(|it| !it.targets.contains(&ground.target));
            let ids = match &mut self.ledger {
                Some(ledger) => ledger.reject_refinements_of(&ground.target),
                None => Vec::new(),
            };
            let report = RefinementReport {
                execution: execution.id.map(|it| it.0),
                action: table.action.clone(),
                args: execution.args.clone(),
                attribute: attribute.clone(),
                value,
                kind: AnomalyKind::Point,
                constraint,
                bound: ground.target.store_name(),
                old_value: Some(ground.handle_value),
                new_value: new_handle,
                learned_value: widened,
                status: RefinementStatus::Rejected,
                reason: format!(
                    "contradicted by the success of execution {} with `{attribute}` = {value}: widened to admit it",
                    describe_id(execution.id)
                ),
                refinement: ids.last().map(|it| it.0),
                estimate: None,
            };
            self.reports.push(report.clone());
            events.push(Event::Refinement(report));
        }
        self.rebuild()?;
        let bounds = self.kb_bounds();
        if let Some(ledger) = &mut self.ledger {
            ledger.create_kb_version(
                &bounds,
                "refined bounds contradicted by a success, widened to admit it",
                self.pending.is_empty(),
            )?;
        }
        Ok(())
    }

    /// Adds a confirmed refinement's change to the confirmed knowledge.
    /// The `:init` fluents of the preconditions ADKRA learned: bounds that
    /// are its own, never judged or refitted as the domain's.
    pub(super) fn learned_init_targets(&self) -> BTreeSet<BoundTarget> {
        self.knowledge
            .learned
            .iter()
            .flat_map(|it| {
                it.precondition
                    .init
                    .iter()
                    .cloned()
                    .map(BoundTarget::InitFluent)
            })
            .collect()
    }

    fn confirm(&mut self, pending: &Pending) {
        if let Some(learned) = &pending.learned {
            if !self.confirmed.learned.contains(learned) {
                self.confirmed.learned.push(learned.clone());
            }
        }
        for target in &pending.targets {
            if let Some(value) = self.knowledge.bounds.get(target) {
                self.confirmed.bounds.insert(target.clone(), *value);
            }
        }
        if self.pending.is_empty() && self.confirmed == self.knowledge {
            if let Some(ledger) = &mut self.ledger {
                ledger.confirm_current();
            }
        }
    }

    /// Algorithm 4's revert: back to the last confirmed knowledge.
    pub(super) fn revert(&mut self, events: &mut Vec<Event>) -> Result<(), AdkraError> {
        // Temporary refinements made after the confirmed knowledge go with it.
        for pending in std::mem::take(&mut self.pending) {
            if let Some(ledger) = &mut self.ledger {
                for id in &pending.refinement_ids {
                    ledger.set_status(*id, RefinementStatus::Rejected);
                }
            }
            let mut report = pending.report;
            report.status = RefinementStatus::Rejected;
            report.reason = "rejected: reverted to the last confirmed knowledge".into();
            self.reports.push(report.clone());
            events.push(Event::Refinement(report));
        }
        let at_confirmed = self.ledger.as_ref().is_none_or(Ledger::at_confirmed);
        if self.knowledge == self.confirmed && at_confirmed {
            return Ok(());
        }
        self.knowledge = self.confirmed.clone();
        self.rebuild()?;
        let mut kb_version = None;
        let bounds = self.kb_bounds();
        if let Some(ledger) = &mut self.ledger {
            // The confirmed knowledge is a stored version unless confirmations
            // arrived out of order; then it is stored as a new version.
            let stored = match ledger.confirmed {
                Some(confirmed) if ledger.bounds_of(confirmed) == Some(&bounds) => Some(confirmed),
                _ => None,
            };
            let id = match stored {
                Some(confirmed) => ledger.revert_to(confirmed),
                None => ledger.create_kb_version(
                    &bounds,
                    "revert to the last confirmed knowledge",
                    true,
                )?,
            };
            kb_version = Some(id.0);
        }
        events.push(Event::Reverted { kb_version });
        Ok(())
    }
}

/// A bound the estimate learner re-fits after a success.
struct Refit {
    constraint_idx: usize,
    ground: crate::attributes::GroundBound,
    attribute: String,
    value: f64,
    estimate: learn::Estimate,
    new_handle: f64,
    new_bound: f64,
    tolerance: f64,
    n_successes: usize,
    n_failures: usize,
    execution_sd: f64,
}

impl Adkra {
    /// The failures that speak about the bound of constraint
    /// `constraint_idx`: every recorded failure of the action (those of a
    /// pass without ADKRA included) read near or beyond the successes'
    /// edge on the bound's side (within four of the readings' deviations,
    /// or beyond every success when readings are exact), unless another
    /// precondition of the action, as it stands now, excludes it (its cause
    /// is known). Only the failures the detector refined were used before:
    /// with noise that kept the failures read inside the successes' range
    /// out, and the fit sat beyond the true edge.
    pub(super) fn bound_evidence(
        &self,
        table: &ActionAttributes,
        constraint_idx: usize,
        column: &[f64],
        target: &BoundTarget,
    ) -> Vec<f64> {
        let constraint = &table.constraints[constraint_idx];
        let attribute = &table.attribute_names[constraint.attribute.0];
        let floor = self.sensor_noise_of(attribute) / 2.0;
        let execution_sd = self.config.margin_of(attribute) / 2.0;
        let resolution = self.config.resolution_of(attribute);
        // Exact readings: a failure beyond every success is certain
        // evidence, and one among them has another cause; the failures
        // refined on the bound are the version space, which meets every
        // noise-free target, and the history's failures (a curved success
        // region's, a missing relationship's) would only cut the bound to
        // the last success.
        if floor == 0.0 && execution_sd == 0.0 {
            return self
                .experience
                .bound_failures
                .get(target)
                .cloned()
                .unwrap_or_default();
        }
        let band = 4.0 * (floor.powi(2) + execution_sd.powi(2)).sqrt() + resolution;
        let upper = matches!(constraint.kind(), BoundKind::Upper { .. });
        let edge = if upper {
            column.iter().copied().fold(f64::NEG_INFINITY, f64::max) - band
        } else {
            column.iter().copied().fold(f64::INFINITY, f64::min) + band
        };
        let mut res = Vec::new();
        for failure in self.experience.failures_of(table.id) {
            let values = self.values(table, failure);
            let Some(value) = values[constraint.attribute.0] else {
                continue;
            };
            let near = if upper { value > edge } else { value < edge };
            if !near {
                continue;
            }
            let Ok(grounding) = Grounding::new(table, &failure.args) else {
                continue;
            };
            let state = self.execution_state(failure);
            // A learned relationship that excludes the failure, or nearly
            // does, accounts for it: in the collective fault the failures
            // at long distances are the angle's limit rising with the
            // distance, and counted for `maxdis` they cut it 1.5 cm short
            // of where the robot reaches (seed 4: 21.2 cm, and every task
            // beyond refused).
            if self
                .ground_lines(table, failure)
                .iter()
                .any(|it| it.explains())
            {
                continue;
            }
            let explained = table.constraints.iter().enumerate().any(|(idx, other)| {
                if idx == constraint_idx || other.kind() == BoundKind::Equal {
                    return false;
                }
                let (Some(other_value), Some(ground)) = (
                    values[other.attribute.0],
                    other.ground_bound(&table.action, &grounding, &state),
                ) else {
                    return false;
                };
                !learn::planner_admits(other.kind(), other_value, ground.bound_value)
            });
            if !explained {
                res.push(value);
            }
        }
        res
    }

    /// The estimate learner after an execution: every bound of the action
    /// is fitted to all the evidence ([`Adkra::bound_evidence`] and every
    /// success), and moved where the fit says, never past its input value.
    /// After a success only bounds it can move are fitted (it is read near
    /// or beyond the bound, or beyond every earlier success). What a noisy
    /// failure took is given back this way, and a success beyond the
    /// bound moves it only as far as the evidence as a whole says, not to
    /// the reading (rule "widen, never reset" for the other learners); a
    /// bound the detector never blamed is still refined when the history's
    /// failures show it wrong.
    pub(super) fn reestimate(
        &mut self,
        action: ActionId,
        execution: &Execution,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let table = self.attributes[action].clone();
        let values = self.values(&table, execution);
        let grounding = Grounding::new(&table, &execution.args)?;
        let state = self.execution_state(execution);
        let td = self.td_rows(&table);
        let learned_targets = self.learned_init_targets();
        let mut refits = Vec::new();
        let mut give_backs = Vec::new();
        for (constraint_idx, constraint) in table.constraints.iter().enumerate() {
            let kind = constraint.kind();
            let Some(value) = values[constraint.attribute.0] else {
                continue;
            };
            let Some(ground) = constraint.ground_bound(&table.action, &grounding, &state) else {
                continue;
            };
            if kind == BoundKind::Equal || learned_targets.contains(&ground.target) {
                continue;
            }
            let attribute = table.attribute_names[constraint.attribute.0].clone();
            let column = td.columns[constraint.attribute.0].values();
            let failures = self.bound_evidence(&table, constraint_idx, column, &ground.target);
            if failures.is_empty() {
                // Nothing holds a fitted bound where it is any more (a
                // learned relationship accounts for its failures): it goes
                // back to its input value.
                if self.fits.contains_key(&ground.target) {
                    give_backs.push((constraint_idx, ground, attribute, value));
                }
                continue;
            }
            let failures = &failures;
            let floor = self.sensor_noise_of(&attribute) / 2.0;
            let execution_sd = self.config.margin_of(&attribute) / 2.0;
            let resolution = self.config.resolution_of(&attribute);
            let upper = matches!(kind, BoundKind::Upper { .. });
            let reach = 4.0 * (floor + execution_sd) + resolution;
            let near = if upper {
                value > ground.bound_value - reach
            } else {
                value < ground.bound_value + reach
            };
            let extreme = if upper {
                column.iter().all(|it| *it <= value)
            } else {
                column.iter().all(|it| *it >= value)
            };
            if execution.outcome == Outcome::Succeeded && !(near || extreme) {
                continue;
            }
            let Some(estimate) = learn::estimate::estimate(&learn::Evidence {
                kind,
                successes: column,
                failures,
                noise_floor: floor,
            }) else {
                continue;
            };
            // A threshold the readings only scatter about has the sensors'
            // spread; a wide, soft one (failures growing more frequent
            // along an attribute that only correlates with their cause,
            // as a missing relationship makes them) or one chance explains
            // is no bound to move.
            if !estimate.is_sharp(floor, execution_sd, resolution, spread(column))
                || estimate.support < learn::estimate::SIGNIFICANT_SUPPORT
            {
                continue;
            }
            let Some(input_value) = apply::bound_value(
                &self.original_domain,
                &self.original_problem,
                &ground.target,
            ) else {
                continue;
            };
            let planned = learn::planning_bound(kind, &estimate, execution_sd);
            // The fault was at the input value: a fit never goes past it.
            let new_handle = widened_handle(
                kind,
                ground.handle_value,
                ground.bound_value,
                planned,
                input_value,
            );
            let new_bound = ground.bound_value + (new_handle - ground.handle_value);
            // Moves smaller than a tenth of the execution noise are churn.
            if (new_bound - ground.bound_value).abs() <= resolution.max(0.1 * execution_sd) {
                continue;
            }
            refits.push(Refit {
                constraint_idx,
                ground,
                attribute,
                value,
                tolerance: (estimate.value - planned).abs() + 2.0 * estimate.sd + resolution,
                estimate,
                new_handle,
                new_bound,
                n_successes: column.len(),
                n_failures: failures.len(),
                execution_sd,
            });
        }
        for (constraint_idx, ground, attribute, value) in give_backs {
            self.give_back(
                &table,
                execution,
                constraint_idx,
                ground,
                attribute,
                value,
                events,
            )?;
        }
        for refit in refits {
            // A failure the refit now excludes is blamed on the attribute,
            // as the detection reports it (rule "execution margin" does the
            // same): with noise such a failure is read inside the
            // successes' range and no detector calls it an anomaly.
            let kind = table.constraints[refit.constraint_idx].kind();
            if execution.outcome == Outcome::Failed
                && !learn::planner_admits(kind, refit.value, refit.new_bound)
            {
                blame(events, execution, &refit.attribute, refit.value);
            }
            self.apply_refit(&table, execution, refit, events)?;
        }
        Ok(())
    }

    /// A fitted bound that nothing holds any more back at its input value,
    /// as a temporary refinement (the next success confirms it; a failure
    /// beyond it is evidence for a new fit); a temporary refinement of the
    /// same bound is superseded.
    #[allow(clippy::too_many_arguments)]
    fn give_back(
        &mut self,
        table: &ActionAttributes,
        execution: &Execution,
        constraint_idx: usize,
        ground: crate::attributes::GroundBound,
        attribute: String,
        value: f64,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let target = ground.target.clone();
        let Some(input_value) =
            apply::bound_value(&self.original_domain, &self.original_problem, &target)
        else {
            return Ok(());
        };
        self.fits.remove(&target);
        if (input_value - ground.handle_value).abs() <= f64::EPSILON * input_value.abs().max(1.0) {
            return Ok(());
        }
        self.supersede_pending(&target, events);
        let constraint = &table.constraints[constraint_idx];
        let kind = constraint.kind();
        let new_bound = ground.bound_value + (input_value - ground.handle_value);
        let mut report = RefinementReport {
            execution: execution.id.map(|it| it.0),
            action: table.action.clone(),
            args: execution.args.clone(),
            attribute: attribute.clone(),
            value,
            kind: AnomalyKind::Point,
            constraint: constraint.describe(&attribute),
            bound: target.store_name(),
            old_value: Some(ground.handle_value),
            new_value: input_value,
            learned_value: new_bound,
            status: RefinementStatus::Temporary,
            reason: format!(
                "estimate learner, after execution {}: no failure holds the bound of `{attribute}` any more (a learned relationship accounts for them), so it goes back to its input value",
                describe_id(execution.id)
            ),
            refinement: None,
            estimate: None,
        };
        let spec = spec_of(&report, execution.id);
        let mut ids = Vec::new();
        if let Some(ledger) = &mut self.ledger {
            let note = format!("give back {} of {}", report.bound, report.action);
            for applied in ledger.apply_refinements(std::slice::from_ref(&spec), &note)? {
                report.refinement = Some(applied.refinement.0);
                ids.push(applied.refinement);
                ledger.track(&target, applied.refinement);
            }
        }
        self.knowledge.bounds.remove(&target);
        self.rebuild()?;
        self.pending.push(Pending {
            action: table.id,
            report: report.clone(),
            refinement_ids: ids,
            attribute: self.attribute_ids.intern(&attribute),
            targets: vec![target],
            learned: None,
            check: PendingCheck::Bound {
                kind,
                bound: new_bound,
                resolution: self.config.resolution_of(&attribute),
            },
        });
        self.reports.push(report.clone());
        events.push(Event::Refinement(report));
        Ok(())
    }

    /// Rejects the temporary refinements of `target`: a newer one holds
    /// their evidence too.
    pub(super) fn supersede_pending(&mut self, target: &BoundTarget, events: &mut Vec<Event>) {
        let mut idx = 0;
        while idx < self.pending.len() {
            if !self.pending[idx].targets.contains(target) {
                idx += 1;
                continue;
            }
            let pending = self.pending.remove(idx);
            if let Some(ledger) = &mut self.ledger {
                for id in &pending.refinement_ids {
                    ledger.set_status(*id, RefinementStatus::Rejected);
                }
            }
            let mut report = pending.report;
            report.status = RefinementStatus::Rejected;
            report.reason = "rejected: superseded by a fit to more evidence".into();
            self.reports.push(report.clone());
            events.push(Event::Refinement(report));
        }
    }

    /// A refit as a temporary refinement (Algorithm 4): the next success
    /// confirms it, one it excludes rejects it; a temporary refinement of
    /// the same bound is superseded (rejected: the new fit holds its
    /// evidence too).
    fn apply_refit(
        &mut self,
        table: &ActionAttributes,
        execution: &Execution,
        refit: Refit,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let target = refit.ground.target.clone();
        self.supersede_pending(&target, events);
        let constraint = &table.constraints[refit.constraint_idx];
        let kind = constraint.kind();
        let estimate = refit.estimate;
        let mut report = RefinementReport {
            execution: execution.id.map(|it| it.0),
            action: table.action.clone(),
            args: execution.args.clone(),
            attribute: refit.attribute.clone(),
            value: refit.value,
            kind: AnomalyKind::Point,
            constraint: constraint.describe(&refit.attribute),
            bound: target.store_name(),
            old_value: Some(refit.ground.handle_value),
            new_value: refit.new_handle,
            learned_value: refit.new_bound,
            status: RefinementStatus::Temporary,
            reason: format!(
                "estimate learner, refit after the success of execution {}: boundary {:.3} of `{}` (95% interval {:.3} to {:.3}, reading noise sd {:.3}) from {} successes and {} failures",
                describe_id(execution.id),
                estimate.value,
                refit.attribute,
                estimate.interval.0,
                estimate.interval.1,
                estimate.sd,
                refit.n_successes,
                refit.n_failures
            ),
            refinement: None,
            estimate: Some(Box::new(estimate)),
        };
        let spec = spec_of(&report, execution.id);
        let mut ids = Vec::new();
        if let Some(ledger) = &mut self.ledger {
            let note = format!("refit {} of {}", report.bound, report.action);
            for applied in ledger.apply_refinements(std::slice::from_ref(&spec), &note)? {
                report.refinement = Some(applied.refinement.0);
                ids.push(applied.refinement);
                ledger.track(&target, applied.refinement);
            }
        }
        self.knowledge
            .bounds
            .insert(target.clone(), refit.new_handle);
        let fit = learn::explore::FittedBound {
            kind,
            estimate,
            execution_sd: refit.execution_sd,
        };
        let handle_offset = refit.ground.handle_value - refit.ground.bound_value;
        self.fits.insert(
            target.clone(),
            Fit {
                action: table.id,
                bound: fit,
                handle_offset,
            },
        );
        self.rebuild()?;
        self.pending.push(Pending {
            action: table.id,
            report: report.clone(),
            refinement_ids: ids,
            attribute: self.attribute_ids.intern(&refit.attribute),
            targets: vec![target],
            learned: None,
            check: PendingCheck::Bound {
                kind,
                bound: refit.new_bound,
                resolution: refit.tolerance,
            },
        });
        self.reports.push(report.clone());
        events.push(Event::Refinement(report));
        Ok(())
    }
}

/// A failure this likely on a fitted bound (read within one spread of its
/// boundary, or beyond it; the readings' spread, see
/// [`learn::explore::FittedBound::reading_failure_probability`]) is that
/// bound's evidence, and is blamed on its attribute (rule "fitted blame"),
/// and so is a less likely one where the fit finds few failures of other
/// causes, so that the bound is still the likelier cause
/// ([`learn::Estimate::blame_threshold`]).
const BLAME: f64 = 0.16;

impl Adkra {
    /// Rule "fitted blame" (the estimate learner, noisy readings): a failure
    /// read where a fitted bound of its action gives it at least [`BLAME`]
    /// probability
    /// is reported as found on that bound's attribute. With noise such a
    /// failure is read among the successes, no detector calls it an
    /// anomaly, yet the fit counts it against the bound (noisy angle
    /// experiment: grips read at -15 deg that failed because `goto` ended
    /// long, which the angle's limit at 18 cm, -14.8 deg, moves with).
    pub(super) fn blame_fitted(
        &self,
        action: ActionId,
        execution: &Execution,
        events: &mut [Event],
    ) {
        let table = &self.attributes[action];
        for (attribute_idx, value, fit) in self.fitted_readings(table, execution) {
            // Exact readings: the detectors' verdict stands alone.
            let attribute = &table.attribute_names[attribute_idx.0];
            let noisy = self.noisy_attribute(attribute);
            let threshold = BLAME.min(fit.bound.estimate.blame_threshold());
            if noisy && fit.bound.reading_failure_probability(value) >= threshold {
                blame(events, execution, attribute, value);
            }
        }
    }
}

/// The range of readings.
pub(super) fn spread(column: &[f64]) -> f64 {
    let min = column.iter().copied().fold(f64::INFINITY, f64::min);
    let max = column.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if min.is_finite() && max.is_finite() {
        max - min
    } else {
        0.0
    }
}

/// The anomalies of the detection reported for the failed `execution`,
/// the latest if there are several.
pub(super) fn reported_anomalies<'a>(
    events: &'a mut [Event],
    execution: &Execution,
) -> Option<&'a mut Vec<AnomalyReport>> {
    let id = execution.id.map(|it| it.0);
    events.iter_mut().rev().find_map(|event| match event {
        Event::Detected {
            execution,
            anomalies,
            ..
        } if *execution == id => Some(anomalies),
        _ => None,
    })
}

/// Adds `attribute` to the detection reported for the failed `execution`.
fn blame(events: &mut [Event], execution: &Execution, attribute: &str, value: f64) {
    if let Some(anomalies) = reported_anomalies(events, execution) {
        if !anomalies.iter().any(|it| it.attribute == attribute) {
            anomalies.push(AnomalyReport {
                attribute: attribute.to_owned(),
                value,
                partner: None,
                score: 0.0,
                kind: AnomalyKind::Point,
            });
        }
    }
}
