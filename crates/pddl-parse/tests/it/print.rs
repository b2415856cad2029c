//! Canonical printer: layout rules on hand-built trees, snapshots.

use pddl_parse::ast::*;
use pddl_parse::print::{print_effect, print_gd, print_init_element, print_num_expr, WIDTH};
use pddl_parse::{print_domain, print_problem, Span};

/// Builders for hand-made trees (all spans synthetic).
pub mod build {
    use pddl_parse::ast::*;
    use pddl_parse::Span;

    pub fn name(text: &str) -> Name {
        Name::synthetic(text)
    }

    pub fn term(text: &str) -> Term {
        if text.starts_with('?') {
            Term::Variable(name(text))
        } else {
            Term::Name(name(text))
        }
    }

    pub fn atom(predicate: &str, args: &[&str]) -> Atom {
        Atom {
            predicate: name(predicate),
            args: args.iter().map(|it| term(it)).collect(),
            span: Span::SYNTHETIC,
        }
    }

    pub fn fluent(function: &str, args: &[&str]) -> FluentTerm {
        FluentTerm {
            function: name(function),
            args: args.iter().map(|it| term(it)).collect(),
            span: Span::SYNTHETIC,
        }
    }

    pub fn comment(text: &str) -> Comment {
        Comment {
            text: text.to_string(),
            span: Span::SYNTHETIC,
        }
    }

    pub fn leading(text: &str) -> Trivia {
        Trivia {
            leading: vec![comment(text)],
            trailing: Vec::new(),
        }
    }

    pub fn trailing(text: &str) -> Trivia {
        Trivia {
            leading: Vec::new(),
            trailing: vec![comment(text)],
        }
    }

    pub fn gd(kind: GdKind) -> Gd {
        Gd {
            kind,
            span: Span::SYNTHETIC,
            trivia: Trivia::default(),
        }
    }

    pub fn gd_atom(predicate: &str, args: &[&str]) -> Gd {
        gd(GdKind::Atom(atom(predicate, args)))
    }

    pub fn and(parts: Vec<Gd>) -> Gd {
        gd(GdKind::And(parts))
    }

    pub fn num(lexeme: &str) -> NumExpr {
        expr(NumExprKind::Number(Number {
            value: lexeme.parse().expect("a number lexeme"),
            lexeme: lexeme.to_string(),
            span: Span::SYNTHETIC,
        }))
    }

    pub fn expr(kind: NumExprKind) -> NumExpr {
        NumExpr {
            kind,
            span: Span::SYNTHETIC,
        }
    }

    pub fn fl(function: &str, args: &[&str]) -> NumExpr {
        expr(NumExprKind::Fluent(fluent(function, args)))
    }

    pub fn compare(op: CompOp, lhs: NumExpr, rhs: NumExpr) -> Gd {
        gd(GdKind::Compare(op, lhs, rhs))
    }

    pub fn effect(kind: EffectKind) -> Effect {
        Effect {
            kind,
            span: Span::SYNTHETIC,
            trivia: Trivia::default(),
        }
    }

    pub fn typed(names: &[&str], ty: Option<&str>) -> Vec<TypedName> {
        names
            .iter()
            .map(|it| TypedName {
                name: name(it),
                ty: ty.map(|ty| Type::Name(name(ty))),
                trivia: Trivia::default(),
            })
            .collect()
    }

    pub fn skeleton(predicate: &str, params: Vec<TypedName>) -> Skeleton {
        Skeleton {
            name: name(predicate),
            params,
            span: Span::SYNTHETIC,
            trivia: Trivia::default(),
        }
    }

    pub fn section(kind: SectionKind) -> Section {
        Section {
            kind,
            span: Span::SYNTHETIC,
            trivia: Trivia::default(),
        }
    }

    pub fn action(
        name_text: &str,
        parameters: Vec<TypedName>,
        pre: Option<Gd>,
        eff: Option<Effect>,
    ) -> Action {
        Action {
            kind: ActionKind::Action,
            name: name(name_text),
            parameters,
            precondition: pre,
            effect: eff,
            span: Span::SYNTHETIC,
            trivia: Trivia::default(),
        }
    }

    pub fn init(kind: InitKind) -> InitElement {
        InitElement {
            kind,
            span: Span::SYNTHETIC,
            trivia: Trivia::default(),
        }
    }

