//! `xtask solve-one DOMAIN PROBLEM`: the in-process fallback child for our
//! planner, with the same flags the benchmark passes to `pddl-refine plan`.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use crate::instance;

/// Flags of `solve-one`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The domain file.
    domain: PathBuf,
    /// The problem file.
    problem: PathBuf,
    /// Wall-clock limit in seconds.
    #[arg(long)]
    timeout: Option<f64>,
    /// Also write the plan (IPC format) to this file.
    #[arg(long)]
    plan_file: Option<PathBuf>,
    /// Accepted for command-line parity with `pddl-refine plan`; only `ipc`.
    #[arg(long, default_value = "ipc")]
    format: String,
}

/// Exit codes: 0 plan found, 1 input error, 10 proved unsolvable, 11 time
/// limit, 12 memory limit, 13 cancelled or unsupported task.
pub fn run(args: Args) -> ExitCode {
    if args.format != "ipc" {
        eprintln!("error: solve-one prints only `--format ipc`");
        return ExitCode::from(1);
    }
    let (domain, problem) = match instance::load(&args.domain, &args.problem) {
        Ok(it) => it,
        Err(err) => {
            eprintln!("error: {err}");
            return ExitCode::from(1);
        }
    };
    let start = Instant::now();
    let config = planner::Config {
        timeout: args
            .timeout
            .filter(|it| it.is_finite() && *it > 0.0)
            .map(Duration::from_secs_f64),
        ..planner::Config::default()
    };
    let outcome = planner::solve(&domain, &problem, &config);
    let statistics = &outcome.statistics;
    let summary = format!(
        "; grounding {:.3} s, {} ground actions; search {:.3} s, {} expanded, {} evaluated, total {:.3} s",
        statistics.grounding_time.as_secs_f64(),
        statistics.n_ops,
        statistics.search_time.as_secs_f64(),
        statistics.expanded,
        statistics.evaluated,
        start.elapsed().as_secs_f64()
    );
    let (code, reason) = match outcome.status {
        planner::Status::Solved { plan, cost } => {
            let text = plan.to_ipc();
            if let Some(path) = &args.plan_file {
                if let Err(err) = std::fs::write(path, &text) {
                    eprintln!("error: cannot write `{}`: {err}", path.display());
                    return ExitCode::from(1);
                }
            }
            print!("{text}; cost = {cost}\n{summary}\n");
            return ExitCode::SUCCESS;
        }
        planner::Status::Unsolvable => (10, "proved unsolvable".to_string()),
        planner::Status::Timeout => (11, "timeout".to_string()),
        planner::Status::MemoryLimit => (12, "memory limit".to_string()),
        planner::Status::Cancelled => (13, "cancelled".to_string()),
        planner::Status::Error(error) => (13, error.to_string()),
    };
    println!("; No plan found: {reason}\n{summary}");
    ExitCode::from(code)
}
