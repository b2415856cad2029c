//! Errors of the ADKRA engine.

use crate::store::StoreError;

/// Everything that can go wrong feeding experience to ADKRA.
#[derive(Debug, thiserror::Error)]
pub enum AdkraError {
    /// An execution names an action the domain does not define.
    #[error("execution of `{action}`, but the domain has no action `{action}`")]
    UnknownAction {
        /// The action name.
        action: String,
    },
    /// An execution has the wrong number of arguments.
    #[error(
        "execution of `{action}` has {found} arguments, but the action has {expected} parameters"
    )]
    Arity {
        /// The action name.
        action: String,
        /// Parameters of the action.
        expected: usize,
        /// Arguments given.
        found: usize,
    },
    /// An observed fluent is not declared, or has the wrong number of arguments.
    #[error("observed fluent `{fluent}`: {reason}")]
    ObservedFluent {
        /// The fluent as written.
        fluent: String,
        /// What is wrong.
        reason: String,
    },
    /// The problem's initial state cannot be built.
    #[error("the problem's initial state: {0}")]
    Model(String),
    /// The configuration is invalid.
    #[error("invalid ADKRA configuration: {0}")]
    Config(String),
    /// The experience store failed.
    #[error(transparent)]
    Store(#[from] StoreError),
}
