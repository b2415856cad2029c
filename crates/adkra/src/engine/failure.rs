//! Algorithm 1 on a failure: detection and the refinement rule, then
//! learning and Algorithm 4 for a point anomaly (a bound); a collective one
//! goes to `pair.rs`.

use planner::validate::State;

use super::pair::{PairEnd, PairFailure};
use super::point::{execution_margin, Outlier};
use super::*;

impl Adkra {
    /// Returns the pair whose learned limit this failure refitted, if any.
    pub(super) fn on_failure(
        &mut self,
        action: ActionId,
        execution: &Execution,
        events: &mut Vec<Event>,
    ) -> Result<Option<(AttributeId, AttributeId)>, AdkraError> {
        let id = execution.id.map(|it| it.0);
        let table = self.attributes[action].clone();
        let td = self.td_rows(&table);
        if td.rows.is_empty() {
            events.push(Event::NotRefined {
                execution: id,
                action: table.action.clone(),
                reason: format!(
                    "no successful execution of `{}` yet: the training data is empty",
                    table.action
                ),
            });
            return Ok(None);
        }
        let failed = self.values(&table, execution);
        let resolution: Vec<f64> = table
            .attribute_names
            .iter()
            .map(|it| self.config.resolution_of(it))
            .collect();
        let noise: Vec<f64> = table
            .attribute_names
            .iter()
            .map(|it| self.sensor_noise_of(it))
            .collect();
        let input = DetectionInput {
            td_rows: &td.rows,
            kept: &td.columns,
            failed: &failed,
            resolution: &resolution,
            noise: &noise,
        };
        let anomalies = detect::detector(&self.config).detect(&input);
        let grounding = Grounding::new(&table, &execution.args)?;
        let state = self.execution_state(execution);
        let graph = self.graph(&table)?;
        let ranked = graph.rank(&anomalies, |anomaly| match anomaly.kind {
            AnomalyKind::Collective => true,
            AnomalyKind::Point => self
                .point_target(&table, &grounding, &state, &input, anomaly)
                .is_some(),
        });
        // Rule "execution margin" without an anomaly: with noise the
        // successes' readings overlap the failures' near a bound, so a
        // failure read just past the bound it was planned inside is no
        // anomaly to the detector, yet it shows the bound lacks the margin;
        // the attribute is reported as found, as the refinement blames it.
        let margin = if ranked.is_empty() {
            self.margin_target(&table, &grounding, &state, &failed)
        } else {
            None
        };
        // The estimate learner under noise: a failure read where a learned
        // limit accounts for it (beyond it, or within its spread) is the
        // limit's evidence, not a bound's; it is blamed on the pair, whose
        // limit is fitted again after this step (`refit_boundaries`).
        if self.config.learner == LearnerKind::Estimate {
            if let Some(line) = self.explaining_limit(&table, execution) {
                let mut reports: Vec<AnomalyReport> = anomalies
                    .iter()
                    .map(|it| anomaly_report(&table, it))
                    .collect();
                reports.push(self.pair_anomaly(&line));
                events.push(Event::Detected {
                    execution: id,
                    action: table.action.clone(),
                    anomalies: reports,
                });
                return Ok(None);
            }
        }
        events.push(Event::Detected {
            execution: id,
            action: table.action.clone(),
            anomalies: anomalies
                .iter()
                .chain(margin.as_ref().map(|it| &it.0))
                .map(|it| anomaly_report(&table, it))
                .collect(),
        });
        let Some(chosen) = ranked.first().copied().cloned() else {
            if let Some((anomaly, constraint_idx, kind, ground)) = margin {
                let point = PointFailure {
                    table: &table,
                    execution,
                    column: input.column(anomaly.attribute),
                    anomaly: &anomaly,
                    constraint_idx,
                    kind,
                    ground,
                };
                return self.refine_point(&point, events).map(|()| None);
            }
            if self.config.learner == LearnerKind::Estimate && anomalies.is_empty() {
                if let Some(pair) = self.limit_contradicted_bound(&table, execution, events)? {
                    return Ok(Some(pair));
                }
            }
            let reason = if anomalies.is_empty() {
                "no anomaly"
            } else {
                "no anomalous attribute has a bound on the side of its outlier"
            };
            events.push(Event::NotRefined {
                execution: id,
                action: table.action.clone(),
                reason: reason.into(),
            });
            return Ok(None);
        };
        match chosen.kind {
            AnomalyKind::Point => {
                let (constraint_idx, kind, ground) = self
                    .point_target(&table, &grounding, &state, &input, &chosen)
                    .expect("ranked as refinable");
                let point = PointFailure {
                    table: &table,
                    execution,
                    column: input.column(chosen.attribute),
                    anomaly: &chosen,
                    constraint_idx,
                    kind,
                    ground,
                };
                self.refine_point(&point, events).map(|()| None)
            }
            AnomalyKind::Collective => {
                let (partner, partner_value) = chosen.partner.expect("collective has a partner");
                let (master, slave) = graph.orient(chosen.attribute, partner);
                let attribute_ids = &mut self.attribute_ids;
                let mut end = |idx: AttributeIdx| PairEnd {
                    idx,
                    id: attribute_ids.intern(&table.attribute_names[idx.0]),
                    name: table.attribute_names[idx.0].clone(),
                    value: if idx == chosen.attribute {
                        chosen.value
                    } else {
                        partner_value
                    },
                };
                let pair = PairFailure {
                    table: &table,
                    execution,
                    master: end(master),
                    slave: end(slave),
                    score: chosen.score,
                };
                self.refine_pair(&pair, &td.rows, events)
            }
        }
    }

