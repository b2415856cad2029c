//! Operator counting (`hlp`): a linear program over how often each operator
//! is applied from the evaluated state, minimising their total cost.
//!
//! The relaxations of [`super::relax`] ignore what actions consume: an
//! action that adds cash counts as progress even when the goods it sells
//! cost as much to buy. Counting operators sees the flows instead. With
//! `x_a` the number of applications of operator `a` and `net_a(e)` its
//! (constant) change of a linear expression `e`, every plan from `s`
//! satisfies
//!
//! - for each numeric goal `e >= 0`: `e(s) + sum_a net_a(e) x_a >= 0`;
//! - for each goal fact `g`: `[g in s] + sum(adders of g that do not need
//!   it) x_a - sum(deleters that need it) x_a >= 1`; each false-to-true
//!   change of `g` is an application of the first kind and each
//!   application of the second is a true-to-false change;
//! - for each linear expression `e` that preconditions bound, an
//!   invariant: when every operator that decreases `e` needs `e >= b_a`
//!   and decreases it by `d_a`, no application leaves `e` below
//!   `L = min_a (b_a - d_a)`, and the others only raise it, so along every
//!   plan `e` stays at least `min(e(s), L)`:
//!   `e(s) + sum_a net_a(e) x_a >= min(e(s), L)`. This is what makes a
//!   consumer need a producer (cash spent on goods must be earned first,
//!   sold goods must be bought).
//!
//! Preconditions are otherwise ignored, so the optimum is a lower bound on
//! the cost of every plan whose operators have constant nets. The
//! heuristic is not used as a proof, though: conditional effects are
//! counted as if they fire when they help, and state-dependent nets are
//! read in the evaluated state, as `hadd` reads them. An infeasible
//! program therefore only ranks a state last; dead ends are left to the
//! relaxation, which is sound.

use super::relax::net_change;
use crate::state::State;
use crate::task::{FactId, LinExpr, NumCond, Operator, Task};
use microlp::{ComparisonOp, OptimizationDirection, Problem};
use std::collections::HashMap;

/// What an infeasible program adds to the fallback value: the state is
/// ranked after every state with a feasible program.
pub(super) const INFEASIBLE_PENALTY: f64 = 1e9;

/// How much one application of an operator changes a row's expression.
#[derive(Clone, Debug)]
enum Coefficient {
    Const(f64),
    /// Read in the evaluated state.
    Dynamic(LinExpr),
}

#[derive(Clone, Debug)]
enum Bound {
    /// `expr(s) + sum >= 0`.
    Goal(LinExpr),
    /// `[fact in s] + sum >= 1`.
    Fact(FactId),
    /// `expr(s) + sum >= min(expr(s), floor)`.
    Invariant { expr: LinExpr, floor: f64 },
}

#[derive(Clone, Debug)]
struct Row {
    bound: Bound,
    /// `(column, coefficient)`, one entry per column at most.
    entries: Vec<(u32, Coefficient)>,
}

/// The program's rows and columns, built once per task.
pub(crate) struct OperatorCounting {
    /// The cost of each column's operator.
    costs: Vec<f64>,
    rows: Vec<Row>,
    has_invariants: bool,
}

impl OperatorCounting {
    /// The rows for `task`'s goal and for the invariants its preconditions
    /// imply. With `unit_costs` every operator counts as 1.
    pub(crate) fn new(task: &Task, unit_costs: bool) -> OperatorCounting {
        let mut columns = Columns::default();
        let updaters = updaters(task);
        let goal_conjunctions = single_conjunctions(task);
        let mut goal_facts: Vec<FactId> = goal_conjunctions
            .iter()
            .flat_map(|conj| conj.pos.iter().copied())
            .collect();
        goal_facts.sort_unstable();
        goal_facts.dedup();
        let mut rows = fact_rows(task, &goal_facts, &mut columns);
        for conj in &goal_conjunctions {
            for cond in &conj.num {
                let cond = &task.num_conds[cond.0 as usize];
                rows.extend(goal_row(task, cond, &updaters, &mut columns));
            }
        }
        let invariants = invariant_rows(task, &updaters, &mut columns);
        let has_invariants = !invariants.is_empty();
        rows.extend(invariants);
        let costs = columns
            .ops
            .iter()
            .map(|&op| {
                if unit_costs {
                    1.0
                } else {
                    task.ops[op as usize].cost.max(0.0)
                }
            })
            .collect();
        OperatorCounting {
            costs,
            rows,
            has_invariants,
        }
    }

