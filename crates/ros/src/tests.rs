//! The pure parts: no master, no knowledge base.

use std::collections::BTreeMap;
use std::time::Duration;

use adkra::experience::FluentKey;
use nao_exec::backend::{KitchenWorld, NaoBackend};
use nao_exec::exec::{ActionDispatch, Backend, BackendError, FeedbackStatus};
use nao_exec::experiment::kitchen;
use nao_exec::sim::NaoSim;
use pddl_parse::ast::{Domain, Problem};
use planner::validate::{GroundAtom, State, World};
use roslibrust::{RosMessageType, RosServiceType};

use crate::dispatch::{self, convert, Refusal, Served};
use crate::effects::{self, Change, NumericOp, Operator, Phase};
use crate::knowledge;
use crate::msg::diagnostic_msgs::KeyValue;
use crate::msg::rosplan_dispatch_msgs::{ActionDispatch as DispatchMsg, ActionFeedback};
use crate::msg::rosplan_knowledge_msgs::{
    GetAttributeService, KnowledgeItem, KnowledgeUpdateServiceArray,
    KnowledgeUpdateServiceArrayRequest as UpdateRequest,
};
use crate::retry::Backoff;

const KITCHEN_P01: &str = include_str!("../../../corpus/nao-kitchen/p01.pddl");

fn kitchen() -> (Domain, Problem) {
    (
        kitchen::parse_domain_text(kitchen::KB_DOMAIN).unwrap(),
        kitchen::parse_problem_text(KITCHEN_P01).unwrap(),
    )
}

fn msg(id: i32, name: &str, parameters: &[(&str, &str)]) -> DispatchMsg {
    DispatchMsg {
        action_id: id,
        plan_id: 7,
        name: name.to_owned(),
        parameters: parameters
            .iter()
            .map(|(key, value)| KeyValue {
                key: (*key).to_owned(),
                value: (*value).to_owned(),
            })
            .collect(),
        ..DispatchMsg::default()
    }
}

fn atom(text: &str) -> GroundAtom {
    let words: Vec<&str> = text.split_whitespace().collect();
    GroundAtom::new(words[0], &words[1..])
}

/// Ground changes of `action` with `args` in `phase`, as `(+ p a)`,
/// `(- p a)` and `(op f a) = value` lines.
fn changes(
    domain: &Domain,
    problem: &Problem,
    state: &State,
    action: &str,
    args: &[&str],
    phase: Phase,
) -> Vec<String> {
    let operator = Operator::find(domain, action).unwrap();
    let mut bindings = planner::validate::Bindings::default();
    for (parameter, arg) in operator.parameters.iter().zip(args) {
        bindings.bind(&parameter.name.text, arg);
    }
    let world = World::new(domain, problem);
    effects::ground(&world, state, &operator, &bindings, phase)
        .unwrap()
        .iter()
        .map(show)
        .collect()
}

fn show(change: &Change) -> String {
    match change {
        Change::Delete(atom) => format!("- {atom}"),
        Change::Add(atom) => format!("+ {atom}"),
        Change::Numeric { fluent, op, value } => format!("{op:?} {fluent} {value}"),
    }
}

#[test]
fn vendored_types_have_rosplans_md5_sums() {
    // Measured with `rosmsg md5` / `rossrv md5` in ROSPlan's built workspace:
    // a different sum and ROS refuses the connection.
    assert_eq!(
        DispatchMsg::DESCRIPTION.md5sum,
        "9d0c5c1ebcb48d5f31ecc568f41bc70b"
    );
    assert_eq!(
        ActionFeedback::DESCRIPTION.md5sum,
        "6efa68a42d1d10ddf52cc6b649317f64"
    );
    assert_eq!(
        KnowledgeItem::DESCRIPTION.md5sum,
        "eb1f72eba0c2c67ff10276f88d435a64"
    );
    assert_eq!(
        KnowledgeUpdateServiceArray::MD5SUM,
        "87adfe9fbf9cea1700562caba17464f6"
    );
    assert_eq!(
        GetAttributeService::MD5SUM,
        "3cc82ef324f36bd679ecec445033047e"
    );
}

#[test]
fn nao_actions_are_what_the_backend_serves() {
    let (domain, problem) = kitchen();
    let world = KitchenWorld::from_problem(&domain, &problem).unwrap();
    let mut backend = NaoBackend::new(NaoSim::default(), world);
    let dispatch = |name: &str| ActionDispatch {
        action_id: 0,
        plan_id: 0,
        name: name.to_owned(),
        parameters: Vec::new(),
    };
    for name in crate::NAO_ACTIONS {
        let answer = backend.dispatch(&dispatch(name));
        assert!(
            !matches!(answer, Err(BackendError::Unsupported(_))),
            "{name}: {answer:?}"
        );
    }
    assert_eq!(
        backend.dispatch(&dispatch("dance")),
        Err(BackendError::Unsupported("dance".to_owned()))
    );
}

