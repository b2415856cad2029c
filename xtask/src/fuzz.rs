//! `cargo xtask fuzz`: the mutation fuzzer of `pddl-fuzz` over the shared
//! benchmarks, for runs longer than the test's budget.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use pddl_fuzz::campaign::Campaign;
use pddl_fuzz::oracle::Oracle;
use pddl_fuzz::seeds;

use crate::TaskError;

const DEFAULT_SETS: &str = "numeric,classical,temporal";
const DEFAULT_FORMATS: &str = "popf,enhsp,ipc,json";

/// Flags of `cargo xtask fuzz`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Mutants to make and judge.
    #[arg(long, default_value_t = 1000)]
    mutants: u64,
    /// The campaign's seed: the same seed and benchmark files give the
    /// same mutants.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Judge only this mutant (repeatable), to reproduce a failure.
    #[arg(long, value_name = "INDEX")]
    only: Vec<u64>,
    /// Judge the `domain.pddl` and `problem.pddl` of this folder instead of
    /// mutants (repeatable): a repro folder after a fix, or
    /// `../shared/input-defects/NN`.
    #[arg(long, value_name = "DIR", conflicts_with = "only", num_args = 1..)]
    judge: Vec<PathBuf>,
    /// The binary to judge; without it, `target/release/pddl-refine`,
    /// rebuilt first. `PDDL_REFINE_BIN` does the same as the flag.
    #[arg(long, value_name = "PATH")]
    binary: Option<PathBuf>,
    /// Where each failing mutant is written (a folder per mutant);
    /// default `target/fuzz-out` of the workspace.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Mutants judged at a time.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
    /// The folder holding `numeric`, `classical` and `temporal`; default
    /// `../shared/benchmarks` beside the workspace (or an ancestor's).
    #[arg(long, value_name = "DIR")]
    benchmarks: Option<PathBuf>,
    /// Benchmark sets to draw seed files from.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = DEFAULT_SETS
    )]
    sets: Vec<String>,
    /// Leave out seed pairs with a file larger than this many bytes.
    #[arg(long, value_name = "BYTES")]
    max_bytes: Option<u64>,
    /// `plan --timeout`, seconds.
    #[arg(long, default_value_t = 2.0)]
    plan_timeout: f64,
    /// `plan --memory-limit`, MB.
    #[arg(long, default_value_t = 1024)]
    plan_memory: u64,
    /// Write every mutant to `--out`, not only the failing ones.
    #[arg(long)]
    keep_all: bool,
    /// `plan --format` values, one per mutant in turn; `validate` must
    /// read back what each writes.
    #[arg(long, value_delimiter = ',', default_value = DEFAULT_FORMATS)]
    plan_formats: Vec<String>,
    /// Wall-clock limit of every command, seconds; a command still running
    /// then is killed and counted as a hang.
    #[arg(long, default_value_t = 10.0)]
    wall_limit: f64,
}

