//! The numeric comparisons of a precondition and the fluents they read,
//! ground under an action's bindings.

use pddl_parse::ast::{self, GdKind, NumExprKind, Term};
use planner::trace::GroundAtom;
use planner::validate::Bindings;

/// The comparisons among a precondition's conjuncts ([`ast::Gd::conjuncts`]);
/// comparisons under `or`, `not` or quantifiers are not conjuncts and are
/// left out.
pub(crate) fn conjunct_comparisons(gd: &ast::Gd) -> Vec<&ast::Gd> {
    gd.conjuncts()
        .into_iter()
        .filter(|it| matches!(it.kind, GdKind::Compare(..)))
        .collect()
}

/// The ground fluents `expr` reads; fluents with an unbound variable are
/// skipped.
pub(crate) fn ground_fluents(expr: &ast::NumExpr, bindings: &Bindings) -> Vec<GroundAtom> {
    let mut res = Vec::new();
    fluents_into(expr, bindings, &mut res);
    res
}

fn fluents_into(expr: &ast::NumExpr, bindings: &Bindings, res: &mut Vec<GroundAtom>) {
    match &expr.kind {
        NumExprKind::Fluent(term) => {
            let args: Option<Vec<String>> = term
                .args
                .iter()
                .map(|arg| match arg {
                    Term::Name(name) => Some(name.key().into_owned()),
                    Term::Variable(name) => bindings.get(&name.key()).map(str::to_owned),
                })
                .collect();
            if let Some(key) =
                args.and_then(|args| GroundAtom::checked(&term.function.text, &args).ok())
            {
                if !res.contains(&key) {
                    res.push(key);
                }
            }
        }
        NumExprKind::Op(_, operands) => operands
            .iter()
            .for_each(|operand| fluents_into(operand, bindings, res)),
        NumExprKind::Neg(inner) => fluents_into(inner, bindings, res),
        _ => {}
    }
}
