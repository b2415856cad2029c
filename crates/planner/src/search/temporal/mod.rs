//! Temporal planning with snap actions, for durative tasks whose actions
//! may have to overlap (POPF's and OPTIC's forward search, with POPF's
//! partial order of happenings): every durative action is a start and an end
//! operator (`task::Snap`) linked by its running fact. A state is the
//! facts and fluents plus the running facts of the actions started and
//! not yet ended; its successors are the applicable starts, ends,
//! instantaneous actions and the next timed literal. A successor is kept
//! only when
//! - the `over all` condition of every action running in it holds
//!   (the invariants hold on the open interval of each action, and each
//!   state of the path is one state of that interval), and
//! - the simple temporal network of its path is consistent (`stn`):
//!   each happening `epsilon` after the earlier ones it interferes with
//!   (`order`), ends within their duration bounds read at the start,
//!   timed literals at their times, and every running action with an
//!   upper bound on its duration can still end (its end appended now is
//!   consistent).
//!
//! The search is lazy, as Fast Downward's lazy greedy search: successors
//! are queued with their parent's value and built, checked and evaluated
//! only when popped.
//!
//! The heuristic is the relaxed heuristic of the snap task (starts and
//! ends are operators, so a relaxed plan counts both), plus one per
//! running action (each must still end). The goal is the task's goal with
//! nothing running and every timed literal applied (VAL applies them all,
//! those after the plan's last happening too, before it checks the goal);
//! a path is inconsistent when the next timed literal it has not applied
//! cannot come `epsilon` after the path's happenings it interferes with,
//! since that literal happens anyway.
//!
//! Duplicate states are pruned on facts and fluents alone, as POPF does:
//! two paths to one state may differ in time, so an exhausted search is
//! no proof that no plan exists (only the heuristic's dead end at the
//! initial state is). Timed literals reach that relaxation through
//! `windows`: starts that fit no window of the facts only timed literals
//! change are removed before the search (a deadline too early leaves no
//! way to the goal).

mod deorder;
mod order;
mod stn;
mod windows;

pub(crate) use windows::prune as prune_by_windows;

use super::evaluator::HelpfulMarks;
use super::{Limits, Statistics};
use crate::fxhash::FxHashMap;
use crate::heuristic::{Heuristic, HeuristicKind};
use crate::plan::{Plan, PlanStep};
use crate::state::{apply, holds, is_goal, ApplyScratch, State, StateRegistry};
use crate::task::{Conjunction, FactId, OpId, Task};
use crate::Status;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Expansions between two limit polls.
const EXPANSIONS_PER_POLL: u64 = 64;

/// How the temporal search ended.
pub(crate) enum TemporalResult {
    /// The happenings of a plan and their times.
    Plan(Vec<Happening>),
    /// No plan: `proof` when the relaxation shows none exists, else the
    /// search ran out of states, which proves nothing (see the module
    /// documentation).
    NoPlan { proof: bool },
    /// A limit or cancellation.
    Stopped(Status),
}

/// One happening of a plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Happening {
    pub op: OpId,
    pub time: f64,
    /// For a start: its duration bounds.
    pub lower: f64,
    pub upper: f64,
}

/// One search node (indexed like its state in the registry).
#[derive(Clone, Copy, Debug)]
struct TNode {
    parent: u32,
    op: u32,
    /// For a start: its duration bounds, read in the state it started in.
    lower: f64,
    upper: f64,
}

const NO_PARENT: u32 = u32::MAX;

/// An open list's entry: the key (see [`key`]), the depth, the newest
/// first among equal keys, and the node.
type Entry = (u64, u32, u64, u32);

/// What the search knows of the snap actions and timed literals.
struct Snaps<'t> {
    /// Per fact: the invariant of the action it is the running fact of.
    invariant: Vec<Option<&'t [Conjunction]>>,
    /// The timed literals' operators by time: their time, the fact
    /// their operator adds to say it has happened, and the operator.
    tils: Vec<(f64, FactId, OpId)>,
}

