//! Algorithm 1 on a collective (pair) anomaly: a learned linear
//! precondition between the pair's master and slave, over every value of
//! the master or on an interval of it, and Algorithm 4 for it.

use pddl_parse::ast::{self, CompOp};

use super::line;
use super::*;

/// One end of a collective anomaly: the attribute, its name and its value
/// in the failure.
#[derive(Debug, Clone)]
pub(super) struct PairEnd {
    pub(super) idx: AttributeIdx,
    pub(super) id: AttributeId,
    pub(super) name: String,
    pub(super) value: f64,
}

/// A collective failure to refine: the pair oriented master to slave.
pub(super) struct PairFailure<'a> {
    pub(super) table: &'a ActionAttributes,
    pub(super) execution: &'a Execution,
    pub(super) master: PairEnd,
    pub(super) slave: PairEnd,
    pub(super) score: f64,
}

impl PairFailure<'_> {
    fn point(&self) -> (f64, f64) {
        (self.master.value, self.slave.value)
    }

    fn not_refined(&self, reason: String) -> Event {
        Event::NotRefined {
            execution: self.execution.id.map(|it| it.0),
            action: self.table.action.clone(),
            reason,
        }
    }
}

/// The values a learned line sets, with their reports (see
/// `Adkra::line_change`).
struct LineChange {
    /// The old coefficients equal the new ones.
    unchanged: bool,
    precondition: NewPrecondition,
    c0_key: GroundAtom,
    c1_key: GroundAtom,
    reports: Vec<RefinementReport>,
    targets: Vec<BoundTarget>,
    values: Vec<f64>,
}

impl Adkra {
    /// Returns the pair when its piecewise limit was fitted (noisy
    /// readings, the estimate learner).
    pub(super) fn refine_pair(
        &mut self,
        pair: &PairFailure<'_>,
        td_rows: &[Vec<Option<f64>>],
        events: &mut Vec<Event>,
    ) -> Result<Option<(AttributeId, AttributeId)>, AdkraError> {
        let (master, slave) = (&pair.master, &pair.slave);
        let successes: Vec<(f64, f64)> = td_rows
            .iter()
            .filter_map(|row| Some((row[master.idx.0]?, row[slave.idx.0]?)))
            .collect();
        let key = (pair.table.id, master.id, slave.id);
        let earlier = self
            .experience
            .pair_failures
            .get(&key)
            .cloned()
            .unwrap_or_default();
        self.experience
            .pair_failures
            .entry(key)
            .or_default()
            .push(pair.point());
        // Refining the refined files over the same experience must not learn
        // a line the input files already state.
        if let Some(conjunct) = self.input_relationship_excluding(pair) {
            events.push(pair.not_refined(format!(
                "the input knowledge already excludes this failure: {conjunct}"
            )));
            return Ok(None);
        }
        let failures = self.failures_to_exclude(pair, &successes, earlier);
        let boundary_pair = super::boundary::BoundaryPair {
            master: (master.idx, master.id),
            slave: (slave.idx, slave.id),
        };
        if self.noisy_pair(pair.table, &boundary_pair) {
            // The side: the hull edge's that separates the failure, else
            // where it lies against the successes near it.
            let lower = learn::fit_line(&successes, &failures, pair.point())
                .or_else(|| learn::fit_local_line(&successes, &failures, pair.point()))
                .map_or_else(|| below_neighbours(&successes, pair.point()), |it| it.lower);
            let changed = self.refine_boundary(
                pair.table,
                pair.execution,
                &boundary_pair,
                Some(lower),
                events,
            )?;
            if !changed {
                events.push(pair.not_refined(format!(
                    "the limit of `{}` against `{}` does not move for this failure",
                    slave.name, master.name
                )));
            }
            return Ok(Some((master.id, slave.id)));
        }
        let margins = (
            self.config.margin_of(&master.name),
            self.config.margin_of(&slave.name),
        );
        let noise = (self.config.learner == LearnerKind::Estimate).then(|| line::LineNoise {
            floor: (
                self.sensor_noise_of(&master.name) / 2.0,
                self.sensor_noise_of(&slave.name) / 2.0,
            ),
            execution_sd: (margins.0 / 2.0, margins.1 / 2.0),
        });
        let line = match line::learn_line(&successes, &failures, pair.point(), margins, noise) {
            Ok(line) => line,
            Err(no_line) => {
                events.push(pair.not_refined(no_line.reason(&master.name, &slave.name)));
                return Ok(None);
            }
        };
        let grounding = Grounding::new(pair.table, &pair.execution.args)?;
        let replaced = self.line_replaced_by(pair, &grounding, &line.fit, &failures);
        self.adopt_line(pair, &grounding, line, replaced, events)
            .map(|()| None)
    }

