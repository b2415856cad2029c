//! Best-first search over the ground task, and the library entry point
//! [`solve`].
//!
//! The search is built from parts, in Fast Downward's shape: open lists
//! (`open_list`: a trait, a heap on a key, a preferred-only filter,
//! round-robin alternation, lazy search's preferred split), evaluators
//! (`evaluator`: the heuristic called once per state, the key functions
//! greedy `h`, `g + w h` and `g + h`, novelty in `novelty`), and engines
//! that assemble them. [`Config::engine`] picks one [`Engine`], and each
//! variant carries only the options that engine reads, so a knob an
//! engine would ignore cannot be set:
//!
//! | engine | loop | options |
//! |---|---|---|
//! | [`Greedy`] | eager (`eager`) | heuristic, helpful mode, alternation, novelty, tie-breaking |
//! | [`Lazy`] | lazy (`lazy`) | heuristic, preferred list on or off, tie-breaking |
//! | [`WeightedAStar`] | eager, reopening | `w`, heuristic, helpful mode, tie-breaking |
//! | [`AStar`] | eager, reopening | heuristic, tie-breaking |
//! | [`Portfolio`] | five or six of the above interleaved (`portfolio`) | tie-breaking |
//!
//! Greedy search breaks ties on `h` by the lower `g`, the reopening
//! engines ties on `f` by `h`, and all of them then by [`TieBreaking`].
//! Duplicate detection goes through the
//! [`StateRegistry`](crate::state::StateRegistry). States whose heuristic
//! value is infinite are pruned as dead ends; all heuristics here only
//! report infinity when the relaxation proves the goal unreachable, so
//! exhausting the open lists proves unsolvability.

mod anytime;
mod eager;
mod evaluator;
mod interleave;
mod lazy;
mod limits;
mod node;
mod novelty;
mod open_list;
mod portfolio;
mod successors;
pub(crate) mod temporal;

use crate::ground::{ground_as, ground_timed, ground_within, GroundError, Halt};
use crate::heuristic::HeuristicKind;
use crate::plan::{Plan, PlanStep};
use crate::task::{CostModel, OpId, Task};
use ordered_float::NotNan;
use pddl_parse::ast;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::{Duration, Instant};

pub use anytime::solve_anytime;
pub use limits::Limits;
pub(crate) use successors::SuccessorGenerator;

/// Which search runs, with the options it reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Engine {
    /// The default portfolio of searches interleaved in time slices; each
    /// of them brings its own heuristic and helpful mode.
    Auto(Portfolio),
    /// Eager greedy best-first search on `h`.
    Greedy(Greedy),
    /// Lazy greedy best-first search (successors evaluated when popped).
    Lazy(Lazy),
    /// Weighted A*: `f = g + w h`, reopening.
    WeightedAStar(WeightedAStar),
    /// A*: `f = g + h`, reopening.
    AStar(AStar),
}

impl Default for Engine {
    fn default() -> Engine {
        Engine::Auto(Portfolio::default())
    }
}

impl Engine {
    /// The engine's short name, as the command line spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Engine::Auto(_) => "auto",
            Engine::Greedy(_) => "gbfs",
            Engine::Lazy(_) => "lazy-gbfs",
            Engine::WeightedAStar(_) => "wastar",
            Engine::AStar(_) => "astar",
        }
    }

    /// The heuristic it searches with (`None` for the portfolio, whose
    /// searches pick their own).
    pub fn heuristic(&self) -> Option<HeuristicKind> {
        match self {
            Engine::Auto(_) => None,
            Engine::Greedy(it) => Some(it.heuristic),
            Engine::Lazy(it) => Some(it.heuristic),
            Engine::WeightedAStar(it) => Some(it.heuristic),
            Engine::AStar(it) => Some(it.heuristic),
        }
    }

    /// Whether its plans are optimal: A* with an admissible heuristic.
    pub fn is_optimal(&self) -> bool {
        matches!(self, Engine::AStar(it) if it.heuristic.is_admissible())
    }

    pub(crate) fn search(
        &self,
        task: &Task,
        costs: HeuristicCosts,
        limits: &Limits,
        statistics: &mut Statistics,
    ) -> SearchResult {
        match self {
            Engine::Auto(it) => it.search(task, costs, limits, statistics),
            Engine::Greedy(it) => it.search(task, costs, limits, statistics),
            Engine::Lazy(it) => it.search(task, costs, limits, statistics),
            Engine::WeightedAStar(it) => it.search(task, costs, limits, statistics),
            Engine::AStar(it) => it.search(task, costs, limits, statistics),
        }
    }
}

