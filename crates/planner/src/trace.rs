//! Execution traces: what an executor reports after dispatching one ground
//! action (its outcome and the fluents sensed), the record both the
//! executor that produces it and the learner that reads it share.
//!
//! ```
//! use planner::trace::{Execution, FluentKey, Outcome};
//!
//! let execution = Execution {
//!     id: None,
//!     action: "GRIP".into(),
//!     args: vec!["nao".into()],
//!     outcome: Outcome::Failed,
//!     observed: [("( HWANGLE  nao )".parse::<FluentKey>().unwrap(), -10.0)].into(),
//!     time: None,
//!     kb_version: None,
//! }
//! .validated()
//! .unwrap();
//! assert_eq!(execution.action, "grip");
//! assert_eq!(execution.observed.keys().next().unwrap().to_string(), "(hwangle nao)");
//! ```
//!
//! Names (action, arguments, fluents) are PDDL names and so case-insensitive;
//! they are kept in lower case, the way the planner compares them.

use std::collections::BTreeMap;
use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Row id of an execution in an experience store.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct ExecutionId(pub i64);

/// Id of one version of the knowledge base (the bound values in force).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct KbVersionId(pub i64);

impl fmt::Display for ExecutionId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

impl fmt::Display for KbVersionId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// How the dispatch of one ground action ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Outcome {
    /// The action achieved its effects; the observed values join the training data.
    Succeeded,
    /// The action was executed and failed.
    Failed,
    /// The executor lost the robot mid-action (disconnect, crash), so the
    /// result is unknown; such a record is neither training data nor a failure
    /// to learn from.
    FailedUnknown,
}

impl Outcome {
    /// Every outcome, in a fixed order (used for stats and messages).
    pub const ALL: [Outcome; 3] = [Outcome::Succeeded, Outcome::Failed, Outcome::FailedUnknown];

    /// The spelling used in JSON Lines and in the store.
    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::Succeeded => "succeeded",
            Outcome::Failed => "failed",
            Outcome::FailedUnknown => "failed-unknown",
        }
    }
}

impl fmt::Display for Outcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Outcome {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        Outcome::ALL
            .into_iter()
            .find(|outcome| outcome.as_str() == text)
            .ok_or_else(|| {
                format!(
                    "unknown outcome `{text}`, expected `succeeded`, `failed` or `failed-unknown`"
                )
            })
    }
}

/// A ground numeric fluent such as `(dist_to wp2 wp1)`, normalised: names in
/// lower case, single spaces. Two keys are equal when they name the same
/// fluent, whatever case and spacing they were written with.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FluentKey {
    name: String,
    args: Vec<String>,
}

/// Why a text is not a ground fluent.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FluentKeyError {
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

impl FluentKey {
    /// Builds a key from a fluent name and its object arguments.
    pub fn new<S: AsRef<str>>(name: &str, args: &[S]) -> Result<FluentKey, FluentKeyError> {
        let mut text = format!("({name}");
        for arg in args {
            text.push(' ');
            text.push_str(arg.as_ref());
        }
        text.push(')');
        text.parse()
    }

    /// The fluent (function) name, lower case.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The object arguments, lower case.
    pub fn args(&self) -> &[String] {
        &self.args
    }
}

impl FromStr for FluentKey {
    type Err = FluentKeyError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let inner = text
            .trim()
            .strip_prefix('(')
            .and_then(|rest| rest.strip_suffix(')'))
            .ok_or_else(|| FluentKeyError::NotParenthesised {
                text: text.to_owned(),
            })?;
        let mut tokens = inner.split_whitespace().map(|token| {
            if is_pddl_name(token) {
                Ok(token.to_ascii_lowercase())
            } else {
                Err(FluentKeyError::InvalidName {
                    text: text.to_owned(),
                    token: token.to_owned(),
                })
            }
        });
        let name = tokens.next().ok_or_else(|| FluentKeyError::MissingName {
            text: text.to_owned(),
        })??;
        let args = tokens.collect::<Result<Vec<_>, _>>()?;
        Ok(FluentKey { name, args })
    }
}

impl fmt::Display for FluentKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}", self.name)?;
        for arg in &self.args {
            write!(f, " {arg}")?;
        }
        f.write_str(")")
    }
}

impl Serialize for FluentKey {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for FluentKey {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct KeyVisitor;
        impl serde::de::Visitor<'_> for KeyVisitor {
            type Value = FluentKey;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a ground fluent such as \"(dist_to wp2 wp1)\"")
            }
            fn visit_str<E: serde::de::Error>(self, text: &str) -> Result<FluentKey, E> {
                text.parse().map_err(E::custom)
            }
        }
        deserializer.deserialize_str(KeyVisitor)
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

