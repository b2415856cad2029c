//! The earliest schedule of a found path (a *deordering*, as in
//! Bäckström's lifting of total orders to partial ones). The search's
//! network keeps every happening `epsilon` after the one before, so
//! happenings of unrelated actions wait for each other; here only the
//! orderings the path's validity needs are kept, and each happening
//! takes the earliest time they allow.
//!
//! Two happenings keep their path order, `epsilon` apart, when they
//! interfere as VAL judges happenings of one set (`validate/footprint.rs`):
//! one writes a fact the other reads, they write a fact in opposite
//! directions, one writes a fluent the other reads, or both write a
//! fluent not both by `increase`/`decrease`. Every other pair commutes and
//! may share a time. This keeps the path valid: every reader of a fact
//! or fluent has the same writers before it as in the path, in the same
//! order where their writes differ, so it reads the same values, and the
//! final state is the path's.
//!
//! An `over all` condition is read by its action's start and end, so
//! every writer of what it reads stays before the start, inside the
//! interval, or after the end, as in the path. For a conjunction of facts
//! that suffices: a writer inside the interval left the fact as the
//! condition needs it (the search checks every state of the interval), and
//! the writers inside stay ordered where they disagree. A disjunction or a
//! numeric condition depends on how writes of different facts, or
//! commuting increases, interleave, so its writers keep their path order
//! among themselves too (they all write one pseudo-item of the condition).
//!
//! Duration bounds and timed literals' times are kept. The path's own
//! times satisfy this network (they satisfy a stronger one), so it is
//! consistent, and its earliest solution is no later, happening by
//! happening, than the path's: the makespan can only shrink. With derived
//! facts or trajectory constraints, whose reads are not local, nothing is
//! deordered.

use super::Happening;
use crate::fxhash::FxHashMap;
use crate::task::{Conjunction, Effects, FactId, Operator, Task};
use pddl_parse::ast::AssignOp;

/// How a happening touches an item (a fact, a fluent, or an `over all`
/// condition's pseudo-item).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Access {
    Read,
    /// A fact added, or a fluent changed by `increase`/`decrease`: writes
    /// of the same kind commute.
    AddOrAdditive,
    /// A fact deleted: deletes commute with each other.
    Delete,
    /// Any other write (a fact both added and deleted, an assignment, a
    /// pseudo-item): interferes with every other access.
    Other,
}

pub(super) fn conflict(earlier: Access, later: Access) -> bool {
    use Access::*;
    !matches!(
        (earlier, later),
        (Read, Read) | (AddOrAdditive, AddOrAdditive) | (Delete, Delete)
    )
}

/// Items are numbered facts first, then fluents, then pseudo-items.
pub(super) struct Footprints {
    pub n_facts: usize,
    pub n_fluents: usize,
    /// Per happening: `(item, access)`, one entry per item.
    of: Vec<Vec<(u32, Access)>>,
}

impl Footprints {
    pub(super) fn new(task: &Task) -> Footprints {
        Footprints {
            n_facts: task.n_facts(),
            n_fluents: task.n_fluents(),
            of: Vec::new(),
        }
    }

    pub(super) fn fluent(&self, fluent: u32) -> u32 {
        (self.n_facts as u32) + fluent
    }

    /// Records `access` to `item`; two different accesses of one item by
    /// one happening (a read and a write, an add and a delete) join as
    /// `Other`: a fact read and deleted conflicts with another delete too.
    pub(super) fn touch(list: &mut Vec<(u32, Access)>, item: u32, access: Access) {
        match list.iter_mut().find(|it| it.0 == item) {
            Some(entry) if entry.1 != access => entry.1 = Access::Other,
            Some(_) => {}
            None => list.push((item, access)),
        }
    }

    pub(super) fn read_conjunction(
        &self,
        task: &Task,
        conj: &Conjunction,
        list: &mut Vec<(u32, Access)>,
    ) {
        for fact in conj.pos.iter().chain(&conj.neg) {
            Self::touch(list, fact.0, Access::Read);
        }
        let mut fluents = Vec::new();
        for cond in &conj.num {
            task.num_conds[cond.0 as usize].expr.fluents(&mut fluents);
        }
        for fluent in fluents {
            Self::touch(list, self.fluent(fluent.0), Access::Read);
        }
    }

