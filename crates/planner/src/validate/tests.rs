//! Tests of plan formats and of the validator.

use crate::plan::{detect_format, Plan, PlanFormat, PlanStep};

use super::*;
use pddl_parse::ast;

fn goto_plan() -> Plan {
    Plan {
        steps: vec![
            PlanStep::new("goto", ["nao", "wp0", "wp2"]),
            PlanStep::new("grip", ["nao", "ball", "wp2"]),
        ],
    }
}

// --- plan formats -------------------------------------------------------

const POPF_LOG: &str = "\
Number of literals: 7
Constructing lookup tables:
b (4 @ n=3)
; Plan found with metric 0.002
; States evaluated so far: 7
; Time 0.00
0.000: (goto nao wp0 wp2)  [0.001]
0.001: (grip nao ball wp2)  [0.001]

;;;; Solution Found
; States evaluated: 9
; Cost: 0.002
; Time 0.01
0.000: (goto nao wp0 wp2)  [0.001]
0.001: (grip nao ball wp2)  [0.001]
";

const ENHSP_LOG: &str = "\
Domain parsed
Problem parsed
Grounding..
|F|:0
h(I):9.0
 g(n)= 1.0 h(n)=8.0
Problem Solved

Found Plan:
0.0: (goto nao wp0 wp2)
1.0: (grip nao ball wp2)

Plan-Length:2
Metric (Search):2.0
Planning Time (msec): 60
";

const ENHSP_SAVED: &str = "(goto nao wp0 wp2)\n(grip nao ball wp2)\n";

const IPC: &str = "\
; a comment
(goto nao wp0 wp2)
(GRIP Nao Ball WP2) ; trailing comment
; cost = 2 (unit cost)
";

const METRIC_FF: &str = "\
ff: found legal plan as follows

step    0: GOTO NAO WP0 WP2
        1: GRIP NAO BALL WP2

time spent:    0.00 seconds instantiating 8 easy, 0 hard action templates
plan cost: 2.000000
";

#[test]
fn every_format_reads_the_same_plan() {
    let cases = [
        (POPF_LOG, PlanFormat::Popf),
        (ENHSP_LOG, PlanFormat::Enhsp),
        (ENHSP_SAVED, PlanFormat::Ipc),
        (IPC, PlanFormat::Ipc),
        (METRIC_FF, PlanFormat::MetricFf),
    ];
    let expected = goto_plan();
    for (text, format) in cases {
        assert_eq!(detect_format(text), format, "{text}");
        let plan = Plan::parse(text).unwrap_or_else(|error| panic!("{error} in\n{text}"));
        assert!(plan.same_actions(&expected), "{plan:?} from\n{text}");
    }
}

#[test]
fn writers_read_back_as_the_same_plan() {
    let plan = goto_plan();
    for (text, format) in [
        (plan.to_popf(0.25), PlanFormat::Popf),
        (plan.to_enhsp(), PlanFormat::Enhsp),
        (plan.to_ipc(), PlanFormat::Ipc),
    ] {
        assert_eq!(detect_format(&text), format, "{text}");
        let read = Plan::parse(&text).unwrap_or_else(|error| panic!("{error} in\n{text}"));
        assert!(read.same_actions(&plan), "{text}");
    }
}

#[test]
fn popf_reads_times_and_durations() {
    let plan = Plan::parse(POPF_LOG).unwrap();
    assert_eq!(plan.steps[1].time, Some(0.001));
    assert_eq!(plan.steps[1].duration, Some(0.001));
}

#[test]
fn lpg_plan_files_read_past_their_header() {
    // LPG goes on after `; Time` with more `;` lines and a blank line.
    let text = "\n; Version LPG-td-1.4\n; Time 0.01\n; Search time 0.01\n; MetricValue 2.00\n\n\
                0:   (DECREMENT C1) [1]\n1:   (INCREMENT C3) [1]\n\n; Version LPG-td-1.4\n";
    assert_eq!(detect_format(text), PlanFormat::Popf);
    let plan = Plan::parse(text).unwrap();
    let steps: Vec<String> = plan.steps.iter().map(|it| it.to_pddl()).collect();
    assert_eq!(steps, ["(decrement c1)", "(increment c3)"]);
}

#[test]
fn popf_output_is_what_rosplan_expects() {
    let plan = Plan {
        steps: vec![
            PlanStep::new("GOTO", ["Nao", "wp0", "wp2"]),
            PlanStep::new("grip", ["nao", "ball", "wp2"]),
            PlanStep::new("rest", Vec::<String>::new()),
        ],
    };
    assert_eq!(
        plan.to_popf(0.0123),
        "; Plan found\n\
         ; Time 0.012\n\
         0.000: (goto nao wp0 wp2)  [0.001]\n\
         0.001: (grip nao ball wp2)  [0.001]\n\
         0.002: (rest)  [0.001]\n\
         \n"
    );
}

#[test]
fn ipc_enhsp_and_json_output() {
    let plan = goto_plan();
    assert_eq!(plan.to_ipc(), "(goto nao wp0 wp2)\n(grip nao ball wp2)\n");
    assert_eq!(
        plan.to_enhsp(),
        "Found Plan:\n0.0: (goto nao wp0 wp2)\n1.0: (grip nao ball wp2)\n\nPlan-Length:2\n"
    );
    assert_eq!(
        plan.to_json(),
        r#"{"steps":[{"action":"goto","args":["nao","wp0","wp2"]},{"action":"grip","args":["nao","ball","wp2"]}]}"#
    );
    let mut timed = Plan::parse("0.5: (a \"x)  [2]").unwrap();
    timed.steps[0].args[0] = "q\"".to_string();
    assert_eq!(
        timed.to_json(),
        r#"{"steps":[{"action":"a","args":["q\""],"time":0.5,"duration":2}]}"#
    );
}

#[test]
fn empty_plans_parse_in_every_format() {
    for text in [
        "",
        "; nothing to do\n",
        "; Plan found\n; Time 0.00\n\n",
        "Found Plan:\n\nPlan-Length:0\n",
    ] {
        assert_eq!(Plan::parse(text).unwrap(), Plan::default(), "{text:?}");
    }
}

