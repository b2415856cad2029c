//! `refine(...)`: the binary's `refine` in process, through the same
//! `driver::refine`: the KB versions, refinements and relationships the
//! engine makes are stored together with the two refined files it writes,
//! so Algorithm 4's temporary and confirmed rules go on from one call to
//! the next as they do between runs of the binary. A dry run works in a
//! batch it never commits and writes nothing.

use std::path::{Path, PathBuf};

use adkra::Config;
use driver::refine::{Destination, Failure};
use serde_json::{json, Value};

use crate::source::{input_error, Inputs};

pub struct Options {
    pub detector: Option<String>,
    pub learner: Option<String>,
    /// The configuration JSON `refine --config` reads.
    pub config: Option<String>,
    /// Where the refined files go; `None` is a dry run.
    pub destination: Option<Target>,
}

/// The binary's `--in-place`, `--out-dir DIR` or neither.
pub enum Target {
    Beside,
    OutDir(PathBuf),
    InPlace,
}

/// A domain or problem: its name (a path when `bytes` is `None`, which
/// reads the file only once the store has finished an interrupted run).
pub type Input = (String, Option<Vec<u8>>);

/// The answer: `refine --json`'s object with `status`, the refined texts,
/// the notices the binary prints on stderr and the diagnostics; or
/// `{"status":"error","kind":"usage"|"input","reason":...}`.
pub fn run(domain: Input, problem: Input, store_path: &Path, options: &Options) -> Value {
    match refine(domain, problem, store_path, options) {
        Ok(answer) => answer,
        Err(Failure::Usage(reason)) => {
            json!({"status": "error", "kind": "usage", "reason": reason})
        }
        Err(Failure::Input(reason)) => {
            json!({"status": "error", "kind": "input", "reason": reason})
        }
    }
}

fn refine(
    domain: Input,
    problem: Input,
    store_path: &Path,
    options: &Options,
) -> Result<Value, Failure> {
    let config = config(options).map_err(Failure::Input)?;
    let outputs = match &options.destination {
        Some(target) => {
            let destination = match target {
                Target::Beside => Destination::Beside,
                Target::OutDir(dir) => Destination::OutDir(dir),
                Target::InPlace => Destination::InPlace,
            };
            Some(driver::refine::output_paths(
                Path::new(&domain.0),
                Path::new(&problem.0),
                destination,
                store_path,
                None,
            )?)
        }
        None => None,
    };
    let mut notices = Vec::new();
    let mut notice = |line: String| notices.push(line);
    let mut store = driver::refine::open_store(store_path, outputs.as_ref(), &mut notice)?;
    let mut inputs = Inputs::default();
    let (domain_file, domain) = inputs.domain(&domain.0, read(domain.1, &domain.0)?);
    let (problem_file, problem) = inputs.problem(&problem.0, read(problem.1, &problem.0)?);
    inputs.check(&domain, &[&problem]);
    if inputs.has_errors() {
        return Ok(input_error(&inputs, "nothing refined"));
    }
    let text = |file| {
        inputs
            .sources
            .get(file)
            .map_or("", |it: &pddl_parse::SourceFile| it.text.as_str())
    };
    let request = driver::refine::Request {
        store_path,
        domain,
        problem,
        domain_text: text(domain_file),
        problem_text: text(problem_file),
        config,
        outputs: outputs.as_ref(),
    };
    let refined = driver::refine::run(&mut store, request, &mut notice)?;
    let mut answer = refined.json(outputs.as_ref());
    if let Some(object) = answer.as_object_mut() {
        object.insert("status".to_owned(), json!("refined"));
        object.insert(
            "refined".to_owned(),
            json!({"domain": refined.texts.domain, "problem": refined.texts.problem}),
        );
        object.insert(
            "report".to_owned(),
            json!(refined.text_report(outputs.as_ref())),
        );
        object.insert("warnings".to_owned(), json!(notices));
        object.insert("diagnostics".to_owned(), inputs.diagnostics_json());
    }
    Ok(answer)
}

/// The bytes given, or the file's (what the binary reads).
fn read(bytes: Option<Vec<u8>>, path: &str) -> Result<Vec<u8>, Failure> {
    match bytes {
        Some(bytes) => Ok(bytes),
        None => std::fs::read(path).map_err(|err| Failure::Input(format!("{path}: {err}"))),
    }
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
