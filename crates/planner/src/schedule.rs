//! Temporal plans from sequential ones (temporally simple planning): each
//! step of a plan found on the compressed task becomes an interval of its
//! duration, read in the state it starts in, and starts as early as the
//! steps before it allow. A step waits for every earlier step it
//! interferes with (one writes a fact or fluent the other reads or
//! writes) to end, plus `epsilon`, VAL's separation of mutex happenings;
//! steps that do not interfere commute, so they may overlap. This is the
//! partial-order lift LPG and POPF print, and it keeps the sequential
//! plan's validity: every step sees the facts and fluents it reads exactly
//! as in the sequential run. With derived facts or trajectory constraints
//! (whose reads are not local to one step) every step waits for all
//! earlier ones.

use crate::state::{apply, ApplyScratch, State};
use crate::task::{Conjunction, Effects, FactId, FluentId, OpId, Operator, Task};

/// `(start, duration)` of each step of `ops`; `None` when the sequence is
/// not applicable from the initial state or a duration is undefined.
pub fn schedule(task: &Task, ops: &[OpId], epsilon: f64) -> Option<Vec<(f64, f64)>> {
    let mut state = State::initial(task);
    let mut next = state.clone();
    let mut scratch = ApplyScratch::default();
    let mut durations = Vec::with_capacity(ops.len());
    for op_id in ops {
        let op = &task.ops[op_id.0 as usize];
        let duration = match &op.duration {
            Some(expr) => expr.eval(&state.values),
            None => 0.0,
        };
        if !duration.is_finite() || duration < 0.0 {
            return None;
        }
        durations.push(duration);
        if !apply(task, op, &state, &mut next, &mut scratch) {
            return None;
        }
        std::mem::swap(&mut state, &mut next);
    }
    let global = !task.axioms.is_empty() || !task.monitors.is_empty();
    let footprints: Vec<Footprint> = ops
        .iter()
        .map(|it| Footprint::of(task, &task.ops[it.0 as usize]))
        .collect();
    let mut res: Vec<(f64, f64)> = Vec::with_capacity(ops.len());
    for (idx, footprint) in footprints.iter().enumerate() {
        let mut start: f64 = 0.0;
        for (earlier, other) in footprints[..idx].iter().enumerate() {
            if global || footprint.interferes(other) {
                let (other_start, other_duration) = res[earlier];
                start = start.max(other_start + other_duration + epsilon);
            }
        }
        res.push((start, durations[idx]));
    }
    Some(res)
}

/// The end of the last step.
pub fn makespan(schedule: &[(f64, f64)]) -> f64 {
    schedule
        .iter()
        .map(|(start, duration)| start + duration)
        .fold(0.0, f64::max)
}

/// What one step reads and writes, sorted.
struct Footprint {
    read_facts: Vec<FactId>,
    write_facts: Vec<FactId>,
    read_fluents: Vec<FluentId>,
    write_fluents: Vec<FluentId>,
}

impl Footprint {
    fn of(task: &Task, op: &Operator) -> Footprint {
        let mut res = Footprint {
            read_facts: Vec::new(),
            write_facts: Vec::new(),
            read_fluents: Vec::new(),
            write_fluents: Vec::new(),
        };
        res.reads(task, &op.pre);
        res.writes(&op.effects);
        res.write_facts.extend(&op.touched);
        for cond in &op.cond_effects {
            for conj in &cond.condition {
                res.reads(task, conj);
            }
            res.writes(&cond.effects);
        }
        if let Some(duration) = &op.duration {
            duration.fluents(&mut res.read_fluents);
        }
        for list in [&mut res.read_facts, &mut res.write_facts] {
            list.sort_unstable();
            list.dedup();
        }
        for list in [&mut res.read_fluents, &mut res.write_fluents] {
            list.sort_unstable();
            list.dedup();
        }
        res
    }

    fn reads(&mut self, task: &Task, conj: &Conjunction) {
        self.read_facts.extend(conj.pos.iter().chain(&conj.neg));
        for cond in &conj.num {
            task.num_conds[cond.0 as usize]
                .expr
                .fluents(&mut self.read_fluents);
        }
    }

    fn writes(&mut self, effects: &Effects) {
        self.write_facts
            .extend(effects.add.iter().chain(&effects.del));
        for effect in &effects.num {
            self.write_fluents.push(effect.target);
            effect.rhs.fluents(&mut self.read_fluents);
        }
    }

    fn interferes(&self, other: &Footprint) -> bool {
        meets(&self.write_facts, &other.write_facts)
            || meets(&self.write_facts, &other.read_facts)
            || meets(&other.write_facts, &self.read_facts)
            || meets(&self.write_fluents, &other.write_fluents)
            || meets(&self.write_fluents, &other.read_fluents)
            || meets(&other.write_fluents, &self.read_fluents)
    }
}

/// Whether two sorted lists share an element.
fn meets<T: Ord>(a: &[T], b: &[T]) -> bool {
    a.iter().any(|it| b.binary_search(it).is_ok())
}
