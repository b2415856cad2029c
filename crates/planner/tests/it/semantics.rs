//! The numeric semantics (`planner::numeric`) on single steps.

use crate::support::parse;
use planner::state::{is_goal, successor, State};
use planner::{ground, OpId, Task};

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

fn initially_goal(init: &str, goal: &str) -> bool {
    let problem = format!("(define (problem t) (:domain tol) (:init {init}) (:goal {goal}))");
    let task = task(TOLERANCE, &problem);
    is_goal(&task, &State::initial(&task))
}

#[test]
fn comparisons_are_exact_up_to_rounding() {
    assert!(!initially_goal("(= (x) 0.99999)", "(>= (x) 1)"));
    assert!(!initially_goal("(= (x) 1)", "(> (x) 1)"));
    assert!(!initially_goal("(= (x) 1)", "(< (x) 1)"));
    assert!(initially_goal("(= (x) 1)", "(<= (x) 1)"));
    assert!(!initially_goal("(= (x) 1.0001)", "(= (x) 1)"));
    assert!(initially_goal("(= (x) 1)", "(not (< (x) 1))"));
    // 0.1 + 0.2 is 0.30000000000000004 in floats, 0.3 in the task's terms.
    assert!(initially_goal(
        "(= (x) 0.3) (= (u) 0.1)",
        "(= (x) (+ (u) 0.2))"
    ));
    assert!(!initially_goal(
        "(= (x) 0.3) (= (u) 0.1)",
        "(> (x) (+ (u) 0.2))"
    ));
}

#[test]
fn three_increases_of_a_tenth_reach_three_tenths() {
    let domain = "(define (domain t) (:requirements :numeric-fluents) (:functions (x))
        (:action tenth :parameters () :effect (increase (x) 0.1)))";
    for (goal, length) in [("(= (x) 0.3)", 3), ("(> (x) 0.3)", 4), ("(>= (x) 0.3)", 3)] {
        let problem = format!("(define (problem t) (:domain t) (:init (= (x) 0)) (:goal {goal}))");
        let (domain, problem) = parse(domain, &problem);
        let config = planner::Config {
            engine: planner::Engine::AStar(planner::AStar {
                heuristic: planner::HeuristicKind::Blind,
                ..planner::AStar::default()
            }),
            ..planner::Config::default()
        };
        let outcome = planner::solve(&domain, &problem, &config);
        let planner::Status::Solved { plan, .. } = outcome.status else {
            panic!("{goal}: {:?}", outcome.status);
        };
        assert_eq!(plan.steps.len(), length, "{goal}");
    }
}

#[test]
fn reading_an_undefined_fluent_is_false() {
    let problem =
        "(define (problem t) (:domain tol) (:init (= (x) 0)) (:goal (or (>= (u) 0) (< (u) 0))))";
    let (domain, problem) = parse(TOLERANCE, problem);
    let outcome = planner::solve(&domain, &problem, &planner::Config::default());
    assert_eq!(outcome.status, planner::Status::Unsolvable);
}

/// An `increase` of a fluent `:init` never sets starts it from 0, as VAL
/// and our validator read it, so the goal is three steps away: every
/// heuristic took the goal's unknown distance for an unreachable one and
/// the planner said "proved unsolvable" (found by the Python engine's UP
/// harness).
#[test]
fn a_goal_on_a_fluent_increased_from_no_value_is_reached() {
    let domain = "(define (domain unset) (:requirements :numeric-fluents)
      (:functions (x))
      (:action inc :parameters () :effect (increase (x) 1)))";
    let problem = "(define (problem u) (:domain unset) (:init) (:goal (>= (x) 3)))";
    let (domain, problem) = parse(domain, problem);
    for heuristic in [
        planner::HeuristicKind::Hmrp,
        planner::HeuristicKind::Hadd,
        planner::HeuristicKind::Hmax,
    ] {
        let config = planner::Config {
            engine: planner::Engine::AStar(planner::AStar {
                heuristic,
                ..planner::AStar::default()
            }),
            ..planner::Config::default()
        };
        let outcome = planner::solve(&domain, &problem, &config);
        let planner::Status::Solved { plan, .. } = outcome.status else {
            panic!("{heuristic:?}: {:?}", outcome.status);
        };
        assert_eq!(plan.steps.len(), 3, "{heuristic:?}");
        let report = planner::validate::validate(&domain, &problem, &plan);
        assert!(report.is_valid(), "{report}");
    }
    let outcome = planner::solve(&domain, &problem, &planner::Config::default());
    assert!(
        matches!(outcome.status, planner::Status::Solved { .. }),
        "{:?}",
        outcome.status
    );
}
