//! The messages, one JSON object per line, tagged by `type`.

use serde::{Deserialize, Serialize};

use crate::exec::{ActionDispatch, ActionFeedback};

/// The protocol name and version both sides send in `hello`.
pub const PROTOCOL: &str = "pddl-refine-robot/1";

/// Every message of the protocol.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "kebab-case")]
pub enum Message {
    /// First message of each side on a new connection.
    Hello {
        /// [`PROTOCOL`].
        protocol: String,
        /// The robot's name (robot side only).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        robot: Option<String>,
    },
    /// Executor -> robot: run this action.
    Dispatch {
        /// The action.
        dispatch: ActionDispatch,
    },
    /// Robot -> executor: `enabled` when the action starts, then exactly
    /// one of `achieved` / `failed`.
    Feedback {
        /// The feedback.
        feedback: ActionFeedback,
    },
    /// Executor -> robot: put the world back into its initial state.
    Reset,
    /// Robot -> executor: the reset is done.
    Ready,
    /// Either side: the last message could not be handled.
    Error {
        /// What went wrong.
        message: String,
    },
}

impl Message {
    /// The message as one line (with its newline).
    pub(crate) fn to_line(&self) -> String {
        // Plain strings, numbers and string-keyed maps always serialise.
        let mut res = serde_json::to_string(self).unwrap_or_default();
        res.push('\n');
        res
    }

    /// Parses one line.
    pub(crate) fn from_line(line: &str) -> Result<Message, String> {
        serde_json::from_str(line.trim_end()).map_err(|error| error.to_string())
    }
}
