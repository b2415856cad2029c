//! Goals that are conjunctions of many disjunctions are planned as clauses,
//! never multiplied out into a normal form (which has 4^15 disjuncts for
//! `corpus/spread/p02.pddl`).

use crate::support::{parse, workspace_root};
use planner::{ground, solve, Config, Status};

fn corpus_task(problem: &str) -> (pddl_parse::ast::Domain, pddl_parse::ast::Problem) {
    let dir = workspace_root().join("corpus/spread");
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).expect("corpus file");
    parse(&read("domain.pddl"), &read(problem))
}

#[test]
fn pairwise_apart_goals_are_kept_as_clauses_and_solved() {
    for problem in ["p01.pddl", "p02.pddl"] {
        let (domain, problem_tree) = corpus_task(problem);
        let task = ground(&domain, &problem_tree).expect("grounds");
        assert!(
            task.goal_clauses.len() >= 10,
            "{problem}: {} clauses",
            task.goal_clauses.len()
        );
        let outcome = solve(&domain, &problem_tree, &Config::default());
        let Status::Solved { plan, .. } = outcome.status else {
            panic!("{problem}: {:?}", outcome.status);
        };
        let report = planner::validate::validate(&domain, &problem_tree, &plan);
        assert!(report.is_valid(), "{problem}: {report}");
    }
}

#[test]
fn a_clause_no_reachable_state_satisfies_is_proved_unsolvable() {
    let domain =
        std::fs::read_to_string(workspace_root().join("corpus/spread/domain.pddl")).unwrap();
    // Five blocks cannot be pairwise apart on a 2 x 2 grid.
    let mut goal = String::new();
    let blocks = ["b1", "b2", "b3", "b4", "b5"];
    for (idx, a) in blocks.iter().enumerate() {
        for b in &blocks[idx + 1..] {
            goal.push_str(&format!(
                "(or (not (= (x {a}) (x {b}))) (not (= (y {a}) (y {b}))))"
            ));
        }
    }
    let init: String = blocks
        .iter()
        .map(|b| format!("(= (x {b}) 1) (= (y {b}) 1)"))
        .collect();
    let problem = format!(
        "(define (problem tight) (:domain spread) (:objects b1 b2 b3 b4 b5 - block)
           (:init (= (max-x) 2) (= (max-y) 2) {init}) (:goal (and {goal})))"
    );
    let (domain, problem) = parse(&domain, &problem);
    assert!(!ground(&domain, &problem).unwrap().goal_clauses.is_empty());
    let outcome = solve(&domain, &problem, &Config::default());
    assert_eq!(outcome.status, Status::Unsolvable);
}
