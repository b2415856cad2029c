//! Forward and inverse kinematics of the NAO H25 V5 right arm and head.
//!
//! Frames follow the NAOqi torso frame: x forward, y to the robot's left,
//! z up, millimetres, origin at the torso joint. The right-arm chain is the
//! one Kofinas, Orfanoudakis and Lagoudakis ("Complete analytical inverse
//! kinematics for NAO", 2013) write in Denavit-Hartenberg form: a base
//! translation to the shoulder, then ShoulderPitch (about y), ShoulderRoll
//! (about z), the upper arm with its elbow offset, ElbowYaw (about x),
//! ElbowRoll (about z), the lower arm, WristYaw (about x) and the hand offset.
//! We evaluate the chain as a product of elementary transforms with the
//! joint axes of the URDF (`nao_description`, V5), which is the same chain as
//! their DH table without the DH re-parameterisation of the joint angles, so
//! our angles are the robot's own joint readings.
//!
//! Inverse kinematics is numerical (damped least squares with joint-limit
//! clamping and a handful of seeds), see [`solve_ik`]. The analytical
//! solution of Kofinas et al. needs a full 6D target; we only constrain the
//! hand position and, optionally, the direction the hand points in, which is
//! what a grasp needs.

/// A 3-vector in millimetres (or a unit direction).
pub(crate) type Vec3 = [f64; 3];

/// Shoulder offset from the torso (ShoulderOffsetY 98, ShoulderOffsetZ 100).
pub(crate) const SHOULDER_OFFSET: Vec3 = [0.0, -98.0, 100.0];
/// UpperArmLength along x and ElbowOffsetY (to the right for the right arm).
pub(crate) const UPPER_ARM: Vec3 = [105.0, -15.0, 0.0];
/// LowerArmLength.
pub(crate) const LOWER_ARM: Vec3 = [55.95, 0.0, 0.0];
/// HandOffsetX and HandOffsetZ (the grasp point, `r_gripper`).
pub(crate) const HAND_OFFSET: Vec3 = [57.75, 0.0, -12.31];
/// NeckOffsetZ: torso to the HeadYaw joint.
pub(crate) const NECK_OFFSET: Vec3 = [0.0, 0.0, 126.5];
/// Head to the top camera (V5).
pub(crate) const TOP_CAMERA_OFFSET: Vec3 = [58.71, 0.0, 63.64];
/// Fixed downward pitch of the top camera in the head, radians (1.2 deg).
pub(crate) const TOP_CAMERA_PITCH: f64 = 0.0209;
/// Head to the bottom camera (V5).
pub(crate) const BOTTOM_CAMERA_OFFSET: Vec3 = [50.71, 0.0, 17.74];
/// Fixed downward pitch of the bottom camera in the head, radians (39.7 deg).
pub(crate) const BOTTOM_CAMERA_PITCH: f64 = 0.6929;

/// Number of right-arm joints we model (the hand open/close is not a joint
/// of the chain).
pub(crate) const N_ARM_JOINTS: usize = 5;

/// Right-arm joint angles in radians, in the order of [`ARM_JOINT_NAMES`].
pub(crate) type ArmAngles = [f64; N_ARM_JOINTS];

/// An inclusive joint range in radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct JointRange {
    /// Lowest angle.
    pub min: f64,
    /// Highest angle.
    pub max: f64,
}

impl JointRange {
    /// A range given in degrees.
    pub fn degrees(min: f64, max: f64) -> JointRange {
        JointRange {
            min: min.to_radians(),
            max: max.to_radians(),
        }
    }

    /// Whether `angle` lies inside, with a tiny slack for rounding.
    #[cfg(test)]
    pub fn contains(&self, angle: f64) -> bool {
        angle >= self.min - 1e-9 && angle <= self.max + 1e-9
    }

    /// The angle moved into the range.
    pub fn clamp(&self, angle: f64) -> f64 {
        angle.clamp(self.min, self.max)
    }

    /// Middle of the range.
    pub fn mid(&self) -> f64 {
        0.5 * (self.min + self.max)
    }
}

/// Right-arm limits of the NAO H25 V5 (degrees in the documentation).
pub(crate) fn right_arm_limits() -> [JointRange; N_ARM_JOINTS] {
    [
        JointRange::degrees(-119.5, 119.5),
        JointRange::degrees(-76.0, 18.0),
        JointRange::degrees(-119.5, 119.5),
        JointRange::degrees(2.0, 88.5),
        JointRange::degrees(-104.5, 104.5),
    ]
}

