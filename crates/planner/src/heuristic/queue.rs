//! The priority queue of the relaxed propagation: a radix heap over the
//! bit patterns of non-negative `f64` keys (whose order as `u64` is their
//! order as numbers), popping `(key, node)` pairs in exactly the order a
//! binary heap of `(key, node)` would: by key, then by node.
//!
//! A radix heap needs monotone keys (nothing pushed below the last popped
//! key), which the propagation guarantees when no action cost is negative:
//! every pushed cost is a popped cost plus a non-negative amount. The
//! caller picks the binary heap otherwise.
//!
//! Bucket `i` holds the keys whose highest bit differing from the last
//! popped key is bit `i`; the nodes whose key equals it pop by node (ties
//! decide which supporter the relaxed plan uses, so the order is part of
//! the result). Those nodes mostly arrive together (a refill, or the
//! state's own facts, pushed largest first), so they sit in a vector
//! sorted largest first and pop from its end; the few pushed later at the
//! same key (zero-cost actions) that would break the sort wait in a small
//! binary heap, and each pop takes the smaller of the two heads.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// A monotone min-queue of `(key bits, node)`, or a plain binary heap when
/// keys may decrease.
pub(super) enum NodeQueue {
    Radix(RadixHeap),
    Binary(BinaryHeap<Reverse<(u64, u32)>>),
}

impl NodeQueue {
    /// A radix heap when `monotone`, else a binary heap.
    pub(super) fn new(monotone: bool) -> NodeQueue {
        if monotone {
            NodeQueue::Radix(RadixHeap::default())
        } else {
            NodeQueue::Binary(BinaryHeap::new())
        }
    }

    pub(super) fn clear(&mut self) {
        match self {
            NodeQueue::Radix(heap) => heap.clear(),
            NodeQueue::Binary(heap) => heap.clear(),
        }
    }

    #[inline]
    pub(super) fn push(&mut self, key: f64, node: u32) {
        match self {
            NodeQueue::Radix(heap) => heap.push(key.to_bits(), node),
            NodeQueue::Binary(heap) => heap.push(Reverse((key.to_bits(), node))),
        }
    }

    /// The smallest `(key, node)`.
    #[inline]
    pub(super) fn pop(&mut self) -> Option<(f64, u32)> {
        let (bits, node) = match self {
            NodeQueue::Radix(heap) => heap.pop()?,
            NodeQueue::Binary(heap) => heap.pop()?.0,
        };
        Some((f64::from_bits(bits), node))
    }
}

/// See the module documentation.
pub(super) struct RadixHeap {
    last: u64,
    len: usize,
    /// Nodes whose key equals `last`, largest first.
    current: Vec<u32>,
    /// More nodes whose key equals `last`, pushed out of order.
    late: BinaryHeap<Reverse<u32>>,
    /// `buckets[i]`: keys whose highest bit differing from `last` is `i`.
    buckets: Box<[Vec<(u64, u32)>; 64]>,
    /// Bit `i` set when `buckets[i]` is not empty (finding the lowest
    /// non-empty bucket and clearing cost one instruction each, not 64).
    non_empty: u64,
}

impl Default for RadixHeap {
    fn default() -> RadixHeap {
        RadixHeap {
            last: 0,
            len: 0,
            current: Vec::new(),
            late: BinaryHeap::new(),
            buckets: Box::new(std::array::from_fn(|_| Vec::new())),
            non_empty: 0,
        }
    }
}

impl RadixHeap {
    fn clear(&mut self) {
        self.last = 0;
        self.len = 0;
        self.current.clear();
        self.late.clear();
        while self.non_empty != 0 {
            self.buckets[self.non_empty.trailing_zeros() as usize].clear();
            self.non_empty &= self.non_empty - 1;
        }
    }

    #[inline]
    fn push(&mut self, key: u64, node: u32) {
        debug_assert!(key >= self.last, "radix heap keys must be monotone");
        self.len += 1;
        let differing = key ^ self.last;
        if differing == 0 {
            if self.current.last().is_none_or(|&smallest| node <= smallest) {
                self.current.push(node);
            } else {
                self.late.push(Reverse(node));
            }
        } else {
            let bucket_idx = 63 - differing.leading_zeros();
            self.buckets[bucket_idx as usize].push((key, node));
            self.non_empty |= 1 << bucket_idx;
        }
    }

