//! The success region: grip outcomes swept over a (distance, angle) grid.

use serde::{Deserialize, Serialize};

/// A regular grid of distances (cm) and head-yaw angles (degrees).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Grid {
    /// Smallest distance (cm).
    pub distance_min_cm: f64,
    /// Largest distance (cm).
    pub distance_max_cm: f64,
    /// Distance step (cm), positive.
    pub distance_step_cm: f64,
    /// Smallest angle (deg).
    pub angle_min_deg: f64,
    /// Largest angle (deg).
    pub angle_max_deg: f64,
    /// Angle step (deg), positive.
    pub angle_step_deg: f64,
}

impl Grid {
    /// Distances of the grid columns, smallest first.
    pub fn distances(&self) -> Vec<f64> {
        axis(
            self.distance_min_cm,
            self.distance_max_cm,
            self.distance_step_cm,
        )
    }

    /// Angles of the grid rows, smallest first.
    pub(crate) fn angles(&self) -> Vec<f64> {
        axis(self.angle_min_deg, self.angle_max_deg, self.angle_step_deg)
    }

    /// The grid the region picture uses: 10..30 cm by 0.5 cm, -40..+15 deg
    /// by 1 deg, which frames the paper's box with room on every side.
    pub fn picture() -> Grid {
        Grid {
            distance_min_cm: 10.0,
            distance_max_cm: 30.0,
            distance_step_cm: 0.5,
            angle_min_deg: -40.0,
            angle_max_deg: 15.0,
            angle_step_deg: 1.0,
        }
    }
}

impl Default for Grid {
    fn default() -> Grid {
        Grid::picture()
    }
}

/// Most points one grid axis can have.
pub(crate) const MAX_AXIS_POINTS: usize = 10_000;

fn axis(min: f64, max: f64, step: f64) -> Vec<f64> {
    if !min.is_finite() || !max.is_finite() || step.is_nan() || step <= 0.0 || max < min {
        return vec![min];
    }
    // Rounding the count keeps 10..30 by 0.5 at exactly 41 points; the cap
    // keeps a mistyped step from asking for billions of IK solves.
    let n_points = (((max - min) / step + 1e-9).floor() as usize + 1).min(MAX_AXIS_POINTS);
    (0..n_points).map(|i| min + i as f64 * step).collect()
}

/// Grip outcomes on a grid: `success[angle_idx][distance_idx]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Region {
    /// The grid swept.
    pub grid: Grid,
    /// Distances of the columns (cm).
    pub distances_cm: Vec<f64>,
    /// Angles of the rows (deg).
    pub angles_deg: Vec<f64>,
    /// One row per angle, one cell per distance.
    pub success: Vec<Vec<bool>>,
}

impl Region {
    /// Sweeps `grid` with `succeeds(distance_cm, angle_deg)`.
    pub fn sweep(grid: Grid, mut succeeds: impl FnMut(f64, f64) -> bool) -> Region {
        let distances_cm = grid.distances();
        let angles_deg = grid.angles();
        let success = angles_deg
            .iter()
            .map(|angle| {
                distances_cm
                    .iter()
                    .map(|distance| succeeds(*distance, *angle))
                    .collect()
            })
            .collect();
        Region {
            grid,
            distances_cm,
            angles_deg,
            success,
        }
    }

    /// The outcome of the grid cell nearest to (`distance_cm`, `angle_deg`);
    /// points outside the grid fail. This is the cheap lookup experiments
    /// use after sweeping a fine grid once.
    pub fn contains(&self, distance_cm: f64, angle_deg: f64) -> bool {
        let column = nearest(&self.distances_cm, distance_cm, self.grid.distance_step_cm);
        let row = nearest(&self.angles_deg, angle_deg, self.grid.angle_step_deg);
        match (row, column) {
            (Some(row), Some(column)) => self.success[row][column],
            _ => false,
        }
    }

    /// Number of successful cells.
    pub fn n_success(&self) -> usize {
        self.success.iter().flatten().filter(|ok| **ok).count()
    }

    #[cfg(test)]
    /// The successful angles at the grid column nearest `distance_cm`, as
    /// (lowest, highest); `None` when no angle succeeds there.
    pub(crate) fn angle_range_at(&self, distance_cm: f64) -> Option<(f64, f64)> {
        let column = nearest(&self.distances_cm, distance_cm, self.grid.distance_step_cm)?;
        let ok_angles: Vec<f64> = self
            .angles_deg
            .iter()
            .zip(&self.success)
            .filter(|(_, row)| row[column])
            .map(|(angle, _)| *angle)
            .collect();
        Some((*ok_angles.first()?, *ok_angles.last()?))
    }

    #[cfg(test)]
    /// The successful distances in the grid row nearest `angle_deg`, as
    /// (nearest, farthest); `None` when no distance succeeds there.
    pub(crate) fn distance_range_at(&self, angle_deg: f64) -> Option<(f64, f64)> {
        let row = nearest(&self.angles_deg, angle_deg, self.grid.angle_step_deg)?;
        let ok_distances: Vec<f64> = self
            .distances_cm
            .iter()
            .zip(&self.success[row])
            .filter(|(_, ok)| **ok)
            .map(|(distance, _)| *distance)
            .collect();
        Some((*ok_distances.first()?, *ok_distances.last()?))
    }
}

/// Index of the axis value nearest `value`, if it lies within half a step
/// of the axis.
fn nearest(values: &[f64], value: f64, step: f64) -> Option<usize> {
    let first = *values.first()?;
    let last = *values.last()?;
    if !value.is_finite() || value < first - 0.5 * step || value > last + 0.5 * step {
        return None;
    }
    let index = if step > 0.0 {
        ((value - first) / step).round().max(0.0) as usize
    } else {
        0
    };
    Some(index.min(values.len() - 1))
}