    /// For a point anomaly: the tightest constraint on the outlier's side,
    /// with a groundable bound.
    fn point_target(
        &self,
        table: &ActionAttributes,
        grounding: &Grounding,
        state: &State,
        input: &DetectionInput<'_>,
        anomaly: &Anomaly,
    ) -> Option<(usize, BoundKind, crate::attributes::GroundBound)> {
        let resolution = input.resolution[anomaly.attribute.0];
        let outlier =
            Outlier::beyond_range(input.range(anomaly.attribute), anomaly.value, resolution)?;
        // A learned line's coefficient is no bound of the attribute alone:
        // moving its offset by a threshold fitted to the slave's readings
        // ignores the master, and cut successes elsewhere on the line
        // (noise-free seed 2 of the collective experiment refused five
        // tasks it had done). A line is refitted as a line (`pair.rs`).
        let learned_targets = self.learned_init_targets();
        let mut best: Option<(usize, BoundKind, crate::attributes::GroundBound)> = None;
        for (idx, constraint) in table.constraints.iter().enumerate() {
            let kind = constraint.kind();
            if constraint.attribute != anomaly.attribute || !outlier.faces(kind) {
                continue;
            }
            let Some(ground) = constraint.ground_bound(&table.action, grounding, state) else {
                continue;
            };
            if learned_targets.contains(&ground.target) {
                continue;
            }
            let tighter = best
                .as_ref()
                .is_none_or(|(_, _, it)| outlier.tighter(ground.bound_value, it.bound_value));
            if tighter {
                best = Some((idx, kind, ground));
            }
        }
        let (_, kind, ground) = best.as_ref()?;
        let noise = self.noise_margin(table, anomaly.attribute);
        let against = (*kind, anomaly.value, ground.bound_value);
        outlier
            .is_evidence(&input.column(anomaly.attribute), resolution, noise, against)
            .then_some(best)?
    }

