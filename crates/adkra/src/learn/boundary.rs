//! A learned relationship under noise: the limit of a slave attribute as a
//! piecewise-linear function of its master, fitted by maximum likelihood
//! to every success and failure of the pair (a noisy linear classifier on
//! each piece), with its standard error at every master value.
//!
//! For a lower limit (`y > f(x)`) a reading `(x, y)` succeeds with
//!
//! ```text
//! P(success | x, y) = lapse + (1 - lapse - other) * Phi((y - f(x)) / sd)
//! ```
//!
//! (mirrored for an upper limit), `f` linear between knots `x_0 < ... <
//! x_K` (and extended beyond the ends by the end pieces), with values
//! `v_k` at the knots. `sd` is the readings' spread across the limit,
//! profiled from the sensors' floor upwards, and `other` the rate of
//! failures with another cause, profiled as the threshold estimate's.
//! A small penalty on the second differences of `v` keeps a piece with
//! few readings in line with its neighbours. A single straight limit
//! (the hull edge of the successes, moved to the maximum-likelihood
//! offset) bends wrong wherever the success region is curved: in the
//! kitchen the angle's limit rises by 2.7 deg/cm below 17 cm, 1.6 between
//! 17 and 19 and 3.2 between 19 and 21, and a line through them refused
//! a band of tasks the robot could do.
//!
//! The fit is Fisher scoring (the probit's expected information) on `v`
//! for each `sd` on a grid; the inverse of the information at the peak is
//! the covariance of `v`, from which [`BoundaryFit::standard_error`] gives
//! the limit's at any `x` (and a 95% interval, `+- 1.96` of it).

use super::estimate::normal_cdf;

/// Failures without a cause in this pair, whatever the readings.
const LAPSE: f64 = 0.01;

/// The rates of failures with another cause the fit profiles over.
const OTHER_CAUSES: [f64; 3] = [LAPSE, 0.05, 0.15];

/// The penalty on a second difference of the knot values, per squared
/// slave unit: small against the readings of a piece (a curvature the
/// data show costs them little), large against none.
const SMOOTHING: f64 = 0.02;

/// The z of a 95% interval.
const Z_95: f64 = 1.959_963_984_540_054;

/// The readings of one pair and how the limit is laid out.
#[derive(Debug, Clone, Copy)]
pub struct BoundaryData<'a> {
    /// `(master, slave)` readings of successes.
    pub successes: &'a [(f64, f64)],
    /// `(master, slave)` readings of failures the pair may explain.
    pub failures: &'a [(f64, f64)],
    /// A lower limit of the slave (`y > f(x)`), else an upper one.
    pub lower: bool,
    /// The knots, increasing, at least two.
    pub knots: &'a [f64],
    /// The least spread across the limit (the sensors' noise seen along
    /// the slave), a standard deviation; 0 when exact.
    pub floor: f64,
    /// Where the fit starts: the limit's value at each knot.
    pub start: &'a [f64],
}

/// A fitted limit.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryFit {
    /// A lower limit of the slave, else an upper one.
    pub lower: bool,
    /// The knots.
    pub knots: Vec<f64>,
    /// The limit at each knot.
    pub values: Vec<f64>,
    /// The readings' spread across the limit.
    pub sd: f64,
    /// The covariance of `values`.
    pub covariance: Vec<Vec<f64>>,
    /// The likelihood-ratio statistic against one success rate everywhere.
    pub support: f64,
}

impl BoundaryFit {
    /// The limit at `x` (the end pieces extended beyond the knots).
    pub fn at(&self, x: f64) -> f64 {
        basis(&self.knots, x)
            .iter()
            .map(|(idx, weight)| weight * self.values[*idx])
            .sum()
    }

    /// The piece `x` lies on (0-based; beyond the ends, the end pieces).
    pub fn piece_of(&self, x: f64) -> usize {
        piece(&self.knots, x)
    }

    /// The number of pieces.
    pub fn pieces(&self) -> usize {
        self.knots.len() - 1
    }

