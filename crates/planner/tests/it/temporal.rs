//! Durative actions planned temporally simply: the compressed task is
//! planned sequentially, then scheduled; every plan is checked by the
//! validator's own temporal semantics (happenings, `over all` on the open
//! interval, epsilon separation, the duration constraint).

use crate::support::{parse, shared_benchmarks, workspace_root};
use planner::{solve, Config, GroundError, Status};
use std::time::Duration;

/// ROSPlan's demo domain and problem (`rosplan_planning_system/test/pddl/turtlebot`).
const TURTLEBOT: &str = include_str!("../data/rosplan-turtlebot/domain.pddl");
const TURTLEBOT_PROBLEM: &str =
    include_str!("../data/rosplan-turtlebot/initial_state_problem.pddl");

/// The plan, validated; panics otherwise.
fn temporal_plan(domain: &str, problem: &str) -> planner::Plan {
    let (domain, problem) = parse(domain, problem);
    let outcome = solve(&domain, &problem, &Config::default());
    let Status::Solved { plan, .. } = outcome.status else {
        panic!("{:?}", outcome.status);
    };
    let report = planner::validate::validate(&domain, &problem, &plan);
    assert!(report.is_valid(), "{report}\n{}", plan.to_ipc());
    assert!(plan
        .steps
        .iter()
        .all(|it| it.time.is_some() && it.duration.is_some()));
    plan
}

fn step<'p>(plan: &'p planner::Plan, action: &str) -> &'p planner::PlanStep {
    plan.steps
        .iter()
        .find(|it| it.action == action)
        .unwrap_or_else(|| panic!("no {action} in {}", plan.to_ipc()))
}

#[test]
fn rosplans_turtlebot_plans_with_times_and_durations() {
    let plan = temporal_plan(TURTLEBOT, TURTLEBOT_PROBLEM);
    let undock = step(&plan, "undock");
    assert_eq!((undock.time, undock.duration), (Some(0.0), Some(2.0)));
    let dock = plan.steps.last().expect("steps");
    assert_eq!(dock.action, "dock");
    assert_eq!(dock.duration, Some(3.0));
    // ROSPlan's POPF parser reads `t: (a args)  [d]` after `; Plan found`.
    let popf = plan.to_popf(0.0);
    assert!(popf.starts_with("; Plan found\n"), "{popf}");
    assert!(
        popf.contains("0.000: (undock kenny wp0)  [2.000]"),
        "{popf}"
    );
}

