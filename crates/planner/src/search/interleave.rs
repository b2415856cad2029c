//! Time-sliced interleaving of several searches on one core: each search
//! runs in its own thread, but a shared [`Gate`] lets only one of them
//! past its limit poll at a time, so the others sleep where they paused
//! and resume with all their open lists intact. This simulates a parallel
//! portfolio without the work a restart throws away, and without the
//! guess of how long each configuration should run before giving up.

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use std::time::Duration;

#[derive(Debug, Default)]
struct GateState {
    /// Index of the search allowed to run.
    turn: usize,
    /// Every search must stop (one has the answer, or time is up).
    stopped: bool,
}

/// Whose turn it is, shared by the scheduler and the searches.
#[derive(Debug, Default)]
pub(crate) struct Gate {
    state: Mutex<GateState>,
    changed: Condvar,
    /// Search data of all the searches together: the run's memory limit is
    /// one budget, not one per configuration.
    total_bytes: AtomicUsize,
}

impl Gate {
    fn lock(&self) -> MutexGuard<'_, GateState> {
        // A search that panicked cannot leave the state inconsistent (two
        // plain fields), so a poisoned lock is still usable.
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Lets search `idx` run (and pauses the one that ran before).
    pub(crate) fn give_turn(&self, idx: usize) {
        self.lock().turn = idx;
        self.changed.notify_all();
    }

    /// Stops every search at its next poll.
    pub fn stop(&self) {
        self.lock().stopped = true;
        self.changed.notify_all();
    }
}

/// The lowest heuristic value a search has seen, as `f64` bits (which
/// order like the values, all being non-negative): the scheduler gives
/// longer turns to a search while this keeps falling.
#[derive(Debug)]
pub(crate) struct Progress {
    best: AtomicU64,
    /// This search's share of [`Gate::total_bytes`].
    bytes: AtomicUsize,
}

impl Progress {
    pub fn new() -> Progress {
        Progress {
            best: AtomicU64::new(f64::INFINITY.to_bits()),
            bytes: AtomicUsize::new(0),
        }
    }

    /// The best value so far, as bits.
    pub fn best(&self) -> u64 {
        self.best.load(Ordering::Relaxed)
    }

    fn note(&self, h: f64) {
        if h >= 0.0 {
            self.best.fetch_min(h.to_bits(), Ordering::Relaxed);
        }
    }
}

/// One search's handle on the gate.
#[derive(Clone, Debug)]
pub(crate) struct Turn {
    gate: Arc<Gate>,
    idx: usize,
    progress: Arc<Progress>,
}

impl Turn {
    pub fn new(gate: Arc<Gate>, idx: usize, progress: Arc<Progress>) -> Turn {
        Turn {
            gate,
            idx,
            progress,
        }
    }

    /// Records the heuristic value of an evaluated state.
    pub fn note(&self, h: f64) {
        self.progress.note(h);
    }

    /// Records that this search now holds `bytes` of search data; returns
    /// what all the searches hold together.
    pub(crate) fn hold_bytes(&self, bytes: usize) -> usize {
        let before = self.progress.bytes.swap(bytes, Ordering::Relaxed);
        let total = &self.gate.total_bytes;
        total.fetch_add(bytes, Ordering::Relaxed);
        total.fetch_sub(before, Ordering::Relaxed);
        total.load(Ordering::Relaxed)
    }

    /// This search has ended and its data is freed.
    pub(crate) fn release_bytes(&self) {
        self.hold_bytes(0);
    }

    /// Blocks until it is this search's turn; `false` when the searches
    /// were stopped instead.
    pub fn wait(&self) -> bool {
        let mut state = self.gate.lock();
        while !state.stopped && state.turn != self.idx {
            // The timeout only guards against a lost wake-up.
            state = self
                .gate
                .changed
                .wait_timeout(state, Duration::from_millis(200))
                .unwrap_or_else(PoisonError::into_inner)
                .0;
        }
        !state.stopped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_search_passes_only_in_its_turn_and_stops_when_told() {
        let gate = Arc::new(Gate::default());
        let progress = Arc::new(Progress::new());
        let first = Turn::new(gate.clone(), 0, progress.clone());
        let second = Turn::new(gate.clone(), 1, progress.clone());
        second.note(3.0);
        first.note(5.0);
        assert_eq!(progress.best(), 3.0f64.to_bits());
        assert!(first.wait());
        let waiter = std::thread::spawn(move || second.wait());
        gate.give_turn(1);
        assert!(waiter.join().unwrap_or(false));
        gate.stop();
        assert!(!first.wait());
    }

    #[test]
    fn memory_is_one_budget_for_all_the_searches() {
        let gate = Arc::new(Gate::default());
        let first = Turn::new(gate.clone(), 0, Arc::new(Progress::new()));
        let second = Turn::new(gate.clone(), 1, Arc::new(Progress::new()));
        assert_eq!(first.hold_bytes(100), 100);
        assert_eq!(second.hold_bytes(50), 150);
        assert_eq!(first.hold_bytes(120), 170);
        first.release_bytes();
        assert_eq!(second.hold_bytes(60), 60);
    }
}
