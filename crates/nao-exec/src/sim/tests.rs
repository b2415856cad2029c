use super::calibration::{calibration_report, paper_mismatches};
use super::kinematics::{
    self, right_arm_fk, right_arm_limits, solve_ik, within_arm_limits, Approach, ArmAngles,
    IkSettings,
};
use super::region::{Grid, Region};
use super::rng::SimRng;
use super::scene::SceneConfig;
use super::sensors::{NoiseLevels, SensorConfig, Sensors};
use super::{GripOutcome, NaoSim};

fn assert_close(actual: [f64; 3], expected: [f64; 3], tolerance: f64) {
    for axis in 0..3 {
        assert!(
            (actual[axis] - expected[axis]).abs() <= tolerance,
            "axis {axis}: {actual:?} vs {expected:?}"
        );
    }
}

#[test]
fn zero_pose_stretches_the_arm_forward() {
    // All joints at zero: the arm points straight ahead of the shoulder, so
    // every link offset simply adds up.
    let kinematics = right_arm_fk(&[0.0; 5]);
    assert_close(kinematics.hand_position(), [218.7, -113.0, 87.69], 1e-9);
    assert_close(kinematics.elbow, [105.0, -113.0, 100.0], 1e-9);
    assert_close(kinematics.wrist, [160.95, -113.0, 100.0], 1e-9);
    assert_close(kinematics.hand_direction(), [1.0, 0.0, 0.0], 1e-12);
}

#[test]
fn shoulder_pitch_of_90_degrees_hangs_the_arm_down() {
    let kinematics = right_arm_fk(&[90f64.to_radians(), 0.0, 0.0, 0.0, 0.0]);
    // Pitch about y turns +x into -z; the hand's -z offset turns into -x.
    assert_close(
        kinematics.hand_position(),
        [-12.31, -113.0, 100.0 - 218.7],
        1e-9,
    );
}

#[test]
fn elbow_roll_bends_the_forearm_towards_the_body() {
    let kinematics = right_arm_fk(&[0.0, 0.0, 0.0, 90f64.to_radians(), 0.0]);
    // Forearm turned +90 deg about z: it now points to the robot's left.
    assert_close(kinematics.wrist, [105.0, -113.0 + 55.95, 100.0], 1e-9);
    assert_close(kinematics.hand_direction(), [0.0, 1.0, 0.0], 1e-12);
}

#[test]
fn wrist_yaw_turns_the_hand_offset_around_the_forearm() {
    let kinematics = right_arm_fk(&[0.0, 0.0, 0.0, 0.0, 90f64.to_radians()]);
    // The -12.31 mm z offset is rotated about x onto +y.
    assert_close(
        kinematics.hand_position(),
        [218.7, -113.0 + 12.31, 100.0],
        1e-9,
    );
}

#[test]
fn top_camera_sits_above_and_in_front_of_the_neck() {
    let pose = kinematics::top_camera_pose(0.0, 0.0);
    assert_close(pose.translation, [58.71, 0.0, 126.5 + 63.64], 1e-9);
    let turned = kinematics::top_camera_pose(90f64.to_radians(), 0.0);
    assert_close(turned.translation, [0.0, 58.71, 126.5 + 63.64], 1e-9);
}

/// Uniform joint angles inside the limits, from a seeded generator.
fn random_angles(rng: &mut SimRng) -> ArmAngles {
    let mut res = [0.0; 5];
    for (angle, range) in res.iter_mut().zip(right_arm_limits()) {
        *angle = rng.uniform_in(range.min, range.max);
    }
    res
}

#[test]
fn ik_reaches_every_point_forward_kinematics_can_reach() {
    let mut rng = SimRng::seed_from_u64(7);
    let settings = IkSettings::default();
    let n_trials = 60;
    let mut n_reached = 0;
    for _ in 0..n_trials {
        let angles = random_angles(&mut rng);
        let target = right_arm_fk(&angles).hand_position();
        let solution = solve_ik(target, Approach::Free, &settings);
        assert!(within_arm_limits(&solution.angles), "{solution:?}");
        let reached_at = right_arm_fk(&solution.angles).hand_position();
        let error = kinematics::norm(kinematics::sub(reached_at, target));
        assert!((error - solution.position_error_mm).abs() < 1e-6);
        if solution.reached {
            n_reached += 1;
        }
    }
    // A numerical solver may miss a point at the very edge of the
    // workspace; it must not miss more than a few.
    assert!(
        n_reached >= n_trials - 2,
        "reached {n_reached} of {n_trials}"
    );
}

