//! `pddl-refine refine DOMAIN PROBLEM --experience EXP.db`: ADKRA over the
//! stored experience, in stored order; prints what it found and writes the
//! refined files.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use adkra::store::ExperienceStore;
use adkra::Config;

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
    let outputs = output_paths(args)?;
    let mut notice = |line: String| eprintln!("{line}");
    // Before the inputs are read: with `--in-place` they are what an
    // interrupted run was writing.
    let mut store = driver::refine::open_store(&args.experience, Some(&outputs), &mut notice)
        .map_err(failure)?;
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
    let request = driver::refine::Request {
        store_path: &args.experience,
        domain,
        problem,
        domain_text: &loaded.sources.get(domain_file).expect("loaded").text,
        problem_text: &loaded.sources.get(problem_file).expect("loaded").text,
        config,
        outputs: Some(&outputs),
    };
    let refined = driver::refine::run(&mut store, request, &mut notice).map_err(failure)?;
    if args.json {
        print_stdout(&format!(
            "{}\n",
            serde_json::to_string_pretty(&refined.json(Some(&outputs))).unwrap_or_default()
        ))?;
    } else {
        print_stdout(&refined.text_report(Some(&outputs)))?;
    }
    Ok(ExitCode::SUCCESS)
}

fn failure(failure: driver::refine::Failure) -> CliError {
    match failure {
        driver::refine::Failure::Usage(text) => CliError::usage(text),
        driver::refine::Failure::Input(text) => message(text),
    }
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
    ExperienceStore::open(path).map_err(|err| message(err.to_string()))
}

/// Refuses a store path with no file there, saying how to make one.
pub fn require_store(path: &Path) -> Result<(), CliError> {
    driver::refine::require_store(path).map_err(failure)
}

fn output_paths(args: &Args) -> Result<driver::refine::Outputs, CliError> {
    let destination = match (&args.out_dir, args.in_place) {
        (_, true) => driver::refine::Destination::InPlace,
        (Some(dir), false) => driver::refine::Destination::OutDir(dir),
        (None, false) => driver::refine::Destination::Beside,
    };
    driver::refine::output_paths(
        &args.domain,
        &args.problem,
        destination,
        &args.experience,
        args.config.as_deref(),
    )
    .map_err(failure)
}
