//! Instantiation of lifted actions, goal and metric into raw ground
//! operators (facts and fluents numbered in order of first use; reachability
//! and renumbering come later).

use super::lifted::{LAction, LCond, LConstraint, LEffect, LExpr, LTerm, LiftedTask};
use super::{GroundError, Halt};
use crate::fxhash::FxHashMap;
use crate::monitor::Monitor;
use crate::search::Limits;
use crate::task::{Effects, Expr, ExprTree, FactId, FluentId, LinExpr, NumCond, NumEffect};
use pddl_parse::ast::{ArithOp, AssignOp, CompOp, ModalOp};
use std::rc::Rc;

/// A condition whose disjunctive normal form is larger than this is not
/// split into one operator per disjunct: its disjunctions become auxiliary
/// derived facts instead (see [`Grounder::auxiliary`]).
pub(crate) const DNF_LIMIT: usize = 10_000;

/// Disjuncts of one auxiliary fact's alternative multiplied out before
/// nested disjunctions get auxiliary facts of their own.
const AUX_DNF_LIMIT: usize = 16;

/// `facts[id][0]` of an auxiliary fact (`[AUX, n]`): no predicate has
/// this id.
pub(crate) const AUX: u32 = u32::MAX;

/// `facts[id][0]` of a constraint's monitor fact (`[MONITOR, n]`).
pub(crate) const MONITOR: u32 = u32::MAX - 1;

/// `facts[id][0]` of a snap action's running fact (`[RUNNING, n]`, one
/// per ground durative action).
pub(crate) const RUNNING: u32 = u32::MAX - 2;

/// `facts[id][0]` of the fact saying that the `n`-th time of timed
/// literals has passed (`[TIL, n]`).
pub(crate) const TIL: u32 = u32::MAX - 3;

/// A snap action over raw ids (see `task::Snap`).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct RawSnap {
    pub start: bool,
    pub running: u32,
    pub lower: Option<Expr>,
    pub upper: Option<Expr>,
    pub invariant: Vec<RawConj>,
}

/// A conjunction over raw ids.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct RawConj {
    pub pos: Vec<u32>,
    pub neg: Vec<u32>,
    pub num: Vec<NumCond>,
}

/// A conditional effect over raw ids.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct RawCondEffect {
    pub condition: Vec<RawConj>,
    pub effects: Effects,
}

/// A ground operator over raw ids.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct RawOp {
    pub action: u32,
    pub args: Vec<u32>,
    pub pre: RawConj,
    pub effects: Effects,
    pub cond: Vec<RawCondEffect>,
    /// A durative action's duration, read in the state it starts in.
    pub duration: Option<Expr>,
    /// Facts a durative action changes at its start and back at its end
    /// (a resource it holds): no net effect, but no other action may
    /// use them meanwhile.
    pub(crate) touched: Vec<u32>,
    /// A snap action's part (`None` for every other operator).
    pub(crate) snap: Option<Box<RawSnap>>,
    /// The time of the timed initial literals this operator applies.
    pub(crate) at: Option<f64>,
}

/// Everything instantiated.
pub(crate) struct RawTask {
    /// `[pred, args...]` of each raw fact.
    pub facts: Vec<Vec<u32>>,
    /// `[func, args...]` of each raw fluent.
    pub fluents: Vec<Vec<u32>>,
    pub(crate) fluent_init: Vec<f64>,
    pub(crate) init_facts: Vec<u32>,
    pub ops: Vec<RawOp>,
    /// The rules of derived facts, as operators adding their head: for a
    /// derived predicate `action` indexes `LiftedTask::axioms`; for an
    /// auxiliary fact it is [`AUX`].
    pub axioms: Vec<RawOp>,
    pub goal: Vec<RawConj>,
    /// Trajectory constraints over raw fact ids; their condition facts are
    /// auxiliary facts with rules in `axioms`.
    pub monitors: Vec<Monitor>,
    /// Further goal conditions, each a disjunction (see `Task::goal_clauses`).
    pub goal_clauses: Vec<Vec<RawConj>>,
    pub metric: Option<Expr>,
}

#[derive(Clone, Debug, PartialEq)]
enum GCond {
    True,
    False,
    Lit(u32, bool),
    Num(NumCond),
    And(Vec<GCond>),
    Or(Vec<GCond>),
}

#[derive(Clone, Debug, PartialEq)]
enum GLit {
    Fact(u32, bool),
    Num(NumCond),
}

struct Grounder<'a> {
    lifted: &'a LiftedTask,
    fact_index: FxHashMap<Vec<u32>, u32>,
    facts: Vec<Vec<u32>>,
    fluent_index: FxHashMap<Vec<u32>, u32>,
    /// Initial tuples of each static predicate, flattened (stride = arity).
    /// Shared, because a join step iterates them while deeper steps (the
    /// same predicate used twice in one precondition) iterate them again.
    static_tuples: Rc<Vec<Vec<u32>>>,
    /// Per parameter of the current action: whether each object fits its type.
    member: Vec<Vec<bool>>,
    fluents: Vec<Vec<u32>>,
    binding: Vec<u32>,
    key: Vec<u32>,
    limits: &'a Limits,
    /// Bindings tried since the limits were last polled.
    since_poll: u32,
    /// Operators emitted so far (for the memory estimate).
    n_emitted: usize,
    /// Bytes the operator list would add by growing once more, when it is
    /// close to full (0 otherwise): see [`Grounder::poll`].
    ops_growth: usize,
    /// Auxiliary facts by the disjunction they stand for (its `Debug`
    /// text: `GCond` holds floats and is not `Hash`).
    aux_index: FxHashMap<String, u32>,
    /// Rules of the auxiliary facts.
    aux_rules: Vec<RawOp>,
    /// Monitor facts made so far.
    n_monitors: u32,
    /// Running facts of snap actions made so far.
    n_running: u32,
}

/// Bindings tried between two polls of the limits: often enough to stop
/// within milliseconds, rarely enough to cost nothing measurable.
const POLL_EVERY: u32 = 4096;

/// A rough size of one raw operator, for the memory estimate when the
/// caller has no allocator probe.
const RAW_OP_BYTES: usize = 256;

