//! Effects whose amount is a fluent (`(increase (value) (rate))`): the
//! relaxation counts such an action as helping only where its amount is
//! positive, and otherwise makes raising the amount part of the relaxed
//! plan, so the search sees the way up instead of a plateau.

use crate::support::parse;
use planner::heuristic::Heuristic;
use planner::state::State;
use planner::{ground, solve, HeuristicKind, OpId, Status, Task};

const DOMAIN: &str = "(define (domain rate) (:requirements :numeric-fluents)
  (:functions (value) (rate))
  (:action bump :parameters ()
    :precondition (<= (+ (value) (rate)) 10)
    :effect (increase (value) (rate)))
  (:action faster :parameters ()
    :precondition (< (rate) 3)
    :effect (increase (rate) 1))
  (:action slower :parameters ()
    :precondition (> (rate) 0)
    :effect (decrease (rate) 1)))";

fn problem(rate: u32) -> String {
    format!(
        "(define (problem p) (:domain rate)
           (:init (= (value) 0) (= (rate) {rate})) (:goal (>= (value) 4)))"
    )
}

fn name(task: &Task, op: OpId) -> &str {
    &task.action_names[task.ops[op.0 as usize].action as usize]
}

/// hmrp's value in the initial state and its helpful actions, by name.
fn hmrp_at_init(rate: u32) -> (Option<f64>, Vec<String>) {
    let (domain, problem) = parse(DOMAIN, &problem(rate));
    let task = ground(&domain, &problem).expect("grounds");
    let mut heuristic = Heuristic::new(&task, HeuristicKind::Hmrp, true);
    let mut helpful = Vec::new();
    let value = heuristic.evaluate(&task, &State::initial(&task), Some(&mut helpful));
    let mut names: Vec<String> = helpful.iter().map(|&op| name(&task, op).into()).collect();
    names.sort();
    (value, names)
}

#[test]
fn an_effect_with_no_amount_yet_needs_its_amount_raised_first() {
    // At rate 0, `bump` changes nothing: the relaxed plan raises the rate
    // once, then bumps at that rate 1 four times (not once: a state at
    // rate 0 must not look closer to the goal than one at rate 1).
    let (value, helpful) = hmrp_at_init(0);
    assert_eq!(value, Some(5.0));
    assert_eq!(hmrp_at_init(1).0, Some(4.0));
    assert!(helpful.contains(&"faster".to_owned()), "{helpful:?}");
}

#[test]
fn an_effect_with_a_positive_amount_repeats_to_cover_the_deficit() {
    // At rate 2, two bumps cover the deficit of 4; the rate needs no
    // raising.
    let (value, helpful) = hmrp_at_init(2);
    assert_eq!(value, Some(2.0));
    assert_eq!(helpful, ["bump"]);
}

#[test]
fn every_heuristic_plans_through_a_rate_that_starts_at_zero() {
    let (domain, problem) = parse(DOMAIN, &problem(0));
    for config in crate::support::configs() {
        match solve(&domain, &problem, &config).status {
            Status::Solved { plan, .. } => {
                let report = planner::validate::validate(&domain, &problem, &plan);
                assert!(
                    report.is_valid(),
                    "{}: {report}",
                    crate::support::label(&config)
                );
            }
            other => panic!("{}: {other:?}", crate::support::label(&config)),
        }
    }
}
