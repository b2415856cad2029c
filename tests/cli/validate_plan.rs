//! `validate` reads plans as written: steps run by time stamp, and times
//! or durations no step can have are refused with their line and column;
//! comparisons are exact unless `--tolerance` asks for VAL's slack, and the
//! verdict says which rule judged.
use crate::{run, scratch};

const DOMAIN: &str = "corpus/nao-kitchen/domain.pddl";
const PROBLEM: &str = "corpus/nao-kitchen/p02.pddl";
const GOTO: &str = "(goto nao wp0 wp4)";
const GRIP: &str = "(grip nao redcup wp4 wp1 grp)";

/// `validate` of the kitchen task on `plan`; stdout and stderr with the
/// scratch folder replaced by `DIR`.
fn validate(name: &str, plan: &str) -> (i32, String) {
    let dir = scratch(name);
    let plan_file = dir.join("plan.txt");
    std::fs::write(&plan_file, plan).unwrap();
    let res = run(&["validate", DOMAIN, PROBLEM, plan_file.to_str().unwrap()]);
    let dir_text = dir.to_str().unwrap();
    let out = format!("{}{}", res.stdout, res.stderr).replace(dir_text, "DIR");
    (res.code, out)
}

#[test]
fn steps_written_out_of_time_order_run_by_time() {
    let plan = format!("0.001: {GRIP}  [0.001]\n0.000: {GOTO}  [0.001]\n");
    let (code, out) = validate("validate-order", &plan);
    assert_eq!(
        (code, out.as_str()),
        (0, "valid, cost 2 (exact comparisons)\n")
    );
}

#[test]
fn steps_with_equal_times_run_as_written() {
    let in_order = format!("0.000: {GOTO}  [0.001]\n0.000: {GRIP}  [0.001]\n");
    assert_eq!(validate("validate-equal", &in_order).0, 0);
    let reversed = format!("0.000: {GRIP}  [0.001]\n0.000: {GOTO}  [0.001]\n");
    let (code, out) = validate("validate-equal-reversed", &reversed);
    assert_eq!(code, 1, "{out}");
    assert!(out.starts_with(&format!("step 1 `{GRIP}`: ")), "{out}");
}

#[test]
fn plans_without_time_stamps_run_as_written() {
    let (code, out) = validate("validate-ipc", &format!("{GOTO}\n{GRIP}\n"));
    assert_eq!(
        (code, out.as_str()),
        (0, "valid, cost 2 (exact comparisons)\n")
    );
}

#[test]
fn negative_nan_and_infinite_times_and_durations_are_refused() {
    let cases = [
        (
            format!("0.000: {GOTO}  [0.001]\n-1.000: {GRIP}  [0.001]\n"),
            "2:1: invalid time `-1.000`, expected a finite number >= 0",
        ),
        (
            format!("NaN: {GOTO}  [0.001]\n"),
            "1:1: invalid time `NaN`, expected a finite number >= 0",
        ),
        (
            format!("0.000: {GOTO}  [0.001]\n1e400: {GRIP}  [0.001]\n"),
            "2:1: invalid time `1e400`, expected a finite number >= 0",
        ),
        (
            format!("0.000: {GOTO}  [-0.001]\n"),
            "1:28: invalid duration `-0.001`, expected a finite number >= 0",
        ),
        (
            format!("0.000: {GOTO}  [1e400]\n"),
            "1:28: invalid duration `1e400`, expected a finite number >= 0",
        ),
    ];
    for (plan, expected) in cases {
        let (code, out) = validate("validate-bad-time", &plan);
        assert_eq!(code, 1, "{plan}: {out}");
        assert_eq!(
            out,
            format!(
                "error: DIR{}plan.txt:{expected}\n",
                std::path::MAIN_SEPARATOR
            ),
            "{plan}"
        );
    }
}

const STRICT_DOMAIN: &str = "(define (domain strict)
  (:requirements :numeric-fluents)
  (:predicates (done))
  (:functions (x))
  (:action step :parameters () :precondition (< (x) 3) :effect (done)))
