//! `cargo xtask bench planner`: every selected planner on every instance of
//! the selected sets (`--set numeric|classical|all`),
//! one child process per run, `--jobs` runs at a time; each plan is read
//! with `planner::Plan::parse` and checked by the lifted validator.
//!
//! Output: a progress line per run on stderr, the tables on stdout, and
//! `target/bench/planner-<timestamp>.{jsonl,md}` (one [`RunRecord`] per
//! line, written as runs finish so an interrupted run keeps its data).

use std::collections::VecDeque;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::{mpsc, Arc, Mutex};
use std::time::Duration;

use serde::{Deserialize, Serialize};

use crate::instance::{self, Instance};
use crate::peers::{self, Planner};
use crate::run::{self, ChildEnd};
use crate::val::ValVerdict;
use crate::{table, TaskError};

/// Which benchmark folders `bench planner` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Set {
    /// `../shared/benchmarks/numeric` (380 numeric IPC tasks).
    Numeric,
    /// `../shared/benchmarks/classical` (294 classical IPC tasks, 1998-2023,
    /// two problems per domain folder, STRIPS and ADL).
    Classical,
    /// `../shared/benchmarks/temporal` (90 durative IPC tasks, 2002-2006)
    /// and `../shared/benchmarks/temporal-ipc` (the IPC-2011 temporal
    /// track, 12 domains, 5 tasks each), one table each; Kairos runs on
    /// them where given or fetched.
    Temporal,
    /// `../shared/benchmarks/temporal-ipc` alone.
    TemporalIpc,
    /// All three, one table each.
    All,
}

impl Set {
    /// The folder names under `shared/benchmarks` this selects.
    fn names(self) -> &'static [&'static str] {
        match self {
            Set::Numeric => &["numeric"],
            Set::Classical => &["classical"],
            Set::Temporal => &["temporal", "temporal-ipc"],
            Set::TemporalIpc => &["temporal-ipc"],
            Set::All => &["numeric", "classical", "temporal", "temporal-ipc"],
        }
    }
}

/// Flags of `bench planner`.
///
/// Examples: `--set classical --fetch-peers --time-limit 10` (ours against
/// LAMA-first, ENHSP and LPG on the classical IPC tasks);
/// `--set classical --fast-downward PATH/fast-downward.py --domains gripper,blocks`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Per-instance wall-clock limit in seconds.
    #[arg(long, default_value_t = 60.0)]
    time_limit: f64,
    /// The benchmark set: `numeric`, `classical` (classical IPC tasks,
    /// `domain.pddl` or `domain-<problem>` beside each problem), `temporal`
    /// (durative actions; the cost column is the makespan where the metric
    /// is `total-time`) or `all` (a table for each).
    #[arg(long, value_enum, default_value_t = Set::Numeric)]
    set: Set,
    /// Only these domains (comma-separated folder names).
    #[arg(long, value_delimiter = ',')]
    domains: Option<Vec<String>>,
    /// Only the first N problems of each domain.
    #[arg(long)]
    problems: Option<usize>,
    /// Path of `enhsp.jar` (wheel `up-enhsp`); runs ENHSP too.
    #[arg(long)]
    enhsp: Option<PathBuf>,
    /// ENHSP `-planner` presets (comma-separated), one column each.
    #[arg(long, value_delimiter = ',', default_value = "sat-hmrph")]
    enhsp_planner: Vec<String>,
    /// The JVM's maximum heap for ENHSP.
    #[arg(long, default_value = "4g")]
    java_heap: String,
    /// Path of the LPG-td binary (wheel `up-lpg`); runs LPG too.
    #[arg(long)]
    lpg: Option<PathBuf>,
    /// Path of Fast Downward's driver `fast-downward.py` (wheel
    /// `up-fast-downward`, `up_fast_downward/downward/fast-downward.py`);
    /// runs Fast Downward too (needs python3 >= 3.8).
    #[arg(long)]
    fast_downward: Option<PathBuf>,
    /// Fast Downward's `--alias`; the column is named after it (`lama-first`).
    #[arg(long, default_value = "lama-first")]
    fd_alias: String,
    /// Path of Kairos's `kairos` program (wheel `kairos-planner`); runs
    /// Kairos on the temporal sets (`--threads 1 --no-anytime`).
    #[arg(long)]
    kairos: Option<PathBuf>,
    /// Download `up-enhsp`, `up-lpg`, `up-fast-downward` and `kairos-planner` with pip into
    /// target/peers/ (once) and use them where --enhsp/--lpg/--fast-downward
    /// are not given.
    #[arg(long)]
    fetch_peers: bool,
    /// The separation of interfering happenings the validator requires of
    /// temporal plans (VAL's epsilon). LPG-td separates by about 0.0003,
    /// so its plans pass only below that.
    #[arg(long, default_value_t = 0.001)]
    epsilon: f64,
    /// Our planner's binary (default: target/release/pddl-refine, rebuilt first).
    #[arg(long)]
    ours: Option<PathBuf>,
    /// Runs at a time. Keep 1 for fair timings on a small machine.
    #[arg(long, default_value_t = 1)]
    jobs: usize,
    /// The benchmark folder of the one set selected (default:
    /// <workspace>/../shared/benchmarks/<set>); not with `--set all`.
    #[arg(long)]
    benchmarks: Option<PathBuf>,
    /// Results of earlier runs (their `.jsonl`, repeatable): runs they hold
    /// are not repeated but appear in the tables. Peers do not change when
    /// our code does, so they can be measured once and compared many times.
    /// A run is reused only if its verdict holds under this run's limit: a
    /// timeout from a shorter limit, or a finish slower than this limit, is
    /// run again.
    #[arg(long)]
    reuse: Vec<PathBuf>,
    /// Do not run our planner (to measure only the peers, for `--reuse`).
    #[arg(long)]
    skip_ours: bool,
    /// VAL's `validate`, a second judge of every plan our validator accepts
    /// (default: the one `scripts/ros/setup.sh` built, when it did).
    #[arg(long)]
    val: Option<PathBuf>,
}

