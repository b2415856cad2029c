//! Which earlier happenings of a search path a new happening must follow
//! (POPF's partial order): only those it interferes with, as `deorder`
//! judges interference, instead of every one. With a total order, an
//! action of fixed duration must end after everything the search put
//! after its start, unrelated actions of other agents included (a doorknob
//! turned for 3 while another robot moves, 1 each, on turn-and-open), and
//! the network rejects most successors on long plateaus.
//!
//! The path's validity argument is `deorder`'s: the search checks the
//! path's states in path order, and every schedule that keeps each
//! interfering pair in path order reads the same values. Here the
//! footprint is per operator rather than per happening of a found path:
//! an action's `over all` condition is read by its start and its end
//! (both know it by the running fact), and a disjunctive or numeric
//! condition's pseudo-item is that of the running fact, which every
//! operator writing something such a condition reads writes. That orders
//! at least what `deorder` orders, so `deorder`'s schedule of a found path
//! is no later.
//!
//! Interference is kept per item as groups: a run of accesses of one
//! commuting kind (reads, adds or additive changes, deletes) follows the
//! whole run before it, so a new access follows the last run when it
//! conflicts with it, else the run before that. Edges implied through
//! other happenings (each `epsilon` or more) are left out.
//!
//! With derived facts or trajectory constraints, whose reads are not
//! local, every happening follows the one before, as before.

use super::deorder::{conflict, is_complex, Access, Footprints};
use crate::fxhash::FxHashMap;
use crate::task::{Conjunction, FactId, Task};

/// One item's last two runs of accesses along a path.
#[derive(Clone, Debug, Default)]
struct Runs {
    kind: Option<Access>,
    last: Vec<u32>,
    before: Vec<u32>,
}

impl Runs {
    fn push(&mut self, idx: u32, access: Access) {
        let commutes = self.kind == Some(access) && !conflict(access, access);
        if !commutes {
            self.before = std::mem::take(&mut self.last);
            self.kind = Some(access);
        }
        self.last.push(idx);
    }

    /// The happenings a new `access` must follow.
    fn followed_by(&self, access: Access) -> &[u32] {
        match self.kind {
            None => &[],
            Some(kind) if kind == access && !conflict(kind, access) => &self.before,
            Some(_) => &self.last,
        }
    }
}

/// What one operator's happening reads and writes: `(item, access)`.
type Footprint = Box<[(u32, Access)]>;

pub(super) struct Order {
    /// Per operator its footprint; `None`: a total order.
    footprints: Option<Vec<Footprint>>,
    /// Per running fact its end operator, when it has exactly one.
    end_of: FxHashMap<FactId, Option<u32>>,
    /// Scratch: per item its slot in `runs`, or `u32::MAX`.
    slot: Vec<u32>,
    runs: Vec<Runs>,
}

impl Order {
    pub(super) fn new(task: &Task, invariant: &[Option<&[Conjunction]>]) -> Order {
        let mut end_of: FxHashMap<FactId, Option<u32>> = FxHashMap::default();
        for (idx, op) in task.ops.iter().enumerate() {
            if let Some(snap) = op.snap.as_ref().filter(|it| !it.start) {
                end_of
                    .entry(snap.running)
                    .and_modify(|it| *it = None)
                    .or_insert(Some(idx as u32));
            }
        }
        let partial = task.axioms.is_empty() && task.monitors.is_empty();
        let footprints = partial.then(|| footprints_of(task, invariant));
        let n_items = task.n_facts() * 2 + task.n_fluents();
        Order {
            footprints,
            end_of,
            slot: if partial {
                vec![u32::MAX; n_items]
            } else {
                Vec::new()
            },
            runs: Vec::new(),
        }
    }

    /// The unique end operator of the action whose running fact is
    /// `running`.
    fn end_of(&self, running: FactId) -> Option<u32> {
        self.end_of.get(&running).copied().flatten()
    }

    /// [`Order::predecessors`] of the end of the action whose running fact
    /// is `running`, started at index `start` of `path`: only its start
    /// when the end operator is not known (the end reads what the start
    /// adds).
    pub(super) fn end_predecessors(
        &mut self,
        path: &[u32],
        running: FactId,
        start: usize,
        out: &mut Vec<u32>,
    ) {
        match self.end_of(running) {
            Some(end) => self.predecessors(path, end, out),
            None => {
                out.clear();
                let last = path.len() - 1;
                out.push(if self.footprints.is_some() {
                    start
                } else {
                    last
                } as u32);
            }
        }
    }

    /// The indices in `path` (the operators of a path's happenings, in
    /// order) that a happening of `op` appended to it must follow by
    /// `epsilon`, into `out`.
    pub(super) fn predecessors(&mut self, path: &[u32], op: u32, out: &mut Vec<u32>) {
        out.clear();
        let Some(footprints) = &self.footprints else {
            if !path.is_empty() {
                out.push(path.len() as u32 - 1);
            }
            return;
        };
        let own = &footprints[op as usize];
        for (slot, &(item, _)) in own.iter().enumerate() {
            self.slot[item as usize] = slot as u32;
        }
        if self.runs.len() < own.len() {
            self.runs.resize(own.len(), Runs::default());
        }
        for runs in &mut self.runs[..own.len()] {
            *runs = Runs::default();
        }
        for (idx, &earlier) in path.iter().enumerate() {
            for &(item, access) in footprints[earlier as usize].iter() {
                let slot = self.slot[item as usize];
                if slot != u32::MAX {
                    self.runs[slot as usize].push(idx as u32, access);
                }
            }
        }
        for (slot, &(item, access)) in own.iter().enumerate() {
            self.slot[item as usize] = u32::MAX;
            out.extend_from_slice(self.runs[slot].followed_by(access));
        }
        out.sort_unstable();
        out.dedup();
    }
}

/// Every operator's footprint (see the module documentation); items are
/// facts, fluents, then one pseudo-item per running fact.
fn footprints_of(task: &Task, invariant: &[Option<&[Conjunction]>]) -> Vec<Footprint> {
    let footprints = Footprints::new(task);
    let n_plain = (task.n_facts() + task.n_fluents()) as u32;
    // Per fact or fluent: the running facts of complex invariants reading it.
    let mut pseudo_readers: FxHashMap<u32, Vec<u32>> = FxHashMap::default();
    for (running, conditions) in invariant.iter().enumerate() {
        let Some(conditions) = conditions.filter(|it| is_complex(it)) else {
            continue;
        };
        let mut items = Vec::new();
        for conj in conditions {
            footprints.read_conjunction(task, conj, &mut items);
        }
        for (item, _) in items {
            pseudo_readers
                .entry(item)
                .or_default()
                .push(n_plain + running as u32);
        }
    }
    task.ops
        .iter()
        .map(|op| {
            let own = op
                .snap
                .as_ref()
                .and_then(|snap| invariant[snap.running.0 as usize].map(|it| (snap.running, it)));
            let mut list = Vec::new();
            footprints.of_op(task, op, own.map_or(&[][..], |it| it.1), &mut list);
            let written: Vec<u32> = list
                .iter()
                .filter(|it| it.1 != Access::Read)
                .flat_map(|it| pseudo_readers.get(&it.0).into_iter().flatten().copied())
                .collect();
            for pseudo in written {
                Footprints::touch(&mut list, pseudo, Access::Other);
            }
            if let Some((running, _)) = own.filter(|it| is_complex(it.1)) {
                Footprints::touch(&mut list, n_plain + running.0, Access::Other);
            }
            list.into_boxed_slice()
        })
        .collect()
}
