//! PDDL as it is written in the wild: inputs every peer (ENHSP, LPG,
//! Metric-FF, VAL, Fast Downward) reads, some of them sloppy, and the
//! mistakes that must stop the user. Each snapshot holds the rendered
//! diagnostics (parse and check) and the canonical print of the tree.
use pddl_parse::diagnostic::{render, Plain};
use pddl_parse::{
    check_domain, check_problem, parse_domain, parse_problem, print_domain, print_problem,
    SourceMap,
};

/// Diagnostics of a domain, then its canonical print.
fn domain_case(text: &str) -> String {
    let mut sources = SourceMap::default();
    let file = sources.add("domain.pddl", text);
    let parse = parse_domain(text, file);
    let mut diagnostics = parse.diagnostics.clone();
    diagnostics.extend(check_domain(&parse.tree));
    report(&diagnostics, &sources, &print_domain(&parse.tree))
}

/// Diagnostics of a problem checked against `domain`, then its print.
fn problem_case(domain: &str, text: &str) -> String {
    let mut sources = SourceMap::default();
    let domain_file = sources.add("domain.pddl", domain);
    let file = sources.add("problem.pddl", text);
    let domain = parse_domain(domain, domain_file);
    assert!(!domain.has_errors(), "{:?}", domain.diagnostics);
    let parse = parse_problem(text, file);
    let mut diagnostics = parse.diagnostics.clone();
    diagnostics.extend(check_problem(&domain.tree, &parse.tree));
    report(&diagnostics, &sources, &print_problem(&parse.tree))
}

fn report(diagnostics: &[pddl_parse::Diagnostic], sources: &SourceMap, printed: &str) -> String {
    let rendered: Vec<String> = diagnostics
        .iter()
        .map(|it| render(it, sources, &Plain))
        .collect();
    let shown = if rendered.is_empty() {
        "(no diagnostics)\n".to_owned()
    } else {
        rendered.join("\n")
    };
    format!("{shown}--- printed ---\n{printed}")
}

const TRUCKS: &str = "(define (domain trucks)
(:requirements :strips :typing)
(:types depot market - place truck)
(:predicates (at ?t - truck ?p - place)))
";

#[test]
fn a_byte_order_mark_is_skipped() {
    let text = format!("\u{feff}{TRUCKS}");
    let res = domain_case(&text);
    assert!(res.starts_with("(no diagnostics)"), "{res}");
    assert_eq!(res, domain_case(TRUCKS));
}

#[test]
fn a_byte_order_mark_does_not_count_as_a_column() {
    let text = "\u{feff}(define (domain d) (:predicates (p)) (:acton a))";
    insta::assert_snapshot!(domain_case(text));
}

#[test]
fn dash_without_space_in_types_and_constants() {
    insta::assert_snapshot!(domain_case(
        "(define (domain tpp)
(:requirements :strips :typing)
(:types depot market -place truck goods -locatable)
(:constants home -depot)
(:predicates (at ?t - truck ?p - place) (loaded ?g - goods ?t - truck)))
"
    ));
}

#[test]
fn dash_without_space_in_predicates_functions_and_parameters() {
    insta::assert_snapshot!(domain_case(
        "(define (domain rescue)
(:requirements :strips :typing :numeric-fluents)
(:types person place)
(:predicates (saved ?t -person) (at ?t -person ?p -place))
(:functions (distance ?a ?b -place) -number)
(:action save
 :parameters (?t -person ?p -place)
 :precondition (and (at ?t ?p) (< (distance ?p ?p) 1))
 :effect (saved ?t)))
"
    ));
}

#[test]
fn dash_without_space_in_objects() {
    insta::assert_snapshot!(problem_case(
        TRUCKS,
        "(define (problem p) (:domain trucks)
(:objects d1 -depot m1 m2 -market t1 -truck)
(:init (at t1 d1))
(:goal (at t1 m2)))
"
    ));
}

#[test]
fn several_constraints_are_their_conjunction() {
    insta::assert_snapshot!(domain_case(
        "(define (domain up)
(:requirements :strips :constraints)
(:predicates (p) (q))
(:constraints (always (p)) (sometime (q)) (at-most-once (q)))
(:action a :parameters () :effect (q)))
"
    ));
}

