//! `cargo xtask bench store`: the experience store on SQLite beside
//! PostgreSQL. Executions per second with 1, 4 and 16 writers at once (each
//! a connection of its own, one transaction per execution, as a fleet's
//! robots record them), and the time `pddl-refine refine` takes over a
//! store of 100,000 executions on each back end.
//!
//! The server is the one `--postgres` names (an administrator's URL, to
//! create databases), else a throwaway cluster this command starts
//! (`scripts/pg/throwaway.sh`, durable: fsync on, as the SQLite file's
//! `synchronous=FULL`) and that stops when it exits.
//!
//! Output: the tables on stdout and in `target/bench/store-<timestamp>.md`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use adkra::experience::parse_json_line;
use adkra::store::ExperienceStore;

use crate::TaskError;

/// Flags of `bench store`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Numbers of writers at once.
    #[arg(long, default_value = "1,4,16", value_delimiter = ',')]
    writers: Vec<usize>,
    /// Executions each writer records.
    #[arg(long, default_value_t = 500)]
    executions: usize,
    /// Executions in the store `refine` runs over.
    #[arg(long, default_value_t = 100_000)]
    refine_executions: usize,
    /// The learner `refine` runs (`pddl-refine refine --learner`). The
    /// default estimate learner fits a noisy threshold after nearly every
    /// execution (27 CPU s at 100,000 executions on SQLite,
    /// docs/benchmarks/store-refine-estimate-2026-12-25.md);
    /// `version-space` times the store and the detector.
    #[arg(long, default_value = "estimate")]
    learner: String,
    /// A PostgreSQL server (administrator's URL); default: a throwaway cluster.
    #[arg(long)]
    postgres: Option<String>,
    /// Our binary (default: target/release/pddl-refine, rebuilt first).
    #[arg(long)]
    ours: Option<PathBuf>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Backend {
    Sqlite,
    Postgres,
}

impl Backend {
    fn name(self) -> &'static str {
        match self {
            Backend::Sqlite => "SQLite",
            Backend::Postgres => "PostgreSQL",
        }
    }
}

struct Bench {
    out_dir: PathBuf,
    server: String,
    n_stores: usize,
}

impl Bench {
    /// A new store: a file under the output folder, or a new database.
    fn fresh(&mut self, backend: Backend, label: &str) -> Result<String, TaskError> {
        self.n_stores += 1;
        match backend {
            Backend::Sqlite => Ok(self
                .out_dir
                .join(format!("{label}-{}.db", self.n_stores))
                .display()
                .to_string()),
            Backend::Postgres => {
                let name = format!("bench_{label}_{}_{}", std::process::id(), self.n_stores);
                let mut admin = postgres::Client::connect(&self.server, postgres::NoTls)
                    .map_err(|err| TaskError(format!("the PostgreSQL server: {err}")))?;
                admin
                    .batch_execute(&format!("CREATE DATABASE {name}"))
                    .map_err(|err| TaskError(format!("creating database {name}: {err}")))?;
                let head = &self.server[..self.server.rfind('/').unwrap_or(self.server.len())];
                Ok(format!("{head}/{name}"))
            }
        }
    }
}

/// Runs the benchmark.
pub fn run(args: Args) -> Result<(), TaskError> {
    let root = crate::workspace_root();
    let ours = crate::ours_binary(args.ours.clone())?;
    let stamp = crate::timestamp();
    let out_dir = root.join(format!("target/bench/store-{stamp}"));
    std::fs::create_dir_all(&out_dir).map_err(|err| TaskError::io("create", &out_dir, err))?;
    let server = match &args.postgres {
        Some(url) => url.clone(),
        None => start_cluster(&root)?,
    };
    let mut bench = Bench {
        out_dir: out_dir.clone(),
        server,
        n_stores: 0,
    };

    let mut text = String::new();
    let _ = writeln!(
        text,
        "## Executions per second ({} per writer, one transaction each)\n",
        args.executions
    );
    let _ = writeln!(
        text,
        "| writers | SQLite | PostgreSQL | PostgreSQL / SQLite |"
    );
    let _ = writeln!(text, "|---:|---:|---:|---:|");
    for &n_writers in &args.writers {
        let mut cells = Vec::new();
        let mut rates = Vec::new();
        for backend in [Backend::Sqlite, Backend::Postgres] {
            let store = bench.fresh(backend, "writers")?;
            // A writer that gives up (SQLite's busy timeout) is a result,
            // not the end of the benchmark.
            match writers_rate(&store, n_writers, args.executions) {
                Ok(rate) => {
                    eprintln!(
                        "{n_writers} writers on {}: {rate:.0} executions/s",
                        backend.name()
                    );
                    cells.push(format!("{rate:.0}"));
                    rates.push(Some(rate));
                }
                Err(err) => {
                    eprintln!("{n_writers} writers on {}: {err}", backend.name());
                    cells.push(format!("failed: {err}"));
                    rates.push(None);
                }
            }
        }
        let ratio = match (rates[0], rates[1]) {
            (Some(sqlite), Some(server)) => format!("{:.2}", server / sqlite),
            _ => "-".to_owned(),
        };
        let _ = writeln!(
            text,
            "| {n_writers} | {} | {} | {ratio} |",
            cells[0], cells[1]
        );
    }

    let _ = writeln!(
        text,
        "\n## `refine --learner {}` over {} executions (the distance fault's, repeated)\n",
        args.learner, args.refine_executions
    );
    let _ = writeln!(text, "| | SQLite | PostgreSQL | PostgreSQL / SQLite |");
    let _ = writeln!(text, "|---|---:|---:|---:|");
    let mut seconds = Vec::new();
    for backend in [Backend::Sqlite, Backend::Postgres] {
        let store = bench.fresh(backend, "refine")?;
        fill(&root, &store, args.refine_executions)?;
        let taken = refine_seconds(&root, &ours, &out_dir, &store, &args.learner)?;
        eprintln!("refine on {}: {taken:.2} s", backend.name());
        seconds.push(taken);
    }
    let _ = writeln!(
        text,
        "| seconds | {:.2} | {:.2} | {:.2} |",
        seconds[0],
        seconds[1],
        seconds[1] / seconds[0]
    );
    print!("{text}");
    let report = root.join(format!("target/bench/store-{stamp}.md"));
    std::fs::write(&report, &text).map_err(|err| TaskError::io("write", &report, err))?;
    eprintln!("wrote {}", report.display());
    Ok(())
}