fn parse_error(text: &str) -> String {
    match Plan::parse(text) {
        Ok(plan) => panic!("expected an error for {text:?}, got {plan:?}"),
        Err(error) => error.to_string(),
    }
}

#[test]
fn errors_carry_line_and_column() {
    assert_eq!(
        parse_error("(a b)\n  (c d\n"),
        "2:3: unclosed `(`, expected `)`"
    );
    assert_eq!(
        parse_error("(a b)\nhello world\n"),
        "2:1: unexpected `hello`, expected `(action args)`"
    );
    assert_eq!(
        parse_error("()"),
        "1:1: empty step `()`, expected `(action args)`"
    );
    assert_eq!(
        parse_error("0.000: (a b)  [0.001\n"),
        "1:15: unclosed `[`, expected `]`"
    );
    assert_eq!(
        parse_error("0.000: (a b)  [x]\n"),
        "1:15: invalid duration `x`, expected a number"
    );
    assert_eq!(
        parse_error("(a (b))\n"),
        "1:4: unexpected `(` inside a step, expected object names"
    );
    assert_eq!(
        parse_error("(a b) c\n"),
        "1:7: unexpected `c` after the step, expected `[duration]` or end of line"
    );
}

#[test]
fn popf_reads_only_the_last_block() {
    let text = "; Plan found\n; Time 0.1\n0.000: (a)  [0.001]\n\n; Time 0.2\n0.000: (b)  [0.001]\n0.001: (c)  [0.001]\n";
    let plan = Plan::parse(text).unwrap();
    assert!(plan.same_actions(&Plan {
        steps: vec![
            PlanStep::new("b", Vec::<String>::new()),
            PlanStep::new("c", Vec::<String>::new())
        ]
    }));
}

// --- comparisons and states ----------------------------------------------

#[test]
fn strict_comparisons_are_strict_unless_vals_slack_is_asked_for() {
    let (domain, problem) = parse_task(
        "(define (domain c) (:requirements :numeric-fluents) (:functions (x))
           (:action step :parameters () :precondition (< (x) 3) :effect (increase (x) 1))
           (:action tenth :parameters () :effect (increase (x) 0.1)))",
        "(define (problem c1) (:domain c) (:init (= (x) 3)) (:goal (>= (x) 4)))",
    );
    let plan = Plan::parse("(step)\n").unwrap();
    let exact = validate(&domain, &problem, &plan);
    assert!(!exact.is_valid(), "(< 3 3) holds: {exact}");
    let val = validate_with(
        &domain,
        &problem,
        &plan,
        crate::numeric::Tolerance::Val(crate::numeric::VAL_EPSILON),
    );
    assert!(val.is_valid(), "VAL's slack takes 3 < 3: {val}");
    let (domain, problem) = parse_task(
        "(define (domain c) (:requirements :numeric-fluents) (:functions (x))
           (:action tenth :parameters () :effect (increase (x) 0.1)))",
        "(define (problem c1) (:domain c) (:init (= (x) 0)) (:goal (= (x) 0.3)))",
    );
    let plan = Plan::parse("(tenth)\n(tenth)\n(tenth)\n").unwrap();
    let report = validate(&domain, &problem, &plan);
    assert!(
        report.is_valid(),
        "rounding flipped (= 0.30000000000000004 0.3): {report}"
    );
}

#[test]
fn state_lookups_ignore_case() {
    let mut state = State::default();
    state.insert_atom(GroundAtom::new("AT", &["Nao", "WP0"]));
    state.set_value(GroundAtom::new("battery", &["nao"]), 3.5);
    assert!(state.holds_atom("at", &["nao", "wp0"]));
    assert!(!state.holds_atom("at", &["nao", "wp1"]));
    assert_eq!(state.fluent("Battery", &["NAO"]), Some(3.5));
    assert_eq!(state.fluent("battery", &["other"]), None);
    assert_eq!(
        GroundAtom::new("at", &["nao", "wp0"]).to_string(),
        "(at nao wp0)"
    );
}

// --- validator on inline domains -----------------------------------------

use pddl_parse::{parse_domain, parse_problem, FileId, Severity};

fn parse_task(domain_text: &str, problem_text: &str) -> (ast::Domain, ast::Problem) {
    let domain = parse_domain(domain_text, FileId(0));
    let problem = parse_problem(problem_text, FileId(1));
    for diagnostic in domain.diagnostics.iter().chain(&problem.diagnostics) {
        assert!(
            diagnostic.severity != Severity::Error,
            "test task does not parse: {}",
            diagnostic.message
        );
    }
    (domain.tree, problem.tree)
}

fn report(domain_text: &str, problem_text: &str, plan_text: &str) -> ValidationReport {
    let (domain, problem) = parse_task(domain_text, problem_text);
    let plan = Plan::parse(plan_text).unwrap_or_else(|error| panic!("{error}"));
    validate(&domain, &problem, &plan)
}

fn check(domain_text: &str, problem_text: &str, plan_text: &str, expected: &str) {
    let res = report(domain_text, problem_text, plan_text);
    assert_eq!(res.to_string(), expected, "plan:\n{plan_text}");
}

const KITCHEN: &str = r#"
(define (domain kitchen)
  (:requirements :strips :typing :numeric-fluents :negative-preconditions :equality
                 :conditional-effects :universal-preconditions)
  (:types robot place thing - object waypoint - place)
  (:constants home - waypoint)
  (:predicates (at ?r - robot ?w - place) (holding ?r - robot ?t - thing)
               (on ?t - thing ?w - place) (free ?r - robot) (visited ?w - waypoint))
  (:functions (dist_to ?a ?b - waypoint) (maxdis ?r - robot) (battery ?r - robot) (moves))
  (:action goto
    :parameters (?r - robot ?from ?to - waypoint)
    :precondition (and (at ?r ?from) (not (= ?from ?to))
                       (<= (dist_to ?from ?to) (maxdis ?r))
                       (>= (battery ?r) (/ (dist_to ?from ?to) 10)))
    :effect (and (not (at ?r ?from)) (at ?r ?to) (visited ?to)
                 (decrease (battery ?r) (/ (dist_to ?from ?to) 10))
                 (increase (moves) 1)))
  (:action grip
    :parameters (?r - robot ?t - thing ?w - waypoint)
    :precondition (and (at ?r ?w) (on ?t ?w) (free ?r))
    :effect (and (holding ?r ?t) (not (on ?t ?w)) (not (free ?r))))
  (:action drop-all
    :parameters (?r - robot ?w - waypoint)
    :precondition (at ?r ?w)
    :effect (forall (?t - thing)
              (when (holding ?r ?t) (and (on ?t ?w) (not (holding ?r ?t)) (free ?r))))))
