//! Tests of plan formats and of the validator.

use crate::plan::{detect_format, Plan, PlanFormat, PlanStep};

use super::*;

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
fn comparisons_use_vals_tolerance() {
    use pddl_parse::ast::CompOp;
    assert!(
        compare(CompOp::Gt, 5.0, 5.0),
        "VAL accepts x > y when x == y"
    );
    assert!(compare(CompOp::Gt, 5.0 - 0.5 * EPSILON, 5.0));
    assert!(!compare(CompOp::Gt, 5.0 - 2.0 * EPSILON, 5.0));
    assert!(compare(CompOp::Le, 5.0 + 0.5 * EPSILON, 5.0));
    assert!(!compare(CompOp::Le, 5.0 + 2.0 * EPSILON, 5.0));
    assert!(compare(CompOp::Eq, 0.1 + 0.2, 0.3));
    assert!(!compare(CompOp::Eq, 1.0, 1.001));
    assert!(compare(CompOp::Lt, 1.0, 1.0));
    assert!(compare(CompOp::Ge, 1.0, 1.0));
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
