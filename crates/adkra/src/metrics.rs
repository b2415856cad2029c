//! Detection metrics exactly as the paper's Table 1.
//!
//! Each failure observation is exactly one of:
//! - **TP**: the cause was found (what ADKRA reported contains a true cause);
//! - **FN**: the cause was missed (nothing was reported);
//! - **FP**: something else was reported; `FP = Obs - TP - FN`.
//!
//! Then Precision = TP/(TP+FP), Accuracy = TP/Obs, FNR = FN/(TP+FN) and
//! TPR = TP/(TP+FN). (These reproduce the paper's rows; its "Collective
//! (Group)" TPR of 27.7% is a typo for 72.7% = 24/33.)

use std::collections::BTreeSet;

use serde::Serialize;

/// One failure observation: what ADKRA blamed and what was really wrong.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct FailureObservation {
    /// The detected (or refined) attributes.
    pub found: BTreeSet<String>,
    /// The true causes.
    pub causes: BTreeSet<String>,
}

/// The counts and rates of Table 1. A rate whose denominator is 0 is `None`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DetectionMetrics {
    /// Failure observations.
    pub observations: u64,
    /// Causes found.
    pub true_positives: u64,
    /// Causes missed.
    pub false_negatives: u64,
    /// Wrong attribute blamed.
    pub false_positives: u64,
    /// TP / (TP + FP).
    pub precision: Option<f64>,
    /// TP / Obs.
    pub accuracy: Option<f64>,
    /// FN / (TP + FN).
    pub false_negative_rate: Option<f64>,
    /// TP / (TP + FN).
    pub true_positive_rate: Option<f64>,
}

impl DetectionMetrics {
    /// Metrics from the three counts of the paper's table.
    pub fn from_counts(
        observations: u64,
        true_positives: u64,
        false_negatives: u64,
    ) -> DetectionMetrics {
        let false_positives = observations.saturating_sub(true_positives + false_negatives);
        let ratio = |numerator: u64, denominator: u64| {
            (denominator > 0).then(|| numerator as f64 / denominator as f64)
        };
        DetectionMetrics {
            observations,
            true_positives,
            false_negatives,
            false_positives,
            precision: ratio(true_positives, true_positives + false_positives),
            accuracy: ratio(true_positives, observations),
            false_negative_rate: ratio(false_negatives, true_positives + false_negatives),
            true_positive_rate: ratio(true_positives, true_positives + false_negatives),
        }
    }
}

/// Table 1 over failure observations.
pub fn detection_metrics(observations: &[FailureObservation]) -> DetectionMetrics {
    let mut true_positives = 0;
    let mut false_negatives = 0;
    for observation in observations {
        if observation
            .found
            .intersection(&observation.causes)
            .next()
            .is_some()
        {
            true_positives += 1;
        } else if observation.found.is_empty() {
            false_negatives += 1;
        }
    }
    DetectionMetrics::from_counts(observations.len() as u64, true_positives, false_negatives)
}

/// Which attributes of a failure count as "found".
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Found {
    /// Every attribute the detector reported.
    Detected,
    /// The attribute the refinement rule picked (refined or rejected).
    Refined,
}

/// Per failed execution in `events` (in order), the attributes found: the
/// input [`detection_metrics`] needs, once the caller adds the true causes.
/// A failure with no `Detected` event (empty training data) found nothing.
pub fn found_per_failure(
    events: &[crate::Event],
    found: Found,
) -> Vec<(Option<i64>, BTreeSet<String>)> {
    use crate::Event;
    let mut res: Vec<(Option<i64>, BTreeSet<String>)> = Vec::new();
    for event in events {
        match event {
            Event::Detected {
                execution,
                anomalies,
                ..
            } => {
                // A collective anomaly blames the pair: the relationship of
                // its two attributes is what is wrong, so both are found (a
                // failure whose true cause is the angle alone is a TP for
                // the pair (distance, angle), not an FP on the distance).
                let attributes = match found {
                    Found::Detected => anomalies
                        .iter()
                        .flat_map(|it| {
                            std::iter::once(it.attribute.clone())
                                .chain(it.partner.iter().map(|(partner, _)| partner.clone()))
                        })
                        .collect(),
                    Found::Refined => BTreeSet::new(),
                };
                res.push((*execution, attributes));
            }
            Event::NotRefined {
                execution, reason, ..
            } if reason.contains("training data is empty") => {
                res.push((*execution, BTreeSet::new()));
            }
            Event::Refinement(report) if found == Found::Refined => {
                if let Some((execution, attributes)) = res.last_mut() {
                    if *execution == report.execution
                        && report.status != crate::store::RefinementStatus::Confirmed
                        && !report.reason.starts_with("rejected: reverted")
                    {
                        attributes.insert(report.attribute.clone());
                    }
                }
            }
            _ => {}
        }
    }
    res
}

