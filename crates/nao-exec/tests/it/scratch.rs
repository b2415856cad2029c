use nao_exec::experiment::*;
use nao_exec::experiment::adkra_learner::AdkraLearner;
#[test]
fn scratch_time() {
    let detector = match std::env::var("DET").as_deref() { Ok("density") => adkra::DetectorKind::Density, Ok("collective") => adkra::DetectorKind::Collective, _ => adkra::DetectorKind::Paper };
    let learner = match std::env::var("LRN").as_deref() { Ok("safe") => adkra::LearnerKind::Safe, Ok("vs") => adkra::LearnerKind::VersionSpace, _ => adkra::LearnerKind::Paper };
    let noise = std::env::var("NOISE").is_ok();
    let robot = if std::env::var("TRUTH").is_ok() { KitchenRobot::TrueModel } else { KitchenRobot::Sim };
    for scenario in KitchenScenario::ALL {
        let start = std::time::Instant::now();
        let config = KitchenConfig { episodes: 100, noise, robot, ..KitchenConfig::default() };
        let mut factory = |d: &pddl_parse::Domain, p: &pddl_parse::Problem| -> Result<Box<dyn Learner>, ExperimentError> {
            let config = adkra::Config { detector, learner, ..adkra::Config::default() };
            Ok(Box::new(AdkraLearner::new(d.clone(), p.clone(), config, None)?))
        };
        let result = run_kitchen(scenario, &config, &mut factory, None, &mut |_, _| {}).unwrap();
        eprintln!("{} {:?} without {} learning {} repeat {} unsolv {} {:?}", scenario.name(), start.elapsed(), result.without.failures, result.learning.failures, result.repeat.failures, result.repeat.unsolvable, result.detection());
        eprintln!("   {}", pddl_parse::print_problem(result.refined_problem.as_ref().unwrap()).lines().filter(|l| l.contains("dis") || l.contains("hwangle") ).collect::<Vec<_>>().join(" "));
    }
}
