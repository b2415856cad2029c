//! Round trips: `parse(print(ast)) == ast` ignoring spans, and the printer
//! is a fixpoint, on generated trees (proptest) and on the shared benchmark
//! corpus.

use pddl_parse::ast::*;
use pddl_parse::visit::{eq_ignoring_layout, VisitMut, Walk};
use pddl_parse::{
    parse_domain, parse_file, parse_problem, print_domain, print_problem, FileId, Span,
};
use proptest::prelude::*;

use crate::corpus::{benchmark_dir, pddl_files};
use crate::print::build::*;

/// Checks that `domain` prints, reparses without errors to the same tree,
/// and prints the same again.
fn check_domain_round_trip(domain: &Domain) -> Result<(), TestCaseError> {
    let printed = print_domain(domain);
    let parse = parse_domain(&printed, FileId(0));
    prop_assert!(!parse.has_errors(), "{printed}\n{:#?}", parse.diagnostics);
    prop_assert!(
        eq_ignoring_layout(&parse.tree, domain),
        "{printed}\n{}",
        first_difference(&parse.tree, domain)
    );
    prop_assert_eq!(print_domain(&parse.tree), printed);
    Ok(())
}

fn check_problem_round_trip(problem: &Problem) -> Result<(), TestCaseError> {
    let printed = print_problem(problem);
    let parse = parse_problem(&printed, FileId(0));
    prop_assert!(!parse.has_errors(), "{printed}\n{:#?}", parse.diagnostics);
    prop_assert!(
        eq_ignoring_layout(&parse.tree, problem),
        "{printed}\n{}",
        first_difference(&parse.tree, problem)
    );
    prop_assert_eq!(print_problem(&parse.tree), printed);
    Ok(())
}

// ---------------------------------------------------------------------
// Generators. Names carry a prefix so that they never collide with a
// keyword, and mix cases because names keep their spelling.

fn ident(prefix: &'static str) -> BoxedStrategy<String> {
    "[a-zA-Z0-9_]{0,4}"
        .prop_map(move |rest| format!("{prefix}{rest}"))
        .boxed()
}

fn object() -> BoxedStrategy<String> {
    ident("c")
}

fn variable() -> BoxedStrategy<String> {
    ident("?v")
}

fn term_strategy() -> impl Strategy<Value = Term> {
    prop_oneof![
        object().prop_map(|it| Term::Name(Name::synthetic(it))),
        variable().prop_map(|it| Term::Variable(Name::synthetic(it))),
    ]
}

fn atom_strategy() -> impl Strategy<Value = Atom> {
    (ident("p"), prop::collection::vec(term_strategy(), 0..4)).prop_map(|(predicate, args)| Atom {
        predicate: Name::synthetic(predicate),
        args,
        span: Span::SYNTHETIC,
    })
}

fn fluent_strategy() -> impl Strategy<Value = FluentTerm> {
    (ident("f"), prop::collection::vec(term_strategy(), 0..3)).prop_map(|(function, args)| {
        FluentTerm {
            function: Name::synthetic(function),
            args,
            span: Span::SYNTHETIC,
        }
    })
}

fn number_strategy() -> impl Strategy<Value = Number> {
    prop_oneof![
        "-?[0-9]{1,4}",
        "-?[0-9]{1,3}\\.[0-9]{1,3}",
        "0\\.[0-9]{1,2}",
    ]
    .prop_map(|lexeme| Number {
        value: lexeme.parse().expect("generated a valid number"),
        lexeme,
        span: Span::SYNTHETIC,
    })
}

fn num_expr_strategy() -> impl Strategy<Value = NumExpr> {
    let leaf = prop_oneof![
        number_strategy().prop_map(|it| expr(NumExprKind::Number(it))),
        fluent_strategy().prop_map(|it| expr(NumExprKind::Fluent(it))),
    ];
    leaf.prop_recursive(4, 24, 4, |inner| {
        prop_oneof![
            (
                prop_oneof![Just(ArithOp::Add), Just(ArithOp::Mul)],
                prop::collection::vec(inner.clone(), 2..4)
            )
                .prop_map(|(op, operands)| expr(NumExprKind::Op(op, operands))),
            (
                prop_oneof![Just(ArithOp::Sub), Just(ArithOp::Div)],
                inner.clone(),
                inner.clone()
            )
                .prop_map(|(op, lhs, rhs)| expr(NumExprKind::Op(op, vec![lhs, rhs]))),
            inner.prop_map(|it| expr(NumExprKind::Neg(Box::new(it)))),
        ]
    })
}

