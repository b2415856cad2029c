//! The search stops cleanly on cancellation and on the memory limit.

use crate::support::parse;
use planner::{solve, AStar, Config, Engine, HeuristicKind, Portfolio, Status};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

const DOMAIN: &str = r#"
(define (domain walk) (:requirements :numeric-fluents)
  (:functions (x) (y))
  (:action right :parameters () :effect (increase (x) 1))
  (:action up :parameters () :effect (increase (y) 1)))
"#;

const FAR: &str = r#"
(define (problem far) (:domain walk)
  (:init (= (x) 0) (= (y) 0))
  (:goal (and (>= (x) 1000) (>= (y) 1000))))
"#;

fn blind_astar() -> Config {
    Config {
        engine: Engine::AStar(AStar {
            heuristic: HeuristicKind::Blind,
            ..AStar::default()
        }),
        ..Config::default()
    }
}

#[test]
fn a_set_cancel_flag_stops_the_search() {
    let (domain, problem) = parse(DOMAIN, FAR);
    let config = Config {
        cancel: Some(Arc::new(AtomicBool::new(true))),
        ..blind_astar()
    };
    assert_eq!(solve(&domain, &problem, &config).status, Status::Cancelled);
}

#[test]
fn the_memory_limit_stops_the_search() {
    let (domain, problem) = parse(DOMAIN, FAR);
    let config = Config {
        memory_limit: Some(1),
        ..blind_astar()
    };
    let outcome = solve(&domain, &problem, &config);
    assert_eq!(outcome.status, Status::MemoryLimit);
    assert!(outcome.statistics.expanded > 0);
}

#[test]
fn a_set_cancel_flag_stops_the_interleaved_portfolio() {
    let (domain, problem) = parse(DOMAIN, FAR);
    let config = Config {
        engine: Engine::Auto(Portfolio::default()),
        cancel: Some(Arc::new(AtomicBool::new(true))),
        ..Config::default()
    };
    assert_eq!(solve(&domain, &problem, &config).status, Status::Cancelled);
}

#[test]
fn the_portfolio_stops_at_the_memory_limit_once_every_search_hit_it() {
    let (domain, problem) = parse(DOMAIN, FAR);
    let config = Config {
        engine: Engine::Auto(Portfolio::default()),
        memory_limit: Some(1),
        ..Config::default()
    };
    let outcome = solve(&domain, &problem, &config);
    assert_eq!(outcome.status, Status::MemoryLimit);
    assert!(outcome.statistics.expanded > 0);
}
