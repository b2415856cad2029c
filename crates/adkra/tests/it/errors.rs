//! Bad experience gets clear errors.

use adkra::experience::parse_json_line;
use adkra::{Adkra, AdkraError, Config, Event};

use crate::{parse, workspace};

fn engine() -> Adkra {
    let root = workspace().join("corpus/nao-kitchen");
    let domain = std::fs::read_to_string(root.join("domain.pddl")).unwrap();
    let problem = std::fs::read_to_string(root.join("faults/distance.pddl")).unwrap();
    let (domain, problem) = parse(&domain, &problem);
    Adkra::new(domain, problem, Config::default()).unwrap()
}

fn observe(engine: &mut Adkra, line: &str) -> Result<Vec<Event>, AdkraError> {
    engine
        .observe(&parse_json_line(line).unwrap())
        .map(|step| step.events)
}

#[test]
fn unknown_action_is_an_error() {
    let err = observe(
        &mut engine(),
        r#"{"action": "pour", "args": [], "outcome": "failed", "observed": {}}"#,
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "execution of `pour`, but the domain has no action `pour`"
    );
}

#[test]
fn wrong_arity_is_an_error() {
    let err = observe(
        &mut engine(),
        r#"{"action": "grip", "args": ["nao"], "outcome": "failed", "observed": {}}"#,
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "execution of `grip` has 1 arguments, but the action has 5 parameters"
    );
    let err = observe(
        &mut engine(),
        r#"{"action": "grip", "args": ["nao", "redcup", "wp2", "wp1", "grp"], "outcome": "failed", "observed": {"(hwangle nao wp1)": 3}}"#,
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "observed fluent `(hwangle nao wp1)`: `hwangle` takes 1 arguments, 2 given"
    );
    let err = observe(
        &mut engine(),
        r#"{"action": "grip", "args": ["nao", "redcup", "wp2", "wp1", "grp"], "outcome": "failed", "observed": {"(speed nao)": 3}}"#,
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "observed fluent `(speed nao)`: the domain declares no function `speed`"
    );
}

#[test]
fn a_failure_with_empty_training_data_is_not_refined() {
    let events = observe(
        &mut engine(),
        r#"{"action": "grip", "args": ["nao", "redcup", "wp2", "wp1", "grp"], "outcome": "failed", "observed": {"(dist_to wp2 wp1)": 25}}"#,
    )
    .unwrap();
    assert_eq!(
        events,
        [Event::NotRefined {
            execution: None,
            action: "grip".into(),
            reason: "no successful execution of `grip` yet: the training data is empty".into()
        }]
    );
}

#[test]
fn configured_relationships_are_stored_and_rank_masters_first() {
    let root = workspace().join("corpus/nao-kitchen");
    let domain_text = std::fs::read_to_string(root.join("domain.pddl")).unwrap();
    let problem_text = std::fs::read_to_string(root.join("faults/group.pddl")).unwrap();
    let line = |distance: i32, angle: i32, outcome: &str| {
        format!(
            r#"{{"action": "grip", "args": ["nao", "redcup", "wp2", "wp1", "grp"], "outcome": "{outcome}", "observed": {{"(dist_to wp2 wp1)": {distance}, "(hwangle nao)": {angle}}}}}"#
        ) + "\n"
    };
    // Both values of the failure are anomalous; the distance's gap to the
    // successes is the larger one.
    let jsonl = [
        line(18, -10, "succeeded"),
        line(20, -5, "succeeded"),
        line(24, -12, "failed"),
    ]
    .concat();
    let first_refined = |config: Config| {
        let run = crate::run(&domain_text, &problem_text, &jsonl, config);
        let relationships = run.store.relationships(Some("grip")).unwrap();
        (relationships.len(), run.engine.reports()[0].bound.clone())
    };
    assert_eq!(
        first_refined(Config::default()),
        (0, "(maxdis grp)".to_owned())
    );
    let config = Config::from_json(
        r#"{"relationships": [{"action": "grip", "master": "(hwangle ?r)", "slave": "( DIST_TO ?waypoint1 ?waypoint2 )"}]}"#,
    )
    .unwrap();
    // With the angle as the distance's master, the master is refined first.
    assert_eq!(first_refined(config), (1, "(minhwangle nao)".to_owned()));
}
