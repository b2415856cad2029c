//! Evaluation of numeric expressions and conditions in a [`State`].
//!
//! Conditions use three truth values. A comparison that reads an undefined
//! fluent is *unknown*; `not` keeps it unknown, `and` is false if any part
//! is false and otherwise unknown if any part is, `or` is true if any part is
//! true (Kleene logic). An unknown condition counts as false wherever a
//! decision is made. So `(not (> (f) 0))` with `(f)` undefined fails, as in
//! VAL (which rejects any read of an undefined value) and unlike ENHSP's
//! negation by failure (which would make it true); `(or (p) (> (f) 0))`
//! holds when `(p)` does.

use pddl_parse::ast::{self, ArithOp, GdKind, NumExprKind};

use super::state::{GroundAtom, State};
use super::world::{Bindings, World};

/// Why a value could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EvalError {
    /// A fluent without a value was read.
    #[error("fluent `{0}` is undefined")]
    Undefined(GroundAtom),
    /// A division by zero.
    #[error("division by zero in `{0}`")]
    DivisionByZero(String),
    /// A `?variable` with no binding.
    #[error("variable `{0}` is not bound")]
    UnboundVariable(String),
    /// A construct the sequential validator does not evaluate.
    #[error("{0} is not supported by the sequential validator")]
    Unsupported(String),
}

/// A truth value with "unknown" for conditions that read undefined fluents.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Truth {
    True,
    False,
    /// Reads this undefined fluent.
    Unknown(GroundAtom),
}

impl Truth {
    pub(crate) fn is_true(&self) -> bool {
        matches!(self, Truth::True)
    }

    fn from_bool(value: bool) -> Truth {
        if value {
            Truth::True
        } else {
            Truth::False
        }
    }

    fn negate(self) -> Truth {
        match self {
            Truth::True => Truth::False,
            Truth::False => Truth::True,
            unknown => unknown,
        }
    }
}

/// The value of a numeric expression. `total-time` is not available here
/// (use the metric evaluation); `?duration` only inside a durative action
/// (the bindings carry it); `#t` and `is-violated` are unsupported.
pub fn eval_num_expr(
    state: &State,
    expr: &ast::NumExpr,
    bindings: &Bindings,
) -> Result<f64, EvalError> {
    eval_num(state, expr, bindings, None)
}

/// Like [`eval_num_expr`], with `total-time` standing for `total_time`.
pub(crate) fn eval_num(
    state: &State,
    expr: &ast::NumExpr,
    bindings: &Bindings,
    total_time: Option<f64>,
) -> Result<f64, EvalError> {
    match &expr.kind {
        NumExprKind::Number(number) => Ok(number.value),
        NumExprKind::Fluent(fluent) => {
            let ground = ground_fluent(fluent, bindings)?;
            match (state.value(&ground), total_time) {
                (Some(value), _) => Ok(value),
                // IPC-2002 metrics write `(total-time)` as if it were a
                // fluent; with no such fluent declared it means the time.
                (None, Some(time)) if ground.name == "total-time" && ground.args.is_empty() => {
                    Ok(time)
                }
                (None, _) => Err(EvalError::Undefined(ground)),
            }
        }
        NumExprKind::Neg(inner) => Ok(-eval_num(state, inner, bindings, total_time)?),
        NumExprKind::Op(op, operands) => {
            let mut values = Vec::with_capacity(operands.len());
            for operand in operands {
                values.push(eval_num(state, operand, bindings, total_time)?);
            }
            apply_arith(*op, &values, expr, bindings)
        }
        NumExprKind::TotalTime(_) => total_time
            .ok_or_else(|| EvalError::Unsupported("`total-time` outside `:metric`".into())),
        NumExprKind::Duration(_) => bindings
            .duration()
            .ok_or_else(|| EvalError::Unsupported("`?duration`".into())),
        NumExprKind::TimeSharp(_) => Err(EvalError::Unsupported("`#t`".into())),
        NumExprKind::IsViolated(name) => Err(EvalError::Unsupported(format!(
            "`(is-violated {})`",
            name.text
        ))),
    }
}

fn apply_arith(
    op: ArithOp,
    values: &[f64],
    expr: &ast::NumExpr,
    bindings: &Bindings,
) -> Result<f64, EvalError> {
    let Some((first, rest)) = values.split_first() else {
        return Err(EvalError::Unsupported(format!(
            "`({})` without operands",
            op.symbol()
        )));
    };
    match op {
        ArithOp::Add => Ok(values.iter().sum()),
        ArithOp::Mul => Ok(values.iter().product()),
        // `(- a)` with one operand is a negation some files write this way.
        ArithOp::Sub if rest.is_empty() => Ok(-first),
        ArithOp::Sub => Ok(rest.iter().fold(*first, |acc, it| acc - it)),
        ArithOp::Div => rest.iter().try_fold(*first, |acc, divisor| {
            // PDDL 2.1 leaves `x / 0` undefined; VAL would compute inf or NaN
            // and carry on, which hides the mistake.
            if *divisor == 0.0 {
                Err(EvalError::DivisionByZero(super::print::num_expr(
                    expr, bindings,
                )))
            } else {
                Ok(acc / divisor)
            }
        }),
    }
}

