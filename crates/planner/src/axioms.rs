//! Ground axioms: the rules of derived predicates (PDDL 2.2 `:derived`)
//! and the auxiliary facts that stand for large disjunctions. A derived
//! fact is never set by an operator; after every state is built, all
//! derived facts are cleared and recomputed from the basic ones.
//!
//! Rules are stratified on the ground facts: a rule whose body reads a
//! derived fact negated sits in a strictly higher stratum than that
//! fact's rules, so when a stratum is evaluated every negated fact it reads
//! is final. Within a stratum the rules are positive in each other and
//! reach their least fixpoint by counting, as Fast Downward's axiom
//! evaluator does: each rule waits for its same-stratum body facts, and
//! its head is derived when the last of them is.

use crate::state::{has_bit as has, set_bit};
use crate::task::{Conjunction, FactId, NumCond};

/// `head <- body`.
#[derive(Clone, Debug, PartialEq)]
pub struct Axiom {
    /// The derived fact.
    pub head: FactId,
    /// When it holds (any number of rules may share a head: a
    /// disjunction).
    pub body: Conjunction,
}

/// Why a set of rules cannot be evaluated stratum by stratum.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NegativeCycle {
    /// A fact that depends on its own negation.
    pub fact: FactId,
}

/// The stratified rules of a task, indexed for evaluation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Axioms {
    /// Rules, lowest stratum first.
    rules: Vec<Axiom>,
    /// `rules[strata[i]..strata[i + 1]]` is stratum `i`.
    strata: Vec<u32>,
    /// Every derived fact (cleared before each evaluation).
    derived: Vec<FactId>,
    /// Per fact: its stratum (`BASIC` for a fact no rule derives).
    fact_stratum: Vec<u32>,
    /// Per rule: how many distinct body facts it waits for in its own
    /// stratum.
    waits_for: Vec<u32>,
    /// CSR: fact -> rules of the fact's stratum waiting for it.
    waiters: Vec<u32>,
    waiter_start: Vec<u32>,
}

/// Reusable space for [`Axioms::close`].
#[derive(Clone, Debug, Default)]
pub struct AxiomScratch {
    missing: Vec<u32>,
    queue: Vec<u32>,
}

const BLOCKED: u32 = u32::MAX;
const BASIC: u32 = u32::MAX;

impl Axioms {
    /// Stratifies `rules` over facts `0..n_facts`.
    pub fn new(rules: Vec<Axiom>, n_facts: usize) -> Result<Axioms, NegativeCycle> {
        if rules.is_empty() {
            return Ok(Axioms::default());
        }
        let mut is_derived = vec![false; n_facts];
        for rule in &rules {
            is_derived[rule.head.0 as usize] = true;
        }
        let stratum = strata(&rules, &is_derived, n_facts)?;
        let mut order: Vec<usize> = (0..rules.len()).collect();
        order.sort_by_key(|&idx| stratum[rules[idx].head.0 as usize]);
        let mut slots: Vec<Option<Axiom>> = rules.into_iter().map(Some).collect();
        let rules: Vec<Axiom> = order
            .iter()
            .map(|&idx| slots[idx].take().expect("each rule once"))
            .collect();
        let top = rules
            .last()
            .map_or(0, |it| stratum[it.head.0 as usize] as usize + 1);
        let mut strata = vec![0u32; top + 1];
        for rule in &rules {
            strata[stratum[rule.head.0 as usize] as usize + 1] += 1;
        }
        for idx in 1..strata.len() {
            strata[idx] += strata[idx - 1];
        }
        let mut derived: Vec<FactId> = rules.iter().map(|it| it.head).collect();
        derived.sort_unstable();
        derived.dedup();
        // Same-stratum positive body facts: the ones a rule waits for.
        let mut waits_for = Vec::with_capacity(rules.len());
        let mut pairs: Vec<(u32, u32)> = Vec::new();
        for (idx, rule) in rules.iter().enumerate() {
            let own = stratum[rule.head.0 as usize];
            let mut facts: Vec<u32> = rule
                .body
                .pos
                .iter()
                .filter(|it| is_derived[it.0 as usize] && stratum[it.0 as usize] == own)
                .map(|it| it.0)
                .collect();
            facts.sort_unstable();
            facts.dedup();
            waits_for.push(facts.len() as u32);
            pairs.extend(facts.into_iter().map(|fact| (fact, idx as u32)));
        }
        pairs.sort_unstable();
        let mut waiter_start = vec![0u32; n_facts + 1];
        for &(fact, _) in &pairs {
            waiter_start[fact as usize + 1] += 1;
        }
        for idx in 1..waiter_start.len() {
            waiter_start[idx] += waiter_start[idx - 1];
        }
        let fact_stratum = (0..n_facts)
            .map(|fact| {
                if is_derived[fact] {
                    stratum[fact]
                } else {
                    BASIC
                }
            })
            .collect();
        Ok(Axioms {
            rules,
            strata,
            derived,
            fact_stratum,
            waits_for,
            waiters: pairs.into_iter().map(|it| it.1).collect(),
            waiter_start,
        })
    }

