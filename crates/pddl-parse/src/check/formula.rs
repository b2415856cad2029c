//! Checks of goal descriptions, effects and numeric expressions: every name
//! declared, every arity right, every argument of a fitting type, every
//! `?variable` in scope. Also records which language features are used.

use super::env::{type_span, DomainEnv, Entity, Signature};
use super::names::{placeholder_skeleton, similar, skeleton_text};
use super::requirements::{Feature, FeatureUse};
use super::types::Ty;
use crate::ast::{
    AssignOp, Atom, CompOp, Effect, EffectKind, FluentTerm, Gd, GdKind, Name, NumExpr, NumExprKind,
    Term, TypedName,
};
use crate::diagnostic::{Code, Diagnostic};
use crate::model::name_map::NameMap;
use crate::span::Span;

/// Walks formulas of one file. `'e` is the lifetime of the domain index
/// and of the tree being walked.
pub(super) struct Walker<'e> {
    env: &'e DomainEnv<'e>,
    /// The problem's objects; `None` while checking the domain itself, where
    /// a bare name must be a constant.
    objects: Option<&'e NameMap<Entity<'e>>>,
    /// Variables in scope, innermost last. Scopes are a handful of
    /// variables, so a linear search beats hashing.
    scope: Vec<(&'e Name, Ty)>,
    /// What owns the outermost scope, for messages ("action `move`").
    owner: String,
    /// Whether the owner has parameters (actions do, goals do not).
    has_parameters: bool,
    pub(super) out: &'e mut Vec<Diagnostic>,
    pub(super) features: &'e mut FeatureUse,
}

