//! Each grammar form, data-driven: `check_*(input, expect)` parse a snippet
//! and compare a compact sketch of the tree (STYLE.md section 6).
use pddl_parse::ast::*;
use pddl_parse::sexpr::lex_number;
use pddl_parse::{
    parse_domain, parse_file, parse_problem, Code, FileId, PddlFile, MAX_NESTING_DEPTH,
};

// Sketches: a compact, span-free rendering of the tree.

fn terms(args: &[Term]) -> String {
    args.iter()
        .map(|it| match it {
            Term::Name(name) => name.text.clone(),
            Term::Variable(name) => format!("var:{}", name.text),
        })
        .collect::<Vec<_>>()
        .join(" ")
}

fn atom(atom: &Atom) -> String {
    if atom.args.is_empty() {
        format!("({})", atom.predicate.text)
    } else {
        format!("({} {})", atom.predicate.text, terms(&atom.args))
    }
}

fn fluent(fluent: &FluentTerm) -> String {
    if fluent.args.is_empty() {
        format!("f:{}", fluent.function.text)
    } else {
        format!("f:{}[{}]", fluent.function.text, terms(&fluent.args))
    }
}

fn ty(ty: &Type) -> String {
    match ty {
        Type::Name(name) => name.text.clone(),
        Type::Either(names, _) => format!(
            "either[{}]",
            names
                .iter()
                .map(|it| it.text.as_str())
                .collect::<Vec<_>>()
                .join(" ")
        ),
    }
}

fn typed(entries: &[TypedName]) -> String {
    entries
        .iter()
        .map(|it| match &it.ty {
            Some(t) => format!("{}:{}", it.name.text, ty(t)),
            None => it.name.text.clone(),
        })
        .collect::<Vec<_>>()
        .join(" ")
}

fn expr(expr: &NumExpr) -> String {
    match &expr.kind {
        NumExprKind::Number(number) => format!("{}={}", number.lexeme, number.value),
        NumExprKind::Fluent(it) => fluent(it),
        NumExprKind::Op(op, operands) => format!(
            "[{} {}]",
            op.symbol(),
            operands
                .iter()
                .map(self::expr)
                .collect::<Vec<_>>()
                .join(" ")
        ),
        NumExprKind::Neg(inner) => format!("neg({})", self::expr(inner)),
        NumExprKind::Duration(_) => "?duration".to_owned(),
        NumExprKind::TimeSharp(_) => "#t".to_owned(),
        NumExprKind::TotalTime(_) => "total-time".to_owned(),
        NumExprKind::IsViolated(name) => format!("is-violated({})", name.text),
    }
}

fn list<T>(items: &[T], each: impl Fn(&T) -> String) -> String {
    items.iter().map(each).collect::<Vec<_>>().join(" ")
}

fn gd(gd: &Gd) -> String {
    match &gd.kind {
        GdKind::Atom(it) => atom(it),
        GdKind::Not(inner) => format!("not {}", self::gd(inner)),
        GdKind::And(parts) => format!("and{{{}}}", list(parts, self::gd)),
        GdKind::Or(parts) => format!("or{{{}}}", list(parts, self::gd)),
        GdKind::Imply(a, b) => format!("imply{{{} {}}}", self::gd(a), self::gd(b)),
        GdKind::Exists(vars, body) => format!("exists[{}]{{{}}}", typed(vars), self::gd(body)),
        GdKind::Forall(vars, body) => format!("forall[{}]{{{}}}", typed(vars), self::gd(body)),
        GdKind::Compare(op, a, b) => format!("{}({}, {})", op.symbol(), expr(a), expr(b)),
        GdKind::Preference(name, body) => format!(
            "pref[{}]{{{}}}",
            name.as_ref().map_or("", |it| it.text.as_str()),
            self::gd(body)
        ),
        GdKind::Timed(spec, body) => format!("{spec:?}{{{}}}", self::gd(body)),
        GdKind::Modal(op, numbers, goals) => format!(
            "{}[{}]{{{}}}",
            op.keyword(),
            list(numbers, |it| it.lexeme.clone()),
            list(goals, self::gd)
        ),
    }
}

