//! One input verdict (issue 24): every command that reads PDDL stops on
//! exactly the errors `check` reports, prints the same warnings, and
//! `plan` prints no plan our own `validate` would reject.

use std::path::{Path, PathBuf};

use crate::{root, run_in, scratch, Run};

/// Each `error[code]` with the place its ` --> ` line gives, in order.
fn errors(stderr: &str) -> Vec<String> {
    let lines: Vec<&str> = stderr.lines().collect();
    let mut res = Vec::new();
    for (idx, line) in lines.iter().enumerate() {
        if let Some(rest) = line.strip_prefix("error[") {
            let code = rest.split(']').next().unwrap_or_default();
            let place = lines
                .get(idx + 1)
                .and_then(|it| it.trim_start().strip_prefix("--> "))
                .unwrap_or("?");
            res.push(format!("{code} at {place}"));
        }
    }
    res
}

/// Each `warning[code]` printed, in order.
fn warnings(stderr: &str) -> Vec<String> {
    stderr
        .lines()
        .filter_map(|it| it.strip_prefix("warning["))
        .map(|it| it.split(']').next().unwrap_or_default().to_owned())
        .collect()
}

/// Writes `domain.pddl` and `problem.pddl` into a scratch folder.
fn task(name: &str, domain: &str, problem: &str) -> PathBuf {
    let dir = scratch(name);
    std::fs::write(dir.join("domain.pddl"), domain).unwrap();
    std::fs::write(dir.join("problem.pddl"), problem).unwrap();
    dir
}

/// An empty experience store in `dir`, for `refine`.
fn empty_store(dir: &Path) -> &'static str {
    std::fs::write(dir.join("empty.jsonl"), "").unwrap();
    let made = run_in(dir, &["experience", "import", "exp.db", "empty.jsonl"]);
    assert_eq!(made.code, 0, "{}", made.stderr);
    "exp.db"
}

/// Every command that reads the pair, with `check` first.
fn every_command(dir: &Path) -> Vec<(&'static str, Run)> {
    std::fs::write(dir.join("noop.plan"), "").unwrap();
    std::fs::create_dir_all(dir.join("out")).unwrap();
    let store = empty_store(dir);
    let pair = ["domain.pddl", "problem.pddl"];
    let with = |command: &[&str], tail: &[&str]| -> Vec<String> {
        command
            .iter()
            .chain(pair.iter())
            .chain(tail.iter())
            .map(|it| (*it).to_owned())
            .collect()
    };
    let commands: Vec<(&'static str, Vec<String>)> = vec![
        ("check", with(&["check"], &[])),
        ("plan", with(&["plan"], &["--timeout", "5"])),
        ("validate", with(&["validate"], &["noop.plan"])),
        ("attributes", with(&["attributes"], &[])),
        (
            "refine",
            with(&["refine"], &["--experience", store, "--out-dir", "out"]),
        ),
    ];
    commands
        .into_iter()
        .map(|(name, args)| {
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            (name, run_in(dir, &args))
        })
        .collect()
}

/// `check`'s errors stop every other command with exit 1 and the same
/// diagnostics; its warnings are printed by all of them.
fn assert_one_verdict(dir: &Path) {
    let runs = every_command(dir);
    let (_, check) = &runs[0];
    for (name, other) in &runs[1..] {
        if check.code == 1 {
            assert_eq!(other.code, 1, "{name}: {}{}", other.stdout, other.stderr);
            assert_eq!(
                errors(&other.stderr),
                errors(&check.stderr),
                "{name} reports other errors than check"
            );
        } else {
            assert!(
                errors(&other.stderr).is_empty(),
                "{name} reports errors check does not: {}",
                other.stderr
            );
        }
        assert_eq!(
            warnings(&other.stderr),
            warnings(&check.stderr),
            "{name} prints other warnings than check"
        );
    }
}

const DOMAIN: &str = "(define (domain lamps)
(:requirements :typing :numeric-fluents)
(:types lamp)
(:predicates (on ?l - lamp) (working ?l - lamp))
(:functions (power) (draw ?l - lamp))
(:action switch-on :parameters (?l - lamp)
 :precondition (and (working ?l) (>= (power) (draw ?l)))
 :effect (and (on ?l) (decrease (power) (draw ?l)))))
";

fn problem(init: &str, goal: &str) -> String {
    format!(
        "(define (problem p) (:domain lamps) (:objects a b - lamp)
(:init {init})
(:goal {goal}))
"
    )
}

#[test]
fn a_typo_in_the_goal_is_an_input_error_never_proved_unsolvable() {
    let dir = task(
        "verdict-goal-typo",
        DOMAIN,
        &problem(
            "(working a) (= (power) 10) (= (draw a) 3) (= (draw b) 3)",
            "(and (onn a))",
        ),
    );
    let plan = run_in(&dir, &["plan", "domain.pddl", "problem.pddl"]);
    assert_eq!(plan.code, 1, "{}{}", plan.stdout, plan.stderr);
    assert!(
        !plan.stdout.contains("proved unsolvable"),
        "{}",
        plan.stdout
    );
    assert!(plan.stdout.contains("; reason: the input has errors"));
    assert_eq!(
        errors(&plan.stderr),
        vec!["unknown-predicate at problem.pddl:3:14"]
    );
    assert_one_verdict(&dir);
}

