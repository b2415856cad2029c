//! Temporal plans of durative actions.

use super::*;

/// ROSPlan's `test/pddl/turtlebot` domain.
const TURTLEBOT: &str = include_str!("../../../tests/data/rosplan-turtlebot/domain.pddl");

const TURTLEBOT_PROBLEM: &str =
    include_str!("../../../tests/data/rosplan-turtlebot/initial_state_problem.pddl");

/// A POPF-style plan: every happening epsilon after the one it needs.
const TURTLEBOT_PLAN: &str = "\
0.000: (undock kenny wp0)  [2.000]
2.001: (localise kenny)  [1.000]
3.002: (goto_waypoint kenny wp0 wp1)  [1.000]
4.003: (goto_waypoint kenny wp1 wp2)  [1.000]
5.004: (goto_waypoint kenny wp2 wp3)  [1.000]
6.005: (goto_waypoint kenny wp3 wp4)  [1.000]
7.006: (goto_waypoint kenny wp4 wp0)  [1.000]
8.007: (dock kenny wp0)  [3.000]
";

fn with_metric(problem: &str, metric: &str) -> String {
    let end = problem.rfind(')').unwrap();
    format!("{}(:metric {metric}))", &problem[..end])
}

fn turtlebot(plan: &str, expected: &str) {
    check(TURTLEBOT, TURTLEBOT_PROBLEM, plan, expected);
}

#[test]
fn turtlebot_plan_is_valid() {
    turtlebot(TURTLEBOT_PLAN, "valid, cost 8");
    let res = report(TURTLEBOT, TURTLEBOT_PROBLEM, TURTLEBOT_PLAN);
    let last = res.final_state().unwrap();
    assert!(last.holds_atom("docked", &["kenny"]));
    assert!(!last.holds_atom("undocked", &["kenny"]));
    // The plan as written in any order runs by time.
    let mut lines: Vec<&str> = TURTLEBOT_PLAN.lines().collect();
    lines.reverse();
    turtlebot(&lines.join("\n"), "valid, cost 8");
}

#[test]
fn total_time_is_the_makespan() {
    let problem = with_metric(TURTLEBOT_PROBLEM, "minimize (total-time)");
    check(TURTLEBOT, &problem, TURTLEBOT_PLAN, "valid, cost 11.007");
    let problem = with_metric(TURTLEBOT_PROBLEM, "minimize (* 2 (total-time))");
    check(TURTLEBOT, &problem, TURTLEBOT_PLAN, "valid, cost 22.014");
}

#[test]
fn over_all_conditions_hold_inside_the_interval() {
    // Localising before the undock has ended: `(undocked kenny)` is false
    // right after localise starts.
    turtlebot(
        &TURTLEBOT_PLAN.replace("2.001: (localise", "1.500: (localise"),
        "step 2 `(localise kenny)`: over all condition fails at time 1.5: \
         `(undocked kenny)`: is false",
    );
}

#[test]
fn durations_must_satisfy_the_duration_constraint() {
    turtlebot(
        &TURTLEBOT_PLAN.replace("[3.000]", "[2.000]"),
        "step 8 `(dock kenny wp0)`: duration 2 violates the duration constraint: \
         `(= ?duration 3)`: 2 != 3",
    );
}

#[test]
fn happenings_closer_than_epsilon_must_not_interfere() {
    // The goto starts when localise ends, and needs what it adds.
    turtlebot(
        &TURTLEBOT_PLAN.replace("3.002: (goto", "3.001: (goto"),
        "step 2 `(localise kenny)`: its end and the start of step 3 \
         `(goto_waypoint kenny wp0 wp1)` interfere at time 3.001: \
         `(localised kenny)` is read by one and added by the other",
    );
    // A wider epsilon makes the written plan's 0.001 gaps too small.
    let (domain, problem) = parse_task(TURTLEBOT, TURTLEBOT_PROBLEM);
    let plan = Plan::parse(TURTLEBOT_PLAN).unwrap();
    let world = World::new(&domain, &problem);
    assert_eq!(world.epsilon(), DEFAULT_EPSILON);
    let res = world.with_epsilon(0.01).validate(&plan);
    assert_eq!(
        res.to_string(),
        "step 2 `(localise kenny)`: its end and the start of step 3 \
         `(goto_waypoint kenny wp0 wp1)` interfere at time 3.001: \
         `(localised kenny)` is read by one and added by the other"
    );
    assert_eq!(res.failing_step(), Some(1));
    assert_eq!(res.n_steps_applied(), 1, "undock is done");
}

