//! Bounded exploration in the procedure (issue 25): whatever the budget,
//! the seed and the scenario, the probes' predicted failures never exceed
//! the budget's share of the tasks seen so far, at any point of the run,
//! and a budget of 0 never probes.

use proptest::prelude::*;

use crate::support::run_kitchen_collective;
use experiment::{KitchenConfig, KitchenScenario};

const SCENARIOS: [KitchenScenario; 4] = [
    KitchenScenario::Distance,
    KitchenScenario::Angle,
    KitchenScenario::Collective,
    KitchenScenario::Group,
];

proptest! {
    // Each case is a whole noisy run of three passes: few cases, short runs.
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]
    #[test]
    fn exploration_never_exceeds_its_budget(
        budget in prop_oneof![Just(0.0), 0.5f64..30.0],
        seed in 1u64..10_000,
        scenario in 0..SCENARIOS.len(),
    ) {
        let config = KitchenConfig {
            episodes: 40,
            seed,
            noise: true,
            explore_budget: budget,
            ..KitchenConfig::default()
        };
        let result = run_kitchen_collective(SCENARIOS[scenario], &config, &mut |_, _| {});
        if budget == 0.0 {
            prop_assert!(result.probes.is_empty(), "{:?}", result.probes);
        }
        // Only the learning pass explores; its tasks are counted as they
        // come, so after episode `k` (0-based) at most `budget (k + 1) /
        // 100` expected failures are spent.
        let mut spent = 0.0;
        for probe in &result.probes {
            prop_assert_eq!(probe.pass.as_str(), "learning");
            prop_assert!(probe.risk > 0.0 && probe.risk <= 1.0, "{probe:?}");
            spent += probe.risk;
            let allowed = budget * (probe.episode + 1) as f64 / 100.0;
            prop_assert!(spent <= allowed + 1e-9, "{} spent {spent} > {allowed} at episode {}", result.name, probe.episode);
        }
    }
}
