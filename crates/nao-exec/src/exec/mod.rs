//! The dispatch loop: plan, dispatch each step to a [`Backend`], record
//! every execution, learn from failures and replan.
//!
//! ```text
//!   Knowledge ──domain, problem──▶ planner::solve ──plan──▶ for each step:
//!       ▲                                                   ActionDispatch ──▶ Backend
//!       │                                                   ActionFeedback ◀──┘
//!       │                                                   Execution ──▶ Recorder
//!       └──────────── observe(execution) ◀──────────────────┘
//!   on failure: the knowledge has refined itself; replan from the state
//!   reached (bounded by ExecutorConfig::max_replans)
//! ```
//!
//! A robot may report what it sensed when an action ends (a walk that
//! looks at its target on arrival). When that reading makes the knowledge
//! in force reject the plan's next step, the step that sensed it is
//! dispatched again, up to [`ExecutorConfig::max_reapproaches`] times: a
//! walk that ended too far away walks again rather than gripping from
//! there.
//!
//! The loop knows nothing about robots: [`Backend`] hides whether the step
//! runs on the simulated NAO, on a hidden true model, or on a robot across
//! a socket. It knows nothing about ADKRA either: [`Knowledge`] is the
//! domain and problem in force plus a hook that learns from one execution
//! ([`StaticKnowledge`] never learns, which is the "without ADKRA" run).
//! Nor does it know where executions are kept: a [`Recorder`] stores each
//! one (ADKRA's experience store, behind an adapter in `experiment`).

mod messages;
mod state;

use std::collections::{BTreeMap, BTreeSet};
use std::time::{SystemTime, UNIX_EPOCH};

use pddl_parse::ast::{self, Domain, Problem};
use planner::trace::{Execution, ExecutionError, ExecutionId, GroundAtom, Outcome};
use planner::{Plan, PlanStep, Status};

pub use messages::{ActionDispatch, ActionFeedback, FeedbackStatus, KeyValue};
pub use state::problem_at_state;

/// Why a robot could not take or finish a dispatch.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BackendError {
    /// The robot cannot be reached (and reconnecting gave up); the action
    /// was not started.
    #[error("robot unavailable: {0}")]
    Unavailable(String),
    /// The robot answered something that does not follow the protocol.
    #[error("protocol error: {0}")]
    Protocol(String),
    /// The robot has no controller for the action.
    #[error("the robot cannot perform `{0}`")]
    Unsupported(String),
}

/// A robot, simulated or real: takes one dispatch and answers with its
/// final feedback ([`FeedbackStatus::Achieved`], [`FeedbackStatus::Failed`]
/// or [`FeedbackStatus::FailedUnknown`]).
pub trait Backend {
    /// Executes one action. A robot lost after the action started answers
    /// `Ok` with [`FeedbackStatus::FailedUnknown`]; `Err` means nothing was
    /// started.
    fn dispatch(&mut self, dispatch: &ActionDispatch) -> Result<ActionFeedback, BackendError>;
}

impl<B: Backend + ?Sized> Backend for &mut B {
    fn dispatch(&mut self, dispatch: &ActionDispatch) -> Result<ActionFeedback, BackendError> {
        (**self).dispatch(dispatch)
    }
}

impl<B: Backend + ?Sized> Backend for Box<B> {
    fn dispatch(&mut self, dispatch: &ActionDispatch) -> Result<ActionFeedback, BackendError> {
        (**self).dispatch(dispatch)
    }
}

/// Where the loop keeps every execution, before the knowledge sees it: an
/// experience store, a log. The loop never reads it back.
pub trait Recorder {
    /// Stores one validated execution and returns the id it got.
    fn record(&mut self, execution: &Execution) -> Result<ExecutionId, RecordError>;
}

/// Why a [`Recorder`] could not store an execution: the recorder's own
/// error, shown as it is.
pub type RecordError = Box<dyn std::error::Error + Send + Sync>;

