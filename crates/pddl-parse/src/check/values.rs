//! Checks of numeric values: literals a 64-bit float cannot hold, `:init`
//! values that are not numbers, and functions whose value the planner
//! and the validator would have to make up.
//!
//! These are what the planner and the validator would otherwise meet
//! only while running: an infinite `:init` value stops grounding, an
//! action whose effect reads a function that never has a value is never
//! applicable, and an `increase` of a fluent `:init` leaves unset is read
//! VAL's way (from 0) although PDDL 2.1 calls it undefined. The checker
//! says so first, so every command gives the same verdict.

use std::collections::HashMap;

use crate::ast::{
    ArithOp, AssignOp, Domain, Effect, EffectKind, FluentTerm, Gd, GdKind, InitElement, InitKind,
    Name, NumExpr, NumExprKind, Number, Problem, Structure,
};
use crate::diagnostic::{Code, Diagnostic};
use crate::span::Span;

/// How much of a long literal a message quotes.
const QUOTED_PREFIX: usize = 16;

/// A literal as a message quotes it: whole when short, else its first
/// characters and its length, so a 400-digit number does not fill the
/// terminal.
pub(crate) fn quote_literal(text: &str) -> String {
    let n_chars = text.chars().count();
    if n_chars <= QUOTED_PREFIX + 8 {
        return format!("`{text}`");
    }
    let prefix: String = text.chars().take(QUOTED_PREFIX).collect();
    format!("`{prefix}…` ({n_chars} characters)")
}

/// `number-out-of-range` for a literal beyond the largest finite `f64`
/// (`1e400`, a 400-digit integer). Tiny literals (`1e-400`) round to 0,
/// which no comparison a modeller writes can tell apart, so they pass.
pub(super) fn number(number: &Number, out: &mut Vec<Diagnostic>) {
    // NaN is a lexeme the parser already refused (`lex_number`).
    if number.value.is_infinite() {
        out.push(
            Diagnostic::error(
                Code::NumberOutOfRange,
                number.span,
                format!(
                    "number {} is beyond the largest 64-bit float (about 1.8e308), expected a finite number",
                    quote_literal(&number.lexeme)
                ),
            )
            .with_label("not finite"),
        );
    }
}

/// Words PDDL gives a meaning wherever a name may stand: a type list
/// (`either`, `number`, `object`), an object-fluent value (`undefined`),
/// or a formula's head. Our planner reads objects so named, but VAL and
/// other planners may not.
const RESERVED: &[&str] = &[
    "and",
    "or",
    "not",
    "imply",
    "exists",
    "forall",
    "when",
    "either",
    "number",
    "object",
    "undefined",
    "total-time",
    "preference",
];

/// `reserved-name` (a warning) for an object or constant named by a
/// keyword.
pub(super) fn reserved_name(name: &Name, what: &str, out: &mut Vec<Diagnostic>) {
    if RESERVED.iter().any(|word| name.is(word)) {
        out.push(
            Diagnostic::warning(
                Code::ReservedName,
                name.span,
                format!(
                    "{what} `{}` has the name of a PDDL keyword, expected a name PDDL does not reserve",
                    name.text
                ),
            )
            .with_label("a keyword")
            .with_note("this planner reads it as a name; VAL and other planners may not"),
        );
    }
}

/// The value of an expression of literals only; `None` when it reads a
/// fluent (or `?duration`, `#t`), which only the planner can evaluate.
/// Division by zero is NaN, as in the planner.
fn constant_value(expr: &NumExpr) -> Option<f64> {
    match &expr.kind {
        NumExprKind::Number(number) => Some(number.value),
        NumExprKind::Neg(inner) => constant_value(inner).map(|it| -it),
        NumExprKind::Op(op, operands) => {
            let values: Option<Vec<f64>> = operands.iter().map(constant_value).collect();
            let values = values?;
            let (first, rest) = values.split_first()?;
            Some(rest.iter().fold(*first, |acc, &it| match op {
                ArithOp::Add => acc + it,
                ArithOp::Sub => acc - it,
                ArithOp::Mul => acc * it,
                ArithOp::Div if it == 0.0 => f64::NAN,
                ArithOp::Div => acc / it,
            }))
        }
        _ => None,
    }
}

/// Whether the expression has a literal [`number`] already refused.
fn has_infinite_literal(expr: &NumExpr) -> bool {
    match &expr.kind {
        NumExprKind::Number(number) => number.value.is_infinite(),
        NumExprKind::Neg(inner) => has_infinite_literal(inner),
        NumExprKind::Op(_, operands) => operands.iter().any(has_infinite_literal),
        _ => false,
    }
}

