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
    let domain = pddl_parse::parse_domain(DOMAIN, pddl_parse::FileId(0)).tree;
    let problem = pddl_parse::parse_problem(PROBLEM, pddl_parse::FileId(1)).tree;
    let store_path = dir.join("exp.db");
    let mut notices = Vec::new();
    let mut notice = |line: String| notices.push(line);
    let mut store = refine::open_store(&store_path, outputs, &mut notice).unwrap();
    let mut config = adkra::Config::from_json(r#"{"observed": ["x"]}"#).unwrap();
    config.learner = adkra::LearnerKind::Paper;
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
