//! Span-preserving edits: every case snapshots input, operations and the
//! preserving output, and checks that both outputs reparse to the edited
//! tree.

use pddl_parse::ast::CompOp;
use pddl_parse::edit::{self, DomainEdit, EditError, NodePath, NodeRef, ProblemEdit};
use pddl_parse::visit::eq_ignoring_layout;
use pddl_parse::{parse_domain, parse_problem, FileId};

const KITCHEN: &str = "\
; The kitchen case study (grip only).
(define (domain nao-kitchen)
  (:requirements :typing :fluents)
  (:types robot gripper location - object)
  (:predicates
    (at ?r - robot ?l - location)
    (free ?g - gripper))
  (:functions
    (dist_to ?a ?b - location)
    (mindis ?g - gripper)
    (maxdis ?g - gripper))

  ;; Grip an object within reach.
  (:action grip
    :parameters (?r - robot ?g - gripper ?from ?to - location)
    :precondition (and
        (at ?r ?from)   ; the robot stands here
        (free ?g)
        (<= (dist_to ?from ?to) 27)
        (>= (dist_to ?from ?to) (mindis ?g)))
    :effect (not (free ?g)))

  (:action goto
    :parameters (?r - robot ?from ?to - location)
    :precondition (at ?r ?from)
    :effect (and (at ?r ?to) (not (at ?r ?from))))

  (:action wave
    :parameters (?r - robot)
    :effect (free ?r))
)
";

const KITCHEN_PROBLEM: &str = "\
(define (problem p01) (:domain nao-kitchen)
  (:objects nao - robot grp - gripper table shelf - location)
  (:init
    (at nao table)
    (free grp)
    ;; measured on the real robot
    (= (maxdis grp) 27)   ; cm
    (= (mindis grp) 3.50)
    (= (dist_to table shelf) 20))
  (:goal (not (free grp))))
";

/// Runs `ops` on a domain editor over `input`, checks both outputs reparse
/// to the edited tree, and returns the snapshot text.
fn check_domain(input: &str, label: &str, ops: impl FnOnce(&mut DomainEdit)) -> String {
    let mut editor = DomainEdit::parse(input).expect("the input parses");
    ops(&mut editor);
    let preserving = editor.to_preserving();
    for (what, text) in [
        ("preserving", &preserving),
        ("canonical", &editor.to_canonical()),
    ] {
        let parse = parse_domain(text, FileId(0));
        assert!(
            !parse.has_errors(),
            "{what} output has errors: {:?}\n{text}",
            parse.diagnostics
        );
        assert!(
            eq_ignoring_layout(&parse.tree, editor.tree()),
            "{what} output does not reparse to the edited tree\n{text}"
        );
    }
    format!("--- ops\n{label}\n--- preserving output\n{preserving}")
}

fn check_problem(input: &str, label: &str, ops: impl FnOnce(&mut ProblemEdit)) -> String {
    let mut editor = ProblemEdit::parse(input).expect("the input parses");
    ops(&mut editor);
    let preserving = editor.to_preserving();
    for (what, text) in [
        ("preserving", &preserving),
        ("canonical", &editor.to_canonical()),
    ] {
        let parse = parse_problem(text, FileId(0));
        assert!(
            !parse.has_errors(),
            "{what} output has errors: {:?}\n{text}",
            parse.diagnostics
        );
        assert!(
            eq_ignoring_layout(&parse.tree, editor.tree()),
            "{what} output does not reparse to the edited tree\n{text}"
        );
    }
    format!("--- ops\n{label}\n--- preserving output\n{preserving}")
}

/// The path of the comparison `template` in the precondition of `action`.
fn find(editor: &DomainEdit, action: &str, template: &str) -> NodePath {
    let template = edit::gd(template).unwrap();
    editor
        .find_in_precondition(action, |node| node.is_gd(&template))
        .unwrap()
}

/// Lines of `after` that differ from `before`, assuming equal line counts
/// around the change (a cheap check that only the edited spot changed).
fn changed_lines(before: &str, after: &str) -> Vec<String> {
    let before: Vec<&str> = before.lines().collect();
    after
        .lines()
        .filter(|line| !before.contains(line))
        .map(str::to_string)
        .collect()
}

#[test]
fn set_init_fluent_changes_only_the_number() {
    let out = check_problem(KITCHEN_PROBLEM, "set_init_fluent(maxdis grp, 23)", |it| {
        it.set_init_fluent("maxdis", &["grp"], 23.0).unwrap();
    });
    assert_eq!(
        changed_lines(KITCHEN_PROBLEM, &out),
        [
            "--- ops",
            "set_init_fluent(maxdis grp, 23)",
            "--- preserving output",
            "    (= (maxdis grp) 23)   ; cm"
        ]
    );
    insta::assert_snapshot!(out);
}

