//! Unit tests of the checker: the `check-*` invalid cases, the semantics
//! of types, scopes and requirements, and the benchmark corpus.

use std::path::{Path, PathBuf};

use super::{check_all, check_domain, check_problem};
use crate::ast::{Domain, Problem};
use crate::diagnostic::{Code, Diagnostic, Severity};
use crate::{parse_domain, parse_problem, FileId};

const DOMAIN_FILE: FileId = FileId(0);
const PROBLEM_FILE: FileId = FileId(1);

fn domain(text: &str) -> Domain {
    let parse = parse_domain(text, DOMAIN_FILE);
    assert!(
        !parse.has_errors(),
        "test input must parse: {:?}",
        parse.diagnostics
    );
    parse.tree
}

fn problem(text: &str) -> Problem {
    let parse = parse_problem(text, PROBLEM_FILE);
    assert!(
        !parse.has_errors(),
        "test input must parse: {:?}",
        parse.diagnostics
    );
    parse.tree
}

/// One line per diagnostic: severity, code and the text under the primary
/// span, e.g. "error unknown-predicate `atrobot`", so that a test asserts
/// both what was reported and where.
fn summarize(diagnostics: &[Diagnostic], domain_text: &str, problem_text: &str) -> Vec<String> {
    diagnostics
        .iter()
        .map(|diagnostic| {
            let severity = match diagnostic.severity {
                Severity::Error => "error",
                Severity::Warning => "warning",
            };
            format!(
                "{severity} {} `{}`",
                diagnostic.code,
                span_text(diagnostic.primary.span, domain_text, problem_text)
            )
        })
        .collect()
}

fn span_text<'t>(span: crate::Span, domain_text: &'t str, problem_text: &'t str) -> &'t str {
    let text = if span.file == DOMAIN_FILE {
        domain_text
    } else {
        problem_text
    };
    &text[span.range()]
}

fn check_domain_text(text: &str) -> Vec<String> {
    summarize(&check_domain(&domain(text)), text, "")
}

fn check_problem_text(domain_text: &str, problem_text: &str) -> Vec<String> {
    let res = check_problem(&domain(domain_text), &problem(problem_text));
    summarize(&res, domain_text, problem_text)
}

fn invalid_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/invalid")
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|err| panic!("{}: {err}", path.display()))
}

/// The diagnostics of `check-<name>.pddl`.
fn domain_case(name: &str) -> Vec<String> {
    check_domain_text(&read(&invalid_dir().join(format!("check-{name}.pddl"))))
}

/// The diagnostics of the pair `check-<name>.{domain,problem}.pddl`: the
/// domain must be clean, everything comes from the problem.
fn problem_case(name: &str) -> Vec<String> {
    let domain_text = read(&invalid_dir().join(format!("check-{name}.domain.pddl")));
    let problem_text = read(&invalid_dir().join(format!("check-{name}.problem.pddl")));
    assert_eq!(check_domain_text(&domain_text), Vec::<String>::new());
    check_problem_text(&domain_text, &problem_text)
}

#[test]
fn invalid_domain_cases() {
    let cases: &[(&str, &[&str])] = &[
        ("unknown-predicate", &["error unknown-predicate `atrobot`"]),
        ("unknown-function", &["error unknown-function `battery`"]),
        ("unknown-type", &["error unknown-type `trck`"]),
        ("unknown-constant", &["error unknown-constant `depot`"]),
        ("wrong-arity", &["error wrong-arity `(at ?to)`"]),
        (
            "wrong-argument-type",
            &[
                "error wrong-argument-type `?to`",
                "error wrong-argument-type `?r`",
            ],
        ),
        (
            "undeclared-parameter",
            &["error undeclared-parameter `?too`"],
        ),
        ("undeclared-fluent", &["error undeclared-fluent `energy`"]),
        ("duplicate-type", &["warning duplicate-type `room`"]),
        ("type-cycle", &["error type-cycle `truck`"]),
        ("duplicate-constant", &["error duplicate-constant `home`"]),
        ("duplicate-predicate", &["error duplicate-predicate `AT`"]),
        ("duplicate-function", &["error duplicate-function `charge`"]),
        ("duplicate-action", &["error duplicate-action `move`"]),
        ("duplicate-parameter", &["error duplicate-parameter `?x`"]),
        (
            "missing-requirement",
            &["warning missing-requirement `(or (sunny) (rainy))`"],
        ),
        (
            "no-requirements",
            &["warning no-requirements `no-requirements`"],
        ),
        (
            "unknown-requirement",
            &["error unknown-requirement `:numeric-fluent`"],
        ),
    ];
    for (name, expected) in cases {
        assert_eq!(domain_case(name), *expected, "case check-{name}.pddl");
    }
}

