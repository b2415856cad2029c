//! Walks over every [`Span`] and [`Trivia`] of a tree.
//!
//! The printer round trip is stated as "`parse(print(ast))` equals `ast`
//! ignoring spans", and the span-preserving writer is tested the same way.
//! [`clear_spans`] resets every span (comment spans included) so that two
//! trees can be compared with `==`; [`eq_ignoring_spans`] does that on
//! copies. [`eq_ignoring_layout`] also ignores the order of the `sections`
//! metadata, because the canonical printer writes sections in canonical
//! order while the source may have had `:constants` after `:functions`.
//!
//! ```
//! use pddl_parse::ast::Name;
//! use pddl_parse::{FileId, Span};
//! use pddl_parse::visit::eq_ignoring_spans;
//!
//! let parsed = Name { text: "truck".into(), span: Span::new(FileId(0), 4, 9) };
//! assert!(eq_ignoring_spans(&parsed, &Name::synthetic("truck")));
//! ```

use crate::ast::*;
use crate::span::Span;

/// What a walk does at each span and each trivia. Both default to nothing.
pub trait VisitMut {
    /// Called for every span, comment spans included.
    fn span(&mut self, span: &mut Span) {
        let _ = span;
    }
    /// Called for every trivia, before the spans of its comments.
    fn trivia(&mut self, trivia: &mut Trivia) {
        let _ = trivia;
    }
    /// Called for every identifier, before its span.
    fn name(&mut self, name: &mut Name) {
        let _ = name;
    }
    /// Called for every number literal, before its span.
    fn number(&mut self, number: &mut Number) {
        let _ = number;
    }
}

/// A tree node whose spans and trivia can be walked.
pub trait Walk {
    /// Visits every span and trivia of this node and its descendants, in
    /// source order.
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut);
}

/// Calls `f` on every span of `node` (comment spans included), mutably.
pub(crate) fn for_each_span_mut<T: Walk + ?Sized>(node: &mut T, f: impl FnMut(&mut Span)) {
    struct Spans<F>(F);
    impl<F: FnMut(&mut Span)> VisitMut for Spans<F> {
        fn span(&mut self, span: &mut Span) {
            (self.0)(span)
        }
    }
    node.walk_mut(&mut Spans(f));
}

/// Every comment attached anywhere in `node`, in walk order.
pub fn comments<T: Walk + Clone>(node: &T) -> Vec<Comment> {
    struct Collect(Vec<Comment>);
    impl VisitMut for Collect {
        fn trivia(&mut self, trivia: &mut Trivia) {
            self.0.extend(trivia.leading.iter().cloned());
            self.0.extend(trivia.trailing.iter().cloned());
        }
    }
    let mut copy = node.clone();
    let mut collect = Collect(Vec::new());
    copy.walk_mut(&mut collect);
    collect.0
}

/// Resets every span of `node` to `Span::default()`.
pub fn clear_spans<T: Walk + ?Sized>(node: &mut T) {
    for_each_span_mut(node, |span| *span = Span::default());
}

/// Sets every span of `node` to [`Span::SYNTHETIC`], as for a node built by
/// an edit.
pub(crate) fn make_synthetic<T: Walk + ?Sized>(node: &mut T) {
    for_each_span_mut(node, |span| *span = Span::SYNTHETIC);
}

/// Puts `node` in the form used to compare a tree with a template: no
/// spans, no comments, names lower-cased, numbers spelled canonically
/// (so `27.0` matches `27`).
pub(crate) fn normalize_for_matching<T: Walk + ?Sized>(node: &mut T) {
    struct Normalize;
    impl VisitMut for Normalize {
        fn span(&mut self, span: &mut Span) {
            *span = Span::default();
        }
        fn trivia(&mut self, trivia: &mut Trivia) {
            *trivia = Trivia::default();
        }
        fn name(&mut self, name: &mut Name) {
            name.text.make_ascii_lowercase();
        }
        fn number(&mut self, number: &mut Number) {
            number.lexeme = format_number(number.value);
        }
    }
    node.walk_mut(&mut Normalize);
}

/// Whether `a` and `b` are equal once every span is ignored.
pub fn eq_ignoring_spans<T: Walk + Clone + PartialEq>(a: &T, b: &T) -> bool {
    let (mut a, mut b) = (a.clone(), b.clone());
    clear_spans(&mut a);
    clear_spans(&mut b);
    a == b
}

/// Trees whose `sections` metadata can be put in canonical order.
pub trait Sections {
    /// The section list.
    fn sections_mut(&mut self) -> &mut Vec<Section>;
}

impl Sections for Domain {
    fn sections_mut(&mut self) -> &mut Vec<Section> {
        &mut self.sections
    }
}