/// Executions per second, `n_writers` threads each with its own connection.
fn writers_rate(store: &str, n_writers: usize, n_each: usize) -> Result<f64, TaskError> {
    drop(open(store)?); // created (and migrated) once, before the clock
    let started = Instant::now();
    let results: Vec<Result<(), TaskError>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..n_writers)
            .map(|writer_idx| {
                scope.spawn(move || {
                    let mut store = open(store)?;
                    for execution_idx in 0..n_each {
                        let line = format!(
                            r#"{{"action": "grip", "args": ["nao", "cup", "wp{writer_idx}", "wp1", "grp"], "outcome": "succeeded", "observed": {{"(dist_to wp{writer_idx} wp1)": {execution_idx}, "(hwangle nao)": -5}}}}"#
                        );
                        let execution = parse_json_line(&line)
                            .map_err(|err| TaskError(err.message.to_string()))?;
                        store
                            .insert_execution(&execution)
                            .map_err(|err| TaskError(err.to_string()))?;
                    }
                    Ok(())
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|it| {
                it.join()
                    .unwrap_or_else(|_| Err(TaskError("a writer panicked".into())))
            })
            .collect()
    });
    results.into_iter().collect::<Result<Vec<()>, _>>()?;
    Ok((n_writers * n_each) as f64 / started.elapsed().as_secs_f64())
}

fn open(store: &str) -> Result<ExperienceStore, TaskError> {
    ExperienceStore::open(store).map_err(|err| TaskError(err.to_string()))
}

/// Imports the distance fault's executions, repeated to `n` (without ids).
fn fill(root: &Path, store: &str, n: usize) -> Result<(), TaskError> {
    let data = root.join("crates/adkra/tests/data/distance.jsonl");
    let text = std::fs::read_to_string(&data).map_err(|err| TaskError::io("read", &data, err))?;
    let lines: Vec<String> = text
        .lines()
        .filter(|it| !it.trim().is_empty())
        .map(|line| {
            let mut value: serde_json::Value = serde_json::from_str(line).unwrap_or_default();
            if let Some(object) = value.as_object_mut() {
                object.remove("id");
            }
            value.to_string()
        })
        .collect();
    let mut repeated = String::new();
    for line in lines.iter().cycle().take(n) {
        repeated.push_str(line);
        repeated.push('\n');
    }
    open(store)?
        .import_jsonl(repeated.as_bytes())
        .map_err(|err| TaskError(err.to_string()))?;
    Ok(())
}

fn refine_seconds(
    root: &Path,
    ours: &Path,
    out_dir: &Path,
    store: &str,
    learner: &str,
) -> Result<f64, TaskError> {
    let corpus = root.join("corpus/nao-kitchen");
    let refined = out_dir.join(format!(
        "refined-{}",
        out_dir.read_dir().map_or(0, |it| it.count())
    ));
    let started = Instant::now();
    let output = std::process::Command::new(ours)
        .arg("refine")
        .arg(corpus.join("domain.pddl"))
        .arg(corpus.join("faults/distance.pddl"))
        .arg("--experience")
        .arg(store)
        .arg("--out-dir")
        .arg(&refined)
        .arg("--learner")
        .arg(learner)
        .output()
        .map_err(|err| TaskError(format!("running {}: {err}", ours.display())))?;
    let taken = started.elapsed().as_secs_f64();
    if !output.status.success() {
        return Err(TaskError(format!(
            "refine failed: {}",
            adkra::store::redact(&String::from_utf8_lossy(&output.stderr))
        )));
    }
    Ok(taken)
}

/// A durable throwaway cluster on a free loopback port, stopped when this
/// process exits.
fn start_cluster(root: &Path) -> Result<String, TaskError> {
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|it| it.local_addr())
        .map_err(|err| TaskError(format!("no free loopback port: {err}")))?
        .port();
    let output = std::process::Command::new("bash")
        .arg(root.join("scripts/pg/throwaway.sh"))
        // The system's temporary folder: the `postgres` user can reach it.
        .arg(std::env::temp_dir().join(format!("xtask-bench-pg-{}", std::process::id())))
        .arg(port.to_string())
        .arg(std::process::id().to_string())
        .env("THROWAWAY_DURABLE", "1")
        .output()
        .map_err(|err| TaskError(format!("starting PostgreSQL: {err}")))?;
    if !output.status.success() {
        return Err(TaskError(format!(
            "starting PostgreSQL failed (give --postgres URL): {}",
            String::from_utf8_lossy(&output.stderr).trim()
        )));
    }
    Ok(String::from_utf8_lossy(&output.stdout).trim().to_owned())
}
