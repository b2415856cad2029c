//! A small PDDL printer for the validator's messages: conditions and
//! expressions on one line, with bound variables replaced by their objects
//! so that a message names the ground instance that failed.
//!
//! Kept private to the validator; `pddl_parse::print` is the canonical
//! printer for whole files.

use std::fmt;

use pddl_parse::ast::{self, GdKind, NumExprKind};

use super::world::Bindings;

/// A condition on one line.
pub(crate) fn gd(gd: &ast::Gd, bindings: &Bindings) -> String {
    let mut out = String::new();
    write_gd(&mut out, gd, bindings);
    out
}

/// `at start`, `over all` or `at end`.
pub(crate) fn time_spec(spec: ast::TimeSpec) -> &'static str {
    match spec {
        ast::TimeSpec::AtStart => "at start",
        ast::TimeSpec::AtEnd => "at end",
        ast::TimeSpec::OverAll => "over all",
    }
}

/// Items separated by `; `, as messages list failures.
pub(crate) fn joined<T: fmt::Display>(items: &[T]) -> String {
    let texts: Vec<String> = items.iter().map(ToString::to_string).collect();
    texts.join("; ")
}

/// A numeric expression on one line.
pub(crate) fn num_expr(expr: &ast::NumExpr, bindings: &Bindings) -> String {
    let mut out = String::new();
    write_num(&mut out, expr, bindings);
    out
}

fn write_gd(out: &mut String, gd: &ast::Gd, bindings: &Bindings) {
    match &gd.kind {
        GdKind::Atom(atom) => write_application(out, &atom.predicate.text, &atom.args, bindings),
        GdKind::Not(inner) => write_list(out, "not", |out| write_gd(out, inner, bindings)),
        GdKind::And(parts) => write_gd_list(out, "and", parts, bindings),
        GdKind::Or(parts) => write_gd_list(out, "or", parts, bindings),
        GdKind::Imply(antecedent, consequent) => write_list(out, "imply", |out| {
            write_gd(out, antecedent, bindings);
            out.push(' ');
            write_gd(out, consequent, bindings);
        }),
        GdKind::Exists(variables, body) => {
            write_quantified(out, "exists", variables, body, bindings)
        }
        GdKind::Forall(variables, body) => {
            write_quantified(out, "forall", variables, body, bindings)
        }
        GdKind::Compare(op, lhs, rhs) => write_list(out, op.symbol(), |out| {
            write_num(out, lhs, bindings);
            out.push(' ');
            write_num(out, rhs, bindings);
        }),
        GdKind::Preference(name, inner) => write_list(out, "preference", |out| {
            if let Some(name) = name {
                out.push_str(&name.text);
                out.push(' ');
            }
            write_gd(out, inner, bindings);
        }),
        GdKind::Timed(spec, inner) => {
            write_list(out, time_spec(*spec), |out| write_gd(out, inner, bindings));
        }
        GdKind::Modal(op, numbers, parts) => write_list(out, op.keyword(), |out| {
            let mut first = true;
            for number in numbers {
                if !first {
                    out.push(' ');
                }
                first = false;
                out.push_str(&number.lexeme);
            }
            for part in parts {
                if !first {
                    out.push(' ');
                }
                first = false;
                write_gd(out, part, bindings);
            }
        }),
    }
}

fn write_gd_list(out: &mut String, keyword: &str, parts: &[ast::Gd], bindings: &Bindings) {
    write_list(out, keyword, |out| {
        for (idx, part) in parts.iter().enumerate() {
            if idx > 0 {
                out.push(' ');
            }
            write_gd(out, part, bindings);
        }
    });
}

fn write_quantified(
    out: &mut String,
    keyword: &str,
    variables: &[ast::TypedName],
    body: &ast::Gd,
    bindings: &Bindings,
) {
    write_list(out, keyword, |out| {
        out.push('(');
        for (idx, variable) in variables.iter().enumerate() {
            if idx > 0 {
                out.push(' ');
            }
            out.push_str(&variable.name.text);
            if let Some(ty) = &variable.ty {
                out.push_str(" - ");
                out.push_str(&super::world::print_type(Some(ty)));
            }
        }
        out.push_str(") ");
        write_gd(out, body, bindings);
    });
}

fn write_num(out: &mut String, expr: &ast::NumExpr, bindings: &Bindings) {
    match &expr.kind {
        NumExprKind::Number(number) => out.push_str(&number.lexeme),
        NumExprKind::Fluent(fluent) => {
            write_application(out, &fluent.function.text, &fluent.args, bindings)
        }
        NumExprKind::Op(op, operands) => write_list(out, op.symbol(), |out| {
            for (idx, operand) in operands.iter().enumerate() {
                if idx > 0 {
                    out.push(' ');
                }
                write_num(out, operand, bindings);
            }
        }),
        NumExprKind::Neg(inner) => write_list(out, "-", |out| write_num(out, inner, bindings)),
        NumExprKind::Duration(_) => out.push_str("?duration"),
        NumExprKind::TimeSharp(_) => out.push_str("#t"),
        NumExprKind::TotalTime(_) => out.push_str("total-time"),
        NumExprKind::IsViolated(name) => {
            write_list(out, "is-violated", |out| out.push_str(&name.text))
        }
    }
}

/// `(name t1 ... tn)` with bound variables replaced.
pub(crate) fn write_application(
    out: &mut String,
    name: &str,
    args: &[ast::Term],
    bindings: &Bindings,
) {
    out.push('(');
    out.push_str(name);
    for arg in args {
        out.push(' ');
        out.push_str(&term(arg, bindings));
    }
    out.push(')');
}

fn term(term: &ast::Term, bindings: &Bindings) -> String {
    match term {
        ast::Term::Name(name) => name.text.clone(),
        ast::Term::Variable(name) => bindings
            .get(&name.key())
            .map_or_else(|| name.text.clone(), str::to_string),
    }
}

fn write_list(out: &mut String, head: &str, body: impl FnOnce(&mut String)) {
    let mut inner = String::new();
    body(&mut inner);
    out.push('(');
    out.push_str(head);
    if !inner.is_empty() {
        out.push(' ');
        out.push_str(&inner);
    }
    out.push(')');
}

/// A computed value: integers without a fraction, other values rounded to
/// six decimals so that `0.1 + 0.2` reads as `0.3`.
pub(crate) fn value(value: f64) -> String {
    let rounded = (value * 1e6).round() / 1e6;
    if rounded.is_finite() {
        ast::format_number(rounded)
    } else {
        format!("{value}")
    }
}
