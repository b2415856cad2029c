//! `--timeout` and `--memory-limit` hold from grounding on, and every value
//! the flags accept works: none panics.

use super::{run, scratch};

const COUNTER_DOMAIN: &str = "corpus/counters-lite/domain.pddl";

/// A task whose one action has a quadratic number of bindings: grounding
/// alone would take minutes and gigabytes.
fn quadratic_task(n_objects: usize) -> (String, String) {
    let dir = scratch("limits-quadratic");
    let domain = "(define (domain quad) (:requirements :strips :typing) (:types obj)
      (:predicates (free ?x - obj) (linked ?a ?b - obj))
      (:action link :parameters (?a ?b - obj)
        :precondition (and (free ?a) (free ?b)) :effect (linked ?a ?b)))";
    let objects: Vec<String> = (0..n_objects).map(|it| format!("o{it}")).collect();
    let init: Vec<String> = objects.iter().map(|it| format!("(free {it})")).collect();
    let problem = format!(
        "(define (problem q) (:domain quad) (:objects {} - obj) (:init {}) (:goal (linked o0 o1)))",
        objects.join(" "),
        init.join(" ")
    );
    let domain_path = dir.join("domain.pddl");
    let problem_path = dir.join("problem.pddl");
    std::fs::write(&domain_path, domain).unwrap();
    std::fs::write(&problem_path, problem).unwrap();
    (
        domain_path.display().to_string(),
        problem_path.display().to_string(),
    )
}

#[test]
fn the_memory_limit_stops_grounding() {
    let (domain, problem) = quadratic_task(20_000);
    let res = run(&[
        "plan",
        &domain,
        &problem,
        "--memory-limit",
        "200",
        "--timeout",
        "60",
    ]);
    assert_eq!(res.code, 5, "{}{}", res.stdout, res.stderr);
    assert!(
        res.stdout.contains("reason: memory limit"),
        "{}",
        res.stdout
    );
}

#[test]
fn the_timeout_stops_grounding() {
    let (domain, problem) = quadratic_task(20_000);
    let res = run(&["plan", &domain, &problem, "--timeout", "0.5"]);
    assert_eq!(res.code, 4, "{}{}", res.stdout, res.stderr);
    assert!(res.stdout.contains("reason: timeout"), "{}", res.stdout);
}

#[test]
fn every_accepted_flag_value_works_and_none_panics() {
    let problem = "corpus/counters-lite/p01.pddl";
    for timeout in ["1e19", "1e300", "18446744073709551616", "0.000001", "5"] {
        let res = run(&["plan", COUNTER_DOMAIN, problem, "--timeout", timeout]);
        assert!(
            matches!(res.code, 0 | 4),
            "--timeout {timeout}: {}{}",
            res.stdout,
            res.stderr
        );
    }
    for memory in ["1e300", "1e19", "0.000001", "64"] {
        let res = run(&["plan", COUNTER_DOMAIN, problem, "--memory-limit", memory]);
        assert!(
            matches!(res.code, 0 | 5),
            "--memory-limit {memory}: {}{}",
            res.stdout,
            res.stderr
        );
    }
    for epsilon in ["1e-300", "0.5"] {
        let res = run(&["plan", COUNTER_DOMAIN, problem, "--epsilon", epsilon]);
        assert_eq!(
            res.code, 0,
            "--epsilon {epsilon}: {}{}",
            res.stdout, res.stderr
        );
    }
    for weight in ["1", "1e300"] {
        let res = run(&[
            "plan",
            COUNTER_DOMAIN,
            problem,
            "--search",
            "wastar",
            "--weight",
            weight,
        ]);
        assert_eq!(
            res.code, 0,
            "--weight {weight}: {}{}",
            res.stdout, res.stderr
        );
    }
    for (flag, value) in [
        ("--timeout", "inf"),
        ("--timeout", "NaN"),
        ("--timeout", "-1"),
        ("--timeout", "0"),
        ("--memory-limit", "-5"),
        ("--memory-limit", "inf"),
        ("--weight", "0.5"),
        ("--weight", "inf"),
        ("--epsilon", "0"),
        ("--epsilon", "-0.001"),
        ("--epsilon", "NaN"),
        ("--epsilon", "1e300"),
    ] {
        // `--flag=value`, so that clap takes `-1` as the value.
        let assignment = format!("{flag}={value}");
        let res = run(&["plan", COUNTER_DOMAIN, problem, &assignment]);
        assert_eq!(
            res.code, 2,
            "{flag} {value} is a usage error: {}{}",
            res.stdout, res.stderr
        );
        assert!(res.stderr.contains(flag), "{flag} {value}: {}", res.stderr);
    }
}
