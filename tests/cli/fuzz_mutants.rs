//! Mutants of the shared benchmark files through every command that reads
//! PDDL (`pddl-fuzz`, the fuzzer `cargo xtask fuzz` runs for longer):
//! a small fixed budget and a fixed seed, so the same mutants every run.
//! Failing mutants are written under the scratch folder the assertion
//! names, each with `what.txt` (the commands and what they printed).

use std::path::PathBuf;
use std::sync::OnceLock;
use std::time::Duration;

use pddl_fuzz::campaign::{Campaign, Summary};
use pddl_fuzz::oracle::{Class, Oracle};
use pddl_fuzz::seeds;

use crate::{root, scratch};

/// Enough to draw every mutation kind several times from every set, and
/// quick on 2 cores (plans stop at 1 s, the seed files are small).
const MUTANTS: u64 = 200;
const SEED: u64 = 24;
const MAX_BYTES: u64 = 16 * 1024;

/// The campaign, run once for both tests (they read the same mutants),
/// or `None` (with a notice) without `../shared/benchmarks`.
fn campaign() -> Option<&'static (Summary, PathBuf)> {
    static RESULT: OnceLock<Option<(Summary, PathBuf)>> = OnceLock::new();
    RESULT
        .get_or_init(|| {
            let benchmarks = root().join("../shared/benchmarks");
            if !benchmarks.is_dir() {
                eprintln!("notice: {} is absent; skipping", benchmarks.display());
                return None;
            }
            let seeds = seeds::discover(&benchmarks, &seeds::SETS, Some(MAX_BYTES))
                .expect("the benchmark folders are readable");
            let dir = scratch("fuzz-mutants");
            let out = dir.join("failing");
            let campaign = Campaign {
                seeds,
                seed: SEED,
                indices: (0..MUTANTS).collect(),
                jobs: 2,
                oracle: Oracle {
                    binary: PathBuf::from(env!("CARGO_BIN_EXE_pddl-refine")),
                    plan_timeout: 1.0,
                    plan_memory_mb: 1024,
                    // The test binary is a debug build on a shared
                    // machine: generous, since a hang is a command that
                    // ignores its own `--timeout`, not a slow one.
                    wall_limit: Duration::from_secs(30),
                    plan_formats: ["popf", "enhsp", "ipc", "json"].map(String::from).to_vec(),
                },
                work_dir: dir.join("work"),
                out_dir: Some(out.clone()),
                keep_all: false,
                again: format!(
                    "cargo xtask fuzz --seed {SEED} --max-bytes {MAX_BYTES} --plan-timeout 1 \
                     --binary target/debug/pddl-refine"
                ),
            };
            let summary = campaign.run(&|_| {}).expect("the campaign runs");
            Some((summary, out))
        })
        .as_ref()
}

#[test]
fn mutants_never_panic_hang_or_exit_outside_the_table() {
    let Some((summary, out)) = campaign() else {
        return;
    };
    for class in [
        Class::Panic,
        Class::Crash,
        Class::Hang,
        Class::ExitOutsideTable,
    ] {
        assert_eq!(
            summary.count(class),
            0,
            "{class:?} (repro folders under {}):\n{}",
            out.display(),
            summary.render()
        );
    }
}

#[test]
fn mutants_get_one_input_verdict_and_only_valid_plans() {
    let Some((summary, out)) = campaign() else {
        return;
    };
    assert_eq!(
        summary.failing().count(),
        0,
        "failing mutants (repro folders under {}):\n{}",
        out.display(),
        summary.render()
    );
}