    /// Whether some invariant row bounds what operators consume: without
    /// one the program only counts goals, which the relaxations do better.
    pub(crate) fn sees_consumption(&self) -> bool {
        self.has_invariants
    }

    /// Whether every coefficient is a constant: then every plan from a
    /// state satisfies the program, and its optimum is a lower bound on
    /// the plan's cost (conditional effects counted as firing only make
    /// it lower).
    #[cfg(test)]
    pub(crate) fn is_relaxation(&self) -> bool {
        self.rows.iter().all(|row| {
            row.entries
                .iter()
                .all(|(_, coefficient)| matches!(coefficient, Coefficient::Const(_)))
        })
    }

    /// [`Self::sees_consumption`] without building the goal's rows.
    pub(crate) fn would_see_consumption(task: &Task) -> bool {
        !task.num_conds.is_empty()
            && !invariant_rows(task, &updaters(task), &mut Columns::default()).is_empty()
    }

    /// The optimum in `state`: `Some(Ok(cost))`, `Some(Err(()))` when the
    /// program is infeasible, `None` when the solver failed.
    pub(crate) fn evaluate(&self, state: &State) -> Option<Result<f64, ()>> {
        let mut problem = Problem::new(OptimizationDirection::Minimize);
        let mut vars: Vec<Option<microlp::Variable>> = vec![None; self.costs.len()];
        let mut terms: Vec<(microlp::Variable, f64)> = Vec::new();
        for row in &self.rows {
            let (now, floor) = match &row.bound {
                Bound::Goal(expr) => (expr.eval(&state.values), 0.0),
                Bound::Fact(fact) => (f64::from(u8::from(state.has(fact.0))), 1.0),
                Bound::Invariant { expr, floor } => {
                    let now = expr.eval(&state.values);
                    (now, now.min(*floor))
                }
            };
            let rhs = floor - now;
            if !rhs.is_finite() {
                continue;
            }
            terms.clear();
            for (column, coefficient) in &row.entries {
                let value = match coefficient {
                    Coefficient::Const(value) => *value,
                    Coefficient::Dynamic(expr) => expr.eval(&state.values),
                };
                if value == 0.0 || !value.is_finite() {
                    continue;
                }
                let var = *vars[*column as usize].get_or_insert_with(|| {
                    problem.add_var(self.costs[*column as usize], (0.0, f64::INFINITY))
                });
                terms.push((var, value));
            }
            // Rows that hold with every count at zero and that no column
            // can break are left out: most rows, in most states.
            if rhs <= 0.0 && terms.iter().all(|it| it.1 > 0.0) {
                continue;
            }
            problem.add_constraint(terms.as_slice(), ComparisonOp::Ge, rhs);
        }
        // The solver is young and documents that it may panic on hard
        // problems; a heuristic value is not worth a crashed planner.
        let solved =
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| problem.solve())).ok()?;
        match solved {
            Ok(outcome) => outcome.solution().map(|it| Ok(it.objective().max(0.0))),
            Err(microlp::Error::Infeasible) => Some(Err(())),
            Err(_) => None,
        }
    }
}

/// Operators that appear in some row, numbered in first-seen order.
#[derive(Default)]
struct Columns {
    ops: Vec<u32>,
    index: HashMap<u32, u32>,
}

impl Columns {
    fn of(&mut self, op: usize) -> u32 {
        let next = self.ops.len() as u32;
        *self.index.entry(op as u32).or_insert_with(|| {
            self.ops.push(op as u32);
            next
        })
    }
}