    pub fn empty_domain(name_text: &str) -> Domain {
        Domain {
            name: name(name_text),
            requirements: Vec::new(),
            types: Vec::new(),
            constants: Vec::new(),
            predicates: Vec::new(),
            functions: Vec::new(),
            constraints: None,
            structures: Vec::new(),
            sections: vec![section(SectionKind::Name)],
            span: Span::SYNTHETIC,
            trivia: Trivia::default(),
        }
    }

    pub fn empty_problem(name_text: &str, domain: &str) -> Problem {
        Problem {
            name: name(name_text),
            domain: name(domain),
            requirements: Vec::new(),
            objects: Vec::new(),
            init: Vec::new(),
            goal: None,
            constraints: None,
            metric: None,
            sections: vec![section(SectionKind::Name), section(SectionKind::DomainRef)],
            span: Span::SYNTHETIC,
            trivia: Trivia::default(),
        }
    }

    /// The kitchen `grip` domain of the paper, by hand.
    pub fn kitchen_domain() -> Domain {
        let mut domain = empty_domain("nao-kitchen");
        domain.requirements = vec![name(":typing"), name(":fluents")];
        domain.types = typed(&["robot", "gripper", "location"], Some("object"));
        domain.predicates = vec![
            skeleton(
                "at",
                [
                    typed(&["?r"], Some("robot")),
                    typed(&["?l"], Some("location")),
                ]
                .concat(),
            ),
            skeleton("free", typed(&["?g"], Some("gripper"))),
        ];
        domain.functions = ["dist_to", "maxdis"]
            .iter()
            .map(|it| FunctionDecl {
                skeleton: skeleton(it, typed(&["?a", "?b"], Some("location"))),
                ty: FunctionType::Number(Span::SYNTHETIC),
            })
            .collect();
        let pre = and(vec![
            gd_atom("at", &["?r", "?from"]),
            compare(CompOp::Le, fl("dist_to", &["?from", "?to"]), num("27")),
            compare(
                CompOp::Ge,
                fl("dist_to", &["?from", "?to"]),
                fl("mindis", &["?g"]),
            ),
        ]);
        let eff = effect(EffectKind::And(vec![
            effect(EffectKind::Delete(atom("free", &["?g"]))),
            effect(EffectKind::Assign(
                AssignOp::Increase,
                fluent("total-cost", &[]),
                num("1.50"),
            )),
        ]));
        let params = [
            typed(&["?r"], Some("robot")),
            typed(&["?g"], Some("gripper")),
            typed(&["?from", "?to"], Some("location")),
        ]
        .concat();
        domain.structures = vec![Structure::Action(action(
            "grip",
            params,
            Some(pre),
            Some(eff),
        ))];
        for kind in [
            SectionKind::Requirements,
            SectionKind::Types,
            SectionKind::Predicates,
            SectionKind::Functions,
        ] {
            domain.sections.push(section(kind));
        }
        domain
    }
}

use build::*;

#[test]
fn kitchen_domain_layout() {
    insta::assert_snapshot!(print_domain(&kitchen_domain()));
}

#[test]
fn problem_layout() {
    let mut problem = empty_problem("p01", "nao-kitchen");
    problem.objects = [
        typed(&["nao"], Some("robot")),
        typed(&["grp"], Some("gripper")),
    ]
    .concat();
    problem.init = vec![
        init(InitKind::Atom(atom("free", &["grp"]))),
        init(InitKind::Assign(fluent("maxdis", &["grp"]), num("27"))),
        init(InitKind::At(
            Number {
                value: 10.0,
                lexeme: "10".into(),
                span: Span::SYNTHETIC,
            },
            Box::new(init(InitKind::Not(atom("free", &["grp"])))),
        )),
    ];
    problem.goal = Some(gd_atom("free", &["grp"]));
    problem.metric = Some(Metric {
        optimization: Optimization::Minimize,
        expr: fl("total-cost", &[]),
        span: Span::SYNTHETIC,
    });
    for kind in [
        SectionKind::Objects,
        SectionKind::Init,
        SectionKind::Goal,
        SectionKind::Metric,
    ] {
        problem.sections.push(section(kind));
    }
    insta::assert_snapshot!(print_problem(&problem));
}

