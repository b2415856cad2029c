//! Running a kitchen scenario the way the paper's experiment does.

use experiment::adkra_learner::AdkraLearner;
use experiment::{
    run_kitchen, ExperimentError, KitchenConfig, KitchenScenario, Learner, Pass, ScenarioResult,
};
use pddl_parse::{Domain, Problem};

/// One kitchen scenario with the collective detector (the paper's setup
/// for the pair faults), counting episodes through `on_episode`.
pub fn run_kitchen_collective(
    scenario: KitchenScenario,
    config: &KitchenConfig,
    on_episode: &mut dyn FnMut(Pass, usize),
) -> ScenarioResult {
    run_kitchen_learner(scenario, config, adkra::LearnerKind::default(), on_episode)
}

/// [`run_kitchen_collective`] with `learner`.
pub fn run_kitchen_learner(
    scenario: KitchenScenario,
    config: &KitchenConfig,
    learner: adkra::LearnerKind,
    on_episode: &mut dyn FnMut(Pass, usize),
) -> ScenarioResult {
    let mut make_learner =
        |domain: &Domain, problem: &Problem| -> Result<Box<dyn Learner>, ExperimentError> {
            let config = adkra::Config {
                detector: adkra::DetectorKind::Collective,
                learner,
                ..adkra::Config::default()
            };
            Ok(Box::new(AdkraLearner::new(
                domain.clone(),
                problem.clone(),
                config,
                None,
            )?))
        };
    run_kitchen(scenario, config, &mut make_learner, None, on_episode).unwrap()
}