#[test]
fn ik_with_a_direction_meets_the_cone() {
    let mut rng = SimRng::seed_from_u64(11);
    let settings = IkSettings::default();
    for _ in 0..20 {
        let angles = random_angles(&mut rng);
        let kinematics = right_arm_fk(&angles);
        let approach = Approach::Along {
            direction: kinematics.hand_direction(),
            tolerance: 10f64.to_radians(),
        };
        let solution = solve_ik(kinematics.hand_position(), approach, &settings);
        assert!(within_arm_limits(&solution.angles));
        if solution.reached {
            let pointing = right_arm_fk(&solution.angles).hand_direction();
            let angle = kinematics::angle_between(pointing, kinematics.hand_direction());
            assert!(angle <= 10f64.to_radians() + 2e-3, "{angle}");
        }
    }
}

#[test]
fn ik_never_leaves_the_joint_limits_even_for_unreachable_targets() {
    let settings = IkSettings::default();
    for target in [
        [400.0, 0.0, 0.0],
        [0.0, -98.0, 100.0],
        [-200.0, 50.0, -300.0],
    ] {
        let solution = solve_ik(target, Approach::Free, &settings);
        assert!(!solution.reached, "{target:?}");
        assert!(within_arm_limits(&solution.angles), "{solution:?}");
    }
}

#[test]
fn calibrated_scene_reproduces_the_papers_observations() {
    let report = calibration_report(&NaoSim::default());
    let mismatches = paper_mismatches(&report);
    assert!(mismatches.is_empty(), "{report:#?}\n{mismatches:#?}");
}

#[test]
fn grip_outcomes_name_their_cause() {
    let sim = NaoSim::default();
    let inside = sim.grip_succeeds(18.0, -5.0);
    assert!(inside.success);
    assert_eq!(inside.outcome, GripOutcome::Reached);
    assert!(inside.solution.position_error_mm <= 10.0);
    assert!(within_arm_limits(&inside.solution.angles));
    let reached_at = right_arm_fk(&inside.solution.angles).hand_position();
    assert!(kinematics::norm(kinematics::sub(reached_at, inside.target)) <= 10.0);
    assert_eq!(
        sim.grip_succeeds(29.0, -5.0).outcome,
        GripOutcome::OutOfReach
    );
    assert_eq!(sim.grip_succeeds(18.0, 5.0).outcome, GripOutcome::OuterSide);
    assert_eq!(
        sim.grip_succeeds(13.0, -5.0).outcome,
        GripOutcome::TableCollision
    );
}

#[test]
fn the_paper_faults_fail_in_the_simulator() {
    // Section 5.5: the faulty knowledge admits 24-27 cm and -26..-29 deg;
    // those executions must fail while the true range succeeds.
    let sim = NaoSim::default();
    for distance in [24.5, 25.0, 26.0, 27.0] {
        assert!(!sim.grip_succeeds(distance, 0.0).success, "{distance}");
    }
    for angle in [-29.0, -27.0] {
        assert!(!sim.grip_succeeds(18.0, angle).success, "{angle}");
    }
    for distance in [16.0, 18.0, 20.0, 22.0] {
        assert!(sim.grip_succeeds(distance, -2.0).success, "{distance}");
    }
    // The near edge does not move with the angle: 15 cm takes the widest
    // range, nothing nearer succeeds.
    for angle in [0.0, -10.0, -20.0] {
        assert!(sim.grip_succeeds(15.0, angle).success, "{angle}");
        assert!(!sim.grip_succeeds(14.5, angle).success, "{angle}");
    }
}

#[test]
fn region_lookup_agrees_with_direct_checks() {
    let sim = NaoSim::default();
    let grid = Grid {
        distance_min_cm: 14.0,
        distance_max_cm: 24.0,
        distance_step_cm: 2.0,
        angle_min_deg: -30.0,
        angle_max_deg: 5.0,
        angle_step_deg: 5.0,
    };
    let region = sim.success_region(&grid);
    assert_eq!(region.distances_cm.len(), 6);
    assert_eq!(region.angles_deg.len(), 8);
    assert!(region.n_success() > 0);
    for (angle, row) in region.angles_deg.iter().zip(&region.success) {
        for (distance, ok) in region.distances_cm.iter().zip(row) {
            assert_eq!(region.contains(*distance, *angle), *ok);
            // Half a cell away still maps onto the same cell.
            assert_eq!(region.contains(distance + 0.9, angle - 2.4), *ok);
        }
    }
    assert!(!region.contains(40.0, 0.0));
    assert!(!region.contains(f64::NAN, 0.0));
}

#[test]
fn region_ranges_read_rows_and_columns() {
    let grid = Grid {
        distance_min_cm: 0.0,
        distance_max_cm: 4.0,
        distance_step_cm: 1.0,
        angle_min_deg: -2.0,
        angle_max_deg: 2.0,
        angle_step_deg: 1.0,
    };
    let region = Region::sweep(grid, |distance, angle| {
        (1.0..=3.0).contains(&distance) && angle <= 0.0
    });
    assert_eq!(region.distance_range_at(0.0), Some((1.0, 3.0)));
    assert_eq!(region.distance_range_at(1.0), None);
    assert_eq!(region.angle_range_at(2.0), Some((-2.0, 0.0)));
    assert_eq!(region.angle_range_at(0.0), None);
}

