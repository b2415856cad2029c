//! `pddl-refine refine DOMAIN PROBLEM --experience EXP.db`: ADKRA over the
//! stored experience, in stored order; prints what it found and writes the
//! refined files.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use adkra::engine::{Event, RefinementReport};
use adkra::experience::{Execution, Outcome};
use adkra::store::{ExecutionFilter, ExperienceStore};
use adkra::{Adkra, Config};

use crate::cmd::{exit, print_stdout, CliError};
use crate::fsutil::write_atomic;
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
    /// Anomaly detector.
    #[arg(long, value_enum)]
    pub detector: Option<Detector>,
    /// Learner.
    #[arg(long, value_enum)]
    pub learner: Option<Learner>,
    /// ADKRA configuration (JSON: observed, learning_rate, resolution, margin, relationships...).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Write the refined files as DIR/<domain file name> and DIR/<problem file name>.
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
    let mut loaded = Loaded::default();
    let (domain_file, domain) = loaded.domain(&args.domain)?;
    let (problem_file, problem) = loaded.problem(&args.problem)?;
    if loaded.has_errors() {
        loaded.report();
        return Err(message("the domain or problem has errors; nothing refined"));
    }
    loaded.report();
    let config = config(args)?;
    let store = open_existing(&args.experience)?;
    let executions = store
        .executions(&ExecutionFilter::default())
        .map_err(|err| message(err.to_string()))?;
    check_training_data(&args.experience, &executions, &domain)?;
    let mut engine =
        Adkra::new(domain, problem, config, Some(store)).map_err(|err| message(err.to_string()))?;
    let mut events = Vec::new();
    for execution in &executions {
        let found = engine.observe(execution).map_err(|err| {
            message(format!(
                "execution {}: {err}",
                execution
                    .id
                    .map_or_else(|| "?".to_owned(), |it| it.to_string())
            ))
        })?;
        events.extend(found);
    }
    let domain_text = &loaded.sources.get(domain_file).expect("loaded").text;
    let problem_text = &loaded.sources.get(problem_file).expect("loaded").text;
    let refined = engine
        .refined_texts(domain_text, problem_text)
        .map_err(|err| message(err.to_string()))?;
    let (domain_out, problem_out) = output_paths(args)?;
    write_atomic(&problem_out, refined.problem.as_bytes())
        .map_err(|err| CliError::io(&problem_out, err))?;
    write_atomic(&domain_out, refined.domain.as_bytes())
        .map_err(|err| CliError::io(&domain_out, err))?;
    let changes = engine.changes();
    if args.json {
        let json = serde_json::json!({
            "events": events,
            "changes": changes.iter().map(change_json).collect::<Vec<_>>(),
            "kb_version": engine.kb_version().map(|it| it.0),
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

fn message(text: impl Into<String>) -> CliError {
    CliError::Message {
        message: text.into(),
        code: exit::INPUT,
    }
}

fn config(args: &Args) -> Result<Config, CliError> {
    let mut config = match &args.config {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|err| CliError::io(path, err))?;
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
        };
    }
    Ok(config)
}

/// Opens a store that must exist (refining from nothing is a mistake).
pub fn open_existing(path: &Path) -> Result<ExperienceStore, CliError> {
    if !path.exists() {
        return Err(message(format!(
            "{}: no experience store there; create one with `pddl-refine experience import {} FILE.jsonl`",
            path.display(),
            path.display()
        )));
    }
    ExperienceStore::open(path).map_err(|err| message(err.to_string()))
}

/// An action that failed but never succeeded cannot be refined; say so up
/// front. Actions the domain lacks are left to the engine's clearer error.
fn check_training_data(
    path: &Path,
    executions: &[Execution],
    domain: &pddl_parse::Domain,
) -> Result<(), CliError> {
    if executions.is_empty() {
        return Err(message(format!(
            "{}: the experience store holds no executions",
            path.display()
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
                path.display()
            )));
        }
    }
    Ok(())
}

fn output_paths(args: &Args) -> Result<(PathBuf, PathBuf), CliError> {
    if args.in_place {
        return Ok((args.domain.clone(), args.problem.clone()));
    }
    let target = |input: &Path| -> Result<PathBuf, CliError> {
        let name = input
            .file_name()
            .ok_or_else(|| message(format!("{}: not a file name", input.display())))?;
        let res = match &args.out_dir {
            Some(dir) => {
                std::fs::create_dir_all(dir).map_err(|err| CliError::io(dir, err))?;
                dir.join(name)
            }
            None => {
                let stem = input.file_stem().unwrap_or(name).to_string_lossy();
                input.with_file_name(format!("{stem}.refined.pddl"))
            }
        };
        if same_file(&res, input) {
            return Err(message(format!(
                "{} would overwrite the input; use --in-place to do that",
                res.display()
            )));
        }
        Ok(res)
    };
    let domain = target(&args.domain)?;
    let problem = target(&args.problem)?;
    if same_file(&domain, &problem) {
        return Err(message(format!(
            "the domain and the problem would both be written to {}",
            domain.display()
        )));
    }
    Ok((domain, problem))
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}

fn change_json(change: &adkra::apply::Change) -> serde_json::Value {
    match change {
        adkra::apply::Change::Bound(bound) => serde_json::json!({
            "kind": "bound",
            "bound": bound.target.to_string(),
            "old": bound.old,
            "new": bound.new,
        }),
        adkra::apply::Change::Precondition(new) => serde_json::json!({
            "kind": "precondition",
            "action": new.action,
            "precondition": new.text(),
        }),
    }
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
                let list: Vec<String> = anomalies
                    .iter()
                    .map(|it| match &it.partner {
                        Some((partner, value)) => format!(
                            "{} = {} with {partner} = {value} (collective)",
                            it.attribute, it.value
                        ),
                        None => format!("{} = {}", it.attribute, it.value),
                    })
                    .collect();
                let found = if list.is_empty() {
                    "no anomaly".to_owned()
                } else {
                    format!("anomalous {}", list.join(", "))
                };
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
                let _ = writeln!(
                    res,
                    "  reverted to the last confirmed knowledge{}",
                    kb_version
                        .map(|it| format!(" (KB version {it})"))
                        .unwrap_or_default()
                );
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
