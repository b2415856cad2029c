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
//!
//! The atoms are joined: the most selective required atom binds some
//! variables, the next binds more, constrained by those already bound; an
//! `or` gives the union of what each of its parts allows (a binding that
//! satisfies the `or` satisfies one part), `(= ?x c)` binds `?x` to `c`,
//! and the variables of an `exists` join like the others and are then
//! dropped (a binding that satisfies the `exists` has a witness). PSR's
//! recursive `upstream` rule, four variables behind an `or` and an
//! `exists`, went from every combination of devices and sides to the
//! connections in the state.

use std::borrow::Cow;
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
    let join = Join { state, base };
    let mut scope = Scope {
        keys: variables
            .iter()
            .map(|it| it.name.key().into_owned())
            .collect(),
    };
    let open: Partial = vec![None; variables.len()];
    let partials = join
        .cover(body, &open, &mut scope)
        .unwrap_or_else(|| vec![open]);
    let mut seen: HashSet<Partial> = HashSet::new();
    let mut res = Vec::new();
    for partial in partials {
        if !seen.insert(partial.clone()) {
            continue;
        }
        // The join ignores types (its candidates are a superset either
        // way); a target's object must have the target's type.
        let typed = variables.iter().zip(&partial).all(|(variable, object)| {
            object
                .as_deref()
                .is_none_or(|it| world.has_type(it, variable.ty.as_ref()))
        });
        if !typed {
            continue;
        }
        // Variables no atom binds range over their type.
        let mut bindings = vec![base.clone()];
        for (variable, object) in variables.iter().zip(&partial) {
            bindings = match object {
                Some(object) => bindings
                    .into_iter()
                    .map(|it| it.with(&variable.name, object))
                    .collect(),
                None => bindings
                    .iter()
                    .flat_map(|it| world.instantiations(std::slice::from_ref(variable), it))
                    .collect(),
            };
        }
        res.extend(bindings);
    }
    res
}

/// The object given to each variable in scope so far (`None`: still open).
type Partial = Vec<Option<String>>;

/// The variables being joined: the targets, then those of each `exists`
/// entered; a later one hides an earlier one of the same name.
struct Scope {
    keys: Vec<String>,
}

impl Scope {
    fn position(&self, key: &str) -> Option<usize> {
        self.keys.iter().rposition(|it| it == key)
    }
}

/// The search for candidate bindings in one state.
struct Join<'q> {
    state: &'q State,
    /// Bindings of the variables outside the targets.
    base: &'q Bindings,
}

impl<'q> Join<'q> {
    /// Extensions of `partial` that bind more variables in scope and cover
    /// every binding extending `partial` under which `gd` holds; `None`
    /// when `gd` restricts no open variable.
    fn cover(&self, gd: &'q Gd, partial: &Partial, scope: &mut Scope) -> Option<Vec<Partial>> {
        match &gd.kind {
            GdKind::Atom(atom) if atom.predicate.is("=") => self.equality(atom, partial, scope),
            GdKind::Atom(atom) => self.matches(atom, partial, scope),
            GdKind::And(parts) => {
                // The most selective required part narrows first; the
                // whole conjunction then narrows what is still open.
                let first = parts
                    .iter()
                    .filter_map(|part| self.cover(part, partial, scope))
                    .min_by_key(Vec::len)?;
                let mut res = Vec::new();
                for next in first {
                    match self.cover(gd, &next, scope) {
                        Some(more) => res.extend(more),
                        None => res.push(next),
                    }
                }
                Some(res)
            }
            GdKind::Or(parts) => {
                let mut res = Vec::new();
                for part in parts {
                    res.extend(self.cover(part, partial, scope)?);
                }
                Some(res)
            }
            GdKind::Exists(variables, body) => {
                let depth = scope.keys.len();
                scope
                    .keys
                    .extend(variables.iter().map(|it| it.name.key().into_owned()));
                let mut inner = partial.clone();
                inner.resize(scope.keys.len(), None);
                // A witness that binds only the quantified variables leaves
                // the outer ones unrestricted.
                let res = self.cover(body, &inner, scope).and_then(|found| {
                    let mut seen = HashSet::new();
                    let projected: Vec<Partial> = found
                        .into_iter()
                        .map(|mut it| {
                            it.truncate(depth);
                            it
                        })
                        .filter(|it| seen.insert(it.clone()))
                        .collect();
                    (!projected.contains(partial)).then_some(projected)
                });
                scope.keys.truncate(depth);
                res
            }
            _ => None,
        }
    }