/// HeadYaw limits (degrees +-119.5).
pub(crate) fn head_yaw_limits() -> JointRange {
    JointRange::degrees(-119.5, 119.5)
}

/// HeadPitch limits at HeadYaw 0 (the anti-collision table narrows them at
/// large yaw; we use the central row because the cup is always in front).
pub(crate) fn head_pitch_limits() -> JointRange {
    JointRange::degrees(-38.5, 29.5)
}

#[cfg(test)]
/// Whether every angle is inside its right-arm limit.
pub(crate) fn within_arm_limits(angles: &ArmAngles) -> bool {
    right_arm_limits()
        .iter()
        .zip(angles)
        .all(|(range, angle)| range.contains(*angle))
}

/// A rigid transform: rotation (row-major, columns are the frame's axes)
/// and translation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Pose {
    /// Rotation matrix; column `i` is the frame's i-th axis in the parent.
    pub rotation: [[f64; 3]; 3],
    /// Origin of the frame in the parent.
    pub(crate) translation: Vec3,
}

impl Pose {
    /// The identity transform.
    pub(crate) const IDENTITY: Pose = Pose {
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        translation: [0.0, 0.0, 0.0],
    };

    /// The frame's axis `index` (0 = x, 1 = y, 2 = z) in the parent frame.
    pub fn axis(&self, index: usize) -> Vec3 {
        [
            self.rotation[0][index],
            self.rotation[1][index],
            self.rotation[2][index],
        ]
    }

    /// A point of this frame expressed in the parent frame.
    pub fn apply(&self, point: Vec3) -> Vec3 {
        add(self.rotate(point), self.translation)
    }

    /// A direction of this frame expressed in the parent frame.
    pub fn rotate(&self, v: Vec3) -> Vec3 {
        let r = &self.rotation;
        [
            r[0][0] * v[0] + r[0][1] * v[1] + r[0][2] * v[2],
            r[1][0] * v[0] + r[1][1] * v[1] + r[1][2] * v[2],
            r[2][0] * v[0] + r[2][1] * v[1] + r[2][2] * v[2],
        ]
    }

    /// Moves along the frame's own axes.
    pub fn translate(&self, offset: Vec3) -> Pose {
        Pose {
            rotation: self.rotation,
            translation: self.apply(offset),
        }
    }

    /// Rotates about the frame's own axis `index` by `angle` radians.
    pub(crate) fn rotate_about(&self, index: usize, angle: f64) -> Pose {
        let local = elementary_rotation(index, angle);
        Pose {
            rotation: mat_mul(&self.rotation, &local),
            translation: self.translation,
        }
    }
}

/// World-frame data of one revolute joint, enough for a Jacobian column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct JointFrame {
    /// Joint centre in the torso frame.
    pub origin: Vec3,
    /// Unit rotation axis in the torso frame.
    pub axis: Vec3,
}

/// Forward kinematics of the right arm with every joint frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ArmKinematics {
    /// The five joint frames, shoulder to wrist.
    pub(crate) joints: [JointFrame; N_ARM_JOINTS],
    /// Elbow centre (ElbowYaw/ElbowRoll) in the torso frame.
    pub(crate) elbow: Vec3,
    /// Wrist centre (WristYaw) in the torso frame.
    pub(crate) wrist: Vec3,
    /// The hand (`r_gripper`) pose in the torso frame.
    pub hand: Pose,
}

impl ArmKinematics {
    /// The grasp point in the torso frame.
    pub(crate) fn hand_position(&self) -> Vec3 {
        self.hand.translation
    }

    /// The direction the fingers point in (the hand's x axis).
    pub(crate) fn hand_direction(&self) -> Vec3 {
        self.hand.axis(0)
    }
}

