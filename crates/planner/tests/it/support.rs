//! Parsing helpers and the (search, heuristic) grid.

use pddl_parse::{ast, parse_domain, parse_problem, FileId};
use planner::{Config, HeuristicKind, SearchKind};
use std::path::PathBuf;

pub fn parse(domain: &str, problem: &str) -> (ast::Domain, ast::Problem) {
    let domain = parse_domain(domain, FileId(0));
    assert!(domain.diagnostics.is_empty(), "{:?}", domain.diagnostics);
    let problem = parse_problem(problem, FileId(1));
    assert!(problem.diagnostics.is_empty(), "{:?}", problem.diagnostics);
    (domain.tree, problem.tree)
}

pub const SEARCHES: [SearchKind; 5] = [
    SearchKind::Auto,
    SearchKind::Gbfs,
    SearchKind::LazyGbfs,
    SearchKind::Wastar,
    SearchKind::Astar,
];

pub const HEURISTICS: [HeuristicKind; 4] = [
    HeuristicKind::Blind,
    HeuristicKind::Hmax,
    HeuristicKind::Hadd,
    HeuristicKind::Hmrp,
];

pub fn configs() -> impl Iterator<Item = Config> {
    SEARCHES.into_iter().flat_map(|search| {
        HEURISTICS.into_iter().map(move |heuristic| Config {
            search,
            heuristic,
            ..Config::default()
        })
    })
}

/// `<workspace>/../shared/benchmarks/numeric` (or one level further up,
/// for git worktrees kept in a sibling folder), if present.
pub fn benchmark_dir() -> Option<PathBuf> {
    let candidates = [
        "../shared/benchmarks/numeric",
        "../../shared/benchmarks/numeric",
    ];
    let found = candidates
        .iter()
        .map(|it| workspace_root().join(it))
        .find(|it| it.is_dir());
    if found.is_none() {
        eprintln!("skipping: ../shared/benchmarks/numeric is absent");
    }
    found
}

pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}
