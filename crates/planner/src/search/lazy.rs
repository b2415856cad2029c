//! Lazy greedy best-first search ([`Lazy`]): open entries are (parent,
//! operator) pairs keyed by the parent's `h`; the successor is built and
//! evaluated only when popped. Helpful operators go to a preferred list
//! popped in turn with the regular one ([`PreferredSplit`]).

use super::evaluator::{Evaluation, Evaluator, GreedyKey, HelpfulMarks};
use super::node::{trace, Node, NO_PARENT};
use super::open_list::{BestFirst, OpenList, PreferredSplit};
use super::{HeuristicCosts, Lazy, Limits, SearchResult, Statistics, SuccessorGenerator};
use crate::heuristic::HeuristicKind;
use crate::state::{apply, is_goal, ApplyScratch, State, StateId, StateRegistry};
use crate::task::{OpId, Task};

impl Lazy {
    pub(crate) fn search(
        &self,
        task: &Task,
        costs: HeuristicCosts,
        limits: &Limits,
        statistics: &mut Statistics,
    ) -> SearchResult {
        let use_helpful = self.preferred && self.heuristic != HeuristicKind::Blind;
        let mut evaluator = Evaluator::new(task, self.heuristic, costs.unit_for(true), false);
        let generator = SuccessorGenerator::new(task);
        let mut registry = StateRegistry::new(task);
        let mut nodes: Vec<Node> = Vec::new();
        // Entries encode (parent, op) as one id into `pending`.
        let mut pending: Vec<(u32, u32)> = Vec::new();
        let mut open = PreferredSplit::new(
            BestFirst::new(GreedyKey(0), self.tie_breaking),
            BestFirst::new(GreedyKey(0), self.tie_breaking),
        );

        let init = State::initial(task);
        let (init_id, _) = registry.insert(&init);
        nodes.push(Node {
            parent: NO_PARENT,
            op: 0,
            g: 0.0,
            h: 0.0,
            closed: false,
        });
        if is_goal(task, &init) {
            return SearchResult::Plan(Vec::new());
        }
        let mut state = init.clone();
        let mut parent_state = init.clone();
        let mut scratch = ApplyScratch::default();
        let mut applicable = Vec::new();
        let mut helpful: Vec<OpId> = Vec::new();
        let mut marks = HelpfulMarks::new(task.ops.len());
        let mut iterations = 0u64;
        // `current` is the state to expand next.
        let mut current = Some(init_id.0);
        loop {
            iterations += 1;
            if iterations % 2 == 0 {
                let bytes = registry.bytes()
                    + nodes.capacity() * std::mem::size_of::<Node>()
                    + pending.capacity() * 8
                    + open.len() * 32;
                statistics.search_bytes = bytes;
                if let Some(status) = limits.check(bytes) {
                    return SearchResult::Stopped(status);
                }
            }
            if let Some(id) = current.take() {
                registry.get_into(StateId(id), &mut state);
                statistics.evaluated += 1;
                let helpful_out = use_helpful.then_some(&mut helpful);
                let Some([h, _]) = evaluator.evaluate(task, &state, helpful_out) else {
                    nodes[id as usize].closed = true;
                    continue;
                };
                nodes[id as usize].h = h;
                nodes[id as usize].closed = true;
                statistics.expanded += 1;
                marks.next_state();
                if use_helpful {
                    for op in &helpful {
                        marks.mark(op.0);
                    }
                }
                generator.applicable(task, &state, &mut applicable);
                let g = nodes[id as usize].g;
                for &op in &applicable {
                    let entry = pending.len() as u32;
                    pending.push((id, op.0));
                    let evaluation = Evaluation {
                        g,
                        h: [h, h],
                        novelty: 1.0,
                        preferred: marks.is_marked(op.0),
                        initial: false,
                    };
                    open.push(&evaluation, entry);
                }
                continue;
            }
            let Some((_, entry)) = open.pop() else {
                return SearchResult::Unsolvable;
            };
            let (parent, op_idx) = pending[entry as usize];
            registry.get_into(StateId(parent), &mut parent_state);
            let op = &task.ops[op_idx as usize];
            if !apply(task, op, &parent_state, &mut state, &mut scratch) {
                continue;
            }
            statistics.generated += 1;
            let (succ_id, is_new) = registry.insert(&state);
            if !is_new {
                continue;
            }
            nodes.push(Node {
                parent,
                op: op_idx,
                g: nodes[parent as usize].g + op.cost,
                h: 0.0,
                closed: false,
            });
            if is_goal(task, &state) {
                return SearchResult::Plan(trace(&nodes, succ_id.0));
            }
            current = Some(succ_id.0);
        }
    }
}
