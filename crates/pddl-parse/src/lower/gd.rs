//! Goal descriptions. BNF: `<GD>`, `<pre-GD>`, `<da-GD>`, `<con-GD>`.
use super::typed::Entries;
use super::{describe, describe_opt, Lowerer};
use crate::ast::{Atom, CompOp, Gd, GdKind, ModalOp, Number, TimeSpec};
use crate::diagnostic::Code;
use crate::sexpr::{AtomKind, NodeKind, Sexpr};

pub(crate) const GD_HELP: &str = "a goal is `(PREDICATE ARG ...)`, `(and GD ...)`, `(or GD ...)`, `(not GD)`, `(imply GD GD)`, `(exists (?x - type) GD)`, `(forall (?x - type) GD)` or a comparison `(< E E)` with `<`, `<=`, `=`, `>=`, `>`";

const ATOM_HELP: &str = "an atom is `(PREDICATE ?x obj ...)`";

/// Where a goal appears: durative conditions read `(at start GD)` as a
/// timed condition, elsewhere `(at end GD)` is the PDDL 3 modal operator.
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum GdContext {
    /// Preconditions, goals, constraints, derived bodies.
    Plain,
    /// `:condition` and `:duration` of a durative action.
    Durative,
}

impl Lowerer<'_> {
    /// Lowers one goal description.
    pub(crate) fn gd(&mut self, node: Sexpr<'_>, ctx: GdContext) -> Option<Gd> {
        match node.kind() {
            NodeKind::Error => return None,
            NodeKind::Atom(_) => {
                return self.fail(
                    Code::ExpectedGoal,
                    node.span(),
                    format!("expected a goal `( ... )`, found {}", describe(node)),
                    GD_HELP,
                )
            }
            NodeKind::List => {}
        }
        let kind = self.gd_kind(node, ctx)?;
        let trivia = self.trivia(node);
        Some(Gd {
            kind,
            span: node.span(),
            trivia,
        })
    }

    /// Dispatches on the head word. Every form lives in its own function so
    /// that this frame, which sits on the stack once per nesting level,
    /// stays small even in debug builds.
    fn gd_kind(&mut self, node: Sexpr<'_>, ctx: GdContext) -> Option<GdKind> {
        let Some(head) = node.head() else {
            return Some(GdKind::And(Vec::new()));
        };
        if head.atom_kind() != Some(AtomKind::Name) {
            return self.bad_goal_head(head);
        }
        let args: Vec<Sexpr<'_>> = node.children().skip(1).collect();
        let word = head.text();
        let lower = |it: &str| word.eq_ignore_ascii_case(it);
        if lower("and") {
            return self.gds(&args, ctx).map(GdKind::And);
        }
        if lower("or") {
            return self.gds(&args, ctx).map(GdKind::Or);
        }
        if lower("not") {
            return self.negation(node, &args, ctx);
        }
        if lower("imply") {
            return self.implication(node, &args, ctx);
        }
        if lower("exists") || lower("forall") {
            return self.quantifier(node, &args, lower("exists"), ctx);
        }
        if let Some(op) = comparison(word) {
            return self.compare(node, head, op, &args);
        }
        if lower("preference") {
            return self.preference(node, &args, ctx);
        }
        if let Some(timed) = self.timed(&args, word, ctx) {
            return timed;
        }
        if let Some(op) = modal(word) {
            if args.last().is_some_and(|it| it.is_list()) {
                return self.modal(node, op, &args, ctx);
            }
        }
        self.atom_parts(node).map(GdKind::Atom)
    }

    #[cold]
    #[inline(never)]
    fn bad_goal_head(&mut self, head: Sexpr<'_>) -> Option<GdKind> {
        self.fail(
            Code::ExpectedGoal,
            head.span(),
            format!(
                "expected a predicate name or a connective such as `and`, found {}",
                describe(head)
            ),
            GD_HELP,
        )
    }

    #[inline(never)]
    fn negation(&mut self, node: Sexpr<'_>, args: &[Sexpr<'_>], ctx: GdContext) -> Option<GdKind> {
        let [inner] = self.arity::<1>(node, args, "`not` takes one goal: `(not GD)`")?;
        Some(GdKind::Not(Box::new(self.gd(inner, ctx)?)))
    }

    #[inline(never)]
    fn implication(
        &mut self,
        node: Sexpr<'_>,
        args: &[Sexpr<'_>],
        ctx: GdContext,
    ) -> Option<GdKind> {
        let [cond, then] =
            self.arity::<2>(node, args, "`imply` takes two goals: `(imply GD GD)`")?;
        let cond = self.gd(cond, ctx);
        let then = self.gd(then, ctx);
        Some(GdKind::Imply(Box::new(cond?), Box::new(then?)))
    }

    #[inline(never)]
    fn quantifier(
        &mut self,
        node: Sexpr<'_>,
        args: &[Sexpr<'_>],
        is_exists: bool,
        ctx: GdContext,
    ) -> Option<GdKind> {
        let help = "write `(exists (?x - type ...) GD)` or `(forall (?x - type ...) GD)`";
        let [vars, body] = self.arity::<2>(node, args, help)?;
        let vars = self.variables(vars, help)?;
        let body = Box::new(self.gd(body, ctx)?);
        Some(if is_exists {
            GdKind::Exists(vars, body)
        } else {
            GdKind::Forall(vars, body)
        })
    }

    #[inline(never)]
    fn compare(
        &mut self,
        node: Sexpr<'_>,
        head: Sexpr<'_>,
        op: CompOp,
        args: &[Sexpr<'_>],
    ) -> Option<GdKind> {
        let help = "a comparison is `(OP E E)` with OP one of `<`, `<=`, `=`, `>=`, `>`";
        let [left, right] = self.arity::<2>(node, args, help)?;
        if op == CompOp::Eq && is_term_atom(left) && is_term_atom(right) {
            let args = self.terms([left, right].into_iter(), ATOM_HELP)?;
            return Some(GdKind::Atom(Atom {
                predicate: self.to_name(head),
                args,
                span: node.span(),
            }));
        }
        let left = self.num_expr(left);
        let right = self.num_expr(right);
        Some(GdKind::Compare(op, left?, right?))
    }

    #[inline(never)]
    fn preference(
        &mut self,
        node: Sexpr<'_>,
        args: &[Sexpr<'_>],
        ctx: GdContext,
    ) -> Option<GdKind> {
        let help = "write `(preference NAME GD)` or `(preference GD)`";
        match args {
            [body] => Some(GdKind::Preference(None, Box::new(self.gd(*body, ctx)?))),
            [name, body] => {
                let name = self.name(Some(*name), "a preference name", help, node)?;
                Some(GdKind::Preference(
                    Some(name),
                    Box::new(self.gd(*body, ctx)?),
                ))
            }
            _ => self.fail(
                Code::WrongOperandCount,
                node.span(),
                format!(
                    "`preference` with {} arguments, expected a name and a goal",
                    args.len()
                ),
                help,
            ),
        }
    }

    /// `(at start GD)`, `(at end GD)`, `(over all GD)`; `None` when the
    /// list is not of that shape (so `(at ?x ?y)` stays an atom).
    #[inline(never)]
    fn timed(&mut self, args: &[Sexpr<'_>], word: &str, ctx: GdContext) -> Option<Option<GdKind>> {
        let [when, body] = args else {
            return None;
        };
        if !body.is_list() {
            return None;
        }
        let spec = if word.eq_ignore_ascii_case("at") && when.is_word("start") {
            TimeSpec::AtStart
        } else if word.eq_ignore_ascii_case("at") && when.is_word("end") {
            TimeSpec::AtEnd
        } else if word.eq_ignore_ascii_case("over") && when.is_word("all") {
            TimeSpec::OverAll
        } else {
            return None;
        };
        let inner = match self.gd(*body, ctx) {
            Some(it) => Box::new(it),
            None => return Some(None),
        };
        Some(Some(match (spec, ctx) {
            (TimeSpec::AtEnd, GdContext::Plain) => {
                GdKind::Modal(ModalOp::AtEnd, Vec::new(), vec![*inner])
            }
            _ => GdKind::Timed(spec, inner),
        }))
    }

    fn modal(
        &mut self,
        node: Sexpr<'_>,
        op: ModalOp,
        args: &[Sexpr<'_>],
        ctx: GdContext,
    ) -> Option<GdKind> {
        let (n_numbers, n_goals) = match op {
            ModalOp::AtEnd | ModalOp::Always | ModalOp::Sometime | ModalOp::AtMostOnce => (0, 1),
            ModalOp::SometimeAfter | ModalOp::SometimeBefore => (0, 2),
            ModalOp::Within | ModalOp::HoldAfter => (1, 1),
            ModalOp::AlwaysWithin => (1, 2),
            ModalOp::HoldDuring => (2, 1),
        };
        let help = modal_help(op);
        if args.len() != n_numbers + n_goals {
            return self.fail(
                Code::WrongOperandCount,
                node.span(),
                format!(
                    "`{}` with {} arguments, expected {}",
                    op.keyword(),
                    args.len(),
                    n_numbers + n_goals
                ),
                help,
            );
        }
        let mut numbers: Vec<Number> = Vec::new();
        for arg in &args[..n_numbers] {
            if arg.atom_kind() != Some(AtomKind::Number) {
                return self.fail(
                    Code::ExpectedNumber,
                    arg.span(),
                    format!(
                        "expected a number in `{}`, found {}",
                        op.keyword(),
                        describe(*arg)
                    ),
                    help,
                );
            }
            numbers.push(self.to_number(*arg));
        }
        let goals = self.gds(&args[n_numbers..], ctx)?;
        Some(GdKind::Modal(op, numbers, goals))
    }

    /// Lowers all goals, reporting every broken one.
    pub(crate) fn gds(&mut self, nodes: &[Sexpr<'_>], ctx: GdContext) -> Option<Vec<Gd>> {
        let mut res = Vec::with_capacity(nodes.len());
        let mut ok = true;
        for node in nodes {
            match self.gd(*node, ctx) {
                Some(it) => res.push(it),
                None => ok = false,
            }
        }
        ok.then_some(res)
    }

    /// Checks that a form has exactly `N` arguments.
    pub(crate) fn arity<'a, const N: usize>(
        &mut self,
        node: Sexpr<'_>,
        args: &[Sexpr<'a>],
        help: &str,
    ) -> Option<[Sexpr<'a>; N]> {
        match <[Sexpr<'a>; N]>::try_from(args) {
            Ok(it) => Some(it),
            Err(_) => {
                let head = node.head().map_or("", Sexpr::text);
                self.fail(
                    Code::WrongOperandCount,
                    node.span(),
                    format!(
                        "`{head}` with {} argument{}, expected {N}",
                        args.len(),
                        if args.len() == 1 { "" } else { "s" }
                    ),
                    help,
                )
            }
        }
    }

    /// `(?x ?y - type ...)` of a quantifier.
    pub(crate) fn variables(
        &mut self,
        node: Sexpr<'_>,
        help: &str,
    ) -> Option<Vec<crate::ast::TypedName>> {
        if !node.is_list() {
            return self.fail(
                Code::ExpectedVariable,
                node.span(),
                format!(
                    "expected a variable list `(?x - type ...)`, found {}",
                    describe(node)
                ),
                help,
            );
        }
        self.typed_list(node.children(), Entries::Variables, help)
    }

    /// `(predicate t1 ... tn)`.
    pub(crate) fn atom_parts(&mut self, node: Sexpr<'_>) -> Option<Atom> {
        if !node.is_list() {
            return self.fail(
                Code::ExpectedAtom,
                node.span(),
                format!(
                    "expected an atom `(PREDICATE ...)`, found {}",
                    describe(node)
                ),
                ATOM_HELP,
            );
        }
        let mut children = node.children();
        let head = children.next();
        let predicate = match head {
            Some(it) if it.atom_kind() == Some(AtomKind::Name) => self.to_name(it),
            _ => {
                return self.fail(
                    Code::ExpectedAtom,
                    head.map_or(node.span(), Sexpr::span),
                    format!("expected a predicate name, found {}", describe_opt(head)),
                    ATOM_HELP,
                )
            }
        };
        let args = self.terms(children, ATOM_HELP)?;
        Some(Atom {
            predicate,
            args,
            span: node.span(),
        })
    }
}

/// Whether an `=` operand is an object term rather than a numeric one.
fn is_term_atom(node: Sexpr<'_>) -> bool {
    match node.atom_kind() {
        Some(AtomKind::Variable) => !node.is_word("?duration"),
        Some(AtomKind::Name) => !node.is_word("#t") && !node.is_word("total-time"),
        _ => false,
    }
}

pub(crate) fn comparison(word: &str) -> Option<CompOp> {
    Some(match word {
        "<" => CompOp::Lt,
        "<=" => CompOp::Le,
        "=" => CompOp::Eq,
        ">=" => CompOp::Ge,
        ">" => CompOp::Gt,
        _ => return None,
    })
}

fn modal(word: &str) -> Option<ModalOp> {
    let ops = [
        ModalOp::Always,
        ModalOp::Sometime,
        ModalOp::Within,
        ModalOp::AtMostOnce,
        ModalOp::SometimeAfter,
        ModalOp::SometimeBefore,
        ModalOp::AlwaysWithin,
        ModalOp::HoldDuring,
        ModalOp::HoldAfter,
    ];
    ops.into_iter()
        .find(|op| word.eq_ignore_ascii_case(op.keyword()))
}

fn modal_help(op: ModalOp) -> &'static str {
    match op {
        ModalOp::AtEnd => "write `(at end GD)`",
        ModalOp::Always => "write `(always GD)`",
        ModalOp::Sometime => "write `(sometime GD)`",
        ModalOp::Within => "write `(within NUMBER GD)`",
        ModalOp::AtMostOnce => "write `(at-most-once GD)`",
        ModalOp::SometimeAfter => "write `(sometime-after GD GD)`",
        ModalOp::SometimeBefore => "write `(sometime-before GD GD)`",
        ModalOp::AlwaysWithin => "write `(always-within NUMBER GD GD)`",
        ModalOp::HoldDuring => "write `(hold-during NUMBER NUMBER GD)`",
        ModalOp::HoldAfter => "write `(hold-after NUMBER GD)`",
    }
}
