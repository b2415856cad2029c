//! Which part of a false condition is to blame, in PDDL with the values
//! that made it false.

use std::fmt;

use pddl_parse::ast::{self, CompOp, GdKind};

use super::eval::{self, EvalError, Truth};
use super::print;
use super::state::State;
use super::world::{Bindings, World};

/// One ground sub-condition that does not hold, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct FailedCondition {
    /// The sub-condition in PDDL, variables replaced by their objects, e.g.
    /// `(<= (dist_to wp2 wp1) (maxdis grp))`.
    pub condition: String,
    /// Why it is false, e.g. `26 > 23` or `(at nao wp1) is false`.
    pub reason: String,
}

impl fmt::Display for FailedCondition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "`{}`: {}", self.condition, self.reason)
    }
}

/// How many failing instances of one `forall` are listed before the rest
/// are summarised, to keep messages readable on big problems.
const MAX_LISTED_INSTANCES: usize = 5;

/// The failing parts of `gd`, which must not hold under `bindings`.
/// Conjunctions and universal quantifiers are opened up to their failing
/// members; other forms are reported whole.
pub(crate) fn failures(
    world: &World<'_>,
    state: &State,
    gd: &ast::Gd,
    bindings: &Bindings,
) -> Result<Vec<FailedCondition>, EvalError> {
    let mut res = Vec::new();
    collect(world, state, gd, bindings, &mut res)?;
    Ok(res)
}

fn collect(
    world: &World<'_>,
    state: &State,
    gd: &ast::Gd,
    bindings: &Bindings,
    out: &mut Vec<FailedCondition>,
) -> Result<(), EvalError> {
    let truth = eval::truth(world, state, gd, bindings)?;
    if truth.is_true() {
        return Ok(());
    }
    match &gd.kind {
        GdKind::And(parts) => {
            for part in parts {
                collect(world, state, part, bindings, out)?;
            }
        }
        GdKind::Forall(variables, body) => list_instances(
            &world.instantiations(variables, bindings),
            out,
            |instance, found| collect(world, state, body, instance, found),
            |n_more| FailedCondition {
                condition: print::gd(gd, bindings),
                reason: format!("{n_more} more instances fail"),
            },
        )?,
        // With the antecedent true, the consequent is what failed.
        GdKind::Imply(antecedent, consequent)
            if eval::truth(world, state, antecedent, bindings)?.is_true() =>
        {
            collect(world, state, consequent, bindings, out)?;
        }
        _ => out.push(FailedCondition {
            condition: print::gd(gd, bindings),
            reason: reason(state, gd, bindings, &truth)?,
        }),
    }
    Ok(())
}

/// Appends to `out` the failures, as `failures_of` finds them, of the
/// first [`MAX_LISTED_INSTANCES`] instances that have any, then
/// `summary(n)` when `n` more failing instances are left out.
pub(crate) fn list_instances<T, E>(
    instances: &[Bindings],
    out: &mut Vec<T>,
    mut failures_of: impl FnMut(&Bindings, &mut Vec<T>) -> Result<(), E>,
    summary: impl FnOnce(usize) -> T,
) -> Result<(), E> {
    let mut n_failing = 0;
    let mut found = Vec::new();
    for instance in instances {
        failures_of(instance, &mut found)?;
        if found.is_empty() {
            continue;
        }
        n_failing += 1;
        if n_failing <= MAX_LISTED_INSTANCES {
            out.append(&mut found);
        } else {
            found.clear();
        }
    }
    if n_failing > MAX_LISTED_INSTANCES {
        out.push(summary(n_failing - MAX_LISTED_INSTANCES));
    }
    Ok(())
}

fn reason(
    state: &State,
    gd: &ast::Gd,
    bindings: &Bindings,
    truth: &Truth,
) -> Result<String, EvalError> {
    if let Truth::Unknown(fluent) = truth {
        return Ok(format!("{fluent} is undefined"));
    }
    Ok(match &gd.kind {
        GdKind::Atom(atom) if atom.predicate.is("=") => "the objects differ".to_string(),
        GdKind::Atom(_) => "is false".to_string(),
        GdKind::Not(inner) => match &inner.kind {
            GdKind::Atom(atom) if atom.predicate.is("=") => "the objects are equal".to_string(),
            GdKind::Atom(_) => format!("{} is true", print::gd(inner, bindings)),
            GdKind::Compare(op, lhs, rhs) => {
                let (left, right) = values(state, lhs, rhs, bindings)?;
                format!(
                    "{} {} {}",
                    print::value(left),
                    op.symbol(),
                    print::value(right)
                )
            }
            _ => "the negated condition holds".to_string(),
        },
        GdKind::Compare(op, lhs, rhs) => {
            let (left, right) = values(state, lhs, rhs, bindings)?;
            format!(
                "{} {} {}",
                print::value(left),
                negated_symbol(*op),
                print::value(right)
            )
        }
        GdKind::Or(_) => "no alternative holds".to_string(),
        GdKind::Exists(..) => "no object satisfies it".to_string(),
        _ => "does not hold".to_string(),
    })
}

fn values(
    state: &State,
    lhs: &ast::NumExpr,
    rhs: &ast::NumExpr,
    bindings: &Bindings,
) -> Result<(f64, f64), EvalError> {
    Ok((
        eval::eval_num_expr(state, lhs, bindings)?,
        eval::eval_num_expr(state, rhs, bindings)?,
    ))
}

/// The relation that holds when `op` fails (beyond the tolerance).
fn negated_symbol(op: CompOp) -> &'static str {
    match op {
        CompOp::Lt => ">=",
        CompOp::Le => ">",
        CompOp::Eq => "!=",
        CompOp::Ge => "<",
        CompOp::Gt => "<=",
    }
}
