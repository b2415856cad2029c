//! Integration tests of nao-exec: the dispatch loop, the backends, the
//! remote protocol and the experiment runner.

mod exec_loop;
mod experiment;
mod remote;
mod support;
mod targets;
mod truth;
