//! The pure parts: no master, no knowledge base.

use std::collections::BTreeMap;
use std::time::Duration;

use adkra::experience::GroundAtom;
use experiment::kitchen;
use nao_exec::backend::{KitchenWorld, NaoBackend};
use nao_exec::exec::{ActionDispatch, Backend, BackendError, FeedbackStatus};
use nao_exec::sim::NaoSim;
use pddl_parse::ast::{Domain, Problem};
use planner::validate::{State, World};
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
    // The planning system's services `ros adkra` calls.
    assert_eq!(
        crate::msg::rosplan_dispatch_msgs::DispatchService::MD5SUM,
        "7e14a3412cb82ba736fcf0fad2853ed3"
    );
    assert_eq!(
        crate::msg::rosplan_dispatch_msgs::PlanningService::MD5SUM,
        "b620a1e7a07d465aa5a10fe0ee615756"
    );
    assert_eq!(
        crate::msg::std_srvs::Empty::MD5SUM,
        "d41d8cd98f00b204e9800998ecf8427e"
    );
    // The topics it hears the planning system's results on.
    assert_eq!(
        crate::msg::rosplan_dispatch_msgs::CompletePlan::DESCRIPTION.md5sum,
        "18e478092c6dc720696935108af2bf4d"
    );
    assert_eq!(
        crate::msg::std_msgs::String::DESCRIPTION.md5sum,
        "992ce8a1687cec8c8bd883ec73ca41d1"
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
    observed.insert(
        GroundAtom::checked("dist_to", &["wp2", "wp1"]).unwrap(),
        24.5,
    );
    observed.insert(GroundAtom::checked("hwangle", &["nao"]).unwrap(), -9.75);
    observed.insert(GroundAtom::checked("battery", &["nao"]).unwrap(), 80.0);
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
            reset: None,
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

// ---------------------------------------------------------------------------
// ros adkra: pairing dispatches with feedback, recording, refining

mod closed_loop {
    use std::collections::BTreeMap;
    use std::path::PathBuf;

    use adkra::experience::{Execution, GroundAtom, Outcome};
    use experiment::kitchen;
    use nao_exec::exec::ActionDispatch;

    use super::{msg, KITCHEN_P01};
    use crate::dispatch::{convert, Served};
    use crate::msg::diagnostic_msgs::KeyValue;
    use crate::msg::rosplan_dispatch_msgs::ActionFeedback;
    use crate::msg::rosplan_knowledge_msgs::{
        KnowledgeItem, KnowledgeUpdateServiceArrayRequest as UpdateRequest,
    };
    use crate::refinement::{
        bound_request, describe, state_problem, Learner, LearnerError, LearnerInputs, ReplanBudget,
    };
    use crate::tracker::{
        execution, final_outcome, needed_fluents, observed, DispatchSeen, FeedbackSeen, Pending,
        Tracker,
    };

    fn key(text: &str) -> GroundAtom {
        text.parse().unwrap()
    }

    fn feedback(id: i32, status: i32) -> ActionFeedback {
        ActionFeedback {
            action_id: id,
            status,
            ..ActionFeedback::default()
        }
    }

    fn grip_from(stand: &str) -> crate::msg::rosplan_dispatch_msgs::ActionDispatch {
        msg(
            1,
            "grip",
            &[
                ("r", "nao"),
                ("obj", "redcup"),
                ("waypoint1", stand),
                ("waypoint2", "wp1"),
                ("g", "grp"),
            ],
        )
    }

    fn converted(msg: &crate::msg::rosplan_dispatch_msgs::ActionDispatch) -> ActionDispatch {
        let domain = kitchen::parse_domain_text(kitchen::KB_DOMAIN).unwrap();
        convert(msg, &Served::new(&domain, &["goto", "grip"])).unwrap()
    }

    fn pending(dispatch: ActionDispatch) -> Pending {
        Pending {
            dispatch,
            needed: Vec::new(),
            planned: BTreeMap::new(),
            kb_version: None,
        }
    }

    pub(super) fn function(name: &str, args: &[&str], value: f64) -> KnowledgeItem {
        KnowledgeItem {
            knowledge_type: KnowledgeItem::FUNCTION,
            attribute_name: name.to_owned(),
            values: args
                .iter()
                .map(|it| KeyValue {
                    key: String::new(),
                    value: (*it).to_owned(),
                })
                .collect(),
            function_value: value,
            ..KnowledgeItem::default()
        }
    }

    pub(super) fn fact(name: &str, args: &[&str]) -> KnowledgeItem {
        KnowledgeItem {
            knowledge_type: KnowledgeItem::FACT,
            ..function(name, args, 0.0)
        }
    }

    #[test]
    fn only_success_and_failure_end_an_action() {
        assert_eq!(final_outcome(2), Some(Outcome::Succeeded));
        assert_eq!(final_outcome(10), Some(Outcome::Failed));
        // Precondition false, enabled/dispatched, the start-state statuses.
        for status in [0, 1, 3, 4, 7] {
            assert_eq!(final_outcome(status), None, "{status}");
        }
    }

    #[test]
    fn feedback_ends_the_last_dispatch_of_its_action_id() {
        let mut tracker = Tracker::default();
        tracker.connected();
        let grip = grip_from("wp2");
        assert_eq!(tracker.dispatch(&grip), DispatchSeen::New);
        assert_eq!(tracker.insert(1, pending(converted(&grip))), None);
        assert_eq!(tracker.feedback(&feedback(1, 1)), FeedbackSeen::NotFinal);
        assert_eq!(tracker.n_pending(), 1);
        let FeedbackSeen::Finished(done, outcome) = tracker.feedback(&feedback(1, 10)) else {
            panic!("the failure ends dispatch 1");
        };
        assert_eq!(outcome, Outcome::Failed);
        assert_eq!(done.dispatch.to_pddl(), "(grip nao redcup wp2 wp1 grp)");
        assert_eq!(tracker.n_pending(), 0);
        // Once more, or for an id never dispatched: nobody waits for it.
        assert_eq!(tracker.feedback(&feedback(1, 10)), FeedbackSeen::Unknown);
        assert_eq!(tracker.feedback(&feedback(5, 2)), FeedbackSeen::Unknown);
    }

    #[test]
    fn a_dispatch_under_a_waiting_id_hands_back_the_unanswered_one() {
        let mut tracker = Tracker::default();
        let grip = grip_from("wp2");
        tracker.insert(1, pending(converted(&grip)));
        let other = converted(&grip_from("wp4"));
        let lost = tracker.insert(1, pending(other)).unwrap();
        assert_eq!(lost.dispatch.to_pddl(), "(grip nao redcup wp2 wp1 grp)");
        assert_eq!(tracker.drain().len(), 1);
        assert_eq!(tracker.n_pending(), 0);
    }

    #[test]
    fn latched_messages_heard_again_on_a_new_connection_are_replays() {
        let mut tracker = Tracker::default();
        tracker.connected();
        let grip = grip_from("wp2");
        assert_eq!(tracker.dispatch(&grip), DispatchSeen::New);
        tracker.insert(1, pending(converted(&grip)));
        assert!(matches!(
            tracker.feedback(&feedback(1, 10)),
            FeedbackSeen::Finished(..)
        ));
        // Reconnected: the latched last dispatch and feedback come again.
        tracker.connected();
        assert_eq!(tracker.dispatch(&grip), DispatchSeen::Replayed);
        assert_eq!(tracker.feedback(&feedback(1, 10)), FeedbackSeen::Replayed);
        // Past the first message of the connection, a repeat is real.
        assert_eq!(tracker.dispatch(&grip), DispatchSeen::New);
        tracker.insert(1, pending(converted(&grip)));
        assert!(matches!(
            tracker.feedback(&feedback(1, 10)),
            FeedbackSeen::Finished(..)
        ));
        // A different first message is no replay; nor is a feedback a new
        // dispatch waits for, even one repeating the last.
        tracker.connected();
        let other = grip_from("wp4");
        assert_eq!(tracker.dispatch(&other), DispatchSeen::New);
        tracker.insert(1, pending(converted(&other)));
        assert!(matches!(
            tracker.feedback(&feedback(1, 10)),
            FeedbackSeen::Finished(..)
        ));
    }

    #[test]
    fn a_plan_parsed_without_the_knowledge_base_is_not_dispatched() {
        let domain = kitchen::parse_domain_text(kitchen::KB_DOMAIN).unwrap();
        let served = Served::new(&domain, &["goto", "grip"]);
        let goto = msg(0, "goto", &[("r", "nao"), ("from", "wp0"), ("to", "wp4")]);
        let plan = [goto.clone(), grip_from("wp4")];
        assert_eq!(crate::dispatch::check_plan(&plan, &served), Ok(()));
        assert_eq!(crate::dispatch::check_plan(&[], &served), Ok(()));
        // ROSPlan's parser keys parameters by asking the knowledge base.
        let unkeyed = msg(0, "goto", &[]);
        let err = crate::dispatch::check_plan(&[unkeyed, grip_from("wp4")], &served).unwrap_err();
        assert_eq!(
            err.to_string(),
            "malformed dispatch of `goto`: missing parameter `r`"
        );
        let dance = msg(1, "dance", &[]);
        assert!(crate::dispatch::check_plan(&[goto, dance], &served).is_err());
    }

    #[test]
    fn a_grip_needs_its_sensed_distance_and_angle() {
        let domain = kitchen::parse_domain_text(kitchen::KB_DOMAIN).unwrap();
        let mut functions = adkra::attributes::ObservedFunctions::default();
        functions
            .0
            .extend(["dist_to".to_owned(), "hwangle".to_owned()]);
        let attributes = adkra::attributes::DomainAttributes::extract(&domain, &functions);
        let observed_functions = functions.0.clone();
        let grip = converted(&grip_from("wp2"));
        assert_eq!(
            needed_fluents(&attributes, &observed_functions, &grip),
            [key("(dist_to wp2 wp1)"), key("(hwangle nao)")]
        );
        let goto = converted(&msg(
            0,
            "goto",
            &[("r", "nao"), ("from", "wp0"), ("to", "wp2")],
        ));
        assert!(needed_fluents(&attributes, &observed_functions, &goto).is_empty());
        // Only what is sensed: the bounds are knowledge, not readings.
        let only_angle = ["hwangle".to_owned()].into_iter().collect();
        assert_eq!(
            needed_fluents(&attributes, &only_angle, &grip),
            [key("(hwangle nao)")]
        );
    }

    #[test]
    fn observed_values_are_the_needed_function_items() {
        let items = [
            function("dist_to", &["wp2", "wp1"], 26.0),
            function("dist_to", &["wp4", "wp1"], 19.0),
            function("hwangle", &["nao"], -8.0),
            function("maxdis", &["grp"], 27.0),
            fact("dist_to", &["wp2", "wp1"]),
        ];
        let needed = [key("(dist_to wp2 wp1)"), key("(hwangle nao)")];
        let values = observed(&items, &needed);
        assert_eq!(
            values.into_iter().collect::<Vec<_>>(),
            [
                (key("(dist_to wp2 wp1)"), 26.0),
                (key("(hwangle nao)"), -8.0)
            ]
        );
    }

    #[test]
    fn an_execution_records_what_was_sensed_not_what_was_planned() {
        let mut waiting = pending(converted(&grip_from("wp2")));
        waiting.needed = vec![key("(dist_to wp2 wp1)"), key("(hwangle nao)")];
        waiting.planned.insert(key("(dist_to wp2 wp1)"), 25.0);
        waiting.planned.insert(key("(hwangle nao)"), -10.0);
        // The knowledge base lost the angle before the second read.
        let sensed: BTreeMap<GroundAtom, f64> = [(key("(dist_to wp2 wp1)"), 26.0)].into();
        let record = execution(&waiting, Outcome::Failed, &sensed, 12.5);
        assert_eq!(record.action, "grip");
        assert_eq!(record.args, ["nao", "redcup", "wp2", "wp1", "grp"]);
        assert_eq!(record.outcome, Outcome::Failed);
        assert_eq!(record.observed, sensed);
        assert_eq!(record.time, Some(12.5));
    }

    /// A store file of its own for one test (two connections need a
    /// file), in a folder removed when the test ends, passed or not.
    struct ScratchStore {
        dir: PathBuf,
        path: PathBuf,
    }

    impl std::ops::Deref for ScratchStore {
        type Target = std::path::Path;
        fn deref(&self) -> &std::path::Path {
            &self.path
        }
    }

    impl AsRef<std::path::Path> for ScratchStore {
        fn as_ref(&self) -> &std::path::Path {
            &self.path
        }
    }

    impl Drop for ScratchStore {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }

    fn store_path(name: &str) -> ScratchStore {
        let dir = std::env::temp_dir().join(format!("ros-unit-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        ScratchStore {
            path: dir.join("exp.db"),
            dir,
        }
    }

    fn grip_execution(stand: &str, distance: f64, angle: f64, outcome: Outcome) -> Execution {
        Execution {
            id: None,
            action: "grip".into(),
            args: ["nao", "redcup", stand, "wp1", "grp"]
                .map(String::from)
                .into(),
            outcome,
            observed: [
                (key(&format!("(dist_to {stand} wp1)")), distance),
                (key("(hwangle nao)"), angle),
            ]
            .into(),
            time: None,
            kb_version: None,
            probe: false,
        }
    }

    fn inputs(domain_text: &str, problem_text: &str) -> LearnerInputs {
        LearnerInputs {
            domain: kitchen::parse_domain_text(domain_text).unwrap(),
            problem: kitchen::parse_problem_text(problem_text).unwrap(),
            domain_text: domain_text.to_owned(),
            problem_text: problem_text.to_owned(),
            // The node's plumbing (store, knowledge requests, domain
            // numbers) against the paper's step, whose values are known by
            // hand; the default learner is checked on its own below.
            config: adkra::Config {
                observed: vec!["dist_to".into(), "hwangle".into()],
                learner: adkra::LearnerKind::Paper,
                ..adkra::Config::default()
            },
            sensed: Vec::new(),
        }
    }

    /// The default learner (the estimate's) in the node: noise-free it
    /// puts `maxdis` in the middle of the gap between the last success at
    /// 22 and the failure at 26, and the node hands out the fit's interval,
    /// which holds that gap (issue 25: `experiment --ros` reports it).
    #[test]
    fn the_default_learner_refines_to_the_gap_and_gives_its_interval() {
        let path = store_with_successes("default-learner");
        let mut inputs = inputs(kitchen::KB_DOMAIN, KITCHEN_P01);
        inputs.config.learner = adkra::LearnerKind::default();
        assert_eq!(inputs.config.learner, adkra::LearnerKind::Estimate);
        let (mut learner, _) = Learner::new(inputs, &path).unwrap();
        let failure = learner
            .record(grip_execution("wp2", 26.0, -8.0, Outcome::Failed))
            .unwrap();
        assert!(learner.learn(&failure).unwrap().changed);
        assert_eq!(learner.bound_assignments(), [(key("(maxdis grp)"), 24.0)]);
        let intervals = learner.intervals();
        let (lo, hi) = intervals["(maxdis grp)"];
        assert!(lo < 22.0 && 26.0 < hi, "{intervals:?}");
    }

    /// A store holding five successful grips, 16 to 22 cm at -8 deg.
    fn store_with_successes(name: &str) -> ScratchStore {
        let path = store_path(name);
        let mut store = adkra::store::ExperienceStore::open(&path).unwrap();
        for distance in [16.0, 18.0, 19.0, 21.0, 22.0] {
            store
                .insert_execution(&grip_execution("wp4", distance, -8.0, Outcome::Succeeded))
                .unwrap();
        }
        path
    }

    #[test]
    fn a_failed_grip_is_stored_then_refines_the_distance_bound() {
        let path = store_with_successes("refines");
        let (mut learner, history) =
            Learner::new(inputs(kitchen::KB_DOMAIN, KITCHEN_P01), &path).unwrap();
        assert_eq!(history.replayed, 5);
        assert!(history.skipped.is_empty());
        let failure = learner
            .record(grip_execution("wp2", 26.0, -8.0, Outcome::Failed))
            .unwrap();
        assert_eq!(failure.id.map(|it| it.0), Some(6));
        let learned = learner.learn(&failure).unwrap();
        assert!(learned.changed);
        assert!(!learned.domain_changed);
        let lines: Vec<String> = learned.events.iter().filter_map(describe).collect();
        assert_eq!(
            lines,
            [
                "anomalous (dist_to ?waypoint1 ?waypoint2) = 26",
                "refinement: (maxdis grp) 27 -> 25 [temporary] (paper learner: outlier 26 of \
                 `(dist_to ?waypoint1 ?waypoint2)`, nearest success 22)",
            ]
        );
        assert_eq!(learner.bound_assignments(), [(key("(maxdis grp)"), 25.0)]);
        let texts = learner.refined_texts().unwrap();
        assert!(
            texts.problem.contains("(= (maxdis grp) 25)"),
            "{}",
            texts.problem
        );
        assert_eq!(texts.domain, kitchen::KB_DOMAIN);
        let (request, undeclared) = bound_request(learner.domain(), &learner.bound_assignments());
        assert!(undeclared.is_empty());
        assert_eq!(request.update_type, [UpdateRequest::ADD_KNOWLEDGE]);
        let item = &request.knowledge[0];
        assert_eq!(
            (
                item.knowledge_type,
                item.attribute_name.as_str(),
                item.values[0].key.as_str(),
                item.values[0].value.as_str(),
                item.assign_op,
                item.function_value
            ),
            (
                KnowledgeItem::FUNCTION,
                "maxdis",
                "grp",
                "grp",
                KnowledgeItem::AP_ASSIGN,
                25.0
            )
        );
        // The store holds the failure and the refinement that came of it.
        let store = adkra::store::ExperienceStore::open_read_only(&path).unwrap();
        let stored = store.execution(failure.id.unwrap()).unwrap();
        assert_eq!(stored.outcome, Outcome::Failed);
        let refinements = store.refinements().unwrap();
        assert_eq!(refinements.len(), 1);
        assert_eq!(refinements[0].spec.execution, failure.id);
    }

    #[test]
    fn a_success_the_refined_bound_admits_confirms_it() {
        let path = store_with_successes("confirms");
        let (mut learner, _) =
            Learner::new(inputs(kitchen::KB_DOMAIN, KITCHEN_P01), &path).unwrap();
        let failure = learner
            .record(grip_execution("wp2", 26.0, -8.0, Outcome::Failed))
            .unwrap();
        learner.learn(&failure).unwrap();
        let success = learner
            .record(grip_execution("wp4", 19.0, -8.0, Outcome::Succeeded))
            .unwrap();
        let learned = learner.learn(&success).unwrap();
        let lines: Vec<String> = learned.events.iter().filter_map(describe).collect();
        assert_eq!(lines.len(), 1, "{lines:?}");
        assert!(lines[0].contains("[confirmed]"), "{lines:?}");
        assert_eq!(learner.bound_assignments(), [(key("(maxdis grp)"), 25.0)]);
    }

    #[test]
    fn a_refined_domain_number_is_a_domain_change() {
        let domain = kitchen::KB_DOMAIN.replace(
            "(< (dist_to ?waypoint1 ?waypoint2) (maxdis ?g))",
            "(< (dist_to ?waypoint1 ?waypoint2) 27)",
        );
        assert_ne!(domain, kitchen::KB_DOMAIN);
        let path = store_with_successes("domain-number");
        let (mut learner, _) = Learner::new(inputs(&domain, KITCHEN_P01), &path).unwrap();
        let failure = learner
            .record(grip_execution("wp2", 26.0, -8.0, Outcome::Failed))
            .unwrap();
        let learned = learner.learn(&failure).unwrap();
        assert!(learned.changed && learned.domain_changed);
        assert!(learner.bound_assignments().is_empty());
        assert_eq!(learner.domain_changes().len(), 1);
        let texts = learner.refined_texts().unwrap();
        assert!(
            texts
                .domain
                .contains("(< (dist_to ?waypoint1 ?waypoint2) 25)"),
            "{}",
            texts.domain
        );
    }

    #[test]
    fn nothing_observed_is_refused() {
        let path = store_path("nothing-observed");
        let mut inputs = inputs(kitchen::KB_DOMAIN, KITCHEN_P01);
        inputs.config.observed.clear();
        let err = Learner::new(inputs, &path).err().unwrap();
        assert!(matches!(err, LearnerError::NothingObserved), "{err}");
    }

    #[test]
    fn stored_executions_of_another_domain_are_skipped() {
        let path = store_with_successes("skipped");
        let mut store = adkra::store::ExperienceStore::open(&path).unwrap();
        let mut dance = grip_execution("wp4", 19.0, -8.0, Outcome::Succeeded);
        dance.action = "dance".into();
        store.insert_execution(&dance).unwrap();
        let (_, history) = Learner::new(inputs(kitchen::KB_DOMAIN, KITCHEN_P01), &path).unwrap();
        assert_eq!(history.replayed, 5);
        assert_eq!(history.skipped.len(), 1);
        assert!(
            history.skipped[0].1.contains("dance"),
            "{:?}",
            history.skipped
        );
    }

    #[test]
    fn the_state_problem_is_the_knowledge_base_with_the_refined_bounds() {
        let domain = kitchen::parse_domain_text(kitchen::KB_DOMAIN).unwrap();
        let problem = kitchen::parse_problem_text(KITCHEN_P01).unwrap();
        let facts = [
            fact("atrobby", &["nao", "wp2"]),
            fact("pos", &["redcup", "wp1"]),
            KnowledgeItem {
                is_negative: true,
                ..fact("free", &["nao", "grp"])
            },
        ];
        let functions = [
            function("dist_to", &["wp2", "wp1"], 26.0),
            function("maxdis", &["grp"], 27.0),
            function("hwangle", &["nao"], -8.5),
            // Written by someone the domain does not know.
            function("battery", &["nao"], 80.0),
        ];
        let goals = [fact("carry", &["nao", "redcup", "grp"])];
        let bounds = [(key("(maxdis grp)"), 25.0)];
        let text = state_problem(&domain, &problem, &facts, &functions, &goals, &bounds).unwrap();
        assert!(
            text.starts_with("; The knowledge base's state when"),
            "{text}"
        );
        assert!(
            !text.contains("Figure"),
            "p01's comments are not about this state:\n{text}"
        );
        let parsed = kitchen::parse_problem_text(&text).unwrap();
        assert_eq!(parsed.name.text, problem.name.text);
        let objects = |problem: &pddl_parse::ast::Problem| {
            let names: Vec<String> = problem
                .objects
                .iter()
                .map(|it| it.name.key().into_owned())
                .collect();
            names
        };
        assert_eq!(objects(&parsed), objects(&problem));
        let init: Vec<String> = parsed
            .init
            .iter()
            .map(pddl_parse::print::print_init_element)
            .collect();
        assert_eq!(
            init,
            [
                "(atrobby nao wp2)",
                "(pos redcup wp1)",
                "(= (dist_to wp2 wp1) 26)",
                "(= (hwangle nao) -8.5)",
                "(= (maxdis grp) 25)",
            ]
        );
        let goal = pddl_parse::print::print_gd(parsed.goal.as_ref().unwrap());
        assert_eq!(goal, "(and (carry nao redcup grp))");
        // No goal in the knowledge base: the problem's stays.
        let text = state_problem(&domain, &problem, &facts, &functions, &[], &bounds).unwrap();
        let parsed = kitchen::parse_problem_text(&text).unwrap();
        assert_eq!(
            pddl_parse::print::print_gd(parsed.goal.as_ref().unwrap()),
            "(carry nao redcup grp)"
        );
    }

    #[test]
    fn a_state_pddl_cannot_say_is_refused() {
        let domain = kitchen::parse_domain_text(kitchen::KB_DOMAIN).unwrap();
        let problem = kitchen::parse_problem_text(KITCHEN_P01).unwrap();
        let facts = [fact("atrobby", &["nao", "wp 2"])];
        assert!(state_problem(&domain, &problem, &facts, &[], &[], &[]).is_err());
        let functions = [function("hwangle", &["nao"], f64::NAN)];
        let err = state_problem(&domain, &problem, &[], &functions, &[], &[]).unwrap_err();
        assert_eq!(
            err.to_string(),
            "the knowledge base's state as a problem: (hwangle nao) is NaN"
        );
    }

    #[test]
    fn a_task_has_its_replans_and_no_more() {
        let mut budget = ReplanBudget::new(2);
        assert!(budget.take());
        assert!(budget.take());
        assert!(!budget.take());
        assert_eq!(budget.used(), 2);
        budget.reset();
        assert!(budget.take());
        assert!(!ReplanBudget::new(0).take());
    }
}

/// A knowledge base after a task (the robot moved, the cup held, a
/// reading written, a fluent the problem lacks, the old goal) set to p01 by
/// one `load_request`: applied as ROSPlan applies it, it holds p01's state
/// and goal, nothing else.
#[test]
fn load_request_makes_the_knowledge_base_hold_the_problem() {
    let (domain, problem) = kitchen();
    use closed_loop::{fact, function};
    let facts = vec![
        fact("atrobby", &["nao", "wp2"]),
        fact("carry", &["nao", "redcup", "grp"]),
    ];
    let functions = vec![
        function("dist_to", &["wp2", "wp1"], 26.5),
        function("hwangle_narrowing", &["grp"], 2.6),
    ];
    let goals = vec![fact("carry", &["nao", "redcup", "grp"])];
    let request = knowledge::load_request(&domain, &problem, &facts, &functions, &goals).unwrap();

    let key = |item: &KnowledgeItem| {
        atom(&format!("{} {}", item.attribute_name, {
            let args: Vec<&str> = item.values.iter().map(|it| it.value.as_str()).collect();
            args.join(" ")
        }))
    };
    let mut held: std::collections::BTreeSet<GroundAtom> = facts.iter().map(key).collect();
    let mut values: BTreeMap<GroundAtom, f64> = functions
        .iter()
        .map(|it| (key(it), it.function_value))
        .collect();
    let mut goal: Vec<(GroundAtom, bool)> = goals.iter().map(|it| (key(it), false)).collect();
    let mut instances = Vec::new();
    for (update, item) in request.update_type.iter().zip(&request.knowledge) {
        match (*update, item.knowledge_type) {
            (UpdateRequest::ADD_KNOWLEDGE, KnowledgeItem::INSTANCE) => {
                instances.push(format!("{} - {}", item.instance_name, item.instance_type));
            }
            (UpdateRequest::ADD_KNOWLEDGE, KnowledgeItem::FACT) => {
                held.insert(key(item));
            }
            (UpdateRequest::REMOVE_KNOWLEDGE, KnowledgeItem::FACT) => {
                held.remove(&key(item));
            }
            (UpdateRequest::ADD_KNOWLEDGE, KnowledgeItem::FUNCTION) => {
                assert_eq!(item.assign_op, KnowledgeItem::AP_ASSIGN);
                values.insert(key(item), item.function_value);
            }
            (UpdateRequest::REMOVE_KNOWLEDGE, KnowledgeItem::FUNCTION) => {
                values.remove(&key(item));
            }
            (UpdateRequest::REMOVE_GOAL, _) => goal.retain(|it| it.0 != key(item)),
            (UpdateRequest::ADD_GOAL, _) => goal.push((key(item), item.is_negative)),
            other => panic!("unexpected update {other:?}"),
        }
    }
    let expected = planner::validate::initial_state(&domain, &problem).unwrap();
    assert_eq!(held, expected.atoms().cloned().collect());
    assert_eq!(
        values,
        expected
            .fluents()
            .map(|(fluent, value)| (fluent.clone(), value))
            .collect::<BTreeMap<_, _>>()
    );
    assert_eq!(goal, vec![(atom("carry nao redcup grp"), false)]);
    assert!(
        instances.contains(&"wp4 - waypoint".to_owned()),
        "{instances:?}"
    );
    // Items are keyed by the declaration's parameter names, as elsewhere.
    let (_, added) = request
        .update_type
        .iter()
        .zip(&request.knowledge)
        .find(|(update, it)| {
            **update == UpdateRequest::ADD_KNOWLEDGE && it.attribute_name == "atrobby"
        })
        .unwrap();
    assert_eq!(added.values[0].key, "r");
}

/// A goal ROSPlan's knowledge base cannot hold is an error, not a task
/// silently planned without it.
#[test]
fn load_request_refuses_a_goal_that_is_not_literals() {
    let (domain, _) = kitchen();
    let text = KITCHEN_P01.replace(
        "(:goal (carry nao redcup grp))",
        "(:goal (or (carry nao redcup grp) (atrobby nao wp2)))",
    );
    assert_ne!(text, KITCHEN_P01, "p01's goal changed; update the test");
    let problem = kitchen::parse_problem_text(&text).unwrap();
    let err = knowledge::load_request(&domain, &problem, &[], &[], &[]).unwrap_err();
    assert!(err.contains("conjunction of literals"), "{err}");
}

/// The ADKRA node's answer to `run-task` comes back as the executor's
/// report: outcome, records with the causes the robot listed, and blame.
#[test]
fn task_answer_round_trips_into_the_executor_report() {
    use crate::control::{causes_of, OutcomeWire, RecordWire, TaskWire, CAUSE_KEY};
    use nao_exec::exec::{ActionFeedback as Feedback, TaskOutcome};

    let information = vec![
        KeyValue {
            key: CAUSE_KEY.to_owned(),
            value: "(dist_to wp2 wp1)".to_owned(),
        },
        KeyValue {
            key: "other".to_owned(),
            value: "x".to_owned(),
        },
    ];
    let causes = causes_of(&information);
    assert_eq!(
        causes,
        vec!["(dist_to wp2 wp1)".parse::<GroundAtom>().unwrap()]
    );
    let execution = adkra::experience::Execution {
        id: Some(adkra::experience::ExecutionId(4)),
        action: "grip".to_owned(),
        args: ["nao", "redcup", "wp2", "wp1", "grp"]
            .map(String::from)
            .to_vec(),
        outcome: adkra::experience::Outcome::Failed,
        observed: BTreeMap::from([("(dist_to wp2 wp1)".parse().unwrap(), 26.0)]),
        time: Some(1.5),
        kb_version: None,
        probe: false,
    };
    let wire = TaskWire {
        outcome: OutcomeWire::GaveUp,
        records: vec![RecordWire {
            dispatch: ActionDispatch {
                action_id: 1,
                plan_id: 0,
                name: "grip".to_owned(),
                parameters: Vec::new(),
            },
            feedback: Feedback {
                action_id: 1,
                status: FeedbackStatus::Failed,
                observed: execution.observed.clone(),
                causes,
            },
            execution,
            blamed: vec!["(dist_to ?wp ?obj)".to_owned()],
            changed: true,
        }],
    };
    let text = serde_json::to_string(&wire).unwrap();
    assert!(text.contains(r#""outcome":"gave-up""#), "{text}");
    let back: TaskWire = serde_json::from_str(&text).unwrap();
    assert_eq!(back, wire);
    let report = back.into_report();
    assert_eq!(report.outcome, TaskOutcome::GaveUp);
    assert_eq!(report.failures().count(), 1);
    let observations = experiment::report::observations(&report);
    assert_eq!(observations[0].causes, ["dist_to".to_owned()].into());
    assert_eq!(observations[0].found, ["dist_to".to_owned()].into());
    let stopped: TaskWire =
        serde_json::from_str(r#"{"outcome": "planner-stopped", "reason": "limit", "records": []}"#)
            .unwrap();
    assert_eq!(
        stopped.into_report().outcome,
        TaskOutcome::PlannerStopped("limit".to_owned())
    );
}

#[test]
fn a_stack_where_no_task_got_a_plan_cannot_plan() {
    use crate::experiment::{stack_cannot_plan, Ended};
    use nao_exec::exec::TaskOutcome;
    let stopped = |why: &str, dispatched: usize| Ended {
        outcome: TaskOutcome::PlannerStopped(why.to_owned()),
        dispatched,
    };
    let without = crate::adkra_node::no_problem_reason(
        "/rosplan_problem_interface/problem_generation_server",
    );
    let why =
        stack_cannot_plan(&[stopped(&without, 0), stopped(&without, 0)]).expect("cannot plan");
    assert!(
        why.starts_with("ROSPlan planned none of the 2 tasks, so the stack cannot run the experiment: the planner found no plan for want of a problem: /rosplan_problem_interface/problem_generation_server published no problem"),
        "{why}"
    );
    assert!(why.contains("data_path must be an existing"), "{why}");
    let absent = stack_cannot_plan(&[stopped("the knowledge base does not answer: gone", 0)]);
    assert!(absent.is_some_and(|it| it.ends_with("does not answer: gone")));
    // One task that got a plan, or one that ran actions before its
    // replans stopped, is an experiment, however poor.
    let achieved = Ended {
        outcome: TaskOutcome::Achieved,
        dispatched: 2,
    };
    assert_eq!(stack_cannot_plan(&[stopped(&without, 0), achieved]), None);
    assert_eq!(stack_cannot_plan(&[stopped("timeout", 1)]), None);
    assert_eq!(stack_cannot_plan(&[]), None);
}

/// ROSPlan's problem interface and planner write into `data_path`, which
/// the README's command names but nothing else creates: both nodes run
/// behind a prefix that creates it, run here as roslaunch runs it (split
/// as a shell splits it, the node's command line after it).
#[test]
fn the_planning_system_launch_file_creates_its_data_path() {
    let launch = include_str!("../launch/planning_system.launch");
    let prefix_arg = "<arg name=\"make_data_path\" value=\"";
    let start = launch.find(prefix_arg).expect("make_data_path") + prefix_arg.len();
    let prefix = &launch[start..start + launch[start..].find('"').unwrap()];
    for node in ["rosplan_problem_interface", "rosplan_planner_interface"] {
        let start = launch
            .find(&format!("<node name=\"{node}\""))
            .unwrap_or_else(|| panic!("no {node}"));
        let tag = &launch[start..start + launch[start..].find('>').unwrap()];
        assert!(
            tag.contains("launch-prefix=\"$(arg make_data_path)\""),
            "{tag}"
        );
    }
    let dir = std::env::temp_dir().join(format!("pddl-refine-data-path-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let data_path = format!("{}/with space/rosplan/", dir.display());
    let prefix = prefix
        .replace("&quot;", "\"")
        .replace("&amp;", "&")
        .replace("$(arg data_path)", &data_path);
    let marker = format!("{data_path}node-ran");
    let status = std::process::Command::new("sh")
        .arg("-c")
        .arg(format!("{prefix} touch \"$1\"",))
        .arg("sh")
        .arg(&marker)
        .status()
        .expect("sh runs");
    assert!(status.success());
    assert!(std::path::Path::new(&marker).is_file(), "{prefix}");
    let _ = std::fs::remove_dir_all(&dir);
}
