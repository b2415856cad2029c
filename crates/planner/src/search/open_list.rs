//! Open lists, Fast Downward's shape: an engine pushes each evaluated node
//! once, as an [`Evaluation`], and every list decides for itself what it
//! orders by (its [`Key`]) and whether it takes the node at all.
//!
//! ```text
//! Alternation [ BestFirst<GreedyKey(0)>, PreferredOnly<BestFirst<GreedyKey(0)>>, BestFirst<NoveltyKey> ]
//!   push(eval, id) -> every list that takes it;  pop() -> the next non-empty list in turn
//! ```
//!
//! Entries are 32 bytes: `(key, secondary, tie, id)` with the two keys as
//! the bits of non-negative floats, which order like the floats and
//! compare as integers. Tie-breaking among equal keys lives inside
//! [`BestFirst`] as the insertion counter, so no engine sees it.

use super::evaluator::{Evaluation, Key};
use super::TieBreaking;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// A queue of state ids ordered by keys it computes from each node's
/// [`Evaluation`].
pub(crate) trait OpenList {
    /// Adds `id` if this list takes `node`.
    fn push(&mut self, node: &Evaluation, id: u32);
    /// Removes the best entry: its primary key and id.
    fn pop(&mut self) -> Option<(f64, u32)>;
    /// Entries held (including stale ones the engine will skip).
    fn len(&self) -> usize;
    /// Drops every entry.
    // Part of the contract every list keeps (Fast Downward's `clear`), for
    // engines that restart; none does yet.
    #[allow(dead_code)]
    fn clear(&mut self);
    /// Whether no entry is held.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// `(key, secondary, tie, state)`.
type Entry = Reverse<(u64, u64, u64, u32)>;

const _: () = assert!(std::mem::size_of::<Entry>() == 32);

/// A binary heap on `key`'s two values, then the insertion order.
pub(crate) struct BestFirst<K> {
    heap: BinaryHeap<Entry>,
    counter: u64,
    lifo: bool,
    key: K,
}

impl<K: Key> BestFirst<K> {
    pub fn new(key: K, tie_breaking: TieBreaking) -> BestFirst<K> {
        BestFirst {
            heap: BinaryHeap::new(),
            counter: 0,
            lifo: tie_breaking == TieBreaking::Lifo,
            key,
        }
    }
}

impl<K: Key> OpenList for BestFirst<K> {
    fn push(&mut self, node: &Evaluation, id: u32) {
        let (key, secondary) = self.key.of(node);
        self.counter += 1;
        let tie = if self.lifo {
            u64::MAX - self.counter
        } else {
            self.counter
        };
        self.heap.push(Reverse((
            key.max(0.0).to_bits(),
            secondary.max(0.0).to_bits(),
            tie,
            id,
        )));
    }

    fn pop(&mut self) -> Option<(f64, u32)> {
        self.heap
            .pop()
            .map(|Reverse((key, _, _, id))| (f64::from_bits(key), id))
    }

    fn len(&self) -> usize {
        self.heap.len()
    }

    fn clear(&mut self) {
        self.heap.clear();
    }
}

/// Takes only nodes reached by a helpful operator, and the initial state:
/// the preferred half of a dual queue.
pub(crate) struct PreferredOnly<L>(pub L);

impl<L: OpenList> OpenList for PreferredOnly<L> {
    fn push(&mut self, node: &Evaluation, id: u32) {
        if node.initial {
            // As not novel: the engine has always evaluated the initial
            // state's novelty once per list, and its atoms were recorded
            // by then. Kept so that expansions stay the same.
            let repeated = Evaluation {
                novelty: 1.0,
                ..*node
            };
            self.0.push(&repeated, id);
        } else if node.preferred {
            self.0.push(node, id);
        }
    }

    fn pop(&mut self) -> Option<(f64, u32)> {
        self.0.pop()
    }

    fn len(&self) -> usize {
        self.0.len()
    }

    fn clear(&mut self) {
        self.0.clear();
    }
}

/// Several lists, each node pushed to all of them; pops take the next
/// non-empty list after the one popped last, round-robin, so every list
/// gets its turn whatever the others' keys are.
pub(crate) struct Alternation {
    lists: Vec<Box<dyn OpenList>>,
    cursor: usize,
}

impl Alternation {
    /// `lists` must not be empty. The first pop is from the second list
    /// (or the only one).
    pub fn new(lists: Vec<Box<dyn OpenList>>) -> Alternation {
        debug_assert!(!lists.is_empty());
        Alternation { lists, cursor: 0 }
    }
}

impl OpenList for Alternation {
    fn push(&mut self, node: &Evaluation, id: u32) {
        for list in &mut self.lists {
            list.push(node, id);
        }
    }

    fn pop(&mut self) -> Option<(f64, u32)> {
        for _ in 0..self.lists.len() {
            self.cursor = (self.cursor + 1) % self.lists.len();
            if let Some(it) = self.lists[self.cursor].pop() {
                return Some(it);
            }
        }
        None
    }

    fn len(&self) -> usize {
        self.lists.iter().map(|it| it.len()).sum()
    }

    fn clear(&mut self) {
        for list in &mut self.lists {
            list.clear();
        }
    }
}

/// Lazy search's pair: a node reached by a helpful operator goes to the
/// preferred list only, any other to the regular one. Pops alternate
/// between the two by a flag that flips on every pop, whichever list
/// answered (unlike [`Alternation`], whose turn follows the list that
/// answered).
pub(crate) struct PreferredSplit<L> {
    preferred: L,
    regular: L,
    use_preferred: bool,
}

impl<L: OpenList> PreferredSplit<L> {
    pub fn new(preferred: L, regular: L) -> PreferredSplit<L> {
        PreferredSplit {
            preferred,
            regular,
            use_preferred: false,
        }
    }
}

impl<L: OpenList> OpenList for PreferredSplit<L> {
    fn push(&mut self, node: &Evaluation, id: u32) {
        if node.preferred {
            self.preferred.push(node, id);
        } else {
            self.regular.push(node, id);
        }
    }

