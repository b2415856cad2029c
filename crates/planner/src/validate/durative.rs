//! A durative action taken apart by time: its duration constraint, its
//! `at start`, `over all` and `at end` conditions and its `at start` and
//! `at end` effects, each with the `forall` variables around it.
//!
//! The forms taken apart are those of PDDL 2.1 without continuous change:
//! conditions are `(at start GD)`, `(over all GD)` or `(at end GD)`, joined
//! by `and` and `forall`; effects are `(at start E)` or `(at end E)`, joined
//! by `and` and `forall`, or `(when C E)` with C and E at the same time
//! point. The duration is `?duration` compared with an expression that does
//! not mention it, or a conjunction of such comparisons. Anything else is
//! refused with what it is ([`split`] returns it), so that the validator
//! says it cannot validate instead of judging a plan it has not understood:
//! continuous effects (`#t`), a `when` whose condition and effect lie at
//! different times, a condition or effect without a time, a time nested in
//! another, `preference` and modal operators.

use pddl_parse::ast::{self, EffectKind, Gd, GdKind, NumExpr, NumExprKind, TimeSpec};

use super::print;
use super::world::{Bindings, World};

/// The `forall` variables around one part of a durative action: the part
/// applies once per binding of them.
#[derive(Clone, Debug, Default)]
pub(super) struct Scope<'a> {
    variables: Vec<&'a [ast::TypedName]>,
}

impl<'a> Scope<'a> {
    /// `inner` with `variables` added to the scope.
    fn within<T>(
        &mut self,
        variables: &'a [ast::TypedName],
        inner: impl FnOnce(&mut Self) -> T,
    ) -> T {
        self.variables.push(variables);
        let res = inner(self);
        self.variables.pop();
        res
    }

    /// Every binding of the scope's variables, extending `base`.
    pub(super) fn instances(&self, world: &World<'_>, base: &Bindings) -> Vec<Bindings> {
        let mut res = vec![base.clone()];
        for variables in &self.variables {
            res = res
                .iter()
                .flat_map(|partial| world.instantiations(variables, partial))
                .collect();
        }
        res
    }
}

/// A condition at one time point (or over the interval).
#[derive(Clone, Debug)]
pub(super) struct TimedCondition<'a> {
    /// The `forall`s around it.
    pub(super) scope: Scope<'a>,
    /// The condition inside `at start`, `over all` or `at end`.
    pub(super) gd: &'a Gd,
}

/// An effect at one time point.
#[derive(Clone, Debug)]
pub(super) struct TimedEffect<'a> {
    /// The `forall`s around it.
    pub(super) scope: Scope<'a>,
    /// The conditions of an enclosing `when`, at the effect's time; all
    /// must hold for the effect to happen.
    pub(super) guards: Vec<&'a Gd>,
    /// The effect inside `at start` or `at end`.
    pub(super) effect: &'a ast::Effect,
}

/// A durative action's parts by time.
#[derive(Clone, Debug, Default)]
pub(super) struct Timeline<'a> {
    /// `:duration`, checked in the state at the start.
    pub(super) duration: Option<&'a Gd>,
    pub(super) at_start: Vec<TimedCondition<'a>>,
    pub(super) over_all: Vec<TimedCondition<'a>>,
    pub(super) at_end: Vec<TimedCondition<'a>>,
    pub(super) start_effects: Vec<TimedEffect<'a>>,
    pub(super) end_effects: Vec<TimedEffect<'a>>,
}

impl<'a> Timeline<'a> {
    /// The conditions at `spec`.
    pub(super) fn conditions(&self, spec: TimeSpec) -> &[TimedCondition<'a>] {
        match spec {
            TimeSpec::AtStart => &self.at_start,
            TimeSpec::OverAll => &self.over_all,
            TimeSpec::AtEnd => &self.at_end,
        }
    }
}

/// The parts of `action` by time, or what the validator does not support
/// in it (a phrase naming the construct and the action).
pub(super) fn split(action: &ast::DurativeAction) -> Result<Timeline<'_>, String> {
    let refuse = |what: String| format!("{what} in durative action `{}`", action.name.text);
    let mut res = Timeline::default();
    if let Some(duration) = &action.duration {
        if !is_duration_constraint(duration) {
            return Err(refuse(format!(
                "the duration `{}` (only `?duration` compared with an expression, \
                 or a conjunction of such comparisons)",
                show(duration)
            )));
        }
        res.duration = Some(duration);
    }
    let mut scope = Scope::default();
    if let Some(condition) = &action.condition {
        for_each_leaf(condition, &mut scope, &mut |gd, scope| {
            file_condition(gd, scope, &mut res)
        })
        .map_err(refuse)?;
    }
    if let Some(effect) = &action.effect {
        for_each_leaf(effect, &mut scope, &mut |effect, scope| {
            file_effect(effect, scope, &mut res)
        })
        .map_err(refuse)?;
    }
    Ok(res)
}