/// Options of the default portfolio (see `portfolio`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Portfolio {
    /// Tie-breaking in every search of the portfolio.
    pub tie_breaking: TieBreaking,
}

/// Options of eager greedy best-first search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Greedy {
    /// Heuristic.
    pub heuristic: HeuristicKind,
    /// Use of helpful actions (`Blind` has none: then always off).
    pub helpful: HelpfulMode,
    /// With `Hadd` or `Hmrp`: alternate between an open list ordered by
    /// the propagation's goal cost and one ordered by the relaxed plan
    /// cost (both come from the same propagation, so this costs no extra
    /// evaluation; with `Hmrp` the goal cost is max-based). The other
    /// heuristics have one value only, and one list.
    pub alternation: bool,
    /// Add an open list ordered by (novelty, h) (see `novelty`), popped in
    /// turn with the others.
    pub novelty: bool,
    /// Order among equal keys.
    pub tie_breaking: TieBreaking,
}

impl Default for Greedy {
    fn default() -> Greedy {
        Greedy {
            heuristic: HeuristicKind::Hmrp,
            helpful: HelpfulMode::Prune,
            alternation: false,
            novelty: false,
            tie_breaking: TieBreaking::Lifo,
        }
    }
}

/// Options of lazy greedy best-first search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Lazy {
    /// Heuristic.
    pub heuristic: HeuristicKind,
    /// Put the successors by helpful operators into a preferred list,
    /// popped in turn with the regular one (lazy search never prunes;
    /// `Blind` has no helpful operators: then off).
    pub preferred: bool,
    /// Order among equal keys.
    pub tie_breaking: TieBreaking,
}

impl Default for Lazy {
    fn default() -> Lazy {
        Lazy {
            heuristic: HeuristicKind::Hmrp,
            preferred: true,
            tie_breaking: TieBreaking::Lifo,
        }
    }
}

/// Options of weighted A*.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WeightedAStar {
    /// The weight of `h` (negative counts as 0).
    pub w: f64,
    /// Heuristic.
    pub heuristic: HeuristicKind,
    /// Use of helpful actions (`Blind` has none: then always off).
    pub helpful: HelpfulMode,
    /// Order among equal keys.
    pub tie_breaking: TieBreaking,
}

impl Default for WeightedAStar {
    fn default() -> WeightedAStar {
        WeightedAStar {
            w: 2.0,
            heuristic: HeuristicKind::Hmrp,
            helpful: HelpfulMode::Prune,
            tie_breaking: TieBreaking::Lifo,
        }
    }
}

/// Options of A* (which never prunes by helpful actions).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AStar {
    /// Heuristic (optimal plans need an admissible one and
    /// [`HeuristicCosts::Actual`] or `Auto`).
    pub heuristic: HeuristicKind,
    /// Order among equal keys.
    pub tie_breaking: TieBreaking,
}

impl Default for AStar {
    fn default() -> AStar {
        AStar {
            heuristic: HeuristicKind::Hmrp,
            tie_breaking: TieBreaking::Lifo,
        }
    }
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
    /// Whether the heuristic of a greedy (or else a cost-aware) search
    /// counts every action as 1.
    pub(crate) fn unit_for(self, greedy: bool) -> bool {
        match self {
            HeuristicCosts::Auto => greedy,
            HeuristicCosts::Actual => false,
            HeuristicCosts::Unit => true,
        }
    }
}

