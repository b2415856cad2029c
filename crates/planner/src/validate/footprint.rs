//! What a happening reads and writes, to decide whether two happenings of
//! one happening set interfere (VAL's mutex rule, PDDL 2.1's
//! non-interference).
//!
//! Two happenings interfere when one writes what the other reads or writes:
//! an atom one adds and the other deletes; an atom one adds or deletes and
//! the other reads (in a condition, positively or negated, or in a `when`
//! condition); a fluent one changes and the other reads (in a condition or
//! a right-hand side); a fluent both change, unless both only `increase`
//! or `decrease` it (those commute). Both adding, or both deleting, one
//! atom is fine, as in VAL.
//!
//! Reads are ground: quantifiers are expanded over their objects. A read
//! of a derived atom counts as a read of every atom and fluent of the
//! predicates and functions its rules depend on, directly or through
//! other derived predicates: coarser than the rules themselves, so it may
//! call two happenings interfering that touch different instances.
//! `over all` conditions are no reads of a happening: they are checked in
//! the states strictly inside the interval, which a simultaneous change
//! shows up in.

use std::collections::{BTreeMap, BTreeSet, HashMap};

use pddl_parse::ast::{self, AssignOp, EffectKind, Gd, GdKind, NumExpr, NumExprKind};

use super::apply::EffectRecord;
use super::eval;
use super::state::{GroundAtom, State};
use super::world::{Bindings, World};

/// The atoms and fluents one happening reads and writes.
#[derive(Clone, Debug, Default)]
pub(super) struct Footprint {
    read_atoms: BTreeSet<GroundAtom>,
    read_fluents: BTreeSet<GroundAtom>,
    /// Derived predicates read (lower case).
    read_derived: BTreeSet<String>,
    adds: BTreeSet<GroundAtom>,
    deletes: BTreeSet<GroundAtom>,
    /// Each fluent written, with whether every write is an `increase` or
    /// `decrease`.
    writes: BTreeMap<GroundAtom, bool>,
}

impl Footprint {
    /// Adds what `record` writes.
    pub(super) fn add_writes(&mut self, record: &EffectRecord) {
        self.adds.extend(record.adds.iter().cloned());
        self.deletes.extend(record.deletes.iter().cloned());
        for (fluent, op, _) in &record.updates {
            let additive = matches!(op, AssignOp::Increase | AssignOp::Decrease);
            let entry = self.writes.entry(fluent.clone()).or_insert(additive);
            *entry &= additive;
        }
    }

    /// Adds every atom and fluent `gd` reads under `bindings`.
    pub(super) fn add_condition(&mut self, world: &World<'_>, gd: &Gd, bindings: &Bindings) {
        match &gd.kind {
            GdKind::Atom(atom) if atom.predicate.is("=") => {}
            GdKind::Atom(atom) => {
                // An atom that cannot be grounded is refused when evaluated.
                let Ok(ground) = eval::ground_atom(atom, bindings) else {
                    return;
                };
                let is_derived = world
                    .axioms
                    .as_ref()
                    .is_ok_and(|it| it.is_derived(&ground.name));
                if is_derived {
                    self.read_derived.insert(ground.name);
                } else {
                    self.read_atoms.insert(ground);
                }
            }
            GdKind::Not(inner) | GdKind::Preference(_, inner) | GdKind::Timed(_, inner) => {
                self.add_condition(world, inner, bindings)
            }
            GdKind::And(parts) | GdKind::Or(parts) | GdKind::Modal(_, _, parts) => {
                for part in parts {
                    self.add_condition(world, part, bindings);
                }
            }
            GdKind::Imply(antecedent, consequent) => {
                self.add_condition(world, antecedent, bindings);
                self.add_condition(world, consequent, bindings);
            }
            GdKind::Exists(variables, body) | GdKind::Forall(variables, body) => {
                for instance in world.instantiations(variables, bindings) {
                    self.add_condition(world, body, &instance);
                }
            }
            GdKind::Compare(_, lhs, rhs) => {
                self.add_expression(lhs, bindings);
                self.add_expression(rhs, bindings);
            }
        }
    }

    /// Adds what `effect` reads in `state`: the conditions of its `when`s,
    /// and the right-hand sides of the parts that happen.
    pub(super) fn add_effect_reads(
        &mut self,
        world: &World<'_>,
        state: &State,
        effect: &ast::Effect,
        bindings: &Bindings,
    ) {
        match &effect.kind {
            EffectKind::And(parts) => {
                for part in parts {
                    self.add_effect_reads(world, state, part, bindings);
                }
            }
            EffectKind::Forall(variables, body) => {
                for instance in world.instantiations(variables, bindings) {
                    self.add_effect_reads(world, state, body, &instance);
                }
            }
            EffectKind::When(condition, body) => {
                self.add_condition(world, condition, bindings);
                if eval::truth(world, state, condition, bindings).is_ok_and(|it| it.is_true()) {
                    self.add_effect_reads(world, state, body, bindings);
                }
            }
            EffectKind::Assign(_, _, expr) => self.add_expression(expr, bindings),
            EffectKind::Timed(_, inner) => self.add_effect_reads(world, state, inner, bindings),
            EffectKind::Add(_) | EffectKind::Delete(_) | EffectKind::AssignObject(..) => {}
        }
    }