#[test]
fn independent_work_overlaps_and_durations_come_from_the_state() {
    let dir = workspace_root().join("corpus/couriers");
    let domain = std::fs::read_to_string(dir.join("domain.pddl")).expect("corpus");
    let problem = std::fs::read_to_string(dir.join("p02.pddl")).expect("corpus");
    let plan = temporal_plan(&domain, &problem);
    // The two couriers' first actions start together.
    let firsts: Vec<f64> = ["c1", "c2"]
        .iter()
        .map(|courier| {
            plan.steps
                .iter()
                .filter(|it| it.args.first().map(String::as_str) == Some(courier))
                .filter_map(|it| it.time)
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    assert_eq!(firsts, [0.0, 0.0], "{}", plan.to_ipc());
    // c2 refuels 60 litres at 10 per second; drives take distance / speed.
    let refuel = step(&plan, "refuel");
    assert_eq!(refuel.duration, Some(6.0), "{}", plan.to_ipc());
    let drive = plan
        .steps
        .iter()
        .find(|it| it.action == "drive" && it.args[0] == "c2")
        .expect("c2 drives");
    assert_eq!(drive.duration, Some(3.0));
    // Unloading takes the shortest duration its bounds allow.
    assert_eq!(step(&plan, "unload").duration, Some(1.0));
}

/// `(start, end)` of the step of `action` with first argument `arg`.
fn interval(plan: &planner::Plan, action: &str, arg: &str) -> (f64, f64) {
    let step = plan
        .steps
        .iter()
        .find(|it| {
            it.action.eq_ignore_ascii_case(action)
                && it.args.first().map_or("", String::as_str) == arg
        })
        .unwrap_or_else(|| panic!("no {action} {arg} in {}", plan.to_ipc()));
    let (start, duration) = (step.time.expect("timed"), step.duration.expect("duration"));
    (start, start + duration)
}

#[test]
fn a_fuse_is_mended_while_the_match_burns() {
    let dir = workspace_root().join("corpus/fuse");
    let domain = std::fs::read_to_string(dir.join("domain.pddl")).expect("corpus");
    let problem = std::fs::read_to_string(dir.join("p01.pddl")).expect("corpus");
    let plan = temporal_plan(&domain, &problem);
    let (light, out) = interval(&plan, "light-match", "m1");
    let (mend, mended) = interval(&plan, "mend-fuse", "f1");
    assert!(light < mend && mended < out, "{}", plan.to_ipc());
    assert_eq!(out - light, 8.0);
}

/// A door opens only while its knob is held; the knob is let go at the
/// end of the turn (IPC-2011 turn-and-open, one room and one door).
const DOOR: &str = "(define (domain door) (:requirements :typing :durative-actions)
  (:types door)
  (:predicates (closed ?d - door) (open ?d - door) (turned ?d - door) (free))
  (:durative-action turn-knob :parameters (?d - door)
    :duration (= ?duration 3)
    :condition (and (at start (free)) (at start (closed ?d)))
    :effect (and (at start (not (free))) (at start (turned ?d))
                 (at end (not (turned ?d))) (at end (free))))
  (:durative-action open-door :parameters (?d - door)
    :duration (= ?duration 2)
    :condition (and (over all (turned ?d)) (at start (closed ?d)))
    :effect (and (at start (not (closed ?d))) (at end (open ?d)))))";

#[test]
fn a_door_opens_while_its_knob_is_held() {
    let problem = "(define (problem p) (:domain door) (:objects d1 d2 - door)
      (:init (free) (closed d1) (closed d2)) (:goal (and (open d1) (open d2))))";
    let plan = temporal_plan(DOOR, problem);
    for door in ["d1", "d2"] {
        let (turn, release) = interval(&plan, "turn-knob", door);
        let (open, opened) = interval(&plan, "open-door", door);
        assert!(turn < open && opened < release, "{}", plan.to_ipc());
    }
}

#[test]
fn a_duration_between_bounds_is_stretched_to_cover_the_work() {
    // The match burns between 1 and 10: the shortest (1) is too short for
    // the mending (5), so the network stretches it.
    let domain = std::fs::read_to_string(workspace_root().join("corpus/fuse/domain.pddl"))
        .expect("corpus")
        .replace(
            "(= ?duration 8)",
            "(and (>= ?duration 1) (<= ?duration 10))",
        );
    let problem =
        std::fs::read_to_string(workspace_root().join("corpus/fuse/p01.pddl")).expect("corpus");
    let plan = temporal_plan(&domain, &problem);
    let (light, out) = interval(&plan, "light-match", "m1");
    let (mend, mended) = interval(&plan, "mend-fuse", "f1");
    assert!(light < mend && mended < out, "{}", plan.to_ipc());
    assert!(
        out - light > 5.0 && out - light <= 10.0,
        "{}",
        plan.to_ipc()
    );
    // At most 4 is too short for any mending: the search finds no plan,
    // and says that this is no proof.
    let short = domain.replace("(<= ?duration 10)", "(<= ?duration 4)");
    let (short, problem) = parse(&short, &problem);
    match solve(&short, &problem, &Config::default()).status {
        Status::Error(GroundError::Unsupported { construct, .. }) => {
            assert!(construct.contains("no proof"), "{construct}")
        }
        other => panic!("{other:?}"),
    }
}

/// A shop that opens at 5 and closes at 12: buying takes 4 and needs the
/// shop open throughout.
const SHOP: &str = "(define (domain shop) (:requirements :durative-actions :timed-initial-literals)
  (:predicates (open) (bought))
  (:durative-action buy :parameters ()
    :duration (= ?duration 4)
    :condition (over all (open))
    :effect (at end (bought))))";

#[test]
fn timed_literals_open_and_close_a_window() {
    let problem = "(define (problem p) (:domain shop)
      (:init (at 5 (open)) (at 12 (not (open)))) (:goal (bought)))";
    let plan = temporal_plan(SHOP, problem);
    let (start, end) = interval(&plan, "buy", "");
    assert!(start >= 5.0 && end <= 12.0, "{}", plan.to_ipc());
    // The validator applies the literals: the same plan a little earlier
    // runs while the shop is shut.
    let (domain, problem) = parse(SHOP, problem);
    let mut early = plan.clone();
    early.steps[0].time = Some(3.0);
    let report = planner::validate::validate(&domain, &problem, &early);
    assert!(!report.is_valid(), "{report}");
}

