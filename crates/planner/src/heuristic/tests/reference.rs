//! The relaxed propagation as it was before the speed work (binary heap,
//! one array per scratch field, every array filled per evaluation), kept
//! as the reference the optimised `crate::heuristic::Relaxation` must agree
//! with bit for bit (`equality.rs`). Both run over the same
//! [`RelaxedTask`]: what this checks is the propagation and the
//! extraction, the renumbering, the radix queue and the counters.

use crate::heuristic::relax::{Contribution, RelaxedAction, RelaxedTask, NO_OP};
use crate::heuristic::HeuristicKind;
use crate::state::State;
use crate::task::{LinExpr, NumCond, OpId, Task};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Precomputed relaxed task plus per-evaluation scratch arrays.
pub struct ReferenceRelaxation {
    kind: HeuristicKind,
    n_facts: usize,
    goal_node: u32,
    actions: Vec<RelaxedAction>,
    pre_nodes: Vec<u32>,
    add_nodes: Vec<u32>,
    num_effects: Vec<(u32, Contribution)>,
    dynamic: Vec<LinExpr>,
    conds: Vec<NumCond>,
    /// CSR: node -> relaxed actions with it as a precondition.
    consumers: Vec<u32>,
    consumer_start: Vec<u32>,
    /// CSR: node -> relaxed actions achieving it.
    achievers: Vec<u32>,
    achiever_start: Vec<u32>,
    /// Per numeric condition: `min cost(a)/net(a)` over achievers (hmax).
    min_ratio: Vec<f64>,
    // Scratch.
    cost: Vec<f64>,
    closed: Vec<bool>,
    deficit: Vec<f64>,
    supporter: Vec<u32>,
    repetitions: Vec<f64>,
    unsat: Vec<u32>,
    acc: Vec<f64>,
    action_h: Vec<f64>,
    heap: BinaryHeap<Reverse<(u64, u32)>>,
    stack: Vec<u32>,
    in_plan: Vec<f64>,
    plan: Vec<u32>,
    op_mark: Vec<u32>,
    stamp: u32,
}

impl ReferenceRelaxation {
    /// Builds the relaxed task for `kind` (not `Blind`).
    pub fn new(task: &Task, kind: HeuristicKind, unit_costs: bool) -> ReferenceRelaxation {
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
        let n_actions = actions.len();
        ReferenceRelaxation {
            kind,
            n_facts,
            goal_node,
            actions,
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
            cost: vec![f64::INFINITY; n_nodes],
            closed: vec![false; n_nodes],
            deficit: vec![0.0; n_num],
            supporter: vec![NO_OP; n_nodes],
            repetitions: vec![1.0; n_nodes],
            unsat: vec![0; n_actions],
            acc: vec![0.0; n_actions],
            action_h: vec![f64::INFINITY; n_actions],
            heap: BinaryHeap::new(),
            stack: Vec::new(),
            in_plan: vec![0.0; n_actions],
            plan: Vec::new(),
            op_mark: vec![0; task.ops.len()],
            stamp: 0,
        }
    }

    /// As `crate::heuristic::Heuristic::evaluate`.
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
        self.cost.fill(f64::INFINITY);
        self.closed.fill(false);
        self.supporter.fill(NO_OP);
        self.action_h.fill(f64::INFINITY);
        self.heap.clear();
        for (idx, action) in self.actions.iter().enumerate() {
            self.unsat[idx] = action.n_pre;
            self.acc[idx] = 0.0;
        }
        for fact in 0..self.n_facts {
            if state.has(fact as u32) {
                self.cost[fact] = 0.0;
                self.heap.push(Reverse((0, fact as u32)));
            }
        }
        for (idx, cond) in self.conds.iter().enumerate() {
            let (value, scale) = cond.expr.eval_scaled(&state.values);
            let node = self.n_facts + idx;
            if cond.holds_for(value, scale) {
                self.cost[node] = 0.0;
                self.heap.push(Reverse((0, node as u32)));
            } else {
                self.deficit[idx] = -value;
            }
        }
        for idx in 0..self.actions.len() {
            if self.actions[idx].n_pre == 0 {
                self.enable(idx, 0.0, state, additive);
            }
        }
        while let Some(Reverse((bits, node))) = self.heap.pop() {
            let node_cost = f64::from_bits(bits);
            let node_idx = node as usize;
            if self.closed[node_idx] || node_cost > self.cost[node_idx] {
                continue;
            }
            self.closed[node_idx] = true;
            if node == self.goal_node {
                return node_cost;
            }
            let (start, end) = (
                self.consumer_start[node_idx] as usize,
                self.consumer_start[node_idx + 1] as usize,
            );
            for pos in start..end {
                let action = self.consumers[pos] as usize;
                self.unsat[action] -= 1;
                if sum_pre {
                    self.acc[action] += node_cost;
                } else {
                    self.acc[action] = self.acc[action].max(node_cost);
                }
                if self.unsat[action] == 0 {
                    let h = self.acc[action];
                    self.enable(action, h, state, additive);
                }
            }
        }
        f64::INFINITY
    }

    fn enable(&mut self, idx: usize, h: f64, state: &State, additive: bool) {
        self.action_h[idx] = h;
        let action = self.actions[idx];
        let reached = h + action.cost;
        for pos in action.add.0..action.add.1 {
            let node = self.add_nodes[pos as usize] as usize;
            if reached < self.cost[node] {
                self.cost[node] = reached;
                self.supporter[node] = idx as u32;
                self.repetitions[node] = 1.0;
                self.heap.push(Reverse((reached.to_bits(), node as u32)));
            }
        }
        for pos in action.num.0..action.num.1 {
            let (node, contribution) = self.num_effects[pos as usize];
            let node = node as usize;
            if self.closed[node] {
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
            if value < self.cost[node] {
                self.cost[node] = value;
                self.supporter[node] = idx as u32;
                self.repetitions[node] = repetitions;
                self.heap.push(Reverse((value.to_bits(), node as u32)));
            }
        }
    }

    /// As `Relaxation::raised_net`.
    fn raised_net(&self, now: f64, positivity: u32) -> Option<f64> {
        let node = positivity as usize;
        let supporter = self.supporter[node];
        if supporter == NO_OP {
            return None;
        }
        let action = self.actions[supporter as usize];
        let step = self.num_effects[action.num.0 as usize..action.num.1 as usize]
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
            if !self.closed[node_idx] {
                continue;
            }
            self.closed[node_idx] = false;
            let action_idx = self.supporter[node_idx];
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
                    if self.action_h[achiever] == 0.0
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