/// `undefined-init-value` for an `:init` value that is not a finite
/// number: `(= (f) (/ 1 0))`, or arithmetic that overflows.
pub(super) fn init_value(fluent: &FluentTerm, value: &NumExpr, out: &mut Vec<Diagnostic>) {
    if has_infinite_literal(value) {
        return;
    }
    let Some(computed) = constant_value(value) else {
        return;
    };
    if computed.is_finite() {
        return;
    }
    let why = if computed.is_nan() {
        "divides by zero"
    } else {
        "overflows a 64-bit float"
    };
    out.push(
        Diagnostic::error(
            Code::UndefinedInitValue,
            value.span,
            format!(
                "the initial value of `{}` {why}, expected a finite number",
                fluent.function.text
            ),
        )
        .with_label(why),
    );
}

/// What the domain and problem do with one function.
#[derive(Default)]
struct FunctionUse {
    /// `:init` gives it a value for some arguments.
    initialised: bool,
    /// Some effect `assign`s it.
    assigned: bool,
    /// The first `increase`/`decrease`/`scale-*` of it, and by what.
    first_update: Option<(Span, String)>,
    /// The first read (a condition, an effect's right-hand side, a
    /// duration, the goal), and by what.
    first_read: Option<(Span, String)>,
}

/// `never-defined-function` and `update-of-unset-fluent` (warnings): a
/// function that is read but never has a value, and one that is updated
/// relative to a value `:init` never gives.
///
/// Both judge a function as a whole: `:init` giving it a value for *some*
/// arguments is enough to stay silent, since problems routinely leave
/// unused combinations out. `total-cost` is exempt: IPC-2008 fixed it at
/// 0 initially, and VAL, ENHSP, unified-planning and our validator all
/// start it there.
pub(super) fn definitions(domain: &Domain, problem: &Problem, out: &mut Vec<Diagnostic>) {
    let mut uses: HashMap<String, FunctionUse> = domain
        .functions
        .iter()
        .map(|it| (it.skeleton.name.key().into_owned(), FunctionUse::default()))
        .collect();
    for element in &problem.init {
        mark_init(element, &mut uses);
    }
    for structure in &domain.structures {
        let (owner, parts): (String, Vec<Part<'_>>) = match structure {
            Structure::Action(action) => (
                format!("action `{}`", action.name.text),
                vec![
                    Part::Condition(action.precondition.as_ref()),
                    Part::Effect(action.effect.as_ref()),
                ],
            ),
            Structure::Durative(action) => (
                format!("action `{}`", action.name.text),
                vec![
                    Part::Condition(action.duration.as_ref()),
                    Part::Condition(action.condition.as_ref()),
                    Part::Effect(action.effect.as_ref()),
                ],
            ),
            Structure::Derived(rule) => (
                format!("derived predicate `{}`", rule.head.name.text),
                vec![Part::Condition(Some(&rule.body))],
            ),
        };
        let mut walk = UseWalk {
            uses: &mut uses,
            owner: &owner,
        };
        for part in parts {
            match part {
                Part::Condition(Some(gd)) => walk.gd(gd),
                Part::Effect(Some(effect)) => walk.effect(effect),
                _ => {}
            }
        }
    }
    if let Some(goal) = &problem.goal {
        UseWalk {
            uses: &mut uses,
            owner: "the goal",
        }
        .gd(goal);
    }
    let mut found: Vec<Diagnostic> = Vec::new();
    for decl in &domain.functions {
        let name = &decl.skeleton.name;
        if name.is("total-cost") {
            continue;
        }
        let Some(usage) = uses.get(&*name.key()) else {
            continue;
        };
        if usage.initialised || usage.assigned {
            continue;
        }
        if usage.first_update.is_none() {
            if let Some((span, owner)) = &usage.first_read {
                found.push(
                    Diagnostic::warning(
                        Code::NeverDefinedFunction,
                        *span,
                        format!(
                            "{owner} reads function `{}`, which never has a value: `:init` sets it for no arguments and no effect assigns it; expected a value in `:init`",
                            name.text
                        ),
                    )
                    .with_label("always undefined here")
                    .with_secondary(name.span, "declared here")
                    .with_note("a condition or an effect reading an undefined value makes an action inapplicable (PDDL 2.1), so what reads it never happens"),
                );
            }
        } else if let Some((span, owner)) = &usage.first_update {
            found.push(
                Diagnostic::warning(
                    Code::UpdateOfUnsetFluent,
                    *span,
                    format!(
                        "{owner} updates function `{}` relative to its value, which `:init` never sets; expected a value in `:init`",
                        name.text
                    ),
                )
                .with_label("updated from an unset value")
                .with_secondary(name.span, "declared here")
                .with_note("VAL and this planner start it from 0; PDDL 2.1 and unified-planning's validator call such a plan invalid (`validate --strict` judges as they do)")
                .with_help(format!("set it in `:init`: (= {} 0)", super::names::placeholder_skeleton(&name.text, decl.skeleton.params.len()))),
            );
        }
    }
    found.sort_by_key(|it| (it.primary.span.file, it.primary.span.start));
    out.extend(found);
}

