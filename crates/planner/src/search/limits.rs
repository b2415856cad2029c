//! Time, memory and cancellation checks, polled by the engines. The
//! same poll is where an interleaved search (see `interleave`) waits for
//! its turn.

use super::interleave::Turn;
use super::{Config, Status};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// When a search must stop.
#[derive(Clone, Debug)]
pub struct Limits {
    deadline: Option<Instant>,
    memory_limit: Option<usize>,
    memory_probe: Option<fn() -> usize>,
    cancel: Option<Arc<AtomicBool>>,
    /// When set, the search runs only in its time slices.
    turn: Option<Turn>,
    /// Anytime search: only paths cheaper than this (operator costs
    /// summed) are worth extending.
    cost_bound: Option<f64>,
}

impl Limits {
    /// Limits of `config`, the clock started at `start`.
    pub fn new(start: Instant, config: &Config) -> Limits {
        Limits {
            // A timeout past what the clock can represent is no limit.
            deadline: config.timeout.and_then(|it| start.checked_add(it)),
            memory_limit: config.memory_limit,
            memory_probe: config.memory_probe,
            cancel: config.cancel.clone(),
            turn: None,
            cost_bound: None,
        }
    }

    /// No limits.
    pub fn none() -> Limits {
        Limits {
            deadline: None,
            memory_limit: None,
            memory_probe: None,
            cancel: None,
            turn: None,
            cost_bound: None,
        }
    }

    /// A limit of `timeout` from now.
    pub fn timeout(timeout: Duration) -> Limits {
        Limits {
            deadline: Instant::now().checked_add(timeout),
            ..Limits::none()
        }
    }

    /// The wall-clock deadline, if any.
    pub fn deadline(&self) -> Option<Instant> {
        self.deadline
    }

    /// The same limits with the deadline moved to `end` if that is earlier.
    pub fn until(&self, end: Instant) -> Limits {
        Limits {
            deadline: Some(self.deadline.map_or(end, |it| it.min(end))),
            ..self.clone()
        }
    }

    /// The same limits, for a search that must beat a plan whose
    /// operators cost `bound` in all.
    pub(crate) fn with_cost_bound(&self, bound: f64) -> Limits {
        Limits {
            cost_bound: Some(bound),
            ..self.clone()
        }
    }

    /// Whether a path of cost `g` can no longer lead to a cheaper plan
    /// than the bound (costs are non-negative).
    pub(crate) fn prunes(&self, g: f64) -> bool {
        self.cost_bound.is_some_and(|bound| g >= bound - 1e-9)
    }

    /// The same limits, polled by one of several interleaved searches.
    pub(crate) fn taking_turns(&self, turn: Turn) -> Limits {
        Limits {
            turn: Some(turn),
            ..self.clone()
        }
    }

    /// An interleaved search has ended: its data no longer counts.
    pub(crate) fn release(&self) {
        if let Some(turn) = &self.turn {
            turn.release_bytes();
        }
    }

    /// Records the heuristic value of a newly evaluated state (an
    /// interleaved search's progress, see `interleave`).
    pub(crate) fn note_h(&self, h: f64) {
        if let Some(turn) = &self.turn {
            turn.note(h);
        }
    }

    /// Like [`Limits::check`], with `headroom` more bytes about to be
    /// allocated at once (a table's next doubling) counted against the
    /// memory limit, so the limit stops the work before the jump.
    pub(crate) fn check_with_headroom(&self, bytes: usize, headroom: usize) -> Option<Status> {
        if let Some(status) = self.check(bytes) {
            return Some(status);
        }
        let limit = self.memory_limit?;
        let now = self.memory_probe.map_or(bytes, |probe| probe().max(bytes));
        (now.saturating_add(headroom) > limit).then_some(Status::MemoryLimit)
    }

    /// `Some(status)` when the search must stop, given its current bytes.
    /// An interleaved search blocks here while it is not its turn, and its
    /// bytes count together with the other searches' against the limit.
    pub fn check(&self, bytes: usize) -> Option<Status> {
        let bytes = match &self.turn {
            Some(turn) => turn.hold_bytes(bytes),
            None => bytes,
        };
        if let Some(turn) = &self.turn {
            if !turn.wait() {
                return Some(Status::Cancelled);
            }
        }
        if let Some(cancel) = &self.cancel {
            if cancel.load(Ordering::Relaxed) {
                return Some(Status::Cancelled);
            }
        }
        if let Some(deadline) = self.deadline {
            if Instant::now() >= deadline {
                return Some(Status::Timeout);
            }
        }
        if let Some(limit) = self.memory_limit {
            let bytes = self.memory_probe.map_or(bytes, |probe| probe().max(bytes));
            if bytes > limit {
                return Some(Status::MemoryLimit);
            }
        }
        None
    }
}