/// What learning from one execution found.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Learning {
    /// For a failure: the attributes blamed (canonical texts, as the
    /// refiner reports them); empty when nothing was detected.
    pub blamed: Vec<String>,
    /// Whether the knowledge changed (a refinement applied or reverted).
    pub changed: bool,
    /// One line per event, for logs.
    pub notes: Vec<String>,
}

/// The knowledge the loop plans with, and how it learns.
pub trait Knowledge {
    /// The domain in force.
    fn domain(&self) -> &Domain;
    /// The problem in force (refined bounds live in its `:init`).
    fn problem(&self) -> &Problem;
    /// Learns from one stored execution.
    fn observe(&mut self, execution: &Execution) -> Result<Learning, ExecError>;
    /// Knowledge to plan with first (bounds drawn in from the ones in
    /// force, leaving room for the execution noise): its plan is dispatched
    /// when it is also valid under the knowledge in force, and otherwise
    /// the loop plans with that, so it changes which plan runs, never
    /// whether one does. `None` (the default): plan with the knowledge in
    /// force only.
    fn preferred(&self) -> Option<(&Domain, &Problem)> {
        None
    }
}

/// Knowledge with preferred knowledge beside it ([`Knowledge::preferred`]).
#[derive(Debug, Clone)]
pub struct Preferring<K> {
    /// The knowledge in force.
    pub knowledge: K,
    /// The knowledge to plan with first.
    pub preferred: Option<(Domain, Problem)>,
}

impl<K: Knowledge> Knowledge for Preferring<K> {
    fn domain(&self) -> &Domain {
        self.knowledge.domain()
    }
    fn problem(&self) -> &Problem {
        self.knowledge.problem()
    }
    fn observe(&mut self, execution: &Execution) -> Result<Learning, ExecError> {
        self.knowledge.observe(execution)
    }
    fn preferred(&self) -> Option<(&Domain, &Problem)> {
        self.preferred
            .as_ref()
            .map(|(domain, problem)| (domain, problem))
    }
}

/// Knowledge that never changes: the run without ADKRA.
#[derive(Debug, Clone)]
pub struct StaticKnowledge {
    /// The domain.
    pub domain: Domain,
    /// The problem.
    pub problem: Problem,
}

impl Knowledge for StaticKnowledge {
    fn domain(&self) -> &Domain {
        &self.domain
    }
    fn problem(&self) -> &Problem {
        &self.problem
    }
    fn observe(&mut self, _execution: &Execution) -> Result<Learning, ExecError> {
        Ok(Learning::default())
    }
}