    fn write_effects(&self, effects: &Effects, list: &mut Vec<(u32, Access)>) {
        let mut fluents = Vec::new();
        for effect in &effects.num {
            effect.rhs.fluents(&mut fluents);
        }
        for fluent in fluents {
            Self::touch(list, self.fluent(fluent.0), Access::Read);
        }
        for fact in &effects.add {
            let access = if effects.del.contains(fact) {
                Access::Other
            } else {
                Access::AddOrAdditive
            };
            Self::touch(list, fact.0, access);
        }
        for fact in effects.del.iter().filter(|it| !effects.add.contains(it)) {
            Self::touch(list, fact.0, Access::Delete);
        }
        for effect in &effects.num {
            let access = match effect.op {
                AssignOp::Increase | AssignOp::Decrease => Access::AddOrAdditive,
                _ => Access::Other,
            };
            Self::touch(list, self.fluent(effect.target.0), access);
        }
    }

    /// What a happening of `op` reads and writes of facts and fluents,
    /// with `invariant` the `over all` condition of its action (read by
    /// its start and its end), pseudo-items aside.
    pub(super) fn of_op(
        &self,
        task: &Task,
        op: &Operator,
        invariant: &[Conjunction],
        list: &mut Vec<(u32, Access)>,
    ) {
        self.read_conjunction(task, &op.pre, list);
        for cond in &op.cond_effects {
            for conj in &cond.condition {
                self.read_conjunction(task, conj, list);
            }
        }
        // Commuting writes commute only when they do not read the state
        // they change: a conditional effect fires depending on its
        // condition, which is read (above) before it is written.
        self.write_effects(&op.effects, list);
        // Written with no net effect (see `Operator::touched`): a write
        // of unknown direction.
        let net = |fact: &FactId| op.effects.add.contains(fact) || op.effects.del.contains(fact);
        for fact in op.touched.iter().filter(|it| !net(it)) {
            Self::touch(list, fact.0, Access::Other);
        }
        for cond in &op.cond_effects {
            self.write_effects(&cond.effects, list);
        }
        if let Some(snap) = op.snap.as_ref().filter(|it| it.start) {
            let mut fluents = Vec::new();
            for bound in [&snap.lower, &snap.upper].into_iter().flatten() {
                bound.fluents(&mut fluents);
            }
            for fluent in fluents {
                Self::touch(list, self.fluent(fluent.0), Access::Read);
            }
        }
        for conj in invariant {
            self.read_conjunction(task, conj, list);
        }
    }
}

/// Whether an `over all` condition depends on how writes of different
/// items interleave (a disjunction, or a numeric condition): then its
/// writers keep their path order among themselves (a pseudo-item).
pub(super) fn is_complex(invariant: &[Conjunction]) -> bool {
    invariant.len() > 1 || invariant.iter().any(|it| !it.num.is_empty())
}

