//! The noise-free targets, on more than the default seed: the
//! repeat pass of the collective and group scenarios has no failure at the
//! seeds that used to miss (2 and 8: the curved success region; 3, 9, 13,
//! 20, 26, 29 and 40: where it is not even convex) and refuses no task the
//! robot can do (seeds 2, 4, 6 and 9 of the collective scenario, 4, 13
//! and 40 of the group one used to: issue 25), and
//! Table 1's precision and TPR are at least 98%. Full 100-episode runs:
//! the property is about the procedure, not a shortened one.
//! `cargo xtask bench experiment --seeds 1-10` measures all seeds and the
//! noisy targets.

use crate::support::{run_kitchen_collective, run_kitchen_learner};
use experiment::{KitchenConfig, KitchenScenario, ScenarioResult};

fn run(scenario: KitchenScenario, seed: u64) -> ScenarioResult {
    let config = KitchenConfig {
        episodes: 100,
        seed,
        ..KitchenConfig::default()
    };
    run_kitchen_collective(scenario, &config, &mut |_, _| {})
}

#[test]
fn noise_free_targets_hold_beyond_the_default_seed() {
    for seed in [2, 3, 4, 6, 8, 9, 13, 20, 26, 29, 40] {
        for scenario in [KitchenScenario::Collective, KitchenScenario::Group] {
            let result = run(scenario, seed);
            let detection = result.detection();
            let label = format!("{} seed {seed}: {detection:?}", result.name);
            assert!(result.without.failures > 0, "{label}");
            assert_eq!(result.repeat.failures, 0, "{label}");
            assert_eq!(result.over_cautious, Some(0), "{label}");
            assert!(detection.precision.is_none_or(|it| it >= 0.98), "{label}");
            assert!(detection.tpr.is_none_or(|it| it >= 0.98), "{label}");
        }
    }
}

/// The paper learner's noisy targets at the seed that used to miss them
/// (seed 18's collective experiment: 5 repeat failures, two
/// placement-short grips that a rejected `mindis` let through and three
/// past a loose learned line). The estimate learner, which refuses far
/// fewer tasks the robot can do, is measured over 40 seeds instead
/// (`docs/benchmarks`): in the collective scenario no rule meets both
/// noisy bars on every seed.
#[test]
fn noisy_targets_hold_at_the_seed_that_missed_them() {
    let config = KitchenConfig {
        episodes: 100,
        seed: 18,
        noise: true,
        ..KitchenConfig::default()
    };
    let result = run_kitchen_learner(
        KitchenScenario::Collective,
        &config,
        adkra::LearnerKind::Paper,
        &mut |_, _| {},
    );
    let detection = result.detection();
    let label = format!("{}: {detection:?}", result.name);
    assert!(result.without.failures > 0, "{label}");
    assert!(
        result.repeat.failures <= 3,
        "{label}, {} repeat failures",
        result.repeat.failures
    );
    assert!(detection.precision.is_none_or(|it| it >= 0.90), "{label}");
}
