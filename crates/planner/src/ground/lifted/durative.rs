//! Durative actions (PDDL 2.1 `:durative-action`), compiled for temporally
//! simple planning: the conditions and effects are split by time
//! (`at start`, `over all`, `at end`), the duration constraint becomes one
//! duration expression (plus the conditions under which it is allowed),
//! and `?duration` stands for that expression everywhere in the action.
//! The grounder then compresses each ground instance into one sequential
//! operator (see `instantiate::Grounder::emit_durative`).

use super::{unsupported, LAction, LCond, LEffect, LExpr, Scope};
use crate::ground::GroundError;
use pddl_parse::ast::{self, CompOp, EffectKind, GdKind, TimeSpec};

/// The timed parts of a durative action.
#[derive(Clone, Debug, PartialEq)]
pub struct LTemporal {
    /// `over all` conditions.
    pub(crate) over_all: LCond,
    /// `at end` conditions.
    pub(crate) at_end: LCond,
    /// `at start` effects.
    pub(crate) start_effects: Vec<LEffect>,
    /// `at end` effects.
    pub(crate) end_effects: Vec<LEffect>,
    /// The duration, read in the state the action starts in.
    pub duration: LExpr,
    /// The bounds of `:duration` (both the value of `(= ?duration E)`),
    /// read in the state the action starts in: what the snap actions'
    /// temporal network allows.
    pub(crate) lower: Option<LExpr>,
    pub(crate) upper: Option<LExpr>,
    /// Whether a condition or effect reads `?duration`: it then stands for
    /// `duration`, and the snap actions' network fixes the duration to it.
    pub(crate) reads_duration: bool,
    /// Why a plan for this domain may need actions to overlap (an effect
    /// undone at the end, an end condition the start does not provide), so
    /// that the compression's "no plan" is no proof.
    pub(crate) concurrency_risk: Option<(String, pddl_parse::Span)>,
}