#[test]
fn several_constraints_in_a_problem() {
    let domain = "(define (domain up)
(:requirements :strips :constraints)
(:predicates (p) (q))
(:action a :parameters () :effect (q)))
";
    insta::assert_snapshot!(problem_case(
        domain,
        "(define (problem up-1) (:domain up)
(:init (p))
(:goal (q))
(:constraints (always (p)) (sometime (q))))
"
    ));
}

#[test]
fn a_variable_glued_to_a_name_is_split() {
    insta::assert_snapshot!(domain_case(
        "(define (domain zeno)
(:requirements :strips)
(:predicates (aircraft ?a) (city ?c) (at ?a ?c))
(:action board
 :parameters (?a ?c)
 :precondition (and (aircraft?a) (city ?c) (at ?a?c))
 :effect (at ?c ?a)))
"
    ));
}

#[test]
fn a_predicate_naming_a_parameter_twice_is_a_warning() {
    insta::assert_snapshot!(domain_case(
        "(define (domain logistics)
(:requirements :strips)
(:predicates (in ?obj ?obj) (at ?obj ?loc))
(:action load
 :parameters (?o ?t ?l)
 :precondition (at ?o ?l)
 :effect (in ?o ?t)))
"
    ));
}

#[test]
fn a_type_with_two_supertypes_is_a_warning_and_has_both() {
    // `crate1` is an area, so it fits both an `object` and a `surface` slot.
    let domain = "(define (domain storage)
(:requirements :strips :typing)
(:types hoist surface place area - object
 container depot - place
 area crate - surface)
(:predicates (on ?c - crate ?s - surface) (in ?a - area ?p - place) (clear ?s - surface)))
";
    insta::assert_snapshot!("two_supertypes_domain", domain_case(domain));
    insta::assert_snapshot!(
        "two_supertypes_problem",
        problem_case(
            domain,
            "(define (problem s1) (:domain storage)
(:objects a1 - area d1 - depot c1 - crate)
(:init (clear a1) (in a1 d1) (on c1 a1))
(:goal (on c1 a1)))
"
        )
    );
}

#[test]
fn an_unknown_domain_section_is_an_error_with_a_suggestion() {
    insta::assert_snapshot!(domain_case(
        "(define (domain d)
(:requirements :strips)
(:predicates (p))
(:acton a :parameters () :effect (p))
(:frobnicate x))
"
    ));
}

#[test]
fn an_unknown_problem_section_is_an_error_with_a_suggestion() {
    let domain = "(define (domain d) (:requirements :strips) (:predicates (p)))";
    insta::assert_snapshot!(problem_case(
        domain,
        "(define (problem x) (:domain d) (:objcts) (:init (p)) (:gaol (p)))"
    ));
}

#[test]
fn an_unknown_requirement_is_an_error_with_a_suggestion() {
    insta::assert_snapshot!(domain_case(
        "(define (domain d) (:requirements :strips :numeric-fluent :tpying) (:predicates (p)))"
    ));
}

#[test]
fn an_unknown_action_keyword_is_an_error_with_a_suggestion() {
    insta::assert_snapshot!(domain_case(
        "(define (domain d)
(:requirements :strips)
(:predicates (p))
(:action a :parameters () :precondtion (p) :effect (p))
(:durative-action b :parameters () :duraton (= ?duration 1) :condition (at start (p)) :effect (at end (p))))
"
    ));
}

#[test]
fn a_file_that_is_not_utf8_gets_a_located_error() {
    // `é` in Latin-1 is the single byte 0xE9, on line 3.
    let mut bytes = b"(define (domain d)\n(:predicates (p))\n(:action caf".to_vec();
    bytes.push(0xE9);
    bytes.extend_from_slice(b" :parameters () :effect (p)))\n");
    let mut sources = SourceMap::default();
    let (file, diagnostic) = sources.add_bytes("latin1.pddl", bytes);
    let diagnostic = diagnostic.expect("not UTF-8");
    assert_eq!(diagnostic.primary.span.start, 49);
    insta::assert_snapshot!(render(&diagnostic, &sources, &Plain));
    // The rest of the file still parses, with the bad byte replaced.
    let text = &sources.get(file).unwrap().text;
    assert!(!parse_domain(text, file).has_errors());
}

#[test]
fn utf8_bytes_are_added_as_they_are() {
    let mut sources = SourceMap::default();
    let (file, diagnostic) = sources.add_bytes("ok.pddl", "(define (domain é))".into());
    assert!(diagnostic.is_none());
    assert_eq!(sources.get(file).unwrap().text, "(define (domain é))");
}
