//! Derived predicates (PDDL 2.2 axioms) in the validator. After a state is
//! built (the initial one, or a step's successor) every derived atom is
//! recomputed from the basic atoms: the rules run stratum by stratum, each
//! stratum to its fixpoint, so a rule that reads a derived predicate
//! negated sees it complete. Stratification is by predicate: a predicate
//! read negated by a rule sits in a strictly lower stratum than the rule's
//! head; a cycle through negation is refused.

use std::collections::{HashMap, HashSet};

use pddl_parse::ast::{self, Gd, GdKind};

use super::eval::{self, EvalError};
use super::state::{GroundAtom, State};
use super::world::{Bindings, World};

/// The rules of a domain's derived predicates, in strata: computed once per
/// [`World`], used in every state.
#[derive(Clone, Debug, Default)]
pub(crate) struct Axioms<'a> {
    /// The rules of each stratum, lowest first.
    layers: Vec<Vec<&'a ast::Derived>>,
    /// Every derived predicate (lower case).
    predicates: HashSet<String>,
}

impl<'a> Axioms<'a> {
    /// The stratified rules of `domain`; `Err` for a cycle through negation.
    pub(crate) fn of(domain: &'a ast::Domain) -> Result<Axioms<'a>, EvalError> {
        let rules: Vec<&ast::Derived> = domain
            .structures
            .iter()
            .filter_map(|it| match it {
                ast::Structure::Derived(rule) => Some(rule),
                _ => None,
            })
            .collect();
        let strata = strata(&rules)?;
        let top = strata.values().copied().max().map_or(0, |it| it + 1);
        let mut layers = vec![Vec::new(); top];
        for rule in rules {
            layers[strata[&*rule.head.name.key()]].push(rule);
        }
        Ok(Axioms {
            layers,
            predicates: strata.into_keys().collect(),
        })
    }

    /// Whether `predicate` (lower case) is derived.
    pub(crate) fn is_derived(&self, predicate: &str) -> bool {
        self.predicates.contains(predicate)
    }

    /// Every rule, lowest stratum first.
    pub(crate) fn rules(&self) -> impl Iterator<Item = &'a ast::Derived> + '_ {
        self.layers.iter().flatten().copied()
    }
}

/// Replaces the derived atoms of `state` by those its rules derive.
pub(crate) fn close(world: &World<'_>, state: &mut State) -> Result<(), EvalError> {
    let axioms = world.axioms.as_ref().map_err(Clone::clone)?;
    if axioms.layers.is_empty() {
        return Ok(());
    }
    let stale: Vec<GroundAtom> = state
        .atoms()
        .filter(|atom| axioms.predicates.contains(&atom.name))
        .cloned()
        .collect();
    for atom in &stale {
        state.remove_atom(atom);
    }
    for layer in &axioms.layers {
        // Within a stratum rules read each other's heads only positively,
        // so the fixpoint is monotone and an atom may be added the moment
        // it is derived: later rules of the same round already see it,
        // which takes a chain of n derivations in far fewer than n rounds
        // (PSR's `updated` and `fed` chains took seconds per state).
        loop {
            let mut changed = false;
            for rule in layer {
                let candidates = super::witness::candidates(
                    world,
                    state,
                    &rule.head.params,
                    &rule.body,
                    &Bindings::default(),
                );
                for bindings in candidates {
                    let args: Vec<&str> = rule
                        .head
                        .params
                        .iter()
                        .map(|param| bindings.get(&param.name.key()).unwrap_or_default())
                        .collect();
                    let head = GroundAtom::new(&rule.head.name.text, &args);
                    if !state.contains(&head)
                        && eval::truth(world, state, &rule.body, &bindings)?.is_true()
                    {
                        state.insert_atom(head);
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
    }
    Ok(())
}

/// The stratum of each derived predicate (lower-case name).
fn strata(rules: &[&ast::Derived]) -> Result<HashMap<String, usize>, EvalError> {
    let mut strata: HashMap<String, usize> = rules
        .iter()
        .map(|rule| (rule.head.name.key().into_owned(), 0))
        .collect();
    let mut reads = Vec::new();
    // Every pass raises at least one stratum; more passes than predicates
    // means a cycle through negation.
    for _ in 0..=strata.len() {
        let mut changed = false;
        for rule in rules {
            reads.clear();
            predicate_reads(&rule.body, true, &mut reads);
            let head = rule.head.name.key().into_owned();
            for (predicate, positive) in &reads {
                let Some(&below) = strata.get(predicate) else {
                    continue;
                };
                let needed = if *positive { below } else { below + 1 };
                if strata[&*head] < needed {
                    strata.insert(head.clone(), needed);
                    changed = true;
                }
            }
        }
        if !changed {
            return Ok(strata);
        }
    }
    Err(EvalError::Unsupported(
        "derived predicates defined through their own negation".to_string(),
    ))
}

/// Each predicate `gd` reads, with whether it is read positively.
fn predicate_reads(gd: &Gd, positive: bool, out: &mut Vec<(String, bool)>) {
    match &gd.kind {
        GdKind::Atom(atom) => out.push((atom.predicate.key().into_owned(), positive)),
        GdKind::Not(inner) => predicate_reads(inner, !positive, out),
        GdKind::And(list) | GdKind::Or(list) => list
            .iter()
            .for_each(|it| predicate_reads(it, positive, out)),
        GdKind::Imply(a, b) => {
            predicate_reads(a, !positive, out);
            predicate_reads(b, positive, out);
        }
        GdKind::Exists(_, body) | GdKind::Forall(_, body) => predicate_reads(body, positive, out),
        GdKind::Preference(_, inner) | GdKind::Timed(_, inner) => {
            predicate_reads(inner, positive, out)
        }
        GdKind::Modal(_, _, list) => list
            .iter()
            .for_each(|it| predicate_reads(it, positive, out)),
        GdKind::Compare(..) => {}
    }
}
