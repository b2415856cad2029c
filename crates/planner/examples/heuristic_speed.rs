//! `cargo run -p planner --release --example heuristic_speed -- [BENCHMARKS]
//! [domain/pNN ...] [states=N] [search=on|off] [timeout=S]`: heuristic
//! evaluation speed, printed as a table.
//!
//! For each instance it samples states by seeded random walks from the
//! initial state (the same states on every run and build), then times
//! `hmax`, `hadd` and `hmrp` (the last two with helpful actions and unit
//! costs, as greedy search asks for them) over those states, repeating
//! until each measurement takes at least 0.3 s. With `search=on` it also
//! runs the default portfolio and reports its search time and evaluations.
//! `BENCHMARKS` defaults to `/work/shared/benchmarks/numeric`.

use planner::heuristic::{Heuristic, HeuristicKind};
use planner::state::{successor, State};
use planner::task::{OpId, Task};
use planner::{solve, Config, Status};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const DEFAULT_INSTANCES: [&str; 8] = [
    "ipc2002-driverlog/p20",
    "rover/p10",
    "ipc2002-rovers/p09",
    "zenotravel/p15",
    "sailing/p15",
    "farmland/p10",
    "counters/p10",
    "ipc2002-settlers/p05",
];

fn main() {
    let mut benchmarks = PathBuf::from("/work/shared/benchmarks/numeric");
    let mut instances: Vec<String> = Vec::new();
    let mut n_states = 2000usize;
    let mut with_search = true;
    let mut timeout = 60.0;
    for arg in std::env::args().skip(1) {
        match arg.split_once('=') {
            Some(("states", value)) => n_states = value.parse().unwrap_or(n_states),
            Some(("search", value)) => with_search = value != "off",
            Some(("timeout", value)) => timeout = value.parse().unwrap_or(timeout),
            _ if Path::new(&arg).is_dir() => benchmarks = PathBuf::from(arg),
            _ => instances.push(arg),
        }
    }
    if instances.is_empty() {
        instances = DEFAULT_INSTANCES.iter().map(|it| it.to_string()).collect();
    }
    println!(
        "| instance | ops | states | hmax ms/eval | hadd ms/eval | hmrp ms/eval | search s | evals | search ms/eval |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for instance in &instances {
        let Some((domain_name, problem_name)) = instance.split_once('/') else {
            eprintln!("skipping {instance}: expected DOMAIN/PROBLEM");
            continue;
        };
        let domain_path = benchmarks.join(domain_name).join("domain.pddl");
        let problem_path = benchmarks
            .join(domain_name)
            .join(format!("{problem_name}.pddl"));
        let (Ok(domain_text), Ok(problem_text)) = (
            std::fs::read_to_string(&domain_path),
            std::fs::read_to_string(&problem_path),
        ) else {
            eprintln!("skipping {instance}: cannot read its files");
            continue;
        };
        let domain = pddl_parse::parse_domain(&domain_text, pddl_parse::FileId(0)).tree;
        let problem = pddl_parse::parse_problem(&problem_text, pddl_parse::FileId(1)).tree;
        let task = match planner::ground(&domain, &problem) {
            Ok(task) => task,
            Err(err) => {
                eprintln!("skipping {instance}: {err}");
                continue;
            }
        };
        let states = sample_states(&task, n_states, 0x9e37_79b9_7f4a_7c15);
        let hmax = time_per_eval(&task, &states, HeuristicKind::Hmax, false, false);
        let hadd = time_per_eval(&task, &states, HeuristicKind::Hadd, true, true);
        let hmrp = time_per_eval(&task, &states, HeuristicKind::Hmrp, true, true);
        let search = if with_search {
            let config = Config {
                timeout: Some(Duration::from_secs_f64(timeout)),
                ..Config::default()
            };
            let outcome = solve(&domain, &problem, &config);
            let seconds = outcome.statistics.search_time.as_secs_f64();
            let evaluated = outcome.statistics.evaluated;
            let solved = matches!(outcome.status, Status::Solved { .. });
            format!(
                "{seconds:.3}{} | {evaluated} | {:.4}",
                if solved { "" } else { " (unsolved)" },
                seconds * 1e3 / evaluated.max(1) as f64
            )
        } else {
            "- | - | -".to_string()
        };
        println!(
            "| {instance} | {} | {} | {hmax:.4} | {hadd:.4} | {hmrp:.4} | {search} |",
            task.ops.len(),
            states.len()
        );
    }
}

/// Up to `n_states` states (with repeats) visited by random walks of at
/// most 200 steps from the initial state, driven by a xorshift generator.
fn sample_states(task: &Task, n_states: usize, seed: u64) -> Vec<State> {
    let mut random = seed;
    let mut next_random = move || {
        random ^= random << 13;
        random ^= random >> 7;
        random ^= random << 17;
        random
    };
    let init = State::initial(task);
    let mut res = Vec::with_capacity(n_states);
    let mut n_walks = 0;
    while res.len() < n_states && n_walks < 10 * n_states {
        n_walks += 1;
        let mut state = init.clone();
        res.push(state.clone());
        for _ in 0..200 {
            if res.len() >= n_states {
                break;
            }
            // Every successor, through the public one-step semantics: the
            // walk only picks states, it is not what is timed.
            let mut successors: Vec<State> = (0..task.ops.len() as u32)
                .filter_map(|op| successor(task, OpId(op), &state))
                .collect();
            if successors.is_empty() {
                break;
            }
            let pick = (next_random() % successors.len() as u64) as usize;
            let next = successors.swap_remove(pick);
            state = next;
            res.push(state.clone());
        }
    }
    res
}

/// Milliseconds per evaluation of `kind` over `states`.
fn time_per_eval(
    task: &Task,
    states: &[State],
    kind: HeuristicKind,
    unit_costs: bool,
    helpful: bool,
) -> f64 {
    let mut heuristic = Heuristic::new(task, kind, unit_costs);
    let mut helpful_ops = Vec::new();
    let mut n_evaluations = 0u64;
    let mut checksum = 0.0;
    let started = Instant::now();
    while n_evaluations == 0 || started.elapsed() < Duration::from_millis(300) {
        for state in states {
            let helpful_out = helpful.then_some(&mut helpful_ops);
            if let Some(value) = heuristic.evaluate(task, state, helpful_out) {
                checksum += value;
            }
            n_evaluations += 1;
        }
    }
    std::hint::black_box(checksum);
    started.elapsed().as_secs_f64() * 1e3 / n_evaluations as f64
}
