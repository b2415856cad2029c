//! The kitchen scene of the paper's case study (section 4): the robot in
//! front of a table, a cup on the table, and where the hand has to go.
//!
//! Distances are in the paper's units (cm) at the interface and in mm
//! inside, in the NAOqi torso frame (x forward, y left, z up). The numbers
//! below are the calibrated constants; README.md (section "Calibration")
//! explains each one and how the calibration test checks that the paper's
//! observations come out of the model.

use super::kinematics::{IkSettings, Vec3};

/// Geometry of the robot, table and cup.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneConfig {
    /// Height of the torso origin above the floor in StandInit (mm).
    pub(crate) torso_height_mm: f64,
    /// Height of the table top above the floor (mm).
    pub(crate) table_height_mm: f64,
    /// Height of the cup (mm).
    pub(crate) cup_height_mm: f64,
    /// Diameter of the cup (mm); the camera uses it to estimate range.
    pub(crate) cup_diameter_mm: f64,
    /// Height of the grasp point above the table top (mm).
    pub(crate) grasp_height_mm: f64,
    /// Torso-frame x of the cup axis minus the paper's distance `d` (mm):
    /// the robot's distance reading is taken from a reference point behind
    /// the cup, see README.md.
    pub(crate) distance_offset_mm: f64,
    /// Distance from the table edge to the cup axis (mm).
    pub(crate) cup_from_edge_mm: f64,
    /// How far the robot's body reaches in front of the torso origin at
    /// table height (mm); the table edge cannot be nearer.
    pub(crate) body_front_mm: f64,
    /// The largest angle (paper's convention, deg) at which the right hand
    /// still closes on the cup from its outer side; see README.md.
    pub(crate) max_angle_deg: f64,
    /// Solver settings, including the reach tolerance.
    pub(crate) ik: IkSettings,
}

impl SceneConfig {
    /// The calibrated kitchen.
    pub fn calibrated() -> SceneConfig {
        SceneConfig {
            torso_height_mm: 320.0,
            table_height_mm: 345.0,
            cup_height_mm: 120.0,
            cup_diameter_mm: 70.0,
            grasp_height_mm: 75.0,
            distance_offset_mm: -40.0,
            cup_from_edge_mm: 55.0,
            body_front_mm: 55.0,
            max_angle_deg: 0.0,
            ik: IkSettings::default(),
        }
    }

    /// Torso-frame x of the table edge for distance `distance_cm`.
    pub(crate) fn table_edge_x_mm(&self, distance_cm: f64) -> f64 {
        self.cup_x_mm(distance_cm) - self.cup_from_edge_mm
    }

    /// Whether the robot's body would be inside the table.
    pub(crate) fn body_hits_table(&self, distance_cm: f64) -> bool {
        self.table_edge_x_mm(distance_cm) < self.body_front_mm
    }

    /// Height of the grasp point in the torso frame (mm).
    pub(crate) fn grasp_z_mm(&self) -> f64 {
        self.table_height_mm + self.grasp_height_mm - self.torso_height_mm
    }

    /// Torso-frame x of the cup axis for distance `distance_cm`.
    fn cup_x_mm(&self, distance_cm: f64) -> f64 {
        10.0 * distance_cm + self.distance_offset_mm
    }

    /// The point the hand must reach: on the cup axis at grasp height. The
    /// cup stands on a line parallel to the table edge; the paper measures
    /// its angle positive to the robot's right (the opposite of NAOqi's
    /// HeadYaw), so negative angles put the cup on the body side of the
    /// right arm.
    pub(crate) fn grasp_point(&self, distance_cm: f64, angle_deg: f64) -> Vec3 {
        let x = self.cup_x_mm(distance_cm);
        let y = -x * angle_deg.to_radians().tan();
        [x, y, self.grasp_z_mm()]
    }

    /// The cup's centre (half its height), which the camera looks at.
    pub(crate) fn cup_centre(&self, distance_cm: f64, angle_deg: f64) -> Vec3 {
        let x = self.cup_x_mm(distance_cm);
        let y = -x * angle_deg.to_radians().tan();
        let z = self.table_height_mm + 0.5 * self.cup_height_mm - self.torso_height_mm;
        [x, y, z]
    }

    /// Inverse of [`SceneConfig::cup_centre`] in the horizontal plane: the
    /// (distance cm, angle deg) of a torso-frame point.
    pub fn locate(&self, point: Vec3) -> (f64, f64) {
        let distance_cm = (point[0] - self.distance_offset_mm) / 10.0;
        let angle_deg = (-point[1]).atan2(point[0]).to_degrees();
        (distance_cm, angle_deg)
    }

    #[cfg(test)]
    /// Paper angle of a NAOqi HeadYaw reading (radians).
    pub(crate) fn angle_of_head_yaw(head_yaw: f64) -> f64 {
        -head_yaw.to_degrees()
    }
}

impl Default for SceneConfig {
    fn default() -> SceneConfig {
        SceneConfig::calibrated()
    }
}
