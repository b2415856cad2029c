use super::*;
use crate::attributes::BoundKind;
use pddl_parse::ast::CompOp;

fn problem<'a>(op: CompOp, outlier: f64, td: &'a [f64], earlier: &'a [f64]) -> BoundProblem<'a> {
    BoundProblem {
        kind: BoundKind::of(op),
        outlier,
        td,
        earlier_failures: earlier,
        learning_rate: 1.0,
        resolution: 1e-6,
        margin: 0.0,
        noise: 0.0,
        noise_floor: 0.0,
        execution_sd: 0.0,
    }
}

const TD: &[f64] = &[16.0, 18.0, 20.0, 22.0];

/// (learner, op, outlier, earlier failures, expected LV, expected acceptance)
type Case = (
    LearnerKind,
    CompOp,
    f64,
    &'static [f64],
    f64,
    Result<(), Rejection>,
);

#[test]
fn learned_value_for_every_comparison_and_learner() {
    use LearnerKind::*;
    let cases: &[Case] = &[
        // Upper bounds: the outlier is above the TD.
        (Paper, CompOp::Lt, 25.0, &[], 24.0, Ok(())),
        (Paper, CompOp::Le, 25.0, &[], 24.0, Ok(())),
        (
            Paper,
            CompOp::Lt,
            23.0,
            &[],
            22.0,
            Err(Rejection::InTrainingData),
        ),
        // Non-strict: a bound at the success's value admits it.
        (Paper, CompOp::Le, 23.0, &[], 22.0, Ok(())),
        (Safe, CompOp::Lt, 25.0, &[], 22.0, Ok(())),
        (Safe, CompOp::Le, 25.0, &[], 22.0, Ok(())),
        (VersionSpace, CompOp::Lt, 25.0, &[23.0, 26.0], 22.5, Ok(())),
        (VersionSpace, CompOp::Le, 25.0, &[23.0], 22.5, Ok(())),
        // Lower bounds: the outlier is below the TD.
        (Paper, CompOp::Gt, 13.0, &[], 14.0, Ok(())),
        (Paper, CompOp::Ge, 13.0, &[], 14.0, Ok(())),
        (
            Paper,
            CompOp::Gt,
            15.0,
            &[],
            16.0,
            Err(Rejection::InTrainingData),
        ),
        (Paper, CompOp::Ge, 15.0, &[], 16.0, Ok(())),
        (Safe, CompOp::Gt, 13.0, &[], 16.0, Ok(())),
        (Safe, CompOp::Ge, 13.0, &[], 16.0, Ok(())),
        (VersionSpace, CompOp::Gt, 12.0, &[14.0], 15.0, Ok(())),
        (VersionSpace, CompOp::Ge, 12.0, &[14.0], 15.0, Ok(())),
    ];
    for (learner, op, outlier, earlier, expected, acceptance) in cases {
        let problem = problem(*op, *outlier, TD, earlier);
        let learned = learn(*learner, &problem).unwrap();
        assert_eq!(learned.value, *expected, "{learner:?} {op:?} {outlier}");
        assert_eq!(
            accept(*learner, &problem, learned.value),
            *acceptance,
            "{learner:?} {op:?} {outlier}"
        );
    }
}

#[test]
fn a_bound_that_still_admits_the_outlier_is_rejected() {
    // The paper's step from 22.5 towards 22 gives LV 21.5 < 22: it would
    // exclude a success.
    let problem = problem(CompOp::Lt, 22.5, TD, &[]);
    assert_eq!(
        accept(LearnerKind::Paper, &problem, 21.5),
        Err(Rejection::ExcludesSuccess)
    );
    // A non-strict bound at the outlier admits it.
    let problem = super::tests::problem(CompOp::Le, 25.0, TD, &[]);
    assert_eq!(
        accept(LearnerKind::Safe, &problem, 25.0),
        Err(Rejection::AdmitsOutlier)
    );
}

#[test]
fn version_space_margin_keeps_room_for_noise() {
    let mut problem = problem(CompOp::Lt, 25.0, TD, &[]);
    problem.margin = 0.5;
    assert_eq!(
        learn(LearnerKind::VersionSpace, &problem).unwrap().value,
        24.5
    );
    problem.margin = 10.0;
    // Never below the highest success.
    assert_eq!(
        learn(LearnerKind::VersionSpace, &problem).unwrap().value,
        22.0
    );
}

