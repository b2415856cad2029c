//! A bound placed from all the evidence on both sides: the boundary of a
//! noisy threshold classifier fitted by maximum likelihood, with a
//! profile-likelihood confidence interval.
//!
//! For an upper bound `x < B` a reading `y` of a success lies below `B`
//! up to the reading's noise, and a failure's above it, so
//!
//! ```text
//! P(success | y) = lapse + (1 - 2 lapse) * Phi((B - y) / sd)
//! ```
//!
//! (mirrored for a lower bound). `sd` is the readings' scatter about the
//! value that decided the outcome; it is estimated from the data (where
//! successes and failures overlap, how far), never below the floor the
//! engineer states for the sensors: separable readings alone would drive it
//! to zero and the interval with it. The small `lapse` lets a failure with
//! another cause (an angle failure read at an ordinary distance) cost a
//! constant instead of dragging the boundary to it.
//!
//! With a floor of 0 and separable data the likelihood is flat on the gap
//! between the last success and the first failure: the estimate is its
//! midpoint (the maximum-margin boundary, what the version-space learner
//! takes) and the interval is the gap itself, which holds the truth.

use crate::attributes::BoundKind;

/// The probability that an outcome contradicts its reading whatever the
/// boundary: failures with other causes, wild readings.
const LAPSE: f64 = 0.01;

/// The rates of failures with another cause the fit profiles over: where
/// the bound admits, an action still fails this often for reasons no
/// reading of this attribute shows (in the group fault the angle fails
/// grips at every distance), which a fixed lapse would blame on the
/// distance by widening its spread.
const OTHER_CAUSES: [f64; 5] = [LAPSE, 0.04, 0.1, 0.2, 0.35];

/// The likelihood-ratio statistic of a 95% interval (chi-square, 1 dof).
const CHI2_95: f64 = 3.841_458_820_694_124;

/// The readings on both sides of one bound.
#[derive(Debug, Clone, Copy)]
pub struct Evidence<'a> {
    /// Upper (`x < B`) or lower (`x > B`); an equality has no side.
    pub kind: BoundKind,
    /// Readings of successes.
    pub successes: &'a [f64],
    /// Readings of failures blamed on this bound.
    pub failures: &'a [f64],
    /// The least standard deviation of a reading (the sensors' stated
    /// noise; 0 when readings are exact).
    pub noise_floor: f64,
}

/// A fitted boundary.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Estimate {
    /// The maximum-likelihood boundary (the middle of the flat maximum).
    pub value: f64,
    /// The estimated standard deviation of the readings about it.
    pub sd: f64,
    /// The 95% profile-likelihood interval of the boundary.
    pub interval: (f64, f64),
    /// How much better the boundary explains the outcomes than one success
    /// rate everywhere: the likelihood-ratio statistic `2 (l_fit - l_null)`
    /// (chi-square with 2 degrees of freedom when the attribute has nothing
    /// to do with the outcomes).
    pub support: f64,
    /// The fitted rate of failures with another cause where the bound
    /// admits (one of the rates the fit profiles over): what a failure
    /// read inside the boundary is weighed against before it is blamed
    /// on the bound.
    #[serde(skip)]
    pub other_causes: f64,
}

/// The support a fit needs before a bound the detector never blamed is
/// moved for it: the 99.9% point of chi-square with 2 degrees of freedom,
/// since every bound of an action is tried after every execution and
/// chance alone must not move one.
pub const SIGNIFICANT_SUPPORT: f64 = 13.815_510_557_964_274;

impl Estimate {
    /// The probability of failure on this bound (the boundary's own share of
    /// the fitted failure model) above which a failure with that probability
    /// is more likely the bound's doing than another cause's: the fit's
    /// failures are `other + (1 - LAPSE - other) p`, so the bound is the
    /// likelier cause where `(1 - LAPSE - other) p >= other`.
    pub fn blame_threshold(&self) -> f64 {
        self.other_causes / (1.0 - LAPSE - self.other_causes)
    }

    /// Whether the fitted spread is what the sensors make of a sharp
    /// threshold: readings scatter about the value that decided the
    /// outcome by the sensing noise (`noise_floor`, a standard deviation),
    /// while execution error (`execution_sd`) moves the value itself,
    /// which the reading sees. A wider, softer boundary is failures
    /// growing more frequent along an attribute that only correlates with
    /// their cause (a missing relationship makes them so): no bound. A
    /// threshold that itself moves with another attribute (the angle's
    /// limit with the distance the robot really stands at) is wider than
    /// the sensors but still narrow against the successes' `span`: a
    /// tenth of it passes.
    pub fn is_sharp(
        &self,
        noise_floor: f64,
        execution_sd: f64,
        resolution: f64,
        span: f64,
    ) -> bool {
        self.sd <= (1.5 * noise_floor + 0.25 * execution_sd).max(0.1 * span) + resolution
    }

    /// Half the interval's width.
    pub fn half_width(&self) -> f64 {
        (self.interval.1 - self.interval.0) / 2.0
    }
}

