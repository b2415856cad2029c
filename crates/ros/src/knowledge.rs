//! Changes as ROSPlan knowledge items, and the knowledge base's state as a
//! planner [`State`].
//!
//! An item names its arguments as `RPActionInterface` does: each value is
//! keyed by the parameter name of the predicate's (or function's)
//! declaration, without `?`. The knowledge base matches items by name and
//! values only, so the keys are for people reading `rosservice` output.

use std::collections::BTreeMap;

use adkra::experience::GroundAtom;
use pddl_parse::ast::{Domain, Skeleton};
use planner::validate::State;

use crate::effects::{Change, NumericOp};
use crate::msg::diagnostic_msgs::KeyValue;
use crate::msg::rosplan_knowledge_msgs::{
    KnowledgeItem, KnowledgeUpdateServiceArrayRequest as UpdateRequest,
};

/// The changes for fluents the robot sensed: each assigned its sensed
/// value. Fluents whose function the domain does not declare are returned
/// apart: the knowledge base would keep them, and a problem generated
/// from it would then not parse.
pub fn sensed(domain: &Domain, observed: &BTreeMap<GroundAtom, f64>) -> (Vec<Change>, Vec<String>) {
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
        if domain.function(&fluent.name).is_some() {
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
pub(crate) fn update_request(domain: &Domain, changes: &[Change]) -> UpdateRequest {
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
            fact(domain.predicate(&atom.name), atom),
        ),
        Change::Delete(atom) => (
            UpdateRequest::REMOVE_KNOWLEDGE,
            fact(domain.predicate(&atom.name), atom),
        ),
        Change::Numeric { fluent, op, value } => {
            let mut item = KnowledgeItem {
                knowledge_type: KnowledgeItem::FUNCTION,
                attribute_name: fluent.name.clone(),
                values: values(
                    domain.function(&fluent.name).map(|it| &it.skeleton),
                    &fluent.args,
                ),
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

/// The state the knowledge base holds: its true facts (explicitly false
/// ones left out, as the closed world has them false anyway) and its
/// function values.
pub(crate) fn state_of(facts: &[KnowledgeItem], functions: &[KnowledgeItem]) -> State {
    let mut state = State::default();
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

/// One `update_array` request that makes the knowledge base hold
/// `problem` instead of its present state (`facts`, `functions`, `goals`
/// as read from it): the problem's objects as instances, facts it lacks
/// removed and the problem's added, every function value of the problem
/// assigned and those it lacks removed, the goals replaced. ROSPlan's own
/// `clear` is not used: it wipes the domain's constants too, and it is
/// declared `bool` without returning (as `printPlan` was).
pub(crate) fn load_request(
    domain: &Domain,
    problem: &pddl_parse::ast::Problem,
    facts: &[KnowledgeItem],
    functions: &[KnowledgeItem],
    goals: &[KnowledgeItem],
) -> Result<UpdateRequest, String> {
    use pddl_parse::ast::{GdKind, Type};

    let target =
        planner::validate::initial_state(domain, problem).map_err(|err| err.to_string())?;
    let mut request = UpdateRequest::default();
    let mut push = |update_type: u8, item: KnowledgeItem| {
        request.update_type.push(update_type);
        request.knowledge.push(item);
    };
    for object in &problem.objects {
        let instance_type = match &object.ty {
            Some(Type::Name(name)) => name.text.to_ascii_lowercase(),
            Some(Type::Either(..)) => {
                return Err(format!(
                    "object {}: ROSPlan's knowledge base has no `either` instances",
                    object.name.text
                ))
            }
            None => "object".to_owned(),
        };
        push(
            UpdateRequest::ADD_KNOWLEDGE,
            KnowledgeItem {
                knowledge_type: KnowledgeItem::INSTANCE,
                instance_type,
                instance_name: object.name.text.to_ascii_lowercase(),
                ..KnowledgeItem::default()
            },
        );
    }
    let held: std::collections::BTreeSet<GroundAtom> = facts
        .iter()
        .filter(|it| it.knowledge_type == KnowledgeItem::FACT && !it.is_negative)
        .map(ground)
        .collect();
    let wanted: std::collections::BTreeSet<GroundAtom> = target.atoms().cloned().collect();
    for item in facts {
        if item.knowledge_type == KnowledgeItem::FACT
            && (item.is_negative || !wanted.contains(&ground(item)))
        {
            push(UpdateRequest::REMOVE_KNOWLEDGE, item.clone());
        }
    }
    for atom in target.atoms() {
        if !held.contains(atom) {
            push(
                UpdateRequest::ADD_KNOWLEDGE,
                fact(domain.predicate(&atom.name), atom),
            );
        }
    }
    let assigned: std::collections::BTreeSet<&GroundAtom> =
        target.fluents().map(|(fluent, _)| fluent).collect();
    for item in functions {
        if item.knowledge_type == KnowledgeItem::FUNCTION && !assigned.contains(&ground(item)) {
            push(UpdateRequest::REMOVE_KNOWLEDGE, item.clone());
        }
    }
    for (fluent, value) in target.fluents() {
        let (update_type, item) = item(
            domain,
            &Change::Numeric {
                fluent: fluent.clone(),
                op: NumericOp::Assign,
                value,
            },
        );
        push(update_type, item);
    }
    for item in goals {
        push(UpdateRequest::REMOVE_GOAL, item.clone());
    }
    let conjuncts = problem
        .goal
        .as_ref()
        .map(pddl_parse::ast::Gd::conjuncts)
        .unwrap_or_default();
    for conjunct in conjuncts {
        let (atom, is_negative) = match &conjunct.kind {
            GdKind::Atom(atom) => (atom, false),
            GdKind::Not(inner) => match &inner.kind {
                GdKind::Atom(atom) => (atom, true),
                _ => return Err(unsupported_goal()),
            },
            _ => return Err(unsupported_goal()),
        };
        let args: Vec<String> = atom
            .args
            .iter()
            .map(|it| it.name().text.to_ascii_lowercase())
            .collect();
        let atom = GroundAtom {
            name: atom.predicate.text.to_ascii_lowercase(),
            args,
        };
        let mut item = fact(domain.predicate(&atom.name), &atom);
        item.is_negative = is_negative;
        push(UpdateRequest::ADD_GOAL, item);
    }
    Ok(request)
}

fn unsupported_goal() -> String {
    "the goal is not a conjunction of literals, which is all ROSPlan's knowledge base holds"
        .to_owned()
}

/// The atom or fluent an item names.
fn ground(item: &KnowledgeItem) -> GroundAtom {
    let args: Vec<&str> = item.values.iter().map(|it| it.value.as_str()).collect();
    GroundAtom::new(&item.attribute_name, &args)
}