#[test]
fn invalid_problem_cases() {
    let cases: &[(&str, &[&str])] = &[
        ("unknown-object", &["error unknown-object `kitchn`"]),
        ("duplicate-object", &["error duplicate-object `r1`"]),
        (
            "domain-name-mismatch",
            &["error domain-name-mismatch `room`"],
        ),
        (
            "undeclared-init-function",
            &["warning undeclared-init-function `distance`"],
        ),
        (
            "object-redeclares-constant",
            &["warning object-redeclares-constant `hall`"],
        ),
        (
            "wrong-argument-type-init",
            &[
                "error wrong-argument-type `kitchen`",
                "error wrong-argument-type `r1`",
            ],
        ),
        (
            "unknown-predicate-init",
            &["error unknown-predicate `open`"],
        ),
    ];
    for (name, expected) in cases {
        assert_eq!(problem_case(name), *expected, "case check-{name}.*.pddl");
    }
}

/// Every `check-*` file in the folder is covered by one of the tables
/// above, so a new case cannot be added without its expectations.
#[test]
fn every_invalid_check_file_is_tested() {
    let mut names: Vec<String> = std::fs::read_dir(invalid_dir())
        .map(|entries| {
            entries
                .filter_map(Result::ok)
                .map(|entry| entry.file_name().to_string_lossy().into_owned())
                .filter(|name| name.starts_with("check-"))
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    // 18 domain cases plus 7 problem pairs.
    assert_eq!(names.len(), 18 + 2 * 7, "{names:?}");
}

#[test]
fn secondary_labels_point_at_declarations() {
    let text = read(&invalid_dir().join("check-wrong-arity.pddl"));
    let diagnostics = check_domain(&domain(&text));
    let secondary = &diagnostics[0].secondary[0];
    assert_eq!(&text[secondary.span.range()], "(at ?r - robot ?x - room)");
    assert_eq!(
        diagnostics[0].help.as_deref(),
        Some("use it as declared: (at ?r - robot ?x - room)")
    );

    let text = read(&invalid_dir().join("check-duplicate-predicate.pddl"));
    let diagnostics = check_domain(&domain(&text));
    assert_eq!(&text[diagnostics[0].secondary[0].span.range()], "at");

    let text = read(&invalid_dir().join("check-wrong-argument-type.pddl"));
    let diagnostics = check_domain(&domain(&text));
    assert_eq!(
        diagnostics[0].message,
        "argument `?to` of predicate `at` has type `room`, expected `robot`"
    );
    assert_eq!(&text[diagnostics[0].secondary[0].span.range()], "?r");
}

#[test]
fn similar_names_are_suggested() {
    let diagnostics = check_domain(&domain(&read(
        &invalid_dir().join("check-unknown-predicate.pddl"),
    )));
    assert_eq!(diagnostics[0].notes, vec!["did you mean `at-robot`?"]);
    let diagnostics = check_domain(&domain(&read(
        &invalid_dir().join("check-unknown-type.pddl"),
    )));
    assert_eq!(diagnostics[0].notes, vec!["did you mean `truck`?"]);
}

#[test]
fn undeclared_init_function_is_reported_once_with_a_count() {
    let domain_text = read(&invalid_dir().join("check-undeclared-init-function.domain.pddl"));
    let problem_text = read(&invalid_dir().join("check-undeclared-init-function.problem.pddl"));
    let diagnostics = check_problem(&domain(&domain_text), &problem(&problem_text));
    assert_eq!(diagnostics.len(), 1);
    assert_eq!(
        diagnostics[0].help.as_deref(),
        Some("declare it in the domain: (:functions ... (distance ?a1 - object ?a2 - object))")
    );
    assert_eq!(
        diagnostics[0].notes,
        vec!["`distance` is assigned 2 times in `:init`; only the first is shown"]
    );
}

const TYPED: &str = "
(define (domain typed)
(:requirements :typing :adl)
(:types place vehicle - store truck - vehicle Depot - place resource)
(:constants hq - depot)
(:predicates (at ?v - vehicle ?p - place) (holds ?s - store ?r - resource)
             (any ?x) (either-arg ?x - (either truck resource)))
(:action drive
 :parameters (?t - TRUCK ?from ?to - PLACE ?d - depot ?r - resource)
 :precondition (and (AT ?t ?from) (at ?t hq) (Holds ?t ?r) (holds ?d ?r)
                    (any ?t) (any ?r) (either-arg ?t) (either-arg ?r))
 :effect (and (at ?t ?to) (not (at ?t ?from)))))
";

#[test]
fn types_follow_the_hierarchy_in_any_case() {
    // `Depot` declared, `depot` used; `store` only appears as a supertype;
    // `truck < vehicle < store`; untyped slots take anything.
    assert_eq!(check_domain_text(TYPED), Vec::<String>::new());
}

#[test]
fn supertypes_and_either_values_do_not_fit_narrower_slots() {
    let text = "
(define (domain narrow)
(:requirements :typing)
(:types truck - vehicle place)
(:predicates (drives ?t - truck) (at ?x - (either truck place)))
(:action a
 :parameters (?v - vehicle ?o ?e - (either truck place))
 :precondition (and (drives ?v) (drives ?o) (drives ?e) (at ?e) (at ?o))
 :effect (at ?v)))
";
    assert_eq!(
        check_domain_text(text),
        vec![
            "error wrong-argument-type `?v`",
            "error wrong-argument-type `?o`",
            "error wrong-argument-type `?e`",
            "error wrong-argument-type `?v`",
        ]
    );
}

#[test]
fn quantified_variables_are_scoped() {
    let text = "
(define (domain scopes)
(:requirements :typing :adl)
(:types ball room)
(:predicates (in ?b - ball ?r - room) (clean ?r - room))
(:action sweep
 :parameters (?r - room)
 :precondition (and (forall (?b - ball) (not (in ?b ?r))) (exists (?o - room) (clean ?o)))
 :effect (and (clean ?r) (forall (?b - ball) (when (in ?b ?r) (not (in ?b ?r))))
              (clean ?o))))
";
    assert_eq!(
        check_domain_text(text),
        vec!["error undeclared-parameter `?o`"]
    );
}

#[test]
fn adl_covers_its_features_and_inequality_needs_only_equality() {
    let text = "
(define (domain adl)
(:requirements :adl)
(:predicates (p ?x) (q ?x))
(:action a
 :parameters (?x ?y)
 :precondition (and (or (p ?x) (imply (q ?x) (p ?y))) (not (q ?y)) (not (= ?x ?y))
                    (exists (?z) (p ?z)) (forall (?z) (q ?z)))
 :effect (when (p ?x) (q ?x))))
";
    assert_eq!(check_domain_text(text), Vec::<String>::new());
    let text = "
(define (domain eq)
(:requirements :strips :equality)
(:predicates (p ?x))
(:action a :parameters (?x ?y) :precondition (and (p ?x) (not (= ?x ?y))) :effect (p ?y)))
";
    assert_eq!(check_domain_text(text), Vec::<String>::new());
}

#[test]
fn each_missing_requirement_is_reported_once() {
    let text = "
(define (domain twice)
(:requirements :strips)
(:predicates (p) (q))
(:action a :parameters () :precondition (or (p) (q)) :effect (not (p)))
(:action b :parameters () :precondition (and (not (q)) (or (q) (p))) :effect (p)))
";
    assert_eq!(
        check_domain_text(text),
        vec![
            "warning missing-requirement `(not (q))`",
            "warning missing-requirement `(or (p) (q))`",
        ]
    );
}

#[test]
fn plain_strips_needs_no_requirements_section() {
    let text = "
(define (domain plain)
(:predicates (p) (q))
(:action a :parameters () :precondition (p) :effect (and (q) (not (p)))))
";
    assert_eq!(check_domain_text(text), Vec::<String>::new());
}

#[test]
fn no_requirements_help_lists_the_needed_flags() {
    let diagnostics = check_domain(&domain(&read(
        &invalid_dir().join("check-no-requirements.pddl"),
    )));
    assert_eq!(
        diagnostics[0].help.as_deref(),
        Some("add (:requirements :typing :numeric-fluents)")
    );
}

#[test]
fn action_costs_covers_total_cost_only() {
    let text = "
(define (domain costs)
(:requirements :strips :action-costs)
(:predicates (p))
(:functions (total-cost) (fuel))
(:action a :parameters () :precondition (p) :effect (and (not (p)) (increase (total-cost) 1))))
";
    assert_eq!(
        check_domain_text(text),
        vec!["warning missing-requirement `(fuel)`"]
    );
}

#[test]
fn numeric_fluents_and_durative_actions_need_their_flags() {
    let text = "
(define (domain timed)
(:requirements :typing :fluents :durative-actions)
(:types jug)
(:predicates (full ?j - jug))
(:functions (amount ?j - jug) (capacity ?j - jug))
(:durative-action pour
 :parameters (?a ?b - jug)
 :duration (= ?duration (amount ?a))
 :condition (and (at start (full ?a)) (over all (<= (amount ?b) (capacity ?b))))
 :effect (and (at end (not (full ?a))) (at end (increase (amount ?b) (amount ?a))))))
";
    assert_eq!(check_domain_text(text), Vec::<String>::new());
    let without_durative = domain(&text.replace(" :durative-actions", ""));
    let diagnostics = check_domain(&without_durative);
    let codes: Vec<Code> = diagnostics.iter().map(|it| it.code).collect();
    assert_eq!(codes, vec![Code::MissingRequirement]);
    assert!(diagnostics[0].message.contains("`:durative-actions`"));
}

const ROOMS: &str = "
(define (domain Rooms)
(:requirements :typing :numeric-fluents :negative-preconditions)
(:types robot room)
(:constants hall - room)
(:predicates (at ?r - robot ?x - room))
(:functions (battery ?r - robot))
(:action move
 :parameters (?r - robot ?from ?to - room)
 :precondition (and (at ?r ?from) (>= (battery ?r) 1))
 :effect (and (at ?r ?to) (not (at ?r ?from)) (decrease (battery ?r) 1))))
";

#[test]
fn problems_see_objects_and_constants_in_any_case() {
    let problem_text = "
(define (problem p) (:domain rooms)
(:objects R1 - Robot kitchen - ROOM)
(:init (at r1 HALL) (= (battery r1) 5))
(:goal (and (at R1 kitchen) (not (at r1 hall)) (forall (?r - robot) (at ?r kitchen))))
(:metric minimize (battery r1)))
";
    assert_eq!(
        check_problem_text(ROOMS, problem_text),
        vec!["warning missing-requirement `(forall (?r - robot) (at ?r kitchen))`"]
    );
}

#[test]
fn problem_arity_and_ground_variables_are_reported() {
    let problem_text = "
(define (problem p) (:domain rooms)
(:objects r1 - robot kitchen - room)
(:init (at r1) (at ?x hall) (= (battery r1 kitchen) 5))
(:goal (at r1 ?y)))
";
    assert_eq!(
        check_problem_text(ROOMS, problem_text),
        vec![
            "error wrong-arity `(at r1)`",
            "error undeclared-parameter `?x`",
            "error wrong-arity `(battery r1 kitchen)`",
            "error undeclared-parameter `?y`",
        ]
    );
}

#[test]
fn unknown_object_types_are_reported() {
    let problem_text = "
(define (problem p) (:domain rooms)
(:objects r1 r2 - robt kitchen - room)
(:init (at r1 kitchen))
(:goal (at r1 kitchen)))
";
    assert_eq!(
        check_problem_text(ROOMS, problem_text),
        vec![
            "error unknown-type `robt`",
            "warning update-of-unset-fluent `(battery ?r)`"
        ]
    );
}

#[test]
fn check_all_is_the_domain_then_each_problem() {
    let domain_tree = domain(ROOMS);
    let first = problem(
        "(define (problem a) (:domain rooms) (:objects r - robot) (:init (at r nowhere)) (:goal (at r hall)))",
    );
    let second = problem(
        "(define (problem b) (:domain other) (:objects r - robot) (:init) (:goal (at r hall)))",
    );
    let mut expected = check_domain(&domain_tree);
    expected.extend(check_problem(&domain_tree, &first));
    expected.extend(check_problem(&domain_tree, &second));
    let res = check_all(&domain_tree, &[&first, &second]);
    assert_eq!(res, expected);
    let codes: Vec<Code> = res.iter().map(|it| it.code).collect();
    // Neither problem sets `battery`, which `move` decreases.
    assert_eq!(
        codes,
        vec![
            Code::UnknownObject,
            Code::UpdateOfUnsetFluent,
            Code::DomainNameMismatch,
            Code::UpdateOfUnsetFluent
        ]
    );
}

#[test]
fn object_fluents_check_their_value_type() {
    let domain_text = "
(define (domain fo)
(:requirements :typing :object-fluents)
(:types car place)
(:predicates (parked ?c - car))
(:functions (location ?c - car) - place)
(:action park :parameters (?c - car ?p - place) :precondition (parked ?c)
 :effect (and (assign (location ?c) ?p) (assign (location ?c) ?c))))
";
    assert_eq!(
        check_domain_text(domain_text),
        vec!["error wrong-argument-type `?c`"]
    );
}

#[test]
fn derived_heads_must_be_declared_predicates() {
    let text = "
(define (domain derived)
(:requirements :strips :derived-predicates)
(:predicates (p ?x) (q ?x))
(:derived (q ?x) (p ?x))
(:derived (r ?x) (p ?x)))
";
    assert_eq!(check_domain_text(text), vec!["error unknown-predicate `r`"]);
}

/// The whole numeric benchmark corpus must check without a single error.
#[test]
fn benchmarks_check_without_errors() {
    // `PDDL_BENCHMARKS` overrides the location for checkouts that are not
    // next to `shared/` (git worktrees).
    let root = std::env::var_os("PDDL_BENCHMARKS").map_or_else(
        || Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/benchmarks/numeric"),
        PathBuf::from,
    );
    let Ok(entries) = std::fs::read_dir(&root) else {
        eprintln!("skipping: benchmark folder {} not found", root.display());
        return;
    };
    let mut dirs: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|entry| entry.path())
        .filter(|path| path.join("domain.pddl").is_file())
        .collect();
    dirs.sort();
    assert!(!dirs.is_empty(), "no domains under {}", root.display());
    let mut failures = Vec::new();
    let mut n_warnings = 0;
    let mut n_files = 0;
    let started = std::time::Instant::now();
    for dir in &dirs {
        let domain_text = read(&dir.join("domain.pddl"));
        let domain_tree = parse_domain(&domain_text, DOMAIN_FILE).tree;
        let mut problem_files: Vec<PathBuf> = std::fs::read_dir(dir)
            .map(|entries| {
                entries
                    .filter_map(Result::ok)
                    .map(|entry| entry.path())
                    .filter(|path| {
                        path.file_name()
                            .is_some_and(|name| name.to_string_lossy() != "domain.pddl")
                            && path.extension().is_some_and(|ext| ext == "pddl")
                    })
                    .collect()
            })
            .unwrap_or_default();
        problem_files.sort();
        let problem_texts: Vec<String> = problem_files.iter().map(|path| read(path)).collect();
        let problems: Vec<Problem> = problem_texts
            .iter()
            .map(|text| parse_problem(text, PROBLEM_FILE).tree)
            .collect();
        n_files += 1 + problems.len();
        let domain_diagnostics = check_domain(&domain_tree);
        for diagnostic in &domain_diagnostics {
            if diagnostic.is_error() {
                failures.push(format!(
                    "{}/domain.pddl: {} {} at {}",
                    dir.display(),
                    diagnostic.code,
                    diagnostic.message,
                    &domain_text[diagnostic.primary.span.range()]
                ));
            }
        }
        n_warnings += domain_diagnostics.len();
        for ((path, text), problem_tree) in problem_files.iter().zip(&problem_texts).zip(&problems)
        {
            for diagnostic in check_problem(&domain_tree, problem_tree) {
                if diagnostic.is_error() {
                    let snippet = span_text(diagnostic.primary.span, &domain_text, text);
                    failures.push(format!(
                        "{}: {} {} at `{snippet}`",
                        path.display(),
                        diagnostic.code,
                        diagnostic.message
                    ));
                } else {
                    n_warnings += 1;
                }
            }
        }
    }
    eprintln!(
        "checked {n_files} benchmark files in {:?} ({n_warnings} warnings)",
        started.elapsed()
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn processes_derived_predicates_and_constraints_need_their_flags() {
    let text = "
(define (domain hybrid)
(:requirements :typing :numeric-fluents)
(:types tank)
(:predicates (filling ?t - tank) (full ?t - tank))
(:functions (level ?t - tank))
(:process fill
 :parameters (?t - tank)
 :precondition (filling ?t)
 :effect (increase (level ?t) (* #t 2)))
(:event overflow
 :parameters (?t - tank)
 :precondition (>= (level ?t) 10)
 :effect (and (full ?t) (not (filling ?t))))
(:derived (full ?t - tank) (>= (level ?t) 10))
(:constraints (always (preference safe (not (full ?x))))))
";
    let diagnostics = check_domain(&domain(text));
    let messages: Vec<(Code, &str)> = diagnostics
        .iter()
        .map(|it| (it.code, it.primary.text.as_str()))
        .collect();
    assert_eq!(
        messages,
        vec![
            (Code::UndeclaredParameter, "not declared"),
            (Code::MissingRequirement, "needs `:negative-preconditions`"),
            (Code::MissingRequirement, "needs `:continuous-effects`"),
            (Code::MissingRequirement, "needs `:derived-predicates`"),
            (Code::MissingRequirement, "needs `:preferences`"),
            (Code::MissingRequirement, "needs `:constraints`"),
            (Code::MissingRequirement, "needs `:time`"),
        ]
    );
}

#[test]
fn problem_features_count_against_domain_and_problem_flags() {
    let problem_text = "
(define (problem p) (:domain rooms)
(:objects r1 - robot kitchen - room)
(:init (at r1 hall) (= (battery r1) 5) (at 10 (at r1 kitchen)))
(:goal (or (at r1 kitchen) (at r1 hall))))
";
    assert_eq!(
        check_problem_text(ROOMS, problem_text),
        vec![
            "warning missing-requirement `(or (at r1 kitchen) (at r1 hall))`",
            "warning missing-requirement `(at 10 (at r1 kitchen))`",
        ]
    );
    let with_flags = problem_text.replace(
        "(:objects",
        "(:requirements :disjunctive-preconditions :timed-initial-literals) (:objects",
    );
    assert_eq!(check_problem_text(ROOMS, &with_flags), Vec::<String>::new());
}

#[test]
fn identical_duplicate_types_and_dash_underscore_domain_names_only_warn() {
    // A type listed twice with the same (here implicit) supertype changes
    // nothing and only warns.
    let text = "
(define (domain twice)
(:requirements :typing)
(:types rover waypoint rover)
(:predicates (at ?r - rover ?w - waypoint)))
";
    assert_eq!(
        check_domain_text(text),
        vec!["warning duplicate-type `rover`"]
    );
    let domain_text = "(define (domain sailing_ln) (:requirements :strips) (:predicates (p)))";
    let problem_text = "(define (problem x) (:domain Sailing-LN) (:init (p)) (:goal (p)))";
    assert_eq!(
        check_problem_text(domain_text, problem_text),
        vec!["warning domain-name-mismatch `Sailing-LN`"]
    );
}

/// A domain whose actions read, assign and update functions, for the
/// value checks.
const METER: &str = "
(define (domain meter)
(:requirements :typing :numeric-fluents :action-costs)
(:types box)
(:predicates (done ?b - box))
(:functions (weight ?b - box) (counter) (limit) (price ?b - box) (total-cost))
(:action weigh :parameters (?b - box)
 :precondition (< (weight ?b) (limit))
 :effect (and (done ?b) (increase (counter) 1) (increase (total-cost) (price ?b)))))
";

#[test]
fn literals_beyond_a_float_are_errors_quoted_by_a_prefix() {
    let long = "9".repeat(400);
    let problem_text = format!(
        "(define (problem p) (:domain meter) (:objects a - box)
(:init (= (weight a) 1e400) (= (limit) {long}) (= (counter) 0) (= (price a) 1e-400))
(:goal (done a)))"
    );
    let res = check_problem(&domain(METER), &problem(&problem_text));
    let messages: Vec<&str> = res
        .iter()
        .filter(|it| it.code == Code::NumberOutOfRange)
        .map(|it| it.message.as_str())
        .collect();
    assert_eq!(
        messages,
        vec![
            "number `1e400` is beyond the largest 64-bit float (about 1.8e308), expected a finite number",
            "number `9999999999999999…` (400 characters) is beyond the largest 64-bit float (about 1.8e308), expected a finite number",
        ]
    );
    // 1e-400 rounds to 0: no comparison a modeller writes tells them apart.
    assert!(res.iter().all(|it| it.code == Code::NumberOutOfRange));
}

#[test]
fn an_init_value_that_divides_by_zero_is_an_error() {
    let problem_text = "(define (problem p) (:domain meter) (:objects a - box)
(:init (= (weight a) (/ 1 0)) (= (limit) (* 1e200 1e200)) (= (counter) (/ 4 2)) (= (price a) 1))
(:goal (done a)))";
    assert_eq!(
        check_problem_text(METER, problem_text),
        vec![
            "error undefined-init-value `(/ 1 0)`",
            "error undefined-init-value `(* 1e200 1e200)`",
        ]
    );
}

#[test]
fn a_function_read_but_never_set_and_one_updated_from_unset_are_warnings() {
    // `limit` is read by the precondition and set nowhere; `counter` is
    // increased and never set; `price` is set for no box either, but
    // `total-cost` is exempt (IPC-2008 fixes it at 0).
    let problem_text = "(define (problem p) (:domain meter) (:objects a - box)
(:init (= (weight a) 1))
(:goal (done a)))";
    assert_eq!(
        check_problem_text(METER, problem_text),
        vec![
            "warning never-defined-function `(limit)`",
            "warning update-of-unset-fluent `(counter)`",
            "warning never-defined-function `(price ?b)`",
        ]
    );
    // Setting each for some arguments is enough.
    let problem_text = "(define (problem p) (:domain meter) (:objects a b - box)
(:init (= (weight a) 1) (= (limit) 3) (= (counter) 0) (= (price b) 2))
(:goal (done a)))";
    assert_eq!(
        check_problem_text(METER, problem_text),
        Vec::<String>::new()
    );
}

#[test]
fn objects_named_by_keywords_are_warned_and_nan_is_not_a_number() {
    let problem_text = "(define (problem p) (:domain meter) (:objects number either - box)
(:init (= (weight number) nan) (= (limit) 3) (= (counter) 0) (= (price either) 2))
(:goal (done number)))";
    let res = check_problem(&domain(METER), &problem(problem_text));
    let codes: Vec<Code> = res.iter().map(|it| it.code).collect();
    assert!(
        codes.starts_with(&[Code::ReservedName, Code::ReservedName]),
        "{codes:?}"
    );
    let nan = res
        .iter()
        .find(|it| it.code == Code::UnknownObject)
        .expect("`nan` is no object");
    assert!(
        nan.notes
            .iter()
            .any(|it| it.contains("`nan` is not a PDDL number")),
        "{:?}",
        nan.notes
    );
}

#[test]
fn an_effect_that_changes_an_equality_is_an_error() {
    let domain_text = "
(define (domain eq)
(:predicates (p ?x))
(:action a :parameters (?x ?y) :precondition (p ?x) :effect (and (not (= ?x ?y)) (p ?y))))
";
    assert_eq!(
        check_domain_text(domain_text),
        vec!["error equality-in-effect `(= ?x ?y)`"]
    );
}

#[test]
fn names_outside_the_grammar_are_warned_where_declared() {
    let problem_text = "(define (problem open-5-9.01) (:domain meter) (:objects a.1 b - box)
(:init (= (weight a.1) 1) (= (limit) 3) (= (counter) 0) (= (price b) 2))
(:goal (done b)))";
    let res = check_problem(&domain(METER), &problem(problem_text));
    let warned: Vec<(&str, usize)> = res
        .iter()
        .filter(|it| it.code == Code::NameOutsideGrammar)
        .map(|it| {
            let span = it.primary.span;
            (
                &problem_text[span.start as usize..span.end as usize],
                span.start as usize,
            )
        })
        .collect();
    // Declared names only: `a.1` where `:init` reads it is not warned again.
    assert_eq!(warned, [("open-5-9.01", 17), ("a.1", 56)]);
}
