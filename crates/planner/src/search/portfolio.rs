//! The default engine, [`Engine::Auto`](super::Engine::Auto): engines
//! configured to complement each other, interleaved in time slices
//! (`interleave`) so each resumes where it paused instead of restarting:
//!
//! 1. GBFS, `hmrp`, helpful-action pruning: fast on most tasks, with the
//!    shortest plans (it also runs alone for the first [`HEAD_START`]);
//! 2. GBFS, `hadd`, helpful-action pruning, novelty list: `hadd` guides
//!    better where the relaxed plan undercounts repetitions (interacting
//!    counters), and the novelty list gets it off plateaus;
//! 3. GBFS, `hmrp`, preferred and regular lists popped in turn, novelty
//!    list: every successor stays in the open lists, so the search can
//!    leave the helpful actions when they lead into resource-starved
//!    corners the relaxation does not see (consumption is relaxed away);
//! 4. weighted A* (`w = 3`), `hadd`, helpful-action pruning: the `g` term
//!    stops the greedy drift into long resource-wasting prefixes;
//! 5. GBFS, `hadd`, no pruning, novelty list;
//! 6. GBFS, `hlp` (operator counting), no pruning, on tasks where it sees
//!    what actions consume: the relaxations count an action that earns a
//!    resource as progress even when what it spends costs as much, and
//!    their relaxed plans (hence their helpful actions) are built on that.
//!    It takes its turns second, after the first configuration.
//!
//! A configuration's slice is proportional to its weight, so one that
//! solves a task alone in time `t` solves it here in at most about
//! `t * total weight / weight`, whichever it is; a fixed sequence of
//! restarts needs a guess of each one's share instead, and loses every
//! task whose solver is a late phase with a share too small. Every
//! configuration is complete (pruning falls back to the full successor
//! set), so one that exhausts its space proves unsolvability and ends the
//! run. The memory limit is one budget for all of them: the configuration
//! whose growth crosses it stops and frees its data for the others.

use super::interleave::{Gate, Progress, Turn};
use super::{
    Engine, Greedy, HelpfulMode, HeuristicCosts, Limits, Portfolio, SearchResult, Statistics,
    Status, TieBreaking, WeightedAStar,
};
use crate::heuristic::HeuristicKind;
use crate::task::Task;
use std::sync::mpsc;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Time slice per unit of weight.
const SLICE: Duration = Duration::from_millis(50);

/// A configuration whose best heuristic value fell during its turn gets
/// a turn twice as long next time, up to `2^MAX_BOOST` times its base:
/// time goes where a search is getting somewhere, not into plateaus.
const MAX_BOOST: u32 = 4;

/// The first configuration runs alone this long before the interleaving
/// starts: most tasks are solved by it in well under a second, and they
/// should not wait for the others.
pub(crate) const HEAD_START: Duration = Duration::from_millis(1000);

/// The weight of the weighted-A* phase.
const WASTAR_WEIGHT: f64 = 3.0;

struct Phase {
    engine: Engine,
    /// Relative share of the time.
    weight: u32,
}

/// The phases, in turn order; the operator-counting one only `with_counting`.
fn phases(tie_breaking: TieBreaking, with_counting: bool) -> Vec<Phase> {
    let greedy = |heuristic, helpful, novelty| {
        Engine::Greedy(Greedy {
            heuristic,
            helpful,
            alternation: false,
            novelty,
            tie_breaking,
        })
    };
    let mut phases = vec![
        Phase {
            engine: greedy(HeuristicKind::Hmrp, HelpfulMode::Prune, false),
            weight: 3,
        },
        Phase {
            engine: greedy(HeuristicKind::Hadd, HelpfulMode::Prune, true),
            weight: 2,
        },
        Phase {
            engine: greedy(HeuristicKind::Hmrp, HelpfulMode::DualQueue, true),
            weight: 2,
        },
        Phase {
            engine: Engine::WeightedAStar(WeightedAStar {
                w: WASTAR_WEIGHT,
                heuristic: HeuristicKind::Hadd,
                helpful: HelpfulMode::Prune,
                tie_breaking,
            }),
            weight: 1,
        },
        Phase {
            engine: greedy(HeuristicKind::Hadd, HelpfulMode::Off, true),
            weight: 2,
        },
    ];
    if with_counting {
        phases.insert(
            1,
            Phase {
                engine: greedy(HeuristicKind::Hlp, HelpfulMode::Off, false),
                weight: 2,
            },
        );
    }
    phases
}

