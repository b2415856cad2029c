//! The delete (and interval-free numeric) relaxation behind hmax, hadd and
//! hmrp: a Dijkstra-like cost propagation over condition nodes (facts, then
//! numeric conditions, then one goal node) and relaxed actions (one per
//! operator plus one per disjunct of each conditional effect, plus free
//! pseudo-actions: one per axiom, adding its derived fact, and one per goal
//! disjunct). Every array is allocated once; an
//! evaluation allocates nothing once the queue's buckets have grown.
//!
//! A state-dependent numeric effect (`(increase (value ?c) (rate ?c))`)
//! moves a condition by its net change evaluated in the state. Where that
//! net is not positive the action does not help now: it helps only once
//! the net has been made positive. So each such contribution gets a
//! condition node "net > 0" and a copy of its action that needs it; the
//! original counts `deficit / net` applications where the net is positive,
//! the copy `deficit / raised net` where it is not. (Taking one application
//! as enough whatever the net, as ENHSP does, leaves the actions that raise
//! the net out of every relaxed plan, and counts an action that moves a
//! condition the wrong way as one that achieves it.)
//!
//! Speed (the propagation dominates search time), with results bit for
//! bit those of the plain version kept in `heuristic/tests/reference.rs`:
//! * each relaxed action has an unsatisfied-precondition counter,
//!   decremented when a precondition settles (Fast Downward's additive
//!   heuristic), reset per evaluation by copying a template; with max-based
//!   propagation (`hmax`, `hmrp`) and monotone pops the precondition that
//!   settles last has the maximum cost, so only the counter is kept;
//! * what one step touches is packed: a node's cost, supporter and settled
//!   flag in one 16-byte record, an action's counter and sum in another,
//!   and what enabling reads in a 16-byte [`HotAction`];
//! * actions are renumbered so that those consuming the same node sit
//!   together in memory; every list keeps the original order, because the
//!   order in which equal-cost supporters are offered decides ties;
//! * the queue is a radix heap that pops `(cost, node)` in the same order
//!   as the binary heap it replaces (`queue`);
//! * the goal settles as soon as its only achiever is enabled, instead of
//!   after every cheaper node (for `hadd`, most of the task).

use super::queue::NodeQueue;
use super::HeuristicKind;
use crate::state::State;
use crate::task::{Effects, Expr, LinExpr, NumCond, NumCondId, OpId, Task};
use pddl_parse::ast::AssignOp;

pub(super) const NO_OP: u32 = u32::MAX;

/// How much one application of an action moves a numeric condition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Contribution {
    /// A fixed positive amount.
    Const(f64),
    /// A linear function of the state (index into `dynamic`), offered only
    /// where it is positive.
    Dynamic(u32),
    /// The same function (`expr`), on the copy of the action that also
    /// needs it to be positive (condition node `positivity`), offered only
    /// where it is not positive in the evaluated state (elsewhere `Dynamic`
    /// is the better offer). It counts `deficit / net` applications, with
    /// the net the relaxed plan's raise makes of it (`raised_net`), so a
    /// state that has raised the net is not charged more than one that has
    /// yet to, and a net that must change sign first is not a cheap way
    /// round the actions that move the condition the right way.
    Dormant { expr: u32, positivity: u32 },
    /// Not computable (assign, scale, non-linear): one application assumed
    /// to suffice.
    Unknown,
}

#[derive(Clone, Copy, Debug)]
pub(super) struct RelaxedAction {
    pub(super) op: u32,
    pub(super) cost: f64,
    pub(super) n_pre: u32,
    pub(super) pre: (u32, u32),
    pub(super) add: (u32, u32),
    pub(super) num: (u32, u32),
}

/// What enabling a relaxed action reads, in 16 bytes (the full
/// [`RelaxedAction`] is 40 and, with thousands of actions, does not stay
/// in cache): its cost and where its add and numeric effects start; they
/// end where the next action's start (the builder stores them in action
/// order, and a sentinel follows the last action).
#[derive(Clone, Copy, Debug)]
struct HotAction {
    cost: f64,
    add_start: u32,
    num_start: u32,
}

/// Per-evaluation state of a condition node.
#[derive(Clone, Copy, Debug)]
struct NodeScratch {
    /// Best cost found so far (final once `closed`).
    cost: f64,
    /// The relaxed action giving `cost` (`NO_OP`: true in the state).
    supporter: u32,
    /// Settled by the propagation (reused by the extraction as "not yet
    /// explained").
    closed: bool,
}

const UNREACHED: NodeScratch = NodeScratch {
    cost: f64::INFINITY,
    supporter: NO_OP,
    closed: false,
};

/// Per-evaluation state of a relaxed action.
#[derive(Clone, Copy, Debug)]
struct ActionScratch {
    /// Sum (`hadd`) or maximum (`hmax`, `hmrp`) of the settled
    /// preconditions' costs; the action's cost `h(pre)` once `unsat` is 0.
    acc: f64,
    /// Preconditions not settled yet.
    unsat: u32,
}