fn effect(effect: &Effect) -> String {
    match &effect.kind {
        EffectKind::Add(it) => atom(it),
        EffectKind::Delete(it) => format!("del {}", atom(it)),
        EffectKind::And(parts) => format!("and{{{}}}", list(parts, self::effect)),
        EffectKind::Forall(vars, body) => {
            format!("forall[{}]{{{}}}", typed(vars), self::effect(body))
        }
        EffectKind::When(cond, body) => format!("when{{{} => {}}}", gd(cond), self::effect(body)),
        EffectKind::Assign(op, target, value) => {
            format!("{}({}, {})", op.keyword(), fluent(target), expr(value))
        }
        EffectKind::AssignObject(target, value) => {
            format!(
                "assign-object({}, {})",
                fluent(target),
                terms(std::slice::from_ref(value))
            )
        }
        EffectKind::Timed(spec, body) => format!("{spec:?}{{{}}}", self::effect(body)),
    }
}

fn init(element: &InitElement) -> String {
    match &element.kind {
        InitKind::Atom(it) => atom(it),
        InitKind::Not(it) => format!("not {}", atom(it)),
        InitKind::Assign(target, value) => format!("{} := {}", fluent(target), expr(value)),
        InitKind::AssignObject(target, value) => {
            format!("{} := obj {}", fluent(target), value.text)
        }
        InitKind::At(time, inner) => format!("at {} {}", time.lexeme, self::init(inner)),
    }
}

fn codes(diagnostics: &[pddl_parse::Diagnostic]) -> String {
    diagnostics
        .iter()
        .map(|it| it.code.as_str())
        .collect::<Vec<_>>()
        .join(",")
}

/// A domain with one action whose precondition is `text`.
fn precondition(text: &str) -> String {
    let source =
        format!("(define (domain d) (:action a :parameters (?x ?y) :precondition {text}))");
    let parse = parse_domain(&source, FileId(0));
    if !parse.diagnostics.is_empty() {
        return format!("errors: {}", codes(&parse.diagnostics));
    }
    let action = parse.tree.action("a").unwrap();
    gd(action.precondition.as_ref().unwrap())
}

fn action_effect(text: &str) -> String {
    let source = format!("(define (domain d) (:action a :parameters (?x) :effect {text}))");
    let parse = parse_domain(&source, FileId(0));
    if !parse.diagnostics.is_empty() {
        return format!("errors: {}", codes(&parse.diagnostics));
    }
    let action = parse.tree.action("a").unwrap();
    effect(action.effect.as_ref().unwrap())
}

fn check_gd(input: &str, expect: &str) {
    assert_eq!(precondition(input), expect, "input: {input}");
}

fn check_effect(input: &str, expect: &str) {
    assert_eq!(action_effect(input), expect, "input: {input}");
}

fn problem(text: &str) -> pddl_parse::Parse<Problem> {
    parse_problem(text, FileId(0))
}

fn check_init(input: &str, expect: &str) {
    let parse = problem(&format!("(define (problem p) (:domain d) (:init {input}))"));
    assert_eq!(codes(&parse.diagnostics), "", "input: {input}");
    assert_eq!(list(&parse.tree.init, init), expect, "input: {input}");
}

#[test]
fn goal_forms() {
    check_gd("(p ?x a)", "(p var:?x a)");
    check_gd("()", "and{}");
    check_gd("(and (p) (not (q ?x)))", "and{(p) not (q var:?x)}");
    check_gd("(or (p) (q))", "or{(p) (q)}");
    check_gd("(imply (p) (q))", "imply{(p) (q)}");
    check_gd("(exists (?z - t) (p ?z))", "exists[?z:t]{(p var:?z)}");
    check_gd(
        "(forall (?z ?w - (either a b)) (p ?z))",
        "forall[?z:either[a b] ?w:either[a b]]{(p var:?z)}",
    );
    check_gd("(AND (P ?X))", "and{(P var:?X)}");
}

#[test]
fn comparisons_and_equality() {
    check_gd("(< (f) 1)", "<(f:f, 1=1)");
    check_gd("(<= (f ?x) -3)", "<=(f:f[var:?x], -3=-3)");
    check_gd("(> (f) .5)", ">(f:f, .5=0.5)");
    check_gd("(>= (f) 1.50)", ">=(f:f, 1.50=1.5)");
    check_gd("(= (f) 1e3)", "=(f:f, 1e3=1000)");
    check_gd("(= ?x ?y)", "(= var:?x var:?y)");
    check_gd("(not (= ?x a))", "not (= var:?x a)");
    check_gd("(= (f ?x) (g ?y))", "=(f:f[var:?x], f:g[var:?y])");
}

