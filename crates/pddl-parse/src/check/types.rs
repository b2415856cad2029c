//! The type hierarchy of a domain, interned to dense ids so that "is `a` a
//! subtype of `b`" is one lookup in a precomputed matrix.

use super::name_map::NameMap;
use super::names::similar;
use crate::ast::{Name, Type, TypedName};
use crate::diagnostic::{Code, Diagnostic};
use crate::span::Span;

/// Dense index of a type; [`OBJECT`] is the root.
pub(super) type TypeId = u32;

/// The implicit root type `object`.
pub(super) const OBJECT: TypeId = 0;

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

/// A declared type.
struct TypeNode {
    /// Spelling of the first mention, for messages.
    name: String,
    /// Where it was declared as an entry of `:types`; `None` for `object`
    /// and for supertypes that are only mentioned after a `-`.
    decl: Option<Span>,
    parents: Vec<TypeId>,
}

/// All types of a domain.
pub(super) struct TypeTable {
    ids: NameMap<TypeId>,
    nodes: Vec<TypeNode>,
    /// `subtype[a * n + b]`: `a` is `b` or a descendant of `b`.
    subtype: Vec<bool>,
}

impl TypeTable {
    /// Builds the table from `:types`. Supertypes that are never declared
    /// themselves (`place vehicle - store` with no entry for `store`) are
    /// declared implicitly as children of `object`, which is what every
    /// planner does and what the benchmark domains rely on.
    ///
    /// **A type declared twice** (`area - object`, later `area - surface`,
    /// as IPC-2006 storage does) has every supertype either declaration
    /// gives: the hierarchy is a DAG, and a value of type `area` fits slots
    /// of type `object` and `surface` alike. Only a cycle is an error. The
    /// planner's grounder reads `:types` the same way (the union of the
    /// parents of each name), so the checker and the planner agree.
    pub(super) fn build(types: &[TypedName], out: &mut Vec<Diagnostic>) -> TypeTable {
        let mut table = TypeTable {
            ids: NameMap::default(),
            nodes: Vec::new(),
            subtype: Vec::new(),
        };
        table.intern("object");
        for entry in types {
            let id = table.intern(&entry.name.text);
            if id == OBJECT || entry.name.is("number") {
                // Redeclaring the built-ins is harmless; `object - x` would
                // be a cycle and is ignored rather than reported twice.
                continue;
            }
            let parents: Vec<&Name> = match &entry.ty {
                None => Vec::new(),
                Some(Type::Name(parent)) => vec![parent],
                Some(Type::Either(alternatives, _)) => alternatives.iter().collect(),
            };
            match table.nodes[id as usize].decl {
                Some(first) => out.push(table.duplicate(entry, first, &parents)),
                None => table.nodes[id as usize].decl = Some(entry.name.span),
            }
            for parent in parents {
                let parent_id = table.intern(&parent.text);
                let known = &table.nodes[id as usize].parents;
                if parent_id != id && !known.contains(&parent_id) {
                    table.nodes[id as usize].parents.push(parent_id);
                }
            }
        }
        for node in &mut table.nodes[1..] {
            if node.parents.is_empty() {
                node.parents.push(OBJECT);
            }
        }
        table.compute_subtypes();
        table.report_cycles(out);
        table
    }

    /// `a - b` and `b - a` make both types their own supertype. Reported
    /// once per cycle, at the first declaration that is part of it.
    fn report_cycles(&self, out: &mut Vec<Diagnostic>) {
        let mut reported = vec![false; self.nodes.len()];
        for (id, node) in self.nodes.iter().enumerate().skip(1) {
            let id = id as TypeId;
            if reported[id as usize] {
                continue;
            }
            let Some(parent) = node
                .parents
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
            let Some(span) = node.decl else {
                continue;
            };
            let mut diagnostic = Diagnostic::error(
                Code::TypeCycle,
                span,
                format!(
                    "type `{}` is its own supertype through `{}`, expected a hierarchy without cycles",
                    node.name,
                    self.name(parent)
                ),
            )
            .with_label("part of a cycle")
            .with_help("give every type one chain of supertypes ending at `object`: (:types a - b b - object)");
            if let Some(parent_span) = self.nodes[parent as usize].decl {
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
    fn duplicate(&self, entry: &TypedName, first: Span, parents: &[&Name]) -> Diagnostic {
        let id = self.id(&entry.name.text).unwrap_or(OBJECT);
        let earlier = &self.nodes[id as usize].parents;
        let same_parents = if parents.is_empty() {
            earlier.is_empty() || earlier.as_slice() == [OBJECT]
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

    fn intern(&mut self, text: &str) -> TypeId {
        let id = self.nodes.len() as TypeId;
        if let Err(existing) = self.ids.insert(text, id) {
            return *existing;
        }
        self.nodes.push(TypeNode {
            name: text.to_owned(),
            decl: None,
            parents: Vec::new(),
        });
        id
    }

    /// Transitive closure by a walk from every type; the visited marks make
    /// a cyclic `:types` terminate instead of looping.
    fn compute_subtypes(&mut self) {
        let n = self.nodes.len();
        self.subtype = vec![false; n * n];
        let mut stack = Vec::new();
        for start in 0..n {
            stack.push(start as TypeId);
            while let Some(current) = stack.pop() {
                let cell = start * n + current as usize;
                if self.subtype[cell] {
                    continue;
                }
                self.subtype[cell] = true;
                stack.extend(self.nodes[current as usize].parents.iter().copied());
            }
            // Everything is an object, even in a cyclic hierarchy.
            self.subtype[start * n] = true;
        }
    }

    /// The id of a declared (or implicitly declared) type name.
    pub(super) fn id(&self, name: &str) -> Option<TypeId> {
        self.ids.get(name).copied()
    }

    /// The spelling used in messages.
    pub(super) fn name(&self, id: TypeId) -> &str {
        &self.nodes[id as usize].name
    }

    fn is_subtype(&self, sub: TypeId, sup: TypeId) -> bool {
        self.subtype[sub as usize * self.nodes.len() + sup as usize]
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
            let candidates = self.nodes.iter().map(|node| node.name.as_str());
            if let (Some(near), Some(last)) = (similar(&name.text, candidates), out.last_mut()) {
                last.notes.push(format!("did you mean `{near}`?"));
            }
        }
        found
    }
}