#[test]
fn durative_steps_need_a_time_and_a_duration() {
    let expected = "step 1 `(undock kenny wp0)`: durative action `undock` needs a start \
                    time and a duration, expected `TIME: (...) [DURATION]`";
    turtlebot("(undock kenny wp0)", expected);
    turtlebot("0.0: (undock kenny wp0)", expected);
    turtlebot(
        "0: (undock kenny wp0) [2]\n(undock kenny)",
        "step 2 `(undock kenny)`: action `undock` takes 2 arguments, the step gives 1",
    );
}

/// The match/fuse pattern, with an `at end` condition and instantaneous
/// actions.
const CELLAR: &str = "\
(define (domain cellar)
(:requirements :typing :durative-actions)
(:types match fuse)
(:predicates (unused ?m - match) (lit) (handfree) (mended ?f - fuse) (checked ?f - fuse))
(:durative-action light_match
  :parameters (?m - match)
  :duration (= ?duration 8)
  :condition (at start (unused ?m))
  :effect (and (at start (not (unused ?m))) (at start (lit)) (at end (not (lit)))))
(:durative-action mend_fuse
  :parameters (?f - fuse)
  :duration (= ?duration 2)
  :condition (and (at start (handfree)) (over all (lit)))
  :effect (and (at start (not (handfree))) (at end (handfree)) (at end (mended ?f))))
(:durative-action check_fuse
  :parameters (?f - fuse)
  :duration (= ?duration 1)
  :condition (at end (mended ?f))
  :effect (at end (checked ?f)))
(:action blow_out
  :parameters ()
  :precondition (lit)
  :effect (not (lit)))
(:action label
  :parameters (?f - fuse)
  :precondition (mended ?f)
  :effect (checked ?f))
)";

const CELLAR_PROBLEM: &str = "\
(define (problem cellar1)
(:domain cellar)
(:objects m1 m2 - match f1 f2 - fuse)
(:init (unused m1) (unused m2) (handfree))
(:goal (mended f1))
)";

fn cellar(plan: &str, expected: &str) {
    check(CELLAR, CELLAR_PROBLEM, plan, expected);
}

#[test]
fn mending_needs_the_match_lit_throughout() {
    cellar(
        "0: (light_match m1) [8]\n1: (mend_fuse f1) [2]",
        "valid, cost 2",
    );
    // Ends as the match goes out: the end is not inside the interval.
    cellar(
        "0: (light_match m1) [8]\n6: (mend_fuse f1) [2]",
        "valid, cost 2",
    );
    cellar(
        "0: (light_match m1) [8]\n7: (mend_fuse f1) [2]",
        "step 2 `(mend_fuse f1)`: over all condition fails at time 8: `(lit)`: is false",
    );
    cellar(
        "0: (mend_fuse f1) [2]\n1: (light_match m1) [8]",
        "step 1 `(mend_fuse f1)`: over all condition fails at time 0: `(lit)`: is false",
    );
    let problem = with_metric(CELLAR_PROBLEM, "minimize (total-time)");
    check(
        CELLAR,
        &problem,
        "0: (light_match m1) [8]\n1: (mend_fuse f1) [2]",
        "valid, cost 8",
    );
    cellar(
        "0: (light_match m1) [8]",
        "goal does not hold after 1 steps: `(mended f1)`: is false",
    );
}

