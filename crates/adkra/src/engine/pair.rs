//! Algorithm 1 on a collective (pair) anomaly: a learned linear
//! precondition between the pair's master and slave, over every value of
//! the master or on an interval of it, and Algorithm 4 for it.

use pddl_parse::ast::{self, CompOp};

use super::*;

impl Adkra {
    #[allow(clippy::too_many_arguments)]
    pub(super) fn refine_pair(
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
        // A relationship the input files already state (a line an earlier
        // run learned) may exclude this failure: refining the refined files
        // over the same experience must not learn the same line again.
        if let Some(conjunct) = self.input_relationship_excluding(table, execution, master, slave) {
            events.push(Event::NotRefined {
                execution: execution.id.map(|it| it.0),
                action: table.action.clone(),
                reason: format!("the input knowledge already excludes this failure: {conjunct}"),
            });
            return Ok(());
        }
        // Every other failure of the action inside the successes' ranges
        // counts as well (those of a pass without ADKRA included): a
        // bound cannot exclude it, so the lines must, and a refit that
        // would readmit one is added beside the old line instead (noise-free
        // seed 20's group experiment readmitted a failure of the first pass
        // that way and repeated it).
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
        for failure in self.failures.get(&table.action).into_iter().flatten() {
            if failure.id.is_some() && failure.id == execution.id {
                continue;
            }
            let values = self.values(table, failure);
            let (Some(x), Some(y)) = (values[master.0], values[slave.0]) else {
                continue;
            };
            if within(x, x_range)
                && within(y, y_range)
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
    /// The first conjunct of the input precondition that relates the pair
    /// (reads both attributes' functions) and fails on the execution's
    /// observed values, as PDDL text.
    fn input_relationship_excluding(
        &self,
        table: &ActionAttributes,
        execution: &Execution,
        master: AttributeIdx,
        slave: AttributeIdx,
    ) -> Option<String> {
        let n_input = crate::attributes::top_level_conjuncts(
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
        crate::attributes::top_level_conjuncts(action.precondition.as_ref())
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
