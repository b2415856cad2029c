//! Random experience over a success region that is not convex, through the
//! whole engine: whatever the order of successes and failures, ADKRA does
//! not fail, its refined files parse and the planner grounds them.

use std::time::Duration;

use adkra::{Config, DetectorKind, LearnerKind};
use proptest::prelude::*;

use crate::{grip_line, noisy_kitchen_config, run, workspace};

/// The simulator's lower angle edge (deg) against the distance (cm),
/// bent the wrong way between 17 and 19 and between 21 and 22.
fn lower_edge(distance: f64) -> f64 {
    const EDGE: [(f64, f64); 7] = [
        (15.0, -21.9),
        (17.0, -16.5),
        (19.0, -13.3),
        (20.0, -10.2),
        (21.0, -6.8),
        (22.0, -4.2),
        (23.0, -1.8),
    ];
    let idx = EDGE
        .windows(2)
        .position(|it| distance <= it[1].0)
        .unwrap_or(EDGE.len() - 2);
    let ((x0, y0), (x1, y1)) = (EDGE[idx], EDGE[idx + 1]);
    y0 + (y1 - y0) * (distance - x0) / (x1 - x0)
}

fn experience(points: &[(f64, f64)]) -> String {
    noisy_experience(points, &[])
}

/// As the robot would see it: the outcome is decided where it really
/// stood, `placement[i]` cm from the reading (0 when absent).
fn noisy_experience(points: &[(f64, f64)], placement: &[f64]) -> String {
    points
        .iter()
        .enumerate()
        .map(|(idx, (distance, angle))| {
            let real = distance + placement.get(idx).copied().unwrap_or(0.0);
            let outcome = if *angle > lower_edge(real) && real > 15.0 && real < 23.0 {
                "succeeded"
            } else {
                "failed"
            };
            grip_line(*distance, *angle, outcome) + "\n"
        })
        .collect()
}

fn point() -> impl Strategy<Value = (f64, f64)> {
    // On the 0.1 grid, as the experiment's problems are.
    (155..230i32, -240..-1i32).prop_map(|(d, a)| (f64::from(d) / 10.0, f64::from(a) / 10.0))
}

fn kitchen_files() -> (String, String) {
    let read = |path: &str| std::fs::read_to_string(workspace().join(path)).unwrap();
    (
        read("corpus/nao-kitchen/domain.pddl"),
        read("corpus/nao-kitchen/faults/collective.pddl"),
    )
}

fn assert_plannable(run: &crate::Run) -> Result<(), TestCaseError> {
    let (domain, problem) = crate::parse(&run.domain, &run.problem);
    let planner_config = planner::Config {
        timeout: Some(Duration::from_secs(5)),
        ..planner::Config::default()
    };
    let status = planner::solve(&domain, &problem, &planner_config).status;
    prop_assert!(
        matches!(
            status,
            planner::Status::Solved { .. } | planner::Status::Unsolvable
        ),
        "{status:?}\n{}",
        run.domain
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// With noise margins and outcomes decided away from the readings
    /// (placement error), successes and failures overlap: the margin rules,
    /// the confirmation within the margin and the widening all run.
    #[test]
    fn noisy_experience_with_margins_refines_into_plannable_files(
        points in proptest::collection::vec(point(), 8..60),
        placement in proptest::collection::vec(-16..16i32, 60),
    ) {
        let (domain, problem) = kitchen_files();
        let placement: Vec<f64> = placement.iter().map(|it| f64::from(*it) / 10.0).collect();
        let run = run(
            &domain,
            &problem,
            &noisy_experience(&points, &placement),
            noisy_kitchen_config(),
        );
        assert_plannable(&run)?;
    }

    #[test]
    fn random_experience_over_a_bent_region_refines_into_plannable_files(
        points in proptest::collection::vec(point(), 8..60),
    ) {
        let (domain, problem) = kitchen_files();
        // The first five are successes, as a robot's history would start.
        let mut points = points;
        for (idx, (distance, angle)) in [(16.0, -5.0), (18.0, -3.0), (20.0, -2.0), (22.0, -1.0), (17.0, -10.0)]
            .into_iter()
            .enumerate()
        {
            points.insert(idx, (distance, angle));
        }
        let config = Config {
            detector: DetectorKind::Collective,
            learner: LearnerKind::Paper,
            ..Config::default()
        };
        let run = run(&domain, &problem, &experience(&points), config);
        assert_plannable(&run)?;
    }
}
