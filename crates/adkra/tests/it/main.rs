//! Integration tests of the ADKRA pipeline: experience in, refined PDDL out.

mod benchmarks;
mod comparisons;
mod errors;
mod faults;
mod properties;
mod sans_io;

use std::path::PathBuf;

use adkra::store::{ExecutionFilter, ExperienceStore};
use adkra::{Adkra, Config, Event};
use pddl_parse::FileId;

/// The workspace root.
pub fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Parses a domain and a problem, checking they have no errors.
pub fn parse(domain_text: &str, problem_text: &str) -> (pddl_parse::Domain, pddl_parse::Problem) {
    let domain = pddl_parse::parse_domain(domain_text, FileId(0));
    assert!(
        domain.diagnostics.iter().all(|it| !it.is_error()),
        "{:?}",
        domain.diagnostics
    );
    let problem = pddl_parse::parse_problem(problem_text, FileId(1));
    assert!(
        problem.diagnostics.iter().all(|it| !it.is_error()),
        "{:?}",
        problem.diagnostics
    );
    (domain.tree, problem.tree)
}

/// One kitchen grip as a JSON Lines execution: distance (cm), angle
/// (deg), outcome (`succeeded`, `failed`).
pub fn grip_line(distance: f64, angle: f64, outcome: &str) -> String {
    format!(
        r#"{{"action": "grip", "args": ["nao", "redcup", "wp2", "wp1", "grp"], "outcome": "{outcome}", "observed": {{"(dist_to wp2 wp1)": {distance}, "(hwangle nao)": {angle}}}}}"#
    )
}

/// The collective detector and the paper learner with the NAO experiment's
/// noise margins (`experiment::kitchen`'s `nao_noise_margins`): 2 cm on the distance,
/// 0.2 deg on the angle.
pub fn noisy_kitchen_config() -> adkra::Config {
    let mut config = adkra::Config {
        detector: adkra::DetectorKind::Collective,
        learner: adkra::LearnerKind::Paper,
        ..adkra::Config::default()
    };
    config.margin.insert("dist_to".into(), 2.0);
    config.margin.insert("hwangle".into(), 0.2);
    config
}

/// What a run produced.
pub struct Run {
    pub engine: Adkra,
    /// The store the run committed to.
    pub store: ExperienceStore,
    pub events: Vec<Event>,
    pub domain: String,
    pub problem: String,
}

/// Imports `jsonl` into an in-memory store and runs ADKRA over it in order.
pub fn run(domain_text: &str, problem_text: &str, jsonl: &str, config: Config) -> Run {
    let (domain, problem) = parse(domain_text, problem_text);
    let mut store = ExperienceStore::open_in_memory().unwrap();
    store.import_jsonl(jsonl.as_bytes()).unwrap();
    let executions = store.executions(&ExecutionFilter::default()).unwrap();
    let (mut engine, start) =
        Adkra::over_store(domain, problem, config, store.snapshot().unwrap()).unwrap();
    store.commit(&start).unwrap();
    let mut events = Vec::new();
    for execution in &executions {
        let step = engine.observe(execution).unwrap();
        store.commit(&step.ops).unwrap();
        events.extend(step.events);
    }
    let texts = engine.refined_texts(domain_text, problem_text).unwrap();
    store.check_integrity().unwrap();
    Run {
        engine,
        store,
        events,
        domain: texts.domain,
        problem: texts.problem,
    }
}

/// A line per refinement report: bound, old -> new, status.
pub fn report_lines(engine: &Adkra) -> String {
    engine
        .reports()
        .iter()
        .map(|it| {
            format!(
                "execution {}: {} = {} -> {} {} -> {} [{}]\n",
                it.execution.unwrap_or_default(),
                it.attribute,
                it.value,
                it.bound,
                it.old_value
                    .map_or_else(|| "(new)".to_owned(), |it| it.to_string()),
                it.new_value,
                it.status
            )
        })
        .collect()
}
