//! Integration tests of the `pddl-refine` binary, run as a user runs it.

mod adkra;
mod check;
mod experiment;
mod fleet;
mod fmt;
mod fuzz;
mod fuzz_mutants;
mod help;
mod limits;
mod not_utf8;
mod parse_wild;
mod plan;
mod refine_kinds;
mod serve;
mod server_store;
mod store;
mod store_faults;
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

/// A fresh scratch directory for one test, under one folder per run of
/// this test binary. The first call of a run removes the folders of earlier
/// runs whose process has ended, so a failed test's files stay for
/// inspection until the next run and the temp dir does not fill up.
pub fn scratch(name: &str) -> PathBuf {
    const PREFIX: &str = "pddl-refine-cli-run-";
    static SWEEP: std::sync::Once = std::sync::Once::new();
    SWEEP.call_once(|| {
        // Without /proc a live run cannot be told from an ended one.
        let Ok(entries) = std::fs::read_dir(std::env::temp_dir()) else {
            return;
        };
        if !Path::new("/proc/self").exists() {
            return;
        }
        for entry in entries.flatten() {
            let file_name = entry.file_name();
            let pid = file_name.to_str().and_then(|it| it.strip_prefix(PREFIX));
            if pid.is_some_and(|pid| !Path::new("/proc").join(pid).exists()) {
                let _ = std::fs::remove_dir_all(entry.path());
            }
        }
    });
    let dir = std::env::temp_dir()
        .join(format!("{PREFIX}{}", std::process::id()))
        .join(name);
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
