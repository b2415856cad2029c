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
fn assigning_twice_is_an_input_error() {
    let domain = r#"
(define (domain d) (:requirements :numeric-fluents)
  (:functions (x))
  (:action a :parameters () :effect (and (assign (x) 1) (assign (x) 2))))"#;
    let problem = "(define (problem q) (:domain d) (:init (= (x) 0)) (:goal (> (x) 0)))";
    let (domain, problem) = parse(domain, problem);
    assert!(matches!(
        ground(&domain, &problem),
        Err(GroundError::DoubleAssignment { .. })
    ));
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