/// The standard normal CDF (Abramowitz and Stegun 26.2.17, error below
/// 7.5e-8, ample against the lapse).
pub(crate) fn normal_cdf(z: f64) -> f64 {
    if z.is_nan() {
        return 0.5;
    }
    let t = 1.0 / (1.0 + 0.231_641_9 * z.abs());
    let poly = t
        * (0.319_381_530
            + t * (-0.356_563_782
                + t * (1.781_477_937 + t * (-1.821_255_978 + t * 1.330_274_429))));
    let tail = (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt() * poly;
    if z >= 0.0 {
        1.0 - tail
    } else {
        tail
    }
}

/// Log-likelihood of boundary `bound` and spread `sd` over readings in
/// "upper" orientation (success below the boundary), for each rate of
/// [`OTHER_CAUSES`]. `sd == 0` is a step. The fit's reference: each
/// reading's term computed and summed in turn ([`Readings::log_likelihoods`]
/// gives the same sums to the bit, faster).
#[cfg(test)]
fn log_likelihoods(
    successes: &[f64],
    failures: &[f64],
    bound: f64,
    sd: f64,
) -> [f64; OTHER_CAUSES.len()] {
    let phi = |y: f64| {
        if sd > 0.0 {
            normal_cdf((bound - y) / sd)
        } else if y < bound {
            1.0
        } else if y > bound {
            0.0
        } else {
            0.5
        }
    };
    let phis: Vec<f64> = successes
        .iter()
        .chain(failures)
        .map(|it| phi(*it))
        .collect();
    let (success_phis, failure_phis) = phis.split_at(successes.len());
    OTHER_CAUSES.map(|other| {
        let p_success = |phi: f64| LAPSE + (1.0 - LAPSE - other) * phi;
        let mut res = 0.0;
        for phi in success_phis {
            res += p_success(*phi).ln();
        }
        for phi in failure_phis {
            res += (1.0 - p_success(*phi)).ln();
        }
        res
    })
}

/// Beyond this many spreads from the boundary a reading's terms are those
/// of a step: the normal CDF's tail there is below 1e-22, which rounds
/// away both in `1 - tail` and in `LAPSE + c * tail` (half an ulp of
/// `LAPSE` is 8.7e-19), so the terms are the same to the bit.
const STEP_BEYOND: f64 = 10.0;

/// The log-likelihood terms of one reading for each rate of
/// [`OTHER_CAUSES`]: as a success and as a failure.
type Terms = [f64; OTHER_CAUSES.len()];

/// The readings of one fit by distinct value, for the log-likelihood of
/// many (bound, spread) pairs: each distinct value's terms (a normal CDF
/// and a logarithm per rate) are computed once per pair and then summed
/// in the readings' own order, successes first, exactly as a term per
/// reading would be (the same sums to the bit: the terms are the same
/// numbers and the additions the same, in the same order). A store's
/// readings repeat (a sensor's resolution, an attribute that is a
/// constant of the problem), and a fit scores thousands of pairs over
/// hundreds of readings: this, and the step's terms beyond
/// [`STEP_BEYOND`] spreads, took the cost from the transcendental
/// functions to the additions.
struct Readings {
    /// The distinct values (by bits), in order of first appearance.
    values: Vec<f64>,
    /// Whether each distinct value is read by a success, by a failure.
    in_successes: Vec<bool>,
    in_failures: Vec<bool>,
    /// Each success's and failure's distinct value, in input order.
    successes: Vec<u32>,
    failures: Vec<u32>,
    /// The terms of phi = 1 and phi = 0 (success, failure).
    one: (Terms, Terms),
    zero: (Terms, Terms),
    /// Per distinct value, its terms for the pair last scored (reused).
    success_terms: Vec<Terms>,
    failure_terms: Vec<Terms>,
}

impl Readings {
    fn new(successes: &[f64], failures: &[f64]) -> Readings {
        let mut index = std::collections::HashMap::with_hasher(BitsHasher);
        let mut values = Vec::new();
        let mut of = |value: f64| -> u32 {
            *index.entry(value.to_bits()).or_insert_with(|| {
                values.push(value);
                (values.len() - 1) as u32
            })
        };
        let success_idx: Vec<u32> = successes.iter().map(|it| of(*it)).collect();
        let failure_idx: Vec<u32> = failures.iter().map(|it| of(*it)).collect();
        let mut in_successes = vec![false; values.len()];
        let mut in_failures = vec![false; values.len()];
        for idx in &success_idx {
            in_successes[*idx as usize] = true;
        }
        for idx in &failure_idx {
            in_failures[*idx as usize] = true;
        }
        let n = values.len();
        Readings {
            values,
            in_successes,
            in_failures,
            successes: success_idx,
            failures: failure_idx,
            one: (success_terms(1.0), failure_terms(1.0)),
            zero: (success_terms(0.0), failure_terms(0.0)),
            success_terms: vec![[0.0; OTHER_CAUSES.len()]; n],
            failure_terms: vec![[0.0; OTHER_CAUSES.len()]; n],
        }
    }

    /// What the reference `log_likelihoods` gives for these readings.
    fn log_likelihoods(&mut self, bound: f64, sd: f64) -> Terms {
        for (idx, y) in self.values.iter().enumerate() {
            // The reference's phi, but for the tails that round to a step.
            let phi = if sd > 0.0 {
                let z = (bound - y) / sd;
                if z > STEP_BEYOND {
                    1.0
                } else if z < -STEP_BEYOND {
                    0.0
                } else {
                    normal_cdf(z)
                }
            } else if *y < bound {
                1.0
            } else if *y > bound {
                0.0
            } else {
                0.5
            };
            let constant = if phi == 1.0 {
                Some(self.one)
            } else if phi == 0.0 {
                Some(self.zero)
            } else {
                None
            };
            if self.in_successes[idx] {
                self.success_terms[idx] = constant.map_or_else(|| success_terms(phi), |it| it.0);
            }
            if self.in_failures[idx] {
                self.failure_terms[idx] = constant.map_or_else(|| failure_terms(phi), |it| it.1);
            }
        }
        let mut res = [0.0; OTHER_CAUSES.len()];
        for idx in &self.successes {
            let terms = &self.success_terms[*idx as usize];
            for (sum, term) in res.iter_mut().zip(terms) {
                *sum += *term;
            }
        }
        for idx in &self.failures {
            let terms = &self.failure_terms[*idx as usize];
            for (sum, term) in res.iter_mut().zip(terms) {
                *sum += *term;
            }
        }
        res
    }
}

/// The probability of a success where the boundary's CDF is `phi`, with
/// the other causes' rate `other`.
fn p_success(phi: f64, other: f64) -> f64 {
    LAPSE + (1.0 - LAPSE - other) * phi
}

fn success_terms(phi: f64) -> Terms {
    OTHER_CAUSES.map(|other| p_success(phi, other).ln())
}

fn failure_terms(phi: f64) -> Terms {
    OTHER_CAUSES.map(|other| (1.0 - p_success(phi, other)).ln())
}

/// Fits the boundary; `None` without readings on both sides.
pub fn estimate(evidence: &Evidence<'_>) -> Option<Estimate> {
    let sign = match evidence.kind {
        BoundKind::Upper { .. } => 1.0,
        BoundKind::Lower { .. } => -1.0,
        BoundKind::Equal => return None,
    };
    if evidence.successes.is_empty() || evidence.failures.is_empty() {
        return None;
    }
    // In "upper" orientation a lower bound's readings are negated.
    let successes: Vec<f64> = evidence.successes.iter().map(|it| sign * it).collect();
    let failures: Vec<f64> = evidence.failures.iter().map(|it| sign * it).collect();
    let (successes, failures) = nearest_to_the_edge(successes, failures);
    // The fit reads nothing but these readings, the floor and the side,
    // and a store's next execution mostly leaves the readings nearest the
    // edge as they were (a success far inside, a failure like the last):
    // a fit already made for the very same readings is that fit.
    let key = FitKey {
        sign_and_floor: [sign.to_bits(), evidence.noise_floor.to_bits()],
        successes: successes.iter().map(|it| it.to_bits()).collect(),
        failures: failures.iter().map(|it| it.to_bits()).collect(),
    };
    if let Some(fit) = FITS.with(|fits| fits.borrow().get(&key).copied()) {
        return fit;
    }
    let res = fit(&successes, &failures, evidence.noise_floor, sign);
    FITS.with(|fits| {
        let mut fits = fits.borrow_mut();
        if fits.len() >= MAX_FITS_KEPT {
            fits.clear();
        }
        fits.insert(key, res);
    });
    res
}

/// The readings one fit was made for, to the bit.
#[derive(PartialEq, Eq, Hash)]
struct FitKey {
    sign_and_floor: [u64; 2],
    successes: Vec<u64>,
    failures: Vec<u64>,
}

/// How many fits are kept for [`estimate`]; then they are forgotten.
const MAX_FITS_KEPT: usize = 256;

thread_local! {
    /// The latest fits, by the readings they weighed: a fit is a pure
    /// function of them, so this only saves time.
    static FITS: std::cell::RefCell<std::collections::HashMap<FitKey, Option<Estimate>>> =
        std::cell::RefCell::new(std::collections::HashMap::new());
}

/// The fit over readings in "upper" orientation, as [`estimate`] makes it.
fn fit(successes: &[f64], failures: &[f64], noise_floor: f64, sign: f64) -> Option<Estimate> {
    let all = successes.iter().chain(failures).copied();
    let min = all.clone().fold(f64::INFINITY, f64::min);
    let max = all.fold(f64::NEG_INFINITY, f64::max);
    if !(min.is_finite() && max.is_finite()) {
        return None;
    }
    let span = (max - min).max(1e-9);
    let floor = noise_floor.max(0.0);
    let sds = sd_grid(floor, span);
    let readings = std::cell::RefCell::new(Readings::new(successes, failures));
    fit_with(successes, failures, floor, sign, &sds, |bound, sd| {
        readings.borrow_mut().log_likelihoods(bound, sd)
    })
}

/// [`fit`] with the log-likelihood `log_likelihoods(bound, sd)` of the
/// readings (one per rate of [`OTHER_CAUSES`]), over the spreads `sds`.
fn fit_with(
    successes: &[f64],
    failures: &[f64],
    floor: f64,
    sign: f64,
    sds: &[f64],
    log_likelihoods: impl Fn(f64, f64) -> Terms,
) -> Option<Estimate> {
    let all = successes.iter().chain(failures).copied();
    let min = all.clone().fold(f64::INFINITY, f64::min);
    let max = all.fold(f64::NEG_INFINITY, f64::max);
    let span = (max - min).max(1e-9);
    // The best log-likelihood at `bound` over the spreads and the other
    // causes' rates, with the spread and the rate that give it.
    let profile_with_rate = |bound: f64| -> (f64, f64, f64) {
        let mut best = (f64::NEG_INFINITY, floor, LAPSE);
        for sd in sds {
            for (ll, other) in log_likelihoods(bound, *sd).into_iter().zip(OTHER_CAUSES) {
                if ll > best.0 {
                    best = (ll, *sd, other);
                }
            }
        }
        best
    };
    let profile = |bound: f64| -> (f64, f64) {
        let (ll, sd, _) = profile_with_rate(bound);
        (ll, sd)
    };
    // The boundary can lie a few spreads beyond the readings at most.
    let pad = 4.0 * sds.last().copied().unwrap_or(0.0).min(span) + span * 0.05;
    let (lo, hi) = (min - pad, max + pad);
    const GRID: usize = 200;
    let score = |bounds: &[f64]| -> Vec<(f64, f64, f64)> {
        bounds
            .iter()
            .map(|bound| {
                let (ll, sd) = profile(*bound);
                (*bound, ll, sd)
            })
            .collect()
    };
    let mut scored = score(&grid(lo, hi, GRID));
    // Between readings the step likelihood (exact readings: no floor) is
    // flat; the readings and the midpoints between neighbours are where it
    // changes, so those near the grid's peak are scored too (all of them
    // cost minutes over a store of a few thousand executions). With a
    // floor it is smooth, and the grid with a golden-section refinement
    // finds its peak at a fraction of the cost (a long run has a thousand
    // readings).
    if floor == 0.0 {
        let grid_best = scored
            .iter()
            .map(|it| it.1)
            .fold(f64::NEG_INFINITY, f64::max);
        let grid_tolerance = 1e-7 * grid_best.abs().max(1.0);
        let step = (hi - lo) / GRID as f64;
        let top = scored
            .iter()
            .filter(|it| it.1 >= grid_best - grid_tolerance);
        let window_lo = top.clone().map(|it| it.0).fold(f64::INFINITY, f64::min) - 2.0 * step;
        let window_hi = top.map(|it| it.0).fold(f64::NEG_INFINITY, f64::max) + 2.0 * step;
        let mut sorted: Vec<f64> = successes.iter().chain(failures).copied().collect();
        sorted.sort_by(f64::total_cmp);
        let mut extra: Vec<f64> = sorted
            .windows(2)
            .map(|pair| (pair[0] + pair[1]) / 2.0)
            .chain(sorted.iter().copied())
            .filter(|it| (window_lo..=window_hi).contains(it))
            .collect();
        extra.sort_by(f64::total_cmp);
        extra.dedup();
        scored.extend(score(&extra));
        scored.sort_by(|a, b| a.0.total_cmp(&b.0));
        scored.dedup_by(|a, b| a.0 == b.0);
    }
    let best_ll = scored
        .iter()
        .map(|it| it.1)
        .fold(f64::NEG_INFINITY, f64::max);
    // The flat top (within rounding): its middle is the max-margin choice.
    let tolerance = 1e-7 * best_ll.abs().max(1.0);
    let top: Vec<&(f64, f64, f64)> = scored
        .iter()
        .filter(|it| it.1 >= best_ll - tolerance)
        .collect();
    let top_lo = top.first()?.0;
    let top_hi = top.last()?.0;
    // A flat top ends where the likelihood drops, at the readings that
    // bound it (candidates include every reading): the middle of those,
    // not of the grid points inside, is the max-margin boundary.
    let below = scored
        .iter()
        .rev()
        .find(|it| it.0 < top_lo)
        .map_or(top_lo, |it| it.0);
    let above = scored
        .iter()
        .find(|it| it.0 > top_hi)
        .map_or(top_hi, |it| it.0);
    let mut value = (below + above) / 2.0;
    // Refine around a single peak (a smooth likelihood) by golden section.
    if top.len() == 1 {
        let idx = scored.iter().position(|it| it.0 == top_lo)?;
        let left = scored[idx.saturating_sub(1)].0;
        let right = scored[(idx + 1).min(scored.len() - 1)].0;
        value = golden_max(left, right, |it| profile(it).0);
    }
    let (best_ll, sd, other_causes) = {
        let (ll, sd, other) = profile_with_rate(value);
        (ll.max(best_ll), sd, other)
    };
    let inside = |bound: f64| 2.0 * (best_ll - profile(bound).0) <= CHI2_95;
    let left_out = scored
        .iter()
        .rev()
        .find(|it| it.0 < value && !inside(it.0))
        .map_or(lo, |it| it.0);
    let right_out = scored
        .iter()
        .find(|it| it.0 > value && !inside(it.0))
        .map_or(hi, |it| it.0);
    let interval_lo = bisect_edge(left_out, value, &inside);
    let interval_hi = bisect_edge(right_out, value, &inside);
    let (value, interval) = if sign > 0.0 {
        (value, (interval_lo, interval_hi))
    } else {
        (-value, (-interval_hi, -interval_lo))
    };
    let (n_successes, n_failures) = (successes.len() as f64, failures.len() as f64);
    let rate = n_successes / (n_successes + n_failures);
    let null = n_successes * rate.ln() + n_failures * (1.0 - rate).ln();
    Some(Estimate {
        value,
        sd,
        interval,
        support: 2.0 * (best_ll - null),
        other_causes,
    })
}

/// The most readings a fit weighs: the ones nearest the edge.
const MAX_READINGS: usize = 400;

/// At most [`MAX_READINGS`] readings, those nearest the step that
/// misclassifies the fewest (in "upper" orientation): a success far inside
/// a boundary says nothing about where it is, and each weighs in every
/// candidate's likelihood (a store of 4000 exact readings took minutes per
/// execution to refine; the experiment's long run has a thousand).
///
/// The readings are taken by distinct value: a store's readings repeat (a
/// sensor's resolution, an attribute that is a constant of the problem),
/// and sorting each of a hundred thousand readings after every execution
/// cost more than the fits. The readings chosen, and their order, are
/// those of [`nearest_to_the_edge_by_reading`], which sorts them all.
fn nearest_to_the_edge(successes: Vec<f64>, failures: Vec<f64>) -> (Vec<f64>, Vec<f64>) {
    if successes.len() + failures.len() <= MAX_READINGS {
        return (successes, failures);
    }
    // Each distinct value (by bits, as the total order tells them apart)
    // with its successes and failures, in the total order. In the order of
    // the readings sorted stably (successes first, as they are chained
    // first), a value's readings are contiguous: its successes, then its
    // failures.
    let mut counts: std::collections::HashMap<u64, (usize, usize), BitsHasher> =
        std::collections::HashMap::with_capacity_and_hasher(64, BitsHasher);
    for it in &successes {
        counts.entry(it.to_bits()).or_default().0 += 1;
    }
    for it in &failures {
        counts.entry(it.to_bits()).or_default().1 += 1;
    }
    let mut groups: Vec<Group> = counts
        .into_iter()
        .map(|(bits, (n_successes, n_failures))| Group {
            value: f64::from_bits(bits),
            start: 0,
            n_successes,
            n_failures,
        })
        .collect();
    groups.sort_unstable_by(|a, b| a.value.total_cmp(&b.value));
    let mut start = 0;
    for group in &mut groups {
        group.start = start;
        start += group.n_successes + group.n_failures;
    }
    // The step that misclassifies fewest, as a scan over every reading
    // finds it: within a value, the count falls over its successes and
    // rises over its failures, so its least is after its last success (or
    // at its first failure), and the first value whose least is below
    // every earlier one's holds the pivot.
    let total_successes = successes.len();
    let (mut failures_below, mut successes_below) = (0usize, 0usize);
    let mut best = (usize::MAX, 0.0);
    for group in &groups {
        let wrong = if group.n_successes > 0 {
            failures_below + (total_successes - successes_below - group.n_successes)
        } else {
            failures_below + 1 + (total_successes - successes_below)
        };
        if wrong < best.0 {
            best = (wrong, group.value);
        }
        successes_below += group.n_successes;
        failures_below += group.n_failures;
    }
    let pivot = best.1;
    // Nearest first, ties in the sorted order: by value, as the readings
    // of one value share their distance and are contiguous.
    let distance = |group: &Group| (group.value - pivot).abs();
    groups.sort_unstable_by(|a, b| {
        distance(a)
            .total_cmp(&distance(b))
            .then(a.start.cmp(&b.start))
    });
    let (mut kept_successes, mut kept_failures) = (Vec::new(), Vec::new());
    let mut left = MAX_READINGS;
    // Where the first [`MAX_READINGS`] readings end: the group and how
    // many of its readings are taken (its successes first).
    let mut cut = (groups.len(), 0);
    for (idx, group) in groups.iter().enumerate() {
        let size = group.n_successes + group.n_failures;
        let taken = size.min(left);
        let taken_successes = taken.min(group.n_successes);
        kept_successes.extend(std::iter::repeat_n(group.value, taken_successes));
        kept_failures.extend(std::iter::repeat_n(group.value, taken - taken_successes));
        left -= taken;
        if left == 0 {
            cut = (idx, taken);
            break;
        }
    }
    // Both sides keep their reading nearest the pivot.
    let rest = groups[cut.0..].iter().enumerate().map(|(idx, group)| {
        let taken = if idx == 0 { cut.1 } else { 0 };
        let successes_left = group.n_successes.saturating_sub(taken);
        let failures_left = (group.n_successes + group.n_failures - taken).min(group.n_failures);
        (group.value, successes_left, failures_left)
    });
    if kept_successes.is_empty() {
        if let Some(it) = rest.clone().find(|it| it.1 > 0) {
            kept_successes.push(it.0);
        }
    }
    if kept_failures.is_empty() {
        if let Some(it) = rest.clone().find(|it| it.2 > 0) {
            kept_failures.push(it.0);
        }
    }
    (kept_successes, kept_failures)
}

/// A hasher for a reading's bits: a multiply and a shift, not SipHash
/// (which took a third of a long refine's time); the keys are readings,
/// not an adversary's.
#[derive(Clone, Copy, Default)]
struct BitsHasher;

impl std::hash::BuildHasher for BitsHasher {
    type Hasher = BitsHash;
    fn build_hasher(&self) -> BitsHash {
        BitsHash(0)
    }
}

#[derive(Clone, Copy)]
struct BitsHash(u64);

impl std::hash::Hasher for BitsHash {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for byte in bytes {
            self.write_u64(u64::from(*byte));
        }
    }
    fn write_u64(&mut self, value: u64) {
        // Fibonacci hashing; the high bits carry every bit of the value.
        let mixed = (self.0.rotate_left(5) ^ value).wrapping_mul(0x9e37_79b9_7f4a_7c15);
        self.0 = mixed ^ (mixed >> 29);
    }
}