/// Two shops, each open in its own window; going between places takes 2.
const ERRANDS: &str = "(define (domain errands)
  (:requirements :typing :durative-actions :timed-initial-literals)
  (:types place)
  (:predicates (at ?p - place) (open ?p - place) (bought ?p - place))
  (:durative-action go :parameters (?from ?to - place)
    :duration (= ?duration 2)
    :condition (at start (at ?from))
    :effect (and (at start (not (at ?from))) (at end (at ?to))))
  (:durative-action buy :parameters (?p - place)
    :duration (= ?duration 3)
    :condition (and (over all (at ?p)) (over all (open ?p)))
    :effect (at end (bought ?p))))";

#[test]
fn timed_literals_without_overlap_plan_in_their_windows() {
    // No action needs another's interval: the compressed plan orders the
    // literals, and the snap schedule puts every step inside its window
    // (the second shop opens at 12, after the first has closed at 10).
    let problem = "(define (problem p) (:domain errands) (:objects home a b - place)
      (:init (at home) (open a) (at 10 (not (open a))) (at 12 (open b)) (at 20 (not (open b))))
      (:goal (and (bought a) (bought b) (at b))))";
    let plan = temporal_plan(ERRANDS, problem);
    let (a, a_done) = interval(&plan, "buy", "a");
    let (b, b_done) = interval(&plan, "buy", "b");
    assert!(
        a_done <= 10.0 && b >= 12.0 && b_done <= 20.0,
        "{}",
        plan.to_ipc()
    );
    assert!(a >= 2.0, "{}", plan.to_ipc());
    // The second window too short (12 to 14.5): no plan buys at b.
    let (domain, short) = parse(
        ERRANDS,
        &problem.replace("(at 20 (not (open b)))", "(at 14.5 (not (open b)))"),
    );
    assert_eq!(
        solve(&domain, &short, &Config::default()).status,
        Status::Unsolvable
    );
}