/// Why the loop stopped with an error (as opposed to a task outcome).
#[derive(Debug, thiserror::Error)]
pub enum ExecError {
    /// Recording an execution failed.
    #[error("experience store: {0}")]
    Store(#[source] RecordError),
    /// An execution record is malformed (a name that is not PDDL).
    #[error("execution record: {0}")]
    Record(#[from] ExecutionError),
    /// The knowledge could not learn from an execution.
    #[error("knowledge refinement: {0}")]
    Refine(String),
    /// The robot is gone.
    #[error("{0}")]
    Backend(#[from] BackendError),
    /// A planned step names an action the domain does not have.
    #[error("plan step `{0}` is not an action of the domain")]
    UnknownAction(String),
}

/// Settings of the loop.
#[derive(Debug, Clone)]
pub struct ExecutorConfig {
    /// Planner settings.
    pub planner: planner::Config,
    /// How many times a task is replanned after failures before giving up
    /// (0: the first failure ends the task, as in the paper's procedure).
    pub max_replans: usize,
    /// How many actions with unknown outcome (robot lost mid-action) a task
    /// tolerates; each is retried after a replan.
    pub max_unknown: usize,
    /// How many times an achieved step is dispatched again because what
    /// the robot sensed when it ended makes the knowledge in force reject
    /// the next step (0: never, as ROSPlan's dispatchers and the paper's
    /// procedure). Once spent, the next step is dispatched all the same:
    /// the knowledge may be the one that is wrong, and only an execution
    /// can tell.
    pub max_reapproaches: usize,
}

impl Default for ExecutorConfig {
    fn default() -> ExecutorConfig {
        ExecutorConfig {
            planner: planner::Config::default(),
            max_replans: 3,
            max_unknown: 5,
            max_reapproaches: 0,
        }
    }
}

/// One dispatched action and everything that came of it.
#[derive(Debug, Clone, PartialEq)]
pub struct ExecutionRecord {
    /// What was sent.
    pub dispatch: ActionDispatch,
    /// What came back.
    pub feedback: ActionFeedback,
    /// What was stored (with its id when there is a recorder).
    pub execution: Execution,
    /// What the knowledge learned from it.
    pub learning: Learning,
}

/// How a task ended.
#[derive(Debug, Clone, PartialEq)]
pub enum TaskOutcome {
    /// Every step of a plan was achieved.
    Achieved,
    /// A step failed and the replan budget is spent.
    GaveUp,
    /// The planner proved that no plan exists with the knowledge in force.
    Unsolvable,
    /// The planner stopped without a plan (limit, unsupported construct).
    PlannerStopped(String),
}

/// The result of [`Executor::run_task`].
#[derive(Debug, Clone, PartialEq)]
pub struct TaskReport {
    /// How it ended.
    pub outcome: TaskOutcome,
    /// Every dispatched action, in order.
    pub records: Vec<ExecutionRecord>,
    /// The plans made (the first, then one per replan).
    pub plans: Vec<Plan>,
    /// Steps dispatched again because of what the robot sensed
    /// ([`ExecutorConfig::max_reapproaches`]).
    pub reapproaches: usize,
}

impl TaskReport {
    /// The records of actions that failed (outcome known).
    pub fn failures(&self) -> impl Iterator<Item = &ExecutionRecord> {
        self.records
            .iter()
            .filter(|it| it.execution.outcome == Outcome::Failed)
    }
}

/// The dispatch loop over one backend and an optional recorder.
pub struct Executor<'a> {
    backend: &'a mut dyn Backend,
    recorder: Option<&'a mut dyn Recorder>,
    config: ExecutorConfig,
    next_action_id: u64,
    next_plan_id: u64,
}

impl<'a> Executor<'a> {
    /// A loop dispatching to `backend`, recording into `recorder` if given.
    pub fn new(
        backend: &'a mut dyn Backend,
        recorder: Option<&'a mut dyn Recorder>,
        config: ExecutorConfig,
    ) -> Executor<'a> {
        Executor {
            backend,
            recorder,
            config,
            next_action_id: 0,
            next_plan_id: 0,
        }
    }

    /// Plans and executes the knowledge's task until its goal is achieved,
    /// the planner finds no plan, or the replan budget is spent.
    pub fn run_task(&mut self, knowledge: &mut dyn Knowledge) -> Result<TaskReport, ExecError> {
        let mut report = TaskReport {
            outcome: TaskOutcome::GaveUp,
            records: Vec::new(),
            plans: Vec::new(),
            reapproaches: 0,
        };
        // Steps achieved so far: the believed state is the knowledge's
        // initial state advanced by them (refined bounds are static, so
        // replaying the prefix under new knowledge is sound).
        let mut achieved: Vec<PlanStep> = Vec::new();
        let mut n_failures = 0;
        let mut n_unknown = 0;
        loop {
            let plan = match self.plan(knowledge, &achieved) {
                Ok(plan) => plan,
                Err(outcome) => {
                    report.outcome = outcome;
                    return Ok(report);
                }
            };
            let plan_id = self.next_plan_id;
            self.next_plan_id += 1;
            report.plans.push(plan.clone());
            let mut interrupted = None;
            let mut steps = plan.steps.iter().peekable();
            while let Some(step) = steps.next() {
                let mut status = self.dispatch_step(knowledge, plan_id, step, &mut report)?;
                if status == FeedbackStatus::Achieved {
                    achieved.push(step.clone());
                    if let Some(next) = steps.peek() {
                        status =
                            self.reapproach(knowledge, plan_id, &achieved, next, &mut report)?;
                    }
                }
                match status {
                    FeedbackStatus::Achieved => {}
                    FeedbackStatus::Failed | FeedbackStatus::Enabled => {
                        interrupted = Some(FeedbackStatus::Failed);
                        break;
                    }
                    FeedbackStatus::FailedUnknown => {
                        interrupted = Some(FeedbackStatus::FailedUnknown);
                        break;
                    }
                }
            }
            match interrupted {
                None => {
                    report.outcome = TaskOutcome::Achieved;
                    return Ok(report);
                }
                Some(FeedbackStatus::FailedUnknown) => {
                    // The action may or may not have happened; we assume it
                    // did not (ROSPlan's action interface only applies
                    // effects on success) and try again once the robot is
                    // back, which the backend's reconnect takes care of.
                    n_unknown += 1;
                    if n_unknown > self.config.max_unknown {
                        return Ok(report);
                    }
                }
                Some(_) => {
                    n_failures += 1;
                    if n_failures > self.config.max_replans {
                        return Ok(report);
                    }
                }
            }
        }
    }

    /// Dispatches one step, records it and returns how it ended.
    fn dispatch_step(
        &mut self,
        knowledge: &mut dyn Knowledge,
        plan_id: u64,
        step: &PlanStep,
        report: &mut TaskReport,
    ) -> Result<FeedbackStatus, ExecError> {
        let dispatch = self.make_dispatch(knowledge.domain(), plan_id, step)?;
        let feedback = self.backend.dispatch(&dispatch)?;
        let record = self.record(knowledge, dispatch, feedback)?;
        let status = record.feedback.status;
        report.records.push(record);
        Ok(status)
    }

    /// Dispatches the last achieved step again while what the robot sensed
    /// as it ended makes the knowledge in force reject `next` (at most
    /// [`ExecutorConfig::max_reapproaches`] times); how the last dispatch
    /// of it ended.
    fn reapproach(
        &mut self,
        knowledge: &mut dyn Knowledge,
        plan_id: u64,
        achieved: &[PlanStep],
        next: &PlanStep,
        report: &mut TaskReport,
    ) -> Result<FeedbackStatus, ExecError> {
        let Some(step) = achieved.last() else {
            return Ok(FeedbackStatus::Achieved);
        };
        for _ in 0..self.config.max_reapproaches {
            let Some(last) = report.records.last() else {
                break;
            };
            if !sensing_rejects(knowledge, achieved, &last.feedback.observed, next) {
                break;
            }
            report.reapproaches += 1;
            let status = self.dispatch_step(knowledge, plan_id, step, report)?;
            // The first dispatch did achieve the step, so a replan after
            // this one's failure starts from the state it reached.
            if status != FeedbackStatus::Achieved {
                return Ok(status);
            }
        }
        Ok(FeedbackStatus::Achieved)
    }

    /// A plan from the state `achieved` reached: the preferred knowledge's
    /// when it has one that the knowledge in force also admits, otherwise
    /// the knowledge in force's, or how the task ends without one.
    fn plan(&self, knowledge: &dyn Knowledge, achieved: &[PlanStep]) -> Result<Plan, TaskOutcome> {
        let problem = problem_at_state(knowledge.domain(), knowledge.problem(), achieved);
        if let Some((domain, preferred)) = knowledge.preferred() {
            let preferred = problem_at_state(domain, preferred, achieved);
            if let Status::Solved { plan, .. } =
                planner::solve(domain, &preferred, &self.config.planner).status
            {
                // Learning may have moved the knowledge in force since the
                // preferred knowledge was drawn; a plan it no longer admits
                // is not run.
                if planner::validate::validate(knowledge.domain(), &problem, &plan).is_valid() {
                    return Ok(plan);
                }
            }
        }
        match planner::solve(knowledge.domain(), &problem, &self.config.planner).status {
            Status::Solved { plan, .. } => Ok(plan),
            Status::Unsolvable => Err(TaskOutcome::Unsolvable),
            Status::Error(error) => Err(TaskOutcome::PlannerStopped(error.to_string())),
            other => Err(TaskOutcome::PlannerStopped(format!("{other:?}"))),
        }
    }

    fn make_dispatch(
        &mut self,
        domain: &Domain,
        plan_id: u64,
        step: &PlanStep,
    ) -> Result<ActionDispatch, ExecError> {
        let action = domain
            .action(&step.action)
            .ok_or_else(|| ExecError::UnknownAction(step.to_pddl()))?;
        if action.parameters.len() != step.args.len() {
            return Err(ExecError::UnknownAction(step.to_pddl()));
        }
        let parameters = action
            .parameters
            .iter()
            .zip(&step.args)
            .map(|(parameter, arg)| KeyValue {
                key: parameter_key(&parameter.name),
                value: arg.to_ascii_lowercase(),
            })
            .collect();
        let action_id = self.next_action_id;
        self.next_action_id += 1;
        Ok(ActionDispatch {
            action_id,
            plan_id,
            name: step.action.to_ascii_lowercase(),
            parameters,
        })
    }

    fn record(
        &mut self,
        knowledge: &mut dyn Knowledge,
        dispatch: ActionDispatch,
        feedback: ActionFeedback,
    ) -> Result<ExecutionRecord, ExecError> {
        let outcome = match feedback.status {
            FeedbackStatus::Achieved => Outcome::Succeeded,
            FeedbackStatus::Failed => Outcome::Failed,
            // A backend that stops at "enabled" has not told us the end.
            FeedbackStatus::FailedUnknown | FeedbackStatus::Enabled => Outcome::FailedUnknown,
        };
        let mut execution = Execution {
            id: None,
            action: dispatch.name.clone(),
            args: dispatch.args(),
            outcome,
            observed: feedback.observed.clone(),
            time: Some(unix_time()),
            kb_version: None,
            probe: false,
        }
        .validated()?;
        if let Some(recorder) = self.recorder.as_deref_mut() {
            execution.id = Some(recorder.record(&execution).map_err(ExecError::Store)?);
        }
        let learning = knowledge.observe(&execution)?;
        Ok(ExecutionRecord {
            dispatch,
            feedback,
            execution,
            learning,
        })
    }
}

/// Whether `next` applies in the state `achieved` reached but not once the
/// fluents the robot just sensed take their sensed values: the plan
/// assumed a situation the robot did not end up in. A step the believed
/// state already rejects is not the sensing's doing, and another dispatch
/// of the previous step would not change that.
fn sensing_rejects(
    knowledge: &dyn Knowledge,
    achieved: &[PlanStep],
    sensed: &BTreeMap<GroundAtom, f64>,
    next: &PlanStep,
) -> bool {
    if sensed.is_empty() {
        return false;
    }
    let problem = problem_at_state(knowledge.domain(), knowledge.problem(), achieved);
    let world = planner::validate::World::new(knowledge.domain(), &problem);
    let Ok(believed) = world.initial_state() else {
        return false;
    };
    if world.applicable(&believed, next).is_err() {
        return false;
    }
    let mut situation = believed;
    for (fluent, value) in sensed {
        situation.set_value(fluent.clone(), *value);
    }
    world.applicable(&situation, next).is_err()
}

/// A parameter's dispatch key: its name without `?`, lower case.
pub fn parameter_key(name: &ast::Name) -> String {
    name.text
        .strip_prefix('?')
        .unwrap_or(&name.text)
        .to_ascii_lowercase()
}

/// The function names of a set of fluents.
pub fn function_names(fluents: &[GroundAtom]) -> BTreeSet<String> {
    fluents.iter().map(|it| it.name().to_owned()).collect()
}

fn unix_time() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |it| it.as_secs_f64())
}