/// The `and`/`forall` nesting that durative conditions and effects share.
enum Nesting<'a, T> {
    And(&'a [T]),
    Forall(&'a [ast::TypedName], &'a T),
    /// Anything else.
    Leaf,
}

trait Nested: Sized {
    fn nesting(&self) -> Nesting<'_, Self>;
}

impl Nested for Gd {
    fn nesting(&self) -> Nesting<'_, Gd> {
        match &self.kind {
            GdKind::And(parts) => Nesting::And(parts),
            GdKind::Forall(variables, body) => Nesting::Forall(variables, body),
            _ => Nesting::Leaf,
        }
    }
}

impl Nested for ast::Effect {
    fn nesting(&self) -> Nesting<'_, ast::Effect> {
        match &self.kind {
            EffectKind::And(parts) => Nesting::And(parts),
            EffectKind::Forall(variables, body) => Nesting::Forall(variables, body),
            _ => Nesting::Leaf,
        }
    }
}

/// Calls `leaf` on each part of `node` below its `and`s and `forall`s,
/// with the `forall` variables around the part.
fn for_each_leaf<'a, T: Nested>(
    node: &'a T,
    scope: &mut Scope<'a>,
    leaf: &mut impl FnMut(&'a T, &Scope<'a>) -> Result<(), String>,
) -> Result<(), String> {
    match node.nesting() {
        Nesting::And(parts) => parts
            .iter()
            .try_for_each(|part| for_each_leaf(part, scope, leaf)),
        Nesting::Forall(variables, body) => {
            scope.within(variables, |scope| for_each_leaf(body, scope, leaf))
        }
        Nesting::Leaf => leaf(node, scope),
    }
}

/// Files a condition (no `and` or `forall`) under its time.
fn file_condition<'a>(gd: &'a Gd, scope: &Scope<'a>, out: &mut Timeline<'a>) -> Result<(), String> {
    match &gd.kind {
        GdKind::Timed(spec, inner) => {
            if let Some(what) = unsupported_in_gd(inner) {
                return Err(format!("{what} inside `{}`", print::time_spec(*spec)));
            }
            let list = match spec {
                TimeSpec::AtStart => &mut out.at_start,
                TimeSpec::OverAll => &mut out.over_all,
                TimeSpec::AtEnd => &mut out.at_end,
            };
            list.push(TimedCondition {
                scope: scope.clone(),
                gd: inner,
            });
        }
        _ => {
            return Err(format!(
                "the condition `{}` (conditions must be `at start`, `over all` or \
                 `at end`, joined by `and` or `forall`)",
                show(gd)
            ))
        }
    }
    Ok(())
}

/// Files an effect (no `and` or `forall`) under its time.
fn file_effect<'a>(
    effect: &'a ast::Effect,
    scope: &Scope<'a>,
    out: &mut Timeline<'a>,
) -> Result<(), String> {
    match &effect.kind {
        EffectKind::Timed(spec, inner) => push_effect(
            *spec,
            TimedEffect {
                scope: scope.clone(),
                guards: Vec::new(),
                effect: inner,
            },
            out,
        )?,
        EffectKind::When(condition, body) => {
            let mut guards = Vec::new();
            let mut effects = Vec::new();
            let condition_time = same_time_conditions(condition, &mut guards);
            let effect_time = same_time_effects(body, &mut effects);
            let spec = match (condition_time, effect_time) {
                (Some(condition_spec), Some(effect_spec)) if condition_spec == effect_spec => {
                    effect_spec
                }
                _ => {
                    return Err(
                        "a `when` whose condition and effect are not both `at start` or \
                         both `at end`"
                            .to_string(),
                    )
                }
            };
            for inner in effects {
                let effect = TimedEffect {
                    scope: scope.clone(),
                    guards: guards.clone(),
                    effect: inner,
                };
                push_effect(spec, effect, out)?;
            }
        }
        EffectKind::Assign(_, _, expr) if mentions_time_sharp(expr) => {
            return Err("continuous effects (`#t`)".to_string())
        }
        EffectKind::Add(_)
        | EffectKind::Delete(_)
        | EffectKind::Assign(..)
        | EffectKind::AssignObject(..)
        | EffectKind::And(_)
        | EffectKind::Forall(..) => {
            return Err("an effect without `at start` or `at end`".to_string())
        }
    }
    Ok(())
}

/// Files `effect` under `spec`; refuses `over all` effects and, inside the
/// time, another time or `#t`.
fn push_effect<'a>(
    spec: TimeSpec,
    effect: TimedEffect<'a>,
    out: &mut Timeline<'a>,
) -> Result<(), String> {
    if has_unsupported(effect.effect) {
        return Err(format!(
            "a time or `#t` inside `{}` of an effect",
            print::time_spec(spec)
        ));
    }
    match spec {
        TimeSpec::AtStart => out.start_effects.push(effect),
        TimeSpec::AtEnd => out.end_effects.push(effect),
        TimeSpec::OverAll => return Err("an `over all` effect".to_string()),
    }
    Ok(())
}

