//! Constructs the planner rejects, and input errors.

use crate::support::parse;
use planner::{ground, GroundError};

#[test]
fn continuous_effects_of_durative_actions_are_unsupported() {
    let domain = r#"
(define (domain d) (:requirements :durative-actions :continuous-effects :numeric-fluents)
  (:functions (x))
  (:durative-action a :parameters () :duration (= ?duration 1)
    :condition (at start (< (x) 1)) :effect (increase (x) (* #t 1))))"#;
    let problem = "(define (problem q) (:domain d) (:init (= (x) 0)) (:goal (> (x) 0)))";
    let (domain, problem) = parse(domain, problem);
    match ground(&domain, &problem) {
        Err(GroundError::Unsupported { construct, span }) => {
            assert!(construct.contains("continuous"), "{construct}");
            assert!(!span.is_synthetic());
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn an_instance_whose_writes_conflict_is_inapplicable() {
    // `(f ?a)` and `(f ?b)` meet only where both name one object: that
    // instance fails in every state (as the validator judges the step),
    // the others apply.
    let domain = r#"
(define (domain d) (:requirements :numeric-fluents)
  (:functions (f ?o))
  (:predicates (done))
  (:action a :parameters (?a ?b) :effect (and (done) (assign (f ?a) 1) (assign (f ?b) 2))))"#;
    let problem = "(define (problem q) (:domain d) (:objects x y) (:init (= (f x) 0) (= (f y) 0)) (:goal (done)))";
    let (domain, problem) = parse(domain, problem);
    let task = ground(&domain, &problem).expect("grounds");
    let mut names: Vec<String> = task
        .ops
        .iter()
        .map(|op| {
            let args: Vec<&str> = op
                .args
                .iter()
                .map(|it| task.object_names[*it as usize].as_str())
                .collect();
            format!(
                "({} {})",
                task.action_names[op.action as usize],
                args.join(" ")
            )
        })
        .collect();
    names.sort();
    assert_eq!(names, vec!["(a x y)", "(a y x)"]);
}

#[test]
fn undefined_predicates_are_reported() {
    let domain = "(define (domain d) (:predicates (p)) (:action a :parameters () :effect (q)))";
    let problem = "(define (problem q) (:domain d) (:init) (:goal (p)))";
    let domain = pddl_parse::parse_domain(domain, pddl_parse::FileId(0)).tree;
    let problem = pddl_parse::parse_problem(problem, pddl_parse::FileId(1)).tree;
    assert!(matches!(
        ground(&domain, &problem),
        Err(GroundError::Undefined {
            kind: "predicate",
            ..
        })
    ));
}
