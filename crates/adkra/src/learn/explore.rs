//! Bounded exploration: trying a task the safe knowledge refuses, beyond a
//! fitted bound's planning value, when the bound's interval is wide and the
//! risk budget allows.
//!
//! A refused task produces no execution, so a bound placed too far inside
//! stays there: over-caution is permanent unless something is tried. A
//! probe plans with an *optimistic* bound and charges its predicted failure
//! probability to a budget of at most `F` expected failures per 100 tasks;
//! its outcome is evidence like any other (a success moves the fit out, a
//! failure confirms it), and the planner never knows.

use crate::attributes::BoundKind;

use super::estimate::{normal_cdf, Estimate};

/// The z of a 95% interval: its half-width over this is the boundary's
/// standard error.
const Z_95: f64 = 1.959_963_984_540_054;

/// At most `per_100` expected exploration failures per 100 tasks: after
/// `n` tasks, the failure probabilities charged so far sum to at most
/// `per_100 * n / 100`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExploreBudget {
    per_100: f64,
    tasks: u64,
    spent: f64,
}

impl ExploreBudget {
    /// A budget of `per_100` expected failures per 100 tasks (0: never).
    pub fn new(per_100: f64) -> ExploreBudget {
        ExploreBudget {
            per_100: per_100.max(0.0),
            tasks: 0,
            spent: 0.0,
        }
    }

    /// One more task seen (a probe or not).
    pub fn count_task(&mut self) {
        self.tasks += 1;
    }

    /// What may still be charged now.
    pub fn allowance(&self) -> f64 {
        (self.per_100 * self.tasks as f64 / 100.0 - self.spent).max(0.0)
    }

    /// Charges a probe of failure probability `risk` if the budget allows
    /// it; whether it did.
    pub fn try_spend(&mut self, risk: f64) -> bool {
        if !(risk.is_finite() && risk >= 0.0) || risk > self.allowance() {
            return false;
        }
        self.spent += risk;
        true
    }

    /// The expected failures charged so far.
    pub fn spent(&self) -> f64 {
        self.spent
    }
}

/// The failure probability the knowledge preferred for planning leaves
/// a plan ([`crate::Adkra::preferred_knowledge`]): about two spreads inside
/// each fitted boundary. Among the plans the safe knowledge admits, the
/// loop runs one with that much room when there is one (in the distance
/// fault, the waypoint well inside the reach rather than the one at its
/// edge), which costs no refused task.
pub const PREFERRED_RISK: f64 = 0.08;

/// A fitted bound as exploration sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FittedBound {
    /// Upper or lower.
    pub kind: BoundKind,
    /// The fit.
    pub estimate: Estimate,
    /// The planned-versus-read standard deviation.
    pub execution_sd: f64,
}

impl FittedBound {
    /// The spread of a planned value's outcome about the boundary: the
    /// execution noise and the boundary's own uncertainty together.
    fn spread(&self) -> f64 {
        let standard_error = self.estimate.half_width() / Z_95;
        (self.execution_sd.powi(2) + standard_error.powi(2)).sqrt()
    }

    /// The probability that a task planned at `planned` fails on this
    /// bound.
    pub fn failure_probability(&self, planned: f64) -> f64 {
        self.probability_beyond(planned, self.spread())
    }

    /// The probability that `value`, blurred by `spread`, is beyond the
    /// boundary (a step without spread).
    fn probability_beyond(&self, value: f64, spread: f64) -> f64 {
        let beyond = match self.kind {
            BoundKind::Upper { .. } => value - self.estimate.value,
            BoundKind::Lower { .. } => self.estimate.value - value,
            BoundKind::Equal => return 0.0,
        };
        if spread <= 0.0 {
            return if beyond >= 0.0 { 1.0 } else { 0.0 };
        }
        normal_cdf(beyond / spread)
    }

    /// The probability that an execution *read* at `reading` failed on
    /// this bound. Readings scatter about the boundary by the fit's own
    /// spread (`estimate.sd`), which holds everything that blurs the
    /// threshold along this attribute: in the noisy angle fault the angle's
    /// limit moves with where `goto` really ended (2 to 3 deg per cm, 0.8 cm
    /// sd), while the angle itself is read to 0.1 deg. The planned-versus-read
    /// noise of [`FittedBound::failure_probability`] is the spread a *plan*
    /// meets; for a reading the wider of the two is the one to judge by.
    pub fn reading_failure_probability(&self, reading: f64) -> f64 {
        let standard_error = self.estimate.half_width() / Z_95;
        let reading_spread = (self.estimate.sd.powi(2) + standard_error.powi(2)).sqrt();
        self.probability_beyond(reading, reading_spread.max(self.spread()))
    }

    /// The farthest value a probe may plan at with failure probability at
    /// most `risk` (`risk` < 0.5: inside the boundary); `None` without
    /// spread (exact readings leave nothing to explore) or for no risk.
    pub fn optimistic_bound(&self, risk: f64) -> Option<f64> {
        let spread = self.spread();
        if spread <= 0.0 || !(risk > 0.0 && risk < 1.0) {
            return None;
        }
        let offset = spread * inverse_normal_cdf(risk);
        Some(match self.kind {
            BoundKind::Upper { .. } => self.estimate.value + offset,
            BoundKind::Lower { .. } => self.estimate.value - offset,
            BoundKind::Equal => return None,
        })
    }