#[test]
fn at_end_conditions_are_checked_before_the_end() {
    cellar(
        "0: (light_match m1) [8]\n1: (mend_fuse f1) [2]\n2.5: (check_fuse f1) [1]",
        "valid, cost 3",
    );
    cellar(
        "0: (light_match m1) [8]\n1: (mend_fuse f1) [2]\n1.5: (check_fuse f1) [1]",
        "step 3 `(check_fuse f1)`: at end condition fails at time 2.5: \
         `(mended f1)`: is false",
    );
}

#[test]
fn simultaneous_happenings_must_not_interfere() {
    let plan = |second_start: &str| {
        format!(
            "0: (light_match m1) [8]\n1: (mend_fuse f1) [2]\n{second_start}: (mend_fuse f2) [2]"
        )
    };
    cellar(
        &plan("1"),
        "step 2 `(mend_fuse f1)`: its start and the start of step 3 `(mend_fuse f2)` \
         interfere at time 1: `(handfree)` is read by one and deleted by the other",
    );
    let end_meets_start = "step 2 `(mend_fuse f1)`: its end and the start of step 3 \
                           `(mend_fuse f2)` interfere at time 3: `(handfree)` is added by \
                           one and deleted by the other";
    cellar(&plan("3"), end_meets_start);
    // Less than epsilon/2 apart counts as the same time.
    cellar(&plan("3.0004"), end_meets_start);
    cellar(&plan("3.001"), "valid, cost 3");
}

#[test]
fn instantaneous_actions_between_durative_ones() {
    let plan = |instant: &str| format!("0: (light_match m1) [8]\n1: (mend_fuse f1) [2]\n{instant}");
    cellar(&plan("3.5: (label f1)"), "valid, cost 3");
    // Its duration, as POPF prints one, is ignored.
    cellar(&plan("3.5: (label f1) [0.001]"), "valid, cost 3");
    cellar(
        &plan("2: (label f1)"),
        "step 3 `(label f1)`: at time 2: precondition fails: `(mended f1)`: is false",
    );
    cellar(
        &plan("2: (blow_out)"),
        "step 2 `(mend_fuse f1)`: over all condition fails at time 2: `(lit)`: is false",
    );
    cellar(
        &plan("3: (label f1)"),
        "step 2 `(mend_fuse f1)`: its end and step 3 `(label f1)` interfere at time 3: \
         `(mended f1)` is read by one and added by the other",
    );
    cellar(
        &plan("(label f1)"),
        "step 3 `(label f1)`: a step of a temporal plan needs a start time, \
         expected `TIME: (...)`",
    );
    // Without times or durative steps a plan stays sequential.
    cellar(
        "(blow_out)",
        "step 1 `(blow_out)`: precondition fails: `(lit)`: is false",
    );
}

/// Durations computed from fluents, `?duration` in conditions and effects.
const DRIVE: &str = "\
(define (domain drive)
(:requirements :typing :durative-actions :numeric-fluents)
(:types place)
(:predicates (at ?p - place))
(:functions (distance ?a ?b - place) (speed) (fuel))
(:durative-action drive
  :parameters (?a ?b - place)
  :duration (= ?duration (/ (distance ?a ?b) (speed)))
  :condition (and (at start (at ?a)) (at start (>= (fuel) (* 2 ?duration))))
  :effect (and (at start (not (at ?a))) (at end (at ?b))
               (at end (decrease (fuel) (* 2 ?duration)))))
(:durative-action refuel
  :parameters ()
  :duration (and (>= ?duration 0) (<= ?duration 5))
  :effect (at end (increase (fuel) ?duration)))
)";

fn drive_problem(fuel: &str, goal: &str) -> String {
    format!(
        "(define (problem drive1) (:domain drive)
         (:objects a b c - place)
         (:init (at a) (= (distance a b) 10) (= (distance b c) 3) (= (speed) 2) (= (fuel) {fuel}))
         (:goal {goal})
         (:metric minimize (total-time)))"
    )
}

fn final_fuel(problem: &str, plan: &str) -> Option<f64> {
    let res = report(DRIVE, problem, plan);
    res.final_state()?.fluent("fuel", &[])
}

