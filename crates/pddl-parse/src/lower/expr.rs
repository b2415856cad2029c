//! Numeric expressions and fluent terms. BNF: `<f-exp>`, `<f-head>`.
use super::{describe, Lowerer};
use crate::ast::{ArithOp, FluentTerm, NumExpr, NumExprKind};
use crate::diagnostic::{Code, Diagnostic};
use crate::sexpr::{AtomKind, Sexpr};

pub(crate) const EXPR_HELP: &str = "a numeric expression is a number, a fluent `(f ?x ...)`, `(+ E E ...)`, `(- E E)`, `(- E)`, `(* E E ...)` or `(/ E E)`";

const FLUENT_HELP: &str =
    "a fluent is written `(f ?x obj ...)`, or `(f)` for one without arguments";

impl Lowerer<'_> {
    /// BNF `<f-exp>`, plus `?duration`, `#t`, `total-time` and
    /// `(is-violated NAME)` wherever they occur.
    pub(crate) fn num_expr(&mut self, node: Sexpr<'_>) -> Option<NumExpr> {
        let span = node.span();
        let kind = match node.atom_kind() {
            Some(AtomKind::Number) => NumExprKind::Number(self.to_number(node)),
            Some(AtomKind::Variable) if node.is_word("?duration") => NumExprKind::Duration(span),
            Some(AtomKind::Name) if node.is_word("#t") => NumExprKind::TimeSharp(span),
            Some(AtomKind::Name) if node.is_word("total-time") => NumExprKind::TotalTime(span),
            // An operator on its own is a typo for `(op ...)`, never a
            // 0-ary fluent named `-`.
            Some(AtomKind::Name) if matches!(node.text(), "+" | "-" | "*" | "/") => {
                return self.fail(
                    Code::ExpectedExpression,
                    span,
                    format!(
                        "expected a numeric expression, found the operator `{}` outside a list",
                        node.text()
                    ),
                    EXPR_HELP,
                )
            }
            Some(AtomKind::Name) => NumExprKind::Fluent(FluentTerm {
                function: self.to_name(node),
                args: Vec::new(),
                span,
            }),
            Some(_) => {
                return self.fail(
                    Code::ExpectedExpression,
                    span,
                    format!("expected a numeric expression, found {}", describe(node)),
                    EXPR_HELP,
                )
            }
            None if node.is_list() => return self.compound_expr(node),
            None => return None,
        };
        Some(NumExpr { kind, span })
    }

    #[inline(never)]
    fn compound_expr(&mut self, node: Sexpr<'_>) -> Option<NumExpr> {
        let span = node.span();
        let Some(head) = node.head() else {
            return self.fail(
                Code::ExpectedExpression,
                span,
                "expected a numeric expression, found `()`".to_owned(),
                EXPR_HELP,
            );
        };
        let op = match head.text() {
            "+" => Some(ArithOp::Add),
            "-" => Some(ArithOp::Sub),
            "*" => Some(ArithOp::Mul),
            "/" => Some(ArithOp::Div),
            _ => None,
        };
        let Some(op) = op else {
            // Some IPC files write `(total-time)` for `total-time`.
            if head.is_word("total-time") && node.children().nth(1).is_none() {
                return Some(NumExpr {
                    kind: NumExprKind::TotalTime(span),
                    span,
                });
            }
            if head.is_word("is-violated") && head.atom_kind() == Some(AtomKind::Name) {
                let name = self.name(
                    node.children().nth(1),
                    "a preference name after `is-violated`",
                    "write `(is-violated PREFERENCE-NAME)`",
                    node,
                )?;
                return Some(NumExpr {
                    kind: NumExprKind::IsViolated(name),
                    span,
                });
            }
            let fluent = self.fluent_term(node)?;
            return Some(NumExpr {
                kind: NumExprKind::Fluent(fluent),
                span,
            });
        };
        let mut operands = self.operands(node)?;
        let n_operands = operands.len();
        let kind = match (op, n_operands) {
            (ArithOp::Sub, 1) => NumExprKind::Neg(Box::new(operands.remove(0))),
            // Not PDDL, but ROSPlan's problem generator writes its metric as
            // `(+ (+ a b c))`, and POPF and VAL read it: the sum (or product)
            // of one term is that term.
            (ArithOp::Add | ArithOp::Mul, 1) => {
                self.diag(
                    Diagnostic::warning(
                        Code::SingleOperand,
                        span,
                        format!("`{}` with one operand, read as the operand", op.symbol()),
                    )
                    .with_help("write the operand alone, or give `+`/`*` two or more operands"),
                );
                return Some(operands.remove(0));
            }
            (ArithOp::Sub | ArithOp::Div, 2) | (ArithOp::Add | ArithOp::Mul, 2..) => {
                NumExprKind::Op(op, operands)
            }
            _ => return self.bad_operand_count(node, op, n_operands),
        };
        Some(NumExpr { kind, span })
    }

    #[cold]
    #[inline(never)]
    fn bad_operand_count(
        &mut self,
        node: Sexpr<'_>,
        op: ArithOp,
        n_operands: usize,
    ) -> Option<NumExpr> {
        let expected = match op {
            ArithOp::Sub => "one or two operands",
            ArithOp::Div => "two operands",
            ArithOp::Add | ArithOp::Mul => "at least two operands",
        };
        self.fail(
            Code::WrongOperandCount,
            node.span(),
            format!(
                "`{}` with {n_operands} operand{}, expected {expected}",
                op.symbol(),
                if n_operands == 1 { "" } else { "s" }
            ),
            EXPR_HELP,
        )
    }

    #[inline(never)]
    fn operands(&mut self, node: Sexpr<'_>) -> Option<Vec<NumExpr>> {
        let mut operands = Vec::new();
        let mut ok = true;
        for child in node.children().skip(1) {
            match self.num_expr(child) {
                Some(it) => operands.push(it),
                None => ok = false,
            }
        }
        ok.then_some(operands)
    }

    /// BNF `<f-head>`: `(f t1 ... tn)` or a bare `f`.
    pub(crate) fn fluent_term(&mut self, node: Sexpr<'_>) -> Option<FluentTerm> {
        if node.atom_kind() == Some(AtomKind::Name) {
            return Some(FluentTerm {
                function: self.to_name(node),
                args: Vec::new(),
                span: node.span(),
            });
        }
        if !node.is_list() {
            return self.fail(
                Code::ExpectedFluent,
                node.span(),
                format!("expected a fluent `(f ...)`, found {}", describe(node)),
                FLUENT_HELP,
            );
        }
        let mut children = node.children();
        let head = children.next();
        let function = match head {
            Some(it) if it.atom_kind() == Some(AtomKind::Name) => self.to_name(it),
            _ => {
                return self.fail(
                    Code::ExpectedFluent,
                    head.map_or(node.span(), Sexpr::span),
                    format!(
                        "expected a function name, found {}",
                        super::describe_opt(head)
                    ),
                    FLUENT_HELP,
                )
            }
        };
        let args = self.terms(children, FLUENT_HELP)?;
        Some(FluentTerm {
            function,
            args,
            span: node.span(),
        })
    }
}