/// What happened in one run, as written to the JSON lines.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunRecord {
    /// The benchmark set (`numeric` in records written before sets existed).
    #[serde(default = "numeric_set")]
    pub set: String,
    /// Domain folder name.
    pub domain: String,
    /// Problem file stem.
    pub problem: String,
    /// Planner column name.
    pub planner: String,
    /// The verdict.
    pub status: RunStatus,
    /// Wall time of the child, seconds.
    pub wall_s: f64,
    /// Peak resident memory of the child, MiB.
    pub peak_rss_mib: f64,
    /// CPU time of the child (user plus system), seconds.
    #[serde(default)]
    pub cpu_s: Option<f64>,
    /// Exit code, when it exited.
    pub exit_code: Option<i32>,
    /// Signal, when one ended it.
    pub signal: Option<i32>,
    /// Steps of the plan, when one was found.
    pub plan_length: Option<usize>,
    /// Metric value by the validator (plan length without a metric), when valid.
    pub cost: Option<f64>,
    /// Why it failed, or what the validator said about an invalid plan.
    pub message: Option<String>,
    /// Our grounding time, seconds, from the statistics line on stderr.
    #[serde(default)]
    pub grounding_s: Option<f64>,
    /// Our ground actions after pruning, from the same line.
    #[serde(default)]
    pub ground_actions: Option<usize>,
    /// VAL's verdict on a plan our validator accepted, when VAL ran.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub val: Option<ValVerdict>,
}

fn numeric_set() -> String {
    "numeric".to_string()
}

impl RunRecord {
    /// A run of `planner` on one instance (of the numeric set; change `set`
    /// for another) that has not produced anything yet.
    pub fn new(domain: &str, problem: &str, planner: &str) -> Self {
        Self {
            set: numeric_set(),
            domain: domain.to_string(),
            problem: problem.to_string(),
            planner: planner.to_string(),
            status: RunStatus::NoPlan,
            wall_s: 0.0,
            peak_rss_mib: 0.0,
            cpu_s: None,
            exit_code: None,
            signal: None,
            plan_length: None,
            cost: None,
            message: None,
            grounding_s: None,
            ground_actions: None,
            val: None,
        }
    }
}

