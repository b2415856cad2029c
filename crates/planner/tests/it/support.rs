//! Parsing helpers and the (engine, heuristic) grid.

pub use crate::paths::{benchmark_dir, corpus_problems, shared_benchmarks, workspace_root};

use pddl_parse::{ast, parse_domain, parse_problem, FileId};
use planner::{AStar, Config, Engine, Greedy, HeuristicKind, Lazy, Portfolio, WeightedAStar};

pub fn parse(domain: &str, problem: &str) -> (ast::Domain, ast::Problem) {
    let domain = parse_domain(domain, FileId(0));
    assert!(domain.diagnostics.is_empty(), "{:?}", domain.diagnostics);
    let problem = parse_problem(problem, FileId(1));
    assert!(problem.diagnostics.is_empty(), "{:?}", problem.diagnostics);
    (domain.tree, problem.tree)
}

pub const HEURISTICS: [HeuristicKind; 5] = [
    HeuristicKind::Blind,
    HeuristicKind::Hmax,
    HeuristicKind::Hadd,
    HeuristicKind::Hmrp,
    HeuristicKind::Hlp,
];

/// Every engine with its default options: the portfolio, and each of the
/// others with every heuristic.
pub fn engines() -> Vec<Engine> {
    let mut res = vec![Engine::Auto(Portfolio::default())];
    for heuristic in HEURISTICS {
        res.extend([
            Engine::Greedy(Greedy {
                heuristic,
                ..Greedy::default()
            }),
            Engine::Lazy(Lazy {
                heuristic,
                ..Lazy::default()
            }),
            Engine::WeightedAStar(WeightedAStar {
                heuristic,
                ..WeightedAStar::default()
            }),
            Engine::AStar(AStar {
                heuristic,
                ..AStar::default()
            }),
        ]);
    }
    res
}

/// `gbfs/Hmrp`, or `auto`.
pub fn label(config: &Config) -> String {
    match config.engine.heuristic() {
        Some(heuristic) => format!("{}/{heuristic:?}", config.engine.name()),
        None => config.engine.name().to_owned(),
    }
}

pub fn configs() -> impl Iterator<Item = Config> {
    engines().into_iter().map(|engine| Config {
        engine,
        ..Config::default()
    })
}
