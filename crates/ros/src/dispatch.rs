//! Which dispatches the node takes, and how a ROSPlan `ActionDispatch`
//! becomes the executor's [`ActionDispatch`].
//!
//! ROSPlan runs one action interface per operator and every interface
//! hears every dispatch, so a dispatch for another operator is routine
//! (ignored, logged at debug). A dispatch for a served operator that lacks
//! one of its parameters is refused without feedback, as
//! `RPActionInterface` refuses it ("malformed parameters").

use std::collections::BTreeMap;
use std::fmt;

use nao_exec::exec::{parameter_key, ActionDispatch, FeedbackStatus, KeyValue};
use pddl_parse::ast::Domain;

use crate::effects::Operator;
use crate::msg::rosplan_dispatch_msgs;

/// The operators this node serves: the backend's actions that the domain
/// defines, each with its parameter keys in the operator's order.
#[derive(Debug, Clone, PartialEq)]
pub struct Served {
    /// Lower-case action name -> parameter keys (without `?`, lower case).
    operators: BTreeMap<String, Vec<String>>,
    /// Actions the backend serves that the domain does not define.
    missing: Vec<String>,
}

impl Served {
    /// The actions of `backend_actions` that `domain` defines.
    pub fn new(domain: &Domain, backend_actions: &[&str]) -> Served {
        let mut operators = BTreeMap::new();
        let mut missing = Vec::new();
        for name in backend_actions {
            match Operator::find(domain, name) {
                Some(operator) => {
                    let keys = operator.parameters.iter().map(|it| parameter_key(&it.name));
                    operators.insert(name.to_ascii_lowercase(), keys.collect());
                }
                None => missing.push(name.to_ascii_lowercase()),
            }
        }
        Served { operators, missing }
    }

    /// Whether dispatches of `name` are ours (case-insensitive: PDDL names are).
    pub fn serves(&self, name: &str) -> bool {
        self.operators.contains_key(&name.to_ascii_lowercase())
    }

    /// The served action names, sorted.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.operators.keys().map(String::as_str)
    }

    /// Backend actions the domain lacks (never served).
    pub fn missing(&self) -> &[String] {
        &self.missing
    }

    fn parameter_keys(&self, name: &str) -> Option<&[String]> {
        self.operators
            .get(&name.to_ascii_lowercase())
            .map(Vec::as_slice)
    }
}

/// Why a dispatch is not executed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Refusal {
    /// Another interface's operator (or ROSPlan's `cancel_action`, which
    /// means nothing to actions that end before the next dispatch is read).
    NotServed(String),
    /// A served operator with a dispatch that cannot be executed.
    Malformed {
        /// The action name.
        action: String,
        /// What is wrong.
        reason: String,
    },
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Refusal::NotServed(name) => write!(f, "`{name}` is not served here"),
            Refusal::Malformed { action, reason } => {
                write!(f, "malformed dispatch of `{action}`: {reason}")
            }
        }
    }
}

/// The executor's dispatch for `msg`: parameters in the operator's order,
/// keys and objects lower case, extra keys dropped (as `RPActionInterface`
/// binds only the operator's parameters).
pub fn convert(
    msg: &rosplan_dispatch_msgs::ActionDispatch,
    served: &Served,
) -> Result<ActionDispatch, Refusal> {
    let Some(keys) = served.parameter_keys(&msg.name) else {
        return Err(Refusal::NotServed(msg.name.clone()));
    };
    let malformed = |reason: String| Refusal::Malformed {
        action: msg.name.clone(),
        reason,
    };
    let action_id = u64::try_from(msg.action_id)
        .map_err(|_| malformed(format!("negative action_id {}", msg.action_id)))?;
    let mut parameters = Vec::with_capacity(keys.len());
    for key in keys {
        let value = msg
            .parameters
            .iter()
            .find(|it| it.key.eq_ignore_ascii_case(key))
            .map(|it| it.value.trim())
            .ok_or_else(|| malformed(format!("missing parameter `{key}`")))?;
        if value.is_empty() || value.contains(char::is_whitespace) {
            return Err(malformed(format!("parameter `{key}` is `{value}`")));
        }
        parameters.push(KeyValue {
            key: key.clone(),
            value: value.to_ascii_lowercase(),
        });
    }
    Ok(ActionDispatch {
        action_id,
        // Informational only; the executor's ids are unsigned.
        plan_id: u64::try_from(msg.plan_id).unwrap_or(0),
        name: msg.name.to_ascii_lowercase(),
        parameters,
    })
}

/// The feedback `RPActionInterface` publishes: the dispatch's action id
/// and a status, nothing else (its `plan_id` stays 0 and `information`
/// empty; ROSPlan's dispatchers match feedback by action id alone).
pub fn feedback(action_id: u64, status: FeedbackStatus) -> rosplan_dispatch_msgs::ActionFeedback {
    type Msg = rosplan_dispatch_msgs::ActionFeedback;
    let status = match status {
        FeedbackStatus::Enabled => Msg::ACTION_ENABLED,
        FeedbackStatus::Achieved => Msg::ACTION_SUCCEEDED_TO_GOAL_STATE,
        // ROSPlan has no "unknown outcome": the dispatcher replans either way.
        FeedbackStatus::Failed | FeedbackStatus::FailedUnknown => Msg::ACTION_FAILED,
    };
    Msg {
        // Came from an i32 in `convert`.
        action_id: i32::try_from(action_id).unwrap_or(i32::MAX),
        status,
        ..Msg::default()
    }
}

/// The bindings of an operator's parameters for a converted dispatch.
pub fn bindings(dispatch: &ActionDispatch) -> planner::validate::Bindings {
    let mut res = planner::validate::Bindings::default();
    for parameter in &dispatch.parameters {
        res.bind(&parameter.key, &parameter.value);
    }
    res
}

/// Whether every step of a parsed plan can be dispatched: each names an
/// operator of the domain with all its parameters. ROSPlan's simple parser
/// keys parameters by asking the knowledge base for the operator; when that
/// call fails it sends the step with none, and the action interface then
/// refuses it and never answers, so the dispatcher waits forever.
pub fn check_plan(
    plan: &[rosplan_dispatch_msgs::ActionDispatch],
    served: &Served,
) -> Result<(), Refusal> {
    plan.iter()
        .try_for_each(|step| convert(step, served).map(drop))
}
