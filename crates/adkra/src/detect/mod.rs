//! Anomaly detection (the paper's Algorithm 2 and two alternatives).
//!
//! A detector compares the failed execution's attribute values (FD) with the
//! training data (TD, the successful executions of the same action) and
//! reports the values that look unlike the successes:
//!
//! | detector | reports | "normal" means |
//! |---|---|---|
//! | [`PaperDetector`] | point anomalies | some TD value equals it within the attribute's resolution |
//! | [`DensityDetector`] | point anomalies | its mean distance to the k nearest TD values is at most `threshold` times the TD's own typical k-NN distance |
//! | [`CollectiveDetector`] | point anomalies as `density`, plus collective ones | the pair of values lies in the convex hull of the TD pairs, and in the hull of its nearest TD pairs |
//!
//! Scores grow with how unusual the value is; they order anomalies for the
//! refinement rules and are not comparable across detectors.

mod collective;
mod density;
mod paper;

pub use collective::CollectiveDetector;
pub use density::DensityDetector;
pub(crate) use density::TdColumn;
pub use paper::PaperDetector;

/// The convex hull (counter-clockwise) of points, shared with the linear learner.
pub(crate) fn collective_hull(points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    collective::convex_hull(points)
}

/// The `k` points nearest to `center` as the collective detector measures
/// (axes normalised by the points' spread), shared with the local line fit.
pub(crate) fn nearest_successes(
    points: &[(f64, f64)],
    center: (f64, f64),
    k: usize,
) -> Vec<(f64, f64)> {
    collective::nearest_successes(points, center, k)
}

use std::borrow::Cow;

use serde::Serialize;

use crate::attributes::AttributeIdx;
use crate::config::{Config, DetectorKind};

/// A single unusual value, or an unusual combination of two.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum AnomalyKind {
    /// One attribute's value is unlike the TD.
    Point,
    /// Each value is normal alone; the pair is not.
    Collective,
}

/// One detected anomaly.
#[derive(Debug, Clone, PartialEq)]
pub struct Anomaly {
    /// The anomalous attribute (for a collective anomaly, the first of the pair).
    pub attribute: AttributeIdx,
    /// Its value in the failed execution.
    pub value: f64,
    /// For a collective anomaly, the other attribute of the pair and its value.
    pub(crate) partner: Option<(AttributeIdx, f64)>,
    /// How unusual (detector-specific; larger is more unusual).
    pub score: f64,
    /// Point or collective.
    pub kind: AnomalyKind,
}

/// What a detector looks at.
#[derive(Debug, Clone, Copy)]
pub struct DetectionInput<'a> {
    /// TD rows: one per success, a value per attribute (`None`: not observed).
    pub(crate) td_rows: &'a [Vec<Option<f64>>],
    /// The caller's columns of `td_rows`, per attribute, kept up to date as
    /// successes arrive (empty: none; each detector then builds its own).
    pub(crate) kept: &'a [TdColumn],
    /// The failed execution's values, per attribute.
    pub failed: &'a [Option<f64>],
    /// Resolution per attribute.
    pub resolution: &'a [f64],
    /// The readings' sensing noise margin per attribute (empty: none). A
    /// failed pair that this noise could move into the TD hull is not a
    /// collective anomaly.
    pub noise: &'a [f64],
}

impl DetectionInput<'_> {
    /// The TD values of one attribute.
    pub fn column(&self, attribute: AttributeIdx) -> Cow<'_, [f64]> {
        if let Some(kept) = self.kept.get(attribute.0) {
            return Cow::Borrowed(kept.values());
        }
        Cow::Owned(
            self.td_rows
                .iter()
                .filter_map(|row| row.get(attribute.0).copied().flatten())
                .collect(),
        )
    }

    /// The least and greatest TD value of one attribute (`None`: no
    /// values), as folding [`DetectionInput::column`] with `f64::min` and
    /// `f64::max` gives them, but from the kept column's sorted members
    /// when there is one: a scan of every success per failure made a long
    /// refine quadratic.
    pub(crate) fn range(&self, attribute: AttributeIdx) -> Option<(f64, f64)> {
        if let Some(kept) = self.kept.get(attribute.0) {
            if kept.len() == 0 {
                return None;
            }
            // Only NaNs: the folds' starting values.
            return Some((
                kept.min().unwrap_or(f64::INFINITY),
                kept.max().unwrap_or(f64::NEG_INFINITY),
            ));
        }
        let column = self.column(attribute);
        (!column.is_empty()).then(|| {
            (
                column.iter().copied().fold(f64::INFINITY, f64::min),
                column.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            )
        })
    }
}

/// An anomaly detector.
pub trait Detector {
    /// The anomalies of the failed execution, most unusual first.
    fn detect(&self, input: &DetectionInput<'_>) -> Vec<Anomaly>;
}

/// The detector a configuration selects.
pub fn detector(config: &Config) -> Box<dyn Detector> {
    match config.detector {
        DetectorKind::Paper => Box::new(PaperDetector),
        DetectorKind::Density => Box::new(DensityDetector::from_config(config)),
        DetectorKind::Collective => Box::new(CollectiveDetector {
            point: DensityDetector::from_config(config),
        }),
    }
}

/// Sorts most unusual first, ties by attribute index.
pub(crate) fn sort_anomalies(anomalies: &mut [Anomaly]) {
    anomalies.sort_by(|a, b| {
        b.score
            .total_cmp(&a.score)
            .then(a.attribute.cmp(&b.attribute))
    });
}

#[cfg(test)]
mod tests;