"#;

const KITCHEN_P1: &str = r#"
(define (problem fetch) (:domain kitchen)
  (:objects nao - robot wp0 wp1 wp2 - waypoint ball cup - thing)
  (:init (at nao wp0) (free nao) (on ball wp2) (on cup wp1)
         (= (dist_to wp0 wp1) 10) (= (dist_to wp1 wp0) 10)
         (= (dist_to wp0 wp2) 20) (= (dist_to wp2 wp0) 20)
         (= (dist_to wp1 wp2) 26) (= (dist_to wp2 wp1) 26)
         (= (maxdis nao) 23) (= (battery nao) 5) (= (moves) 0))
  (:goal (and (holding nao ball) (at nao wp2)))
  (:metric minimize (moves)))
"#;

#[test]
fn kitchen_plan_is_valid_with_metric_cost() {
    check(
        KITCHEN,
        KITCHEN_P1,
        "(goto nao wp0 wp2)\n(grip nao ball wp2)",
        "valid, cost 1",
    );
    let res = report(
        KITCHEN,
        KITCHEN_P1,
        "0.000: (GOTO Nao WP0 wp2)  [0.001]\n0.001: (grip nao ball wp2)  [0.001]\n",
    );
    assert!(res.is_valid());
    assert_eq!(res.cost(), Some(1.0));
    let final_state = res.final_state().unwrap();
    assert_eq!(final_state.fluent("battery", &["nao"]), Some(3.0));
    assert!(final_state.holds_atom("visited", &["wp2"]));
    assert!(!final_state.holds_atom("at", &["nao", "wp0"]));
}

#[test]
fn failing_comparison_names_the_condition_and_values() {
    let res = report(
        KITCHEN,
        KITCHEN_P1,
        "(goto nao wp0 wp2)\n(goto nao wp2 wp1)\n",
    );
    assert_eq!(res.failing_step(), Some(1));
    assert_eq!(
        res.to_string(),
        "step 2 `(goto nao wp2 wp1)`: precondition fails: \
         `(<= (dist_to wp2 wp1) (maxdis nao))`: 26 > 23"
    );
}

#[test]
fn goal_failures_list_each_conjunct() {
    check(
        KITCHEN,
        KITCHEN_P1,
        "(goto nao wp0 wp1)",
        "goal does not hold after 1 steps: `(holding nao ball)`: is false; `(at nao wp2)`: is false",
    );
    let res = report(KITCHEN, KITCHEN_P1, "(goto nao wp0 wp1)");
    assert_eq!(res.goal_failures().len(), 2);
    assert_eq!(res.failing_step(), None);
}

#[test]
fn argument_errors() {
    check(
        KITCHEN,
        KITCHEN_P1,
        "(fly nao)",
        "step 1 `(fly nao)`: unknown action `fly`",
    );
    check(
        KITCHEN,
        KITCHEN_P1,
        "(goto nao wp0)",
        "step 1 `(goto nao wp0)`: action `goto` takes 3 arguments, the step gives 2",
    );
    check(
        KITCHEN,
        KITCHEN_P1,
        "(goto nao wp0 wp9)",
        "step 1 `(goto nao wp0 wp9)`: unknown object `wp9`",
    );
    check(
        KITCHEN,
        KITCHEN_P1,
        "(goto nao wp0 ball)",
        "step 1 `(goto nao wp0 ball)`: object `ball` is not of type `waypoint` required by parameter `?to`",
    );
}

#[test]
fn equality_constants_and_undefined_fluents() {
    check(
        KITCHEN,
        KITCHEN_P1,
        "(goto nao wp0 wp0)",
        "step 1 `(goto nao wp0 wp0)`: precondition fails: `(not (= wp0 wp0))`: the objects are equal; \
         `(<= (dist_to wp0 wp0) (maxdis nao))`: (dist_to wp0 wp0) is undefined; \
         `(>= (battery nao) (/ (dist_to wp0 wp0) 10))`: (dist_to wp0 wp0) is undefined",
    );
    // `home` is a domain constant of type waypoint: a legal argument.
    check(
        KITCHEN,
        KITCHEN_P1,
        "(goto nao wp0 home)",
        "step 1 `(goto nao wp0 home)`: precondition fails: \
         `(<= (dist_to wp0 home) (maxdis nao))`: (dist_to wp0 home) is undefined; \
         `(>= (battery nao) (/ (dist_to wp0 home) 10))`: (dist_to wp0 home) is undefined",
    );
}

#[test]
fn conditional_effects_and_forall() {
    let res = report(
        KITCHEN,
        KITCHEN_P1,
        "(goto nao wp0 wp2)\n(grip nao ball wp2)\n(drop-all nao wp2)\n(grip nao ball wp2)",
    );
    assert!(res.is_valid(), "{res}");
    let res = report(
        KITCHEN,
        KITCHEN_P1,
        "(goto nao wp0 wp2)\n(grip nao ball wp2)\n(drop-all nao wp2)",
    );
    let final_state = res.final_state().unwrap();
    assert!(final_state.holds_atom("on", &["ball", "wp2"]));
    assert!(final_state.holds_atom("free", &["nao"]));
    // The cup is not held, so its conditional effect does not fire.
    assert!(!final_state.holds_atom("on", &["cup", "wp2"]));
}