#[test]
fn line_fit_separates_successes_from_failures() {
    // Truth: y > -64 + 2.6 x.
    let successes: Vec<(f64, f64)> = [
        (16.0, -20.0),
        (16.0, -1.0),
        (18.0, -15.0),
        (20.0, -11.0),
        (22.0, -5.0),
        (22.0, -1.0),
    ]
    .to_vec();
    let failures = [(20.0, -16.0)];
    let fit = fit_line(&successes, &failures, (21.0, -20.0)).unwrap();
    assert!(fit.lower);
    for (x, y) in &successes {
        assert!(fit.admits(*x, *y), "success ({x}, {y})");
    }
    assert!(!fit.admits(21.0, -20.0));
    assert!(!fit.admits(20.0, -16.0));
}

#[test]
fn paper_learner_never_steps_past_the_nearest_success() {
    // Nearest success 22, outlier 22.5: a step of eta = 1 would give 21.5
    // and exclude the success; the step is half the gap instead.
    let problem = problem(CompOp::Lt, 22.5, TD, &[]);
    let learned = learn(LearnerKind::Paper, &problem).unwrap();
    assert_eq!(learned.value, 22.25);
    assert_eq!(accept(LearnerKind::Paper, &problem, learned.value), Ok(()));
    // Lower side, mirrored.
    let problem = super::tests::problem(CompOp::Gt, 15.6, TD, &[]);
    let learned = learn(LearnerKind::Paper, &problem).unwrap();
    assert!((learned.value - 15.8).abs() < 1e-9, "{}", learned.value);
}

#[test]
fn the_noise_margin_tolerates_successes_close_to_the_new_bound() {
    let mut problem = problem(CompOp::Lt, 25.0, TD, &[]);
    // 21.5 excludes the success at 22 ...
    assert_eq!(
        accept(LearnerKind::Paper, &problem, 21.5),
        Err(Rejection::ExcludesSuccess)
    );
    // ... by less than a noise margin of 1.
    problem.noise = 1.0;
    assert_eq!(accept(LearnerKind::Paper, &problem, 21.5), Ok(()));
}

#[test]
fn steep_line_moves_along_its_normal_by_at_most_the_larger_margin() {
    // The seed-17 line: 51 deg/cm between distance (margin 2 cm) and angle
    // (margin 0.2 deg).
    let original = LineFit {
        lower: true,
        c0: -1000.0,
        c1: 51.0,
        range: None,
    };
    let mut shifted = original;
    shifted.shift_by_noise(2.0, 0.2);
    let moved = original.normal_distance(shifted.c0 - original.c0);
    assert!(
        shifted.c0 > original.c0,
        "a lower limit moves up, into the successes"
    );
    assert!(moved <= 2.0 + 1e-9, "moved {moved} along the normal");
    // Seen along the angle axis a steep line's move is large, but no more
    // than the two worst cases the old rule added up.
    assert!(shifted.c0 - original.c0 < 0.2 + 51.0 * 2.0);
}

#[test]
fn flat_line_moves_by_the_slave_margin() {
    let mut line = LineFit {
        lower: false,
        c0: 5.0,
        c1: 0.0,
        range: None,
    };
    line.shift_by_noise(2.0, 0.2);
    assert!((line.c0 - 4.8).abs() < 1e-12, "c0 {}", line.c0);
}

#[test]
fn local_line_excludes_a_failure_inside_the_hull_and_no_success() {
    use crate::fixtures::{SEED9_FAILURES, SEED9_SUCCESSES};
    let successes = SEED9_SUCCESSES.to_vec();
    for failure in SEED9_FAILURES {
        assert_eq!(fit_line(&successes, &[], failure), None, "{failure:?}");
        let fit = fit_local_line(&successes, &[], failure).unwrap();
        assert!(fit.lower, "{fit:?}");
        let (lo, hi) = fit.range.unwrap();
        assert!(lo <= failure.0 && failure.0 <= hi, "{fit:?}");
        assert!(!fit.admits(failure.0, failure.1), "{failure:?}: {fit:?}");
        for (x, y) in &successes {
            assert!(fit.admits(*x, *y), "success ({x}, {y}): {fit:?}");
        }
        // Outside its interval the line holds nothing back.
        assert!(fit.admits(hi + 0.1, -30.0) && fit.admits(lo - 0.1, -30.0));
    }
}