    fn add_expression(&mut self, expr: &NumExpr, bindings: &Bindings) {
        match &expr.kind {
            NumExprKind::Fluent(fluent) => {
                if let Ok(ground) = eval::ground_fluent(fluent, bindings) {
                    self.read_fluents.insert(ground);
                }
            }
            NumExprKind::Op(_, operands) => {
                for operand in operands {
                    self.add_expression(operand, bindings);
                }
            }
            NumExprKind::Neg(inner) => self.add_expression(inner, bindings),
            NumExprKind::Number(_)
            | NumExprKind::Duration(_)
            | NumExprKind::TimeSharp(_)
            | NumExprKind::TotalTime(_)
            | NumExprKind::IsViolated(_) => {}
        }
    }
}

/// The basic predicates and the functions each derived predicate depends
/// on, directly or through other derived predicates.
#[derive(Clone, Debug, Default)]
pub(super) struct DerivedReads {
    by_predicate: HashMap<String, (BTreeSet<String>, BTreeSet<String>)>,
}

impl DerivedReads {
    pub(super) fn of(world: &World<'_>) -> DerivedReads {
        let Ok(axioms) = &world.axioms else {
            return DerivedReads::default();
        };
        // Direct reads of each derived predicate, then a fixpoint that
        // replaces a derived predicate read by what it reads.
        let mut by_predicate: HashMap<String, (BTreeSet<String>, BTreeSet<String>)> =
            HashMap::new();
        for rule in axioms.rules() {
            let entry = by_predicate
                .entry(rule.head.name.key().into_owned())
                .or_default();
            names_read(&rule.body, &mut entry.0, &mut entry.1);
        }
        loop {
            let mut changed = false;
            let heads: Vec<String> = by_predicate.keys().cloned().collect();
            for head in heads {
                let (predicates, functions) = by_predicate[&head].clone();
                let mut grown = (predicates.clone(), functions.clone());
                for predicate in &predicates {
                    if let Some((more_predicates, more_functions)) = by_predicate.get(predicate) {
                        grown.0.extend(more_predicates.iter().cloned());
                        grown.1.extend(more_functions.iter().cloned());
                    }
                }
                if grown != (predicates, functions) {
                    by_predicate.insert(head, grown);
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        DerivedReads { by_predicate }
    }
}

/// The predicate and function names `gd` mentions.
fn names_read(gd: &Gd, predicates: &mut BTreeSet<String>, functions: &mut BTreeSet<String>) {
    match &gd.kind {
        GdKind::Atom(atom) => {
            predicates.insert(atom.predicate.key().into_owned());
        }
        GdKind::Not(inner)
        | GdKind::Preference(_, inner)
        | GdKind::Timed(_, inner)
        | GdKind::Exists(_, inner)
        | GdKind::Forall(_, inner) => names_read(inner, predicates, functions),
        GdKind::And(parts) | GdKind::Or(parts) | GdKind::Modal(_, _, parts) => {
            for part in parts {
                names_read(part, predicates, functions);
            }
        }
        GdKind::Imply(antecedent, consequent) => {
            names_read(antecedent, predicates, functions);
            names_read(consequent, predicates, functions);
        }
        GdKind::Compare(_, lhs, rhs) => {
            function_names(lhs, functions);
            function_names(rhs, functions);
        }
    }
}

fn function_names(expr: &NumExpr, functions: &mut BTreeSet<String>) {
    match &expr.kind {
        NumExprKind::Fluent(fluent) => {
            functions.insert(fluent.function.key().into_owned());
        }
        NumExprKind::Op(_, operands) => {
            for operand in operands {
                function_names(operand, functions);
            }
        }
        NumExprKind::Neg(inner) => function_names(inner, functions),
        _ => {}
    }
}

/// Why two happenings of one set interfere, if they do.
pub(super) fn interference(
    left: &Footprint,
    right: &Footprint,
    derived: &DerivedReads,
) -> Option<String> {
    one_way(left, right, derived).or_else(|| one_way(right, left, derived))
}

/// Interference through what `writer` writes.
fn one_way(writer: &Footprint, other: &Footprint, derived: &DerivedReads) -> Option<String> {
    if let Some(atom) = writer.adds.intersection(&other.deletes).next() {
        return Some(format!("`{atom}` is added by one and deleted by the other"));
    }
    for atom in &other.read_atoms {
        if writer.adds.contains(atom) {
            return Some(format!("`{atom}` is read by one and added by the other"));
        }
        if writer.deletes.contains(atom) {
            return Some(format!("`{atom}` is read by one and deleted by the other"));
        }
    }
    for fluent in &other.read_fluents {
        if writer.writes.contains_key(fluent) {
            return Some(format!(
                "`{fluent}` is read by one and changed by the other"
            ));
        }
    }
    for (fluent, additive) in &writer.writes {
        if let Some(other_additive) = other.writes.get(fluent) {
            if !(*additive && *other_additive) {
                return Some(format!(
                    "`{fluent}` is changed by both, not only by `increase` and `decrease`"
                ));
            }
        }
    }
    for name in &other.read_derived {
        let Some((predicates, functions)) = derived.by_predicate.get(name) else {
            continue;
        };
        let atoms = writer.adds.iter().chain(&writer.deletes);
        let fluents = writer.writes.keys();
        let written = atoms
            .filter(|atom| predicates.contains(&atom.name))
            .chain(fluents.filter(|fluent| functions.contains(&fluent.name)))
            .next();
        if let Some(written) = written {
            return Some(format!(
                "`{written}` is changed by one and read by the other through \
                 the derived predicate `{name}`"
            ));
        }
    }
    None
}
