//! VAL semantics on single steps.

use crate::support::parse;
use planner::state::{is_goal, successor, State};
use planner::{ground, OpId, Task, EPSILON};

fn task(domain: &str, problem: &str) -> Task {
    let (domain, problem) = parse(domain, problem);
    ground(&domain, &problem).expect("grounds")
}

fn op_named(task: &Task, name: &str) -> OpId {
    let idx = task
        .ops
        .iter()
        .position(|op| task.action_names[op.action as usize] == name)
        .unwrap_or_else(|| panic!("no ground op {name}"));
    OpId(idx as u32)
}

fn value(task: &Task, state: &State, fluent: &str) -> f64 {
    let idx = task
        .fluent_names
        .iter()
        .position(|it| it == fluent)
        .expect("fluent");
    state.values[idx]
}

const SWAP: &str = r#"
(define (domain swap)
  (:requirements :numeric-fluents)
  (:predicates (p) (done))
  (:functions (x) (y) (z))
  (:action swap :parameters ()
    :effect (and (assign (x) (y)) (assign (y) (x))))
  (:action flip :parameters () :precondition (p)
    :effect (and (not (p)) (p) (done)))
  (:action divide :parameters ()
    :effect (increase (x) (/ 1 (z))))
  (:action touch :parameters () :effect (not (p))))
"#;

const SWAP_P: &str = r#"
(define (problem s) (:domain swap)
  (:init (p) (= (x) 1) (= (y) 2) (= (z) 0))
  (:goal (and (done) (>= (x) (y)))))
"#;

#[test]
fn right_hand_sides_read_the_pre_state() {
    let task = task(SWAP, SWAP_P);
    let init = State::initial(&task);
    let next = successor(&task, op_named(&task, "swap"), &init).expect("applicable");
    assert_eq!(value(&task, &next, "(x)"), 2.0);
    assert_eq!(value(&task, &next, "(y)"), 1.0);
}

#[test]
fn adds_win_over_deletes() {
    let task = task(SWAP, SWAP_P);
    let init = State::initial(&task);
    let next = successor(&task, op_named(&task, "flip"), &init).expect("applicable");
    let p = task
        .fact_names
        .iter()
        .position(|it| it == "(p)")
        .expect("(p)");
    assert!(next.has(p as u32));
}

#[test]
fn division_by_zero_makes_the_action_inapplicable() {
    let task = task(SWAP, SWAP_P);
    let init = State::initial(&task);
    assert_eq!(successor(&task, op_named(&task, "divide"), &init), None);
}

const TOLERANCE: &str = r#"
(define (domain tol)
  (:requirements :numeric-fluents)
  (:predicates (reached))
  (:functions (x) (u))
  (:action bump :parameters () :effect (increase (x) 1)))
"#;

#[test]
fn comparisons_use_the_documented_tolerance() {
    let below = format!(
        "(define (problem t) (:domain tol) (:init (= (x) {})) (:goal (>= (x) 1)))",
        1.0 - EPSILON / 2.0
    );
    let task = task(TOLERANCE, &below);
    assert!(is_goal(&task, &State::initial(&task)));
    let far = format!(
        "(define (problem t) (:domain tol) (:init (= (x) {})) (:goal (= (x) 1)))",
        1.0 - EPSILON * 2.0
    );
    let task = self::task(TOLERANCE, &far);
    assert!(!is_goal(&task, &State::initial(&task)));
}

#[test]
fn reading_an_undefined_fluent_is_false() {
    let problem =
        "(define (problem t) (:domain tol) (:init (= (x) 0)) (:goal (or (>= (u) 0) (< (u) 0))))";
    let (domain, problem) = parse(TOLERANCE, problem);
    let outcome = planner::solve(&domain, &problem, &planner::Config::default());
    assert_eq!(outcome.status, planner::Status::Unsolvable);
}