/// The verdict on one run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// A plan the validator accepts.
    Solved,
    /// A plan the validator rejects (or cannot read).
    Invalid,
    /// A plan that could not be checked because the task does not load.
    Unchecked,
    /// Killed at the time limit, or stopped itself at it.
    Timeout,
    /// Ended without a plan (unsolvable, unsupported, parse error, ...).
    NoPlan,
    /// Ended by a signal.
    Crashed,
}

/// Runs the benchmark.
pub fn run(args: Args) -> Result<(), TaskError> {
    if !(args.time_limit.is_finite() && args.time_limit > 0.0) {
        return Err(TaskError(
            "--time-limit must be a positive number of seconds".into(),
        ));
    }
    let set_names = args.set.names();
    if args.benchmarks.is_some() && set_names.len() > 1 {
        return Err(TaskError(
            "--benchmarks gives one set's folder: use it with --set numeric or --set classical"
                .into(),
        ));
    }
    let mut instances = Vec::new();
    let mut folders = Vec::new();
    for set in set_names {
        let dir = crate::benchmark_set_dir(set, args.benchmarks.clone())?;
        // With several sets a domain filter may name domains of only one.
        let domains = args.domains.as_ref().map(|wanted| {
            if set_names.len() > 1 {
                let present: Vec<String> = wanted
                    .iter()
                    .filter(|name| dir.join(name.as_str()).is_dir())
                    .cloned()
                    .collect();
                present
            } else {
                wanted.clone()
            }
        });
        if domains.as_ref().is_some_and(|it| it.is_empty()) {
            continue;
        }
        instances.extend(instance::discover(
            set,
            &dir,
            domains.as_deref(),
            args.problems,
        )?);
        folders.push(dir);
    }
    let benchmarks = folders
        .iter()
        .map(|it| format!("`{}`", it.display()))
        .collect::<Vec<_>>()
        .join(" and ");
    if instances.is_empty() {
        return Err(TaskError(format!("no instances under {benchmarks}")));
    }
    let planners = planners(&args)?;
    let limit = Duration::from_secs_f64(args.time_limit);
    let judging = Judging {
        limit,
        epsilon: args.epsilon,
        val: crate::val::locate(args.val.clone()),
    };
    match &judging.val {
        Some(path) => eprintln!("VAL ({}) judges every valid plan too", path.display()),
        None => {
            eprintln!("no VAL (run scripts/ros/setup.sh or pass --val): plans judged by ours only")
        }
    }
    let mut reused: Vec<RunRecord> = Vec::new();
    for path in &args.reuse {
        for mut record in load_records(path, &instances)? {
            // A later file wins, so a rerun supersedes an older verdict.
            reused.retain(|it| !same_run(it, &record));
            if verdict_holds(&record, limit) {
                revalidate(path, &instances, &judging, &mut record);
                reused.push(record);
            }
        }
    }
    let stamp = crate::timestamp();
    let out_dir = crate::workspace_root().join("target/bench");
    let runs_dir = out_dir.join(format!("runs-{stamp}"));
    std::fs::create_dir_all(&runs_dir).map_err(|err| TaskError::io("create", &runs_dir, err))?;
    let jsonl_path = out_dir.join(format!("planner-{stamp}.jsonl"));
    let md_path = out_dir.join(format!("planner-{stamp}.md"));
    let mut jsonl = std::fs::File::create(&jsonl_path)
        .map_err(|err| TaskError::io("create", &jsonl_path, err))?;
    eprintln!(
        "{} instances x {} planners ({}), {} s each, {} job(s)",
        instances.len(),
        planners.len(),
        planners
            .iter()
            .map(|it| it.name.as_str())
            .collect::<Vec<_>>()
            .join(", "),
        args.time_limit,
        args.jobs.max(1)
    );

    let mut records = run_all(
        &instances,
        &planners,
        &reused,
        &judging,
        &runs_dir,
        args.jobs.max(1),
        |record| {
            eprintln!(
                "{:<22} {:<5} {:<18} {:<9} {:>8.3} s {:>8.1} MiB{}",
                record.domain,
                record.problem,
                record.planner,
                format!("{:?}", record.status).to_lowercase(),
                record.wall_s,
                record.peak_rss_mib,
                record
                    .message
                    .as_deref()
                    .map(|it| format!("  {it}"))
                    .unwrap_or_default()
            );
            if let Ok(line) = serde_json::to_string(record) {
                let _ = writeln!(jsonl, "{line}");
            }
        },
    );

    let mut planner_names: Vec<String> = planners.iter().map(|it| it.name.clone()).collect();
    for record in &reused {
        if !planner_names.contains(&record.planner) {
            planner_names.push(record.planner.clone());
        }
    }
    // The tables put "ours" first and compare every other column with it.
    planner_names.sort_by_key(|name| name != "ours");
    for record in reused {
        let already_run = records.iter().any(|it| same_run(it, &record));
        if !already_run {
            // The new `.jsonl` is complete on its own, so it can be reused next.
            if let Ok(line) = serde_json::to_string(&record) {
                let _ = writeln!(jsonl, "{line}");
            }
            records.push(record);
        }
    }
    let header = format!(
        "# Planner benchmark {stamp}\n\n{} instances from {}, limit {} s per run, {} job(s), {} CPU(s). \
         Times are wall-clock seconds of the child process (JVM start-up included for ENHSP, the Python driver and translator for Fast Downward), \
         memory is peak RSS in MiB; medians over each planner's solved instances, ratios \
         ours/peer over the instances both solved.\n\n",
        instances.len(),
        benchmarks,
        args.time_limit,
        args.jobs.max(1),
        std::thread::available_parallelism().map_or(1, |it| it.get()),
    );
    let mut body = String::new();
    for set in set_names {
        let of_set: Vec<RunRecord> = records
            .iter()
            .filter(|it| it.set == *set)
            .cloned()
            .collect();
        if of_set.is_empty() {
            continue;
        }
        if set_names.len() > 1 {
            body.push_str(&format!("## {set}\n\n"));
        }
        body.push_str(&table::render(&of_set, &planner_names));
        body.push('\n');
    }
    let markdown = format!("{header}{body}");
    println!("{markdown}");
    std::fs::write(&md_path, &markdown).map_err(|err| TaskError::io("write", &md_path, err))?;
    eprintln!(
        "wrote {}\nwrote {}",
        jsonl_path.display(),
        md_path.display()
    );
    let n_invalid_ours = records
        .iter()
        .filter(|it| it.planner == "ours" && it.status == RunStatus::Invalid)
        .count();
    if n_invalid_ours > 0 {
        return Err(TaskError(format!(
            "{n_invalid_ours} invalid plan(s) from our planner"
        )));
    }
    Ok(())
}