#[test]
fn numeric_expressions() {
    check_gd("(> (+ (f) 1 2) 0)", ">([+ f:f 1=1 2=2], 0=0)");
    check_gd("(> (* 2 (f) 3.) 0)", ">([* 2=2 f:f 3.=3], 0=0)");
    check_gd("(> (- (f) (g)) 0)", ">([- f:f f:g], 0=0)");
    check_gd("(> (- (f)) 0)", ">(neg(f:f), 0=0)");
    check_gd("(> (/ (f) 2) 0)", ">([/ f:f 2=2], 0=0)");
    check_gd("(> (- 1 2 3) 0)", "errors: wrong-operand-count");
    check_gd("(> (/ 1) 0)", "errors: wrong-operand-count");
    check_gd("(> (+ 1) 0)", "errors: single-operand");
}

#[test]
fn a_one_operand_sum_as_rosplan_writes_it_is_its_operand_with_a_warning() {
    let source = "(define (problem p) (:domain d) (:init (= (driven) 0))
        (:metric minimize (+ (+ (* 2 (total-time)) (* 1 (driven))))))";
    let parse = problem(source);
    assert_eq!(codes(&parse.diagnostics), "single-operand");
    assert!(!parse.has_errors());
    let metric = parse.tree.metric.as_ref().expect("a metric");
    let printed = pddl_parse::print_problem(&parse.tree);
    assert!(
        printed.contains("(:metric minimize (+ (* 2 total-time) (* 1 (driven))))"),
        "{printed}\n{metric:?}"
    );
}

#[test]
fn effect_forms() {
    check_effect("(p ?x)", "(p var:?x)");
    check_effect("()", "and{}");
    check_effect("(and (p) (not (q)))", "and{(p) del (q)}");
    check_effect("(forall (?y - t) (p ?y))", "forall[?y:t]{(p var:?y)}");
    check_effect("(when (q) (p))", "when{(q) => (p)}");
    check_effect("(assign (f ?x) 3)", "assign(f:f[var:?x], 3=3)");
    check_effect("(increase (total-cost) 1)", "increase(f:total-cost, 1=1)");
    check_effect("(decrease (f) (* 2 (g)))", "decrease(f:f, [* 2=2 f:g])");
    check_effect("(scale-up (f) 2)", "scale-up(f:f, 2=2)");
    check_effect("(scale-down (f) -0.5)", "scale-down(f:f, -0.5=-0.5)");
    check_effect(
        "(assign (loc ?x) ?x)",
        "assign-object(f:loc[var:?x], var:?x)",
    );
    check_effect(
        "(assign (loc ?x) undefined)",
        "assign-object(f:loc[var:?x], undefined)",
    );
    check_effect("(increase total-cost 1)", "increase(f:total-cost, 1=1)");
}

#[test]
fn predicates_functions_types_constants() {
    let text = "(define (domain d) (:requirements :typing :fluents)
  (:types Depot Truck - place Place - object)
  (:functions (fuel ?t - truck) - number (cap) (loc ?t - truck) - place (x) (y))
  (:constants c1 c2 - depot) ; after :functions
  (:predicates (at ?x - (either truck place) ?y) (free)))";
    let parse = parse_domain(text, FileId(0));
    assert_eq!(codes(&parse.diagnostics), "");
    let domain = parse.tree;
    assert_eq!(domain.name.text, "d");
    assert_eq!(
        list(&domain.requirements, |it| it.text.clone()),
        ":typing :fluents"
    );
    assert_eq!(typed(&domain.types), "Depot:place Truck:place Place:object");
    assert_eq!(typed(&domain.constants), "c1:depot c2:depot");
    let functions = list(&domain.functions, |it| {
        let ty = match &it.ty {
            FunctionType::Implicit => "implicit".to_owned(),
            FunctionType::Number(_) => "number".to_owned(),
            FunctionType::Object(t) => ty(t),
        };
        format!(
            "{}({})->{ty}",
            it.skeleton.name.text,
            typed(&it.skeleton.params)
        )
    });
    assert_eq!(
        functions,
        "fuel(?t:truck)->number cap()->place loc(?t:truck)->place x()->implicit y()->implicit"
    );
    let predicates = list(&domain.predicates, |it| {
        format!("{}({})", it.name.text, typed(&it.params))
    });
    assert_eq!(predicates, "at(?x:either[truck place] ?y) free()");
    let kinds: Vec<_> = domain.sections.iter().map(|it| it.kind).collect();
    assert_eq!(
        kinds,
        [
            SectionKind::Name,
            SectionKind::Requirements,
            SectionKind::Types,
            SectionKind::Functions,
            SectionKind::Constants,
            SectionKind::Predicates
        ]
    );
    let constants = domain.section(SectionKind::Constants).unwrap();
    assert_eq!(constants.trivia.trailing[0].text, "; after :functions");
}

