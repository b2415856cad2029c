//! PDDL as it is written in the wild, through the binary: files every peer
//! reads are read (with a warning where they are sloppy), and the mistakes
//! that would silently drop part of a file stop the user with the place
//! and a suggestion.
use crate::{run, scratch};
use std::path::{Path, PathBuf};

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).expect("scratch file");
    path
}

/// `check` on scratch files, with the scratch folder replaced by `DIR` so
/// snapshots do not depend on the temporary directory.
fn check(dir: &Path, files: &[&Path]) -> (i32, String) {
    let mut args = vec!["check"];
    args.extend(files.iter().map(|it| it.to_str().unwrap()));
    let res = run(&args);
    (res.code, res.stderr.replace(dir.to_str().unwrap(), "DIR"))
}

const TPP_DOMAIN: &str = "(define (domain tpp)
(:requirements :strips :typing)
(:types depot market -place truck goods -locatable)
(:predicates (at ?t - truck ?p - place) (connected ?from ?to -place))
(:action drive
 :parameters (?t -truck ?from ?to -place)
 :precondition (and (at ?t ?from) (connected ?from ?to))
 :effect (and (not (at ?t ?from)) (at ?t ?to))))
";

const TPP_PROBLEM: &str = "(define (problem tpp-1) (:domain tpp)
(:objects d0 -depot m1 -market t0 -truck)
(:init (at t0 d0) (connected d0 m1))
(:goal (at t0 m1)))
";

#[test]
fn a_byte_order_mark_is_read_past() {
    let dir = scratch("wild-bom");
    let domain = write(
        &dir,
        "domain.pddl",
        format!("\u{feff}{TPP_DOMAIN}").as_bytes(),
    );
    let problem = write(&dir, "p.pddl", format!("\u{feff}{TPP_PROBLEM}").as_bytes());
    let (code, stderr) = check(&dir, &[&domain, &problem]);
    assert_eq!(code, 0, "{stderr}");
    assert!(!stderr.contains("expected-define"), "{stderr}");
}

#[test]
fn dash_without_space_warns_and_the_task_is_solved() {
    let dir = scratch("wild-dash");
    let domain = write(&dir, "domain.pddl", TPP_DOMAIN.as_bytes());
    let problem = write(&dir, "p.pddl", TPP_PROBLEM.as_bytes());
    let (code, stderr) = check(&dir, &[&domain, &problem]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(
        stderr.matches("warning[dashed-type-name]").count(),
        8,
        "{stderr}"
    );
    assert!(stderr.contains("`-place` has no space after `-`, read as `- place`"));
    assert!(stderr.contains("DIR/domain.pddl:3:22"), "{stderr}");
    // Read as `-place` the types did not match and the planner called the
    // task unsolvable.
    let res = run(&["plan", domain.to_str().unwrap(), problem.to_str().unwrap()]);
    assert_eq!(res.code, 0, "{}{}", res.stdout, res.stderr);
    assert!(res.stdout.contains("(drive t0 d0 m1)"), "{}", res.stdout);
}

#[test]
fn a_variable_glued_to_a_name_and_a_repeated_predicate_parameter_only_warn() {
    let dir = scratch("wild-glued");
    let domain = write(
        &dir,
        "domain.pddl",
        b"(define (domain zeno)
(:requirements :strips)
(:predicates (aircraft ?a) (in ?obj ?obj))
(:action board
 :parameters (?a ?p)
 :precondition (aircraft?a)
 :effect (in ?p ?a)))
",
    );
    let (code, stderr) = check(&dir, &[&domain]);
    assert_eq!(code, 0, "{stderr}");
    insta::assert_snapshot!(stderr);
}

#[test]
fn several_constraints_and_a_type_with_two_supertypes_are_read() {
    let dir = scratch("wild-constraints");
    let domain = write(
        &dir,
        "domain.pddl",
        b"(define (domain storage)
(:requirements :strips :typing :constraints)
(:types surface area - object area crate - surface)
(:predicates (on ?c - crate ?s - surface) (clear ?s - surface))
(:constraints (always (clear a0)) (sometime (clear a0)))
(:constants a0 - area))
",
    );
    let (code, stderr) = check(&dir, &[&domain]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stderr.contains("warning[duplicate-type]"), "{stderr}");
    assert!(
        stderr.contains("1 file(s) checked: ok, 1 warning(s)"),
        "{stderr}"
    );
}

#[test]
fn an_unknown_section_stops_the_user_with_a_suggestion() {
    let dir = scratch("wild-acton");
    let domain = write(
        &dir,
        "domain.pddl",
        b"(define (domain d)
(:requirements :strips)
(:predicates (p))
(:acton a :parameters () :effect (p)))
",
    );
    let problem = write(
        &dir,
        "p.pddl",
        b"(define (problem x) (:domain d) (:init) (:gaol (p)))",
    );
    let (code, stderr) = check(&dir, &[&domain, &problem]);
    assert_eq!(code, 1, "{stderr}");
    insta::assert_snapshot!(stderr);
    // Skipping it used to drop the action, and the planner called the task
    // unsolvable.
    let res = run(&["plan", domain.to_str().unwrap(), problem.to_str().unwrap()]);
    assert_eq!(res.code, 1, "{}{}", res.stdout, res.stderr);
    assert!(
        res.stderr.contains("error[unknown-section]"),
        "{}",
        res.stderr
    );
}

#[test]
fn unknown_keywords_and_requirement_flags_stop_the_user() {
    let dir = scratch("wild-keys");
    let domain = write(
        &dir,
        "domain.pddl",
        b"(define (domain d)
(:requirements :strips :numeric-fluent)
(:predicates (p))
(:action a :parameters () :precondtion (p) :effect (p)))
",
    );
    let (code, stderr) = check(&dir, &[&domain]);
    assert_eq!(code, 1, "{stderr}");
    insta::assert_snapshot!(stderr);
}

#[test]
fn a_file_that_is_not_utf8_gets_a_located_error() {
    let dir = scratch("wild-latin1");
    let mut bytes = b"; caf".to_vec();
    bytes.push(0xE9);
    bytes.extend_from_slice(b"\n(define (domain d) (:requirements :strips) (:predicates (p)))\n");
    let domain = write(&dir, "domain.pddl", &bytes);
    let (code, stderr) = check(&dir, &[&domain]);
    assert_eq!(code, 1, "{stderr}");
    insta::assert_snapshot!(stderr);
}