/// Ours first, then the peers the flags ask for.
fn planners(args: &Args) -> Result<Vec<Planner>, TaskError> {
    let root = crate::workspace_root();
    let mut res = Vec::new();
    if !args.skip_ours {
        res.push(peers::ours(&crate::ours_binary(args.ours.clone())?)?);
    }
    let fetched = if args.fetch_peers {
        Some(peers::fetch(&root.join("target/peers"))?)
    } else {
        None
    };
    // On durative tasks only LPG-td and Kairos are peers: ENHSP and Fast
    // Downward plan no durative actions, so fetched they stay out (given
    // by path they run, and fail where they must).
    let temporal_only = args.set.names().iter().all(|it| it.starts_with("temporal"));
    let fetched_classical = fetched.as_ref().filter(|_| !temporal_only);
    let enhsp_jar = args
        .enhsp
        .clone()
        .or_else(|| fetched_classical.map(|it| it.enhsp_jar.clone()));
    if let Some(jar) = enhsp_jar {
        res.extend(peers::enhsp(&jar, &args.enhsp_planner, &args.java_heap)?);
    }
    let lpg_binary = args
        .lpg
        .clone()
        .or_else(|| fetched.as_ref().map(|it| it.lpg_binary.clone()));
    if let Some(binary) = lpg_binary {
        res.push(peers::lpg(&binary)?);
    }
    let fd_script = args
        .fast_downward
        .clone()
        .or_else(|| fetched_classical.map(|it| it.fd_script.clone()));
    if let Some(script) = fd_script {
        res.push(peers::fast_downward(&script, &args.fd_alias)?);
    }
    // Kairos plans durative tasks only.
    let temporal = args.set.names().iter().any(|it| it.starts_with("temporal"));
    let kairos_binary = args
        .kairos
        .clone()
        .or_else(|| fetched.as_ref().map(|it| it.kairos_binary.clone()))
        .filter(|_| temporal);
    if let Some(binary) = kairos_binary {
        res.push(peers::kairos(&binary)?);
    }
    Ok(res)
}

