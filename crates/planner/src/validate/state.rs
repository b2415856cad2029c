//! A lifted world state: the true atoms and the defined fluent values, keyed
//! by case-folded names so that lookups ignore spelling.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

/// A ground atom or fluent: `(name arg1 ... argn)`, all lower case.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GroundAtom {
    /// Predicate or function name, lower case.
    pub name: String,
    /// Object names, lower case.
    pub args: Vec<String>,
}

impl GroundAtom {
    /// Builds an atom, folding the case of every name.
    pub fn new(name: &str, args: &[&str]) -> GroundAtom {
        GroundAtom {
            name: name.to_ascii_lowercase(),
            args: args.iter().map(|it| it.to_ascii_lowercase()).collect(),
        }
    }
}

impl fmt::Display for GroundAtom {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}", self.name)?;
        for arg in &self.args {
            write!(f, " {arg}")?;
        }
        write!(f, ")")
    }
}

/// A state under the closed-world assumption: atoms not listed are false,
/// fluents not listed are undefined.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct State {
    atoms: BTreeSet<GroundAtom>,
    fluents: BTreeMap<GroundAtom, f64>,
}

impl State {
    /// Whether `(predicate args...)` is true (case-insensitive).
    pub fn holds_atom(&self, predicate: &str, args: &[&str]) -> bool {
        self.atoms.contains(&GroundAtom::new(predicate, args))
    }

    /// The value of `(name args...)`, `None` when undefined
    /// (case-insensitive).
    pub fn fluent(&self, name: &str, args: &[&str]) -> Option<f64> {
        self.fluents.get(&GroundAtom::new(name, args)).copied()
    }

    /// Whether a ground atom is true.
    pub fn contains(&self, atom: &GroundAtom) -> bool {
        self.atoms.contains(atom)
    }

    /// The value of a ground fluent, `None` when undefined.
    pub fn value(&self, fluent: &GroundAtom) -> Option<f64> {
        self.fluents.get(fluent).copied()
    }

    /// Makes an atom true.
    pub fn insert_atom(&mut self, atom: GroundAtom) {
        self.atoms.insert(atom);
    }

    /// Makes an atom false.
    pub fn remove_atom(&mut self, atom: &GroundAtom) {
        self.atoms.remove(atom);
    }

    /// Defines or overwrites a fluent value.
    pub fn set_value(&mut self, fluent: GroundAtom, value: f64) {
        self.fluents.insert(fluent, value);
    }

    /// The true atoms, sorted.
    pub fn atoms(&self) -> impl Iterator<Item = &GroundAtom> {
        self.atoms.iter()
    }

    /// The true atoms of one predicate (lower case), sorted.
    pub fn atoms_named<'s>(&'s self, predicate: &'s str) -> impl Iterator<Item = &'s GroundAtom> {
        let start = GroundAtom {
            name: predicate.to_string(),
            args: Vec::new(),
        };
        self.atoms
            .range(start..)
            .take_while(move |atom| atom.name == predicate)
    }

    /// The defined fluents with their values, sorted by fluent.
    pub fn fluents(&self) -> impl Iterator<Item = (&GroundAtom, f64)> {
        self.fluents.iter().map(|(fluent, value)| (fluent, *value))
    }
}
