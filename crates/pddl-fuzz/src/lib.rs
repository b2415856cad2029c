//! Mutation fuzzing of the `pddl-refine` binary: mutants of benchmark
//! domain and problem files, each judged through every command that reads
//! PDDL against one rule, the checker's input verdict.
//!
//! Used by `cargo xtask fuzz` (long runs) and by the CLI test
//! `tests/cli/fuzz_mutants.rs` (a small fixed budget), so both judge by
//! the same code. A crate of its own rather than a file both include:
//! the shipped binary only has it as a dev-dependency, and it keeps its
//! own unit tests and lints instead of being compiled twice as a
//! fragment of two other crates.
//!
//! ```no_run
//! use pddl_fuzz::{campaign::Campaign, oracle::Oracle, seeds};
//! use std::{path::Path, time::Duration};
//!
//! let seeds = seeds::discover(Path::new("../shared/benchmarks"), &seeds::SETS, None)?;
//! let campaign = Campaign {
//!     seeds,
//!     seed: 1,
//!     indices: (0..100).collect(),
//!     jobs: 2,
//!     oracle: Oracle {
//!         binary: "target/release/pddl-refine".into(),
//!         plan_timeout: 2.0,
//!         plan_memory_mb: 1024,
//!         wall_limit: Duration::from_secs(10),
//!         plan_formats: vec!["popf".into(), "ipc".into()],
//!     },
//!     work_dir: std::env::temp_dir().join("pddl-fuzz-work"),
//!     out_dir: Some("fuzz-out".into()),
//!     keep_all: false,
//!     again: "cargo xtask fuzz --seed 1".into(),
//! };
//! let summary = campaign.run(&|_| {})?;
//! print!("{}", summary.render());
//! # Ok::<(), std::io::Error>(())
//! ```

#![warn(missing_docs)]

pub mod campaign;
pub mod mutate;
pub mod oracle;
pub mod rng;
pub mod seeds;
