//! Execution records and the JSON Lines form other stacks use to feed them
//! to us. The records themselves ([`Execution`], [`Outcome`], [`GroundAtom`])
//! are [`planner::trace`]'s, shared with the executor that produces them;
//! this module re-exports them beside their import format.
//!
//! One execution per line:
//!
//! ```
//! use adkra::experience::{parse_json_line, Outcome};
//!
//! let line = r#"{"action": "grip", "args": ["nao", "redcup", "wp2", "wp1", "grp"],
//!   "outcome": "failed", "observed": {"( DIST_TO wp2  WP1 )": 26, "(hwangle nao)": -10}}"#;
//! let execution = parse_json_line(&line.replace('\n', "")).unwrap();
//! assert_eq!(execution.outcome, Outcome::Failed);
//! let keys: Vec<String> = execution.observed.keys().map(|key| key.to_string()).collect();
//! assert_eq!(keys, ["(dist_to wp2 wp1)", "(hwangle nao)"]);
//! ```

use serde_json::error::Category;

pub use planner::trace::{
    is_pddl_name, Execution, ExecutionError, ExecutionId, GroundAtom, GroundAtomError, KbVersionId,
    Outcome,
};

/// A line of JSON Lines that is not a valid execution record.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("column {column}: {message}")]
pub struct JsonLineError {
    /// 1-based column, counted in bytes as serde_json does; it points at the
    /// end of the offending token (or of the line, for a missing field).
    pub column: usize,
    /// What was wrong and what was expected.
    pub message: String,
}

/// Parses one JSON Lines record.
pub fn parse_json_line(line: &str) -> Result<Execution, JsonLineError> {
    serde_json::from_str::<Execution>(line).map_err(|err| {
        let mut message = err.to_string();
        // serde_json appends " at line L column C"; we report the position
        // ourselves, with the line number of the whole file.
        if let Some(position_idx) = message.rfind(" at line ") {
            message.truncate(position_idx);
        }
        if matches!(err.classify(), Category::Syntax | Category::Eof) {
            message = format!("invalid JSON: {message}");
        }
        JsonLineError {
            column: err.column(),
            message,
        }
    })
}

/// The canonical JSON Lines form of a record (no trailing newline): fields
/// in declaration order, absent optional fields left out, fluents sorted.
pub(crate) fn to_json_line(execution: &Execution) -> String {
    // Serialising plain strings, numbers and maps with string keys cannot fail.
    serde_json::to_string(execution).unwrap_or_default()
}
