//! The paper's Algorithm 2: an attribute is anomalous when no TD row has the
//! same value. Sensed values are real numbers, so "the same" is "within the
//! attribute's resolution" ([`crate::config::Config::resolution`]).

use super::{sort_anomalies, Anomaly, AnomalyKind, DetectionInput, Detector};
use crate::attributes::AttributeIdx;

/// Value-not-in-TD.
#[derive(Debug, Clone, Copy, Default)]
pub struct PaperDetector;

impl Detector for PaperDetector {
    fn detect(&self, input: &DetectionInput<'_>) -> Vec<Anomaly> {
        let mut res = Vec::new();
        for (attribute_idx, value) in input.failed.iter().enumerate() {
            let Some(value) = *value else { continue };
            let attribute = AttributeIdx(attribute_idx);
            let column = input.column(attribute);
            if column.is_empty() {
                continue;
            }
            let resolution = input.resolution[attribute_idx];
            let nearest = column
                .iter()
                .map(|it| (it - value).abs())
                .fold(f64::INFINITY, f64::min);
            if nearest > resolution {
                // Score: the gap to the nearest success relative to the TD's spread.
                let spread = spread(&column).max(resolution).max(f64::MIN_POSITIVE);
                res.push(Anomaly {
                    attribute,
                    value,
                    partner: None,
                    score: nearest / spread,
                    kind: AnomalyKind::Point,
                });
            }
        }
        sort_anomalies(&mut res);
        res
    }
}

/// Max minus min.
pub(crate) fn spread(values: &[f64]) -> f64 {
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if values.is_empty() {
        0.0
    } else {
        max - min
    }
}
