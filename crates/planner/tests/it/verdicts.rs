//! Every task of `../shared/benchmarks/classical` (IPC 1998-2023, STRIPS and
//! ADL) and `../shared/benchmarks/numeric` (IPC 2002 and 2023), each with a
//! short limit: the planner never calls a solvable task "unsolvable", never
//! fails on or refuses an input (derived predicates included), and every
//! plan it returns passes the lifted validator, which shares neither the
//! grounder nor the search with it. Coverage and speed are the benchmark's
//! business (`cargo xtask bench planner`).

use crate::ground_reference::benchmark_pairs;
use crate::support::shared_benchmarks;
use pddl_parse::{parse_domain, parse_problem, FileId};
use planner::{solve, Config, Status};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Duration;

/// A task no planner can solve, with the argument that shows it, so that a
/// reader can check the exception instead of trusting it.
struct KnownUnsolvable {
    task: &'static str,
    why: &'static str,
}

const CLASSICAL_UNSOLVABLE: &[KnownUnsolvable] = &[KnownUnsolvable {
    task: "mystery/prob04.pddl",
    why: "IPC-1998 mystery has unsolvable problems; Fast Downward's relaxed \
          reachability proves this one unsolvable too",
}];

/// IPC-2023's settlersnumeric p07 is IPC-2002's settlers instance 8 again,
/// with the same map.
const NUMERIC_UNSOLVABLE: &[KnownUnsolvable] = &[
    KnownUnsolvable {
        task: "ipc2002-settlers/p08.pddl",
        why: SETTLERS_8,
    },
    KnownUnsolvable {
        task: "settlersnumeric/p07.pddl",
        why: SETTLERS_8,
    },
];

const SETTLERS_8: &str = "the goal (connected-by-rail location6 location3) needs \
    build-rail, whose precondition (connected-by-land location6 location3) is \
    static and false in :init";

/// Per-task limit: long enough to ground nearly every task in a debug
/// build, short enough for the suite.
const LIMIT: Duration = Duration::from_secs(2);

/// `folder/file` of a problem, as the exception lists name it.
fn task_name(problem_path: &Path) -> String {
    let file = |path: Option<&Path>| {
        path.and_then(|it| it.file_name())
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned()
    };
    format!(
        "{}/{}",
        file(problem_path.parent()),
        file(Some(problem_path))
    )
}

fn verdict(
    domain_path: &PathBuf,
    problem_path: &PathBuf,
    known_unsolvable: &[KnownUnsolvable],
) -> Result<&'static str, String> {
    let read = |path: &PathBuf| std::fs::read_to_string(path).map_err(|e| e.to_string());
    let domain = parse_domain(&read(domain_path)?, FileId(0)).tree;
    let problem = parse_problem(&read(problem_path)?, FileId(1)).tree;
    let config = Config {
        timeout: Some(LIMIT),
        memory_limit: Some(2 << 30),
        ..Config::default()
    };
    let name = task_name(problem_path);
    match solve(&domain, &problem, &config).status {
        Status::Solved { plan, .. } => {
            let report = planner::validate::validate(&domain, &problem, &plan);
            if report.is_valid() {
                Ok("solved")
            } else {
                Err(format!("{name}: the validator rejects the plan: {report}"))
            }
        }
        Status::Unsolvable => match known_unsolvable.iter().find(|it| it.task == name) {
            Some(known) => {
                eprintln!("{name}: unsolvable, as expected: {}", known.why);
                Ok("unsolvable")
            }
            None => Err(format!("{name}: called unsolvable")),
        },
        Status::Timeout | Status::MemoryLimit => Ok("stopped"),
        Status::Cancelled => Err(format!("{name}: cancelled without a cancel flag")),
        // Every construct of these tracks is supported (derived predicates
        // included), so any error is a failure.
        Status::Error(error) => Err(format!("{name}: {error}")),
    }
}

/// Runs every task of `folder` on two threads and fails with the list of
/// wrong verdicts; `min_tasks` guards against a folder that went missing
/// in part.
fn sweep(folder: &str, known_unsolvable: &[KnownUnsolvable], min_tasks: usize) {
    let Some(root) = shared_benchmarks(folder) else {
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
                let res = verdict(&domain, &problem, known_unsolvable);
                results.lock().unwrap().push(res);
            });
        }
    });
    let results = results.into_inner().unwrap();
    let mut counts = BTreeMap::new();
    let mut failures = Vec::new();
    for res in &results {
        match res {
            Ok(kind) => *counts.entry(*kind).or_insert(0) += 1,
            Err(failure) => failures.push(failure.clone()),
        }
    }
    eprintln!("{folder}: {} tasks, {counts:?}", results.len());
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(
        results.len() >= min_tasks,
        "only {} {folder} tasks found",
        results.len()
    );
}

#[test]
fn no_wrong_verdict_on_the_classical_benchmarks() {
    sweep("classical", CLASSICAL_UNSOLVABLE, 200);
}

#[test]
fn no_wrong_verdict_on_the_numeric_benchmarks() {
    sweep("numeric", NUMERIC_UNSOLVABLE, 300);
}
