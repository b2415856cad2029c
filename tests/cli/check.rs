use crate::run;

#[test]
fn kitchen_domain_and_problem_check_clean() {
    let res = run(&[
        "check",
        "corpus/nao-kitchen/domain.pddl",
        "corpus/nao-kitchen/p01.pddl",
    ]);
    assert_eq!(res.code, 0, "{}", res.stderr);
    insta::assert_snapshot!(res.stderr, @"2 file(s) checked: ok, 0 warning(s)");
}

#[test]
fn errors_exit_one_with_file_line_column_and_caret() {
    let res = run(&["check", "tests/cli/data/bad-domain.pddl"]);
    assert_eq!(res.code, 1);
    insta::assert_snapshot!(res.stderr);
}

#[test]
fn missing_file_is_a_clear_error() {
    let res = run(&["check", "no/such/domain.pddl"]);
    assert_eq!(res.code, 1);
    assert!(
        res.stderr.starts_with("error: no/such/domain.pddl: "),
        "{}",
        res.stderr
    );
}

#[test]
fn usage_errors_exit_two() {
    let res = run(&["check"]);
    assert_eq!(res.code, 2);
    let res = run(&["frobnicate"]);
    assert_eq!(res.code, 2);
}