#[test]
fn served_actions_are_the_backends_that_the_domain_defines() {
    let (domain, _) = kitchen();
    let served = Served::new(&domain, &["goto", "grip", "dance"]);
    assert_eq!(served.names().collect::<Vec<_>>(), ["goto", "grip"]);
    assert_eq!(served.missing(), ["dance"]);
    assert!(served.serves("GOTO"));
    assert!(!served.serves("dance"));
    assert!(!served.serves("cancel_action"));
}

#[test]
fn dispatch_of_another_action_is_not_served() {
    let (domain, _) = kitchen();
    let served = Served::new(&domain, &crate::NAO_ACTIONS);
    for name in ["dance", "cancel_action", ""] {
        assert_eq!(
            convert(&msg(3, name, &[("r", "nao")]), &served),
            Err(Refusal::NotServed(name.to_owned()))
        );
    }
}

#[test]
fn dispatch_takes_the_operators_parameter_order() {
    let (domain, _) = kitchen();
    let served = Served::new(&domain, &crate::NAO_ACTIONS);
    let converted = convert(
        &msg(
            5,
            "Grip",
            &[
                ("g", "GRP"),
                ("waypoint2", "wp1"),
                ("extra", "ignored"),
                ("r", "nao"),
                ("obj", "redcup"),
                ("waypoint1", " wp4 "),
            ],
        ),
        &served,
    )
    .unwrap();
    assert_eq!(converted.action_id, 5);
    assert_eq!(converted.plan_id, 7);
    assert_eq!(converted.to_pddl(), "(grip nao redcup wp4 wp1 grp)");
    assert_eq!(converted.parameter("waypoint1"), Some("wp4"));
}

#[test]
fn malformed_dispatches_are_refused() {
    let (domain, _) = kitchen();
    let served = Served::new(&domain, &crate::NAO_ACTIONS);
    let check = |msg: DispatchMsg, reason: &str| {
        assert_eq!(
            convert(&msg, &served),
            Err(Refusal::Malformed {
                action: msg.name.clone(),
                reason: reason.to_owned()
            })
        );
    };
    check(
        msg(1, "goto", &[("r", "nao"), ("from", "wp0")]),
        "missing parameter `to`",
    );
    check(
        msg(-1, "goto", &[("r", "nao"), ("from", "wp0"), ("to", "wp2")]),
        "negative action_id -1",
    );
    check(
        msg(1, "goto", &[("r", "nao"), ("from", ""), ("to", "wp2")]),
        "parameter `from` is ``",
    );
    check(
        msg(
            1,
            "goto",
            &[("r", "nao"), ("from", "wp0 wp1"), ("to", "wp2")],
        ),
        "parameter `from` is `wp0 wp1`",
    );
}

#[test]
fn feedback_is_what_rpactioninterface_publishes() {
    let check = |status, expected: i32| {
        let feedback = dispatch::feedback(9, status);
        assert_eq!(
            feedback,
            ActionFeedback {
                action_id: 9,
                plan_id: 0,
                status: expected,
                information: Vec::new(),
            }
        );
    };
    check(FeedbackStatus::Enabled, 1);
    check(FeedbackStatus::Achieved, 2);
    check(FeedbackStatus::Failed, 10);
    check(FeedbackStatus::FailedUnknown, 10);
}

#[test]
fn kitchen_effects_delete_before_they_add() {
    let (domain, problem) = kitchen();
    let empty = State::default();
    assert_eq!(
        changes(
            &domain,
            &problem,
            &empty,
            "goto",
            &["nao", "wp0", "wp2"],
            Phase::End
        ),
        ["- (atrobby nao wp0)", "+ (atrobby nao wp2)"]
    );
    assert_eq!(
        changes(
            &domain,
            &problem,
            &empty,
            "grip",
            &["nao", "redcup", "wp4", "wp1", "grp"],
            Phase::End
        ),
        ["- (free nao grp)", "+ (carry nao redcup grp)"]
    );
    assert!(changes(
        &domain,
        &problem,
        &empty,
        "goto",
        &["nao", "wp0", "wp2"],
        Phase::Start
    )
    .is_empty());
    assert!(!effects::needs_state(
        &Operator::find(&domain, "goto").unwrap()
    ));
}

#[test]
fn facts_are_keyed_by_the_predicates_parameters() {
    let (domain, _) = kitchen();
    let request = knowledge::update_request(
        &domain,
        &[
            Change::Delete(atom("atrobby nao wp0")),
            Change::Add(atom("carry nao redcup grp")),
        ],
    );
    assert_eq!(
        request.update_type,
        [
            UpdateRequest::REMOVE_KNOWLEDGE,
            UpdateRequest::ADD_KNOWLEDGE
        ]
    );
    let shown: Vec<String> = request.knowledge.iter().map(show_item).collect();
    assert_eq!(
        shown,
        [
            "FACT atrobby r=nao x=wp0",
            "FACT carry r=nao o=redcup g=grp"
        ]
    );
}

