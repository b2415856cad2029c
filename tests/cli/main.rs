//! Integration tests of the `pddl-refine` binary, run as a user runs it.

mod adkra;
mod check;
mod experiment;
mod fmt;
mod fuzz;
mod fuzz_mutants;
mod help;
mod limits;
mod not_utf8;
mod parse_wild;
mod plan;
mod serve;
mod server_store;
mod store;
mod validate_plan;
mod verdict;

use std::path::{Path, PathBuf};
use std::process::Command;

/// What one run printed and how it exited.
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// The workspace root, so tests can name files like a user in a checkout.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the binary with `args` from the workspace root, without colour.
pub fn run(args: &[&str]) -> Run {
    run_in(&root(), args)
}

pub fn run_in(dir: &Path, args: &[&str]) -> Run {
    let output = Command::new(env!("CARGO_BIN_EXE_pddl-refine"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .output()
        .expect("the binary runs");
    Run {
        code: output.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    }
}

/// A fresh scratch directory for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pddl-refine-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// The shared benchmark folder, or `None` (with a notice) when absent.
pub fn benchmarks() -> Option<PathBuf> {
    let dir = root().join("../shared/benchmarks/numeric");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("notice: {} is absent; skipping", dir.display());
        None
    }
}
