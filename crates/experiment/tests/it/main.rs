//! Integration tests of the experiment crate: the paper's procedure on the
//! kitchen, its report, and the experience store as the executor's recorder.

mod experiment;
mod explore;
mod fleet;
mod recorder;
mod support;
mod targets;