/// The readings of one distinct value, for [`nearest_to_the_edge`].
struct Group {
    value: f64,
    /// Its first reading's place in the readings sorted (stably).
    start: usize,
    n_successes: usize,
    n_failures: usize,
}

/// What [`nearest_to_the_edge`] chooses, a reading at a time: the
/// reference it is tested against.
#[cfg(test)]
fn nearest_to_the_edge_by_reading(successes: Vec<f64>, failures: Vec<f64>) -> (Vec<f64>, Vec<f64>) {
    if successes.len() + failures.len() <= MAX_READINGS {
        return (successes, failures);
    }
    let mut all: Vec<(f64, bool)> = successes
        .iter()
        .map(|it| (*it, true))
        .chain(failures.iter().map(|it| (*it, false)))
        .collect();
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Misclassified with the step just above reading `idx`: failures at or
    // below it and successes above it.
    let total_successes = successes.len();
    let (mut failures_below, mut successes_below) = (0usize, 0usize);
    let mut best = (usize::MAX, 0usize);
    for (idx, (_, success)) in all.iter().enumerate() {
        if *success {
            successes_below += 1;
        } else {
            failures_below += 1;
        }
        let wrong = failures_below + (total_successes - successes_below);
        if wrong < best.0 {
            best = (wrong, idx);
        }
    }
    let pivot = all[best.1].0;
    // The readings nearest the pivot, in the order a stable sort by the
    // distance gives (ties in the order above): selected, then only those
    // sorted, not all of them (a store of 100,000 executions fits after
    // each).
    let mut by_distance: Vec<(f64, usize)> = all
        .iter()
        .enumerate()
        .map(|(idx, it)| ((it.0 - pivot).abs(), idx))
        .collect();
    let order = |a: &(f64, usize), b: &(f64, usize)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
    by_distance.select_nth_unstable_by(MAX_READINGS, order);
    let (nearest, rest) = by_distance.split_at_mut(MAX_READINGS);
    nearest.sort_unstable_by(order);
    // Both sides keep their reading nearest the pivot.
    let keep_too: Vec<(f64, bool)> = [true, false]
        .into_iter()
        .filter(|wanted| !nearest.iter().any(|it| all[it.1].1 == *wanted))
        .filter_map(|wanted| {
            rest.iter()
                .filter(|it| all[it.1].1 == wanted)
                .min_by(|a, b| order(a, b))
                .map(|it| all[it.1])
        })
        .collect();
    let mut all: Vec<(f64, bool)> = nearest.iter().map(|it| all[it.1]).collect();
    all.extend(keep_too);
    let kept = |wanted: bool| {
        all.iter()
            .filter(|it| it.1 == wanted)
            .map(|it| it.0)
            .collect()
    };
    (kept(true), kept(false))
}