#[test]
fn set_init_fluent_matches_case_insensitively_and_twice() {
    let out = check_problem(KITCHEN_PROBLEM, "set MinDis GRP 2.25, then 4", |it| {
        it.set_init_fluent("MinDis", &["GRP"], 2.25).unwrap();
        it.set_init_fluent("mindis", &["grp"], 4.0).unwrap();
    });
    insta::assert_snapshot!(out);
}

#[test]
fn set_init_fluent_absent_is_an_error_or_added() {
    let mut editor = ProblemEdit::parse(KITCHEN_PROBLEM).unwrap();
    assert_eq!(
        editor.set_init_fluent("maxdis", &["nao"], 1.0),
        Err(EditError::NoSuchFluent("(maxdis nao)".into()))
    );
    assert_eq!(
        editor.add_init_fluent("maxdis", &["grp"], 1.0),
        Err(EditError::DuplicateFluent("(maxdis grp)".into()))
    );
    let out = check_problem(KITCHEN_PROBLEM, "set_or_add(maxhwangle grp, 45)", |it| {
        it.set_or_add_init_fluent("maxhwangle", &["grp"], 45.0)
            .unwrap();
    });
    insta::assert_snapshot!(out);
}

#[test]
fn add_init_facts_indented_like_neighbours() {
    let out = check_problem(
        KITCHEN_PROBLEM,
        "add (at nao shelf), (= (dist_to shelf table) 20)",
        |it| {
            it.add_init_fact("at", &["nao", "shelf"]);
            it.add_init_fluent("dist_to", &["shelf", "table"], 20.0)
                .unwrap();
        },
    );
    insta::assert_snapshot!(out);
}

#[test]
fn add_init_fact_to_a_one_line_init() {
    let input =
        "(define (problem p) (:domain d) (:objects a b)\n  (:init (p a) (p b))\n  (:goal (p a)))\n";
    let out = check_problem(input, "add (q a)", |it| it.add_init_fact("q", &["a"]));
    assert!(out.contains("(:init (p a) (p b) (q a))"), "{out}");
}

#[test]
fn add_init_fact_to_a_problem_without_init() {
    let input = "(define (problem p) (:domain d)\n  (:objects a)\n  (:goal (p a)))\n";
    let out = check_problem(input, "add (p a), then (q a)", |it| {
        it.add_init_fact("p", &["a"]);
        it.add_init_fact("q", &["a"]);
    });
    insta::assert_snapshot!(out);
}

#[test]
fn add_init_fact_after_a_trailing_comment() {
    let input = "(define (problem p) (:domain d)\n  (:init (p a) ; last\n  )\n  (:goal (p a)))\n";
    let out = check_problem(input, "add (q a)", |it| it.add_init_fact("q", &["a"]));
    insta::assert_snapshot!(out);
}

#[test]
fn replace_a_number_in_a_comparison() {
    let out = check_domain(
        KITCHEN,
        "grip: (<= (dist_to ?from ?to) 27): 27 -> 23",
        |it| {
            let comparison = find(it, "grip", "(<= (dist_to ?from ?to) 27)");
            let mut number = comparison.clone();
            number.0.push(1);
            assert!(it.node("grip", &number).unwrap().is_number(27.0));
            it.set_number("grip", &number, 23.0).unwrap();
        },
    );
    assert_eq!(
        changed_lines(KITCHEN, &out)[3..],
        ["        (<= (dist_to ?from ?to) 23)"]
    );
    insta::assert_snapshot!(out);
}

#[test]
fn replace_a_fluent_with_a_number_and_again() {
    let out = check_domain(
        KITCHEN,
        "grip: (mindis ?g) -> 5, then -> (+ 5 (mindis ?g))",
        |it| {
            let fluent = it
                .find_in_precondition("grip", |node| node.is_fluent("mindis"))
                .unwrap();
            it.set_number("grip", &fluent, 5.0).unwrap();
            let sum = edit::num_expr("(+ 5 (mindis ?g))").unwrap();
            it.replace_num_expr("grip", &fluent, sum).unwrap();
        },
    );
    insta::assert_snapshot!(out);
}

#[test]
fn replace_a_whole_comparison() {
    let out = check_domain(KITCHEN, "grip: replace (<= ... 27) by (< ... 30)", |it| {
        let path = it
            .find_in_precondition("grip", |node| {
                matches!(node, NodeRef::Gd(gd) if matches!(gd.kind, pddl_parse::ast::GdKind::Compare(CompOp::Le, ..)))
            })
            .unwrap();
        it.replace_gd(
            "grip",
            &path,
            edit::gd("(< (dist_to ?from ?to) 30)").unwrap(),
        )
        .unwrap();
    });
    insta::assert_snapshot!(out);
}

