//! Anytime planning: after the first plan (found exactly as [`solve`]
//! finds it), further searches of the same ground task look for cheaper
//! ones until the time limit, as LAMA restarts with lower weights.
//!
//! - A task without durative actions: weighted A* with weights 5, 3, 2,
//!   1.5 and 1 on the metric's costs, each pruning every path that costs
//!   as much as the best plan so far (costs are never negative, so a
//!   pruned path never leads to a cheaper plan). One of them exhausting
//!   its open list proves the best plan optimal, which ends the run.
//! - A durative task planned by its compression: the same weights,
//!   without pruning (the sequential cost is no makespan); each plan is
//!   scheduled and kept if its makespan is lower.
//! - A task planned on snap actions: the snap search again with its key
//!   counting the happenings (weighted A* on their number), each path at
//!   its earliest times.
//!
//! Only better plans are reported; the outcome holds the best.

use super::{
    plan_cost, sharper, snap_solved, solved, temporal, Config, Engine, HelpfulMode, HeuristicCosts,
    Limits, Outcome, SearchResult, Statistics, Status, TieBreaking, WeightedAStar,
};
use crate::ground::ground_as;
use crate::heuristic::HeuristicKind;
use crate::plan::Plan;
use crate::task::Task;
use pddl_parse::ast;
use std::time::Instant;

/// The weights of the restarts, in order.
const WEIGHTS: [f64; 5] = [5.0, 3.0, 2.0, 1.5, 1.0];

/// [`super::solve`], then cheaper plans until the time limit; `on_better`
/// hears of the first plan and of every plan cheaper than all before it,
/// with its cost. Without a timeout the restarts end after the last
/// weight.
pub fn solve_anytime(
    domain: &ast::Domain,
    problem: &ast::Problem,
    config: &Config,
    on_better: &mut dyn FnMut(&Plan, f64),
) -> Outcome {
    let start = Instant::now();
    let limits = Limits::new(start, config);
    let mut outcome = super::solve(domain, problem, config);
    let Status::Solved { plan, cost } = &outcome.status else {
        return outcome;
    };
    on_better(plan, cost.into_inner());
    let mut best = cost.into_inner();
    let snap = outcome.statistics.snap;
    let Ok((task, _)) = ground_as(domain, problem, &limits, snap) else {
        return outcome;
    };
    let bounded = !task.temporal && task.ops.iter().all(|it| it.cost >= 0.0);
    // A compressed durative plan is scheduled on its snap actions too.
    let snap_task = if task.temporal && !snap {
        ground_as(domain, problem, &limits, true)
            .ok()
            .map(|it| it.0)
    } else {
        None
    };
    for weight in WEIGHTS {
        if limits.check(0).is_some() {
            break;
        }
        let mut statistics = Statistics::default();
        let status = if snap {
            match temporal::search(
                &task,
                config.epsilon,
                1.0 / weight,
                &limits,
                &mut statistics,
            ) {
                temporal::TemporalResult::Plan(happenings) => {
                    snap_solved(&task, happenings, config.epsilon)
                }
                _ => continue,
            }
        } else {
            let run_limits = if bounded {
                limits.with_cost_bound(best - offset(&task))
            } else {
                limits.clone()
            };
            match engine(weight).search(&task, HeuristicCosts::Actual, &run_limits, &mut statistics)
            {
                SearchResult::Plan(ops) => {
                    let status = solved(&task, &ops, config.epsilon);
                    snap_task
                        .as_ref()
                        .and_then(|it| sharper(it, &task, &ops, &status, config.epsilon))
                        .unwrap_or(status)
                }
                // Nothing cheaper exists: the best plan is optimal.
                SearchResult::Unsolvable if bounded => break,
                _ => continue,
            }
        };
        outcome.statistics.expanded += statistics.expanded;
        outcome.statistics.generated += statistics.generated;
        outcome.statistics.evaluated += statistics.evaluated;
        if let Status::Solved { plan, cost } = &status {
            if cost.into_inner() < best - 1e-9 {
                best = cost.into_inner();
                on_better(plan, best);
                outcome.status = status;
            }
        }
    }
    outcome.statistics.search_time = start
        .elapsed()
        .saturating_sub(outcome.statistics.grounding_time);
    outcome
}

/// What a plan costs besides its operators.
fn offset(task: &Task) -> f64 {
    plan_cost(task, &[])
}

fn engine(weight: f64) -> Engine {
    Engine::WeightedAStar(WeightedAStar {
        w: weight,
        heuristic: HeuristicKind::Hmrp,
        helpful: HelpfulMode::Prune,
        tie_breaking: TieBreaking::Lifo,
    })
}
