//! States (a fact bitset plus a fluent vector), operator semantics, and the
//! compact registry that stores each distinct state once.

use crate::axioms::AxiomScratch;
use crate::task::{Conjunction, Effects, NumEffect, OpId, Operator, Task};
use pddl_parse::ast::AssignOp;

/// A state outside the registry: facts as bits, fluents as values.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Bit `i` of word `i / 64` is fact `i`.
    pub bits: Vec<u64>,
    /// Fluent values (NaN = undefined).
    pub values: Vec<f64>,
}

impl State {
    /// The initial state of `task`.
    pub fn initial(task: &Task) -> State {
        let mut bits = vec![0u64; task.n_facts().div_ceil(64)];
        for fact in &task.init_facts {
            bits[fact.0 as usize / 64] |= 1 << (fact.0 % 64);
        }
        let values = task.init_values.clone();
        task.axioms.close(
            &task.num_conds,
            &mut bits,
            &values,
            &mut AxiomScratch::default(),
        );
        State { bits, values }
    }

    /// Whether fact `idx` is true.
    #[inline]
    pub fn has(&self, idx: u32) -> bool {
        has_bit(&self.bits, idx)
    }
}

/// Whether bit `idx` of a fact bitset is set.
#[inline]
pub(crate) fn has_bit(bits: &[u64], idx: u32) -> bool {
    bits[idx as usize / 64] >> (idx % 64) & 1 == 1
}

/// Sets or clears bit `idx` of a fact bitset.
#[inline]
pub(crate) fn set_bit(bits: &mut [u64], idx: u32, on: bool) {
    let word = &mut bits[idx as usize / 64];
    if on {
        *word |= 1 << (idx % 64);
    } else {
        *word &= !(1 << (idx % 64));
    }
}

/// Whether `conj` holds for `bits`/`values`.
#[inline]
pub fn holds(task: &Task, conj: &Conjunction, bits: &[u64], values: &[f64]) -> bool {
    conj.pos.iter().all(|it| has_bit(bits, it.0))
        && conj.neg.iter().all(|it| !has_bit(bits, it.0))
        && conj
            .num
            .iter()
            .all(|it| task.num_conds[it.0 as usize].holds(values))
}

/// Whether the goal holds.
pub fn is_goal(task: &Task, state: &State) -> bool {
    let holds_any = |disjuncts: &[Conjunction]| {
        disjuncts
            .iter()
            .any(|conj| holds(task, conj, &state.bits, &state.values))
    };
    holds_any(&task.goal) && task.goal_clauses.iter().all(|clause| holds_any(clause))
}

/// Whether `op`'s precondition holds (effects may still fail, see [`apply`]).
#[inline]
pub(crate) fn is_applicable(task: &Task, op: &Operator, state: &State) -> bool {
    holds(task, &op.pre, &state.bits, &state.values)
}

/// Scratch space for [`apply`], reused to avoid allocating per successor.
#[derive(Default)]
pub(crate) struct ApplyScratch {
    fired: Vec<usize>,
    updates: Vec<(u32, AssignOp, f64)>,
    axioms: AxiomScratch,
}

/// Applies `op` to `state` writing into `out` (VAL order: the right-hand
/// sides and effect conditions read the pre-state; deletes, then adds,
/// then numeric updates; then the derived facts are recomputed and the
/// constraints' monitors advanced). Returns false when an updated value is
/// undefined or not finite (undefined read, division by zero) or the step
/// violates a constraint, which makes the action inapplicable. The
/// precondition is not checked.
pub(crate) fn apply(
    task: &Task,
    op: &Operator,
    state: &State,
    out: &mut State,
    scratch: &mut ApplyScratch,
) -> bool {
    out.bits.clone_from(&state.bits);
    out.values.clone_from(&state.values);
    scratch.fired.clear();
    scratch.updates.clear();
    for (idx, cond_effect) in op.cond_effects.iter().enumerate() {
        if cond_effect
            .condition
            .iter()
            .any(|conj| holds(task, conj, &state.bits, &state.values))
        {
            scratch.fired.push(idx);
        }
    }
    let fired_effects = scratch
        .fired
        .iter()
        .map(|&idx| &op.cond_effects[idx].effects);
    let all = std::iter::once(&op.effects).chain(fired_effects);
    for effects in all.clone() {
        for fact in &effects.del {
            set_bit(&mut out.bits, fact.0, false);
        }
    }
    for effects in all.clone() {
        for fact in &effects.add {
            set_bit(&mut out.bits, fact.0, true);
        }
    }
    for effects in all {
        if !collect_updates(effects, &state.values, &mut scratch.updates) {
            return false;
        }
    }
    for &(target, assign_op, value) in &scratch.updates {
        let slot = &mut out.values[target as usize];
        // An update of an unset fluent starts from 0 (see `crate::numeric`).
        let old = if slot.is_nan() { 0.0 } else { *slot };
        let new = match assign_op {
            AssignOp::Assign => value,
            AssignOp::Increase => old + value,
            AssignOp::Decrease => old - value,
            AssignOp::ScaleUp => old * value,
            AssignOp::ScaleDown => {
                if value == 0.0 {
                    return false;
                }
                old / value
            }
        };
        if !new.is_finite() {
            return false;
        }
        *slot = new;
    }
    task.axioms.close(
        &task.num_conds,
        &mut out.bits,
        &out.values,
        &mut scratch.axioms,
    );
    crate::monitor::advance(&task.monitors, &state.bits, &mut out.bits)
}

