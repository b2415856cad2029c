//! Collective anomalies over attribute pairs: each value is normal alone (not
//! a point anomaly and inside its TD column's range) but the pair lies
//! outside the convex hull of the TD pairs. Both axes are normalised by the
//! TD spread of their attribute so the hull test does not depend on units;
//! the score is the normalised distance from the pair to the hull, and a pair
//! closer than the attributes' resolution (normalised the same way) counts
//! as inside. A pair inside that hull is still anomalous when it lies outside
//! the hull of its nearest TD pairs (a success region that is not convex),
//! by more than the resolution and the sensing noise. At least three TD rows
//! with both values are needed.

use super::paper::spread;
use super::{sort_anomalies, Anomaly, AnomalyKind, DensityDetector, DetectionInput, Detector};
use crate::attributes::AttributeIdx;

/// Point anomalies by density, plus collective anomalies over pairs.
#[derive(Debug, Clone, Copy)]
pub struct CollectiveDetector {
    /// The point detector.
    pub point: DensityDetector,
}

impl Detector for CollectiveDetector {
    fn detect(&self, input: &DetectionInput<'_>) -> Vec<Anomaly> {
        let mut res = self.point.detect(input);
        range_anomalies(input, &mut res);
        let n_attributes = input.failed.len();
        for first in 0..n_attributes {
            for second in first + 1..n_attributes {
                if let Some(anomaly) = pair_anomaly(input, &res, first, second) {
                    res.push(anomaly);
                }
            }
        }
        sort_anomalies(&mut res);
        res
    }
}

/// The paper's value-not-in-TD test where the density cannot see it: a
/// value beyond the TD column's extreme by more than the attribute's
/// resolution is a point anomaly even when it is close to its neighbours
/// (a failure just past the last success, the edge case of a too wide
/// bound). Its score is the paper detector's, the gap relative to the TD
/// spread, which is below the density threshold, so density anomalies rank
/// first.
fn range_anomalies(input: &DetectionInput<'_>, res: &mut Vec<Anomaly>) {
    for (idx, value) in input.failed.iter().enumerate() {
        let Some(value) = *value else { continue };
        if res.iter().any(|it| it.attribute.0 == idx) {
            continue;
        }
        let Some((min, max)) = input.range(AttributeIdx(idx)) else {
            continue;
        };
        let gap = (min - value).max(value - max);
        let resolution = input.resolution[idx];
        if gap > resolution {
            // `spread` of the column.
            let scale = (max - min).max(resolution).max(f64::MIN_POSITIVE);
            res.push(Anomaly {
                attribute: AttributeIdx(idx),
                value,
                partner: None,
                score: gap / scale,
                kind: AnomalyKind::Point,
            });
        }
    }
}

fn pair_anomaly(
    input: &DetectionInput<'_>,
    point_anomalies: &[Anomaly],
    first: usize,
    second: usize,
) -> Option<Anomaly> {
    let (x, y) = (input.failed[first]?, input.failed[second]?);
    // A point anomaly beyond its TD column's range explains the failure by
    // a bound, so the pair is not tested. One inside the range (a density
    // anomaly in a gap between successes) cannot be excluded by a bound:
    // where the success region is curved, failures just outside it are
    // exactly such values, and only the pair can separate them.
    let beyond_range = |idx: usize| {
        let column = input.column(AttributeIdx(idx));
        input.failed[idx].is_some_and(|it| beyond(&column, it, input.resolution[idx]))
    };
    let is_point = |idx: usize| {
        point_anomalies
            .iter()
            .any(|it| it.attribute.0 == idx && it.kind == AnomalyKind::Point)
            && beyond_range(idx)
    };
    if is_point(first) || is_point(second) {
        return None;
    }
    let pairs: Vec<(f64, f64)> = input
        .td_rows
        .iter()
        .filter_map(|row| Some((row.get(first).copied()??, row.get(second).copied()??)))
        .collect();
    if pairs.len() < 3 {
        return None;
    }
    let xs: Vec<f64> = pairs.iter().map(|it| it.0).collect();
    let ys: Vec<f64> = pairs.iter().map(|it| it.1).collect();
    // Beyond by more than the resolution, as `range_anomalies` counts it: a
    // reading equal to the TD's extreme but for float rounding is neither a
    // point nor a collective anomaly.
    if beyond(&xs, x, input.resolution[first]) || beyond(&ys, y, input.resolution[second]) {
        return None;
    }
    let (x_min, y_min) = (
        xs.iter().copied().fold(f64::INFINITY, f64::min),
        ys.iter().copied().fold(f64::INFINITY, f64::min),
    );
    let x_scale = spread(&xs).max(f64::MIN_POSITIVE);
    let y_scale = spread(&ys).max(f64::MIN_POSITIVE);
    let normalise = |(px, py): (f64, f64)| ((px - x_min) / x_scale, (py - y_min) / y_scale);
    let hull = convex_hull(pairs.iter().copied().map(normalise).collect());
    let tolerance = (input.resolution[first] / x_scale).max(input.resolution[second] / y_scale);
    if within_noise(input, &xs, &ys, first, second) {
        return None;
    }
    let mut distance = distance_outside(&hull, normalise((x, y)));
    if distance <= tolerance {
        // Inside the hull of all successes: where the success region is
        // not convex, a failure there is still outside the hull of its
        // nearest successes. Sensing noise could carry a reading across
        // such a local edge, so the local test allows it as well.
        let noise = |idx: usize, scale: f64| input.noise.get(idx).copied().unwrap_or(0.0) / scale;
        let local_tolerance = tolerance
            .max(noise(first, x_scale))
            .max(noise(second, y_scale));
        distance = crate::learn::LOCAL_NEIGHBOURS
            .iter()
            .filter_map(|k| {
                let local = nearest_successes(&pairs, (x, y), *k);
                let local_hull = convex_hull(local.into_iter().map(normalise).collect());
                (local_hull.len() >= 3).then(|| distance_outside(&local_hull, normalise((x, y))))
            })
            .fold(0.0, f64::max);
        // Only a failure on the edge of the region: a line through that
        // local edge must separate it from every success the line's
        // interval spans (with either attribute as the master), or the
        // failure is among successes, as a small neighbourhood on one side
        // of an interior point would make it look.
        let swap = |points: &[(f64, f64)]| points.iter().map(|it| (it.1, it.0)).collect::<Vec<_>>();
        let separable = crate::learn::fit_local_line(&pairs, &[], (x, y)).is_some()
            || crate::learn::fit_local_line(&swap(&pairs), &[], (y, x)).is_some();
        if distance <= local_tolerance || !separable {
            return None;
        }
    }
    Some(Anomaly {
        attribute: AttributeIdx(first),
        value: x,
        partner: Some((AttributeIdx(second), y)),
        score: distance,
        kind: AnomalyKind::Collective,
    })
}

