//! Candidate bindings for quantified variables, from the state's atoms
//! instead of every combination of objects. A binding can only satisfy a
//! conjunction if each positive atom the conjunction requires (directly,
//! or inside an `exists` it requires) is in the state, so the atoms of one
//! such predicate give every binding worth trying. Bindings left out would
//! make that atom false and with it the whole conjunction false (never
//! unknown), so quantifiers evaluated over the candidates give exactly the
//! truth value they give over all objects, far faster: a derived predicate
//! with three nested `exists` over a hundred objects each no longer tries a
//! million bindings per state.

use std::collections::HashSet;

use pddl_parse::ast::{self, Gd, GdKind};

use super::state::State;
use super::world::{Bindings, World};

/// Every binding of `variables` (extending `base`) that may satisfy
/// `body`: the satisfying ones and possibly more.
pub(crate) fn candidates(
    world: &World<'_>,
    state: &State,
    variables: &[ast::TypedName],
    body: &Gd,
    base: &Bindings,
) -> Vec<Bindings> {
    let targets: Vec<String> = variables
        .iter()
        .map(|it| it.name.key().into_owned())
        .collect();
    let mut shadowed = Vec::new();
    let Some((atom, shadowed)) = anchor(body, &targets, &mut shadowed) else {
        return world.instantiations(variables, base);
    };
    let mut seen: HashSet<Vec<String>> = HashSet::new();
    let mut res = Vec::new();
    'atom: for fact in state.atoms_named(&atom.predicate.key()) {
        if fact.args.len() != atom.args.len() {
            continue;
        }
        // The targets' objects in this atom (`None`: not in it).
        let mut objects: Vec<Option<&str>> = vec![None; targets.len()];
        for (term, object) in atom.args.iter().zip(&fact.args) {
            match term {
                ast::Term::Name(name) => {
                    if name.key() != *object {
                        continue 'atom;
                    }
                }
                ast::Term::Variable(name) => {
                    let key = name.key().into_owned();
                    if shadowed.contains(&key) {
                        continue;
                    }
                    if let Some(idx) = targets.iter().rposition(|it| *it == key) {
                        match objects[idx] {
                            Some(bound) if bound != object => continue 'atom,
                            _ => objects[idx] = Some(object),
                        }
                    } else if let Some(bound) = base.get(&key) {
                        if bound != object {
                            continue 'atom;
                        }
                    }
                }
            }
        }
        let fits = variables.iter().zip(&objects).all(|(variable, object)| {
            object.is_none_or(|it| world.has_type(it, variable.ty.as_ref()))
        });
        if !fits {
            continue;
        }
        let key: Vec<String> = objects
            .iter()
            .map(|it| it.unwrap_or_default().to_string())
            .collect();
        if !seen.insert(key) {
            continue;
        }
        // Variables the atom leaves open range over their type.
        let mut partial = vec![base.clone()];
        for (variable, object) in variables.iter().zip(&objects) {
            partial = match object {
                Some(object) => partial
                    .into_iter()
                    .map(|it| it.with(&variable.name, object))
                    .collect(),
                None => partial
                    .iter()
                    .flat_map(|it| world.instantiations(std::slice::from_ref(variable), it))
                    .collect(),
            };
        }
        res.extend(partial);
    }
    res
}

/// A positive atom that `gd` requires and that mentions a target
/// variable, with the variables bound between `gd` and the atom (which
/// shadow targets of the same name).
fn anchor<'g>(
    gd: &'g Gd,
    targets: &[String],
    shadowed: &mut Vec<String>,
) -> Option<(&'g ast::Atom, Vec<String>)> {
    match &gd.kind {
        GdKind::Atom(atom) => {
            let mentions = atom.args.iter().any(|term| match term {
                ast::Term::Variable(name) => {
                    let key = name.key().into_owned();
                    !shadowed.contains(&key) && targets.contains(&key)
                }
                ast::Term::Name(_) => false,
            });
            mentions.then(|| (atom, shadowed.clone()))
        }
        GdKind::And(parts) => parts.iter().find_map(|it| anchor(it, targets, shadowed)),
        GdKind::Exists(variables, body) => {
            let depth = shadowed.len();
            shadowed.extend(variables.iter().map(|it| it.name.key().into_owned()));
            let res = anchor(body, targets, shadowed);
            shadowed.truncate(depth);
            res
        }
        _ => None,
    }
}
