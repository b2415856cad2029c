//! Checks that the paper's observations come out of the simulated robot.
//!
//! The paper (section 5.5, Figures 14 and 16) reports for the right hand:
//! grips succeed from about 15 to 23 cm, at angles from 0 to -25 deg, and
//! the angle range narrows as the distance grows (about 0 to -12 deg at
//! 20 cm). [`calibration_report`] measures the same quantities on the
//! simulator by sweeping one grid row and a few grid columns, and
//! [`paper_mismatches`] lists every property that misses the paper by more
//! than the stated tolerance. README.md ("Calibration") explains the
//! constants this was tuned with.

use super::region::Grid;
use super::NaoSim;

/// Distances at which the angle range is measured (cm).
pub(crate) const PROBE_DISTANCES_CM: [f64; 4] = [15.0, 17.0, 20.0, 23.0];

/// How far the simulator may deviate from the paper's approximate numbers.
pub(crate) const DISTANCE_TOLERANCE_CM: f64 = 1.5;
/// Angle tolerance (deg).
pub(crate) const ANGLE_TOLERANCE_DEG: f64 = 4.0;

/// The simulator's version of the paper's observations.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CalibrationReport {
    /// Successful distances at angle 0, nearest and farthest (cm).
    pub(crate) distance_range_at_zero: Option<(f64, f64)>,
    /// Successful angles (lowest, highest) at each of
    /// [`PROBE_DISTANCES_CM`].
    pub(crate) angle_ranges: Vec<(f64, Option<(f64, f64)>)>,
    /// Whether some positive angle succeeded at some probe distance.
    pub(crate) positive_angle_succeeds: bool,
}

/// Sweeps the row at angle 0 (10..30 cm by 0.5 cm) and the columns at
/// [`PROBE_DISTANCES_CM`] (-40..+10 deg by 1 deg).
pub(crate) fn calibration_report(sim: &NaoSim) -> CalibrationReport {
    let row = Grid {
        distance_min_cm: 10.0,
        distance_max_cm: 30.0,
        distance_step_cm: 0.5,
        angle_min_deg: 0.0,
        angle_max_deg: 0.0,
        angle_step_deg: 1.0,
    };
    let distance_range_at_zero = sim.success_region(&row).distance_range_at(0.0);
    let mut angle_ranges = Vec::new();
    let mut positive_angle_succeeds = false;
    for distance in PROBE_DISTANCES_CM {
        let column = Grid {
            distance_min_cm: distance,
            distance_max_cm: distance,
            distance_step_cm: 1.0,
            angle_min_deg: -40.0,
            angle_max_deg: 10.0,
            angle_step_deg: 1.0,
        };
        let region = sim.success_region(&column);
        positive_angle_succeeds |= region
            .angles_deg
            .iter()
            .zip(&region.success)
            .any(|(angle, row)| *angle > 0.0 && row[0]);
        angle_ranges.push((distance, region.angle_range_at(distance)));
    }
    CalibrationReport {
        distance_range_at_zero,
        angle_ranges,
        positive_angle_succeeds,
    }
}

/// Every way `report` misses the paper's observations; empty when the
/// calibration holds.
pub(crate) fn paper_mismatches(report: &CalibrationReport) -> Vec<String> {
    let mut res = Vec::new();
    match report.distance_range_at_zero {
        Some((near, far)) => {
            if (near - 15.0).abs() > DISTANCE_TOLERANCE_CM {
                res.push(format!(
                    "nearest successful distance at 0 deg is {near} cm, paper: 15"
                ));
            }
            if (far - 23.0).abs() > DISTANCE_TOLERANCE_CM {
                res.push(format!(
                    "farthest successful distance at 0 deg is {far} cm, paper: 23"
                ));
            }
        }
        None => res.push("no distance succeeds at 0 deg".to_string()),
    }
    let paper_lowest = |distance: f64| -> Option<f64> {
        match distance as i64 {
            15 => Some(-25.0),
            20 => Some(-12.0),
            _ => None,
        }
    };
    let mut previous_width = f64::INFINITY;
    for (distance, range) in &report.angle_ranges {
        let Some((lowest, highest)) = range else {
            res.push(format!("no angle succeeds at {distance} cm"));
            continue;
        };
        if highest.abs() > 1.0 {
            res.push(format!(
                "highest successful angle at {distance} cm is {highest} deg, paper: 0"
            ));
        }
        if let Some(expected) = paper_lowest(*distance) {
            if (lowest - expected).abs() > ANGLE_TOLERANCE_DEG {
                res.push(format!(
                    "lowest successful angle at {distance} cm is {lowest} deg, paper: {expected}"
                ));
            }
        }
        let width = highest - lowest;
        if width > previous_width {
            res.push(format!("angle range widens at {distance} cm ({width} deg)"));
        }
        previous_width = width;
    }
    if report.positive_angle_succeeds {
        res.push("a positive angle succeeds, paper: only 0 to -25".to_string());
    }
    res
}