    /// Rule "failures stay excluded": besides the pair's earlier failures,
    /// every other failure of the action inside the successes' ranges (those
    /// of a pass without ADKRA included). No bound can exclude such a
    /// failure, so the line must, or a refit would readmit it.
    fn failures_to_exclude(
        &self,
        pair: &PairFailure<'_>,
        successes: &[(f64, f64)],
        mut failures: Vec<(f64, f64)>,
    ) -> Vec<(f64, f64)> {
        let range = |values: &mut dyn Iterator<Item = f64>| {
            values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), it| {
                (lo.min(it), hi.max(it))
            })
        };
        let (x_range, y_range) = (
            range(&mut successes.iter().map(|it| it.0)),
            range(&mut successes.iter().map(|it| it.1)),
        );
        let within = |value: f64, (lo, hi): (f64, f64)| (lo..=hi).contains(&value);
        let execution = pair.execution;
        for failure in self.experience.failures_of(pair.table.id) {
            if failure.id.is_some() && failure.id == execution.id {
                continue;
            }
            let values = self.values(pair.table, failure);
            let (Some(x), Some(y)) = (values[pair.master.idx.0], values[pair.slave.idx.0]) else {
                continue;
            };
            if within(x, x_range)
                && within(y, y_range)
                && !failures.contains(&(x, y))
                && (x, y) != pair.point()
            {
                failures.push((x, y));
            }
        }
        failures
    }

    /// Rule "piecewise boundary": a refit replaces a learned line of the
    /// pair (same side, over every master value) only if it still excludes
    /// every earlier failure that line excluded; otherwise the new line is
    /// added beside it (a curved success region is bounded by several
    /// lines, each a precondition).
    fn line_replaced_by(
        &self,
        pair: &PairFailure<'_>,
        grounding: &Grounding,
        fit: &LineFit,
        failures: &[(f64, f64)],
    ) -> Option<Learned> {
        self.knowledge
            .learned
            .iter()
            .filter(|it| fit.range.is_none() && it.precondition.range.is_none())
            .filter(|it| {
                it.master == pair.master.id
                    && it.slave == pair.slave.id
                    && it.precondition.action == pair.table.action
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
            .cloned()
    }

    /// Algorithm 4 for a line: its coefficients (and interval) become
    /// temporary refinements, the precondition joins the knowledge (or the
    /// replaced line takes the new coefficients), and a success of the
    /// action later confirms or rejects it.
    fn adopt_line(
        &mut self,
        pair: &PairFailure<'_>,
        grounding: &Grounding,
        line: line::LearnedLine,
        replaced: Option<Learned>,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let (table, execution) = (pair.table, pair.execution);
        let (master_name, slave_name) = (&pair.master.name, &pair.slave.name);
        let fit = line.fit;
        let Some(LineChange {
            unchanged,
            precondition,
            c0_key,
            c1_key,
            mut reports,
            targets,
            values,
        }) = self.line_change(pair, grounding, fit, replaced.as_ref())
        else {
            return Ok(());
        };
        // The offset's fit belongs to the `c0` coefficient's report.
        if let Some(first) = reports.first_mut() {
            first.estimate = line.estimate.map(Box::new);
        }
        if replaced.is_some() && unchanged {
            events.push(Event::NotRefined {
                execution: execution.id.map(|it| it.0),
                action: table.action.clone(),
                reason: "the learned relationship already excludes this failure".into(),
            });
            return Ok(());
        }
        let mut ids = Vec::new();
        if let Some(ledger) = &mut self.ledger {
            let specs: Vec<RefinementSpec> =
                reports.iter().map(|it| spec_of(it, execution.id)).collect();
            let applied = ledger.apply_refinements(
                &specs,
                &format!(
                    "learned relationship {slave_name} / {master_name} of {}",
                    table.action
                ),
            )?;
            for (report, applied) in reports.iter_mut().zip(&applied) {
                report.refinement = Some(applied.refinement.0);
                ids.push(applied.refinement);
            }
            if replaced.is_none() {
                let spec = RelationshipSpec {
                    action: table.action.clone(),
                    master: master_name.clone(),
                    slave: slave_name.clone(),
                    kind: "linear".into(),
                    params: serde_json::json!({ "c0": c0_key.to_string(), "c1": c1_key.to_string() }),
                };
                ledger.add_relationship(&spec)?;
            }
        }
        let precondition_c0 = precondition.c0.clone();
        if replaced.is_none() {
            self.knowledge.learned.push(Learned {
                precondition,
                master: pair.master.id,
                slave: pair.slave.id,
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
            action: pair.table.id,
            report: reports[0].clone(),
            refinement_ids: ids,
            attribute: pair.slave.id,
            targets,
            learned,
            check: PendingCheck::Line {
                master: pair.master.id,
                fit,
                slack: line.slack,
            },
        });
        for report in reports {
            self.reports.push(report.clone());
            events.push(Event::Refinement(report));
        }
        Ok(())
    }

    /// What a learned line changes: the precondition (new, or the replaced
    /// line's), the ground coefficients and range ends it sets, and a
    /// temporary report per value. `None` when a coefficient does not
    /// ground in this execution.
    fn line_change(
        &self,
        pair: &PairFailure<'_>,
        grounding: &Grounding,
        fit: LineFit,
        replaced: Option<&Learned>,
    ) -> Option<LineChange> {
        let (table, execution) = (pair.table, pair.execution);
        let (master_name, slave_name) = (&pair.master.name, &pair.slave.name);
        let precondition = match replaced {
            Some(learned) => learned.precondition.clone(),
            None => self.new_precondition(
                table,
                grounding,
                pair.master.idx,
                pair.slave.idx,
                fit.lower,
                fit.range.is_some(),
                None,
            ),
        };
        let (Some(c0_key), Some(c1_key)) = (
            grounding.ground_fluent(&precondition.c0),
            grounding.ground_fluent(&precondition.c1),
        ) else {
            return None;
        };
        let bound_of = |key: &GroundAtom| {
            self.knowledge
                .bounds
                .get(&BoundTarget::InitFluent(key.clone()))
                .copied()
        };
        let (old_c0, old_c1) = (bound_of(&c0_key), bound_of(&c1_key));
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
            "collective anomaly ({master_name} = {}, {slave_name} = {}, score {:.3}): \
             learned {slave_name} {} {} + {} * {master_name}{within}",
            pair.master.value,
            pair.slave.value,
            pair.score,
            op.symbol(),
            fit.c0,
            fit.c1
        );
        let make_report = |bound: &GroundAtom, old: Option<f64>, new: f64| RefinementReport {
            execution: execution.id.map(|it| it.0),
            action: table.action.clone(),
            args: execution.args.clone(),
            attribute: slave_name.clone(),
            value: pair.slave.value,
            kind: AnomalyKind::Collective,
            constraint: constraint.clone(),
            bound: bound.to_string(),
            old_value: old,
            new_value: new,
            learned_value: new,
            status: RefinementStatus::Temporary,
            reason: reason.clone(),
            refinement: None,
            estimate: None,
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
                let key = grounding.ground_fluent(term)?;
                reports.push(make_report(&key, None, value));
                targets.push(BoundTarget::InitFluent(key));
                values.push(value);
            }
        }
        Some(LineChange {
            unchanged: old_c0 == Some(fit.c0) && old_c1 == Some(fit.c1),
            precondition,
            c0_key,
            c1_key,
            reports,
            targets,
            values,
        })
    }

    /// The first conjunct of the input precondition that relates the pair
    /// (reads both attributes' functions) and fails on the execution's
    /// observed values, as PDDL text.
    fn input_relationship_excluding(&self, pair: &PairFailure<'_>) -> Option<String> {
        let (table, execution) = (pair.table, pair.execution);
        let (master, slave) = (pair.master.idx, pair.slave.idx);
        let n_input = ast::Gd::conjuncts_of(
            self.original_domain
                .action(&table.action)?
                .precondition
                .as_ref(),
        )
        .len();
        let action = self.domain.action(&table.action)?;
        let functions = |idx: AttributeIdx| fluent_names(&table.attributes[idx.0]);
        let (master_functions, slave_functions) = (functions(master), functions(slave));
        let world = planner::validate::World::new(&self.domain, &self.problem);
        let state = self.execution_state(execution);
        let mut bindings = planner::validate::Bindings::default();
        for (parameter, arg) in action.parameters.iter().zip(&execution.args) {
            bindings.bind(&parameter.name.text, arg);
        }
        ast::Gd::conjuncts_of(action.precondition.as_ref())
            .into_iter()
            .take(n_input)
            .filter(|gd| {
                let read = gd_functions(gd);
                !master_functions.is_disjoint(&read) && !slave_functions.is_disjoint(&read)
            })
            .find(|gd| !planner::validate::holds(&world, &state, gd, &bindings).unwrap_or(true))
            // On one line: the printer breaks long conditions over several.
            .map(|gd| {
                pddl_parse::print::print_gd(gd)
                    .split_whitespace()
                    .collect::<Vec<_>>()
                    .join(" ")
            })
    }

    /// The learned precondition for a pair: coefficient fluents named
    /// `<action>_<slave function>_c0/c1` (`<action>_<slave function>_<stem>_c0`
    /// with a stem: the pieces of a piecewise limit), with the parameters
    /// of the slave's existing bound fluent on the same side (none if it
    /// has none).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn new_precondition(
        &self,
        table: &ActionAttributes,
        grounding: &Grounding,
        master: AttributeIdx,
        slave: AttributeIdx,
        lower: bool,
        local: bool,
        stem: Option<&str>,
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
                Some((key.into_owned(), table.param_types[idx].clone()))
            })
            .collect();
        let stem = stem.map(|it| format!("{it}_")).unwrap_or_default();
        let unique = |suffix: &str| {
            let mut name = format!("{}_{slave_function}_{stem}{suffix}", table.action);
            while self.domain.function(&name).is_some() {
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

/// Whether `point` lies below the successes near it along the master (the
/// side of a limit no hull edge gives).
fn below_neighbours(successes: &[(f64, f64)], point: (f64, f64)) -> bool {
    let near = crate::detect::nearest_successes(successes, point, 8);
    let mean = near.iter().map(|it| it.1).sum::<f64>() / near.len().max(1) as f64;
    point.1 < mean
}

/// The functions a condition reads.
fn gd_functions(gd: &ast::Gd) -> BTreeSet<String> {
    use ast::GdKind;
    let mut res = BTreeSet::new();
    match &gd.kind {
        GdKind::Compare(_, left, right) => {
            res.extend(fluent_names(left));
            res.extend(fluent_names(right));
        }
        GdKind::And(parts) | GdKind::Or(parts) => {
            for part in parts {
                res.extend(gd_functions(part));
            }
        }
        GdKind::Not(inner) => res.extend(gd_functions(inner)),
        GdKind::Imply(antecedent, consequent) => {
            res.extend(gd_functions(antecedent));
            res.extend(gd_functions(consequent));
        }
        _ => {}
    }
    res
}