/// The goal's conjunctions that every goal state satisfies: the goal
/// itself when it is one conjunction, and each clause that is one.
fn single_conjunctions(task: &Task) -> Vec<&crate::task::Conjunction> {
    let mut found = Vec::new();
    if let [only] = task.goal.as_slice() {
        found.push(only);
    }
    for clause in &task.goal_clauses {
        if let [only] = clause.as_slice() {
            found.push(only);
        }
    }
    found
}

/// One row per goal fact that some operator adds.
fn fact_rows(task: &Task, goal_facts: &[FactId], columns: &mut Columns) -> Vec<Row> {
    let row_of = |fact: &FactId| goal_facts.binary_search(fact).ok();
    let mut entries: Vec<Vec<(u32, Coefficient)>> = vec![Vec::new(); goal_facts.len()];
    let mut has_adder = vec![false; goal_facts.len()];
    let mut touched = Vec::new();
    for (idx, op) in task.ops.iter().enumerate() {
        touched.clear();
        let adds = op
            .effects
            .add
            .iter()
            .chain(op.cond_effects.iter().flat_map(|it| it.effects.add.iter()));
        touched.extend(adds.chain(&op.effects.del).filter_map(row_of));
        touched.sort_unstable();
        touched.dedup();
        for &row in &touched {
            let fact = goal_facts[row];
            let needs = op.pre.pos.contains(&fact);
            let adds = op.effects.add.contains(&fact)
                || op
                    .cond_effects
                    .iter()
                    .any(|it| it.effects.add.contains(&fact));
            let coefficient = if adds && !needs {
                has_adder[row] = true;
                1.0
            } else if !adds && needs && op.effects.del.contains(&fact) {
                -1.0
            } else {
                continue;
            };
            entries[row].push((columns.of(idx), Coefficient::Const(coefficient)));
        }
    }
    // A fact no operator adds is derived (axioms set it) or out of reach;
    // either way its row would say nothing true.
    goal_facts
        .iter()
        .zip(entries)
        .zip(has_adder)
        .filter(|(_, has_adder)| *has_adder)
        .map(|((&fact, entries), _)| Row {
            bound: Bound::Fact(fact),
            entries,
        })
        .collect()
}

/// The change of `expr` by one application of `op`: unconditional effects,
/// plus each conditional one where it helps. `None` when some effect on it
/// is not linear.
fn operator_net(expr: &LinExpr, op: &Operator) -> Option<Coefficient> {
    let mut total = net_change(expr, &op.effects)?;
    for conditional in &op.cond_effects {
        let net = net_change(expr, &conditional.effects)?;
        if !net.is_constant() {
            return None;
        }
        if net.constant > 0.0 {
            total = crate::ground::add_linear(&total, &net, 1.0);
        }
    }
    Some(if total.is_constant() {
        Coefficient::Const(total.constant)
    } else {
        Coefficient::Dynamic(total)
    })
}

fn goal_row(
    task: &Task,
    cond: &NumCond,
    updaters: &[Vec<u32>],
    columns: &mut Columns,
) -> Option<Row> {
    let expr = cond.expr.as_linear()?;
    let mut entries = Vec::new();
    for idx in candidates(expr, updaters) {
        let op = &task.ops[idx as usize];
        entries.push((columns.of(idx as usize), operator_net(expr, op)?));
    }
    Some(Row {
        bound: Bound::Goal(expr.clone()),
        entries,
    })
}

/// The operators that update some fluent of `expr`, in id order.
fn candidates(expr: &LinExpr, updaters: &[Vec<u32>]) -> Vec<u32> {
    let mut found: Vec<u32> = expr
        .terms
        .iter()
        .flat_map(|(fluent, _)| updaters[fluent.0 as usize].iter().copied())
        .collect();
    found.sort_unstable();
    found.dedup();
    found
}

