use std::collections::BTreeMap;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::experience::{
    parse_json_line, Execution, ExecutionId, GroundAtom, KbVersionId, Outcome,
};

use super::schema::{self, APPLICATION_ID, LATEST_VERSION};
use super::test_server::{fresh_location, fresh_store, on_both_back_ends};
use super::*;

on_both_back_ends!(
    json_line_optional_fields_and_outcomes,
    import_errors_name_line_column_and_expectation,
    jsonl_round_trip_is_byte_identical,
    export_of_file_store_survives_reopen,
    executions_filter_by_action_and_outcome,
    executions_after_an_id_are_the_newer_ones_in_order,
    an_execution_written_twice_under_one_key_is_stored_once,
    a_text_imported_again_is_stored_once,
    a_file_imported_under_the_first_keys_is_found_stored,
    training_data_lifts_fluents_to_parameters,
    stats_count_per_action_and_outcome,
    invalid_executions_are_refused,
    refinement_lifecycle_and_revert,
    refinement_that_introduces_a_bound,
    failed_refinement_leaves_nothing_behind,
    relationships_crud,
    concurrent_first_opens_migrate_once,
    killed_writer_loses_no_commit_and_leaves_no_half_refinement,
    the_versions_of_a_learned_line_say_which_part_they_are,
    a_probe_round_trips_through_export_and_import,
    a_fitted_refinement_keeps_its_interval_and_noise,
    a_writer_killed_at_twenty_points_loses_no_commit,
);