impl Scope<'_> {
    pub(super) fn durative(
        &mut self,
        action: &ast::DurativeAction,
    ) -> Result<LAction, GroundError> {
        self.vars.clear();
        self.n_vars = 0;
        let params = self.bind(&action.parameters)?;
        let (duration, allowed, bounds) = match &action.duration {
            Some(gd) => self.duration_of(gd)?,
            None => {
                return Err(unsupported(
                    "a durative action without :duration",
                    action.span,
                ))
            }
        };
        self.duration = Some(duration.clone());
        self.duration_read.set(false);
        let res = self.durative_parts(action, params, duration, allowed);
        self.duration = None;
        let mut res = res?;
        if let Some(temporal) = &mut res.temporal {
            (temporal.lower, temporal.upper) = bounds;
            temporal.reads_duration = self.duration_read.get();
        }
        Ok(res)
    }

    fn durative_parts(
        &mut self,
        action: &ast::DurativeAction,
        params: Vec<(u32, Vec<u32>)>,
        duration: LExpr,
        allowed: Vec<LCond>,
    ) -> Result<LAction, GroundError> {
        let mut conditions: [Vec<&ast::Gd>; 3] = Default::default();
        if let Some(gd) = &action.condition {
            split_condition(gd, &mut conditions)?;
        }
        let mut compiled = Vec::new();
        for part in &conditions {
            let mut list = Vec::new();
            for gd in part {
                list.push(self.cond(gd, true)?);
            }
            compiled.push(LCond::And(list));
        }
        let mut parts = compiled.into_iter();
        let mut next = || parts.next().unwrap_or(LCond::And(Vec::new()));
        let (mut at_start, over_all, at_end) = (next(), next(), next());
        if let LCond::And(list) = &mut at_start {
            list.extend(allowed);
        }
        let mut effects: [Vec<&ast::Effect>; 2] = Default::default();
        if let Some(effect) = &action.effect {
            split_effect(effect, &mut effects)?;
        }
        let mut start_effects = Vec::new();
        for effect in &effects[0] {
            self.effect_into(effect, &mut start_effects)?;
        }
        let mut end_effects = Vec::new();
        for effect in &effects[1] {
            self.effect_into(effect, &mut end_effects)?;
        }
        let is_static = |name: &str| self.is_static_name(name);
        let concurrency_risk =
            concurrency_risk(action, &conditions, &effects, &is_static).map(|it| (it, action.span));
        Ok(LAction {
            name: action.name.text.clone(),
            span: action.span,
            params: params.into_iter().map(|it| it.1).collect(),
            n_vars: self.n_vars,
            pre: at_start,
            effects: Vec::new(),
            temporal: Some(LTemporal {
                over_all,
                at_end,
                start_effects,
                end_effects,
                duration,
                lower: None,
                upper: None,
                reads_duration: false,
                concurrency_risk,
            }),
        })
    }

    /// Whether every predicate and function spelled `name` is static (no
    /// effect and no timed literal changes it); an unknown name is not.
    fn is_static_name(&self, name: &str) -> bool {
        let predicate = self
            .symbols
            .predicate(name)
            .map(|id| self.preds[id.0 as usize].is_static);
        let function = self
            .symbols
            .function(name)
            .map(|id| self.funcs[(id.0 + self.func_shift) as usize].is_static);
        match (predicate, function) {
            (None, None) => false,
            (predicate, function) => predicate.unwrap_or(true) && function.unwrap_or(true),
        }
    }

    /// The duration a plan gives the action and the conditions that make
    /// it allowed: `(= ?duration E)` is `E`; bounds `(>= ?duration L)` and
    /// `(<= ?duration U)` give the shortest allowed duration, `L` (or `U`
    /// without a lower bound), with `L <= U` required.
    #[allow(clippy::type_complexity)]
    fn duration_of(
        &mut self,
        gd: &ast::Gd,
    ) -> Result<(LExpr, Vec<LCond>, (Option<LExpr>, Option<LExpr>)), GroundError> {
        let mut parts = Vec::new();
        flatten(gd, &mut parts);
        let mut exact = None;
        let mut lower = Vec::new();
        let mut upper = Vec::new();
        for part in parts {
            let GdKind::Compare(op, lhs, rhs) = &part.kind else {
                return Err(unsupported(
                    "a :duration that is not a comparison",
                    part.span,
                ));
            };
            let (op, bound) = match (&lhs.kind, &rhs.kind) {
                (ast::NumExprKind::Duration(_), _) => (*op, rhs),
                (_, ast::NumExprKind::Duration(_)) => (flip(*op), lhs),
                _ => return Err(unsupported("a :duration without ?duration", part.span)),
            };
            let bound = self.expr(bound)?;
            match op {
                CompOp::Eq => exact = Some(bound),
                CompOp::Ge => lower.push(bound),
                CompOp::Le => upper.push(bound),
                CompOp::Lt | CompOp::Gt => {
                    return Err(unsupported("a strict bound on ?duration", part.span))
                }
            }
        }
        if exact.is_some() && !(lower.is_empty() && upper.is_empty()) || lower.len() > 1 {
            return Err(unsupported("this combination of duration bounds", gd.span));
        }
        let flexible = exact.is_none() && upper.len() <= 1;
        let bounds = (lower.first().cloned(), upper.first().cloned());
        let chosen = match (exact, lower.pop(), upper.first()) {
            (Some(value), _, _) => value,
            (None, Some(value), _) => value,
            (None, None, Some(value)) => value.clone(),
            (None, None, None) => return Err(unsupported("an empty :duration", gd.span)),
        };
        let allowed = upper
            .into_iter()
            .map(|bound| LCond::Cmp(CompOp::Le, chosen.clone(), bound))
            .collect();
        // Several upper bounds are not one interval: the network fixes the
        // duration to the chosen one, which the start requires below all.
        let bounds = if flexible {
            bounds
        } else {
            (Some(chosen.clone()), Some(chosen.clone()))
        };
        Ok((chosen, allowed, bounds))
    }
}

fn flip(op: CompOp) -> CompOp {
    match op {
        CompOp::Lt => CompOp::Gt,
        CompOp::Le => CompOp::Ge,
        CompOp::Ge => CompOp::Le,
        CompOp::Gt => CompOp::Lt,
        CompOp::Eq => CompOp::Eq,
    }
}

