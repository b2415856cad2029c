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
//!
//! A failure inside the convex hull of the successes (the success region is
//! not convex there) has no such line. [`fit_local_line`] then separates it
//! from its neighbourhood only: the line through an edge of the hull of its
//! nearest successes, restricted to an interval of the master (a
//! precondition `(imply (and (>= x lo) (<= x hi)) (> y line))`), so the
//! successes elsewhere, which the line would cut, are not its business.

use crate::detect::{collective_hull, nearest_successes};

/// `y > c0 + c1 * x` (`lower`) or `y < c0 + c1 * x`, everywhere or only
/// for `x` in `range`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineFit {
    /// Whether the line is a lower limit of `y`.
    pub lower: bool,
    /// Intercept.
    pub c0: f64,
    /// Slope.
    pub c1: f64,
    /// The closed interval of `x` the line holds on (`None`: every `x`).
    pub range: Option<(f64, f64)>,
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
    pub(crate) fn shift_by_noise(&mut self, margin_x: f64, margin_y: f64) {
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

    #[cfg(test)]
    /// The distance between two parallel lines of this slope whose
    /// intercepts differ by `delta_c0`, measured along their normal.
    pub(crate) fn normal_distance(&self, delta_c0: f64) -> f64 {
        delta_c0.abs() / (1.0 + self.c1 * self.c1).sqrt()
    }

    /// Whether `(x, y)` satisfies the learned constraint.
    pub fn admits(&self, x: f64, y: f64) -> bool {
        if self.range.is_some_and(|(lo, hi)| x < lo || x > hi) {
            return true;
        }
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
    let mut best: Option<(usize, f64, LineFit)> = None;
    for (line, _) in hull_edge_lines(successes) {
        let gap = |point: (f64, f64)| line.gap(point);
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

/// How many of the nearest successes make a failure's neighbourhood for
/// [`fit_local_line`] and the collective detector's local test, largest
/// first: the larger the neighbourhood, the longer the edge a line follows;
/// the smaller, the less of the region's curvature lies between its
/// successes (a failure inside the hull of its 8 nearest successes may lie
/// outside that of its 4 nearest).
pub const LOCAL_NEIGHBOURS: [usize; 3] = [8, 6, 4];

/// A line restricted to an interval of `x` that excludes `current`, a
/// failure inside the hull of all successes, and admits every success in
/// its interval; `None` when its neighbourhood does not separate it.
///
/// The candidates are the non-vertical edges of the hull of the
/// [`LOCAL_NEIGHBOURS`] successes nearest to `current` (both axes
/// normalised by the successes' spread) that have the failure outside.
/// Each is moved halfway towards the failure, like [`fit_line`]'s, and
/// holds on the `x` interval its end points and the failure span, widened
/// over the successes next along `x` for as long as it admits them and
/// stopped halfway to the first one it would exclude. The candidate whose
/// interval excludes the most recorded failures wins (ties: the larger gap
/// to `current`). The largest neighbourhood that yields a line is used.
pub fn fit_local_line(
    successes: &[(f64, f64)],
    failures: &[(f64, f64)],
    current: (f64, f64),
) -> Option<LineFit> {
    LOCAL_NEIGHBOURS
        .iter()
        .find_map(|k| fit_in_neighbourhood(successes, failures, current, *k))
}

/// Rule "bracketing line", with exact readings the last resort after
/// [`fit_local_line`] (the detector's separability test does not use it:
/// between columns of successes most interior points would pass): where
/// the region bends so that the failure lies inside the hull of even its
/// four nearest successes, the line through two successes on either side
/// of it along the master, holding between them (widened as a local
/// line's), when it has the failure beyond it and every success between
/// them on its other side (noise-free seed 40 of the group experiment:
/// a failure at 21.8 cm, -5.4 deg between successes at 21.4 cm, -2.6 deg
/// and 22.3 cm, -4.2 deg, planned again in the repeat pass). Of such
/// lines, the one excluding the most recorded failures, then the one with
/// the larger gap to the failure.
pub fn fit_bracketed_line(
    successes: &[(f64, f64)],
    failures: &[(f64, f64)],
    current: (f64, f64),
) -> Option<LineFit> {
    let mut by_x: Vec<(f64, f64)> = successes.to_vec();
    by_x.sort_by(|a, b| a.0.total_cmp(&b.0));
    let left: Vec<&(f64, f64)> = by_x.iter().filter(|it| it.0 < current.0 - COLUMN).collect();
    let right: Vec<&(f64, f64)> = by_x.iter().filter(|it| it.0 > current.0 + COLUMN).collect();
    let mut best: Option<(usize, f64, LineFit)> = None;
    for a in &left {
        for b in &right {
            let c1 = (b.1 - a.1) / (b.0 - a.0);
            let c0 = a.1 - c1 * a.0;
            let on_line = c0 + c1 * current.0;
            let lower = current.1 < on_line;
            let mut line = LineFit {
                lower,
                c0,
                c1,
                range: None,
            };
            let gap = line.gap(current);
            if gap <= 0.0 {
                continue;
            }
            line.c0 += if lower { -gap / 2.0 } else { gap / 2.0 };
            let Some(range) = widest_range(&line, &by_x, [a.0, b.0, current.0]) else {
                continue;
            };
            line.range = Some(range);
            let excluded = failures
                .iter()
                .chain(std::iter::once(&current))
                .filter(|(x, y)| !line.admits(*x, *y))
                .count();
            let better = match &best {
                None => true,
                Some((n_best, gap_best, _)) => {
                    excluded > *n_best || (excluded == *n_best && gap > *gap_best)
                }
            };
            if better {
                best = Some((excluded, gap, line));
            }
        }
    }
    best.map(|(_, _, line)| line)
}

fn fit_in_neighbourhood(
    successes: &[(f64, f64)],
    failures: &[(f64, f64)],
    current: (f64, f64),
    k: usize,
) -> Option<LineFit> {
    let local = nearest_successes(successes, current, k);
    let mut by_x: Vec<(f64, f64)> = successes.to_vec();
    by_x.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut best: Option<(usize, f64, LineFit)> = None;
    for (mut line, (a, b)) in hull_edge_lines(&local) {
        let lower = line.lower;
        let gap = line.gap(current);
        if gap <= 0.0 {
            continue;
        }
        line.c0 += if lower { -gap / 2.0 } else { gap / 2.0 };
        let Some(range) = widest_range(&line, &by_x, [a.0, b.0, current.0]) else {
            continue;
        };
        line.range = Some(range);
        let excluded = failures
            .iter()
            .chain(std::iter::once(&current))
            .filter(|(x, y)| !line.admits(*x, *y))
            .count();
        let better = match &best {
            None => true,
            Some((n_best, gap_best, _)) => {
                excluded > *n_best || (excluded == *n_best && gap > *gap_best)
            }
        };
        if better {
            best = Some((excluded, gap, line));
        }
    }
    best.map(|(_, _, line)| line)
}

type Point = (f64, f64);

/// Master values closer than this are one column of successes (learned
/// coefficients are rounded to six decimals).
const COLUMN: f64 = 1e-5;

/// The line through each non-vertical edge of the points' convex hull,
/// with the edge's end points, as a limit on the side away from the
/// points' centroid (a lower limit when the centroid is above it); none
/// when the hull has fewer than three corners.
fn hull_edge_lines(points: &[Point]) -> Vec<(LineFit, (Point, Point))> {
    let hull = collective_hull(points.to_vec());
    if hull.len() < 3 {
        return Vec::new();
    }
    let centroid_x = points.iter().map(|it| it.0).sum::<f64>() / points.len() as f64;
    let centroid_y = points.iter().map(|it| it.1).sum::<f64>() / points.len() as f64;
    (0..hull.len())
        .filter_map(|idx| {
            let (a, b) = (hull[idx], hull[(idx + 1) % hull.len()]);
            if (b.0 - a.0).abs() < f64::EPSILON {
                return None;
            }
            let c1 = (b.1 - a.1) / (b.0 - a.0);
            let c0 = a.1 - c1 * a.0;
            let line = LineFit {
                lower: centroid_y > c0 + c1 * centroid_x,
                c0,
                c1,
                range: None,
            };
            Some((line, (a, b)))
        })
        .collect()
}

impl LineFit {
    /// How far `(x, y)` is beyond the unrestricted line, along `y`
    /// (positive: excluded).
    fn gap(&self, (x, y): (f64, f64)) -> f64 {
        if self.lower {
            self.at(x) - y
        } else {
            y - self.at(x)
        }
    }
}

/// The interval of `x` around `core` (whose span it contains) on which
/// `line` admits every success, widened over the successes' distinct `x`
/// values in turn and ending halfway to the first one where it would
/// exclude a success; `None` when a success inside the core span is
/// excluded.
fn widest_range(line: &LineFit, by_x: &[(f64, f64)], core: [f64; 3]) -> Option<(f64, f64)> {
    let lo = core.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = core.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let excluded = |point: &(f64, f64)| line.gap(*point) >= 0.0;
    if by_x
        .iter()
        .any(|it| (lo..=hi).contains(&it.0) && excluded(it))
    {
        return None;
    }
    // `by_x` is sorted by x; a column excludes if any of its successes does.
    // Readings of one value differ in their last bits (19.9 and
    // 19.900000000000002 in noise-free seed 9 of the collective
    // experiment): halfway between two such columns is no gap, and the
    // interval, rounded to six decimals, took in the column it was to stop
    // before. Values within `COLUMN` of each other are one column.
    let same_column = |a: f64, b: f64| (a - b).abs() <= COLUMN;
    let widen = |start: f64, column_xs: &mut dyn Iterator<Item = f64>| {
        let mut end = start;
        for x in column_xs {
            let cut = by_x.iter().any(|it| same_column(it.0, x) && excluded(it));
            if cut {
                return (end + x) / 2.0;
            }
            end = x;
        }
        end
    };
    let mut xs: Vec<f64> = by_x.iter().map(|it| it.0).collect();
    xs.dedup_by(|b, a| same_column(*a, *b));
    let range_lo = widen(lo, &mut xs.iter().rev().copied().filter(|it| *it < lo));
    let range_hi = widen(hi, &mut xs.iter().copied().filter(|it| *it > hi));
    Some((range_lo, range_hi))
}