/// One dispatched ground action and what was sensed when it was dispatched.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Execution {
    /// Row id in the store; `None` for a record not stored yet.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<ExecutionId>,
    /// The action (operator) name.
    #[serde(deserialize_with = "deserialize_name")]
    pub action: String,
    /// The ground arguments (objects), in parameter order.
    #[serde(deserialize_with = "deserialize_names")]
    pub args: Vec<String>,
    /// How it ended.
    pub outcome: Outcome,
    /// Observed attribute values: ground fluent -> value sensed at dispatch.
    #[serde(deserialize_with = "deserialize_observed")]
    pub observed: BTreeMap<FluentKey, f64>,
    /// When it ran, in seconds on the recorder's clock (e.g. Unix time).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time: Option<f64>,
    /// The knowledge-base version the plan was made with.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kb_version: Option<KbVersionId>,
}

/// Why an execution record cannot be stored.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExecutionError {
    /// The action or an argument is not a PDDL name.
    #[error("{what} `{name}` is not a PDDL name (a letter, then letters, digits, `-` or `_`)")]
    InvalidName {
        /// What the name is of ("action", "argument 2").
        what: String,
        /// The name as given.
        name: String,
    },
    /// An observed value is NaN or infinite.
    #[error("observed value of `{fluent}` is {value}, expected a finite number")]
    NonFiniteValue {
        /// The fluent.
        fluent: FluentKey,
        /// The value.
        value: f64,
    },
    /// The time is NaN or infinite.
    #[error("time is {0}, expected a finite number")]
    NonFiniteTime(f64),
}

impl Execution {
    /// Checks the record and returns it with names in lower case, the form
    /// the store keeps.
    pub fn validated(mut self) -> Result<Execution, ExecutionError> {
        if !is_pddl_name(&self.action) {
            return Err(ExecutionError::InvalidName {
                what: "action".into(),
                name: self.action,
            });
        }
        self.action.make_ascii_lowercase();
        for (arg_idx, arg) in self.args.iter_mut().enumerate() {
            if !is_pddl_name(arg) {
                return Err(ExecutionError::InvalidName {
                    what: format!("argument {}", arg_idx + 1),
                    name: arg.clone(),
                });
            }
            arg.make_ascii_lowercase();
        }
        if let Some((fluent, value)) = self.observed.iter().find(|(_, value)| !value.is_finite()) {
            return Err(ExecutionError::NonFiniteValue {
                fluent: fluent.clone(),
                value: *value,
            });
        }
        if let Some(time) = self.time.filter(|time| !time.is_finite()) {
            return Err(ExecutionError::NonFiniteTime(time));
        }
        Ok(self)
    }
}

fn deserialize_name<'de, D: Deserializer<'de>>(deserializer: D) -> Result<String, D::Error> {
    let name = String::deserialize(deserializer)?;
    if is_pddl_name(&name) {
        Ok(name.to_ascii_lowercase())
    } else {
        Err(serde::de::Error::custom(format_args!(
            "`{name}` is not a PDDL name (a letter, then letters, digits, `-` or `_`)"
        )))
    }
}

fn deserialize_names<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Vec<String>, D::Error> {
    let names = Vec::<String>::deserialize(deserializer)?;
    names
        .into_iter()
        .map(|name| {
            if is_pddl_name(&name) {
                Ok(name.to_ascii_lowercase())
            } else {
                Err(serde::de::Error::custom(format_args!(
                    "argument `{name}` is not a PDDL name (a letter, then letters, digits, `-` or `_`)"
                )))
            }
        })
        .collect()
}

/// Like the derived map deserialiser, but two keys that normalise to the
/// same fluent are an error instead of the last one silently winning.
fn deserialize_observed<'de, D: Deserializer<'de>>(
    deserializer: D,
) -> Result<BTreeMap<FluentKey, f64>, D::Error> {
    struct ObservedVisitor;
    impl<'de> serde::de::Visitor<'de> for ObservedVisitor {
        type Value = BTreeMap<FluentKey, f64>;
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("a map from ground fluents to numbers")
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(
            self,
            mut map: A,
        ) -> Result<Self::Value, A::Error> {
            let mut res = BTreeMap::new();
            while let Some((fluent, value)) = map.next_entry::<FluentKey, f64>()? {
                if !value.is_finite() {
                    return Err(serde::de::Error::custom(format_args!(
                        "value of `{fluent}` is {value}, expected a finite number"
                    )));
                }
                if res.contains_key(&fluent) {
                    return Err(serde::de::Error::custom(format_args!(
                        "fluent `{fluent}` is observed twice (fluents match case- and space-insensitively)"
                    )));
                }
                res.insert(fluent, value);
            }
            Ok(res)
        }
    }
    deserializer.deserialize_map(ObservedVisitor)
}