fn flatten<'g>(gd: &'g ast::Gd, out: &mut Vec<&'g ast::Gd>) {
    match &gd.kind {
        GdKind::And(parts) => parts.iter().for_each(|it| flatten(it, out)),
        _ => out.push(gd),
    }
}

/// Sorts the timed conditions into `[at start, over all, at end]`.
fn split_condition<'g>(
    gd: &'g ast::Gd,
    out: &mut [Vec<&'g ast::Gd>; 3],
) -> Result<(), GroundError> {
    match &gd.kind {
        GdKind::And(parts) => {
            for part in parts {
                split_condition(part, out)?;
            }
            Ok(())
        }
        GdKind::Timed(spec, inner) => {
            let slot = match spec {
                TimeSpec::AtStart => 0,
                TimeSpec::OverAll => 1,
                TimeSpec::AtEnd => 2,
            };
            out[slot].push(inner);
            Ok(())
        }
        _ => Err(unsupported(
            "a durative condition outside `at start`, `over all`, `at end`",
            gd.span,
        )),
    }
}

/// Sorts the timed effects into `[at start, at end]`.
fn split_effect<'e>(
    effect: &'e ast::Effect,
    out: &mut [Vec<&'e ast::Effect>; 2],
) -> Result<(), GroundError> {
    match &effect.kind {
        EffectKind::And(parts) => {
            for part in parts {
                split_effect(part, out)?;
            }
            Ok(())
        }
        EffectKind::Timed(TimeSpec::AtStart, inner) => {
            out[0].push(inner);
            Ok(())
        }
        EffectKind::Timed(TimeSpec::AtEnd, inner) => {
            out[1].push(inner);
            Ok(())
        }
        _ => Err(unsupported(
            "a durative effect outside `at start` and `at end` (continuous or quantified)",
            effect.span,
        )),
    }
}

/// A reason why the compression may miss plans, by predicate and
/// function name (conservative): an `at end` effect undoing an `at start`
/// one (another action could use the interval), or an `at end` / `over
/// all` condition the action's own start neither requires nor provides
/// (another action could provide it meanwhile). A static fact or fluent
/// (no effect changes it) reads the same at the start as later, so it is
/// never such a reason.
fn concurrency_risk(
    action: &ast::DurativeAction,
    conditions: &[Vec<&ast::Gd>; 3],
    effects: &[Vec<&ast::Effect>; 2],
    is_static: &dyn Fn(&str) -> bool,
) -> Option<String> {
    let mut start_writes = Vec::new();
    effects[0]
        .iter()
        .for_each(|it| effect_names(it, &mut start_writes));
    let mut end_writes = Vec::new();
    effects[1]
        .iter()
        .for_each(|it| effect_names(it, &mut end_writes));
    if let Some(name) = start_writes.iter().find(|it| end_writes.contains(it)) {
        return Some(format!(
            "`{}` changes `{name}` at its start and again at its end",
            action.name.text
        ));
    }
    let mut provided = start_writes;
    conditions[0]
        .iter()
        .for_each(|it| condition_names(it, &mut provided));
    let mut later = Vec::new();
    conditions[1]
        .iter()
        .chain(&conditions[2])
        .for_each(|it| condition_names(it, &mut later));
    later
        .into_iter()
        .find(|it| !provided.contains(it) && !is_static(it))
        .map(|name| {
            format!(
                "`{}` needs `{name}` after its start without requiring it at its start",
                action.name.text
            )
        })
}

fn effect_names(effect: &ast::Effect, out: &mut Vec<String>) {
    match &effect.kind {
        EffectKind::Add(atom) | EffectKind::Delete(atom) => {
            out.push(atom.predicate.key().into_owned())
        }
        EffectKind::Assign(_, fluent, _) | EffectKind::AssignObject(fluent, _) => {
            out.push(fluent.function.key().into_owned())
        }
        EffectKind::And(list) => list.iter().for_each(|it| effect_names(it, out)),
        EffectKind::Forall(_, inner) | EffectKind::When(_, inner) | EffectKind::Timed(_, inner) => {
            effect_names(inner, out)
        }
    }
}

