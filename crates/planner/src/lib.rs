//! `planner`: grounding, numeric heuristics, best-first search and plan
//! validation for PDDL 2.1 numeric tasks, in process and without IO.
//!
//! [`ground`] turns a parsed domain and problem into a [`Task`] with dense
//! ids ([`FactId`], [`FluentId`], [`OpId`]); heuristics ([`heuristic`]) and
//! search ([`search`]) only ever see the task. [`solve`] does both under a
//! [`Config`] (an [`Engine`] with its options, limits, cancellation) and
//! returns an [`Outcome`] with a [`Status`] and [`Statistics`]. [`trace`]
//! holds the records an executor makes of the plans it runs
//! ([`trace::Execution`]), for whoever learns from them.
//!
//! ```
//! use pddl_parse::{parse_domain, parse_problem, FileId};
//! use planner::{solve, AStar, Config, Engine, HeuristicKind, Status};
//!
//! let domain = parse_domain(
//!     "(define (domain counter) (:requirements :numeric-fluents)
//!        (:functions (x))
//!        (:action inc :parameters () :effect (increase (x) 1)))",
//!     FileId(0),
//! );
//! let problem = parse_problem(
//!     "(define (problem three) (:domain counter)
//!        (:init (= (x) 0)) (:goal (>= (x) 3)))",
//!     FileId(1),
//! );
//! let config = Config {
//!     engine: Engine::AStar(AStar {
//!         heuristic: HeuristicKind::Hmax,
//!         ..AStar::default()
//!     }),
//!     ..Config::default()
//! };
//! let outcome = solve(&domain.tree, &problem.tree, &config);
//! let Status::Solved { plan, cost } = outcome.status else {
//!     panic!("no plan");
//! };
//! assert_eq!(plan.steps.len(), 3);
//! assert_eq!(cost.into_inner(), 3.0);
//! ```
//!
//! Architecture invariants: the crate does no IO; search and heuristics
//! never touch `pddl_parse::ast`; numeric semantics (comparison, rounding,
//! undefined fluents, division by zero) live once, in [`numeric`], and the
//! grounder, search, heuristics and [`validate`] all decide through it.
//!
//! # Limitations
//!
//! Processes, events, continuous effects, preferences, temporal
//! constraints (`within`, `hold-during`, ...) and object fluents are
//! rejected with [`GroundError::Unsupported`]. Durative actions plan as
//! their sequential compression where the task is temporally simple, and
//! as snap actions (`search::temporal`) where actions must overlap or
//! timed initial literals fix times; the snap search ignores the
//! configured engine and heuristic. A `:metric` that is not a linear
//! expression over fluents increased by constant amounts falls back to unit
//! costs (plan length) for the search; the reported cost is then the plan
//! length. `maximize` is treated as minimising the negated expression.

mod axioms;
mod fxhash;
pub mod ground;
pub mod heuristic;
pub mod monitor;
pub mod numeric;
mod plan;
pub mod replay;
mod schedule;
pub mod search;
pub mod state;
pub mod task;
pub mod trace;
pub mod validate;

pub use ground::{ground, GroundError};
pub use heuristic::HeuristicKind;
pub use numeric::Tolerance;
pub use plan::{Plan, PlanStep};
pub use search::{
    solve, solve_anytime, solve_task, AStar, Config, Engine, Greedy, HelpfulMode, HeuristicCosts,
    Lazy, Outcome, Portfolio, Statistics, Status, TieBreaking, WeightedAStar,
};
pub use task::{FactId, FluentId, OpId, Task};
