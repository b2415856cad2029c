//! The rules that turn a collective failure into a learned line, without
//! the engine: which line separates it, how the noise margin moves it, and
//! when the moved line is no longer supported by the successes.

use crate::learn::{self, LineFit};

/// A line to learn, and how far the noise margin moved it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct LearnedLine {
    /// The line, moved by the margin and rounded.
    pub(super) fit: LineFit,
    /// How far the margin moved it along the slave: a success that far
    /// beyond it was planned inside it.
    pub(super) slack: f64,
    /// The estimate learner's fit of the offset `c0` (before the move).
    pub(super) estimate: Option<learn::Estimate>,
}

/// Why no line is learned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum NoLine {
    /// No line, global or on an interval of the master, excludes the
    /// failure and keeps every success.
    Inseparable,
    /// The margin moved the line past most of the successes it admitted.
    Unsupported {
        /// The line's slope.
        slope: f64,
    },
}

impl NoLine {
    pub(super) fn reason(self, master: &str, slave: &str) -> String {
        match self {
            NoLine::Inseparable => format!(
                "no line separates the successes of `{slave}` against `{master}` from this failure"
            ),
            NoLine::Unsupported { slope } => format!(
                "the line of `{slave}` against `{master}` (slope {slope}), moved by its noise margin, excludes most of the successes it admitted"
            ),
        }
    }
}

/// The line separating `current` (master, slave) from the successes,
/// keeping `failures` excluded.
///
/// - Rule "local line": when no line over every value of the master does
///   it (the failure lies inside the hull of the successes, a region that
///   is not convex), a line holding on an interval of the master will.
/// - Rule "noise margin" for a line: the margins move the line into the
///   successes' side along its normal by the readings' noise in that
///   direction, so a noisy reading of either attribute does not carry a
///   plan across the true edge.
/// - Rule "bracketing line" (exact readings only): when no hull edge, even
///   of the failure's nearest successes, separates it, the line through
///   two successes on either side of it along the master
///   ([`learn::fit_bracketed_line`]).
/// - Rule "line support": a line whose margin band holds most of the
///   successes it admitted is steeper than their spread resolves; it is
///   not learned.
/// - Coefficients are rounded to six decimals: the readings' resolution
///   bounds how finely they mean anything.
pub(super) fn learn_line(
    successes: &[(f64, f64)],
    failures: &[(f64, f64)],
    current: (f64, f64),
    (master_margin, slave_margin): (f64, f64),
    noise: Option<LineNoise>,
) -> Result<LearnedLine, NoLine> {
    let exact = noise.is_none_or(|it| it.is_exact()) && (master_margin, slave_margin) == (0.0, 0.0);
    let mut fit = learn::fit_line(successes, failures, current)
        .or_else(|| learn::fit_local_line(successes, failures, current))
        .or_else(|| {
            exact
                .then(|| learn::fit_bracketed_line(successes, failures, current))
                .flatten()
        })
        .ok_or(NoLine::Inseparable)?;
    let admitted = |line: &LineFit| {
        successes
            .iter()
            .filter(|(x, y)| line.admits(*x, *y))
            .count()
    };
    let mut estimate = None;
    let (master_margin, slave_margin) = match noise {
        Some(noise) => {
            let hull_offset = fit.c0;
            estimate = place_line(&mut fit, successes, failures, current, &noise);
            // Exact readings: every success is certain, so the line keeps
            // the hull edge's maximum margin, which admits them all; the
            // likelihood's boundary lies where a curved region's successes
            // and failures overlap the line's residuals, and cut successes
            // (noise-free seed 4 of the collective experiment).
            if noise.is_exact() {
                fit.c0 = hull_offset;
                // Its interval is reported only when it holds that offset.
                estimate =
                    estimate.filter(|it| (it.interval.0..=it.interval.1).contains(&hull_offset));
            }
            (
                learn::LINE_PLAN_SD * noise.execution_sd.0,
                learn::LINE_PLAN_SD * noise.execution_sd.1,
            )
        }
        None => (master_margin, slave_margin),
    };
    let admitted_unmoved = admitted(&fit);
    let unmoved_c0 = fit.c0;
    fit.shift_by_noise(master_margin, slave_margin);
    if 2 * admitted(&fit) < admitted_unmoved {
        return Err(NoLine::Unsupported {
            slope: round(fit.c1),
        });
    }
    fit.c0 = round(fit.c0);
    fit.c1 = round(fit.c1);
    fit.range = fit.range.map(|(lo, hi)| (round(lo), round(hi)));
    Ok(LearnedLine {
        fit,
        slack: (fit.c0 - unmoved_c0).abs(),
        estimate,
    })
}

