//! Applicable-operator generation. Each operator is indexed under one of
//! its positive precondition facts (the one with the smallest bucket so
//! far), so an expansion only looks at operators whose key fact is true.

use crate::state::{is_applicable, State};
use crate::task::{OpId, Task};

/// Finds applicable operators quickly.
pub struct SuccessorGenerator {
    /// CSR: fact -> operators keyed by it.
    by_fact: Vec<u32>,
    fact_start: Vec<u32>,
    /// Operators without positive fact preconditions.
    always: Vec<u32>,
}

impl SuccessorGenerator {
    /// Indexes the operators of `task`.
    pub fn new(task: &Task) -> SuccessorGenerator {
        let n_facts = task.n_facts();
        let mut buckets: Vec<Vec<u32>> = vec![Vec::new(); n_facts];
        let mut always = Vec::new();
        for (idx, op) in task.ops.iter().enumerate() {
            match op
                .pre
                .pos
                .iter()
                .min_by_key(|it| buckets[it.0 as usize].len())
            {
                Some(fact) => buckets[fact.0 as usize].push(idx as u32),
                None => always.push(idx as u32),
            }
        }
        let mut fact_start = Vec::with_capacity(n_facts + 1);
        let mut by_fact = Vec::new();
        fact_start.push(0);
        for bucket in buckets {
            by_fact.extend(bucket);
            fact_start.push(by_fact.len() as u32);
        }
        SuccessorGenerator {
            by_fact,
            fact_start,
            always,
        }
    }

    /// Writes the operators applicable in `state` into `out`, in a fixed
    /// order for a given state.
    pub fn applicable(&self, task: &Task, state: &State, out: &mut Vec<OpId>) {
        out.clear();
        for &op in &self.always {
            if is_applicable(task, &task.ops[op as usize], state) {
                out.push(OpId(op));
            }
        }
        for (word_idx, &word) in state.bits.iter().enumerate() {
            let mut rest = word;
            while rest != 0 {
                let bit = rest.trailing_zeros();
                rest &= rest - 1;
                let fact = word_idx * 64 + bit as usize;
                let (start, end) = (self.fact_start[fact], self.fact_start[fact + 1]);
                for &op in &self.by_fact[start as usize..end as usize] {
                    if is_applicable(task, &task.ops[op as usize], state) {
                        out.push(OpId(op));
                    }
                }
            }
        }
    }
}
