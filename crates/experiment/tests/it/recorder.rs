//! The experience store as the executor's recorder: every dispatched
//! action is a row, and a store that refuses a row stops the loop with the
//! store's own message.

use adkra::store::{ExecutionFilter, ExperienceStore};
use experiment::{KitchenConfig, KitchenScenario, KitchenSetup, Pass, StoreRecorder};
use nao_exec::exec::{ExecError, Executor, ExecutorConfig, StaticKnowledge};
use planner::trace::{Execution, Outcome};

fn distance_episode() -> (KitchenSetup, KitchenConfig) {
    let config = KitchenConfig {
        episodes: 1,
        ..KitchenConfig::default()
    };
    let setup = KitchenSetup::new(KitchenScenario::Distance, &config).unwrap();
    (setup, config)
}

#[test]
fn every_dispatched_action_is_a_row_of_the_store() {
    let (setup, config) = distance_episode();
    let mut robot = setup.simulated_robot(&config, Pass::Without, 0).unwrap();
    let mut knowledge = StaticKnowledge {
        domain: setup.domain.clone(),
        problem: setup.problems[0].clone(),
    };
    let mut store = ExperienceStore::open_in_memory().unwrap();
    let mut recorder = StoreRecorder::new(&mut store);
    let report = Executor::new(&mut robot, Some(&mut recorder), ExecutorConfig::default())
        .run_task(&mut knowledge)
        .unwrap();
    assert!(!report.records.is_empty());
    let stored = store.executions(&ExecutionFilter::default()).unwrap();
    let executed: Vec<_> = report.records.iter().map(|it| &it.execution).collect();
    assert_eq!(stored.iter().collect::<Vec<_>>(), executed);
}

#[test]
fn a_store_that_refuses_a_row_stops_the_loop_with_its_message() {
    let (setup, config) = distance_episode();
    let path = std::env::temp_dir().join(format!("experiment-recorder-{}.db", std::process::id()));
    drop(ExperienceStore::open(&path).unwrap());
    let mut store = ExperienceStore::open_read_only(&path).unwrap();
    let mut robot = setup.simulated_robot(&config, Pass::Without, 0).unwrap();
    let mut knowledge = StaticKnowledge {
        domain: setup.domain.clone(),
        problem: setup.problems[0].clone(),
    };
    let row = Execution {
        id: None,
        action: "goto".into(),
        args: Vec::new(),
        outcome: Outcome::Succeeded,
        observed: Default::default(),
        time: None,
        kb_version: None,
        probe: false,
    };
    let refused = store.insert_execution(&row).unwrap_err();
    let mut recorder = StoreRecorder::new(&mut store);
    let error = Executor::new(&mut robot, Some(&mut recorder), ExecutorConfig::default())
        .run_task(&mut knowledge)
        .unwrap_err();
    std::fs::remove_file(&path).ok();
    assert!(matches!(error, ExecError::Store(_)), "{error}");
    assert_eq!(error.to_string(), format!("experience store: {refused}"));
}