    /// How much a probe at `planned` would tell about the boundary: the
    /// Fisher information of one outcome of a probit there, relative to
    /// its peak at the boundary (1). A probe far inside tells little (it
    /// succeeds anyway); active learning picks the task where this is
    /// largest among those the budget allows.
    pub fn information(&self, planned: f64) -> f64 {
        let spread = self.spread();
        if spread <= 0.0 {
            return 0.0;
        }
        let z = (planned - self.estimate.value) / spread;
        let density = (-0.5 * z * z).exp();
        let p = normal_cdf(z).clamp(1e-12, 1.0 - 1e-12);
        // phi(z)^2 / (p (1 - p)), over its value at z = 0 (1 / (2 pi) / 0.25).
        (density * density / (2.0 * std::f64::consts::PI) / (p * (1.0 - p)))
            / (1.0 / (2.0 * std::f64::consts::PI) / 0.25)
    }
}

/// The standard normal quantile (Acklam's rational approximation, relative
/// error below 1.2e-9).
pub(crate) fn inverse_normal_cdf(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    let p = p.clamp(1e-300, 1.0 - 1e-16);
    let low = 0.02425;
    if p < low {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if p <= 1.0 - low {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        let q = (-2.0 * (1.0 - p).ln()).sqrt();
        -(((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn fitted() -> FittedBound {
        FittedBound {
            kind: BoundKind::Upper { strict: true },
            estimate: Estimate {
                value: 23.0,
                sd: 0.5,
                interval: (22.0, 24.0),
                support: 50.0,
                other_causes: 0.01,
            },
            execution_sd: 0.8,
        }
    }

    #[test]
    fn the_quantile_inverts_the_cdf() {
        for p in [0.001, 0.02, 0.1, 0.5, 0.9, 0.999] {
            let z = inverse_normal_cdf(p);
            assert!((normal_cdf(z) - p).abs() < 1e-6, "{p}");
        }
    }

    #[test]
    fn a_probe_at_the_optimistic_bound_fails_at_the_stated_risk() {
        let bound = fitted();
        let optimistic = bound.optimistic_bound(0.1).unwrap();
        assert!(optimistic < 23.0);
        assert!((bound.failure_probability(optimistic) - 0.1).abs() < 1e-6);
        assert!(bound.failure_probability(20.0) < 0.01);
        assert!(bound.information(23.0) > bound.information(21.0));
        assert!((bound.information(23.0) - 1.0).abs() < 1e-6);
        let lower = FittedBound {
            kind: BoundKind::Lower { strict: true },
            ..bound
        };
        assert!(lower.optimistic_bound(0.1).unwrap() > 23.0);
    }

    /// A soft threshold (readings scattered 1.5 deg about a boundary at
    /// -16 deg, as a limit that moves with `goto`'s placement makes it),
    /// read to 0.1 deg: a failure read at -15.1 deg is a 1-in-100 failure
    /// against the planned-versus-read noise, and went unblamed (a false
    /// negative), but one in four against the readings' own spread.
    #[test]
    fn a_failure_read_inside_a_soft_boundary_is_judged_by_the_readings_spread() {
        let bound = FittedBound {
            kind: BoundKind::Lower { strict: true },
            estimate: Estimate {
                value: -16.04,
                sd: 1.5,
                interval: (-16.8, -15.3),
                support: 40.0,
                other_causes: 0.01,
            },
            execution_sd: 0.1,
        };
        assert!(bound.failure_probability(-15.08) < 0.05);
        let reading = bound.reading_failure_probability(-15.08);
        assert!((0.2..0.4).contains(&reading), "{reading}");
        // Far inside, a failure is still no evidence against it.
        assert!(bound.reading_failure_probability(-8.0) < 0.001);
        // With a sharp threshold the planned spread decides, as before.
        let sharp = FittedBound {
            estimate: Estimate {
                sd: 0.05,
                ..bound.estimate
            },
            ..bound
        };
        assert!(
            (sharp.reading_failure_probability(-15.08) - sharp.failure_probability(-15.08)).abs()
                < 1e-12
        );
    }

    #[test]
    fn exact_readings_leave_nothing_to_explore() {
        let exact = FittedBound {
            estimate: Estimate {
                value: 23.0,
                sd: 0.0,
                interval: (23.0, 23.0),
                support: 50.0,
                other_causes: 0.01,
            },
            execution_sd: 0.0,
            ..fitted()
        };
        assert_eq!(exact.optimistic_bound(0.1), None);
        assert_eq!(ExploreBudget::new(0.0).allowance(), 0.0);
    }

    proptest! {
        /// Whatever the probes asked for, the expected failures charged
        /// never exceed the budget's share of the tasks seen.
        #[test]
        fn exploration_never_exceeds_its_budget(
            per_100 in 0.0f64..10.0,
            asks in proptest::collection::vec((any::<bool>(), 0.0f64..1.0), 1..300),
        ) {
            let mut budget = ExploreBudget::new(per_100);
            for (ask, risk) in asks {
                budget.count_task();
                if ask {
                    budget.try_spend(risk);
                }
                prop_assert!(
                    budget.spent() <= per_100 * budget.tasks as f64 / 100.0 + 1e-12
                );
            }
        }
    }
}
