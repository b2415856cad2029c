//! Lazy greedy best-first search: open entries are (parent, operator)
//! pairs keyed by the parent's `h`; the successor is built and evaluated
//! only when popped. Helpful operators go to a preferred list popped
//! alternately with the regular one.

use super::eager::{trace, Node, OpenList, NO_PARENT};
use super::{Config, HelpfulMode, Limits, SearchResult, Statistics, SuccessorGenerator};
use crate::heuristic::{Heuristic, HeuristicKind};
use crate::state::{apply, is_goal, ApplyScratch, State, StateId, StateRegistry};
use crate::task::{OpId, Task};

pub(crate) fn search(
    task: &Task,
    config: &Config,
    limits: &Limits,
    statistics: &mut Statistics,
) -> SearchResult {
    let use_helpful =
        config.helpful != HelpfulMode::Off && config.heuristic != HeuristicKind::Blind;
    let unit_costs = config.heuristic_costs.unit_for(config.search);
    let mut heuristic = Heuristic::new(task, config.heuristic, unit_costs);
    let generator = SuccessorGenerator::new(task);
    let mut registry = StateRegistry::new(task);
    let mut nodes: Vec<Node> = Vec::new();
    // Entries encode (parent, op) as one id into `pending`.
    let mut pending: Vec<(u32, u32)> = Vec::new();
    let mut open = OpenList::new(config.tie_breaking);
    let mut preferred = OpenList::new(config.tie_breaking);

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
    let mut helpful_mark = vec![0u32; task.ops.len()];
    let mut stamp = 0u32;
    let mut use_preferred = false;
    let mut iterations = 0u64;
    // `current` is the state to expand next.
    let mut current = Some(init_id.0);
    loop {
        iterations += 1;
        if iterations % 2 == 0 {
            let bytes = registry.bytes()
                + nodes.capacity() * std::mem::size_of::<Node>()
                + pending.capacity() * 8
                + (open.len() + preferred.len()) * 32;
            statistics.search_bytes = bytes;
            if let Some(status) = limits.check(bytes) {
                return SearchResult::Stopped(status);
            }
        }
        if let Some(id) = current.take() {
            registry.get_into(StateId(id), &mut state);
            statistics.evaluated += 1;
            let helpful_out = if use_helpful {
                Some(&mut helpful)
            } else {
                None
            };
            let Some(h) = heuristic.evaluate(task, &state, helpful_out) else {
                nodes[id as usize].closed = true;
                continue;
            };
            nodes[id as usize].h = h;
            nodes[id as usize].closed = true;
            statistics.expanded += 1;
            stamp = stamp.wrapping_add(1);
            if stamp == 0 {
                helpful_mark.fill(0);
                stamp = 1;
            }
            if use_helpful {
                for op in &helpful {
                    helpful_mark[op.0 as usize] = stamp;
                }
            }
            generator.applicable(task, &state, &mut applicable);
            let g = nodes[id as usize].g;
            for &op in &applicable {
                let entry = pending.len() as u32;
                pending.push((id, op.0));
                let is_helpful = helpful_mark[op.0 as usize] == stamp;
                if is_helpful {
                    preferred.push(h, g, entry);
                } else {
                    open.push(h, g, entry);
                }
            }
            continue;
        }
        use_preferred = !use_preferred;
        let popped = if use_preferred || open.is_empty() {
            preferred.pop().or_else(|| open.pop())
        } else {
            open.pop().or_else(|| preferred.pop())
        };
        let Some((_, entry)) = popped else {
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
