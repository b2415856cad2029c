//! The sequential compression of a ground durative action (temporally
//! simple planning): one operator that does what the action does when no
//! other action runs while it does. Its precondition is the `at start`
//! condition plus the `over all` and `at end` conditions as they read in
//! the state after the start effects (a fact the start adds holds, one it
//! deletes does not); its effects are the start effects followed by the
//! end effects (an end effect overrides a start effect on the same fact or
//! fluent; two increases add up).
//!
//! What this cannot express exactly is refused rather than approximated:
//! conditional start effects, a numeric `over all`/`at end` condition or an
//! end effect that reads a fluent the start changes, and two updates of one
//! fluent that do not compose into one.

use super::GroundError;
use crate::task::{Effects, Expr, FactId, NumEffect};
use pddl_parse::ast::AssignOp;
use pddl_parse::Span;

/// A condition with some facts known: `Some(true/false)` for a fact the
/// start effects set, `None` otherwise.
pub(super) fn known_fact(start: &Effects, fact: u32) -> Option<bool> {
    if start.add.contains(&FactId(fact)) {
        Some(true)
    } else if start.del.contains(&FactId(fact)) {
        Some(false)
    } else {
        None
    }
}

/// Whether `expr` reads a fluent the start effects write.
pub(super) fn reads_written(start: &Effects, expr: &Expr) -> bool {
    let mut read = Vec::new();
    expr.fluents(&mut read);
    read.iter()
        .any(|fluent| start.num.iter().any(|it| it.target == *fluent))
}

pub(super) fn refused(what: &str, span: Span) -> GroundError {
    GroundError::Unsupported {
        construct: format!("a durative action whose {what} (it cannot be compressed exactly)"),
        span,
    }
}

/// The start effects followed by the end effects, as one set of effects
/// applied at once.
pub(super) fn compose(start: &Effects, end: &Effects, span: Span) -> Result<Effects, GroundError> {
    let mut res = Effects::default();
    // Facts: the end's adds, the start's adds the end does not delete; both
    // deletes (an add of the same fact wins, as in any operator).
    res.add.extend(end.add.iter().copied());
    res.add
        .extend(start.add.iter().filter(|it| !end.del.contains(it)).copied());
    res.del.extend(end.del.iter().copied());
    res.del
        .extend(start.del.iter().filter(|it| !end.add.contains(it)).copied());
    for effect in &end.num {
        if reads_written(start, &effect.rhs) {
            return Err(refused("end effect reads a fluent its start changes", span));
        }
    }
    for effect in &start.num {
        match end.num.iter().find(|it| it.target == effect.target) {
            None => res.num.push(effect.clone()),
            Some(later) => match compose_updates(effect, later) {
                Some(merged) => res.num.push(merged),
                None => {
                    return Err(refused(
                        "start and end update one fluent in ways that do not compose",
                        span,
                    ))
                }
            },
        }
    }
    for effect in &end.num {
        if !start.num.iter().any(|it| it.target == effect.target) {
            res.num.push(effect.clone());
        }
    }
    Ok(res)
}

/// Every fact the start or the end writes, whether or not the composed
/// effect shows it: one changed and changed back, or added while it is
/// already required, has no net effect, yet another action that reads it
/// at the same time interferes (VAL's mutex rule), so the schedule must
/// see the write.
pub(super) fn touched(start: &Effects, end: &Effects) -> Vec<u32> {
    let mut res: Vec<u32> = [start, end]
        .into_iter()
        .flat_map(|effects| effects.add.iter().chain(&effects.del))
        .map(|it| it.0)
        .collect();
    res.sort_unstable();
    res.dedup();
    res
}

/// `first` then `second` on one fluent, as one update, when there is one.
fn compose_updates(first: &NumEffect, second: &NumEffect) -> Option<NumEffect> {
    let signed = |effect: &NumEffect| -> Option<Expr> {
        match effect.op {
            AssignOp::Increase => Some(effect.rhs.clone()),
            AssignOp::Decrease => Some(super::instantiate::scale(effect.rhs.clone(), -1.0)),
            _ => None,
        }
    };
    let sum = |a: Expr, b: Expr| super::instantiate::binary(pddl_parse::ast::ArithOp::Add, a, b);
    match (first.op, second.op) {
        // An assignment at the end wins.
        (_, AssignOp::Assign) => Some(second.clone()),
        (AssignOp::Assign, _) => Some(NumEffect {
            target: first.target,
            op: AssignOp::Assign,
            rhs: sum(first.rhs.clone(), signed(second)?),
        }),
        _ => Some(NumEffect {
            target: first.target,
            op: AssignOp::Increase,
            rhs: sum(signed(first)?, signed(second)?),
        }),
    }
}
