//! Eager best-first search: GBFS (`f = h`), weighted A* (`f = g + w h`) and
//! A* (`f = g + h`). Successors are evaluated when generated. The
//! weighted variants reopen a state when a cheaper path to it appears.

use super::novelty::Novelty;
use super::{
    Config, HelpfulMode, Limits, SearchKind, SearchResult, Statistics, SuccessorGenerator,
    TieBreaking,
};
use crate::heuristic::{Heuristic, HeuristicKind};
use crate::state::{apply, is_goal, ApplyScratch, State, StateId, StateRegistry};
use crate::task::{OpId, Task};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

pub(crate) const NO_PARENT: u32 = u32::MAX;

/// Value index of the (novelty, h) open list.
const NOVELTY: usize = usize::MAX;

/// Per-state search data.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Node {
    pub parent: u32,
    pub op: u32,
    pub g: f64,
    pub h: f64,
    pub closed: bool,
}

const _: () = assert!(std::mem::size_of::<Node>() == 32);

/// `(f, secondary, tie, state)`: all non-negative floats as bits, which
/// order like the floats themselves.
pub(crate) type Entry = Reverse<(u64, u64, u64, u32)>;

pub(crate) struct OpenList {
    heap: BinaryHeap<Entry>,
    counter: u64,
    lifo: bool,
}

impl OpenList {
    pub fn new(tie_breaking: TieBreaking) -> OpenList {
        OpenList {
            heap: BinaryHeap::new(),
            counter: 0,
            lifo: tie_breaking == TieBreaking::Lifo,
        }
    }