fn condition_names(gd: &ast::Gd, out: &mut Vec<String>) {
    match &gd.kind {
        GdKind::Atom(atom) => out.push(atom.predicate.key().into_owned()),
        GdKind::Compare(_, lhs, rhs) => {
            expr_names(lhs, out);
            expr_names(rhs, out);
        }
        GdKind::Not(inner)
        | GdKind::Exists(_, inner)
        | GdKind::Forall(_, inner)
        | GdKind::Timed(_, inner)
        | GdKind::Preference(_, inner) => condition_names(inner, out),
        GdKind::Imply(a, b) => {
            condition_names(a, out);
            condition_names(b, out);
        }
        GdKind::And(list) | GdKind::Or(list) | GdKind::Modal(_, _, list) => {
            list.iter().for_each(|it| condition_names(it, out))
        }
    }
}

fn expr_names(expr: &ast::NumExpr, out: &mut Vec<String>) {
    match &expr.kind {
        ast::NumExprKind::Fluent(fluent) => out.push(fluent.function.key().into_owned()),
        ast::NumExprKind::Op(_, args) => args.iter().for_each(|it| expr_names(it, out)),
        ast::NumExprKind::Neg(inner) => expr_names(inner, out),
        _ => {}
    }
}

/// Why the domain needs actions to overlap, by its structure: an action
/// reads a predicate that some other durative action makes true at its
/// start and false again at its end (a match lit while a fuse is mended,
/// a door knob held while the door opens). Such a fact holds only while
/// its holder runs, so no plan that runs one action at a time can use it:
/// the compression would search in vain.
pub(crate) fn required_concurrency(domain: &ast::Domain) -> Option<(String, pddl_parse::Span)> {
    let mut envelopes: Vec<(String, &str)> = Vec::new();
    for structure in &domain.structures {
        let ast::Structure::Durative(action) = structure else {
            continue;
        };
        let mut effects: [Vec<&ast::Effect>; 2] = Default::default();
        if let Some(effect) = &action.effect {
            if split_effect(effect, &mut effects).is_err() {
                continue;
            }
        }
        let mut start_adds = Vec::new();
        effects[0]
            .iter()
            .for_each(|it| literal_names(it, true, &mut start_adds));
        let mut end_deletes = Vec::new();
        effects[1]
            .iter()
            .for_each(|it| literal_names(it, false, &mut end_deletes));
        for name in start_adds {
            if end_deletes.contains(&name) {
                envelopes.push((name, &action.name.text));
            }
        }
    }
    for structure in &domain.structures {
        let (name, condition, span) = match structure {
            ast::Structure::Durative(action) => (&action.name.text, &action.condition, action.span),
            ast::Structure::Action(action) => {
                (&action.name.text, &action.precondition, action.span)
            }
            ast::Structure::Derived(_) => continue,
        };
        let mut read = Vec::new();
        if let Some(gd) = condition {
            condition_names(gd, &mut read);
        }
        for (predicate, holder) in &envelopes {
            if !holder.eq_ignore_ascii_case(name) && read.contains(predicate) {
                return Some((
                    format!("`{name}` needs `{predicate}`, which holds only while `{holder}` runs"),
                    span,
                ));
            }
        }
    }
    None
}

/// The predicates `effect` adds (`positive`) or deletes.
fn literal_names(effect: &ast::Effect, positive: bool, out: &mut Vec<String>) {
    match &effect.kind {
        EffectKind::Add(atom) if positive => out.push(atom.predicate.key().into_owned()),
        EffectKind::Delete(atom) if !positive => out.push(atom.predicate.key().into_owned()),
        EffectKind::And(list) => list.iter().for_each(|it| literal_names(it, positive, out)),
        EffectKind::Forall(_, inner) | EffectKind::When(_, inner) | EffectKind::Timed(_, inner) => {
            literal_names(inner, positive, out)
        }
        _ => {}
    }
}