#[test]
fn rng_is_reproducible_and_roughly_normal() {
    let mut first = SimRng::seed_from_u64(42);
    let mut second = SimRng::seed_from_u64(42);
    let mut other = SimRng::seed_from_u64(43);
    let a: Vec<u64> = (0..8).map(|_| first.next_u64()).collect();
    let b: Vec<u64> = (0..8).map(|_| second.next_u64()).collect();
    let c: Vec<u64> = (0..8).map(|_| other.next_u64()).collect();
    assert_eq!(a, b);
    assert_ne!(a, c);
    let mut rng = SimRng::seed_from_u64(1);
    let n_samples = 20_000;
    let samples: Vec<f64> = (0..n_samples).map(|_| rng.normal(3.0, 2.0)).collect();
    let mean = samples.iter().sum::<f64>() / n_samples as f64;
    let variance = samples.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / n_samples as f64;
    assert!((mean - 3.0).abs() < 0.05, "{mean}");
    assert!((variance.sqrt() - 2.0).abs() < 0.05, "{variance}");
}

#[test]
fn exact_sensors_return_the_true_values() {
    let scene = SceneConfig::calibrated();
    let mut sensors = Sensors::new(SensorConfig::exact(5));
    for (distance, angle) in [(15.0, 0.0), (18.0, -12.5), (23.0, -25.0), (20.0, 8.0)] {
        let observation = sensors.observe(&scene, distance, angle);
        assert!(observation.in_view);
        assert!(
            (observation.distance_cm - distance).abs() < 1e-9,
            "{observation:?}"
        );
        assert!(
            (observation.angle_deg - angle).abs() < 1e-9,
            "{observation:?}"
        );
        assert!((SceneConfig::angle_of_head_yaw(observation.head_yaw) - angle).abs() < 1e-9);
    }
    assert_eq!(sensors.place(19.0), 19.0);
}

#[test]
fn quantised_sensors_err_by_less_than_a_pixel_allows() {
    let scene = SceneConfig::calibrated();
    let config = SensorConfig {
        noise: NoiseLevels::none(),
        quantise: true,
        ..SensorConfig::exact(0)
    };
    let mut sensors = Sensors::new(config);
    let observation = sensors.observe(&scene, 20.0, -10.0);
    assert_eq!(observation.size_px, observation.size_px.round());
    assert_eq!(observation.centre_px.0, observation.centre_px.0.round());
    // Half a pixel of size at about 250 px is 0.2%, well under 1 mm.
    assert!(
        (observation.distance_cm - 20.0).abs() < 0.1,
        "{observation:?}"
    );
    assert!(
        (observation.angle_deg + 10.0).abs() < 0.1,
        "{observation:?}"
    );
}

#[test]
fn noisy_sensors_replay_by_seed() {
    let scene = SceneConfig::calibrated();
    let run = |seed: u64| {
        let mut sensors = Sensors::new(SensorConfig::noisy(seed));
        (0..10)
            .map(|step| {
                let placed = sensors.place(18.0);
                let observation = sensors.observe(&scene, placed, -5.0 - step as f64);
                (placed, observation.distance_cm, observation.angle_deg)
            })
            .collect::<Vec<_>>()
    };
    let first = run(9);
    assert_eq!(first, run(9));
    assert_ne!(first, run(10));
    // Noise is present but of the documented size: centimetres, not metres.
    assert!(first.iter().any(|(placed, _, _)| *placed != 18.0));
    for (placed, distance, angle) in &first {
        assert!((placed - 18.0).abs() < 5.0);
        assert!((distance - placed).abs() < 3.0, "{distance} vs {placed}");
        assert!(angle.abs() < 20.0);
    }
}

#[test]
fn simulator_goto_uses_the_placement_error() {
    let mut exact = NaoSim::default();
    assert_eq!(exact.goto(17.0), 17.0);
    let mut noisy = NaoSim::new(SceneConfig::calibrated(), SensorConfig::noisy(3));
    let mut again = NaoSim::new(SceneConfig::calibrated(), SensorConfig::noisy(3));
    let placed: Vec<f64> = (0..5).map(|_| noisy.goto(17.0)).collect();
    let replayed: Vec<f64> = (0..5).map(|_| again.goto(17.0)).collect();
    assert_eq!(placed, replayed);
    assert!(placed.iter().any(|p| *p != 17.0));
}

#[test]
fn grip_results_round_trip_through_json() {
    let grip = NaoSim::default().grip_succeeds(18.0, -5.0);
    let text = serde_json::to_string(&grip).expect("plain data serialises");
    assert!(text.contains(r#""outcome":"reached""#), "{text}");
    let back: super::GripResult = serde_json::from_str(&text).expect("own output parses");
    assert_eq!(back, grip);
}
