//! Relaxed reachability: facts are only ever added, fluents take values in
//! intervals that only widen. An `increase` by a possibly positive amount
//! sends the upper bound to +inf at once (the asymptotic relaxation of
//! AIBR), so the fixpoint is reached in few rounds. Optimistic: whatever is
//! reachable in the real task is reachable here.

use super::instantiate::{RawConj, RawTask};
use super::Halt;
use crate::search::Limits;
use crate::task::{Effects, Expr, ExprTree};
use pddl_parse::ast::AssignOp;

/// Rounds after which any still-moving bound is widened to infinity (only
/// chains of `assign`s between fluents can keep moving this long).
const WIDEN_AFTER: usize = 32;

/// Operators visited between two polls of the limits.
const POLL_EVERY: usize = 8192;

/// A closed interval; empty when `lo > hi` (an undefined fluent).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Interval {
    pub lo: f64,
    pub hi: f64,
}

impl Interval {
    const EMPTY: Interval = Interval {
        lo: f64::INFINITY,
        hi: f64::NEG_INFINITY,
    };

    fn point(value: f64) -> Interval {
        if value.is_nan() {
            Interval::EMPTY
        } else {
            Interval {
                lo: value,
                hi: value,
            }
        }
    }

    fn is_empty(self) -> bool {
        self.lo > self.hi || self.lo.is_nan() || self.hi.is_nan()
    }

    fn hull(self, other: Interval) -> Interval {
        if self.is_empty() {
            return other;
        }
        if other.is_empty() {
            return self;
        }
        Interval {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
        }
    }
}

/// What the relaxation reaches.
pub struct Reached {
    pub facts: Vec<bool>,
    pub ops: Vec<bool>,
    /// Rules whose body can hold (`RawTask::axioms`).
    pub axioms: Vec<bool>,
}

pub fn reachable(raw: &RawTask, limits: &Limits) -> Result<Reached, Halt> {
    let mut facts = vec![false; raw.facts.len()];
    for &fact in &raw.init_facts {
        facts[fact as usize] = true;
    }
    // Monitors change outside any operator: take their facts as reached.
    for monitor in &raw.monitors {
        for fact in monitor.facts() {
            facts[fact.0 as usize] = true;
        }
    }
    let mut values: Vec<Interval> = raw
        .fluent_init
        .iter()
        .map(|&it| Interval::point(it))
        .collect();
    // Rules are operators here: optimistic, since a negated condition is
    // taken as satisfiable and a derived fact, once reached, stays.
    let mut ops = vec![false; raw.ops.len() + raw.axioms.len()];
    let mut round = 0;
    loop {
        round += 1;
        let mut changed = false;
        for (idx, op) in raw.ops.iter().chain(&raw.axioms).enumerate() {
            if idx % POLL_EVERY == 0 {
                if let Some(status) = limits.check(0) {
                    return Err(Halt::Limit(status));
                }
            }
            if !ops[idx] {
                if !possible(&op.pre, &facts, &values) {
                    continue;
                }
                ops[idx] = true;
                changed = true;
            }
            changed |= relax_effects(&op.effects, &mut facts, &mut values, round);
            for cond in &op.cond {
                if cond
                    .condition
                    .iter()
                    .any(|conj| possible(conj, &facts, &values))
                {
                    changed |= relax_effects(&cond.effects, &mut facts, &mut values, round);
                }
            }
        }
        if !changed {
            break;
        }
    }
    let axioms = ops.split_off(raw.ops.len());
    Ok(Reached { facts, ops, axioms })
}

fn possible(conj: &RawConj, facts: &[bool], values: &[Interval]) -> bool {
    conj.pos.iter().all(|&it| facts[it as usize])
        && conj.num.iter().all(|cond| {
            let range = interval(&cond.expr, values);
            // Optimistic: strict or not, a maximum at zero (up to rounding)
            // may be enough.
            !range.is_empty() && crate::numeric::non_negative(range.hi, range.hi.abs() + 1.0)
        })
}

