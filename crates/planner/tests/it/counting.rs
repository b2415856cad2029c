//! Operator counting (`hlp`): a linear program over how often each action
//! runs, which sees that what an action consumes must be produced first.
//! Checked against hand-solved programs and, as a lower bound, against
//! the optimal plan lengths blind A* finds.

use crate::support::parse;
use planner::heuristic::Heuristic;
use planner::state::State;
use planner::{ground, solve, AStar, Config, Engine, Greedy, HelpfulMode, HeuristicKind, Status};

/// Goods bought at one market and sold at another: selling earns, but
/// only what was bought, and buying spends.
const DOMAIN: &str = "(define (domain trade) (:requirements :typing :numeric-fluents)
  (:types market)
  (:predicates (at ?m - market))
  (:functions (cash) (held) (price ?m - market))
  (:action go :parameters (?from ?to - market)
    :precondition (at ?from)
    :effect (and (not (at ?from)) (at ?to)))
  (:action buy :parameters (?m - market)
    :precondition (and (at ?m) (>= (cash) (price ?m)))
    :effect (and (increase (held) 1) (decrease (cash) (price ?m))))
  (:action sell :parameters (?m - market)
    :precondition (and (at ?m) (>= (held) 1))
    :effect (and (decrease (held) 1) (increase (cash) (price ?m)))))";

fn problem(cash: u32, held: u32, goal: u32) -> String {
    format!(
        "(define (problem p) (:domain trade) (:objects cheap dear - market)
           (:init (at cheap) (= (cash) {cash}) (= (held) {held})
                  (= (price cheap) 2) (= (price dear) 5))
           (:goal (>= (cash) {goal})))"
    )
}

fn hlp_at_init(problem_text: &str) -> Option<f64> {
    let (domain, problem) = parse(DOMAIN, problem_text);
    let task = ground(&domain, &problem).expect("grounds");
    let mut heuristic = Heuristic::new(&task, HeuristicKind::Hlp, true);
    heuristic.evaluate(&task, &State::initial(&task), None)
}

#[test]
fn earning_needs_buying_first() {
    // Each unit bought cheap and sold dear nets 3: a deficit of 6 needs
    // two purchases and two sales. A relaxation that ignores what buying
    // spends would see selling as the only step that matters.
    assert_eq!(hlp_at_init(&problem(4, 0, 10)), Some(4.0));
    // Counts are fractional. Goods already held only need selling: a
    // deficit of 6 is 6/5 sales at the dear market.
    let held = hlp_at_init(&problem(4, 2, 10)).expect("finite");
    assert!((held - 1.2).abs() < 1e-9, "{held}");
    // A deficit of 1 is a third of a round trip.
    let third = hlp_at_init(&problem(9, 0, 10)).expect("finite");
    assert!((third - 2.0 / 3.0).abs() < 1e-9, "{third}");
    assert_eq!(hlp_at_init(&problem(10, 0, 10)), Some(0.0));
}

fn optimal_length(problem_text: &str) -> Option<usize> {
    let (domain, problem) = parse(DOMAIN, problem_text);
    let config = Config {
        engine: Engine::AStar(AStar {
            heuristic: HeuristicKind::Blind,
            ..AStar::default()
        }),
        ..Config::default()
    };
    match solve(&domain, &problem, &config).status {
        Status::Solved { plan, .. } => Some(plan.steps.len()),
        _ => None,
    }
}

#[test]
fn the_optimum_never_exceeds_the_shortest_plan() {
    // Every action here has a constant net change and no conditional
    // effect, so the program is a relaxation of every plan.
    for (cash, held, goal) in [(4, 0, 10), (2, 0, 9), (7, 1, 15), (3, 3, 20), (5, 0, 5)] {
        let text = problem(cash, held, goal);
        let shortest = optimal_length(&text).expect("solvable");
        let estimate = hlp_at_init(&text).expect("finite");
        assert!(
            estimate <= shortest as f64 + 1e-9,
            "cash {cash}, held {held}, goal {goal}: hlp {estimate} > {shortest}"
        );
    }
}

#[test]
fn greedy_search_with_it_plans_validly() {
    let (domain, problem) = parse(DOMAIN, &problem(2, 0, 30));
    for helpful in [HelpfulMode::Off, HelpfulMode::Prune, HelpfulMode::DualQueue] {
        let config = Config {
            engine: Engine::Greedy(Greedy {
                heuristic: HeuristicKind::Hlp,
                helpful,
                ..Greedy::default()
            }),
            ..Config::default()
        };
        match solve(&domain, &problem, &config).status {
            Status::Solved { plan, .. } => {
                let report = planner::validate::validate(&domain, &problem, &plan);
                assert!(report.is_valid(), "{helpful:?}: {report}");
            }
            other => panic!("{helpful:?}: {other:?}"),
        }
    }
}

#[test]
fn a_task_without_numbers_falls_back_to_the_relaxed_plan() {
    // Only goal facts: the program would count them and nothing else
    // (1 here), so the value is hmrp's.
    let domain = "(define (domain d) (:predicates (p) (q))
      (:action a :parameters () :effect (p))
      (:action b :parameters () :precondition (p) :effect (q)))";
    let problem = "(define (problem p) (:domain d) (:init) (:goal (q)))";
    let (domain, problem) = parse(domain, problem);
    let task = ground(&domain, &problem).expect("grounds");
    let state = State::initial(&task);
    let hlp = Heuristic::new(&task, HeuristicKind::Hlp, true).evaluate(&task, &state, None);
    let hmrp = Heuristic::new(&task, HeuristicKind::Hmrp, true).evaluate(&task, &state, None);
    assert_eq!(hlp, hmrp);
    assert_eq!(hlp, Some(2.0));
}
