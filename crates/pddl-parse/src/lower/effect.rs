//! Effects. BNF: `<effect>`, `<c-effect>`, `<p-effect>`, `<da-effect>`.
use super::gd::GdContext;
use super::{describe, Lowerer};
use crate::ast::{AssignOp, Effect, EffectKind, Term, TimeSpec};
use crate::diagnostic::Code;
use crate::sexpr::{AtomKind, NodeKind, Sexpr};

pub(crate) const EFFECT_HELP: &str = "an effect is `(PREDICATE ARG ...)`, `(not ATOM)`, `(and EFFECT ...)`, `(forall (?x - type) EFFECT)`, `(when GD EFFECT)` or `(OP (f ...) E)` with OP one of `assign`, `increase`, `decrease`, `scale-up`, `scale-down`";

impl Lowerer<'_> {
    /// Lowers one effect; `durative` allows `(at start ...)`/`(at end ...)`.
    pub(crate) fn effect(&mut self, node: Sexpr<'_>, durative: bool) -> Option<Effect> {
        match node.kind() {
            NodeKind::Error => return None,
            NodeKind::Atom(_) => {
                return self.fail(
                    Code::ExpectedEffect,
                    node.span(),
                    format!("expected an effect `( ... )`, found {}", describe(node)),
                    EFFECT_HELP,
                )
            }
            NodeKind::List => {}
        }
        let kind = self.effect_kind(node, durative)?;
        let trivia = self.trivia(node);
        Some(Effect {
            kind,
            span: node.span(),
            trivia,
        })
    }

    /// Dispatches on the head word; each form has its own function so this
    /// per-level frame stays small (see `gd_kind`).
    fn effect_kind(&mut self, node: Sexpr<'_>, durative: bool) -> Option<EffectKind> {
        let Some(head) = node.head() else {
            return Some(EffectKind::And(Vec::new()));
        };
        if head.atom_kind() != Some(AtomKind::Name) {
            return self.bad_effect_head(head);
        }
        let args: Vec<Sexpr<'_>> = node.children().skip(1).collect();
        let word = head.text();
        let lower = |it: &str| word.eq_ignore_ascii_case(it);
        if lower("and") {
            return self.effects(&args, durative).map(EffectKind::And);
        }
        if lower("not") {
            let [inner] = self.arity::<1>(node, &args, "write `(not ATOM)`")?;
            return self.atom_parts(inner).map(EffectKind::Delete);
        }
        if lower("forall") {
            return self.forall_effect(node, &args, durative);
        }
        if lower("when") {
            return self.when_effect(node, &args, durative);
        }
        if let Some(op) = assign_op(word) {
            return self.assign_effect(node, op, &args);
        }
        if let Some(timed) = self.timed_effect(&args, word, durative) {
            return timed;
        }
        self.atom_parts(node).map(EffectKind::Add)
    }

    #[cold]
    #[inline(never)]
    fn bad_effect_head(&mut self, head: Sexpr<'_>) -> Option<EffectKind> {
        self.fail(
            Code::ExpectedEffect,
            head.span(),
            format!(
                "expected a predicate name or `and`, `not`, `forall`, `when`, `increase`, ..., found {}",
                describe(head)
            ),
            EFFECT_HELP,
        )
    }

    #[inline(never)]
    fn effects(&mut self, args: &[Sexpr<'_>], durative: bool) -> Option<Vec<Effect>> {
        let mut parts = Vec::with_capacity(args.len());
        let mut ok = true;
        for arg in args {
            match self.effect(*arg, durative) {
                Some(it) => parts.push(it),
                None => ok = false,
            }
        }
        ok.then_some(parts)
    }

    #[inline(never)]
    fn forall_effect(
        &mut self,
        node: Sexpr<'_>,
        args: &[Sexpr<'_>],
        durative: bool,
    ) -> Option<EffectKind> {
        let help = "write `(forall (?x - type ...) EFFECT)`";
        let [vars, body] = self.arity::<2>(node, args, help)?;
        let vars = self.variables(vars, help)?;
        Some(EffectKind::Forall(
            vars,
            Box::new(self.effect(body, durative)?),
        ))
    }

    #[inline(never)]
    fn when_effect(
        &mut self,
        node: Sexpr<'_>,
        args: &[Sexpr<'_>],
        durative: bool,
    ) -> Option<EffectKind> {
        let [cond, body] = self.arity::<2>(node, args, "write `(when GD EFFECT)`")?;
        let ctx = if durative {
            GdContext::Durative
        } else {
            GdContext::Plain
        };
        let cond = self.gd(cond, ctx);
        let body = self.effect(body, durative);
        Some(EffectKind::When(cond?, Box::new(body?)))
    }

    #[inline(never)]
    fn assign_effect(
        &mut self,
        node: Sexpr<'_>,
        op: AssignOp,
        args: &[Sexpr<'_>],
    ) -> Option<EffectKind> {
        let help = "write `(OP (f ?x ...) E)`, e.g. `(increase (total-cost) 1)`";
        let [target, value] = self.arity::<2>(node, args, help)?;
        let fluent = self.fluent_term(target);
        if op == AssignOp::Assign && is_object_value(value) {
            let value = match value.atom_kind() {
                Some(AtomKind::Variable) => Term::Variable(self.to_name(value)),
                _ => Term::Name(self.to_name(value)),
            };
            return Some(EffectKind::AssignObject(fluent?, value));
        }
        let value = self.num_expr(value);
        Some(EffectKind::Assign(op, fluent?, value?))
    }

    /// `(at start EFFECT)`, `(at end EFFECT)`; `None` when not that shape.
    #[inline(never)]
    fn timed_effect(
        &mut self,
        args: &[Sexpr<'_>],
        word: &str,
        durative: bool,
    ) -> Option<Option<EffectKind>> {
        let [when, body] = args else {
            return None;
        };
        if !word.eq_ignore_ascii_case("at") || !body.is_list() {
            return None;
        }
        let spec = if when.is_word("start") {
            TimeSpec::AtStart
        } else if when.is_word("end") {
            TimeSpec::AtEnd
        } else {
            return None;
        };
        Some(
            self.effect(*body, durative)
                .map(|inner| EffectKind::Timed(spec, Box::new(inner))),
        )
    }
}

/// Whether the value of an `assign` is an object (object fluents) rather
/// than a number: a `?variable` other than `?duration`, or a plain name
/// such as `undefined`.
fn is_object_value(node: Sexpr<'_>) -> bool {
    match node.atom_kind() {
        Some(AtomKind::Variable) => !node.is_word("?duration"),
        Some(AtomKind::Name) => !node.is_word("#t") && !node.is_word("total-time"),
        _ => false,
    }
}

fn assign_op(word: &str) -> Option<AssignOp> {
    [
        AssignOp::Assign,
        AssignOp::Increase,
        AssignOp::Decrease,
        AssignOp::ScaleUp,
        AssignOp::ScaleDown,
    ]
    .into_iter()
    .find(|op| word.eq_ignore_ascii_case(op.keyword()))
}