const NUMERIC: &str = r#"
(define (domain numeric)
  (:requirements :typing :fluents :disjunctive-preconditions :existential-preconditions
                 :universal-preconditions :conditional-effects :negative-preconditions)
  (:types cat dog - animal rock)
  (:predicates (p) (q ?x - animal) (fed ?x - animal))
  (:functions (a) (b) (zero) (undef) (food ?x - animal))
  (:action swap :parameters () :effect (and (assign (a) (b)) (assign (b) (a))))
  (:action toggle :parameters () :effect (and (not (p)) (p)))
  (:action divide :parameters () :precondition (> (/ (a) (zero)) 0) :effect (p))
  (:action divide-effect :parameters () :effect (assign (a) (/ (a) (zero))))
  (:action twice :parameters () :effect (and (assign (a) 1) (assign (a) 2)))
  (:action add-twice :parameters () :effect (and (increase (a) 1) (increase (a) 2)))
  (:action bump-undef :parameters () :effect (increase (undef) 1))
  (:action read-undef :parameters () :precondition (not (> (undef) 0)) :effect (p))
  (:action pet :parameters (?x - (either cat dog))
    :precondition (or (q ?x) (exists (?y - animal) (fed ?y)))
    :effect (fed ?x))
  (:action feed-all :parameters ()
    :precondition (forall (?x - animal) (imply (q ?x) (>= (food ?x) 1)))
    :effect (forall (?x - animal) (when (q ?x) (and (fed ?x) (decrease (food ?x) 1))))))
"#;

const NUMERIC_P1: &str = r#"
(define (problem n1) (:domain numeric)
  (:objects tom - cat rex - dog stone - rock)
  (:init (q tom) (= (a) 1) (= (b) 2) (= (zero) 0) (= (food tom) 1) (= (food rex) 0))
  (:goal (and))
  (:metric maximize (+ (a) (b))))
"#;

fn final_value(plan_text: &str, fluent: &str) -> Option<f64> {
    let res = report(NUMERIC, NUMERIC_P1, plan_text);
    assert!(res.is_valid(), "{res}");
    res.final_state().unwrap().fluent(fluent, &[])
}

#[test]
fn right_hand_sides_read_the_pre_state() {
    assert_eq!(final_value("(swap)", "a"), Some(2.0));
    assert_eq!(final_value("(swap)", "b"), Some(1.0));
    check(NUMERIC, NUMERIC_P1, "(swap)", "valid, cost 3");
}

#[test]
fn deletes_come_before_adds() {
    let res = report(NUMERIC, NUMERIC_P1, "(toggle)");
    assert!(res.final_state().unwrap().holds_atom("p", &[]));
}

#[test]
fn numeric_effect_errors() {
    check(
        NUMERIC,
        NUMERIC_P1,
        "(swap)\n(divide)",
        "step 2 `(divide)`: division by zero in `(/ (a) (zero))`",
    );
    check(
        NUMERIC,
        NUMERIC_P1,
        "(divide-effect)",
        "step 1 `(divide-effect)`: division by zero in `(/ (a) (zero))`",
    );
    check(
        NUMERIC,
        NUMERIC_P1,
        "(twice)",
        "step 1 `(twice)`: effects write fluent `(a)` more than once in ways that do not commute",
    );
    assert_eq!(final_value("(add-twice)", "a"), Some(4.0));
    // VAL's semantics: an update of an unset fluent starts from 0.
    assert_eq!(final_value("(bump-undef)", "undef"), Some(1.0));
    check(
        NUMERIC,
        NUMERIC_P1,
        "(read-undef)",
        "step 1 `(read-undef)`: precondition fails: `(not (> (undef) 0))`: (undef) is undefined",
    );
}

#[test]
fn either_or_exists_forall_imply() {
    check(
        NUMERIC,
        NUMERIC_P1,
        "(pet stone)",
        "step 1 `(pet stone)`: object `stone` is not of type `(either cat dog)` required by parameter `?x`",
    );
    check(
        NUMERIC,
        NUMERIC_P1,
        "(pet rex)",
        "step 1 `(pet rex)`: precondition fails: \
         `(or (q rex) (exists (?y - animal) (fed ?y)))`: no alternative holds",
    );
    assert!(report(NUMERIC, NUMERIC_P1, "(pet tom)\n(pet rex)").is_valid());
    assert_eq!(final_value("(feed-all)", "a"), Some(1.0));
    let res = report(NUMERIC, NUMERIC_P1, "(feed-all)");
    let state = res.final_state().unwrap();
    assert_eq!(state.fluent("food", &["tom"]), Some(0.0));
    assert_eq!(state.fluent("food", &["rex"]), Some(0.0));
    assert!(state.holds_atom("fed", &["tom"]) && !state.holds_atom("fed", &["rex"]));
    check(
        NUMERIC,
        NUMERIC_P1,
        "(feed-all)\n(feed-all)",
        "step 2 `(feed-all)`: precondition fails: `(>= (food tom) 1)`: 0 < 1",
    );
}

#[test]
fn metric_defaults_and_total_time() {
    let no_metric = NUMERIC_P1.replace("(:metric maximize (+ (a) (b)))", "");
    check(NUMERIC, &no_metric, "(swap)\n(toggle)", "valid, cost 2");
    let total_time = NUMERIC_P1.replace("maximize (+ (a) (b))", "minimize (total-time)");
    check(
        NUMERIC,
        &total_time,
        "(swap)\n(toggle)\n(swap)",
        "valid, cost 3",
    );
    let goal = NUMERIC_P1.replace("(:goal (and))", "(:goal (and (p) (> (a) 5)))");
    check(
        NUMERIC,
        &goal,
        "(toggle)",
        "goal does not hold after 1 steps: `(> (a) 5)`: 1 <= 5",
    );
}