/// Bytes a table of `len` entries of `entry_bytes` in `capacity` adds when
/// it next grows (it doubles), counted once it is within a few polls of
/// full; 0 while it has room.
fn next_growth(len: usize, capacity: usize, entry_bytes: usize) -> usize {
    let room = capacity.saturating_sub(len);
    if room > 4 * POLL_EVERY as usize {
        0
    } else {
        capacity
            .max(1)
            .saturating_mul(entry_bytes)
            .saturating_mul(2)
    }
}

pub(crate) fn instantiate(lifted: &LiftedTask, limits: &Limits) -> Result<RawTask, Halt> {
    let mut grounder = Grounder {
        lifted,
        fact_index: FxHashMap::default(),
        facts: Vec::new(),
        fluent_index: FxHashMap::default(),
        static_tuples: Rc::new(Vec::new()),
        member: Vec::new(),
        fluents: Vec::new(),
        binding: Vec::new(),
        key: Vec::new(),
        limits,
        since_poll: 0,
        n_emitted: 0,
        ops_growth: 0,
        aux_index: FxHashMap::default(),
        aux_rules: Vec::new(),
        n_monitors: 0,
        n_running: 0,
    };
    // Intern initial atoms of changing predicates first so their ids exist.
    let mut init_facts = Vec::new();
    let mut init_atoms: Vec<&Vec<u32>> = lifted.init_atoms.iter().collect();
    init_atoms.sort();
    let mut static_tuples = vec![Vec::new(); lifted.preds.len()];
    for atom in init_atoms {
        if lifted.preds[atom[0] as usize].is_static {
            static_tuples[atom[0] as usize].extend_from_slice(&atom[1..]);
        } else {
            init_facts.push(grounder.intern_fact(atom));
        }
    }
    grounder.static_tuples = Rc::new(static_tuples);
    let mut ops = Vec::new();
    for (action_idx, action) in lifted.actions.iter().enumerate() {
        grounder.action(action_idx as u32, action, &mut ops)?;
    }
    if lifted.snap || lifted.emit_tils {
        grounder.timed_literals(&mut ops);
    }
    let mut axioms = Vec::new();
    for (rule_idx, rule) in lifted.axioms.iter().enumerate() {
        grounder.action(rule_idx as u32, rule, &mut axioms)?;
    }
    grounder.binding = vec![0; lifted.goal_n_vars];
    let mut goal_parts = vec![grounder.cond(&lifted.goal)];
    grounder.binding = vec![0; lifted.constraints_n_vars];
    let mut monitors = Vec::new();
    grounder.constraints(&lifted.constraints, &mut monitors, &mut goal_parts);
    let goal_cond = and(goal_parts);
    let (mut goal, goal_clauses) = match goal_dnf(&goal_cond) {
        Some(split) => split,
        None => (grounder.normal_form(&goal_cond), Vec::new()),
    };
    // What the monitors must say at the end.
    for conj in &mut goal {
        for monitor in &monitors {
            match *monitor {
                Monitor::Sometime { seen, .. } => conj.pos.push(seen.0),
                Monitor::SometimeAfter { pending, .. } => conj.neg.push(pending.0),
                _ => {}
            }
        }
    }
    axioms.append(&mut grounder.aux_rules);
    let metric = lifted.metric.as_ref().map(|it| grounder.expr(it));
    let fluent_init = grounder
        .fluents
        .iter()
        .map(|key| lifted.init_values.get(key).copied().unwrap_or(f64::NAN))
        .collect();
    Ok(RawTask {
        facts: grounder.facts,
        fluents: grounder.fluents,
        fluent_init,
        init_facts,
        ops,
        axioms,
        goal,
        monitors,
        goal_clauses,
        metric,
    })
}

/// The goal as a disjunctive normal form, or, when that is too large, as
/// one conjunction (the conjuncts with a single disjunct) and a clause per
/// conjunct with several: fifty binary disjunctions stay a hundred
/// conjunctions instead of 2^50. `None` when neither is small.
fn goal_dnf(goal: &GCond) -> Option<(Vec<RawConj>, Vec<Vec<RawConj>>)> {
    if let Some(disjuncts) = dnf(goal, DNF_LIMIT) {
        return Some((disjuncts, Vec::new()));
    }
    let GCond::And(parts) = goal else {
        return None;
    };
    let mut base = Vec::new();
    let mut clauses = Vec::new();
    for part in parts {
        let disjuncts = dnf(part, DNF_LIMIT)?;
        match disjuncts.len() {
            0 => return Some((Vec::new(), Vec::new())),
            1 => base.push(part.clone()),
            _ => clauses.push(disjuncts),
        }
    }
    Some((dnf(&and(base), DNF_LIMIT)?, clauses))
}

