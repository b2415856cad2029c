//! Integration tests of the planner: grounding, semantics, every (search,
//! heuristic) pair on small problems, the shared benchmarks and corpus.

mod benchmarks;
mod constraints;
mod corpus;
mod counting;
mod derived;
mod disjunctive_goals;
mod errors;
mod ground_reference;
mod limits;
mod paths;
mod problems;
mod semantics;
mod state_dependent;
mod support;
mod temporal;
mod verdicts;
