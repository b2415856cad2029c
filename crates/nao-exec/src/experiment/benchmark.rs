//! The same procedure through the true-model backend on benchmark domains
//! with an injected fault (see [`BenchmarkFault`]).