    /// The open variable in scope a term names, if any.
    fn open(&self, term: &ast::Term, partial: &Partial, scope: &Scope) -> Option<usize> {
        let ast::Term::Variable(name) = term else {
            return None;
        };
        scope
            .position(&name.key())
            .filter(|idx| partial[*idx].is_none())
    }

    /// The object a term stands for under `partial` and the base, if known.
    fn known<'t>(
        &'t self,
        term: &'t ast::Term,
        partial: &'t Partial,
        scope: &Scope,
    ) -> Option<Cow<'t, str>> {
        match term {
            ast::Term::Name(name) => Some(name.key()),
            ast::Term::Variable(name) => match scope.position(&name.key()) {
                Some(idx) => partial[idx].as_deref().map(Cow::Borrowed),
                None => self.base.get(&name.key()).map(Cow::Borrowed),
            },
        }
    }

    /// `(= ?x c)` binds an open variable to what the other side stands for.
    fn equality(&self, atom: &ast::Atom, partial: &Partial, scope: &Scope) -> Option<Vec<Partial>> {
        let [left, right] = atom.args.as_slice() else {
            return None;
        };
        for (var, other) in [(left, right), (right, left)] {
            if let Some(idx) = self.open(var, partial, scope) {
                let object = self.known(other, partial, scope)?.into_owned();
                let mut next = partial.clone();
                next[idx] = Some(object);
                return Some(vec![next]);
            }
        }
        None
    }

    /// The extensions of `partial` under which the state holds `atom`.
    fn matches(&self, atom: &ast::Atom, partial: &Partial, scope: &Scope) -> Option<Vec<Partial>> {
        if !atom
            .args
            .iter()
            .any(|term| self.open(term, partial, scope).is_some())
        {
            return None;
        }
        let mut res = Vec::new();
        'fact: for fact in self.state.atoms_named(&atom.predicate.key()) {
            if fact.args.len() != atom.args.len() {
                continue;
            }
            // Objects already fixed must agree before anything is copied.
            for (term, object) in atom.args.iter().zip(&fact.args) {
                if self.open(term, partial, scope).is_none() {
                    if let Some(known) = self.known(term, partial, scope) {
                        if *known != **object {
                            continue 'fact;
                        }
                    }
                }
            }
            let mut next = partial.clone();
            for (term, object) in atom.args.iter().zip(&fact.args) {
                match self.open(term, &next, scope) {
                    Some(idx) => next[idx] = Some(object.clone()),
                    // A variable the atom repeats, bound by its first place.
                    None => {
                        if let Some(known) = self.known(term, &next, scope) {
                            if *known != **object {
                                continue 'fact;
                            }
                        }
                    }
                }
            }
            res.push(next);
        }
        Some(res)
    }
}

#[cfg(test)]
mod tests {
    //! The join against brute force: every binding of the targets under
    //! which a random formula holds in a random state is a candidate, and
    //! the evaluator (whose `exists` reads the candidates) agrees with an
    //! evaluation over every object.

    use super::*;
    use crate::validate::eval;
    use pddl_parse::{parse_domain, parse_problem, FileId};
    use proptest::prelude::*;

    const OBJECTS: [&str; 4] = ["o1", "o2", "u1", "u2"];

