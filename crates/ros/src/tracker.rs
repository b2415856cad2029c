//! Pairs ROSPlan's dispatches with their final feedback and turns each pair
//! into the [`Execution`] ADKRA learns from.
//!
//! ROSPlan's topics say little: a dispatch names the action and its
//! parameters, the feedback only the action id and a status (its `plan_id`
//! stays 0, and the simple parser numbers every plan's actions from 0), so
//! a feedback belongs to the last dispatch of its action id. What the robot
//! sensed is not in the feedback either: the action interface writes it to
//! the knowledge base before its final feedback, so the observed values are
//! read from there ([`observed`]).
//!
//! The dispatcher's dispatch topic and the action interfaces' feedback
//! topics are latched: every new subscription, so every reconnection to a
//! master, hears the last message again. [`Tracker`] takes the first
//! dispatch of a connection that repeats the last one heard before it as
//! that replay, so no execution is recorded twice; a replayed final
//! feedback finds no dispatch waiting for it. (A node started after a
//! dispatch cannot tell the latched one from a new one: it records it.)

use std::collections::{BTreeMap, BTreeSet};

use adkra::attributes::DomainAttributes;
use adkra::experience::{Execution, GroundAtom, KbVersionId, Outcome};
use nao_exec::exec::ActionDispatch;
use pddl_parse::ast::{self, NumExpr, NumExprKind};

use crate::msg::rosplan_dispatch_msgs::{
    ActionDispatch as DispatchMsg, ActionFeedback as FeedbackMsg,
};
use crate::msg::rosplan_knowledge_msgs::KnowledgeItem;

/// The outcome a feedback status ends an action with; `None` for the
/// statuses that do not end it (enabled, dispatched, precondition false:
/// the dispatcher's, sent instead of a dispatch).
pub(crate) fn final_outcome(status: i32) -> Option<Outcome> {
    match status {
        FeedbackMsg::ACTION_SUCCEEDED_TO_GOAL_STATE => Some(Outcome::Succeeded),
        FeedbackMsg::ACTION_FAILED => Some(Outcome::Failed),
        _ => None,
    }
}

/// The ground fluents of `dispatch`'s attributes whose function is
/// `observed` (the robot senses it): what the execution record needs.
/// Empty for an action without numeric conditions, or one `attributes`
/// does not know.
pub(crate) fn needed_fluents(
    attributes: &DomainAttributes,
    observed: &BTreeSet<String>,
    dispatch: &ActionDispatch,
) -> Vec<GroundAtom> {
    let Some(table) = attributes.action(&dispatch.name) else {
        return Vec::new();
    };
    let Ok(grounding) = adkra::attributes::Grounding::new(table, &dispatch.args()) else {
        return Vec::new();
    };
    let mut res = BTreeSet::new();
    for attribute in &table.attributes {
        visit_fluents(attribute, &mut |fluent| {
            if observed.contains(&*fluent.function.key()) {
                res.extend(grounding.ground_fluent(fluent));
            }
        });
    }
    res.into_iter().collect()
}

fn visit_fluents(expr: &NumExpr, visit: &mut impl FnMut(&ast::FluentTerm)) {
    match &expr.kind {
        NumExprKind::Fluent(fluent) => visit(fluent),
        NumExprKind::Op(_, operands) => {
            for operand in operands {
                visit_fluents(operand, visit);
            }
        }
        NumExprKind::Neg(inner) => visit_fluents(inner, visit),
        _ => {}
    }
}

/// The values of the `needed` fluents among the knowledge base's function
/// items; a fluent the knowledge base lacks is left out.
pub fn observed(items: &[KnowledgeItem], needed: &[GroundAtom]) -> BTreeMap<GroundAtom, f64> {
    let mut res = BTreeMap::new();
    for item in items {
        if item.knowledge_type != KnowledgeItem::FUNCTION || !item.function_value.is_finite() {
            continue;
        }
        let args: Vec<&str> = item.values.iter().map(|it| it.value.as_str()).collect();
        if let Ok(key) = GroundAtom::checked(&item.attribute_name, &args) {
            if needed.contains(&key) {
                res.insert(key, item.function_value);
            }
        }
    }
    res
}

/// A dispatch waiting for its final feedback.
#[derive(Debug, Clone, PartialEq)]
pub struct Pending {
    /// The dispatch, parameters in the operator's order.
    pub dispatch: ActionDispatch,
    /// The fluents its execution record needs.
    pub needed: Vec<GroundAtom>,
    /// Their values in the knowledge base when the dispatch arrived.
    pub planned: BTreeMap<GroundAtom, f64>,
    /// The KB version in force when it was dispatched.
    pub kb_version: Option<KbVersionId>,
}