/// Forward kinematics of the right arm for the given joint angles.
pub(crate) fn right_arm_fk(angles: &ArmAngles) -> ArmKinematics {
    // Joint axis per chain step: pitch about y, roll about z, yaw about x.
    const AXES: [usize; N_ARM_JOINTS] = [1, 2, 0, 2, 0];
    let shoulder = Pose::IDENTITY.translate(SHOULDER_OFFSET);
    let after_pitch = shoulder.rotate_about(AXES[0], angles[0]);
    let after_roll = after_pitch.rotate_about(AXES[1], angles[1]);
    let elbow = after_roll.translate(UPPER_ARM);
    let after_elbow_yaw = elbow.rotate_about(AXES[2], angles[2]);
    let after_elbow_roll = after_elbow_yaw.rotate_about(AXES[3], angles[3]);
    let wrist = after_elbow_roll.translate(LOWER_ARM);
    let after_wrist_yaw = wrist.rotate_about(AXES[4], angles[4]);
    let hand = after_wrist_yaw.translate(HAND_OFFSET);
    // A joint's axis is the parent frame's axis before its own rotation.
    let frame = |pose: &Pose, index: usize| JointFrame {
        origin: pose.translation,
        axis: pose.axis(AXES[index]),
    };
    ArmKinematics {
        joints: [
            frame(&shoulder, 0),
            frame(&after_pitch, 1),
            frame(&elbow, 2),
            frame(&after_elbow_yaw, 3),
            frame(&wrist, 4),
        ],
        elbow: elbow.translation,
        wrist: wrist.translation,
        hand,
    }
}

/// NAO's two head cameras.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeadCamera {
    /// Forehead camera, looking almost straight ahead.
    Top,
    /// Mouth camera, pitched 39.7 deg down for objects near the feet.
    Bottom,
}

#[cfg(test)]
/// Pose of the top camera for the given head angles (radians). The camera
/// frame looks along its x axis, y to the left of the image, z up.
pub(crate) fn top_camera_pose(head_yaw: f64, head_pitch: f64) -> Pose {
    camera_pose(HeadCamera::Top, head_yaw, head_pitch)
}

/// Pose of either head camera for the given head angles (radians).
pub(crate) fn camera_pose(camera: HeadCamera, head_yaw: f64, head_pitch: f64) -> Pose {
    let (offset, pitch) = match camera {
        HeadCamera::Top => (TOP_CAMERA_OFFSET, TOP_CAMERA_PITCH),
        HeadCamera::Bottom => (BOTTOM_CAMERA_OFFSET, BOTTOM_CAMERA_PITCH),
    };
    Pose::IDENTITY
        .translate(NECK_OFFSET)
        .rotate_about(2, head_yaw)
        .rotate_about(1, head_pitch)
        .translate(offset)
        .rotate_about(1, pitch)
}

/// How the hand must point when it reaches the target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Approach {
    /// Only the position counts.
    Free,
    /// The fingers point along `direction` within `tolerance` radians.
    #[cfg_attr(
        not(test),
        expect(
            dead_code,
            reason = "the grasp asks for Free; tests hold the solver's direction term"
        )
    )]
    Along {
        /// Unit direction the hand's x axis should have.
        direction: Vec3,
        /// Largest accepted angle between the hand's x axis and `direction`.
        tolerance: f64,
    },
}

/// Settings of the numerical solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct IkSettings {
    /// Position residual (mm) below which the target counts as reached.
    pub(crate) position_tolerance_mm: f64,
    /// Iterations per seed.
    pub(crate) max_iterations: usize,
    /// Levenberg-Marquardt damping (mm^2), keeps steps sane near
    /// singularities (a stretched arm).
    pub(crate) damping: f64,
    /// Weight of one radian of direction error against one millimetre.
    pub(crate) direction_weight: f64,
}

impl Default for IkSettings {
    fn default() -> IkSettings {
        IkSettings {
            position_tolerance_mm: 10.0,
            max_iterations: 60,
            damping: 25.0,
            direction_weight: 100.0,
        }
    }
}

/// The result of [`solve_ik`]: the best configuration found, always inside
/// the joint limits, and how far it is from the target.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub(crate) struct IkSolution {
    /// Joint angles (radians), inside the limits.
    pub(crate) angles: ArmAngles,
    /// Distance between the hand and the target (mm).
    pub(crate) position_error_mm: f64,
    /// Angle between the hand's x axis and the wanted direction beyond the
    /// tolerance (radians; 0 when inside the tolerance or for a free approach).
    pub(crate) direction_error_rad: f64,
    /// Whether both errors are within tolerance.
    pub reached: bool,
}

/// Solves for right-arm angles that put the grasp point on `target`.
///
/// Damped least squares (Levenberg-Marquardt with fixed damping) on the
/// position residual and, for [`Approach::Along`], on the part of the
/// direction error beyond the tolerance. After every step the angles are
/// clamped into the limits, so every configuration ever returned is legal.
/// Several seeds spread over the workspace avoid the local minima a single
/// start runs into (for example an elbow bent the wrong way); the solver
/// stops at the first seed that reaches the target.
pub(crate) fn solve_ik(target: Vec3, approach: Approach, settings: &IkSettings) -> IkSolution {
    let limits = right_arm_limits();
    let mut best: Option<IkSolution> = None;
    for seed in ik_seeds(target, &limits) {
        let solution = descend(seed, target, approach, settings, &limits);
        if solution.reached {
            return solution;
        }
        let better = match &best {
            None => true,
            Some(current) => score(&solution, settings) < score(current, settings),
        };
        if better {
            best = Some(solution);
        }
    }
    // ik_seeds always yields at least one seed.
    best.unwrap_or_else(|| evaluate(&mid_angles(&limits), target, approach, settings))
}