#[test]
fn add_a_conjunct_to_an_and() {
    let out = check_domain(
        KITCHEN,
        "grip: add (<= (dist_to ?from ?to) (maxdis ?g)), then (at ?r ?to)",
        |it| {
            it.add_precondition(
                "grip",
                edit::gd("(<= (dist_to ?from ?to) (maxdis ?g))").unwrap(),
            )
            .unwrap();
            it.add_precondition("grip", edit::gd("(at ?r ?to)").unwrap())
                .unwrap();
        },
    );
    insta::assert_snapshot!(out);
}

#[test]
fn add_a_conjunct_wraps_a_single_precondition() {
    let out = check_domain(KITCHEN, "goto: add (free ?r), then (at ?r ?to)", |it| {
        it.add_precondition("goto", edit::gd("(free ?r)").unwrap())
            .unwrap();
        it.add_precondition("goto", edit::gd("(at ?r ?to)").unwrap())
            .unwrap();
    });
    insta::assert_snapshot!(out);
}

#[test]
fn add_a_precondition_where_there_is_none() {
    let out = check_domain(KITCHEN, "wave: add (free ?r)", |it| {
        it.add_precondition("wave", edit::gd("(free ?r)").unwrap())
            .unwrap();
    });
    insta::assert_snapshot!(out);
}

#[test]
fn add_a_conjunct_to_an_empty_precondition() {
    let input = "(define (domain d)\n  (:predicates (p))\n  (:action a\n    :parameters ()\n    :precondition ()\n    :effect (p)))\n";
    let out = check_domain(input, "a: add (p)", |it| {
        it.add_precondition("a", edit::gd("(p)").unwrap()).unwrap();
    });
    assert!(out.contains(":precondition (and (p))"), "{out}");
}

#[test]
fn remove_conjuncts() {
    let out = check_domain(
        KITCHEN,
        "grip: remove (at ?r ?from) (with its comment) and (free ?g)",
        |it| {
            let at = edit::gd("(at ?r ?from)").unwrap();
            it.remove_precondition("grip", |gd| NodeRef::Gd(gd).is_gd(&at))
                .unwrap();
            let free = edit::gd("(free ?g)").unwrap();
            it.remove_precondition("grip", |gd| NodeRef::Gd(gd).is_gd(&free))
                .unwrap();
        },
    );
    insta::assert_snapshot!(out);
}

#[test]
fn remove_an_added_conjunct_and_the_last_one() {
    let out = check_domain(
        KITCHEN,
        "grip: add (at ?r ?to), remove it, remove (>= ...)",
        |it| {
            let added = edit::gd("(at ?r ?to)").unwrap();
            it.add_precondition("grip", added.clone()).unwrap();
            it.remove_precondition("grip", |gd| NodeRef::Gd(gd).is_gd(&added))
                .unwrap();
            it.remove_precondition("grip", |gd| {
                matches!(gd.kind, pddl_parse::ast::GdKind::Compare(CompOp::Ge, ..))
            })
            .unwrap();
        },
    );
    insta::assert_snapshot!(out);
}

#[test]
fn remove_a_single_precondition_leaves_an_empty_and() {
    let out = check_domain(KITCHEN, "goto: remove (at ?r ?from)", |it| {
        it.remove_precondition("goto", |_| true).unwrap();
    });
    assert!(out.contains(":precondition (and)"), "{out}");
}

#[test]
fn edits_inside_a_wrapped_precondition() {
    let out = check_domain(
        KITCHEN,
        "goto: add (free ?r), then remove (at ?r ?from)",
        |it| {
            it.add_precondition("goto", edit::gd("(free ?r)").unwrap())
                .unwrap();
            let at = edit::gd("(at ?r ?from)").unwrap();
            it.remove_precondition("goto", |gd| NodeRef::Gd(gd).is_gd(&at))
                .unwrap();
        },
    );
    insta::assert_snapshot!(out);
}

