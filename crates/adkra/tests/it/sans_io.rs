//! The engine decides and the caller writes: a step's store operations are
//! committed whole or not at all, the ids the engine hands out are the ones
//! the store keeps, and an engine whose picture of the store is stale
//! cannot write over another's history.

use adkra::engine::Event;
use adkra::experience::KbVersionId;
use adkra::store::{ExperienceStore, RefinementId, RefinementStatus, StoreError, StoreOp};
use adkra::{Adkra, Config, DetectorKind};

use crate::{parse, run, workspace};

fn corpus(path: &str) -> String {
    std::fs::read_to_string(workspace().join("corpus/nao-kitchen").join(path)).unwrap()
}

fn data(name: &str) -> String {
    std::fs::read_to_string(workspace().join("crates/adkra/tests/data").join(name)).unwrap()
}

fn kitchen(fault: &str) -> (pddl_parse::Domain, pddl_parse::Problem) {
    parse(
        &corpus("domain.pddl"),
        &corpus(&format!("faults/{fault}.pddl")),
    )
}

#[test]
fn the_ids_in_events_are_the_stored_ones() {
    for fault in ["distance", "angle", "collective", "group"] {
        let config = Config {
            detector: DetectorKind::Collective,
            ..Config::default()
        };
        let run = run(
            &corpus("domain.pddl"),
            &corpus(&format!("faults/{fault}.pddl")),
            &data(&format!("{fault}.jsonl")),
            config,
        );
        let stored = run.store.refinements().unwrap();
        assert!(!stored.is_empty(), "{fault}: nothing refined");
        // The store holds each refinement a report names, with its bound; a
        // decision about it is stored too. (A learned line's coefficients
        // are decided together under the report of one of them, so the
        // others' last reports stay temporary.)
        let mut last = std::collections::BTreeMap::new();
        for report in run.engine.reports() {
            if let Some(id) = report.refinement {
                last.insert(id, report);
            }
        }
        assert_eq!(last.len(), stored.len(), "{fault}");
        for refinement in &stored {
            let report = last[&refinement.id.0];
            assert_eq!(refinement.spec.bound, report.bound, "{fault}");
            if report.status != RefinementStatus::Temporary {
                assert_eq!(refinement.status, report.status, "{fault}");
            }
        }
        for event in &run.events {
            if let Event::Reverted {
                kb_version: Some(id),
            } = event
            {
                run.store.kb_version(KbVersionId(*id)).unwrap();
            }
        }
    }
}

#[test]
fn observing_writes_nothing_until_the_caller_commits() {
    let mut store = ExperienceStore::open_in_memory().unwrap();
    store
        .import_jsonl(data("distance.jsonl").as_bytes())
        .unwrap();
    let executions = store.executions(&Default::default()).unwrap();
    let (domain, problem) = kitchen("distance");
    let (mut engine, start) = Adkra::over_store(
        domain,
        problem,
        Config::default(),
        store.snapshot().unwrap(),
    )
    .unwrap();
    assert!(store.kb_versions().unwrap().is_empty());
    store.commit(&start).unwrap();
    assert_eq!(store.kb_versions().unwrap().len(), 1);
    let mut refining = None;
    for execution in &executions {
        let step = engine.observe(execution).unwrap();
        if step
            .events
            .iter()
            .any(|it| matches!(it, Event::Refinement(_)))
        {
            refining = Some(step);
            break;
        }
        store.commit(&step.ops).unwrap();
    }
    let step = refining.expect("the distance fault is refined");
    assert!(store.refinements().unwrap().is_empty());
    store.commit(&step.ops).unwrap();
    assert_eq!(store.refinements().unwrap().len(), 1);
}

#[test]
fn a_stale_engine_cannot_commit() {
    let mut store = ExperienceStore::open_in_memory().unwrap();
    let snapshot = store.snapshot().unwrap();
    let (domain, problem) = kitchen("distance");
    let (_first, first_start) = Adkra::over_store(
        domain.clone(),
        problem.clone(),
        Config::default(),
        snapshot.clone(),
    )
    .unwrap();
    let (_second, second_start) =
        Adkra::over_store(domain, problem, Config::default(), snapshot).unwrap();
    store.commit(&first_start).unwrap();
    let err = store.commit(&second_start).unwrap_err();
    assert!(
        matches!(err, StoreError::ConcurrentWrite { id: 1, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("another process wrote"), "{err}");
    assert_eq!(store.kb_versions().unwrap().len(), 1);
}

#[test]
fn a_step_is_stored_whole_or_not_at_all() {
    let mut store = ExperienceStore::open_in_memory().unwrap();
    let ops = [
        StoreOp::CreateKbVersion {
            id: KbVersionId(1),
            parent: None,
            bounds: [("(maxdis grp)".to_owned(), 25.0)].into(),
            note: "input".into(),
        },
        StoreOp::SetRefinementStatus {
            id: RefinementId(7),
            status: RefinementStatus::Confirmed,
        },
    ];
    let err = store.commit(&ops).unwrap_err();
    assert!(matches!(
        err,
        StoreError::UnknownRefinement(RefinementId(7))
    ));
    assert!(store.kb_versions().unwrap().is_empty());
    store.commit(&ops[..1]).unwrap();
    assert_eq!(store.kb_versions().unwrap()[0].bounds["(maxdis grp)"], 25.0);
}
