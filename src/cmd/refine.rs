//! `pddl-refine refine DOMAIN PROBLEM --experience EXP.db`: ADKRA over the
//! stored experience, in stored order; prints what it found and writes the
//! refined files.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use adkra::engine::{Event, RefinementReport};
use adkra::experience::{Execution, ExecutionId, Outcome};
use adkra::store::{ExecutionFilter, ExperienceStore, PendingRename};
use adkra::{Adkra, AdkraError, Config};

use crate::cmd::{exit, print_stdout, CliError};
use crate::load::Loaded;

/// Anomaly detector.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Detector {
    /// Value not in the training data (the paper's Algorithm 2).
    Paper,
    /// k-nearest-neighbour distance over each attribute's training data.
    Density,
    /// Density, plus attribute pairs outside the hull of the successes.
    Collective,
}

/// Learner.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Learner {
    /// One learning-rate step towards the nearest success (Algorithm 3).
    Paper,
    /// Bounds at the hull of the successes.
    Safe,
    /// Bounds between the last success and the nearest failure.
    VersionSpace,
    /// Bounds fitted to every success and failure (a noisy threshold
    /// classifier), with a confidence interval.
    Estimate,
}

/// Flags of `refine`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The domain file.
    pub domain: PathBuf,
    /// The problem file (its init holds the bound values).
    pub problem: PathBuf,
    /// The experience store.
    #[arg(long, value_name = "EXP.db")]
    pub experience: PathBuf,
    /// Anomaly detector [default: collective, or the configuration's];
    /// `paper` reproduces the paper.
    #[arg(long, value_enum)]
    pub detector: Option<Detector>,
    /// Learner [default: estimate, or the configuration's]; `paper`
    /// reproduces the paper. `refine` replays stored executions and runs
    /// none, so it cannot explore (no `--explore-budget`): a probe the
    /// experiment recorded (`probe` in the store) is evidence here as there.
    #[arg(long, value_enum)]
    pub learner: Option<Learner>,
    /// ADKRA configuration (JSON: observed, learning_rate, resolution, margin, relationships...).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Write the refined files as DIR/<domain file name> and DIR/<problem file name>
    /// [default: beside each input as <name>.refined.pddl, e.g. domain.refined.pddl].
    #[arg(long, value_name = "DIR", conflicts_with = "in_place")]
    pub out_dir: Option<PathBuf>,
    /// Overwrite the input files.
    #[arg(long)]
    pub in_place: bool,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: &Args) -> Result<ExitCode, CliError> {
    // Every place written to is checked before anything is computed or
    // stored, so a bad `--out-dir` costs nothing.
    let (domain_out, problem_out) = output_paths(args)?;
    let mut store = open_existing(&args.experience)?;
    // Before the inputs are read: with `--in-place` they are what an
    // interrupted run was writing.
    finish_interrupted_write(&mut store)?;
    for target in [&domain_out, &problem_out] {
        for removed in crate::fsutil::remove_stale_temporaries(target) {
            eprintln!(
                "removed {}, left behind by an interrupted run",
                removed.display()
            );
        }
    }
    let mut loaded = Loaded::default();
    let (domain_file, domain) = loaded.domain(&args.domain)?;
    let (problem_file, problem) = loaded.problem(&args.problem)?;
    loaded.check(&domain, &[&problem]);
    let rejected = loaded.rejection();
    loaded.report();
    if let Some(rejected) = rejected {
        return Err(rejected.into_error("nothing refined"));
    }
    let config = config(args)?;
    // Everything the engine records stays uncommitted until the refined
    // files are written; any error before that (the store is dropped)
    // leaves the store as it was.
    store.begin_batch().map_err(store_message)?;
    let stored = store
        .executions(&ExecutionFilter::default())
        .map_err(store_message)?;
    let n_stored = stored.len();
    let (executions, mut skipped) = split_fitting(stored, &domain);
    if executions.is_empty() && n_stored > 0 {
        warn_skipped(&skipped);
        return Err(message(format!(
            "{}: none of the {n_stored} stored executions fits the domain",
            super::experience::store_name(&args.experience)
        )));
    }
    check_training_data(&args.experience, &executions, &domain)?;
    let snapshot = store.snapshot().map_err(store_message)?;
    let (mut engine, start) = Adkra::over_store(domain, problem, config, snapshot)
        .map_err(|err| message(err.to_string()))?;
    store.commit(&start).map_err(store_message)?;
    let mut events = Vec::new();
    for execution in &executions {
        match engine.observe(execution) {
            Ok(step) => {
                store.commit(&step.ops).map_err(store_message)?;
                events.extend(step.events);
            }
            // Checked before the engine changes anything: the execution is
            // only not of this domain.
            Err(
                err @ (AdkraError::UnknownAction { .. }
                | AdkraError::Arity { .. }
                | AdkraError::ObservedFluent { .. }),
            ) => skipped.push((execution.id, err.to_string())),
            Err(err) => {
                return Err(message(format!(
                    "execution {}: {err}",
                    execution_name(execution.id)
                )))
            }
        }
    }
    warn_skipped(&skipped);
    let domain_text = &loaded.sources.get(domain_file).expect("loaded").text;
    let problem_text = &loaded.sources.get(problem_file).expect("loaded").text;
    let refined = engine
        .refined_texts(domain_text, problem_text)
        .map_err(|err| message(err.to_string()))?;
    let changes = engine.changes();
    let kb_version = engine.kb_version().map(|it| it.0);
    let staged = crate::fsutil::stage(&[
        (&domain_out, refined.domain.as_bytes()),
        (&problem_out, refined.problem.as_bytes()),
    ])
    .map_err(|err| message(format!("writing the refined files: {err}; nothing stored")))?;
    commit_with_files(&mut store, staged)?;
    if args.json {
        let json = serde_json::json!({
            "events": events,
            "changes": engine.changes_json(),
            "kb_version": kb_version,
            "skipped": skipped.iter().map(|(id, reason)| serde_json::json!({
                "execution": id.map(|it| it.0),
                "reason": reason,
            })).collect::<Vec<_>>(),
            "domain": domain_out.display().to_string(),
            "problem": problem_out.display().to_string(),
        });
        print_stdout(&format!(
            "{}\n",
            serde_json::to_string_pretty(&json).unwrap_or_default()
        ))?;
    } else {
        print_stdout(&text_report(
            &executions,
            &events,
            &changes,
            &domain_out,
            &problem_out,
        ))?;
    }
    Ok(ExitCode::SUCCESS)
}

