//! Evaluators: the heuristic behind one call per state ([`Evaluator`]:
//! `h`, helpful operators and, with alternation, the relaxed plan cost
//! from the same propagation), what a node carries into the open lists
//! ([`Evaluation`]), and the key functions the lists order by ([`Key`]:
//! greedy `h`, `g + w h`, `g + h`, novelty).

use crate::heuristic::{Heuristic, HeuristicKind};
use crate::state::State;
use crate::task::{OpId, Task};

/// One node as the open lists see it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Evaluation {
    /// Path cost.
    pub g: f64,
    /// The configured heuristic's value, then the other value of the same
    /// propagation (alternation; the same value again without it).
    pub h: [f64; 2],
    /// Width-1 novelty relative to `h[0]` (0 = novel), 1 when unused.
    pub novelty: f64,
    /// Reached by a helpful operator.
    pub preferred: bool,
    /// The initial state. It enters every list, the preferred-only ones
    /// too, and breaks ties in greedy lists by `h`, not `g`: the order the
    /// engines always had, kept so that expansions stay the same.
    pub initial: bool,
}

/// An open list's order: `(key, secondary)` of a node, lower first.
pub(crate) trait Key {
    fn of(&self, node: &Evaluation) -> (f64, f64);
}

/// Greedy: `h[idx]`, ties by the cheaper path (-8% plan length over the
/// benchmark's first five problems per domain, same coverage).
#[derive(Clone, Copy, Debug)]
pub(crate) struct GreedyKey(pub usize);

impl Key for GreedyKey {
    #[inline]
    fn of(&self, node: &Evaluation) -> (f64, f64) {
        let tie = if node.initial { node.h[0] } else { node.g };
        (node.h[self.0], tie)
    }
}

/// Weighted A*: `g + w h`, ties by `h`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct WeightedKey(pub f64);

impl Key for WeightedKey {
    #[inline]
    fn of(&self, node: &Evaluation) -> (f64, f64) {
        (node.g + self.0 * node.h[0], node.h[0])
    }
}

/// A*: `g + h`, ties by `h`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SumKey;

impl Key for SumKey {
    #[inline]
    fn of(&self, node: &Evaluation) -> (f64, f64) {
        (node.g + node.h[0], node.h[0])
    }
}

/// The novelty list: novel nodes first, then by `h`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct NoveltyKey;

impl Key for NoveltyKey {
    #[inline]
    fn of(&self, node: &Evaluation) -> (f64, f64) {
        (node.novelty, node.h[0])
    }
}

/// The heuristic, called once per state.
pub(crate) struct Evaluator {
    heuristic: Heuristic,
    /// Alternation: both values of one propagation, and which one is the
    /// configured heuristic's.
    pair: Option<PairOrder>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum PairOrder {
    GoalFirst,
    PlanFirst,
}

impl Evaluator {
    /// `alternation` asks for the second value; only `Hadd` and `Hmrp`
    /// have one (the propagation's goal cost and the relaxed plan cost),
    /// so for the others it changes nothing.
    pub fn new(task: &Task, kind: HeuristicKind, unit_costs: bool, alternation: bool) -> Evaluator {
        let pair = match kind {
            _ if !alternation => None,
            HeuristicKind::Hadd => Some(PairOrder::GoalFirst),
            HeuristicKind::Hmrp => Some(PairOrder::PlanFirst),
            HeuristicKind::Blind | HeuristicKind::Hmax | HeuristicKind::Hlp => None,
        };
        Evaluator {
            heuristic: Heuristic::new(task, kind, unit_costs),
            pair,
        }
    }

    /// Whether the second value differs from the first (two greedy lists).
    pub(crate) fn has_pair(&self) -> bool {
        self.pair.is_some()
    }