fn type_strategy() -> BoxedStrategy<Type> {
    prop_oneof![
        3 => ident("t").prop_map(|it| Type::Name(Name::synthetic(it))),
        1 => prop::collection::vec(ident("t"), 1..3).prop_map(|names| {
            Type::Either(names.into_iter().map(Name::synthetic).collect(), Span::SYNTHETIC)
        }),
    ]
    .boxed()
}

/// A typed list as PDDL can write it: typed groups, then untyped names.
fn typed_list(name: BoxedStrategy<String>) -> BoxedStrategy<Vec<TypedName>> {
    let group = (prop::collection::vec(name.clone(), 1..3), type_strategy());
    (
        prop::collection::vec(group, 0..3),
        prop::collection::vec(name, 0..2),
    )
        .prop_map(|(groups, untyped)| {
            let mut res = Vec::new();
            for (names, ty) in groups {
                for it in names {
                    res.push(TypedName {
                        name: Name::synthetic(it),
                        ty: Some(ty.clone()),
                        trivia: Trivia::default(),
                    });
                }
            }
            for it in untyped {
                res.push(TypedName {
                    name: Name::synthetic(it),
                    ty: None,
                    trivia: Trivia::default(),
                });
            }
            res
        })
        .boxed()
}

fn comp_op() -> impl Strategy<Value = CompOp> {
    prop_oneof![
        Just(CompOp::Lt),
        Just(CompOp::Le),
        Just(CompOp::Eq),
        Just(CompOp::Ge),
        Just(CompOp::Gt),
    ]
}

fn gd_strategy() -> impl Strategy<Value = Gd> {
    let leaf = prop_oneof![
        3 => atom_strategy().prop_map(|it| gd(GdKind::Atom(it))),
        1 => (term_strategy(), term_strategy()).prop_map(|(a, b)| gd(GdKind::Atom(Atom {
            predicate: Name::synthetic("="),
            args: vec![a, b],
            span: Span::SYNTHETIC,
        }))),
        2 => (comp_op(), num_expr_strategy(), num_expr_strategy())
            .prop_map(|(op, lhs, rhs)| gd(GdKind::Compare(op, lhs, rhs))),
    ];
    leaf.prop_recursive(4, 32, 4, |inner| {
        prop_oneof![
            inner.clone().prop_map(|it| gd(GdKind::Not(Box::new(it)))),
            prop::collection::vec(inner.clone(), 0..4).prop_map(|it| gd(GdKind::And(it))),
            prop::collection::vec(inner.clone(), 1..4).prop_map(|it| gd(GdKind::Or(it))),
            (inner.clone(), inner.clone())
                .prop_map(|(a, b)| gd(GdKind::Imply(Box::new(a), Box::new(b)))),
            (typed_list(variable()), inner.clone())
                .prop_filter("quantifiers bind a variable", |(vars, _)| !vars.is_empty())
                .prop_map(|(vars, body)| gd(GdKind::Exists(vars, Box::new(body)))),
            (typed_list(variable()), inner)
                .prop_filter("quantifiers bind a variable", |(vars, _)| !vars.is_empty())
                .prop_map(|(vars, body)| gd(GdKind::Forall(vars, Box::new(body)))),
        ]
    })
}

fn assign_op() -> impl Strategy<Value = AssignOp> {
    prop_oneof![
        Just(AssignOp::Assign),
        Just(AssignOp::Increase),
        Just(AssignOp::Decrease),
        Just(AssignOp::ScaleUp),
        Just(AssignOp::ScaleDown),
    ]
}

fn primitive_effect() -> impl Strategy<Value = Effect> {
    prop_oneof![
        atom_strategy().prop_map(|it| effect(EffectKind::Add(it))),
        atom_strategy().prop_map(|it| effect(EffectKind::Delete(it))),
        (assign_op(), fluent_strategy(), num_expr_strategy())
            .prop_map(|(op, fluent, value)| effect(EffectKind::Assign(op, fluent, value))),
    ]
}