#[test]
fn a_deadline_too_early_is_proved_unsolvable_and_a_later_one_plans() {
    // The shop is open for 3 only: buying (4) fits no window in which
    // `open` holds (only timed literals change it), so no plan buys, and
    // nothing else makes `bought`: a proof, not a refusal.
    let problem = |close: &str| {
        format!(
            "(define (problem p) (:domain shop)
              (:init (at 5 (open)) (at {close} (not (open)))) (:goal (bought)))"
        )
    };
    let (domain, early) = parse(SHOP, &problem("8"));
    assert_eq!(
        solve(&domain, &early, &Config::default()).status,
        Status::Unsolvable
    );
    // Open for 4.01: buying fits between the two literals, epsilon after
    // the opening and before the closing.
    let plan = temporal_plan(SHOP, &problem("9.01"));
    let (start, end) = interval(&plan, "buy", "");
    assert!(start > 5.0 && end < 9.01, "{}", plan.to_ipc());
    // Open for exactly 4: the window admits the purchase, epsilon does
    // not; the search finds nothing and says that this is no proof.
    let (domain, exact) = parse(SHOP, &problem("9"));
    match solve(&domain, &exact, &Config::default()).status {
        Status::Error(GroundError::Unsupported { construct, .. }) => {
            assert!(construct.contains("no proof"), "{construct}")
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn overlap_needed_through_two_facts_is_no_false_proof() {
    // `warm` adds `hot` at its start and deletes `ready` at its end; `bake`
    // needs both at its start, which hold together only while `warm`
    // runs. No action adds and deletes one fact, so the structure shows
    // no need for overlap, yet the compression (one action at a time) has
    // no plan: the snap actions' search must find the concurrent one.
    let domain = "(define (domain oven) (:requirements :durative-actions)
      (:predicates (hot) (ready) (baked))
      (:durative-action warm :parameters ()
        :duration (= ?duration 10)
        :condition (at start (ready))
        :effect (and (at start (hot)) (at end (not (ready)))))
      (:durative-action bake :parameters ()
        :duration (= ?duration 2)
        :condition (at start (and (hot) (ready)))
        :effect (at end (baked))))";
    let problem = "(define (problem p) (:domain oven) (:init (ready)) (:goal (baked)))";
    let plan = temporal_plan(domain, problem);
    let (warm, _) = interval(&plan, "warm", "");
    let (bake, _) = interval(&plan, "bake", "");
    assert!(warm < bake && bake < warm + 10.0, "{}", plan.to_ipc());
}

#[test]
fn a_concurrent_plan_with_an_end_moved_before_its_condition_is_rejected() {
    let dir = workspace_root().join("corpus/fuse");
    let domain = std::fs::read_to_string(dir.join("domain.pddl")).expect("corpus");
    let problem = std::fs::read_to_string(dir.join("p01.pddl")).expect("corpus");
    let plan = temporal_plan(&domain, &problem);
    let (domain, problem) = parse(&domain, &problem);
    // The mending starts before the match is lit: its `over all (light)`
    // fails right after its start.
    let mut corrupted = plan.clone();
    let light = corrupted
        .steps
        .iter()
        .position(|it| it.action == "light-match")
        .expect("lit");
    let mend = corrupted
        .steps
        .iter()
        .position(|it| it.action == "mend-fuse")
        .expect("mended");
    corrupted.steps[mend].time = Some(corrupted.steps[light].time.expect("timed") - 1.0);
    let report = planner::validate::validate(&domain, &problem, &corrupted);
    assert!(!report.is_valid(), "{report}");
    assert!(report.to_string().contains("light"), "{report}");
    // The mending ends after the match went out.
    let mut late = plan.clone();
    late.steps[mend].time = Some(4.0);
    let report = planner::validate::validate(&domain, &problem, &late);
    assert!(!report.is_valid(), "{report}");
}

#[test]
fn each_condition_time_and_effect_time_is_honoured() {
    // `over all` reads the state after the start effects; an `at end`
    // condition the start establishes needs nothing before; numeric
    // effects at both ends compose.
    let domain = "(define (domain t) (:requirements :durative-actions :numeric-fluents)
      (:predicates (ready) (busy) (done) (sealed))
      (:functions (heat) (work))
      (:durative-action run :parameters ()
        :duration (= ?duration (+ 1 (heat)))
        :condition (and (at start (ready)) (over all (busy)) (at end (busy)) (at start (< (heat) 5)))
        :effect (and (at start (busy)) (at start (increase (heat) 2)) (at end (not (busy)))
                     (at end (increase (heat) 1)) (at end (done)) (at start (increase (work) ?duration))))
      (:durative-action seal :parameters ()
        :duration (= ?duration 2)
        :condition (and (at start (done)) (over all (not (busy))))
        :effect (at end (sealed))))";
    let problem = "(define (problem t1) (:domain t)
      (:init (ready) (= (heat) 1) (= (work) 0))
      (:goal (and (sealed) (>= (work) 2) (>= (heat) 4))))";
    let plan = temporal_plan(domain, problem);
    let run = step(&plan, "run");
    assert_eq!((run.time, run.duration), (Some(0.0), Some(2.0)));
    // `seal` reads what `run` writes: it waits for run's end plus epsilon.
    let seal = step(&plan, "seal").time.expect("timed");
    assert!((seal - 2.001).abs() < 1e-9, "{}", plan.to_ipc());
    // An over-all condition its own start deletes: `run` never runs, in
    // any plan, overlapping or not; nothing else makes `done`, so the snap
    // actions' relaxation proves that no plan exists.
    let broken = domain
        .replace("(over all (busy))", "(over all (ready))")
        .replace(
            "(at start (busy))",
            "(at start (busy)) (at start (not (ready)))",
        );
    let (broken, problem) = parse(&broken, problem);
    let status = solve(&broken, &problem, &Config::default()).status;
    assert_eq!(status, Status::Unsolvable);
}