const _: () = assert!(std::mem::size_of::<RelaxedAction>() == 40);
const _: () = assert!(std::mem::size_of::<Contribution>() == 16);
const _: () = assert!(std::mem::size_of::<NodeScratch>() == 16);
const _: () = assert!(std::mem::size_of::<HotAction>() == 16);
const _: () = assert!(std::mem::size_of::<ActionScratch>() == 16);

/// Precomputed relaxed task plus per-evaluation scratch arrays.
pub struct Relaxation {
    kind: HeuristicKind,
    n_facts: usize,
    goal_node: u32,
    actions: Vec<RelaxedAction>,
    /// `actions` as enabling reads them, plus a sentinel.
    hot: Vec<HotAction>,
    pre_nodes: Vec<u32>,
    add_nodes: Vec<u32>,
    num_effects: Vec<(u32, Contribution)>,
    dynamic: Vec<LinExpr>,
    /// The numeric condition of each numeric node (`RelaxedTask::conds`).
    conds: Vec<NumCond>,
    /// CSR: node -> relaxed actions with it as a precondition.
    consumers: Vec<u32>,
    consumer_start: Vec<u32>,
    /// CSR: node -> relaxed actions achieving it.
    achievers: Vec<u32>,
    achiever_start: Vec<u32>,
    /// Per numeric condition: `min cost(a)/net(a)` over achievers (hmax).
    min_ratio: Vec<f64>,
    /// The only relaxed action achieving the goal, when there is one and
    /// pops are monotone (`NO_OP` otherwise): once it is enabled, the
    /// goal cost is known (see `settle_goal`).
    early_goal: u32,
    /// Relaxed actions without preconditions, enabled in every state.
    always_enabled: Vec<u32>,
    /// Max-based propagation (`hmax`, `hmrp`) with monotone pops: the
    /// precondition that settles last has the maximum cost, so only the
    /// counters are kept (`unsat`), a quarter of the memory traffic.
    max_by_last: bool,
    /// The initial values of `action_scratch` and `unsat`.
    action_template: Vec<ActionScratch>,
    unsat_template: Vec<u32>,
    // Scratch.
    nodes: Vec<NodeScratch>,
    deficit: Vec<f64>,
    repetitions: Vec<f64>,
    action_scratch: Vec<ActionScratch>,
    unsat: Vec<u32>,
    heap: NodeQueue,
    stack: Vec<u32>,
    in_plan: Vec<f64>,
    plan: Vec<u32>,
    op_mark: Vec<u32>,
    stamp: u32,
}

impl Relaxation {
    /// Builds the relaxed task for `kind` (not `Blind`).
    pub fn new(task: &Task, kind: HeuristicKind, unit_costs: bool) -> Relaxation {
        let relaxed = RelaxedTask::new(task, unit_costs);
        let n_num = relaxed.conds.len();
        let (consumers, consumer_start) = relaxed.consumers();
        let (achievers, achiever_start) = relaxed.achievers();
        let min_ratio = relaxed.min_ratio();
        let RelaxedTask {
            n_facts,
            n_nodes,
            goal_node,
            actions,
            pre_nodes,
            add_nodes,
            num_effects,
            dynamic,
            conds,
        } = relaxed;
        let Renumbered {
            actions: sorted_actions,
            pre_nodes: sorted_pre_nodes,
            add_nodes: sorted_add_nodes,
            num_effects: sorted_num_effects,
            new_idx,
        } = renumber(&actions, &pre_nodes, &add_nodes, &num_effects);
        let consumers: Vec<u32> = consumers.iter().map(|&it| new_idx[it as usize]).collect();
        let achievers: Vec<u32> = achievers.iter().map(|&it| new_idx[it as usize]).collect();
        let (actions, pre_nodes, add_nodes, num_effects) = (
            sorted_actions,
            sorted_pre_nodes,
            sorted_add_nodes,
            sorted_num_effects,
        );
        let n_actions = actions.len();
        // In the original order: enabling order decides ties.
        let always_enabled = (0..n_actions)
            .filter(|&old_idx| actions[new_idx[old_idx] as usize].n_pre == 0)
            .map(|old_idx| new_idx[old_idx])
            .collect();
        let action_template: Vec<ActionScratch> = actions
            .iter()
            .map(|action| ActionScratch {
                acc: 0.0,
                unsat: action.n_pre,
            })
            .collect();
        // Pushed costs are popped costs plus action costs (times positive
        // repetition counts), so they never decrease unless a cost does.
        let monotone = actions.iter().all(|action| action.cost >= 0.0);
        let mut hot: Vec<HotAction> = actions
            .iter()
            .map(|action| HotAction {
                cost: action.cost,
                add_start: action.add.0,
                num_start: action.num.0,
            })
            .collect();
        debug_assert!(actions
            .windows(2)
            .all(|pair| pair[0].add.1 == pair[1].add.0 && pair[0].num.1 == pair[1].num.0));
        hot.push(HotAction {
            cost: 0.0,
            add_start: add_nodes.len() as u32,
            num_start: num_effects.len() as u32,
        });
        // With decreasing pops a settled node can still change supporter,
        // so stopping early would change the relaxed plan.
        let goal_achievers = &achievers[achiever_start[goal_node as usize] as usize
            ..achiever_start[goal_node as usize + 1] as usize];
        let early_goal = match goal_achievers {
            [only] if monotone => *only,
            _ => NO_OP,
        };
        let unsat_template: Vec<u32> = actions.iter().map(|action| action.n_pre).collect();
        Relaxation {
            kind,
            n_facts,
            goal_node,
            actions,
            hot,
            pre_nodes,
            add_nodes,
            num_effects,
            dynamic,
            conds,
            consumers,
            consumer_start,
            achievers,
            achiever_start,
            min_ratio,
            always_enabled,
            max_by_last: monotone && kind != HeuristicKind::Hadd,
            early_goal,
            action_scratch: action_template.clone(),
            action_template,
            unsat: unsat_template.clone(),
            unsat_template,
            nodes: vec![UNREACHED; n_nodes],
            deficit: vec![0.0; n_num],
            repetitions: vec![1.0; n_nodes],
            heap: NodeQueue::new(monotone),
            stack: Vec::new(),
            in_plan: vec![0.0; n_actions],
            plan: Vec::new(),
            op_mark: vec![0; task.ops.len()],
            stamp: 0,
        }
    }

