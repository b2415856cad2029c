//! Algorithm 1 on a failure: detection, the refinement rule, learning and
//! Algorithm 4 for a point anomaly (a bound) or a collective one (a learned
//! linear precondition).

use pddl_parse::ast::{self, CompOp};
use planner::validate::State;

use super::*;

impl Adkra {
    pub(super) fn on_failure(
        &mut self,
        action: &str,
        execution: &Execution,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let id = execution.id.map(|it| it.0);
        let table = self.attributes.action(action).expect("checked").clone();
        let td_rows = self.td_rows(&table);
        if td_rows.is_empty() {
            events.push(Event::NotRefined {
                execution: id,
                action: action.to_owned(),
                reason: format!(
                    "no successful execution of `{action}` yet: the training data is empty"
                ),
            });
            return Ok(());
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
            td_rows: &td_rows,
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
        events.push(Event::Detected {
            execution: id,
            action: action.to_owned(),
            anomalies: anomalies
                .iter()
                .chain(margin.as_ref().map(|it| &it.0))
                .map(|it| anomaly_report(&table, it))
                .collect(),
        });
        let Some(chosen) = ranked.first().copied().cloned() else {
            if let Some((anomaly, constraint_idx, kind, ground)) = margin {
                return self.refine_point(
                    &table,
                    execution,
                    &input,
                    &anomaly,
                    constraint_idx,
                    kind,
                    ground,
                    events,
                );
            }
            let reason = if anomalies.is_empty() {
                "no anomaly"
            } else {
                "no anomalous attribute has a bound on the side of its outlier"
            };
            events.push(Event::NotRefined {
                execution: id,
                action: action.to_owned(),
                reason: reason.into(),
            });
            return Ok(());
        };
        match chosen.kind {
            AnomalyKind::Point => {
                let (constraint_idx, kind, ground) = self
                    .point_target(&table, &grounding, &state, &input, &chosen)
                    .expect("ranked as refinable");
                self.refine_point(
                    &table,
                    execution,
                    &input,
                    &chosen,
                    constraint_idx,
                    kind,
                    ground,
                    events,
                )
            }
            AnomalyKind::Collective => {
                let (partner, partner_value) = chosen.partner.expect("collective has a partner");
                let (master, slave) = graph.orient(chosen.attribute, partner);
                let value_of = |idx: AttributeIdx| {
                    if idx == chosen.attribute {
                        chosen.value
                    } else {
                        partner_value
                    }
                };
                self.refine_pair(
                    &table,
                    execution,
                    &td_rows,
                    (master, value_of(master)),
                    (slave, value_of(slave)),
                    chosen.score,
                    events,
                )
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
        let column = input.column(anomaly.attribute);
        learn::nearest_neighbour(&column, anomaly.value)?;
        // A bound separates an outlier from the successes only when it lies
        // beyond all of them: a value inside the TD's range (a density
        // anomaly in a gap, or a noisy reading) cannot be excluded without
        // excluding a success, so it is not refinable as a point anomaly.
        let min = column.iter().copied().fold(f64::INFINITY, f64::min);
        let max = column.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let resolution = input.resolution[anomaly.attribute.0];
        let (upper, gap) = if anomaly.value > max + resolution {
            (true, anomaly.value - max)
        } else if anomaly.value < min - resolution {
            (false, min - anomaly.value)
        } else {
            return None;
        };
        let mut best: Option<(usize, BoundKind, crate::attributes::GroundBound)> = None;
        for (idx, constraint) in table.constraints.iter().enumerate() {
            if constraint.attribute != anomaly.attribute {
                continue;
            }
            let kind = constraint.kind();
            let matches = match kind {
                BoundKind::Upper { .. } => upper,
                BoundKind::Lower { .. } => !upper,
                BoundKind::Equal => false,
            };
            if !matches {
                continue;
            }
            let Some(ground) = constraint.ground_bound(&table.action, grounding, state) else {
                continue;
            };
            let tighter = match &best {
                None => true,
                Some((_, _, it)) => {
                    if upper {
                        ground.bound_value < it.bound_value
                    } else {
                        ground.bound_value > it.bound_value
                    }
                }
            };
            if tighter {
                best = Some((idx, kind, ground));
            }
        }
        // Rule "noise margin" on the detection side: when the successes'
        // readings of the attribute vary by no more than its noise (their
        // standard deviation at most 1.5 times the noise's, the margin being
        // two), the planned values behind them were one value and a reading
        // beyond them by no more than the margin is no evidence for a bound
        // (a 3-sigma distance reading in the angle experiment, where the
        // distance is planned at 18 cm, used to cut maxdis to 17.97 and
        // refuse every later task). Where the attribute really varies (the
        // distance experiment) the reading is evidence as before. Either
        // way the bound moves when it already excludes the reading by at
        // most the margin (rule "execution margin", in `refine_point`).
        let noise = self.noise_margin(table, anomaly.attribute);
        if gap <= resolution + noise && noise_dominated(&column, noise) {
            let (_, kind, ground) = best.as_ref()?;
            if !execution_margin(*kind, anomaly.value, ground.bound_value, noise) {
                return None;
            }
        }
        best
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

    #[allow(clippy::too_many_arguments)]
    fn refine_point(
        &mut self,
        table: &ActionAttributes,
        execution: &Execution,
        input: &DetectionInput<'_>,
        anomaly: &Anomaly,
        constraint_idx: usize,
        kind: BoundKind,
        ground: crate::attributes::GroundBound,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let constraint = &table.constraints[constraint_idx];
        let attribute = table.attribute_names[anomaly.attribute.0].clone();
        let column = input.column(anomaly.attribute);
        let earlier = self
            .bound_failures
            .get(&ground.target)
            .cloned()
            .unwrap_or_default();
        let problem = BoundProblem {
            kind,
            outlier: anomaly.value,
            td: &column,
            earlier_failures: &earlier,
            learning_rate: self.config.learning_rate_of(&attribute),
            resolution: self.config.resolution_of(&attribute),
            margin: self.config.margin_of(&attribute),
            noise: 0.0,
        };
        let learner = self.config.learner;
        let noise = self.noise_margin(table, anomaly.attribute);
        // Rule "execution margin": the planner compares the planned value
        // (a waypoint's nominal distance) with the bound, the robot fails
        // on where it really is, and the reading is what it saw there. A
        // failure read beyond the current bound by at most the noise margin
        // was planned inside it and carried across by placement error or
        // sensing: the bound lacks the margin, so it moves to the reading
        // minus the margin (outward readings farther than the margin are
        // left to the bound as it is).
        let margin_case = execution_margin(kind, anomaly.value, ground.bound_value, noise);
        let learned = if margin_case {
            Some(learn::Learned {
                value: anomaly.value,
                nearest: learn::nearest_neighbour(&column, anomaly.value).unwrap_or(anomaly.value),
            })
        } else {
            learn::learn(learner, &problem)
        };
        let Some(mut learned) = learned else {
            events.push(Event::NotRefined {
                execution: execution.id.map(|it| it.0),
                action: table.action.clone(),
                reason: format!("the outlier of `{attribute}` equals its nearest success"),
            });
            return Ok(());
        };
        self.bound_failures
            .entry(ground.target.clone())
            .or_default()
            .push(anomaly.value);
        if !margin_case && !learn::planner_admits(kind, anomaly.value, ground.bound_value) {
            events.push(Event::NotRefined {
                execution: execution.id.map(|it| it.0),
                action: table.action.clone(),
                reason: format!(
                    "the current bound {} = {} already excludes the outlier {} of `{attribute}`",
                    ground.target, ground.bound_value, anomaly.value
                ),
            });
            return Ok(());
        }
        // Rule "noise margin": the learned bound keeps the estimated sensor
        // noise inside it, and successes that close to it do not count as
        // excluded (they may be noisy readings of values that succeed).
        let mut problem = problem;
        if (learner == LearnerKind::Paper || margin_case) && noise > 0.0 {
            learned.value = match kind {
                BoundKind::Upper { .. } => learned.value - noise,
                BoundKind::Lower { .. } => learned.value + noise,
                BoundKind::Equal => learned.value,
            };
            problem.noise = noise;
        }
        // A learned value equal to the bound in force changes nothing (the
        // safe learner's max TD is the bound itself for a failure the
        // planner admitted at the bound, comparing with VAL's tolerance).
        if (learned.value - ground.bound_value).abs() <= problem.resolution {
            events.push(Event::NotRefined {
                execution: execution.id.map(|it| it.0),
                action: table.action.clone(),
                reason: format!(
                    "the learned value of {} equals its current value {}",
                    ground.target, ground.bound_value
                ),
            });
            return Ok(());
        }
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
            reason: if margin_case {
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
        };
        let spec = spec_of(&report, execution.id);
        // In the margin case the failure was planned inside the bound, and a
        // success read within two margins above the new bound may have been
        // planned as close to it (the readings of successes and failures
        // overlap there): only a success farther out contradicts it.
        let mut acceptance_problem = problem;
        if margin_case {
            acceptance_problem.noise = 2.0 * noise;
        }
        match learn::accept(learner, &acceptance_problem, learned.value) {
            Err(rejection) => {
                report.status = RefinementStatus::Rejected;
                report.reason = format!("{}; rejected: {}", report.reason, rejection.as_str());
                if let Some(store) = &mut self.store {
                    let mut spec = spec;
                    spec.reason = report.reason.clone();
                    report.refinement = Some(
                        store
                            .record_refinement(&spec, RefinementStatus::Rejected)?
                            .0,
                    );
                }
                self.reports.push(report.clone());
                events.push(Event::Refinement(report));
                self.revert(events)?;
            }
            Ok(()) => {
                let mut ids = Vec::new();
                if let (Some(store), Some(parent)) = (&mut self.store, self.current_version) {
                    let applied = store.apply_refinement(
                        parent,
                        &spec,
                        &format!("refine {} of {}", report.bound, report.action),
                    )?;
                    self.current_version = Some(applied.kb_version);
                    report.refinement = Some(applied.refinement.0);
                    ids.push(applied.refinement);
                    self.refinements_of
                        .entry(ground.target.clone())
                        .or_default()
                        .push(applied.refinement);
                }
                self.knowledge
                    .bounds
                    .insert(ground.target.clone(), new_handle);
                self.rebuild()?;
                self.pending.push(Pending {
                    report: report.clone(),
                    refinement_ids: ids,
                    attribute,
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

    #[allow(clippy::too_many_arguments)]
    fn refine_pair(
        &mut self,
        table: &ActionAttributes,
        execution: &Execution,
        td_rows: &[Vec<Option<f64>>],
        (master, master_value): (AttributeIdx, f64),
        (slave, slave_value): (AttributeIdx, f64),
        score: f64,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let master_name = table.attribute_names[master.0].clone();
        let slave_name = table.attribute_names[slave.0].clone();
        let successes: Vec<(f64, f64)> = td_rows
            .iter()
            .filter_map(|row| Some((row[master.0]?, row[slave.0]?)))
            .collect();
        let key = (
            table.action.clone(),
            master_name.clone(),
            slave_name.clone(),
        );
        let mut failures = self.pair_failures.get(&key).cloned().unwrap_or_default();
        self.pair_failures
            .entry(key)
            .or_default()
            .push((master_value, slave_value));
        // Every other failure of the action inside the successes' ranges
        // counts as well (those of a pass without ADKRA included): a
        // bound cannot exclude it, so the lines must, and a refit that
        // would readmit one is added beside the old line instead (noise-free
        // seed 20's group experiment readmitted a failure of the first pass
        // that way and repeated it).
        let within = |value: f64, column: &dyn Fn(&(f64, f64)) -> f64| {
            let min = successes.iter().map(column).fold(f64::INFINITY, f64::min);
            let max = successes
                .iter()
                .map(column)
                .fold(f64::NEG_INFINITY, f64::max);
            (min..=max).contains(&value)
        };
        for failure in self.failures.get(&table.action).into_iter().flatten() {
            if failure.id.is_some() && failure.id == execution.id {
                continue;
            }
            let values = self.values(table, failure);
            let (Some(x), Some(y)) = (values[master.0], values[slave.0]) else {
                continue;
            };
            if within(x, &|it| it.0)
                && within(y, &|it| it.1)
                && !failures.contains(&(x, y))
                && (x, y) != (master_value, slave_value)
            {
                failures.push((x, y));
            }
        }
        // Rule "local line": a failure inside the hull of all successes
        // (a success region that is not convex) is separated from its
        // neighbourhood by a line that holds on an interval of the master.
        let current = (master_value, slave_value);
        let Some(mut fit) = learn::fit_line(&successes, &failures, current)
            .or_else(|| learn::fit_local_line(&successes, &failures, current))
        else {
            events.push(Event::NotRefined {
                execution: execution.id.map(|it| it.0),
                action: table.action.clone(),
                reason: format!(
                    "no line separates the successes of `{slave_name}` against `{master_name}` from this failure"
                ),
            });
            return Ok(());
        };
        // Rule "noise margin" for a line: a configured margin on either
        // attribute moves the line inside the successes' side along its
        // normal by the readings' noise in that direction, so a noisy
        // reading of either does not carry a plan across the true edge.
        let admitted = |line: &learn::LineFit| {
            successes
                .iter()
                .filter(|(x, y)| line.admits(*x, *y))
                .count()
        };
        let admitted_unmoved = admitted(&fit);
        let unmoved_c0 = fit.c0;
        fit.shift_by_noise(
            self.config.margin_of(&master_name),
            self.config.margin_of(&slave_name),
        );
        // Rule "line support": the margin shaves a noise band off the edge
        // of the success region; a line whose band holds most of the
        // successes it admitted is steeper than their spread resolves (seed
        // 17's angle experiment fitted 51 deg/cm against a distance planned
        // at one value, and the distance's 2 cm margin, seen through that
        // slope, moved the line by some 100 degrees and refused every later
        // task), so the failure is left unrefined instead.
        if 2 * admitted(&fit) < admitted_unmoved {
            events.push(Event::NotRefined {
                execution: execution.id.map(|it| it.0),
                action: table.action.clone(),
                reason: format!(
                    "the line of `{slave_name}` against `{master_name}` (slope {}), moved by its noise margin, excludes most of the successes it admitted",
                    round_to(fit.c1, 1e-6)
                ),
            });
            return Ok(());
        }
        // The sensed values' resolution bounds how finely a coefficient means anything.
        fit.c0 = round_to(fit.c0, 1e-6);
        fit.c1 = round_to(fit.c1, 1e-6);
        fit.range = fit
            .range
            .map(|(lo, hi)| (round_to(lo, 1e-6), round_to(hi, 1e-6)));
        let grounding = Grounding::new(table, &execution.args)?;
        // Rule "piecewise boundary": a refit replaces a learned line of the
        // pair only if it still excludes every earlier failure that line
        // excluded; otherwise the new line is added beside it (a curved
        // success region is bounded by several lines, each a precondition).
        let existing = self
            .knowledge
            .learned
            .iter()
            .filter(|it| fit.range.is_none() && it.precondition.range.is_none())
            .filter(|it| {
                it.master == master_name
                    && it.slave == slave_name
                    && it.precondition.action == table.action
                    && (it.precondition.op == CompOp::Gt) == fit.lower
            })
            .find(|it| {
                let coefficient = |term: &ast::FluentTerm| {
                    grounding
                        .ground_fluent(term)
                        .and_then(|key| self.knowledge.bounds.get(&BoundTarget::InitFluent(key)))
                        .copied()
                };
                let (Some(c0), Some(c1)) = (
                    coefficient(&it.precondition.c0),
                    coefficient(&it.precondition.c1),
                ) else {
                    return true;
                };
                let old = LineFit {
                    lower: fit.lower,
                    c0,
                    c1,
                    range: None,
                };
                failures
                    .iter()
                    .all(|(x, y)| old.admits(*x, *y) || !fit.admits(*x, *y))
            })
            .cloned();
        let precondition = match &existing {
            Some(learned) => learned.precondition.clone(),
            None => self.new_precondition(
                table,
                &grounding,
                master,
                slave,
                fit.lower,
                fit.range.is_some(),
            ),
        };
        let (Some(c0_key), Some(c1_key)) = (
            grounding.ground_fluent(&precondition.c0),
            grounding.ground_fluent(&precondition.c1),
        ) else {
            return Ok(());
        };
        let old_c0 = self
            .knowledge
            .bounds
            .get(&BoundTarget::InitFluent(c0_key.clone()))
            .copied();
        let old_c1 = self
            .knowledge
            .bounds
            .get(&BoundTarget::InitFluent(c1_key.clone()))
            .copied();
        let op = if fit.lower { CompOp::Gt } else { CompOp::Lt };
        let constraint = format!(
            "{slave_name} {} {}",
            op.symbol(),
            expr_text(&precondition.bound())
        );
        let within = match fit.range {
            Some((lo, hi)) => format!(" where {lo} <= {master_name} <= {hi}"),
            None => String::new(),
        };
        let reason = format!(
            "collective anomaly ({master_name} = {master_value}, {slave_name} = {slave_value}, score {score:.3}): \
             learned {slave_name} {} {} + {} * {master_name}{within}",
            op.symbol(),
            fit.c0,
            fit.c1
        );
        let make_report = |bound: &FluentKey, old: Option<f64>, new: f64| RefinementReport {
            execution: execution.id.map(|it| it.0),
            action: table.action.clone(),
            args: execution.args.clone(),
            attribute: slave_name.clone(),
            value: slave_value,
            kind: AnomalyKind::Collective,
            constraint: constraint.clone(),
            bound: bound.to_string(),
            old_value: old,
            new_value: new,
            learned_value: new,
            status: RefinementStatus::Temporary,
            reason: reason.clone(),
            refinement: None,
        };
        let mut reports = vec![
            make_report(&c0_key, old_c0, fit.c0),
            make_report(&c1_key, old_c1, fit.c1),
        ];
        let mut targets = vec![
            BoundTarget::InitFluent(c0_key.clone()),
            BoundTarget::InitFluent(c1_key.clone()),
        ];
        let mut values = vec![fit.c0, fit.c1];
        if let (Some((lo_term, hi_term)), Some((lo, hi))) = (&precondition.range, fit.range) {
            for (term, value) in [(lo_term, lo), (hi_term, hi)] {
                let Some(key) = grounding.ground_fluent(term) else {
                    return Ok(());
                };
                reports.push(make_report(&key, None, value));
                targets.push(BoundTarget::InitFluent(key));
                values.push(value);
            }
        }
        if existing.is_some() && old_c0 == Some(fit.c0) && old_c1 == Some(fit.c1) {
            events.push(Event::NotRefined {
                execution: execution.id.map(|it| it.0),
                action: table.action.clone(),
                reason: "the learned relationship already excludes this failure".into(),
            });
            return Ok(());
        }
        let mut ids = Vec::new();
        if let (Some(store), Some(parent)) = (&mut self.store, self.current_version) {
            let specs: Vec<RefinementSpec> =
                reports.iter().map(|it| spec_of(it, execution.id)).collect();
            let applied = store.apply_refinements(
                parent,
                &specs,
                &format!(
                    "learned relationship {slave_name} / {master_name} of {}",
                    table.action
                ),
            )?;
            for (report, applied) in reports.iter_mut().zip(&applied) {
                report.refinement = Some(applied.refinement.0);
                ids.push(applied.refinement);
                self.current_version = Some(applied.kb_version);
            }
            if existing.is_none() {
                let spec = RelationshipSpec {
                    action: table.action.clone(),
                    master: master_name.clone(),
                    slave: slave_name.clone(),
                    kind: "linear".into(),
                    params: serde_json::json!({ "c0": c0_key.to_string(), "c1": c1_key.to_string() }),
                };
                match store.add_relationship(&spec) {
                    Ok(_) | Err(crate::store::StoreError::DuplicateRelationship { .. }) => {}
                    Err(err) => return Err(err.into()),
                }
            }
        }
        let precondition_c0 = precondition.c0.clone();
        if existing.is_none() {
            self.knowledge.learned.push(Learned {
                precondition,
                master: master_name.clone(),
                slave: slave_name.clone(),
            });
        }
        for (target, value) in targets.iter().zip(&values) {
            self.knowledge.bounds.insert(target.clone(), *value);
        }
        self.rebuild()?;
        let learned = self
            .knowledge
            .learned
            .iter()
            .find(|it| it.precondition.c0 == precondition_c0)
            .cloned();
        self.pending.push(Pending {
            report: reports[0].clone(),
            refinement_ids: ids,
            attribute: slave_name,
            targets,
            learned,
            check: PendingCheck::Line {
                master: master_name,
                fit,
                slack: (fit.c0 - unmoved_c0).abs(),
            },
        });
        for report in reports {
            self.reports.push(report.clone());
            events.push(Event::Refinement(report));
        }
        Ok(())
    }

    /// The learned precondition for a pair: coefficient fluents named
    /// `<action>_<slave function>_c0/c1`, with the parameters of the slave's
    /// existing bound fluent on the same side (none if it has none).
    fn new_precondition(
        &self,
        table: &ActionAttributes,
        grounding: &Grounding,
        master: AttributeIdx,
        slave: AttributeIdx,
        lower: bool,
        local: bool,
    ) -> NewPrecondition {
        let slave_expr = table.attributes[slave.0].clone();
        let slave_function = fluent_names(&slave_expr)
            .into_iter()
            .next()
            .unwrap_or_else(|| "attribute".into());
        let params: Vec<ast::Term> = table
            .constraints
            .iter()
            .filter(|it| it.attribute == slave)
            .filter(|it| {
                matches!(
                    (it.kind(), lower),
                    (BoundKind::Lower { .. }, true) | (BoundKind::Upper { .. }, false)
                )
            })
            .find_map(|it| match &it.handle {
                Some((_, Handle::Fluent(fluent))) => Some(fluent.args.clone()),
                _ => None,
            })
            .unwrap_or_default();
        let typed: Vec<(String, String)> = params
            .iter()
            .filter_map(|term| {
                let key = term.name().key();
                let idx = table.params.iter().position(|it| *it == key)?;
                Some((key, table.param_types[idx].clone()))
            })
            .collect();
        let unique = |suffix: &str| {
            let mut name = format!("{}_{slave_function}_{suffix}", table.action);
            while self
                .domain
                .functions
                .iter()
                .any(|it| it.skeleton.name.is(&name))
            {
                name.push('_');
            }
            name
        };
        let (c0_name, c1_name) = (unique("c0"), unique("c1"));
        let term = |name: &str| ast::FluentTerm {
            function: ast::Name::synthetic(name),
            args: params.clone(),
            span: pddl_parse::Span::SYNTHETIC,
        };
        let c0 = term(&c0_name);
        let c1 = term(&c1_name);
        let mut functions = vec![(c0_name, typed.clone()), (c1_name, typed.clone())];
        let range = local.then(|| {
            let (lo_name, hi_name) = (unique("lo"), unique("hi"));
            let range = (term(&lo_name), term(&hi_name));
            functions.push((lo_name, typed.clone()));
            functions.push((hi_name, typed.clone()));
            range
        });
        let init = [Some(&c0), Some(&c1)]
            .into_iter()
            .chain(range.iter().flat_map(|(lo, hi)| [Some(lo), Some(hi)]))
            .flatten()
            .filter_map(|it| grounding.ground_fluent(it))
            .collect();
        NewPrecondition {
            action: table.action.clone(),
            op: if lower { CompOp::Gt } else { CompOp::Lt },
            slave: slave_expr,
            master: table.attributes[master.0].clone(),
            c0,
            c1,
            range,
            functions,
            init,
        }
    }
}

/// Whether a failure read at `value` is beyond the current `bound` by at
/// most the noise margin (and the margin is not zero): rule "execution
/// margin" of `refine_point`.
fn execution_margin(kind: BoundKind, value: f64, bound: f64, noise: f64) -> bool {
    noise > 0.0 && !learn::planner_admits(kind, value, bound) && (value - bound).abs() <= noise
}

/// Whether a TD column varies by no more than its noise: its standard
/// deviation at most 1.5 times the noise's (`margin` is two of them).
fn noise_dominated(column: &[f64], margin: f64) -> bool {
    if column.is_empty() || margin <= 0.0 {
        return false;
    }
    let n = column.len() as f64;
    let mean = column.iter().sum::<f64>() / n;
    let sd = (column.iter().map(|it| (it - mean).powi(2)).sum::<f64>() / n).sqrt();
    sd <= 1.5 * margin / 2.0
}
