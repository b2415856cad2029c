//! Best-first search over the ground task, and the library entry point
//! [`solve`].
//!
//! Engines: eager greedy best-first, lazy greedy best-first, weighted A*
//! and A* (the last two reopen states reached more cheaply), and the
//! default [`SearchKind::Auto`], a portfolio of searches interleaved in
//! time slices (`portfolio`). Greedy search breaks ties on `h` by the lower
//! `g`, then by [`TieBreaking`]; with [`Config::novelty`] it adds an open
//! list ordered by width-1 novelty relative to `h` (`novelty`). Duplicate
//! detection goes through the [`StateRegistry`](crate::state::StateRegistry).
//! States whose heuristic value is infinite are pruned as dead ends; all
//! heuristics here only report infinity when the relaxation proves the goal
//! unreachable, so exhausting the open lists proves unsolvability.
//!
//! Helpful actions: with [`HelpfulMode::Prune`], successors by helpful
//! operators are generated first and the rest of an expanded state's
//! successors are generated only when nothing preferred is left (so the
//! search stays complete). [`HelpfulMode::DualQueue`] generates every
//! successor and alternates between a preferred and a regular open list.

mod eager;
mod interleave;
mod lazy;
mod limits;
mod novelty;
mod portfolio;
mod successors;

use crate::ground::{ground_within, GroundError, Halt};
use crate::heuristic::HeuristicKind;
use crate::plan::{Plan, PlanStep};
use crate::task::{CostModel, OpId, Task};
use ordered_float::NotNan;
use pddl_parse::ast;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::{Duration, Instant};

pub use limits::Limits;
pub use successors::SuccessorGenerator;

/// Which search engine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum SearchKind {
    /// The default portfolio of searches interleaved in time slices (see
    /// `portfolio`); the heuristic and helpful settings of the config are
    /// replaced by each phase's own.
    #[default]
    Auto,
    /// Eager greedy best-first search on `h`.
    Gbfs,
    /// Lazy greedy best-first search (successors evaluated when popped).
    LazyGbfs,
    /// Weighted A*: `f = g + weight * h`.
    Wastar,
    /// A*: `f = g + h`.
    Astar,
}

/// How helpful actions are used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum HelpfulMode {
    /// Not computed.
    Off,
    /// Helpful successors first; the others only when no helpful one is
    /// left (complete).
    #[default]
    Prune,
    /// Two open lists, preferred and all, popped alternately.
    DualQueue,
}

/// Order among open entries with equal keys.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum TieBreaking {
    /// Oldest first.
    Fifo,
    /// Newest first (depth-first flavour).
    #[default]
    Lifo,
}

/// Which action costs the heuristic sees.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum HeuristicCosts {
    /// Unit costs for greedy search, the metric's costs otherwise.
    #[default]
    Auto,
    /// The metric's costs.
    Actual,
    /// Every action costs 1.
    Unit,
}

impl HeuristicCosts {
    pub(crate) fn unit_for(self, search: SearchKind) -> bool {
        match self {
            HeuristicCosts::Auto => matches!(
                search,
                SearchKind::Auto | SearchKind::Gbfs | SearchKind::LazyGbfs
            ),
            HeuristicCosts::Actual => false,
            HeuristicCosts::Unit => true,
        }
    }
}