#[test]
fn duplicate_objects_and_unknown_init_predicates_stop_every_command() {
    for (name, problem_text) in [
        (
            "verdict-duplicate",
            "(define (problem p) (:domain lamps) (:objects a a - lamp)
(:init (working a) (= (power) 10) (= (draw a) 3))
(:goal (on a)))",
        ),
        (
            "verdict-init-typo",
            "(define (problem p) (:domain lamps) (:objects a - lamp)
(:init (workin a) (working a) (= (power) 10) (= (draw a) 3))
(:goal (on a)))",
        ),
        (
            "verdict-bad-type",
            "(define (problem p) (:domain lamps) (:objects a - lamp x - object)
(:init (working x) (working a) (= (power) 10) (= (draw a) 3))
(:goal (on a)))",
        ),
    ] {
        let dir = task(name, DOMAIN, problem_text);
        let check = run_in(&dir, &["check", "domain.pddl", "problem.pddl"]);
        assert_eq!(check.code, 1, "{name}: {}", check.stderr);
        assert_one_verdict(&dir);
    }
}

#[test]
fn numbers_no_float_holds_and_divisions_by_zero_in_init_are_checked_errors() {
    let long = "9".repeat(400);
    for (name, init, code) in [
        (
            "verdict-1e400",
            "(working a) (= (power) 1e400) (= (draw a) 3)".to_owned(),
            "number-out-of-range",
        ),
        (
            "verdict-400-digits",
            format!("(working a) (= (power) {long}) (= (draw a) 3)"),
            "number-out-of-range",
        ),
        (
            "verdict-div-zero",
            "(working a) (= (power) (/ 1 0)) (= (draw a) 3)".to_owned(),
            "undefined-init-value",
        ),
    ] {
        let dir = task(name, DOMAIN, &problem(&init, "(on a)"));
        let check = run_in(&dir, &["check", "domain.pddl", "problem.pddl"]);
        assert_eq!(check.code, 1, "{name}: {}", check.stderr);
        assert_eq!(errors(&check.stderr).len(), 1, "{}", check.stderr);
        assert!(
            errors(&check.stderr)[0].starts_with(code),
            "{}",
            check.stderr
        );
        // A long literal is quoted by its prefix, and its line is cut.
        assert!(!check.stderr.contains(&"9".repeat(200)), "{}", check.stderr);
        assert_one_verdict(&dir);
    }
}

#[test]
fn warnings_are_printed_alike_by_every_command() {
    // `power` is never set: `switch-on` decreases it (VAL's reading would
    // start it from 0) and its precondition reads it (undefined, so the
    // action never applies).
    let dir = task(
        "verdict-unset",
        DOMAIN,
        &problem("(working a) (= (draw a) 0) (= (draw b) 0)", "(on a)"),
    );
    let check = run_in(&dir, &["check", "domain.pddl", "problem.pddl"]);
    assert_eq!(check.code, 0, "{}", check.stderr);
    assert_eq!(warnings(&check.stderr), vec!["update-of-unset-fluent"]);
    assert_one_verdict(&dir);
}

const COUNTER: &str = "(define (domain counter)
(:requirements :numeric-fluents)
(:predicates (done))
(:functions (count))
(:action tick :parameters () :precondition () :effect (and (done) (increase (count) 1))))
";

#[test]
fn plan_and_validate_say_which_reading_judged_an_update_of_an_unset_fluent() {
    let dir = task(
        "verdict-lenient",
        COUNTER,
        "(define (problem p) (:domain counter) (:init) (:goal (done)))",
    );
    let check = run_in(&dir, &["check", "domain.pddl", "problem.pddl"]);
    assert_eq!(check.code, 0);
    assert_eq!(warnings(&check.stderr), vec!["update-of-unset-fluent"]);
    assert!(
        check.stderr.contains("function `count`"),
        "{}",
        check.stderr
    );
    let plan = run_in(
        &dir,
        &[
            "plan",
            "domain.pddl",
            "problem.pddl",
            "--plan-file",
            "p.plan",
        ],
    );
    assert_eq!(plan.code, 0, "{}", plan.stderr);
    assert!(
        plan.stderr.contains(
            "; note: the plan is valid as VAL reads it: an update of `(count)` started from 0"
        ),
        "{}",
        plan.stderr
    );
    assert!(plan
        .stderr
        .contains("PDDL 2.1 and unified-planning call such a plan invalid"));
    let lenient = run_in(&dir, &["validate", "domain.pddl", "problem.pddl", "p.plan"]);
    assert_eq!(lenient.code, 0);
    insta::assert_snapshot!("validate_lenient", lenient.stdout);
    let strict = run_in(
        &dir,
        &[
            "validate",
            "domain.pddl",
            "problem.pddl",
            "p.plan",
            "--strict",
        ],
    );
    assert_eq!(strict.code, 1, "{}", strict.stdout);
    insta::assert_snapshot!("validate_strict", strict.stdout);
}

