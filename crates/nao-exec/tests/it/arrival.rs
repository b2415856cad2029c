//! The simulated NAO looking at the cup as its walks end, and the loop
//! walking again when that reading forbids the grip.

use nao_exec::backend::{KitchenWorld, NaoBackend};
use nao_exec::exec::{
    ActionDispatch, Backend, Executor, ExecutorConfig, KeyValue, StaticKnowledge, TaskOutcome,
};
use nao_exec::sim::scene::SceneConfig;
use nao_exec::sim::sensors::SensorConfig;
use nao_exec::sim::NaoSim;

use crate::support::kitchen;

fn robot(knowledge: &StaticKnowledge, sensors: SensorConfig) -> NaoBackend<NaoSim> {
    let world = KitchenWorld::from_problem(&knowledge.domain, &knowledge.problem).unwrap();
    NaoBackend::new(NaoSim::new(SceneConfig::calibrated(), sensors), world)
}

fn goto_wp4() -> ActionDispatch {
    let parameter = |key: &str, value: &str| KeyValue {
        key: key.into(),
        value: value.into(),
    };
    ActionDispatch {
        action_id: 0,
        plan_id: 0,
        name: "goto".into(),
        parameters: vec![
            parameter("r", "nao"),
            parameter("from", "wp0"),
            parameter("to", "wp4"),
        ],
    }
}

#[test]
fn a_walk_reports_what_the_robot_reads_on_arrival_only_when_asked() {
    let knowledge = kitchen(23.0);
    let mut silent = robot(&knowledge, SensorConfig::exact(1));
    assert!(silent.dispatch(&goto_wp4()).unwrap().observed.is_empty());
    let mut looking = robot(&knowledge, SensorConfig::exact(1)).sensing_on_arrival();
    let feedback = looking.dispatch(&goto_wp4()).unwrap();
    let observed: Vec<(String, f64)> = feedback
        .observed
        .iter()
        .map(|(key, value)| (key.to_string(), *value))
        .collect();
    assert_eq!(observed.len(), 2, "{observed:?}");
    assert_eq!(observed[0].0, "(dist_to wp4 wp1)");
    assert!((observed[0].1 - 20.0).abs() < 1e-6, "{observed:?}");
    assert_eq!(observed[1].0, "(hwangle nao)");
}

#[test]
fn with_noise_every_repeated_walk_was_read_where_the_knowledge_forbids_the_grip() {
    // maxdis 20.6 against a waypoint at 20 cm and 0.8 cm of placement
    // error: about a fifth of the walks end too far.
    let maxdis = 20.6;
    let mut reapproached = 0;
    for seed in 0..40 {
        let mut knowledge = kitchen(maxdis);
        let mut backend = robot(&knowledge, SensorConfig::noisy(seed)).sensing_on_arrival();
        let config = ExecutorConfig {
            max_replans: 0,
            max_reapproaches: 2,
            ..ExecutorConfig::default()
        };
        let report = Executor::new(&mut backend, None, config)
            .run_task(&mut knowledge)
            .unwrap();
        assert_ne!(report.outcome, TaskOutcome::Unsolvable);
        let names: Vec<&str> = report
            .records
            .iter()
            .map(|it| it.dispatch.name.as_str())
            .collect();
        assert_eq!(names.last(), Some(&"grip"), "seed {seed}: {names:?}");
        let walks = &report.records[..report.records.len() - 1];
        assert_eq!(walks.len(), 1 + report.reapproaches, "seed {seed}");
        assert!(report.reapproaches <= 2);
        for (idx, walk) in walks.iter().enumerate() {
            let read = walk.feedback.observed.values().next().copied().unwrap();
            if idx + 1 < walks.len() {
                assert!(
                    read >= maxdis,
                    "seed {seed}: walk {idx} read {read}, inside maxdis, yet walked again"
                );
            } else if report.reapproaches < 2 {
                assert!(
                    read < maxdis,
                    "seed {seed}: grip from {read} not re-approached"
                );
            }
        }
        reapproached += report.reapproaches;
    }
    assert!(
        reapproached > 0,
        "no walk of 40 ended too far: the test tests nothing"
    );
}