fn show_item(item: &KnowledgeItem) -> String {
    let kind = match item.knowledge_type {
        KnowledgeItem::FACT => "FACT".to_owned(),
        KnowledgeItem::FUNCTION => format!("FUNCTION op={}", item.assign_op),
        other => other.to_string(),
    };
    let mut res = format!("{kind} {}", item.attribute_name);
    for pair in &item.values {
        res.push_str(&format!(" {}={}", pair.key, pair.value));
    }
    if item.knowledge_type == KnowledgeItem::FUNCTION {
        res.push_str(&format!(" value={}", item.function_value));
    }
    res
}

#[test]
fn sensed_fluents_are_assigned() {
    let (domain, _) = kitchen();
    let mut observed = BTreeMap::new();
    observed.insert(FluentKey::new("dist_to", &["wp2", "wp1"]).unwrap(), 24.5);
    observed.insert(FluentKey::new("hwangle", &["nao"]).unwrap(), -9.75);
    observed.insert(FluentKey::new("battery", &["nao"]).unwrap(), 80.0);
    let (changes, undeclared) = knowledge::sensed(&domain, &observed);
    assert_eq!(undeclared, ["(battery nao)"]);
    let request = knowledge::update_request(&domain, &changes);
    assert_eq!(request.update_type, [UpdateRequest::ADD_KNOWLEDGE; 2]);
    let shown: Vec<String> = request.knowledge.iter().map(show_item).collect();
    assert_eq!(
        shown,
        [
            "FUNCTION op=0 dist_to x1=wp2 x2=wp1 value=24.5",
            "FUNCTION op=0 hwangle r=nao value=-9.75"
        ]
    );
}

const NUMERIC_DOMAIN: &str = "
(define (domain counters)
  (:requirements :typing :numeric-fluents :conditional-effects :durative-actions)
  (:types cell)
  (:predicates (lit ?c - cell) (on))
  (:functions (level ?c - cell) (total) (rate) (mode))
  (:action pump
    :parameters (?c - cell)
    :effect (and (increase (level ?c) (* 2 (rate)))
                 (decrease (total) 1)
                 (scale-up (rate) 3)
                 (assign (mode) 0)
                 (when (on) (lit ?c))
                 (forall (?d - cell) (not (lit ?d)))))
  (:durative-action charge
    :parameters (?c - cell)
    :duration (= ?duration 2)
    :condition (at start (on))
    :effect (and (at start (not (on))) (at end (on)) (at end (increase (total) 5)))))
";

const NUMERIC_PROBLEM: &str = "
(define (problem p) (:domain counters)
  (:objects a b - cell)
  (:init (= (rate) 1.5) (= (total) 4))
  (:goal (on)))
";

fn numeric() -> (Domain, Problem) {
    (
        kitchen::parse_domain_text(NUMERIC_DOMAIN).unwrap(),
        kitchen::parse_problem_text(NUMERIC_PROBLEM).unwrap(),
    )
}

#[test]
fn numeric_and_conditional_effects_read_the_state_before() {
    let (domain, problem) = numeric();
    let mut state = State::default();
    state.set_value(atom("rate"), 1.5);
    state.set_value(atom("total"), 4.0);
    state.insert_atom(atom("on"));
    assert!(effects::needs_state(
        &Operator::find(&domain, "pump").unwrap()
    ));
    assert_eq!(
        changes(&domain, &problem, &state, "pump", &["a"], Phase::End),
        [
            "- (lit a)",
            "- (lit b)",
            "+ (lit a)",
            "Increase (level a) 3",
            "Decrease (total) 1",
            // ROSPlan's knowledge base adds for AP_SCALE_UP: sent as the product.
            "Assign (rate) 4.5",
            "Assign (mode) 0",
        ]
    );
    state.remove_atom(&atom("on"));
    assert_eq!(
        changes(&domain, &problem, &state, "pump", &["b"], Phase::End)[..3],
        ["- (lit a)", "- (lit b)", "Increase (level b) 3"]
    );
}

#[test]
fn scaling_an_undefined_fluent_is_an_error() {
    let (domain, problem) = numeric();
    let operator = Operator::find(&domain, "pump").unwrap();
    let mut bindings = planner::validate::Bindings::default();
    bindings.bind("?c", "a");
    let world = World::new(&domain, &problem);
    let err =
        effects::ground(&world, &State::default(), &operator, &bindings, Phase::End).unwrap_err();
    assert_eq!(err.to_string(), "fluent `(rate)` is undefined");
}

