//! The refine procedure on one bound: successes at 1 and 4, a failure at 7
//! with the bound at 9; the paper's learner moves it to 6.

use std::path::{Path, PathBuf};

use adkra::store::ExperienceStore;

use crate::refine::{self, Destination, Failure, Outputs};

const DOMAIN: &str = "(define (domain d) (:functions (x) (b))
  (:action act :parameters () :precondition (< (x) (b)) :effect (and)))
";
const PROBLEM: &str =
    "(define (problem p) (:domain d) (:init (= (x) 0) (= (b) 9)) (:goal (and)))\n";
const EXPERIENCE: &str = r#"{"action": "act", "args": [], "outcome": "succeeded", "observed": {"(x)": 1}}
{"action": "act", "args": [], "outcome": "succeeded", "observed": {"(x)": 4}}
{"action": "act", "args": [], "outcome": "failed", "observed": {"(x)": 7}}
"#;

/// A fresh folder with the domain, the problem and a store of the three
/// executions.
fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("driver-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("domain.pddl"), DOMAIN).unwrap();
    std::fs::write(dir.join("p.pddl"), PROBLEM).unwrap();
    let mut store = ExperienceStore::open(dir.join("exp.db")).unwrap();
    store.import_jsonl(EXPERIENCE.as_bytes()).unwrap();
    dir
}

fn refine_once(dir: &Path, outputs: Option<&Outputs>) -> refine::Refined {
    refine_with(dir, outputs, adkra::LearnerKind::Paper)
}