/// Every (instance, planner) run, `jobs` at a time; `on_record` sees each
/// record as it finishes. Records come back in instance-then-planner order.
/// How each run is limited and judged.
#[derive(Clone, Debug)]
struct Judging {
    limit: Duration,
    /// Validation epsilon for temporal plans.
    epsilon: f64,
    /// VAL, the second judge, when available.
    val: Option<PathBuf>,
}

fn run_all(
    instances: &[Instance],
    planners: &[Planner],
    reused: &[RunRecord],
    judging: &Judging,
    runs_dir: &Path,
    jobs: usize,
    mut on_record: impl FnMut(&RunRecord),
) -> Vec<RunRecord> {
    let is_reused = |instance: &Instance, planner: &Planner| {
        reused.iter().any(|it| {
            it.set == instance.set
                && it.domain == instance.domain_name
                && it.problem == instance.problem_name
                && it.planner == planner.name
        })
    };
    let queue: VecDeque<(usize, usize)> = (0..instances.len())
        .flat_map(|instance_idx| {
            (0..planners.len()).map(move |planner_idx| (instance_idx, planner_idx))
        })
        .filter(|&(instance_idx, planner_idx)| {
            !is_reused(&instances[instance_idx], &planners[planner_idx])
        })
        .collect();
    let n_runs = instances.len() * planners.len();
    let queue = Arc::new(Mutex::new(queue));
    let (record_tx, record_rx) = mpsc::channel::<(usize, RunRecord)>();
    let mut slots: Vec<Option<RunRecord>> = vec![None; n_runs];
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            let queue = Arc::clone(&queue);
            let record_tx = record_tx.clone();
            scope.spawn(move || loop {
                let next = queue.lock().ok().and_then(|mut it| it.pop_front());
                let Some((instance_idx, planner_idx)) = next else {
                    break;
                };
                let record = run_one(
                    &instances[instance_idx],
                    &planners[planner_idx],
                    judging,
                    runs_dir,
                );
                let slot = instance_idx * planners.len() + planner_idx;
                if record_tx.send((slot, record)).is_err() {
                    break;
                }
            });
        }
        drop(record_tx);
        for (slot, record) in record_rx {
            on_record(&record);
            slots[slot] = Some(record);
        }
    });
    slots.into_iter().flatten().collect()
}

/// The records of an earlier run's JSON lines that belong to `instances`.
fn load_records(path: &Path, instances: &[Instance]) -> Result<Vec<RunRecord>, TaskError> {
    let text = std::fs::read_to_string(path).map_err(|err| TaskError::io("read", path, err))?;
    let mut res = Vec::new();
    for (line_idx, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let record: RunRecord = serde_json::from_str(line)
            .map_err(|err| TaskError(format!("{}:{}: {err}", path.display(), line_idx + 1)))?;
        let wanted = instances.iter().any(|it| {
            it.set == record.set
                && it.domain_name == record.domain
                && it.problem_name == record.problem
        });
        if wanted {
            res.push(record);
        }
    }
    Ok(res)
}

