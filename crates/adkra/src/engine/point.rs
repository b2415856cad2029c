//! The rules that decide whether a failure's reading is evidence against a
//! bound, pure and small so each has its own fixtures:
//!
//! - Rule "beyond every success": a bound can separate an outlier from
//!   the successes only when the outlier lies outside all of them by more
//!   than the resolution; a value inside the training data's range (a
//!   density anomaly in a gap, a noisy reading) cannot be excluded without
//!   excluding a success ([`Outlier::beyond`]). The bound to move is the
//!   tightest on the outlier's side ([`Outlier::faces`],
//!   [`Outlier::tighter`]).
//! - Rule "execution margin": the planner compares the planned value with
//!   the bound, the robot fails where it really is, and the reading is what
//!   it saw there. A failure read beyond the bound in force by at most the
//!   noise margin was planned inside it: the bound lacks the margin
//!   ([`execution_margin`]).
//! - Rule "noise margin on detection": when the successes' readings vary
//!   by no more than the noise, the planned values behind them were one
//!   value, and a reading beyond them by no more than the margin is no
//!   evidence for a bound (it would cut the bound below that one value and
//!   refuse every later task), unless rule "execution margin" applies
//!   ([`Outlier::is_evidence`]).

use crate::attributes::BoundKind;
use crate::learn;

/// Where a point anomaly lies relative to the successes' readings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Outlier {
    /// Above every success (else below every one).
    pub(super) upper: bool,
    /// How far beyond the nearest extreme success.
    pub(super) gap: f64,
}

impl Outlier {
    /// Where `value` lies against the readings `column`; `None` when it is
    /// within `resolution` of their range.
    #[cfg(test)]
    pub(super) fn beyond(column: &[f64], value: f64, resolution: f64) -> Option<Outlier> {
        let range = (!column.is_empty()).then(|| {
            (
                column.iter().copied().fold(f64::INFINITY, f64::min),
                column.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            )
        });
        Outlier::beyond_range(range, value, resolution)
    }

    /// [`Outlier::beyond`] for readings whose least and greatest are
    /// `range` (`None`: no readings).
    pub(super) fn beyond_range(
        range: Option<(f64, f64)>,
        value: f64,
        resolution: f64,
    ) -> Option<Outlier> {
        let (min, max) = range?;
        if value > max + resolution {
            Some(Outlier {
                upper: true,
                gap: value - max,
            })
        } else if value < min - resolution {
            Some(Outlier {
                upper: false,
                gap: min - value,
            })
        } else {
            None
        }
    }

    /// Whether a bound of `kind` stands on the outlier's side, so moving
    /// it can exclude the outlier.
    pub(super) fn faces(&self, kind: BoundKind) -> bool {
        match kind {
            BoundKind::Upper { .. } => self.upper,
            BoundKind::Lower { .. } => !self.upper,
            BoundKind::Equal => false,
        }
    }

    /// Whether a bound at `candidate` is tighter than one at `best` on
    /// the outlier's side.
    pub(super) fn tighter(&self, candidate: f64, best: f64) -> bool {
        if self.upper {
            candidate < best
        } else {
            candidate > best
        }
    }

    /// Rule "noise margin on detection": whether the outlier `value` is
    /// evidence against the bound (`kind`, at `bound`) given the readings
    /// `column`, the attribute's `resolution` and its `noise` margin.
    pub(super) fn is_evidence(
        &self,
        column: &[f64],
        resolution: f64,
        noise: f64,
        (kind, value, bound): (BoundKind, f64, f64),
    ) -> bool {
        let within_noise = self.gap <= resolution + noise && noise_dominated(column, noise);
        !within_noise || execution_margin(kind, value, bound, noise)
    }
}

/// Rule "execution margin": whether a failure read at `value` is beyond
/// the bound in force (`bound`) by at most the noise margin, which is not
/// zero.
pub(super) fn execution_margin(kind: BoundKind, value: f64, bound: f64, noise: f64) -> bool {
    noise > 0.0 && !learn::planner_admits(kind, value, bound) && (value - bound).abs() <= noise
}