#[test]
fn local_line_prefers_the_edge_that_excludes_more_failures() {
    use crate::fixtures::{SEED9_FAILURES, SEED9_SUCCESSES};
    let [first, second] = SEED9_FAILURES;
    let fit = fit_local_line(&SEED9_SUCCESSES, &[second], first).unwrap();
    let alone = fit_local_line(&SEED9_SUCCESSES, &[], first).unwrap();
    let excluded = |fit: &LineFit| {
        SEED9_FAILURES
            .iter()
            .filter(|(x, y)| !fit.admits(*x, *y))
            .count()
    };
    assert!(excluded(&fit) >= excluded(&alone), "{fit:?} vs {alone:?}");
}

#[test]
fn local_line_interval_ends_at_a_success_or_halfway_to_one() {
    use crate::fixtures::{SEED9_FAILURES, SEED9_SUCCESSES};
    let fit = fit_local_line(&SEED9_SUCCESSES, &[], SEED9_FAILURES[0]).unwrap();
    let (lo, hi) = fit.range.unwrap();
    let xs: Vec<f64> = SEED9_SUCCESSES.iter().map(|it| it.0).collect();
    let on_grid = |end: f64| {
        xs.contains(&end)
            || xs
                .iter()
                .any(|a| xs.iter().any(|b| ((a + b) / 2.0 - end).abs() < 1e-9))
    };
    assert!(on_grid(lo) && on_grid(hi), "{fit:?}");
    // Widened until the next success along x would be cut off.
    let next_above = xs
        .iter()
        .copied()
        .filter(|it| *it > hi)
        .fold(f64::INFINITY, f64::min);
    if next_above.is_finite() {
        assert!(
            SEED9_SUCCESSES
                .iter()
                .any(|it| it.0 == next_above && it.1 <= fit.at(it.0)),
            "{fit:?} stops before {next_above}"
        );
    }
}

/// Two readings of one master value that differ in their last bits are
/// one column: a local line's interval stops before the column holding a
/// success it would cut, never inside it (noise-free seed 9 of the
/// collective experiment: the interval ended "halfway" between 19.9 and
/// 19.900000000000002, rounded to 19.9, and refused a success there).
#[test]
fn a_local_line_interval_never_takes_in_a_column_it_cuts() {
    // The notch: successes above -4 everywhere, and low ones at x <= 19.9
    // and x >= 23 only, so a failure at (21, -5) is inside the hull of all
    // successes and a line under the high ones holds on an interval.
    let mut successes: Vec<(f64, f64)> = vec![
        (19.9, -10.1),
        (19.900000000000002, -0.9),
        (20.4, -3.0),
        (21.0, -3.5),
        (21.6, -3.0),
        (23.0, -10.0),
        (23.2, -1.0),
        (18.0, -12.0),
        (18.5, -1.0),
    ];
    successes.sort_by(|a, b| a.0.total_cmp(&b.0));
    let failure = (21.0, -5.0);
    let fit = fit_local_line(&successes, &[], failure).expect("a local line");
    assert!(!fit.admits(failure.0, failure.1), "{fit:?}");
    for (x, y) in &successes {
        assert!(fit.admits(*x, *y), "success ({x}, {y}): {fit:?}");
    }
    let (lo, _) = fit.range.unwrap();
    assert!(lo > 19.9 + 1e-3, "{fit:?}");
}

/// Rule "bracketing line": a failure inside the hull of even its four
/// nearest successes (the region bends there) is excluded by the line
/// through a success on either side of it along the master, on the
/// interval between them, which admits every success (noise-free seed 40
/// of the group experiment, whose repeat pass planned the failure again).
#[test]
fn a_bracketing_line_separates_a_failure_the_local_hulls_hold() {
    let successes = crate::fixtures::SEED40_SUCCESSES;
    let failure = (21.8, -5.3999999999999995);
    assert_eq!(fit_line(&successes, &[], failure), None);
    assert_eq!(fit_local_line(&successes, &[], failure), None);
    let fit = fit_bracketed_line(&successes, &[], failure).expect("a bracketing line");
    assert!(fit.lower, "{fit:?}");
    assert!(!fit.admits(failure.0, failure.1), "{fit:?}");
    for (x, y) in &successes {
        assert!(fit.admits(*x, *y), "success ({x}, {y}): {fit:?}");
    }
    let (lo, hi) = fit.range.unwrap();
    assert!(lo <= failure.0 && failure.0 <= hi, "{fit:?}");
}