/// Planner configuration.
#[derive(Clone, Debug)]
pub struct Config {
    /// Search engine.
    pub search: SearchKind,
    /// Heuristic.
    pub heuristic: HeuristicKind,
    /// Weight of `h` for [`SearchKind::Wastar`].
    pub weight: f64,
    /// Use of helpful actions (ignored by A*, which never prunes).
    pub helpful: HelpfulMode,
    /// Tie-breaking among equal keys.
    pub tie_breaking: TieBreaking,
    /// Greedy search with `Hadd` or `Hmrp`: alternate between an open list
    /// ordered by the propagation's goal cost and one ordered by the
    /// relaxed plan cost (both come from the same propagation, so this
    /// costs no extra evaluation; with `Hmrp` the goal cost is max-based).
    pub alternation: bool,
    /// Greedy search: add an open list ordered by (novelty, h) (see
    /// `novelty`), popped in turn with the others.
    pub novelty: bool,
    /// Action costs used inside the heuristic (A* with an admissible
    /// heuristic needs [`HeuristicCosts::Actual`] or `Auto` to stay optimal).
    pub heuristic_costs: HeuristicCosts,
    /// Wall-clock limit for grounding plus search.
    pub timeout: Option<Duration>,
    /// Memory limit in bytes: checked against `memory_probe` when set
    /// (grounding and search), else against the search's own estimate of
    /// its data structures.
    pub memory_limit: Option<usize>,
    /// The bytes the process has allocated now (the binary's counting
    /// allocator); the library has no way to know it by itself.
    pub memory_probe: Option<fn() -> usize>,
    /// Set to `true` from another thread to stop.
    pub cancel: Option<Arc<AtomicBool>>,
    /// The separation of interfering happenings in temporal plans (VAL's
    /// epsilon).
    pub epsilon: f64,
}

impl Default for Config {
    fn default() -> Config {
        Config {
            search: SearchKind::Auto,
            heuristic: HeuristicKind::Hmrp,
            weight: 2.0,
            helpful: HelpfulMode::Prune,
            tie_breaking: TieBreaking::Lifo,
            heuristic_costs: HeuristicCosts::Auto,
            alternation: false,
            novelty: false,
            timeout: None,
            memory_limit: None,
            memory_probe: None,
            cancel: None,
            epsilon: 0.001,
        }
    }
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    /// A plan; `cost` is the metric value (plan length without a metric).
    Solved {
        /// The plan.
        plan: Plan,
        /// Its cost.
        cost: NotNan<f64>,
    },
    /// The search space was exhausted: no plan exists.
    Unsolvable,
    /// The time limit was reached.
    Timeout,
    /// The memory limit was reached.
    MemoryLimit,
    /// The cancel flag was set.
    Cancelled,
    /// Grounding failed (unsupported construct or input error).
    Error(GroundError),
}

/// Counters and times of one run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Statistics {
    /// Whether grounding finished (the counts below are only meaningful
    /// then).
    pub grounded: bool,
    /// Time spent grounding.
    pub grounding_time: Duration,
    /// Time spent searching.
    pub search_time: Duration,
    /// Operators instantiated before reachability pruning.
    pub n_instantiated: usize,
    /// Ground operators.
    pub n_ops: usize,
    /// Ground facts in the state.
    pub n_facts: usize,
    /// Ground fluents in the state.
    pub n_fluents: usize,
    /// Expanded states.
    pub expanded: u64,
    /// Generated successors.
    pub generated: u64,
    /// Heuristic evaluations.
    pub evaluated: u64,
    /// Approximate bytes of search data at the end.
    pub search_bytes: usize,
}

/// The result of [`solve`].
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// How it ended.
    pub status: Status,
    /// Counters.
    pub statistics: Statistics,
}

/// What an engine returns.
pub(crate) enum SearchResult {
    Plan(Vec<OpId>),
    Unsolvable,
    Stopped(Status),
}

/// Grounds and solves.
pub fn solve(domain: &ast::Domain, problem: &ast::Problem, config: &Config) -> Outcome {
    let start = Instant::now();
    let mut statistics = Statistics::default();
    let limits = Limits::new(start, config);
    let (task, ground_stats) = match ground_within(domain, problem, &limits) {
        Ok(it) => it,
        Err(halt) => {
            statistics.grounding_time = start.elapsed();
            return Outcome {
                status: match halt {
                    Halt::Error(error) => Status::Error(error),
                    Halt::Limit(status) => status,
                },
                statistics,
            };
        }
    };
    statistics.grounding_time = start.elapsed();
    statistics.n_instantiated = ground_stats.n_instantiated;
    let mut outcome = solve_task(&task, config, &limits);
    outcome.statistics.grounding_time = statistics.grounding_time;
    outcome.statistics.n_instantiated = statistics.n_instantiated;
    outcome
}

