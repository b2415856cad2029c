//! Algorithm 1 on a success: confirming or rejecting temporary
//! refinements, dropping refined bounds a success contradicts, and
//! Algorithm 4's revert to the last confirmed knowledge.

use std::collections::BTreeSet;

use super::verdict::{widened_handle, Contradiction};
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
        let learned_targets: BTreeSet<BoundTarget> = self
            .knowledge
            .learned
            .iter()
            .flat_map(|it| {
                it.precondition
                    .init
                    .iter()
                    .cloned()
                    .map(BoundTarget::InitFluent)
            })
            .collect();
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