/// Commits the batch together with the renames still to do, then renames:
/// killed before the commit, neither the store nor the files change;
/// killed after it, the next run finishes the renames.
fn commit_with_files(
    store: &mut ExperienceStore,
    staged: crate::fsutil::Staged,
) -> Result<(), CliError> {
    let renames: Vec<PendingRename> = staged
        .files()
        .iter()
        .map(|(temporary, target)| PendingRename {
            temporary: temporary.clone(),
            target: target.clone(),
        })
        .collect();
    store
        .add_pending_renames(&renames)
        .and_then(|()| store.commit_batch())
        .map_err(|err| message(format!("{err}; nothing stored, no file changed")))?;
    staged.rename_all().map_err(|err| {
        message(format!(
            "putting the refined files in place: {err}; the refinements are stored, and the next `refine` with this store finishes the writes"
        ))
    })?;
    if let Err(err) = store.clear_pending_renames() {
        eprintln!("warning: {err} (the next `refine` sees the writes as done)");
    }
    Ok(())
}

/// Finishes renames a killed run committed but did not do: each temporary
/// still there is complete (it was synced before the commit).
fn finish_interrupted_write(store: &mut ExperienceStore) -> Result<(), CliError> {
    let pending = store.pending_renames().map_err(store_message)?;
    if pending.is_empty() {
        return Ok(());
    }
    for rename in &pending {
        if rename.temporary.exists() {
            crate::fsutil::rename_synced(&rename.temporary, &rename.target)
                .map_err(|err| CliError::io(&rename.target, err))?;
            eprintln!(
                "finished writing {}: an earlier run was interrupted after storing its refinements",
                rename.target.display()
            );
        }
    }
    store.clear_pending_renames().map_err(store_message)
}

/// Executions of actions the domain has, with the right number of
/// arguments; and why each other one is skipped.
fn split_fitting(
    stored: Vec<Execution>,
    domain: &pddl_parse::Domain,
) -> (Vec<Execution>, Vec<(Option<ExecutionId>, String)>) {
    let mut fitting = Vec::new();
    let mut skipped = Vec::new();
    for execution in stored {
        match super::experience::misfit(&execution, domain) {
            Some(reason) => skipped.push((execution.id, reason)),
            None => fitting.push(execution),
        }
    }
    (fitting, skipped)
}

