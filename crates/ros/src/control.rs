//! The nodes' control service, `~control` (`pddl_refine_msgs/Command`: a
//! JSON request, a JSON response): what a driver such as `pddl-refine
//! experiment --ros` tells the NAO and ADKRA nodes between tasks.
//!
//! The service callback runs on roslibrust's blocking pool; it hands the
//! request to the node's own loop, which owns every piece of state, and
//! waits for its answer. So a request is served between two messages of
//! the loop, never in the middle of handling an action.

use std::time::Duration;

use adkra::experience::{Execution, GroundAtom};
use nao_exec::exec::{
    ActionDispatch, ActionFeedback, ExecutionRecord, Learning, TaskOutcome, TaskReport,
};
use roslibrust::ros1::{NodeHandle, ServiceServer};
use serde::{Deserialize, Serialize};
use tokio::sync::mpsc;

use crate::msg::pddl_refine_msgs::{Command, CommandRequest, CommandResponse};

/// How long a caller waits for the node's loop to answer: a task runs
/// problem generation, planning and a dispatched plan.
const ANSWER_TIMEOUT: Duration = Duration::from_secs(900);

/// A request to the NAO node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "command", rename_all = "kebab-case", deny_unknown_fields)]
pub enum NaoCommand {
    /// A new simulated world: the robot, cup and waypoints as `problem`
    /// places them, the sensors noisy or exact, seeded.
    Reset {
        /// A problem of the node's domain.
        problem: String,
        /// Simulated NAO sensor noise.
        noisy: bool,
        /// The noise stream's seed.
        seed: u64,
    },
}

/// How the ADKRA node learns from the task's executions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub(crate) enum LearnMode {
    /// Store them and hand them to ADKRA as experience only (the pass
    /// without ADKRA: successes become training data).
    Record,
    /// Store them and learn (Algorithm 1), as the node does by default.
    Learn,
    /// Store them only (the repeat pass).
    Store,
}

/// A request to the ADKRA node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "command", rename_all = "kebab-case", deny_unknown_fields)]
pub(crate) enum AdkraCommand {
    /// A fresh learner on `domain` and `problem` with its own store; the
    /// knowledge base is restarted on `domain` when it runs another one.
    Begin(Box<BeginRequest>),
    /// One task: the knowledge base set to `problem` (with the learned
    /// knowledge in `learn` and `store` modes), then problem generation,
    /// planning, parsing and dispatch; answered with a [`TaskWire`] when the
    /// task ends.
    RunTask {
        /// How the task's executions are learned from.
        mode: LearnMode,
        /// The episode's problem under the faulty knowledge.
        problem: String,
    },
    /// The learner's domain and problem now ([`KnowledgeWire`]).
    Knowledge,
}

/// The settings of [`AdkraCommand::Begin`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct BeginRequest {
    /// The experience store (created if absent).
    pub store: String,
    /// The domain's text.
    pub domain: String,
    /// The first episode's problem text.
    pub problem: String,
    /// ADKRA's settings.
    pub config: adkra::Config,
    /// The bound functions whose `:init` values are the knowledge carried
    /// from task to task (lower case).
    pub bound_functions: Vec<String>,
    /// The robot's noise margin per observed function.
    #[serde(default)]
    pub noise_margins: Vec<(String, f64)>,
    /// The readings' sensing noise per observed function.
    #[serde(default)]
    pub sensor_noise: Vec<(String, f64)>,
    /// Replans per task after failures.
    pub max_replans: usize,
}

/// How a task ended, as [`TaskOutcome`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "outcome", content = "reason", rename_all = "kebab-case")]
pub(crate) enum OutcomeWire {
    /// The plan achieved the goal.
    Achieved,
    /// A step failed and the replans are spent.
    GaveUp,
    /// The planner proved there is no plan.
    Unsolvable,
    /// The planner stopped without a plan, or the planning system failed.
    PlannerStopped(String),
}

/// One executed action of a task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct RecordWire {
    /// What the dispatcher sent.
    pub dispatch: ActionDispatch,
    /// The final feedback, with what was sensed and the causes the robot
    /// reported.
    pub feedback: ActionFeedback,
    /// What was stored.
    pub execution: Execution,
    /// The attributes ADKRA blamed (a failure in `learn` mode).
    pub blamed: Vec<String>,
    /// Whether the knowledge changed.
    pub changed: bool,
}

/// The answer to [`AdkraCommand::RunTask`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct TaskWire {
    /// How the task ended.
    #[serde(flatten)]
    pub outcome: OutcomeWire,
    /// Every action with a final feedback, in order.
    pub records: Vec<RecordWire>,
}

