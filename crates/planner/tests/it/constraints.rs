//! PDDL 3 state-trajectory constraints, compiled into monitor facts: the
//! planner's plans respect them (checked by the validator, which judges
//! the constraints on the lifted trajectory on its own), violations are
//! never planned, and the temporal operators are refused.

use crate::support::{parse, workspace_root};
use planner::{ground, solve, AStar, Config, Engine, GroundError, HeuristicKind, Status};

fn patrol_domain() -> String {
    std::fs::read_to_string(workspace_root().join("corpus/patrol/domain.pddl")).expect("corpus")
}

const ROOMS: &str = "(:objects r1 r2 r3 r4 r5 r6 - room)
  (:init (at r1) (parcel-at r5)
    (adj r1 r2) (adj r2 r1) (adj r2 r3) (adj r3 r2) (adj r3 r5) (adj r5 r3)
    (adj r1 r4) (adj r4 r1) (adj r4 r6) (adj r6 r4) (adj r6 r3) (adj r3 r6))";

fn patrol(constraints: &str) -> String {
    format!("(define (problem p) (:domain patrol) {ROOMS} (:goal (parcel-at r1)) {constraints})")
}

fn grounded(domain: &str, problem: &str) -> planner::Task {
    let (domain, problem) = parse(domain, problem);
    ground(&domain, &problem).expect("grounds")
}

/// The optimal plan length under A* with hmax, every plan validated.
fn optimum(domain: &str, problem: &str) -> Option<usize> {
    let (domain, problem) = parse(domain, problem);
    let config = Config {
        engine: Engine::AStar(AStar {
            heuristic: HeuristicKind::Hmax,
            ..AStar::default()
        }),
        ..Config::default()
    };
    match solve(&domain, &problem, &config).status {
        Status::Solved { plan, .. } => {
            let report = planner::validate::validate(&domain, &problem, &plan);
            assert!(report.is_valid(), "{report}");
            Some(plan.steps.len())
        }
        Status::Unsolvable => None,
        other => panic!("{other:?}"),
    }
}

#[test]
fn each_operator_changes_the_optimum_as_it_should() {
    let domain = patrol_domain();
    let cases = [
        ("", Some(8)),
        ("(:constraints (always (not (at r2))))", Some(10)),
        ("(:constraints (sometime (at r6)))", Some(9)),
        (
            "(:constraints (sometime-before (carrying) (at r6)))",
            Some(9),
        ),
        // Each carrying state needs a later r6: the robot walks there
        // after the drop.
        (
            "(:constraints (sometime-after (carrying) (at r6)))",
            Some(10),
        ),
        ("(:constraints (at-most-once (at r3)))", None),
        ("(:constraints (at end (at r4)))", Some(9)),
    ];
    for (constraints, expected) in cases {
        assert_eq!(
            optimum(&domain, &patrol(constraints)),
            expected,
            "{constraints}"
        );
    }
}

#[test]
fn several_constraints_in_one_section_as_unified_planning_writes_them() {
    // unified-planning's PDDL writer: one `:constraints` with a list, and
    // its renamed `at_`.
    let domain = patrol_domain().replace("(at ", "(at_ ");
    let problem = patrol(
        "(:constraints (sometime-before (carrying) (at_ r6))
             (at-most-once (carrying))
             (always (not (at_ r2)))
             (sometime (at_ r6)))",
    )
    .replace("(at ", "(at_ ");
    assert_eq!(optimum(&domain, &problem), Some(10));
}

#[test]
fn an_initial_state_that_violates_a_constraint_has_no_plan() {
    let domain = patrol_domain();
    let problem = patrol("(:constraints (always (not (at r1))))");
    assert!(grounded(&domain, &problem).goal.is_empty());
    assert_eq!(optimum(&domain, &problem), None);
    // `sometime-before` with φ already true at the start: nothing came
    // before it.
    let problem = patrol("(:constraints (sometime-before (at r1) (at r2)))");
    assert_eq!(optimum(&domain, &problem), None);
}

#[test]
fn quantified_constraints_ground_one_monitor_per_object() {
    let domain = patrol_domain();
    let problem = patrol("(:constraints (forall (?r - room) (at-most-once (at ?r))))");
    assert_eq!(grounded(&domain, &problem).monitors.len(), 6);
    // r5 is a dead end behind r3: r3 twice.
    assert_eq!(optimum(&domain, &problem), None);
}

#[test]
fn the_relaxation_reaches_a_sometime_goal() {
    let domain = patrol_domain();
    let task = grounded(&domain, &patrol("(:constraints (sometime (at r6)))"));
    let init = planner::state::State::initial(&task);
    let mut heuristic = planner::heuristic::Heuristic::new(&task, HeuristicKind::Hadd, true);
    assert!(heuristic.evaluate(&task, &init, None).is_some());
}

#[test]
fn temporal_constraints_are_refused_by_name() {
    let domain = patrol_domain();
    for (constraint, name) in [
        ("(within 5 (at r3))", "within"),
        ("(hold-during 1 3 (at r3))", "hold-during"),
        ("(always-within 2 (carrying) (at r1))", "always-within"),
    ] {
        let problem = patrol(&format!("(:constraints {constraint})"));
        let (domain, problem) = parse(&domain, &problem);
        match ground(&domain, &problem) {
            Err(GroundError::Unsupported { construct, .. }) => {
                assert!(construct.contains(name), "{construct}")
            }
            other => panic!("{constraint}: {other:?}"),
        }
    }
}