fn refine_with(
    dir: &Path,
    outputs: Option<&Outputs>,
    learner: adkra::LearnerKind,
) -> refine::Refined {
    let domain = pddl_parse::parse_domain(DOMAIN, pddl_parse::FileId(0)).tree;
    let problem = pddl_parse::parse_problem(PROBLEM, pddl_parse::FileId(1)).tree;
    let store_path = dir.join("exp.db");
    let mut notices = Vec::new();
    let mut notice = |line: String| notices.push(line);
    let mut store = refine::open_store(&store_path, outputs, &mut notice).unwrap();
    let mut config = adkra::Config::from_json(r#"{"observed": ["x"]}"#).unwrap();
    config.learner = learner;
    let request = refine::Request {
        store_path: &store_path,
        domain,
        problem,
        domain_text: DOMAIN,
        problem_text: PROBLEM,
        config,
        outputs,
    };
    let res = refine::run(&mut store, request, &mut notice).unwrap();
    assert!(notices.is_empty(), "{notices:?}");
    res
}

fn n_kb_versions(dir: &Path) -> usize {
    let store = ExperienceStore::open_read_only(dir.join("exp.db")).unwrap();
    store.kb_versions().unwrap().len()
}

#[test]
fn a_dry_run_refines_but_stores_and_writes_nothing() {
    let dir = folder("dry");
    let refined = refine_once(&dir, None);
    assert!(
        refined.texts.problem.contains("(= (b) 6)"),
        "{}",
        refined.texts.problem
    );
    assert_eq!(n_kb_versions(&dir), 0);
    assert_eq!(refined.json(None)["problem"], serde_json::Value::Null);
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|it| it.unwrap().file_name().into_string().unwrap())
        .filter(|it| it.ends_with(".pddl"))
        .collect();
    names.sort();
    assert_eq!(names, ["domain.pddl", "p.pddl"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_committed_run_stores_the_kb_versions_with_the_files() {
    let dir = folder("commit");
    let outputs = refine::output_paths(
        &dir.join("domain.pddl"),
        &dir.join("p.pddl"),
        Destination::Beside,
        &dir.join("exp.db"),
        None,
    )
    .unwrap();
    assert_eq!(outputs.problem, dir.join("p.refined.pddl"));
    let refined = refine_once(&dir, Some(&outputs));
    let written = std::fs::read_to_string(&outputs.problem).unwrap();
    assert_eq!(written, refined.texts.problem);
    assert!(n_kb_versions(&dir) >= 2, "the input and the refinement");
    let store = ExperienceStore::open_read_only(dir.join("exp.db")).unwrap();
    assert!(store.pending_renames().unwrap().is_empty());
    assert_eq!(
        refined.json(Some(&outputs))["problem"],
        outputs.problem.display().to_string()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn outputs_that_are_inputs_are_refused_before_anything_runs() {
    let dir = folder("outputs");
    let (domain, problem, store) = (
        dir.join("domain.pddl"),
        dir.join("p.pddl"),
        dir.join("exp.db"),
    );
    let into_inputs =
        refine::output_paths(&domain, &problem, Destination::OutDir(&dir), &store, None);
    assert!(
        matches!(&into_inputs, Err(Failure::Usage(message)) if message.contains("it is the input")),
        "{into_inputs:?}"
    );
    let same = refine::output_paths(&domain, &domain, Destination::InPlace, &store, None);
    assert!(matches!(same, Err(Failure::Usage(_))), "{same:?}");
    let missing = refine::open_store(&dir.join("absent.db"), None, &mut |_| {});
    assert!(
        matches!(&missing, Err(Failure::Input(message)) if message.contains("no experience store there")),
        "{}",
        missing.err().map(|it| it.to_string()).unwrap_or_default()
    );
    assert_eq!(n_kb_versions(&dir), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

fn beside(dir: &Path) -> Outputs {
    refine::output_paths(
        &dir.join("domain.pddl"),
        &dir.join("p.pddl"),
        Destination::Beside,
        &dir.join("exp.db"),
        None,
    )
    .unwrap()
}

fn history(dir: &Path) -> adkra::store::History {
    let store = ExperienceStore::open_read_only(dir.join("exp.db")).unwrap();
    store.history().unwrap()
}

fn statuses(history: &adkra::store::History) -> Vec<&'static str> {
    history
        .refinements
        .iter()
        .map(|it| it.status.as_str())
        .collect()
}

#[test]
fn refining_again_over_the_same_experience_stores_nothing_new() {
    let dir = folder("again");
    let outputs = beside(&dir);
    let first = refine_once(&dir, Some(&outputs));
    let stored = history(&dir);
    assert_eq!(statuses(&stored), ["temporary"]);
    let second = refine_once(&dir, Some(&outputs));
    assert_eq!(history(&dir), stored);
    assert_eq!(second.kb_version, first.kb_version);
    assert_eq!(second.texts, first.texts);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_success_after_a_refine_confirms_the_stored_refinement_in_its_row() {
    let dir = folder("confirm");
    let outputs = beside(&dir);
    let first = refine_once(&dir, Some(&outputs));
    let before = history(&dir);
    let mut store = ExperienceStore::open(dir.join("exp.db")).unwrap();
    let success =
        r#"{"action": "act", "args": [], "outcome": "succeeded", "observed": {"(x)": 5}}"#;
    store.import_jsonl(success.as_bytes()).unwrap();
    drop(store);
    let second = refine_once(&dir, Some(&outputs));
    let after = history(&dir);
    assert_eq!(statuses(&after), ["confirmed"]);
    assert_eq!(after.versions.len(), before.versions.len());
    assert_eq!(after.refinements[0].id, before.refinements[0].id);
    assert_eq!(second.kb_version, first.kb_version);
    // A third run over the same experience finds it all stored.
    refine_once(&dir, Some(&outputs));
    assert_eq!(history(&dir), after);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn another_learner_branches_from_the_stored_input_version() {
    let dir = folder("branch");
    let outputs = beside(&dir);
    refine_once(&dir, Some(&outputs));
    let before = history(&dir);
    let input = before.versions[0].id;
    let second = refine_with(&dir, Some(&outputs), adkra::LearnerKind::Estimate);
    let after = history(&dir);
    // The paper's row stays as it was; the estimate is a new row whose
    // version derives from the same input version, not from the paper's.
    assert_eq!(after.refinements[0], before.refinements[0]);
    assert_eq!(after.refinements.len(), 2);
    let made = after.refinements[1].kb_version.unwrap();
    let version = after.versions.iter().find(|it| it.id == made).unwrap();
    assert_eq!(version.parent, Some(input));
    assert_eq!(second.kb_version, Some(made.0));
    assert_eq!(after.versions.len(), before.versions.len() + 1);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_deleted_success_makes_a_new_refinement_beside_the_stored_one() {
    let dir = folder("deleted");
    let outputs = beside(&dir);
    refine_once(&dir, Some(&outputs));
    let before = history(&dir);
    let mut store = ExperienceStore::open(dir.join("exp.db")).unwrap();
    // The success at 4, the failure's nearest neighbour in the first run.
    store
        .delete_executions(&[adkra::experience::ExecutionId(2)])
        .unwrap();
    drop(store);
    let second = refine_once(&dir, Some(&outputs));
    let after = history(&dir);
    assert_eq!(after.refinements[0], before.refinements[0]);
    let [_, new] = &after.refinements[..] else {
        panic!("{:?}", after.refinements)
    };
    assert_ne!(new.spec, before.refinements[0].spec);
    let made = after
        .versions
        .iter()
        .find(|it| Some(it.id) == new.kb_version);
    assert_eq!(made.unwrap().parent, Some(before.versions[0].id));
    assert_eq!(second.kb_version, new.kb_version.map(|it| it.0));
    std::fs::remove_dir_all(&dir).unwrap();
}
