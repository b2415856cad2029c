//! A learned linear relationship between two attributes, for collective
//! anomalies: the slave `y` must stay above (or below) `c0 + c1 * x` of its
//! master `x`.
//!
//! The fit uses the successes and the failures seen for the pair. Every
//! non-vertical edge of the convex hull of the successes is a candidate line
//! with all successes on one side. The candidate that puts the most failures
//! on the other side wins (ties: the larger smallest vertical gap to those
//! failures); it must exclude the current failure. The line is then moved
//! halfway towards the nearest excluded failure, a maximum-margin separator
//! among the lines parallel to that edge, so a success on the hull edge stays
//! admitted and sensor noise on either side has room.

use crate::detect::collective_hull;

/// `y > c0 + c1 * x` (`lower`) or `y < c0 + c1 * x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineFit {
    /// Whether the line is a lower limit of `y`.
    pub lower: bool,
    /// Intercept.
    pub c0: f64,
    /// Slope.
    pub c1: f64,
}

impl LineFit {
    /// The limit of `y` at `x`.
    pub fn at(&self, x: f64) -> f64 {
        self.c0 + self.c1 * x
    }

    /// Moves the line into the successes' side by the reading noise seen
    /// across it: with margins `margin_x` and `margin_y` (independent noise
    /// on each attribute), a reading's scatter along the line's unit normal
    /// `(a, b)` is `sqrt((a * margin_x)^2 + (b * margin_y)^2)`, never more
    /// than the larger margin, so the line moves along its normal by that
    /// much. (Adding the slope times `margin_x` to the slave's margin, as
    /// before, counted the two worst cases at once.)
    pub fn shift_by_noise(&mut self, margin_x: f64, margin_y: f64) {
        // `y - c1 * x - c0 = 0`: unit normal `(-c1, 1) / norm`.
        let norm = (1.0 + self.c1 * self.c1).sqrt();
        let (a, b) = (-self.c1 / norm, 1.0 / norm);
        let normal_shift = ((a * margin_x).powi(2) + (b * margin_y).powi(2)).sqrt();
        // A normal distance `d` is `d * norm` along `y`.
        let shift = normal_shift * norm;
        if shift > 0.0 {
            self.c0 += if self.lower { shift } else { -shift };
        }
    }

    /// The distance between two parallel lines of this slope whose
    /// intercepts differ by `delta_c0`, measured along their normal.
    pub fn normal_distance(&self, delta_c0: f64) -> f64 {
        delta_c0.abs() / (1.0 + self.c1 * self.c1).sqrt()
    }

    /// Whether `(x, y)` satisfies the learned constraint.
    pub fn admits(&self, x: f64, y: f64) -> bool {
        if self.lower {
            y > self.at(x)
        } else {
            y < self.at(x)
        }
    }
}

/// Fits the separating line; `None` when no hull edge excludes `current`.
pub fn fit_line(
    successes: &[(f64, f64)],
    failures: &[(f64, f64)],
    current: (f64, f64),
) -> Option<LineFit> {
    let hull = collective_hull(successes.to_vec());
    if hull.len() < 3 {
        return None;
    }
    let centroid_x = successes.iter().map(|it| it.0).sum::<f64>() / successes.len() as f64;
    let centroid_y = successes.iter().map(|it| it.1).sum::<f64>() / successes.len() as f64;
    let mut best: Option<(usize, f64, LineFit)> = None;
    for idx in 0..hull.len() {
        let (a, b) = (hull[idx], hull[(idx + 1) % hull.len()]);
        if (b.0 - a.0).abs() < f64::EPSILON {
            continue;
        }
        let c1 = (b.1 - a.1) / (b.0 - a.0);
        let c0 = a.1 - c1 * a.0;
        let lower = centroid_y > c0 + c1 * centroid_x;
        let line = LineFit { lower, c0, c1 };
        // Vertical gap of a failure beyond the line (positive: excluded).
        let gap = |(x, y): (f64, f64)| {
            if lower {
                line.at(x) - y
            } else {
                y - line.at(x)
            }
        };
        if gap(current) <= 0.0 {
            continue;
        }
        let excluded: Vec<f64> = failures
            .iter()
            .chain(std::iter::once(&current))
            .map(|it| gap(*it))
            .filter(|it| *it > 0.0)
            .collect();
        let min_gap = excluded.iter().copied().fold(f64::INFINITY, f64::min);
        let better = match &best {
            None => true,
            Some((n_best, gap_best, _)) => {
                excluded.len() > *n_best || (excluded.len() == *n_best && min_gap > *gap_best)
            }
        };
        if better {
            best = Some((excluded.len(), min_gap, line));
        }
    }
    let (_, min_gap, mut line) = best?;
    let shift = min_gap / 2.0;
    line.c0 += if line.lower { -shift } else { shift };
    Some(line)
}