#[test]
fn state_api_applies_steps() {
    let (domain, problem) = parse_task(NUMERIC, NUMERIC_P1);
    let world = World::new(&domain, &problem);
    let init = world.initial_state().unwrap();
    assert_eq!(init.fluent("b", &[]), Some(2.0));
    let swap = PlanStep::new("swap", Vec::<String>::new());
    let next = apply(&domain, &problem, &init, &swap).unwrap();
    assert_eq!(next.fluent("a", &[]), Some(2.0));
    assert!(applicable(
        &domain,
        &problem,
        &init,
        &PlanStep::new("divide", Vec::<String>::new())
    )
    .is_err());
    let precondition = domain
        .action("feed-all")
        .unwrap()
        .precondition
        .as_ref()
        .unwrap();
    assert!(holds(&world, &init, precondition, &Bindings::default()).unwrap());
    let mut bindings = Bindings::default();
    bindings.bind("?x", "tom");
    let ast::GdKind::Forall(_, body) = &precondition.kind else {
        panic!("feed-all's precondition is a forall");
    };
    let ast::GdKind::Imply(_, consequent) = &body.kind else {
        panic!("the forall body is an imply");
    };
    let ast::GdKind::Compare(_, lhs, _) = &consequent.kind else {
        panic!("the consequent is a comparison");
    };
    assert_eq!(eval_num_expr(&init, lhs, &bindings), Ok(1.0));
}

// --- ENHSP plans on benchmark problems -----------------------------------

use std::path::{Path, PathBuf};

fn plans_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/plans")
}

/// `<workspace root>/../shared/benchmarks/numeric`; a worktree one level
/// deeper (`/work/wt/NAME`) finds it one more level up.
fn benchmarks_dir() -> Option<PathBuf> {
    let workspace_root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let candidates = [
        workspace_root.join("../shared/benchmarks/numeric"),
        workspace_root.join("../../shared/benchmarks/numeric"),
    ];
    let found = candidates.iter().find(|it| it.is_dir()).cloned();
    if found.is_none() {
        eprintln!(
            "skipping: benchmarks not found at {}",
            candidates[0].display()
        );
    }
    found
}

/// The fixture plans: ENHSP `sat-hadd` plans saved with `-sp`, named
/// `<domain>-<problem>.plan` after the benchmark files they solve.
fn fixture_plans() -> Vec<(String, String, Plan)> {
    let mut res = Vec::new();
    let mut entries: Vec<PathBuf> = std::fs::read_dir(plans_dir())
        .unwrap()
        .map(|it| it.unwrap().path())
        .filter(|it| it.extension().is_some_and(|ext| ext == "plan"))
        .collect();
    entries.sort();
    for path in entries {
        let stem = path.file_stem().unwrap().to_str().unwrap().to_string();
        let (domain, problem) = stem.rsplit_once('-').unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let plan = Plan::parse(&text).unwrap_or_else(|error| panic!("{stem}: {error}"));
        res.push((domain.to_string(), problem.to_string(), plan));
    }
    res
}

fn benchmark_task(benchmarks: &Path, domain: &str, problem: &str) -> (ast::Domain, ast::Problem) {
    let dir = benchmarks.join(domain);
    let domain_text = std::fs::read_to_string(dir.join("domain.pddl")).unwrap();
    let problem_text = std::fs::read_to_string(dir.join(format!("{problem}.pddl"))).unwrap();
    parse_task(&domain_text, &problem_text)
}

#[test]
fn enhsp_plans_are_valid() {
    let Some(benchmarks) = benchmarks_dir() else {
        return;
    };
    let plans = fixture_plans();
    assert!(plans.len() >= 10);
    for (domain_name, problem_name, plan) in plans {
        let (domain, problem) = benchmark_task(&benchmarks, &domain_name, &problem_name);
        let res = validate(&domain, &problem, &plan);
        assert!(res.is_valid(), "{domain_name}/{problem_name}: {res}");
    }
}

#[test]
fn enhsp_costs_follow_the_metric() {
    let Some(benchmarks) = benchmarks_dir() else {
        return;
    };
    for (domain_name, problem_name, plan) in fixture_plans() {
        let (domain, problem) = benchmark_task(&benchmarks, &domain_name, &problem_name);
        let res = validate(&domain, &problem, &plan);
        let expected = match (domain_name.as_str(), problem_name.as_str()) {
            // `(:metric minimize (total-cost))`, as ENHSP reported it.
            ("delivery", "p01") => 34.0,
            // No metric: plan length.
            ("counters", "p01") => 12.0,
            // `(total-cost)` is missing from `:init` and starts at 0.
            ("fo-counters", "p02") => 5.0,
            _ => continue,
        };
        assert_eq!(
            res.cost(),
            Some(expected),
            "{domain_name}/{problem_name}: {res}"
        );
    }
}

#[test]
fn truncated_enhsp_plans_miss_the_goal() {
    // Greedy search stops at the first goal state on its path, so no proper
    // prefix of these plans reaches the goal.
    let Some(benchmarks) = benchmarks_dir() else {
        return;
    };
    for (domain_name, problem_name, plan) in fixture_plans() {
        let (domain, problem) = benchmark_task(&benchmarks, &domain_name, &problem_name);
        let mut prefix = plan.clone();
        prefix.steps.truncate(plan.len() / 2);
        let res = validate(&domain, &problem, &prefix);
        assert!(
            matches!(res.outcome(), Outcome::GoalNotSatisfied { .. }),
            "{domain_name}/{problem_name}: {res}"
        );
        assert_eq!(res.n_steps_applied(), prefix.len());
    }
}

#[test]
fn mutated_enhsp_plans_fail_at_the_mutated_step() {
    let Some(benchmarks) = benchmarks_dir() else {
        return;
    };
    for (domain_name, problem_name, plan) in fixture_plans() {
        let (domain, problem) = benchmark_task(&benchmarks, &domain_name, &problem_name);
        let world = World::new(&domain, &problem);
        // Dropping step k leaves steps before k valid, so the failure (if
        // any step fails) is at k or later.
        for dropped in [0, plan.len() / 2] {
            let mut mutated = plan.clone();
            mutated.steps.remove(dropped);
            let res = world.validate(&mutated);
            if let Some(step_idx) = res.failing_step() {
                assert!(step_idx >= dropped, "{domain_name}/{problem_name}: {res}");
            }
        }
        // Reversing the arguments of the first step with two distinct
        // arguments must fail exactly there (wrong type or precondition)
        // unless the reversed step happens to be applicable.
        let Some(step_idx) = plan.steps.iter().position(|step| {
            step.args.len() >= 2 && !step.args[0].eq_ignore_ascii_case(&step.args[1])
        }) else {
            continue;
        };
        let mut mutated = plan.clone();
        mutated.steps[step_idx].args.reverse();
        let mut state = world.initial_state().unwrap();
        for step in &plan.steps[..step_idx] {
            state = world.apply(&state, step).unwrap();
        }
        let reversed_applies = world.applicable(&state, &mutated.steps[step_idx]).is_ok();
        let res = world.validate(&mutated);
        if !reversed_applies {
            assert_eq!(
                res.failing_step(),
                Some(step_idx),
                "{domain_name}/{problem_name}: {res}"
            );
        }
    }
}

