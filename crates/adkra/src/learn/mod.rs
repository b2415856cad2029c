//! Learning a new bound value (the paper's Algorithm 3 and beyond) and the
//! acceptance test of Algorithm 4.
//!
//! # How a learned value LV maps onto a comparison
//!
//! Every constraint is normalised to `x OP B` with the attribute `x` on the
//! left (a constraint written `(> B x)` is `x < B`; see
//! [`crate::attributes`]). An outlier above its nearest TD neighbour can only
//! have been let through by an *upper* constraint (`x < B`, `x <= B`), one
//! below by a *lower* constraint (`x > B`, `x >= B`); of several, the
//! tightest one (smallest upper `B`, largest lower `B`) is refined. The
//! learned value is the new value of the whole bound expression: `B := LV`,
//! keeping the operator, whatever its strictness, as the paper does when it
//! replaces `maxdis` 27 by the learned value. A handle inside a compound
//! bound moves by `LV - B`.
//!
//! | constraint | outlier `o` vs TD | paper LV | safe LV | version-space LV |
//! |---|---|---|---|---|
//! | `x < B`, `x <= B` | above | `o - eta` (`o - gap/2` if `gap < eta`) | `max TD` | `max(max TD, F - margin)` |
//! | `x > B`, `x >= B` | below | `o + eta` (`o + gap/2` if `gap < eta`) | `min TD` | `min(min TD, F + margin)` |
//!
//! `gap` is the distance from the outlier to its nearest TD value: a step
//! of eta past that value would exclude it, so the paper learner steps
//! halfway instead (rule "no step past the neighbour"; the engine may then
//! move the bound inside by the attribute's noise margin).
//!
//! `F` is the failure nearest to the successes on that side among this
//! failure and the earlier failures refined on the same bound. With zero
//! margin the version space takes the midpoint between the TD extreme and
//! `F`: for a non-strict comparison `B = F` would admit `F`, and for a
//! strict one it admits the whole untested gap, where the kitchen's repeat
//! pass failed on every seed (noise-free distance and angle, seeds 1-10;
//! with the midpoint all targets are met on seeds 1-40).
//!
//! # Acceptance (Algorithm 4)
//!
//! A learned value is rejected, and the KB reverts to the last confirmed
//! version, when
//! 1. (paper learner only, strict comparisons only) `LV in TD`: some TD
//!    value is within the attribute's resolution of LV, the paper's literal
//!    test (its comparisons are strict, and a strict bound at a success's
//!    value excludes it; a non-strict one admits it, and 3. covers it);
//! 2. the refined constraint still admits the outlier (it would not have
//!    prevented the failure); or
//! 3. the refined constraint excludes a TD success by more than the
//!    resolution (the new bound contradicts experience). Strictness is
//!    ignored here, as the validator's tolerance does: `x < B` admits a
//!    success at exactly `B`.
//!
//! Otherwise the bound is updated as *temporary*. It is *confirmed* by the
//! next success of the same action whose attribute value the refined
//! constraint admits (the paper's "the refinement process continues until a
//! successful execution is achieved, at which point the update is
//! confirmed"; its `LV == successValue` test is unusable with real-valued
//! sensing), and rejected, with a revert to the last confirmed KB, by a
//! success the refined constraint would have excluded.

pub mod boundary;
pub mod estimate;
pub mod explore;
mod linear;

pub use estimate::{Estimate, Evidence};
pub use linear::{fit_bracketed_line, fit_line, fit_local_line, LineFit, LOCAL_NEIGHBOURS};

use crate::attributes::BoundKind;
use crate::config::LearnerKind;
use pddl_parse::ast::CompOp;

/// What the learner needs about one bound.
#[derive(Debug, Clone, Copy)]
pub struct BoundProblem<'a> {
    /// The normalised constraint's kind (upper or lower).
    pub kind: BoundKind,
    /// The outlier's value.
    pub outlier: f64,
    /// The TD column of the attribute.
    pub td: &'a [f64],
    /// Earlier failures refined on this bound (values of the attribute).
    pub(crate) earlier_failures: &'a [f64],
    /// Learning rate eta.
    pub learning_rate: f64,
    /// Resolution.
    pub resolution: f64,
    /// Margin for sensor noise.
    pub margin: f64,
    /// Successes this much beyond a new bound (on top of the resolution)
    /// do not make [`accept`] reject it: the paper learner's noise margin
    /// (0 without noise).
    pub noise: f64,
    /// The estimate learner: the least standard deviation of a reading
    /// (the sensors' stated noise; 0 when exact).
    pub noise_floor: f64,
    /// The estimate learner: the standard deviation between a planned value
    /// and its reading (placement and sensing; 0 when exact).
    pub execution_sd: f64,
}