impl Grounder<'_> {
    fn intern_fact(&mut self, key: &[u32]) -> u32 {
        if let Some(&id) = self.fact_index.get(key) {
            return id;
        }
        let id = self.facts.len() as u32;
        self.facts.push(key.to_vec());
        self.fact_index.insert(key.to_vec(), id);
        id
    }

    fn intern_fluent(&mut self, key: &[u32]) -> u32 {
        if let Some(&id) = self.fluent_index.get(key) {
            return id;
        }
        let id = self.fluents.len() as u32;
        self.fluents.push(key.to_vec());
        self.fluent_index.insert(key.to_vec(), id);
        id
    }

    /// `Err` when a limit is reached; polled once every [`POLL_EVERY`] calls.
    fn poll(&mut self) -> Result<(), Halt> {
        self.since_poll += 1;
        if self.since_poll < POLL_EVERY {
            return Ok(());
        }
        self.since_poll = 0;
        // A growing table doubles at once, and the allocator probe sees the
        // new block only after it is filled: a table about to grow counts
        // with its next size, so the limit holds before the jump, not after.
        let growth = self.ops_growth
            + next_growth(
                self.facts.len(),
                self.facts.capacity(),
                size_of::<Vec<u32>>(),
            )
            + next_growth(
                self.fact_index.len(),
                self.fact_index.capacity(),
                size_of::<(Vec<u32>, u32)>() + 1,
            );
        let estimate = self.n_emitted * RAW_OP_BYTES;
        match self.limits.check_with_headroom(estimate, growth) {
            Some(status) => Err(Halt::Limit(status)),
            None => Ok(()),
        }
    }

    fn fill_key(&mut self, head: u32, args: &[LTerm]) {
        self.key.clear();
        self.key.push(head);
        for arg in args {
            self.key.push(match *arg {
                LTerm::Obj(obj) => obj,
                LTerm::Var(slot) => self.binding[slot as usize],
            });
        }
    }

    fn resolve(&self, term: LTerm) -> u32 {
        match term {
            LTerm::Obj(obj) => obj,
            LTerm::Var(slot) => self.binding[slot as usize],
        }
    }

    fn action(
        &mut self,
        action_idx: u32,
        action: &LAction,
        ops: &mut Vec<RawOp>,
    ) -> Result<(), Halt> {
        self.binding = vec![0; action.n_vars];
        let n_params = action.params.len();
        let n_objects = self.lifted.objects.len();
        self.member = action
            .params
            .iter()
            .map(|candidates| {
                let mut member = vec![false; n_objects];
                for &obj in candidates {
                    member[obj as usize] = true;
                }
                member
            })
            .collect();
        let mut filters = static_filters(self.lifted, &action.pre, n_params);
        // A static fact holds throughout or never: one a durative action
        // needs over all or at its end prunes bindings as well as one it
        // needs at its start (sokoban's pushes name three locations and
        // a direction, bound only by `over all` static adjacency).
        if let Some(temporal) = &action.temporal {
            for cond in [&temporal.over_all, &temporal.at_end] {
                filters.extend(static_filters(self.lifted, cond, n_params));
            }
        }
        let steps = plan_steps(self.lifted, &filters, &action.params, &self.static_tuples);
        // The step after which each filter becomes checkable.
        let mut by_level: Vec<Vec<&LCond>> = vec![Vec::new(); steps.len() + 1];
        for (vars, filter) in &filters {
            let level = steps
                .iter()
                .rposition(|step| step.binds().iter().any(|p| vars.contains(p)))
                .map_or(0, |it| it + 1);
            by_level[level].push(filter);
        }
        if by_level[0].iter().any(|it| self.cond(it) == GCond::False) {
            return Ok(());
        }
        self.enumerate(action_idx, action, &steps, &by_level, 0, ops)
    }

    fn enumerate(
        &mut self,
        action_idx: u32,
        action: &LAction,
        steps: &[Step],
        by_level: &[Vec<&LCond>],
        level: usize,
        ops: &mut Vec<RawOp>,
    ) -> Result<(), Halt> {
        if level == steps.len() {
            return self.emit(action_idx, action, ops);
        }
        match &steps[level] {
            Step::Param(param) => {
                let param = *param;
                for idx in 0..action.params[param].len() {
                    self.poll()?;
                    self.binding[param] = action.params[param][idx];
                    if by_level[level + 1]
                        .iter()
                        .any(|it| self.cond(it) == GCond::False)
                    {
                        continue;
                    }
                    self.enumerate(action_idx, action, steps, by_level, level + 1, ops)?;
                }
            }
            Step::Atom { pred, args, binds } => {
                let arity = args.len();
                let all_tuples = Rc::clone(&self.static_tuples);
                let tuples = &all_tuples[*pred as usize];
                let mut res = Ok(());
                for tuple in tuples.chunks(arity.max(1)) {
                    if arity == 0 {
                        break;
                    }
                    if let Err(halt) = self.poll() {
                        res = Err(halt);
                        break;
                    }
                    for &param in binds {
                        self.binding[param] = u32::MAX;
                    }
                    let fits = args.iter().zip(tuple).all(|(arg, &obj)| match *arg {
                        LTerm::Obj(constant) => constant == obj,
                        LTerm::Var(slot) => {
                            let slot = slot as usize;
                            if self.binding[slot] == u32::MAX {
                                if self.member[slot][obj as usize] {
                                    self.binding[slot] = obj;
                                    true
                                } else {
                                    false
                                }
                            } else {
                                self.binding[slot] == obj
                            }
                        }
                    });
                    if !fits
                        || by_level[level + 1]
                            .iter()
                            .any(|it| self.cond(it) == GCond::False)
                    {
                        continue;
                    }
                    res = self.enumerate(action_idx, action, steps, by_level, level + 1, ops);
                    if res.is_err() {
                        break;
                    }
                }
                res?;
            }
        }
        Ok(())
    }

    fn emit(
        &mut self,
        action_idx: u32,
        action: &LAction,
        ops: &mut Vec<RawOp>,
    ) -> Result<(), Halt> {
        let mut pre = self.cond(&action.pre);
        if pre == GCond::False {
            return Ok(());
        }
        let mut effects = Effects::default();
        let mut conditional = Vec::new();
        let mut duration = None;
        let mut touched = Vec::new();
        match &action.temporal {
            Some(temporal) if self.lifted.snap => {
                return self.emit_snap(action_idx, action, temporal, pre, ops);
            }
            None => self.effects(
                &action.effects,
                &GCond::True,
                &mut effects,
                &mut conditional,
            ),
            Some(temporal) => {
                let Some(compressed) = self.compress(action, temporal, pre)? else {
                    return Ok(());
                };
                (pre, effects, conditional, touched) = compressed;
                duration = Some(self.expr(&temporal.duration));
            }
        }
        let args: Vec<u32> = self.binding[..action.params.len()].to_vec();
        // Writes of one fluent that do not commute fail every step of this
        // instance, as the validator (and VAL) judge it: the instance is
        // inapplicable. Where the writes are spelled alike every instance
        // collides, and the checker has refused the domain already.
        if writes_conflict(&effects) {
            return Ok(());
        }
        let cond = self.raw_cond_effects(conditional);
        for conj in self.normal_form(&pre) {
            ops.push(RawOp {
                action: action_idx,
                args: args.clone(),
                pre: conj,
                effects: effects.clone(),
                cond: cond.clone(),
                duration: duration.clone(),
                touched: touched.clone(),
                snap: None,
                at: None,
            });
            self.n_emitted += 1;
        }
        self.ops_growth = next_growth(ops.len(), ops.capacity(), size_of::<RawOp>());
        Ok(())
    }

    /// One operator per distinct time of the timed literals, applied in
    /// time order (each requires the one before): the temporal search
    /// places it at its time. Its action index is one past the domain's
    /// actions.
    fn timed_literals(&mut self, ops: &mut Vec<RawOp>) {
        let mut tils: Vec<&super::lifted::LTil> = self.lifted.tils.iter().collect();
        tils.sort_by(|a, b| a.time.total_cmp(&b.time));
        let mut previous: Option<u32> = None;
        let mut n_times = 0;
        let mut idx = 0;
        while idx < tils.len() {
            let time = tils[idx].time;
            let mut effects = Effects::default();
            while idx < tils.len() && tils[idx].time == time {
                match &tils[idx].kind {
                    super::lifted::LTilKind::Add(key) => {
                        effects.add.push(FactId(self.intern_fact(key)))
                    }
                    super::lifted::LTilKind::Delete(key) => {
                        effects.del.push(FactId(self.intern_fact(key)))
                    }
                    super::lifted::LTilKind::Assign(key, value) => effects.num.push(NumEffect {
                        target: FluentId(self.intern_fluent(key)),
                        op: AssignOp::Assign,
                        rhs: Expr::Linear(LinExpr::constant(*value)),
                    }),
                }
                idx += 1;
            }
            // As in any happening, an add of a fact the same set deletes wins.
            effects.del.retain(|it| !effects.add.contains(it));
            let done = self.intern_fact(&[TIL, n_times]);
            n_times += 1;
            effects.add.push(FactId(done));
            let pre = RawConj {
                pos: previous.into_iter().collect(),
                neg: vec![done],
                num: Vec::new(),
            };
            ops.push(RawOp {
                action: self.lifted.actions.len() as u32,
                args: Vec::new(),
                pre,
                effects,
                cond: Vec::new(),
                duration: None,
                touched: Vec::new(),
                snap: None,
                at: Some(time),
            });
            previous = Some(done);
        }
    }

    fn raw_cond_effects(&mut self, conditional: Vec<(GCond, Effects)>) -> Vec<RawCondEffect> {
        let mut res = Vec::new();
        for (condition, cond_effects) in conditional {
            let condition = self.normal_form(&condition);
            if !condition.is_empty() {
                res.push(RawCondEffect {
                    condition,
                    effects: cond_effects,
                });
            }
        }
        res
    }

    /// A ground durative action as two snap operators: its start (the `at
    /// start` condition, not running already; the start effects, running)
    /// and its end (the `at end` and `over all` conditions, which hold
    /// just before the end, and running; the end effects, no longer
    /// running). The `over all` condition rides on the start as the
    /// invariant the search keeps while the action runs, and the duration
    /// bounds as the network's.
    fn emit_snap(
        &mut self,
        action_idx: u32,
        action: &LAction,
        temporal: &super::lifted::LTemporal,
        at_start: GCond,
        ops: &mut Vec<RawOp>,
    ) -> Result<(), Halt> {
        let over_all = self.cond(&temporal.over_all);
        let at_end = self.cond(&temporal.at_end);
        if over_all == GCond::False || at_end == GCond::False {
            return Ok(());
        }
        let (mut start, start_conditional) = self.ground_effects(&temporal.start_effects);
        let (mut end, end_conditional) = self.ground_effects(&temporal.end_effects);
        if writes_conflict(&start) || writes_conflict(&end) {
            return Ok(());
        }
        // The invariant holds right after the start: what the start leaves
        // alone must hold before it too, which the start then requires (a
        // sharper successor test and heuristic; exact, since the start
        // effects are known unless some are conditional).
        let mut at_start = at_start;
        if start_conditional.is_empty() {
            match after_start(&over_all, &start) {
                Some(GCond::False) => return Ok(()),
                Some(before) => at_start = and(vec![at_start, before]),
                None => {}
            }
        }
        let args: Vec<u32> = self.binding[..action.params.len()].to_vec();
        let running = self.intern_fact(&[RUNNING, self.n_running]);
        self.n_running += 1;
        start.add.push(FactId(running));
        end.del.push(FactId(running));
        // An effect or condition that reads `?duration` reads the chosen
        // duration: the network must then give the action exactly that.
        let (lower, upper) = if temporal.reads_duration {
            let chosen = self.expr(&temporal.duration);
            (Some(chosen.clone()), Some(chosen))
        } else {
            (
                temporal.lower.as_ref().map(|it| self.expr(it)),
                temporal.upper.as_ref().map(|it| self.expr(it)),
            )
        };
        let invariant = self.normal_form(&over_all);
        let start_snap = Box::new(RawSnap {
            start: true,
            running,
            lower,
            upper,
            invariant,
        });
        let end_snap = Box::new(RawSnap {
            start: false,
            running,
            lower: None,
            upper: None,
            invariant: Vec::new(),
        });
        let start_pre = and(vec![at_start, GCond::Lit(running, false)]);
        let end_pre = and(vec![at_end, over_all, GCond::Lit(running, true)]);
        let parts = [
            (start_pre, start, start_conditional, start_snap),
            (end_pre, end, end_conditional, end_snap),
        ];
        for (pre, effects, conditional, snap) in parts {
            let cond = self.raw_cond_effects(conditional);
            // As for a compressed action: an add of a fact that is required
            // (or never deleted) has no net effect, yet VAL counts it as a
            // write, so the schedule must see it.
            let touched = super::compress::touched(&effects, &Effects::default());
            for conj in self.normal_form(&pre) {
                ops.push(RawOp {
                    action: action_idx,
                    args: args.clone(),
                    pre: conj,
                    effects: effects.clone(),
                    cond: cond.clone(),
                    duration: None,
                    touched: touched.clone(),
                    snap: Some(snap.clone()),
                    at: None,
                });
                self.n_emitted += 1;
            }
        }
        self.ops_growth = next_growth(ops.len(), ops.capacity(), size_of::<RawOp>());
        Ok(())
    }

    /// A ground durative action as one sequential operator (see
    /// `compress`): precondition, effects, conditional effects and the
    /// facts it holds while it runs, or
    /// `None` when it can never apply (an `over all` or `at end`
    /// condition its own start falsifies).
    #[allow(clippy::type_complexity)]
    fn compress(
        &mut self,
        action: &LAction,
        temporal: &super::lifted::LTemporal,
        at_start: GCond,
    ) -> Result<Option<(GCond, Effects, Vec<(GCond, Effects)>, Vec<u32>)>, GroundError> {
        let (start, start_conditional) = self.ground_effects(&temporal.start_effects);
        if !start_conditional.is_empty() {
            return Err(GroundError::Unsupported {
                construct: "conditional `at start` effects of a durative action".into(),
                span: action.span,
            });
        }
        let (end, end_conditional) = self.ground_effects(&temporal.end_effects);
        let refused = |what: &str| super::compress::refused(what, action.span);
        let mut later = Vec::new();
        for cond in [&temporal.over_all, &temporal.at_end] {
            let ground = self.cond(cond);
            later.push(
                after_start(&ground, &start)
                    .ok_or_else(|| refused("later condition reads a fluent its start changes"))?,
            );
        }
        for (condition, _) in &end_conditional {
            if after_start(condition, &start).as_ref() != Some(condition) {
                return Err(refused(
                    "conditional end effect reads what its start changes",
                ));
            }
        }
        // PDDL 2.1 durations are positive.
        let positive = comparison(
            CompOp::Gt,
            self.expr(&temporal.duration),
            Expr::Linear(LinExpr::constant(0.0)),
        );
        let pre = and(std::iter::once(at_start)
            .chain(later)
            .chain([positive])
            .collect());
        if pre == GCond::False {
            return Ok(None);
        }
        let effects = super::compress::compose(&start, &end, action.span)?;
        let touched = super::compress::touched(&start, &end);
        Ok(Some((pre, effects, end_conditional, touched)))
    }

    /// Unconditional and conditional effects of `list`.
    fn ground_effects(&mut self, list: &[LEffect]) -> (Effects, Vec<(GCond, Effects)>) {
        let mut effects = Effects::default();
        let mut conditional = Vec::new();
        self.effects(list, &GCond::True, &mut effects, &mut conditional);
        (effects, conditional)
    }

    /// `cond` as a disjunction of conjunctions: its disjunctive normal
    /// form when that has at most [`DNF_LIMIT`] disjuncts, else one
    /// conjunction in which every disjunction is an auxiliary fact.
    fn normal_form(&mut self, cond: &GCond) -> Vec<RawConj> {
        match dnf(cond, DNF_LIMIT) {
            Some(disjuncts) => disjuncts,
            None => {
                let mut conj = RawConj::default();
                self.conjoin(cond, &mut conj);
                conj.pos.sort_unstable();
                conj.pos.dedup();
                conj.neg.sort_unstable();
                conj.neg.dedup();
                if conj.pos.iter().any(|it| conj.neg.binary_search(it).is_ok()) {
                    return Vec::new();
                }
                vec![conj]
            }
        }
    }

    /// Adds `cond` to `out` as literals, a disjunction standing as one
    /// auxiliary fact.
    fn conjoin(&mut self, cond: &GCond, out: &mut RawConj) {
        match cond {
            GCond::True => {}
            // `and` and `or` fold constants away, so `False` only comes
            // alone, and `normal_form` found its DNF small (empty).
            GCond::False => out.pos.push(self.auxiliary(&GCond::Or(Vec::new()))),
            GCond::Lit(id, true) => out.pos.push(*id),
            GCond::Lit(id, false) => out.neg.push(*id),
            GCond::Num(num) => {
                if !out.num.contains(num) {
                    out.num.push(num.clone());
                }
            }
            GCond::And(list) => list.iter().for_each(|it| self.conjoin(it, out)),
            GCond::Or(_) => out.pos.push(self.auxiliary(cond)),
        }
    }

    /// The auxiliary fact that holds exactly when the disjunction
    /// `cond` does: one rule per alternative (per disjunct of its
    /// alternative's normal form when that is small, with auxiliary facts
    /// for nested disjunctions otherwise). The relaxed heuristics then
    /// take the cheapest alternative, as ENHSP does for disjunctions.
    fn auxiliary(&mut self, cond: &GCond) -> u32 {
        let key = format!("{cond:?}");
        if let Some(&id) = self.aux_index.get(&key) {
            return id;
        }
        let id = self.intern_fact(&[AUX, self.aux_index.len() as u32]);
        self.aux_index.insert(key, id);
        let alternatives: &[GCond] = match cond {
            GCond::Or(list) => list,
            other => std::slice::from_ref(other),
        };
        for alternative in alternatives {
            let bodies = match dnf(alternative, AUX_DNF_LIMIT) {
                Some(disjuncts) => disjuncts,
                None => {
                    let mut conj = RawConj::default();
                    self.conjoin(alternative, &mut conj);
                    vec![conj]
                }
            };
            for body in bodies {
                self.aux_rules.push(RawOp {
                    action: AUX,
                    args: Vec::new(),
                    pre: body,
                    effects: Effects {
                        add: vec![FactId(id)],
                        ..Effects::default()
                    },
                    cond: Vec::new(),
                    duration: None,
                    touched: Vec::new(),
                    snap: None,
                    at: None,
                });
            }
        }
        id
    }

    /// Grounds trajectory constraints into `monitors`; `at end` conditions
    /// go to `goal_parts`.
    fn constraints(
        &mut self,
        list: &[LConstraint],
        monitors: &mut Vec<Monitor>,
        goal_parts: &mut Vec<GCond>,
    ) {
        for constraint in list {
            match constraint {
                LConstraint::Forall(vars, inner) => {
                    self.for_each_binding(vars, 0, &mut |this| {
                        this.constraints(inner, monitors, goal_parts)
                    });
                }
                LConstraint::Modal(op, conds) => {
                    let conds: Vec<GCond> = conds.iter().map(|it| self.cond(it)).collect();
                    if *op == ModalOp::AtEnd {
                        goal_parts.extend(conds);
                        continue;
                    }
                    let phi = FactId(self.auxiliary(&conds[0]));
                    let psi = conds.get(1).map(|it| FactId(self.auxiliary(it)));
                    let memory = FactId(self.intern_fact(&[MONITOR, self.n_monitors]));
                    self.n_monitors += 1;
                    monitors.push(match (op, psi) {
                        (ModalOp::Always, _) => Monitor::Always { phi },
                        (ModalOp::Sometime, _) => Monitor::Sometime { phi, seen: memory },
                        (ModalOp::AtMostOnce, _) => Monitor::AtMostOnce { phi, done: memory },
                        (ModalOp::SometimeAfter, Some(psi)) => Monitor::SometimeAfter {
                            phi,
                            psi,
                            pending: memory,
                        },
                        (ModalOp::SometimeBefore, Some(psi)) => Monitor::SometimeBefore {
                            phi,
                            psi,
                            before: memory,
                        },
                        // The lifted compile admits no other operator or
                        // arity.
                        _ => Monitor::Always { phi },
                    });
                }
            }
        }
    }

    fn effects(
        &mut self,
        list: &[LEffect],
        condition: &GCond,
        out: &mut Effects,
        conditional: &mut Vec<(GCond, Effects)>,
    ) {
        for effect in list {
            match effect {
                LEffect::Add(pred, args) => {
                    self.fill_key(*pred, args);
                    let key = std::mem::take(&mut self.key);
                    out.add.push(FactId(self.intern_fact(&key)));
                    self.key = key;
                }
                LEffect::Del(pred, args) => {
                    self.fill_key(*pred, args);
                    let key = std::mem::take(&mut self.key);
                    out.del.push(FactId(self.intern_fact(&key)));
                    self.key = key;
                }
                LEffect::Num(op, func, args, rhs) => {
                    self.fill_key(*func, args);
                    let key = std::mem::take(&mut self.key);
                    let target = FluentId(self.intern_fluent(&key));
                    self.key = key;
                    let rhs = self.expr(rhs);
                    out.num.push(NumEffect {
                        target,
                        op: *op,
                        rhs,
                    });
                }
                LEffect::Forall(vars, body) => {
                    self.for_each_binding(vars, 0, &mut |this| {
                        this.effects(body, condition, out, conditional)
                    });
                }
                LEffect::When(when, body) => {
                    let inner = and(vec![condition.clone(), self.cond(when)]);
                    match inner {
                        GCond::False => {}
                        GCond::True => self.effects(body, &GCond::True, out, conditional),
                        inner => {
                            let mut nested = Effects::default();
                            self.effects(body, &inner, &mut nested, conditional);
                            conditional.push((inner, nested));
                        }
                    }
                }
            }
        }
    }

    fn for_each_binding(
        &mut self,
        vars: &[(u32, Vec<u32>)],
        idx: usize,
        body: &mut dyn FnMut(&mut Self),
    ) {
        if idx == vars.len() {
            body(self);
            return;
        }
        let (slot, candidates) = &vars[idx];
        for &obj in candidates {
            self.binding[*slot as usize] = obj;
            self.for_each_binding(vars, idx + 1, body);
        }
    }

    fn cond(&mut self, cond: &LCond) -> GCond {
        match cond {
            LCond::Atom {
                pred,
                args,
                positive,
            } => {
                self.fill_key(*pred, args);
                if self.lifted.preds[*pred as usize].is_static {
                    let truth = self.lifted.init_atoms.contains(&self.key);
                    if truth == *positive {
                        GCond::True
                    } else {
                        GCond::False
                    }
                } else {
                    let key = std::mem::take(&mut self.key);
                    let id = self.intern_fact(&key);
                    self.key = key;
                    GCond::Lit(id, *positive)
                }
            }
            LCond::Eq(a, b, positive) => {
                if (self.resolve(*a) == self.resolve(*b)) == *positive {
                    GCond::True
                } else {
                    GCond::False
                }
            }
            LCond::Cmp(op, left, right) => {
                let left = self.expr(left);
                let right = self.expr(right);
                comparison(*op, left, right)
            }
            LCond::And(list) => and(list.iter().map(|it| self.cond(it)).collect()),
            LCond::Or(list) => or(list.iter().map(|it| self.cond(it)).collect()),
            LCond::Forall(vars, body) => {
                let mut parts = Vec::new();
                self.for_each_binding(vars, 0, &mut |this| parts.push(this.cond(body)));
                and(parts)
            }
            LCond::Exists(vars, body) => {
                let mut parts = Vec::new();
                self.for_each_binding(vars, 0, &mut |this| parts.push(this.cond(body)));
                or(parts)
            }
        }
    }

    fn expr(&mut self, expr: &LExpr) -> Expr {
        match expr {
            LExpr::Const(value) => Expr::Linear(LinExpr::constant(*value)),
            LExpr::Fluent(func, args) => {
                self.fill_key(*func, args);
                if self.lifted.funcs[*func as usize].is_static {
                    let value = self
                        .lifted
                        .init_values
                        .get(&self.key)
                        .copied()
                        .unwrap_or(f64::NAN);
                    Expr::Linear(LinExpr::constant(value))
                } else {
                    let key = std::mem::take(&mut self.key);
                    let id = self.intern_fluent(&key);
                    self.key = key;
                    Expr::Linear(LinExpr {
                        terms: vec![(FluentId(id), 1.0)],
                        constant: 0.0,
                        magnitude: 0.0,
                    })
                }
            }
            LExpr::Neg(inner) => scale(self.expr(inner), -1.0),
            LExpr::Op(op, args) => {
                let mut parts = args.iter().map(|it| self.expr(it));
                let Some(first) = parts.next() else {
                    return Expr::Linear(LinExpr::constant(f64::NAN));
                };
                parts.fold(first, |acc, it| binary(*op, acc, it))
            }
        }
    }
}