/// Runs the campaign, prints the summary; an error when anything failed.
pub fn run(args: Args) -> Result<(), TaskError> {
    let explicit = args
        .binary
        .or_else(|| std::env::var_os("PDDL_REFINE_BIN").map(PathBuf::from));
    let binary = crate::ours_binary(explicit)?;
    // Commands run inside each mutant's folder, so a relative path would
    // name nothing there.
    let binary = std::fs::canonicalize(&binary)
        .map_err(|err| TaskError::io("find the binary", &binary, err))?;
    let oracle = Oracle {
        binary: binary.clone(),
        plan_timeout: args.plan_timeout,
        plan_memory_mb: args.plan_memory,
        wall_limit: Duration::from_secs_f64(args.wall_limit),
        plan_formats: args.plan_formats.clone(),
    };
    if !args.judge.is_empty() {
        return judge_folders(&oracle, &args.judge);
    }
    let benchmarks_given = args.benchmarks.is_some();
    let benchmarks = match args.benchmarks {
        Some(dir) => dir,
        None => {
            let numeric = crate::benchmark_set_dir("numeric", None)?;
            numeric
                .parent()
                .map(|it| it.to_path_buf())
                .unwrap_or(numeric)
        }
    };
    let sets: Vec<&str> = args.sets.iter().map(String::as_str).collect();
    let seeds = seeds::discover(&benchmarks, &sets, args.max_bytes)
        .map_err(|err| TaskError::io("read the benchmarks under", &benchmarks, err))?;
    if seeds.is_empty() {
        return Err(TaskError(format!(
            "no domain/problem pairs of {} under `{}`",
            args.sets.join(","),
            benchmarks.display()
        )));
    }
    let indices: Vec<u64> = if args.only.is_empty() {
        (0..args.mutants).collect()
    } else {
        args.only.clone()
    };
    let out = args
        .out
        .unwrap_or_else(|| crate::workspace_root().join("target/fuzz-out"));
    // Reproducing one mutant keeps the other folders of its run.
    if args.only.is_empty() {
        clear_old_repros(&out)?;
    }
    let work_dir = std::env::temp_dir().join(format!("xtask-fuzz-{}", std::process::id()));
    let mut again = format!("cargo xtask fuzz --seed {}", args.seed);
    if benchmarks_given {
        again.push_str(&format!(" --benchmarks {}", benchmarks.display()));
    }
    if args.sets.join(",") != DEFAULT_SETS {
        again.push_str(&format!(" --sets {}", args.sets.join(",")));
    }
    if let Some(max) = args.max_bytes {
        again.push_str(&format!(" --max-bytes {max}"));
    }
    if args.plan_formats.join(",") != DEFAULT_FORMATS {
        again.push_str(&format!(" --plan-formats {}", args.plan_formats.join(",")));
    }
    again.push_str(&format!(" --binary {}", binary.display()));
    let campaign = Campaign {
        seeds,
        seed: args.seed,
        indices,
        jobs: args.jobs,
        oracle,
        work_dir: work_dir.clone(),
        out_dir: Some(out.clone()),
        keep_all: args.keep_all,
        again,
    };
    eprintln!(
        "fuzz: {} mutants of {} seed pairs under {}, seed {}, binary {}, {} jobs",
        campaign.indices.len(),
        campaign.seeds.len(),
        benchmarks.display(),
        args.seed,
        binary.display(),
        args.jobs
    );
    let total = campaign.indices.len();
    let done = AtomicUsize::new(0);
    let failed = AtomicUsize::new(0);
    let start = Instant::now();
    let summary = campaign.run(&|outcome| {
        let done = done.fetch_add(1, Ordering::Relaxed) + 1;
        if !outcome.judgement.failures.is_empty() {
            failed.fetch_add(1, Ordering::Relaxed);
            let kinds = outcome.judgement.kinds();
            eprintln!(
                "[{done}/{total}] mutant {} ({}): {}",
                outcome.mutant.index,
                outcome.mutant.pair.label(),
                kinds.join("; ")
            );
        } else if done % 100 == 0 || done == total {
            eprintln!(
                "[{done}/{total}] {} failing so far, {:.0} s",
                failed.load(Ordering::Relaxed),
                start.elapsed().as_secs_f64()
            );
        }
    });
    let _ = std::fs::remove_dir_all(&work_dir);
    let summary = summary.map_err(|err| TaskError(format!("fuzz: {err}")))?;
    print!("{}", summary.render());
    let failing = summary.failing().count();
    if failing == 0 {
        println!("\nno failures ({:.0} s)", start.elapsed().as_secs_f64());
        Ok(())
    } else {
        Err(TaskError(format!(
            "{failing} of {total} mutants failing; each is a folder under `{}`",
            out.display()
        )))
    }
}

/// `--judge`: each folder's verdict, one line per broken property.
fn judge_folders(oracle: &Oracle, folders: &[PathBuf]) -> Result<(), TaskError> {
    let work_dir = std::env::temp_dir().join(format!("xtask-fuzz-judge-{}", std::process::id()));
    let mut failing = 0;
    for folder in folders {
        let judgement = pddl_fuzz::campaign::judge_folder(oracle, folder, &work_dir)
            .map_err(|err| TaskError::io("judge", folder, err))?;
        if judgement.failures.is_empty() {
            println!("{}: ok", folder.display());
        } else {
            failing += 1;
            for failure in &judgement.failures {
                println!("{}: {}: {}", folder.display(), failure.kind, failure.detail);
            }
        }
    }
    if failing == 0 {
        Ok(())
    } else {
        Err(TaskError(format!(
            "{failing} of {} folders failing",
            folders.len()
        )))
    }
}

/// Removes the repro folders an earlier run left in `out` (numbered, with
/// a `what.txt`), so what is there after this run is this run's; anything
/// else in the folder is left alone.
fn clear_old_repros(out: &std::path::Path) -> Result<(), TaskError> {
    let Ok(entries) = std::fs::read_dir(out) else {
        return Ok(());
    };
    for entry in entries.flatten() {
        let path = entry.path();
        let numbered = entry
            .file_name()
            .to_str()
            .is_some_and(|it| !it.is_empty() && it.bytes().all(|b| b.is_ascii_digit()));
        if numbered && path.join("what.txt").is_file() {
            std::fs::remove_dir_all(&path).map_err(|err| TaskError::io("remove", &path, err))?;
        }
    }
    Ok(())
}
