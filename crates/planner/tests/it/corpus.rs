//! `corpus/<domain>/pNN.pddl` with `; optimal-cost: N`, `; unsolvable` or
//! `; needs-concurrency` comments, solved by every (search, heuristic)
//! pair. Plans are checked by the independent lifted validator; admissible
//! A* must hit the optimum; a task no sequential schedule solves is
//! refused as needing concurrency, never called unsolvable.

use crate::support::{configs, corpus_problems, label};
use pddl_parse::{parse_domain, parse_problem, FileId};
use planner::{solve, Status};
use std::time::Duration;

enum Expected {
    Optimal(f64),
    Unsolvable,
    NeedsConcurrency,
    Unknown,
}

fn expected(text: &str) -> Expected {
    for line in text.lines() {
        let line = line.trim();
        if let Some(rest) = line.strip_prefix("; optimal-cost:") {
            if let Ok(value) = rest.trim().parse() {
                return Expected::Optimal(value);
            }
        }
        if line.starts_with("; unsolvable") {
            return Expected::Unsolvable;
        }
        if line.starts_with("; needs-concurrency") {
            return Expected::NeedsConcurrency;
        }
    }
    Expected::Unknown
}

#[test]
fn every_pair_on_the_corpus() {
    let Some(corpus) = corpus_problems() else {
        return;
    };
    let mut n_checked = 0;
    for (domain_dir, problems) in &corpus {
        let domain_text = std::fs::read_to_string(domain_dir.join("domain.pddl")).expect("domain");
        let domain = parse_domain(&domain_text, FileId(0));
        for problem_path in problems {
            let problem_text = std::fs::read_to_string(problem_path).expect("problem");
            let problem = parse_problem(&problem_text, FileId(1));
            let expected = expected(&problem_text);
            for mut config in configs() {
                config.timeout = Some(Duration::from_secs(20));
                let label = format!("{} {}", problem_path.display(), label(&config));
                let outcome = solve(&domain.tree, &problem.tree, &config);
                match (&outcome.status, &expected) {
                    (
                        Status::Solved { plan, cost },
                        Expected::Unsolvable | Expected::NeedsConcurrency,
                    ) => {
                        panic!("{label}: plan {plan:?} (cost {cost}) for an unsolvable problem")
                    }
                    (Status::Solved { plan, cost }, expected) => {
                        let report = planner::validate::validate(&domain.tree, &problem.tree, plan);
                        assert!(report.is_valid(), "{label}: {report:?}");
                        let validated = report.cost().unwrap_or(f64::NAN);
                        assert!(
                            (validated - cost.into_inner()).abs() < 1e-6,
                            "{label}: planner says {cost}, validator {validated}"
                        );
                        if let Expected::Optimal(optimal) = expected {
                            if config.engine.is_optimal() {
                                assert!(
                                    (validated - optimal).abs() < 1e-6,
                                    "{label}: cost {validated}, optimum {optimal}"
                                );
                            } else {
                                assert!(validated >= optimal - 1e-6, "{label}: below the optimum");
                            }
                        }
                    }
                    (Status::Unsolvable, Expected::Unsolvable) => {}
                    (
                        Status::Error(planner::GroundError::Unsupported { construct, .. }),
                        Expected::NeedsConcurrency,
                    ) if construct.contains("concurrent actions") => {}
                    // Exhaustive search on a large unsolvable space may time
                    // out; anything else is a failure.
                    (Status::Timeout, Expected::Unsolvable)
                        if config.engine.heuristic() == Some(planner::HeuristicKind::Blind) => {}
                    (status, _) => panic!("{label}: unexpected {status:?}"),
                }
                n_checked += 1;
            }
        }
    }
    eprintln!("checked {n_checked} (problem, configuration) pairs");
}