#[test]
fn durations_computed_from_fluents() {
    let plan = "0: (drive a b) [5]\n5.001: (drive b c) [1.5]";
    let to_c = drive_problem("20", "(at c)");
    assert_eq!(final_fuel(&to_c, plan), Some(7.0));
    let to_b = drive_problem("20", "(at b)");
    let cases = [
        (&to_c, plan, "valid, cost 6.501"),
        (
            &to_c,
            "0: (drive a b) [4]\n5.001: (drive b c) [1.5]",
            "step 1 `(drive a b)`: duration 4 violates the duration constraint: \
             `(= ?duration (/ (distance a b) (speed)))`: 4 != 5",
        ),
        (
            &drive_problem("8", "(at c)"),
            plan,
            "step 1 `(drive a b)`: at start condition fails at time 0: \
             `(>= (fuel) (* 2 ?duration))`: 8 < 10",
        ),
        (
            &to_b,
            "0: (refuel) [6]",
            "step 1 `(refuel)`: duration 6 violates the duration constraint: \
             `(<= ?duration 5)`: 6 > 5",
        ),
        (
            &to_b,
            "0: (refuel) [0]",
            "step 1 `(refuel)`: duration 0 is too short: its start and end fall into one \
             happening (less than epsilon/2 = 0.0005 apart)",
        ),
    ];
    for (problem, plan, expected) in cases {
        check(DRIVE, problem, plan, expected);
    }
}

#[test]
fn simultaneous_numeric_effects() {
    let problem = drive_problem("20", "(at b)");
    // Both ends change `(fuel)` additively: they commute.
    let plan = "0: (drive a b) [5]\n0: (refuel) [5]";
    check(DRIVE, &problem, plan, "valid, cost 5");
    assert_eq!(final_fuel(&problem, plan), Some(15.0));
    // A start that reads `(fuel)` as it changes.
    check(
        DRIVE,
        &problem,
        "0: (refuel) [5]\n5: (drive a b) [5]",
        "step 1 `(refuel)`: its end and the start of step 2 `(drive a b)` interfere \
         at time 5: `(fuel)` is read by one and changed by the other",
    );
}

#[test]
fn unsupported_temporal_constructs_are_refused() {
    let domain = |action: &str| {
        format!(
            "(define (domain oven) (:requirements :durative-actions :numeric-fluents)
             (:functions (temp)) {action})"
        )
    };
    let problem = "(define (problem p) (:domain oven) (:init (= (temp) 0)) (:goal (and)))";
    let cases = [
        (
            "(:durative-action heat :parameters () :duration (= ?duration 2)
              :effect (increase (temp) (* #t 3)))",
            "cannot validate: the temporal validator does not support continuous \
             effects (`#t`) in durative action `heat`",
        ),
        (
            "(:durative-action heat :parameters () :duration (= (* 2 ?duration) 4)
              :effect (at end (increase (temp) 3)))",
            "cannot validate: the temporal validator does not support the duration \
             `(= (* 2 ?duration) 4)` (only `?duration` compared with an expression, or a \
             conjunction of such comparisons) in durative action `heat`",
        ),
        (
            "(:durative-action heat :parameters () :duration (= ?duration 2)
              :condition (at start (>= (temp) 0))
              :effect (when (at start (>= (temp) 0)) (at end (increase (temp) 3))))",
            "cannot validate: the temporal validator does not support a `when` whose \
             condition and effect are not both `at start` or both `at end` in durative \
             action `heat`",
        ),
    ];
    for (action, expected) in cases {
        let res = report(&domain(action), problem, "0: (heat) [2]");
        assert_eq!(res.to_string(), expected, "{action}");
        assert!(!res.is_valid());
    }
    // A `when` at one time point is fine.
    let action = "(:durative-action heat :parameters () :duration (= ?duration 2)
                  :effect (when (at end (>= (temp) 0)) (at end (increase (temp) 3))))";
    let res = report(&domain(action), problem, "0: (heat) [2]");
    assert_eq!(res.to_string(), "valid, cost 1");
    assert_eq!(res.final_state().unwrap().fluent("temp", &[]), Some(3.0));
}
