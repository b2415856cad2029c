//! State-trajectory constraints (PDDL 3 `:constraints`) compiled into
//! monitor facts: each constraint reads the fact that stands for its
//! condition (an auxiliary derived fact, recomputed with the other
//! axioms) and keeps what it must remember of the states before in a
//! monitor fact of the state, so that two states differing only in their
//! past are different states. Over the trajectory S0 (initial) ... Sn:
//!
//! - `always φ`: φ in every Si; a step into a state without φ is
//!   inapplicable, an initial state without φ makes the task unsolvable;
//! - `sometime φ`: `seen` is set in the first state with φ; the goal
//!   requires `seen`;
//! - `at-most-once φ`: `done` is set when φ stops holding; a step into a
//!   state with φ after `done` is inapplicable;
//! - `sometime-after φ ψ`: `pending` holds while a state with φ has not
//!   been followed (or accompanied) by one with ψ; the goal requires it
//!   false;
//! - `sometime-before φ ψ`: `before` records that ψ held in some earlier
//!   state; a step into a state with φ without `before` is inapplicable;
//! - `at end φ` is part of the goal (the grounder adds it there).

use crate::task::FactId;

/// One ground constraint over facts of the task.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Monitor {
    /// `(always φ)`.
    Always {
        /// Holds when φ does.
        phi: FactId,
    },
    /// `(sometime φ)`.
    Sometime {
        /// Holds when φ does.
        phi: FactId,
        /// φ has held in some state so far.
        seen: FactId,
    },
    /// `(at-most-once φ)`.
    AtMostOnce {
        /// Holds when φ does.
        phi: FactId,
        /// φ has held and stopped holding.
        done: FactId,
    },
    /// `(sometime-after φ ψ)`.
    SometimeAfter {
        /// Holds when φ does.
        phi: FactId,
        /// Holds when ψ does.
        psi: FactId,
        /// A state with φ still waits for one with ψ.
        pending: FactId,
    },
    /// `(sometime-before φ ψ)`.
    SometimeBefore {
        /// Holds when φ does.
        phi: FactId,
        /// Holds when ψ does.
        psi: FactId,
        /// ψ held in some state before the current one.
        before: FactId,
    },
}

impl Monitor {
    /// The monitor fact this constraint keeps, if any.
    pub fn memory(&self) -> Option<FactId> {
        match *self {
            Monitor::Always { .. } => None,
            Monitor::Sometime { seen: it, .. }
            | Monitor::AtMostOnce { done: it, .. }
            | Monitor::SometimeAfter { pending: it, .. }
            | Monitor::SometimeBefore { before: it, .. } => Some(it),
        }
    }

    /// Every fact the constraint reads or keeps.
    pub fn facts(&self) -> Vec<FactId> {
        let mut res = match *self {
            Monitor::Always { phi }
            | Monitor::Sometime { phi, .. }
            | Monitor::AtMostOnce { phi, .. } => vec![phi],
            Monitor::SometimeAfter { phi, psi, .. } | Monitor::SometimeBefore { phi, psi, .. } => {
                vec![phi, psi]
            }
        };
        res.extend(self.memory());
        res
    }

    /// Renames facts (used when grounding renumbers them).
    pub(crate) fn map_facts(&self, map: &dyn Fn(FactId) -> FactId) -> Monitor {
        match *self {
            Monitor::Always { phi } => Monitor::Always { phi: map(phi) },
            Monitor::Sometime { phi, seen } => Monitor::Sometime {
                phi: map(phi),
                seen: map(seen),
            },
            Monitor::AtMostOnce { phi, done } => Monitor::AtMostOnce {
                phi: map(phi),
                done: map(done),
            },
            Monitor::SometimeAfter { phi, psi, pending } => Monitor::SometimeAfter {
                phi: map(phi),
                psi: map(psi),
                pending: map(pending),
            },
            Monitor::SometimeBefore { phi, psi, before } => Monitor::SometimeBefore {
                phi: map(phi),
                psi: map(psi),
                before: map(before),
            },
        }
    }
}

/// Sets the monitor facts of the initial state `bits` (derived facts
/// already closed); false when it violates a constraint.
pub fn start(monitors: &[Monitor], bits: &mut [u64]) -> bool {
    let mut ok = true;
    for monitor in monitors {
        match *monitor {
            Monitor::Always { phi } => ok &= has(bits, phi),
            Monitor::Sometime { phi, seen } => set(bits, seen, has(bits, phi)),
            Monitor::AtMostOnce { done, .. } => set(bits, done, false),
            Monitor::SometimeAfter { phi, psi, pending } => {
                set(bits, pending, has(bits, phi) && !has(bits, psi))
            }
            Monitor::SometimeBefore { phi, before, .. } => {
                set(bits, before, false);
                ok &= !has(bits, phi);
            }
        }
    }
    ok
}