/// Judges a reused run's plan again with today's validator, when the plan
/// is still beside the `.jsonl` it came from (`planner-S.jsonl` keeps its
/// plans under `runs-S/`): a verdict from an older validator is not kept.
fn revalidate(jsonl: &Path, instances: &[Instance], judging: &Judging, record: &mut RunRecord) {
    if !matches!(record.status, RunStatus::Solved | RunStatus::Invalid) {
        return;
    }
    let Some(stamp) = jsonl
        .file_name()
        .and_then(|it| it.to_str())
        .and_then(|it| it.strip_prefix("planner-")?.strip_suffix(".jsonl"))
    else {
        return;
    };
    let plan_path = jsonl
        .with_file_name(format!("runs-{stamp}"))
        .join(&record.planner)
        .join(format!(
            "{}-{}-{}",
            record.set, record.domain, record.problem
        ))
        .join("plan.txt");
    let instance = instances.iter().find(|it| {
        it.set == record.set && it.domain_name == record.domain && it.problem_name == record.problem
    });
    let (Some(instance), Ok(text)) = (instance, std::fs::read_to_string(&plan_path)) else {
        return;
    };
    record.message = None;
    record.cost = None;
    record.val = None;
    let dir = plan_path.parent().unwrap_or(Path::new("."));
    check_plan(instance, &text, judging, dir, record);
}

/// Whether an earlier run's verdict is what a run with `limit` would give.
fn verdict_holds(record: &RunRecord, limit: Duration) -> bool {
    // Children are stopped a little after the limit, so allow some slack.
    let limit_s = limit.as_secs_f64();
    match record.status {
        RunStatus::Timeout => record.wall_s >= limit_s * 0.98,
        _ => record.wall_s <= limit_s,
    }
}

fn same_run(a: &RunRecord, b: &RunRecord) -> bool {
    a.set == b.set && a.domain == b.domain && a.problem == b.problem && a.planner == b.planner
}

/// One run: spawn, measure, read and validate the plan.
fn run_one(
    instance: &Instance,
    planner: &Planner,
    judging: &Judging,
    runs_dir: &Path,
) -> RunRecord {
    let limit = judging.limit;
    let mut record = RunRecord::new(&instance.domain_name, &instance.problem_name, &planner.name);
    record.set = instance.set.clone();
    let dir = runs_dir.join(&planner.name).join(format!(
        "{}-{}-{}",
        instance.set, instance.domain_name, instance.problem_name
    ));
    if let Err(err) = std::fs::create_dir_all(&dir) {
        record.message = Some(format!("cannot create `{}`: {err}", dir.display()));
        return record;
    }
    let plan_path = dir.join("plan.txt");
    let stdout_path = dir.join("stdout.txt");
    let stderr_path = dir.join("stderr.txt");
    let command = planner.command(instance, &plan_path, limit);
    let child = match run::run_limited(command, limit, &stdout_path, &stderr_path) {
        Ok(it) => it,
        Err(err) => {
            record.message = Some(format!("cannot run {}: {err}", planner.name));
            return record;
        }
    };
    record.wall_s = child.wall.as_secs_f64();
    record.peak_rss_mib = child.peak_rss_kib as f64 / 1024.0;
    record.cpu_s = Some(child.cpu.as_secs_f64());
    if let Some((seconds, actions)) = std::fs::read_to_string(&stderr_path)
        .ok()
        .and_then(|text| grounding_statistics(&text))
    {
        record.grounding_s = Some(seconds);
        record.ground_actions = Some(actions);
    }
    match child.end {
        ChildEnd::Exited(code) => record.exit_code = Some(code),
        ChildEnd::Signalled(signal) => record.signal = Some(signal),
        ChildEnd::TimedOut => {}
    }
    let plan_text = match child.end {
        ChildEnd::TimedOut => None,
        _ => planner.plan_text(&plan_path, &stdout_path),
    };
    let Some(plan_text) = plan_text else {
        record.status = match child.end {
            ChildEnd::TimedOut => RunStatus::Timeout,
            ChildEnd::Signalled(_) => RunStatus::Crashed,
            ChildEnd::Exited(_) if child.wall >= limit => RunStatus::Timeout,
            ChildEnd::Exited(code) if planner.stops_itself_with(code) => RunStatus::Timeout,
            ChildEnd::Exited(_) => RunStatus::NoPlan,
        };
        if record.status != RunStatus::Timeout {
            record.message = failure_reason(&stdout_path, &stderr_path);
        }
        return record;
    };
    check_plan(instance, &plan_text, judging, &dir, &mut record);
    record
}