/// A learned bound value and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Learned {
    /// The learned value LV (the new bound).
    pub value: f64,
    /// The nearest TD neighbour of the outlier.
    pub nearest: f64,
    /// The estimate learner's fitted boundary, its noise and interval.
    pub estimate: Option<Estimate>,
}

/// How many planned-versus-read standard deviations the estimate learner
/// keeps between its fitted boundary and the bound it plans with. A plan at
/// the bound then fails about `Phi(-PLAN_SD)` of the time; tasks planned
/// there are few, so over the kitchen's repeat pass that is well under the
/// failure target, while the planning bound stays close enough to the
/// boundary to refuse few tasks the robot can do (measured in
/// `docs/benchmarks`; the README of this crate has the table).
pub const PLAN_SD: f64 = 0.6;

/// [`PLAN_SD`] for a learned limit of a pair (each piece of
/// [`boundary`]). A limit is crossed by both attributes' execution noise at
/// once, the master's scaled by the slope (2.6 deg/cm in the kitchen: a
/// 0.8 cm placement error is 2 deg of angle limit), so the same number of
/// deviations would cut a band many tasks wide along the whole limit. It
/// trades refused tasks against repeat failures (seeds 1-40 with the NAO's
/// noise, `docs/benchmarks/experiment-issue25-lines-2026-12-24.md`):
///
/// | `LINE_PLAN_SD` | collective F/100, over-caution | group F/100, over-caution |
/// |---|---|---|
/// | 0.45 | 2.88, 8.7% | 2.02, 10.4% |
/// | 0.25 | 3.75, 4.9% | 2.50, 6.1% |
/// | 0.15 | 4.25, 3.4% | 2.62, 5.0% |
/// | 0.10 | 4.42, 3.2% | 2.83, 4.8% |
///
/// Even knowing the truth, a rule that admits a task when it succeeds
/// more often than some rate cannot meet both of the bars in the
/// collective scenario (at 4.3% over-caution it fails 3.4 times in 100),
/// so the choice favours the refused tasks, which no later experience can
/// give back.
pub const LINE_PLAN_SD: f64 = 0.1;

/// The estimate learner's planning bound for a fitted boundary: inside it
/// by [`PLAN_SD`] execution standard deviations.
pub fn planning_bound(kind: BoundKind, estimate: &Estimate, execution_sd: f64) -> f64 {
    let inside = PLAN_SD * execution_sd;
    match kind {
        BoundKind::Upper { .. } => estimate.value - inside,
        BoundKind::Lower { .. } => estimate.value + inside,
        BoundKind::Equal => estimate.value,
    }
}

/// Why a learned value was rejected (Algorithm 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rejection {
    /// LV is a value the TD has (paper learner).
    InTrainingData,
    /// The refined constraint still admits the outlier.
    AdmitsOutlier,
    /// The refined constraint excludes a success.
    ExcludesSuccess,
}

impl Rejection {
    /// A short reason for reports.
    pub fn as_str(self) -> &'static str {
        match self {
            Rejection::InTrainingData => "learned value already in the training data",
            Rejection::AdmitsOutlier => "the refined bound would still admit the outlier",
            Rejection::ExcludesSuccess => "the refined bound would exclude a successful execution",
        }
    }
}

/// Whether the planner admits `value` under a bound, decided by the
/// planner's own numeric semantics ([`planner::numeric`]: exact up to float
/// rounding, strict comparisons strict). ADKRA's tests of "the bound
/// excludes this value" must agree with the planner, or a plan the planner
/// makes is judged already excluded and never refined.
pub(crate) fn planner_admits(kind: BoundKind, value: f64, bound: f64) -> bool {
    let op = match kind {
        BoundKind::Upper { strict: true } => CompOp::Lt,
        BoundKind::Upper { strict: false } => CompOp::Le,
        BoundKind::Lower { strict: true } => CompOp::Gt,
        BoundKind::Lower { strict: false } => CompOp::Ge,
        BoundKind::Equal => CompOp::Eq,
    };
    planner::numeric::compare(op, value, bound, planner::Tolerance::Exact)
}

/// Nearest TD value to `value` (`None` for an empty TD).
pub(crate) fn nearest_neighbour(td: &[f64], value: f64) -> Option<f64> {
    td.iter()
        .copied()
        .min_by(|a, b| (a - value).abs().total_cmp(&(b - value).abs()))
}