#[test]
fn the_temporal_benchmarks_plan_validly() {
    let Some(root) = shared_benchmarks("temporal") else {
        return;
    };
    let mut counts = std::collections::BTreeMap::new();
    let mut failures = Vec::new();
    for (domain_path, problem_path) in crate::ground_reference::benchmark_pairs(&root) {
        let read = |path: &std::path::Path| std::fs::read_to_string(path).expect("benchmark");
        let (domain, problem) = parse(&read(&domain_path), &read(&problem_path));
        let config = Config {
            timeout: Some(Duration::from_secs(2)),
            ..Config::default()
        };
        let name = problem_path.display().to_string();
        let verdict = match solve(&domain, &problem, &config).status {
            Status::Solved { plan, .. } => {
                let report = planner::validate::validate(&domain, &problem, &plan);
                if !report.is_valid() {
                    failures.push(format!("{name}: {report}"));
                }
                "solved"
            }
            Status::Unsolvable => {
                failures.push(format!("{name}: called unsolvable"));
                "unsolvable"
            }
            Status::Error(GroundError::Unsupported { .. }) => "unsupported",
            Status::Error(error) => {
                failures.push(format!("{name}: {error}"));
                "error"
            }
            _ => "stopped",
        };
        *counts.entry(verdict).or_insert(0) += 1;
    }
    eprintln!("temporal: {counts:?}");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_static_fact_held_over_all_is_no_reason_for_concurrency() {
    // `possible` is static (no action changes it): it reads the same at
    // the start as over the whole interval, so `choose` is temporally
    // simple, as in IPC-2006 pathways.
    let domain = "(define (domain pathways) (:requirements :durative-actions :typing)
      (:types simple)
      (:predicates (possible ?x - simple) (chosen ?x - simple) (made ?x - simple))
      (:durative-action choose :parameters (?x - simple)
        :duration (= ?duration 1)
        :condition (and (over all (possible ?x)) (at start (not (chosen ?x))))
        :effect (at end (chosen ?x)))
      (:durative-action make :parameters (?x - simple)
        :duration (= ?duration 2)
        :condition (and (at start (chosen ?x)) (at end (possible ?x)))
        :effect (at end (made ?x))))";
    let problem = "(define (problem p1) (:domain pathways)
      (:objects a b - simple)
      (:init (possible a))
      (:goal (made a)))";
    let plan = temporal_plan(domain, problem);
    assert_eq!(plan.steps.len(), 2, "{}", plan.to_ipc());
    // Without `possible b`, nothing makes `b`: a proof, not a refusal.
    let (domain, problem) = parse(domain, &problem.replace("(made a)", "(made b)"));
    let status = solve(&domain, &problem, &Config::default()).status;
    assert_eq!(status, Status::Unsolvable);
}

/// A start that adds a fact it already requires has no net effect, and
/// when nothing deletes the fact the grounder sees it as static; yet VAL
/// and our validator count that add as a write, so two such starts at one
/// time interfere. The schedule must keep them epsilon apart (found by
/// `cargo xtask fuzz` on a rovers mutant, where `plan` caught its own
/// invalid plan and exited 7; the snap actions' schedule lost that write
/// too until their operators kept what they touch). Nothing else orders
/// them: the second may start while the first runs.
#[test]
fn a_start_that_re_adds_a_required_fact_is_kept_apart_from_its_readers() {
    let domain = "(define (domain reassert)
      (:requirements :durative-actions :typing)
      (:types place)
      (:predicates (at ?p - place) (visited ?p - place))
      (:durative-action go
        :parameters (?from ?to - place)
        :duration (= ?duration 5)
        :condition (at start (at ?from))
        :effect (and (at start (at ?from)) (at end (at ?to)) (at end (visited ?to)))))";
    let problem = "(define (problem two) (:domain reassert)
      (:objects home a b - place)
      (:init (at home))
      (:goal (and (visited a) (visited b))))";
    let plan = temporal_plan(domain, problem);
    let starts: Vec<f64> = plan.steps.iter().filter_map(|it| it.time).collect();
    assert_eq!(plan.steps.len(), 2, "{}", plan.to_ipc());
    assert!(
        (starts[0] - starts[1]).abs() >= 0.001 - 1e-9,
        "the two starts interfere at one time: {}",
        plan.to_ipc()
    );
    assert!(makespan(&plan) < 10.0, "{}", plan.to_ipc());
}

/// IPC-2011 match-cellar's shape: a match burns 5, mending takes 2, one
/// hand mends one fuse at a time, and only while a match burns.
const CELLAR: &str = "(define (domain cellar) (:requirements :typing :durative-actions)
  (:types match fuse hand)
  (:predicates (free ?h - hand) (unused ?m - match) (mended ?f - fuse) (light ?m - match))
  (:durative-action light-match :parameters (?m - match)
    :duration (= ?duration LIGHT)
    :condition (at start (unused ?m))
    :effect (and (at start (not (unused ?m))) (at start (light ?m)) (at end (not (light ?m)))))
  (:durative-action mend-fuse :parameters (?f - fuse ?m - match ?h - hand)
    :duration (= ?duration MEND)
    :condition (and (at start (free ?h)) (over all (light ?m)))
    :effect (and (at start (not (free ?h))) (at end (mended ?f)) (at end (free ?h)))))";