fn warn_skipped(skipped: &[(Option<ExecutionId>, String)]) {
    for (id, reason) in skipped {
        eprintln!(
            "warning: skipped execution {}: {reason}",
            execution_name(*id)
        );
    }
}

fn execution_name(id: Option<ExecutionId>) -> String {
    id.map_or_else(|| "?".to_owned(), |it| it.to_string())
}

fn store_message(err: adkra::store::StoreError) -> CliError {
    message(err.to_string())
}

fn message(text: impl Into<String>) -> CliError {
    CliError::Message {
        message: text.into(),
        code: exit::INPUT,
    }
}

fn config(args: &Args) -> Result<Config, CliError> {
    let mut config = match &args.config {
        Some(path) => {
            let text = crate::load::read_text(path)?;
            Config::from_json(&text).map_err(|err| message(format!("{}: {err}", path.display())))?
        }
        None => Config::default(),
    };
    if let Some(detector) = args.detector {
        config.detector = match detector {
            Detector::Paper => adkra::DetectorKind::Paper,
            Detector::Density => adkra::DetectorKind::Density,
            Detector::Collective => adkra::DetectorKind::Collective,
        };
    }
    if let Some(learner) = args.learner {
        config.learner = match learner {
            Learner::Paper => adkra::LearnerKind::Paper,
            Learner::Safe => adkra::LearnerKind::Safe,
            Learner::VersionSpace => adkra::LearnerKind::VersionSpace,
            Learner::Estimate => adkra::LearnerKind::Estimate,
        };
    }
    Ok(config)
}

/// Opens a store that must exist (refining from nothing is a mistake).
pub fn open_existing(path: &Path) -> Result<ExperienceStore, CliError> {
    require_store(path)?;
    ExperienceStore::open(path).map_err(store_message)
}

/// Refuses a store path with no file there, saying how to make one.
pub fn require_store(path: &Path) -> Result<(), CliError> {
    let name = super::experience::store_name(path);
    let exists = if adkra::store::ServerUrl::from_store_arg(path).is_some() {
        match ExperienceStore::open_read_only(path) {
            Ok(_) => true,
            Err(adkra::store::StoreError::NoStore { .. }) => false,
            Err(err) => return Err(store_message(err)),
        }
    } else {
        path.exists()
    };
    if exists {
        return Ok(());
    }
    Err(message(format!(
        "{name}: no experience store there; create one with `pddl-refine experience import {name} FILE.jsonl`"
    )))
}

/// An action that failed but never succeeded cannot be refined; say so up
/// front. Only executions that fit the domain are given.
fn check_training_data(
    path: &Path,
    executions: &[Execution],
    domain: &pddl_parse::Domain,
) -> Result<(), CliError> {
    if executions.is_empty() {
        return Err(message(format!(
            "{}: the experience store holds no executions",
            super::experience::store_name(path)
        )));
    }
    let failed: std::collections::BTreeSet<&str> = executions
        .iter()
        .filter(|it| it.outcome == Outcome::Failed && domain.action(&it.action).is_some())
        .map(|it| it.action.as_str())
        .collect();
    for action in failed {
        let has_success = executions
            .iter()
            .any(|it| it.action == action && it.outcome == Outcome::Succeeded);
        if !has_success {
            return Err(message(format!(
                "{}: `{action}` failed but never succeeded: the training data of `{action}` is empty, so there is nothing to compare its failures with",
                super::experience::store_name(path)
            )));
        }
    }
    Ok(())
}

fn output_paths(args: &Args) -> Result<(PathBuf, PathBuf), CliError> {
    let (domain, problem) = if args.in_place {
        (args.domain.clone(), args.problem.clone())
    } else {
        if let Some(dir) = &args.out_dir {
            prepare_out_dir(dir)?;
        }
        (target(args, &args.domain)?, target(args, &args.problem)?)
    };
    if crate::fsutil::check_output_not_input(&domain, &[&problem]).is_err() {
        return Err(CliError::usage(format!(
            "the domain and the problem would both be written to {}",
            domain.display()
        )));
    }
    let mut others: Vec<&Path> = vec![&args.experience];
    others.extend(args.config.as_deref());
    if !args.in_place {
        others.extend([args.domain.as_path(), args.problem.as_path()]);
    }
    for output in [&domain, &problem] {
        crate::fsutil::check_output_not_input(output, &others)?;
        probe_writable(output)?;
    }
    Ok((domain, problem))
}