#[test]
fn errors_name_what_is_missing() {
    let mut editor = DomainEdit::parse(KITCHEN).unwrap();
    let conjunct = edit::gd("(free ?r)").unwrap();
    assert_eq!(
        editor.add_precondition("jump", conjunct),
        Err(EditError::NoSuchAction("jump".into()))
    );
    assert_eq!(
        editor.find_in_precondition("wave", |_| true),
        Err(EditError::NoPrecondition("wave".into()))
    );
    assert_eq!(
        editor.find_in_precondition("grip", |node| node.is_number(99.0)),
        Err(EditError::NodeNotFound("grip".into()))
    );
    let path = NodePath(vec![0]);
    assert_eq!(
        editor.set_number("grip", &path, 1.0),
        Err(EditError::WrongNodeKind {
            action: "grip".into(),
            path: path.clone(),
            expected: "numeric expression"
        })
    );
    assert!(matches!(
        editor.set_number("grip", &NodePath(vec![9]), 1.0),
        Err(EditError::NoSuchPath { .. })
    ));
    assert!(matches!(
        edit::gd("(and"),
        Err(EditError::BadSnippet { .. })
    ));
    assert!(matches!(
        DomainEdit::parse("(define (domain"),
        Err(EditError::Parse { .. })
    ));
    // Nothing was changed by the failed operations.
    assert_eq!(editor.to_preserving(), KITCHEN);
}

#[test]
fn canonical_output_of_an_edited_domain() {
    let mut editor = DomainEdit::parse(KITCHEN).unwrap();
    let path = find(&editor, "grip", "(<= (dist_to ?from ?to) 27)");
    editor
        .replace_gd(
            "grip",
            &path,
            edit::gd("(<= (dist_to ?from ?to) (maxdis ?g))").unwrap(),
        )
        .unwrap();
    insta::assert_snapshot!(editor.to_canonical());
}

#[test]
fn edit_inside_an_appended_conjunct() {
    let out = check_domain(
        KITCHEN,
        "grip: add (<= (hwangle ?g) 30), set its 30 -> 25",
        |it| {
            it.add_precondition("grip", edit::gd("(<= (hwangle ?g) 30)").unwrap())
                .unwrap();
            let mut path = find(it, "grip", "(<= (hwangle ?g) 30)");
            path.0.push(1);
            it.set_number("grip", &path, 25.0).unwrap();
        },
    );
    assert!(
        out.contains("        (>= (dist_to ?from ?to) (mindis ?g))\n        (<= (hwangle ?g) 25))"),
        "{out}"
    );
}

#[test]
fn set_an_added_init_fluent_then_add_more() {
    let out = check_problem(
        KITCHEN_PROBLEM,
        "add (= (maxhwangle grp) 45), set it to 40, add (at grp shelf)",
        |it| {
            it.add_init_fluent("maxhwangle", &["grp"], 45.0).unwrap();
            it.set_init_fluent("maxhwangle", &["grp"], 40.0).unwrap();
            it.add_init_fact("at", &["grp", "shelf"]);
        },
    );
    insta::assert_snapshot!(out);
}

/// Every benchmark file survives a round of edits: each problem gets its
/// first fluents changed and a fact added, each domain action gets a number
/// replaced, a conjunct added and one removed. Both outputs must reparse to
/// the edited tree.
#[test]
fn benchmark_files_survive_edits() {
    let Some(root) = crate::corpus::benchmark_dir() else {
        return;
    };
    let mut n_edited = 0;
    for path in crate::corpus::pddl_files(&root) {
        let text = std::fs::read_to_string(&path).expect("benchmark files are UTF-8");
        let label = path.display().to_string();
        if path.file_name().is_some_and(|it| it == "domain.pddl") {
            check_domain(&text, &label, |editor| {
                let actions: Vec<String> = editor
                    .tree()
                    .actions()
                    .map(|it| it.name.text.clone())
                    .collect();
                for action in actions {
                    if let Ok(path) = editor.find_in_precondition(&action, |node| {
                        matches!(
                            node,
                            NodeRef::NumExpr(pddl_parse::ast::NumExpr {
                                kind: pddl_parse::ast::NumExprKind::Number(_),
                                ..
                            })
                        )
                    }) {
                        editor.set_number(&action, &path, 12.5).unwrap();
                        n_edited += 1;
                    }
                    editor
                        .add_precondition(&action, edit::gd("(>= 1 0)").unwrap())
                        .unwrap();
                    let _ = editor.remove_precondition(&action, |_| true);
                }
            });
        } else {
            check_problem(&text, &label, |editor| {
                let fluents: Vec<(String, Vec<String>)> = editor
                    .tree()
                    .init
                    .iter()
                    .filter_map(|it| match &it.kind {
                        pddl_parse::ast::InitKind::Assign(fluent, _) => Some((
                            fluent.function.text.clone(),
                            fluent
                                .args
                                .iter()
                                .map(|arg| arg.name().text.clone())
                                .collect(),
                        )),
                        _ => None,
                    })
                    .take(3)
                    .collect();
                for (function, args) in fluents {
                    let args: Vec<&str> = args.iter().map(String::as_str).collect();
                    editor.set_init_fluent(&function, &args, 23.0).unwrap();
                    n_edited += 1;
                }
                editor.add_init_fact("refined", &["by-adkra"]);
            });
        }
    }
    assert!(n_edited > 0);
}
