//! Every comparison operator with the bound on either side, through the
//! whole engine: which bound is refined and to what.

use adkra::apply::Change;
use adkra::{Config, LearnerKind};

use crate::run;

fn domain(precondition: &str) -> String {
    format!(
        "(define (domain d) (:requirements :numeric-fluents)
  (:functions (x) (b))
  (:action act :parameters ()
    :precondition (and {precondition})
    :effect (and)))"
    )
}

const PROBLEM: &str =
    "(define (problem p) (:domain d) (:init (= (x) 0) (= (b) BOUND)) (:goal (and)))";

fn experience(successes: &[f64], failure: f64) -> String {
    let line = |value: f64, outcome: &str| {
        format!(
            r#"{{"action": "act", "args": [], "outcome": "{outcome}", "observed": {{"(x)": {value}}}}}"#
        ) + "\n"
    };
    let mut res: String = successes.iter().map(|it| line(*it, "succeeded")).collect();
    res.push_str(&line(failure, "failed"));
    res
}

/// Precondition, bound in the file, successes, failure, refined bound per
/// learner (paper, safe, version space, estimate: noise-free the middle of
/// the gap, as the version space).
type Case = (&'static str, f64, &'static [f64], f64, [f64; 4]);

#[test]
fn every_operator_on_either_side() {
    // Upper bounds: successes 1..=4, failure 7, bound 9.
    // Lower bounds: successes 6..=9, failure 3, bound 1.
    const UPPER: &[f64] = &[1.0, 2.0, 3.0, 4.0];
    const LOWER: &[f64] = &[6.0, 7.0, 8.0, 9.0];
    let cases: [Case; 8] = [
        ("(< (x) (b))", 9.0, UPPER, 7.0, [6.0, 4.0, 5.5, 5.5]),
        ("(> (b) (x))", 9.0, UPPER, 7.0, [6.0, 4.0, 5.5, 5.5]),
        ("(<= (x) (b))", 9.0, UPPER, 7.0, [6.0, 4.0, 5.5, 5.5]),
        ("(>= (b) (x))", 9.0, UPPER, 7.0, [6.0, 4.0, 5.5, 5.5]),
        ("(> (x) (b))", 1.0, LOWER, 3.0, [4.0, 6.0, 4.5, 4.5]),
        ("(< (b) (x))", 1.0, LOWER, 3.0, [4.0, 6.0, 4.5, 4.5]),
        ("(>= (x) (b))", 1.0, LOWER, 3.0, [4.0, 6.0, 4.5, 4.5]),
        ("(<= (b) (x))", 1.0, LOWER, 3.0, [4.0, 6.0, 4.5, 4.5]),
    ];
    for (precondition, bound, successes, failure, expected) in cases {
        let domain = domain(precondition);
        let problem = PROBLEM.replace("BOUND", &bound.to_string());
        let jsonl = experience(successes, failure);
        for (learner, expected) in [
            LearnerKind::Paper,
            LearnerKind::Safe,
            LearnerKind::VersionSpace,
            LearnerKind::Estimate,
        ]
        .into_iter()
        .zip(expected)
        {
            let config = Config {
                learner,
                observed: vec!["x".into()],
                ..Config::default()
            };
            let run = run(&domain, &problem, &jsonl, config);
            let changes = run.engine.changes();
            let [Change::Bound(change)] = changes.as_slice() else {
                panic!("{precondition} {learner:?}: {changes:?}");
            };
            assert_eq!(
                change.target.to_string(),
                "(b)",
                "{precondition} {learner:?}"
            );
            assert_eq!(change.new, expected, "{precondition} {learner:?}");
            assert_eq!(
                run.problem,
                problem.replace(
                    &format!("(= (b) {bound})"),
                    &format!("(= (b) {})", pddl_parse::ast::format_number(expected))
                ),
            );
        }
    }
}

/// A number in the domain is refined in place, on either side.
#[test]
fn domain_constants_on_either_side() {
    for (precondition, refined) in [
        ("(< (x) 9)", "(< (x) 6)"),
        ("(> 9 (x))", "(> 6 (x))"),
        ("(< (x) (+ (b) 2))", "(< (x) (+ (b) 2))"),
    ] {
        let domain = domain(precondition);
        let problem = PROBLEM.replace("BOUND", "7");
        let jsonl = experience(&[1.0, 2.0, 3.0, 4.0], 7.0);
        // The paper's step (the default learner takes the middle of the
        // gap, 5.5: `learned_value_for_every_comparison_and_learner`).
        let config = Config {
            learner: LearnerKind::Paper,
            observed: vec!["x".into()],
            ..Config::default()
        };
        let run = run(&domain, &problem, &jsonl, config);
        assert_eq!(
            run.domain,
            domain.replace(precondition, refined),
            "{precondition}"
        );
        if precondition.contains("(b)") {
            // The handle of `(+ (b) 2)` is `(b)`: 7 + 2 = 9 becomes 6, so `(b)` is 4.
            assert_eq!(run.problem, problem.replace("(= (b) 7)", "(= (b) 4)"));
        }
    }
}