    /// A bound of the input knowledge that the failure's reading lies
    /// just beyond (by at most the attribute's noise margin): rule
    /// "execution margin" for a failure that is no anomaly. The first such
    /// constraint, in domain order.
    fn margin_target(
        &self,
        table: &ActionAttributes,
        grounding: &Grounding,
        state: &State,
        failed: &[Option<f64>],
    ) -> Option<(Anomaly, usize, BoundKind, crate::attributes::GroundBound)> {
        table
            .constraints
            .iter()
            .enumerate()
            .find_map(|(idx, constraint)| {
                let value = failed[constraint.attribute.0]?;
                let noise = self.noise_margin(table, constraint.attribute);
                let ground = constraint.ground_bound(&table.action, grounding, state)?;
                let kind = constraint.kind();
                // A learned line's coefficients have their own margin.
                let input_bound = apply::bound_value(
                    &self.original_domain,
                    &self.original_problem,
                    &ground.target,
                )
                .is_some();
                if kind == BoundKind::Equal
                    || !input_bound
                    || !execution_margin(kind, value, ground.bound_value, noise)
                {
                    return None;
                }
                let anomaly = Anomaly {
                    attribute: constraint.attribute,
                    value,
                    partner: None,
                    score: 0.0,
                    kind: AnomalyKind::Point,
                };
                Some((anomaly, idx, kind, ground))
            })
    }