/// Top-level conjuncts of a precondition that only read static predicates
/// and fluents, with the parameters they mention.
fn static_filters<'a>(
    lifted: &LiftedTask,
    pre: &'a LCond,
    n_params: usize,
) -> Vec<(Vec<usize>, &'a LCond)> {
    let mut conjuncts = Vec::new();
    flatten_and(pre, &mut conjuncts);
    let mut res = Vec::new();
    for conjunct in conjuncts {
        let mut vars = Vec::new();
        let is_static = match conjunct {
            LCond::Atom { pred, args, .. } => {
                terms_vars(args, &mut vars);
                lifted.preds[*pred as usize].is_static
            }
            LCond::Eq(a, b, _) => {
                terms_vars(&[*a, *b], &mut vars);
                true
            }
            LCond::Cmp(_, left, right) => {
                static_expr(lifted, left, &mut vars) && static_expr(lifted, right, &mut vars)
            }
            _ => false,
        };
        if is_static && vars.iter().all(|&it| it < n_params) {
            vars.sort_unstable();
            vars.dedup();
            res.push((vars, conjunct));
        }
    }
    res
}

fn flatten_and<'a>(cond: &'a LCond, out: &mut Vec<&'a LCond>) {
    match cond {
        LCond::And(list) => list.iter().for_each(|it| flatten_and(it, out)),
        other => out.push(other),
    }
}

