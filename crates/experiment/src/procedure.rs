//! The procedure itself, over any domain: three passes over the episodes
//! ([`run_passes`]), each task run by a [`TaskRunner`]; [`run_procedure`]
//! runs them in process, on robots from a [`RobotFactory`] and with the
//! learner from a [`LearnerFactory`].

use std::collections::BTreeSet;

use adkra::store::ExperienceStore;
use nao_exec::exec::{
    Backend, Executor, ExecutorConfig, Preferring, Recorder, StaticKnowledge, TaskOutcome,
    TaskReport,
};
use pddl_parse::{Domain, Problem};

use adkra::ExploreBudget;

use crate::explore;
use crate::learner::{self, EpisodeKnowledge, KnowledgeFunctions, Learner, RecordingKnowledge};
use crate::report::{self, ScenarioResult};
use crate::{ExperimentError, StoreRecorder};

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
    /// Exploration's risk budget: at most this many expected probe
    /// failures per 100 tasks of the learning pass (0: never).
    pub explore_budget: f64,
    /// [`ExecutorConfig::max_reapproaches`] of every task.
    pub reapproaches: usize,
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
        explore_budget,
        reapproaches,
    } = procedure;
    let Some(first) = problems.first() else {
        return Err(ExperimentError::Model("no episodes".into()));
    };
    // One experience for the whole procedure (step 4: every successful
    // execution joins TD, in every pass): the pass without ADKRA records
    // its executions, so the learning pass starts with that history.
    let learner = make_learner(&domain, first)?;
    let mut runner = InProcess::new(
        RobotSettings {
            domain,
            bound_functions,
            planner,
            noise_margins,
            sensor_noise,
            explore_budget,
            reapproaches,
        },
        learner,
        robot,
        store,
    )?;
    let mut result = run_passes(&name, &problems, &mut runner, on_episode)?;
    result.probes = runner.probes;
    result.bound_trajectory = runner.trajectory;
    result.knowledge_trajectory = runner.knowledge_trajectory;
    result.intervals = runner.learner.intervals();
    Ok(result)
}

/// What a robot of the procedure is given besides its learner, robot and
/// store: the parts of [`Procedure`] every robot of a fleet shares.
pub(crate) struct RobotSettings {
    pub(crate) domain: Domain,
    pub(crate) bound_functions: BTreeSet<String>,
    pub(crate) planner: planner::Config,
    pub(crate) noise_margins: Vec<(String, f64)>,
    pub(crate) sensor_noise: Vec<(String, f64)>,
    pub(crate) explore_budget: f64,
    pub(crate) reapproaches: usize,
}

/// The procedure's tasks run by [`Executor::run_task`] on a robot from the
/// factory, with the learner in this process.
pub struct InProcess<'a, 's> {
    domain: Domain,
    knowledge_functions: KnowledgeFunctions,
    pub(crate) learner: Box<dyn Learner>,
    robot: &'a mut RobotFactory<'a>,
    store: Option<&'s mut ExperienceStore>,
    config: ExecutorConfig,
    pub(crate) budget: ExploreBudget,
    /// Every probe taken: its pass, episode, predicted risk and whether
    /// its task failed.
    pub(crate) probes: Vec<report::ProbeRecord>,
    /// The learner's bound values after each learning-pass task.
    pub(crate) trajectory: Vec<std::collections::BTreeMap<String, f64>>,
    /// The learner's knowledge after each learning-pass task.
    pub(crate) knowledge_trajectory: Vec<(std::sync::Arc<Domain>, Problem)>,
}

impl<'a, 's> InProcess<'a, 's> {
    /// A robot running the procedure's tasks with `learner`, told the
    /// robot's noise, recording into `store`.
    pub(crate) fn new(
        settings: RobotSettings,
        mut learner: Box<dyn Learner>,
        robot: &'a mut RobotFactory<'a>,
        store: Option<&'s mut ExperienceStore>,
    ) -> Result<InProcess<'a, 's>, ExperimentError> {
        learner.set_noise_margins(&settings.noise_margins)?;
        learner.set_sensor_noise(&settings.sensor_noise)?;
        Ok(InProcess {
            knowledge_functions: KnowledgeFunctions::new(
                settings.bound_functions,
                &settings.domain,
            ),
            domain: settings.domain,
            learner,
            robot,
            store,
            config: ExecutorConfig {
                planner: settings.planner,
                max_replans: 0,
                max_unknown: 3,
                max_reapproaches: settings.reapproaches,
            },
            budget: ExploreBudget::new(settings.explore_budget),
            probes: Vec::new(),
            trajectory: Vec::new(),
            knowledge_trajectory: Vec::new(),
        })
    }
}

