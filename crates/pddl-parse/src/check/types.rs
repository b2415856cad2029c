//! The checker's view of the type hierarchy: the shared
//! [`TypeHierarchy`] plus where each type was declared, for diagnostics.

use super::names::similar;
use crate::ast::{Name, Type, TypedName};
use crate::diagnostic::{Code, Diagnostic};
use crate::model::{parent_names, TypeHierarchy, TypeId, OBJECT};
use crate::span::Span;

/// The resolved type of a value or of a parameter slot.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Ty {
    /// Unknown (an undeclared type or an unresolvable term): never reported
    /// as a mismatch, so one mistake does not cascade.
    Any,
    /// A single type.
    One(TypeId),
    /// `(either t1 t2 ...)`.
    Either(Vec<TypeId>),
}

impl Ty {
    fn alternatives(&self) -> &[TypeId] {
        match self {
            Ty::Any => &[],
            Ty::One(id) => std::slice::from_ref(id),
            Ty::Either(ids) => ids,
        }
    }
}

/// All types of a domain.
pub(super) struct TypeTable {
    hierarchy: TypeHierarchy,
    /// Where each type was declared as an entry of `:types`; `None` for
    /// `object` and for supertypes only mentioned after a `-`.
    decl: Vec<Option<Span>>,
}

impl TypeTable {
    /// Builds the table from `:types` (the rules are [`TypeHierarchy`]'s)
    /// and reports types declared twice and cycles.
    pub(super) fn build(types: &[TypedName], out: &mut Vec<Diagnostic>) -> TypeTable {
        let hierarchy = TypeHierarchy::new(types);
        let n = hierarchy.names().len();
        let mut table = TypeTable {
            hierarchy,
            decl: vec![None; n],
        };
        // The supertypes declared so far, for the message of a second
        // declaration.
        let mut earlier: Vec<Vec<TypeId>> = vec![Vec::new(); n];
        for entry in types {
            let Some(id) = table.id(&entry.name.text) else {
                continue;
            };
            if id == OBJECT || entry.name.is("number") {
                // Redeclaring the built-ins is harmless.
                continue;
            }
            let parents = parent_names(entry);
            match table.decl[id as usize] {
                Some(first) => {
                    out.push(table.duplicate(entry, first, &parents, &earlier[id as usize]))
                }
                None => table.decl[id as usize] = Some(entry.name.span),
            }
            for parent in parents {
                if let Some(parent_id) = table.id(&parent.text) {
                    let known = &mut earlier[id as usize];
                    if parent_id != id && !known.contains(&parent_id) {
                        known.push(parent_id);
                    }
                }
            }
        }
        table.report_cycles(out);
        table
    }

    /// `a - b` and `b - a` make both types their own supertype. Reported
    /// once per cycle, at the first declaration that is part of it.
    fn report_cycles(&self, out: &mut Vec<Diagnostic>) {
        let mut reported = vec![false; self.decl.len()];
        for id in 1..self.decl.len() as TypeId {
            if reported[id as usize] {
                continue;
            }
            let Some(parent) = self
                .hierarchy
                .parents(id)
                .iter()
                .copied()
                .find(|parent| *parent != OBJECT && self.is_subtype(*parent, id))
            else {
                continue;
            };
            for (other, flag) in reported.iter_mut().enumerate() {
                let other = other as TypeId;
                if self.is_subtype(id, other) && self.is_subtype(other, id) {
                    *flag = true;
                }
            }
            let Some(span) = self.decl[id as usize] else {
                continue;
            };
            let mut diagnostic = Diagnostic::error(
                Code::TypeCycle,
                span,
                format!(
                    "type `{}` is its own supertype through `{}`, expected a hierarchy without cycles",
                    self.name(id),
                    self.name(parent)
                ),
            )
            .with_label("part of a cycle")
            .with_help("give every type one chain of supertypes ending at `object`: (:types a - b b - object)");
            if let Some(parent_span) = self.decl[parent as usize] {
                diagnostic = diagnostic.with_secondary(
                    parent_span,
                    format!("`{}` declared here", self.name(parent)),
                );
            }
            out.push(diagnostic);
        }
    }