fn terms_vars(terms: &[LTerm], out: &mut Vec<usize>) {
    for term in terms {
        if let LTerm::Var(slot) = term {
            out.push(*slot as usize);
        }
    }
}

fn static_expr(lifted: &LiftedTask, expr: &LExpr, vars: &mut Vec<usize>) -> bool {
    match expr {
        LExpr::Const(_) => true,
        LExpr::Fluent(func, args) => {
            terms_vars(args, vars);
            lifted.funcs[*func as usize].is_static
        }
        LExpr::Op(_, args) => args.iter().all(|it| static_expr(lifted, it, vars)),
        LExpr::Neg(inner) => static_expr(lifted, inner, vars),
    }
}

/// One step of the binding enumeration.
enum Step {
    /// Try every object of the parameter's type.
    Param(usize),
    /// Bind the still-unbound parameters of a static atom from its initial
    /// tuples at once (a join, instead of a product of types).
    Atom {
        pred: u32,
        args: Vec<LTerm>,
        binds: Vec<usize>,
    },
}

impl Step {
    fn binds(&self) -> Vec<usize> {
        match self {
            Step::Param(param) => vec![*param],
            Step::Atom { binds, .. } => binds.clone(),
        }
    }
}

/// Greedy enumeration plan: first the positive static atoms (most bound
/// variables first, then fewest tuples), each binding its variables from
/// the initial tuples; then the remaining parameters, each next the one that
/// completes the most static filters (ties: fewer candidates), so that
/// pruning happens as close to the root as possible.
fn plan_steps(
    lifted: &LiftedTask,
    filters: &[(Vec<usize>, &LCond)],
    params: &[Vec<u32>],
    static_tuples: &[Vec<u32>],
) -> Vec<Step> {
    let mut steps = Vec::new();
    let mut bound = vec![false; params.len()];
    loop {
        let mut best: Option<(usize, usize, usize)> = None;
        for (idx, (vars, filter)) in filters.iter().enumerate() {
            let LCond::Atom {
                pred,
                positive: true,
                ..
            } = filter
            else {
                continue;
            };
            if vars.iter().all(|&it| bound[it]) || lifted.preds[*pred as usize].arity == 0 {
                continue;
            }
            let n_bound = vars.iter().filter(|&&it| bound[it]).count();
            let n_tuples = static_tuples[*pred as usize].len() / lifted.preds[*pred as usize].arity;
            let better = match best {
                None => true,
                Some((_, best_bound, best_tuples)) => {
                    n_bound > best_bound || (n_bound == best_bound && n_tuples < best_tuples)
                }
            };
            if better {
                best = Some((idx, n_bound, n_tuples));
            }
        }
        let Some((idx, _, _)) = best else {
            break;
        };
        let (vars, filter) = &filters[idx];
        if let LCond::Atom { pred, args, .. } = filter {
            let binds: Vec<usize> = vars.iter().copied().filter(|&it| !bound[it]).collect();
            for &it in &binds {
                bound[it] = true;
            }
            steps.push(Step::Atom {
                pred: *pred,
                args: args.clone(),
                binds,
            });
        }
    }
    while bound.iter().any(|it| !it) {
        let mut best: Option<(usize, usize, usize)> = None;
        for param in 0..params.len() {
            if bound[param] {
                continue;
            }
            let completed = filters
                .iter()
                .filter(|(vars, _)| {
                    vars.contains(&param) && vars.iter().all(|&it| it == param || bound[it])
                })
                .count();
            let candidates = params[param].len();
            let better = match best {
                None => true,
                Some((_, best_completed, best_candidates)) => {
                    completed > best_completed
                        || (completed == best_completed && candidates < best_candidates)
                }
            };
            if better {
                best = Some((param, completed, candidates));
            }
        }
        let Some((param, _, _)) = best else {
            break;
        };
        bound[param] = true;
        steps.push(Step::Param(param));
    }
    steps
}

