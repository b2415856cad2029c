//! The optimised relaxation agrees bit for bit with the reference
//! implementation (`reference.rs`): same goal cost, same relaxed
//! plan cost and the same helpful operators in the same order, for hmax,
//! hadd and hmrp, with unit and actual costs, over states sampled by
//! seeded random walks on the corpus and on benchmark instances.

use super::paths::{benchmark_dir, corpus_problems, workspace_root};
use super::reference::ReferenceRelaxation;
use crate::heuristic::{HeuristicKind, Relaxation};
use crate::search::SuccessorGenerator;
use crate::state::{apply, ApplyScratch, State};
use crate::task::{OpId, Task};
use pddl_parse::{parse_domain, parse_problem, FileId};
use std::path::Path;

const KINDS: [HeuristicKind; 3] = [
    HeuristicKind::Hmax,
    HeuristicKind::Hadd,
    HeuristicKind::Hmrp,
];

/// Benchmark instances from different domains (propositional-heavy,
/// numeric resources, counters, non-linear and conditional effects).
const BENCHMARK_INSTANCES: [&str; 12] = [
    "ipc2002-driverlog/p05",
    "rover/p04",
    "ipc2002-rovers/p04",
    "zenotravel/p05",
    "sailing/p05",
    "farmland/p05",
    "counters/p05",
    "ipc2002-settlers/p02",
    "fo-counters/p04",
    "markettrader/p02",
    "sugar/p03",
    "ext-plant-watering/p03",
];

/// `n_states` states (with repeats) from random walks of at most 60 steps.
fn sample_states(task: &Task, n_states: usize, seed: u64) -> Vec<State> {
    let generator = SuccessorGenerator::new(task);
    let mut scratch = ApplyScratch::default();
    let mut applicable: Vec<OpId> = Vec::new();
    let mut random = seed;
    let init = State::initial(task);
    let mut res = Vec::new();
    let mut n_walks = 0;
    while res.len() < n_states && n_walks < 4 * n_states {
        n_walks += 1;
        let mut state = init.clone();
        res.push(state.clone());
        for _ in 0..60 {
            generator.applicable(task, &state, &mut applicable);
            if applicable.is_empty() || res.len() >= n_states {
                break;
            }
            random ^= random << 13;
            random ^= random >> 7;
            random ^= random << 17;
            let op = applicable[(random % applicable.len() as u64) as usize];
            let mut next = state.clone();
            if !apply(
                task,
                &task.ops[op.0 as usize],
                &state,
                &mut next,
                &mut scratch,
            ) {
                break;
            }
            state = next;
            res.push(state.clone());
        }
    }
    res
}

/// Compares both implementations on `states`; returns the number of
/// comparisons.
fn compare_on(name: &str, task: &Task, states: &[State]) -> usize {
    let mut n_compared = 0;
    for kind in KINDS {
        for unit_costs in [false, true] {
            let mut fast = Relaxation::new(task, kind, unit_costs);
            let mut reference = ReferenceRelaxation::new(task, kind, unit_costs);
            let (mut fast_helpful, mut reference_helpful) = (Vec::new(), Vec::new());
            for (state_idx, state) in states.iter().enumerate() {
                let context = format!("{name} {kind:?} unit={unit_costs} state {state_idx}");
                // With the plan and helpful actions.
                let fast_pair = fast.evaluate_both(state, Some(&mut fast_helpful), true);
                let reference_pair =
                    reference.evaluate_both(state, Some(&mut reference_helpful), true);
                assert_eq!(
                    fast_pair.map(|(a, b)| (a.to_bits(), b.to_bits())),
                    reference_pair.map(|(a, b)| (a.to_bits(), b.to_bits())),
                    "{context}: {fast_pair:?} vs {reference_pair:?}"
                );
                assert_eq!(fast_helpful, reference_helpful, "{context}: helpful");
                // The plain value (no plan extracted unless the kind needs it).
                let fast_value = fast.evaluate(state, None);
                let reference_value = reference.evaluate(state, None);
                assert_eq!(
                    fast_value.map(f64::to_bits),
                    reference_value.map(f64::to_bits),
                    "{context}: value {fast_value:?} vs {reference_value:?}"
                );
                n_compared += 1;
            }
        }
    }
    n_compared
}

fn load(domain_path: &Path, problem_path: &Path) -> Option<Task> {
    let domain_text = std::fs::read_to_string(domain_path).ok()?;
    let problem_text = std::fs::read_to_string(problem_path).ok()?;
    let domain = parse_domain(&domain_text, FileId(0));
    let problem = parse_problem(&problem_text, FileId(1));
    crate::ground(&domain.tree, &problem.tree).ok()
}

#[test]
fn optimised_relaxation_matches_the_reference_on_the_corpus() {
    let Some(corpus) = corpus_problems() else {
        return;
    };
    let mut n_compared = 0;
    for (domain_dir, problems) in &corpus {
        for problem_path in problems {
            let Some(task) = load(&domain_dir.join("domain.pddl"), problem_path) else {
                continue;
            };
            let states = sample_states(&task, 150, 0x2545_f491_4f6c_dd1d);
            n_compared += compare_on(&problem_path.display().to_string(), &task, &states);
        }
    }
    assert!(n_compared > 1000, "only {n_compared} comparisons");
}

#[test]
fn optimised_relaxation_matches_the_reference_on_benchmarks() {
    let Some(dir) = benchmark_dir() else {
        return;
    };
    let mut n_compared = 0;
    for instance in BENCHMARK_INSTANCES {
        let Some((domain_name, problem_name)) = instance.split_once('/') else {
            continue;
        };
        let domain_path = dir.join(domain_name).join("domain.pddl");
        let problem_path = dir.join(domain_name).join(format!("{problem_name}.pddl"));
        let Some(task) = load(&domain_path, &problem_path) else {
            eprintln!("skipping {instance}: not readable or not groundable");
            continue;
        };
        let states = sample_states(&task, 60, 0x9e37_79b9_7f4a_7c15);
        n_compared += compare_on(instance, &task, &states);
    }
    assert!(n_compared > 1000, "only {n_compared} comparisons");
}

#[test]
fn negative_costs_take_the_general_queue_and_still_match() {
    // Grounding never produces negative costs, but a hand-built task can:
    // the radix heap and the early goal need monotone costs, so such a
    // task runs on the binary heap and must still agree.
    let dir = workspace_root().join("corpus").join("costs");
    let Some(mut task) = load(&dir.join("domain.pddl"), &dir.join("p01.pddl")) else {
        eprintln!("skipping: {} is absent", dir.display());
        return;
    };
    for (idx, op) in task.ops.iter_mut().enumerate() {
        if idx % 3 == 0 {
            op.cost = -op.cost - 0.5;
        }
    }
    let states = sample_states(&task, 100, 0x2545_f491_4f6c_dd1d);
    assert!(compare_on("costs/p01 with negative costs", &task, &states) > 100);
}