/// BNF `<effect>`: a conjunction of `<c-effect>`s or a single one, where
/// `when` bodies are primitive effects or conjunctions of them.
fn effect_strategy() -> impl Strategy<Value = Effect> {
    let conditional_body = prop_oneof![
        primitive_effect(),
        prop::collection::vec(primitive_effect(), 0..3).prop_map(|it| effect(EffectKind::And(it))),
    ];
    let c_effect = prop_oneof![
        3 => primitive_effect(),
        1 => (gd_strategy(), conditional_body)
            .prop_map(|(condition, body)| effect(EffectKind::When(condition, Box::new(body)))),
    ];
    let c_effect = c_effect.prop_recursive(2, 8, 2, |inner| {
        (typed_list(variable()), inner)
            .prop_filter("quantifiers bind a variable", |(vars, _)| !vars.is_empty())
            .prop_map(|(vars, body)| effect(EffectKind::Forall(vars, Box::new(body))))
    });
    prop_oneof![
        c_effect.clone(),
        prop::collection::vec(c_effect, 0..4).prop_map(|it| effect(EffectKind::And(it))),
    ]
}

fn action_strategy() -> impl Strategy<Value = Action> {
    (
        ident("a"),
        typed_list(variable()),
        prop::option::of(gd_strategy()),
        prop::option::of(effect_strategy()),
    )
        .prop_map(|(name_text, parameters, pre, eff)| action(&name_text, parameters, pre, eff))
}

fn requirement() -> impl Strategy<Value = Name> {
    prop::sample::select(vec![
        ":strips",
        ":typing",
        ":negative-preconditions",
        ":disjunctive-preconditions",
        ":equality",
        ":quantified-preconditions",
        ":conditional-effects",
        ":fluents",
        ":numeric-fluents",
        ":adl",
    ])
    .prop_map(Name::synthetic)
}

fn skeleton_strategy() -> impl Strategy<Value = Skeleton> {
    (ident("p"), typed_list(variable()))
        .prop_map(|(name_text, params)| skeleton(&name_text, params))
}

fn function_decls() -> impl Strategy<Value = Vec<FunctionDecl>> {
    let decl = (ident("f"), typed_list(variable()));
    (
        prop::collection::vec(decl.clone(), 0..3),
        prop::collection::vec(decl, 0..2),
    )
        .prop_map(|(numbered, implicit)| {
            let numbered = numbered
                .into_iter()
                .map(|(name_text, params)| FunctionDecl {
                    skeleton: skeleton(&name_text, params),
                    ty: FunctionType::Number(Span::SYNTHETIC),
                });
            let implicit = implicit
                .into_iter()
                .map(|(name_text, params)| FunctionDecl {
                    skeleton: skeleton(&name_text, params),
                    ty: FunctionType::Implicit,
                });
            numbered.chain(implicit).collect()
        })
}

fn domain_strategy() -> impl Strategy<Value = Domain> {
    (
        ident("d"),
        prop::collection::vec(requirement(), 0..4),
        typed_list(ident("t")),
        typed_list(object()),
        prop::collection::vec(skeleton_strategy(), 0..4),
        function_decls(),
        prop::collection::vec(action_strategy(), 0..3),
    )
        .prop_map(
            |(name_text, requirements, types, constants, predicates, functions, actions)| {
                let mut domain = empty_domain(&name_text);
                let present = [
                    (SectionKind::Requirements, !requirements.is_empty()),
                    (SectionKind::Types, !types.is_empty()),
                    (SectionKind::Constants, !constants.is_empty()),
                    (SectionKind::Predicates, !predicates.is_empty()),
                    (SectionKind::Functions, !functions.is_empty()),
                ];
                for (kind, is_present) in present {
                    if is_present {
                        domain.sections.push(section(kind));
                    }
                }
                domain.requirements = requirements;
                domain.types = types;
                domain.constants = constants;
                domain.predicates = predicates;
                domain.functions = functions;
                domain.structures = actions.into_iter().map(Structure::Action).collect();
                domain
            },
        )
}

fn ground_atom_strategy() -> impl Strategy<Value = Atom> {
    (ident("p"), prop::collection::vec(object(), 0..3)).prop_map(|(predicate, args)| Atom {
        predicate: Name::synthetic(predicate),
        args: args
            .into_iter()
            .map(|it| Term::Name(Name::synthetic(it)))
            .collect(),
        span: Span::SYNTHETIC,
    })
}