/// Whether two of the numeric effects write one fluent in ways that do not
/// commute: an `assign` and any other write, or an additive update and a
/// scaling (the validator's `combine` rule).
fn writes_conflict(effects: &Effects) -> bool {
    let additive = |op: AssignOp| matches!(op, AssignOp::Increase | AssignOp::Decrease);
    let scaling = |op: AssignOp| matches!(op, AssignOp::ScaleUp | AssignOp::ScaleDown);
    effects.num.iter().enumerate().any(|(idx, effect)| {
        effects.num[..idx].iter().any(|other| {
            other.target == effect.target
                && !(additive(effect.op) && additive(other.op)
                    || scaling(effect.op) && scaling(other.op))
        })
    })
}

/// `cond` in the state after `start`: facts it sets are constants; `None`
/// when a numeric part reads a fluent it changes.
fn after_start(cond: &GCond, start: &Effects) -> Option<GCond> {
    Some(match cond {
        GCond::Lit(id, positive) => match super::compress::known_fact(start, *id) {
            Some(value) if value == *positive => GCond::True,
            Some(_) => GCond::False,
            None => cond.clone(),
        },
        GCond::Num(num) if super::compress::reads_written(start, &num.expr) => return None,
        GCond::And(list) => and(list
            .iter()
            .map(|it| after_start(it, start))
            .collect::<Option<_>>()?),
        GCond::Or(list) => or(list
            .iter()
            .map(|it| after_start(it, start))
            .collect::<Option<_>>()?),
        other => other.clone(),
    })
}