#[test]
fn short_lists_stay_on_one_line() {
    let goal = and(vec![gd_atom("p", &["a"]), gd_atom("q", &[])]);
    assert_eq!(print_gd(&goal), "(and (p a) (q))");
}

#[test]
fn long_lists_break_one_item_per_line_within_width() {
    let parts = (0..8)
        .map(|idx| gd_atom("holding-object", &[&format!("?o{idx}")]))
        .collect();
    let printed = print_gd(&and(parts));
    assert!(
        printed.starts_with("(and\n  (holding-object ?o0)\n"),
        "{printed}"
    );
    assert_eq!(printed.lines().count(), 9);
    assert!(printed.lines().all(|line| line.chars().count() <= WIDTH));
}

#[test]
fn list_exactly_at_width_stays_flat_one_more_breaks() {
    // `(p ` + name + `)`: choose the name so the flat form is exactly WIDTH.
    let fits = gd_atom("p", &[&"x".repeat(WIDTH - 4)]);
    assert_eq!(print_gd(&fits).lines().count(), 1);
    assert_eq!(print_gd(&fits).chars().count(), WIDTH);
    let too_long = gd_atom("p", &[&"x".repeat(WIDTH - 3)]);
    assert_eq!(print_gd(&too_long).lines().count(), 2);
}

#[test]
fn typed_lists_group_consecutive_equal_types() {
    let mut problem = empty_problem("p", "d");
    problem.objects = [
        typed(&["a", "b"], Some("t")),
        typed(&["c"], Some("u")),
        typed(&["d", "e"], Some("t")),
        typed(&["f"], None),
    ]
    .concat();
    problem.sections.push(section(SectionKind::Objects));
    let printed = print_problem(&problem);
    assert!(
        printed.contains("(:objects a b - t c - u d e - t f)"),
        "{printed}"
    );
}

#[test]
fn either_types_and_function_types() {
    let mut domain = empty_domain("d");
    domain.constants = vec![TypedName {
        name: name("k"),
        ty: Some(Type::Either(vec![name("a"), name("b")], Span::SYNTHETIC)),
        trivia: Trivia::default(),
    }];
    domain.functions = vec![
        FunctionDecl {
            skeleton: skeleton("f", vec![]),
            ty: FunctionType::Number(Span::SYNTHETIC),
        },
        FunctionDecl {
            skeleton: skeleton("g", vec![]),
            ty: FunctionType::Number(Span::SYNTHETIC),
        },
        FunctionDecl {
            skeleton: skeleton("h", vec![]),
            ty: FunctionType::Object(Type::Name(name("loc"))),
        },
    ];
    let printed = print_domain(&domain);
    assert!(
        printed.contains("(:constants k - (either a b))"),
        "{printed}"
    );
    assert!(
        printed.contains("(:functions (f) (g) - number (h) - loc)"),
        "{printed}"
    );
}

#[test]
fn trailing_comment_forces_break_and_closing_paren_on_next_line() {
    let mut last = gd_atom("q", &[]);
    last.trivia = trailing("; why q");
    let goal = and(vec![gd_atom("p", &[]), last]);
    assert_eq!(print_gd(&goal), "(and\n  (p)\n  (q) ; why q\n)");
}

#[test]
fn leading_comments_go_on_their_own_lines() {
    let mut second = gd_atom("q", &[]);
    second.trivia = leading(";; the q part");
    let goal = and(vec![gd_atom("p", &[]), second]);
    assert_eq!(print_gd(&goal), "(and\n  (p)\n  ;; the q part\n  (q))");
}

#[test]
fn comment_on_a_typed_entry_splits_its_group() {
    let mut objects = typed(&["a", "b", "c"], Some("t"));
    objects[1].trivia = leading("; b is special");
    let mut problem = empty_problem("p", "d");
    problem.objects = objects;
    problem.sections.push(section(SectionKind::Objects));
    let printed = print_problem(&problem);
    assert!(
        printed.contains("(:objects\n    a - t\n    ; b is special\n    b c - t)"),
        "{printed}"
    );
}

#[test]
fn numbers_print_their_lexeme() {
    let sum = expr(NumExprKind::Op(
        ArithOp::Add,
        vec![num("1.50"), num("-3"), num(".5"), num("1e3")],
    ));
    assert_eq!(print_num_expr(&sum), "(+ 1.50 -3 .5 1e3)");
    let neg = expr(NumExprKind::Neg(Box::new(fl("f", &[]))));
    assert_eq!(print_num_expr(&neg), "(- (f))");
}