#[test]
fn enhsp_log_reads_as_its_saved_plan() {
    let log = std::fs::read_to_string(plans_dir().join("counters-p01.enhsp.log")).unwrap();
    let saved = std::fs::read_to_string(plans_dir().join("counters-p01.plan")).unwrap();
    assert_eq!(detect_format(&log), PlanFormat::Enhsp);
    let from_log = Plan::parse(&log).unwrap();
    assert_eq!(from_log.len(), 12);
    assert!(from_log.same_actions(&Plan::parse(&saved).unwrap()));
    // The formats our writers produce read back as the same plan too.
    for text in [
        from_log.to_popf(0.1),
        from_log.to_enhsp(),
        from_log.to_ipc(),
    ] {
        assert!(Plan::parse(&text).unwrap().same_actions(&from_log));
    }
}

#[test]
fn mutated_benchmark_plans_name_step_and_condition() {
    let Some(benchmarks) = benchmarks_dir() else {
        return;
    };
    let plans = fixture_plans();
    let fixture = |domain_name: &str, problem_name: &str| {
        let (_, _, plan) = plans
            .iter()
            .find(|(domain, problem, _)| domain == domain_name && problem == problem_name)
            .unwrap();
        let (domain, problem) = benchmark_task(&benchmarks, domain_name, problem_name);
        (domain, problem, plan.clone())
    };
    let (domain, problem, plan) = fixture("ipc2002-driverlog", "p01");
    let mut swapped = plan.clone();
    swapped.steps[0].args.swap(0, 1);
    assert_eq!(
        validate(&domain, &problem, &swapped).to_string(),
        "step 1 `(walk s2 driver1 p1-2)`: object `s2` is not of type `driver` required by parameter `?driver`"
    );
    let mut dropped = plan.clone();
    dropped.steps.remove(0);
    assert_eq!(
        validate(&domain, &problem, &dropped).to_string(),
        "step 1 `(walk driver1 p1-2 s1)`: precondition fails: `(at driver1 p1-2)`: is false"
    );
    let (domain, problem, plan) = fixture("delivery", "p01");
    let mut dropped = plan.clone();
    dropped.steps.remove(1);
    let res = validate(&domain, &problem, &dropped);
    assert_eq!(res.failing_step(), Some(3));
    assert_eq!(
        res.to_string(),
        "step 4 `(drop item4 roomb left1 bot1)`: precondition fails: `(at-bot bot1 roomb)`: is false"
    );
    let (domain, problem, plan) = fixture("sailing", "p01");
    let mut dropped = plan.clone();
    dropped.steps.remove(3);
    assert_eq!(
        validate(&domain, &problem, &dropped).to_string(),
        "step 173 `(save_person b1 p0)`: precondition fails: \
         `(<= (+ (x b1) (y b1)) (+ (d p0) 25))`: -343 > -345"
    );
}

// --- plans for corpus/ problems ------------------------------------------

/// `; optimal-cost: N` from a corpus problem's header.
fn noted_optimum(problem_text: &str) -> Option<f64> {
    problem_text.lines().find_map(|line| {
        line.trim()
            .strip_prefix("; optimal-cost:")
            .and_then(|it| it.trim().parse().ok())
    })
}

/// Plans under `tests/data/plans/corpus/`, named `<domain>-<problem>.plan`
/// (optimal: ENHSP `opt-blind` output or written from the problem's notes)
/// or `<domain>-<problem>.alt.plan` (valid, not necessarily optimal).
#[test]
fn corpus_plans_are_valid_and_optimal_ones_cost_the_noted_optimum() {
    let workspace_root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut paths: Vec<PathBuf> = std::fs::read_dir(plans_dir().join("corpus"))
        .unwrap()
        .map(|it| it.unwrap().path())
        .collect();
    paths.sort();
    assert!(paths.len() >= 10);
    for path in paths {
        let file_name = path.file_name().unwrap().to_str().unwrap();
        let (stem, is_optimal) = match file_name.strip_suffix(".alt.plan") {
            Some(stem) => (stem, false),
            None => (file_name.strip_suffix(".plan").unwrap(), true),
        };
        let (domain_name, problem_name) = stem.rsplit_once('-').unwrap();
        let dir = workspace_root.join("corpus").join(domain_name);
        let domain_text = std::fs::read_to_string(dir.join("domain.pddl")).unwrap();
        let problem_text =
            std::fs::read_to_string(dir.join(format!("{problem_name}.pddl"))).unwrap();
        let (domain, problem) = parse_task(&domain_text, &problem_text);
        let plan = Plan::parse(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let res = validate(&domain, &problem, &plan);
        assert!(res.is_valid(), "{file_name}: {res}");
        if is_optimal {
            assert_eq!(res.cost(), noted_optimum(&problem_text), "{file_name}");
        }
    }
}

// --- derived predicates ------------------------------------------------------

const DERIVED_DOMAIN: &str = "(define (domain reach) (:requirements :adl :derived-predicates)
  (:predicates (link ?a ?b) (reach ?a ?b) (cut ?a) (done) (sealed ?a))
  (:derived (reach ?a ?b) (or (link ?a ?b) (exists (?c) (and (link ?a ?c) (reach ?c ?b)))))
  (:derived (sealed ?a) (and (not (reach ?a ?a)) (not (cut ?a))))
  (:action bridge :parameters (?a ?b) :precondition (not (reach ?a ?b)) :effect (link ?a ?b))
  (:action finish :parameters (?a) :precondition (and (reach ?a ?a) (not (sealed ?a)))
    :effect (done)))";

