//! Objects, constants and the type hierarchy.
//!
//! The rules, as VAL and the IPC planners read PDDL:
//! - the hierarchy is [`TypeHierarchy`]'s; every object has type `object`,
//!   and an undeclared object type has no supertype but `object`;
//! - `(either a b)` as an object's type means both;
//! - a name declared twice (a constant and an object, or two objects) is
//!   one object with the types of both declarations;
//! - objects are numbered in declaration order, constants first, so that
//!   quantifiers and groundings enumerate them in the same order
//!   everywhere;

use std::collections::HashMap;

use super::hierarchy::{TypeHierarchy, OBJECT};
use crate::ast::{Domain, Problem, Type};

/// The type every object has.
pub const ROOT_TYPE: &str = "object";

/// An object's number: its place in declaration order, constants first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ObjectId(pub u32);

/// The objects of a domain and problem and the types they have.
#[derive(Clone, Debug, Default)]
pub struct Typing {
    /// Object spellings by id (the first declaration's).
    spellings: Vec<String>,
    /// Object keys (lower case) by id.
    keys: Vec<String>,
    /// Object key (lower case) to id.
    ids: HashMap<String, ObjectId>,
    /// Type key to its objects, in id order, the supertypes' included;
    /// `object` holds every object.
    members: HashMap<String, Vec<ObjectId>>,
}

impl Typing {
    /// Resolves the constants of `domain` and the objects of `problem`.
    /// Never fails: what the checker reports (unknown types, cycles) has a
    /// meaning here too.
    pub fn new(domain: &Domain, problem: &Problem) -> Typing {
        let hierarchy = TypeHierarchy::new(&domain.types);
        let type_keys_by_id: Vec<String> = hierarchy
            .names()
            .iter()
            .map(|it| it.to_ascii_lowercase())
            .collect();
        let mut typing = Typing::default();
        for declared in domain.constants.iter().chain(&problem.objects) {
            let key = declared.name.key().into_owned();
            let id = match typing.ids.get(&*key) {
                Some(id) => *id,
                None => {
                    let id = ObjectId(typing.spellings.len() as u32);
                    typing.spellings.push(declared.name.text.clone());
                    typing.keys.push(key.clone());
                    typing.ids.insert(key, id);
                    typing.members.entry(ROOT_TYPE.into()).or_default().push(id);
                    id
                }
            };
            for ty in type_keys(declared.ty.as_ref()) {
                match hierarchy.id(&ty) {
                    Some(type_id) => {
                        for ancestor in hierarchy.ancestors(type_id).filter(|it| *it != OBJECT) {
                            let ancestor_key = &type_keys_by_id[ancestor as usize];
                            typing
                                .members
                                .entry(ancestor_key.clone())
                                .or_default()
                                .push(id);
                        }
                    }
                    // An undeclared type (the checker reports it) has its
                    // own objects and no supertype but `object`.
                    None if ty != ROOT_TYPE => typing.members.entry(ty).or_default().push(id),
                    None => {}
                }
            }
        }
        for list in typing.members.values_mut() {
            list.sort_unstable();
            list.dedup();
        }
        typing
    }

    /// Every object's spelling, by id.
    pub fn spellings(&self) -> &[String] {
        &self.spellings
    }

    /// Every object's key (lower case), by id.
    pub fn keys(&self) -> &[String] {
        &self.keys
    }

    /// The object named `name` (any case).
    pub fn object(&self, name: &str) -> Option<ObjectId> {
        match self.ids.get(name) {
            Some(id) => Some(*id),
            None => self.ids.get(&name.to_ascii_lowercase()).copied(),
        }
    }

    /// Object key (lower case) to id, for callers that key by name.
    pub fn ids(&self) -> &HashMap<String, ObjectId> {
        &self.ids
    }

    /// The objects of type `ty` (`None` means `object`; `either`, any of
    /// its members), in id order.
    pub fn objects_of(&self, ty: Option<&Type>) -> Vec<ObjectId> {
        let keys = type_keys(ty);
        let mut res: Vec<ObjectId> = keys
            .iter()
            .filter_map(|key| self.members.get(key))
            .flatten()
            .copied()
            .collect();
        if keys.len() > 1 {
            res.sort_unstable();
            res.dedup();
        }
        res
    }

    /// Whether the object named `name` has type `ty`.
    pub fn has_type(&self, name: &str, ty: Option<&Type>) -> bool {
        let Some(id) = self.object(name) else {
            return false;
        };
        type_keys(ty).iter().any(|key| {
            self.members
                .get(key)
                .is_some_and(|list| list.binary_search(&id).is_ok())
        })
    }
}

/// The type keys of a declaration; no type means `object`.
fn type_keys(ty: Option<&Type>) -> Vec<String> {
    match ty {
        None => vec![ROOT_TYPE.to_owned()],
        Some(Type::Name(name)) => vec![name.key().into_owned()],
        Some(Type::Either(names, _)) => names.iter().map(|it| it.key().into_owned()).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ast::Name;
    use crate::{parse_domain, parse_problem, FileId};

    fn typing(domain: &str, problem: &str) -> Typing {
        Typing::new(
            &parse_domain(domain, FileId(0)).tree,
            &parse_problem(problem, FileId(1)).tree,
        )
    }

    fn names(typing: &Typing, ids: &[ObjectId]) -> Vec<String> {
        ids.iter()
            .map(|id| typing.spellings()[id.0 as usize].clone())
            .collect()
    }

    #[test]
    fn supertypes_either_and_twice_declared_names() {
        let typing = typing(
            "(define (domain d) (:types truck plane - vehicle vehicle place - object
               depot - (either place storage))
             (:constants Home - depot))",
            "(define (problem p) (:domain d)
             (:objects t1 - truck p1 - plane loc - place home - truck free))",
        );
        let of = |ty: &str| {
            let ty = Type::Name(Name::synthetic(ty));
            names(&typing, &typing.objects_of(Some(&ty)))
        };
        assert_eq!(typing.spellings(), ["Home", "t1", "p1", "loc", "free"]);
        assert_eq!(of("vehicle"), ["Home", "t1", "p1"]);
        assert_eq!(of("place"), ["Home", "loc"]);
        assert_eq!(of("storage"), ["Home"]);
        assert_eq!(names(&typing, &typing.objects_of(None)).len(), 5);
        assert!(typing.has_type("HOME", Some(&Type::Name(Name::synthetic("truck")))));
        assert!(!typing.has_type("free", Some(&Type::Name(Name::synthetic("place")))));
        assert!(typing.has_type("free", None));
        assert!(!typing.has_type("nowhere", None));
    }

    #[test]
    fn a_cycle_in_the_hierarchy_does_not_loop() {
        let typing = typing(
            "(define (domain d) (:types a - b b - a))",
            "(define (problem p) (:domain d) (:objects x - a))",
        );
        assert!(typing.has_type("x", Some(&Type::Name(Name::synthetic("b")))));
    }
}