fn score(solution: &IkSolution, settings: &IkSettings) -> f64 {
    solution.position_error_mm + settings.direction_weight * solution.direction_error_rad
}

fn mid_angles(limits: &[JointRange; N_ARM_JOINTS]) -> ArmAngles {
    let mut res = [0.0; N_ARM_JOINTS];
    for (angle, range) in res.iter_mut().zip(limits) {
        *angle = range.mid();
    }
    res
}

/// Starting configurations: one aimed at the target, then a fixed spread of
/// elbow and wrist postures.
fn ik_seeds(target: Vec3, limits: &[JointRange; N_ARM_JOINTS]) -> Vec<ArmAngles> {
    let from_shoulder = sub(target, SHOULDER_OFFSET);
    let aim_pitch = (-from_shoulder[2]).atan2(from_shoulder[0].hypot(from_shoulder[1]));
    let aim_roll = from_shoulder[1].atan2(from_shoulder[0]);
    let mut res = Vec::new();
    for elbow_roll_deg in [30.0_f64, 70.0, 10.0] {
        for elbow_yaw_deg in [90.0_f64, 0.0, -90.0, 45.0] {
            let seed = [
                aim_pitch,
                aim_roll,
                elbow_yaw_deg.to_radians(),
                elbow_roll_deg.to_radians(),
                0.0,
            ];
            let mut clamped = seed;
            for (angle, range) in clamped.iter_mut().zip(limits) {
                *angle = range.clamp(*angle);
            }
            res.push(clamped);
        }
    }
    res
}

fn descend(
    start: ArmAngles,
    target: Vec3,
    approach: Approach,
    settings: &IkSettings,
    limits: &[JointRange; N_ARM_JOINTS],
) -> IkSolution {
    let mut angles = start;
    let mut current = evaluate(&angles, target, approach, settings);
    for _ in 0..settings.max_iterations {
        if current.reached && current.position_error_mm < 0.25 * settings.position_tolerance_mm {
            break;
        }
        let kinematics = right_arm_fk(&angles);
        let (jacobian, residual, n_rows) = linearise(&kinematics, target, approach, settings);
        let step = damped_step(&jacobian[..n_rows], &residual[..n_rows], settings.damping);
        let mut candidate = angles;
        for ((angle, delta), range) in candidate.iter_mut().zip(step).zip(limits) {
            *angle = range.clamp(*angle + delta);
        }
        let next = evaluate(&candidate, target, approach, settings);
        if score(&next, settings) >= score(&current, settings) - 1e-6 {
            // No progress: the clamped step is stuck against a limit.
            break;
        }
        angles = candidate;
        current = next;
    }
    current
}

/// Residual rows (target minus current) and their Jacobian. Three position
/// rows, plus three direction rows when the hand direction is outside its
/// tolerance cone.
fn linearise(
    kinematics: &ArmKinematics,
    target: Vec3,
    approach: Approach,
    settings: &IkSettings,
) -> ([[f64; N_ARM_JOINTS]; 6], [f64; 6], usize) {
    let mut jacobian = [[0.0; N_ARM_JOINTS]; 6];
    let mut residual = [0.0; 6];
    let hand = kinematics.hand_position();
    let position_error = sub(target, hand);
    for (column, joint) in kinematics.joints.iter().enumerate() {
        let velocity = cross(joint.axis, sub(hand, joint.origin));
        for row in 0..3 {
            jacobian[row][column] = velocity[row];
        }
    }
    residual[..3].copy_from_slice(&position_error);
    let mut n_rows = 3;
    if let Approach::Along {
        direction,
        tolerance,
    } = approach
    {
        let pointing = kinematics.hand_direction();
        let angle = angle_between(pointing, direction);
        if angle > tolerance {
            // Pull towards the edge of the cone, not its centre.
            let excess = (angle - tolerance) / angle;
            let weight = settings.direction_weight;
            let pull = scale(sub(direction, pointing), excess * weight);
            for (column, joint) in kinematics.joints.iter().enumerate() {
                let turn = cross(joint.axis, pointing);
                for row in 0..3 {
                    jacobian[3 + row][column] = weight * turn[row];
                }
            }
            residual[3..6].copy_from_slice(&pull);
            n_rows = 6;
        }
    }
    (jacobian, residual, n_rows)
}

