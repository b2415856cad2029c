//! `planner`: grounding, numeric heuristics, best-first search and plan
//! validation for PDDL 2.1 numeric tasks, in process and without IO.

mod fxhash;
pub mod ground;
pub mod heuristic;
pub mod plan;
pub mod replay;
pub mod search;
pub mod state;
pub mod task;
pub mod validate;

pub use ground::{ground, GroundError};
pub use heuristic::HeuristicKind;
pub use plan::{Plan, PlanStep};
pub use search::{
    solve, solve_task, Config, HelpfulMode, Outcome, SearchKind, Statistics, Status, TieBreaking,
};
pub use task::{FactId, FluentId, OpId, Task, EPSILON};
