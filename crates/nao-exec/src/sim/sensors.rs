//! The robot's view of the scene: the top camera estimates distance and
//! angle to the cup, and `goto` places the robot with an error.
//!
//! The camera is a pinhole model of the NAO V5 head cameras (1280x960,
//! 60.9 deg horizontal field of view, square pixels); the top camera is used
//! when the head can pitch far enough to centre the cup, the bottom one
//! (39.7 deg lower) for a cup close to the robot. The head turns to the
//! cup (HeadYaw read back through the 12-bit joint encoder), the cup is
//! projected into the image, its centre and apparent diameter get Gaussian
//! pixel noise and are rounded to whole pixels, and the estimate is the
//! back-projection: range from apparent size (`range = f * D / size`), the
//! direction from the centre pixel. With noise off and quantisation off
//! the estimate is the true value up to float rounding.

use super::kinematics::{self, head_pitch_limits, head_yaw_limits, norm, sub, HeadCamera, Vec3};
use super::rng::SimRng;
use super::scene::SceneConfig;

/// A pinhole camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Image width (px).
    pub(crate) width_px: u32,
    /// Image height (px).
    pub(crate) height_px: u32,
    /// Horizontal field of view (deg).
    pub(crate) horizontal_fov_deg: f64,
}

impl Camera {
    /// NAO V5 top camera at full resolution (MT9M114: 1280x960,
    /// 60.9 deg HFOV, 47.6 deg VFOV).
    pub(crate) fn nao_v5_top() -> Camera {
        Camera {
            width_px: 1280,
            height_px: 960,
            horizontal_fov_deg: 60.9,
        }
    }

    /// Focal length in pixels.
    pub(crate) fn focal_px(&self) -> f64 {
        0.5 * self.width_px as f64 / (0.5 * self.horizontal_fov_deg.to_radians()).tan()
    }

    /// Principal point (image centre), (u, v) in pixels.
    pub(crate) fn centre_px(&self) -> (f64, f64) {
        (0.5 * self.width_px as f64, 0.5 * self.height_px as f64)
    }
}

/// Standard deviations of the simulated errors; all zero means exact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseLevels {
    /// Cup centre in the image, per axis (px).
    pub(crate) centroid_sigma_px: f64,
    /// Apparent cup diameter, as a fraction of the diameter: a blob's
    /// edge error grows with the blob (shading, the cup's rim), so the
    /// range error is a fixed fraction of the range.
    pub(crate) size_sigma_fraction: f64,
    /// Where `goto` really ends, along the approach (cm).
    pub placement_sigma_cm: f64,
}

impl NoiseLevels {
    /// No noise at all.
    pub fn none() -> NoiseLevels {
        NoiseLevels {
            centroid_sigma_px: 0.0,
            size_sigma_fraction: 0.0,
            placement_sigma_cm: 0.0,
        }
    }

    /// Our estimate of the real robot. A red-cup blob has ragged edges under
    /// kitchen light: 2 px on its centre (about 0.1 deg of bearing) and 5%
    /// on its diameter, so 5% of the camera-to-cup range (the paper names
    /// the distance estimate as its main source of error); NAO's walk ends
    /// within about a centimetre of its target, so 0.8 cm of placement
    /// error. README.md lists the resulting errors in cm and deg.
    pub fn nao_v5() -> NoiseLevels {
        NoiseLevels {
            centroid_sigma_px: 2.0,
            size_sigma_fraction: 0.05,
            placement_sigma_cm: 0.8,
        }
    }
}

/// How the sensors behave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorConfig {
    /// Noise levels ([`NoiseLevels::none`] for a noise-free run).
    pub noise: NoiseLevels,
    /// Round pixel positions and sizes to whole pixels and HeadYaw to the
    /// encoder resolution (360/4096 deg).
    pub(crate) quantise: bool,
    /// Seed of the noise; the same seed replays the same run.
    pub seed: u64,
    /// The camera.
    pub camera: Camera,
}

impl SensorConfig {
    /// Exact readings: no noise, no quantisation.
    pub fn exact(seed: u64) -> SensorConfig {
        SensorConfig {
            noise: NoiseLevels::none(),
            quantise: false,
            seed,
            camera: Camera::nao_v5_top(),
        }
    }

    /// The simulated real robot: [`NoiseLevels::nao_v5`] and quantisation.
    pub fn noisy(seed: u64) -> SensorConfig {
        SensorConfig {
            noise: NoiseLevels::nao_v5(),
            quantise: true,
            seed,
            camera: Camera::nao_v5_top(),
        }
    }
}

impl Default for SensorConfig {
    fn default() -> SensorConfig {
        SensorConfig::exact(0)
    }
}

/// Resolution of NAO's 12-bit magnetic joint encoders (deg).
pub(crate) const ENCODER_RESOLUTION_DEG: f64 = 360.0 / 4096.0;

/// What the robot perceives of the cup.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Observation {
    /// Estimated distance (cm), in the scene's convention.
    pub(crate) distance_cm: f64,
    /// Estimated head-yaw angle to the cup (deg), in the scene's convention.
    pub angle_deg: f64,
    /// Cup centre in the image as measured (px).
    pub(crate) centre_px: (f64, f64),
    /// Apparent cup diameter as measured (px).
    pub(crate) size_px: f64,
    /// HeadYaw read from the encoder (rad).
    pub(crate) head_yaw: f64,
    /// HeadPitch commanded (rad).
    pub(crate) head_pitch: f64,
    /// The camera that saw the cup.
    pub camera: HeadCamera,
    /// Whether the cup centre lies inside the image.
    pub(crate) in_view: bool,
}

