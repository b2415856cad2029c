//! ADKRA over the stored experience, in stored order, as `pddl-refine
//! refine` runs it and the Python module's `refine` too: the KB versions,
//! refinements and relationships the engine makes are stored in one batch,
//! the two refined files are staged beside their targets, and the batch
//! commits together with the renames still to do, so the store never
//! changes without the files (a run killed between the renames is finished
//! by the next one). A dry run works in a batch it never commits.
//!
//! The order is fixed: outputs checked ([`output_paths`]) before anything
//! is computed; the store opened and an interrupted run finished
//! ([`open_store`]) before the inputs are read (with in-place outputs they
//! are what that run was writing); then [`run`].

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use adkra::engine::{Event, RefinementReport};
use adkra::experience::{Execution, ExecutionId, Outcome};
use adkra::store::{ExecutionFilter, ExperienceStore, PendingRename};
use adkra::{Adkra, AdkraError, Config};
use serde_json::{json, Value};

use crate::fsutil;

/// Why a refinement did not happen; the message is the whole sentence.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Failure {
    /// The request itself is wrong (outputs that collide with inputs, an
    /// output directory that is a file): the binary's usage error.
    #[error("{0}")]
    Usage(String),
    /// The store, the files or the experience do not allow it.
    #[error("{0}")]
    Input(String),
}

/// Where the refined files go.
#[derive(Debug, Clone, Copy)]
pub enum Destination<'a> {
    /// Beside each input as `<name>.refined.pddl`.
    Beside,
    /// `DIR/<domain file name>` and `DIR/<problem file name>`.
    OutDir(&'a Path),
    /// Over the inputs.
    InPlace,
}

/// The two files a refinement writes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Outputs {
    pub domain: PathBuf,
    pub problem: PathBuf,
}

/// Where the refined `domain` and `problem` go, each checked before
/// anything is computed or stored, so a bad destination costs nothing:
/// neither may be the other, the store, the configuration file or (unless
/// in place) an input, and each directory must take a new file.
pub fn output_paths(
    domain: &Path,
    problem: &Path,
    destination: Destination<'_>,
    store: &Path,
    config: Option<&Path>,
) -> Result<Outputs, Failure> {
    let in_place = matches!(destination, Destination::InPlace);
    let res = match destination {
        Destination::InPlace => Outputs {
            domain: domain.to_owned(),
            problem: problem.to_owned(),
        },
        Destination::OutDir(dir) => {
            prepare_out_dir(dir)?;
            Outputs {
                domain: target(Some(dir), domain)?,
                problem: target(Some(dir), problem)?,
            }
        }
        Destination::Beside => Outputs {
            domain: target(None, domain)?,
            problem: target(None, problem)?,
        },
    };
    if fsutil::check_output_not_input(&res.domain, &[&res.problem]).is_err() {
        return Err(Failure::Usage(format!(
            "the domain and the problem would both be written to {}",
            res.domain.display()
        )));
    }
    let mut others: Vec<&Path> = vec![store];
    others.extend(config);
    if !in_place {
        others.extend([domain, problem]);
    }
    for output in [&res.domain, &res.problem] {
        fsutil::check_output_not_input(output, &others)
            .map_err(|err| Failure::Usage(err.to_string()))?;
        probe_writable(output)?;
    }
    Ok(res)
}

/// Opens a store that must exist (refining from nothing is a mistake).
/// When `outputs` are given (a committing run), renames an interrupted run
/// committed but did not do are finished first, and temporaries a killed
/// run left beside the outputs are removed; each is a notice.
pub fn open_store(
    path: &Path,
    outputs: Option<&Outputs>,
    notice: &mut dyn FnMut(String),
) -> Result<ExperienceStore, Failure> {
    require_store(path)?;
    let mut store = ExperienceStore::open(path).map_err(store_failure)?;
    let Some(outputs) = outputs else {
        return Ok(store);
    };
    finish_interrupted_write(&mut store, notice)?;
    for target in [&outputs.domain, &outputs.problem] {
        for removed in fsutil::remove_stale_temporaries(target) {
            notice(format!(
                "removed {}, left behind by an interrupted run",
                removed.display()
            ));
        }
    }
    Ok(store)
}

