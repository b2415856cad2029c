//! The paper's testing procedure (section 5.1), reproduced:
//!
//! 1. make the KB faulty (a scenario's bounds);
//! 2. generate N random problems;
//! 3. plan each;
//! 4. execute each plan: **without ADKRA** (count failures), then again
//!    **with ADKRA** (the learning pass: every execution is stored and fed
//!    to the learner, which refines after each failure);
//! 5. the **repeat pass**: plan and execute the same N problems with the
//!    refined knowledge, counting failures.
//!
//! Each task ends at its first failure (no replanning), as in the paper,
//! so a pass's failure count is the number of episodes that failed. Every
//! pass is recorded in the experience store (step 4: every success joins
//! TD, in every pass); the pass without ADKRA hands its executions to the
//! learner as history only ([`Learner::record`]), so the learning pass
//! starts with that TD, and the repeat pass does not learn. Detection is scored per failure of the learning pass against
//! the causes the robot reports (the simulator and the true model know
//! them): the paper's Table 1.
//!
//! [`run_procedure`] is domain-independent: [`kitchen`] builds the NAO
//! scenarios, [`benchmark`] the true-model runs on benchmark domains.

pub mod adkra_learner;
pub mod benchmark;
pub mod kitchen;
pub mod learner;
pub mod report;

use std::collections::BTreeSet;

use adkra::store::ExperienceStore;
use pddl_parse::{Domain, Problem};

use crate::backend::{KitchenWorld, NaoBackend, TrueModelBackend};
use crate::exec::{
    Backend, ExecError, Executor, ExecutorConfig, StaticKnowledge, TaskOutcome, TaskReport,
};
use crate::sim::sensors::SensorConfig;
use crate::sim::NaoSim;

pub use kitchen::KitchenScenario;
pub use learner::{EpisodeKnowledge, KnowledgeFunctions, Learner, NoLearning, RecordingKnowledge};
pub use report::{DetectionCounts, FailureObservation, PassResult, ScenarioResult};

/// Why an experiment could not run.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// The loop failed.
    #[error(transparent)]
    Exec(#[from] ExecError),
    /// A generated or given model is unusable.
    #[error("{0}")]
    Model(String),
}

/// The three passes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Pass {
    /// Faulty KB, no learning.
    Without,
    /// Faulty KB, learning after each execution.
    Learning,
    /// Refined KB, no learning.
    Repeat,
}

impl Pass {
    /// All three, in order.
    pub const ALL: [Pass; 3] = [Pass::Without, Pass::Learning, Pass::Repeat];

    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Pass::Without => "without ADKRA",
            Pass::Learning => "learning",
            Pass::Repeat => "repeat",
        }
    }

    /// The seed of the simulated NAO's noise in episode `index` of this
    /// pass: one stream per (pass, episode), so runs are reproducible and
    /// passes see independent noise.
    pub fn noise_seed(self, seed: u64, index: usize) -> u64 {
        seed.wrapping_mul(0x9e37_79b9_7f4a_7c15)
            .wrapping_add(self.salt() << 32)
            .wrapping_add(index as u64)
    }

    fn salt(self) -> u64 {
        match self {
            Pass::Without => 0x5741,
            Pass::Learning => 0x4c45,
            Pass::Repeat => 0x5245,
        }
    }
}

/// Makes the robot for one episode of one pass.
pub type RobotFactory<'a> =
    dyn FnMut(Pass, usize) -> Result<Box<dyn Backend>, ExperimentError> + 'a;

/// Makes the learner from the KB domain and the first episode's problem.
pub type LearnerFactory<'a> =
    dyn FnMut(&Domain, &Problem) -> Result<Box<dyn Learner>, ExperimentError> + 'a;

/// A procedure's inputs.
pub struct Procedure<'a> {
    /// The scenario's name in reports.
    pub name: String,
    /// The faulty KB's domain.
    pub domain: Domain,
    /// One faulty-KB problem per episode.
    pub problems: Vec<Problem>,
    /// The bound functions (lower case) whose `:init` values are the
    /// knowledge the learner refines.
    pub bound_functions: BTreeSet<String>,
    /// The robot.
    pub robot: &'a mut RobotFactory<'a>,
    /// Planner settings.
    pub planner: planner::Config,
    /// The robot's known sensor-noise margin per observed function, handed
    /// to the learner ([`Learner::set_noise_margins`]); empty when exact.
    pub noise_margins: Vec<(String, f64)>,
    /// The readings' own sensing noise margin per observed function
    /// ([`Learner::set_sensor_noise`]); empty when exact.
    pub sensor_noise: Vec<(String, f64)>,
}

