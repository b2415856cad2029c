//! `cargo xtask`: project automation that is not part of the shipped tool.
//!
//! - `cargo xtask bench planner`: our planner against ENHSP, LPG and Fast
//!   Downward LAMA-first over the shared numeric and classical benchmarks,
//!   each run in a child process with a time limit, every plan checked by
//!   the lifted validator.
//! - `cargo xtask bench parse`: `pddl-parse` against the `pddl` crate.
//! - `cargo xtask bench experiment`: `pddl-refine experiment` over a range
//!   of seeds, checked against the targets.
//! - `cargo xtask bench store`: the experience store, SQLite beside
//!   PostgreSQL (writers at once, `refine` over a large store).
//! - `cargo xtask fuzz`: mutants of the benchmark files through every
//!   command that reads PDDL, judged against `check`'s verdict.
//!
//! See `xtask/README.md` for the flags and the output files.

mod bench_experiment;
mod bench_planner;
mod bench_store;
mod fuzz;
mod instance;
mod parse_bench;
mod peers;
mod run;
mod solve_one;
mod table;
mod val;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Project automation.
#[derive(Debug, Parser)]
#[command(name = "xtask")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Benchmarks (not tests: nothing here asserts a time).
    Bench {
        #[command(subcommand)]
        which: Bench,
    },
    /// Mutants of the shared benchmark files through `check`, `plan`,
    /// `attributes` and `validate`: no panic, hang or exit outside the
    /// README's table, one input verdict, every printed plan valid.
    #[command(after_help = "Examples:\n  \
        cargo xtask fuzz --mutants 20000\n  \
        cargo xtask fuzz --mutants 300 --binary ../main/target/release/pddl-refine --out /tmp/fuzz-out\n  \
        cargo xtask fuzz --seed 1 --only 137\n\n\
        Each failing mutant is a folder (domain.pddl, problem.pddl, plan.txt, what.txt) under \
        --out. See xtask/README.md.")]
    Fuzz(fuzz::Args),
    /// Solves one instance in process and prints the plan in IPC format.
    /// The planner benchmark spawns this as the child for our planner when
    /// `pddl-refine plan` is not available.
    #[command(hide = true)]
    SolveOne(solve_one::Args),
}

#[derive(Debug, Subcommand)]
enum Bench {
    /// Our planner, ENHSP, LPG and Fast Downward (LAMA-first) over the
    /// numeric and/or classical benchmark folders.
    #[command(after_help = "Examples:\n  \
        cargo xtask bench planner --set classical --time-limit 10 --fetch-peers\n  \
        cargo xtask bench planner --set classical --domains gripper,blocks \\\n      \
        --fast-downward target/peers/up_fast_downward/up_fast_downward/downward/fast-downward.py\n\n\
        Every plan of every planner is checked by our validator; the tables give coverage per \
        domain and in total, side by side, with ratios ours/peer. See xtask/README.md.")]
    // Boxed: its flags (one per peer) outweigh every other command's.
    Planner(Box<bench_planner::Args>),
    /// `pddl-parse` beside the `pddl` crate on every benchmark and corpus file.
    Parse(parse_bench::Args),
    /// The paper's experiment over a range of seeds, against the targets.
    Experiment(bench_experiment::Args),
    /// The experience store, SQLite beside PostgreSQL: executions per
    /// second with 1, 4 and 16 writers, `refine` over 100,000 executions.
    Store(bench_store::Args),
}

/// A failure that ends an xtask command with a message (never a panic).
#[derive(Debug)]
pub struct TaskError(pub String);

impl TaskError {
    /// An IO error on `path`, with what was being done.
    pub fn io(doing: &str, path: &Path, err: std::io::Error) -> TaskError {
        TaskError(format!("cannot {doing} `{}`: {err}", path.display()))
    }
}

impl std::fmt::Display for TaskError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let res = match cli.command {
        Command::Bench {
            which: Bench::Planner(args),
        } => bench_planner::run(*args),
        Command::Bench {
            which: Bench::Parse(args),
        } => parse_bench::run(args),
        Command::Bench {
            which: Bench::Experiment(args),
        } => bench_experiment::run(args),
        Command::Bench {
            which: Bench::Store(args),
        } => bench_store::run(args),
        Command::Fuzz(args) => fuzz::run(args),
        Command::SolveOne(args) => return solve_one::run(args),
    };
    match res {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err}");
            ExitCode::FAILURE
        }
    }
}

/// The workspace root: the parent of this crate's folder.
pub fn workspace_root() -> PathBuf {
    let manifest_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    manifest_dir
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| manifest_dir.to_path_buf())
}

/// Our binary: `explicit` as given, else the workspace's release build,
/// rebuilt first so a benchmark never measures a stale binary (a sweep
/// once reported the previous commit's numbers that way).
pub fn ours_binary(explicit: Option<PathBuf>) -> Result<PathBuf, TaskError> {
    if let Some(path) = explicit {
        return Ok(path);
    }
    let root = workspace_root();
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = std::process::Command::new(cargo)
        .args(["build", "--release", "--quiet", "--bin", "pddl-refine"])
        .current_dir(&root)
        .status()
        .map_err(|err| TaskError(format!("running cargo build --release: {err}")))?;
    if !status.success() {
        return Err(TaskError(format!(
            "cargo build --release failed ({status})"
        )));
    }
    Ok(root.join("target/release/pddl-refine"))
}

/// `<workspace root>/../shared/benchmarks/numeric`, or `explicit` when
/// given. A git worktree sits one level deeper than the main checkout
/// (`/work/wt/NAME` beside `/work/main`), so further ancestors are tried
/// after the parent.
pub fn benchmarks_dir(explicit: Option<PathBuf>) -> Result<PathBuf, TaskError> {
    benchmark_set_dir("numeric", explicit)
}

/// `<workspace root>/../shared/benchmarks/<set>` (found as in
/// [`benchmarks_dir`]), or `explicit` when given.
pub fn benchmark_set_dir(set: &str, explicit: Option<PathBuf>) -> Result<PathBuf, TaskError> {
    if let Some(dir) = explicit {
        return if dir.is_dir() {
            Ok(dir)
        } else {
            Err(TaskError(format!(
                "benchmark folder `{}` not found",
                dir.display()
            )))
        };
    }
    let root = workspace_root();
    let relative = format!("shared/benchmarks/{set}");
    root.ancestors()
        .skip(1)
        .map(|it| it.join(&relative))
        .find(|it| it.is_dir())
        .ok_or_else(|| {
            TaskError(format!(
                "benchmark folder `{}` not found (pass --benchmarks DIR)",
                root.join("..").join(&relative).display()
            ))
        })
}

/// Seconds since the Unix epoch as `YYYYMMDD-HHMMSS` (UTC), for output
/// file names that sort by time.
pub fn timestamp() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|it| it.as_secs())
        .unwrap_or(0);
    let days = (secs / 86_400) as i64;
    let (year, month, day) = civil_from_days(days);
    let rem = secs % 86_400;
    format!(
        "{year:04}{month:02}{day:02}-{:02}{:02}{:02}",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// Days since 1970-01-01 to (year, month, day), after Howard Hinnant's
/// `civil_from_days` (proleptic Gregorian calendar).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let year = yoe + era * 400 + i64::from(month <= 2);
    (year, month, day)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn civil_dates() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(19_723), (2024, 1, 1));
        assert_eq!(civil_from_days(19_782), (2024, 2, 29));
    }
}