    #[inline]
    fn pop(&mut self) -> Option<(u64, u32)> {
        if self.current.is_empty() && self.late.is_empty() {
            if self.len == 0 {
                return None;
            }
            self.refill();
        }
        let node = match (self.current.last(), self.late.peek()) {
            (Some(&sorted), Some(&Reverse(late))) if late < sorted => self.late.pop()?.0,
            (Some(_), _) => self.current.pop()?,
            (None, _) => self.late.pop()?.0,
        };
        self.len -= 1;
        Some((self.last, node))
    }

    /// Moves the smallest keys of the lowest non-empty bucket into
    /// `current` and redistributes the rest of that bucket below it.
    fn refill(&mut self) {
        if self.non_empty == 0 {
            return;
        }
        let bucket_idx = self.non_empty.trailing_zeros() as usize;
        self.non_empty &= !(1 << bucket_idx);
        let mut bucket = std::mem::take(&mut self.buckets[bucket_idx]);
        self.last = bucket.iter().map(|it| it.0).min().unwrap_or(self.last);
        for &(key, node) in &bucket {
            let differing = key ^ self.last;
            if differing == 0 {
                self.current.push(node);
            } else {
                // Strictly below `bucket_idx`: the keys of one bucket agree
                // with the new `last` above that bit.
                let lower_idx = 63 - differing.leading_zeros();
                self.buckets[lower_idx as usize].push((key, node));
                self.non_empty |= 1 << lower_idx;
            }
        }
        self.current.sort_unstable_by(|a, b| b.cmp(a));
        bucket.clear();
        // Keep the allocation for the next evaluation.
        self.buckets[bucket_idx] = bucket;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pops everything, checking the order against a sorted copy.
    fn check_against_sort(pushes: &[(f64, u32)]) {
        let mut queue = NodeQueue::new(true);
        let mut expected: Vec<(u64, u32)> = pushes
            .iter()
            .map(|&(key, node)| (key.to_bits(), node))
            .collect();
        expected.sort_unstable();
        for &(key, node) in pushes {
            queue.push(key, node);
        }
        let mut popped = Vec::new();
        while let Some((key, node)) = queue.pop() {
            popped.push((key.to_bits(), node));
        }
        assert_eq!(popped, expected);
    }

    #[test]
    fn pops_by_key_then_node() {
        check_against_sort(&[(3.0, 7), (0.0, 9), (3.0, 2), (1.5, 4), (0.0, 1), (1e9, 0)]);
    }

    #[test]
    fn interleaved_pushes_match_a_binary_heap() {
        // A pseudo-random monotone workload: each pop may push keys at or
        // above the popped one.
        let mut radix = NodeQueue::new(true);
        let mut binary = NodeQueue::new(false);
        let mut random: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = move || {
            random ^= random << 13;
            random ^= random >> 7;
            random ^= random << 17;
            random
        };
        for node in 0..50 {
            let key = (next() % 4) as f64;
            radix.push(key, node);
            binary.push(key, node);
        }
        let mut n_pops = 0;
        loop {
            let (from_radix, from_binary) = (radix.pop(), binary.pop());
            assert_eq!(from_radix, from_binary);
            let Some((key, _)) = from_radix else { break };
            n_pops += 1;
            if n_pops < 2000 {
                for _ in 0..next() % 3 {
                    let node = (next() % 100) as u32;
                    let pushed = key + [0.0, 0.5, 1.0, 7.25][(next() % 4) as usize];
                    radix.push(pushed, node);
                    binary.push(pushed, node);
                }
            }
        }
        assert!(n_pops >= 50);
    }

    #[test]
    fn clear_resets_the_last_key() {
        let mut queue = NodeQueue::new(true);
        queue.push(5.0, 1);
        assert_eq!(queue.pop(), Some((5.0, 1)));
        queue.clear();
        queue.push(0.0, 2);
        assert_eq!(queue.pop(), Some((0.0, 2)));
        assert_eq!(queue.pop(), None);
    }
}