fn collect_updates(effects: &Effects, pre: &[f64], out: &mut Vec<(u32, AssignOp, f64)>) -> bool {
    for NumEffect { target, op, rhs } in &effects.num {
        let value = rhs.eval(pre);
        if !value.is_finite() {
            return false;
        }
        out.push((target.0, *op, value));
    }
    true
}

/// The successor of `state` by operator `op_id`, or `None` when the
/// precondition fails or an effect is undefined.
pub fn successor(task: &Task, op_id: OpId, state: &State) -> Option<State> {
    let op = &task.ops[op_id.0 as usize];
    if !is_applicable(task, op, state) {
        return None;
    }
    let mut out = state.clone();
    let mut scratch = ApplyScratch::default();
    apply(task, op, state, &mut out, &mut scratch).then_some(out)
}

/// Index of a state in a [`StateRegistry`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(crate) struct StateId(pub u32);

const EMPTY: u32 = u32::MAX;

/// Stores each distinct state once, packed into one arena of `u64` words
/// (fact bits, then fluent values as bit patterns with `-0.0` and every
/// NaN canonicalised, so equal values hash equally).
pub(crate) struct StateRegistry {
    n_words: usize,
    n_values: usize,
    arena: Vec<u64>,
    table: Vec<u32>,
    len: u32,
}

impl StateRegistry {
    /// A registry for states of `task`.
    pub fn new(task: &Task) -> StateRegistry {
        StateRegistry {
            n_words: task.n_facts().div_ceil(64),
            n_values: task.n_fluents(),
            arena: Vec::new(),
            table: vec![EMPTY; 1024],
            len: 0,
        }
    }

    fn stride(&self) -> usize {
        self.n_words + self.n_values
    }

    /// Approximate heap bytes used.
    pub fn bytes(&self) -> usize {
        self.arena.capacity() * 8 + self.table.capacity() * 4
    }

    /// Whether `state` is stored (without storing it).
    pub(crate) fn contains(&mut self, state: &State) -> bool {
        let (start, found) = self.probe(state);
        self.arena.truncate(start);
        found.is_ok()
    }

    /// Inserts `state`; returns its id and whether it was new.
    pub fn insert(&mut self, state: &State) -> (StateId, bool) {
        let (start, found) = self.probe(state);
        let slot = match found {
            Ok(entry) => {
                self.arena.truncate(start);
                return (StateId(entry), false);
            }
            Err(slot) => slot,
        };
        let id = self.len;
        self.table[slot] = id;
        self.len += 1;
        if self.len as usize * 2 > self.table.len() {
            self.grow();
        }
        (StateId(id), true)
    }

    /// Appends `state`'s words to the arena (at the returned start) and
    /// looks them up: `Ok` with the id of the equal stored state, or `Err`
    /// with the empty slot a new one goes in. The caller keeps or
    /// truncates the appended words.
    fn probe(&mut self, state: &State) -> (usize, Result<u32, usize>) {
        let start = self.arena.len();
        self.arena.extend_from_slice(&state.bits);
        self.arena
            .extend(state.values.iter().map(|&value| canonical_bits(value)));
        let hash = hash_words(&self.arena[start..]);
        let mask = self.table.len() - 1;
        let mut slot = hash as usize & mask;
        let stride = self.stride();
        loop {
            let entry = self.table[slot];
            if entry == EMPTY {
                return (start, Err(slot));
            }
            let other = entry as usize * stride;
            if self.arena[other..other + stride] == self.arena[start..start + stride] {
                return (start, Ok(entry));
            }
            slot = (slot + 1) & mask;
        }
    }

    fn grow(&mut self) {
        let new_len = self.table.len() * 2;
        let mut table = vec![EMPTY; new_len];
        let mask = new_len - 1;
        let stride = self.stride();
        for id in 0..self.len {
            let start = id as usize * stride;
            let mut slot = hash_words(&self.arena[start..start + stride]) as usize & mask;
            while table[slot] != EMPTY {
                slot = (slot + 1) & mask;
            }
            table[slot] = id;
        }
        self.table = table;
    }

    /// Unpacks state `id` into `out` (whose vectors are resized as needed).
    pub(crate) fn get_into(&self, id: StateId, out: &mut State) {
        let start = id.0 as usize * self.stride();
        let words = &self.arena[start..start + self.stride()];
        out.bits.clear();
        out.bits.extend_from_slice(&words[..self.n_words]);
        out.values.clear();
        out.values
            .extend(words[self.n_words..].iter().map(|&it| f64::from_bits(it)));
    }
}

#[inline]
fn canonical_bits(value: f64) -> u64 {
    if value.is_nan() {
        f64::NAN.to_bits()
    } else if value == 0.0 {
        0
    } else {
        value.to_bits()
    }
}

#[inline]
fn hash_words(words: &[u64]) -> u64 {
    // FxHash-style multiply-rotate: fast, and good enough with the final
    // avalanche step for linear probing.
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &word in words {
        hash = (hash.rotate_left(5) ^ word).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
    hash ^= hash >> 33;
    hash = hash.wrapping_mul(0xff51_afd7_ed55_8ccd);
    hash ^ (hash >> 33)
}