/// Planner configuration.
#[derive(Clone, Debug)]
pub struct Config {
    /// Search engine and its options.
    pub engine: Engine,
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
            engine: Engine::default(),
            heuristic_costs: HeuristicCosts::Auto,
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
    pub(crate) search_bytes: usize,
    /// Whether the snap actions' search ran (the task may need concurrent
    /// actions), so that further searches of the same task go there too.
    pub(crate) snap: bool,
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
    // Timed literals happen at their times: a sequential plan orders
    // them, the snap actions' network places them.
    if problem
        .init
        .iter()
        .any(|it| matches!(it.kind, ast::InitKind::At(..)))
    {
        return solve_timed(domain, problem, config, &limits);
    }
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
    let (mut outcome, needs_concurrency, ops) = solve_compressed(&task, config, &limits);
    let local = task.axioms.is_empty() && task.monitors.is_empty();
    // Grounding the snap actions costs about what grounding the
    // compression did: not worth a plan lost to the time limit.
    let affordable = limits
        .deadline()
        .is_none_or(|deadline| Instant::now() + 2 * statistics.grounding_time < deadline);
    if let (Some(ops), true) = (ops, task.temporal && local && affordable) {
        // The compressed schedule lets an action start only after every
        // earlier one it interferes with has ended; its snap actions'
        // schedule may start it while they still run.
        let ground_start = Instant::now();
        if let Ok((snap_task, _)) = ground_as(domain, problem, &limits, true) {
            if let Some(better) = sharper(&snap_task, &task, &ops, &outcome.status, config.epsilon)
            {
                outcome.status = better;
            }
        }
        statistics.grounding_time += ground_start.elapsed();
    }
    outcome.statistics.grounding_time = statistics.grounding_time;
    outcome.statistics.n_instantiated = statistics.n_instantiated;
    if needs_concurrency {
        // No plan runs the actions one at a time: the snap actions' search
        // looks for one in which they overlap.
        drop(task);
        return solve_snap(domain, problem, config, &limits, outcome.statistics);
    }
    outcome
}

/// A problem with timed literals, planned on the temporally simple path
/// first when nothing needs overlap: the compressed task with the
/// literals as operators in time order is planned sequentially, and the
/// plan is scheduled on the snap actions' network, where every literal is
/// at its time (`temporal::happenings_of`, `earliest_times`). A plan the
/// literals' times do not admit (a window too short for an action the
/// sequential plan put inside it), or no sequential plan, goes to the
/// snap actions' search, which alone decides "unsolvable".
fn solve_timed(
    domain: &ast::Domain,
    problem: &ast::Problem,
    config: &Config,
    limits: &Limits,
) -> Outcome {
    let start = Instant::now();
    let mut statistics = Statistics::default();
    let grounded = ground_timed(domain, problem, limits);
    statistics.grounding_time = start.elapsed();
    let task = match grounded {
        Ok((task, stats)) => {
            statistics.n_instantiated = stats.n_instantiated;
            task
        }
        Err(Halt::Limit(status)) => return Outcome { status, statistics },
        // Whatever the compression refuses, the snap grounding says again
        // or plans.
        Err(Halt::Error(_)) => return solve_snap(domain, problem, config, limits, statistics),
    };
    let local = task.axioms.is_empty() && task.monitors.is_empty();
    if task.required_concurrency.is_none() && local {
        let search_start = Instant::now();
        let result = config
            .engine
            .search(&task, config.heuristic_costs, limits, &mut statistics);
        statistics.search_time += search_start.elapsed();
        match result {
            SearchResult::Plan(ops) => {
                let ground_start = Instant::now();
                let snap = ground_as(domain, problem, limits, true);
                statistics.grounding_time += ground_start.elapsed();
                match snap {
                    Ok((snap_task, _)) => {
                        let scheduled =
                            temporal::happenings_of(&snap_task, &task, &ops).and_then(|mut it| {
                                let times =
                                    temporal::earliest_times(&snap_task, &it, config.epsilon)?;
                                for (happening, time) in it.iter_mut().zip(times) {
                                    happening.time = time;
                                }
                                Some(it)
                            });
                        if let Some(happenings) = scheduled {
                            statistics.grounded = true;
                            statistics.n_ops = snap_task.ops.len();
                            statistics.n_facts = snap_task.n_facts();
                            statistics.n_fluents = snap_task.n_fluents();
                            // Further searches (`--anytime`) are the snap
                            // actions' too.
                            statistics.snap = true;
                            let status = snap_solved(&snap_task, happenings, config.epsilon);
                            return Outcome { status, statistics };
                        }
                    }
                    Err(Halt::Limit(status)) => return Outcome { status, statistics },
                    Err(Halt::Error(error)) => {
                        return Outcome {
                            status: Status::Error(error),
                            statistics,
                        }
                    }
                }
            }
            SearchResult::Stopped(status) => return Outcome { status, statistics },
            SearchResult::Unsolvable => {}
        }
    }
    drop(task);
    solve_snap(domain, problem, config, limits, statistics)
}

