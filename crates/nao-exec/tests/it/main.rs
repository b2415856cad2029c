//! Integration tests of nao-exec: the dispatch loop, the backends and the
//! remote protocol.

mod arrival;
mod exec_loop;
mod remote;
mod support;
mod truth;