impl<'t> Snaps<'t> {
    fn new(task: &'t Task) -> Snaps<'t> {
        let mut invariant = vec![None; task.n_facts()];
        for op in &task.ops {
            if let Some(snap) = &op.snap {
                if snap.start {
                    invariant[snap.running.0 as usize] = Some(snap.invariant.as_slice());
                }
            }
        }
        let mut tils: Vec<(f64, FactId, OpId)> = task
            .ops
            .iter()
            .enumerate()
            .filter_map(|(idx, op)| Some((op.at?, *op.effects.add.last()?, OpId(idx as u32))))
            .collect();
        tils.sort_by(|a, b| a.0.total_cmp(&b.0));
        Snaps { invariant, tils }
    }

    /// The operator of the first timed literal that has not happened in
    /// `state`.
    fn next_til(&self, state: &State) -> Option<OpId> {
        self.tils
            .iter()
            .find(|it| !state.has(it.1 .0))
            .map(|it| it.2)
    }

    /// The running facts true in `state`.
    fn running<'s>(&'s self, state: &'s State) -> impl Iterator<Item = FactId> + 's {
        state
            .bits
            .iter()
            .enumerate()
            .flat_map(|(word_idx, &word)| {
                let mut rest = word;
                std::iter::from_fn(move || {
                    (rest != 0).then(|| {
                        let bit = rest.trailing_zeros();
                        rest &= rest - 1;
                        (word_idx * 64 + bit as usize) as u32
                    })
                })
            })
            .filter(|&fact| self.invariant[fact as usize].is_some())
            .map(FactId)
    }

    /// Whether the invariant of every running action holds in `state`;
    /// the number of them.
    fn invariants_hold(&self, task: &Task, state: &State) -> Option<usize> {
        let mut n_running = 0;
        for fact in self.running(state) {
            n_running += 1;
            let invariant = self.invariant[fact.0 as usize].unwrap_or_default();
            if !invariant
                .iter()
                .any(|conj| holds(task, conj, &state.bits, &state.values))
            {
                return None;
            }
        }
        Some(n_running)
    }
}

/// Lazy greedy best-first search on snap actions (see the module
/// documentation), as Fast Downward's lazy search: an open entry is a
/// parent and an operator, keyed by the parent's value; the successor is
/// built, checked (invariants, duplicates, its path's network) and
/// evaluated only when the entry is popped. Most successors of a state
/// are never popped, and the relaxed heuristic, the search's main cost,
/// runs once per expanded state instead of once per generated one
/// (turn-and-open p02: 27k generated, 3.8k expanded). With a
/// `depth_weight` above 0 the key also counts the happenings so far, each
/// as that much (weighted A* on the number of happenings, `1 / w`): the
/// anytime searches' shorter paths.
pub(crate) fn search(
    task: &Task,
    epsilon: f64,
    depth_weight: f64,
    limits: &Limits,
    statistics: &mut Statistics,
) -> TemporalResult {
    let snaps = Snaps::new(task);
    let mut heuristic = Heuristic::new(task, HeuristicKind::Hmrp, true);
    let mut helpful = Vec::new();
    let mut registry = StateRegistry::new(task);
    let mut nodes: Vec<TNode> = Vec::new();
    // The earliest times of each node's path (its network's solution).
    let mut node_times: Vec<Box<[f64]>> = Vec::new();
    let mut n_times: usize = 0;
    // Each node's happening's predecessors in its path (`order`).
    let mut order = order::Order::new(task, &snaps.invariant);
    let mut node_preds: Vec<Box<[u32]>> = Vec::new();
    let mut preds = Vec::new();
    let mut path_ops = Vec::new();
    // The open entries' (parent, operator) pairs.
    let mut pending: Vec<(u32, u32)> = Vec::new();
    // Two lists, as POPF and Fast Downward keep them: every successor, and
    // those reached by a helpful operator of the parent (or by ending an
    // action), popped in turn.
    let mut open: [BinaryHeap<Reverse<Entry>>; 2] = Default::default();
    let mut turn = 0;
    let initial = State::initial(task);
    let Some(n_running) = snaps.invariants_hold(task, &initial) else {
        return TemporalResult::NoPlan { proof: true };
    };
    let Some(h) = heuristic.evaluate(task, &initial, Some(&mut helpful)) else {
        return TemporalResult::NoPlan { proof: true };
    };
    statistics.evaluated += 1;
    registry.insert(&initial);
    nodes.push(TNode {
        parent: NO_PARENT,
        op: 0,
        lower: 0.0,
        upper: 0.0,
    });
    node_times.push(Box::new([]));
    node_preds.push(Box::new([]));
    let mut counter: u64 = 0;
    let mut marks = HelpfulMarks::new(task.ops.len());
    let mut state = initial.clone();
    let mut child = initial.clone();
    let mut scratch = ApplyScratch::default();
    let mut applicable = Vec::new();
    let generator = super::SuccessorGenerator::new(task);
    // The node to expand next, evaluated: its id, key and depth.
    let mut current = Some((0u32, key(h, n_running, 0.0), 0u32));
    loop {
        if let Some((id, node_key, depth)) = current.take() {
            if statistics.expanded % EXPANSIONS_PER_POLL == 0 {
                let bytes = registry.bytes()
                    + nodes.capacity() * size_of::<TNode>()
                    + node_times.capacity() * size_of::<Box<[f64]>>()
                    + n_times * (size_of::<f64>() + size_of::<u32>())
                    + node_preds.capacity() * size_of::<Box<[u32]>>()
                    + pending.capacity() * size_of::<(u32, u32)>()
                    + (open[0].len() + open[1].len()) * size_of::<Entry>();
                if let Some(status) = limits.check(bytes) {
                    return TemporalResult::Stopped(status);
                }
            }
            statistics.expanded += 1;
            registry.get_into(crate::state::StateId(id), &mut state);
            if is_done(task, &snaps, &state) {
                return TemporalResult::Plan(plan_of(&nodes, &node_times, id));
            }
            marks.next_state();
            for op in &helpful {
                marks.mark(op.0);
            }
            generator.applicable(task, &state, &mut applicable);
            for &op_id in &applicable {
                counter += 1;
                let entry = Reverse((
                    node_key,
                    depth + 1,
                    u64::MAX - counter,
                    pending.len() as u32,
                ));
                pending.push((id, op_id.0));
                // Every action must end: ends are always preferred (without
                // them match-cellar p05 times out at 20 s).
                let op = &task.ops[op_id.0 as usize];
                let is_end = op.snap.as_ref().is_some_and(|it| !it.start);
                if is_end || marks.is_marked(op_id.0) {
                    open[1].push(entry);
                }
                open[0].push(entry);
            }
            continue;
        }
        turn = 1 - turn;
        let popped = match open[turn].pop() {
            Some(it) => Some(it),
            None => open[1 - turn].pop(),
        };
        let Some(Reverse((_, depth, _, entry))) = popped else {
            break;
        };
        let (id, op_idx) = pending[entry as usize];
        registry.get_into(crate::state::StateId(id), &mut state);
        let op = &task.ops[op_idx as usize];
        if !apply(task, op, &state, &mut child, &mut scratch) {
            continue;
        }
        statistics.generated += 1;
        // A state seen before is pruned whatever its times (see the
        // module documentation): no network to solve for it. An entry in
        // both lists meets its own state the second time.
        if registry.contains(&child) {
            continue;
        }
        let Some(n_running) = snaps.invariants_hold(task, &child) else {
            continue;
        };
        let (lower, upper) = match &op.snap {
            Some(snap) if snap.start => {
                let bound = |expr: &Option<crate::task::Expr>, default: f64| {
                    expr.as_ref().map_or(default, |it| it.eval(&state.values))
                };
                let (lower, upper) = (bound(&snap.lower, 0.0), bound(&snap.upper, f64::INFINITY));
                // An undefined bound makes the start inapplicable; PDDL
                // 2.1 durations are positive.
                if lower.is_nan() || upper.is_nan() || upper <= 0.0 || upper < lower {
                    continue;
                }
                (lower, upper)
            }
            _ => (0.0, 0.0),
        };
        let candidate = TNode {
            parent: id,
            op: op_idx,
            lower,
            upper,
        };
        let path = path_to(&nodes, id);
        path_ops.clear();
        path_ops.extend(path.iter().map(|it| nodes[*it as usize].op));
        order.predecessors(&path_ops, op_idx, &mut preds);
        path_ops.push(op_idx);
        let extension = Extension {
            path: &path,
            path_ops: &path_ops,
            node: &candidate,
            preds: &preds,
            known: &node_times[id as usize],
            next_til: snaps.next_til(&child),
        };
        let Some(times) = times_of(task, &nodes, &node_preds, &extension, epsilon, &mut order)
        else {
            continue;
        };
        let (child_id, new) = registry.insert(&child);
        if !new {
            continue;
        }
        debug_assert_eq!(child_id.0 as usize, nodes.len());
        nodes.push(candidate);
        node_preds.push(preds.as_slice().into());
        n_times += times.len();
        node_times.push(times.into_boxed_slice());
        // A goal needs no value: it is returned when expanded, first.
        let h = if is_done(task, &snaps, &child) {
            helpful.clear();
            0.0
        } else {
            statistics.evaluated += 1;
            let Some(h) = heuristic.evaluate(task, &child, Some(&mut helpful)) else {
                continue;
            };
            h
        };
        let g = depth_weight * f64::from(depth);
        current = Some((child_id.0, key(h, n_running, g), depth));
    }
    TemporalResult::NoPlan { proof: false }
}

/// Whether `state` is a goal of the snap search: the task's goal with
/// nothing running and every timed literal applied (VAL applies every
/// timed literal before it checks the goal).
fn is_done(task: &Task, snaps: &Snaps<'_>, state: &State) -> bool {
    is_goal(task, state) && snaps.running(state).next().is_none() && snaps.next_til(state).is_none()
}

/// The happenings of the path to node `last`, at their times.
fn plan_of(nodes: &[TNode], node_times: &[Box<[f64]>], last: u32) -> Vec<Happening> {
    let path = path_to(nodes, last);
    let times = &node_times[last as usize];
    path.iter()
        .zip(times.iter().copied())
        .map(|(node, time)| {
            let node = &nodes[*node as usize];
            Happening {
                op: OpId(node.op),
                time,
                lower: node.lower,
                upper: node.upper,
            }
        })
        .collect()
}

/// The open list's key: `h` plus one per running action (each must still
/// end), plus `g`, as the bits of a non-negative float, which order as the
/// floats.
fn key(h: f64, n_running: usize, g: f64) -> u64 {
    (h + n_running as f64 + g).max(0.0).to_bits()
}

/// The nodes from the initial state's (excluded: it is no happening) to
/// `last`.
fn path_to(nodes: &[TNode], last: u32) -> Vec<u32> {
    let mut path = Vec::new();
    let mut current = last;
    while nodes[current as usize].parent != NO_PARENT {
        path.push(current);
        current = nodes[current as usize].parent;
    }
    path.reverse();
    path
}

/// A successor's path: the parent's path and one happening more.
struct Extension<'a> {
    /// The parent's path's nodes.
    path: &'a [u32],
    /// The operators of the path's happenings and the new one's.
    path_ops: &'a [u32],
    node: &'a TNode,
    /// The new happening's predecessors (`order`).
    preds: &'a [u32],
    /// The parent path's earliest times.
    known: &'a [f64],
    /// The first timed literal not in the path.
    next_til: Option<OpId>,
}

