//! The simulated NAO H25 V5: right-arm kinematics, the kitchen scene, a
//! camera with noise, and the grip success region.
//!
//! A grip succeeds when inverse kinematics finds right-arm joint angles
//! inside the joint limits that put the grasp point within
//! [`kinematics::IkSettings::position_tolerance_mm`] (10 mm) of the cup, and
//! the cup is not on the outer side of the hand, and the robot's body is
//! not inside the table (see README.md, "Calibration").
//!
//! ```
//! use nao_exec::sim::NaoSim;
//!
//! let sim = NaoSim::default();
//! assert!(sim.grip_succeeds(18.0, -5.0).success);
//! assert!(!sim.grip_succeeds(27.0, -5.0).success);
//! ```
//!
//! # Cost
//!
//! One grip check is one IK solve: up to 12 seeds of at most 60 damped
//! least-squares steps on a 5-joint chain, cut short at the first seed that
//! reaches, and skipped entirely when the cup is beyond the arm's length.
//! That is well under a millisecond in an optimised build, so experiments
//! call it directly. For tight loops, sweep a [`region::Region`] once and
//! query [`region::Region::contains`], a constant-time lookup.

#[cfg(test)]
mod calibration;
pub mod kinematics;
pub mod region;
pub mod rng;
pub mod scene;
pub mod sensors;

#[cfg(test)]
mod tests;

use serde::{Deserialize, Serialize};

use kinematics::{norm, solve_ik, sub, Approach, IkSolution, Vec3};
use region::{Grid, Region};
use scene::SceneConfig;
use sensors::{Observation, SensorConfig, Sensors};

/// Why a grip succeeded or failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GripOutcome {
    /// The hand reached the cup inside the joint limits.
    Reached,
    /// No configuration inside the limits reaches the cup.
    OutOfReach,
    /// The cup lies on the outer side of the right hand.
    OuterSide,
    /// The robot stands so close that its body is inside the table.
    TableCollision,
}

/// The result of one simulated grip.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GripResult {
    /// Whether the grip succeeds.
    pub success: bool,
    /// Why.
    pub outcome: GripOutcome,
    /// The grasp point the hand had to reach (torso frame, mm).
    pub target: Vec3,
    /// The best IK configuration found and its residual.
    pub(crate) solution: IkSolution,
}

/// The simulated robot in the kitchen.
#[derive(Debug, Clone)]
pub struct NaoSim {
    scene: SceneConfig,
    sensors: Sensors,
}

impl NaoSim {
    /// A robot in `scene` with `sensors`.
    pub fn new(scene: SceneConfig, sensors: SensorConfig) -> NaoSim {
        NaoSim {
            scene,
            sensors: Sensors::new(sensors),
        }
    }

    /// The scene.
    pub fn scene(&self) -> &SceneConfig {
        &self.scene
    }

    /// Whether the right hand can grip the cup with the robot at
    /// `distance_cm` from the table and the cup at `head_yaw_deg` (paper's
    /// convention: negative towards the body side of the right arm).
    pub fn grip_succeeds(&self, distance_cm: f64, head_yaw_deg: f64) -> GripResult {
        let target = self.scene.grasp_point(distance_cm, head_yaw_deg);
        let settings = self.scene.ik;
        let solution = if beyond_reach(target, settings.position_tolerance_mm) {
            unreached(target)
        } else {
            solve_ik(target, Approach::Free, &settings)
        };
        let outcome = if self.scene.body_hits_table(distance_cm) {
            GripOutcome::TableCollision
        } else if head_yaw_deg > self.scene.max_angle_deg {
            GripOutcome::OuterSide
        } else if solution.reached {
            GripOutcome::Reached
        } else {
            GripOutcome::OutOfReach
        };
        GripResult {
            success: outcome == GripOutcome::Reached,
            outcome,
            target,
            solution,
        }
    }

    /// Grip outcomes over `grid`.
    pub fn success_region(&self, grid: &Grid) -> Region {
        Region::sweep(*grid, |distance, angle| {
            self.grip_succeeds(distance, angle).success
        })
    }

    /// Walks towards `target_cm` and returns where the robot really stops.
    pub fn goto(&mut self, target_cm: f64) -> f64 {
        self.sensors.place(target_cm)
    }

    /// Looks at the cup, truly at (`distance_cm`, `head_yaw_deg`), and
    /// returns the camera's estimate.
    pub fn observe(&mut self, distance_cm: f64, head_yaw_deg: f64) -> Observation {
        self.sensors.observe(&self.scene, distance_cm, head_yaw_deg)
    }
}

impl Default for NaoSim {
    fn default() -> NaoSim {
        NaoSim::new(SceneConfig::calibrated(), SensorConfig::default())
    }
}

/// Longest possible shoulder-to-grasp-point distance: the upper arm with its
/// elbow offset plus the lower arm and hand, all in line.
fn max_reach_mm() -> f64 {
    let upper = norm(kinematics::UPPER_ARM);
    let lower = norm(kinematics::add(
        kinematics::LOWER_ARM,
        kinematics::HAND_OFFSET,
    ));
    upper + lower
}

fn beyond_reach(target: Vec3, tolerance_mm: f64) -> bool {
    norm(sub(target, kinematics::SHOULDER_OFFSET)) > max_reach_mm() + tolerance_mm
}

/// A stretched arm aimed at the target, for reporting an out-of-reach grip
/// without running the solver.
fn unreached(target: Vec3) -> IkSolution {
    let from_shoulder = sub(target, kinematics::SHOULDER_OFFSET);
    let limits = kinematics::right_arm_limits();
    let angles = [
        limits[0].clamp((-from_shoulder[2]).atan2(from_shoulder[0].hypot(from_shoulder[1]))),
        limits[1].clamp(from_shoulder[1].atan2(from_shoulder[0])),
        0.0,
        limits[3].min,
        0.0,
    ];
    let hand = kinematics::right_arm_fk(&angles).hand_position();
    IkSolution {
        angles,
        position_error_mm: norm(sub(target, hand)),
        direction_error_rad: 0.0,
        reached: false,
    }
}