    fn formula() -> impl Strategy<Value = String> {
        let term = prop::sample::select(vec!["?x", "?y", "?z", "o1", "u1"]);
        let leaf = prop_oneof![
            (term.clone(), term.clone()).prop_map(|(a, b)| format!("(p {a} {b})")),
            term.clone().prop_map(|a| format!("(q {a})")),
            (term.clone(), term).prop_map(|(a, b)| format!("(= {a} {b})")),
        ];
        leaf.prop_recursive(4, 24, 3, |inner| {
            let variable = prop::sample::select(vec!["?z", "?x", "?w"]);
            let ty = prop::sample::select(vec!["t", "u"]);
            prop_oneof![
                prop::collection::vec(inner.clone(), 1..4)
                    .prop_map(|parts| format!("(and {})", parts.join(" "))),
                prop::collection::vec(inner.clone(), 1..4)
                    .prop_map(|parts| format!("(or {})", parts.join(" "))),
                inner.clone().prop_map(|it| format!("(not {it})")),
                (variable, ty, inner)
                    .prop_map(|(var, ty, body)| format!("(exists ({var} - {ty}) {body})")),
            ]
        })
    }

    /// Truth by trying every object for every quantified variable.
    fn brute(world: &World<'_>, state: &State, gd: &Gd, bindings: &Bindings) -> bool {
        match &gd.kind {
            GdKind::And(parts) => parts.iter().all(|it| brute(world, state, it, bindings)),
            GdKind::Or(parts) => parts.iter().any(|it| brute(world, state, it, bindings)),
            GdKind::Not(inner) => !brute(world, state, inner, bindings),
            GdKind::Exists(variables, body) => world
                .instantiations(variables, bindings)
                .iter()
                .any(|it| brute(world, state, body, it)),
            _ => eval::truth(world, state, gd, bindings)
                .expect("atoms evaluate")
                .is_true(),
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]
        #[test]
        fn candidates_hold_every_satisfying_binding(
            body in formula(),
            facts in prop::collection::vec(any::<bool>(), 20),
        ) {
            // ?z is bound outside the targets, so formulas may read it free.
            let domain_text = format!(
                "(define (domain join) (:requirements :adl :derived-predicates)
                   (:types u - t)
                   (:predicates (p ?a ?b - t) (q ?a - t) (r ?x - t ?y - u ?z - t))
                   (:derived (r ?x - t ?y - u ?z - t) {body}))"
            );
            let domain = parse_domain(&domain_text, FileId(0));
            let problem = parse_problem(
                "(define (problem j) (:domain join) (:objects o1 o2 - t u1 u2 - u) (:init) (:goal (and)))",
                FileId(1),
            );
            let rule = domain.tree.structures.iter().find_map(|it| match it {
                ast::Structure::Derived(rule) => Some(rule),
                _ => None,
            }).expect("the rule parses");
            let world = World::new(&domain.tree, &problem.tree);
            let mut state = State::default();
            let mut bits = facts.iter();
            for a in OBJECTS {
                for b in OBJECTS {
                    if *bits.next().unwrap_or(&false) {
                        state.insert_atom(crate::validate::GroundAtom::new("p", &[a, b]));
                    }
                }
                if *bits.next().unwrap_or(&false) {
                    state.insert_atom(crate::validate::GroundAtom::new("q", &[a]));
                }
            }
            let targets = &rule.head.params[..2];
            for outer in world.instantiations(&rule.head.params[2..], &Bindings::default()) {
                let found = candidates(&world, &state, targets, &rule.body, &outer);
                let key = |it: &Bindings| (it.get("?x").map(str::to_string), it.get("?y").map(str::to_string));
                let found: HashSet<_> = found.iter().map(key).collect();
                for binding in world.instantiations(targets, &outer) {
                    let expected = brute(&world, &state, &rule.body, &binding);
                    let evaluated = eval::truth(&world, &state, &rule.body, &binding)
                        .expect("evaluates")
                        .is_true();
                    prop_assert_eq!(evaluated, expected, "{} under {:?}", body, binding);
                    if expected {
                        prop_assert!(found.contains(&key(&binding)), "{} misses {:?}", body, binding);
                    }
                }
            }
        }
    }
}