/// Whether a condition holds in `state`. A comparison that reads an
/// undefined fluent is unknown; `not` keeps it unknown, `and`/`or` combine
/// as in Kleene logic, and an unknown result does not hold. So
/// `(not (> (f) 0))` fails with `(f)` undefined (VAL rejects any read of an
/// undefined value), while `(or (p) (> (f) 0))` holds when `(p)` does.
pub fn holds(
    world: &World<'_>,
    state: &State,
    gd: &ast::Gd,
    bindings: &Bindings,
) -> Result<bool, EvalError> {
    Ok(truth(world, state, gd, bindings)?.is_true())
}

pub(crate) fn truth(
    world: &World<'_>,
    state: &State,
    gd: &ast::Gd,
    bindings: &Bindings,
) -> Result<Truth, EvalError> {
    match &gd.kind {
        GdKind::Atom(atom) => atom_truth(state, atom, bindings),
        GdKind::Not(inner) => Ok(truth(world, state, inner, bindings)?.negate()),
        GdKind::And(parts) => {
            let mut res = Truth::True;
            for part in parts {
                match truth(world, state, part, bindings)? {
                    Truth::False => return Ok(Truth::False),
                    Truth::Unknown(fluent) if res.is_true() => res = Truth::Unknown(fluent),
                    _ => {}
                }
            }
            Ok(res)
        }
        GdKind::Or(parts) => {
            let mut res = Truth::False;
            for part in parts {
                match truth(world, state, part, bindings)? {
                    Truth::True => return Ok(Truth::True),
                    Truth::Unknown(fluent) if res == Truth::False => res = Truth::Unknown(fluent),
                    _ => {}
                }
            }
            Ok(res)
        }
        GdKind::Imply(antecedent, consequent) => match truth(world, state, antecedent, bindings)? {
            Truth::False => Ok(Truth::True),
            Truth::True => truth(world, state, consequent, bindings),
            Truth::Unknown(fluent) => match truth(world, state, consequent, bindings)? {
                Truth::True => Ok(Truth::True),
                _ => Ok(Truth::Unknown(fluent)),
            },
        },
        GdKind::Exists(variables, body) => {
            let mut res = Truth::False;
            for instance in super::witness::candidates(world, state, variables, body, bindings) {
                match truth(world, state, body, &instance)? {
                    Truth::True => return Ok(Truth::True),
                    Truth::Unknown(fluent) if res == Truth::False => res = Truth::Unknown(fluent),
                    _ => {}
                }
            }
            Ok(res)
        }
        GdKind::Forall(variables, body) => {
            let mut res = Truth::True;
            for instance in world.instantiations(variables, bindings) {
                match truth(world, state, body, &instance)? {
                    Truth::False => return Ok(Truth::False),
                    Truth::Unknown(fluent) if res.is_true() => res = Truth::Unknown(fluent),
                    _ => {}
                }
            }
            Ok(res)
        }
        GdKind::Compare(op, lhs, rhs) => {
            let values = (
                eval_num_expr(state, lhs, bindings),
                eval_num_expr(state, rhs, bindings),
            );
            match values {
                (Ok(left), Ok(right)) => Ok(Truth::from_bool(crate::numeric::compare(
                    *op,
                    left,
                    right,
                    world.tolerance,
                ))),
                (Err(EvalError::Undefined(fluent)), _) | (_, Err(EvalError::Undefined(fluent))) => {
                    Ok(Truth::Unknown(fluent))
                }
                (Err(error), _) | (_, Err(error)) => Err(error),
            }
        }
        GdKind::Preference(..) => Err(EvalError::Unsupported("`preference`".into())),
        GdKind::Timed(..) => Err(EvalError::Unsupported("timed conditions".into())),
        GdKind::Modal(op, ..) => Err(EvalError::Unsupported(format!("`{}`", op.keyword()))),
    }
}

fn atom_truth(state: &State, atom: &ast::Atom, bindings: &Bindings) -> Result<Truth, EvalError> {
    if atom.predicate.is("=") {
        let [left, right] = atom.args.as_slice() else {
            return Err(EvalError::Unsupported(format!(
                "`=` with {} arguments",
                atom.args.len()
            )));
        };
        return Ok(Truth::from_bool(
            resolve_term(left, bindings)? == resolve_term(right, bindings)?,
        ));
    }
    Ok(Truth::from_bool(
        state.contains(&ground_atom(atom, bindings)?),
    ))
}

/// The object a term denotes, lower case.
pub(crate) fn resolve_term(term: &ast::Term, bindings: &Bindings) -> Result<String, EvalError> {
    match term {
        ast::Term::Name(name) => Ok(name.key().into_owned()),
        ast::Term::Variable(name) => bindings
            .get(&name.key())
            .map(str::to_string)
            .ok_or_else(|| EvalError::UnboundVariable(name.text.clone())),
    }
}

fn ground_args(args: &[ast::Term], bindings: &Bindings) -> Result<Vec<String>, EvalError> {
    args.iter().map(|it| resolve_term(it, bindings)).collect()
}

pub(crate) fn ground_atom(atom: &ast::Atom, bindings: &Bindings) -> Result<GroundAtom, EvalError> {
    Ok(GroundAtom {
        name: atom.predicate.key().into_owned(),
        args: ground_args(&atom.args, bindings)?,
    })
}

pub(crate) fn ground_fluent(
    fluent: &ast::FluentTerm,
    bindings: &Bindings,
) -> Result<GroundAtom, EvalError> {
    Ok(GroundAtom {
        name: fluent.function.key().into_owned(),
        args: ground_args(&fluent.args, bindings)?,
    })
}