    /// See [`super::Heuristic::evaluate`].
    pub fn evaluate(&mut self, state: &State, helpful: Option<&mut Vec<OpId>>) -> Option<f64> {
        let (goal_cost, plan_cost) = self.evaluate_both(state, helpful, false)?;
        Some(if self.kind == HeuristicKind::Hmrp {
            plan_cost
        } else {
            goal_cost
        })
    }

    /// `(goal cost, relaxed plan cost)`: hadd and hmrp from one propagation
    /// (hmax and the plan cost under hmax supporters for `Hmax`). The plan
    /// is only extracted when needed (`Hmrp`, helpful actions or `both`);
    /// otherwise the second value repeats the first.
    pub fn evaluate_both(
        &mut self,
        state: &State,
        helpful: Option<&mut Vec<OpId>>,
        both: bool,
    ) -> Option<(f64, f64)> {
        let goal_cost = self.propagate(state);
        if !goal_cost.is_finite() {
            if let Some(helpful) = helpful {
                helpful.clear();
            }
            return None;
        }
        let wants_plan = both || self.kind == HeuristicKind::Hmrp || helpful.is_some();
        if !wants_plan {
            return Some((goal_cost, goal_cost));
        }
        let plan_cost = self.extract(helpful);
        Some((goal_cost, plan_cost))
    }

    fn propagate(&mut self, state: &State) -> f64 {
        // hadd sums precondition costs; hmax and hmrp take the maximum
        // (hmrp only needs supporters, and max settles the goal much
        // earlier, as ENHSP's `conjunctionsMax`). Numeric repetition costs
        // are additive for hadd and hmrp.
        let sum_pre = self.kind == HeuristicKind::Hadd;
        let additive = self.kind != HeuristicKind::Hmax;
        self.nodes.fill(UNREACHED);
        if self.max_by_last {
            self.unsat.copy_from_slice(&self.unsat_template);
        } else {
            self.action_scratch.copy_from_slice(&self.action_template);
        }
        self.heap.clear();
        // The conditions first, then the facts, each largest node first:
        // the queue takes nodes of equal cost fastest in that order.
        for (idx, cond) in self.conds.iter().enumerate().rev() {
            let (value, scale) = cond.expr.eval_scaled(&state.values);
            let node = self.n_facts + idx;
            if cond.holds_for(value, scale) {
                self.nodes[node].cost = 0.0;
                self.heap.push(0.0, node as u32);
            } else {
                self.deficit[idx] = -value;
            }
        }
        for (word_idx, &word) in state.bits.iter().enumerate().rev() {
            let mut rest = word;
            while rest != 0 {
                let bit = 63 - rest.leading_zeros();
                rest &= !(1 << bit);
                let fact = word_idx * 64 + bit as usize;
                if fact < self.n_facts {
                    self.nodes[fact].cost = 0.0;
                    self.heap.push(0.0, fact as u32);
                }
            }
        }
        for pos in 0..self.always_enabled.len() {
            let idx = self.always_enabled[pos] as usize;
            self.enable(idx, 0.0, state, additive);
        }
        while let Some((node_cost, node)) = self.heap.pop() {
            let node_idx = node as usize;
            let scratch = &mut self.nodes[node_idx];
            if scratch.closed || node_cost > scratch.cost {
                continue;
            }
            scratch.closed = true;
            if node == self.goal_node {
                return node_cost;
            }
            let (start, end) = (
                self.consumer_start[node_idx] as usize,
                self.consumer_start[node_idx + 1] as usize,
            );
            if self.max_by_last {
                for pos in start..end {
                    let action = self.consumers[pos] as usize;
                    let unsat = &mut self.unsat[action];
                    *unsat -= 1;
                    if *unsat == 0 {
                        if action as u32 == self.early_goal && node_cost > 0.0 {
                            return self.settle_goal(action, node_cost);
                        }
                        self.enable(action, node_cost, state, additive);
                    }
                }
                continue;
            }
            for pos in start..end {
                let action = self.consumers[pos] as usize;
                let scratch = &mut self.action_scratch[action];
                scratch.unsat -= 1;
                if sum_pre {
                    scratch.acc += node_cost;
                } else {
                    scratch.acc = scratch.acc.max(node_cost);
                }
                if scratch.unsat == 0 {
                    let h = scratch.acc;
                    if action as u32 == self.early_goal && node_cost > 0.0 {
                        return self.settle_goal(action, h);
                    }
                    self.enable(action, h, state, additive);
                }
            }
        }
        f64::INFINITY
    }

