use nao_exec::experiment::*;
#[test]
fn scratch_time() {
    for noise in [false, true] {
        for scenario in KitchenScenario::ALL {
            let start = std::time::Instant::now();
            let config = KitchenConfig {
                episodes: 100,
                noise,
                ..KitchenConfig::default()
            };
            let mut factory = |d: &pddl_parse::Domain,
                               p: &pddl_parse::Problem|
             -> Result<Box<dyn Learner>, ExperimentError> {
                Ok(Box::new(NoLearning {
                    domain: d.clone(),
                    problem: p.clone(),
                }))
            };
            let mut store =
                adkra::store::ExperienceStore::open(format!("/tmp/scratch-{}.db", scenario.name()))
                    .unwrap();
            let result = run_kitchen(
                scenario,
                &config,
                &mut factory,
                Some(&mut store),
                &mut |_, _| {},
            )
            .unwrap();
            eprintln!(
                "{} noise={noise} {:?} without {} learning {} repeat {} unsolv {} obs {:?}",
                scenario.name(),
                start.elapsed(),
                result.without.failures,
                result.learning.failures,
                result.repeat.failures,
                result.repeat.unsolvable,
                result.detection()
            );
        }
    }
}
