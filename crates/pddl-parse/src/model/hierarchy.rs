//! The type hierarchy of a domain, interned to dense ids so that "is `a` a
//! subtype of `b`" is one lookup in a precomputed matrix.
//!
//! The rules, as every planner reads `:types` and the benchmark domains rely
//! on:
//! - `object` is the root; redeclaring it or `number` changes nothing
//!   (`object - x` would be a cycle and is ignored);
//! - a supertype only mentioned after a `-` is declared implicitly, as a
//!   child of `object`; so is a type declared without one;
//! - a type declared twice (`area - object`, later `area - surface`) has
//!   every supertype either declaration gives: the hierarchy is a DAG;
//! - `(either a b)` as a parent means both;
//! - a cycle (which the checker reports) makes its types each other's
//!   subtypes and does not loop.

use super::name_map::NameMap;
use crate::ast::{Name, Type, TypedName};

/// Dense index of a type; [`OBJECT`] is the root.
pub type TypeId = u32;

/// The implicit root type `object`.
pub const OBJECT: TypeId = 0;

/// The types of a domain and their supertypes.
pub struct TypeHierarchy {
    ids: NameMap<TypeId>,
    /// Spelling of each type's first mention.
    names: Vec<String>,
    /// Direct supertypes.
    parents: Vec<Vec<TypeId>>,
    /// `subtype[a * n + b]`: `a` is `b` or a descendant of `b`.
    subtype: Vec<bool>,
}

impl TypeHierarchy {
    /// The hierarchy `types` (a domain's `:types`) declares.
    pub fn new(types: &[TypedName]) -> TypeHierarchy {
        let mut hierarchy = TypeHierarchy {
            ids: NameMap::default(),
            names: Vec::new(),
            parents: Vec::new(),
            subtype: Vec::new(),
        };
        hierarchy.intern("object");
        for entry in types {
            let id = hierarchy.intern(&entry.name.text);
            if id == OBJECT || entry.name.is("number") {
                continue;
            }
            for parent in parent_names(entry) {
                let parent_id = hierarchy.intern(&parent.text);
                let known = &hierarchy.parents[id as usize];
                if parent_id != id && !known.contains(&parent_id) {
                    hierarchy.parents[id as usize].push(parent_id);
                }
            }
        }
        for parents in &mut hierarchy.parents[1..] {
            if parents.is_empty() {
                parents.push(OBJECT);
            }
        }
        hierarchy.compute_subtypes();
        hierarchy
    }

    /// The id of a declared (or implicitly declared) type, in any case.
    pub fn id(&self, name: &str) -> Option<TypeId> {
        self.ids.get(name).copied()
    }

    /// The spelling of a type's first mention.
    pub fn name(&self, id: TypeId) -> &str {
        &self.names[id as usize]
    }

    /// Every type's spelling, by id.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// A type's direct supertypes (`object` for a type declared without).
    pub fn parents(&self, id: TypeId) -> &[TypeId] {
        &self.parents[id as usize]
    }

    /// Whether `sub` is `sup` or a descendant of it.
    pub(crate) fn is_subtype(&self, sub: TypeId, sup: TypeId) -> bool {
        self.subtype[sub as usize * self.names.len() + sup as usize]
    }

    /// `id` and all its supertypes, in id order.
    pub fn ancestors(&self, id: TypeId) -> impl Iterator<Item = TypeId> + '_ {
        let n = self.names.len();
        (0..n as TypeId).filter(move |sup| self.subtype[id as usize * n + *sup as usize])
    }

    fn intern(&mut self, text: &str) -> TypeId {
        let id = self.names.len() as TypeId;
        if let Err(existing) = self.ids.insert(text, id) {
            return *existing;
        }
        self.names.push(text.to_owned());
        self.parents.push(Vec::new());
        id
    }

    /// Transitive closure by a walk from every type; the visited marks make
    /// a cyclic `:types` terminate instead of looping.
    fn compute_subtypes(&mut self) {
        let n = self.names.len();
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
                stack.extend(self.parents[current as usize].iter().copied());
            }
            // Everything is an object, even in a cyclic hierarchy.
            self.subtype[start * n] = true;
        }
    }
}

/// The supertypes an entry of `:types` names.
pub(crate) fn parent_names(entry: &TypedName) -> Vec<&Name> {
    match &entry.ty {
        None => Vec::new(),
        Some(Type::Name(parent)) => vec![parent],
        Some(Type::Either(alternatives, _)) => alternatives.iter().collect(),
    }
}