    /// Settles the goal through its only achiever, enabled with cost `h`:
    /// what popping the goal node would give, without first settling
    /// every node cheaper than the goal (for `hadd` most of the task).
    /// Only called once the popped cost is positive, so every node of
    /// cost 0 has settled and every action with `h(pre) = 0` is enabled,
    /// as the helpful actions need.
    fn settle_goal(&mut self, achiever: usize, h: f64) -> f64 {
        // The pseudo-action costs 0, as `enable` would add.
        let cost = h + self.hot[achiever].cost;
        let goal = &mut self.nodes[self.goal_node as usize];
        goal.cost = cost;
        goal.supporter = achiever as u32;
        goal.closed = true;
        cost
    }

    /// `h(pre(a))` once every precondition of relaxed action `idx` has
    /// settled (`acc` is set when enabled), infinity before.
    #[inline]
    fn action_h(&self, idx: usize) -> f64 {
        if self.max_by_last {
            if self.unsat[idx] != 0 {
                return f64::INFINITY;
            }
            let action = &self.actions[idx];
            return self.pre_nodes[action.pre.0 as usize..action.pre.1 as usize]
                .iter()
                .map(|&node| self.nodes[node as usize].cost)
                .fold(0.0, f64::max);
        }
        let scratch = self.action_scratch[idx];
        if scratch.unsat == 0 {
            scratch.acc
        } else {
            f64::INFINITY
        }
    }

    /// Relaxed action `idx` becomes applicable at cost `h`: offers its
    /// effects. Inlined into the propagation loop, with the numeric part
    /// (absent from most actions) kept out of line.
    #[inline(always)]
    fn enable(&mut self, idx: usize, h: f64, state: &State, additive: bool) {
        let action = self.hot[idx];
        let next_start = self.hot[idx + 1];
        let reached = h + action.cost;
        for pos in action.add_start..next_start.add_start {
            let node = self.add_nodes[pos as usize] as usize;
            let scratch = &mut self.nodes[node];
            if reached < scratch.cost {
                scratch.cost = reached;
                scratch.supporter = idx as u32;
                // `repetitions` stays 1 for facts and the goal.
                self.heap.push(reached, node as u32);
            }
        }
        if action.num_start != next_start.num_start {
            self.enable_numeric(idx, h, state, additive);
        }
    }

    #[inline(never)]
    fn enable_numeric(&mut self, idx: usize, h: f64, state: &State, additive: bool) {
        let action = self.hot[idx];
        let next_start = self.hot[idx + 1];
        for pos in action.num_start..next_start.num_start {
            let (node, contribution) = self.num_effects[pos as usize];
            let node = node as usize;
            if self.nodes[node].closed {
                continue;
            }
            let cond_idx = node - self.n_facts;
            let deficit = self.deficit[cond_idx];
            let (value, repetitions) = if additive {
                let net = match contribution {
                    Contribution::Const(net) => Some(net),
                    Contribution::Dynamic(expr) => {
                        let net = self.dynamic[expr as usize].eval(&state.values);
                        if net <= 0.0 {
                            continue;
                        }
                        Some(net)
                    }
                    Contribution::Dormant { expr, positivity } => {
                        let now = self.dynamic[expr as usize].eval(&state.values);
                        if now > 0.0 {
                            continue;
                        }
                        self.raised_net(now, positivity)
                    }
                    Contribution::Unknown => None,
                };
                match net {
                    // The condition reads a fluent with no value yet, which
                    // a relative update starts from 0 (VAL's reading): how
                    // far it is cannot be told, one application is counted
                    // (never a dead end the search would take as proof).
                    _ if deficit.is_nan() => (h + action.cost, 1.0),
                    Some(net) if deficit.is_finite() => {
                        let repetitions = (deficit / net).max(1e-9);
                        (h + repetitions * action.cost, repetitions)
                    }
                    Some(_) => continue,
                    None => (h + action.cost, 1.0),
                }
            } else {
                let ratio = self.min_ratio[cond_idx];
                if ratio > 0.0 && deficit.is_infinite() {
                    continue;
                }
                let extra = if ratio == 0.0 || deficit.is_nan() {
                    0.0
                } else {
                    deficit * ratio
                };
                (h + extra, 1.0)
            };
            let scratch = &mut self.nodes[node];
            if value < scratch.cost {
                scratch.cost = value;
                scratch.supporter = idx as u32;
                self.repetitions[node] = repetitions;
                self.heap.push(value, node as u32);
            }
        }
    }

