//! Width-1 novelty relative to the heuristic value (BFWS-style partial
//! novelty): a state is novel when one of its atoms (a true fact, or a
//! fluent with its exact value) was never seen before in a state with the
//! same heuristic value. An open list ordered by (novelty, h), popped in
//! turn with the `h` list, explores plateaus broadly instead of digging
//! into one corner of them.

use crate::fxhash::FxHashSet;
use crate::state::State;

pub(crate) struct Novelty {
    n_facts: u32,
    /// `(h bits, atom, value bits)`; facts use value 1.
    seen: FxHashSet<(u64, u32, u64)>,
}

impl Novelty {
    pub fn new(n_facts: usize) -> Novelty {
        Novelty {
            n_facts: n_facts as u32,
            seen: FxHashSet::default(),
        }
    }

    /// 0 when `state` has an atom new for `h`, else 1. Every atom is
    /// recorded, not just the first new one.
    pub fn evaluate(&mut self, h: f64, state: &State) -> f64 {
        let h_bits = h.to_bits();
        let mut novel = false;
        for (word_idx, &word) in state.bits.iter().enumerate() {
            let mut rest = word;
            while rest != 0 {
                let bit = rest.trailing_zeros();
                rest &= rest - 1;
                let fact = word_idx as u32 * 64 + bit;
                novel |= self.seen.insert((h_bits, fact, 1));
            }
        }
        for (idx, value) in state.values.iter().enumerate() {
            // `+ 0.0` maps -0.0 to 0.0 so both count as one value.
            let atom = (h_bits, self.n_facts + idx as u32, (value + 0.0).to_bits());
            novel |= self.seen.insert(atom);
        }
        if novel {
            0.0
        } else {
            1.0
        }
    }

    /// Approximate bytes held.
    pub fn bytes(&self) -> usize {
        self.seen.capacity() * 32
    }
}