/// The estimate learner's noise for a line: per attribute (master, slave),
/// the least standard deviation of a reading and the planned-versus-read
/// standard deviation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct LineNoise {
    pub(super) floor: (f64, f64),
    pub(super) execution_sd: (f64, f64),
}

impl LineNoise {
    /// Whether both attributes are read exactly.
    pub(super) fn is_exact(&self) -> bool {
        self.floor == (0.0, 0.0) && self.execution_sd == (0.0, 0.0)
    }
}

/// The estimate learner's line: the separating edge gives the slope, and
/// the offset is the boundary of a noisy threshold classifier over every
/// reading's residual `slave - slope * master` (a reading's noise along
/// the slave is `sqrt(sd_slave^2 + (slope * sd_master)^2)`), so the line
/// sits where successes and failures on both sides put it, not halfway to
/// the nearest failure. On an interval of the master only the readings on
/// it count. The fitted offset's interval is returned.
fn place_line(
    fit: &mut LineFit,
    successes: &[(f64, f64)],
    failures: &[(f64, f64)],
    current: (f64, f64),
    noise: &LineNoise,
) -> Option<learn::Estimate> {
    let on_range = |(x, _): &&(f64, f64)| fit.range.is_none_or(|(lo, hi)| (lo..=hi).contains(x));
    let residual = |(x, y): &(f64, f64)| y - fit.c1 * x;
    let success_residuals: Vec<f64> = successes.iter().filter(on_range).map(residual).collect();
    let failure_residuals: Vec<f64> = failures
        .iter()
        .chain(std::iter::once(&current))
        .filter(on_range)
        .map(residual)
        .collect();
    let floor = (noise.floor.1.powi(2) + (fit.c1 * noise.floor.0).powi(2)).sqrt();
    // `y > c0 + c1 x` is `residual > c0`: a lower bound of the residual.
    let kind = if fit.lower {
        crate::attributes::BoundKind::Lower { strict: true }
    } else {
        crate::attributes::BoundKind::Upper { strict: true }
    };
    let estimate = learn::estimate::estimate(&learn::Evidence {
        kind,
        successes: &success_residuals,
        failures: &failure_residuals,
        noise_floor: floor,
    })?;
    fit.c0 = estimate.value;
    Some(estimate)
}