    /// A net change worth `now` (not positive) in the evaluated state,
    /// after its positivity node's supporter has raised it by the fewest
    /// whole steps that make it positive; `None` (one application counted)
    /// when that supporter's step is not a constant.
    fn raised_net(&self, now: f64, positivity: u32) -> Option<f64> {
        let node = positivity as usize;
        let supporter = self.nodes[node].supporter as usize;
        if supporter == NO_OP as usize {
            return None;
        }
        let (start, end) = (
            self.hot[supporter].num_start as usize,
            self.hot[supporter + 1].num_start as usize,
        );
        let step = self.num_effects[start..end]
            .iter()
            .find_map(|&(target, contribution)| match contribution {
                Contribution::Const(step) if target == positivity => Some(step),
                _ => None,
            })?;
        // The fewest whole steps that make the net positive: `now` is not.
        let steps = (-now / step).floor() + 1.0;
        Some(now + steps * step)
    }

    /// Extracts the relaxed plan from the goal's supporters; returns its
    /// cost with repetitions and fills `helpful`.
    fn extract(&mut self, mut helpful: Option<&mut Vec<OpId>>) -> f64 {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.op_mark.fill(0);
            self.stamp = 1;
        }
        if let Some(helpful) = helpful.as_deref_mut() {
            helpful.clear();
        }
        for &idx in &self.plan {
            self.in_plan[idx as usize] = 0.0;
        }
        self.plan.clear();
        self.stack.clear();
        self.stack.push(self.goal_node);
        // `closed` is reused as the "already explained" marker: every node
        // the plan reaches was settled by the propagation.
        let mut res = 0.0;
        while let Some(node) = self.stack.pop() {
            let node_idx = node as usize;
            if !self.nodes[node_idx].closed {
                continue;
            }
            self.nodes[node_idx].closed = false;
            let action_idx = self.nodes[node_idx].supporter;
            if action_idx == NO_OP {
                // True in the evaluated state.
                continue;
            }
            if let Some(helpful) = helpful.as_deref_mut() {
                let (start, end) = (
                    self.achiever_start[node_idx] as usize,
                    self.achiever_start[node_idx + 1] as usize,
                );
                for pos in start..end {
                    let achiever = self.achievers[pos] as usize;
                    let op = self.actions[achiever].op;
                    if self.action_h(achiever) == 0.0
                        && op != NO_OP
                        && self.op_mark[op as usize] != self.stamp
                    {
                        self.op_mark[op as usize] = self.stamp;
                        helpful.push(OpId(op));
                    }
                }
            }
            let action = self.actions[action_idx as usize];
            let repetitions = self.repetitions[node_idx].ceil().max(1.0);
            let previous = self.in_plan[action_idx as usize];
            if previous == 0.0 {
                self.plan.push(action_idx);
                for pos in action.pre.0..action.pre.1 {
                    self.stack.push(self.pre_nodes[pos as usize]);
                }
            }
            if repetitions > previous {
                res += (repetitions - previous) * action.cost;
                self.in_plan[action_idx as usize] = repetitions;
            }
        }
        res
    }
}

/// The relaxed task both propagations (this one and the plain reference in
/// `tests/reference.rs`) run over: relaxed actions (one per operator, one
/// per disjunct of each conditional effect, the free pseudo-actions) over
/// condition nodes (facts, numeric conditions, the goal, one per goal
/// clause), in build order.
pub(super) struct RelaxedTask {
    pub(super) n_facts: usize,
    pub(super) n_nodes: usize,
    pub(super) goal_node: u32,
    pub(super) actions: Vec<RelaxedAction>,
    pub(super) pre_nodes: Vec<u32>,
    pub(super) add_nodes: Vec<u32>,
    pub(super) num_effects: Vec<(u32, Contribution)>,
    pub(super) dynamic: Vec<LinExpr>,
    /// The condition of each numeric node: the task's, then "net > 0" for
    /// each distinct state-dependent net change of an action on one of
    /// them.
    pub(super) conds: Vec<NumCond>,
}