#[test]
fn derived_predicates_are_recomputed_in_every_state() {
    let problem = "(define (problem r) (:domain reach) (:objects x y z)
      (:init (link x y) (link y z)) (:goal (done)))";
    // (reach x x) needs the link z -> x closing the cycle; recursion and a
    // negated derived predicate in a rule of a higher stratum.
    check(
        DERIVED_DOMAIN,
        problem,
        "(bridge z x)\n(finish x)\n",
        "valid, cost 2",
    );
    check(
        DERIVED_DOMAIN,
        problem,
        "(finish x)\n",
        "step 1 `(finish x)`: precondition fails: `(reach x x)`: is false; \
         `(not (sealed x))`: (sealed x) is true",
    );
    // (reach x z) holds through y: bridging it is refused.
    let report = report(DERIVED_DOMAIN, problem, "(bridge x z)\n");
    assert!(!report.is_valid(), "{report}");
}

#[test]
fn derived_predicates_defined_through_their_own_negation_are_refused() {
    let domain = "(define (domain bad) (:requirements :adl :derived-predicates)
      (:predicates (p) (q) (g))
      (:derived (p) (not (q)))
      (:derived (q) (not (p)))
      (:action a :parameters () :effect (g)))";
    let problem = "(define (problem b) (:domain bad) (:init) (:goal (g)))";
    let report = report(domain, problem, "(a)\n");
    assert!(
        report.to_string().contains("through their own negation"),
        "{report}"
    );
}

// --- state-trajectory constraints ----------------------------------------------

const LAMPS: &str = "(define (domain lamps) (:requirements :adl :constraints :numeric-fluents)
  (:types lamp)
  (:predicates (on ?l - lamp))
  (:functions (zero) (level))
  (:action switch-on :parameters (?l - lamp) :precondition (not (on ?l)) :effect (on ?l))
  (:action switch-off :parameters (?l - lamp) :precondition (on ?l) :effect (not (on ?l)))
  (:action switch-on-both :parameters (?l ?m - lamp) :effect (and (on ?l) (on ?m))))";

/// A problem of `LAMPS` with lamps `a` and `b`, all off, no goal, and
/// `constraints` as its `:constraints`.
fn lamps(constraints: &str) -> String {
    format!(
        "(define (problem p) (:domain lamps) (:objects a b - lamp) (:init (= (zero) 0))
           (:goal (and)) (:constraints {constraints}))"
    )
}

/// Checks each `(plan, verdict)` against `LAMPS` with `constraints`.
fn check_constraint(constraints: &str, cases: &[(&str, &str)]) {
    let problem = lamps(constraints);
    for (plan, expected) in cases {
        check(LAMPS, &problem, plan, expected);
    }
}

#[test]
fn always_holds_in_every_state() {
    check_constraint(
        "(always (not (on b)))",
        &[
            ("(switch-on a)\n(switch-off a)", "valid, cost 2"),
            (
                "(switch-on a)\n(switch-on b)\n(switch-off b)",
                "constraint `(always (not (on b)))` fails in the state after step 2: \
                 `(not (on b))`: (on b) is true",
            ),
        ],
    );
    check_constraint(
        "(always (on a))",
        &[(
            "(switch-on a)",
            "constraint `(always (on a))` fails in the initial state: `(on a)`: is false",
        )],
    );
}

#[test]
fn sometime_holds_in_some_state() {
    check_constraint(
        "(sometime (on a))",
        &[
            ("(switch-on a)\n(switch-off a)", "valid, cost 2"),
            (
                "(switch-on b)",
                "constraint `(sometime (on a))`: `(on a)` holds neither initially nor after any step",
            ),
        ],
    );
}

#[test]
fn at_end_holds_in_the_last_state() {
    check_constraint(
        "(at end (on a))",
        &[
            ("(switch-on a)", "valid, cost 1"),
            (
                "(switch-on a)\n(switch-off a)",
                "constraint `(at end (on a))` fails in the state after step 2: `(on a)`: is false",
            ),
        ],
    );
}

#[test]
fn at_most_once_allows_one_run() {
    check_constraint(
        "(at-most-once (on a))",
        &[
            ("", "valid, cost 0"),
            (
                "(switch-on a)\n(switch-on b)\n(switch-off a)",
                "valid, cost 3",
            ),
            (
                "(switch-on a)\n(switch-off a)\n(switch-on b)\n(switch-on a)",
                "constraint `(at-most-once (on a))` fails in the state after step 4: \
                 `(on a)` holds again, after it stopped holding in the state after step 2",
            ),
        ],
    );
}

#[test]
fn sometime_after_counts_the_same_state() {
    check_constraint(
        "(sometime-after (on a) (on b))",
        &[
            // (on a) only in the last state, where (on b) holds too.
            ("(switch-on b)\n(switch-on a)", "valid, cost 2"),
            ("(switch-on a)\n(switch-on b)\n(switch-off b)", {
                "constraint `(sometime-after (on a) (on b))` fails in the state after step 3: \
                 `(on a)` holds and `(on b)` holds neither then nor later"
            }),
        ],
    );
}

#[test]
fn sometime_before_needs_a_strictly_earlier_state() {
    check_constraint(
        "(sometime-before (on a) (on b))",
        &[
            (
                "(switch-on b)\n(switch-off b)\n(switch-on a)",
                "valid, cost 3",
            ),
            // Both become true in the same state: not before.
            (
                "(switch-on-both a b)",
                "constraint `(sometime-before (on a) (on b))` fails in the state after step 1: \
                 `(on a)` holds and `(on b)` held in no earlier state",
            ),
        ],
    );
}

#[test]
fn constraints_apply_to_an_empty_plan() {
    check_constraint("(at end (not (on a)))", &[("", "valid, cost 0")]);
    check_constraint(
        "(sometime (on a))",
        &[(
            "",
            "constraint `(sometime (on a))`: `(on a)` holds neither initially nor after any step",
        )],
    );
    check_constraint(
        "(always (on a))",
        &[(
            "",
            "constraint `(always (on a))` fails in the initial state: `(on a)`: is false",
        )],
    );
}