/// Runs one task of the procedure: the in-process loop ([`InProcess`]), or
/// a planning system elsewhere (`ros`'s experiment over ROSPlan).
pub trait TaskRunner {
    /// Plans and executes episode `index` of `pass`; `problem` is the
    /// episode under the faulty KB (the runner plans it with what its
    /// learner knows in the learning and repeat passes).
    fn run_task(
        &mut self,
        pass: Pass,
        index: usize,
        problem: &Problem,
    ) -> Result<TaskReport, ExperimentError>;
    /// The refined domain and the learner's problem (its bounds).
    fn refined(&mut self) -> Result<(Domain, Problem), ExperimentError>;
}

/// Runs the three passes over `problems`; `on_episode` is called after each
/// episode (for a progress bar).
pub fn run_passes(
    name: &str,
    problems: &[Problem],
    runner: &mut dyn TaskRunner,
    on_episode: &mut dyn FnMut(Pass, usize),
) -> Result<ScenarioResult, ExperimentError> {
    if problems.is_empty() {
        return Err(ExperimentError::Model("no episodes".into()));
    }
    let mut result = ScenarioResult::new(name, problems.len());
    for pass in Pass::ALL {
        for (index, problem) in problems.iter().enumerate() {
            let report = runner.run_task(pass, index, problem)?;
            match pass {
                Pass::Without => result.without.add(&report),
                Pass::Learning => {
                    result.learning.add(&report);
                    result.observations.extend(report::observations(&report));
                }
                Pass::Repeat => result.repeat.add(&report),
            }
            on_episode(pass, index);
        }
    }
    let (domain, problem) = runner.refined()?;
    result.refined_domain = Some(domain);
    result.refined_problem = Some(problem);
    Ok(result)
}

/// Runs the three passes in process; `on_episode` is called after each
/// episode (for a progress bar).
pub fn run_procedure(
    procedure: Procedure<'_>,
    make_learner: &mut LearnerFactory<'_>,
    store: Option<&mut ExperienceStore>,
    on_episode: &mut dyn FnMut(Pass, usize),
) -> Result<ScenarioResult, ExperimentError> {
    let Procedure {
        name,
        domain,
        problems,
        bound_functions,
        robot,
        planner,
        noise_margins,
        sensor_noise,
    } = procedure;
    let Some(first) = problems.first() else {
        return Err(ExperimentError::Model("no episodes".into()));
    };
    // One experience for the whole procedure (step 4: every successful
    // execution joins TD, in every pass): the pass without ADKRA records
    // its executions, so the learning pass starts with that history.
    let mut learner = make_learner(&domain, first)?;
    learner.set_noise_margins(&noise_margins)?;
    learner.set_sensor_noise(&sensor_noise)?;
    let mut runner = InProcess {
        knowledge_functions: KnowledgeFunctions::new(bound_functions, &domain),
        domain,
        learner,
        robot,
        store,
        config: ExecutorConfig {
            planner,
            max_replans: 0,
            max_unknown: 3,
        },
    };
    run_passes(&name, &problems, &mut runner, on_episode)
}

/// The procedure's tasks run by [`Executor::run_task`] on a robot from the
/// factory, with the learner in this process.
pub struct InProcess<'a, 's> {
    domain: Domain,
    knowledge_functions: KnowledgeFunctions,
    learner: Box<dyn Learner>,
    robot: &'a mut RobotFactory<'a>,
    store: Option<&'s mut ExperienceStore>,
    config: ExecutorConfig,
}

impl TaskRunner for InProcess<'_, '_> {
    fn run_task(
        &mut self,
        pass: Pass,
        index: usize,
        problem: &Problem,
    ) -> Result<TaskReport, ExperimentError> {
        let mut backend = (self.robot)(pass, index)?;
        let mut executor = Executor::new(
            &mut *backend,
            self.store.as_deref_mut(),
            self.config.clone(),
        );
        let report = match pass {
            Pass::Without => executor.run_task(&mut RecordingKnowledge {
                learner: &mut *self.learner,
                domain: self.domain.clone(),
                problem: problem.clone(),
            }),
            Pass::Learning => executor.run_task(&mut EpisodeKnowledge::new(
                &mut *self.learner,
                problem.clone(),
                self.knowledge_functions.clone(),
            )),
            Pass::Repeat => executor.run_task(&mut StaticKnowledge {
                domain: self.learner.domain().clone(),
                problem: learner::transplant_knowledge(
                    self.learner.problem(),
                    problem,
                    &self.knowledge_functions,
                ),
            }),
        }?;
        Ok(report)
    }

