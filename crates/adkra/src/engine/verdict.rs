//! The rules that judge a success against refined knowledge, pure and
//! small so each has its own fixtures:
//!
//! - Rule "confirm or reject": a temporary refinement is confirmed by the
//!   next success of its action that it admits and rejected by one it
//!   excludes ([`PendingCheck::admits`]).
//! - Rule "widen, never reset": a success that a refined bound excludes by
//!   more than the resolution moves the bound just far enough to admit it,
//!   never back past the input value ([`Contradiction`]).

use crate::attributes::{AttributeId, BoundKind};
use crate::learn::LineFit;

/// What a temporary refinement must admit to be confirmed.
#[derive(Debug, Clone)]
pub(super) enum PendingCheck {
    Bound {
        kind: BoundKind,
        bound: f64,
        resolution: f64,
    },
    Line {
        master: AttributeId,
        fit: LineFit,
        /// How far the noise margin moved the line (along the slave): a
        /// success that far beyond it was planned inside it.
        slack: f64,
    },
}

impl PendingCheck {
    /// The line's master attribute, whose value [`PendingCheck::admits`]
    /// needs; a bound has none.
    pub(super) fn master(&self) -> Option<AttributeId> {
        match self {
            PendingCheck::Line { master, .. } => Some(*master),
            PendingCheck::Bound { .. } => None,
        }
    }

    /// Whether a success with `value` (the refined attribute, or the
    /// line's slave) admits the refinement. `master` is the line's master
    /// value; `None` when a line is judged without one, which decides
    /// nothing. A bound admits within its resolution, a line without its
    /// noise slack: a success planned inside the moved line and read
    /// beyond it is noise, not a contradiction.
    pub(super) fn admits(&self, value: f64, master: Option<f64>) -> Option<bool> {
        match self {
            PendingCheck::Bound {
                kind,
                bound,
                resolution,
            } => Some(match kind {
                BoundKind::Upper { .. } => value <= bound + resolution,
                BoundKind::Lower { .. } => value >= bound - resolution,
                BoundKind::Equal => true,
            }),
            PendingCheck::Line { fit, slack, .. } => {
                let master = master?;
                let mut unmoved = *fit;
                unmoved.c0 += if fit.lower { -slack } else { *slack };
                Some(unmoved.admits(master, value))
            }
        }
    }
}

/// A refined bound and the success read against it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Contradiction {
    pub(super) kind: BoundKind,
    /// The whole bound expression's refined value.
    pub(super) bound: f64,
    /// The success's value of the attribute.
    pub(super) value: f64,
    /// The attribute's resolution.
    pub(super) resolution: f64,
    /// The attribute's noise margin (0 unless the learner plans with one).
    pub(super) noise: f64,
}

impl Contradiction {
    /// The bound that admits the success (less the noise margin), or `None`
    /// when the refined bound already admits it within resolution and
    /// noise. An equality bound is never refined, so never widened.
    pub(super) fn widened(&self) -> Option<f64> {
        let slack = self.resolution + self.noise;
        match self.kind {
            BoundKind::Upper { .. } if self.value > self.bound + slack => {
                Some(self.value - self.noise + self.resolution)
            }
            BoundKind::Lower { .. } if self.value < self.bound - slack => {
                Some(self.value + self.noise - self.resolution)
            }
            _ => None,
        }
    }
}

/// The handle value that moves the bound from `bound` to `widened`,
/// clamped at the input value: the fault was there, so a widening never
/// goes past it.
pub(super) fn widened_handle(
    kind: BoundKind,
    handle: f64,
    bound: f64,
    widened: f64,
    input: f64,
) -> f64 {
    let moved = handle + (widened - bound);
    match kind {
        BoundKind::Upper { .. } => moved.min(input),
        _ => moved.max(input),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::attributes::AttributeNames;

    const UPPER: BoundKind = BoundKind::Upper { strict: true };
    const LOWER: BoundKind = BoundKind::Lower { strict: false };

    fn bound(kind: BoundKind) -> PendingCheck {
        PendingCheck::Bound {
            kind,
            bound: 20.0,
            resolution: 0.1,
        }
    }

    #[test]
    fn a_bound_is_confirmed_within_its_resolution_and_rejected_beyond() {
        assert_eq!(bound(UPPER).admits(20.1, None), Some(true));
        assert_eq!(bound(UPPER).admits(20.11, None), Some(false));
        assert_eq!(bound(LOWER).admits(19.9, None), Some(true));
        assert_eq!(bound(LOWER).admits(19.89, None), Some(false));
        assert_eq!(bound(BoundKind::Equal).admits(-5.0, None), Some(true));
    }

    fn line(slack: f64) -> PendingCheck {
        // slave > 0.5 * master + 2
        PendingCheck::Line {
            master: AttributeNames::default().intern("(master)"),
            fit: LineFit {
                c0: 2.0,
                c1: 0.5,
                lower: true,
                range: None,
            },
            slack,
        }
    }

    #[test]
    fn a_line_is_judged_without_its_noise_slack_and_not_without_a_master() {
        assert_eq!(line(0.0).admits(6.5, Some(8.0)), Some(true));
        assert_eq!(line(0.0).admits(5.5, Some(8.0)), Some(false));
        // Moved up by 1 for noise: a success read just below the moved line
        // but above the unmoved one was planned inside the moved line.
        assert_eq!(line(1.0).admits(5.5, Some(8.0)), Some(true));
        assert_eq!(line(1.0).admits(4.5, Some(8.0)), Some(false));
        assert_eq!(line(0.0).admits(6.5, None), None);
    }

    fn contradiction(kind: BoundKind, value: f64) -> Contradiction {
        Contradiction {
            kind,
            bound: 20.0,
            value,
            resolution: 0.1,
            noise: 0.5,
        }
    }

    #[test]
    fn a_success_beyond_resolution_and_noise_widens_the_bound_to_admit_it() {
        assert_eq!(contradiction(UPPER, 20.6).widened(), None);
        let widened = contradiction(UPPER, 22.0).widened().unwrap();
        assert!((widened - 21.6).abs() < 1e-12, "{widened}");
        assert_eq!(contradiction(LOWER, 19.4).widened(), None);
        let widened = contradiction(LOWER, 18.0).widened().unwrap();
        assert!((widened - 18.4).abs() < 1e-12, "{widened}");
        assert_eq!(contradiction(BoundKind::Equal, 99.0).widened(), None);
    }

    #[test]
    fn a_widened_handle_never_passes_the_input_value() {
        // Handle 10 makes the bound 20 (bound = handle + 10).
        assert_eq!(widened_handle(UPPER, 10.0, 20.0, 21.5, 30.0), 11.5);
        assert_eq!(widened_handle(UPPER, 10.0, 20.0, 45.0, 30.0), 30.0);
        assert_eq!(widened_handle(LOWER, 10.0, 20.0, 19.5, 5.0), 9.5);
        assert_eq!(widened_handle(LOWER, 10.0, 20.0, 18.5, 9.0), 9.0);
    }
}