#[test]
fn durative_effects_split_into_start_and_end() {
    let (domain, problem) = numeric();
    let state = State::default();
    let operator = Operator::find(&domain, "charge").unwrap();
    assert!(operator.durative);
    assert_eq!(
        changes(&domain, &problem, &state, "charge", &["a"], Phase::Start),
        ["- (on)"]
    );
    assert_eq!(
        changes(&domain, &problem, &state, "charge", &["a"], Phase::End),
        ["+ (on)", "Increase (total) 5"]
    );
}

#[test]
fn numeric_changes_become_function_items_with_their_operator() {
    let (domain, _) = numeric();
    let request = knowledge::update_request(
        &domain,
        &[
            Change::Numeric {
                fluent: atom("level a"),
                op: NumericOp::Increase,
                value: 3.0,
            },
            Change::Numeric {
                fluent: atom("total"),
                op: NumericOp::Decrease,
                value: 1.0,
            },
        ],
    );
    let shown: Vec<String> = request.knowledge.iter().map(show_item).collect();
    assert_eq!(
        shown,
        [
            "FUNCTION op=1 level c=a value=3",
            "FUNCTION op=2 total value=1"
        ]
    );
    assert_eq!(request.update_type, [UpdateRequest::ADD_KNOWLEDGE; 2]);
}

#[test]
fn knowledge_base_state_becomes_a_planner_state() {
    let item = |kind, name: &str, args: &[&str], negative, value| KnowledgeItem {
        knowledge_type: kind,
        attribute_name: name.to_owned(),
        values: args
            .iter()
            .map(|it| KeyValue {
                key: "k".to_owned(),
                value: (*it).to_owned(),
            })
            .collect(),
        is_negative: negative,
        function_value: value,
        ..KnowledgeItem::default()
    };
    let facts = [
        item(KnowledgeItem::FACT, "atrobby", &["nao", "WP0"], false, 0.0),
        item(KnowledgeItem::FACT, "free", &["nao", "grp"], true, 0.0),
    ];
    let functions = [item(
        KnowledgeItem::FUNCTION,
        "dist_to",
        &["wp2", "wp1"],
        false,
        25.0,
    )];
    let state = knowledge::state_of(&facts, &functions);
    assert!(state.holds_atom("atrobby", &["nao", "wp0"]));
    assert!(!state.holds_atom("free", &["nao", "grp"]));
    assert_eq!(state.fluent("dist_to", &["wp2", "wp1"]), Some(25.0));
}

#[test]
fn names_are_made_global_as_the_master_lists_them() {
    use crate::node::global;
    assert_eq!(global("/a/b", "/n"), "/a/b");
    assert_eq!(global("a/b", "/n"), "/a/b");
    assert_eq!(global("~b", "/n"), "/n/b");
}

#[test]
fn bad_names_stop_the_node_before_it_connects() {
    let (domain, problem) = kitchen();
    let world = KitchenWorld::from_problem(&domain, &problem).unwrap();
    let mut backend = NaoBackend::new(NaoSim::default(), world);
    let config = |name: &str, master: &str| crate::NodeConfig {
        master_uri: master.to_owned(),
        name: name.to_owned(),
        action_dispatch_topic: crate::node::DEFAULT_DISPATCH_TOPIC.to_owned(),
        action_feedback_topic: crate::node::DEFAULT_FEEDBACK_TOPIC.to_owned(),
        knowledge_base: crate::node::DEFAULT_KNOWLEDGE_BASE.to_owned(),
        verbose: false,
    };
    for (name, master, expected) in [
        (
            "9lives",
            "http://127.0.0.1:1",
            "--name `9lives` is not a ROS graph name",
        ),
        (
            "nao node",
            "http://127.0.0.1:1",
            "--name `nao node` is not a ROS graph name",
        ),
        (
            "nao",
            "127.0.0.1:11311",
            "the master URI `127.0.0.1:11311` does not start with http://",
        ),
    ] {
        let robot = crate::node::Robot {
            domain: &domain,
            problem: &problem,
            backend: &mut backend,
            backend_actions: &crate::NAO_ACTIONS,
        };
        let err = crate::run(&config(name, master), robot).unwrap_err();
        assert_eq!(err.to_string(), expected);
    }
}

#[test]
fn backoff_doubles_up_to_its_cap_and_resets() {
    let mut backoff = Backoff::new(Duration::from_millis(500), Duration::from_secs(3));
    let delays: Vec<u128> = (0..5).map(|_| backoff.next_delay().as_millis()).collect();
    assert_eq!(delays, [500, 1000, 2000, 3000, 3000]);
    assert_eq!(backoff.attempts(), 5);
    backoff.reset();
    assert_eq!(backoff.next_delay().as_millis(), 500);
}