    fn pop(&mut self) -> Option<(f64, u32)> {
        self.use_preferred = !self.use_preferred;
        if self.use_preferred || self.regular.is_empty() {
            self.preferred.pop().or_else(|| self.regular.pop())
        } else {
            self.regular.pop().or_else(|| self.preferred.pop())
        }
    }

    fn len(&self) -> usize {
        self.preferred.len() + self.regular.len()
    }

    fn clear(&mut self) {
        self.preferred.clear();
        self.regular.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::super::evaluator::{GreedyKey, NoveltyKey, SumKey};
    use super::*;

    fn node(g: f64, h: f64) -> Evaluation {
        Evaluation {
            g,
            h: [h, h],
            novelty: 1.0,
            preferred: false,
            initial: false,
        }
    }

    fn preferred(g: f64, h: f64) -> Evaluation {
        Evaluation {
            preferred: true,
            ..node(g, h)
        }
    }

    fn drain(list: &mut dyn OpenList) -> Vec<u32> {
        std::iter::from_fn(|| list.pop().map(|(_, id)| id)).collect()
    }

    #[test]
    fn best_first_orders_by_key_then_secondary_then_insertion() {
        let mut lifo = BestFirst::new(GreedyKey(0), TieBreaking::Lifo);
        let mut fifo = BestFirst::new(GreedyKey(0), TieBreaking::Fifo);
        for list in [&mut lifo, &mut fifo] {
            list.push(&node(1.0, 2.0), 0);
            list.push(&node(0.0, 3.0), 1);
            list.push(&node(2.0, 2.0), 2);
            list.push(&node(1.0, 2.0), 3);
            list.push(&node(0.0, 1.0), 4);
            assert_eq!(list.len(), 5);
        }
        // h first, then g; equal (h, g) by the tie-breaking.
        assert_eq!(drain(&mut lifo), [4, 3, 0, 2, 1]);
        assert_eq!(drain(&mut fifo), [4, 0, 3, 2, 1]);
    }

    #[test]
    fn best_first_pops_its_primary_key_and_clears() {
        let mut list = BestFirst::new(SumKey, TieBreaking::Lifo);
        list.push(&node(2.0, 3.0), 7);
        list.push(&node(1.0, 1.0), 8);
        assert_eq!(list.pop(), Some((2.0, 8)));
        list.clear();
        assert!(list.is_empty());
        assert_eq!(list.pop(), None);
    }

    #[test]
    fn preferred_only_takes_helpful_nodes_and_the_initial_state() {
        let mut list = PreferredOnly(BestFirst::new(GreedyKey(0), TieBreaking::Lifo));
        list.push(&node(0.0, 1.0), 0);
        list.push(&preferred(0.0, 2.0), 1);
        let initial = Evaluation {
            initial: true,
            ..node(0.0, 3.0)
        };
        list.push(&initial, 2);
        assert_eq!(drain(&mut list), [1, 2]);
    }

    #[test]
    fn alternation_takes_turns_and_skips_empty_lists() {
        let mut list = Alternation::new(vec![
            Box::new(BestFirst::new(GreedyKey(0), TieBreaking::Lifo)),
            Box::new(PreferredOnly(BestFirst::new(
                GreedyKey(0),
                TieBreaking::Lifo,
            ))),
            Box::new(BestFirst::new(NoveltyKey, TieBreaking::Lifo)),
        ]);
        list.push(&node(0.0, 1.0), 0);
        list.push(&preferred(0.0, 5.0), 1);
        let novel = Evaluation {
            novelty: 0.0,
            ..node(0.0, 9.0)
        };
        list.push(&novel, 2);
        assert_eq!(list.len(), 7);
        // Second list first, then the third, the first, and round again
        // past the emptied preferred list.
        assert_eq!(drain(&mut list), [1, 2, 0, 0, 1, 1, 2]);
        list.push(&node(0.0, 1.0), 3);
        list.clear();
        assert!(list.is_empty());
    }

    #[test]
    fn preferred_split_flips_its_turn_on_every_pop() {
        let mut list = PreferredSplit::new(
            BestFirst::new(GreedyKey(0), TieBreaking::Fifo),
            BestFirst::new(GreedyKey(0), TieBreaking::Fifo),
        );
        list.push(&preferred(0.0, 1.0), 0);
        list.push(&preferred(0.0, 2.0), 1);
        list.push(&node(0.0, 1.0), 2);
        list.push(&preferred(0.0, 3.0), 3);
        // Preferred, regular, preferred.
        assert_eq!(list.pop(), Some((1.0, 0)));
        assert_eq!(list.pop(), Some((1.0, 2)));
        assert_eq!(list.pop(), Some((2.0, 1)));
        // The regular list is empty in its turn: the preferred one answers,
        // and the next turn is still the preferred list's.
        assert_eq!(list.pop(), Some((3.0, 3)));
        list.push(&node(0.0, 9.0), 4);
        list.push(&preferred(0.0, 0.5), 5);
        list.push(&node(0.0, 8.0), 6);
        assert_eq!(list.pop(), Some((0.5, 5)));
        assert_eq!(list.pop(), Some((8.0, 6)));
        assert_eq!(list.len(), 1);
    }
}
