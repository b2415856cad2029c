//! The default engine, [`SearchKind::Auto`](super::SearchKind::Auto): a
//! sequence of configurations that complement each other, each
//! given a share of the time left (restarts from scratch, as in
//! Metric-FF's and LAMA's fall-backs):
//!
//! 1. GBFS, `hmrp`, helpful-action pruning: fast on most tasks, with the
//!    shortest plans;
//! 2. GBFS, `hadd`, helpful-action pruning, novelty list: `hadd` guides
//!    better where the relaxed plan undercounts repetitions (interacting
//!    counters), and the novelty list gets it off plateaus;
//! 3. weighted A* (`w = 3`), `hadd`, helpful-action pruning: the `g` term
//!    stops the greedy drift into long resource-wasting prefixes;
//! 4. GBFS, `hadd`, no pruning, novelty list, for the rest of the time.
//!
//! Every phase is complete (pruning falls back to the full successor
//! set), so a phase that exhausts its space proves unsolvability and ends
//! the run. Without a time limit, every phase but the last gets
//! [`UNLIMITED_PHASE`] each.

use super::{eager, Config, HelpfulMode, Limits, SearchKind, SearchResult, Statistics, Status};
use crate::heuristic::HeuristicKind;
use crate::task::Task;
use std::time::{Duration, Instant};

/// Phase length for the first phases when the run has no deadline.
pub const UNLIMITED_PHASE: Duration = Duration::from_secs(30);

/// The weight of the weighted-A* phase.
const WASTAR_WEIGHT: f64 = 3.0;

struct Phase {
    search: SearchKind,
    heuristic: HeuristicKind,
    helpful: HelpfulMode,
    novelty: bool,
    /// Share of the time left when the phase starts.
    share: f64,
}

const PHASES: [Phase; 4] = [
    Phase {
        search: SearchKind::Gbfs,
        heuristic: HeuristicKind::Hmrp,
        helpful: HelpfulMode::Prune,
        novelty: false,
        share: 0.3,
    },
    Phase {
        search: SearchKind::Gbfs,
        heuristic: HeuristicKind::Hadd,
        helpful: HelpfulMode::Prune,
        novelty: true,
        share: 0.35,
    },
    Phase {
        search: SearchKind::Wastar,
        heuristic: HeuristicKind::Hadd,
        helpful: HelpfulMode::Prune,
        novelty: false,
        share: 0.4,
    },
    Phase {
        search: SearchKind::Gbfs,
        heuristic: HeuristicKind::Hadd,
        helpful: HelpfulMode::Off,
        novelty: true,
        share: 1.0,
    },
];

pub(crate) fn search(
    task: &Task,
    config: &Config,
    limits: &Limits,
    statistics: &mut Statistics,
) -> SearchResult {
    for (idx, phase) in PHASES.iter().enumerate() {
        let last = idx + 1 == PHASES.len();
        let now = Instant::now();
        let phase_end = match limits.deadline() {
            _ if last => None,
            Some(deadline) => {
                Some(now + deadline.saturating_duration_since(now).mul_f64(phase.share))
            }
            None => Some(now + UNLIMITED_PHASE),
        };
        let phase_limits = match phase_end {
            Some(end) => limits.until(end),
            None => limits.clone(),
        };
        let phase_config = Config {
            search: phase.search,
            weight: WASTAR_WEIGHT,
            heuristic: phase.heuristic,
            helpful: phase.helpful,
            novelty: phase.novelty,
            ..config.clone()
        };
        match eager::search(task, &phase_config, &phase_limits, statistics) {
            SearchResult::Stopped(Status::Timeout) if !last && limits.check(0).is_none() => {}
            other => return other,
        }
    }
    SearchResult::Stopped(Status::Timeout)
}