    /// Algorithm 3 and 4 for a point anomaly: learn the bound's new value,
    /// then make it a temporary refinement or reject it.
    fn refine_point(
        &mut self,
        point: &PointFailure<'_>,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        match self.learn_point(point) {
            Ok(learning) => self.adopt_bound(point, learning, events),
            Err(reason) => {
                events.push(Event::NotRefined {
                    execution: point.execution.id.map(|it| it.0),
                    action: point.table.action.clone(),
                    reason,
                });
                Ok(())
            }
        }
    }

    /// The bound's learned value, or why the failure changes nothing.
    fn learn_point(&mut self, point: &PointFailure<'_>) -> Result<PointLearning, String> {
        let (anomaly, kind, ground) = (point.anomaly, point.kind, &point.ground);
        let attribute = point.table.attribute_names[anomaly.attribute.0].clone();
        let column = &point.column;
        let earlier = self
            .experience
            .bound_failures
            .get(&ground.target)
            .cloned()
            .unwrap_or_default();
        // The estimate learner weighs every failure that speaks about the
        // bound, not only those refined on it.
        let mut evidence = if self.config.learner == LearnerKind::Estimate {
            self.bound_evidence(point.table, point.constraint_idx, column, &ground.target)
        } else {
            earlier.clone()
        };
        // A soft fit over every failure means some of them have another
        // cause still unknown: the failures refined on this bound alone
        // are the evidence then, as for the other learners.
        if self.config.learner == LearnerKind::Estimate {
            let probe = self.bound_problem(point, &attribute, &evidence, 0.0);
            let sharp = learn::learn(LearnerKind::Estimate, &probe)
                .and_then(|it| it.estimate)
                .is_some_and(|it| {
                    it.is_sharp(
                        probe.noise_floor,
                        probe.execution_sd,
                        probe.resolution,
                        super::success::spread(column),
                    )
                });
            if !sharp {
                evidence = earlier.clone();
            }
        }
        let mut problem = self.bound_problem(point, &attribute, &evidence, 0.0);
        let learner = self.config.learner;
        let noise = self.noise_margin(point.table, anomaly.attribute);
        // Rule "execution margin" (see `point`): the bound moves to the
        // reading minus the margin.
        let margin_case = execution_margin(kind, anomaly.value, ground.bound_value, noise);
        let estimating = learner == LearnerKind::Estimate;
        let learned = if margin_case && !estimating {
            Some(learn::Learned {
                value: anomaly.value,
                nearest: learn::nearest_neighbour(column, anomaly.value).unwrap_or(anomaly.value),
                estimate: None,
            })
        } else {
            learn::learn(learner, &problem)
        };
        let Some(mut learned) = learned else {
            return Err(format!(
                "the outlier of `{attribute}` equals its nearest success"
            ));
        };
        self.experience
            .bound_failures
            .entry(ground.target.clone())
            .or_default()
            .push(anomaly.value);
        // A failure the bound in force already excludes was planned inside
        // it and read beyond it: to the estimate learner that is evidence
        // like any other reading.
        if !margin_case
            && !estimating
            && !learn::planner_admits(kind, anomaly.value, ground.bound_value)
        {
            return Err(format!(
                "the current bound {} = {} already excludes the outlier {} of `{attribute}`",
                ground.target, ground.bound_value, anomaly.value
            ));
        }
        // Rule "noise margin": the learned bound keeps the estimated sensor
        // noise inside it, and successes that close to it do not count as
        // excluded (they may be noisy readings of values that succeed).
        if let Some(estimate) = &learned.estimate {
            // Successes read beyond the planning bound by the room kept for
            // execution, plus two of the readings' own deviations, agree
            // with the fit.
            problem.noise = (estimate.value - learned.value).abs() + 2.0 * estimate.sd;
        } else if (learner == LearnerKind::Paper || margin_case) && noise > 0.0 {
            learned.value = match kind {
                BoundKind::Upper { .. } => learned.value - noise,
                BoundKind::Lower { .. } => learned.value + noise,
                BoundKind::Equal => learned.value,
            };
            problem.noise = noise;
        }
        // A learned value equal to the bound in force changes nothing (the
        // safe learner's max TD is the bound itself for a failure the
        // planner admitted at the bound).
        if (learned.value - ground.bound_value).abs() <= problem.resolution {
            return Err(format!(
                "the learned value of {} equals its current value {}",
                ground.target, ground.bound_value
            ));
        }
        let problem_noise = problem.noise;
        Ok(PointLearning {
            learned,
            margin_case,
            noise,
            earlier: evidence,
            problem_noise,
        })
    }

    /// Algorithm 3's input for the point's bound: the attribute's TD column
    /// and the config's learning rate, resolution and margin.
    fn bound_problem<'a>(
        &self,
        point: &'a PointFailure<'_>,
        attribute: &str,
        earlier: &'a [f64],
        noise: f64,
    ) -> BoundProblem<'a> {
        BoundProblem {
            kind: point.kind,
            outlier: point.anomaly.value,
            td: &point.column,
            earlier_failures: earlier,
            learning_rate: self.config.learning_rate_of(attribute),
            resolution: self.config.resolution_of(attribute),
            margin: self.config.margin_of(attribute),
            noise,
            noise_floor: self.sensor_noise_of(attribute) / 2.0,
            execution_sd: self.config.margin_of(attribute) / 2.0,
        }
    }

    /// Algorithm 4 for a learned bound: a temporary refinement, or one
    /// rejected outright (and a revert) when the learner's acceptance test
    /// fails.
    fn adopt_bound(
        &mut self,
        point: &PointFailure<'_>,
        learning: PointLearning,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let PointLearning {
            learned,
            margin_case,
            noise,
            earlier,
            problem_noise,
        } = learning;
        let (table, execution, anomaly, kind) =
            (point.table, point.execution, point.anomaly, point.kind);
        let ground = &point.ground;
        let constraint = &table.constraints[point.constraint_idx];
        let attribute = table.attribute_names[anomaly.attribute.0].clone();
        let learner = self.config.learner;
        let problem = self.bound_problem(point, &attribute, &earlier, problem_noise);
        let new_handle = ground.handle_value + (learned.value - ground.bound_value);
        let mut report = RefinementReport {
            execution: execution.id.map(|it| it.0),
            action: table.action.clone(),
            args: execution.args.clone(),
            attribute: attribute.clone(),
            value: anomaly.value,
            kind: AnomalyKind::Point,
            constraint: constraint.describe(&attribute),
            bound: ground.target.store_name(),
            old_value: Some(ground.handle_value),
            new_value: new_handle,
            learned_value: learned.value,
            status: RefinementStatus::Temporary,
            reason: if let Some(estimate) = &learned.estimate {
                format!(
                    "estimate learner: boundary {:.3} of `{attribute}` (95% interval {:.3} to {:.3}, reading noise sd {:.3}) from {} successes and {} failures, planned {:.3} inside it",
                    estimate.value,
                    estimate.interval.0,
                    estimate.interval.1,
                    estimate.sd,
                    point.column.len(),
                    earlier.len() + usize::from(!earlier.contains(&anomaly.value)),
                    (estimate.value - learned.value).abs()
                )
            } else if margin_case {
                format!(
                    "execution margin: outlier {} of `{attribute}` read beyond the bound {} by at most the noise margin {noise}",
                    anomaly.value, ground.bound_value
                )
            } else {
                format!(
                    "{} learner: outlier {} of `{attribute}`, nearest success {}",
                    learner_name(learner),
                    anomaly.value,
                    learned.nearest
                )
            },
            refinement: None,
            estimate: learned.estimate.map(Box::new),
        };
        let spec = spec_of(&report, execution.id);
        // In the margin case the failure was planned inside the bound, and a
        // success read within two margins above the new bound may have been
        // planned as close to it (the readings of successes and failures
        // overlap there): only a success farther out contradicts it.
        let mut acceptance_problem = problem;
        if margin_case && learned.estimate.is_none() {
            acceptance_problem.noise = 2.0 * noise;
        }
        match learn::accept(learner, &acceptance_problem, learned.value) {
            Err(rejection) => {
                report.status = RefinementStatus::Rejected;
                report.reason = format!("{}; rejected: {}", report.reason, rejection.as_str());
                if let Some(ledger) = &mut self.ledger {
                    let mut spec = spec;
                    spec.reason = report.reason.clone();
                    report.refinement = Some(
                        ledger
                            .record_refinement(&spec, RefinementStatus::Rejected)
                            .0,
                    );
                }
                self.reports.push(report.clone());
                events.push(Event::Refinement(report));
                self.revert(events)?;
            }
            Ok(()) => {
                let mut ids = Vec::new();
                if let Some(ledger) = &mut self.ledger {
                    let note = format!("refine {} of {}", report.bound, report.action);
                    for applied in ledger.apply_refinements(std::slice::from_ref(&spec), &note)? {
                        report.refinement = Some(applied.refinement.0);
                        ids.push(applied.refinement);
                        ledger.track(&ground.target, applied.refinement);
                    }
                }
                self.knowledge
                    .bounds
                    .insert(ground.target.clone(), new_handle);
                if let Some(estimate) = learned.estimate {
                    let fit = learn::explore::FittedBound {
                        kind,
                        estimate,
                        execution_sd: problem.execution_sd,
                    };
                    let handle_offset = ground.handle_value - ground.bound_value;
                    self.fits.insert(
                        ground.target.clone(),
                        Fit {
                            action: table.id,
                            bound: fit,
                            handle_offset,
                        },
                    );
                }
                self.rebuild()?;
                self.pending.push(Pending {
                    action: table.id,
                    report: report.clone(),
                    refinement_ids: ids,
                    attribute: self.attribute_ids.intern(&attribute),
                    targets: vec![ground.target.clone()],
                    learned: None,
                    // A success planned under this bound and read within
                    // the noise margin beyond it was inside it: what the
                    // margin stands for is the planned-vs-read distance.
                    check: PendingCheck::Bound {
                        kind,
                        bound: learned.value,
                        resolution: problem.resolution + problem.noise,
                    },
                });
                self.reports.push(report.clone());
                events.push(Event::Refinement(report));
            }
        }
        Ok(())
    }
}

/// A point anomaly and the bound chosen to refine for it.
pub(super) struct PointFailure<'a> {
    table: &'a ActionAttributes,
    execution: &'a Execution,
    /// The anomalous attribute's TD column.
    column: std::borrow::Cow<'a, [f64]>,
    anomaly: &'a Anomaly,
    constraint_idx: usize,
    kind: BoundKind,
    ground: crate::attributes::GroundBound,
}

/// What `learn_point` learned, for `adopt_bound`.
struct PointLearning {
    learned: learn::Learned,
    /// Rule "execution margin" applied.
    margin_case: bool,
    /// The attribute's noise margin.
    noise: f64,
    /// The failures refined on this bound before.
    earlier: Vec<f64>,
    /// The noise the learned value keeps inside it.
    problem_noise: f64,
}