/// A fresh directory under the system temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(label: &str) -> TempDir {
        static COUNTER: AtomicUsize = AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let path =
            std::env::temp_dir().join(format!("adkra-store-{label}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&path);
        std::fs::create_dir_all(&path).unwrap();
        TempDir(path)
    }

    fn file(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn key(text: &str) -> GroundAtom {
    text.parse().unwrap()
}

fn execution(action: &str, args: &[&str], outcome: Outcome, observed: &[(&str, f64)]) -> Execution {
    Execution {
        id: None,
        action: action.to_owned(),
        args: args.iter().map(|it| it.to_string()).collect(),
        outcome,
        observed: observed
            .iter()
            .map(|(fluent, value)| (key(fluent), *value))
            .collect(),
        time: None,
        kb_version: None,
        probe: false,
    }
}

fn grip(outcome: Outcome, distance: f64, angle: f64) -> Execution {
    execution(
        "grip",
        &["nao", "redcup", "wp2", "wp1", "grp"],
        outcome,
        &[("(dist_to wp2 wp1)", distance), ("(hwangle nao)", angle)],
    )
}

fn bounds(entries: &[(&str, f64)]) -> BTreeMap<String, f64> {
    entries
        .iter()
        .map(|(bound, value)| (bound.to_string(), *value))
        .collect()
}

fn export_text(store: &ExperienceStore) -> String {
    let mut out = Vec::new();
    store.export_jsonl(&mut out).unwrap();
    String::from_utf8(out).unwrap()
}

// Fluent keys.

#[test]
fn fluent_keys_match_case_and_space_insensitively() {
    assert_eq!(key("( DIST_TO  wp2 WP1 )"), key("(dist_to wp2 wp1)"));
    assert_eq!(
        key("\t(Dist_To\twp2\n wp1)").to_string(),
        "(dist_to wp2 wp1)"
    );
    assert_eq!(key("(total-cost)").to_string(), "(total-cost)");
    assert_eq!(key("(total-cost)").args().len(), 0);
    assert_ne!(key("(dist_to wp2 wp1)"), key("(dist_to wp1 wp2)"));
    assert_eq!(
        GroundAtom::checked("HWANGLE", &["Nao"]).unwrap(),
        key("(hwangle nao)")
    );
}

#[test]
fn bad_fluent_keys_say_what_is_wrong() {
    let check = |text: &str, expected: &str| {
        assert_eq!(
            text.parse::<GroundAtom>().unwrap_err().to_string(),
            expected,
            "for {text:?}"
        );
    };
    check(
        "dist_to wp2 wp1",
        "invalid fluent `dist_to wp2 wp1`: expected `(name arg ...)` in parentheses",
    );
    check(
        "(dist_to wp2",
        "invalid fluent `(dist_to wp2`: expected `(name arg ...)` in parentheses",
    );
    check(
        "( )",
        "invalid fluent `( )`: the fluent name is missing, expected `(name arg ...)`",
    );
    check(
        "(dist_to (f a))",
        "invalid fluent `(dist_to (f a))`: `(f` is not a PDDL name (a letter, then letters, digits, `-` or `_`)",
    );
    check(
        "(dist_to ?w1 wp2)",
        "invalid fluent `(dist_to ?w1 wp2)`: `?w1` is not a PDDL name (a letter, then letters, digits, `-` or `_`)",
    );
    check("(2x)", "invalid fluent `(2x)`: `2x` is not a PDDL name (a letter, then letters, digits, `-` or `_`)");
}

// JSON Lines records.

#[test]
fn json_line_parses_the_issue_example() {
    let line = r#"{"action": "grip", "args": ["nao", "redcup", "wp2", "wp1", "grp"], "outcome": "failed", "observed": {"(dist_to wp2 wp1)": 26, "(hwangle nao)": -10}}"#;
    assert_eq!(
        parse_json_line(line).unwrap(),
        grip(Outcome::Failed, 26.0, -10.0)
    );
}

fn json_line_optional_fields_and_outcomes() {
    let line = r#"{"id": 7, "action": "Goto", "args": ["NAO", "wp1"], "outcome": "failed-unknown", "observed": {}, "time": 12.5, "kb_version": 3}"#;
    let parsed = parse_json_line(line).unwrap();
    assert_eq!(parsed.id, Some(ExecutionId(7)));
    assert_eq!(parsed.action, "goto");
    assert_eq!(parsed.args, ["nao", "wp1"]);
    assert_eq!(parsed.outcome, Outcome::FailedUnknown);
    assert_eq!(parsed.time, Some(12.5));
    assert_eq!(parsed.kb_version, Some(KbVersionId(3)));
}

/// Imports `text` into a fresh store, expects it to fail with `expected`, and
/// checks that nothing was imported.
fn check_import_error(text: &str, expected: &str) {
    let mut store = fresh_store();
    let err = store.import_jsonl(text.as_bytes()).unwrap_err();
    assert_eq!(err.to_string(), expected, "for {text:?}");
    assert!(store
        .executions(&ExecutionFilter::default())
        .unwrap()
        .is_empty());
}

const GOOD_LINE: &str = r#"{"action": "grip", "args": ["nao"], "outcome": "succeeded", "observed": {"(hwangle nao)": -3}}"#;

fn import_errors_name_line_column_and_expectation() {
    let with_bad_third_line = |bad: &str| format!("{GOOD_LINE}\n\n{bad}\n{GOOD_LINE}\n");
    check_import_error(
        &with_bad_third_line(r#"{"action": "grip", "args": [], "outcome": "failure", "observed": {}}"#),
        "line 3, column 51: unknown variant `failure`, expected one of `succeeded`, `failed`, `failed-unknown`",
    );
    check_import_error(
        &with_bad_third_line(r#"{"action": "grip", "args": [], "outcome": "failed", "observed": {}, "colour": 1}"#),
        "line 3, column 76: unknown field `colour`, expected one of `id`, `action`, `args`, `outcome`, `observed`, `time`, `kb_version`, `probe`",
    );
    check_import_error(
        &with_bad_third_line(r#"{"action": "grip", "args": [], "outcome": "failed"}"#),
        "line 3, column 51: missing field `observed`",
    );
    check_import_error(
        &with_bad_third_line(
            r#"{"action": "grip", "args": [], "outcome": "failed", "observed": {"dist_to": 1}}"#,
        ),
        "line 3, column 74: invalid fluent `dist_to`: expected `(name arg ...)` in parentheses",
    );
    check_import_error(
        &with_bad_third_line(
            r#"{"action": "grip", "args": [], "outcome": "failed", "observed": {"(d a)": 1, "(D  A)": 2}}"#,
        ),
        "line 3, column 89: fluent `(d a)` is observed twice (fluents match case- and space-insensitively)",
    );
    check_import_error(
        &with_bad_third_line(
            r#"{"action": "grip", "args": [], "outcome": "failed", "observed": {"(d a)": 1e999}}"#,
        ),
        "line 3, column 79: invalid JSON: number out of range",
    );
    check_import_error(
        &with_bad_third_line(
            r#"{"action": "grip", "args": [], "outcome": "failed", "observed": {"(d a)": "near"}}"#,
        ),
        "line 3, column 80: invalid type: string \"near\", expected f64",
    );
    check_import_error(
        &with_bad_third_line(r#"{"action": "grip", "args": ["my robot"], "outcome": "failed", "observed": {}}"#),
        "line 3, column 39: argument `my robot` is not a PDDL name (a letter, then letters, digits, `-` or `_`)",
    );
    check_import_error(
        &with_bad_third_line("not json"),
        "line 3, column 2: invalid JSON: expected ident",
    );
    check_import_error(
        &with_bad_third_line(r#"{"action": "grip", "args": ["#),
        "line 3, column 28: invalid JSON: EOF while parsing a list",
    );
    let with_id_1 =
        r#"{"id": 1, "action": "grip", "args": [], "outcome": "failed", "observed": {}}"#;
    check_import_error(
        &format!("{with_id_1}\n{with_id_1}\n"),
        "line 2: execution 1 already exists",
    );
    check_import_error(
        r#"{"action": "grip", "args": [], "outcome": "failed", "observed": {}, "kb_version": 4}"#,
        "line 1: execution refers to KB version 4, which this store does not have",
    );
}

// Import and export.

const MESSY_EXPERIENCE: &str = r#"{"action": "grip", "args": ["nao", "redcup", "wp2", "wp1", "grp"], "outcome": "failed", "observed": {"(dist_to wp2 wp1)": 26, "(hwangle nao)": -10}}

{"action":"GRIP","args":["NAO","redcup","wp3","wp1","grp"],"outcome":"succeeded","observed":{"( HWANGLE nao )":-12.5,"(dist_to wp3 wp1)":18},"time":1700000000.25}
   {"id": 10, "action": "goto", "args": ["nao", "wp1", "wp2"], "outcome": "failed-unknown", "observed": {}, "kb_version": 1}
{"observed": {"(dist_to wp4 wp1)": 0.1}, "outcome": "succeeded", "args": ["nao", "redcup", "wp4", "wp1", "grp"], "action": "grip"}
"#;

const CANONICAL_EXPERIENCE: &str = r#"{"id":1,"action":"grip","args":["nao","redcup","wp2","wp1","grp"],"outcome":"failed","observed":{"(dist_to wp2 wp1)":26.0,"(hwangle nao)":-10.0}}
{"id":2,"action":"grip","args":["nao","redcup","wp3","wp1","grp"],"outcome":"succeeded","observed":{"(dist_to wp3 wp1)":18.0,"(hwangle nao)":-12.5},"time":1700000000.25}
{"id":10,"action":"goto","args":["nao","wp1","wp2"],"outcome":"failed-unknown","observed":{},"kb_version":1}
{"id":11,"action":"grip","args":["nao","redcup","wp4","wp1","grp"],"outcome":"succeeded","observed":{"(dist_to wp4 wp1)":0.1}}
"#;

fn store_with_one_kb_version() -> ExperienceStore {
    let mut store = fresh_store();
    store
        .create_kb_version(None, &bounds(&[("(maxdis grp)", 27.0)]), "initial")
        .unwrap();
    store
}

fn jsonl_round_trip_is_byte_identical() {
    let mut first = store_with_one_kb_version();
    assert_eq!(first.import_jsonl(MESSY_EXPERIENCE.as_bytes()).unwrap(), 4);
    let exported = export_text(&first);
    assert_eq!(exported, CANONICAL_EXPERIENCE);

    let mut second = store_with_one_kb_version();
    assert_eq!(second.import_jsonl(exported.as_bytes()).unwrap(), 4);
    assert_eq!(export_text(&second), exported);
    assert_eq!(
        first.executions(&ExecutionFilter::default()).unwrap(),
        second.executions(&ExecutionFilter::default()).unwrap()
    );
}

fn export_of_file_store_survives_reopen() {
    let dir = TempDir::new("reopen");
    let path = fresh_location(&dir.0, "exp.db");
    {
        let mut store = ExperienceStore::open(&path).unwrap();
        store
            .create_kb_version(None, &BTreeMap::new(), "initial")
            .unwrap();
        store.import_jsonl(MESSY_EXPERIENCE.as_bytes()).unwrap();
    }
    let store = ExperienceStore::open(&path).unwrap();
    assert_eq!(export_text(&store), CANONICAL_EXPERIENCE);
}

// Executions, training data and stats.

fn executions_filter_by_action_and_outcome() {
    let mut store = fresh_store();
    store
        .insert_execution(&grip(Outcome::Succeeded, 18.0, -5.0))
        .unwrap();
    store
        .insert_execution(&grip(Outcome::Failed, 26.0, -5.0))
        .unwrap();
    store
        .insert_execution(&execution(
            "goto",
            &["nao", "wp1", "wp2"],
            Outcome::Succeeded,
            &[],
        ))
        .unwrap();
    let filter = |action: Option<&str>, outcome| ExecutionFilter {
        action: action.map(str::to_owned),
        outcome,
    };
    let ids = |filter: ExecutionFilter| -> Vec<i64> {
        store
            .executions(&filter)
            .unwrap()
            .iter()
            .map(|it| it.id.unwrap().0)
            .collect()
    };
    assert_eq!(ids(filter(None, None)), [1, 2, 3]);
    assert_eq!(ids(filter(Some("GRIP"), None)), [1, 2]);
    assert_eq!(ids(filter(Some("grip"), Some(Outcome::Failed))), [2]);
    assert_eq!(ids(filter(None, Some(Outcome::Succeeded))), [1, 3]);
    assert_eq!(
        store.execution(ExecutionId(2)).unwrap(),
        Execution {
            id: Some(ExecutionId(2)),
            ..grip(Outcome::Failed, 26.0, -5.0)
        }
    );
    assert_eq!(
        store.execution(ExecutionId(9)).unwrap_err().to_string(),
        "no execution 9 in the experience store"
    );
}

fn executions_after_an_id_are_the_newer_ones_in_order() {
    let mut store = fresh_store();
    assert!(store.executions_after(None).unwrap().is_empty());
    for distance in [18.0, 26.0, 19.0] {
        store
            .insert_execution(&grip(Outcome::Succeeded, distance, -5.0))
            .unwrap();
    }
    let ids = |after: Option<i64>| -> Vec<i64> {
        store
            .executions_after(after.map(ExecutionId))
            .unwrap()
            .iter()
            .map(|it| it.id.unwrap().0)
            .collect()
    };
    assert_eq!(ids(None), [1, 2, 3]);
    assert_eq!(ids(Some(1)), [2, 3]);
    assert_eq!(ids(Some(3)), Vec::<i64>::new());
    // What a fleet's engine reads is the execution as stored, observations too.
    assert_eq!(
        store.executions_after(Some(ExecutionId(1))).unwrap()[0],
        Execution {
            id: Some(ExecutionId(2)),
            ..grip(Outcome::Succeeded, 26.0, -5.0)
        }
    );
}

fn a_text_imported_again_is_stored_once() {
    let mut store = fresh_store();
    let line = r#"{"action": "grip", "args": ["nao", "redcup", "wp4", "wp1", "grp"], "outcome": "succeeded", "observed": {"(dist_to wp4 wp1)": 0.1}}"#;
    let other = r#"{"action": "grip", "args": ["nao", "redcup", "wp4", "wp1", "grp"], "outcome": "failed", "observed": {"(dist_to wp4 wp1)": 30}}"#;
    let mut import = |text: &str, source: &str| {
        let res = store
            .import_jsonl_checked(text.as_bytes(), source, |_| Ok(()))
            .unwrap();
        (res.stored, res.already_stored)
    };
    // Two equal lines are two executions.
    let text = format!("{line}\n\n{line}\n");
    assert_eq!(import(&text, "a.jsonl"), (2, 0));
    assert_eq!(import(&text, "a.jsonl"), (0, 2));
    // The same log, grown: its new lines only.
    let grown = format!("{text}{other}\n");
    assert_eq!(import(&grown, "a.jsonl"), (1, 2));
    // The same lines in another file are other executions.
    assert_eq!(import(&format!("{line}\n"), "b.jsonl"), (1, 0));
    // A line changed in the middle makes it and what follows new.
    assert_eq!(import(&format!("{other}\n\n{line}\n"), "a.jsonl"), (2, 0));
    let stored = store.executions(&ExecutionFilter::default()).unwrap();
    assert_eq!(stored.len(), 6);
}

fn a_file_imported_under_the_first_keys_is_found_stored() {
    let mut store = fresh_store();
    let line = r#"{"action": "grip", "args": ["nao", "redcup", "wp4", "wp1", "grp"], "outcome": "succeeded", "observed": {"(dist_to wp4 wp1)": 0.1}}"#;
    let lines = vec![line.to_owned()];
    // As the first keyed imports stored it: the whole file's digest.
    let legacy = ExecutionKey::of_import_line(&super::jsonl::whole_file_digest(&lines), 1);
    store
        .insert_execution_once(&crate::experience::parse_json_line(line).unwrap(), &legacy)
        .unwrap();
    let res = store
        .import_jsonl_checked(format!("{line}\n").as_bytes(), "a.jsonl", |_| Ok(()))
        .unwrap();
    assert_eq!((res.stored, res.already_stored), (0, 1));
    assert_eq!(
        store.executions(&ExecutionFilter::default()).unwrap().len(),
        1
    );
}

fn an_execution_written_twice_under_one_key_is_stored_once() {
    let mut store = fresh_store();
    let key = ExecutionKey::new("robot-3_0042").unwrap();
    let first = grip(Outcome::Succeeded, 18.0, -5.0);
    let id = store.insert_execution_once(&first, &key).unwrap();
    // The retry of a write whose outcome the writer never learned.
    assert_eq!(store.insert_execution_once(&first, &key).unwrap(), id);
    // Another execution under a key already used is refused, not merged.
    let other = grip(Outcome::Failed, 26.0, -5.0);
    let err = store.insert_execution_once(&other, &key).unwrap_err();
    assert_eq!(
        err.to_string(),
        format!("idempotency key `robot-3_0042` is execution {id}'s, which differs from the execution given; nothing stored")
    );
    // Every other write gets a key of its own.
    store.insert_execution(&first).unwrap();
    store.insert_execution(&first).unwrap();
    let stored = store.executions(&ExecutionFilter::default()).unwrap();
    assert_eq!(stored.len(), 3);
    assert_ne!(ExecutionKey::random(), ExecutionKey::random());
    for bad in ["", "has space", &"k".repeat(65), "x;DROP"] {
        assert_eq!(
            ExecutionKey::new(bad).unwrap_err().to_string(),
            format!(
                "`{bad}` is not an idempotency key: expected 1 to 64 letters, digits, `-` or `_`"
            )
        );
    }
}

fn training_data_lifts_fluents_to_parameters() {
    let mut store = fresh_store();
    store
        .insert_execution(&grip(Outcome::Succeeded, 18.0, -5.0))
        .unwrap();
    store
        .insert_execution(&grip(Outcome::Failed, 26.0, -10.0))
        .unwrap();
    let other_waypoints = execution(
        "grip",
        &["nao", "bluecup", "wp3", "wp1", "grp"],
        Outcome::Succeeded,
        &[("(dist_to wp3 wp1)", 20.0), ("(light kitchen)", 0.5)],
    );
    store.insert_execution(&other_waypoints).unwrap();
    store
        .insert_execution(&execution(
            "goto",
            &["nao"],
            Outcome::Succeeded,
            &[("(battery nao)", 1.0)],
        ))
        .unwrap();

    let training_data = store.training_data("Grip").unwrap();
    let columns: Vec<String> = training_data
        .attributes
        .iter()
        .map(|it| it.to_string())
        .collect();
    assert_eq!(
        columns,
        ["(dist_to ?2 ?3)", "(hwangle ?0)", "(light kitchen)"]
    );
    let rows: Vec<(i64, Vec<Option<f64>>)> = training_data
        .rows
        .iter()
        .map(|row| (row.execution.0, row.values.clone()))
        .collect();
    assert_eq!(
        rows,
        [
            (1, vec![Some(18.0), Some(-5.0), None]),
            (3, vec![Some(20.0), None, Some(0.5)])
        ]
    );
    assert_eq!(
        training_data.column(&training_data.attributes[0]).unwrap(),
        [Some(18.0), Some(20.0)]
    );
    assert!(store.training_data("pour").unwrap().rows.is_empty());
}

fn stats_count_per_action_and_outcome() {
    let mut store = fresh_store();
    for outcome in [
        Outcome::Succeeded,
        Outcome::Succeeded,
        Outcome::Failed,
        Outcome::FailedUnknown,
    ] {
        store.insert_execution(&grip(outcome, 18.0, -5.0)).unwrap();
    }
    store
        .insert_execution(&execution("goto", &[], Outcome::Failed, &[]))
        .unwrap();
    let stats = store.stats().unwrap();
    assert_eq!(
        stats.per_action,
        [
            ActionStats {
                action: "goto".into(),
                succeeded: 0,
                failed: 1,
                failed_unknown: 0
            },
            ActionStats {
                action: "grip".into(),
                succeeded: 2,
                failed: 1,
                failed_unknown: 1
            },
        ]
    );
    assert_eq!(
        (
            stats.n_kb_versions,
            stats.n_refinements,
            stats.n_relationships
        ),
        (0, 0, 0)
    );
}

fn invalid_executions_are_refused() {
    let mut store = store_with_one_kb_version();
    let check = |store: &mut ExperienceStore, execution: Execution, expected: &str| {
        assert_eq!(
            store.insert_execution(&execution).unwrap_err().to_string(),
            expected
        );
    };
    check(
        &mut store,
        grip(Outcome::Failed, f64::NAN, 0.0),
        "invalid execution: observed value of `(dist_to wp2 wp1)` is NaN, expected a finite number",
    );
    check(
        &mut store,
        Execution {
            time: Some(f64::INFINITY),
            ..grip(Outcome::Failed, 1.0, 0.0)
        },
        "invalid execution: time is inf, expected a finite number",
    );
    check(
        &mut store,
        execution("pick up", &[], Outcome::Failed, &[]),
        "invalid execution: action `pick up` is not a PDDL name (a letter, then letters, digits, `-` or `_`)",
    );
    check(
        &mut store,
        execution("grip", &["nao", ""], Outcome::Failed, &[]),
        "invalid execution: argument 2 `` is not a PDDL name (a letter, then letters, digits, `-` or `_`)",
    );
    check(
        &mut store,
        Execution {
            kb_version: Some(KbVersionId(2)),
            probe: false,
            ..grip(Outcome::Failed, 1.0, 0.0)
        },
        "execution refers to KB version 2, which this store does not have",
    );
    let stored = store
        .insert_execution(&grip(Outcome::Failed, 1.0, 0.0))
        .unwrap();
    check(
        &mut store,
        Execution {
            id: Some(stored),
            ..grip(Outcome::Failed, 1.0, 0.0)
        },
        "execution 1 already exists",
    );
    assert_eq!(
        store.executions(&ExecutionFilter::default()).unwrap().len(),
        1
    );
}

// KB versions and refinements.

fn maxdis_refinement(
    old_value: Option<f64>,
    new_value: f64,
    execution: Option<ExecutionId>,
) -> RefinementSpec {
    RefinementSpec {
        action: "grip".into(),
        attribute: "(dist_to ?w1 ?w2)".into(),
        bound: "(MAXDIS  grp)".into(),
        old_value,
        new_value,
        learned_value: new_value,
        reason: "distance 26 not in TD".into(),
        execution,
        fit: None,
    }
}

fn refinement_lifecycle_and_revert() {
    let mut store = fresh_store();
    assert_eq!(store.latest_kb_version().unwrap(), None);
    let initial = store
        .create_kb_version(
            None,
            &bounds(&[("(maxdis GRP)", 27.0), ("(mindis grp)", 15.0)]),
            "initial",
        )
        .unwrap();
    let failed = store
        .insert_execution(&grip(Outcome::Failed, 26.0, -5.0))
        .unwrap();

    let applied = store
        .apply_refinement(
            initial,
            &maxdis_refinement(Some(27.0), 26.0, Some(failed)),
            "lv 26",
        )
        .unwrap();
    let refined = store.kb_version(applied.kb_version).unwrap();
    assert_eq!(refined.parent, Some(initial));
    assert_eq!(refined.status, RefinementStatus::Temporary);
    assert_eq!(
        refined.bounds,
        bounds(&[("(maxdis grp)", 26.0), ("(mindis grp)", 15.0)])
    );
    assert_eq!(
        store.latest_kb_version().unwrap().unwrap().id,
        applied.kb_version
    );
    assert_eq!(store.confirmed_kb_version().unwrap().unwrap().id, initial);

    let refinement = store.refinement(applied.refinement).unwrap();
    assert_eq!(refinement.status, RefinementStatus::Temporary);
    assert_eq!(refinement.kb_version, Some(applied.kb_version));
    assert_eq!(refinement.spec.bound, "(maxdis grp)");
    assert_eq!(refinement.spec.execution, Some(failed));

    store
        .set_refinement_status(applied.refinement, RefinementStatus::Confirmed)
        .unwrap();
    assert_eq!(
        store.kb_version(applied.kb_version).unwrap().status,
        RefinementStatus::Confirmed
    );
    assert_eq!(
        store.confirmed_kb_version().unwrap().unwrap().id,
        applied.kb_version
    );

    let rejected = store
        .record_refinement(
            &maxdis_refinement(Some(26.0), 25.0, None),
            RefinementStatus::Rejected,
        )
        .unwrap();
    assert_eq!(store.refinement(rejected).unwrap().kb_version, None);

    let reverted = store.revert_to(initial).unwrap();
    let reverted_version = store.kb_version(reverted).unwrap();
    assert_eq!(
        reverted_version.bounds,
        store.kb_version(initial).unwrap().bounds
    );
    assert_eq!(reverted_version.parent, Some(applied.kb_version));
    assert_eq!(reverted_version.reverts_to, Some(initial));
    assert_eq!(reverted_version.status, RefinementStatus::Confirmed);
    assert_eq!(reverted_version.note, "revert to KB version 1");

    let history = store.history().unwrap();
    let versions: Vec<(i64, RefinementStatus)> = history
        .versions
        .iter()
        .map(|it| (it.id.0, it.status))
        .collect();
    assert_eq!(
        versions,
        [
            (1, RefinementStatus::Confirmed),
            (2, RefinementStatus::Confirmed),
            (3, RefinementStatus::Confirmed)
        ]
    );
    let refinements: Vec<(i64, RefinementStatus)> = history
        .refinements
        .iter()
        .map(|it| (it.id.0, it.status))
        .collect();
    assert_eq!(
        refinements,
        [
            (1, RefinementStatus::Confirmed),
            (2, RefinementStatus::Rejected)
        ]
    );
    assert_eq!(store.stats().unwrap().n_refinements, 2);
}

fn refinement_that_introduces_a_bound() {
    let mut store = fresh_store();
    let initial = store
        .create_kb_version(None, &BTreeMap::new(), "empty")
        .unwrap();
    let spec = RefinementSpec {
        bound: "(slope grip)".into(),
        ..maxdis_refinement(None, -1.5, None)
    };
    let applied = store
        .apply_refinement(initial, &spec, "new relationship")
        .unwrap();
    assert_eq!(
        store.kb_version(applied.kb_version).unwrap().bounds,
        bounds(&[("(slope grip)", -1.5)])
    );
}

fn failed_refinement_leaves_nothing_behind() {
    let mut store = fresh_store();
    let initial = store
        .create_kb_version(None, &bounds(&[("(maxdis grp)", 27.0)]), "initial")
        .unwrap();
    let check =
        |store: &mut ExperienceStore, spec: RefinementSpec, parent: KbVersionId, expected: &str| {
            assert_eq!(
                store
                    .apply_refinement(parent, &spec, "")
                    .unwrap_err()
                    .to_string(),
                expected
            );
            assert_eq!(store.kb_versions().unwrap().len(), 1);
            assert!(store.refinements().unwrap().is_empty());
        };
    check(
        &mut store,
        maxdis_refinement(Some(25.0), 24.0, None),
        initial,
        "refinement of `(maxdis grp)` expects old value 25, but KB version 1 has 27",
    );
    check(
        &mut store,
        maxdis_refinement(None, 24.0, None),
        initial,
        "refinement of `(maxdis grp)` expects old value none (a new bound), but KB version 1 has 27",
    );
    check(
        &mut store,
        maxdis_refinement(Some(27.0), 26.0, None),
        KbVersionId(5),
        "no KB version 5 in the experience store",
    );
    // The version row is written before the refinement row; the unknown
    // execution is noticed only then, so this checks the rollback.
    check(
        &mut store,
        maxdis_refinement(Some(27.0), 26.0, Some(ExecutionId(42))),
        initial,
        "no execution 42 in the experience store",
    );
    check(
        &mut store,
        maxdis_refinement(Some(27.0), f64::NAN, None),
        initial,
        "new value of `(maxdis grp)` is NaN, expected a finite number",
    );
    check(
        &mut store,
        RefinementSpec {
            bound: "(maxdis".into(),
            ..maxdis_refinement(Some(27.0), 26.0, None)
        },
        initial,
        "invalid bound: invalid fluent `(maxdis`: expected `(name arg ...)` in parentheses",
    );
    assert_eq!(
        store
            .set_refinement_status(RefinementId(3), RefinementStatus::Confirmed)
            .unwrap_err()
            .to_string(),
        "no refinement 3 in the experience store"
    );
    assert_eq!(
        store
            .create_kb_version(
                None,
                &bounds(&[("(maxdis grp)", 1.0), ("(MAXDIS grp)", 2.0)]),
                ""
            )
            .unwrap_err()
            .to_string(),
        "invalid bound: `(maxdis grp)` is given twice (bounds match case- and space-insensitively)"
    );
    assert_eq!(
        store.revert_to(KbVersionId(9)).unwrap_err().to_string(),
        "no KB version 9 in the experience store"
    );
}

// Relationships.

fn relationships_crud() {
    let mut store = fresh_store();
    let angle_follows_distance = RelationshipSpec {
        action: "Grip".into(),
        master: "(dist_to ?w1 ?w2)".into(),
        slave: "(hwangle ?r)".into(),
        kind: "inverse".into(),
        params: serde_json::json!({}),
    };
    let id = store.add_relationship(&angle_follows_distance).unwrap();
    assert_eq!(
        store.add_relationship(&angle_follows_distance).unwrap_err().to_string(),
        "relationship `inverse` from `(dist_to ?w1 ?w2)` to `(hwangle ?r)` of action `grip` already exists"
    );
    let listed = store.relationships(Some("grip")).unwrap();
    assert_eq!(listed.len(), 1);
    assert_eq!(listed[0].id, id);
    assert_eq!(listed[0].spec.action, "grip");
    assert!(store.relationships(Some("goto")).unwrap().is_empty());

    let linear = RelationshipSpec {
        kind: "linear".into(),
        params: serde_json::json!({"slope": -1.25, "intercept": 3}),
        ..angle_follows_distance.clone()
    };
    store.update_relationship(id, &linear).unwrap();
    assert_eq!(
        store.relationships(None).unwrap()[0].spec.params,
        serde_json::json!({"slope": -1.25, "intercept": 3})
    );
    assert_eq!(
        store
            .update_relationship(RelationshipId(7), &linear)
            .unwrap_err()
            .to_string(),
        "no relationship 7 in the experience store"
    );
    let other = store.add_relationship(&angle_follows_distance).unwrap();
    assert_eq!(
        store.update_relationship(other, &linear).unwrap_err().to_string(),
        "relationship `linear` from `(dist_to ?w1 ?w2)` to `(hwangle ?r)` of action `grip` already exists"
    );
    store.delete_relationship(id).unwrap();
    assert_eq!(
        store
            .relationships(None)
            .unwrap()
            .iter()
            .map(|it| it.id)
            .collect::<Vec<_>>(),
        [other]
    );
    assert_eq!(
        store.delete_relationship(id).unwrap_err().to_string(),
        "no relationship 1 in the experience store"
    );
    assert_eq!(store.stats().unwrap().n_relationships, 1);
}

// Files: WAL, foreign and corrupt files, migrations.

#[test]
fn file_store_runs_in_wal_mode_with_foreign_keys() {
    let dir = TempDir::new("wal");
    let path = dir.file("exp.db");
    let mut store = ExperienceStore::open(&path).unwrap();
    store
        .insert_execution(&grip(Outcome::Succeeded, 18.0, -5.0))
        .unwrap();
    let journal_mode: String = store
        .conn
        .sqlite_conn()
        .pragma_query_value(None, "journal_mode", |row| row.get(0))
        .unwrap();
    assert_eq!(journal_mode, "wal");
    let foreign_keys: i64 = store
        .conn
        .sqlite_conn()
        .pragma_query_value(None, "foreign_keys", |row| row.get(0))
        .unwrap();
    assert_eq!(foreign_keys, 1);
    let application_id: i32 = store
        .conn
        .sqlite_conn()
        .pragma_query_value(None, "application_id", |row| row.get(0))
        .unwrap();
    assert_eq!(application_id, APPLICATION_ID);
    assert_eq!(store.schema_version().unwrap(), LATEST_VERSION);
    assert!(Path::new(&format!("{}-wal", path.display())).exists());
    store.check_integrity().unwrap();
}

/// Opens `path`, expects [`StoreError::NotAStore`] with `expected` as the
/// reason, and checks the file was not modified.
fn check_not_a_store(path: &Path, expected_reason: &str) {
    let before = std::fs::read(path).unwrap();
    let err = ExperienceStore::open(path)
        .err()
        .expect("opening should fail");
    assert!(matches!(err, StoreError::NotAStore { .. }), "{err:?}");
    assert_eq!(
        err.to_string(),
        format!(
            "not an experience store: {}: {expected_reason}",
            path.display()
        )
    );
    assert_eq!(
        std::fs::read(path).unwrap(),
        before,
        "the file must be left as it was"
    );
}

#[test]
fn foreign_sqlite_file_is_refused() {
    let dir = TempDir::new("foreign");
    let path = dir.file("other.db");
    let conn = rusqlite::Connection::open(&path).unwrap();
    conn.execute_batch("CREATE TABLE invoices (id INTEGER PRIMARY KEY, total REAL); INSERT INTO invoices VALUES (1, 2.5);")
        .unwrap();
    drop(conn);
    check_not_a_store(
        &path,
        "it is a SQLite database of another application (tables: invoices)",
    );

    let tagged = dir.file("tagged.db");
    let conn = rusqlite::Connection::open(&tagged).unwrap();
    conn.pragma_update(None, "application_id", 0x1234).unwrap();
    drop(conn);
    check_not_a_store(
        &tagged,
        &format!("it belongs to another application (application_id 0x1234, expected {APPLICATION_ID:#x})"),
    );
}

/// Deterministic pseudo-random bytes (xorshift), so the test is repeatable.
fn noise(n_bytes: usize, seed: u64) -> Vec<u8> {
    let mut state = seed;
    (0..n_bytes)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state as u8
        })
        .collect()
}

#[test]
fn corrupt_files_are_refused() {
    let dir = TempDir::new("corrupt");
    let random = dir.file("random.db");
    std::fs::write(&random, noise(8192, 0x9e37_79b9_7f4a_7c15)).unwrap();
    check_not_a_store(
        &random,
        "the file is not a readable SQLite database (file is not a database)",
    );

    let text = dir.file("notes.db");
    std::fs::write(&text, "this is a text file, not a database\n".repeat(40)).unwrap();
    check_not_a_store(
        &text,
        "the file is not a readable SQLite database (file is not a database)",
    );

    // A real store whose schema page is overwritten after the header.
    let damaged = dir.file("damaged.db");
    {
        let mut store = ExperienceStore::open(&damaged).unwrap();
        store
            .insert_execution(&grip(Outcome::Succeeded, 18.0, -5.0))
            .unwrap();
        // Move everything from the WAL into the main file before damaging it.
        store
            .conn
            .sqlite_conn()
            .pragma_update(None, "journal_mode", "DELETE")
            .unwrap();
    }
    let mut bytes = std::fs::read(&damaged).unwrap();
    let garbage = noise(bytes.len() - 100, 7);
    bytes[100..].copy_from_slice(&garbage);
    std::fs::write(&damaged, bytes).unwrap();
    check_not_a_store(
        &damaged,
        "the file is not a readable SQLite database (database disk image is malformed)",
    );

    let directory = dir.file("a-directory");
    std::fs::create_dir(&directory).unwrap();
    let err = ExperienceStore::open(&directory).err().unwrap();
    assert_eq!(
        err.to_string(),
        format!(
            "not an experience store: {}: it is a directory",
            directory.display()
        )
    );
}

#[test]
fn old_schema_is_migrated_and_keeps_its_data() {
    let dir = TempDir::new("migrate");
    let path = dir.file("v1.db");
    {
        let mut conn = rusqlite::Connection::open(&path).unwrap();
        schema::migrate(&mut conn, 0, 1).unwrap();
        conn.execute(
            "INSERT INTO executions (action, args, outcome, time) VALUES ('grip', '[\"nao\"]', 'succeeded', 5.0)",
            [],
        )
        .unwrap();
        conn.execute(
            "INSERT INTO observations VALUES (1, '(hwangle nao)', -4.0)",
            [],
        )
        .unwrap();
        let version: i64 = conn
            .pragma_query_value(None, "user_version", |row| row.get(0))
            .unwrap();
        assert_eq!(version, 1);
    }
    let mut store = ExperienceStore::open(&path).unwrap();
    assert_eq!(store.schema_version().unwrap(), LATEST_VERSION);
    assert_eq!(
        export_text(&store),
        "{\"id\":1,\"action\":\"grip\",\"args\":[\"nao\"],\"outcome\":\"succeeded\",\"observed\":{\"(hwangle nao)\":-4.0},\"time\":5.0}\n"
    );
    // The tables of the later migrations work.
    let version = store
        .create_kb_version(None, &bounds(&[("(maxdis grp)", 27.0)]), "after migration")
        .unwrap();
    store
        .insert_execution(&Execution {
            kb_version: Some(version),
            probe: false,
            ..grip(Outcome::Failed, 26.0, -5.0)
        })
        .unwrap();
    store.check_integrity().unwrap();
    // The execution stored before version 6 has no key; later ones do.
    let keys: Vec<Option<String>> = store
        .conn
        .query(
            "SELECT idempotency_key FROM executions ORDER BY id",
            db::params![],
            |row| row.get(0),
        )
        .unwrap();
    assert_eq!(keys.len(), 2);
    assert_eq!(keys[0], None);
    assert!(
        keys[1].as_ref().is_some_and(|it| it.len() == 32),
        "{keys:?}"
    );
}

#[test]
fn newer_schema_is_refused() {
    let dir = TempDir::new("newer");
    let path = dir.file("future.db");
    drop(ExperienceStore::open(&path).unwrap());
    let conn = rusqlite::Connection::open(&path).unwrap();
    conn.pragma_update(None, "user_version", LATEST_VERSION + 5)
        .unwrap();
    drop(conn);
    let err = ExperienceStore::open(&path).err().unwrap();
    assert_eq!(
        err.to_string(),
        format!(
            "experience store {} has schema version {}, newer than the {LATEST_VERSION} this program knows; upgrade pddl-refine",
            path.display(),
            LATEST_VERSION + 5
        )
    );
}

fn concurrent_first_opens_migrate_once() {
    let dir = TempDir::new("concurrent");
    let path = fresh_location(&dir.0, "exp.db");
    let writers: Vec<_> = (0..4)
        .map(|_| {
            let path = path.clone();
            std::thread::spawn(move || {
                let mut store = ExperienceStore::open(&path).unwrap();
                store
                    .insert_execution(&grip(Outcome::Succeeded, 18.0, -5.0))
                    .unwrap();
            })
        })
        .collect();
    for writer in writers {
        writer.join().unwrap();
    }
    let store = ExperienceStore::open(&path).unwrap();
    assert_eq!(
        store.executions(&ExecutionFilter::default()).unwrap().len(),
        4
    );
    assert_eq!(store.schema_version().unwrap(), LATEST_VERSION);
}

#[test]
fn missing_directory_gives_an_open_error() {
    let dir = TempDir::new("missing");
    let path = dir.file("no/such/dir/exp.db");
    let err = ExperienceStore::open(&path).err().unwrap();
    assert!(matches!(err, StoreError::Open { .. }), "{err:?}");
    assert!(
        err.to_string().starts_with(&format!(
            "cannot open experience store {}: ",
            path.display()
        )),
        "{err}"
    );
}

// Crash safety.

const CRASH_CHILD_ENV: &str = "ADKRA_STORE_CRASH_CHILD";

/// Not a test on its own: when the crash test re-runs this binary with
/// `CRASH_CHILD_ENV` set, this writes to the store in a loop until killed,
/// printing each id after its commit.
#[test]
fn crash_child_writer() {
    let Some(path) = std::env::var_os(CRASH_CHILD_ENV) else {
        return;
    };
    let mut store = ExperienceStore::open(path).unwrap();
    let mut parent = store
        .create_kb_version(None, &bounds(&[("(maxdis grp)", 1000.0)]), "initial")
        .unwrap();
    let mut out = std::io::stdout().lock();
    for n in 0..100_000_u32 {
        // Many observations per execution keep the child inside transactions
        // most of the time, so the kill tends to land mid-write.
        let observed: Vec<(String, f64)> = (0..50)
            .map(|i| (format!("(f{i} nao)"), f64::from(n)))
            .collect();
        let observed: Vec<(&str, f64)> = observed
            .iter()
            .map(|(key, value)| (key.as_str(), *value))
            .collect();
        let id = store
            .insert_execution(&execution("grip", &["nao"], Outcome::Failed, &observed))
            .unwrap();
        if writeln!(out, "committed execution {id}").is_err() {
            return;
        }
        let old_value = store.kb_version(parent).unwrap().bounds["(maxdis grp)"];
        let spec = maxdis_refinement(Some(old_value), old_value - 1.0, Some(id));
        let applied = store.apply_refinement(parent, &spec, "child").unwrap();
        parent = applied.kb_version;
        if writeln!(
            out,
            "committed refinement {} {}",
            applied.refinement, applied.kb_version
        )
        .is_err()
        {
            return;
        }
    }
}

/// What the crash child reported as committed.
#[derive(Default)]
struct Committed {
    executions: Vec<ExecutionId>,
    refinements: Vec<(RefinementId, KbVersionId)>,
}

impl Committed {
    fn record(&mut self, line: &str) {
        let words: Vec<&str> = line.split_whitespace().collect();
        match words.as_slice() {
            ["committed", "execution", id] => {
                self.executions.push(ExecutionId(id.parse().unwrap()))
            }
            ["committed", "refinement", refinement, kb_version] => self.refinements.push((
                RefinementId(refinement.parse().unwrap()),
                KbVersionId(kb_version.parse().unwrap()),
            )),
            _ => {} // the test harness's own output
        }
    }
}

fn killed_writer_loses_no_commit_and_leaves_no_half_refinement() {
    const N_BEFORE_KILL: usize = 20;
    let dir = TempDir::new("crash");
    let path = fresh_location(&dir.0, "exp.db");
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args([
            "store::tests::crash_child_writer",
            "--exact",
            "--nocapture",
            "--test-threads=1",
            "-q",
        ])
        .env(CRASH_CHILD_ENV, &path)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    let mut committed = Committed::default();
    for line in lines.by_ref() {
        committed.record(&line.unwrap());
        if committed.executions.len() >= N_BEFORE_KILL {
            break;
        }
    }
    child.kill().unwrap(); // SIGKILL: no destructor, no rollback, no flush
    child.wait().unwrap();
    // Lines the child printed before it died were committed too.
    for line in lines {
        committed.record(&line.unwrap());
    }
    assert!(
        committed.executions.len() >= N_BEFORE_KILL,
        "the child stopped early: {:?}",
        committed.executions
    );

    let store = ExperienceStore::open(&path).unwrap();
    store.check_integrity().unwrap();
    let executions = store.executions(&ExecutionFilter::default()).unwrap();
    for id in &committed.executions {
        assert!(
            executions.iter().any(|it| it.id == Some(*id)),
            "committed execution {id} is missing"
        );
    }
    for execution in &executions {
        assert_eq!(
            execution.observed.len(),
            50,
            "execution {:?} is half-written",
            execution.id
        );
    }
    let refinements = store.refinements().unwrap();
    for (refinement, kb_version) in &committed.refinements {
        let stored = refinements
            .iter()
            .find(|it| it.id == *refinement)
            .expect("committed refinement missing");
        assert_eq!(stored.kb_version, Some(*kb_version));
    }
    // Every refinement has its version holding the new value, and every
    // version after the first was made by exactly one refinement.
    let versions = store.kb_versions().unwrap();
    for refinement in &refinements {
        let version = versions
            .iter()
            .find(|it| Some(it.id) == refinement.kb_version)
            .expect("refinement without its KB version");
        assert_eq!(version.bounds["(maxdis grp)"], refinement.spec.new_value);
    }
    assert_eq!(versions.len(), refinements.len() + 1);
}

fn the_versions_of_a_learned_line_say_which_part_they_are() {
    let mut store = fresh_store();
    let initial = store
        .create_kb_version(None, &BTreeMap::new(), "empty")
        .unwrap();
    let spec = |bound: &str, value: f64| RefinementSpec {
        bound: bound.into(),
        ..maxdis_refinement(None, value, None)
    };
    let applied = store
        .apply_refinements(
            initial,
            &[spec("(c0 grip)", -60.0), spec("(c1 grip)", 2.5)],
            "learned line",
        )
        .unwrap();
    let notes: Vec<String> = applied
        .iter()
        .map(|it| store.kb_version(it.kb_version).unwrap().note)
        .collect();
    assert_eq!(
        notes,
        ["learned line (part 1 of 2)", "learned line (part 2 of 2)"]
    );
    // Only the last holds the whole line, and only it may be reverted to.
    assert_eq!(
        store.kb_version(applied[1].kb_version).unwrap().bounds,
        bounds(&[("(c0 grip)", -60.0), ("(c1 grip)", 2.5)])
    );
    let (part, whole) = (applied[0].kb_version, applied[1].kb_version);
    assert_eq!(
        store.revert_to(part).unwrap_err().to_string(),
        format!("KB version {part} holds only part of a learned precondition: revert to KB version {whole}, which holds all of it, or to one before")
    );
    store.revert_to(whole).unwrap();
    store.revert_to(initial).unwrap();
    store.check_integrity().unwrap();
}

// Exploration probes and fitted refinements (schema 5).

fn a_probe_round_trips_through_export_and_import() {
    let mut store = fresh_store();
    let mut probe = grip(Outcome::Failed, 23.4, -2.0);
    probe.probe = true;
    store
        .insert_execution(&grip(Outcome::Succeeded, 20.0, -2.0))
        .unwrap();
    let id = store.insert_execution(&probe).unwrap();
    assert!(store.execution(id).unwrap().probe);
    let exported = export_text(&store);
    let lines: Vec<&str> = exported.lines().collect();
    assert!(
        !lines[0].contains("probe"),
        "an ordinary execution says nothing"
    );
    assert!(lines[1].contains(r#""probe":true"#), "{}", lines[1]);

    let mut copy = fresh_store();
    copy.import_jsonl(BufReader::new(exported.as_bytes()))
        .unwrap();
    let imported = copy.executions(&ExecutionFilter::default()).unwrap();
    assert_eq!(
        imported.iter().map(|it| it.probe).collect::<Vec<_>>(),
        [false, true]
    );
    assert_eq!(export_text(&copy), exported);
}

fn a_fitted_refinement_keeps_its_interval_and_noise() {
    let mut store = fresh_store();
    let initial = store
        .create_kb_version(None, &bounds(&[("(maxdis grp)", 27.0)]), "initial")
        .unwrap();
    let fit = FitRecord {
        interval: (22.6, 23.5),
        noise_sd: 0.45,
    };
    let spec = RefinementSpec {
        fit: Some(fit),
        ..maxdis_refinement(Some(27.0), 22.3, None)
    };
    let applied = store.apply_refinement(initial, &spec, "fit").unwrap();
    assert_eq!(
        store.refinement(applied.refinement).unwrap().spec.fit,
        Some(fit)
    );
    let plain = store
        .apply_refinement(
            applied.kb_version,
            &maxdis_refinement(Some(22.3), 22.0, None),
            "plain",
        )
        .unwrap();
    assert_eq!(store.refinement(plain.refinement).unwrap().spec.fit, None);
    let bad = RefinementSpec {
        fit: Some(FitRecord {
            interval: (f64::NAN, 1.0),
            noise_sd: 0.1,
        }),
        ..maxdis_refinement(Some(22.0), 21.0, None)
    };
    assert!(store
        .apply_refinement(plain.kb_version, &bad, "bad")
        .is_err());
}

/// The crash child killed at 20 points, each after a different number of
/// commits and a different pause, all on one store: after every kill the
/// store holds every commit the child reported, whole, and no half-applied
/// refinement.
fn a_writer_killed_at_twenty_points_loses_no_commit() {
    let dir = TempDir::new("crash-twenty");
    let path = fresh_location(&dir.0, "exp.db");
    let mut committed = Committed::default();
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    for _kill in 0..20 {
        let n_before_kill = committed.executions.len() + 1 + (next() % 6) as usize;
        let pause = std::time::Duration::from_micros(next() % 3000);
        let mut child = Command::new(std::env::current_exe().unwrap())
            .args([
                "store::tests::crash_child_writer",
                "--exact",
                "--nocapture",
                "--test-threads=1",
                "-q",
            ])
            .env(CRASH_CHILD_ENV, &path)
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
        for line in lines.by_ref() {
            committed.record(&line.unwrap());
            if committed.executions.len() >= n_before_kill {
                break;
            }
        }
        std::thread::sleep(pause);
        child.kill().unwrap();
        child.wait().unwrap();
        for line in lines {
            committed.record(&line.unwrap());
        }

        let store = ExperienceStore::open(&path).unwrap();
        store.check_integrity().unwrap();
        let executions = store.executions(&ExecutionFilter::default()).unwrap();
        for id in &committed.executions {
            assert!(
                executions.iter().any(|it| it.id == Some(*id)),
                "committed execution {id} is missing"
            );
        }
        assert!(
            executions.iter().all(|it| it.observed.len() == 50),
            "half-written"
        );
        let refinements = store.refinements().unwrap();
        let versions = store.kb_versions().unwrap();
        for (refinement, kb_version) in &committed.refinements {
            let stored = refinements.iter().find(|it| it.id == *refinement);
            assert_eq!(stored.and_then(|it| it.kb_version), Some(*kb_version));
        }
        for refinement in &refinements {
            let version = versions
                .iter()
                .find(|it| Some(it.id) == refinement.kb_version)
                .expect("refinement without its KB version");
            assert_eq!(version.bounds["(maxdis grp)"], refinement.spec.new_value);
        }
        // Every version but each run's first was made by one refinement.
        let n_derived = versions.iter().filter(|it| it.parent.is_some()).count();
        assert_eq!(n_derived, refinements.len());
    }
    assert!(
        committed.executions.len() >= 20,
        "{:?}",
        committed.executions
    );
}
