//! The checks of a domain's structures (actions, durative actions,
//! processes, events, derived predicates) and its `:constraints`.

use super::formula::Walker;
use super::requirements::Feature;
use crate::ast::{ActionKind, Atom, Derived, Domain, Structure, Term};

/// Walks every structure of `domain` with `walker`.
pub(super) fn check_structures<'e>(domain: &'e Domain, walker: &mut Walker<'e>) {
    for structure in &domain.structures {
        match structure {
            Structure::Action(action) => {
                let keyword = match action.kind {
                    ActionKind::Action => "action",
                    ActionKind::Process => "process",
                    ActionKind::Event => "event",
                };
                if action.kind != ActionKind::Action {
                    walker.features.note(Feature::Processes, action.span);
                }
                walker.enter(format!("{keyword} `{}`", action.name.text), true);
                walker.bind(&action.parameters);
                if let Some(precondition) = &action.precondition {
                    walker.gd(precondition);
                }
                if let Some(effect) = &action.effect {
                    walker.effect(effect);
                    let owner = format!("{keyword} `{}`", action.name.text);
                    super::effects::conflicting_writes(&owner, effect, walker.out);
                }
            }
            Structure::Durative(action) => {
                walker.features.note(Feature::DurativeActions, action.span);
                walker.enter(format!("durative action `{}`", action.name.text), true);
                walker.bind(&action.parameters);
                if let Some(duration) = &action.duration {
                    walker.duration(duration);
                }
                if let Some(condition) = &action.condition {
                    walker.gd(condition);
                }
                if let Some(effect) = &action.effect {
                    walker.effect(effect);
                    let owner = format!("durative action `{}`", action.name.text);
                    super::effects::conflicting_writes(&owner, effect, walker.out);
                }
            }
            Structure::Derived(derived) => {
                walker
                    .features
                    .note(Feature::DerivedPredicates, derived.span);
                walker.enter(
                    format!("derived predicate `{}`", derived.head.name.text),
                    true,
                );
                walker.bind(&derived.head.params);
                check_derived_head(derived, walker);
                walker.gd(&derived.body);
            }
        }
    }
    if let Some(constraints) = &domain.constraints {
        walker.features.note(Feature::Constraints, constraints.span);
        walker.enter("the domain's `:constraints`".to_owned(), false);
        walker.gd(constraints);
    }
}

/// A derived predicate must be declared in `:predicates` with the same
/// parameters, as PDDL 2.2 requires: checked by treating the head as a use
/// of the predicate with its own parameters as arguments.
fn check_derived_head(derived: &Derived, walker: &mut Walker<'_>) {
    let head = &derived.head;
    let atom = Atom {
        predicate: head.name.clone(),
        args: head
            .params
            .iter()
            .map(|param| Term::Variable(param.name.clone()))
            .collect(),
        span: head.span,
    };
    walker.atom(&atom);
}