    fn refined(&mut self) -> Result<(Domain, Problem), ExperimentError> {
        Ok((
            self.learner.domain().clone(),
            self.learner.problem().clone(),
        ))
    }
}

/// Which robot the kitchen scenarios run on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KitchenRobot {
    /// The kinematic simulator: IK decides, the camera senses.
    Sim,
    /// The true-model backend on `truth-domain.pddl`.
    TrueModel,
}

/// Settings of a kitchen run.
#[derive(Debug, Clone)]
pub struct KitchenConfig {
    /// Episodes per scenario.
    pub episodes: usize,
    /// Seed of the problems and of the sensor noise.
    pub seed: u64,
    /// Simulated NAO sensor noise (camera, encoder, placement) on or off.
    pub noise: bool,
    /// The robot.
    pub robot: KitchenRobot,
    /// Planner settings.
    pub planner: planner::Config,
    /// With noise: the learner's noise margins in standard deviations of
    /// the readings' noise ([`kitchen::DEFAULT_MARGIN_SD`]).
    pub margin_sd: f64,
}

impl Default for KitchenConfig {
    fn default() -> KitchenConfig {
        KitchenConfig {
            episodes: 100,
            seed: 1,
            noise: false,
            robot: KitchenRobot::Sim,
            planner: planner::Config::default(),
            margin_sd: kitchen::DEFAULT_MARGIN_SD,
        }
    }
}

/// The kitchen's bounds: the distance and angle rules.
pub fn kitchen_bound_functions() -> BTreeSet<String> {
    ["mindis", "maxdis", "minhwangle", "maxhwangle"]
        .into_iter()
        .map(String::from)
        .collect()
}

/// One kitchen scenario's inputs: its episodes, under the faulty KB and
/// under the truth, and what its learner is told about the robot's noise.
pub struct KitchenSetup {
    /// The scenario.
    pub scenario: KitchenScenario,
    /// The faulty KB's domain.
    pub domain: Domain,
    /// The episodes.
    pub episodes: Vec<kitchen::KitchenEpisode>,
    /// Their problems under the faulty KB.
    pub problems: Vec<Problem>,
    /// The learner's noise margins ([`Learner::set_noise_margins`]).
    pub noise_margins: Vec<(String, f64)>,
    /// The readings' sensing noise ([`Learner::set_sensor_noise`]).
    pub sensor_noise: Vec<(String, f64)>,
    truth_domain: Domain,
    truths: Vec<Problem>,
}

impl KitchenSetup {
    /// The scenario's episodes for `config`.
    pub fn new(
        scenario: KitchenScenario,
        config: &KitchenConfig,
    ) -> Result<KitchenSetup, ExperimentError> {
        let model = |error: String| ExperimentError::Model(error);
        let episodes = scenario.episodes(config.episodes, config.seed);
        let domain = kitchen::parse_domain_text(kitchen::KB_DOMAIN).map_err(model)?;
        let truth_domain = kitchen::parse_domain_text(kitchen::TRUTH_DOMAIN).map_err(model)?;
        let problems = episodes
            .iter()
            .map(|it| kitchen::parse_problem_text(&it.kb_problem_text).map_err(model))
            .collect::<Result<Vec<_>, _>>()?;
        let truths = episodes
            .iter()
            .map(|it| kitchen::parse_problem_text(&it.truth_problem_text).map_err(model))
            .collect::<Result<Vec<_>, _>>()?;
        let noisy_sim = config.noise && config.robot == KitchenRobot::Sim;
        Ok(KitchenSetup {
            scenario,
            domain,
            episodes,
            problems,
            noise_margins: if noisy_sim {
                kitchen::nao_noise_margins(config.margin_sd)
            } else {
                Vec::new()
            },
            sensor_noise: if noisy_sim {
                kitchen::nao_sensor_noise()
            } else {
                Vec::new()
            },
            truth_domain,
            truths,
        })
    }