/// Why a durative task with no structural reason for overlap may still
/// need it (see `solve_compressed`).
const DURATIVE_REASON: &str =
    "durative actions, whose overlap may give facts no sequence of them does";

/// Grounds `problem` into snap actions and plans with the temporal search
/// (`temporal`), after `earlier` (the compression's run) found no plan.
fn solve_snap(
    domain: &ast::Domain,
    problem: &ast::Problem,
    config: &Config,
    limits: &Limits,
    earlier: Statistics,
) -> Outcome {
    let mut statistics = earlier;
    statistics.snap = true;
    let ground_start = Instant::now();
    let grounded = ground_as(domain, problem, limits, true);
    statistics.grounding_time += ground_start.elapsed();
    let task = match grounded {
        // Starts no window of the timed literals admits never happen.
        Ok((task, _)) => temporal::prune_by_windows(&task).unwrap_or(task),
        Err(halt) => {
            return Outcome {
                status: match halt {
                    Halt::Error(error) => Status::Error(error),
                    Halt::Limit(status) => status,
                },
                statistics,
            }
        }
    };
    statistics.n_ops = task.ops.len();
    statistics.n_facts = task.n_facts();
    statistics.n_fluents = task.n_fluents();
    let search_start = Instant::now();
    let result = temporal::search(&task, config.epsilon, 0.0, limits, &mut statistics);
    statistics.search_time += search_start.elapsed();
    let status = match result {
        temporal::TemporalResult::Plan(happenings) => {
            snap_solved(&task, happenings, config.epsilon)
        }
        temporal::TemporalResult::NoPlan { proof: true } => Status::Unsolvable,
        temporal::TemporalResult::NoPlan { proof: false } => {
            let (reason, span) = task
                .required_concurrency
                .clone()
                .or_else(|| task.concurrency_risk.clone())
                .unwrap_or_else(|| {
                    let timed = task.ops.iter().any(|it| it.at.is_some());
                    let reason = if timed {
                        "timed literals"
                    } else {
                        DURATIVE_REASON
                    };
                    (reason.into(), pddl_parse::Span::default())
                });
            Status::Error(GroundError::Unsupported {
                construct: format!(
                    "a task that may need concurrent actions ({reason}): no plan runs them one at a time, \
                     and the temporal search found none either, which is no proof that none exists"
                ),
                span,
            })
        }
        temporal::TemporalResult::Stopped(status) => status,
    };
    Outcome { status, statistics }
}

/// The plan of a path the snap search found, at its earliest times, and
/// its cost (the makespan when the metric is `total-time`).
fn snap_solved(task: &Task, mut happenings: Vec<temporal::Happening>, epsilon: f64) -> Status {
    temporal::tighten(task, &mut happenings, epsilon);
    let plan = temporal::to_plan(task, &happenings);
    let ops: Vec<OpId> = happenings.iter().map(|it| it.op).collect();
    let cost = if task.makespan_metric {
        let times: Vec<(f64, f64)> = plan
            .steps
            .iter()
            .map(|it| (it.time.unwrap_or(0.0), it.duration.unwrap_or(0.0)))
            .collect();
        crate::schedule::makespan(&times)
    } else if task.cost_model == CostModel::Unit {
        plan.steps.len() as f64
    } else {
        plan_cost(task, &ops)
    };
    Status::Solved {
        plan,
        cost: NotNan::new(cost).unwrap_or_default(),
    }
}

