//! Names PDDL's grammar does not allow (`name-outside-grammar`, a warning):
//! a name is a letter followed by letters, digits, `-` and `_`. Our parser
//! reads any atom as a name, as most planners do, but VAL's lexer does not:
//! given `open-5-9.01` as a problem's name it crashed (SIGSEGV) on our
//! corpus, and other tools split such names. Variables (`?x`) are not
//! checked: their `?` is the grammar's, and what follows is rarely odd.

use crate::ast::{Domain, Name, Problem, Structure, TypedName};
use crate::code::Code;
use crate::diagnostic::Diagnostic;

/// Whether `text` is a name by PDDL's grammar.
fn in_grammar(text: &str) -> bool {
    let mut chars = text.chars();
    chars.next().is_some_and(|it| it.is_ascii_alphabetic())
        && chars.all(|it| it.is_ascii_alphanumeric() || it == '-' || it == '_')
}

fn check_name(name: &Name, what: &str, out: &mut Vec<Diagnostic>) {
    // An empty name is a parse error reported where it is missing.
    if name.text.is_empty() || in_grammar(&name.text) {
        return;
    }
    out.push(
        Diagnostic::warning(
            Code::NameOutsideGrammar,
            name.span,
            format!(
                "{what} `{}` is not a PDDL name, expected a letter followed by letters, digits, `-` or `_`",
                name.text
            ),
        )
        .with_label("outside the grammar")
        .with_note("this planner reads it; VAL and other planners may not"),
    );
}

fn check_typed(list: &[TypedName], what: &str, out: &mut Vec<Diagnostic>) {
    for entry in list {
        check_name(&entry.name, what, out);
    }
}

/// The names a domain declares: its own, types, constants, predicates,
/// functions and structures.
pub(super) fn domain_names(domain: &Domain, out: &mut Vec<Diagnostic>) {
    check_name(&domain.name, "domain", out);
    check_typed(&domain.types, "type", out);
    check_typed(&domain.constants, "constant", out);
    for predicate in &domain.predicates {
        check_name(&predicate.name, "predicate", out);
    }
    for function in &domain.functions {
        check_name(&function.skeleton.name, "function", out);
    }
    for structure in &domain.structures {
        match structure {
            Structure::Action(action) => check_name(&action.name, "action", out),
            Structure::Durative(action) => check_name(&action.name, "action", out),
            // Its head is a predicate declared in `:predicates`, checked there.
            Structure::Derived(_) => {}
        }
    }
}

/// The names a problem declares: its own and its objects.
pub(super) fn problem_names(problem: &Problem, out: &mut Vec<Diagnostic>) {
    check_name(&problem.name, "problem", out);
    check_typed(&problem.objects, "object", out);
}

#[cfg(test)]
mod tests {
    use super::in_grammar;

    #[test]
    fn names_follow_the_grammar() {
        for name in ["a", "open-5-9-01", "truck_1", "X9"] {
            assert!(in_grammar(name), "{name}");
        }
        for name in ["open-5-9.01", "1st", "-a", "a.b", "café", "a@b"] {
            assert!(!in_grammar(name), "{name}");
        }
    }
}
