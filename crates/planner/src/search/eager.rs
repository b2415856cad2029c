//! Eager best-first search, the loop behind [`Greedy`], [`WeightedAStar`]
//! and [`AStar`]: successors are evaluated when generated and pushed into
//! one [`OpenList`]; the engines differ only in the parts they hand it
//! (keys, lists, reopening, novelty).
//!
//! Helpful actions: with [`HelpfulMode::Prune`], successors by helpful
//! operators are generated first, and the state goes to a deferred list
//! from which its other successors are generated once nothing preferred
//! is left (so the search stays complete). [`HelpfulMode::DualQueue`]
//! generates every successor and pushes the helpful ones into
//! preferred-only twins of the lists as well.

use super::evaluator::{
    Evaluation, Evaluator, GreedyKey, HelpfulMarks, HelpfulStore, Key, NoveltyKey, SumKey,
    WeightedKey,
};
use super::node::{trace, Node, NO_PARENT};
use super::novelty::Novelty;
use super::open_list::{Alternation, BestFirst, OpenList, PreferredOnly};
use super::{
    AStar, Greedy, HelpfulMode, HeuristicCosts, Limits, SearchResult, Statistics,
    SuccessorGenerator, TieBreaking, WeightedAStar,
};
use crate::heuristic::HeuristicKind;
use crate::state::{apply, is_goal, ApplyScratch, State, StateId, StateRegistry};
use crate::task::Task;

/// Evaluations between two limit polls within an expansion.
const EVALUATIONS_PER_POLL: u64 = 32;

impl Greedy {
    pub(crate) fn search(
        &self,
        task: &Task,
        costs: HeuristicCosts,
        limits: &Limits,
        statistics: &mut Statistics,
    ) -> SearchResult {
        let evaluator =
            Evaluator::new(task, self.heuristic, costs.unit_for(true), self.alternation);
        let helpful = helpful_of(self.heuristic, self.helpful);
        let dual = helpful == HelpfulMode::DualQueue;
        let mut lists = Vec::new();
        // One list per heuristic value (two with alternation), then the
        // novelty list.
        for value_idx in 0..if evaluator.has_pair() { 2 } else { 1 } {
            push_list(&mut lists, GreedyKey(value_idx), self.tie_breaking, dual);
        }
        if self.novelty {
            push_list(&mut lists, NoveltyKey, self.tie_breaking, dual);
        }
        Eager {
            evaluator,
            open: Alternation::new(lists),
            helpful,
            reopen: None::<GreedyKey>,
            novelty: self.novelty.then(|| Novelty::new(task.n_facts())),
            tie_breaking: self.tie_breaking,
        }
        .search(task, limits, statistics)
    }
}

impl WeightedAStar {
    pub(crate) fn search(
        &self,
        task: &Task,
        costs: HeuristicCosts,
        limits: &Limits,
        statistics: &mut Statistics,
    ) -> SearchResult {
        let key = WeightedKey(self.w.max(0.0));
        let helpful = helpful_of(self.heuristic, self.helpful);
        let mut lists = Vec::new();
        push_list(
            &mut lists,
            key,
            self.tie_breaking,
            helpful == HelpfulMode::DualQueue,
        );
        Eager {
            evaluator: Evaluator::new(task, self.heuristic, costs.unit_for(false), false),
            open: Alternation::new(lists),
            helpful,
            reopen: Some(key),
            novelty: None,
            tie_breaking: self.tie_breaking,
        }
        .search(task, limits, statistics)
    }
}

impl AStar {
    pub(crate) fn search(
        &self,
        task: &Task,
        costs: HeuristicCosts,
        limits: &Limits,
        statistics: &mut Statistics,
    ) -> SearchResult {
        let mut lists = Vec::new();
        push_list(&mut lists, SumKey, self.tie_breaking, false);
        Eager {
            evaluator: Evaluator::new(task, self.heuristic, costs.unit_for(false), false),
            open: Alternation::new(lists),
            // Pruning would cost optimality.
            helpful: HelpfulMode::Off,
            reopen: Some(SumKey),
            novelty: None,
            tie_breaking: self.tie_breaking,
        }
        .search(task, limits, statistics)
    }
}

