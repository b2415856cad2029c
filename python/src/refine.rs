//! `refine(...)`: the binary's `refine --json` over a store, in process,
//! as a dry run: the engine works inside a batch on its own connection
//! that is never committed, so the store keeps no KB version for files
//! nobody wrote; the refined texts come back to the caller.

use std::collections::BTreeSet;

use adkra::experience::{Execution, Outcome};
use adkra::store::{ExecutionFilter, ExperienceStore};
use adkra::{Adkra, AdkraError, Config};
use serde_json::{json, Value};

use crate::source::{input_error, Inputs};

pub struct Options {
    pub detector: Option<String>,
    pub learner: Option<String>,
    /// The configuration JSON `refine --config` reads.
    pub config: Option<String>,
}

/// `Ok` is the report; `Err` a reason the refinement could not run.
pub fn run(
    domain: (&str, Vec<u8>),
    problem: (&str, Vec<u8>),
    store_path: &std::path::Path,
    options: &Options,
) -> Result<Value, String> {
    let mut inputs = Inputs::default();
    let (domain_file, domain) = inputs.domain(domain.0, domain.1);
    let (problem_file, problem) = inputs.problem(problem.0, problem.1);
    inputs.check(&domain, &[&problem]);
    if inputs.has_errors() {
        return Ok(input_error(&inputs, "nothing refined"));
    }
    let config = config(options)?;
    let mut store = ExperienceStore::open(store_path).map_err(|err| err.to_string())?;
    // Dropped uncommitted at the end: nothing of the run stays.
    store.begin_batch().map_err(|err| err.to_string())?;
    let stored = store
        .executions(&ExecutionFilter::default())
        .map_err(|err| err.to_string())?;
    let n_stored = stored.len();
    let mut skipped = Vec::new();
    let mut executions = Vec::new();
    for execution in stored {
        match misfit(&execution, &domain) {
            Some(reason) => skipped.push((execution.id, reason)),
            None => executions.push(execution),
        }
    }
    let place = store_path.display();
    if executions.is_empty() {
        return Err(if n_stored > 0 {
            format!("{place}: none of the {n_stored} stored executions fits the domain")
        } else {
            format!("{place}: the experience store holds no executions")
        });
    }
    check_training_data(&executions).map_err(|reason| format!("{place}: {reason}"))?;
    let snapshot = store.snapshot().map_err(|err| err.to_string())?;
    let (mut engine, start) =
        Adkra::over_store(domain, problem, config, snapshot).map_err(|err| err.to_string())?;
    store.commit(&start).map_err(|err| err.to_string())?;
    let mut events = Vec::new();
    for execution in &executions {
        match engine.observe(execution) {
            Ok(step) => {
                store.commit(&step.ops).map_err(|err| err.to_string())?;
                events.extend(step.events);
            }
            Err(
                err @ (AdkraError::UnknownAction { .. }
                | AdkraError::Arity { .. }
                | AdkraError::ObservedFluent { .. }),
            ) => skipped.push((execution.id, err.to_string())),
            Err(err) => {
                let id = execution.id.map_or("?".to_owned(), |it| it.to_string());
                return Err(format!("execution {id}: {err}"));
            }
        }
    }
    let text = |file| {
        inputs
            .sources
            .get(file)
            .map_or("", |it: &pddl_parse::SourceFile| it.text.as_str())
    };
    let refined = engine
        .refined_texts(text(domain_file), text(problem_file))
        .map_err(|err| err.to_string())?;
    Ok(json!({
        "status": "refined",
        "events": events,
        "changes": engine.changes_json(),
        "kb_version": engine.kb_version().map(|it| it.0),
        "skipped": skipped.iter().map(|(id, reason)| json!({
            "execution": id.map(|it| it.0),
            "reason": reason,
        })).collect::<Vec<_>>(),
        "domain": refined.domain,
        "problem": refined.problem,
        "diagnostics": inputs.diagnostics_json(),
    }))
}

/// Why an execution is not of this domain (the binary's
/// `experience::misfit`).
fn misfit(execution: &Execution, domain: &pddl_parse::Domain) -> Option<String> {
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

/// An action that failed but never succeeded cannot be refined: its
/// training data is empty.
fn check_training_data(executions: &[Execution]) -> Result<(), String> {
    let failed: BTreeSet<&str> = executions
        .iter()
        .filter(|it| it.outcome == Outcome::Failed)
        .map(|it| it.action.as_str())
        .collect();
    for action in failed {
        let has_success = executions
            .iter()
            .any(|it| it.action == action && it.outcome == Outcome::Succeeded);
        if !has_success {
            return Err(format!(
                "`{action}` failed but never succeeded: the training data of `{action}` is empty, so there is nothing to compare its failures with"
            ));
        }
    }
    Ok(())
}

fn config(options: &Options) -> Result<Config, String> {
    let mut config = match &options.config {
        Some(text) => Config::from_json(text).map_err(|err| format!("config: {err}"))?,
        None => Config::default(),
    };
    if let Some(detector) = &options.detector {
        config.detector = match detector.as_str() {
            "paper" => adkra::DetectorKind::Paper,
            "density" => adkra::DetectorKind::Density,
            "collective" => adkra::DetectorKind::Collective,
            other => {
                return Err(format!(
                    "unknown detector '{other}', expected paper, density or collective"
                ))
            }
        };
    }
    if let Some(learner) = &options.learner {
        config.learner = match learner.as_str() {
            "paper" => adkra::LearnerKind::Paper,
            "safe" => adkra::LearnerKind::Safe,
            "version-space" => adkra::LearnerKind::VersionSpace,
            "estimate" => adkra::LearnerKind::Estimate,
            other => {
                return Err(format!(
                    "unknown learner '{other}', expected paper, safe, version-space or estimate"
                ))
            }
        };
    }
    Ok(config)
}