    /// A type declared a second time, a warning: with the same supertypes
    /// it changes nothing, with others it adds them (see [`TypeTable::build`]),
    /// which the note says because it may not be what the author meant.
    fn duplicate(
        &self,
        entry: &TypedName,
        first: Span,
        parents: &[&Name],
        earlier: &[TypeId],
    ) -> Diagnostic {
        let same_parents = if parents.is_empty() {
            earlier.is_empty() || earlier == [OBJECT]
        } else {
            parents.len() == earlier.len()
                && parents.iter().all(|parent| {
                    self.id(&parent.text)
                        .is_some_and(|it| earlier.contains(&it))
                })
        };
        let message = format!(
            "type `{}` is declared twice, expected each type declared once in `:types`",
            entry.name.text
        );
        let mut diagnostic = Diagnostic::warning(Code::DuplicateType, entry.name.span, message);
        if !same_parents {
            let mut names: Vec<&str> = earlier.iter().map(|it| self.name(*it)).collect();
            for parent in parents {
                if !names.iter().any(|it| parent.is(it)) {
                    names.push(&parent.text);
                }
            }
            diagnostic = diagnostic.with_note(format!(
                "the two declarations give different supertypes; `{}` is read as a subtype of each: {}",
                entry.name.text,
                names.join(", ")
            ));
        }
        diagnostic
            .with_label("declared again")
            .with_secondary(first, "first declared here")
            .with_help("declare each type once: (:types child1 child2 - parent ...)")
    }

    /// The id of a declared (or implicitly declared) type name.
    pub(super) fn id(&self, name: &str) -> Option<TypeId> {
        self.hierarchy.id(name)
    }

    /// The spelling used in messages.
    pub(super) fn name(&self, id: TypeId) -> &str {
        self.hierarchy.name(id)
    }

    fn is_subtype(&self, sub: TypeId, sup: TypeId) -> bool {
        self.hierarchy.is_subtype(sub, sup)
    }

    /// Whether a value of type `value` may fill a slot of type `slot`: every
    /// alternative of the value must be a subtype of some alternative of
    /// the slot (the sound reading of `either`).
    pub(super) fn fits(&self, value: &Ty, slot: &Ty) -> bool {
        if *value == Ty::Any || *slot == Ty::Any {
            return true;
        }
        value.alternatives().iter().all(|sub| {
            slot.alternatives()
                .iter()
                .any(|sup| self.is_subtype(*sub, *sup))
        })
    }

    /// `rover`, or `(either a b)`, for messages.
    pub(super) fn display(&self, ty: &Ty) -> String {
        match ty {
            Ty::Any => "object".to_owned(),
            Ty::One(id) => self.name(*id).to_owned(),
            Ty::Either(ids) => {
                let names: Vec<&str> = ids.iter().map(|id| self.name(*id)).collect();
                format!("(either {})", names.join(" "))
            }
        }
    }

    /// Resolves a written type; an entry without a type is an `object`.
    /// Unknown names are reported and make the result [`Ty::Any`].
    pub(super) fn resolve(&self, ty: Option<&Type>, out: &mut Vec<Diagnostic>) -> Ty {
        match ty {
            None => Ty::One(OBJECT),
            Some(Type::Name(name)) => match self.resolve_name(name, out) {
                Some(id) => Ty::One(id),
                None => Ty::Any,
            },
            Some(Type::Either(names, _)) => {
                let mut ids = Vec::with_capacity(names.len());
                let mut all_known = true;
                for name in names {
                    match self.resolve_name(name, out) {
                        Some(id) if !ids.contains(&id) => ids.push(id),
                        Some(_) => {}
                        None => all_known = false,
                    }
                }
                if !all_known {
                    return Ty::Any;
                }
                match ids.as_slice() {
                    [single] => Ty::One(*single),
                    _ => Ty::Either(ids),
                }
            }
        }
    }

    fn resolve_name(&self, name: &Name, out: &mut Vec<Diagnostic>) -> Option<TypeId> {
        let found = self.id(&name.text);
        // `a b c - boat` gives every entry the same type node: report the
        // unknown type once, not once per entry.
        let already_reported = out
            .last()
            .is_some_and(|last| last.code == Code::UnknownType && last.primary.span == name.span);
        if found.is_none() && !already_reported {
            out.push(
                Diagnostic::error(
                    Code::UnknownType,
                    name.span,
                    format!(
                        "unknown type `{}`, expected a type declared in `:types`",
                        name.text
                    ),
                )
                .with_label("not declared")
                .with_help(format!("declare it: (:types ... {} - object)", name.text)),
            );
            let candidates = self.hierarchy.names().iter().map(String::as_str);
            if let (Some(near), Some(last)) = (similar(&name.text, candidates), out.last_mut()) {
                last.notes.push(format!("did you mean `{near}`?"));
            }
        }
        found
    }
}