#[test]
fn several_constraints_are_all_checked() {
    let constraints = "(always (not (on b))) (sometime (on a))";
    check_constraint(
        constraints,
        &[
            ("(switch-on a)", "valid, cost 1"),
            (
                "(switch-on b)",
                "constraint `(always (not (on b)))` fails in the state after step 1: \
                 `(not (on b))`: (on b) is true; \
                 constraint `(sometime (on a))`: `(on a)` holds neither initially nor after any step",
            ),
        ],
    );
    let res = report(LAMPS, &lamps(constraints), "(switch-on b)");
    assert!(!res.is_valid());
    assert_eq!(res.cost(), None);
    let states: Vec<_> = res
        .constraint_failures()
        .iter()
        .map(|it| it.state)
        .collect();
    assert_eq!(states, [Some(TrajectoryState::AfterStep(0)), None]);
}

#[test]
fn forall_constraints_hold_for_every_object() {
    check_constraint(
        "(forall (?l - lamp) (and (sometime (on ?l)) (at end (not (on ?l)))))",
        &[
            (
                "(switch-on a)\n(switch-on b)\n(switch-off a)\n(switch-off b)",
                "valid, cost 4",
            ),
            (
                "(switch-on a)\n(switch-on b)\n(switch-off a)",
                "constraint `(at end (not (on b)))` fails in the state after step 3: \
                 `(not (on b))`: (on b) is true",
            ),
            (
                "(switch-on a)\n(switch-off a)",
                "constraint `(sometime (on b))`: `(on b)` holds neither initially nor after any step",
            ),
        ],
    );
}

#[test]
fn domain_and_problem_constraints_both_apply() {
    let domain = LAMPS.replace(
        "(:functions (zero) (level))",
        "(:functions (zero) (level)) (:constraints (always (not (on b))))",
    );
    let problem = lamps("(sometime (on a))");
    check(&domain, &problem, "(switch-on a)", "valid, cost 1");
    check(
        &domain,
        &problem,
        "(switch-on b)\n(switch-on a)",
        "constraint `(always (not (on b)))` fails in the state after step 1: \
         `(not (on b))`: (on b) is true",
    );
    check(
        &domain,
        &problem,
        "",
        "constraint `(sometime (on a))`: `(on a)` holds neither initially nor after any step",
    );
}

#[test]
fn states_are_named_after_the_steps_as_written() {
    // By time stamp (switch-on a) runs first: the first state after the
    // initial one follows the second step written.
    check_constraint(
        "(always (not (on a)))",
        &[(
            "0.002: (switch-on b)  [0.001]\n0.001: (switch-on a)  [0.001]\n",
            "constraint `(always (not (on a)))` fails in the state after step 2: \
             `(not (on a))`: (on a) is true",
        )],
    );
}

#[test]
fn constraint_conditions_are_three_valued() {
    // (level) is undefined: the negated comparison is unknown, not true.
    check_constraint(
        "(always (not (> (level) 0)))",
        &[(
            "",
            "constraint `(always (not (> (level) 0)))` fails in the initial state: \
             `(not (> (level) 0))`: (level) is undefined",
        )],
    );
    check_constraint(
        "(sometime (> (/ 1 (zero)) 0))",
        &[(
            "(switch-on a)",
            "constraint `(sometime (> (/ 1 (zero)) 0))` fails in the initial state: \
             division by zero in `(/ 1 (zero))`",
        )],
    );
}

#[test]
fn goal_and_step_failures_come_before_constraints() {
    let problem = lamps("(always (not (on a)))").replace("(:goal (and))", "(:goal (on b))");
    check(
        LAMPS,
        &problem,
        "(switch-on a)",
        "goal does not hold after 1 steps: `(on b)`: is false",
    );
    check(
        LAMPS,
        &problem,
        "(switch-off a)",
        "step 1 `(switch-off a)`: precondition fails: `(on a)`: is false",
    );
}

#[test]
fn unchecked_constraints_are_refused() {
    let cases = [
        (
            "(within 5 (on a))",
            "cannot validate: `:constraints`: the temporal constraint `within` \
             is not supported by the sequential validator",
        ),
        (
            "(hold-after 2 (on a))",
            "cannot validate: `:constraints`: the temporal constraint `hold-after` \
             is not supported by the sequential validator",
        ),
        (
            "(preference p1 (always (on a)))",
            "cannot validate: `:constraints`: `preference` in `:constraints` \
             is not supported by the sequential validator",
        ),
        (
            "(on a)",
            "cannot validate: `:constraints`: `(on a)` in `:constraints` (not a modal operator \
             such as `always`) is not supported by the sequential validator",
        ),
        (
            "(always (sometime (on a)))",
            "cannot validate: `:constraints`: `sometime` is not supported by the sequential validator",
        ),
    ];
    for (constraint, expected) in cases {
        // A violated constraint before it does not turn the refusal into a
        // verdict.
        let constraints = format!("(sometime (on b)) {constraint}");
        let res = report(LAMPS, &lamps(&constraints), "(switch-on a)");
        assert_eq!(res.to_string(), expected, "{constraint}");
        assert!(!res.is_valid());
    }
}

#[test]
fn many_failing_instances_are_summarised() {
    let problem = lamps("(forall (?l - lamp) (sometime (on ?l)))")
        .replace("(:objects a b - lamp)", "(:objects a b c d e f g - lamp)");
    let res = report(LAMPS, &problem, "(switch-on a)");
    let failures = res.constraint_failures();
    assert_eq!(failures.len(), 6, "{res}");
    assert_eq!(failures[0].constraint, "(sometime (on b))");
    assert_eq!(
        failures[5].to_string(),
        "constraint `(forall (?l - lamp) (sometime (on ?l)))`: 1 more instances fail"
    );
    // Goals list their failing instances the same way.
    let goal = problem.replace("(:goal (and))", "(:goal (forall (?l - lamp) (on ?l)))");
    check(
        LAMPS,
        &goal,
        "(switch-on a)",
        "goal does not hold after 1 steps: `(on b)`: is false; `(on c)`: is false; \
         `(on d)`: is false; `(on e)`: is false; `(on f)`: is false; \
         `(forall (?l - lamp) (on ?l))`: 1 more instances fail",
    );
}

mod temporal;
