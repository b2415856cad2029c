//! k-nearest-neighbour density over one TD column.
//!
//! The score of a value is its mean distance to its `k` nearest TD values,
//! divided by the TD's own scale: the mean, over TD points, of each point's
//! mean distance to its `k` nearest *other* TD points (floored by the
//! attribute's resolution and by a thousandth of the TD spread, so a column of
//! repeated integers does not make every new value infinitely far). A value
//! is anomalous when its score exceeds `threshold` (default 3).
//!
//! Because the score averages over `k` neighbours (default 3), one or two
//! noisy successes next to a failing value do not make it look normal, which
//! the paper's exact test cannot offer.

use super::paper::spread;
use super::{sort_anomalies, Anomaly, AnomalyKind, DetectionInput, Detector};
use crate::attributes::AttributeIdx;
use crate::config::Config;

/// k-NN distance detector.
#[derive(Debug, Clone, Copy)]
pub struct DensityDetector {
    /// Neighbours.
    pub k: usize,
    /// Score threshold.
    pub(crate) threshold: f64,
}

impl DensityDetector {
    /// The detector with the configuration's parameters.
    pub(crate) fn from_config(config: &Config) -> DensityDetector {
        DensityDetector {
            k: config.density_k,
            threshold: config.density_threshold,
        }
    }

    /// The score of `value` against `column` (non-empty).
    pub fn score(&self, column: &[f64], value: f64, resolution: f64) -> f64 {
        let sorted = SortedColumn::new(column);
        let k = self.k.min(column.len()).max(1);
        let distance = sorted.mean_knn_distance(value, k);
        let scale = if column.len() < 2 {
            0.0
        } else {
            let k_self = self.k.min(column.len() - 1).max(1);
            // In the column's own order, so the sum is the same to the bit
            // whatever the sorting did with ties.
            (0..column.len())
                .map(|idx| sorted.mean_knn_distance_of_member(idx, k_self))
                .sum::<f64>()
                / column.len() as f64
        };
        let floor = resolution
            .max(spread(column) / 1000.0)
            .max(f64::MIN_POSITIVE);
        distance / scale.max(floor)
    }
}

impl Detector for DensityDetector {
    fn detect(&self, input: &DetectionInput<'_>) -> Vec<Anomaly> {
        let mut res = Vec::new();
        for (attribute_idx, value) in input.failed.iter().enumerate() {
            let Some(value) = *value else { continue };
            let attribute = AttributeIdx(attribute_idx);
            let column = input.column(attribute);
            if column.is_empty() {
                continue;
            }
            // A value inside the successes' range and closer to one of them
            // than the sensing noise cannot be told from that success's
            // reading: the noise, not the value, made the gap.
            let noise = input.noise.get(attribute_idx).copied().unwrap_or(0.0);
            if noise > 0.0 && within_noise_of_a_success(&column, value, noise) {
                continue;
            }
            let score = self.score(&column, value, input.resolution[attribute_idx]);
            if score > self.threshold {
                res.push(Anomaly {
                    attribute,
                    value,
                    partner: None,
                    score,
                    kind: AnomalyKind::Point,
                });
            }
        }
        sort_anomalies(&mut res);
        res
    }
}

fn within_noise_of_a_success(column: &[f64], value: f64, noise: f64) -> bool {
    let min = column.iter().copied().fold(f64::INFINITY, f64::min);
    let max = column.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (min..=max).contains(&value) && column.iter().any(|it| (it - value).abs() <= noise)
}

/// A TD column sorted once, so a value's `k` nearest members are a window
/// around its place: a score is O(n log n), not O(n^2 log n) (a store of
/// thousands of executions scores every failure against every success).
struct SortedColumn {
    values: Vec<f64>,
    /// Where each member of the column (by its index there) sits in `values`.
    rank: Vec<usize>,
}

impl SortedColumn {
    fn new(column: &[f64]) -> SortedColumn {
        let mut order: Vec<usize> = (0..column.len()).collect();
        order.sort_by(|a, b| column[*a].total_cmp(&column[*b]));
        let mut rank = vec![0; column.len()];
        for (position, idx) in order.iter().enumerate() {
            rank[*idx] = position;
        }
        SortedColumn {
            values: order.iter().map(|idx| column[*idx]).collect(),
            rank,
        }
    }

    /// The mean distance from `value` to its `k` nearest members.
    fn mean_knn_distance(&self, value: f64, k: usize) -> f64 {
        let right = self
            .values
            .partition_point(|it| it.total_cmp(&value).is_lt());
        self.mean_of_nearest(value, right, right, k)
    }

    /// The mean distance from member `idx` to its `k` nearest other members.
    fn mean_knn_distance_of_member(&self, idx: usize, k: usize) -> f64 {
        let position = self.rank[idx];
        self.mean_of_nearest(self.values[position], position, position + 1, k)
    }

    /// The `k` smallest distances to `value` among the members below `left`
    /// and from `right` up, taken nearest first (the order a full sort of
    /// the distances gives, so the sum is the same).
    fn mean_of_nearest(&self, value: f64, left: usize, right: usize, k: usize) -> f64 {
        let k = k.min(left + self.values.len() - right);
        if k == 0 {
            return 0.0;
        }
        let (mut below, mut above) = (left, right);
        let mut sum = 0.0;
        for _ in 0..k {
            let down = below
                .checked_sub(1)
                .map(|it| (value - self.values[it]).abs());
            let up = self.values.get(above).map(|it| (it - value).abs());
            match (down, up) {
                (Some(down), Some(up)) if down <= up => {
                    sum += down;
                    below -= 1;
                }
                (_, Some(up)) => {
                    sum += up;
                    above += 1;
                }
                (Some(down), None) => {
                    sum += down;
                    below -= 1;
                }
                (None, None) => break,
            }
        }
        sum / k as f64
    }
}

#[cfg(test)]
mod tests {
    use super::SortedColumn;

    /// The window gives what sorting every distance gives, to the bit,
    /// ties and repeated values included.
    #[test]
    fn nearest_members_match_a_full_sort() {
        let column = [20.0, 16.0, 21.5, 16.0, 18.25, 23.0, 19.0, 16.0, 22.1, 17.3];
        let sorted = SortedColumn::new(&column);
        let reference = |value: f64, k: usize, skip: Option<usize>| {
            let mut distances: Vec<f64> = column
                .iter()
                .enumerate()
                .filter(|(idx, _)| Some(*idx) != skip)
                .map(|(_, it)| (it - value).abs())
                .collect();
            distances.sort_by(f64::total_cmp);
            let k = k.min(distances.len());
            distances[..k].iter().sum::<f64>() / k as f64
        };
        for k in 1..=column.len() {
            for value in [15.0, 16.0, 17.0, 18.25, 19.9, 23.0, 30.0] {
                assert_eq!(
                    sorted.mean_knn_distance(value, k).to_bits(),
                    reference(value, k, None).to_bits(),
                    "value {value}, k {k}"
                );
            }
            for idx in 0..column.len() {
                let k = k.min(column.len() - 1);
                assert_eq!(
                    sorted.mean_knn_distance_of_member(idx, k).to_bits(),
                    reference(column[idx], k, Some(idx)).to_bits(),
                    "member {idx}, k {k}"
                );
            }
        }
    }
}