#[test]
fn actions_without_precondition_or_requirements() {
    let text = "(define (domain d)
  ; (:requirements :strips)
  (:action a :parameters () :effect (p))
  (:action b :parameters (?x) :precondition (p) :effect (not (p))))";
    let parse = parse_domain(text, FileId(0));
    assert_eq!(codes(&parse.diagnostics), "");
    let actions: Vec<_> = parse.tree.actions().collect();
    assert_eq!(actions.len(), 2);
    assert!(actions[0].precondition.is_none());
    assert_eq!(
        actions[0].trivia.leading[0].text,
        "; (:requirements :strips)"
    );
    assert_eq!(typed(&actions[1].parameters), "?x");
    assert!(parse.tree.requirements.is_empty());
}

#[test]
fn durative_actions() {
    let text = "(define (domain d) (:requirements :durative-actions)
  (:durative-action move :parameters (?r - robot)
    :duration (and (>= ?duration 1) (<= ?duration (speed ?r)))
    :condition (and (at start (free ?r)) (over all (ok)) (at end (done)))
    :effect (and (at start (not (free ?r))) (at end (increase (dist) (* #t 2)))
                 (at end (at ?r home)))))";
    let parse = parse_domain(text, FileId(0));
    assert_eq!(codes(&parse.diagnostics), "");
    let Structure::Durative(action) = &parse.tree.structures[0] else {
        panic!("expected a durative action");
    };
    assert_eq!(
        gd(action.duration.as_ref().unwrap()),
        "and{>=(?duration, 1=1) <=(?duration, f:speed[var:?r])}"
    );
    assert_eq!(
        gd(action.condition.as_ref().unwrap()),
        "and{AtStart{(free var:?r)} OverAll{(ok)} AtEnd{(done)}}"
    );
    assert_eq!(
        effect(action.effect.as_ref().unwrap()),
        "and{AtStart{del (free var:?r)} AtEnd{increase(f:dist, [* #t 2=2])} AtEnd{(at var:?r home)}}"
    );
}

#[test]
fn derived_processes_events_constraints() {
    let text = "(define (domain d)
  (:derived (reach ?x) (or (at ?x) (exists (?y) (and (link ?y ?x) (reach ?y)))))
  (:process fill :parameters (?t) :precondition (on ?t) :effect (increase (level ?t) (* #t (rate))))
  (:event overflow :parameters (?t) :precondition (> (level ?t) 10) :effect (not (on ?t)))
  (:constraints (and (always (safe)) (sometime-before (a) (b)) (within 10 (done))
     (hold-during 1 5 (p)) (always-within 3 (p) (q)) (at-most-once (p)) (sometime (q))
     (sometime-after (p) (q)) (hold-after 2 (p)) (at end (q)))))";
    let parse = parse_domain(text, FileId(0));
    assert_eq!(codes(&parse.diagnostics), "");
    let domain = parse.tree;
    let Structure::Derived(derived) = &domain.structures[0] else {
        panic!("expected derived");
    };
    assert_eq!(derived.head.name.text, "reach");
    assert_eq!(
        gd(&derived.body),
        "or{(at var:?x) exists[?y]{and{(link var:?y var:?x) (reach var:?y)}}}"
    );
    let kinds: Vec<_> = domain
        .structures
        .iter()
        .filter_map(|it| match it {
            Structure::Action(action) => Some(action.kind),
            _ => None,
        })
        .collect();
    assert_eq!(kinds, [ActionKind::Process, ActionKind::Event]);
    assert_eq!(domain.actions().count(), 0);
    assert_eq!(
        gd(domain.constraints.as_ref().unwrap()),
        "and{always[]{(safe)} sometime-before[]{(a) (b)} within[10]{(done)} hold-during[1 5]{(p)} \
         always-within[3]{(p) (q)} at-most-once[]{(p)} sometime[]{(q)} sometime-after[]{(p) (q)} \
         hold-after[2]{(p)} at end[]{(q)}}"
    );
}

#[test]
fn preferences() {
    check_gd("(preference p1 (q))", "pref[p1]{(q)}");
    check_gd("(and (preference (q)))", "and{pref[]{(q)}}");
    let parse = problem(
        "(define (problem p) (:domain d) (:goal (preference g (q))) (:metric minimize (+ (total-cost) (* 2 (is-violated g)))))",
    );
    assert_eq!(codes(&parse.diagnostics), "");
    let metric = parse.tree.metric.unwrap();
    assert_eq!(metric.optimization, Optimization::Minimize);
    assert_eq!(
        expr(&metric.expr),
        "[+ f:total-cost [* 2=2 is-violated(g)]]"
    );
}

#[test]
fn init_elements() {
    check_init("(at t1 l1) (not (p))", "(at t1 l1) not (p)");
    check_init(
        "(= (fuel t1) -3.5) (= (cap) 10) (= (total-cost) 0)",
        "f:fuel[t1] := -3.5=-3.5 f:cap := 10=10 f:total-cost := 0=0",
    );
    check_init("(= (loc t1) depot)", "f:loc[t1] := obj depot");
    check_init(
        "(at 10 (open s)) (at 2.5 (not (open s)))",
        "at 10 (open s) at 2.5 not (open s)",
    );
}

#[test]
fn problem_sections() {
    let text = "(define (problem p1) (:domain Dom)
  (:requirements :typing)
  (:objects a b - Truck c)
  (:init (p a))
  (:goal (and (p b)))
  (:constraints (always (p a)))
  (:metric maximize (- (f)))
  )";
    let parse = problem(text);
    assert_eq!(codes(&parse.diagnostics), "");
    let problem = parse.tree;
    assert_eq!(
        (problem.name.text.as_str(), problem.domain.text.as_str()),
        ("p1", "Dom")
    );
    assert_eq!(typed(&problem.objects), "a:Truck b:Truck c");
    assert_eq!(gd(problem.goal.as_ref().unwrap()), "and{(p b)}");
    assert_eq!(gd(problem.constraints.as_ref().unwrap()), "always[]{(p a)}");
    let metric = problem.metric.unwrap();
    assert_eq!(
        (metric.optimization, expr(&metric.expr)),
        (Optimization::Maximize, "neg(f:f)".to_owned())
    );
    let metric = parse_problem(
        "(define (problem p) (:domain d) (:metric minimize total-time))",
        FileId(0),
    )
    .tree
    .metric
    .unwrap();
    assert_eq!(expr(&metric.expr), "total-time");
    let metric = parse_problem(
        "(define (problem p) (:domain d) (:metric minimize (+ (* 2 (total-time)) (total-cost))))",
        FileId(0),
    )
    .tree
    .metric
    .unwrap();
    assert_eq!(expr(&metric.expr), "[+ [* 2=2 total-time] f:total-cost]");
}

#[test]
fn parse_file_tells_domains_from_problems() {
    let domain = parse_file("(define (domain d))", FileId(0));
    assert!(matches!(domain.tree, Some(PddlFile::Domain(_))));
    let problem = parse_file("(define (problem p) (:domain d))", FileId(0));
    assert!(matches!(problem.tree, Some(PddlFile::Problem(_))));
    let neither = parse_file("(foo)", FileId(0));
    assert!(neither.tree.is_none());
    assert_eq!(codes(&neither.diagnostics), "expected-define");
    let wrong = parse_domain("(define (problem p) (:domain d))", FileId(0));
    assert_eq!(codes(&wrong.diagnostics), "wrong-file-kind");
}

#[test]
fn unknown_sections_are_errors_and_the_rest_still_parses() {
    let parse = parse_domain(
        "(define (domain d) (:foo bar) (:predicates (p)))",
        FileId(0),
    );
    assert_eq!(codes(&parse.diagnostics), "unknown-section");
    assert!(parse.has_errors());
    assert_eq!(parse.tree.predicates.len(), 1);
}

#[test]
fn a_broken_action_does_not_stop_the_next() {
    let text = "(define (domain d)
  (:action broken (:parameters) :effect (p))
  (:action fine :parameters () :effect (p)))";
    let parse = parse_domain(text, FileId(0));
    assert_eq!(codes(&parse.diagnostics), "expected-key");
    assert_eq!(
        parse.diagnostics[0].message,
        "expected `:parameters` after the action name, found `(`"
    );
    assert_eq!(
        parse.diagnostics[0].help.as_deref(),
        Some("write `(:action NAME :parameters (?x - type ...) :precondition GD :effect EFFECT)`")
    );
    let names: Vec<_> = parse
        .tree
        .actions()
        .map(|it| it.name.text.clone())
        .collect();
    assert_eq!(names, ["fine"]);
}

#[test]
fn every_broken_conjunct_is_reported() {
    assert_eq!(
        precondition("(and ?x (p) 3)"),
        "errors: expected-goal,expected-goal"
    );
}

#[test]
fn comments_attach_to_the_nearest_node() {
    let text = "; header
(define (domain d) ; after define
  ;; before predicates
  (:predicates
    (p) ; p trails
    ; q leads
    (q)
    ; dangling in predicates
  )
  (:action a :parameters (?x - t ; after param type
  )
    :precondition (and
      ; leads p
      (p) (> (f) ; inside comparison
        1))
    :effect (p))) ; after everything
; final";
    let parse = parse_domain(text, FileId(0));
    assert_eq!(codes(&parse.diagnostics), "");
    let domain = &parse.tree;
    let texts = |trivia: &Trivia| {
        (
            list(&trivia.leading, |it| it.text.clone()),
            list(&trivia.trailing, |it| it.text.clone()),
        )
    };
    assert_eq!(
        texts(&domain.trivia),
        ("; header".into(), "; after everything ; final".into())
    );
    let header = domain.section(SectionKind::Name).unwrap();
    assert_eq!(texts(&header.trivia), ("".into(), "; after define".into()));
    let predicates = domain.section(SectionKind::Predicates).unwrap();
    assert_eq!(
        texts(&predicates.trivia),
        (
            ";; before predicates".into(),
            "; dangling in predicates".into()
        )
    );
    assert_eq!(
        texts(&domain.predicates[0].trivia),
        ("".into(), "; p trails".into())
    );
    assert_eq!(
        texts(&domain.predicates[1].trivia),
        ("; q leads".into(), "".into())
    );
    let action = domain.actions().next().unwrap();
    assert_eq!(
        texts(&action.parameters[0].trivia),
        ("".into(), "; after param type".into())
    );
    let GdKind::And(parts) = &action.precondition.as_ref().unwrap().kind else {
        panic!("expected and");
    };
    assert_eq!(texts(&parts[0].trivia), ("; leads p".into(), "".into()));
    assert_eq!(
        texts(&parts[1].trivia),
        ("".into(), "; inside comparison".into())
    );
}

#[test]
fn numbers_keep_their_lexeme() {
    for (lexeme, value) in [
        ("-3", -3.0),
        (".5", 0.5),
        ("1.50", 1.5),
        ("1e3", 1000.0),
        ("3.", 3.0),
        ("-0.25", -0.25),
        ("+2", 2.0),
        ("2.5E-2", 0.025),
    ] {
        check_init(
            &format!("(= (f) {lexeme})"),
            &format!("f:f := {lexeme}={value}"),
        );
    }
    assert_eq!(lex_number("."), None);
    assert_eq!(lex_number("1e"), None);
    assert_eq!(lex_number("-"), None);
    assert_eq!(lex_number("inf"), None);
    assert_eq!(lex_number("1.2.3"), None);
}

fn nested(depth: usize) -> String {
    format!("{}{}", "(and ".repeat(depth), ")".repeat(depth))
}

#[test]
fn nesting_just_inside_the_limit_parses() {
    // `(define (domain d) (:action a :precondition GD))`: two lists enclose GD.
    let gd = nested(MAX_NESTING_DEPTH - 2);
    let text = format!("(define (domain d) (:action a :parameters () :precondition {gd}))");
    let parse = parse_domain(&text, FileId(0));
    assert_eq!(codes(&parse.diagnostics), "");
}

#[test]
fn nesting_just_outside_the_limit_is_reported() {
    let gd = nested(MAX_NESTING_DEPTH - 1);
    let text = format!("(define (domain d) (:action a :parameters () :precondition {gd}))");
    let parse = parse_domain(&text, FileId(0));
    assert_eq!(codes(&parse.diagnostics), "nesting-too-deep");
}

#[test]
fn hostile_nesting_gives_a_diagnostic_not_a_crash() {
    let text = "(".repeat(100_000);
    let parse = parse_file(&text, FileId(0));
    assert!(parse
        .diagnostics
        .iter()
        .any(|it| it.code == Code::NestingTooDeep));
    let text = format!(
        "(define (domain d) (:action a :parameters () :precondition {}))",
        nested(100_000)
    );
    let parse = parse_domain(&text, FileId(0));
    assert_eq!(codes(&parse.diagnostics), "nesting-too-deep");
}

#[test]
fn sexpr_layer_keeps_every_byte_accounted_for() {
    let text = "(défine ?x :k -1.5e3 #t)  ; café\n(b)";
    let (tree, diagnostics) = pddl_parse::sexpr::parse_sexprs(text, FileId(0));
    assert!(diagnostics.is_empty());
    let list = tree.roots().next().unwrap();
    let atoms: Vec<_> = list
        .children()
        .map(|it| format!("{}:{:?}", it.text(), it.atom_kind().unwrap()))
        .collect();
    assert_eq!(
        atoms,
        [
            "défine:Name",
            "?x:Variable",
            ":k:Keyword",
            "-1.5e3:Number",
            "#t:Name"
        ]
    );
    assert_eq!(tree.roots().count(), 2);
    let comment = tree.comments()[0];
    assert_eq!(
        &text[comment.start as usize..comment.end as usize],
        "; café"
    );
    assert_eq!(comment.owner, Some(list.idx()));
}

#[test]
fn syntax_errors_are_reported_not_panicked() {
    for text in [
        "",
        ")",
        "(define",
        "(define (domain d) ]",
        "\"",
        "(define (domain))",
        "(define (domain d) (:action))",
        "(define (problem p) (:init (= (f))))",
    ] {
        let parse = parse_file(text, FileId(0));
        assert!(parse.has_errors(), "no error for {text:?}");
    }
}

#[test]
fn a_bare_operator_is_not_a_fluent() {
    let text = "(define (domain d) (:functions (f)) (:action a :parameters () :precondition (> (f) -) :effect (increase (f) 1)))";
    let parse = parse_domain(text, FileId(0));
    assert_eq!(codes(&parse.diagnostics), "expected-expression");
    assert!(parse.diagnostics[0]
        .message
        .contains("the operator `-` outside a list"));
}

proptest::proptest! {
    #[test]
    fn number_lexer_agrees_with_std(text in "[+-]?[0-9]{0,4}(\\.[0-9]{0,4})?([eE][+-]?[0-9]{0,3})?") {
        let std = text.parse::<f64>().ok();
        proptest::prop_assert_eq!(lex_number(&text), std);
    }

    #[test]
    fn arbitrary_unicode_never_panics(text in "[()\\PC]{0,100}") {
        let _ = parse_file(&text, FileId(0));
    }

    #[test]
    fn every_comment_lands_in_the_tree(text in "[()a-z?:;= \\n.0-9-]{0,200}") {
        let parse = parse_domain(&text, FileId(0));
        let mut check = crate::corpus::TreeCheck::new(&text);
        check.domain(&parse.tree);
        proptest::prop_assert_eq!(check.n_comments, crate::corpus::count_comments(&text));
    }

    #[test]
    fn every_comment_lands_in_a_nearly_valid_tree(
        pieces in proptest::collection::vec(proptest::sample::select(PIECES), 0..80)
    ) {
        let text = format!("(define (domain d) {}", pieces.join(" "));
        let parse = parse_domain(&text, FileId(0));
        let mut check = crate::corpus::TreeCheck::new(&text);
        check.domain(&parse.tree);
        proptest::prop_assert!(check.problems.is_empty(), "{:?}", check.problems);
        proptest::prop_assert_eq!(check.n_comments, crate::corpus::count_comments(&text));
    }

    #[test]
    fn every_comment_lands_in_a_nearly_valid_problem(
        pieces in proptest::collection::vec(proptest::sample::select(PIECES), 0..80)
    ) {
        let text = format!("(define (problem p) (:domain d) {}", pieces.join(" "));
        let parse = parse_problem(&text, FileId(0));
        let mut check = crate::corpus::TreeCheck::new(&text);
        check.problem(&parse.tree);
        proptest::prop_assert!(check.problems.is_empty(), "{:?}", check.problems);
        proptest::prop_assert_eq!(check.n_comments, crate::corpus::count_comments(&text));
    }
}

/// Fragments that combine into plausible, often broken, PDDL.
const PIECES: &[&str] = &[
    "(",
    ")",
    "; note\n",
    "\n; own line\n",
    "(:predicates",
    "(p ?x - t)",
    "(q)",
    "(:types",
    "a b - t",
    "- (either t u)",
    "(:constants",
    "c1 c2 - t",
    "(:functions",
    "(f ?x) - number",
    "(:action a",
    "(:durative-action m",
    ":parameters",
    "(?x - t)",
    ":precondition",
    ":effect",
    ":duration",
    "(= ?duration 2)",
    ":condition",
    "(at start (p ?x))",
    "(and",
    "(not",
    "(p ?x)",
    "(> (f ?x) -1.5)",
    "(increase (f ?x) 2)",
    "(forall (?y) (p ?y))",
    "(when (q) (p ?x))",
    "(:objects",
    "o1 o2 - t",
    "(:init",
    "(= (f o1) 3)",
    "(at 2 (q))",
    "(:goal",
    "(:metric minimize (total-cost))",
    "?x",
    "3",
    ":bogus",
    "(:derived (r ?x) (p ?x))",
    "(:unknown 1)",
    "(:constraints (always (q)))",
];

proptest::proptest! {
    #[test]
    fn arbitrary_text_never_panics(text in "[()a-z?:;= \\n.0-9-]{0,200}") {
        let _ = parse_file(&text, FileId(0));
    }
}

#[test]
fn deepest_allowed_nesting_lowers_in_a_small_stack() {
    // Lowering recurses once per list level; deep files get a thread with a
    // big stack, so even a caller with a small stack survives the deepest
    // input the first level lets through.
    let gd = nested(MAX_NESTING_DEPTH - 2);
    let e = format!(
        "{}1{}",
        "(+ 1 ".repeat(MAX_NESTING_DEPTH - 3),
        ")".repeat(MAX_NESTING_DEPTH - 3)
    );
    let cases = [
        format!("(define (domain d) (:action a :parameters () :precondition {gd}))"),
        format!("(define (domain d) (:action a :parameters () :precondition (> {e} 0)))"),
        format!("(define (domain d) (:action a :parameters () :effect {gd}))"),
    ];
    for (idx, text) in cases.into_iter().enumerate() {
        let ok = std::thread::Builder::new()
            .stack_size(256 * 1024)
            .spawn(move || {
                let parse = parse_domain(&text, FileId(0));
                assert!(parse.diagnostics.is_empty(), "{:?}", parse.diagnostics);
            })
            .unwrap()
            .join()
            .is_ok();
        assert!(ok, "case {idx} failed on a 256 KB stack");
    }
}

#[test]
fn keywords_and_names_are_case_insensitive_and_keep_their_spelling() {
    let text = "(DEFINE (DOMAIN Dom) (:Requirements :STRIPS)
  (:PREDICATES (P ?X))
  (:ACTION Act :PARAMETERS (?X) :PRECONDITION (AND (P ?X) (NOT (= ?X ?X)))
     :EFFECT (AND (NOT (P ?X)) (INCREASE (TOTAL-COST) 1))))";
    let parse = parse_domain(text, FileId(0));
    assert_eq!(codes(&parse.diagnostics), "");
    let domain = parse.tree;
    assert_eq!(domain.name.text, "Dom");
    assert!(domain.has_requirement(":strips"));
    let action = domain.action("act").unwrap();
    assert_eq!(action.name.text, "Act");
    assert_eq!(
        gd(action.precondition.as_ref().unwrap()),
        "and{(P var:?X) not (= var:?X var:?X)}"
    );
    assert_eq!(
        effect(action.effect.as_ref().unwrap()),
        "and{del (P var:?X) increase(f:TOTAL-COST, 1=1)}"
    );
}

#[test]
fn misplaced_sections_are_errors() {
    let parse = parse_problem(
        "(define (problem p) (:domain d) (:predicates (q)))",
        FileId(0),
    );
    assert_eq!(codes(&parse.diagnostics), "misplaced-section");
    let parse = parse_domain("(define (domain d) (:objects a))", FileId(0));
    assert_eq!(codes(&parse.diagnostics), "misplaced-section");
}
