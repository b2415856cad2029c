//! Batches, deletions on record, pending renames and read-only opening.

use std::collections::BTreeMap;
use std::path::PathBuf;

use crate::experience::{parse_json_line, ExecutionId};

use super::test_server::{fresh_location, fresh_store, on_both_back_ends};
use super::*;

on_both_back_ends!(
    a_batch_dropped_before_its_commit_leaves_nothing,
    a_failed_write_inside_a_batch_undoes_only_itself,
    deleted_executions_stay_on_record_and_their_ids_are_not_reused,
    racing_refinements_never_mix_histories,
);

fn scratch(label: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("adkra-safety-{label}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn grip_line(outcome: &str, distance: f64) -> crate::experience::Execution {
    parse_json_line(&format!(
        r#"{{"action": "grip", "args": ["nao", "cup", "wp2", "wp1", "grp"], "outcome": "{outcome}", "observed": {{"(dist_to wp2 wp1)": {distance}}}}}"#
    ))
    .unwrap()
}

fn one_bound(value: f64) -> BTreeMap<String, f64> {
    BTreeMap::from([("(maxdis grp)".to_owned(), value)])
}

fn spec(old_value: f64, new_value: f64, execution: Option<ExecutionId>) -> RefinementSpec {
    RefinementSpec {
        action: "grip".into(),
        attribute: "(dist_to ?2 ?3)".into(),
        bound: "(maxdis grp)".into(),
        old_value: Some(old_value),
        new_value,
        learned_value: new_value,
        reason: "test".into(),
        execution,
        fit: None,
    }
}

fn a_batch_dropped_before_its_commit_leaves_nothing() {
    let dir = scratch("batch-dropped");
    let path = fresh_location(&dir, "exp.db");
    let mut store = ExperienceStore::open(&path).unwrap();
    store.insert_execution(&grip_line("failed", 26.0)).unwrap();
    store.begin_batch().unwrap();
    let version = store
        .create_kb_version(None, &one_bound(27.0), "input")
        .unwrap();
    store
        .apply_refinement(version, &spec(27.0, 24.0, Some(ExecutionId(1))), "refine")
        .unwrap();
    drop(store);
    let store = ExperienceStore::open(&path).unwrap();
    assert!(store.kb_versions().unwrap().is_empty());
    assert!(store.refinements().unwrap().is_empty());
    assert_eq!(
        store.executions(&ExecutionFilter::default()).unwrap().len(),
        1
    );
}

fn a_failed_write_inside_a_batch_undoes_only_itself() {
    let dir = scratch("batch-partial");
    let path = fresh_location(&dir, "exp.db");
    let mut store = ExperienceStore::open(&path).unwrap();
    store.begin_batch().unwrap();
    let version = store
        .create_kb_version(None, &one_bound(27.0), "input")
        .unwrap();
    let err = store
        .apply_refinements(
            version,
            &[spec(27.0, 24.0, None), spec(99.0, 20.0, None)],
            "pair",
        )
        .unwrap_err();
    assert!(matches!(err, StoreError::BoundMismatch { .. }), "{err}");
    store
        .add_pending_renames(&[PendingRename {
            temporary: dir.join(".a.tmp1"),
            target: dir.join("a"),
        }])
        .unwrap();
    store.commit_batch().unwrap();
    drop(store);
    let mut store = ExperienceStore::open(&path).unwrap();
    assert_eq!(store.kb_versions().unwrap().len(), 1);
    assert!(store.refinements().unwrap().is_empty());
    assert_eq!(store.pending_renames().unwrap()[0].target, dir.join("a"));
    store.clear_pending_renames().unwrap();
    assert!(store.pending_renames().unwrap().is_empty());
}

fn deleted_executions_stay_on_record_and_their_ids_are_not_reused() {
    let mut store = fresh_store();
    for distance in [18.0, 19.0, 26.0] {
        store
            .insert_execution(&grip_line("succeeded", distance))
            .unwrap();
    }
    let version = store
        .create_kb_version(None, &one_bound(27.0), "input")
        .unwrap();
    store
        .apply_refinement(version, &spec(27.0, 24.0, Some(ExecutionId(1))), "refine")
        .unwrap();
    // All or none: an unknown id stops the whole deletion.
    let err = store
        .delete_executions(&[ExecutionId(3), ExecutionId(7)])
        .unwrap_err();
    assert!(
        matches!(err, StoreError::UnknownExecution(ExecutionId(7))),
        "{err}"
    );
    let err = store.delete_executions(&[ExecutionId(1)]).unwrap_err();
    assert!(matches!(err, StoreError::ExecutionInUse { .. }), "{err}");
    assert_eq!(
        store.executions(&ExecutionFilter::default()).unwrap().len(),
        3
    );
    let deleted = store.delete_executions(&[ExecutionId(3)]).unwrap();
    assert_eq!(deleted[0].execution, ExecutionId(3));
    let record = parse_json_line(&deleted[0].record).unwrap();
    assert_eq!(record.observed.values().next(), Some(&26.0));
    assert_eq!(store.deletions().unwrap(), deleted);
    let id = store.insert_execution(&grip_line("failed", 30.0)).unwrap();
    assert_eq!(id, ExecutionId(4));
}

#[test]
fn a_store_read_only_creates_no_file_and_refuses_writes() {
    let dir = scratch("read-only");
    let path = dir.join("exp.db");
    let mut store = ExperienceStore::open(&path).unwrap();
    store
        .insert_execution(&grip_line("succeeded", 18.0))
        .unwrap();
    drop(store);
    let mut store = ExperienceStore::open_read_only(&path).unwrap();
    assert_eq!(store.stats().unwrap().per_action[0].succeeded, 1);
    assert!(store.insert_execution(&grip_line("failed", 26.0)).is_err());
    drop(store);
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|it| it.unwrap().file_name())
        .collect();
    names.sort();
    assert_eq!(names, ["exp.db"]);
    // With a writer open, its WAL holds what it committed: read through it.
    let mut writer = ExperienceStore::open(&path).unwrap();
    writer.insert_execution(&grip_line("failed", 26.0)).unwrap();
    let reader = ExperienceStore::open_read_only(&path).unwrap();
    assert_eq!(reader.stats().unwrap().per_action[0].failed, 1);
}

