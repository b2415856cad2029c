//! Heuristics over the ground task.
//!
//! | heuristic | admissible | numeric fragment | unknown contributions |
//! |---|---|---|---|
//! | `blind` | yes | any | n/a (0 in goal states, else the cheapest operator cost) |
//! | `hmax` | yes | linear conditions with constant `increase`/`decrease` counted by repetitions; anything else (non-linear, `assign`, `scale-*`, state-dependent right-hand sides) | assumed to satisfy the condition in one application at no extra cost |
//! | `hadd` | no | as `hmax`; state-dependent linear increments are evaluated in the current state | one application, at the action's cost |
//! | `hmrp` | no | as `hadd` | one application; repetitions rounded up in the relaxed plan |
//! | `hlp` | no | linear conditions and `increase`/`decrease` (state-dependent amounts read in the evaluated state) | the row of an expression an unknown effect touches is dropped; where no precondition bounds what actions consume, the value is `hmrp`'s |
//!
//! Propagation: `hadd` sums precondition costs; `hmax` and `hmrp` take
//! their maximum (`hmrp` only uses the propagation to pick supporters, as
//! ENHSP's `conjunctionsMax`, and the goal settles much earlier).
//!
//! All relaxation heuristics ignore delete effects and negative
//! preconditions. For a numeric condition `e >= 0` unsatisfied in state
//! `s` with deficit `d = -e(s)` and an achiever `a` whose net contribution
//! is `n > 0`, `hadd`/`hmrp` charge `h(pre(a)) + (d / n) * cost(a)`
//! (ENHSP's repetition count, evaluated in `s`). `hmax` charges
//! `min_a h(pre(a)) + d * min_a (cost(a) / n_a)` with the minimum ratio
//! over all achievers taken statically, which keeps it a lower bound and
//! keeps the propagation monotone (each node settles once, Dijkstra-like).
//! Helpful actions: every operator applicable in `s` that achieves a
//! condition the relaxed plan needs.

mod counting;
mod queue;
mod relax;
#[cfg(test)]
mod tests;

use crate::state::{is_goal, State};
use crate::task::{OpId, Task};
pub(crate) use relax::Relaxation;

/// Which heuristic.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum HeuristicKind {
    /// 0 in goal states, else the cheapest operator cost.
    Blind,
    /// Numeric hmax (admissible).
    Hmax,
    /// Numeric hadd.
    Hadd,
    /// Multi-repetition relaxed plan (ENHSP's hmrp).
    #[default]
    Hmrp,
    /// Operator counting: a linear program over operator counts that sees
    /// what actions consume (see `counting`); dead ends and helpful
    /// actions come from `hmrp`, and so does the value on tasks where no
    /// precondition bounds what actions consume.
    Hlp,
}

impl HeuristicKind {
    /// Whether A* with it returns optimal plans.
    pub(crate) fn is_admissible(self) -> bool {
        matches!(self, HeuristicKind::Blind | HeuristicKind::Hmax)
    }
}

/// Whether `hlp` sees more than the goal in `task`: some linear expression
/// that preconditions bound from below and actions consume (see
/// `counting`).
pub(crate) fn counting_sees_consumption(task: &Task) -> bool {
    counting::OperatorCounting::would_see_consumption(task)
}

/// A heuristic evaluator with its scratch space.
pub struct Heuristic {
    kind: HeuristicKind,
    min_cost: f64,
    relaxation: Option<Relaxation>,
    counting: Option<counting::OperatorCounting>,
}

impl Heuristic {
    /// Precomputes what `kind` needs for `task`. With `unit_costs`, the
    /// relaxation counts every action as 1 (plan-length guidance, which
    /// greedy search prefers: with zero-cost actions, cost-based estimates
    /// are 0 on whole plateaus).
    pub fn new(task: &Task, kind: HeuristicKind, unit_costs: bool) -> Heuristic {
        let min_cost = task
            .ops
            .iter()
            .map(|it| it.cost)
            .fold(f64::INFINITY, f64::min);
        Heuristic {
            kind,
            min_cost: if min_cost.is_finite() { min_cost } else { 0.0 },
            relaxation: match kind {
                HeuristicKind::Blind => None,
                HeuristicKind::Hlp => Some(Relaxation::new(task, HeuristicKind::Hmrp, unit_costs)),
                _ => Some(Relaxation::new(task, kind, unit_costs)),
            },
            counting: (kind == HeuristicKind::Hlp)
                .then(|| counting::OperatorCounting::new(task, unit_costs))
                .filter(counting::OperatorCounting::sees_consumption),
        }
    }

    /// The estimate for `state` (`None` = proved dead end). When `helpful`
    /// is given it receives the helpful operators (possibly empty).
    pub fn evaluate(
        &mut self,
        task: &Task,
        state: &State,
        helpful: Option<&mut Vec<OpId>>,
    ) -> Option<f64> {
        match &mut self.relaxation {
            None => {
                if let Some(helpful) = helpful {
                    helpful.clear();
                }
                Some(if is_goal(task, state) {
                    0.0
                } else {
                    self.min_cost
                })
            }
            Some(relaxation) => {
                let relaxed = relaxation.evaluate(state, helpful)?;
                let Some(counting) = &self.counting else {
                    return Some(relaxed);
                };
                Some(match counting.evaluate(state) {
                    Some(Ok(optimum)) => optimum,
                    Some(Err(())) => counting::INFEASIBLE_PENALTY + relaxed,
                    None => relaxed,
                })
            }
        }
    }

    /// The additive goal cost and the relaxed plan cost of one propagation
    /// (`(hadd, hmrp)` for `Hadd`/`Hmrp`); `None` = dead end. For `Blind`
    /// both are the blind value.
    pub(crate) fn evaluate_pair(
        &mut self,
        task: &Task,
        state: &State,
        helpful: Option<&mut Vec<OpId>>,
    ) -> Option<(f64, f64)> {
        match &mut self.relaxation {
            None => self.evaluate(task, state, helpful).map(|it| (it, it)),
            Some(relaxation) => relaxation.evaluate_both(state, helpful, true),
        }
    }

    /// Which heuristic this is.
    pub fn kind(&self) -> HeuristicKind {
        self.kind
    }
}