/// Spreads to profile over: the floor (0 included when readings are exact)
/// and a geometric ladder up to a quarter of the readings' span.
fn sd_grid(floor: f64, span: f64) -> Vec<f64> {
    let mut res = vec![floor];
    let mut sd = if floor > 0.0 { floor } else { span * 1e-3 };
    while sd < span / 4.0 {
        sd *= 1.4;
        res.push(sd);
    }
    res
}

fn grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..=n)
        .map(|idx| lo + (hi - lo) * idx as f64 / n as f64)
        .collect()
}

fn golden_max(mut a: f64, mut b: f64, f: impl Fn(f64) -> f64) -> f64 {
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - ratio * (b - a);
    let mut d = a + ratio * (b - a);
    for _ in 0..40 {
        if f(c) > f(d) {
            b = d;
        } else {
            a = c;
        }
        c = b - ratio * (b - a);
        d = a + ratio * (b - a);
    }
    (a + b) / 2.0
}

/// The edge of the interval between `outside` (not in it) and `inside_at`
/// (in it), to a thousandth of their distance.
fn bisect_edge(mut outside: f64, mut inside_at: f64, inside: &dyn Fn(f64) -> bool) -> f64 {
    for _ in 0..30 {
        let mid = (outside + inside_at) / 2.0;
        if inside(mid) {
            inside_at = mid;
        } else {
            outside = mid;
        }
    }
    inside_at
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::Rng;
    use proptest::prelude::*;

    /// The fit as it was made before [`Readings`]: a term per reading.
    fn reference_fit(
        successes: &[f64],
        failures: &[f64],
        noise_floor: f64,
        sign: f64,
    ) -> Option<Estimate> {
        let all = successes.iter().chain(failures).copied();
        let min = all.clone().fold(f64::INFINITY, f64::min);
        let max = all.fold(f64::NEG_INFINITY, f64::max);
        if !(min.is_finite() && max.is_finite()) {
            return None;
        }
        let floor = noise_floor.max(0.0);
        let sds = sd_grid(floor, (max - min).max(1e-9));
        fit_with(successes, failures, floor, sign, &sds, |bound, sd| {
            log_likelihoods(successes, failures, bound, sd)
        })
    }

    fn bits(it: &Option<Estimate>) -> Option<[u64; 5]> {
        it.map(|it| {
            [
                it.value.to_bits(),
                it.sd.to_bits(),
                it.interval.0.to_bits(),
                it.interval.1.to_bits(),
                it.support.to_bits(),
            ]
        })
    }

    /// Readings on a coarse lattice (so values repeat, as a store's do) or
    /// anywhere, with the outcome by a noisy threshold.
    fn readings() -> impl Strategy<Value = (Vec<f64>, Vec<f64>)> {
        (
            proptest::collection::vec((0.0f64..30.0, any::<bool>()), 2..120),
            prop_oneof![Just(0.0), Just(0.5), Just(2.0)],
            any::<bool>(),
        )
            .prop_map(|(raw, resolution, flip)| {
                let (mut successes, mut failures) = (Vec::new(), Vec::new());
                for (value, noise) in raw {
                    let value = if resolution > 0.0 {
                        (value / resolution).round() * resolution
                    } else {
                        value
                    };
                    // Mostly a threshold at 20, some outcomes flipped.
                    let success = (value < 20.0) != (noise && flip);
                    if success {
                        successes.push(value);
                    } else {
                        failures.push(value);
                    }
                }
                (successes, failures)
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// The fit over distinct values gives what a term per reading
        /// gives, to the bit.
        #[test]
        fn the_fast_fit_is_the_reference_fit(
            (successes, failures) in readings(),
            floor in prop_oneof![Just(0.0), Just(0.05), 0.0f64..2.0],
            upper in any::<bool>(),
        ) {
            let sign = if upper { 1.0 } else { -1.0 };
            let successes: Vec<f64> = successes.iter().map(|it| sign * it).collect();
            let failures: Vec<f64> = failures.iter().map(|it| sign * it).collect();
            let fast = fit(&successes, &failures, floor, sign);
            let reference = reference_fit(&successes, &failures, floor, sign);
            prop_assert_eq!(bits(&fast), bits(&reference));
        }

        /// Each (bound, spread) pair's log-likelihoods, to the bit,
        /// including bounds far beyond the readings (the step's tails).
        #[test]
        fn the_fast_log_likelihoods_are_the_reference(
            (successes, failures) in readings(),
            bound in -40.0f64..70.0,
            sd in prop_oneof![Just(0.0), 1e-4f64..0.01, 0.01f64..20.0],
        ) {
            let mut fast = Readings::new(&successes, &failures);
            let got = fast.log_likelihoods(bound, sd).map(f64::to_bits);
            let expected = log_likelihoods(&successes, &failures, bound, sd).map(f64::to_bits);
            prop_assert_eq!(got, expected);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// The readings chosen by distinct value are those chosen one
        /// reading at a time, in the same order, to the bit.
        #[test]
        fn the_readings_chosen_by_value_are_those_chosen_by_reading(
            raw in proptest::collection::vec(
                (prop_oneof![0u32..40, 0u32..4000], any::<bool>(), any::<bool>()),
                300..1500,
            ),
            resolution in prop_oneof![Just(1.0), Just(0.25), Just(1e-3)],
            threshold in 0.0f64..40.0,
        ) {
            let (mut successes, mut failures) = (Vec::new(), Vec::new());
            for (step, noise, negative_zero) in raw {
                let value = if step == 0 && negative_zero {
                    -0.0
                } else {
                    f64::from(step) * resolution
                };
                if (value < threshold) != noise {
                    successes.push(value);
                } else {
                    failures.push(value);
                }
            }
            let bits = |(successes, failures): (Vec<f64>, Vec<f64>)| {
                let of = |it: Vec<f64>| it.into_iter().map(f64::to_bits).collect::<Vec<_>>();
                (of(successes), of(failures))
            };
            prop_assert_eq!(
                bits(nearest_to_the_edge(successes.clone(), failures.clone())),
                bits(nearest_to_the_edge_by_reading(successes, failures))
            );
        }
    }

    #[test]
    fn beyond_the_step_limit_a_readings_terms_are_the_steps() {
        for z in [10.0 + 1e-12, 10.5, 12.0, 20.0, 38.0, 40.0, 1e3] {
            assert_eq!(normal_cdf(z), 1.0, "{z}");
            assert_eq!(success_terms(normal_cdf(-z)), success_terms(0.0), "{z}");
            assert_eq!(failure_terms(normal_cdf(-z)), failure_terms(0.0), "{z}");
        }
    }

    const UPPER: BoundKind = BoundKind::Upper { strict: true };
    const LOWER: BoundKind = BoundKind::Lower { strict: true };

    /// Values uniform on `range`; outcome by the true value against
    /// `truth`; readings with noise `sd`.
    fn noisy_threshold(seed: u64, n: usize, truth: f64, sd: f64) -> (Vec<f64>, Vec<f64>) {
        let mut rng = Rng(seed);
        let (mut successes, mut failures) = (Vec::new(), Vec::new());
        for _ in 0..n {
            let value = 15.0 + 12.0 * rng.uniform();
            let reading = value + sd * rng.normal();
            if value < truth {
                successes.push(reading);
            } else {
                failures.push(reading);
            }
        }
        (successes, failures)
    }

    #[test]
    fn the_normal_cdf_matches_known_values() {
        for (z, expected) in [(0.0, 0.5), (1.0, 0.841_344_746), (-1.959_964, 0.025)] {
            assert!((normal_cdf(z) - expected).abs() < 1e-7, "{z}");
        }
    }

    #[test]
    fn exact_separable_readings_give_the_gap_and_its_middle() {
        let evidence = Evidence {
            kind: UPPER,
            successes: &[16.0, 19.0, 22.0],
            failures: &[24.0, 26.0],
            noise_floor: 0.0,
        };
        let it = estimate(&evidence).unwrap();
        assert!((it.value - 23.0).abs() < 1e-9, "{it:?}");
        // Five readings cannot rule out a soft boundary a little beyond
        // them, so the interval holds the gap and more, within the data.
        assert!(it.interval.0 <= 22.0 && it.interval.1 >= 24.0, "{it:?}");
        assert!(it.interval.0 > 15.0 && it.interval.1 < 27.0, "{it:?}");
        assert_eq!(it.sd, 0.0);
        // A lower bound is the mirror image.
        let lower = Evidence {
            kind: LOWER,
            successes: &[-16.0, -19.0, -22.0],
            failures: &[-24.0, -26.0],
            noise_floor: 0.0,
        };
        let it = estimate(&lower).unwrap();
        assert!((it.value + 23.0).abs() < 1e-9, "{it:?}");
        assert!(it.interval.0 <= -24.0 && it.interval.1 >= -22.0, "{it:?}");
    }

    #[test]
    fn a_failure_with_another_cause_does_not_drag_the_boundary() {
        let evidence = Evidence {
            kind: UPPER,
            successes: &[16.0, 17.0, 18.0, 19.0, 20.0, 21.0, 22.0],
            failures: &[17.5, 24.0, 25.0],
            noise_floor: 0.0,
        };
        let it = estimate(&evidence).unwrap();
        assert!((it.value - 23.0).abs() < 1e-9, "{it:?}");
    }

    #[test]
    fn failures_of_other_causes_raise_the_rate_a_blame_is_weighed_against() {
        let clean = Evidence {
            kind: UPPER,
            successes: &[16.0, 17.0, 18.0, 19.0, 20.0, 21.0, 22.0],
            failures: &[24.0, 25.0],
            noise_floor: 0.0,
        };
        let clean = estimate(&clean).unwrap();
        assert_eq!(clean.other_causes, LAPSE);
        // Half the failures read far inside: another cause is common.
        let mixed = Evidence {
            kind: UPPER,
            successes: &[16.0, 16.5, 17.0, 18.0, 18.5, 19.0, 20.0, 21.0, 22.0],
            failures: &[16.2, 17.5, 19.5, 21.5, 24.0, 25.0, 26.0, 27.0],
            noise_floor: 0.0,
        };
        let mixed = estimate(&mixed).unwrap();
        assert!(mixed.other_causes > LAPSE, "{mixed:?}");
        // The bound is the likelier cause where its share of the failure
        // model outweighs the other causes': a lower bar for the clean fit.
        assert!((clean.blame_threshold() - 0.01 / 0.98).abs() < 1e-12);
        assert!(mixed.blame_threshold() > clean.blame_threshold());
        let posterior = |it: &Estimate, p: f64| {
            let bound = (1.0 - LAPSE - it.other_causes) * p;
            bound / (bound + it.other_causes)
        };
        for it in [&clean, &mixed] {
            assert!((posterior(it, it.blame_threshold()) - 0.5).abs() < 1e-12);
        }
    }

    #[test]
    fn no_evidence_on_one_side_is_no_estimate() {
        let one_sided = Evidence {
            kind: UPPER,
            successes: &[1.0],
            failures: &[],
            noise_floor: 0.1,
        };
        assert_eq!(estimate(&one_sided), None);
        let equal = Evidence {
            kind: BoundKind::Equal,
            failures: &[2.0],
            ..one_sided
        };
        assert_eq!(estimate(&equal), None);
    }

    #[test]
    fn overlapping_noisy_readings_estimate_the_noise_and_the_truth() {
        let (successes, failures) = noisy_threshold(7, 400, 23.0, 0.5);
        let it = estimate(&Evidence {
            kind: UPPER,
            successes: &successes,
            failures: &failures,
            noise_floor: 0.0,
        })
        .unwrap();
        assert!((it.value - 23.0).abs() < 0.25, "{it:?}");
        assert!(it.sd > 0.2 && it.sd < 1.0, "{it:?}");
        assert!(it.interval.0 < it.value && it.value < it.interval.1);
    }

    /// The interval's stated rate: over many seeds a 95% interval holds
    /// the truth about 95 times in 100 (allowing the sampling spread of
    /// 200 trials and the approximation of a profile likelihood at small n).
    #[test]
    fn the_interval_holds_the_truth_at_its_stated_rate() {
        let (truth, sd) = (23.0, 0.5);
        let trials = 200;
        let mut held = 0;
        for seed in 0..trials {
            let (successes, failures) = noisy_threshold(1000 + seed, 80, truth, sd);
            if successes.is_empty() || failures.is_empty() {
                continue;
            }
            let it = estimate(&Evidence {
                kind: UPPER,
                successes: &successes,
                failures: &failures,
                noise_floor: sd,
            })
            .unwrap();
            if it.interval.0 <= truth && truth <= it.interval.1 {
                held += 1;
            }
        }
        let rate = held as f64 / trials as f64;
        assert!((0.88..=1.0).contains(&rate), "coverage {rate}");
    }
}
