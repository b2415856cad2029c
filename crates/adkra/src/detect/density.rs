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
    pub threshold: f64,
}

impl DensityDetector {
    /// The detector with the configuration's parameters.
    pub fn from_config(config: &Config) -> DensityDetector {
        DensityDetector {
            k: config.density_k,
            threshold: config.density_threshold,
        }
    }

    /// The score of `value` against `column` (non-empty).
    pub fn score(&self, column: &[f64], value: f64, resolution: f64) -> f64 {
        let k = self.k.min(column.len()).max(1);
        let distance = mean_knn_distance(column, value, k, None);
        let scale = if column.len() < 2 {
            0.0
        } else {
            let k_self = self.k.min(column.len() - 1).max(1);
            column
                .iter()
                .enumerate()
                .map(|(idx, it)| mean_knn_distance(column, *it, k_self, Some(idx)))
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

fn mean_knn_distance(column: &[f64], value: f64, k: usize, skip: Option<usize>) -> f64 {
    let mut distances: Vec<f64> = column
        .iter()
        .enumerate()
        .filter(|(idx, _)| Some(*idx) != skip)
        .map(|(_, it)| (it - value).abs())
        .collect();
    distances.sort_by(f64::total_cmp);
    let k = k.min(distances.len());
    if k == 0 {
        return 0.0;
    }
    distances[..k].iter().sum::<f64>() / k as f64
}