/// The plan of `ops` (a plan of the compressed `task`) as snap actions of
/// `snap_task` at their earliest times, when its makespan is below that of
/// `status` (the compressed schedule's plan).
fn sharper(
    snap_task: &Task,
    task: &Task,
    ops: &[OpId],
    status: &Status,
    epsilon: f64,
) -> Option<Status> {
    let Status::Solved { cost, .. } = status else {
        return None;
    };
    let happenings = temporal::happenings_of(snap_task, task, ops)?;
    let times = temporal::earliest_times(snap_task, &happenings, epsilon)?;
    let mut happenings = happenings;
    for (happening, time) in happenings.iter_mut().zip(times) {
        happening.time = time;
    }
    let plan = temporal::to_plan(snap_task, &happenings);
    let span = |plan: &Plan| {
        plan.steps
            .iter()
            .map(|it| it.time.unwrap_or(0.0) + it.duration.unwrap_or(0.0))
            .fold(0.0, f64::max)
    };
    let Status::Solved { plan: old, .. } = status else {
        return None;
    };
    if span(&plan) >= span(old) - 1e-9 {
        return None;
    }
    let cost = if task.makespan_metric {
        NotNan::new(span(&plan)).unwrap_or(*cost)
    } else {
        *cost
    };
    Some(Status::Solved { plan, cost })
}

/// Solves an already ground task.
pub fn solve_task(task: &Task, config: &Config, limits: &Limits) -> Outcome {
    solve_compressed(task, config, limits).0
}

/// [`solve_task`], whether the task may need concurrent actions that its
/// compression cannot express (the outcome is then a refusal), and the
/// plan's operators.
fn solve_compressed(
    task: &Task,
    config: &Config,
    limits: &Limits,
) -> (Outcome, bool, Option<Vec<OpId>>) {
    if let Some((reason, span)) = &task.required_concurrency {
        let status = Status::Error(crate::GroundError::Unsupported {
            construct: format!(
                "a task that needs concurrent actions ({reason}): no plan runs them one at a time"
            ),
            span: *span,
        });
        let statistics = Statistics {
            grounded: true,
            n_ops: task.ops.len(),
            n_facts: task.n_facts(),
            n_fluents: task.n_fluents(),
            ..Statistics::default()
        };
        return (Outcome { status, statistics }, true, None);
    }
    let search_start = Instant::now();
    let mut statistics = Statistics {
        grounded: true,
        n_ops: task.ops.len(),
        n_facts: task.n_facts(),
        n_fluents: task.n_fluents(),
        ..Statistics::default()
    };
    let result = config
        .engine
        .search(task, config.heuristic_costs, limits, &mut statistics);
    statistics.search_time = search_start.elapsed();
    // The structural test (`concurrency_risk`) misses plans that need
    // overlap through two facts (a start that adds one, an end that
    // deletes another, both read by a third action inside): for durative
    // actions the compression's "no plan" is never the last word.
    let needs_concurrency = matches!(result, SearchResult::Unsolvable) && task.temporal;
    let mut plan_ops = None;
    let status = match result {
        SearchResult::Plan(ops) => {
            let status = solved(task, &ops, config.epsilon);
            plan_ops = Some(ops);
            status
        }
        // The compression only proves that no plan without overlapping
        // actions exists.
        SearchResult::Unsolvable if task.temporal => {
            let (reason, span) = task
                .concurrency_risk
                .clone()
                .unwrap_or_else(|| (DURATIVE_REASON.into(), pddl_parse::Span::default()));
            Status::Error(crate::GroundError::Unsupported {
                construct: format!(
                    "a task that may need concurrent actions ({reason}): no plan runs them one at a time"
                ),
                span,
            })
        }
        SearchResult::Unsolvable => Status::Unsolvable,
        SearchResult::Stopped(status) => status,
    };
    (Outcome { status, statistics }, needs_concurrency, plan_ops)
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
pub(crate) fn to_plan(task: &Task, ops: &[OpId]) -> Plan {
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
