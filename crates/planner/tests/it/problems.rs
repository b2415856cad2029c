//! Small problems with known optimal costs, solved by every (search,
//! heuristic) pair; plans are replayed on the ground task.

use crate::support::{configs, label, parse};
use planner::replay::replay;
use planner::{ground, solve, Status};

struct Case {
    name: &'static str,
    domain: &'static str,
    problem: &'static str,
    /// `None` = unsolvable.
    optimal: Option<f64>,
}

const COUNTER: &str = r#"
(define (domain counter)
  (:requirements :numeric-fluents :action-costs)
  (:functions (x) (total-cost))
  (:action inc1 :parameters () :effect (and (increase (x) 1) (increase (total-cost) 1)))
  (:action inc3 :parameters () :effect (and (increase (x) 3) (increase (total-cost) 2))))
"#;

const COUNTER_P: &str = r#"
(define (problem c7) (:domain counter)
  (:init (= (x) 0) (= (total-cost) 0))
  (:goal (>= (x) 7))
  (:metric minimize (total-cost)))
"#;

const GRIPPER: &str = r#"
(define (domain gripper)
  (:requirements :typing :equality :negative-preconditions)
  (:types room ball)
  (:predicates (at-robby ?r - room) (at ?b - ball ?r - room) (holding ?b - ball) (busy))
  (:action move :parameters (?from ?to - room)
    :precondition (and (at-robby ?from) (not (= ?from ?to)))
    :effect (and (at-robby ?to) (not (at-robby ?from))))
  (:action pick :parameters (?b - ball ?r - room)
    :precondition (and (at ?b ?r) (at-robby ?r) (not (busy)))
    :effect (and (holding ?b) (busy) (not (at ?b ?r))))
  (:action drop :parameters (?b - ball ?r - room)
    :precondition (and (holding ?b) (at-robby ?r))
    :effect (and (at ?b ?r) (not (busy)) (not (holding ?b)))))
"#;

const GRIPPER_P: &str = r#"
(define (problem g2) (:domain gripper)
  (:objects a b - room b1 b2 - ball)
  (:init (at-robby a) (at b1 a) (at b2 a))
  (:goal (forall (?x - ball) (at ?x b))))
"#;

const LIGHTS: &str = r#"
(define (domain lights)
  (:requirements :typing :conditional-effects :universal-preconditions)
  (:types light)
  (:predicates (on ?l - light) (broken ?l - light))
  (:action switch :parameters (?l - light) :effect (on ?l))
  (:action all-on :parameters ()
    :effect (forall (?l - light) (when (not (broken ?l)) (on ?l)))))
"#;

const LIGHTS_P: &str = r#"
(define (problem l3) (:domain lights)
  (:objects l1 l2 l3 - light)
  (:init (broken l3))
  (:goal (and (on l1) (on l2))))
"#;

const DOORS: &str = r#"
(define (domain doors)
  (:requirements :disjunctive-preconditions :existential-preconditions)
  (:predicates (key ?k) (has ?k) (inside))
  (:action take :parameters (?k) :precondition (key ?k) :effect (has ?k))
  (:action enter :parameters ()
    :precondition (exists (?k) (and (key ?k) (has ?k)))
    :effect (inside))
  (:action force :parameters ()
    :precondition (imply (inside) (inside))
    :effect (and)))
"#;

const DOORS_P: &str = r#"
(define (problem d1) (:domain doors)
  (:objects ka kb)
  (:init (key kb))
  (:goal (inside)))
"#;

const DOUBLING: &str = r#"
(define (domain doubling)
  (:requirements :numeric-fluents)
  (:functions (x) (step))
  (:action double :parameters () :effect (scale-up (x) 2))
  (:action add-step :parameters () :effect (increase (x) (step))))
"#;

const DOUBLING_P: &str = r#"
(define (problem d16) (:domain doubling)
  (:init (= (x) 1) (= (step) 1))
  (:goal (>= (x) 16)))
"#;

const FUEL: &str = r#"
(define (domain fuel)
  (:requirements :typing :numeric-fluents)
  (:types place)
  (:predicates (at ?p - place) (road ?a ?b - place))
  (:functions (fuel))
  (:action drive :parameters (?a ?b - place)
    :precondition (and (at ?a) (road ?a ?b) (>= (fuel) 1))
    :effect (and (at ?b) (not (at ?a)) (decrease (fuel) 1))))
"#;

const FUEL_SHORT: &str = r#"
(define (problem short) (:domain fuel)
  (:objects p1 p2 p3 p4 p5 - place)
  (:init (at p1) (road p1 p2) (road p2 p3) (road p3 p4) (road p4 p5) (= (fuel) 3))
  (:goal (at p5)))
"#;

const FUEL_ENOUGH: &str = r#"
(define (problem enough) (:domain fuel)
  (:objects p1 p2 p3 p4 p5 - place)
  (:init (at p1) (road p1 p2) (road p2 p3) (road p3 p4) (road p4 p5) (road p1 p3) (= (fuel) 3))
  (:goal (at p5)))
"#;

const NO_ROAD: &str = r#"
(define (problem isolated) (:domain fuel)
  (:objects p1 p2 - place)
  (:init (at p1) (= (fuel) 10))
  (:goal (at p2)))
"#;

const CASES: &[Case] = &[
    Case {
        name: "counter",
        domain: COUNTER,
        problem: COUNTER_P,
        optimal: Some(5.0),
    },
    Case {
        name: "gripper",
        domain: GRIPPER,
        problem: GRIPPER_P,
        optimal: Some(7.0),
    },
    Case {
        name: "lights",
        domain: LIGHTS,
        problem: LIGHTS_P,
        optimal: Some(1.0),
    },
    Case {
        name: "doors",
        domain: DOORS,
        problem: DOORS_P,
        optimal: Some(2.0),
    },
    Case {
        name: "doubling",
        domain: DOUBLING,
        problem: DOUBLING_P,
        optimal: Some(4.0),
    },
    Case {
        name: "fuel-enough",
        domain: FUEL,
        problem: FUEL_ENOUGH,
        optimal: Some(3.0),
    },
    Case {
        name: "fuel-short",
        domain: FUEL,
        problem: FUEL_SHORT,
        optimal: None,
    },
    Case {
        name: "no-road",
        domain: FUEL,
        problem: NO_ROAD,
        optimal: None,
    },
];

#[test]
fn every_pair_on_every_case() {
    for case in CASES {
        let (domain, problem) = parse(case.domain, case.problem);
        let task = ground(&domain, &problem).expect("grounds");
        for config in configs() {
            let outcome = solve(&domain, &problem, &config);
            let label = format!("{} {}", case.name, label(&config));
            match (&outcome.status, case.optimal) {
                (Status::Solved { plan, cost }, Some(optimal)) => {
                    let (_, replayed) =
                        replay(&task, plan).unwrap_or_else(|e| panic!("{label}: {e}"));
                    assert_eq!(replayed, cost.into_inner(), "{label}");
                    if config.engine.is_optimal() {
                        assert_eq!(cost.into_inner(), optimal, "{label}");
                    } else {
                        assert!(cost.into_inner() >= optimal, "{label}");
                    }
                }
                (Status::Unsolvable, None) => {}
                (status, _) => panic!("{label}: unexpected {status:?}"),
            }
        }
    }
}