/// The answer to [`AdkraCommand::Knowledge`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct KnowledgeWire {
    /// The refined domain, printed.
    pub domain: String,
    /// The learner's problem with the refined bounds, printed.
    pub problem: String,
    /// The 95% interval of the estimate learner's latest fit per refined
    /// bound (store name), as the in-process experiment reports it.
    #[serde(default)]
    pub intervals: std::collections::BTreeMap<String, (f64, f64)>,
}

impl From<&TaskOutcome> for OutcomeWire {
    fn from(outcome: &TaskOutcome) -> OutcomeWire {
        match outcome {
            TaskOutcome::Achieved => OutcomeWire::Achieved,
            TaskOutcome::GaveUp => OutcomeWire::GaveUp,
            TaskOutcome::Unsolvable => OutcomeWire::Unsolvable,
            TaskOutcome::PlannerStopped(why) => OutcomeWire::PlannerStopped(why.clone()),
        }
    }
}

impl TaskWire {
    /// The executor's report of the same task (without its plans, which
    /// stay with ROSPlan).
    pub(crate) fn into_report(self) -> TaskReport {
        TaskReport {
            outcome: match self.outcome {
                OutcomeWire::Achieved => TaskOutcome::Achieved,
                OutcomeWire::GaveUp => TaskOutcome::GaveUp,
                OutcomeWire::Unsolvable => TaskOutcome::Unsolvable,
                OutcomeWire::PlannerStopped(why) => TaskOutcome::PlannerStopped(why),
            },
            records: self
                .records
                .into_iter()
                .map(|record| ExecutionRecord {
                    dispatch: record.dispatch,
                    feedback: record.feedback,
                    execution: record.execution,
                    learning: Learning {
                        blamed: record.blamed,
                        changed: record.changed,
                        notes: Vec::new(),
                    },
                })
                .collect(),
            plans: Vec::new(),
            // ROSPlan's dispatcher sends each plan as it is.
            reapproaches: 0,
        }
    }
}

/// The key under which the NAO node lists a failure's true causes in its
/// feedback's `information` (one entry per fluent): ROSPlan's dispatchers
/// ignore it; the experiment scores detection with it (Table 1).
pub(crate) const CAUSE_KEY: &str = "cause";

/// The causes listed in a feedback's `information`.
pub(crate) fn causes_of(information: &[crate::msg::diagnostic_msgs::KeyValue]) -> Vec<GroundAtom> {
    information
        .iter()
        .filter(|it| it.key == CAUSE_KEY)
        .filter_map(|it| it.value.parse().ok())
        .collect()
}

/// A request waiting for the node's loop: its JSON, and where the answer
/// goes.
pub(crate) struct Pending {
    pub(crate) request: String,
    answer: std::sync::mpsc::Sender<CommandResponse>,
}

impl Pending {
    /// Answers the caller (who may have given up waiting).
    pub(crate) fn answer(self, result: Result<String, String>) {
        let response = match result {
            Ok(response) => CommandResponse {
                success: true,
                message: String::new(),
                response,
            },
            Err(message) => CommandResponse {
                success: false,
                message,
                response: String::new(),
            },
        };
        let _ = self.answer.send(response);
    }
}

/// Advertises `service`; requests arrive on the returned receiver.
pub(crate) async fn advertise(
    node: &NodeHandle,
    service: &str,
) -> Result<(ServiceServer, mpsc::UnboundedReceiver<Pending>), String> {
    let (sender, receiver) = mpsc::unbounded_channel::<Pending>();
    let server = move |request: CommandRequest| {
        let (answer, answered) = std::sync::mpsc::channel();
        let pending = Pending {
            request: request.request,
            answer,
        };
        if sender.send(pending).is_err() {
            return Err(anyhow::Error::msg("the node is shutting down"));
        }
        answered
            .recv_timeout(ANSWER_TIMEOUT)
            .map_err(|err| anyhow::Error::msg(format!("the node did not answer: {err}")))
    };
    let server = node
        .advertise_service::<Command, _>(service, server)
        .await
        .map_err(|it| it.to_string())?;
    Ok((server, receiver))
}

/// The next request, or never when the channel is gone (a `select!` arm).
pub(crate) async fn next(receiver: &mut mpsc::UnboundedReceiver<Pending>) -> Pending {
    match receiver.recv().await {
        Some(it) => it,
        None => std::future::pending().await,
    }
}