/// The earliest times of `happenings` (a path the search found, in its
/// order) under only the orderings its validity needs (see the module
/// documentation); `None` when nothing may be deordered or the network
/// does not settle (then the path's own times stand).
pub(crate) fn reschedule(task: &Task, happenings: &[Happening], epsilon: f64) -> Option<Vec<f64>> {
    if !task.axioms.is_empty() || !task.monitors.is_empty() {
        return None;
    }
    let n = happenings.len();
    let mut footprints = Footprints::new(task);
    // Each end's start (path index), and the duration bounds.
    let mut partner: Vec<Option<usize>> = vec![None; n];
    let mut open_starts: FxHashMap<FactId, usize> = FxHashMap::default();
    // The pseudo-item of each start's disjunctive or numeric invariant,
    // and per fact or fluent the pseudo-items whose conditions read it.
    let mut pseudo_of_start: FxHashMap<usize, u32> = FxHashMap::default();
    let mut pseudo_readers: FxHashMap<u32, Vec<u32>> = FxHashMap::default();
    let n_plain = (footprints.n_facts + footprints.n_fluents) as u32;
    for (idx, happening) in happenings.iter().enumerate() {
        let op = &task.ops[happening.op.0 as usize];
        let mut list = Vec::new();
        if let Some(snap) = &op.snap {
            let invariant_start = if snap.start {
                open_starts.insert(snap.running, idx);
                Some(idx)
            } else {
                let start = open_starts.remove(&snap.running);
                partner[idx] = start;
                start
            };
            let invariant = invariant_start.map_or(&[][..], |start| {
                let start_op = &task.ops[happenings[start].op.0 as usize];
                start_op
                    .snap
                    .as_ref()
                    .map_or(&[][..], |it| it.invariant.as_slice())
            });
            footprints.of_op(task, op, invariant, &mut list);
            if let Some(start) = invariant_start {
                if is_complex(invariant) {
                    let next = n_plain + pseudo_of_start.len() as u32;
                    let pseudo = *pseudo_of_start.entry(start).or_insert(next);
                    Footprints::touch(&mut list, pseudo, Access::Other);
                    if snap.start {
                        let mut items = Vec::new();
                        for conj in invariant {
                            footprints.read_conjunction(task, conj, &mut items);
                        }
                        for (item, _) in items {
                            pseudo_readers.entry(item).or_default().push(pseudo);
                        }
                    }
                }
            }
        } else {
            footprints.of_op(task, op, &[], &mut list);
        }
        footprints.of.push(list);
    }
    // Writers of what a complex invariant reads write its pseudo-item.
    if !pseudo_readers.is_empty() {
        for list in &mut footprints.of {
            let written: Vec<u32> = list
                .iter()
                .filter(|it| it.1 != Access::Read && it.0 < n_plain)
                .flat_map(|it| pseudo_readers.get(&it.0).into_iter().flatten().copied())
                .collect();
            for pseudo in written {
                Footprints::touch(list, pseudo, Access::Other);
            }
        }
    }
    // The predecessors each happening must follow by `epsilon`.
    let mut history: FxHashMap<u32, Vec<(u32, Access)>> = FxHashMap::default();
    let mut predecessors: Vec<Vec<u32>> = Vec::with_capacity(n);
    let mut seen_by: Vec<u32> = vec![u32::MAX; n];
    for (idx, list) in footprints.of.iter().enumerate() {
        let mut preds = Vec::new();
        for &(item, access) in list {
            if let Some(earlier) = history.get(&item) {
                for &(other, other_access) in earlier {
                    if seen_by[other as usize] != idx as u32 && conflict(other_access, access) {
                        seen_by[other as usize] = idx as u32;
                        preds.push(other);
                    }
                }
            }
        }
        for &(item, access) in list {
            history.entry(item).or_default().push((idx as u32, access));
        }
        predecessors.push(preds);
    }
    let bounds: Vec<(f64, f64)> = happenings.iter().map(|it| (it.lower, it.upper)).collect();
    let fixed: Vec<Option<f64>> = happenings
        .iter()
        .map(|it| task.ops[it.op.0 as usize].at)
        .collect();
    earliest(&predecessors, &partner, &bounds, &fixed, epsilon)
}

/// How much a time may grow within one pass before it counts as growing.
const SLACK: f64 = 1e-9;

/// The least times with every happening `epsilon` after its
/// `predecessors` (all earlier in the path), each end within its start's
/// `bounds`, fixed happenings at their times; `None` when that does not
/// settle within a pass per happening (a positive cycle).
fn earliest(
    predecessors: &[Vec<u32>],
    partner: &[Option<usize>],
    bounds: &[(f64, f64)],
    fixed: &[Option<f64>],
    epsilon: f64,
) -> Option<Vec<f64>> {
    let n = predecessors.len();
    let mut times = vec![0.0f64; n];
    for _ in 0..=n + 1 {
        let mut changed = false;
        for idx in 0..n {
            let mut time = times[idx];
            for &pred in &predecessors[idx] {
                time = time.max(times[pred as usize] + epsilon);
            }
            if let Some(at) = fixed[idx] {
                time = time.max(at);
            }
            if let Some(start) = partner[idx] {
                time = time.max(times[start] + bounds[start].0);
            }
            if time > times[idx] + SLACK {
                times[idx] = time;
                changed = true;
            }
        }
        for idx in 0..n {
            if let Some(at) = fixed[idx] {
                if times[idx] > at + SLACK {
                    return None;
                }
            }
            if let Some(start) = partner[idx] {
                let needed = times[idx] - bounds[start].1;
                if needed > times[start] + SLACK {
                    times[start] = needed;
                    changed = true;
                }
            }
        }
        if !changed {
            return Some(times);
        }
    }
    None
}
