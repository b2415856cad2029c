//! From raw reachable operators to the final [`Task`]: constant folding of
//! fluents nothing reachable changes, metric -> operator costs, removal of
//! facts and fluents nothing reads, dense renumbering.

use super::instantiate::{binary, RawConj, RawTask, AUX, MONITOR, RUNNING, TIL};
use super::lifted::LiftedTask;
use super::reach::Reached;
use super::GroundError;
use crate::axioms::{Axiom, Axioms};
use crate::task::{
    CondEffect, Conjunction, CostModel, Effects, Expr, ExprTree, FactId, FluentId, LinExpr,
    NumCond, NumCondId, NumEffect, Operator, Snap, Task,
};
use pddl_parse::ast::{ArithOp, AssignOp};
use std::collections::HashMap;

const NONE: u32 = u32::MAX;

pub fn finish(lifted: &LiftedTask, raw: RawTask, reached: &Reached) -> Result<Task, GroundError> {
    let ops: Vec<_> = raw
        .ops
        .iter()
        .zip(&reached.ops)
        .filter(|it| *it.1)
        .map(|it| it.0)
        .collect();
    // Fluents no reachable operator changes are constants.
    let mut modified = vec![false; raw.fluents.len()];
    let mut deleted = vec![false; raw.facts.len()];
    for op in &ops {
        for effects in std::iter::once(&op.effects).chain(op.cond.iter().map(|it| &it.effects)) {
            for effect in &effects.num {
                modified[effect.target.0 as usize] = true;
            }
            for del in &effects.del {
                deleted[del.0 as usize] = true;
            }
        }
        // Written by a durative action, perhaps with no net effect: false
        // meanwhile, or read and written by others at one time; the
        // schedule needs both its reads and its writes, so it is not static.
        for &fact in &op.touched {
            deleted[fact as usize] = true;
        }
    }
    let constant = |fluent: FluentId| -> Option<f64> {
        (!modified[fluent.0 as usize]).then(|| raw.fluent_init[fluent.0 as usize])
    };
    let mut initially = vec![false; raw.facts.len()];
    for &fact in &raw.init_facts {
        initially[fact as usize] = true;
    }
    let always_true = |fact: u32| initially[fact as usize] && !deleted[fact as usize];

    // Simplify every conjunction once: `None` when it can never hold.
    let simplify = |conj: &RawConj| -> Option<RawConj> {
        let mut res = RawConj::default();
        for &fact in &conj.pos {
            if !reached.facts[fact as usize] {
                return None;
            }
            if !always_true(fact) {
                res.pos.push(fact);
            }
        }
        for &fact in &conj.neg {
            if always_true(fact) {
                return None;
            }
            if reached.facts[fact as usize] {
                res.neg.push(fact);
            }
        }
        for cond in &conj.num {
            let expr = fold(&cond.expr, &constant);
            match &expr {
                Expr::Linear(lin) if lin.is_constant() => {
                    if !cond.holds_for(lin.constant, lin.magnitude) {
                        return None;
                    }
                }
                _ => res.num.push(NumCond {
                    expr,
                    strict: cond.strict,
                }),
            }
        }
        Some(res)
    };
    struct Simple<'a> {
        raw: &'a super::instantiate::RawOp,
        pre: RawConj,
        cond: Vec<(Vec<RawConj>, Effects)>,
        effects: Effects,
        snap: Option<super::instantiate::RawSnap>,
    }
    let fold_effects = |effects: &Effects| Effects {
        add: effects.add.clone(),
        del: effects.del.clone(),
        num: effects
            .num
            .iter()
            .map(|it| NumEffect {
                target: it.target,
                op: it.op,
                rhs: fold(&it.rhs, &constant),
            })
            .collect(),
    };
    let mut simple_ops = Vec::new();
    for op in &ops {
        let Some(pre) = simplify(&op.pre) else {
            continue;
        };
        let effects = fold_effects(&op.effects);
        // An update by a value that is not a finite number (an undefined
        // static fluent, a division by zero) makes the action inapplicable
        // (PDDL 2.1, and `state::apply`). Dropped here, it never reaches
        // the cost model, where it would read as an unknown or infinite
        // cost and the plan would be one the validator rejects.
        if effects.num.iter().any(|it| is_non_finite(&it.rhs)) {
            continue;
        }
        let cond = op
            .cond
            .iter()
            .filter_map(|cond| {
                let disjuncts: Vec<RawConj> = cond.condition.iter().filter_map(simplify).collect();
                (!disjuncts.is_empty()).then(|| (disjuncts, fold_effects(&cond.effects)))
            })
            .collect();
        // A start whose invariant can never hold cannot run.
        let snap = match &op.snap {
            None => None,
            Some(snap) => {
                let invariant: Vec<RawConj> = snap.invariant.iter().filter_map(simplify).collect();
                if snap.start && invariant.is_empty() {
                    continue;
                }
                Some(super::instantiate::RawSnap {
                    start: snap.start,
                    running: snap.running,
                    lower: snap.lower.as_ref().map(|it| fold(it, &constant)),
                    upper: snap.upper.as_ref().map(|it| fold(it, &constant)),
                    invariant,
                })
            }
        };
        simple_ops.push(Simple {
            raw: op,
            pre,
            cond,
            effects,
            snap,
        });
    }
    // Rules whose body can hold, simplified like preconditions.
    let rules: Vec<(&super::instantiate::RawOp, RawConj)> = raw
        .axioms
        .iter()
        .zip(&reached.axioms)
        .filter(|it| *it.1)
        .filter_map(|(rule, _)| simplify(&rule.pre).map(|body| (rule, body)))
        .collect();
    let goal: Vec<RawConj> = raw.goal.iter().filter_map(simplify).collect();
    let mut goal_clauses: Vec<Vec<RawConj>> = Vec::new();
    let mut goal = goal;
    for clause in &raw.goal_clauses {
        let disjuncts: Vec<RawConj> = clause.iter().filter_map(simplify).collect();
        if disjuncts.is_empty() {
            // A clause no state satisfies: so is the goal.
            goal.clear();
        } else if !disjuncts
            .iter()
            .any(|it| it.pos.is_empty() && it.neg.is_empty() && it.num.is_empty())
        {
            goal_clauses.push(disjuncts);
        }
    }
    if goal.is_empty() {
        goal_clauses.clear();
    }

    // Costs from the metric.
    let metric = raw.metric.as_ref().map(|it| fold(it, &constant));
    let op_effects: Vec<(&Effects, Vec<&Effects>)> = simple_ops
        .iter()
        .map(|op| (&op.effects, op.cond.iter().map(|it| &it.1).collect()))
        .collect();
    let (cost_model, costs, metric_offset) = metric_costs(metric.as_ref(), &op_effects, &raw);

    // Which facts and fluents are read by anything.
    let mut fact_read = vec![false; raw.facts.len()];
    let mut fluent_read = vec![false; raw.fluents.len()];
    let mut buffer = Vec::new();
    let mut mark_conj = |conj: &RawConj, fact_read: &mut Vec<bool>, fluent_read: &mut Vec<bool>| {
        for &fact in conj.pos.iter().chain(&conj.neg) {
            fact_read[fact as usize] = true;
        }
        for cond in &conj.num {
            buffer.clear();
            cond.expr.fluents(&mut buffer);
            for fluent in &buffer {
                fluent_read[fluent.0 as usize] = true;
            }
        }
    };
    for op in &simple_ops {
        // A conditional update by a value that is not finite makes the
        // action inapplicable where its condition holds: its target stays
        // in the state so that `state::apply` sees the update and refuses.
        for (_, effects) in &op.cond {
            for effect in &effects.num {
                if is_non_finite(&effect.rhs) {
                    fluent_read[effect.target.0 as usize] = true;
                }
            }
        }
        // The schedule reads durations in the state an action starts in.
        if let Some(duration) = &op.raw.duration {
            let mut read = Vec::new();
            fold(duration, &constant).fluents(&mut read);
            for fluent in read {
                fluent_read[fluent.0 as usize] = true;
            }
        }
        mark_conj(&op.pre, &mut fact_read, &mut fluent_read);
        // The temporal search reads invariants, bounds and running facts.
        if let Some(snap) = &op.snap {
            fact_read[snap.running as usize] = true;
            for conj in &snap.invariant {
                mark_conj(conj, &mut fact_read, &mut fluent_read);
            }
            let mut read = Vec::new();
            for bound in snap.lower.iter().chain(&snap.upper) {
                bound.fluents(&mut read);
            }
            for fluent in read {
                fluent_read[fluent.0 as usize] = true;
            }
        }
        // The schedule reads what durative actions write.
        for &fact in &op.raw.touched {
            fact_read[fact as usize] = true;
        }
        for (disjuncts, _) in &op.cond {
            for conj in disjuncts {
                mark_conj(conj, &mut fact_read, &mut fluent_read);
            }
        }
    }
    for conj in goal.iter().chain(goal_clauses.iter().flatten()) {
        mark_conj(conj, &mut fact_read, &mut fluent_read);
    }
    // Constraints read their condition facts and keep their monitor facts.
    for monitor in &raw.monitors {
        for fact in monitor.facts() {
            fact_read[fact.0 as usize] = true;
        }
    }
    // What a rule reads matters when its head is read.
    let mut rule_read = vec![false; rules.len()];
    loop {
        let mut changed = false;
        for (idx, (rule, body)) in rules.iter().enumerate() {
            if !rule_read[idx] && fact_read[rule.effects.add[0].0 as usize] {
                rule_read[idx] = true;
                changed = true;
                mark_conj(body, &mut fact_read, &mut fluent_read);
            }
        }
        if !changed {
            break;
        }
    }
    loop {
        let mut changed = false;
        for op in &simple_ops {
            let all = std::iter::once(&op.effects).chain(op.cond.iter().map(|it| &it.1));
            for effects in all {
                for effect in &effects.num {
                    if fluent_read[effect.target.0 as usize] {
                        let mut read = Vec::new();
                        effect.rhs.fluents(&mut read);
                        for fluent in read {
                            if !fluent_read[fluent.0 as usize] {
                                fluent_read[fluent.0 as usize] = true;
                                changed = true;
                            }
                        }
                    }
                }
            }
        }
        if !changed {
            break;
        }
    }

    // Dense ids.
    let mut fact_map = vec![NONE; raw.facts.len()];
    let mut fact_names = Vec::new();
    for (idx, key) in raw.facts.iter().enumerate() {
        if fact_read[idx] && reached.facts[idx] && !always_true(idx as u32) {
            fact_map[idx] = fact_names.len() as u32;
            fact_names.push(match key[0] {
                AUX => format!("(disjunction-{})", key[1]),
                RUNNING => format!("(running-{})", key[1]),
                TIL => format!("(timed-literals-{})", key[1]),
                MONITOR => format!("(monitor-{})", key[1]),
                pred => symbol_name(&lifted.preds[pred as usize].name, key, lifted),
            });
        }
    }
    let mut fluent_map = vec![NONE; raw.fluents.len()];
    let mut fluent_names = Vec::new();
    let mut init_values = Vec::new();
    for (idx, key) in raw.fluents.iter().enumerate() {
        if fluent_read[idx] && modified[idx] {
            fluent_map[idx] = fluent_names.len() as u32;
            fluent_names.push(symbol_name(
                &lifted.funcs[key[0] as usize].name,
                key,
                lifted,
            ));
            init_values.push(raw.fluent_init[idx]);
        }
    }
    let mut num_conds: Vec<NumCond> = Vec::new();
    let mut num_index: HashMap<String, u32> = HashMap::new();
    let remap_expr = |expr: &Expr| {
        let mut expr = expr.clone();
        expr.map_fluents(&|it| FluentId(fluent_map[it.0 as usize]));
        expr
    };
    let mut convert_conj = |conj: &RawConj| -> Conjunction {
        let mut res = Conjunction {
            pos: conj
                .pos
                .iter()
                .map(|&it| FactId(fact_map[it as usize]))
                .collect(),
            neg: conj
                .neg
                .iter()
                .map(|&it| FactId(fact_map[it as usize]))
                .collect(),
            num: Vec::new(),
        };
        for cond in &conj.num {
            let cond = NumCond {
                expr: remap_expr(&cond.expr),
                strict: cond.strict,
            };
            let key = format!("{cond:?}");
            let id = *num_index.entry(key).or_insert_with(|| {
                num_conds.push(cond);
                num_conds.len() as u32 - 1
            });
            if !res.num.contains(&NumCondId(id)) {
                res.num.push(NumCondId(id));
            }
        }
        res
    };
    let convert_effects = |effects: &Effects| Effects {
        add: effects
            .add
            .iter()
            .filter(|it| fact_map[it.0 as usize] != NONE)
            .map(|it| FactId(fact_map[it.0 as usize]))
            .collect(),
        del: effects
            .del
            .iter()
            .filter(|it| fact_map[it.0 as usize] != NONE)
            .map(|it| FactId(fact_map[it.0 as usize]))
            .collect(),
        num: effects
            .num
            .iter()
            .filter(|it| fluent_map[it.target.0 as usize] != NONE)
            .map(|it| NumEffect {
                target: FluentId(fluent_map[it.target.0 as usize]),
                op: it.op,
                rhs: remap_expr(&it.rhs),
            })
            .collect(),
    };
    let is_empty = |effects: &Effects| {
        effects.add.is_empty() && effects.del.is_empty() && effects.num.is_empty()
    };
    let mut final_ops = Vec::new();
    for (op, cost) in simple_ops.iter().zip(costs) {
        let pre = convert_conj(&op.pre);
        let effects = convert_effects(&op.effects);
        let cond_effects: Vec<CondEffect> = op
            .cond
            .iter()
            .map(|(disjuncts, effects)| CondEffect {
                condition: disjuncts.iter().map(&mut convert_conj).collect(),
                effects: convert_effects(effects),
            })
            .filter(|it| !is_empty(&it.effects))
            .collect();
        if is_empty(&effects) && cond_effects.is_empty() {
            continue;
        }
        final_ops.push(Operator {
            action: op.raw.action,
            args: op.raw.args.clone(),
            pre,
            effects,
            cond_effects,
            cost,
            duration: op
                .raw
                .duration
                .as_ref()
                .map(|it| remap_expr(&fold(it, &constant))),
            touched: op
                .raw
                .touched
                .iter()
                .filter(|it| fact_map[**it as usize] != NONE)
                .map(|it| FactId(fact_map[*it as usize]))
                .collect(),
            snap: op.snap.as_ref().map(|snap| {
                Box::new(Snap {
                    start: snap.start,
                    running: FactId(fact_map[snap.running as usize]),
                    lower: snap.lower.as_ref().map(&remap_expr),
                    upper: snap.upper.as_ref().map(&remap_expr),
                    invariant: snap.invariant.iter().map(&mut convert_conj).collect(),
                })
            }),
            at: op.raw.at,
        });
    }
    let mut axioms = Vec::new();
    let mut rule_spans = Vec::new();
    for ((rule, body), read) in rules.iter().zip(&rule_read) {
        let head = fact_map[rule.effects.add[0].0 as usize];
        if *read && head != NONE {
            axioms.push(Axiom {
                head: FactId(head),
                body: convert_conj(body),
            });
            rule_spans.push(match lifted.axioms.get(rule.action as usize) {
                Some(it) => it.span,
                None => lifted.goal_span,
            });
        }
    }
    let n_facts = fact_names.len();
    let axioms = Axioms::new(axioms.clone(), n_facts).map_err(|cycle| {
        let span = axioms
            .iter()
            .zip(&rule_spans)
            .find(|it| it.0.head == cycle.fact)
            .map_or(lifted.goal_span, |it| *it.1);
        GroundError::Unsupported {
            construct: format!(
                "a derived predicate defined through its own negation (`{}`)",
                fact_names[cycle.fact.0 as usize]
            ),
            span,
        }
    })?;
    // Monitor facts are reached and read by construction, and never
    // initially true, so each has a dense id.
    debug_assert!(raw
        .monitors
        .iter()
        .flat_map(|it| it.facts())
        .all(|it| fact_map[it.0 as usize] != NONE));
    let monitors = raw
        .monitors
        .iter()
        .map(|it| it.map_facts(&|fact| FactId(fact_map[fact.0 as usize])))
        .collect();
    let goal = goal.iter().map(&mut convert_conj).collect();
    let goal_clauses = goal_clauses
        .iter()
        .map(|clause| clause.iter().map(&mut convert_conj).collect())
        .collect();
    let init_facts = raw
        .init_facts
        .iter()
        .filter(|it| fact_map[**it as usize] != NONE)
        .map(|it| FactId(fact_map[*it as usize]))
        .collect();
    let mut task = Task {
        action_names: lifted
            .actions
            .iter()
            .map(|it| it.name.clone())
            .chain((!lifted.tils.is_empty()).then(|| "timed initial literals".to_string()))
            .collect(),
        object_names: lifted.objects.clone(),
        fact_names,
        fluent_names,
        num_conds,
        ops: final_ops,
        init_facts,
        init_values,
        goal,
        goal_clauses,
        axioms,
        monitors,
        temporal: lifted.temporal,
        makespan_metric: lifted.makespan_metric,
        concurrency_risk: lifted
            .actions
            .iter()
            .find_map(|it| it.temporal.as_ref()?.concurrency_risk.clone()),
        required_concurrency: lifted.required_concurrency.clone(),
        cost_model,
        metric_offset,
    };
    // An initial state that violates a constraint: no plan exists.
    let mut bits = crate::state::State::initial(&task).bits;
    if !crate::monitor::start(&task.monitors, &mut bits) {
        task.goal.clear();
        task.goal_clauses.clear();
    }
    Ok(task)
}