/// Solves an already ground task.
pub fn solve_task(task: &Task, config: &Config, limits: &Limits) -> Outcome {
    let search_start = Instant::now();
    let mut statistics = Statistics {
        grounded: true,
        n_ops: task.ops.len(),
        n_facts: task.n_facts(),
        n_fluents: task.n_fluents(),
        ..Statistics::default()
    };
    let result = match config.search {
        SearchKind::LazyGbfs => lazy::search(task, config, limits, &mut statistics),
        SearchKind::Auto => portfolio::search(task, config, limits, &mut statistics),
        _ => eager::search(task, config, limits, &mut statistics),
    };
    statistics.search_time = search_start.elapsed();
    let status = match result {
        SearchResult::Plan(ops) => solved(task, &ops, config.epsilon),
        // The compression only proves that no plan without overlapping
        // actions exists.
        SearchResult::Unsolvable => match &task.concurrency_risk {
            Some((reason, span)) => Status::Error(crate::GroundError::Unsupported {
                construct: format!(
                    "a task that may need concurrent actions ({reason}): no plan runs them one at a time"
                ),
                span: *span,
            }),
            None => Status::Unsolvable,
        },
        SearchResult::Stopped(status) => status,
    };
    Outcome { status, statistics }
}

/// The plan of `ops`, scheduled into a temporal plan when the task has
/// durative actions (its cost is then the makespan when the metric is
/// `total-time`).
fn solved(task: &Task, ops: &[OpId], epsilon: f64) -> Status {
    let mut plan = to_plan(task, ops);
    let mut cost = plan_cost(task, ops);
    if task.temporal {
        match crate::schedule::schedule(task, ops, epsilon) {
            Some(times) => {
                for (step, (start, duration)) in plan.steps.iter_mut().zip(&times) {
                    step.time = Some(*start);
                    step.duration = Some(*duration);
                }
                if task.makespan_metric {
                    cost = crate::schedule::makespan(&times);
                }
                // Listed by start time, as POPF and LPG print them (steps
                // with equal times do not interfere, so their order is
                // free; the sort is stable).
                plan.steps
                    .sort_by(|a, b| a.time.unwrap_or(0.0).total_cmp(&b.time.unwrap_or(0.0)));
            }
            // Search only returns applicable sequences with defined
            // positive durations (the compression requires them); should
            // that ever fail, say so rather than claim there is no plan.
            None => {
                return Status::Error(crate::GroundError::Unsupported {
                    construct: "a plan whose durations cannot be scheduled".into(),
                    span: pddl_parse::Span::default(),
                })
            }
        }
    }
    Status::Solved {
        plan,
        cost: NotNan::new(cost).unwrap_or_default(),
    }
}

/// The cost of `ops` under the task's cost model.
pub fn plan_cost(task: &Task, ops: &[OpId]) -> f64 {
    match task.cost_model {
        CostModel::Unit => ops.len() as f64,
        CostModel::Metric => {
            task.metric_offset
                + ops
                    .iter()
                    .map(|it| task.ops[it.0 as usize].cost)
                    .sum::<f64>()
        }
    }
}

/// The plan for a sequence of operators.
pub fn to_plan(task: &Task, ops: &[OpId]) -> Plan {
    Plan {
        steps: ops
            .iter()
            .map(|it| {
                let op = &task.ops[it.0 as usize];
                PlanStep {
                    action: task.action_names[op.action as usize].clone(),
                    args: op
                        .args
                        .iter()
                        .map(|&arg| task.object_names[arg as usize].clone())
                        .collect(),
                    time: None,
                    duration: None,
                }
            })
            .collect(),
    }
}
