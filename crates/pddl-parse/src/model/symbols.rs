//! The predicates, functions and actions a domain declares, interned to
//! dense ids, with what every tool asks of them: arity, and whether any
//! effect can change them.
//!
//! The rules:
//! - ids follow declaration order; a name declared twice (the checker
//!   reports it) is the first declaration, the second is ignored;
//! - names are case-insensitive, as PDDL's are;
//! - a predicate is static when no effect of any action, process, event or
//!   durative action adds or deletes it and no `:derived` rule defines it;
//!   a function is static when no effect assigns it. Static symbols are
//!   the same in every state, so grounders fold them into the task;
//! - actions are the instantaneous ones ([`Domain::actions`]), processes
//!   and events excluded, numbered by their place there, a duplicate
//!   included (a name finds the first): refinements edit preconditions and
//!   never add or remove an action, so an [`ActionId`] stays valid for a
//!   domain's life.

use std::ops::Index;

use super::name_map::NameMap;
use crate::ast::{Domain, Effect, EffectKind, Structure};

/// A predicate, by its place among the domain's distinct predicates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct PredicateId(pub u32);

/// A function (numeric or object fluent), by its place among the domain's
/// distinct functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FunctionId(pub u32);

/// An instantaneous action, by its place among [`Domain::actions`]
/// (a duplicate name has an id of its own).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ActionId(pub u32);

/// What the model knows of one declared symbol.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Symbol {
    /// The spelling of the (first) declaration.
    pub spelling: String,
    /// Number of parameters.
    pub arity: usize,
    /// Index of the declaration in its list: `Domain::predicates`,
    /// `Domain::functions`, or the position in [`Domain::actions`].
    pub declaration: usize,
    /// No effect changes it (and, for a predicate, no rule derives it).
    pub is_static: bool,
}

/// The interned symbols of one domain.
pub struct Symbols {
    predicates: Vec<Symbol>,
    functions: Vec<Symbol>,
    actions: Vec<Symbol>,
    predicate_ids: NameMap<PredicateId>,
    function_ids: NameMap<FunctionId>,
    action_ids: NameMap<ActionId>,
    derived: Vec<bool>,
}

impl Symbols {
    /// Interns the declarations of `domain`. Never fails: duplicates keep
    /// their first declaration, and symbols used but not declared (the
    /// checker reports them) have no id.
    pub fn new(domain: &Domain) -> Symbols {
        let mut changed = Changed {
            predicates: NameMap::default(),
            functions: NameMap::default(),
        };
        let mut derived_names: NameMap<()> = NameMap::default();
        for structure in &domain.structures {
            match structure {
                Structure::Action(action) => changed.note(action.effect.as_ref()),
                Structure::Durative(action) => changed.note(action.effect.as_ref()),
                Structure::Derived(rule) => {
                    let _ = derived_names.insert(&rule.head.name.text, ());
                }
            }
        }
        let mut symbols = Symbols {
            predicates: Vec::new(),
            functions: Vec::new(),
            actions: Vec::new(),
            predicate_ids: NameMap::with_capacity(domain.predicates.len()),
            function_ids: NameMap::with_capacity(domain.functions.len()),
            action_ids: NameMap::default(),
            derived: Vec::new(),
        };
        for (declaration, skeleton) in domain.predicates.iter().enumerate() {
            let id = PredicateId(symbols.predicates.len() as u32);
            if symbols
                .predicate_ids
                .insert(&skeleton.name.text, id)
                .is_ok()
            {
                let name = &skeleton.name.text;
                let derived = derived_names.get(name).is_some();
                symbols.derived.push(derived);
                symbols.predicates.push(Symbol {
                    spelling: name.clone(),
                    arity: skeleton.params.len(),
                    declaration,
                    is_static: !derived && changed.predicates.get(name).is_none(),
                });
            }
        }
        for (declaration, decl) in domain.functions.iter().enumerate() {
            let id = FunctionId(symbols.functions.len() as u32);
            let name = &decl.skeleton.name.text;
            if symbols.function_ids.insert(name, id).is_ok() {
                symbols.functions.push(Symbol {
                    spelling: name.clone(),
                    arity: decl.skeleton.params.len(),
                    declaration,
                    is_static: changed.functions.get(name).is_none(),
                });
            }
        }
        for (declaration, action) in domain.actions().enumerate() {
            let _ = symbols
                .action_ids
                .insert(&action.name.text, ActionId(declaration as u32));
            symbols.actions.push(Symbol {
                spelling: action.name.text.clone(),
                arity: action.parameters.len(),
                declaration,
                is_static: false,
            });
        }
        symbols
    }