impl TaskRunner for InProcess<'_, '_> {
    fn run_task(
        &mut self,
        pass: Pass,
        index: usize,
        problem: &Problem,
    ) -> Result<TaskReport, ExperimentError> {
        let mut backend = (self.robot)(pass, index)?;
        let mut recorder = self.store.as_deref_mut().map(StoreRecorder::new);
        let mut executor = Executor::new(
            &mut *backend,
            recorder.as_mut().map(|it| it as &mut dyn Recorder),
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
            Pass::Repeat => executor.run_task(&mut Preferring {
                knowledge: StaticKnowledge {
                    domain: self.learner.domain().clone(),
                    problem: learner::transplant_knowledge(
                        self.learner.problem(),
                        problem,
                        &self.knowledge_functions,
                    ),
                },
                preferred: learner::preferred_for(
                    &*self.learner,
                    problem,
                    &self.knowledge_functions,
                ),
            }),
        }?;
        // Exploration belongs to learning: the repeat pass measures the
        // refined knowledge as it stands, as the paper's does.
        if pass != Pass::Learning {
            return Ok(report);
        }
        let report = self.explore(pass, index, problem, report)?;
        self.trajectory.push(bound_values(
            self.learner.problem(),
            &self.knowledge_functions,
        ));
        let domain = match self.knowledge_trajectory.last() {
            Some((last, _)) if **last == *self.learner.domain() => std::sync::Arc::clone(last),
            _ => std::sync::Arc::new(self.learner.domain().clone()),
        };
        self.knowledge_trajectory
            .push((domain, self.learner.problem().clone()));
        Ok(report)
    }

    fn refined(&mut self) -> Result<(Domain, Problem), ExperimentError> {
        Ok((
            self.learner.domain().clone(),
            self.learner.problem().clone(),
        ))
    }
}

/// The values of the knowledge's bound functions in `problem`, by fluent.
fn bound_values(
    problem: &Problem,
    knowledge: &KnowledgeFunctions,
) -> std::collections::BTreeMap<String, f64> {
    problem
        .init
        .iter()
        .filter_map(|element| match &element.kind {
            pddl_parse::ast::InitKind::Assign(term, expr) => {
                let function = term.function.key().into_owned();
                let pddl_parse::ast::NumExprKind::Number(number) = &expr.kind else {
                    return None;
                };
                knowledge.bounds.contains(&function).then(|| {
                    let args: Vec<String> = term
                        .args
                        .iter()
                        .map(|it| it.name().key().into_owned())
                        .collect();
                    let text = std::iter::once(function)
                        .chain(args)
                        .collect::<Vec<_>>()
                        .join(" ");
                    (format!("({text})"), number.value)
                })
            }
            _ => None,
        })
        .collect()
}

impl InProcess<'_, '_> {
    /// A refused learning-pass task, tried as a probe when the budget and
    /// the learner allow (`explore.rs`); otherwise `report` as it is.
    fn explore(
        &mut self,
        pass: Pass,
        index: usize,
        problem: &Problem,
        report: TaskReport,
    ) -> Result<TaskReport, ExperimentError> {
        self.budget.count_task();
        if report.outcome != TaskOutcome::Unsolvable {
            return Ok(report);
        }
        let Some(probe) = explore::plan_probe(
            &*self.learner,
            problem,
            &self.knowledge_functions,
            self.budget.allowance(),
            &self.config.planner,
        ) else {
            return Ok(report);
        };
        if !self.budget.try_spend(probe.risk) {
            return Ok(report);
        }
        // The refused attempt dispatched nothing: the probe meets the same
        // robot and noise the task would have.
        let mut backend = (self.robot)(pass, index)?;
        let mut store_recorder = self.store.as_deref_mut().map(StoreRecorder::new);
        let mut recorder = store_recorder.as_mut().map(|it| explore::ProbeRecorder {
            inner: it as &mut dyn Recorder,
        });
        let mut executor = Executor::new(
            &mut *backend,
            recorder.as_mut().map(|it| it as &mut dyn Recorder),
            self.config.clone(),
        );
        let report = executor.run_task(&mut explore::ProbeKnowledge {
            learner: &mut *self.learner,
            domain: probe.domain,
            problem: probe.problem,
        })?;
        self.probes.push(report::ProbeRecord {
            pass: pass.name().to_owned(),
            episode: index,
            risk: probe.risk,
            failed: task_failed(&report),
        });
        Ok(report)
    }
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