/// Whether readings vary by no more than their noise: their standard
/// deviation at most 1.5 times the noise's (`margin` is two of them).
fn noise_dominated(column: &[f64], margin: f64) -> bool {
    if column.is_empty() || margin <= 0.0 {
        return false;
    }
    let n = column.len() as f64;
    let mean = column.iter().sum::<f64>() / n;
    let sd = (column.iter().map(|it| (it - mean).powi(2)).sum::<f64>() / n).sqrt();
    sd <= 1.5 * margin / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;

    const UPPER: BoundKind = BoundKind::Upper { strict: false };
    const LOWER_STRICT: BoundKind = BoundKind::Lower { strict: true };

    #[test]
    fn an_outlier_is_beyond_every_success_by_more_than_the_resolution() {
        let column = [2.0, 3.0, 5.0];
        assert_eq!(
            Outlier::beyond(&column, 6.0, 0.5),
            Some(Outlier {
                upper: true,
                gap: 1.0
            })
        );
        assert_eq!(
            Outlier::beyond(&column, 1.0, 0.5),
            Some(Outlier {
                upper: false,
                gap: 1.0
            })
        );
        assert_eq!(Outlier::beyond(&column, 4.0, 0.0), None, "inside the range");
        assert_eq!(
            Outlier::beyond(&column, 5.4, 0.5),
            None,
            "within the resolution"
        );
        assert_eq!(Outlier::beyond(&[], 1.0, 0.0), None, "no successes");
    }

    #[test]
    fn the_bound_to_move_faces_the_outlier_and_is_the_tightest() {
        let above = Outlier {
            upper: true,
            gap: 1.0,
        };
        assert!(above.faces(UPPER));
        assert!(!above.faces(LOWER_STRICT));
        assert!(!above.faces(BoundKind::Equal), "an equality has no side");
        assert!(above.tighter(7.0, 9.0));
        let below = Outlier {
            upper: false,
            gap: 1.0,
        };
        assert!(below.faces(LOWER_STRICT));
        assert!(below.tighter(3.0, 1.0));
    }

    #[test]
    fn a_reading_just_past_the_bound_in_force_is_an_execution_margin() {
        assert!(execution_margin(UPPER, 10.05, 10.0, 0.1));
        assert!(
            !execution_margin(UPPER, 10.2, 10.0, 0.1),
            "farther than the margin"
        );
        assert!(
            !execution_margin(UPPER, 9.95, 10.0, 0.1),
            "the planner admits it"
        );
        assert!(
            !execution_margin(UPPER, 10.05, 10.0, 0.0),
            "no noise, no margin"
        );
        assert!(
            execution_margin(LOWER_STRICT, 1.0, 1.0, 0.1),
            "a strict bound excludes its own value"
        );
    }

    #[test]
    fn a_reading_within_the_noise_of_constant_successes_is_no_evidence() {
        // Successes all read one planned value, with noise 0.1 each way.
        let constant = [5.0, 5.05, 4.95, 5.02, 4.98];
        let just_above = Outlier::beyond(&constant, 5.12, 0.0).unwrap();
        let bound = (UPPER, 5.12, 6.0);
        assert!(!just_above.is_evidence(&constant, 0.0, 0.1, bound));
        // The same reading when successes really vary is evidence.
        let varied = [1.0, 2.5, 4.0, 5.05];
        let outlier = Outlier::beyond(&varied, 5.12, 0.0).unwrap();
        assert!(outlier.is_evidence(&varied, 0.0, 0.1, bound));
        // Far beyond the noise, evidence either way.
        let far = Outlier::beyond(&constant, 5.5, 0.0).unwrap();
        assert!(far.is_evidence(&constant, 0.0, 0.1, (UPPER, 5.5, 6.0)));
        // Just past the bound in force: rule "execution margin" wins.
        assert!(just_above.is_evidence(&constant, 0.0, 0.1, (UPPER, 5.12, 5.1)));
    }
}