/// Two engines start from the same state and both decide on the next KB
/// version: the first to commit wins; the other's commit is refused whole
/// (never applied on the state it no longer sees), and computed again from
/// a new snapshot it goes in after the winner's.
fn racing_refinements_never_mix_histories() {
    let dir = scratch("race");
    let path = fresh_location(&dir, "exp.db");
    let mut first = ExperienceStore::open(&path).unwrap();
    let mut second = ExperienceStore::open(&path).unwrap();
    let decide = |store: &ExperienceStore, value: f64| {
        let snapshot = store.snapshot().unwrap();
        vec![StoreOp::CreateKbVersion {
            id: snapshot.next_kb_version,
            parent: snapshot.latest_kb_version,
            bounds: one_bound(value),
            note: format!("refined to {value}"),
        }]
    };
    let first_ops = decide(&first, 24.0);
    let second_ops = decide(&second, 22.0);
    first.commit(&first_ops).unwrap();
    let err = second.commit(&second_ops).unwrap_err();
    assert!(matches!(err, StoreError::ConcurrentWrite { .. }), "{err}");
    let versions = first.kb_versions().unwrap();
    assert_eq!(versions.len(), 1, "the loser wrote nothing");
    assert_eq!(versions[0].bounds, one_bound(24.0));
    // Recomputed on the new state, it follows the winner's version.
    let again = decide(&second, 22.0);
    second.commit(&again).unwrap();
    let versions = second.kb_versions().unwrap();
    assert_eq!(versions.len(), 2);
    assert_eq!(versions[1].parent, Some(versions[0].id));
    assert_eq!(versions[1].bounds, one_bound(22.0));
}