/// Refuses a store path with no store there, saying how to make one.
pub fn require_store(path: &Path) -> Result<(), Failure> {
    let name = store_name(path);
    let exists = if adkra::store::ServerUrl::from_store_arg(path).is_some() {
        match ExperienceStore::open_read_only(path) {
            Ok(_) => true,
            Err(adkra::store::StoreError::NoStore { .. }) => false,
            Err(err) => return Err(store_failure(err)),
        }
    } else {
        path.exists()
    };
    if exists {
        return Ok(());
    }
    Err(Failure::Input(format!(
        "{name}: no experience store there; create one with `pddl-refine experience import {name} FILE.jsonl`"
    )))
}

/// How messages name a store: its path, or its URL without the password.
pub fn store_name(path: &Path) -> String {
    adkra::store::redact(&path.display().to_string())
}

/// What one refinement is given, inputs already read and checked.
pub struct Request<'a> {
    /// The store's path or URL, as messages name it.
    pub store_path: &'a Path,
    pub domain: pddl_parse::Domain,
    pub problem: pddl_parse::Problem,
    /// The texts the trees were parsed from: refined span-preserving.
    pub domain_text: &'a str,
    pub problem_text: &'a str,
    pub config: Config,
    /// Where the refined files go; `None` is a dry run, which stores
    /// nothing and writes nothing.
    pub outputs: Option<&'a Outputs>,
}

/// What a refinement found and did.
pub struct Refined {
    /// The executions that fit the domain, in stored order.
    pub executions: Vec<Execution>,
    pub events: Vec<Event>,
    pub changes: Vec<adkra::apply::Change>,
    /// The changes as `refine --json` gives them, each bound with the
    /// learner's interval for it (`null` where it fits none).
    pub changes_json: Vec<Value>,
    /// The KB version the refined files are (`None` before any refinement).
    pub kb_version: Option<i64>,
    /// Executions not of this domain, with why.
    pub skipped: Vec<(Option<ExecutionId>, String)>,
    /// The refined domain and problem texts.
    pub texts: adkra::apply::RefinedTexts,
}

/// Runs ADKRA over every stored execution that fits the domain, then
/// (unless a dry run) commits the store together with the refined files.
/// Skipped executions are notices, given before the error when none fits.
pub fn run(
    store: &mut ExperienceStore,
    request: Request<'_>,
    notice: &mut dyn FnMut(String),
) -> Result<Refined, Failure> {
    let Request {
        store_path,
        domain,
        problem,
        domain_text,
        problem_text,
        config,
        outputs,
    } = request;
    // Everything the engine records stays uncommitted until the refined
    // files are staged; any error before that (the batch is dropped)
    // leaves the store as it was. A dry run never commits it.
    store.begin_batch().map_err(store_failure)?;
    let stored = store
        .executions(&ExecutionFilter::default())
        .map_err(store_failure)?;
    let n_stored = stored.len();
    let (executions, mut skipped) = split_fitting(stored, &domain);
    if executions.is_empty() && n_stored > 0 {
        warn_skipped(&skipped, notice);
        return Err(Failure::Input(format!(
            "{}: none of the {n_stored} stored executions fits the domain",
            store_name(store_path)
        )));
    }
    check_training_data(store_path, &executions, &domain)?;
    let snapshot = store.replay_snapshot().map_err(store_failure)?;
    let (mut engine, start) = Adkra::over_store(domain, problem, config, snapshot)
        .map_err(|err| Failure::Input(err.to_string()))?;
    store.commit(&start).map_err(store_failure)?;
    let mut events = Vec::new();
    for execution in &executions {
        match engine.observe(execution) {
            Ok(step) => {
                store.commit(&step.ops).map_err(store_failure)?;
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
                return Err(Failure::Input(format!(
                    "execution {}: {err}",
                    execution_name(execution.id)
                )))
            }
        }
    }
    warn_skipped(&skipped, notice);
    let texts = engine
        .refined_texts(domain_text, problem_text)
        .map_err(|err| Failure::Input(err.to_string()))?;
    if let Some(outputs) = outputs {
        let staged = fsutil::stage(&[
            (&outputs.domain, texts.domain.as_bytes()),
            (&outputs.problem, texts.problem.as_bytes()),
        ])
        .map_err(|err| {
            Failure::Input(format!("writing the refined files: {err}; nothing stored"))
        })?;
        commit_with_files(store, staged, notice)?;
    }
    Ok(Refined {
        executions,
        events,
        changes: engine.changes(),
        changes_json: engine.changes_json(),
        kb_version: engine.kb_version().map(|it| it.0),
        skipped,
        texts,
    })
}