#[test]
fn check_and_validate_write_json_with_file_line_column_and_code() {
    let dir = task(
        "verdict-json",
        DOMAIN,
        &problem("(working a) (= (power) 10) (= (draw a) 3)", "(onn a)"),
    );
    let check = run_in(
        &dir,
        &["check", "domain.pddl", "problem.pddl", "--format", "json"],
    );
    assert_eq!(check.code, 1);
    assert!(check.stdout.ends_with('\n'));
    assert!(check.stderr.is_empty(), "{}", check.stderr);
    let value: serde_json::Value = serde_json::from_str(&check.stdout).unwrap();
    assert_eq!(value["ok"], false);
    assert_eq!(value["errors"], 1);
    let first = &value["diagnostics"][0];
    assert_eq!(first["code"], "unknown-predicate");
    assert_eq!(first["file"], "problem.pddl");
    assert_eq!(
        (first["line"].clone(), first["column"].clone()),
        (3.into(), 9.into())
    );
    std::fs::write(dir.join("p.plan"), "(switch-on a)\n").unwrap();
    let validate = run_in(
        &dir,
        &[
            "validate",
            "domain.pddl",
            "problem.pddl",
            "p.plan",
            "--format",
            "json",
        ],
    );
    assert_eq!(validate.code, 1);
    let value: serde_json::Value = serde_json::from_str(&validate.stdout).unwrap();
    assert_eq!(value["valid"], false);
    assert_eq!(value["diagnostics"][0]["code"], "unknown-predicate");

    let fixed = problem("(working a) (= (power) 10) (= (draw a) 3)", "(on a)");
    std::fs::write(dir.join("problem.pddl"), fixed).unwrap();
    let validate = run_in(
        &dir,
        &[
            "validate",
            "domain.pddl",
            "problem.pddl",
            "p.plan",
            "--format",
            "json",
        ],
    );
    assert_eq!(validate.code, 0, "{}", validate.stdout);
    let value: serde_json::Value = serde_json::from_str(&validate.stdout).unwrap();
    assert_eq!(value["valid"], true);
    assert_eq!(value["cost"], 1.0);
    assert_eq!(value["judged_by"], "exact comparisons");
}

/// The repro folders of `../shared/input-defects`, or `None` with a notice.
fn input_defects() -> Option<PathBuf> {
    let dir = root().join("../shared/input-defects");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("notice: {} is absent; skipping", dir.display());
        None
    }
}

#[test]
fn the_shared_input_defects_get_one_verdict_and_no_rejected_plan() {
    let Some(defects) = input_defects() else {
        return;
    };
    for name in ["19", "40", "41", "42", "43", "44", "45", "63"] {
        let source = defects.join(name);
        let dir = scratch(&format!("verdict-defect-{name}"));
        for file in ["domain.pddl", "problem.pddl"] {
            std::fs::copy(source.join(file), dir.join(file)).unwrap();
        }
        assert_one_verdict(&dir);
        let plan = run_in(
            &dir,
            &[
                "plan",
                "domain.pddl",
                "problem.pddl",
                "--timeout",
                "10",
                "--plan-file",
                "found.plan",
            ],
        );
        assert!(
            [0, 1, 3, 4].contains(&plan.code),
            "{name}: {}{}",
            plan.stdout,
            plan.stderr
        );
        if plan.code == 0 {
            let validate = run_in(
                &dir,
                &["validate", "domain.pddl", "problem.pddl", "found.plan"],
            );
            assert_eq!(validate.code, 0, "{name}: {}", validate.stdout);
        }
    }
    // A durative task: every format carries start times and durations,
    // and `validate` reads each back.
    let source = defects.join("70");
    let dir = scratch("verdict-defect-70");
    for file in ["domain.pddl", "problem.pddl"] {
        std::fs::copy(source.join(file), dir.join(file)).unwrap();
    }
    for format in ["popf", "enhsp", "ipc", "json"] {
        let plan = run_in(
            &dir,
            &[
                "plan",
                "domain.pddl",
                "problem.pddl",
                "--format",
                format,
                "--plan-file",
                "found.plan",
            ],
        );
        assert_eq!(plan.code, 0, "{format}: {}", plan.stderr);
        let validate = run_in(
            &dir,
            &["validate", "domain.pddl", "problem.pddl", "found.plan"],
        );
        assert_eq!(validate.code, 0, "{format}: {}", validate.stdout);
        assert!(
            validate.stdout.starts_with("valid, cost 67.007"),
            "{format}: {}",
            validate.stdout
        );
    }
}