fn symbol_name(head: &str, key: &[u32], lifted: &LiftedTask) -> String {
    let mut name = format!("({head}");
    for arg in &key[1..] {
        name.push(' ');
        name.push_str(&lifted.objects[*arg as usize]);
    }
    name.push(')');
    name
}

/// Operator costs under the metric when it is a linear expression over
/// fluents that operators only change unconditionally by constant
/// `increase`/`decrease`, and every resulting cost is non-negative;
/// otherwise unit costs.
fn metric_costs(
    metric: Option<&Expr>,
    ops: &[(&Effects, Vec<&Effects>)],
    raw: &RawTask,
) -> (CostModel, Vec<f64>, f64) {
    let unit = (CostModel::Unit, vec![1.0; ops.len()], 0.0);
    let Some(Expr::Linear(lin)) = metric else {
        return unit;
    };
    let weight: HashMap<u32, f64> = lin.terms.iter().map(|it| (it.0 .0, it.1)).collect();
    let mut costs = Vec::with_capacity(ops.len());
    for op in ops {
        let mut cost = 0.0;
        for effect in &op.0.num {
            if let Some(w) = weight.get(&effect.target.0) {
                let Some(amount) = constant(&effect.rhs) else {
                    return unit;
                };
                cost += w * match effect.op {
                    AssignOp::Increase => amount,
                    AssignOp::Decrease => -amount,
                    _ => return unit,
                };
            }
        }
        for cond in &op.1 {
            if cond.num.iter().any(|it| weight.contains_key(&it.target.0)) {
                return unit;
            }
        }
        if cost.is_nan() || cost < 0.0 {
            return unit;
        }
        costs.push(cost);
    }
    let offset = lin.constant
        + lin
            .terms
            .iter()
            .map(|it| {
                let init = raw.fluent_init[it.0 .0 as usize];
                if init.is_nan() {
                    0.0
                } else {
                    it.1 * init
                }
            })
            .sum::<f64>();
    (CostModel::Metric, costs, offset)
}