    pub fn push(&mut self, key: f64, secondary: f64, id: u32) {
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

    pub fn pop(&mut self) -> Option<(f64, u32)> {
        self.heap
            .pop()
            .map(|Reverse((key, _, _, id))| (f64::from_bits(key), id))
    }

    pub fn is_empty(&self) -> bool {
        self.heap.is_empty()
    }

    pub fn len(&self) -> usize {
        self.heap.len()
    }
}

/// Follows parents from `goal` back to the initial state.
pub(crate) fn trace(nodes: &[Node], goal: u32) -> Vec<OpId> {
    let mut ops = Vec::new();
    let mut current = goal;
    while nodes[current as usize].parent != NO_PARENT {
        ops.push(OpId(nodes[current as usize].op));
        current = nodes[current as usize].parent;
    }
    ops.reverse();
    ops
}

pub(crate) fn search(
    task: &Task,
    config: &Config,
    limits: &Limits,
    statistics: &mut Statistics,
) -> SearchResult {
    let (weight_g, weight_h) = match config.search {
        SearchKind::Auto | SearchKind::Gbfs | SearchKind::LazyGbfs => (0.0, 1.0),
        SearchKind::Wastar => (1.0, config.weight.max(0.0)),
        SearchKind::Astar => (1.0, 1.0),
    };
    let reopen = weight_g > 0.0;
    let helpful_mode =
        if config.search == SearchKind::Astar || config.heuristic == HeuristicKind::Blind {
            HelpfulMode::Off
        } else {
            config.helpful
        };
    let unit_costs = config.heuristic_costs.unit_for(config.search);
    let mut heuristic = Heuristic::new(task, config.heuristic, unit_costs);
    let generator = SuccessorGenerator::new(task);
    let mut registry = StateRegistry::new(task);
    let mut nodes: Vec<Node> = Vec::new();
    // Helpful operators of each evaluated state, computed with its
    // heuristic value (one evaluation per state): node -> (start, len).
    let mut helpful_store: Vec<u32> = Vec::new();
    let mut helpful_range: Vec<(u32, u32)> = Vec::new();
    // Open lists: one per heuristic value (two with alternation), plus a
    // preferred-only twin of each in dual-queue mode; popped round-robin.
    let alternate = config.alternation
        && !reopen
        && matches!(config.heuristic, HeuristicKind::Hadd | HeuristicKind::Hmrp);
    let n_values = if alternate { 2 } else { 1 };
    // Value index `NOVELTY` is the (novelty, h) list.
    let use_novelty = config.novelty && !reopen;
    let mut queues: Vec<(OpenList, usize, bool)> = Vec::new();
    let value_indices = (0..n_values).chain(use_novelty.then_some(NOVELTY));
    for value_idx in value_indices {
        queues.push((OpenList::new(config.tie_breaking), value_idx, false));
        if helpful_mode == HelpfulMode::DualQueue {
            queues.push((OpenList::new(config.tie_breaking), value_idx, true));
        }
    }
    let mut novelty = Novelty::new(task.n_facts());
    // Greedy search breaks ties on `h` by the cheaper path (-8% plan
    // length over the benchmark's first five problems per domain, same
    // coverage); the weighted engines break ties on `f` by `h`.
    let tie_g = !reopen;
    let mut deferred = OpenList::new(config.tie_breaking);
    let evaluate = |heuristic: &mut Heuristic, state: &State, helpful: Option<&mut Vec<OpId>>| {
        if alternate {
            // Slot 0 holds the configured heuristic's value.
            heuristic
                .evaluate_pair(task, state, helpful)
                .map(|(goal, plan)| {
                    if config.heuristic == HeuristicKind::Hmrp {
                        [plan, goal]
                    } else {
                        [goal, plan]
                    }
                })
        } else {
            heuristic.evaluate(task, state, helpful).map(|it| [it, it])
        }
    };

    let init = State::initial(task);
    let (init_id, _) = registry.insert(&init);
    statistics.evaluated += 1;
    let mut helpful = Vec::new();
    let wants_helpful = helpful_mode != HelpfulMode::Off;
    let Some(init_values) = evaluate(&mut heuristic, &init, wants_helpful.then_some(&mut helpful))
    else {
        return SearchResult::Unsolvable;
    };
    let init_h = init_values[0];
    helpful_range.push((0, helpful.len() as u32));
    helpful_store.extend(helpful.iter().map(|it| it.0));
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
    for (queue, value_idx, _) in &mut queues {
        if *value_idx == NOVELTY {
            queue.push(novelty.evaluate(init_h, &init), init_h, init_id.0);
        } else {
            queue.push(weight_h * init_values[*value_idx], init_h, init_id.0);
        }
    }

    let mut state = init.clone();
    let mut successor = init.clone();
    let mut scratch = ApplyScratch::default();
    let mut applicable = Vec::new();
    let mut helpful_mark = vec![0u32; task.ops.len()];
    let mut stamp = 0u32;
    let mut cursor = 0usize;
    let mut iterations = 0u64;
    loop {
        iterations += 1;
        if iterations % 2 == 0 {
            let open_len: usize = queues.iter().map(|it| it.0.len()).sum();
            let bytes = registry.bytes()
                + nodes.capacity() * std::mem::size_of::<Node>()
                + (open_len + deferred.len()) * 32
                + helpful_store.capacity() * 4
                + helpful_range.capacity() * 8
                + novelty.bytes();
            statistics.search_bytes = bytes;
            if let Some(status) = limits.check(bytes) {
                return SearchResult::Stopped(status);
            }
        }
        // Pick the next state: round-robin over non-empty queues, then the
        // states whose non-helpful successors were held back.
        let mut popped = None;
        for _ in 0..queues.len() {
            cursor = (cursor + 1) % queues.len();
            if let Some(it) = queues[cursor].0.pop() {
                popped = Some(it);
                break;
            }
        }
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
            if reopen && key > weight_g * node.g + weight_h * node.h + 1e-9 {
                continue;
            }
        }
        nodes[id as usize].closed = true;
        registry.get_into(StateId(id), &mut state);
        if reopen && is_goal(task, &state) {
            return SearchResult::Plan(trace(&nodes, id));
        }
        statistics.expanded += 1;
        generator.applicable(task, &state, &mut applicable);
        // Helpful operators of this state.
        stamp = stamp.wrapping_add(1);
        if stamp == 0 {
            helpful_mark.fill(0);
            stamp = 1;
        }
        let mut prune = false;
        if helpful_mode != HelpfulMode::Off && !from_deferred {
            let (start, len) = helpful_range[id as usize];
            for &op in &helpful_store[start as usize..(start + len) as usize] {
                helpful_mark[op as usize] = stamp;
            }
            if helpful_mode == HelpfulMode::Prune
                && applicable
                    .iter()
                    .any(|op| helpful_mark[op.0 as usize] == stamp)
                && applicable.len() > len as usize
            {
                prune = true;
                deferred.push(node.h, node.g, id);
            }
        }
        for &op_id in &applicable {
            let is_helpful = helpful_mark[op_id.0 as usize] == stamp;
            if prune && !is_helpful {
                continue;
            }
            let op = &task.ops[op_id.0 as usize];
            if !apply(task, op, &state, &mut successor, &mut scratch) {
                continue;
            }
            statistics.generated += 1;
            let g = node.g + op.cost;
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
                let evaluation = evaluate(
                    &mut heuristic,
                    &successor,
                    wants_helpful.then_some(&mut helpful),
                );
                helpful_range.push((helpful_store.len() as u32, helpful.len() as u32));
                let Some(values) = evaluation else {
                    nodes[succ_id.0 as usize].closed = true;
                    continue;
                };
                helpful_store.extend(helpful.iter().map(|it| it.0));
                let h = values[0];
                nodes[succ_id.0 as usize].h = h;
                limits.note_h(h);
                let novel = if use_novelty {
                    novelty.evaluate(h, &successor)
                } else {
                    1.0
                };
                for (queue, value_idx, preferred_only) in &mut queues {
                    if !*preferred_only || is_helpful {
                        if *value_idx == NOVELTY {
                            queue.push(novel, h, succ_id.0);
                        } else {
                            let f = weight_g * g + weight_h * values[*value_idx];
                            let secondary = if tie_g { g } else { h };
                            queue.push(f, secondary, succ_id.0);
                        }
                    }
                }
            } else if reopen {
                let other = &mut nodes[succ_id.0 as usize];
                if g + 1e-9 < other.g && other.h.is_finite() {
                    other.g = g;
                    other.parent = id;
                    other.op = op_id.0;
                    other.closed = false;
                    let f = weight_g * g + weight_h * other.h;
                    let h = other.h;
                    queues[0].0.push(f, h, succ_id.0);
                }
            }
        }
    }
}