fn cellar(light: u32, mend: u32, matches: usize, fuses: usize, hands: usize) -> (String, String) {
    let domain = CELLAR
        .replace("LIGHT", &light.to_string())
        .replace("MEND", &mend.to_string());
    let names = |prefix: &str, n: usize| -> Vec<String> {
        (1..=n).map(|it| format!("{prefix}{it}")).collect()
    };
    let (matches, fuses, hands) = (names("m", matches), names("f", fuses), names("h", hands));
    let problem = format!(
        "(define (problem p) (:domain cellar)
          (:objects {} - match {} - fuse {} - hand)
          (:init {} {})
          (:goal (and {})))",
        matches.join(" "),
        fuses.join(" "),
        hands.join(" "),
        matches
            .iter()
            .map(|it| format!("(unused {it})"))
            .collect::<String>(),
        hands
            .iter()
            .map(|it| format!("(free {it})"))
            .collect::<String>(),
        fuses
            .iter()
            .map(|it| format!("(mended {it})"))
            .collect::<String>(),
    );
    (domain, problem)
}

fn makespan(plan: &planner::Plan) -> f64 {
    plan.steps
        .iter()
        .map(|it| it.time.unwrap_or(0.0) + it.duration.unwrap_or(0.0))
        .fold(0.0, f64::max)
}

#[test]
fn a_found_order_is_scheduled_at_its_earliest_times() {
    // Four mendings in a row need 4 * 2 + 3 epsilon, inside the burning of
    // two matches: the second is lit while the first still burns, and the
    // last match goes out epsilon after the last mending ends. The search
    // applies its happenings one after the other, which burns the matches
    // one after the other (makespan above 10).
    let (domain, problem) = cellar(5, 2, 2, 4, 1);
    let plan = temporal_plan(&domain, &problem);
    assert!((makespan(&plan) - 8.005).abs() < 1e-9, "{}", plan.to_ipc());
    let (first, _) = interval(&plan, "light-match", "m1");
    let (second, _) = interval(&plan, "light-match", "m2");
    let (earlier, later) = (first.min(second), first.max(second));
    assert!(later < earlier + 5.0, "{}", plan.to_ipc());
    // The schedule is tight: each corruption of it is rejected.
    let (domain, problem) = parse(&domain, &problem);
    let rejected = |edit: &dyn Fn(&mut planner::Plan)| {
        let mut corrupted = plan.clone();
        edit(&mut corrupted);
        let report = planner::validate::validate(&domain, &problem, &corrupted);
        assert!(!report.is_valid(), "{report}\n{}", corrupted.to_ipc());
    };
    let later_light = plan
        .steps
        .iter()
        .position(|it| it.action == "light-match" && it.time == Some(later))
        .expect("lit");
    // The later match lit a little later: a mending it serves has started.
    rejected(&|plan| {
        plan.steps[later_light].time = Some(later + 1.0);
    });
    let mends: Vec<usize> = (0..plan.steps.len())
        .filter(|&it| plan.steps[it].action == "mend-fuse")
        .collect();
    // Two mendings with one hand at once.
    rejected(&|plan| {
        plan.steps[mends[1]].time = plan.steps[mends[0]].time;
    });
    // The last mending epsilon / 2 earlier: it starts before the hand is free.
    let last = *mends
        .iter()
        .max_by(|a, b| {
            plan.steps[**a]
                .time
                .partial_cmp(&plan.steps[**b].time)
                .unwrap()
        })
        .unwrap();
    rejected(&|plan| {
        let time = plan.steps[last].time.unwrap();
        plan.steps[last].time = Some(time - 0.0006);
    });
}