impl RelaxedTask {
    pub(super) fn new(task: &Task, unit_costs: bool) -> RelaxedTask {
        let n_facts = task.n_facts();
        let positivity = positivity_conditions(task);
        let mut conds = task.num_conds.clone();
        conds.extend(positivity.iter().map(|net| NumCond {
            expr: Expr::Linear(net.clone()),
            strict: true,
        }));
        let n_num = conds.len();
        let goal_node = (n_facts + n_num) as u32;
        // One node per goal clause after the goal node: reached through any
        // of its disjuncts, all of them needed by the goal.
        let n_nodes = n_facts + n_num + 1 + task.goal_clauses.len();
        let clause_node = |clause: usize| goal_node + 1 + clause as u32;
        let readers = readers(&conds, task.n_fluents());
        let mut builder = Builder {
            task,
            n_facts: n_facts as u32,
            conds: &conds,
            positivity: &positivity,
            readers: &readers,
            actions: Vec::new(),
            pre_nodes: Vec::new(),
            add_nodes: Vec::new(),
            num_effects: Vec::new(),
            dynamic: Vec::new(),
        };
        for (op_idx, op) in task.ops.iter().enumerate() {
            let cost = if unit_costs { 1.0 } else { op.cost };
            builder.push(op_idx as u32, cost, &[&op.pre], &op.effects);
            for cond in &op.cond_effects {
                for disjunct in &cond.condition {
                    builder.push(op_idx as u32, cost, &[&op.pre, disjunct], &cond.effects);
                }
            }
        }
        // A rule is a free action adding its derived fact; its negated
        // conditions are relaxed away like every other negative one.
        for rule in task.axioms.rules() {
            builder.pseudo_action(&rule.body, &[], rule.head.0);
        }
        // `sometime φ` is seen once φ is reached; the other monitors only
        // forbid, which the relaxation ignores.
        for monitor in &task.monitors {
            if let crate::monitor::Monitor::Sometime { phi, seen } = *monitor {
                let reached = crate::task::Conjunction {
                    pos: vec![phi],
                    ..Default::default()
                };
                builder.pseudo_action(&reached, &[], seen.0);
            }
        }
        for (clause, disjuncts) in task.goal_clauses.iter().enumerate() {
            for conj in disjuncts {
                builder.pseudo_action(conj, &[], clause_node(clause));
            }
        }
        let clause_nodes: Vec<u32> = (0..task.goal_clauses.len()).map(clause_node).collect();
        for conj in &task.goal {
            builder.pseudo_action(conj, &clause_nodes, goal_node);
        }
        RelaxedTask {
            n_facts,
            n_nodes,
            goal_node,
            actions: builder.actions,
            pre_nodes: builder.pre_nodes,
            add_nodes: builder.add_nodes,
            num_effects: builder.num_effects,
            dynamic: builder.dynamic,
            conds,
        }
    }

    /// CSR: node -> the actions with it as a precondition, in build order.
    pub(super) fn consumers(&self) -> (Vec<u32>, Vec<u32>) {
        csr(
            self.n_nodes,
            self.actions.iter().enumerate().flat_map(|(idx, action)| {
                self.pre_nodes[action.pre.0 as usize..action.pre.1 as usize]
                    .iter()
                    .map(move |&node| (node, idx as u32))
            }),
        )
    }

    /// CSR: node -> the actions achieving it, in build order.
    pub(super) fn achievers(&self) -> (Vec<u32>, Vec<u32>) {
        csr(
            self.n_nodes,
            self.actions.iter().enumerate().flat_map(|(idx, action)| {
                let adds = self.add_nodes[action.add.0 as usize..action.add.1 as usize]
                    .iter()
                    .copied();
                let nums = self.num_effects[action.num.0 as usize..action.num.1 as usize]
                    .iter()
                    .map(|it| it.0);
                adds.chain(nums).map(move |node| (node, idx as u32))
            }),
        )
    }

    /// Per numeric condition: `min cost(a) / net(a)` over its achievers,
    /// 0 where some achiever's contribution is not a constant (hmax).
    pub(super) fn min_ratio(&self) -> Vec<f64> {
        let n_num = self.goal_node as usize - self.n_facts;
        let mut min_ratio = vec![f64::INFINITY; n_num];
        for action in &self.actions {
            let effects = &self.num_effects[action.num.0 as usize..action.num.1 as usize];
            for &(node, contribution) in effects {
                let slot = &mut min_ratio[node as usize - self.n_facts];
                let ratio = match contribution {
                    Contribution::Const(net) => action.cost / net,
                    _ => 0.0,
                };
                *slot = slot.min(ratio);
            }
        }
        min_ratio
    }
}

/// Which numeric conditions read each fluent.
fn readers(conds: &[NumCond], n_fluents: usize) -> Vec<Vec<u32>> {
    let mut readers: Vec<Vec<u32>> = vec![Vec::new(); n_fluents];
    let mut buffer = Vec::new();
    for (idx, cond) in conds.iter().enumerate() {
        buffer.clear();
        cond.expr.fluents(&mut buffer);
        buffer.sort_unstable();
        buffer.dedup();
        for fluent in &buffer {
            readers[fluent.0 as usize].push(idx as u32);
        }
    }
    readers
}

/// The net change of a linear `condition` under `effects`, `None` when it
/// is not linear in the state (an assign, a scale, a non-linear
/// right-hand side).
pub(super) fn net_change(condition: &LinExpr, effects: &Effects) -> Option<LinExpr> {
    let mut net = LinExpr::default();
    for effect in &effects.num {
        let Ok(pos) = condition
            .terms
            .binary_search_by_key(&effect.target, |it| it.0)
        else {
            continue;
        };
        let weight = condition.terms[pos].1;
        let sign = match effect.op {
            AssignOp::Increase => 1.0,
            AssignOp::Decrease => -1.0,
            _ => return None,
        };
        net = crate::ground::add_linear(&net, effect.rhs.as_linear()?, sign * weight);
    }
    Some(net)
}