/// `mode`, or [`HelpfulMode::Off`] for a heuristic that has no helpful
/// operators.
fn helpful_of(heuristic: HeuristicKind, mode: HelpfulMode) -> HelpfulMode {
    if heuristic == HeuristicKind::Blind {
        HelpfulMode::Off
    } else {
        mode
    }
}

/// Adds a list on `key`, and its preferred-only twin in dual-queue mode.
fn push_list<K: Key + Copy + 'static>(
    lists: &mut Vec<Box<dyn OpenList>>,
    key: K,
    tie_breaking: TieBreaking,
    dual: bool,
) {
    lists.push(Box::new(BestFirst::new(key, tie_breaking)));
    if dual {
        lists.push(Box::new(PreferredOnly(BestFirst::new(key, tie_breaking))));
    }
}

/// The parts of one eager search.
struct Eager<K> {
    evaluator: Evaluator,
    open: Alternation,
    helpful: HelpfulMode,
    /// A* and weighted A*: a state reached by a cheaper path is reopened,
    /// its entry keyed by this; goals are recognised when popped, since a
    /// cheaper path to them may still be open. Greedy search never
    /// reopens, and stops at the first goal generated.
    reopen: Option<K>,
    novelty: Option<Novelty>,
    tie_breaking: TieBreaking,
}