/// A part of a structure: a condition or an effect, when written.
enum Part<'a> {
    Condition(Option<&'a Gd>),
    Effect(Option<&'a Effect>),
}

fn mark_init(element: &InitElement, uses: &mut HashMap<String, FunctionUse>) {
    match &element.kind {
        InitKind::Assign(fluent, _) | InitKind::AssignObject(fluent, _) => {
            if let Some(usage) = uses.get_mut(&*fluent.function.key()) {
                usage.initialised = true;
            }
        }
        InitKind::At(_, inner) => mark_init(inner, uses),
        InitKind::Atom(_) | InitKind::Not(_) => {}
    }
}

/// Records reads and writes of functions in one structure.
struct UseWalk<'u> {
    uses: &'u mut HashMap<String, FunctionUse>,
    owner: &'u str,
}

impl UseWalk<'_> {
    fn gd(&mut self, gd: &Gd) {
        match &gd.kind {
            GdKind::Atom(_) => {}
            GdKind::Not(inner)
            | GdKind::Exists(_, inner)
            | GdKind::Forall(_, inner)
            | GdKind::Preference(_, inner)
            | GdKind::Timed(_, inner) => self.gd(inner),
            GdKind::And(parts) | GdKind::Or(parts) | GdKind::Modal(_, _, parts) => {
                for part in parts {
                    self.gd(part);
                }
            }
            GdKind::Imply(left, right) => {
                self.gd(left);
                self.gd(right);
            }
            GdKind::Compare(_, left, right) => {
                self.read(left);
                self.read(right);
            }
        }
    }

    fn effect(&mut self, effect: &Effect) {
        match &effect.kind {
            EffectKind::Add(_) | EffectKind::Delete(_) => {}
            EffectKind::And(parts) => {
                for part in parts {
                    self.effect(part);
                }
            }
            EffectKind::Forall(_, body) | EffectKind::Timed(_, body) => self.effect(body),
            EffectKind::When(condition, body) => {
                self.gd(condition);
                self.effect(body);
            }
            EffectKind::Assign(op, target, value) => {
                self.read(value);
                if let Some(usage) = self.uses.get_mut(&*target.function.key()) {
                    if *op == AssignOp::Assign {
                        usage.assigned = true;
                    } else if usage.first_update.is_none() {
                        usage.first_update = Some((target.span, self.owner.to_owned()));
                    }
                }
            }
            EffectKind::AssignObject(target, _) => {
                if let Some(usage) = self.uses.get_mut(&*target.function.key()) {
                    usage.assigned = true;
                }
            }
        }
    }

    fn read(&mut self, expr: &NumExpr) {
        match &expr.kind {
            NumExprKind::Fluent(fluent) => {
                if let Some(usage) = self.uses.get_mut(&*fluent.function.key()) {
                    if usage.first_read.is_none() {
                        usage.first_read = Some((fluent.span, self.owner.to_owned()));
                    }
                }
            }
            NumExprKind::Op(_, operands) => {
                for operand in operands {
                    self.read(operand);
                }
            }
            NumExprKind::Neg(inner) => self.read(inner),
            NumExprKind::Number(_)
            | NumExprKind::Duration(_)
            | NumExprKind::TimeSharp(_)
            | NumExprKind::TotalTime(_)
            | NumExprKind::IsViolated(_) => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::quote_literal;

    #[test]
    fn a_long_literal_is_quoted_by_its_prefix_and_length() {
        assert_eq!(quote_literal("1e400"), "`1e400`");
        let long = "9".repeat(400);
        assert_eq!(quote_literal(&long), "`9999999999999999…` (400 characters)");
    }
}