/// The distinct state-dependent net changes of the actions (conditional
/// effects included) on the task's conditions, in first-seen order.
fn positivity_conditions(task: &Task) -> Vec<LinExpr> {
    let readers = readers(&task.num_conds, task.n_fluents());
    let mut found: Vec<LinExpr> = Vec::new();
    let effect_sets = task.ops.iter().flat_map(|op| {
        std::iter::once(&op.effects).chain(op.cond_effects.iter().map(|it| &it.effects))
    });
    for effects in effect_sets {
        for effect in &effects.num {
            for &cond_idx in &readers[effect.target.0 as usize] {
                let Some(lin) = task.num_conds[cond_idx as usize].expr.as_linear() else {
                    continue;
                };
                match net_change(lin, effects) {
                    Some(net) if !net.is_constant() && !found.contains(&net) => found.push(net),
                    _ => {}
                }
            }
        }
    }
    found
}

struct Builder<'a> {
    task: &'a Task,
    n_facts: u32,
    /// `RelaxedTask::conds`.
    conds: &'a [NumCond],
    /// The nets whose positivity conditions follow the task's in `conds`.
    positivity: &'a [LinExpr],
    readers: &'a [Vec<u32>],
    actions: Vec<RelaxedAction>,
    pre_nodes: Vec<u32>,
    add_nodes: Vec<u32>,
    num_effects: Vec<(u32, Contribution)>,
    dynamic: Vec<LinExpr>,
}

impl Builder<'_> {
    /// A free relaxed action that adds `node` once `conj` and the `extra`
    /// nodes (ids above every fact and condition) hold.
    fn pseudo_action(&mut self, conj: &crate::task::Conjunction, extra: &[u32], node: u32) {
        let start = self.pre_nodes.len() as u32;
        self.pre_conj(conj);
        self.pre_nodes.extend_from_slice(extra);
        let end = self.pre_nodes.len() as u32;
        let add = self.add_nodes.len() as u32;
        self.add_nodes.push(node);
        let num = self.num_effects.len() as u32;
        self.actions.push(RelaxedAction {
            op: NO_OP,
            cost: 0.0,
            n_pre: end - start,
            pre: (start, end),
            add: (add, add + 1),
            num: (num, num),
        });
    }

    fn pre_conj(&mut self, conj: &crate::task::Conjunction) {
        let start = self.pre_nodes.len();
        self.pre_nodes.extend(conj.pos.iter().map(|it| it.0));
        self.pre_nodes
            .extend(conj.num.iter().map(|it: &NumCondId| self.n_facts + it.0));
        let slice = &mut self.pre_nodes[start..];
        slice.sort_unstable();
        let mut unique = start;
        for idx in start..self.pre_nodes.len() {
            if idx == start || self.pre_nodes[idx] != self.pre_nodes[unique - 1] {
                self.pre_nodes[unique] = self.pre_nodes[idx];
                unique += 1;
            }
        }
        self.pre_nodes.truncate(unique);
    }

    fn push(&mut self, op: u32, cost: f64, pres: &[&crate::task::Conjunction], effects: &Effects) {
        let pre_start = self.pre_nodes.len() as u32;
        let mut merged = crate::task::Conjunction::default();
        for conj in pres {
            merged.pos.extend_from_slice(&conj.pos);
            merged.num.extend_from_slice(&conj.num);
        }
        self.pre_conj(&merged);
        let pre_end = self.pre_nodes.len() as u32;
        let add_start = self.add_nodes.len() as u32;
        self.add_nodes.extend(effects.add.iter().map(|it| it.0));
        let add_end = self.add_nodes.len() as u32;
        let num_start = self.num_effects.len() as u32;
        let mut candidates: Vec<u32> = effects
            .num
            .iter()
            .flat_map(|it| self.readers[it.target.0 as usize].iter().copied())
            .collect();
        candidates.sort_unstable();
        candidates.dedup();
        let mut dormant = Vec::new();
        for cond_idx in candidates {
            if let Some(mut contribution) = self.contribution(cond_idx, effects) {
                let node = self.n_facts + cond_idx;
                if let Contribution::Dynamic(expr) = contribution {
                    match self.positivity_cond(expr) {
                        Some(positive) => dormant.push((node, expr, positive)),
                        // No copy can be built without the node (a net
                        // that equals no interned one, say with a NaN
                        // weight): one application, so the relaxation
                        // never calls a reachable condition unreachable.
                        None => contribution = Contribution::Unknown,
                    }
                }
                self.num_effects.push((node, contribution));
            }
        }
        let num_end = self.num_effects.len() as u32;
        self.actions.push(RelaxedAction {
            op,
            cost,
            n_pre: pre_end - pre_start,
            pre: (pre_start, pre_end),
            add: (add_start, add_end),
            num: (num_start, num_end),
        });
        // The copies that need their net change to be positive first.
        for (node, expr, positive) in dormant {
            let mut needs = merged.clone();
            needs.num.push(NumCondId(positive));
            let pre_start = self.pre_nodes.len() as u32;
            self.pre_conj(&needs);
            let pre_end = self.pre_nodes.len() as u32;
            let add = self.add_nodes.len() as u32;
            let num = self.num_effects.len() as u32;
            let positivity = self.n_facts + positive;
            self.num_effects
                .push((node, Contribution::Dormant { expr, positivity }));
            self.actions.push(RelaxedAction {
                op,
                cost,
                n_pre: pre_end - pre_start,
                pre: (pre_start, pre_end),
                add: (add, add),
                num: (num, num + 1),
            });
        }
    }

    /// The condition (index into `conds`) that the net change `dynamic[expr]`
    /// is positive.
    fn positivity_cond(&self, expr: u32) -> Option<u32> {
        let net = &self.dynamic[expr as usize];
        let position = self.positivity.iter().position(|it| it == net)?;
        Some((self.task.num_conds.len() + position) as u32)
    }

    /// The net effect of `effects` on condition `cond_idx`, `None` when it
    /// does not help. A state-dependent net on a positivity condition
    /// counts as unknown: positivity conditions do not nest.
    fn contribution(&mut self, cond_idx: u32, effects: &Effects) -> Option<Contribution> {
        let Some(lin) = self.conds[cond_idx as usize].expr.as_linear() else {
            return Some(Contribution::Unknown);
        };
        let Some(net) = net_change(lin, effects) else {
            return Some(Contribution::Unknown);
        };
        if net.is_constant() {
            (net.constant > 0.0).then_some(Contribution::Const(net.constant))
        } else if cond_idx as usize >= self.task.num_conds.len() {
            Some(Contribution::Unknown)
        } else {
            self.dynamic.push(net);
            Some(Contribution::Dynamic(self.dynamic.len() as u32 - 1))
        }
    }
}

