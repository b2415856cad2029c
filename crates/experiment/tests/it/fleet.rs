//! A fleet sharing one store learns as one robot would: its engines are
//! replicas over the store's executions, so each fault is paid for once.

use std::path::PathBuf;

use adkra::store::{ExecutionFilter, ExperienceStore};
use experiment::adkra_learner::AdkraLearner;
use experiment::fleet::{failures_per_robot, run_kitchen_alone, run_kitchen_fleet};
use experiment::{run_kitchen, ExperimentError, KitchenConfig, KitchenScenario, Learner};
use pddl_parse::{Domain, Problem};

/// A fresh directory for a test's stores, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(label: &str) -> TempDir {
        let path =
            std::env::temp_dir().join(format!("experiment-fleet-{label}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&path);
        std::fs::create_dir_all(&path).unwrap();
        TempDir(path)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn adkra_config() -> adkra::Config {
    adkra::Config {
        detector: adkra::DetectorKind::Collective,
        ..adkra::Config::default()
    }
}

/// One robot over its own store at `path`: the run a fleet is beside.
fn single_run(
    scenario: KitchenScenario,
    config: &KitchenConfig,
    path: &std::path::Path,
) -> experiment::ScenarioResult {
    let mut recorder = ExperienceStore::open(path).unwrap();
    let mut engine_store = Some(ExperienceStore::open(path).unwrap());
    let mut make_learner =
        |domain: &Domain, problem: &Problem| -> Result<Box<dyn Learner>, ExperimentError> {
            Ok(Box::new(AdkraLearner::new(
                domain.clone(),
                problem.clone(),
                adkra_config(),
                engine_store.take(),
            )?))
        };
    run_kitchen(
        scenario,
        config,
        &mut make_learner,
        Some(&mut recorder),
        &mut |_, _| {},
    )
    .unwrap()
}

/// What the store holds, as (executions in id order, KB versions, refinements).
fn contents(path: &std::path::Path) -> (Vec<i64>, usize, usize) {
    let store = ExperienceStore::open_read_only(path).unwrap();
    let ids = store
        .executions(&ExecutionFilter::default())
        .unwrap()
        .iter()
        .map(|it| it.id.unwrap().0)
        .collect();
    (
        ids,
        store.kb_versions().unwrap().len(),
        store.refinements().unwrap().len(),
    )
}

fn fleet_learns_as_one_robot(scenario: KitchenScenario, noise: bool) {
    let dir = TempDir::new(&format!("{}-{noise}", scenario.name()));
    let config = KitchenConfig {
        episodes: 16,
        noise,
        ..KitchenConfig::default()
    };
    let single_path = dir.0.join("single.db");
    let fleet_path = dir.0.join("fleet.db");
    let single = single_run(scenario, &config, &single_path);
    let fleet = run_kitchen_fleet(
        scenario,
        &config,
        3,
        &fleet_path,
        &adkra_config(),
        &mut |_, _| {},
    )
    .unwrap();
    // The same tasks meet the same robots' noise, and the fleet's engines
    // replay one history: task by task, the fleet fails where one robot does.
    assert_eq!(fleet.without.failed, single.without.failed);
    assert_eq!(fleet.learning.failed, single.learning.failed);
    assert_eq!(fleet.repeat.failed, single.repeat.failed);
    assert_eq!(fleet.refined_problem, single.refined_problem);
    assert_eq!(
        failures_per_robot(&fleet.learning, 3).iter().sum::<usize>(),
        single.learning.failures
    );
    // Nothing lost, nothing stored twice: the shared store holds what the
    // one robot's holds, each step's KB versions and refinements once.
    let (fleet_ids, fleet_versions, fleet_refinements) = contents(&fleet_path);
    let (single_ids, single_versions, single_refinements) = contents(&single_path);
    assert_eq!(fleet_ids, single_ids);
    assert_eq!(fleet_ids, (1..=fleet_ids.len() as i64).collect::<Vec<_>>());
    assert_eq!(
        (fleet_versions, fleet_refinements),
        (single_versions, single_refinements)
    );
    assert!(
        single_refinements > 0,
        "the scenario must refine for the test to mean anything"
    );
}

#[test]
fn a_noise_free_fleet_learns_as_one_robot() {
    fleet_learns_as_one_robot(KitchenScenario::Distance, false);
}

#[test]
fn a_noisy_fleet_learns_as_one_robot() {
    fleet_learns_as_one_robot(KitchenScenario::Angle, true);
}

#[test]
fn robots_alone_pay_for_the_fault_each() {
    let config = KitchenConfig {
        episodes: 16,
        ..KitchenConfig::default()
    };
    let dir = TempDir::new("alone");
    let fleet = run_kitchen_fleet(
        KitchenScenario::Distance,
        &config,
        4,
        &dir.0.join("fleet.db"),
        &adkra_config(),
        &mut |_, _| {},
    )
    .unwrap();
    let alone = run_kitchen_alone(
        KitchenScenario::Distance,
        &config,
        4,
        &adkra_config(),
        &mut |_, _| {},
    )
    .unwrap();
    assert_eq!(alone.learning.failed.len(), 16);
    assert!(
        alone.learning.failures > fleet.learning.failures,
        "alone {} vs fleet {}",
        alone.learning.failures,
        fleet.learning.failures
    );
    // Every robot alone meets the fault at least once.
    assert!(failures_per_robot(&alone.learning, 4)
        .iter()
        .all(|it| *it > 0));
}

#[test]
fn a_fleet_refuses_a_store_that_holds_anything() {
    let dir = TempDir::new("refuse");
    let path = dir.0.join("used.db");
    let mut store = ExperienceStore::open(&path).unwrap();
    store
        .import_jsonl(
            r#"{"action": "grip", "args": ["nao", "cup", "wp2", "wp1", "grp"], "outcome": "succeeded", "observed": {"(dist_to wp2 wp1)": 18}}"#
                .as_bytes(),
        )
        .unwrap();
    drop(store);
    let error = run_kitchen_fleet(
        KitchenScenario::Distance,
        &KitchenConfig {
            episodes: 2,
            ..KitchenConfig::default()
        },
        2,
        &path,
        &adkra_config(),
        &mut |_, _| {},
    )
    .unwrap_err();
    assert!(
        error
            .to_string()
            .contains("the store already holds 1 executions and 0 KB versions"),
        "{error}"
    );
    assert_eq!(contents(&path), (vec![1], 0, 0));
}