#[test]
fn effects_and_init_elements() {
    let when = effect(EffectKind::When(
        gd_atom("p", &[]),
        Box::new(effect(EffectKind::Assign(
            AssignOp::ScaleUp,
            fluent("f", &["?x"]),
            num("2"),
        ))),
    ));
    assert_eq!(print_effect(&when), "(when (p) (scale-up (f ?x) 2))");
    let timed = effect(EffectKind::Timed(
        TimeSpec::AtEnd,
        Box::new(effect(EffectKind::Add(atom("p", &[])))),
    ));
    assert_eq!(print_effect(&timed), "(at end (p))");
    let element = init(InitKind::AssignObject(
        fluent("loc", &["t1"]),
        name("depot"),
    ));
    assert_eq!(print_init_element(&element), "(= (loc t1) depot)");
}

#[test]
fn names_keep_their_spelling() {
    let goal = gd_atom("On-Table", &["BlockA"]);
    assert_eq!(print_gd(&goal), "(On-Table BlockA)");
}

#[test]
fn empty_sections_are_printed_when_written() {
    let mut domain = empty_domain("d");
    domain.sections.push(section(SectionKind::Predicates));
    let printed = print_domain(&domain);
    assert_eq!(printed, "(define (domain d)\n  (:predicates))\n");
}

#[test]
fn domain_comments_before_and_after() {
    let mut domain = empty_domain("d");
    domain.trivia = Trivia {
        leading: vec![comment("; header")],
        trailing: vec![comment("; end")],
    };
    assert_eq!(
        print_domain(&domain),
        "; header\n(define (domain d)) ; end\n"
    );
}

#[test]
fn structures_are_separated_by_blank_lines() {
    let mut domain = empty_domain("d");
    let eff = || Some(effect(EffectKind::Add(atom("p", &[]))));
    domain.structures = vec![
        Structure::Action(action("a", vec![], None, eff())),
        Structure::Action(action("b", vec![], None, eff())),
    ];
    insta::assert_snapshot!(print_domain(&domain), @r"
    (define (domain d)

      (:action a
        :parameters ()
        :effect (p))

      (:action b
        :parameters ()
        :effect (p)))
    ");
}

#[test]
fn long_typed_group_is_filled() {
    let names: Vec<String> = (0..30).map(|idx| format!("object{idx}")).collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut problem = empty_problem("p", "d");
    problem.objects = typed(&names, Some("thing"));
    problem.sections.push(section(SectionKind::Objects));
    let printed = print_problem(&problem);
    assert!(
        printed.lines().all(|line| line.chars().count() <= WIDTH),
        "{printed}"
    );
    assert!(printed.contains("object29 - thing)"), "{printed}");
}

#[test]
fn an_expression_key_is_one_line_in_lower_case_with_numbers_as_written() {
    let parsed = pddl_parse::parse_domain(
        "(define (domain d) (:functions (Dist_To ?A ?B) (k))
          (:action a :parameters (?From ?To)
           :precondition (and (and (< (+ (Dist_To ?From ?To) 1E3 (* (k) (k) (k) (k) (k) (k) (k) (k) (k) (k) (k))) 5))
                              (or (> (k) 0) (< (k) 9)))
           :effect (and)))",
        pddl_parse::FileId(0),
    );
    let action = parsed.tree.action("a").unwrap();
    let conjuncts = pddl_parse::ast::Gd::conjuncts_of(action.precondition.as_ref());
    // The nested `and` is opened; the `or` is one conjunct.
    assert_eq!(conjuncts.len(), 2);
    let GdKind::Compare(_, left, _) = &conjuncts[0].kind else {
        panic!("{:?}", conjuncts[0]);
    };
    assert_eq!(
        pddl_parse::print::num_expr_key(left),
        "(+ (dist_to ?from ?to) 1E3 (* (k) (k) (k) (k) (k) (k) (k) (k) (k) (k) (k)))"
    );
    // The layout printer keeps the spelling.
    assert!(print_num_expr(left).starts_with("(+ (Dist_To ?From ?To) 1E3"));
}
