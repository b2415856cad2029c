use super::*;

fn rows(values: &[&[f64]]) -> Vec<Vec<Option<f64>>> {
    values
        .iter()
        .map(|row| row.iter().map(|it| Some(*it)).collect())
        .collect()
}

fn detect(detector: &dyn Detector, td: &[&[f64]], failed: &[f64]) -> Vec<(usize, AnomalyKind)> {
    let td_rows = rows(td);
    let failed: Vec<Option<f64>> = failed.iter().map(|it| Some(*it)).collect();
    let resolution = vec![1e-6; failed.len()];
    let input = DetectionInput {
        td_rows: &td_rows,
        kept: &[],
        failed: &failed,
        resolution: &resolution,
        noise: &[],
    };
    detector
        .detect(&input)
        .into_iter()
        .map(|it| (it.attribute.0, it.kind))
        .collect()
}

#[test]
fn paper_reports_values_not_in_td() {
    let td: &[&[f64]] = &[&[18.0, -10.0], &[20.0, -12.0], &[22.0, -5.0]];
    assert_eq!(
        detect(&PaperDetector, td, &[25.0, -10.0]),
        [(0, AnomalyKind::Point)]
    );
    assert_eq!(detect(&PaperDetector, td, &[20.0, -10.0]), []);
}

#[test]
fn paper_resolution_makes_close_values_equal() {
    let td_rows = rows(&[&[18.0], &[20.0]]);
    let failed = [Some(20.4)];
    let input = DetectionInput {
        td_rows: &td_rows,
        kept: &[],
        failed: &failed,
        resolution: &[0.5],
        noise: &[],
    };
    assert!(PaperDetector.detect(&input).is_empty());
    let input = DetectionInput {
        resolution: &[0.1],
        ..input
    };
    assert_eq!(PaperDetector.detect(&input).len(), 1);
}

#[test]
fn density_ignores_new_values_inside_the_td_and_one_noisy_success() {
    let mut td: Vec<Vec<f64>> = (16..=22)
        .flat_map(|it| [it as f64, it as f64])
        .map(|it| vec![it])
        .collect();
    // One noisy success far out, next to the failing value.
    td.push(vec![26.0]);
    let td: Vec<&[f64]> = td.iter().map(Vec::as_slice).collect();
    let detector = DensityDetector {
        k: 3,
        threshold: 3.0,
    };
    assert_eq!(detect(&detector, &td, &[19.5]), []);
    assert_eq!(detect(&detector, &td, &[26.5]), [(0, AnomalyKind::Point)]);
    // The paper's exact test calls the in-between value anomalous.
    assert_eq!(
        detect(&PaperDetector, &td, &[19.5]),
        [(0, AnomalyKind::Point)]
    );
}

#[test]
fn collective_finds_a_pair_outside_the_hull_of_normal_values() {
    // Successes: the angle's lower limit rises with the distance.
    let td: &[&[f64]] = &[
        &[15.0, -24.0],
        &[15.0, -1.0],
        &[18.0, -16.0],
        &[20.0, -11.0],
        &[22.0, -6.0],
        &[22.0, -1.0],
        &[18.0, -2.0],
    ];
    let detector = CollectiveDetector {
        point: DensityDetector {
            k: 3,
            threshold: 3.0,
        },
    };
    assert_eq!(
        detect(&detector, td, &[21.0, -20.0]),
        [(0, AnomalyKind::Collective)]
    );
    assert_eq!(detect(&detector, td, &[17.0, -10.0]), []);
}

#[test]
fn hull_distance() {
    let hull = collective::convex_hull(vec![
        (0.0, 0.0),
        (1.0, 0.0),
        (1.0, 1.0),
        (0.0, 1.0),
        (0.5, 0.5),
    ]);
    assert_eq!(hull.len(), 4);
    assert_eq!(collective::distance_outside(&hull, (0.5, 0.5)), 0.0);
    assert!((collective::distance_outside(&hull, (2.0, 0.5)) - 1.0).abs() < 1e-12);
}