#[cfg(test)]
mod tests {
    use super::*;

    fn percent(value: Option<f64>) -> String {
        format!("{:.1}", value.unwrap() * 100.0)
    }

    #[test]
    fn reproduces_the_papers_table_1() {
        // (Obs, TP, FN) -> (precision, accuracy, FNR, TPR) as printed.
        let rows = [
            ((65, 61, 2), ["96.8", "93.8", "3.2", "96.8"]),
            ((34, 15, 2), ["46.9", "44.1", "11.8", "88.2"]),
            ((39, 25, 7), ["78.1", "64.1", "21.9", "78.1"]),
            ((36, 24, 9), ["88.9", "66.7", "27.3", "72.7"]),
        ];
        for ((observations, true_positives, false_negatives), expected) in rows {
            let metrics =
                DetectionMetrics::from_counts(observations, true_positives, false_negatives);
            let got = [
                percent(metrics.precision),
                percent(metrics.accuracy),
                percent(metrics.false_negative_rate),
                percent(metrics.true_positive_rate),
            ];
            assert_eq!(
                got, expected,
                "row {observations} {true_positives} {false_negatives}"
            );
        }
    }

    #[test]
    fn found_attributes_come_from_the_events() {
        use crate::detect::AnomalyKind;
        use crate::engine::{AnomalyReport, Event};
        let anomaly = |attribute: &str| AnomalyReport {
            attribute: attribute.into(),
            value: 1.0,
            partner: None,
            score: 1.0,
            kind: AnomalyKind::Point,
        };
        let events = [
            Event::Detected {
                execution: Some(3),
                action: "grip".into(),
                anomalies: vec![anomaly("(d)"), anomaly("(a)")],
            },
            Event::NotRefined {
                execution: Some(3),
                action: "grip".into(),
                reason: "no anomalous attribute has a bound on the side of its outlier".into(),
            },
        ];
        let detected = found_per_failure(&events, Found::Detected);
        assert_eq!(detected.len(), 1);
        assert_eq!(detected[0].1.len(), 2);
        let refined = found_per_failure(&events, Found::Refined);
        assert_eq!(refined, [(Some(3), BTreeSet::new())]);
    }

    #[test]
    fn a_collective_anomaly_finds_both_attributes_of_its_pair() {
        use crate::detect::AnomalyKind;
        use crate::engine::{AnomalyReport, Event};
        let events = [Event::Detected {
            execution: Some(4),
            action: "grip".into(),
            anomalies: vec![AnomalyReport {
                attribute: "(d)".into(),
                value: 20.5,
                partner: Some(("(a)".into(), -10.8)),
                score: 0.1,
                kind: AnomalyKind::Collective,
            }],
        }];
        let detected = found_per_failure(&events, Found::Detected);
        let expected: BTreeSet<String> = ["(a)".to_string(), "(d)".to_string()].into();
        assert_eq!(detected, [(Some(4), expected.clone())]);
        // The angle alone was the cause: the pair found it.
        let metrics = detection_metrics(&[FailureObservation {
            found: expected,
            causes: ["(a)".to_string()].into(),
        }]);
        assert_eq!(metrics.true_positives, 1);
    }

    #[test]
    fn classifies_each_observation_once() {
        let set = |items: &[&str]| {
            items
                .iter()
                .map(|it| it.to_string())
                .collect::<BTreeSet<_>>()
        };
        let observations = [
            FailureObservation {
                found: set(&["d"]),
                causes: set(&["d"]),
            },
            FailureObservation {
                found: set(&["a", "d"]),
                causes: set(&["d"]),
            },
            FailureObservation {
                found: set(&[]),
                causes: set(&["d"]),
            },
            FailureObservation {
                found: set(&["a"]),
                causes: set(&["d"]),
            },
        ];
        let metrics = detection_metrics(&observations);
        assert_eq!(
            (
                metrics.true_positives,
                metrics.false_negatives,
                metrics.false_positives
            ),
            (2, 1, 1)
        );
        assert_eq!(metrics.precision, Some(2.0 / 3.0));
        assert_eq!(metrics.accuracy, Some(0.5));
        let empty = detection_metrics(&[]);
        assert_eq!(empty.precision, None);
    }
}