";
const STRICT_PROBLEM: &str = "(define (problem at-the-bound) (:domain strict)
  (:init (= (x) 3))
  (:goal (done)))
";

/// `validate` of the one-step plan `(step)`, whose precondition is
/// `(< (x) 3)` at `x = 3`, with `flags` after the files.
fn validate_strict(name: &str, flags: &[&str]) -> crate::Run {
    let dir = scratch(name);
    let domain = dir.join("domain.pddl");
    let problem = dir.join("problem.pddl");
    let plan = dir.join("plan.txt");
    std::fs::write(&domain, STRICT_DOMAIN).unwrap();
    std::fs::write(&problem, STRICT_PROBLEM).unwrap();
    std::fs::write(&plan, "(step)\n").unwrap();
    let mut args = vec![
        "validate",
        domain.to_str().unwrap(),
        problem.to_str().unwrap(),
        plan.to_str().unwrap(),
    ];
    args.extend(flags);
    run(&args)
}

#[test]
fn a_strict_bound_is_strict_unless_vals_tolerance_is_asked_for() {
    let exact = validate_strict("validate-strict-exact", &[]);
    assert_eq!(exact.code, 1, "{}{}", exact.stdout, exact.stderr);
    assert!(
        exact
            .stdout
            .starts_with("step 1 `(step)`: precondition fails"),
        "{}",
        exact.stdout
    );
    assert!(
        exact.stdout.ends_with(" (exact comparisons)\n"),
        "{}",
        exact.stdout
    );
    let zero = validate_strict("validate-strict-zero", &["--tolerance", "0"]);
    assert_eq!(
        (zero.code, zero.stdout.as_str()),
        (exact.code, exact.stdout.as_str())
    );

    let val = validate_strict("validate-strict-val", &["--tolerance", "1e-4"]);
    assert_eq!(
        (val.code, val.stdout.as_str()),
        (0, "valid, cost 1 (VAL's tolerance 0.0001)\n"),
        "{}",
        val.stderr
    );
}

#[test]
fn bad_tolerances_are_usage_errors_naming_the_flag() {
    for value in ["-1e-4", "NaN", "inf", "1e400", "abc", ""] {
        let res = validate_strict("validate-strict-bad", &["--tolerance", value]);
        assert_eq!(res.code, 2, "{value}: {}{}", res.stdout, res.stderr);
        assert!(res.stdout.is_empty(), "{value}: {}", res.stdout);
        assert!(
            res.stderr.contains("--tolerance"),
            "{value}: {}",
            res.stderr
        );
    }
}

#[test]
fn a_temporal_plan_is_judged_at_the_epsilon_asked_for() {
    // LPG-td's own plan for ROSPlan's turtlebot task separates interfering
    // happenings by 0.0003 s: a mutex under VAL's default 0.001, valid at
    // 0.0001.
    let dir = "crates/planner/tests/data/rosplan-turtlebot";
    let domain = format!("{dir}/domain.pddl");
    let problem = format!("{dir}/initial_state_problem.pddl");
    let plan = "tests/cli/data/lpg-turtlebot.plan";
    let strict = run(&["validate", &domain, &problem, plan]);
    assert_eq!(strict.code, 1, "{}", strict.stdout);
    assert!(
        strict
            .stdout
            .contains("`(localised kenny)` is read by one and added by the other"),
        "{}",
        strict.stdout
    );
    let loose = run(&["validate", &domain, &problem, plan, "--epsilon", "0.0001"]);
    assert_eq!(loose.code, 0, "{}{}", loose.stdout, loose.stderr);
    assert!(
        loose.stdout.starts_with("valid, cost 10"),
        "{}",
        loose.stdout
    );
    let bad = run(&["validate", &domain, &problem, plan, "--epsilon=-1"]);
    assert_eq!(bad.code, 2, "{}", bad.stderr);
}