fn relax_effects(
    effects: &Effects,
    facts: &mut [bool],
    values: &mut [Interval],
    round: usize,
) -> bool {
    let mut changed = false;
    for add in &effects.add {
        if !facts[add.0 as usize] {
            facts[add.0 as usize] = true;
            changed = true;
        }
    }
    for effect in &effects.num {
        let rhs = interval(&effect.rhs, values);
        if rhs.is_empty() {
            continue;
        }
        let slot = effect.target.0 as usize;
        let old = values[slot];
        let base = if old.is_empty() {
            Interval::point(0.0)
        } else {
            old
        };
        let mut new = match effect.op {
            AssignOp::Assign => old.hull(rhs),
            AssignOp::Increase | AssignOp::Decrease => {
                let sign = if effect.op == AssignOp::Increase {
                    1.0
                } else {
                    -1.0
                };
                let (lo, hi) = if sign > 0.0 {
                    (rhs.lo, rhs.hi)
                } else {
                    (-rhs.hi, -rhs.lo)
                };
                let mut res = base;
                if hi > 0.0 {
                    res.hi = f64::INFINITY;
                }
                if lo < 0.0 {
                    res.lo = f64::NEG_INFINITY;
                }
                old.hull(res)
            }
            AssignOp::ScaleUp | AssignOp::ScaleDown => {
                if rhs.lo == 1.0 && rhs.hi == 1.0 || (base.lo == 0.0 && base.hi == 0.0) {
                    old.hull(base)
                } else {
                    Interval {
                        lo: f64::NEG_INFINITY,
                        hi: f64::INFINITY,
                    }
                }
            }
        };
        if round > WIDEN_AFTER && !old.is_empty() {
            if new.lo < old.lo {
                new.lo = f64::NEG_INFINITY;
            }
            if new.hi > old.hi {
                new.hi = f64::INFINITY;
            }
        }
        if new != old {
            values[slot] = new;
            changed = true;
        }
    }
    changed
}

/// Interval evaluation; NaN products of 0 and infinity count as 0.
pub fn interval(expr: &Expr, values: &[Interval]) -> Interval {
    match expr {
        Expr::Linear(lin) => {
            let mut res = Interval::point(lin.constant);
            for &(fluent, weight) in &lin.terms {
                let range = values[fluent.0 as usize];
                if range.is_empty() {
                    return Interval::EMPTY;
                }
                let scaled = mul(range, Interval::point(weight));
                res = Interval {
                    lo: res.lo + scaled.lo,
                    hi: res.hi + scaled.hi,
                };
            }
            res
        }
        Expr::Tree(tree) => match &**tree {
            ExprTree::Const(value) => Interval::point(*value),
            ExprTree::Fluent(fluent) => values[fluent.0 as usize],
            ExprTree::Add(a, b) => {
                let (a, b) = (interval(a, values), interval(b, values));
                if a.is_empty() || b.is_empty() {
                    return Interval::EMPTY;
                }
                Interval {
                    lo: a.lo + b.lo,
                    hi: a.hi + b.hi,
                }
            }
            ExprTree::Sub(a, b) => {
                let (a, b) = (interval(a, values), interval(b, values));
                if a.is_empty() || b.is_empty() {
                    return Interval::EMPTY;
                }
                Interval {
                    lo: a.lo - b.hi,
                    hi: a.hi - b.lo,
                }
            }
            ExprTree::Mul(a, b) => mul(interval(a, values), interval(b, values)),
            ExprTree::Div(a, b) => {
                let (a, b) = (interval(a, values), interval(b, values));
                if a.is_empty() || b.is_empty() || (b.lo == 0.0 && b.hi == 0.0) {
                    return Interval::EMPTY;
                }
                if b.lo <= 0.0 && b.hi >= 0.0 {
                    return Interval {
                        lo: f64::NEG_INFINITY,
                        hi: f64::INFINITY,
                    };
                }
                mul(
                    a,
                    Interval {
                        lo: 1.0 / b.hi,
                        hi: 1.0 / b.lo,
                    },
                )
            }
        },
    }
}

fn mul(a: Interval, b: Interval) -> Interval {
    if a.is_empty() || b.is_empty() {
        return Interval::EMPTY;
    }
    let product = |x: f64, y: f64| {
        let it = x * y;
        if it.is_nan() {
            0.0
        } else {
            it
        }
    };
    let candidates = [
        product(a.lo, b.lo),
        product(a.lo, b.hi),
        product(a.hi, b.lo),
        product(a.hi, b.hi),
    ];
    Interval {
        lo: candidates.iter().copied().fold(f64::INFINITY, f64::min),
        hi: candidates.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    }
}