fn and(parts: Vec<GCond>) -> GCond {
    let mut res = Vec::new();
    for part in parts {
        match part {
            GCond::True => {}
            GCond::False => return GCond::False,
            GCond::And(inner) => res.extend(inner),
            other => res.push(other),
        }
    }
    match res.len() {
        0 => GCond::True,
        1 => res.pop().unwrap_or(GCond::True),
        _ => GCond::And(res),
    }
}

fn or(parts: Vec<GCond>) -> GCond {
    let mut res = Vec::new();
    for part in parts {
        match part {
            GCond::False => {}
            GCond::True => return GCond::True,
            GCond::Or(inner) => res.extend(inner),
            other => res.push(other),
        }
    }
    match res.len() {
        0 => GCond::False,
        1 => res.pop().unwrap_or(GCond::False),
        _ => GCond::Or(res),
    }
}

fn comparison(op: CompOp, left: Expr, right: Expr) -> GCond {
    let num = |expr: Expr, strict: bool| {
        if let Expr::Linear(lin) = &expr {
            if lin.is_constant() {
                let cond = NumCond {
                    expr: expr.clone(),
                    strict,
                };
                return if cond.holds(&[]) {
                    GCond::True
                } else {
                    GCond::False
                };
            }
        }
        GCond::Num(NumCond { expr, strict })
    };
    let diff = |a: Expr, b: Expr| binary(ArithOp::Sub, a, b);
    match op {
        CompOp::Ge => num(diff(left, right), false),
        CompOp::Gt => num(diff(left, right), true),
        CompOp::Le => num(diff(right, left), false),
        CompOp::Lt => num(diff(right, left), true),
        // Both differences non-negative (up to rounding).
        CompOp::Eq => and(vec![
            num(diff(left.clone(), right.clone()), false),
            num(diff(right, left), false),
        ]),
    }
}