    /// The values of `state` (`None` = dead end); `helpful` receives the
    /// helpful operators when given.
    #[inline]
    pub fn evaluate(
        &mut self,
        task: &Task,
        state: &State,
        helpful: Option<&mut Vec<OpId>>,
    ) -> Option<[f64; 2]> {
        match self.pair {
            None => self
                .heuristic
                .evaluate(task, state, helpful)
                .map(|it| [it, it]),
            Some(order) => {
                self.heuristic
                    .evaluate_pair(task, state, helpful)
                    .map(|(goal, plan)| match order {
                        PairOrder::GoalFirst => [goal, plan],
                        PairOrder::PlanFirst => [plan, goal],
                    })
            }
        }
    }
}

/// The helpful operators of the state being expanded, as marks: a stamp
/// per operator, so that starting a new state costs nothing.
pub(crate) struct HelpfulMarks {
    mark: Vec<u32>,
    stamp: u32,
}

impl HelpfulMarks {
    pub fn new(n_ops: usize) -> HelpfulMarks {
        HelpfulMarks {
            mark: vec![0; n_ops],
            stamp: 0,
        }
    }

    /// Forgets every mark.
    #[inline]
    pub(crate) fn next_state(&mut self) {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.mark.fill(0);
            self.stamp = 1;
        }
    }

    #[inline]
    pub fn mark(&mut self, op: u32) {
        self.mark[op as usize] = self.stamp;
    }

    #[inline]
    pub(crate) fn is_marked(&self, op: u32) -> bool {
        self.mark[op as usize] == self.stamp
    }
}

/// The helpful operators of every evaluated state, kept from its
/// evaluation until its expansion (eager search evaluates a state once,
/// when it is generated): node -> a range of `ops`.
#[derive(Default)]
pub(crate) struct HelpfulStore {
    ops: Vec<u32>,
    range: Vec<(u32, u32)>,
}

impl HelpfulStore {
    /// Records the helpful operators of the next node (nodes are numbered
    /// in the order they are recorded).
    #[inline]
    pub fn push(&mut self, helpful: &[OpId]) {
        self.range
            .push((self.ops.len() as u32, helpful.len() as u32));
        self.ops.extend(helpful.iter().map(|it| it.0));
    }

    /// Records a dead end, which is never expanded: it keeps its slot
    /// with no operators.
    #[inline]
    pub(crate) fn push_dead_end(&mut self) {
        self.range.push((self.ops.len() as u32, 0));
    }

    /// The helpful operators recorded for node `id`.
    #[inline]
    pub fn of(&self, id: u32) -> &[u32] {
        let (start, len) = self.range[id as usize];
        &self.ops[start as usize..(start + len) as usize]
    }

    /// Approximate bytes held.
    pub fn bytes(&self) -> usize {
        self.ops.capacity() * 4 + self.range.capacity() * 8
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn node(g: f64, h: f64, other: f64) -> Evaluation {
        Evaluation {
            g,
            h: [h, other],
            novelty: 0.0,
            preferred: false,
            initial: false,
        }
    }

    #[test]
    fn keys_of_each_engine() {
        let it = node(2.0, 3.0, 5.0);
        assert_eq!(GreedyKey(0).of(&it), (3.0, 2.0));
        assert_eq!(GreedyKey(1).of(&it), (5.0, 2.0));
        assert_eq!(WeightedKey(2.0).of(&it), (8.0, 3.0));
        assert_eq!(SumKey.of(&it), (5.0, 3.0));
        assert_eq!(NoveltyKey.of(&it), (0.0, 3.0));
        let initial = Evaluation {
            initial: true,
            ..it
        };
        assert_eq!(GreedyKey(0).of(&initial), (3.0, 3.0));
    }

    #[test]
    fn marks_are_forgotten_per_state_also_across_the_wrap() {
        let mut marks = HelpfulMarks::new(3);
        marks.next_state();
        marks.mark(1);
        assert!(marks.is_marked(1) && !marks.is_marked(0));
        marks.next_state();
        assert!(!marks.is_marked(1));
        marks.stamp = u32::MAX;
        marks.mark(2);
        marks.next_state();
        assert!(!marks.is_marked(2));
        marks.mark(0);
        assert!(marks.is_marked(0));
    }

    #[test]
    fn the_store_hands_back_each_nodes_operators() {
        let mut store = HelpfulStore::default();
        store.push(&[OpId(4), OpId(2)]);
        store.push_dead_end();
        store.push(&[OpId(7)]);
        assert_eq!(store.of(0), [4, 2]);
        assert_eq!(store.of(1), [] as [u32; 0]);
        assert_eq!(store.of(2), [7]);
    }
}