fn init_strategy() -> impl Strategy<Value = InitElement> {
    let ground_fluent =
        (ident("f"), prop::collection::vec(object(), 0..3)).prop_map(|(function, args)| {
            FluentTerm {
                function: Name::synthetic(function),
                args: args
                    .into_iter()
                    .map(|it| Term::Name(Name::synthetic(it)))
                    .collect(),
                span: Span::SYNTHETIC,
            }
        });
    prop_oneof![
        3 => ground_atom_strategy().prop_map(|it| init(InitKind::Atom(it))),
        2 => (ground_fluent, number_strategy())
            .prop_map(|(fluent, value)| init(InitKind::Assign(fluent, expr(NumExprKind::Number(value))))),
    ]
}

fn problem_strategy() -> impl Strategy<Value = Problem> {
    (
        ident("q"),
        ident("d"),
        typed_list(object()),
        prop::collection::vec(init_strategy(), 0..6),
        prop::option::of(gd_strategy()),
        prop::option::of((any::<bool>(), num_expr_strategy())),
    )
        .prop_map(
            |(name_text, domain, objects, init_elements, goal, metric)| {
                let mut problem = empty_problem(&name_text, &domain);
                let present = [
                    (SectionKind::Objects, !objects.is_empty()),
                    (SectionKind::Init, !init_elements.is_empty()),
                    (SectionKind::Goal, goal.is_some()),
                    (SectionKind::Metric, metric.is_some()),
                ];
                for (kind, is_present) in present {
                    if is_present {
                        problem.sections.push(section(kind));
                    }
                }
                problem.objects = objects;
                problem.init = init_elements;
                problem.goal = goal;
                problem.metric = metric.map(|(minimize, expr)| Metric {
                    optimization: if minimize {
                        Optimization::Minimize
                    } else {
                        Optimization::Maximize
                    },
                    expr,
                    span: Span::SYNTHETIC,
                });
                problem
            },
        )
}

fn comment_text() -> impl Strategy<Value = Comment> {
    ";[a-z0-9 ;]{0,6}[a-z0-9]".prop_map(|text| Comment {
        text,
        span: Span::SYNTHETIC,
    })
}

/// Comments for one node: mostly none. At most one trailing comment: a
/// second one after a typed group cannot be written back in place (see the
/// printer's limitations); lists with several are covered by the corpus.
fn trivia_strategy() -> impl Strategy<Value = Trivia> {
    prop_oneof![
        6 => Just(Trivia::default()),
        1 => (prop::collection::vec(comment_text(), 1..3), prop::collection::vec(comment_text(), 0..2))
            .prop_map(|(leading, trailing)| Trivia { leading, trailing }),
        1 => prop::collection::vec(comment_text(), 1..2)
            .prop_map(|trailing| Trivia { leading: Vec::new(), trailing }),
    ]
}

/// Puts the comments of `choices` (cycled) on the nodes of `tree` whose
/// comments the parser keeps where the printer puts them.
fn comment<T: Walk>(tree: &mut T, choices: Vec<Trivia>) {
    struct Distribute(std::iter::Cycle<std::vec::IntoIter<Trivia>>);
    impl VisitMut for Distribute {
        fn trivia(&mut self, trivia: &mut Trivia) {
            *trivia = self.0.next().unwrap_or_default();
        }
    }
    tree.walk_mut(&mut Distribute(choices.into_iter().cycle()));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn generated_domains_with_comments_round_trip(
        mut domain in domain_strategy(),
        choices in prop::collection::vec(trivia_strategy(), 1..40),
    ) {
        comment(&mut domain, choices);
        check_domain_round_trip(&domain)?;
    }

    #[test]
    fn generated_problems_with_comments_round_trip(
        mut problem in problem_strategy(),
        choices in prop::collection::vec(trivia_strategy(), 1..40),
    ) {
        comment(&mut problem, choices);
        check_problem_round_trip(&problem)?;
    }

    #[test]
    fn generated_domains_round_trip(domain in domain_strategy()) {
        check_domain_round_trip(&domain)?;
    }

    #[test]
    fn generated_problems_round_trip(problem in problem_strategy()) {
        check_problem_round_trip(&problem)?;
    }
}

#[test]
fn kitchen_domain_round_trips() {
    check_domain_round_trip(&kitchen_domain()).unwrap();
}