/// dq = J^T (J J^T + lambda I)^-1 r, solved through the small normal matrix
/// (at most 6x6).
fn damped_step(jacobian: &[[f64; N_ARM_JOINTS]], residual: &[f64], damping: f64) -> ArmAngles {
    let n_rows = jacobian.len();
    let mut normal = [[0.0; 6]; 6];
    for i in 0..n_rows {
        for j in 0..n_rows {
            normal[i][j] = (0..N_ARM_JOINTS)
                .map(|k| jacobian[i][k] * jacobian[j][k])
                .sum::<f64>();
        }
        normal[i][i] += damping;
    }
    let mut rhs = [0.0; 6];
    rhs[..n_rows].copy_from_slice(residual);
    let multipliers = solve_symmetric(&mut normal, &mut rhs, n_rows);
    let mut res = [0.0; N_ARM_JOINTS];
    for (k, delta) in res.iter_mut().enumerate() {
        *delta = (0..n_rows).map(|i| jacobian[i][k] * multipliers[i]).sum();
    }
    // Large steps overshoot the linearisation; 0.5 rad is plenty.
    let largest = res.iter().fold(0.0_f64, |acc, d| acc.max(d.abs()));
    if largest > 0.5 {
        for delta in &mut res {
            *delta *= 0.5 / largest;
        }
    }
    res
}

/// Gaussian elimination with partial pivoting on the leading `n` rows.
/// The damping keeps the matrix positive definite, so pivots never vanish.
fn solve_symmetric(matrix: &mut [[f64; 6]; 6], rhs: &mut [f64; 6], n: usize) -> [f64; 6] {
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|a, b| matrix[*a][col].abs().total_cmp(&matrix[*b][col].abs()))
            .unwrap_or(col);
        matrix.swap(col, pivot);
        rhs.swap(col, pivot);
        let diagonal = matrix[col][col];
        for row in col + 1..n {
            let factor = matrix[row][col] / diagonal;
            let pivot_row = matrix[col];
            for (cell, pivot_cell) in matrix[row][col..n].iter_mut().zip(&pivot_row[col..n]) {
                *cell -= factor * pivot_cell;
            }
            rhs[row] -= factor * rhs[col];
        }
    }
    let mut res = [0.0; 6];
    for row in (0..n).rev() {
        let tail: f64 = (row + 1..n).map(|k| matrix[row][k] * res[k]).sum();
        res[row] = (rhs[row] - tail) / matrix[row][row];
    }
    res
}

fn evaluate(
    angles: &ArmAngles,
    target: Vec3,
    approach: Approach,
    settings: &IkSettings,
) -> IkSolution {
    let kinematics = right_arm_fk(angles);
    let position_error_mm = norm(sub(target, kinematics.hand_position()));
    let direction_error_rad = match approach {
        Approach::Free => 0.0,
        Approach::Along {
            direction,
            tolerance,
        } => (angle_between(kinematics.hand_direction(), direction) - tolerance).max(0.0),
    };
    IkSolution {
        angles: *angles,
        position_error_mm,
        direction_error_rad,
        reached: position_error_mm <= settings.position_tolerance_mm && direction_error_rad <= 1e-3,
    }
}

fn elementary_rotation(index: usize, angle: f64) -> [[f64; 3]; 3] {
    let (s, c) = angle.sin_cos();
    match index {
        0 => [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]],
        1 => [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]],
        _ => [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]],
    }
}

fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut res = [[0.0; 3]; 3];
    for (i, row) in res.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            *cell = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    res
}

/// `a + b`.
pub fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// `a - b`.
pub fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `v * factor`.
pub fn scale(v: Vec3, factor: f64) -> Vec3 {
    [v[0] * factor, v[1] * factor, v[2] * factor]
}

/// Dot product.
pub(crate) fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Cross product.
pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Euclidean length.
pub fn norm(v: Vec3) -> f64 {
    dot(v, v).sqrt()
}

/// Angle between two directions, radians.
pub(crate) fn angle_between(a: Vec3, b: Vec3) -> f64 {
    let lengths = norm(a) * norm(b);
    if lengths == 0.0 {
        return 0.0;
    }
    (dot(a, b) / lengths).clamp(-1.0, 1.0).acos()
}