/// The time of a `when` condition whose timed parts all share one time
/// point, collecting the conditions inside them into `guards`.
fn same_time_conditions<'a>(gd: &'a Gd, guards: &mut Vec<&'a Gd>) -> Option<TimeSpec> {
    match &gd.kind {
        GdKind::Timed(spec, inner) if *spec != TimeSpec::OverAll => {
            unsupported_in_gd(inner).is_none().then(|| {
                guards.push(inner);
                *spec
            })
        }
        GdKind::And(parts) => common_time(parts, |part| same_time_conditions(part, guards)),
        _ => None,
    }
}

/// Like [`same_time_conditions`] for the effect of a `when`.
fn same_time_effects<'a>(
    effect: &'a ast::Effect,
    effects: &mut Vec<&'a ast::Effect>,
) -> Option<TimeSpec> {
    match &effect.kind {
        EffectKind::Timed(spec, inner) => {
            effects.push(inner);
            Some(*spec)
        }
        EffectKind::And(parts) => common_time(parts, |part| same_time_effects(part, effects)),
        _ => None,
    }
}

/// The time point all `parts` share, as `time_of` finds them; `None` when
/// one has none, or two differ.
fn common_time<'a, T>(
    parts: &'a [T],
    mut time_of: impl FnMut(&'a T) -> Option<TimeSpec>,
) -> Option<TimeSpec> {
    let mut res = None;
    for part in parts {
        let spec = time_of(part)?;
        if res.is_some_and(|it| it != spec) {
            return None;
        }
        res = Some(spec);
    }
    res
}

/// Whether `gd` is `?duration` compared with an expression free of it, or
/// a conjunction of such comparisons.
fn is_duration_constraint(gd: &Gd) -> bool {
    let is_duration = |expr: &NumExpr| matches!(expr.kind, NumExprKind::Duration(_));
    let is_free = |expr: &NumExpr| {
        !num_mentions(expr, &|it| {
            matches!(it, NumExprKind::Duration(_) | NumExprKind::TimeSharp(_))
        })
    };
    match &gd.kind {
        GdKind::And(parts) => parts.iter().all(is_duration_constraint),
        GdKind::Compare(_, lhs, rhs) => {
            (is_duration(lhs) && is_free(rhs)) || (is_duration(rhs) && is_free(lhs))
        }
        _ => false,
    }
}

/// What in a timed condition the validator does not evaluate: a nested
/// time, `preference`, a modal operator or `#t`.
fn unsupported_in_gd(gd: &Gd) -> Option<&'static str> {
    let in_parts = |parts: &[Gd]| parts.iter().find_map(unsupported_in_gd);
    match &gd.kind {
        GdKind::Timed(..) => Some("a time"),
        GdKind::Preference(..) => Some("`preference`"),
        GdKind::Modal(..) => Some("a modal operator"),
        GdKind::Atom(_) => None,
        GdKind::Not(inner) | GdKind::Exists(_, inner) | GdKind::Forall(_, inner) => {
            unsupported_in_gd(inner)
        }
        GdKind::And(parts) | GdKind::Or(parts) => in_parts(parts),
        GdKind::Imply(antecedent, consequent) => {
            unsupported_in_gd(antecedent).or_else(|| unsupported_in_gd(consequent))
        }
        GdKind::Compare(_, lhs, rhs) => {
            (mentions_time_sharp(lhs) || mentions_time_sharp(rhs)).then_some("`#t`")
        }
    }
}

fn mentions_time_sharp(expr: &NumExpr) -> bool {
    num_mentions(expr, &|it| matches!(it, NumExprKind::TimeSharp(_)))
}

/// Whether `effect` holds a time, `#t`, or a `when` condition that
/// [`unsupported_in_gd`] refuses.
fn has_unsupported(effect: &ast::Effect) -> bool {
    match &effect.kind {
        EffectKind::And(parts) => parts.iter().any(has_unsupported),
        EffectKind::Forall(_, body) => has_unsupported(body),
        EffectKind::When(condition, body) => {
            unsupported_in_gd(condition).is_some() || has_unsupported(body)
        }
        EffectKind::Assign(_, _, expr) => mentions_time_sharp(expr),
        EffectKind::Timed(..) => true,
        EffectKind::Add(_) | EffectKind::Delete(_) | EffectKind::AssignObject(..) => false,
    }
}

/// Whether `expr` or a sub-expression matches `wanted`.
fn num_mentions(expr: &NumExpr, wanted: &dyn Fn(&NumExprKind) -> bool) -> bool {
    if wanted(&expr.kind) {
        return true;
    }
    match &expr.kind {
        NumExprKind::Op(_, operands) => operands.iter().any(|it| num_mentions(it, wanted)),
        NumExprKind::Neg(inner) => num_mentions(inner, wanted),
        _ => false,
    }
}

/// A condition for a message, variables as written.
fn show(gd: &Gd) -> String {
    print::gd(gd, &Bindings::default())
}
