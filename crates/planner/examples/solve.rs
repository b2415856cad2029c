//! `cargo run -p planner --release --example solve -- DOMAIN PROBLEM
//! [search=gbfs|lazy|wastar|astar|auto] [h=blind|hmax|hadd|hmrp]
//! [helpful=off|prune|dual] [tie=lifo|fifo] [costs=auto|unit|actual]
//! [weight=W] [alt=on] [novelty=on] [timeout=S]`: one run with statistics,
//! for experiments by hand; an option the engine does not use is refused.

use planner::{
    solve, AStar, Config, Engine, Greedy, HelpfulMode, HeuristicCosts, HeuristicKind, Lazy,
    Portfolio, Status, TieBreaking, WeightedAStar,
};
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
    let mut search = "auto";
    let mut heuristic = None;
    let mut helpful = None;
    let mut tie_breaking = TieBreaking::Lifo;
    let mut weight = None;
    let mut alternation = None;
    let mut novelty = None;
    for arg in &args[3..] {
        let (key, value) = arg.split_once('=').unwrap_or((arg, ""));
        match (key, value) {
            ("search", "auto" | "gbfs" | "lazy" | "wastar" | "astar") => search = value,
            ("h", "blind") => heuristic = Some(HeuristicKind::Blind),
            ("h", "hmax") => heuristic = Some(HeuristicKind::Hmax),
            ("h", "hadd") => heuristic = Some(HeuristicKind::Hadd),
            ("h", "hmrp") => heuristic = Some(HeuristicKind::Hmrp),
            ("helpful", "off") => helpful = Some(HelpfulMode::Off),
            ("helpful", "prune") => helpful = Some(HelpfulMode::Prune),
            ("helpful", "dual") => helpful = Some(HelpfulMode::DualQueue),
            ("tie", "lifo") => tie_breaking = TieBreaking::Lifo,
            ("tie", "fifo") => tie_breaking = TieBreaking::Fifo,
            ("costs", "auto") => config.heuristic_costs = HeuristicCosts::Auto,
            ("costs", "unit") => config.heuristic_costs = HeuristicCosts::Unit,
            ("costs", "actual") => config.heuristic_costs = HeuristicCosts::Actual,
            ("weight", w) => weight = Some(w.parse().unwrap_or(2.0)),
            ("alt", "on") => alternation = Some(true),
            ("novelty", "on") => novelty = Some(true),
            ("timeout", s) => {
                config.timeout = s.parse().ok().map(Duration::from_secs_f64);
            }
            _ => {
                eprintln!("unknown option {arg}");
                std::process::exit(2);
            }
        }
    }
    let heuristic_or_default = heuristic.unwrap_or_default();
    let helpful_or_default = helpful.unwrap_or_default();
    // Each engine takes its own options; one it does not read is a mistake.
    let (engine, unused) = match search {
        "gbfs" => (
            Engine::Greedy(Greedy {
                heuristic: heuristic_or_default,
                helpful: helpful_or_default,
                alternation: alternation.unwrap_or(false),
                novelty: novelty.unwrap_or(false),
                tie_breaking,
            }),
            vec![("weight", weight.is_some())],
        ),
        "lazy" => (
            Engine::Lazy(Lazy {
                heuristic: heuristic_or_default,
                preferred: helpful_or_default != HelpfulMode::Off,
                tie_breaking,
            }),
            vec![
                ("weight", weight.is_some()),
                ("alt", alternation.is_some()),
                ("novelty", novelty.is_some()),
            ],
        ),
        "wastar" => (
            Engine::WeightedAStar(WeightedAStar {
                w: weight.unwrap_or(2.0),
                heuristic: heuristic_or_default,
                helpful: helpful_or_default,
                tie_breaking,
            }),
            vec![
                ("alt", alternation.is_some()),
                ("novelty", novelty.is_some()),
            ],
        ),
        "astar" => (
            Engine::AStar(AStar {
                heuristic: heuristic_or_default,
                tie_breaking,
            }),
            vec![
                ("helpful", helpful.is_some()),
                ("weight", weight.is_some()),
                ("alt", alternation.is_some()),
                ("novelty", novelty.is_some()),
            ],
        ),
        _ => (
            Engine::Auto(Portfolio { tie_breaking }),
            vec![
                ("h", heuristic.is_some()),
                ("helpful", helpful.is_some()),
                ("weight", weight.is_some()),
                ("alt", alternation.is_some()),
                ("novelty", novelty.is_some()),
            ],
        ),
    };
    if let Some((key, _)) = unused.iter().find(|it| it.1) {
        eprintln!("search={search} does not use {key}=");
        std::process::exit(2);
    }
    config.engine = engine;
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