#[test]
fn commuting_increases_keep_their_order_inside_a_numeric_invariant() {
    // `hold` needs the charge above 0 while it runs; inside it, a charge
    // (+2 at its end) must come before two uses (-1 each at their start).
    // Increases and decreases commute at one time, but moved past each
    // other the uses would drain the charge to -1 inside the holding.
    let domain =
        "(define (domain charge) (:requirements :typing :durative-actions :numeric-fluents)
      (:types tool)
      (:predicates (holding) (done) (used ?t - tool))
      (:functions (charge))
      (:durative-action hold :parameters ()
        :duration (= ?duration 10)
        :condition (over all (> (charge) 0))
        :effect (and (at start (holding)) (at end (not (holding))) (at end (done))))
      (:durative-action recharge :parameters ()
        :duration (= ?duration 1)
        :condition (at start (holding))
        :effect (at end (increase (charge) 2)))
      (:durative-action use :parameters (?t - tool)
        :duration (= ?duration 1)
        :condition (at start (holding))
        :effect (and (at start (decrease (charge) 1)) (at end (used ?t)))))";
    let problem = "(define (problem p) (:domain charge) (:objects t1 t2 - tool)
      (:init (= (charge) 1)) (:goal (and (done) (used t1) (used t2))))";
    let plan = temporal_plan(domain, problem);
    let (_, charged) = interval(&plan, "recharge", "");
    for tool in ["t1", "t2"] {
        let (used, _) = interval(&plan, "use", tool);
        assert!(used > charged, "{}", plan.to_ipc());
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]

    /// Whatever the durations and counts, the schedule of a concurrent
    /// plan is valid and never longer than burning the matches one after
    /// the other.
    #[test]
    fn rescheduled_concurrent_plans_stay_valid(
        light in 3u32..9,
        mend in 1u32..4,
        matches in 1usize..4,
        hands in 1usize..3,
        fuses_seed in 0usize..100,
    ) {
        let per_match = (light / mend).max(1) as usize - usize::from(light % mend == 0);
        proptest::prop_assume!(per_match >= 1);
        let fuses = 1 + fuses_seed % (per_match * matches);
        let (domain, problem) = cellar(light, mend, matches, fuses, hands);
        let plan = temporal_plan(&domain, &problem);
        let serial = matches as f64 * (f64::from(light) + 0.01);
        proptest::prop_assert!(makespan(&plan) <= serial, "{}", plan.to_ipc());
    }
}

#[test]
fn static_over_all_conditions_bind_parameters_like_start_conditions() {
    // Sokoban's push names three cells, bound only by the static adjacency
    // it needs `over all`, which now binds them in the grounder's join
    // (IPC-2011 sokoban's grounding outlasted 30 s enumerating every
    // triple). On a corridor of 30 cells exactly the 2 * 28 adjacent
    // triples are pushes: a filter that dropped a needed binding would
    // leave no plan, one that kept a wrong one more pushes.
    let domain = "(define (domain corridor) (:requirements :typing :durative-actions)
      (:types cell)
      (:predicates (at-player ?c - cell) (at-stone ?c - cell) (clear ?c - cell)
                   (next ?a ?b ?c - cell))
      (:durative-action push :parameters (?p ?from ?to - cell)
        :duration (= ?duration 1)
        :condition (and (at start (at-player ?p)) (at start (at-stone ?from))
                        (at start (clear ?to)) (over all (next ?p ?from ?to)))
        :effect (and (at start (not (at-player ?p))) (at start (not (at-stone ?from)))
                     (at start (not (clear ?to))) (at end (at-player ?from))
                     (at end (at-stone ?to)) (at end (clear ?p)))))";
    let n = 30;
    let cells: Vec<String> = (0..n).map(|it| format!("c{it}")).collect();
    let mut init = String::from("(at-player c0) (at-stone c1)");
    for it in 2..n {
        init.push_str(&format!(" (clear c{it})"));
    }
    for it in 0..n - 2 {
        init.push_str(&format!(" (next c{} c{} c{})", it, it + 1, it + 2));
        init.push_str(&format!(" (next c{} c{} c{})", it + 2, it + 1, it));
    }
    let problem = format!(
        "(define (problem p) (:domain corridor) (:objects {} - cell) (:init {init})
          (:goal (at-stone c{})))",
        cells.join(" "),
        n - 1
    );
    let (domain, problem) = parse(domain, &problem);
    let outcome = solve(&domain, &problem, &Config::default());
    assert!(
        matches!(outcome.status, Status::Solved { .. }),
        "{:?}",
        outcome.status
    );
    let n_instantiated = outcome.statistics.n_instantiated;
    assert!(
        n_instantiated <= 2 * (n - 2),
        "{n_instantiated} instantiated"
    );
}