    /// Piece `idx` as `c0 + c1 x`.
    pub fn line(&self, idx: usize) -> (f64, f64) {
        let (x0, x1) = (self.knots[idx], self.knots[idx + 1]);
        let (y0, y1) = (self.values[idx], self.values[idx + 1]);
        let c1 = (y1 - y0) / (x1 - x0);
        (y0 - c1 * x0, c1)
    }

    /// The standard error of the limit at `x`.
    pub fn standard_error(&self, x: f64) -> f64 {
        let weights = basis(&self.knots, x);
        let mut variance = 0.0;
        for (i, wi) in &weights {
            for (j, wj) in &weights {
                variance += wi * wj * self.covariance[*i][*j];
            }
        }
        variance.max(0.0).sqrt()
    }

    /// The limit's 95% interval at `x`.
    pub fn interval(&self, x: f64) -> (f64, f64) {
        let half = Z_95 * self.standard_error(x);
        let at = self.at(x);
        (at - half, at + half)
    }
}

/// `n` knots evenly over `[lo, hi]` (two at least).
pub fn even_knots(lo: f64, hi: f64, pieces: usize) -> Vec<f64> {
    let pieces = pieces.max(1);
    (0..=pieces)
        .map(|idx| lo + (hi - lo) * idx as f64 / pieces as f64)
        .collect()
}

/// The piece of `x` among `knots`.
fn piece(knots: &[f64], x: f64) -> usize {
    let last = knots.len().saturating_sub(2);
    knots
        .windows(2)
        .position(|pair| x < pair[1])
        .unwrap_or(last)
        .min(last)
}

/// The interpolation weights of `x`: the knots of its piece and their
/// weights (linear, extrapolated beyond the ends).
fn basis(knots: &[f64], x: f64) -> [(usize, f64); 2] {
    let idx = piece(knots, x);
    let (x0, x1) = (knots[idx], knots[idx + 1]);
    let t = (x - x0) / (x1 - x0);
    [(idx, 1.0 - t), (idx + 1, t)]
}

/// Fits the limit; `None` without readings on both sides, with fewer than
/// two knots, or when the information cannot be inverted.
pub fn fit_boundary(data: &BoundaryData<'_>) -> Option<BoundaryFit> {
    let n = data.knots.len();
    if n < 2
        || data.start.len() != n
        || data.successes.is_empty()
        || data.failures.is_empty()
        || data
            .knots
            .windows(2)
            .any(|pair| pair[1].partial_cmp(&pair[0]) != Some(std::cmp::Ordering::Greater))
    {
        return None;
    }
    let sign = if data.lower { 1.0 } else { -1.0 };
    // Each reading: its basis, its slave value and whether it succeeded.
    let readings: Vec<Reading> = data
        .successes
        .iter()
        .map(|(x, y)| (basis(data.knots, *x), *y, true))
        .chain(
            data.failures
                .iter()
                .map(|(x, y)| (basis(data.knots, *x), *y, false)),
        )
        .collect();
    let ys = readings.iter().map(|it| it.1);
    let y_span = ys.clone().fold(f64::NEG_INFINITY, f64::max) - ys.fold(f64::INFINITY, f64::min);
    let y_span = y_span.max(1e-9);
    let floor = data.floor.max(y_span * 1e-3);
    let mut sds = vec![floor];
    while sds.last().copied().unwrap_or(floor) < y_span / 3.0 {
        let next = sds.last().copied().unwrap_or(floor) * 1.3;
        sds.push(next);
    }
    let mut best: Option<(f64, Vec<f64>, f64, f64)> = None;
    let mut values = data.start.to_vec();
    for sd in &sds {
        for other in OTHER_CAUSES {
            let fitted = scoring(&readings, &values, sign, *sd, other);
            let objective = penalised(&readings, &fitted, sign, *sd, other);
            if best.as_ref().is_none_or(|it| objective > it.0) {
                best = Some((objective, fitted.clone(), *sd, other));
            }
            values = fitted;
        }
    }
    let (_, values, sd, other) = best?;
    let information = information(&readings, &values, sign, sd, other);
    let covariance = invert(&information)?;
    let log_likelihood = log_likelihood(&readings, &values, sign, sd, other);
    let (n_successes, n_failures) = (data.successes.len() as f64, data.failures.len() as f64);
    let rate = n_successes / (n_successes + n_failures);
    let null = n_successes * rate.ln() + n_failures * (1.0 - rate).ln();
    Some(BoundaryFit {
        lower: data.lower,
        knots: data.knots.to_vec(),
        values,
        sd,
        covariance,
        support: 2.0 * (log_likelihood - null),
    })
}

