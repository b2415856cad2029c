//! Changes as ROSPlan knowledge items, and the knowledge base's state as a
//! planner [`State`].
//!
//! An item names its arguments as `RPActionInterface` does: each value is
//! keyed by the parameter name of the predicate's (or function's)
//! declaration, without `?`. The knowledge base matches items by name and
//! values only, so the keys are for people reading `rosservice` output.

use std::collections::BTreeMap;

use adkra::experience::FluentKey;
use pddl_parse::ast::{Domain, Skeleton};
use planner::validate::{GroundAtom, State};

use crate::effects::{Change, NumericOp};
use crate::msg::diagnostic_msgs::KeyValue;
use crate::msg::rosplan_knowledge_msgs::{
    KnowledgeItem, KnowledgeUpdateServiceArrayRequest as UpdateRequest,
};

/// The changes for fluents the robot sensed: each assigned its sensed
/// value. Fluents whose function the domain does not declare are returned
/// apart: the knowledge base would keep them, and a problem generated
/// from it would then not parse.
pub fn sensed(domain: &Domain, observed: &BTreeMap<FluentKey, f64>) -> (Vec<Change>, Vec<String>) {
    let mut changes = Vec::new();
    let mut undeclared = Vec::new();
    for (key, value) in observed {
        let fluent = GroundAtom {
            name: key.name().to_ascii_lowercase(),
            args: key
                .args()
                .iter()
                .map(|it| it.to_ascii_lowercase())
                .collect(),
        };
        if function_skeleton(domain, &fluent.name).is_some() {
            changes.push(Change::Numeric {
                fluent,
                op: NumericOp::Assign,
                value: *value,
            });
        } else {
            undeclared.push(fluent.to_string());
        }
    }
    (changes, undeclared)
}

/// One `update_array` request writing `changes` in order.
pub fn update_request(domain: &Domain, changes: &[Change]) -> UpdateRequest {
    let mut request = UpdateRequest::default();
    for change in changes {
        let (update_type, item) = item(domain, change);
        request.update_type.push(update_type);
        request.knowledge.push(item);
    }
    request
}

/// The update type and knowledge item of one change.
pub fn item(domain: &Domain, change: &Change) -> (u8, KnowledgeItem) {
    match change {
        Change::Add(atom) => (
            UpdateRequest::ADD_KNOWLEDGE,
            fact(predicate_skeleton(domain, &atom.name), atom),
        ),
        Change::Delete(atom) => (
            UpdateRequest::REMOVE_KNOWLEDGE,
            fact(predicate_skeleton(domain, &atom.name), atom),
        ),
        Change::Numeric { fluent, op, value } => {
            let mut item = KnowledgeItem {
                knowledge_type: KnowledgeItem::FUNCTION,
                attribute_name: fluent.name.clone(),
                values: values(function_skeleton(domain, &fluent.name), &fluent.args),
                function_value: *value,
                ..KnowledgeItem::default()
            };
            item.assign_op = match op {
                NumericOp::Assign => KnowledgeItem::AP_ASSIGN,
                NumericOp::Increase => KnowledgeItem::AP_INCREASE,
                NumericOp::Decrease => KnowledgeItem::AP_DECREASE,
            };
            (UpdateRequest::ADD_KNOWLEDGE, item)
        }
    }
}

fn fact(skeleton: Option<&Skeleton>, atom: &GroundAtom) -> KnowledgeItem {
    KnowledgeItem {
        knowledge_type: KnowledgeItem::FACT,
        attribute_name: atom.name.clone(),
        values: values(skeleton, &atom.args),
        ..KnowledgeItem::default()
    }
}

/// `args` keyed by the declaration's parameter names (empty keys past
/// them, for an undeclared name).
fn values(skeleton: Option<&Skeleton>, args: &[String]) -> Vec<KeyValue> {
    args.iter()
        .enumerate()
        .map(|(idx, value)| KeyValue {
            key: skeleton
                .and_then(|it| it.params.get(idx))
                .map(|it| nao_exec::exec::parameter_key(&it.name))
                .unwrap_or_default(),
            value: value.clone(),
        })
        .collect()
}

fn predicate_skeleton<'d>(domain: &'d Domain, name: &str) -> Option<&'d Skeleton> {
    domain.predicates.iter().find(|it| it.name.is(name))
}

fn function_skeleton<'d>(domain: &'d Domain, name: &str) -> Option<&'d Skeleton> {
    domain
        .functions
        .iter()
        .map(|it| &it.skeleton)
        .find(|it| it.name.is(name))
}

/// The state the knowledge base holds: its true facts (explicitly false
/// ones left out, as the closed world has them false anyway) and its
/// function values.
pub fn state_of(facts: &[KnowledgeItem], functions: &[KnowledgeItem]) -> State {
    let mut state = State::default();
    let ground = |item: &KnowledgeItem| {
        let args: Vec<&str> = item.values.iter().map(|it| it.value.as_str()).collect();
        GroundAtom::new(&item.attribute_name, &args)
    };
    for item in facts {
        if item.knowledge_type == KnowledgeItem::FACT && !item.is_negative {
            state.insert_atom(ground(item));
        }
    }
    for item in functions {
        if item.knowledge_type == KnowledgeItem::FUNCTION {
            state.set_value(ground(item), item.function_value);
        }
    }
    state
}
