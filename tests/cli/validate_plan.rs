//! `validate` reads plans as written: steps run by time stamp, and times
//! or durations no step can have are refused with their line and column.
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
    assert_eq!((code, out.as_str()), (0, "valid, cost 2\n"));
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
    assert_eq!((code, out.as_str()), (0, "valid, cost 2\n"));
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