/// Whether `expr` is a constant that is not a finite number.
fn is_non_finite(expr: &Expr) -> bool {
    constant(expr).is_some_and(|it| !it.is_finite())
}

fn constant(expr: &Expr) -> Option<f64> {
    match expr {
        Expr::Linear(lin) if lin.is_constant() => Some(lin.constant),
        _ => None,
    }
}

/// Substitutes constants for fluents and re-simplifies.
fn fold(expr: &Expr, constant: &dyn Fn(FluentId) -> Option<f64>) -> Expr {
    match expr {
        Expr::Linear(lin) => {
            let mut res = LinExpr {
                terms: Vec::with_capacity(lin.terms.len()),
                constant: lin.constant,
                magnitude: lin.magnitude,
            };
            for &(fluent, weight) in &lin.terms {
                match constant(fluent) {
                    Some(value) => {
                        res.constant += weight * value;
                        res.magnitude += (weight * value).abs();
                    }
                    None => res.terms.push((fluent, weight)),
                }
            }
            Expr::Linear(res)
        }
        Expr::Tree(tree) => match &**tree {
            ExprTree::Const(value) => Expr::Linear(LinExpr::constant(*value)),
            ExprTree::Fluent(fluent) => match constant(*fluent) {
                Some(value) => Expr::Linear(LinExpr::constant(value)),
                None => Expr::Linear(LinExpr {
                    terms: vec![(*fluent, 1.0)],
                    constant: 0.0,
                    magnitude: 0.0,
                }),
            },
            ExprTree::Add(a, b) => binary(ArithOp::Add, fold(a, constant), fold(b, constant)),
            ExprTree::Sub(a, b) => binary(ArithOp::Sub, fold(a, constant), fold(b, constant)),
            ExprTree::Mul(a, b) => binary(ArithOp::Mul, fold(a, constant), fold(b, constant)),
            ExprTree::Div(a, b) => binary(ArithOp::Div, fold(a, constant), fold(b, constant)),
        },
    }
}
