//! What a front end of `pddl-refine` runs once its arguments are read. The
//! binary (clap, a terminal, exit codes) and the Python module (PyO3,
//! exceptions) are two front ends over this crate, so the refinement a
//! Python call stores is the one `pddl-refine refine` stores, and a JSON
//! answer has one builder.
//!
//! Nothing here prints or knows a flag: notices go to a callback, failures
//! are [`refine::Failure`] values, and each front end words the rest.
//!
//! ```
//! let dir = std::env::temp_dir().join(format!("driver-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let target = dir.join("domain.pddl");
//! // A temporary beside the target, synced, then renamed over it.
//! driver::fsutil::write_atomic(&target, b"(define (domain d))\n").unwrap();
//! assert_eq!(std::fs::read_to_string(&target).unwrap(), "(define (domain d))\n");
//! std::fs::remove_dir_all(&dir).unwrap();
//! ```

pub mod fsutil;
pub mod json;
pub mod plan_check;
pub mod refine;

#[cfg(test)]
mod tests;