// ---------------------------------------------------------------------
// The shared benchmark corpus.

/// Every benchmark file: the printer is a fixpoint after one pass and the
/// reparse of the print equals the parse of the file (ignoring spans and
/// section order).
#[test]
fn benchmark_corpus_prints_and_reparses() {
    let Some(root) = benchmark_dir() else {
        return;
    };
    let files = pddl_files(&root);
    assert!(!files.is_empty(), "no .pddl files under {}", root.display());
    let mut failures = Vec::new();
    for path in &files {
        let text = std::fs::read_to_string(path).expect("benchmark files are UTF-8");
        if let Err(message) = check_file(&text) {
            failures.push(format!("{}: {message}", path.display()));
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} files fail:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
}

fn check_file(text: &str) -> Result<(), String> {
    check_text(text, true)
}

/// parse -> print -> parse, as the fuzz target does. With `require_clean`
/// a parse error is a failure; otherwise the checks after printing apply
/// only to inputs without errors (and nothing may panic).
fn check_text(text: &str, require_clean: bool) -> Result<(), String> {
    let parse = parse_file(text, FileId(0));
    if parse.has_errors() {
        if require_clean {
            return Err(format!("parse errors: {:?}", parse.diagnostics[0].message));
        }
        // Printing a tree with errors must not panic either.
        match &parse.tree {
            Some(PddlFile::Domain(domain)) => {
                parse_domain(&print_domain(domain), FileId(0));
            }
            Some(PddlFile::Problem(problem)) => {
                parse_problem(&print_problem(problem), FileId(0));
            }
            None => {}
        }
        return Ok(());
    }
    match parse.tree {
        Some(PddlFile::Domain(domain)) => {
            let printed = print_domain(&domain);
            let reparse = parse_domain(&printed, FileId(0));
            if reparse.has_errors() {
                return Err(format!(
                    "errors after printing: {:?}",
                    reparse.diagnostics[0].message
                ));
            }
            if !eq_ignoring_layout(&reparse.tree, &domain) {
                return Err(first_difference(&reparse.tree, &domain));
            }
            if print_domain(&reparse.tree) != printed {
                return Err("printer is not a fixpoint".into());
            }
        }
        Some(PddlFile::Problem(problem)) => {
            let printed = print_problem(&problem);
            let reparse = parse_problem(&printed, FileId(0));
            if reparse.has_errors() {
                return Err(format!(
                    "errors after printing: {:?}",
                    reparse.diagnostics[0].message
                ));
            }
            if !eq_ignoring_layout(&reparse.tree, &problem) {
                return Err(first_difference(&reparse.tree, &problem));
            }
            if print_problem(&reparse.tree) != printed {
                return Err("printer is not a fixpoint".into());
            }
        }
        None if require_clean => return Err("neither a domain nor a problem".into()),
        None => {}
    }
    Ok(())
}

/// Runs `check` on every file directly in `dir` and reports all failures.
fn check_folder(dir: &std::path::Path, check: impl Fn(&str) -> Result<(), String>) -> usize {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|error| panic!("cannot read {}: {error}", dir.display()))
        .flatten()
        .map(|it| it.path())
        .filter(|it| it.is_file())
        .collect();
    files.sort();
    let failures: Vec<String> = files
        .iter()
        .filter_map(|path| {
            let bytes = std::fs::read(path).expect("readable");
            let text = String::from_utf8_lossy(&bytes);
            check(&text)
                .err()
                .map(|message| format!("{}: {message}", path.display()))
        })
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    files.len()
}

/// Inputs the fuzz target once crashed on (see `fuzz/fuzz_targets/roundtrip.rs`).
#[test]
fn fuzz_regressions() {
    let dir = std::env::var_os("FUZZ_REGRESSIONS").map_or_else(
        || std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/regressions"),
        std::path::PathBuf::from,
    );
    let n_files = check_folder(&dir, |text| check_text(text, false));
    assert!(n_files > 0);
}