/// Seeded sensor simulator.
#[derive(Debug, Clone)]
pub struct Sensors {
    config: SensorConfig,
    rng: SimRng,
}

impl Sensors {
    /// Sensors whose noise sequence is fixed by `config.seed`.
    pub fn new(config: SensorConfig) -> Sensors {
        Sensors {
            rng: SimRng::seed_from_u64(config.seed),
            config,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &SensorConfig {
        &self.config
    }

    /// Where `goto` towards `target_cm` really ends (cm).
    pub fn place(&mut self, target_cm: f64) -> f64 {
        let sigma = self.config.noise.placement_sigma_cm;
        if sigma > 0.0 {
            self.rng.normal(target_cm, sigma)
        } else {
            target_cm
        }
    }

    /// Looks at the cup, which truly is at (`distance_cm`, `angle_deg`), and
    /// estimates where it is.
    pub fn observe(
        &mut self,
        scene: &SceneConfig,
        distance_cm: f64,
        angle_deg: f64,
    ) -> Observation {
        let camera = self.config.camera;
        let focal = camera.focal_px();
        let (centre_u, centre_v) = camera.centre_px();
        let cup = scene.cup_centre(distance_cm, angle_deg);
        let (camera_used, head_yaw, head_pitch) = look_at(cup, self.config.quantise);
        let pose = kinematics::camera_pose(camera_used, head_yaw, head_pitch);
        let in_camera = to_camera_frame(&pose, cup);
        let range = norm(in_camera);
        // Pinhole projection: camera x looks forward, y left, z up.
        let true_u = centre_u - focal * in_camera[1] / in_camera[0];
        let true_v = centre_v - focal * in_camera[2] / in_camera[0];
        let true_size = focal * scene.cup_diameter_mm / range;
        let noise = self.config.noise;
        let mut u = true_u + self.gaussian(noise.centroid_sigma_px);
        let mut v = true_v + self.gaussian(noise.centroid_sigma_px);
        let mut size = true_size * (1.0 + self.gaussian(noise.size_sigma_fraction));
        if self.config.quantise {
            u = u.round();
            v = v.round();
            size = size.round();
        }
        // A blob is at least one pixel wide.
        let size = size.max(1.0);
        let in_view = u >= 0.0
            && v >= 0.0
            && u <= camera.width_px as f64
            && v <= camera.height_px as f64
            && in_camera[0] > 0.0;
        let estimated_range = focal * scene.cup_diameter_mm / size;
        let ray = [1.0, (centre_u - u) / focal, (centre_v - v) / focal];
        let ray_length = norm(ray);
        let direction = pose.rotate([
            ray[0] / ray_length,
            ray[1] / ray_length,
            ray[2] / ray_length,
        ]);
        let estimate = kinematics::add(
            pose.translation,
            kinematics::scale(direction, estimated_range),
        );
        let (estimated_distance, estimated_angle) = scene.locate(estimate);
        Observation {
            distance_cm: estimated_distance,
            angle_deg: estimated_angle,
            centre_px: (u, v),
            size_px: size,
            head_yaw,
            head_pitch,
            camera: camera_used,
            in_view,
        }
    }

    fn gaussian(&mut self, sigma: f64) -> f64 {
        if sigma > 0.0 {
            self.rng.normal(0.0, sigma)
        } else {
            0.0
        }
    }
}

/// The camera and head angles that centre `target` in the image. HeadYaw
/// is read back through the encoder when quantising; the pitch is refined a
/// few times because the camera sits in front of the pitch axis. The top
/// camera is preferred; when the head cannot pitch far enough for it, the
/// bottom camera takes over, as on the real robot.
fn look_at(target: Vec3, quantise: bool) -> (HeadCamera, f64, f64) {
    let mut yaw = head_yaw_limits().clamp(target[1].atan2(target[0]));
    if quantise {
        let step = ENCODER_RESOLUTION_DEG.to_radians();
        yaw = (yaw / step).round() * step;
    }
    let mut fallback = None;
    for camera in [HeadCamera::Top, HeadCamera::Bottom] {
        let mut pitch = 0.0;
        let mut centred = false;
        for _ in 0..4 {
            let pose = kinematics::camera_pose(camera, yaw, pitch);
            let local = to_camera_frame(&pose, target);
            // Positive HeadPitch looks down; a target below the axis has z < 0.
            let wanted = pitch + (-local[2]).atan2(local[0]);
            pitch = head_pitch_limits().clamp(wanted);
            centred = (wanted - pitch).abs() < 1e-9;
        }
        if centred {
            return (camera, yaw, pitch);
        }
        fallback.get_or_insert((camera, yaw, pitch));
    }
    fallback.unwrap_or((HeadCamera::Top, yaw, 0.0))
}

/// A torso-frame point in the camera frame.
fn to_camera_frame(pose: &kinematics::Pose, point: Vec3) -> Vec3 {
    let relative = sub(point, pose.translation);
    [
        kinematics::dot(pose.axis(0), relative),
        kinematics::dot(pose.axis(1), relative),
        kinematics::dot(pose.axis(2), relative),
    ]
}