impl Portfolio {
    pub(crate) fn search(
        &self,
        task: &Task,
        costs: HeuristicCosts,
        limits: &Limits,
        statistics: &mut Statistics,
    ) -> SearchResult {
        let phases = phases(
            self.tie_breaking,
            crate::heuristic::counting_sees_consumption(task),
        );
        let gate = Arc::new(Gate::default());
        let progress: Vec<Arc<Progress>> =
            phases.iter().map(|_| Arc::new(Progress::new())).collect();
        let (done_tx, done_rx) = mpsc::channel::<(usize, SearchResult, Statistics)>();
        std::thread::scope(|scope| {
            for (idx, phase) in phases.iter().enumerate() {
                let engine = phase.engine;
                let phase_limits =
                    limits.taking_turns(Turn::new(gate.clone(), idx, progress[idx].clone()));
                let done_tx = done_tx.clone();
                scope.spawn(move || {
                    let mut phase_statistics = Statistics::default();
                    // Wait for the first turn before building anything.
                    let result = match phase_limits.check(0) {
                        Some(status) => SearchResult::Stopped(status),
                        None => engine.search(task, costs, &phase_limits, &mut phase_statistics),
                    };
                    phase_limits.release();
                    // The scheduler may be gone already; nothing to tell then.
                    let _ = done_tx.send((idx, result, phase_statistics));
                });
            }
            let result = schedule(&phases, &gate, &progress, &done_rx, limits, statistics);
            gate.stop();
            // Count the work of the searches stopped now, too.
            drop(done_tx);
            for (_, _, phase_statistics) in done_rx.iter() {
                add(statistics, &phase_statistics);
            }
            result
        })
    }
}

/// Hands out turns until one search answers, all give up, or the run's
/// own limits end it.
fn schedule(
    phases: &[Phase],
    gate: &Gate,
    progress: &[Arc<Progress>],
    done: &mpsc::Receiver<(usize, SearchResult, Statistics)>,
    limits: &Limits,
    statistics: &mut Statistics,
) -> SearchResult {
    let mut alive = vec![true; phases.len()];
    let mut last_failure = Status::Timeout;
    let mut first_turn = true;
    let mut boost = vec![0u32; phases.len()];
    loop {
        for (idx, phase) in phases.iter().enumerate() {
            if !alive[idx] {
                continue;
            }
            let best_before = progress[idx].best();
            gate.give_turn(idx);
            let slice = if first_turn {
                first_turn = false;
                HEAD_START
            } else {
                SLICE * (phase.weight << boost[idx])
            };
            let turn_end = Instant::now() + slice;
            let turn_end = limits.deadline().map_or(turn_end, |it| it.min(turn_end));
            // Finished searches report during any turn (a paused one can
            // still be between two polls); the turn goes on until its end
            // unless its own search is the one that finished.
            loop {
                let wait = turn_end.saturating_duration_since(Instant::now());
                match done.recv_timeout(wait) {
                    Ok((finished, result, phase_statistics)) => {
                        add(statistics, &phase_statistics);
                        alive[finished] = false;
                        match result {
                            SearchResult::Stopped(status) => last_failure = status,
                            answer => return answer,
                        }
                        if !alive.iter().any(|&it| it) {
                            return SearchResult::Stopped(last_failure);
                        }
                        if finished == idx {
                            break;
                        }
                    }
                    Err(mpsc::RecvTimeoutError::Timeout) => break,
                    Err(mpsc::RecvTimeoutError::Disconnected) => {
                        return SearchResult::Stopped(last_failure)
                    }
                }
            }
            if let Some(status) = limits.check(0) {
                return SearchResult::Stopped(status);
            }
            boost[idx] = if progress[idx].best() < best_before {
                (boost[idx] + 1).min(MAX_BOOST)
            } else {
                0
            };
        }
    }
}

fn add(total: &mut Statistics, part: &Statistics) {
    total.expanded += part.expanded;
    total.generated += part.generated;
    total.evaluated += part.evaluated;
    total.search_bytes += part.search_bytes;
}