impl<'e> Walker<'e> {
    pub(super) fn new(
        env: &'e DomainEnv<'e>,
        objects: Option<&'e NameMap<Entity<'e>>>,
        out: &'e mut Vec<Diagnostic>,
        features: &'e mut FeatureUse,
    ) -> Walker<'e> {
        Walker {
            env,
            objects,
            scope: Vec::new(),
            owner: String::new(),
            has_parameters: false,
            out,
            features,
        }
    }

    /// Starts the scope of a new action, rule or goal. An empty `owner`
    /// means a ground formula (`:init`), where no variable may appear.
    pub(super) fn enter(&mut self, owner: String, has_parameters: bool) {
        self.scope.clear();
        self.owner = owner;
        self.has_parameters = has_parameters;
    }

    /// Puts typed variables in scope (after checking their types) and
    /// returns the mark to [`Walker::unbind`] to.
    pub(super) fn bind(&mut self, vars: &'e [TypedName]) -> usize {
        let mark = self.scope.len();
        super::env::check_duplicate_parameters(vars, self.out);
        for var in vars {
            if let Some(ty) = &var.ty {
                self.features.note(Feature::Typing, type_span(ty));
            }
            let ty = self.env.types.resolve(var.ty.as_ref(), self.out);
            self.scope.push((&var.name, ty));
        }
        mark
    }

    /// Drops the variables bound since `mark`.
    pub(super) fn unbind(&mut self, mark: usize) {
        self.scope.truncate(mark);
    }

    /// The type of a term; reports names and variables that do not exist.
    pub(super) fn term(&mut self, term: &Term) -> Ty {
        match term {
            Term::Variable(name) => self.variable(name),
            Term::Name(name) => self.object(name),
        }
    }

    fn variable(&mut self, name: &Name) -> Ty {
        if let Some((_, ty)) = self
            .scope
            .iter()
            .rev()
            .find(|(bound, _)| bound.text.eq_ignore_ascii_case(&name.text))
        {
            return ty.clone();
        }
        let message = if self.owner.is_empty() {
            format!(
                "variable `{}` in a ground formula, expected an object or constant",
                name.text
            )
        } else if self.has_parameters {
            format!(
                "variable `{}` is not in scope in {}, expected one of its parameters or a quantified variable",
                name.text, self.owner
            )
        } else {
            format!(
                "variable `{}` is not in scope in {}, expected a variable bound by `forall` or `exists`",
                name.text, self.owner
            )
        };
        let mut diagnostic = Diagnostic::error(Code::UndeclaredParameter, name.span, message)
            .with_label("not declared");
        let candidates = self.scope.iter().map(|(bound, _)| bound.text.as_str());
        if let Some(near) = similar(&name.text, candidates) {
            diagnostic = diagnostic.with_note(format!(
                "a variable with a similar name is in scope: `{near}`"
            ));
        }
        self.out.push(diagnostic.with_help(format!(
            "declare it: :parameters (... {} - type) or (forall ({} - type) ...)",
            name.text, name.text
        )));
        Ty::Any
    }

    /// A bare name: a problem object or a domain constant.
    pub(super) fn object(&mut self, name: &Name) -> Ty {
        if let Some(objects) = self.objects {
            if let Some(entity) = objects.get(&name.text) {
                return entity.ty.clone();
            }
        }
        if let Some(entity) = self.env.constant(&name.text) {
            return entity.ty.clone();
        }
        let diagnostic = match self.objects {
            Some(objects) => {
                let mut diagnostic = Diagnostic::error(
                    Code::UnknownObject,
                    name.span,
                    format!(
                        "unknown object `{}`, expected one declared in `:objects` or the domain's `:constants`",
                        name.text
                    ),
                )
                .with_label("not declared")
                .with_help(format!("declare it: (:objects ... {} - type)", name.text));
                let candidates = objects
                    .values()
                    .chain(self.env.constants.values())
                    .map(|entity| entity.name.text.as_str());
                if let Some(near) = similar(&name.text, candidates) {
                    diagnostic = diagnostic
                        .with_note(format!("an object with a similar name exists: `{near}`"));
                }
                // Where a number was meant: PDDL's numbers are finite
                // decimals, and this spelling reads as a name.
                if ["nan", "inf", "infinity", "-inf", "+inf"]
                    .iter()
                    .any(|it| name.is(it))
                {
                    diagnostic = diagnostic.with_note(format!(
                        "`{}` is not a PDDL number: numbers are finite decimals such as `0`, `2.5` or `1e6`",
                        name.text
                    ));
                }
                diagnostic
            }
            None => {
                let mut diagnostic = Diagnostic::error(
                    Code::UnknownConstant,
                    name.span,
                    format!(
                        "unknown constant `{}`, expected one declared in `:constants` (or a `?variable`)",
                        name.text
                    ),
                )
                .with_label("not declared")
                .with_help(format!("declare it: (:constants ... {} - type)", name.text));
                let candidates = self
                    .env
                    .constants
                    .values()
                    .map(|entity| entity.name.text.as_str());
                if let Some(near) = similar(&name.text, candidates) {
                    diagnostic = diagnostic
                        .with_note(format!("a constant with a similar name exists: `{near}`"));
                }
                diagnostic
            }
        };
        self.out.push(diagnostic);
        Ty::Any
    }

    /// Checks the arguments of a use of `signature`: arity, then the type of
    /// each argument. Arguments are resolved even when the arity is wrong,
    /// so undeclared variables are still reported.
    pub(super) fn arguments(
        &mut self,
        what: &str,
        signature: &Signature<'_>,
        name: &Name,
        args: &[Term],
        span: Span,
    ) {
        let n_expected = signature.params.len();
        if args.len() != n_expected {
            self.out.push(
                Diagnostic::error(
                    Code::WrongArity,
                    span,
                    format!(
                        "wrong number of arguments for {what} `{}`: found {}, expected {n_expected}",
                        name.text,
                        args.len()
                    ),
                )
                .with_label(format!("{} argument{}", args.len(), plural(args.len())))
                .with_secondary(signature.skeleton.span, "declared here")
                .with_help(format!("use it as declared: {}", skeleton_text(signature.skeleton))),
            );
            for arg in args {
                self.term(arg);
            }
            return;
        }
        for (idx, (arg, slot)) in args.iter().zip(&signature.params).enumerate() {
            let value = self.term(arg);
            self.expect_type(&value, slot, arg.name(), || {
                (
                    format!("{what} `{}`", name.text),
                    signature.skeleton.params[idx].name.span,
                    skeleton_text(signature.skeleton),
                )
            });
        }
    }

    /// Reports `value` not fitting `slot`. `context` gives the owner for the
    /// message, the declaration to point at and the `help:` text; it is
    /// only built on the error path.
    pub(super) fn expect_type(
        &mut self,
        value: &Ty,
        slot: &Ty,
        arg: &Name,
        context: impl FnOnce() -> (String, Span, String),
    ) {
        if self.env.types.fits(value, slot) {
            return;
        }
        let (owner, declared_at, help) = context();
        let value_text = self.env.types.display(value);
        let slot_text = self.env.types.display(slot);
        self.out.push(
            Diagnostic::error(
                Code::WrongArgumentType,
                arg.span,
                format!(
                    "argument `{}` of {owner} has type `{value_text}`, expected `{slot_text}`",
                    arg.text
                ),
            )
            .with_label(format!("has type `{value_text}`"))
            .with_secondary(declared_at, format!("expects `{slot_text}`"))
            .with_help(format!("pass a `{slot_text}`: {help}")),
        );
    }

    /// A predicate atom (or `(= t1 t2)`).
    pub(super) fn atom(&mut self, atom: &Atom) {
        if atom.predicate.text == "=" {
            self.features.note(Feature::Equality, atom.span);
            for arg in &atom.args {
                self.term(arg);
            }
            return;
        }
        let env = self.env;
        match env.predicate(&atom.predicate.text) {
            Some(signature) => self.arguments(
                "predicate",
                signature,
                &atom.predicate,
                &atom.args,
                atom.span,
            ),
            None => {
                self.unknown_predicate(atom);
                for arg in &atom.args {
                    self.term(arg);
                }
            }
        }
    }

    fn unknown_predicate(&mut self, atom: &Atom) {
        let name = &atom.predicate;
        let mut diagnostic = Diagnostic::error(
            Code::UnknownPredicate,
            name.span,
            format!(
                "unknown predicate `{}`, expected one declared in `:predicates`",
                name.text
            ),
        )
        .with_label("not declared")
        .with_help(format!(
            "declare it: (:predicates ... {})",
            placeholder_skeleton(&name.text, atom.args.len())
        ));
        let env = self.env;
        let candidates = env
            .predicates
            .iter()
            .map(|it| it.skeleton.name.text.as_str());
        if let Some(near) = similar(&name.text, candidates) {
            if let Some(signature) = env.predicate(near) {
                diagnostic = diagnostic
                    .with_secondary(
                        signature.skeleton.name.span,
                        "a predicate with a similar name",
                    )
                    .with_note(format!("did you mean `{near}`?"));
            }
        }
        self.out.push(diagnostic);
    }

    /// A goal description.
    pub(super) fn gd(&mut self, gd: &'e Gd) {
        match &gd.kind {
            GdKind::Atom(atom) => self.atom(atom),
            GdKind::Not(inner) => {
                // `(not (= ?a ?b))` is covered by `:equality` alone in every
                // planner we know of, so it does not count as a negative
                // precondition.
                let is_inequality =
                    matches!(&inner.kind, GdKind::Atom(atom) if atom.predicate.text == "=");
                if !is_inequality {
                    self.features.note(Feature::NegativePreconditions, gd.span);
                }
                self.gd(inner);
            }
            GdKind::And(parts) => {
                for part in parts {
                    self.gd(part);
                }
            }
            GdKind::Or(parts) => {
                self.features
                    .note(Feature::DisjunctivePreconditions, gd.span);
                for part in parts {
                    self.gd(part);
                }
            }
            GdKind::Imply(condition, consequence) => {
                self.features
                    .note(Feature::DisjunctivePreconditions, gd.span);
                self.gd(condition);
                self.gd(consequence);
            }
            GdKind::Exists(vars, body) => {
                self.features
                    .note(Feature::ExistentialPreconditions, gd.span);
                let mark = self.bind(vars);
                self.gd(body);
                self.unbind(mark);
            }
            GdKind::Forall(vars, body) => {
                self.features.note(Feature::UniversalPreconditions, gd.span);
                let mark = self.bind(vars);
                self.gd(body);
                self.unbind(mark);
            }
            GdKind::Compare(_, left, right) => {
                self.features.note(Feature::NumericFluents, gd.span);
                self.num(left);
                self.num(right);
            }
            GdKind::Preference(_, body) => {
                self.features.note(Feature::Preferences, gd.span);
                self.gd(body);
            }
            GdKind::Timed(_, body) => self.gd(body),
            GdKind::Modal(_, numbers, bodies) => {
                self.features.note(Feature::Constraints, gd.span);
                for number in numbers {
                    super::values::number(number, self.out);
                }
                for body in bodies {
                    self.gd(body);
                }
            }
        }
    }

    /// A `:duration` constraint: like a goal, but anything other than
    /// `(= ?duration ...)` is a duration inequality.
    pub(super) fn duration(&mut self, gd: &'e Gd) {
        match &gd.kind {
            GdKind::Compare(op, left, right) => {
                if *op != CompOp::Eq {
                    self.features.note(Feature::DurationInequalities, gd.span);
                }
                self.num(left);
                self.num(right);
            }
            GdKind::And(parts) => {
                for part in parts {
                    self.duration(part);
                }
            }
            _ => self.gd(gd),
        }
    }

    /// A numeric expression.
    pub(super) fn num(&mut self, expr: &NumExpr) {
        match &expr.kind {
            NumExprKind::Number(number) => super::values::number(number, self.out),
            NumExprKind::Duration(_) | NumExprKind::TotalTime(_) => {}
            NumExprKind::Fluent(fluent) => self.fluent(fluent, false),
            NumExprKind::Op(_, operands) => {
                for operand in operands {
                    self.num(operand);
                }
            }
            NumExprKind::Neg(inner) => self.num(inner),
            NumExprKind::TimeSharp(span) => {
                self.features.note(Feature::ContinuousEffects, *span);
            }
            NumExprKind::IsViolated(name) => {
                self.features.note(Feature::Preferences, name.span);
            }
        }
    }

    /// The domain index, for lookups whose result outlives a `&mut self`.
    pub(super) fn env(&self) -> &'e DomainEnv<'e> {
        self.env
    }

    /// A use of a function; `assigned` when an effect writes it.
    pub(super) fn fluent(&mut self, fluent: &FluentTerm, assigned: bool) {
        let env = self.env;
        match env.function(&fluent.function.text) {
            Some(signature) => self.arguments(
                "function",
                signature,
                &fluent.function,
                &fluent.args,
                fluent.span,
            ),
            // `(total-time)` is how several metrics spell the built-in.
            None if !assigned && fluent.function.is("total-time") && fluent.args.is_empty() => {}
            None => {
                self.unknown_function(fluent, assigned);
                for arg in &fluent.args {
                    self.term(arg);
                }
            }
        }
    }

    fn unknown_function(&mut self, fluent: &FluentTerm, assigned: bool) {
        let name = &fluent.function;
        let (code, message) = if assigned {
            (
                Code::UndeclaredFluent,
                format!(
                    "fluent `{}` is assigned but never declared, expected it in `:functions`",
                    name.text
                ),
            )
        } else {
            (
                Code::UnknownFunction,
                format!(
                    "unknown function `{}`, expected one declared in `:functions`",
                    name.text
                ),
            )
        };
        let mut diagnostic = Diagnostic::error(code, name.span, message)
            .with_label("not declared")
            .with_help(format!(
                "declare it: (:functions ... {})",
                placeholder_skeleton(&name.text, fluent.args.len())
            ));
        let env = self.env;
        let candidates = env
            .functions
            .iter()
            .map(|it| it.skeleton.name.text.as_str());
        if let Some(near) = similar(&name.text, candidates) {
            if let Some(signature) = env.function(near) {
                diagnostic = diagnostic
                    .with_secondary(
                        signature.skeleton.name.span,
                        "a function with a similar name",
                    )
                    .with_note(format!("did you mean `{near}`?"));
            }
        }
        self.out.push(diagnostic);
    }

    /// An effect.
    pub(super) fn effect(&mut self, effect: &'e Effect) {
        match &effect.kind {
            // Equality is decided by the objects, not stored in a state:
            // no effect can make it true or false.
            EffectKind::Add(atom) | EffectKind::Delete(atom) if atom.predicate.is("=") => {
                self.out.push(
                    Diagnostic::error(
                        Code::EqualityInEffect,
                        atom.span,
                        format!(
                            "{} adds or deletes an equality, expected a predicate atom in an effect",
                            self.owner
                        ),
                    )
                    .with_label("`=` is no predicate an effect can change")
                    .with_help("move the comparison into the precondition"),
                );
            }
            EffectKind::Add(atom) | EffectKind::Delete(atom) => self.atom(atom),
            EffectKind::And(parts) => {
                for part in parts {
                    self.effect(part);
                }
            }
            EffectKind::Forall(vars, body) => {
                self.features.note(Feature::ConditionalEffects, effect.span);
                let mark = self.bind(vars);
                self.effect(body);
                self.unbind(mark);
            }
            EffectKind::When(condition, body) => {
                self.features.note(Feature::ConditionalEffects, effect.span);
                self.gd(condition);
                self.effect(body);
            }
            EffectKind::Assign(op, fluent, value) => {
                let is_action_cost = *op == AssignOp::Increase
                    && fluent.function.is("total-cost")
                    && fluent.args.is_empty();
                let feature = if is_action_cost {
                    Feature::ActionCosts
                } else {
                    Feature::NumericFluents
                };
                self.features.note(feature, effect.span);
                self.fluent(fluent, true);
                self.num(value);
            }
            EffectKind::AssignObject(fluent, value) => {
                self.features.note(Feature::ObjectFluents, effect.span);
                self.fluent(fluent, true);
                self.object_value(fluent, value);
            }
            EffectKind::Timed(_, body) => self.effect(body),
        }
    }

    /// The value assigned to an object fluent: `undefined`, or a term of
    /// the fluent's value type.
    pub(super) fn object_value(&mut self, fluent: &FluentTerm, value: &Term) {
        if matches!(value, Term::Name(name) if name.is("undefined")) {
            return;
        }
        let value_ty = self.term(value);
        let env = self.env;
        if let Some(signature) = env.function(&fluent.function.text) {
            let slot = signature.value.clone().unwrap_or(Ty::Any);
            self.expect_type(&value_ty, &slot, value.name(), || {
                (
                    format!("the value of `{}`", fluent.function.text),
                    signature.skeleton.name.span,
                    skeleton_text(signature.skeleton),
                )
            });
        }
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}
