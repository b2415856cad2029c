//! The one numeric semantics of the planner: how comparisons decide, how
//! much float rounding is forgiven, what division by zero and undefined
//! values mean. The grounder, the search, the heuristics, the validator and
//! adkra all decide through this module.
//!
//! The rule (exact by default): a comparison decides as it would in exact
//! rational arithmetic, the way unified-planning's validator judges. Values
//! are `f64`, so a difference within float rounding of zero
//! ([`ROUNDING`] relative to the size of the numbers that produced it) *is*
//! zero: `(= (f) 0.3)` holds after three `(increase (f) 0.1)`, and
//! `(< a b)` fails at `a = b` and at `a = b` plus rounding. Nothing wider is
//! forgiven: `(< a b)` fails at `a = b + 1e-6`.
//!
//! [`Tolerance::Val`] reproduces VAL's verdicts for people who compare
//! with VAL: `lhs - rhs` is compared with an absolute slack (VAL's
//! `tooSmall`, 1e-4), so `>` accepts equality; only the validator offers it.
//!
//! Division by zero and reads of undefined fluents make an expression
//! undefined (NaN in the ground task); every comparison of an undefined
//! value is false, so an action that reads one in its condition or in the
//! right-hand side of an effect is not applicable (PDDL 2.1). One reading
//! is VAL's rather than PDDL 2.1's: `increase`, `decrease` and `scale-*`
//! of a fluent `:init` leaves unset start from 0. Public benchmarks rely on
//! it (IPC-2023 sugar never sets `in-storage`), and planner and validator
//! agree on it; the checker warns where a domain does it
//! (`update-of-unset-fluent`), the validator names every fluent a plan
//! started so, and its strict mode judges as PDDL 2.1 and
//! unified-planning do.

/// Rounding forgiven, relative to the magnitude of the operands: about
/// 4500 ulps, far above what a chain of a few thousand float operations
/// accumulates, far below any difference a modeller writes.
pub(crate) const ROUNDING: f64 = 1e-9;

#[cfg(test)]
/// VAL's absolute comparison slack (`tooSmall` in VAL's `Comparison`).
pub(crate) const VAL_EPSILON: f64 = 1e-4;

/// Which rule judges a comparison.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Tolerance {
    /// Exact arithmetic up to float rounding (the default everywhere).
    #[default]
    Exact,
    /// VAL's absolute slack `epsilon` (its default is [`VAL_EPSILON`]).
    Val(f64),
}

/// Whether `value >= 0`, for a value computed from numbers whose absolute
/// values add up to `scale`. False for NaN (undefined).
#[inline]
pub(crate) fn non_negative(value: f64, scale: f64) -> bool {
    value >= -slack(scale)
}

/// Whether `value > 0` beyond rounding (see [`non_negative`]).
#[inline]
pub fn positive(value: f64, scale: f64) -> bool {
    value > slack(scale)
}

/// The rounding forgiven at `scale`; finite, so an infinite value still
/// compares as infinite.
#[inline]
fn slack(scale: f64) -> f64 {
    (ROUNDING * scale).min(f64::MAX)
}

/// `lhs op rhs` under `tolerance`. False when either side is NaN.
pub fn compare(op: pddl_parse::ast::CompOp, lhs: f64, rhs: f64, tolerance: Tolerance) -> bool {
    use pddl_parse::ast::CompOp;
    if lhs.is_nan() || rhs.is_nan() {
        return false;
    }
    let difference = lhs - rhs;
    match tolerance {
        Tolerance::Exact => {
            // Equal operands (infinities included, whose difference is NaN).
            if lhs == rhs {
                return matches!(op, CompOp::Ge | CompOp::Le | CompOp::Eq);
            }
            let scale = lhs.abs() + rhs.abs();
            match op {
                CompOp::Gt => positive(difference, scale),
                CompOp::Ge => non_negative(difference, scale),
                CompOp::Lt => positive(-difference, scale),
                CompOp::Le => non_negative(-difference, scale),
                CompOp::Eq => non_negative(difference, scale) && non_negative(-difference, scale),
            }
        }
        Tolerance::Val(epsilon) => match op {
            CompOp::Gt => difference > -epsilon,
            CompOp::Ge => difference >= -epsilon,
            CompOp::Lt => difference < epsilon,
            CompOp::Le => difference <= epsilon,
            CompOp::Eq => difference.abs() < epsilon,
        },
    }
}

/// `a / b`; `None` (undefined) when `b` is zero.
#[inline]
pub fn divide(a: f64, b: f64) -> Option<f64> {
    if b == 0.0 {
        None
    } else {
        Some(a / b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pddl_parse::ast::CompOp;

    #[test]
    fn rounding_never_flips_a_verdict() {
        let three_tenths = 0.1 + 0.1 + 0.1;
        assert_ne!(three_tenths, 0.3);
        assert!(compare(CompOp::Eq, three_tenths, 0.3, Tolerance::Exact));
        assert!(!compare(CompOp::Gt, three_tenths, 0.3, Tolerance::Exact));
        assert!(compare(CompOp::Le, three_tenths, 0.3, Tolerance::Exact));
        assert!(!compare(CompOp::Lt, 0.3, three_tenths, Tolerance::Exact));
    }

    #[test]
    fn strict_is_strict_and_nothing_wider_is_forgiven() {
        assert!(!compare(CompOp::Lt, 5.0, 5.0, Tolerance::Exact));
        assert!(!compare(CompOp::Gt, 5.0 - 1e-6, 5.0, Tolerance::Exact));
        assert!(!compare(CompOp::Ge, 5.0 - 1e-6, 5.0, Tolerance::Exact));
        assert!(compare(CompOp::Lt, 5.0 - 1e-6, 5.0, Tolerance::Exact));
        assert!(!compare(CompOp::Eq, 1e6, 1e6 + 0.01, Tolerance::Exact));
    }

    #[test]
    fn val_mode_takes_equality_for_strict() {
        assert!(compare(CompOp::Lt, 5.0, 5.0, Tolerance::Val(VAL_EPSILON)));
        assert!(compare(
            CompOp::Gt,
            5.0 - 0.5e-4,
            5.0,
            Tolerance::Val(VAL_EPSILON)
        ));
        assert!(!compare(
            CompOp::Gt,
            5.0 - 2e-4,
            5.0,
            Tolerance::Val(VAL_EPSILON)
        ));
    }

    #[test]
    fn undefined_is_never_true() {
        for op in [CompOp::Lt, CompOp::Le, CompOp::Eq, CompOp::Ge, CompOp::Gt] {
            assert!(!compare(op, f64::NAN, 1.0, Tolerance::Exact));
            assert!(!compare(op, 1.0, f64::NAN, Tolerance::Val(VAL_EPSILON)));
        }
        assert_eq!(divide(1.0, 0.0), None);
        assert!(!non_negative(f64::NAN, 1.0) && !positive(f64::NAN, 1.0));
    }

    #[test]
    fn infinities_compare_exactly() {
        assert!(compare(
            CompOp::Ge,
            f64::INFINITY,
            f64::INFINITY,
            Tolerance::Exact
        ));
        assert!(!compare(
            CompOp::Gt,
            f64::INFINITY,
            f64::INFINITY,
            Tolerance::Exact
        ));
        assert!(compare(CompOp::Gt, f64::INFINITY, 1e300, Tolerance::Exact));
    }
}
