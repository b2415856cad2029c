//! Loading the kitchen corpus.

use std::path::PathBuf;

use pddl_parse::{parse_domain, parse_problem, Domain, FileId, Problem};

pub fn kitchen_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../corpus/nao-kitchen")
}

pub fn domain_at(path: &str) -> Domain {
    let text = std::fs::read_to_string(kitchen_dir().join(path)).unwrap();
    let parse = parse_domain(&text, FileId(0));
    assert!(!parse.has_errors(), "{path}: {:?}", parse.diagnostics);
    parse.tree
}

pub fn problem_at(path: &str) -> Problem {
    let text = std::fs::read_to_string(kitchen_dir().join(path)).unwrap();
    let parse = parse_problem(&text, FileId(1));
    assert!(!parse.has_errors(), "{path}: {:?}", parse.diagnostics);
    parse.tree
}

/// Sets the value of an `:init` fluent such as `(maxdis grp)`.
pub fn set_init(problem: &mut Problem, function: &str, args: &[&str], value: f64) {
    use pddl_parse::ast::InitKind;
    for element in &mut problem.init {
        if let InitKind::Assign(term, expr) = &mut element.kind {
            let same_args = term.args.len() == args.len()
                && term
                    .args
                    .iter()
                    .zip(args)
                    .all(|(arg, want)| arg.name().is(want));
            if term.function.is(function) && same_args {
                *expr = pddl_parse::edit::number(value);
                return;
            }
        }
    }
    panic!("no init value for ({function} {args:?})");
}

/// One kitchen scenario with the collective detector (the paper's setup
/// for the pair faults), counting episodes through `on_episode`.
pub fn run_kitchen_collective(
    scenario: nao_exec::experiment::KitchenScenario,
    config: &nao_exec::experiment::KitchenConfig,
    on_episode: &mut dyn FnMut(nao_exec::experiment::Pass, usize),
) -> nao_exec::experiment::ScenarioResult {
    use nao_exec::experiment::{adkra_learner::AdkraLearner, ExperimentError, Learner};
    let mut make_learner =
        |domain: &Domain, problem: &Problem| -> Result<Box<dyn Learner>, ExperimentError> {
            let config = adkra::Config {
                detector: adkra::DetectorKind::Collective,
                ..adkra::Config::default()
            };
            Ok(Box::new(AdkraLearner::new(
                domain.clone(),
                problem.clone(),
                config,
                None,
            )?))
        };
    nao_exec::experiment::run_kitchen(scenario, config, &mut make_learner, None, on_episode)
        .unwrap()
}