/// Updates the monitor facts of `next` (copied from `prev`, derived facts
/// already closed) after a step from `prev`; false when the step violates
/// a constraint.
pub(crate) fn advance(monitors: &[Monitor], prev: &[u64], next: &mut [u64]) -> bool {
    for monitor in monitors {
        match *monitor {
            Monitor::Always { phi } => {
                if !has(next, phi) {
                    return false;
                }
            }
            Monitor::Sometime { phi, seen } => {
                if has(next, phi) {
                    set(next, seen, true);
                }
            }
            Monitor::AtMostOnce { phi, done } => {
                if has(prev, done) && has(next, phi) {
                    return false;
                }
                if has(prev, phi) && !has(next, phi) {
                    set(next, done, true);
                }
            }
            Monitor::SometimeAfter { phi, psi, pending } => {
                let waiting = has(prev, pending) || has(next, phi);
                set(next, pending, waiting && !has(next, psi));
            }
            Monitor::SometimeBefore { phi, psi, before } => {
                let seen = has(prev, before) || has(prev, psi);
                if has(next, phi) && !seen {
                    return false;
                }
                set(next, before, seen);
            }
        }
    }
    true
}

#[inline]
fn has(bits: &[u64], fact: FactId) -> bool {
    crate::state::has_bit(bits, fact.0)
}

#[inline]
fn set(bits: &mut [u64], fact: FactId, on: bool) {
    crate::state::set_bit(bits, fact.0, on);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs `monitor` over a trajectory of (φ, ψ) values (facts 0 and 1,
    /// memory 2); `None` when it is violated, else whether the goal-side
    /// memory allows the end (for `sometime` / `sometime-after`).
    fn run(monitor: Monitor, trajectory: &[(bool, bool)]) -> Option<u64> {
        let state = |(phi, psi): (bool, bool), memory: u64| {
            vec![u64::from(phi) | u64::from(psi) << 1 | memory & 4]
        };
        let mut bits = state(trajectory[0], 0);
        if !start(&[monitor], &mut bits) {
            return None;
        }
        for &step in &trajectory[1..] {
            let mut next = state(step, bits[0]);
            if !advance(&[monitor], &bits, &mut next) {
                return None;
            }
            bits = next;
        }
        Some(bits[0] >> 2 & 1)
    }

    const PHI: FactId = FactId(0);
    const PSI: FactId = FactId(1);
    const MEMORY: FactId = FactId(2);

    #[test]
    fn at_most_once_refuses_a_second_run() {
        let monitor = Monitor::AtMostOnce {
            phi: PHI,
            done: MEMORY,
        };
        let f = (false, false);
        let t = (true, false);
        assert!(run(monitor, &[f, t, t, f, f]).is_some());
        assert!(run(monitor, &[t, f, t]).is_none());
    }

    #[test]
    fn sometime_before_needs_psi_strictly_earlier() {
        let monitor = Monitor::SometimeBefore {
            phi: PHI,
            psi: PSI,
            before: MEMORY,
        };
        assert!(run(monitor, &[(false, true), (true, false)]).is_some());
        assert!(run(monitor, &[(false, false), (true, true)]).is_none());
        assert!(run(monitor, &[(true, true)]).is_none());
    }

    #[test]
    fn sometime_after_counts_psi_in_the_same_state() {
        let monitor = Monitor::SometimeAfter {
            phi: PHI,
            psi: PSI,
            pending: MEMORY,
        };
        assert_eq!(run(monitor, &[(false, false), (true, true)]), Some(0));
        assert_eq!(run(monitor, &[(true, false), (false, false)]), Some(1));
        assert_eq!(run(monitor, &[(true, false), (false, true)]), Some(0));
    }

    #[test]
    fn always_and_sometime() {
        let always = Monitor::Always { phi: PHI };
        assert!(run(always, &[(true, false), (true, false)]).is_some());
        assert!(run(always, &[(true, false), (false, false)]).is_none());
        let sometime = Monitor::Sometime {
            phi: PHI,
            seen: MEMORY,
        };
        assert_eq!(
            run(sometime, &[(false, false), (true, false), (false, false)]),
            Some(1)
        );
        assert_eq!(run(sometime, &[(false, false), (false, false)]), Some(0));
    }
}