/// The execution record of a finished dispatch. Its observed values are
/// `sensed`, those read after the final feedback, never `planned`: the
/// paper's failure data and training data are the attribute values
/// "measured online during execution" (section 5.4), and the action
/// interface writes what it measured to the knowledge base before that
/// feedback. At dispatch the knowledge base still holds the planner's
/// belief (the value the plan was made for), and a belief recorded as a
/// reading would put the model's own assumption into TD; so a fluent the
/// second read lacks is left out, not filled in from the first.
pub fn execution(
    pending: &Pending,
    outcome: Outcome,
    sensed: &BTreeMap<GroundAtom, f64>,
    time: f64,
) -> Execution {
    Execution {
        id: None,
        action: pending.dispatch.name.clone(),
        args: pending.dispatch.args(),
        outcome,
        observed: sensed.clone(),
        time: Some(time),
        kb_version: pending.kb_version,
        probe: false,
    }
}

/// What a dispatch message is to the tracker.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum DispatchSeen {
    /// A new dispatch: read the knowledge base and [`Tracker::insert`] it.
    New,
    /// The latched replay of the last dispatch heard before this connection.
    Replayed,
}

/// What a feedback message is to the tracker.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum FeedbackSeen {
    /// Not an end (enabled, dispatched, precondition false).
    NotFinal,
    /// The latched replay of the last final feedback heard before this
    /// connection (no dispatch waits for it).
    Replayed,
    /// A final feedback for an action id with no dispatch waiting (never
    /// heard, or already finished).
    Unknown,
    /// A dispatch ended.
    Finished(Box<Pending>, Outcome),
}

/// The dispatches waiting for their feedback, and what was heard last on
/// each topic (to recognise latched replays).
#[derive(Debug, Default)]
pub(crate) struct Tracker {
    pending: BTreeMap<i32, Pending>,
    last_dispatch: Option<DispatchMsg>,
    last_final: Option<(i32, i32)>,
    /// The next dispatch is the first of a connection.
    fresh_dispatch: bool,
    /// The next final feedback is the first of a connection.
    fresh_feedback: bool,
}

impl Tracker {
    /// A new connection: its first messages may be latched replays.
    pub fn connected(&mut self) {
        self.fresh_dispatch = true;
        self.fresh_feedback = true;
    }

    /// Classifies a dispatch message (and remembers it).
    pub fn dispatch(&mut self, msg: &DispatchMsg) -> DispatchSeen {
        let replayed =
            std::mem::take(&mut self.fresh_dispatch) && self.last_dispatch.as_ref() == Some(msg);
        self.last_dispatch = Some(msg.clone());
        if replayed {
            DispatchSeen::Replayed
        } else {
            DispatchSeen::New
        }
    }

    /// Waits for the feedback of `pending` under `action_id`. A dispatch
    /// still waiting under the same id is returned: its feedback never came
    /// (the robot was lost, or the plan was replaced).
    pub fn insert(&mut self, action_id: i32, pending: Pending) -> Option<Pending> {
        self.pending.insert(action_id, pending)
    }

    /// Classifies a feedback message; a final one takes its dispatch out.
    pub fn feedback(&mut self, msg: &FeedbackMsg) -> FeedbackSeen {
        let Some(outcome) = final_outcome(msg.status) else {
            return FeedbackSeen::NotFinal;
        };
        let key = (msg.action_id, msg.status);
        let repeats = std::mem::take(&mut self.fresh_feedback) && self.last_final == Some(key);
        self.last_final = Some(key);
        // A dispatch waiting under the id makes it real even when it
        // repeats the last one (a new plan numbers its actions from 0 again).
        match self.pending.remove(&msg.action_id) {
            Some(pending) => FeedbackSeen::Finished(Box::new(pending), outcome),
            None if repeats => FeedbackSeen::Replayed,
            None => FeedbackSeen::Unknown,
        }
    }

    /// Takes out every dispatch still waiting (its plan is over).
    pub fn drain(&mut self) -> Vec<Pending> {
        std::mem::take(&mut self.pending).into_values().collect()
    }

    /// How many dispatches wait for their feedback.
    pub(crate) fn n_pending(&self) -> usize {
        self.pending.len()
    }
}