#[test]
fn collective_reports_a_value_just_past_the_last_success() {
    // The angle scenario's edge: successes down to -14.8 deg, a failure at
    // -14.9 is close to its neighbours (no density anomaly) but beyond all
    // of them, which Algorithm 2's not-in-TD test sees.
    let td: Vec<[f64; 2]> = [
        -0.4, -1.5, -3.9, -4.2, -10.5, -12.4, -14.0, -14.3, -14.6, -14.8,
    ]
    .iter()
    .map(|angle| [18.0, *angle])
    .collect();
    let td: Vec<&[f64]> = td.iter().map(|it| &it[..]).collect();
    let density = DensityDetector {
        k: 3,
        threshold: 3.0,
    };
    assert_eq!(detect(&density, &td, &[18.0, -14.9]), []);
    let collective = CollectiveDetector { point: density };
    assert_eq!(
        detect(&collective, &td, &[18.0, -14.9]),
        [(1, AnomalyKind::Point)]
    );
    // Inside the range it stays normal.
    assert_eq!(detect(&collective, &td, &[18.0, -14.7]), []);
}

#[test]
fn no_collective_anomaly_with_an_attribute_that_is_only_noise() {
    // A fixed angle read with 0.1 deg of scatter: normalised by its own
    // spread the scatter looks like structure; within twice its noise
    // margin it is none.
    let td_rows = rows(&[
        &[16.0, -2.0],
        &[18.0, -2.1],
        &[20.0, -1.9],
        &[22.0, -2.05],
        &[17.0, -1.95],
    ]);
    let failed = [Some(21.0), Some(-2.08)];
    let resolution = [1e-6, 1e-6];
    let detector = CollectiveDetector {
        point: DensityDetector::from_config(&crate::Config::default()),
    };
    let mut input = DetectionInput {
        td_rows: &td_rows,
        kept: &[],
        failed: &failed,
        resolution: &resolution,
        noise: &[],
    };
    let collective = |input: &DetectionInput<'_>| {
        detector
            .detect(input)
            .iter()
            .any(|it| it.kind == AnomalyKind::Collective)
    };
    assert!(collective(&input));
    input.noise = &[1.0, 0.2];
    assert!(!collective(&input));
}

#[test]
fn collective_finds_a_pair_inside_the_hull_but_outside_its_neighbourhood() {
    use crate::fixtures::{SEED9_FAILURES, SEED9_SUCCESSES};
    let td: Vec<[f64; 2]> = SEED9_SUCCESSES.iter().map(|it| [it.0, it.1]).collect();
    let td: Vec<&[f64]> = td.iter().map(|it| it.as_slice()).collect();
    let detector = CollectiveDetector {
        point: DensityDetector {
            k: 3,
            threshold: 3.0,
        },
    };
    for (x, y) in SEED9_FAILURES {
        assert_eq!(
            detect(&detector, &td, &[x, y]),
            [(0, AnomalyKind::Collective)],
            "({x}, {y})"
        );
    }
    // Among successes on every side: normal.
    assert_eq!(detect(&detector, &td, &[18.0, -7.0]), []);
    // Sensing noise as wide as the notch hides it.
    let td_rows = rows(&td);
    let failed = [Some(20.8), Some(-7.8)];
    let input = DetectionInput {
        td_rows: &td_rows,
        kept: &[],
        failed: &failed,
        resolution: &[1e-6, 1e-6],
        noise: &[1.0, 0.2],
    };
    assert!(detector.detect(&input).is_empty());
}

#[test]
fn a_value_at_the_td_extreme_but_for_rounding_is_still_tested_as_a_pair() {
    // Noise-free seed 13: the failed angle read -14.900000000000006, the
    // lowest success -14.899999999999999; the pair is far outside the hull.
    let td: &[&[f64]] = &[
        &[15.6, -14.899999999999999],
        &[18.6, -14.1],
        &[16.0, -1.0],
        &[21.6, -5.1],
        &[22.5, -1.6],
    ];
    let detector = CollectiveDetector {
        point: DensityDetector {
            k: 3,
            threshold: 3.0,
        },
    };
    assert_eq!(
        detect(&detector, td, &[22.4, -14.900000000000006]),
        [(0, AnomalyKind::Collective)]
    );
}
