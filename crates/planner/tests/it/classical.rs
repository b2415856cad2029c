//! The classical IPC tasks of `../shared/benchmarks/classical` (1998-2023,
//! STRIPS and ADL), each with a short limit: the planner never calls a task
//! that Fast Downward solves "unsolvable", never fails on or refuses an
//! input (derived predicates included), and
//! every plan it returns passes the lifted validator. Coverage and speed
//! are the benchmark's business (`cargo xtask bench planner`).

use crate::ground_reference::benchmark_pairs;
use crate::support::shared_benchmarks;
use pddl_parse::{parse_domain, parse_problem, FileId};
use planner::{solve, Config, Status};
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Duration;

/// Tasks no planner solves: IPC-1998 mystery has unsolvable problems
/// (Fast Downward's LAMA-first finds no plan for prob04 either, and its
/// relaxed reachability proves it).
const KNOWN_UNSOLVABLE: [&str; 1] = ["mystery/prob04.pddl"];

/// Per-task limit: long enough to ground nearly every task in a debug
/// build, short enough for the suite.
const LIMIT: Duration = Duration::from_secs(2);

fn verdict(domain_path: &PathBuf, problem_path: &PathBuf) -> Result<&'static str, String> {
    let read = |path: &PathBuf| std::fs::read_to_string(path).map_err(|e| e.to_string());
    let domain = parse_domain(&read(domain_path)?, FileId(0)).tree;
    let problem = parse_problem(&read(problem_path)?, FileId(1)).tree;
    let config = Config {
        timeout: Some(LIMIT),
        memory_limit: Some(2 << 30),
        ..Config::default()
    };
    let name = format!(
        "{}/{}",
        problem_path
            .parent()
            .and_then(|it| it.file_name())
            .unwrap_or_default()
            .to_string_lossy(),
        problem_path
            .file_name()
            .unwrap_or_default()
            .to_string_lossy()
    );
    match solve(&domain, &problem, &config).status {
        Status::Solved { plan, .. } => {
            let report = planner::validate::validate(&domain, &problem, &plan);
            if report.is_valid() {
                Ok("solved")
            } else {
                Err(format!("{name}: the validator rejects the plan: {report}"))
            }
        }
        Status::Unsolvable if KNOWN_UNSOLVABLE.contains(&name.as_str()) => Ok("unsolvable"),
        Status::Unsolvable => Err(format!("{name}: called unsolvable")),
        Status::Timeout | Status::MemoryLimit => Ok("stopped"),
        Status::Cancelled => Err(format!("{name}: cancelled without a cancel flag")),
        // Every construct of the classical tracks is supported (derived
        // predicates included), so any error is a failure.
        Status::Error(error) => Err(format!("{name}: {error}")),
    }
}

#[test]
fn no_wrong_verdict_on_the_classical_benchmarks() {
    let Some(root) = shared_benchmarks("classical") else {
        return;
    };
    let pairs = Mutex::new(benchmark_pairs(&root));
    let results = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| loop {
                let Some((domain, problem)) = pairs.lock().unwrap().pop() else {
                    break;
                };
                let res = verdict(&domain, &problem);
                results.lock().unwrap().push(res);
            });
        }
    });
    let results = results.into_inner().unwrap();
    let mut counts = std::collections::BTreeMap::new();
    let mut failures = Vec::new();
    for res in &results {
        match res {
            Ok(kind) => *counts.entry(*kind).or_insert(0) += 1,
            Err(failure) => failures.push(failure.clone()),
        }
    }
    eprintln!("classical: {} tasks, {counts:?}", results.len());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(
        results.len() > 200,
        "only {} classical tasks found",
        results.len()
    );
}
