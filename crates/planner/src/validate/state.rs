//! A lifted world state: the true atoms and the defined fluent values, keyed
//! by case-folded names so that lookups ignore spelling.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

/// A ground atom or fluent, `(dist_to wp2 wp1)`: the one type every tool
/// names a ground predicate or function by (the validator's states, an
/// execution's observed fluents, ADKRA's bounds, the store). Names are kept
/// in lower case, so two atoms are equal when they name the same thing
/// whatever case they were written in.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GroundAtom {
    /// Predicate or function name, lower case.
    pub name: String,
    /// Object names, lower case.
    pub args: Vec<String>,
}

/// Why a text or a name is not a ground atom.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GroundAtomError {
    /// The text does not start with `(` or end with `)`.
    #[error("invalid fluent `{text}`: expected `(name arg ...)` in parentheses")]
    NotParenthesised {
        /// The text as given.
        text: String,
    },
    /// `()` with nothing inside.
    #[error("invalid fluent `{text}`: the fluent name is missing, expected `(name arg ...)`")]
    MissingName {
        /// The text as given.
        text: String,
    },
    /// A token that is not a PDDL name (nested parentheses, a variable, a number...).
    #[error("invalid fluent `{text}`: `{token}` is not a PDDL name (a letter, then letters, digits, `-` or `_`)")]
    InvalidName {
        /// The text as given.
        text: String,
        /// The offending token.
        token: String,
    },
}

impl GroundAtom {
    /// Builds an atom from names already known to be PDDL names (read from
    /// a parsed file), folding their case.
    pub fn new(name: &str, args: &[&str]) -> GroundAtom {
        GroundAtom {
            name: name.to_ascii_lowercase(),
            args: args.iter().map(|it| it.to_ascii_lowercase()).collect(),
        }
    }

    /// Builds an atom from names given from outside (an execution record, a
    /// message), refusing any that is not a PDDL name.
    pub fn checked<S: AsRef<str>>(name: &str, args: &[S]) -> Result<GroundAtom, GroundAtomError> {
        let written = || {
            let mut text = format!("({name}");
            for arg in args {
                text.push(' ');
                text.push_str(arg.as_ref());
            }
            text.push(')');
            text
        };
        if name.trim().is_empty() {
            return Err(GroundAtomError::MissingName { text: written() });
        }
        let folded = |token: &str| {
            if is_pddl_name(token) {
                Ok(token.to_ascii_lowercase())
            } else {
                Err(GroundAtomError::InvalidName {
                    text: written(),
                    token: token.to_owned(),
                })
            }
        };
        Ok(GroundAtom {
            name: folded(name)?,
            args: args
                .iter()
                .map(|it| folded(it.as_ref()))
                .collect::<Result<_, _>>()?,
        })
    }

    /// The predicate or function name, lower case.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The object arguments, lower case.
    pub fn args(&self) -> &[String] {
        &self.args
    }
}

/// Reads `(name arg ...)` in any case and spacing.
impl std::str::FromStr for GroundAtom {
    type Err = GroundAtomError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let inner = text
            .trim()
            .strip_prefix('(')
            .and_then(|rest| rest.strip_suffix(')'))
            .ok_or_else(|| GroundAtomError::NotParenthesised {
                text: text.to_owned(),
            })?;
        let mut tokens = inner.split_whitespace().map(|token| {
            if is_pddl_name(token) {
                Ok(token.to_ascii_lowercase())
            } else {
                Err(GroundAtomError::InvalidName {
                    text: text.to_owned(),
                    token: token.to_owned(),
                })
            }
        });
        let name = tokens.next().ok_or_else(|| GroundAtomError::MissingName {
            text: text.to_owned(),
        })??;
        let args = tokens.collect::<Result<Vec<_>, _>>()?;
        Ok(GroundAtom { name, args })
    }
}

/// As text, `"(dist_to wp2 wp1)"` (how execution records write it).
impl serde::Serialize for GroundAtom {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> serde::Deserialize<'de> for GroundAtom {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct AtomVisitor;
        impl serde::de::Visitor<'_> for AtomVisitor {
            type Value = GroundAtom;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a ground fluent such as \"(dist_to wp2 wp1)\"")
            }
            fn visit_str<E: serde::de::Error>(self, text: &str) -> Result<GroundAtom, E> {
                text.parse().map_err(E::custom)
            }
        }
        deserializer.deserialize_str(AtomVisitor)
    }
}

/// A PDDL name: a letter followed by letters, digits, `-` or `_`.
pub fn is_pddl_name(text: &str) -> bool {
    let mut chars = text.chars();
    chars
        .next()
        .is_some_and(|first| first.is_ascii_alphabetic())
        && chars.all(|it| it.is_ascii_alphanumeric() || it == '-' || it == '_')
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
    pub(crate) fn atoms_named<'s>(
        &'s self,
        predicate: &'s str,
    ) -> impl Iterator<Item = &'s GroundAtom> {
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