/// The earliest times of the happenings of `extension`, or `None` when
/// its network is inconsistent or no extension of it can be: the next
/// timed literal happens at its time anyway, and every running action
/// with an upper bound on its duration must still be able to end.
fn times_of(
    task: &Task,
    nodes: &[TNode],
    node_preds: &[Box<[u32]>],
    extension: &Extension<'_>,
    epsilon: f64,
    order: &mut order::Order,
) -> Option<Vec<f64>> {
    let path = extension.path;
    let mut links = Vec::with_capacity(path.len() + 2);
    let mut open_starts: FxHashMap<FactId, usize> = FxHashMap::default();
    let all = path
        .iter()
        .map(|it| (&nodes[*it as usize], &*node_preds[*it as usize]))
        .chain(std::iter::once((extension.node, extension.preds)))
        .enumerate();
    for (idx, (node, preds)) in all {
        let op = &task.ops[node.op as usize];
        let mut link = stn::Link {
            preds,
            partner: None,
            fixed: op.at,
        };
        if let Some(snap) = &op.snap {
            if snap.start {
                open_starts.insert(snap.running, idx);
            } else if let Some(start) = open_starts.remove(&snap.running) {
                let start_node = &nodes[path[start] as usize];
                link.partner = Some((start, start_node.lower, start_node.upper));
            }
        }
        links.push(link);
    }
    let times = stn::extend(&links, extension.known, epsilon)?;
    // Happenings every extension of the path has: a timed literal not yet
    // in the path happens at its time whatever the path says, after every
    // happening of the path it interferes with; and every running action
    // with an upper bound on its duration must still end. Such an end
    // appended now is the earliest it can come in any extension, and an
    // extension only adds constraints, so when that network is
    // inconsistent, so is every path through this state (a fixed-duration
    // kiln firing that nothing can end in time any more). A start that is
    // the last happening can always end right after it.
    let mut probes: Vec<(Vec<u32>, stn::Link<'static>)> = Vec::new();
    if let Some(til) = extension.next_til {
        let mut preds = Vec::new();
        order.predecessors(extension.path_ops, til.0, &mut preds);
        let fixed = task.ops[til.0 as usize].at;
        probes.push((
            preds,
            stn::Link {
                preds: &[],
                partner: None,
                fixed,
            },
        ));
    }
    for (&running, &start) in &open_starts {
        let Some(&start_node_idx) = path.get(start) else {
            continue;
        };
        let start_node = &nodes[start_node_idx as usize];
        if start_node.upper.is_infinite() {
            continue;
        }
        let mut preds = Vec::new();
        order.end_predecessors(extension.path_ops, running, start, &mut preds);
        let partner = Some((start, start_node.lower, start_node.upper));
        probes.push((
            preds,
            stn::Link {
                preds: &[],
                partner,
                fixed: None,
            },
        ));
    }
    for (preds, probe) in &probes {
        links.push(stn::Link { preds, ..*probe });
        let consistent = stn::extend(&links, &times, epsilon).is_some();
        links.pop();
        if !consistent {
            return None;
        }
    }
    Some(times)
}

/// The snap path of a sequential plan of the compressed task
/// (`compressed` and `steps`, the steps' operators): each step's start and
/// end in `task`, the snap actions of the same task, one right after the
/// other, as the compression means them. `None` when some step has no
/// applicable start or end there or an invariant fails (the plan then
/// keeps the compressed schedule).
pub(crate) fn happenings_of(
    task: &Task,
    compressed: &Task,
    steps: &[OpId],
) -> Option<Vec<Happening>> {
    if task.action_names != compressed.action_names || task.object_names != compressed.object_names
    {
        return None;
    }
    let snaps = Snaps::new(task);
    let mut by_step: FxHashMap<(u32, &[u32]), Vec<OpId>> = FxHashMap::default();
    let mut tils: Vec<(f64, OpId)> = Vec::new();
    for (idx, op) in task.ops.iter().enumerate() {
        if let Some(at) = op.at {
            tils.push((at, OpId(idx as u32)));
        } else {
            by_step
                .entry((op.action, op.args.as_slice()))
                .or_default()
                .push(OpId(idx as u32));
        }
    }
    let mut state = State::initial(task);
    let mut next = state.clone();
    let mut scratch = ApplyScratch::default();
    tils.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut res = Vec::with_capacity(2 * steps.len() + tils.len());
    // The timed literals' operator at `time`, applied where the sequential
    // plan has it; `false` when it is not applicable there.
    let til = |time: f64,
               state: &mut State,
               next: &mut State,
               scratch: &mut ApplyScratch,
               res: &mut Vec<Happening>| {
        let Some(&(_, op_id)) = tils.iter().find(|it| it.0 == time) else {
            return false;
        };
        let op = &task.ops[op_id.0 as usize];
        if !holds(task, &op.pre, &state.bits, &state.values)
            || !apply(task, op, state, next, scratch)
            || snaps.invariants_hold(task, next).is_none()
        {
            return false;
        }
        std::mem::swap(state, next);
        res.push(Happening {
            op: op_id,
            time,
            lower: 0.0,
            upper: 0.0,
        });
        true
    };
    for step in steps {
        let step = &compressed.ops[step.0 as usize];
        if let Some(time) = step.at {
            if !til(time, &mut state, &mut next, &mut scratch, &mut res) {
                return None;
            }
            continue;
        }
        let candidates = by_step.get(&(step.action, step.args.as_slice()))?;
        // A start (or an instantaneous action), then its end.
        let mut running = None;
        for phase in 0..2 {
            if phase == 1 && running.is_none() {
                break;
            }
            let found = candidates.iter().find_map(|&op_id| {
                let op = &task.ops[op_id.0 as usize];
                let fits = match (&op.snap, phase, running) {
                    (None, 0, _) => true,
                    (Some(snap), 0, _) => snap.start,
                    (Some(snap), 1, Some(fact)) => !snap.start && snap.running == fact,
                    _ => false,
                };
                if !fits || !holds(task, &op.pre, &state.bits, &state.values) {
                    return None;
                }
                if !apply(task, op, &state, &mut next, &mut scratch) {
                    return None;
                }
                snaps.invariants_hold(task, &next)?;
                let (lower, upper) = match &op.snap {
                    Some(snap) if snap.start => {
                        let bound = |expr: &Option<crate::task::Expr>, default: f64| {
                            expr.as_ref().map_or(default, |it| it.eval(&state.values))
                        };
                        let (lower, upper) =
                            (bound(&snap.lower, 0.0), bound(&snap.upper, f64::INFINITY));
                        if lower.is_nan() || upper.is_nan() || upper <= 0.0 || upper < lower {
                            return None;
                        }
                        (lower, upper)
                    }
                    _ => (0.0, 0.0),
                };
                Some((op_id, lower, upper))
            })?;
            let (op_id, lower, upper) = found;
            let op = &task.ops[op_id.0 as usize];
            running = op.snap.as_ref().filter(|it| it.start).map(|it| it.running);
            std::mem::swap(&mut state, &mut next);
            res.push(Happening {
                op: op_id,
                time: 0.0,
                lower,
                upper,
            });
        }
    }
    // VAL applies the literals after the last happening too, before it
    // checks the goal.
    for (time, done, _) in snaps.tils.clone() {
        if !state.has(done.0) && !til(time, &mut state, &mut next, &mut scratch, &mut res) {
            return None;
        }
    }
    is_goal(task, &state).then_some(res)
}

/// The earliest times of `happenings`, a valid path in its order, under
/// the orderings it needs (`deorder`).
pub(crate) fn earliest_times(
    task: &Task,
    happenings: &[Happening],
    epsilon: f64,
) -> Option<Vec<f64>> {
    deorder::reschedule(task, happenings, epsilon)
}

/// `happenings` (a found path) moved to their earliest times under the
/// orderings the path needs (`deorder`), when that shortens it; their
/// order stays the path's.
pub(crate) fn tighten(task: &Task, happenings: &mut [Happening], epsilon: f64) {
    let Some(times) = earliest_times(task, happenings, epsilon) else {
        return;
    };
    let last = |times: &mut dyn Iterator<Item = f64>| times.fold(0.0, f64::max);
    if last(&mut times.iter().copied()) < last(&mut happenings.iter().map(|it| it.time)) {
        for (happening, time) in happenings.iter_mut().zip(times) {
            happening.time = time;
        }
    }
}

/// The temporal plan of `happenings`: each start paired with its end (by
/// running fact) as one step at the start's time with the duration
/// between them, instantaneous actions at their times; listed by time.
pub(crate) fn to_plan(task: &Task, happenings: &[Happening]) -> Plan {
    let mut steps: Vec<PlanStep> = Vec::new();
    let mut open_starts: FxHashMap<FactId, (usize, f64, f64)> = FxHashMap::default();
    for happening in happenings {
        let op = &task.ops[happening.op.0 as usize];
        let step = PlanStep {
            action: task.action_names[op.action as usize].clone(),
            args: op
                .args
                .iter()
                .map(|&arg| task.object_names[arg as usize].clone())
                .collect(),
            time: Some(happening.time),
            duration: Some(0.0),
        };
        match &op.snap {
            // Timed literals are the problem's, not the plan's.
            None if op.at.is_some() => {}
            None => steps.push(step),
            Some(snap) if snap.start => {
                open_starts.insert(
                    snap.running,
                    (steps.len(), happening.lower, happening.upper),
                );
                steps.push(step);
            }
            Some(snap) => {
                if let Some((start, lower, upper)) = open_starts.remove(&snap.running) {
                    let start_time = steps[start].time.unwrap_or(0.0);
                    // A fixed duration is printed as written, not as a
                    // difference of sums that rounding moved.
                    steps[start].duration = Some((happening.time - start_time).clamp(lower, upper));
                }
            }
        }
    }
    steps.sort_by(|a, b| a.time.unwrap_or(0.0).total_cmp(&b.time.unwrap_or(0.0)));
    Plan { steps }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pddl_parse::{parse_domain, parse_problem, FileId};

    const FUSE: &str = include_str!("../../../../../corpus/fuse/domain.pddl");

    /// Two robots hold a doorknob each for exactly 1 while a door is open
    /// for 1.0025: both holds must start at least `epsilon` after the door
    /// opens and end `epsilon` before it closes. Held one after the other
    /// by `epsilon` (a total order of happenings), they need 1.003; left
    /// unordered, as nothing relates them, they start together. A long
    /// door (2.5) and one hand for both make them interfere.
    const WINDOW: &str = "(define (domain window)
      (:requirements :typing :durative-actions)
      (:types robot)
      (:predicates (closed) (short) (long) (open) (idle ?r - robot) (free ?r - robot)
                   (held ?r - robot) (hand))
      (:durative-action open-door :parameters ()
        :duration (= ?duration 1.0025)
        :condition (and (at start (closed)) (at start (short)))
        :effect (and (at start (not (closed))) (at start (open)) (at end (not (open)))))
      (:durative-action open-long-door :parameters ()
        :duration (= ?duration 2.5)
        :condition (and (at start (closed)) (at start (long)))
        :effect (and (at start (not (closed))) (at start (open)) (at end (not (open)))))
      (:durative-action hold :parameters (?r - robot)
        :duration (= ?duration 1)
        :condition (and (at start (free ?r)) (at start (idle ?r)) (over all (open)))
        :effect (and (at start (not (free ?r))) (at end (held ?r))))
      (:durative-action hold-by-hand :parameters (?r - robot)
        :duration (= ?duration 1)
        :condition (and (at start (free ?r)) (at start (hand)) (over all (open)))
        :effect (and (at start (not (free ?r))) (at start (not (hand)))
                     (at end (hand)) (at end (held ?r)))))";

    /// The snap search's plan for `problem` of `domain`, checked by the
    /// validator; panics when there is none or it is invalid.
    fn check_plans_of(domain: &str, problem: &str) -> Plan {
        let domain = parse_domain(domain, FileId(0)).tree;
        let problem = parse_problem(problem, FileId(1)).tree;
        let limits = Limits::none();
        let Ok((task, _)) = crate::ground::ground_as(&domain, &problem, &limits, true) else {
            panic!("grounding failed");
        };
        let mut statistics = Statistics::default();
        let TemporalResult::Plan(happenings) = search(&task, 0.001, 0.0, &limits, &mut statistics)
        else {
            panic!("no plan");
        };
        let plan = to_plan(&task, &happenings);
        let report = crate::validate::validate(&domain, &problem, &plan);
        assert!(report.is_valid(), "{report}\n{}", plan.to_ipc());
        plan
    }

    fn check_plans(problem: &str) -> Plan {
        check_plans_of(FUSE, problem)
    }

    /// The plan's steps of `action`: their start times.
    fn starts(plan: &Plan, action: &str) -> Vec<f64> {
        let steps = plan.steps.iter().filter(|it| it.action == action);
        steps.map(|it| it.time.unwrap_or(0.0)).collect()
    }

    #[test]
    fn unrelated_happenings_are_left_unordered() {
        let problem = "(define (problem p) (:domain window)
          (:objects r1 r2 - robot)
          (:init (closed) (short) (idle r1) (idle r2) (free r1) (free r2))
          (:goal (and (held r1) (held r2))))";
        let plan = check_plans_of(WINDOW, problem);
        let holds = starts(&plan, "hold");
        assert_eq!(holds.len(), 2, "{}", plan.to_ipc());
        assert!((holds[0] - holds[1]).abs() < 1e-9, "{}", plan.to_ipc());
    }

    #[test]
    fn interfering_happenings_stay_ordered() {
        // One hand for both holds, and a door open long enough for both
        // one after the other: the second starts after the first ends.
        let problem = "(define (problem p) (:domain window)
          (:objects r1 r2 - robot)
          (:init (closed) (long) (free r1) (free r2) (hand))
          (:goal (and (held r1) (held r2))))";
        let plan = check_plans_of(WINDOW, problem);
        let holds = starts(&plan, "hold-by-hand");
        assert_eq!(holds.len(), 2, "{}", plan.to_ipc());
        let apart = (holds[0] - holds[1]).abs();
        assert!(apart >= 1.0 + 0.001 - 1e-9, "{}", plan.to_ipc());
    }

    #[test]
    fn the_lazy_search_mends_a_fuse_while_the_match_burns() {
        let problem = include_str!("../../../../../corpus/fuse/p01.pddl");
        let plan = check_plans(problem);
        assert_eq!(plan.steps.len(), 2, "{}", plan.to_ipc());
    }

    #[test]
    fn the_lazy_search_plans_many_overlapping_pairs() {
        let problem = "(define (problem p) (:domain fuse)
          (:objects m1 m2 m3 - match f1 f2 f3 - fuse)
          (:init (unused m1) (unused m2) (unused m3) (handfree))
          (:goal (and (mended f1) (mended f2) (mended f3))))";
        let plan = check_plans(problem);
        assert_eq!(plan.steps.len(), 6, "{}", plan.to_ipc());
    }
}