impl<K: Key> Eager<K> {
    fn search(mut self, task: &Task, limits: &Limits, statistics: &mut Statistics) -> SearchResult {
        let reopen = self.reopen.is_some();
        let generator = SuccessorGenerator::new(task);
        let mut registry = StateRegistry::new(task);
        let mut nodes: Vec<Node> = Vec::new();
        // Helpful operators of each evaluated state, computed with its
        // heuristic value (one evaluation per state).
        let mut helpful_store = HelpfulStore::default();
        let wants_helpful = self.helpful != HelpfulMode::Off;
        // States whose non-helpful successors were held back by pruning.
        let mut deferred = BestFirst::new(GreedyKey(0), self.tie_breaking);

        let init = State::initial(task);
        let (init_id, _) = registry.insert(&init);
        statistics.evaluated += 1;
        let mut helpful = Vec::new();
        let Some(init_values) =
            self.evaluator
                .evaluate(task, &init, wants_helpful.then_some(&mut helpful))
        else {
            return SearchResult::Unsolvable;
        };
        let init_h = init_values[0];
        helpful_store.push(&helpful);
        nodes.push(Node {
            parent: NO_PARENT,
            op: 0,
            g: 0.0,
            h: init_h,
            closed: false,
        });
        if !reopen && is_goal(task, &init) {
            return SearchResult::Plan(Vec::new());
        }
        let init_novelty = match &mut self.novelty {
            Some(novelty) => novelty.evaluate(init_h, &init),
            None => 1.0,
        };
        let init_evaluation = Evaluation {
            g: 0.0,
            h: init_values,
            novelty: init_novelty,
            preferred: false,
            initial: true,
        };
        self.open.push(&init_evaluation, init_id.0);

        let mut state = init.clone();
        let mut successor = init.clone();
        let mut scratch = ApplyScratch::default();
        let mut applicable = Vec::new();
        let mut marks = HelpfulMarks::new(task.ops.len());
        let mut iterations = 0u64;
        loop {
            iterations += 1;
            if iterations % 2 == 0 {
                let bytes = registry.bytes()
                    + nodes.capacity() * std::mem::size_of::<Node>()
                    + (self.open.len() + deferred.len()) * 32
                    + helpful_store.bytes()
                    + self.novelty.as_ref().map_or(0, Novelty::bytes);
                statistics.search_bytes = bytes;
                if let Some(status) = limits.check(bytes) {
                    return SearchResult::Stopped(status);
                }
            }
            // The open lists first, then the states whose non-helpful
            // successors were held back.
            let mut popped = self.open.pop();
            let from_deferred = popped.is_none();
            if from_deferred {
                popped = deferred.pop();
            }
            let Some((key, id)) = popped else {
                return SearchResult::Unsolvable;
            };
            let node = nodes[id as usize];
            if from_deferred {
                // Second visit: generate the successors pruned the first time.
            } else {
                if node.closed {
                    continue;
                }
                if let Some(reopen_key) = &self.reopen {
                    // A stale entry: the state was reopened at a lower key.
                    let (current, _) = reopen_key.of(&regular(&node));
                    if key > current + 1e-9 {
                        continue;
                    }
                }
            }
            nodes[id as usize].closed = true;
            registry.get_into(StateId(id), &mut state);
            if reopen && is_goal(task, &state) {
                return SearchResult::Plan(trace(&nodes, id));
            }
            statistics.expanded += 1;
            generator.applicable(task, &state, &mut applicable);
            marks.next_state();
            let mut prune = false;
            if wants_helpful && !from_deferred {
                let helpful_ops = helpful_store.of(id);
                for &op in helpful_ops {
                    marks.mark(op);
                }
                if self.helpful == HelpfulMode::Prune
                    && applicable.iter().any(|op| marks.is_marked(op.0))
                    && applicable.len() > helpful_ops.len()
                {
                    prune = true;
                    deferred.push(&regular(&node), id);
                }
            }
            for &op_id in &applicable {
                let is_helpful = marks.is_marked(op_id.0);
                if prune && !is_helpful {
                    continue;
                }
                let op = &task.ops[op_id.0 as usize];
                if !apply(task, op, &state, &mut successor, &mut scratch) {
                    continue;
                }
                statistics.generated += 1;
                let g = node.g + op.cost;
                if limits.prunes(g) {
                    continue;
                }
                let (succ_id, is_new) = registry.insert(&successor);
                if is_new {
                    nodes.push(Node {
                        parent: id,
                        op: op_id.0,
                        g,
                        h: f64::INFINITY,
                        closed: false,
                    });
                    if !reopen && is_goal(task, &successor) {
                        return SearchResult::Plan(trace(&nodes, succ_id.0));
                    }
                    statistics.evaluated += 1;
                    // One expansion can evaluate hundreds of successors,
                    // which with an LP per state outlasts a portfolio
                    // turn: polling here too keeps each search to its
                    // share.
                    if statistics.evaluated % EVALUATIONS_PER_POLL == 0 {
                        if let Some(status) = limits.check(statistics.search_bytes) {
                            return SearchResult::Stopped(status);
                        }
                    }
                    let values = self.evaluator.evaluate(
                        task,
                        &successor,
                        wants_helpful.then_some(&mut helpful),
                    );
                    let Some(values) = values else {
                        helpful_store.push_dead_end();
                        nodes[succ_id.0 as usize].closed = true;
                        continue;
                    };
                    helpful_store.push(&helpful);
                    let h = values[0];
                    nodes[succ_id.0 as usize].h = h;
                    limits.note_h(h);
                    let novelty = match &mut self.novelty {
                        Some(novelty) => novelty.evaluate(h, &successor),
                        None => 1.0,
                    };
                    let evaluation = Evaluation {
                        g,
                        h: values,
                        novelty,
                        preferred: is_helpful,
                        initial: false,
                    };
                    self.open.push(&evaluation, succ_id.0);
                } else if reopen {
                    let other = &mut nodes[succ_id.0 as usize];
                    if g + 1e-9 < other.g && other.h.is_finite() {
                        other.g = g;
                        other.parent = id;
                        other.op = op_id.0;
                        other.closed = false;
                        // Into the regular lists only, as not preferred.
                        let evaluation = regular(other);
                        self.open.push(&evaluation, succ_id.0);
                    }
                }
            }
        }
    }
}

/// A node already evaluated, as a regular (not preferred) entry.
fn regular(node: &Node) -> Evaluation {
    Evaluation {
        g: node.g,
        h: [node.h, node.h],
        novelty: 1.0,
        preferred: false,
        initial: false,
    }
}