    /// Whether there is no rule.
    pub fn is_empty(&self) -> bool {
        self.rules.is_empty()
    }

    /// The rules, lowest stratum first.
    pub fn rules(&self) -> &[Axiom] {
        &self.rules
    }

    /// The derived facts, sorted.
    pub fn derived(&self) -> &[FactId] {
        &self.derived
    }

    /// Number of strata.
    pub fn n_strata(&self) -> usize {
        self.strata.len().saturating_sub(1)
    }

    /// Recomputes every derived fact of `bits` from the basic facts and
    /// `values`.
    pub fn close(
        &self,
        num_conds: &[NumCond],
        bits: &mut [u64],
        values: &[f64],
        scratch: &mut AxiomScratch,
    ) {
        if self.rules.is_empty() {
            return;
        }
        for fact in &self.derived {
            set_bit(bits, fact.0, false);
        }
        scratch.missing.clear();
        scratch.missing.extend_from_slice(&self.waits_for);
        for (level, layer) in self.strata.windows(2).enumerate() {
            let (start, end) = (layer[0] as usize, layer[1] as usize);
            let level = level as u32;
            scratch.queue.clear();
            for idx in start..end {
                let rule = &self.rules[idx];
                // Everything but the same-stratum facts is final already;
                // those are still false, and counted in `missing`.
                let ready = rule
                    .body
                    .pos
                    .iter()
                    .all(|it| has(bits, it.0) || self.fact_stratum[it.0 as usize] == level)
                    && rule.body.neg.iter().all(|it| !has(bits, it.0))
                    && rule
                        .body
                        .num
                        .iter()
                        .all(|it| num_conds[it.0 as usize].holds(values));
                if !ready {
                    scratch.missing[idx] = BLOCKED;
                } else if scratch.missing[idx] == 0 {
                    scratch.queue.push(rule.head.0);
                }
            }
            while let Some(fact) = scratch.queue.pop() {
                if has(bits, fact) {
                    continue;
                }
                set_bit(bits, fact, true);
                let (from, to) = (
                    self.waiter_start[fact as usize] as usize,
                    self.waiter_start[fact as usize + 1] as usize,
                );
                for &waiter in &self.waiters[from..to] {
                    let missing = &mut scratch.missing[waiter as usize];
                    if *missing != BLOCKED {
                        *missing -= 1;
                        if *missing == 0 {
                            scratch.queue.push(self.rules[waiter as usize].head.0);
                        }
                    }
                }
            }
        }
    }
}

/// The stratum of every derived fact: the least numbering in which a
/// positive dependency never goes down and a negative one always goes up.
/// Strongly connected components (Tarjan, iterative) of the dependency
/// graph are numbered in topological order; a negative edge inside one is
/// a cycle through negation.
fn strata(rules: &[Axiom], is_derived: &[bool], n_facts: usize) -> Result<Vec<u32>, NegativeCycle> {
    // Edges head -> body fact (derived ones only), with their sign.
    let mut edges: Vec<(u32, u32, bool)> = Vec::new();
    for rule in rules {
        for fact in &rule.body.pos {
            if is_derived[fact.0 as usize] {
                edges.push((rule.head.0, fact.0, true));
            }
        }
        for fact in &rule.body.neg {
            if is_derived[fact.0 as usize] {
                edges.push((rule.head.0, fact.0, false));
            }
        }
    }
    edges.sort_unstable();
    edges.dedup();
    let mut start = vec![0u32; n_facts + 1];
    for &(from, _, _) in &edges {
        start[from as usize + 1] += 1;
    }
    for idx in 1..start.len() {
        start[idx] += start[idx - 1];
    }
    let successors =
        |node: u32| &edges[start[node as usize] as usize..start[node as usize + 1] as usize];
    let component = tarjan(n_facts, is_derived, &|node| {
        successors(node).iter().map(|it| it.1).collect()
    });
    // Components come out dependencies first, so one pass in that order
    // settles each stratum after those it reads.
    let n_components = component
        .iter()
        .filter(|it| **it != u32::MAX)
        .max()
        .map_or(0, |it| it + 1);
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); n_components as usize];
    for (fact, &comp) in component.iter().enumerate() {
        if comp != u32::MAX {
            members[comp as usize].push(fact as u32);
        }
    }
    let mut stratum = vec![0u32; n_facts];
    for list in &members {
        let mut level = 0;
        for &fact in list {
            for &(_, body, positive) in successors(fact) {
                let same = component[body as usize] == component[fact as usize];
                if same && !positive {
                    return Err(NegativeCycle { fact: FactId(fact) });
                }
                if !same {
                    level = level.max(stratum[body as usize] + u32::from(!positive));
                }
            }
        }
        for &fact in list {
            stratum[fact as usize] = level;
        }
    }
    Ok(stratum)
}

