//! Integration tests of the planner: grounding, semantics, every (search,
//! heuristic) pair on small problems, the shared benchmarks and corpus.

mod benchmarks;
mod errors;
mod problems;
mod semantics;
mod support;