/// `(seconds, ground actions)` from our statistics line
/// `; grounding 0.002 s, 146 ground actions ...`.
fn grounding_statistics(stderr: &str) -> Option<(f64, usize)> {
    let rest = stderr
        .lines()
        .find_map(|line| line.trim().strip_prefix("; grounding "))?;
    let (seconds, rest) = rest.split_once(" s, ")?;
    let (actions, _) = rest.split_once(" ground actions")?;
    Some((seconds.parse().ok()?, actions.parse().ok()?))
}

/// Parses and validates the plan text, filling status, length and cost;
/// VAL judges a plan ours accepts too, with its files in `dir`.
fn check_plan(
    instance: &Instance,
    plan_text: &str,
    judging: &Judging,
    dir: &Path,
    record: &mut RunRecord,
) {
    let epsilon = judging.epsilon;
    let plan = match planner::Plan::parse(plan_text) {
        Ok(it) => it,
        Err(err) => {
            record.status = RunStatus::Invalid;
            record.message = Some(format!("plan unreadable: {err}"));
            return;
        }
    };
    record.plan_length = Some(plan.len());
    let (domain, problem) = match instance::load(&instance.domain_path, &instance.problem_path) {
        Ok(it) => it,
        Err(err) => {
            record.status = RunStatus::Unchecked;
            record.message = Some(format!("cannot validate: {err}"));
            return;
        }
    };
    let report = planner::validate::World::new(&domain, &problem)
        .with_epsilon(epsilon)
        .validate(&plan);
    if report.is_valid() {
        record.status = RunStatus::Solved;
        record.cost = report.cost();
        if let Some(val) = &judging.val {
            record.val = Some(crate::val::judge(val, instance, &plan, epsilon, dir));
        }
    } else {
        record.status = RunStatus::Invalid;
        let text = report.to_string();
        record.message = Some(
            text.lines()
                .next()
                .unwrap_or("invalid")
                .chars()
                .take(300)
                .collect(),
        );
    }
}

/// The most telling line the planner printed when it ended without a plan.
fn failure_reason(stdout_path: &Path, stderr_path: &Path) -> Option<String> {
    // ENHSP and our CLI say why on stdout or stderr; prefer lines that look
    // like a verdict or an error over the last progress line.
    for path in [stderr_path, stdout_path] {
        if let Ok(text) = std::fs::read(path) {
            let text = String::from_utf8_lossy(&text);
            let telling = text.lines().map(str::trim).find(|line| {
                let lower = line.to_ascii_lowercase();
                [
                    "error",
                    "exception",
                    "unsolvable",
                    "no plan",
                    "not supported",
                    "unsupported",
                ]
                .iter()
                .any(|it| lower.contains(it))
            });
            if let Some(line) = telling {
                return Some(line.chars().take(200).collect());
            }
        }
    }
    run::last_meaningful_line(stderr_path, 200)
        .or_else(|| run::last_meaningful_line(stdout_path, 200))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grounding_statistics_are_read_from_the_cli_summary() {
        let stderr = "; grounding 0.125 s, 146 ground actions (203 instantiated), 49 facts, 2 fluents; search 0.006 s\n; plan length 46\n";
        assert_eq!(grounding_statistics(stderr), Some((0.125, 146)));
        assert_eq!(grounding_statistics("; No plan found: timeout\n"), None);
    }

    #[test]
    fn a_shorter_timeout_is_not_reused_under_a_longer_limit() {
        let record = |status, wall_s| RunRecord {
            status,
            wall_s,
            ..RunRecord::new("d", "p01", "enhsp")
        };
        let sixty = Duration::from_secs(60);
        assert!(!verdict_holds(&record(RunStatus::Timeout, 30.0), sixty));
        assert!(verdict_holds(&record(RunStatus::Timeout, 60.2), sixty));
        assert!(verdict_holds(&record(RunStatus::Solved, 29.0), sixty));
        assert!(!verdict_holds(
            &record(RunStatus::Solved, 29.0),
            Duration::from_secs(10)
        ));
    }
}