/// Rounds to six decimals, printed the shortest way.
pub(super) fn round(value: f64) -> f64 {
    format!("{value:.6}").parse().unwrap_or(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Successes of the collective fault's shape: the angle's lower limit
    /// rises with the distance, `angle > -30 + 1 * distance`.
    fn sloped_successes() -> Vec<(f64, f64)> {
        let mut res = Vec::new();
        for distance in [10.0, 12.0, 14.0, 16.0, 18.0, 20.0] {
            for above in [1.0, 3.0, 5.0] {
                res.push((distance, -30.0 + distance + above));
            }
        }
        res
    }

    #[test]
    fn a_failure_below_the_sloped_edge_learns_a_lower_line() {
        let line = learn_line(&sloped_successes(), &[], (15.0, -16.0), (0.0, 0.0), None).unwrap();
        assert!(line.fit.lower);
        assert!(line.fit.c1 > 0.0, "{line:?}");
        assert!(line.fit.admits(15.0, -14.0) && !line.fit.admits(15.0, -16.0));
        assert_eq!(line.slack, 0.0);
    }

    #[test]
    fn the_margin_moves_the_line_into_the_successes_and_records_how_far() {
        let unmoved =
            learn_line(&sloped_successes(), &[], (15.0, -16.0), (0.0, 0.0), None).unwrap();
        let moved = learn_line(&sloped_successes(), &[], (15.0, -16.0), (0.5, 0.2), None).unwrap();
        assert!(moved.fit.c0 > unmoved.fit.c0);
        assert!((moved.slack - (moved.fit.c0 - unmoved.fit.c0)).abs() < 1e-6);
    }

    #[test]
    fn a_failure_inside_every_success_column_is_inseparable() {
        // Successes above and below the failure at every distance.
        let successes: Vec<(f64, f64)> = [10.0, 15.0, 20.0]
            .iter()
            .flat_map(|x| [(*x, -20.0), (*x, -10.0)])
            .collect();
        let failures = [(15.0, -15.0)];
        assert_eq!(
            learn_line(&successes, &failures, (15.0, -15.0), (0.0, 0.0), None),
            Err(NoLine::Inseparable)
        );
    }

    /// Successes planned at one distance spread only by its noise: the line
    /// through them is steep, and the distance's margin, seen through that
    /// slope, would move it past most of them and refuse every later task.
    #[test]
    fn a_steep_line_through_one_planned_distance_is_not_learned() {
        let successes = [
            (17.9, -10.0),
            (18.0, -14.0),
            (18.1, -18.0),
            (18.0, -12.0),
            (17.95, -11.0),
            (18.05, -16.0),
        ];
        let current = (17.9, -20.0);
        let unmoved = learn_line(&successes, &[], current, (0.0, 0.0), None).unwrap();
        assert!(unmoved.fit.c1.abs() > 10.0, "{unmoved:?}");
        let Err(NoLine::Unsupported { slope }) =
            learn_line(&successes, &[], current, (2.0, 0.2), None)
        else {
            panic!("a 2 cm margin on a steep line is unsupported");
        };
        assert!(slope.abs() > 10.0);
    }

    /// Exact readings: a failure whose residual lies among the successes'
    /// (a curved region's, beyond their range of the master) does not pull
    /// the offset into them; the line keeps the hull edge's margin and
    /// admits every success (noise-free seed 4 of the collective
    /// experiment refused successes the likelihood's offset cut).
    #[test]
    fn with_exact_readings_a_line_admits_every_success() {
        let successes = sloped_successes();
        // Residuals just above the lowest successes' (-29), many of them.
        let failures: Vec<(f64, f64)> = (0..40)
            .map(|idx| {
                let x = 21.0 + 0.1 * f64::from(idx);
                (x, -30.0 + x + 1.4 + 0.015 * f64::from(idx))
            })
            .collect();
        let exact = LineNoise {
            floor: (0.0, 0.0),
            execution_sd: (0.0, 0.0),
        };
        let line = learn_line(
            &successes,
            &failures,
            (15.0, -16.0),
            (0.0, 0.0),
            Some(exact),
        )
        .unwrap();
        assert!(!line.fit.admits(15.0, -16.0), "{line:?}");
        for (x, y) in &successes {
            assert!(line.fit.admits(*x, *y), "success ({x}, {y}): {line:?}");
        }
        let plain = learn_line(&successes, &failures, (15.0, -16.0), (0.0, 0.0), None).unwrap();
        assert_eq!(line.fit, plain.fit);
    }

    #[test]
    fn coefficients_are_rounded_to_six_decimals() {
        assert_eq!(round(0.123_456_789), 0.123457);
        assert_eq!(round(-2.0), -2.0);
    }
}