impl Sections for Problem {
    fn sections_mut(&mut self) -> &mut Vec<Section> {
        &mut self.sections
    }
}

/// Whether two domains or problems are equal ignoring spans, the order of
/// their `sections` metadata and repeated sections (what the canonical
/// printer changes: it writes each section once, in canonical order).
pub fn eq_ignoring_layout<T: Walk + Sections + Clone + PartialEq>(a: &T, b: &T) -> bool {
    let (mut a, mut b) = (a.clone(), b.clone());
    for tree in [&mut a, &mut b] {
        clear_spans(tree);
        let sections = tree.sections_mut();
        sections.sort_by_key(|it| crate::print::section_rank(it.kind));
        // A section written twice is read as one; the printer writes it once
        // with the comments of both.
        let mut merged: Vec<Section> = Vec::with_capacity(sections.len());
        for section in sections.drain(..) {
            match merged.last_mut() {
                Some(last) if last.kind == section.kind => {
                    last.trivia.leading.extend(section.trivia.leading);
                    last.trivia.trailing.extend(section.trivia.trailing);
                }
                _ => merged.push(section),
            }
        }
        *sections = merged;
    }
    a == b
}

impl<T: Walk> Walk for Vec<T> {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        for it in self {
            it.walk_mut(visitor);
        }
    }
}

impl<T: Walk> Walk for Option<T> {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        if let Some(it) = self {
            it.walk_mut(visitor);
        }
    }
}

impl<T: Walk> Walk for Box<T> {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        (**self).walk_mut(visitor);
    }
}

impl Walk for Span {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        visitor.span(self);
    }
}

impl Walk for Comment {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        visitor.span(&mut self.span);
    }
}

impl Walk for Trivia {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        visitor.trivia(self);
        self.leading.walk_mut(visitor);
        self.trailing.walk_mut(visitor);
    }
}

impl Walk for Name {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        visitor.name(self);
        visitor.span(&mut self.span);
    }
}

impl Walk for Number {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        visitor.number(self);
        visitor.span(&mut self.span);
    }
}

impl Walk for Type {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        match self {
            Type::Name(name) => name.walk_mut(visitor),
            Type::Either(names, span) => {
                visitor.span(span);
                names.walk_mut(visitor);
            }
        }
    }
}

impl Walk for TypedName {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        self.trivia.walk_mut(visitor);
        self.name.walk_mut(visitor);
        self.ty.walk_mut(visitor);
    }
}

impl Walk for Term {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        match self {
            Term::Name(name) | Term::Variable(name) => name.walk_mut(visitor),
        }
    }
}

impl Walk for Atom {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        visitor.span(&mut self.span);
        self.predicate.walk_mut(visitor);
        self.args.walk_mut(visitor);
    }
}

impl Walk for FluentTerm {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        visitor.span(&mut self.span);
        self.function.walk_mut(visitor);
        self.args.walk_mut(visitor);
    }
}

impl Walk for Skeleton {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        self.trivia.walk_mut(visitor);
        visitor.span(&mut self.span);
        self.name.walk_mut(visitor);
        self.params.walk_mut(visitor);
    }
}

impl Walk for FunctionType {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        match self {
            FunctionType::Implicit => {}
            FunctionType::Number(span) => visitor.span(span),
            FunctionType::Object(ty) => ty.walk_mut(visitor),
        }
    }
}

impl Walk for FunctionDecl {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        self.skeleton.walk_mut(visitor);
        self.ty.walk_mut(visitor);
    }
}

impl Walk for NumExpr {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        visitor.span(&mut self.span);
        match &mut self.kind {
            NumExprKind::Number(number) => number.walk_mut(visitor),
            NumExprKind::Fluent(fluent) => fluent.walk_mut(visitor),
            NumExprKind::Op(_, operands) => operands.walk_mut(visitor),
            NumExprKind::Neg(operand) => operand.walk_mut(visitor),
            NumExprKind::Duration(span)
            | NumExprKind::TimeSharp(span)
            | NumExprKind::TotalTime(span) => visitor.span(span),
            NumExprKind::IsViolated(name) => name.walk_mut(visitor),
        }
    }
}

impl Walk for Gd {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        self.trivia.walk_mut(visitor);
        visitor.span(&mut self.span);
        match &mut self.kind {
            GdKind::Atom(atom) => atom.walk_mut(visitor),
            GdKind::Not(inner) | GdKind::Timed(_, inner) => inner.walk_mut(visitor),
            GdKind::And(parts) | GdKind::Or(parts) => parts.walk_mut(visitor),
            GdKind::Imply(condition, consequence) => {
                condition.walk_mut(visitor);
                consequence.walk_mut(visitor);
            }
            GdKind::Exists(vars, body) | GdKind::Forall(vars, body) => {
                vars.walk_mut(visitor);
                body.walk_mut(visitor);
            }
            GdKind::Compare(_, lhs, rhs) => {
                lhs.walk_mut(visitor);
                rhs.walk_mut(visitor);
            }
            GdKind::Preference(name, body) => {
                name.walk_mut(visitor);
                body.walk_mut(visitor);
            }
            GdKind::Modal(_, numbers, goals) => {
                numbers.walk_mut(visitor);
                goals.walk_mut(visitor);
            }
        }
    }
}