/// `a op b`, kept linear when possible.
pub fn binary(op: ArithOp, a: Expr, b: Expr) -> Expr {
    match op {
        ArithOp::Add => match (a, b) {
            (Expr::Linear(a), Expr::Linear(b)) => Expr::Linear(add_linear(&a, &b, 1.0)),
            (a, b) => tree(ExprTree::Add(a, b)),
        },
        ArithOp::Sub => match (a, b) {
            (Expr::Linear(a), Expr::Linear(b)) => Expr::Linear(add_linear(&a, &b, -1.0)),
            (a, b) => tree(ExprTree::Sub(a, b)),
        },
        ArithOp::Mul => match (constant_of(&a), constant_of(&b)) {
            (Some(c), _) => scale(b, c),
            (_, Some(c)) => scale(a, c),
            _ => tree(ExprTree::Mul(a, b)),
        },
        ArithOp::Div => match constant_of(&b) {
            Some(c) if c != 0.0 => scale(a, 1.0 / c),
            _ => tree(ExprTree::Div(a, b)),
        },
    }
}

fn tree(node: ExprTree) -> Expr {
    Expr::Tree(Box::new(node))
}

fn constant_of(expr: &Expr) -> Option<f64> {
    match expr {
        Expr::Linear(lin) if lin.is_constant() => Some(lin.constant),
        _ => None,
    }
}

/// `factor * expr`.
pub fn scale(expr: Expr, factor: f64) -> Expr {
    match expr {
        Expr::Linear(mut lin) => {
            lin.constant *= factor;
            lin.magnitude *= factor.abs();
            for term in &mut lin.terms {
                term.1 *= factor;
            }
            lin.terms.retain(|it| it.1 != 0.0);
            Expr::Linear(lin)
        }
        other => tree(ExprTree::Mul(
            other,
            Expr::Linear(LinExpr::constant(factor)),
        )),
    }
}

/// `a + factor * b`, terms merged and sorted.
pub fn add_linear(a: &LinExpr, b: &LinExpr, factor: f64) -> LinExpr {
    let mut terms: Vec<(FluentId, f64)> = a.terms.clone();
    terms.extend(
        b.terms
            .iter()
            .map(|&(fluent, weight)| (fluent, weight * factor)),
    );
    terms.sort_by_key(|it| it.0);
    let mut merged: Vec<(FluentId, f64)> = Vec::with_capacity(terms.len());
    for (fluent, weight) in terms {
        match merged.last_mut() {
            Some(last) if last.0 == fluent => last.1 += weight,
            _ => merged.push((fluent, weight)),
        }
    }
    merged.retain(|it| it.1 != 0.0);
    LinExpr {
        terms: merged,
        constant: a.constant + factor * b.constant,
        magnitude: a.magnitude + factor.abs() * b.magnitude,
    }
}

/// The disjunctive normal form of `cond`, contradictory disjuncts
/// dropped; `None` when it has more than `limit` disjuncts.
fn dnf(cond: &GCond, limit: usize) -> Option<Vec<RawConj>> {
    let clauses = dnf_lits(cond, limit)?;
    let mut res = Vec::new();
    'clause: for clause in clauses {
        let mut conj = RawConj::default();
        for lit in clause {
            match lit {
                GLit::Fact(id, true) => conj.pos.push(id),
                GLit::Fact(id, false) => conj.neg.push(id),
                GLit::Num(num) => {
                    if !conj.num.contains(&num) {
                        conj.num.push(num);
                    }
                }
            }
        }
        conj.pos.sort_unstable();
        conj.pos.dedup();
        conj.neg.sort_unstable();
        conj.neg.dedup();
        for id in &conj.pos {
            if conj.neg.binary_search(id).is_ok() {
                continue 'clause;
            }
        }
        res.push(conj);
    }
    Some(res)
}

fn dnf_lits(cond: &GCond, limit: usize) -> Option<Vec<Vec<GLit>>> {
    Some(match cond {
        GCond::True => vec![Vec::new()],
        GCond::False => Vec::new(),
        GCond::Lit(id, positive) => vec![vec![GLit::Fact(*id, *positive)]],
        GCond::Num(num) => vec![vec![GLit::Num(num.clone())]],
        GCond::Or(list) => {
            let mut res = Vec::new();
            for part in list {
                res.extend(dnf_lits(part, limit)?);
                if res.len() > limit {
                    return None;
                }
            }
            res
        }
        GCond::And(list) => {
            let mut res: Vec<Vec<GLit>> = vec![Vec::new()];
            for part in list {
                let part = dnf_lits(part, limit)?;
                if part.len() == 1 {
                    for clause in &mut res {
                        clause.extend(part[0].iter().cloned());
                    }
                    continue;
                }
                if res.len() * part.len() > limit {
                    return None;
                }
                let mut next = Vec::with_capacity(res.len() * part.len());
                for clause in &res {
                    for other in &part {
                        let mut merged = clause.clone();
                        merged.extend(other.iter().cloned());
                        next.push(merged);
                    }
                }
                res = next;
            }
            res
        }
    })
}