type Reading = ([(usize, f64); 2], f64, bool);

/// `z` of a reading: how far it lies on the success side, in spreads.
fn z_of(reading: &Reading, values: &[f64], sign: f64, sd: f64) -> f64 {
    let limit: f64 = reading.0.iter().map(|(idx, w)| w * values[*idx]).sum();
    sign * (reading.1 - limit) / sd
}

fn log_likelihood(readings: &[Reading], values: &[f64], sign: f64, sd: f64, other: f64) -> f64 {
    readings
        .iter()
        .map(|reading| {
            let q = LAPSE + (1.0 - LAPSE - other) * normal_cdf(z_of(reading, values, sign, sd));
            if reading.2 {
                q.ln()
            } else {
                (1.0 - q).ln()
            }
        })
        .sum()
}

/// The second differences' penalty.
fn penalty(values: &[f64]) -> f64 {
    values
        .windows(3)
        .map(|it| (it[0] - 2.0 * it[1] + it[2]).powi(2))
        .sum::<f64>()
        * SMOOTHING
}

fn penalised(readings: &[Reading], values: &[f64], sign: f64, sd: f64, other: f64) -> f64 {
    log_likelihood(readings, values, sign, sd, other) - penalty(values)
}

/// The expected information about `values` (with the penalty's).
fn information(
    readings: &[Reading],
    values: &[f64],
    sign: f64,
    sd: f64,
    other: f64,
) -> Vec<Vec<f64>> {
    let n = values.len();
    let mut res = vec![vec![0.0; n]; n];
    let scale = 1.0 - LAPSE - other;
    for reading in readings {
        let z = z_of(reading, values, sign, sd);
        let q = (LAPSE + scale * normal_cdf(z)).clamp(1e-12, 1.0 - 1e-12);
        let density = scale * (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt();
        let info = density * density / (q * (1.0 - q)) / (sd * sd);
        for (i, wi) in &reading.0 {
            for (j, wj) in &reading.0 {
                res[*i][*j] += info * wi * wj;
            }
        }
    }
    for start in 0..n.saturating_sub(2) {
        let d = [1.0, -2.0, 1.0];
        for a in 0..3 {
            for b in 0..3 {
                res[start + a][start + b] += 2.0 * SMOOTHING * d[a] * d[b];
            }
        }
    }
    res
}

/// The penalised score (gradient) with respect to `values`.
fn score(readings: &[Reading], values: &[f64], sign: f64, sd: f64, other: f64) -> Vec<f64> {
    let n = values.len();
    let mut res = vec![0.0; n];
    let scale = 1.0 - LAPSE - other;
    for reading in readings {
        let z = z_of(reading, values, sign, sd);
        let q = (LAPSE + scale * normal_cdf(z)).clamp(1e-12, 1.0 - 1e-12);
        let density = scale * (-0.5 * z * z).exp() / (2.0 * std::f64::consts::PI).sqrt();
        let d_log = if reading.2 {
            density / q
        } else {
            -density / (1.0 - q)
        };
        // dz / dv_i = -sign * w_i / sd
        for (i, w) in &reading.0 {
            res[*i] += d_log * (-sign * w / sd);
        }
    }
    for start in 0..n.saturating_sub(2) {
        let second = values[start] - 2.0 * values[start + 1] + values[start + 2];
        let d = [1.0, -2.0, 1.0];
        for a in 0..3 {
            res[start + a] -= 2.0 * SMOOTHING * second * d[a];
        }
    }
    res
}

/// Fisher scoring from `start`, with step halving.
fn scoring(readings: &[Reading], start: &[f64], sign: f64, sd: f64, other: f64) -> Vec<f64> {
    let mut values = start.to_vec();
    let mut objective = penalised(readings, &values, sign, sd, other);
    for _ in 0..50 {
        let info = information(readings, &values, sign, sd, other);
        let gradient = score(readings, &values, sign, sd, other);
        let Some(step) = solve(&info, &gradient) else {
            break;
        };
        let mut scale = 1.0;
        let mut improved = false;
        for _ in 0..20 {
            let trial: Vec<f64> = values
                .iter()
                .zip(&step)
                .map(|(v, s)| v + scale * s)
                .collect();
            let trial_objective = penalised(readings, &trial, sign, sd, other);
            if trial_objective >= objective {
                let gain = trial_objective - objective;
                values = trial;
                objective = trial_objective;
                improved = gain > 1e-10;
                break;
            }
            scale /= 2.0;
        }
        if !improved {
            break;
        }
    }
    values
}

/// Solves `a x = b` by Gaussian elimination with partial pivoting.
fn solve(a: &[Vec<f64>], b: &[f64]) -> Option<Vec<f64>> {
    let n = b.len();
    let mut m: Vec<Vec<f64>> = a
        .iter()
        .zip(b)
        .map(|(row, rhs)| {
            let mut row = row.clone();
            row.push(*rhs);
            row
        })
        .collect();
    for col in 0..n {
        let pivot = (col..n).max_by(|x, y| m[*x][col].abs().total_cmp(&m[*y][col].abs()))?;
        if m[pivot][col].abs() < 1e-12 {
            return None;
        }
        m.swap(col, pivot);
        let pivot_row = m[col].clone();
        for (row, values) in m.iter_mut().enumerate() {
            if row != col {
                let factor = values[col] / pivot_row[col];
                for (value, pivot_value) in values.iter_mut().zip(&pivot_row).skip(col) {
                    *value -= factor * pivot_value;
                }
            }
        }
    }
    Some((0..n).map(|row| m[row][n] / m[row][row]).collect())
}

/// The inverse of a small matrix.
fn invert(a: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let n = a.len();
    let columns: Option<Vec<Vec<f64>>> = (0..n)
        .map(|col| {
            let unit: Vec<f64> = (0..n).map(|row| f64::from(u8::from(row == col))).collect();
            solve(a, &unit)
        })
        .collect();
    let columns = columns?;
    Some(
        (0..n)
            .map(|row| (0..n).map(|col| columns[col][row]).collect())
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixtures::Rng;

    /// The kitchen's bent limit of the angle (deg) against the distance
    /// (cm): 2.7 deg/cm to 17 cm, 1.6 to 19, 3.2 to 21, 2.5 beyond.
    fn bent(x: f64) -> f64 {
        let points = [
            (15.0, -21.9),
            (17.0, -16.5),
            (19.0, -13.3),
            (21.0, -6.9),
            (23.0, -1.9),
        ];
        let idx = points
            .windows(2)
            .position(|it| x < it[1].0)
            .unwrap_or(points.len() - 2);
        let ((x0, y0), (x1, y1)) = (points[idx], points[idx + 1]);
        y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    }

    /// Successes' and failures' `(master, slave)` readings.
    type Readings = (Vec<(f64, f64)>, Vec<(f64, f64)>);

    /// Tasks uniform over the box; the outcome by the true values against
    /// `truth`, the readings with noise `sd_x` (master) and `sd_y`.
    fn sample(
        seed: u64,
        n: usize,
        truth: impl Fn(f64) -> f64,
        (sd_x, sd_y): (f64, f64),
    ) -> Readings {
        let mut rng = Rng(seed);
        let (mut successes, mut failures) = (Vec::new(), Vec::new());
        for _ in 0..n {
            let x = 15.5 + 7.4 * rng.uniform();
            let y = -25.0 + 25.0 * rng.uniform();
            let reading = (x + sd_x * rng.normal(), y + sd_y * rng.normal());
            if y > truth(x) {
                successes.push(reading);
            } else {
                failures.push(reading);
            }
        }
        (successes, failures)
    }

    fn fit(successes: &[(f64, f64)], failures: &[(f64, f64)], floor: f64) -> BoundaryFit {
        let knots = even_knots(15.5, 22.9, 5);
        let start: Vec<f64> = knots.iter().map(|x| -60.0 + 2.5 * x).collect();
        fit_boundary(&BoundaryData {
            successes,
            failures,
            lower: true,
            knots: &knots,
            floor,
            start: &start,
        })
        .expect("a fit")
    }

    #[test]
    fn exact_readings_of_a_bent_limit_are_followed_within_a_degree() {
        let (successes, failures) = sample(3, 300, bent, (0.0, 0.0));
        let it = fit(&successes, &failures, 0.0);
        for x in [16.0, 17.0, 18.0, 19.0, 20.0, 21.0, 22.0] {
            assert!(
                (it.at(x) - bent(x)).abs() < 1.0,
                "{x}: {} vs {}",
                it.at(x),
                bent(x)
            );
        }
    }

    #[test]
    fn a_straight_limit_is_followed_by_every_piece() {
        let line = |x: f64| -60.0 + 2.6 * x;
        let (successes, failures) = sample(5, 400, line, (0.5, 0.1));
        let it = fit(&successes, &failures, 0.5 * 2.6);
        for x in [16.0, 17.0, 18.0, 19.0, 20.0, 21.0, 22.0] {
            assert!(
                (it.at(x) - line(x)).abs() < 1.0,
                "{x}: {} vs {}",
                it.at(x),
                line(x)
            );
        }
        let (first, last) = (it.knots[0], it.knots[it.knots.len() - 1]);
        let slope = (it.at(last) - it.at(first)) / (last - first);
        assert!((slope - 2.6).abs() < 0.3, "mean slope {slope}");
        assert_eq!(it.piece_of(10.0), 0);
        assert_eq!(it.piece_of(30.0), it.pieces() - 1);
        // A piece is the line between its knots.
        let (c0, c1) = it.line(2);
        let middle = (it.knots[2] + it.knots[3]) / 2.0;
        assert!((c0 + c1 * middle - it.at(middle)).abs() < 1e-9);
    }

    /// The interval's stated rate: over many seeds the 95% interval of the
    /// limit in the middle of the box holds the truth about 95 times in
    /// 100 (the spread of 100 trials, and the penalty's small bias, allow
    /// some room).
    #[test]
    fn the_limit_interval_holds_the_truth_at_its_stated_rate() {
        let line = |x: f64| -60.0 + 2.6 * x;
        let trials = 100;
        let mut held = 0;
        for seed in 0..trials {
            let (successes, failures) = sample(100 + seed, 200, line, (0.5, 0.1));
            let it = fit(&successes, &failures, 0.5 * 2.6);
            let (lo, hi) = it.interval(19.0);
            if lo <= line(19.0) && line(19.0) <= hi {
                held += 1;
            }
        }
        let rate = f64::from(held) / f64::from(trials as u32);
        assert!((0.85..=1.0).contains(&rate), "coverage {rate}");
    }

    #[test]
    fn no_readings_on_one_side_is_no_fit() {
        let knots = even_knots(0.0, 1.0, 1);
        let data = BoundaryData {
            successes: &[(0.5, 1.0)],
            failures: &[],
            lower: true,
            knots: &knots,
            floor: 0.1,
            start: &[0.0, 0.0],
        };
        assert_eq!(fit_boundary(&data), None);
    }
}