/// `expr`'s terms scaled so the first weight is 1 or -1, and the factor
/// that was divided out (positive, so the direction of `>=` is kept).
fn normalised(expr: &LinExpr) -> Option<(LinExpr, f64)> {
    let scale = expr.terms.first()?.1.abs();
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    let terms = expr
        .terms
        .iter()
        .map(|&(fluent, weight)| (fluent, weight / scale))
        .collect();
    Some((
        LinExpr {
            terms,
            constant: 0.0,
            magnitude: 0.0,
        },
        scale,
    ))
}

fn key(expr: &LinExpr) -> Vec<(u32, u64)> {
    expr.terms
        .iter()
        .map(|&(fluent, weight)| (fluent.0, weight.to_bits()))
        .collect()
}

/// Per fluent, the operators with an effect (conditional or not) on it.
fn updaters(task: &Task) -> Vec<Vec<u32>> {
    let mut updaters: Vec<Vec<u32>> = vec![Vec::new(); task.n_fluents()];
    for (idx, op) in task.ops.iter().enumerate() {
        let effect_sets =
            std::iter::once(&op.effects).chain(op.cond_effects.iter().map(|it| &it.effects));
        for effects in effect_sets {
            for effect in &effects.num {
                let list = &mut updaters[effect.target.0 as usize];
                if list.last() != Some(&(idx as u32)) {
                    list.push(idx as u32);
                }
            }
        }
    }
    updaters
}

/// The invariant rows: one per distinct linear expression that some
/// precondition bounds from below and that every operator decreasing it
/// bounds too.
fn invariant_rows(task: &Task, updaters: &[Vec<u32>], columns: &mut Columns) -> Vec<Row> {
    // Per normalised expression, the lower bound each numeric condition
    // puts on it, by condition id.
    let mut expressions: Vec<LinExpr> = Vec::new();
    let mut by_key: HashMap<Vec<(u32, u64)>, usize> = HashMap::new();
    let mut cond_bound: HashMap<u32, (usize, f64)> = HashMap::new();
    for (idx, cond) in task.num_conds.iter().enumerate() {
        let Some(lin) = cond.expr.as_linear() else {
            continue;
        };
        let Some((expr, scale)) = normalised(lin) else {
            continue;
        };
        let next = expressions.len();
        let slot = *by_key.entry(key(&expr)).or_insert_with(|| {
            expressions.push(expr);
            next
        });
        cond_bound.insert(idx as u32, (slot, -lin.constant / scale));
    }
    let mut slots: Vec<usize> = task
        .ops
        .iter()
        .flat_map(|op| op.pre.num.iter())
        .filter_map(|cond| cond_bound.get(&cond.0).map(|it| it.0))
        .collect();
    slots.sort_unstable();
    slots.dedup();
    let mut rows = Vec::new();
    'expressions: for slot in slots {
        let expr = &expressions[slot];
        let mut floor = f64::INFINITY;
        let mut entries = Vec::new();
        for idx in candidates(expr, updaters) {
            let op = &task.ops[idx as usize];
            let Some(Coefficient::Const(net)) = operator_net(expr, op) else {
                continue 'expressions;
            };
            // A decrease under a condition is not covered by the
            // operator's precondition.
            for conditional in &op.cond_effects {
                match net_change(expr, &conditional.effects) {
                    Some(it) if it.is_constant() && it.constant >= 0.0 => {}
                    _ => continue 'expressions,
                }
            }
            if net < 0.0 {
                let needed = op
                    .pre
                    .num
                    .iter()
                    .filter_map(|cond| cond_bound.get(&cond.0))
                    .filter(|it| it.0 == slot)
                    .map(|it| it.1)
                    .fold(f64::NEG_INFINITY, f64::max);
                if !needed.is_finite() {
                    continue 'expressions;
                }
                floor = floor.min(needed + net);
            }
            if net != 0.0 {
                entries.push((columns.of(idx as usize), Coefficient::Const(net)));
            }
        }
        // Nothing decreases it: the row could never bind.
        if floor.is_finite() {
            rows.push(Row {
                bound: Bound::Invariant {
                    expr: expr.clone(),
                    floor,
                },
                entries,
            });
        }
    }
    rows
}