impl Refined {
    /// `refine --json`: events, changes, the KB version, the skipped
    /// executions and where the files went (`null` in a dry run).
    pub fn json(&self, outputs: Option<&Outputs>) -> Value {
        let path = |it: &Path| Value::from(it.display().to_string());
        json!({
            "events": self.events,
            "changes": self.changes_json,
            "kb_version": self.kb_version,
            "skipped": self.skipped.iter().map(|(id, reason)| json!({
                "execution": id.map(|it| it.0),
                "reason": reason,
            })).collect::<Vec<_>>(),
            "domain": outputs.map_or(Value::Null, |it| path(&it.domain)),
            "problem": outputs.map_or(Value::Null, |it| path(&it.problem)),
        })
    }

    /// The report `refine` prints without `--json`: what failed, what was
    /// detected and refined, the refined knowledge and the files written.
    pub fn text_report(&self, outputs: Option<&Outputs>) -> String {
        let mut res = String::new();
        // By id, the first execution of each, and the executions detected:
        // a search of all per event made the report quadratic in the
        // store's size (a tenth of a long refine's time at 32,000).
        let mut by_id = std::collections::HashMap::new();
        for execution in &self.executions {
            by_id
                .entry(execution.id.map(|it| it.0))
                .or_insert(execution);
        }
        let detected: std::collections::HashSet<Option<i64>> = self
            .events
            .iter()
            .filter_map(|it| match it {
                Event::Detected { execution, .. } => Some(*execution),
                _ => None,
            })
            .collect();
        let describe = |id: Option<i64>| {
            let execution = by_id.get(&id);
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
        let n_failed = self
            .executions
            .iter()
            .filter(|it| it.outcome == Outcome::Failed)
            .count();
        let _ = writeln!(
            res,
            "{} executions, {} failed",
            self.executions.len(),
            n_failed
        );
        for event in &self.events {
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
                    if !detected.contains(execution) {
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
        if self.changes.is_empty() {
            let _ = writeln!(res, "no refinement");
        } else {
            let _ = writeln!(res, "refined knowledge:");
            for change in &self.changes {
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
        if let Some(outputs) = outputs {
            let _ = writeln!(res, "wrote {}", outputs.domain.display());
            let _ = writeln!(res, "wrote {}", outputs.problem.display());
        }
        res
    }
}

/// Commits the batch together with the renames still to do, then renames:
/// killed before the commit, neither the store nor the files change;
/// killed after it, the next run finishes the renames.
fn commit_with_files(
    store: &mut ExperienceStore,
    staged: fsutil::Staged,
    notice: &mut dyn FnMut(String),
) -> Result<(), Failure> {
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
        .map_err(|err| Failure::Input(format!("{err}; nothing stored, no file changed")))?;
    staged.rename_all().map_err(|err| {
        Failure::Input(format!(
            "putting the refined files in place: {err}; the refinements are stored, and the next `refine` with this store finishes the writes"
        ))
    })?;
    if let Err(err) = store.clear_pending_renames() {
        notice(format!(
            "warning: {err} (the next `refine` sees the writes as done)"
        ));
    }
    Ok(())
}

/// Finishes renames a killed run committed but did not do: each temporary
/// still there is complete (it was synced before the commit).
fn finish_interrupted_write(
    store: &mut ExperienceStore,
    notice: &mut dyn FnMut(String),
) -> Result<(), Failure> {
    let pending = store.pending_renames().map_err(store_failure)?;
    if pending.is_empty() {
        return Ok(());
    }
    for rename in &pending {
        if rename.temporary.exists() {
            fsutil::rename_synced(&rename.temporary, &rename.target)
                .map_err(|err| Failure::Input(format!("{}: {err}", rename.target.display())))?;
            notice(format!(
                "finished writing {}: an earlier run was interrupted after storing its refinements",
                rename.target.display()
            ));
        }
    }
    store.clear_pending_renames().map_err(store_failure)
}

/// Why an execution cannot be of `domain`: an action it lacks, or the
/// wrong number of arguments.
pub fn misfit(execution: &Execution, domain: &pddl_parse::Domain) -> Option<String> {
    let Some(action) = domain.action(&execution.action) else {
        return Some(format!("the domain has no action `{}`", execution.action));
    };
    let (expected, given) = (action.parameters.len(), execution.args.len());
    (expected != given).then(|| {
        format!(
            "`{}` takes {expected} argument{}, {given} given",
            execution.action,
            if expected == 1 { "" } else { "s" }
        )
    })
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
        match misfit(&execution, domain) {
            Some(reason) => skipped.push((execution.id, reason)),
            None => fitting.push(execution),
        }
    }
    (fitting, skipped)
}

fn warn_skipped(skipped: &[(Option<ExecutionId>, String)], notice: &mut dyn FnMut(String)) {
    for (id, reason) in skipped {
        notice(format!(
            "warning: skipped execution {}: {reason}",
            execution_name(*id)
        ));
    }
}

fn execution_name(id: Option<ExecutionId>) -> String {
    id.map_or_else(|| "?".to_owned(), |it| it.to_string())
}

fn store_failure(err: adkra::store::StoreError) -> Failure {
    Failure::Input(err.to_string())
}

/// An action that failed but never succeeded cannot be refined; say so up
/// front. Only executions that fit the domain are given.
fn check_training_data(
    path: &Path,
    executions: &[Execution],
    domain: &pddl_parse::Domain,
) -> Result<(), Failure> {
    if executions.is_empty() {
        return Err(Failure::Input(format!(
            "{}: the experience store holds no executions",
            store_name(path)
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
            return Err(Failure::Input(format!(
                "{}: `{action}` failed but never succeeded: the training data of `{action}` is empty, so there is nothing to compare its failures with",
                store_name(path)
            )));
        }
    }
    Ok(())
}

/// Where `input`'s refined version goes: `DIR/<its name>`, or beside it as
/// `<stem>.refined.pddl`.
fn target(out_dir: Option<&Path>, input: &Path) -> Result<PathBuf, Failure> {
    let name = input
        .file_name()
        .ok_or_else(|| Failure::Input(format!("{}: not a file name", input.display())))?;
    Ok(match out_dir {
        Some(dir) => dir.join(name),
        None => {
            let stem = input.file_stem().unwrap_or(name).to_string_lossy();
            input.with_file_name(format!("{stem}.refined.pddl"))
        }
    })
}

fn prepare_out_dir(dir: &Path) -> Result<(), Failure> {
    if dir.exists() && !dir.is_dir() {
        return Err(Failure::Usage(format!(
            "--out-dir {}: not a directory",
            dir.display()
        )));
    }
    std::fs::create_dir_all(dir).map_err(|err| Failure::Input(format!("{}: {err}", dir.display())))
}

/// Fails now, not after refining, when `output`'s directory cannot take a
/// new file (what the atomic write will need).
fn probe_writable(output: &Path) -> Result<(), Failure> {
    let probe = output.with_file_name(format!(".pddl-refine-probe{}", std::process::id()));
    // Dropping the staged probe removes it.
    fsutil::stage(&[(&probe, b"")])
        .map(drop)
        .map_err(|err| Failure::Input(format!("{}: {err}", output.display())))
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
