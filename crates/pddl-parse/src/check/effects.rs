//! `conflicting-effects`: one action writing one fluent twice where the
//! writes do not commute (an `assign` and any other write), in the same
//! happening. Every instance of such an action fails, as VAL and our
//! validator judge a step that does it, so it is the domain's mistake.
//!
//! Only writes whose arguments are written identically are certain to
//! meet; `(assign (f ?a) 1) (assign (f ?b) 2)` collides only where `?a`
//! and `?b` name one object, and the planner drops just those instances.

use crate::ast::{AssignOp, Effect, EffectKind, FluentTerm, Name, Term, TimeSpec};
use crate::diagnostic::{Code, Diagnostic};

/// Reports the conflicting unconditional writes of one action's effect.
pub(super) fn conflicting_writes(owner: &str, effect: &Effect, out: &mut Vec<Diagnostic>) {
    let mut writes: Vec<(Option<TimeSpec>, AssignOp, &FluentTerm)> = Vec::new();
    collect(effect, None, &mut writes);
    for (idx, (time, op, target)) in writes.iter().enumerate() {
        let earlier = writes[..idx].iter().find(|(other_time, other_op, other)| {
            other_time == time
                && (*op == AssignOp::Assign || *other_op == AssignOp::Assign)
                && same_fluent(target, other)
        });
        if let Some((_, _, first)) = earlier {
            out.push(
                Diagnostic::error(
                    Code::ConflictingEffects,
                    target.span,
                    format!(
                        "{owner} writes `{}` twice and assigns it at least once, expected one `assign` or only `increase`/`decrease` of a fluent in one effect",
                        fluent_text(target)
                    ),
                )
                .with_label("written again")
                .with_secondary(first.span, "first written here")
                .with_note("VAL and our validator reject any step that writes a fluent twice with an `assign` among the writes, so no step of this action can be applied"),
            );
        }
    }
}

/// The numeric writes outside `when` and `forall` (which apply to some
/// instances only), with the happening they belong to.
fn collect<'a>(
    effect: &'a Effect,
    time: Option<TimeSpec>,
    out: &mut Vec<(Option<TimeSpec>, AssignOp, &'a FluentTerm)>,
) {
    match &effect.kind {
        EffectKind::And(parts) => {
            for part in parts {
                collect(part, time, out);
            }
        }
        EffectKind::Timed(spec, body) => collect(body, Some(*spec), out),
        EffectKind::Assign(op, target, _) => out.push((time, *op, target)),
        EffectKind::Add(_)
        | EffectKind::Delete(_)
        | EffectKind::Forall(..)
        | EffectKind::When(..)
        | EffectKind::AssignObject(..) => {}
    }
}

fn same_fluent(left: &FluentTerm, right: &FluentTerm) -> bool {
    left.function.is(&right.function.text)
        && left.args.len() == right.args.len()
        && left.args.iter().zip(&right.args).all(|(a, b)| {
            matches!(
                (a, b),
                (Term::Name(_), Term::Name(_)) | (Term::Variable(_), Term::Variable(_))
            ) && term_name(a).is(&term_name(b).text)
        })
}

fn term_name(term: &Term) -> &Name {
    match term {
        Term::Name(name) | Term::Variable(name) => name,
    }
}

fn fluent_text(fluent: &FluentTerm) -> String {
    let mut res = format!("({}", fluent.function.text);
    for arg in &fluent.args {
        let (Term::Name(name) | Term::Variable(name)) = arg;
        res.push(' ');
        res.push_str(&name.text);
    }
    res.push(')');
    res
}
