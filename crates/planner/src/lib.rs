//! `planner`: grounding, numeric heuristics, best-first search and plan
//! validation for PDDL 2.1 numeric tasks, in process and without IO.

pub mod plan;
pub mod validate;

pub use plan::{Plan, PlanStep};