impl Walk for Effect {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        self.trivia.walk_mut(visitor);
        visitor.span(&mut self.span);
        match &mut self.kind {
            EffectKind::Add(atom) | EffectKind::Delete(atom) => atom.walk_mut(visitor),
            EffectKind::And(parts) => parts.walk_mut(visitor),
            EffectKind::Forall(vars, body) => {
                vars.walk_mut(visitor);
                body.walk_mut(visitor);
            }
            EffectKind::When(condition, body) => {
                condition.walk_mut(visitor);
                body.walk_mut(visitor);
            }
            EffectKind::Assign(_, fluent, expr) => {
                fluent.walk_mut(visitor);
                expr.walk_mut(visitor);
            }
            EffectKind::AssignObject(fluent, term) => {
                fluent.walk_mut(visitor);
                term.walk_mut(visitor);
            }
            EffectKind::Timed(_, body) => body.walk_mut(visitor),
        }
    }
}

impl Walk for Action {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        self.trivia.walk_mut(visitor);
        visitor.span(&mut self.span);
        self.name.walk_mut(visitor);
        self.parameters.walk_mut(visitor);
        self.precondition.walk_mut(visitor);
        self.effect.walk_mut(visitor);
    }
}

impl Walk for DurativeAction {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        self.trivia.walk_mut(visitor);
        visitor.span(&mut self.span);
        self.name.walk_mut(visitor);
        self.parameters.walk_mut(visitor);
        self.duration.walk_mut(visitor);
        self.condition.walk_mut(visitor);
        self.effect.walk_mut(visitor);
    }
}

impl Walk for Derived {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        self.trivia.walk_mut(visitor);
        visitor.span(&mut self.span);
        self.head.walk_mut(visitor);
        self.body.walk_mut(visitor);
    }
}

impl Walk for Structure {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        match self {
            Structure::Action(it) => it.walk_mut(visitor),
            Structure::Durative(it) => it.walk_mut(visitor),
            Structure::Derived(it) => it.walk_mut(visitor),
        }
    }
}

impl Walk for Section {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        self.trivia.walk_mut(visitor);
        visitor.span(&mut self.span);
    }
}

impl Walk for Domain {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        self.trivia.walk_mut(visitor);
        visitor.span(&mut self.span);
        self.name.walk_mut(visitor);
        self.requirements.walk_mut(visitor);
        self.types.walk_mut(visitor);
        self.constants.walk_mut(visitor);
        self.predicates.walk_mut(visitor);
        self.functions.walk_mut(visitor);
        self.constraints.walk_mut(visitor);
        self.structures.walk_mut(visitor);
        self.sections.walk_mut(visitor);
    }
}

impl Walk for InitElement {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        self.trivia.walk_mut(visitor);
        visitor.span(&mut self.span);
        match &mut self.kind {
            InitKind::Atom(atom) | InitKind::Not(atom) => atom.walk_mut(visitor),
            InitKind::Assign(fluent, expr) => {
                fluent.walk_mut(visitor);
                expr.walk_mut(visitor);
            }
            InitKind::AssignObject(fluent, name) => {
                fluent.walk_mut(visitor);
                name.walk_mut(visitor);
            }
            InitKind::At(time, inner) => {
                time.walk_mut(visitor);
                inner.walk_mut(visitor);
            }
        }
    }
}

impl Walk for Metric {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        visitor.span(&mut self.span);
        self.expr.walk_mut(visitor);
    }
}

impl Walk for Problem {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        self.trivia.walk_mut(visitor);
        visitor.span(&mut self.span);
        self.name.walk_mut(visitor);
        self.domain.walk_mut(visitor);
        self.requirements.walk_mut(visitor);
        self.objects.walk_mut(visitor);
        self.init.walk_mut(visitor);
        self.goal.walk_mut(visitor);
        self.constraints.walk_mut(visitor);
        self.metric.walk_mut(visitor);
        self.sections.walk_mut(visitor);
    }
}

impl Walk for PddlFile {
    fn walk_mut(&mut self, visitor: &mut dyn VisitMut) {
        match self {
            PddlFile::Domain(domain) => domain.walk_mut(visitor),
            PddlFile::Problem(problem) => problem.walk_mut(visitor),
        }
    }
}