/// Whether one attribute of the pair carries nothing but sensing noise:
/// the standard deviation of its TD readings is at most 1.5 times the
/// sensing noise's (the margin is two of them), as for a fixed angle read
/// with 0.1 deg of scatter. Normalised by its own spread, such a
/// scatter looks like structure, and a hull over it learns lines from
/// noise (in the noisy distance experiment two such lines contradicted each
/// other at the fixed angle and refused every task); so no pair with it is
/// a collective anomaly. An attribute that really varies (the distance in
/// the angle experiment, moved by `goto`'s placement error) keeps its
/// pairs, whose failures the placement explains.
fn within_noise(
    input: &DetectionInput<'_>,
    xs: &[f64],
    ys: &[f64],
    first: usize,
    second: usize,
) -> bool {
    let noise_only = |values: &[f64], idx: usize| {
        let noise = input.noise.get(idx).copied().unwrap_or(0.0);
        noise > 0.0 && standard_deviation(values) <= 1.5 * noise / 2.0
    };
    noise_only(xs, first) || noise_only(ys, second)
}

fn standard_deviation(values: &[f64]) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    (values.iter().map(|it| (it - mean).powi(2)).sum::<f64>() / n).sqrt()
}

/// Whether `value` lies beyond the range of `values` by more than the
/// resolution (always, for no values).
fn beyond(values: &[f64], value: f64, resolution: f64) -> bool {
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    value > max + resolution || value < min - resolution
}

type Point = (f64, f64);

/// The `k` points nearest to `center`, both axes normalised by the points'
/// spread (as the hull test is), nearest first.
pub(crate) fn nearest_successes(points: &[Point], center: Point, k: usize) -> Vec<Point> {
    let xs: Vec<f64> = points.iter().map(|it| it.0).collect();
    let ys: Vec<f64> = points.iter().map(|it| it.1).collect();
    let x_scale = spread(&xs).max(f64::MIN_POSITIVE);
    let y_scale = spread(&ys).max(f64::MIN_POSITIVE);
    let key = |point: &Point| {
        ((point.0 - center.0) / x_scale).powi(2) + ((point.1 - center.1) / y_scale).powi(2)
    };
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| key(a).total_cmp(&key(b)));
    sorted.truncate(k);
    sorted
}

fn cross(o: Point, a: Point, b: Point) -> f64 {
    (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
}

/// Andrew's monotone chain; counter-clockwise, no repeated end point.
pub(crate) fn convex_hull(mut points: Vec<Point>) -> Vec<Point> {
    points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let mut lower: Vec<Point> = Vec::new();
    for point in &points {
        while lower.len() >= 2
            && cross(lower[lower.len() - 2], lower[lower.len() - 1], *point) <= 0.0
        {
            lower.pop();
        }
        lower.push(*point);
    }
    let mut upper: Vec<Point> = Vec::new();
    for point in points.iter().rev() {
        while upper.len() >= 2
            && cross(upper[upper.len() - 2], upper[upper.len() - 1], *point) <= 0.0
        {
            upper.pop();
        }
        upper.push(*point);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// 0 inside the (counter-clockwise) hull, else the distance to its boundary.
pub(crate) fn distance_outside(hull: &[Point], point: Point) -> f64 {
    match hull.len() {
        0 => f64::INFINITY,
        1 => distance(hull[0], point),
        2 => segment_distance(hull[0], hull[1], point),
        n => {
            let inside = (0..n).all(|idx| cross(hull[idx], hull[(idx + 1) % n], point) >= 0.0);
            if inside {
                0.0
            } else {
                (0..n)
                    .map(|idx| segment_distance(hull[idx], hull[(idx + 1) % n], point))
                    .fold(f64::INFINITY, f64::min)
            }
        }
    }
}

fn distance(a: Point, b: Point) -> f64 {
    ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt()
}

fn segment_distance(a: Point, b: Point, point: Point) -> f64 {
    let length_squared = (b.0 - a.0).powi(2) + (b.1 - a.1).powi(2);
    if length_squared == 0.0 {
        return distance(a, point);
    }
    let t = (((point.0 - a.0) * (b.0 - a.0) + (point.1 - a.1) * (b.1 - a.1)) / length_squared)
        .clamp(0.0, 1.0);
    distance((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)), point)
}