/// Algorithm 3 and the alternatives: the learned bound value, or `None`
/// when the TD is empty or the outlier equals its nearest neighbour.
pub fn learn(learner: LearnerKind, problem: &BoundProblem<'_>) -> Option<Learned> {
    let nearest = nearest_neighbour(problem.td, problem.outlier)?;
    let upper = matches!(problem.kind, BoundKind::Upper { .. });
    let td_extreme = if upper {
        problem.td.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    } else {
        problem.td.iter().copied().fold(f64::INFINITY, f64::min)
    };
    let value = match learner {
        LearnerKind::Paper => {
            // Rule "no step past the neighbour": a step of eta from an
            // outlier closer than eta to its nearest success would land on
            // the far side of that success and exclude it; the step is then
            // half the gap. Outliers farther than eta step by eta exactly,
            // as in Algorithm 3 (the paper's examples: 24 -> 23, 13 -> 14).
            let gap = (problem.outlier - nearest).abs();
            let step = if gap < problem.learning_rate {
                gap / 2.0
            } else {
                problem.learning_rate
            };
            if problem.outlier > nearest {
                problem.outlier - step
            } else if problem.outlier < nearest {
                problem.outlier + step
            } else {
                return None;
            }
        }
        LearnerKind::Safe => td_extreme,
        LearnerKind::VersionSpace => {
            // The failure nearest to the successes on the constrained side.
            let beyond = |it: &f64| {
                if upper {
                    *it > td_extreme
                } else {
                    *it < td_extreme
                }
            };
            let failures = problem
                .earlier_failures
                .iter()
                .chain(std::iter::once(&problem.outlier))
                .copied()
                .filter(beyond);
            let nearest_failure = if upper {
                failures.fold(f64::INFINITY, f64::min)
            } else {
                failures.fold(f64::NEG_INFINITY, f64::max)
            };
            if !nearest_failure.is_finite() {
                // The outlier is not beyond the successes: nothing to jump to.
                return Some(Learned {
                    value: td_extreme,
                    nearest,
                    estimate: None,
                });
            }
            // Without a margin, the middle of the gap between the last
            // success and the nearest failure: the bound at the failure
            // itself (what a strict comparison would allow) admits the
            // whole untested gap, where a repeated task can fail again.
            if problem.margin == 0.0 {
                (td_extreme + nearest_failure) / 2.0
            } else if upper {
                td_extreme.max(nearest_failure - problem.margin)
            } else {
                td_extreme.min(nearest_failure + problem.margin)
            }
        }
        LearnerKind::Estimate => {
            let mut failures = problem.earlier_failures.to_vec();
            if !failures.contains(&problem.outlier) {
                failures.push(problem.outlier);
            }
            let estimate = estimate::estimate(&Evidence {
                kind: problem.kind,
                successes: problem.td,
                failures: &failures,
                noise_floor: problem.noise_floor,
            })?;
            return Some(Learned {
                value: planning_bound(problem.kind, &estimate, problem.execution_sd),
                nearest,
                estimate: Some(estimate),
            });
        }
    };
    Some(Learned {
        value,
        nearest,
        estimate: None,
    })
}

/// Algorithm 4's test: `Ok(())` when `new_bound` may replace the bound.
pub fn accept(
    learner: LearnerKind,
    problem: &BoundProblem<'_>,
    new_bound: f64,
) -> Result<(), Rejection> {
    // The paper's "LV in TD" test guards its strict comparisons, where a
    // bound equal to a success's value excludes that success; a non-strict
    // bound there admits it (the delivery benchmark's `load <= limit`:
    // outlier 4, success 3, LV 3 is the true limit), and the test below
    // still rejects a bound that excludes a success.
    let strict = matches!(
        problem.kind,
        BoundKind::Upper { strict: true } | BoundKind::Lower { strict: true }
    );
    if learner == LearnerKind::Paper
        && strict
        && problem
            .td
            .iter()
            .any(|it| (it - new_bound).abs() <= problem.resolution)
    {
        return Err(Rejection::InTrainingData);
    }
    // The estimate learner weighs a failure against every other reading:
    // one read inside its fitted boundary by no more than the readings'
    // noise (`noise`) is a noisy reading, not a reason to reject the fit.
    let admits_outlier = match (learner, problem.kind) {
        (LearnerKind::Estimate, BoundKind::Upper { .. }) => {
            problem.outlier < new_bound - problem.noise
        }
        (LearnerKind::Estimate, BoundKind::Lower { .. }) => {
            problem.outlier > new_bound + problem.noise
        }
        _ => problem.kind.admits(problem.outlier, new_bound),
    };
    if admits_outlier {
        return Err(Rejection::AdmitsOutlier);
    }
    let tolerance = problem.resolution + problem.noise;
    let excludes = |success: f64| match problem.kind {
        BoundKind::Upper { .. } => success > new_bound + tolerance,
        BoundKind::Lower { .. } => success < new_bound - tolerance,
        BoundKind::Equal => false,
    };
    if problem.td.iter().any(|it| excludes(*it)) {
        return Err(Rejection::ExcludesSuccess);
    }
    Ok(())
}

#[cfg(test)]
mod tests;