    /// The simulated NAO of episode `index` of `pass`, as [`run_kitchen`]
    /// makes it.
    pub fn simulated_robot(
        &self,
        config: &KitchenConfig,
        pass: Pass,
        index: usize,
    ) -> Result<NaoBackend<NaoSim>, ExperimentError> {
        simulated_nao(
            &self.domain,
            &self.problems[index],
            config.noise,
            pass.noise_seed(config.seed, index),
        )
    }

    /// Adds what the paper reports beside the passes: its Table 1 row, and
    /// how many episodes the true robot cannot do.
    pub fn finish(&self, result: &mut ScenarioResult, config: &KitchenConfig) {
        result.paper = Some(self.scenario.paper_counts());
        let reference_arm = NaoSim::default();
        // Per episode: can the true robot do it (`None`: the planner could
        // not tell within its limits).
        let verdicts: Vec<Option<bool>> = self
            .episodes
            .iter()
            .zip(&self.truths)
            .map(|(episode, truth)| match config.robot {
                KitchenRobot::Sim => Some(episode.candidate_distances_cm.iter().any(|distance| {
                    crate::backend::ArmModel::grip_succeeds(
                        &reference_arm,
                        *distance,
                        episode.angle_deg,
                    )
                })),
                KitchenRobot::TrueModel => solvable(&self.truth_domain, truth, &config.planner),
            })
            .collect();
        result.set_truth(&verdicts);
    }
}

/// The simulated NAO (the calibrated scene) in the kitchen `problem`
/// places, its sensors noisy or exact with noise stream `seed`.
pub fn simulated_nao(
    domain: &Domain,
    problem: &Problem,
    noisy: bool,
    seed: u64,
) -> Result<NaoBackend<NaoSim>, ExperimentError> {
    let sensors = if noisy {
        SensorConfig::noisy(seed)
    } else {
        SensorConfig::exact(seed)
    };
    let sim = NaoSim::new(crate::sim::scene::SceneConfig::calibrated(), sensors);
    let world = KitchenWorld::from_problem(domain, problem)
        .map_err(|it| ExperimentError::Model(it.to_string()))?;
    Ok(NaoBackend::new(sim, world))
}

/// Runs one kitchen scenario.
pub fn run_kitchen(
    scenario: KitchenScenario,
    config: &KitchenConfig,
    make_learner: &mut LearnerFactory<'_>,
    store: Option<&mut ExperienceStore>,
    on_episode: &mut dyn FnMut(Pass, usize),
) -> Result<ScenarioResult, ExperimentError> {
    let setup = KitchenSetup::new(scenario, config)?;
    let mut robot = |pass: Pass, index: usize| -> Result<Box<dyn Backend>, ExperimentError> {
        match config.robot {
            KitchenRobot::TrueModel => {
                let backend =
                    TrueModelBackend::new(setup.truth_domain.clone(), setup.truths[index].clone())
                        .map_err(|it| ExperimentError::Model(it.to_string()))?;
                Ok(Box::new(backend))
            }
            KitchenRobot::Sim => Ok(Box::new(setup.simulated_robot(config, pass, index)?)),
        }
    };
    let procedure = Procedure {
        name: scenario.name().to_owned(),
        domain: setup.domain.clone(),
        problems: setup.problems.clone(),
        bound_functions: kitchen_bound_functions(),
        robot: &mut robot,
        planner: config.planner.clone(),
        noise_margins: setup.noise_margins.clone(),
        sensor_noise: setup.sensor_noise.clone(),
    };
    let mut result = run_procedure(procedure, make_learner, store, on_episode)?;
    setup.finish(&mut result, config);
    Ok(result)
}

/// Whether the planner finds a plan (`Some(true)`), proves there is none
/// (`Some(false)`), or stops at a limit (`None`).
pub fn solvable(domain: &Domain, problem: &Problem, planner: &planner::Config) -> Option<bool> {
    match planner::solve(domain, problem, planner).status {
        planner::Status::Solved { .. } => Some(true),
        planner::Status::Unsolvable => Some(false),
        _ => None,
    }
}

/// Whether a task failed (an action failed; unknown outcomes excluded).
pub fn task_failed(report: &TaskReport) -> bool {
    report.failures().next().is_some() && report.outcome != TaskOutcome::Achieved
}
