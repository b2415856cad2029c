//! The records exchanged between the dispatcher and a robot, shaped like
//! ROSPlan's `rosplan_dispatch_msgs/ActionDispatch` and `ActionFeedback`.
//!
//! ROSPlan sends an `ActionDispatch` (action id, name, parameters as
//! key/value pairs keyed by the operator's parameter names) and the action
//! interface answers with `ActionFeedback` twice: "action enabled" when it
//! starts, then "action achieved" or "action failed". We add what the
//! paper's controller reports beside the status: the attribute values it
//! sensed at dispatch, and (for a simulator, which knows) why it failed.

use std::collections::BTreeMap;

use planner::trace::GroundAtom;
use serde::{Deserialize, Serialize};

/// One `diagnostic_msgs/KeyValue`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct KeyValue {
    /// The operator's parameter name, without `?`.
    pub key: String,
    /// The object bound to it.
    pub value: String,
}

/// `rosplan_dispatch_msgs/ActionDispatch`: one ground action sent to the
/// robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ActionDispatch {
    /// Unique per dispatcher run; feedback refers to it.
    pub action_id: u64,
    /// Which plan (of the task's plans and replans) the action belongs to.
    pub plan_id: u64,
    /// The action name, lower case.
    pub name: String,
    /// The arguments in the operator's parameter order, keyed by parameter
    /// name (without `?`), lower case.
    pub parameters: Vec<KeyValue>,
}

impl ActionDispatch {
    /// The value bound to parameter `key` (case-insensitive, `?` optional).
    pub fn parameter(&self, key: &str) -> Option<&str> {
        let key = key.strip_prefix('?').unwrap_or(key);
        self.parameters
            .iter()
            .find(|it| it.key.eq_ignore_ascii_case(key))
            .map(|it| it.value.as_str())
    }

    /// The arguments in parameter order.
    pub fn args(&self) -> Vec<String> {
        self.parameters.iter().map(|it| it.value.clone()).collect()
    }

    /// `(name arg ...)`.
    pub fn to_pddl(&self) -> String {
        let mut res = format!("({}", self.name);
        for parameter in &self.parameters {
            res.push(' ');
            res.push_str(&parameter.value);
        }
        res.push(')');
        res
    }
}

/// The status values of `ActionFeedback` (ROSPlan's string form:
/// "action enabled", "action achieved", "action failed"), plus the
/// dispatcher's own verdict when the robot was lost mid-action.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FeedbackStatus {
    /// The robot accepted the action and started it.
    Enabled,
    /// The action achieved its effects.
    Achieved,
    /// The action was executed and failed.
    Failed,
    /// The outcome is unknown: the robot disconnected (or crashed) after
    /// the action was enabled and before it reported an end.
    FailedUnknown,
}

impl FeedbackStatus {
    /// Whether the status ends an action.
    pub(crate) fn is_final(self) -> bool {
        self != FeedbackStatus::Enabled
    }
}

/// `rosplan_dispatch_msgs/ActionFeedback` with the observations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ActionFeedback {
    /// The dispatched action this answers.
    pub action_id: u64,
    /// What happened.
    pub status: FeedbackStatus,
    /// Attribute values sensed at dispatch, as ground fluents of the domain
    /// (e.g. `(dist_to wp2 wp1)` -> 24.6).
    #[serde(default)]
    pub observed: BTreeMap<GroundAtom, f64>,
    /// For a failure, the attributes that really caused it when the robot
    /// knows (a simulator or a true-model backend does; a real robot
    /// usually does not). Used only to score detection (Table 1), never to
    /// learn.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub causes: Vec<GroundAtom>,
}

impl ActionFeedback {
    /// Feedback with no observations.
    pub fn new(action_id: u64, status: FeedbackStatus) -> ActionFeedback {
        ActionFeedback {
            action_id,
            status,
            observed: BTreeMap::new(),
            causes: Vec::new(),
        }
    }
}
