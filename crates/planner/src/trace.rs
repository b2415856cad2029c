//! Execution traces: what an executor reports after dispatching one ground
//! action (its outcome and the fluents sensed), the record both the
//! executor that produces it and the learner that reads it share.
//!
//! ```
//! use planner::trace::{Execution, GroundAtom, Outcome};
//!
//! let execution = Execution {
//!     id: None,
//!     action: "GRIP".into(),
//!     args: vec!["nao".into()],
//!     outcome: Outcome::Failed,
//!     observed: [("( HWANGLE  nao )".parse::<GroundAtom>().unwrap(), -10.0)].into(),
//!     time: None,
//!     kb_version: None,
//!     probe: false,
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

pub use crate::validate::{is_pddl_name, GroundAtom, GroundAtomError};

use serde::{Deserialize, Deserializer, Serialize};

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
    pub observed: BTreeMap<GroundAtom, f64>,
    /// When it ran, in seconds on the recorder's clock (e.g. Unix time).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time: Option<f64>,
    /// The knowledge-base version the plan was made with.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kb_version: Option<KbVersionId>,
    /// Whether it ran as an exploration probe: planned with optimistic
    /// knowledge beyond a learned bound's safe value, under a risk budget.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub probe: bool,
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
        fluent: GroundAtom,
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
) -> Result<BTreeMap<GroundAtom, f64>, D::Error> {
    struct ObservedVisitor;
    impl<'de> serde::de::Visitor<'de> for ObservedVisitor {
        type Value = BTreeMap<GroundAtom, f64>;
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            f.write_str("a map from ground fluents to numbers")
        }
        fn visit_map<A: serde::de::MapAccess<'de>>(
            self,
            mut map: A,
        ) -> Result<Self::Value, A::Error> {
            let mut res = BTreeMap::new();
            while let Some((fluent, value)) = map.next_entry::<GroundAtom, f64>()? {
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