/// Strongly connected components of the nodes with `include[node]`,
/// numbered so that a component's successors have smaller numbers
/// (`u32::MAX` for excluded nodes). Iterative, so deep chains of derived
/// facts cannot overflow the stack.
fn tarjan(n: usize, include: &[bool], successors: &dyn Fn(u32) -> Vec<u32>) -> Vec<u32> {
    const UNSEEN: u32 = u32::MAX;
    let mut index = vec![UNSEEN; n];
    let mut low = vec![0u32; n];
    let mut on_stack = vec![false; n];
    let mut component = vec![UNSEEN; n];
    let mut stack: Vec<u32> = Vec::new();
    let mut next_index = 0u32;
    let mut next_component = 0u32;
    // (node, its successors, position of the next one to visit)
    let mut calls: Vec<(u32, Vec<u32>, usize)> = Vec::new();
    for root in 0..n as u32 {
        if !include[root as usize] || index[root as usize] != UNSEEN {
            continue;
        }
        index[root as usize] = next_index;
        low[root as usize] = next_index;
        next_index += 1;
        stack.push(root);
        on_stack[root as usize] = true;
        calls.push((root, successors(root), 0));
        while let Some((node, succ, pos)) = calls.last_mut() {
            let node = *node;
            if *pos < succ.len() {
                let next = succ[*pos];
                *pos += 1;
                if index[next as usize] == UNSEEN {
                    index[next as usize] = next_index;
                    low[next as usize] = next_index;
                    next_index += 1;
                    stack.push(next);
                    on_stack[next as usize] = true;
                    let next_succ = successors(next);
                    calls.push((next, next_succ, 0));
                } else if on_stack[next as usize] {
                    low[node as usize] = low[node as usize].min(index[next as usize]);
                }
                continue;
            }
            calls.pop();
            if let Some((parent, _, _)) = calls.last() {
                low[*parent as usize] = low[*parent as usize].min(low[node as usize]);
            }
            if low[node as usize] == index[node as usize] {
                while let Some(member) = stack.pop() {
                    on_stack[member as usize] = false;
                    component[member as usize] = next_component;
                    if member == node {
                        break;
                    }
                }
                next_component += 1;
            }
        }
    }
    component
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rule(head: u32, pos: &[u32], neg: &[u32]) -> Axiom {
        Axiom {
            head: FactId(head),
            body: Conjunction {
                pos: pos.iter().map(|&it| FactId(it)).collect(),
                neg: neg.iter().map(|&it| FactId(it)).collect(),
                num: Vec::new(),
            },
        }
    }

    fn closed(axioms: &Axioms, true_facts: &[u32]) -> Vec<u32> {
        let mut bits = vec![0u64; 2];
        for &fact in true_facts {
            bits[fact as usize / 64] |= 1 << (fact % 64);
        }
        axioms.close(&[], &mut bits, &[], &mut AxiomScratch::default());
        (0..128).filter(|&it| has(&bits, it)).collect()
    }

    #[test]
    fn a_transitive_closure_reaches_its_fixpoint_whatever_the_rule_order() {
        // Facts 0-2: edges a-b, b-c, c-d. Facts 10-15: reach(x, y).
        // reach(a,b) <- e(a,b); reach(a,c) <- e(a,b), reach(b,c); ...
        let rules = vec![
            rule(12, &[0, 14], &[]), // reach(a,d) <- e(a,b), reach(b,d)
            rule(14, &[1, 15], &[]), // reach(b,d) <- e(b,c), reach(c,d)
            rule(15, &[2], &[]),     // reach(c,d) <- e(c,d)
            rule(10, &[0], &[]),     // reach(a,b) <- e(a,b)
        ];
        let axioms = Axioms::new(rules, 128).unwrap();
        assert_eq!(axioms.n_strata(), 1);
        assert_eq!(closed(&axioms, &[0, 1, 2]), [0, 1, 2, 10, 12, 14, 15]);
        // Without the middle edge, a no longer reaches d.
        assert_eq!(closed(&axioms, &[0, 2]), [0, 2, 10, 15]);
    }

    #[test]
    fn a_negated_derived_fact_is_read_once_it_is_complete() {
        // 20 <- 0; 21 <- not 20; 22 <- 21, not 1.
        let rules = vec![
            rule(22, &[21], &[1]),
            rule(21, &[], &[20]),
            rule(20, &[0], &[]),
        ];
        let axioms = Axioms::new(rules, 128).unwrap();
        assert_eq!(axioms.n_strata(), 2);
        assert_eq!(closed(&axioms, &[0]), [0, 20]);
        assert_eq!(closed(&axioms, &[]), [21, 22]);
        assert_eq!(closed(&axioms, &[1]), [1, 21]);
    }

    #[test]
    fn stale_derived_facts_are_cleared() {
        let axioms = Axioms::new(vec![rule(5, &[0], &[])], 128).unwrap();
        assert_eq!(closed(&axioms, &[5]), Vec::<u32>::new());
    }

    #[test]
    fn a_fact_defined_through_its_own_negation_is_refused() {
        let rules = vec![rule(1, &[], &[2]), rule(2, &[1], &[])];
        let cycle = Axioms::new(rules, 8).unwrap_err();
        assert!([FactId(1), FactId(2)].contains(&cycle.fact));
    }
}
