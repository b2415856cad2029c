//! `cargo run -p planner --release --example solve -- DOMAIN PROBLEM
//! [search=gbfs|lazy|wastar|astar|auto] [h=blind|hmax|hadd|hmrp]
//! [helpful=off|prune|dual] [tie=lifo|fifo] [costs=auto|unit|actual]
//! [timeout=S]`: one run with statistics, for experiments by hand.

use planner::{solve, Config, HelpfulMode, HeuristicCosts, HeuristicKind, SearchKind, Status};
use std::time::Duration;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        eprintln!("usage: solve DOMAIN PROBLEM [key=value ...]");
        std::process::exit(2);
    }
    let read = |path: &str| {
        std::fs::read_to_string(path).unwrap_or_else(|err| {
            eprintln!("cannot read {path}: {err}");
            std::process::exit(2)
        })
    };
    let domain = pddl_parse::parse_domain(&read(&args[1]), pddl_parse::FileId(0));
    let problem = pddl_parse::parse_problem(&read(&args[2]), pddl_parse::FileId(1));
    let mut config = Config::default();
    for arg in &args[3..] {
        let (key, value) = arg.split_once('=').unwrap_or((arg, ""));
        match (key, value) {
            ("search", "auto") => config.search = SearchKind::Auto,
            ("search", "gbfs") => config.search = SearchKind::Gbfs,
            ("search", "lazy") => config.search = SearchKind::LazyGbfs,
            ("search", "wastar") => config.search = SearchKind::Wastar,
            ("search", "astar") => config.search = SearchKind::Astar,
            ("h", "blind") => config.heuristic = HeuristicKind::Blind,
            ("h", "hmax") => config.heuristic = HeuristicKind::Hmax,
            ("h", "hadd") => config.heuristic = HeuristicKind::Hadd,
            ("h", "hmrp") => config.heuristic = HeuristicKind::Hmrp,
            ("helpful", "off") => config.helpful = HelpfulMode::Off,
            ("helpful", "prune") => config.helpful = HelpfulMode::Prune,
            ("helpful", "dual") => config.helpful = HelpfulMode::DualQueue,
            ("tie", "lifo") => config.tie_breaking = planner::TieBreaking::Lifo,
            ("tie", "fifo") => config.tie_breaking = planner::TieBreaking::Fifo,
            ("costs", "auto") => config.heuristic_costs = HeuristicCosts::Auto,
            ("costs", "unit") => config.heuristic_costs = HeuristicCosts::Unit,
            ("costs", "actual") => config.heuristic_costs = HeuristicCosts::Actual,
            ("weight", w) => config.weight = w.parse().unwrap_or(2.0),
            ("alt", "on") => config.alternation = true,
            ("novelty", "on") => config.novelty = true,
            ("timeout", s) => {
                config.timeout = s.parse().ok().map(Duration::from_secs_f64);
            }
            _ => {
                eprintln!("unknown option {arg}");
                std::process::exit(2);
            }
        }
    }
    let outcome = solve(&domain.tree, &problem.tree, &config);
    let stats = outcome.statistics;
    let status = match &outcome.status {
        Status::Solved { plan, cost } => format!("solved len {} cost {}", plan.len(), cost),
        other => format!("{other:?}"),
    };
    println!(
        "{status} | ground {:.3}s ops {} | search {:.3}s exp {} gen {} eval {}",
        stats.grounding_time.as_secs_f64(),
        stats.n_ops,
        stats.search_time.as_secs_f64(),
        stats.expanded,
        stats.generated,
        stats.evaluated
    );
}