/// The project's own `corpus/` files round-trip like the benchmarks.
#[test]
fn project_corpus_prints_and_reparses() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../corpus");
    let files = pddl_files(&root);
    let failures: Vec<String> = files
        .iter()
        .filter_map(|path| {
            let text = std::fs::read_to_string(path).expect("corpus files are UTF-8");
            check_file(&text)
                .err()
                .map(|message| format!("{}: {message}", path.display()))
        })
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The first line where the span-free debug dumps of two trees differ, for
/// a readable failure message.
fn first_difference<T: pddl_parse::visit::Walk + Clone + std::fmt::Debug>(
    reparsed: &T,
    original: &T,
) -> String {
    let dump = |tree: &T| {
        let mut tree = tree.clone();
        pddl_parse::visit::clear_spans(&mut tree);
        format!("{tree:#?}")
    };
    let (reparsed, original) = (dump(reparsed), dump(original));
    let position = reparsed
        .lines()
        .zip(original.lines())
        .position(|(a, b)| a != b)
        .unwrap_or(0);
    let context = |text: &str| {
        text.lines()
            .skip(position.saturating_sub(6))
            .take(10)
            .collect::<Vec<_>>()
            .join("\n")
    };
    format!(
        "reparse of the print differs at line {position} of the tree dump\nreparsed:\n{}\noriginal:\n{}",
        context(&reparsed),
        context(&original)
    )
}

const EVERY_FORM_DOMAIN: &str = "\
(define (domain every-form)
  (:requirements :durative-actions :fluents :derived-predicates :preferences :constraints :time :action-costs)
  (:types truck place - object Depot - place)
  (:constants home - (either place truck))
  (:predicates (at ?t - truck ?p - place) (ready) (safe ?t - truck))
  (:functions (fuel ?t - truck) - number (total-cost) (where ?t - truck) - place)
  (:constraints (and (always (ready)) (within 10 (ready)) (hold-during 2 5 (ready))
    (preference p1 (sometime-after (ready) (ready))) (at-most-once (ready))))
  (:derived (safe ?t - truck) (exists (?p - place) (and (at ?t ?p) (not (= ?p home)))))
  (:durative-action drive
    :parameters (?t - truck ?from ?to - place)
    :duration (and (>= ?duration 1.5) (<= ?duration (* 2 (fuel ?t))))
    :condition (and (at start (at ?t ?from)) (over all (ready)) (at end (>= (fuel ?t) 0)))
    :effect (and (at start (not (at ?t ?from))) (at end (at ?t ?to))
      (at end (decrease (fuel ?t) (* 0.5 ?duration))) (at end (assign (where ?t) ?to))))
  (:process burn
    :parameters (?t - truck)
    :precondition (ready)
    :effect (decrease (fuel ?t) (* #t 0.1)))
  (:event empty
    :parameters (?t - truck)
    :precondition (<= (fuel ?t) 0)
    :effect (not (ready)))
  (:action refuel
    :parameters (?t - truck)
    :precondition (and (imply (ready) (safe ?t)) (or (ready) (not (ready)))
      (forall (?p - place) (not (at ?t ?p))) (preference p2 (ready)))
    :effect (and (assign (fuel ?t) 10) (increase (total-cost) 1) (scale-up (fuel ?t) 2)
      (scale-down (fuel ?t) 2) (forall (?p - place) (when (at ?t ?p) (not (at ?t ?p))))))
)
";

const EVERY_FORM_PROBLEM: &str = "\
(define (problem every-form-1) (:domain every-form)
  (:requirements :timed-initial-literals)
  (:objects t1 - truck depot0 - Depot)
  (:init (at t1 depot0) (= (fuel t1) -2.50) (= (total-cost) 0) (= (where t1) depot0)
    (at 10 (ready)) (at 12.5 (not (ready))))
  (:goal (and (preference g1 (at t1 home)) (ready)))
  (:constraints (sometime (ready)))
  (:metric minimize (+ (* 2 (total-cost)) (is-violated g1) total-time)))
";

/// Every form of the grammar survives print -> parse, and the print is
/// snapshotted so layout changes are reviewed.
#[test]
fn every_form_round_trips() {
    for text in [EVERY_FORM_DOMAIN, EVERY_FORM_PROBLEM] {
        check_file(text).unwrap_or_else(|message| panic!("{message}\n{text}"));
    }
    let domain = parse_domain(EVERY_FORM_DOMAIN, FileId(0)).tree;
    let problem = parse_problem(EVERY_FORM_PROBLEM, FileId(0)).tree;
    insta::assert_snapshot!(format!(
        "{}\n{}",
        print_domain(&domain),
        print_problem(&problem)
    ));
}