    /// The predicate named `name` (any case).
    pub fn predicate(&self, name: &str) -> Option<PredicateId> {
        self.predicate_ids.get(name).copied()
    }

    /// The function named `name` (any case).
    pub fn function(&self, name: &str) -> Option<FunctionId> {
        self.function_ids.get(name).copied()
    }

    /// The instantaneous action named `name` (any case).
    pub fn action(&self, name: &str) -> Option<ActionId> {
        self.action_ids.get(name).copied()
    }

    /// Whether a `:derived` rule defines the predicate.
    pub fn is_derived(&self, id: PredicateId) -> bool {
        self.derived[id.0 as usize]
    }

    /// Every predicate, by id.
    pub fn predicates(&self) -> &[Symbol] {
        &self.predicates
    }

    /// Every function, by id.
    pub fn functions(&self) -> &[Symbol] {
        &self.functions
    }

    /// Every action, by id.
    pub fn actions(&self) -> &[Symbol] {
        &self.actions
    }
}

impl Index<PredicateId> for Symbols {
    type Output = Symbol;
    fn index(&self, id: PredicateId) -> &Symbol {
        &self.predicates[id.0 as usize]
    }
}

impl Index<FunctionId> for Symbols {
    type Output = Symbol;
    fn index(&self, id: FunctionId) -> &Symbol {
        &self.functions[id.0 as usize]
    }
}

impl Index<ActionId> for Symbols {
    type Output = Symbol;
    fn index(&self, id: ActionId) -> &Symbol {
        &self.actions[id.0 as usize]
    }
}

/// The names some effect changes.
struct Changed {
    predicates: NameMap<()>,
    functions: NameMap<()>,
}

impl Changed {
    fn note(&mut self, effect: Option<&Effect>) {
        let Some(effect) = effect else { return };
        match &effect.kind {
            EffectKind::Add(atom) | EffectKind::Delete(atom) => {
                let _ = self.predicates.insert(&atom.predicate.text, ());
            }
            EffectKind::And(list) => list.iter().for_each(|it| self.note(Some(it))),
            EffectKind::Forall(_, inner)
            | EffectKind::When(_, inner)
            | EffectKind::Timed(_, inner) => self.note(Some(inner)),
            EffectKind::Assign(_, fluent, _) | EffectKind::AssignObject(fluent, _) => {
                let _ = self.functions.insert(&fluent.function.text, ());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{parse_domain, FileId};

    fn symbols(domain: &str) -> Symbols {
        let parsed = parse_domain(domain, FileId(0));
        assert!(parsed.diagnostics.is_empty(), "{:?}", parsed.diagnostics);
        Symbols::new(&parsed.tree)
    }

    #[test]
    fn ids_follow_declaration_order_and_the_first_declaration_wins() {
        let symbols = symbols(
            "(define (domain d) (:requirements :adl :fluents :derived-predicates)
               (:predicates (At ?x) (free) (at ?y ?z) (reach ?x))
               (:functions (fuel ?v) (cost))
               (:derived (reach ?x) (At ?x))
               (:action Go :parameters (?x) :precondition (free)
                 :effect (and (not (at ?x)) (increase (fuel ?x) 1)))
               (:process leak :parameters () :precondition (free) :effect (decrease (cost) (* #t 1)))
               (:action stay :parameters () :effect (and)))",
        );
        let at = symbols.predicate("AT").unwrap();
        assert_eq!(at, PredicateId(0));
        assert_eq!(symbols[at].spelling, "At");
        assert_eq!(
            symbols[at].arity, 1,
            "the first declaration is the one that counts"
        );
        assert_eq!(symbols.predicates().len(), 3);
        assert!(!symbols[at].is_static);
        assert!(symbols[symbols.predicate("free").unwrap()].is_static);
        let reach = symbols.predicate("reach").unwrap();
        assert!(symbols.is_derived(reach) && !symbols[reach].is_static);
        let fuel = symbols.function("Fuel").unwrap();
        assert_eq!((fuel, symbols[fuel].is_static), (FunctionId(0), false));
        assert!(
            !symbols[symbols.function("cost").unwrap()].is_static,
            "a process changes it"
        );
        assert_eq!(
            symbols.action("stay"),
            Some(ActionId(1)),
            "processes are not actions"
        );
        assert_eq!(symbols.action("leak"), None);
        assert_eq!(symbols[ActionId(0)].spelling, "Go");
        assert_eq!(symbols.predicate("undeclared"), None);
    }
}