/// Where `input`'s refined version goes without `--in-place`.
fn target(args: &Args, input: &Path) -> Result<PathBuf, CliError> {
    let name = input
        .file_name()
        .ok_or_else(|| message(format!("{}: not a file name", input.display())))?;
    Ok(match &args.out_dir {
        Some(dir) => dir.join(name),
        None => {
            let stem = input.file_stem().unwrap_or(name).to_string_lossy();
            input.with_file_name(format!("{stem}.refined.pddl"))
        }
    })
}

fn prepare_out_dir(dir: &Path) -> Result<(), CliError> {
    if dir.exists() && !dir.is_dir() {
        return Err(CliError::usage(format!(
            "--out-dir {}: not a directory",
            dir.display()
        )));
    }
    std::fs::create_dir_all(dir).map_err(|err| CliError::io(dir, err))
}

/// Fails now, not after refining, when `output`'s directory cannot take a
/// new file (what the atomic write will need).
fn probe_writable(output: &Path) -> Result<(), CliError> {
    let probe = output.with_file_name(format!(".pddl-refine-probe{}", std::process::id()));
    // Dropping the staged probe removes it.
    crate::fsutil::stage(&[(&probe, b"")])
        .map(drop)
        .map_err(|err| CliError::io(output, err))
}

fn text_report(
    executions: &[Execution],
    events: &[Event],
    changes: &[adkra::apply::Change],
    domain_out: &Path,
    problem_out: &Path,
) -> String {
    let mut res = String::new();
    let describe = |id: Option<i64>| {
        let execution = executions.iter().find(|it| it.id.map(|it| it.0) == id);
        match execution {
            Some(execution) => format!(
                "execution {} ({} {})",
                id.unwrap_or_default(),
                execution.action,
                execution.args.join(" ")
            ),
            None => "execution ?".to_owned(),
        }
    };
    let n_failed = executions
        .iter()
        .filter(|it| it.outcome == Outcome::Failed)
        .count();
    let _ = writeln!(res, "{} executions, {} failed", executions.len(), n_failed);
    for event in events {
        match event {
            Event::Detected {
                execution,
                anomalies,
                ..
            } => {
                let found = adkra::engine::detection_text(anomalies);
                let _ = writeln!(res, "{} failed: {found}", describe(*execution));
            }
            Event::NotRefined {
                execution, reason, ..
            } if reason != "no anomaly" => {
                let detected = events.iter().any(|it| {
                    matches!(it, Event::Detected { execution: detected, .. } if detected == execution)
                });
                if !detected {
                    let _ = writeln!(res, "{} failed", describe(*execution));
                }
                let _ = writeln!(res, "  not refined: {reason}");
            }
            Event::Refinement(report) => {
                let _ = writeln!(res, "  {}", refinement_line(report));
            }
            Event::Reverted { kb_version } => {
                let _ = writeln!(res, "  {}", adkra::engine::reverted_text(*kb_version));
            }
            _ => {}
        }
    }
    if changes.is_empty() {
        let _ = writeln!(res, "no refinement");
    } else {
        let _ = writeln!(res, "refined knowledge:");
        for change in changes {
            match change {
                adkra::apply::Change::Bound(bound) => {
                    let old = bound
                        .old
                        .map_or_else(|| "(new)".to_owned(), |it| it.to_string());
                    let _ = writeln!(res, "  {} {old} -> {}", bound.target, bound.new);
                }
                adkra::apply::Change::Precondition(new) => {
                    let _ = writeln!(res, "  {}: new precondition {}", new.action, new.text());
                }
            }
        }
    }
    let _ = writeln!(res, "wrote {}", domain_out.display());
    let _ = writeln!(res, "wrote {}", problem_out.display());
    res
}

fn refinement_line(report: &RefinementReport) -> String {
    let old = report
        .old_value
        .map_or_else(|| "(new)".to_owned(), |it| it.to_string());
    format!(
        "{} {old} -> {} [{}] ({})",
        report.bound, report.new_value, report.status, report.reason
    )
}
