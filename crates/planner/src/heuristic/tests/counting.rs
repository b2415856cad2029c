//! Operator counting is a lower bound where its program is a relaxation
//! (every net change constant): along a validated plan, the value in each
//! state never exceeds the length of the plan's remaining suffix, which is
//! a plan from that state. The oracle is the plan, not the program.

use super::paths::{benchmark_dir, corpus_problems};
use crate::heuristic::counting::OperatorCounting;
use crate::search::{solve_task, Config, Limits};
use crate::state::{apply, ApplyScratch, State};
use crate::task::Task;
use crate::Status;
use pddl_parse::{parse_domain, parse_problem, FileId};
use std::path::Path;
use std::time::Duration;

/// Benchmark instances whose actions consume what preconditions bound.
const BENCHMARK_INSTANCES: [&str; 4] = [
    "markettrader/p01",
    "markettrader/p07",
    "ipc2002-settlers/p01",
    "counters/p03",
];

fn task_of(domain: &Path, problem: &Path) -> Task {
    try_task_of(domain, problem).expect("grounds")
}

fn try_task_of(domain: &Path, problem: &Path) -> Result<Task, crate::GroundError> {
    let domain_text = std::fs::read_to_string(domain).expect("readable");
    let problem_text = std::fs::read_to_string(problem).expect("readable");
    let domain = parse_domain(&domain_text, FileId(0)).tree;
    let problem = parse_problem(&problem_text, FileId(1)).tree;
    crate::ground(&domain, &problem)
}

/// The number of suffixes checked (0 when the task has no consumption
/// to count, its program is no relaxation, or no plan was found).
fn check_suffixes(name: &str, task: &Task) -> usize {
    let counting = OperatorCounting::new(task, true);
    if !counting.sees_consumption() || !counting.is_relaxation() {
        return 0;
    }
    let config = Config::default();
    let outcome = solve_task(task, &config, &Limits::timeout(Duration::from_secs(20)));
    let Status::Solved { plan, .. } = outcome.status else {
        return 0;
    };
    let (ops, _) = crate::replay::replay(task, &plan).expect("our plan replays");
    let mut state = State::initial(task);
    let mut next = state.clone();
    let mut scratch = ApplyScratch::default();
    for (done, &op) in ops.iter().enumerate() {
        let remaining = (ops.len() - done) as f64;
        match counting.evaluate(&state) {
            Some(Ok(value)) => assert!(
                value <= remaining + 1e-6,
                "{name}, after {done} steps: hlp {value} > the {remaining} steps left"
            ),
            Some(Err(())) => panic!("{name}, after {done} steps: infeasible, yet a plan exists"),
            // A solver failure is allowed (the heuristic falls back).
            None => {}
        }
        assert!(apply(
            task,
            &task.ops[op.0 as usize],
            &state,
            &mut next,
            &mut scratch
        ));
        std::mem::swap(&mut state, &mut next);
    }
    ops.len()
}

#[test]
fn the_program_never_overestimates_a_remaining_plan() {
    let mut checked = Vec::new();
    if let Some(corpus) = corpus_problems() {
        for (domain_dir, problems) in corpus {
            for problem in problems {
                let name = problem.display().to_string();
                // Timed literals have no sequential task (`corpus/shop`).
                let task = match try_task_of(&domain_dir.join("domain.pddl"), &problem) {
                    Ok(task) => task,
                    Err(crate::GroundError::Unsupported { construct, .. }) => {
                        eprintln!("skipping {name}: {construct}");
                        continue;
                    }
                    Err(error) => panic!("{name}: {error}"),
                };
                if check_suffixes(&name, &task) > 0 {
                    checked.push(name);
                }
            }
        }
    }
    match benchmark_dir() {
        None => eprintln!("skipping the benchmark instances: ../shared/benchmarks is absent"),
        Some(dir) => {
            for instance in BENCHMARK_INSTANCES {
                let (domain, problem) = instance.split_once('/').expect("domain/problem");
                let folder = dir.join(domain);
                let task = task_of(
                    &folder.join("domain.pddl"),
                    &folder.join(format!("{problem}.pddl")),
                );
                if check_suffixes(instance, &task) > 0 {
                    checked.push(instance.to_owned());
                }
            }
        }
    }
    // The corpus's bazaar is a relaxation with consumption, so the test
    // cannot pass by checking nothing.
    assert!(
        checked.iter().any(|it| it.contains("bazaar")),
        "checked: {checked:?}"
    );
    eprintln!("suffix bounds checked on {checked:?}");
}