/// The relaxed actions in a cache-friendly order, and where each original
/// index went.
struct Renumbered {
    actions: Vec<RelaxedAction>,
    pre_nodes: Vec<u32>,
    add_nodes: Vec<u32>,
    num_effects: Vec<(u32, Contribution)>,
    new_idx: Vec<u32>,
}

/// Sorts the relaxed actions by their (sorted) precondition lists, so the
/// actions consuming one node tend to sit next to each other in every
/// per-action array and a settled node touches a few cache lines instead
/// of one per consumer. Only memory positions change: every list the
/// propagation walks keeps the original order (ties between equal costs
/// are decided by that order, so the result is unchanged).
fn renumber(
    actions: &[RelaxedAction],
    pre_nodes: &[u32],
    add_nodes: &[u32],
    num_effects: &[(u32, Contribution)],
) -> Renumbered {
    let pres = |action: &RelaxedAction| &pre_nodes[action.pre.0 as usize..action.pre.1 as usize];
    let mut order: Vec<u32> = (0..actions.len() as u32).collect();
    order.sort_by(|&a, &b| {
        pres(&actions[a as usize])
            .cmp(pres(&actions[b as usize]))
            .then(a.cmp(&b))
    });
    let mut res = Renumbered {
        actions: Vec::with_capacity(actions.len()),
        pre_nodes: Vec::with_capacity(pre_nodes.len()),
        add_nodes: Vec::with_capacity(add_nodes.len()),
        num_effects: Vec::with_capacity(num_effects.len()),
        new_idx: vec![0; actions.len()],
    };
    for (new, &old) in order.iter().enumerate() {
        res.new_idx[old as usize] = new as u32;
        let action = &actions[old as usize];
        let range =
            |vec_len: usize, start: u32, end: u32| (vec_len as u32, vec_len as u32 + end - start);
        let pre = range(res.pre_nodes.len(), action.pre.0, action.pre.1);
        res.pre_nodes.extend_from_slice(pres(action));
        let add = range(res.add_nodes.len(), action.add.0, action.add.1);
        res.add_nodes
            .extend_from_slice(&add_nodes[action.add.0 as usize..action.add.1 as usize]);
        let num = range(res.num_effects.len(), action.num.0, action.num.1);
        res.num_effects
            .extend_from_slice(&num_effects[action.num.0 as usize..action.num.1 as usize]);
        res.actions.push(RelaxedAction {
            pre,
            add,
            num,
            ..*action
        });
    }
    res
}

fn csr(n_nodes: usize, pairs: impl Iterator<Item = (u32, u32)> + Clone) -> (Vec<u32>, Vec<u32>) {
    let mut start = vec![0u32; n_nodes + 1];
    for (node, _) in pairs.clone() {
        start[node as usize + 1] += 1;
    }
    for idx in 0..n_nodes {
        start[idx + 1] += start[idx];
    }
    let mut fill = start.clone();
    let mut items = vec![0u32; start[n_nodes] as usize];
    for (node, item) in pairs {
        items[fill[node as usize] as usize] = item;
        fill[node as usize] += 1;
    }
    (items, start)
}
