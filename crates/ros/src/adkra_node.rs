//! The IO of `pddl-refine ros adkra`: the paper's loop closed over ROSPlan.
//!
//! ```text
//!  dispatcher ── ActionDispatch ──▶ node: read the KB (the planner's belief)
//!  action interface ── feedback 2/10 ─▶ node: read the KB (what was sensed)
//!        ─▶ Execution committed to the store ─▶ Adkra::observe
//!  knowledge changed ─▶ refined files; bounds into the KB (update_array);
//!                       a refined domain: the KB restarted on it
//!  a failure ─▶ problem_generation_server, planning_server, parse_plan,
//!               dispatch_plan (at most --max-replans per task)
//! ```
//!
//! One task at a time, as ROSPlan's simple dispatcher runs one plan at a
//! time. A task starts when a plan's first action (id 0) is dispatched by
//! someone else, and ends when a plan this node dispatched achieves the
//! goal, the planner finds no plan, or its replans are spent.
//!
//! Nothing here decides what to learn: [`crate::tracker`] pairs dispatches
//! with feedback, [`crate::refinement`] records and refines. This module
//! waits, calls and retries.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime, UNIX_EPOCH};

use adkra::experience::{Execution, GroundAtom, Outcome};
use experiment::{kitchen, KnowledgeFunctions};
use nao_exec::exec::{ActionFeedback, FeedbackStatus, Learning};
use pddl_parse::ast::Domain;
use roslibrust::ros1::{MasterClient, NodeHandle, ServiceClient, ServiceServer, Subscriber};
use tokio::sync::{mpsc, watch};
use tokio::task::JoinHandle;
use tokio::time::Instant;

use crate::control::{
    self, AdkraCommand, BeginRequest, KnowledgeWire, LearnMode, OutcomeWire, TaskWire,
};
use crate::dispatch::{self, Refusal, Served};
use crate::msg::rosplan_dispatch_msgs::{
    ActionDispatch as DispatchMsg, ActionFeedback as FeedbackMsg, CompletePlan, DispatchService,
    DispatchServiceRequest, DispatchServiceResponse, PlanningService, PlanningServiceRequest,
};
use crate::msg::std_msgs::String as StringMsg;
use crate::msg::std_srvs::Empty;
use crate::node::{
    self, call_with, check_graph_names, global, pause, register, stop_signal, CallError, Ended,
    KbError, KnowledgeBase, NodeError, Retry, Stopped, CALL_TIMEOUT, CONNECT_TIMEOUT,
    HEALTH_PERIOD, KB_RETRIES,
};
use crate::refinement::{self, Learner, ReplanBudget};
use crate::retry::Backoff;
use crate::tracker::{self, DispatchSeen, FeedbackSeen, Pending, Tracker};

/// ROSPlan's node names in its launch files.
pub const DEFAULT_PROBLEM_INTERFACE: &str = "rosplan_problem_interface";
/// The planner interface.
pub const DEFAULT_PLANNER_INTERFACE: &str = "rosplan_planner_interface";
/// The plan parser.
pub const DEFAULT_PARSING_INTERFACE: &str = "rosplan_parsing_interface";
/// The plan dispatcher.
pub const DEFAULT_PLAN_DISPATCHER: &str = "rosplan_plan_dispatcher";

/// How long one dispatched plan may run: `dispatch_plan` answers only when
/// the plan has ended.
const DISPATCH_TIMEOUT: Duration = Duration::from_secs(600);
/// How long a planner may take (ROSPlan's launch files give it 10 s).
const PLANNING_TIMEOUT: Duration = Duration::from_secs(120);
/// How long a restarted knowledge base may take to advertise its services.
const KB_RESTART_TIMEOUT: Duration = Duration::from_secs(60);
/// How long a step of a replan waits for the topic message its service
/// publishes (the next node reads it from there, not from the answer).
const HANDOFF_TIMEOUT: Duration = Duration::from_secs(5);
/// After the new plan is heard on the plan topic, how long the dispatcher
/// gets to hear it too before `dispatch_plan`.
const HANDOFF_SETTLE: Duration = Duration::from_millis(200);
/// Attempts at one replan's generate-plan-parse sequence when the parsed
/// plan cannot be dispatched (the knowledge base was away while parsing).
const PLAN_ATTEMPTS: u32 = 3;
/// How long a replan waits for the final feedback of a dispatch still out
/// when the plan ended (the dispatcher may answer before the feedback
/// reaches us): learning from it comes first.
const FEEDBACK_GRACE: Duration = Duration::from_secs(2);

/// Where the node registers, whom it calls, and how it replans.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AdkraNodeConfig {
    /// The master, e.g. `http://127.0.0.1:11311`.
    pub master_uri: String,
    /// The node's name.
    pub name: String,
    /// Where dispatches arrive.
    pub action_dispatch_topic: String,
    /// Where action interfaces send feedback.
    pub action_feedback_topic: String,
    /// The knowledge base node.
    pub knowledge_base: String,
    /// The problem interface node (`problem_generation_server`).
    pub problem_interface: String,
    /// The planner interface node (`planning_server`, `planning_server_params`).
    pub planner_interface: String,
    /// The plan parser node (`parse_plan`).
    pub parsing_interface: String,
    /// The dispatcher node (`dispatch_plan`).
    pub plan_dispatcher: String,
    /// Replans per task after failures.
    pub max_replans: usize,
    /// The planner command for `planning_server_params` once the domain was
    /// refined (`DOMAIN` and `PROBLEM` replaced by ROSPlan).
    pub planner_command: String,
    /// A shell command that restarts the knowledge base (`DOMAIN` and
    /// `PROBLEM` replaced by the refined domain and the state problem).
    pub restart_knowledge_base: Option<String>,
    /// Log more.
    pub verbose: bool,
}

/// Where the refined knowledge goes on disk: written by the binary, which
/// owns file IO (atomic writes, output-is-not-input checks).
pub trait RefinedFiles {
    /// Replaces the refined domain and problem files (together); their paths.
    fn write(&mut self, domain: &str, problem: &str) -> Result<(PathBuf, PathBuf), String>;
    /// Replaces the state problem a restarted knowledge base loads; its path.
    fn write_state(&mut self, problem: &str) -> Result<PathBuf, String>;
    /// A folder for the planner interface's problem and plan files when the
    /// node plans with `planning_server_params`.
    fn planning_dir(&self) -> PathBuf;
}

/// Refuses names and URIs that can never work (before anything is opened).
pub fn check(config: &AdkraNodeConfig) -> Result<(), NodeError> {
    check_graph_names(
        &[
            ("--name", config.name.as_str(), false),
            ("dispatch topic", &config.action_dispatch_topic, true),
            ("feedback topic", &config.action_feedback_topic, true),
            ("--knowledge-base", &config.knowledge_base, false),
            ("--problem-interface", &config.problem_interface, false),
            ("--planner-interface", &config.planner_interface, false),
            ("--parsing-interface", &config.parsing_interface, false),
            ("--plan-dispatcher", &config.plan_dispatcher, false),
        ],
        &config.master_uri,
    )
}

/// Runs the node until SIGINT or SIGTERM (`Ok`), or until it cannot go on.
pub fn run(
    config: &AdkraNodeConfig,
    learner: Learner,
    files: &mut dyn RefinedFiles,
) -> Result<(), NodeError> {
    crate::logger::init(config.verbose);
    check(config)?;
    let names: Vec<String> = learner
        .domain()
        .actions()
        .map(|it| it.name.key().into_owned())
        .collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let served = Served::new(learner.domain(), &names);
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(NodeError::Runtime)?;
    runtime.block_on(async {
        let mut session = Session {
            config,
            kb_domain: learner.domain().clone(),
            learner,
            files,
            served,
            tracker: Tracker::default(),
            budget: ReplanBudget::new(config.max_replans),
            replan: None,
            fresh_task: false,
            driven: None,
            task: None,
            mode: LearnMode::Learn,
            dispatching: None,
            planner_domain: None,
            kb: KnowledgeBase::new(&config.knowledge_base),
            services: Services::new(config),
            kb_provider: None,
            recorded: 0,
            stop: stop_signal(),
        };
        let res = session.serve().await;
        if let Some(task) = session.dispatching.take() {
            task.abort();
        }
        res
    })
}

/// The registrations of one connection to the master.
struct Connection {
    node: NodeHandle,
    dispatches: Subscriber<DispatchMsg>,
    feedback: Subscriber<FeedbackMsg>,
    /// What the planning system's nodes hand each other on topics: the
    /// node waits for each before calling the next service.
    handoffs: Handoffs,
    master: MasterClient,
    node_name: String,
    dispatch_topic: String,
    /// `~control`, alive as long as the connection.
    _control: ServiceServer,
    requests: mpsc::UnboundedReceiver<control::Pending>,
}

impl Connection {
    async fn open(config: &AdkraNodeConfig) -> Result<Connection, String> {
        let node_name = global(&config.name, "");
        let attempt = async {
            let node = NodeHandle::new(&config.master_uri, &config.name)
                .await
                .map_err(|it| it.to_string())?;
            let dispatches = node
                .subscribe::<DispatchMsg>(&config.action_dispatch_topic, 1000)
                .await
                .map_err(|it| it.to_string())?;
            let feedback = node
                .subscribe::<FeedbackMsg>(&config.action_feedback_topic, 1000)
                .await
                .map_err(|it| it.to_string())?;
            let topic = |node: &str, topic: &str| format!("{}/{topic}", global(node, ""));
            let handoffs = Handoffs {
                problems: node
                    .subscribe::<StringMsg>(
                        &topic(&config.problem_interface, "problem_instance"),
                        10,
                    )
                    .await
                    .map_err(|it| it.to_string())?,
                planner_output: node
                    .subscribe::<StringMsg>(&topic(&config.planner_interface, "planner_output"), 10)
                    .await
                    .map_err(|it| it.to_string())?,
                plans: node
                    .subscribe::<CompletePlan>(
                        &topic(&config.parsing_interface, "complete_plan"),
                        10,
                    )
                    .await
                    .map_err(|it| it.to_string())?,
            };
            let control = control::advertise(&node, &format!("{node_name}/control")).await?;
            let client_uri = node.get_client_uri().await.map_err(|it| it.to_string())?;
            let master = MasterClient::new(&config.master_uri, client_uri, node_name.clone())
                .await
                .map_err(|it| it.to_string())?;
            Ok::<_, String>((node, dispatches, feedback, handoffs, control, master))
        };
        let (node, dispatches, feedback, handoffs, (control, requests), master) =
            tokio::time::timeout(CONNECT_TIMEOUT, attempt)
                .await
                .map_err(|_| format!("no answer within {} s", CONNECT_TIMEOUT.as_secs()))??;
        Ok(Connection {
            node,
            dispatches,
            feedback,
            handoffs,
            master,
            _control: control,
            requests,
            dispatch_topic: global(&config.action_dispatch_topic, &node_name),
            node_name,
        })
    }

    /// Who provides `service` now (`None`: nobody, or no answer).
    async fn provider(&self, service: &str) -> Option<String> {
        tokio::time::timeout(CALL_TIMEOUT, self.master.lookup_service(service))
            .await
            .ok()
            .and_then(Result::ok)
    }
}

/// The topics ROSPlan's problem interface, planner interface and parser
/// publish their results on. Each service answers before the next node has
/// necessarily heard its result (a different connection), and a node that
/// has not keeps working on the previous one: the planner on the old
/// problem, the parser on nothing, the dispatcher on the old plan. So the
/// node hears the same topics and calls the next service only once it has.
struct Handoffs {
    problems: Subscriber<StringMsg>,
    planner_output: Subscriber<StringMsg>,
    plans: Subscriber<CompletePlan>,
}

impl Handoffs {
    /// Forgets what was heard before (latched messages, other nodes' runs).
    async fn clear(&mut self) {
        while heard(&mut self.problems, Duration::ZERO).await.is_some() {}
        while heard(&mut self.planner_output, Duration::ZERO)
            .await
            .is_some()
        {}
        while heard(&mut self.plans, Duration::ZERO).await.is_some() {}
    }
}

/// The next message on `subscriber` within `timeout`, if any.
async fn heard<T: roslibrust::RosMessageType>(
    subscriber: &mut Subscriber<T>,
    timeout: Duration,
) -> Option<T> {
    match tokio::time::timeout(timeout, subscriber.next()).await {
        Ok(Some(Ok(msg))) => Some(msg),
        Ok(Some(Err(err))) => {
            log::warn!("unreadable message: {err}");
            None
        }
        Ok(None) | Err(_) => None,
    }
}

/// The planning system's services, connected on first use.
struct Services {
    problem_generation: String,
    planning: String,
    planning_params: String,
    parse_plan: String,
    dispatch_plan: String,
    problem_slot: Option<ServiceClient<Empty>>,
    planning_slot: Option<ServiceClient<Empty>>,
    planning_params_slot: Option<ServiceClient<PlanningService>>,
    parse_slot: Option<ServiceClient<Empty>>,
}

impl Services {
    fn new(config: &AdkraNodeConfig) -> Services {
        let node = |name: &str| global(name, "");
        Services {
            problem_generation: format!(
                "{}/problem_generation_server",
                node(&config.problem_interface)
            ),
            planning: format!("{}/planning_server", node(&config.planner_interface)),
            planning_params: format!("{}/planning_server_params", node(&config.planner_interface)),
            parse_plan: format!("{}/parse_plan", node(&config.parsing_interface)),
            dispatch_plan: format!("{}/dispatch_plan", node(&config.plan_dispatcher)),
            problem_slot: None,
            planning_slot: None,
            planning_params_slot: None,
            parse_slot: None,
        }
    }

    fn forget(&mut self) {
        self.problem_slot = None;
        self.planning_slot = None;
        self.planning_params_slot = None;
        self.parse_slot = None;
    }
}

/// Why a replan did not get as far as dispatching.
/// Why a task ends when the planner found no plan and the problem
/// generator published no problem: a problem interface that cannot write
/// its file into `data_path` publishes none, and the planner then reads
/// no problem at all (a missing `data_path` did exactly that).
pub(crate) fn no_problem_reason(problem_service: &str) -> String {
    format!(
        "the planner found no plan for want of a problem: {problem_service} published no \
         problem, so ROSPlan's problem interface most likely could not write its problem file \
         (its data_path must be an existing, writable directory; planning_system.launch \
         creates it)"
    )
}

enum ReplanError {
    Stopped,
    /// The task cannot go on (a service that stays away).
    Ends(String),
    /// The planner found no plan; `proved`: it says none exists.
    NoPlan {
        proved: bool,
    },
}

/// A task a driver asked for with `run-task`: answered when it ends.
struct DrivenTask {
    pending: control::Pending,
    records: Vec<control::RecordWire>,
    /// The goal was achieved: the answer waits (until then at most) for
    /// the feedback still out.
    achieved_by: Option<Instant>,
}

struct Session<'a> {
    config: &'a AdkraNodeConfig,
    learner: Learner,
    files: &'a mut dyn RefinedFiles,
    served: Served,
    tracker: Tracker,
    budget: ReplanBudget,
    /// A replan is due: why, and not before when (a dispatch still waiting
    /// for its feedback gets a moment to finish).
    replan: Option<(String, Instant)>,
    /// The due replan is a driven task's first plan (it takes no replan
    /// from the budget).
    fresh_task: bool,
    /// The knowledge carried from task to task, set by a driver's `begin`.
    driven: Option<KnowledgeFunctions>,
    /// The driven task running.
    task: Option<DrivenTask>,
    /// How executions are learned from.
    mode: LearnMode,
    /// `dispatch_plan` of a plan this node made, answered when it ends.
    dispatching: Option<JoinHandle<Result<DispatchServiceResponse, String>>>,
    /// The domain the knowledge base loaded (item keys follow it).
    kb_domain: Domain,
    /// The refined domain file, once the knowledge base was restarted on
    /// it: the planner gets it through `planning_server_params`.
    planner_domain: Option<PathBuf>,
    kb: KnowledgeBase,
    services: Services,
    /// The knowledge base's `update_array` provider, to notice a restart.
    kb_provider: Option<String>,
    /// Executions committed since the node started.
    recorded: usize,
    stop: watch::Receiver<bool>,
}

impl Session<'_> {
    async fn serve(&mut self) -> Result<(), NodeError> {
        let uri = self.config.master_uri.clone();
        let mut backoff = Backoff::new(Duration::from_millis(500), Duration::from_secs(10));
        loop {
            let config = self.config;
            let opened = register(&uri, &mut backoff, &mut self.stop, || {
                Connection::open(config)
            });
            let Ok(connection) = opened.await else {
                return Ok(());
            };
            self.tracker.connected();
            log::info!(
                "{} registered with {uri}: learning from {} and {}, knowledge base /{}, \
                 at most {} replans per task",
                connection.node_name,
                connection.dispatch_topic,
                global(&self.config.action_feedback_topic, &connection.node_name),
                self.config.knowledge_base,
                self.budget.max()
            );
            let mut connection = connection;
            let ended = self.listen(&mut connection).await;
            self.kb.forget();
            self.services.forget();
            match ended {
                Ended::Stopped => return Ok(()),
                Ended::ShutDown(reason) => return Err(NodeError::ShutDown(reason)),
                Ended::Lost(reason) => {
                    log::warn!(
                        "lost the ROS master at {uri}: {reason}; registering again \
                         (executions recorded so far: {}, each committed to the store)",
                        self.recorded
                    );
                }
            }
        }
    }

    async fn listen(&mut self, connection: &mut Connection) -> Ended {
        let mut health = tokio::time::interval(HEALTH_PERIOD);
        health.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
        loop {
            if self.replan_ready() {
                if self.replan(connection).await.is_err() {
                    return Ended::Stopped;
                }
                continue;
            }
            self.finish_task_when_quiet();
            let wake = [
                self.replan.as_ref().map(|(_, at)| *at),
                self.task.as_ref().and_then(|it| it.achieved_by),
            ]
            .into_iter()
            .flatten()
            .min();
            let waiting = wake.is_some();
            let wake = wake.unwrap_or_else(|| Instant::now() + HEALTH_PERIOD);
            tokio::select! {
                msg = connection.dispatches.next() => match msg {
                    Some(Ok(msg)) => {
                        if self.on_dispatch(connection, &msg).await.is_err() {
                            return Ended::Stopped;
                        }
                    }
                    Some(Err(err)) => log::warn!("unreadable dispatch: {err}"),
                    None => return Ended::Lost("the dispatch subscription closed".to_owned()),
                },
                msg = connection.feedback.next() => match msg {
                    Some(Ok(msg)) => {
                        if self.on_feedback(connection, &msg).await.is_err() {
                            return Ended::Stopped;
                        }
                    }
                    Some(Err(err)) => log::warn!("unreadable feedback: {err}"),
                    None => return Ended::Lost("the feedback subscription closed".to_owned()),
                },
                done = wait(&mut self.dispatching), if self.dispatching.is_some() => {
                    self.dispatching = None;
                    self.on_dispatch_done(done);
                }
                () = tokio::time::sleep_until(wake), if waiting => {}
                pending = control::next(&mut connection.requests) => {
                    if self.on_control(connection, pending).await.is_err() {
                        return Ended::Stopped;
                    }
                }
                _ = health.tick() => {
                    let checked = node::check_registration(
                        &connection.node,
                        &connection.master,
                        &connection.dispatch_topic,
                        &connection.node_name,
                    )
                    .await;
                    if let Err(ended) = checked {
                        return ended;
                    }
                    if self.watch_knowledge_base(connection).await.is_err() {
                        return Ended::Stopped;
                    }
                }
                _ = self.stop.changed() => return Ended::Stopped,
            }
        }
    }

    /// Whether a due replan may start: no plan of ours still running, and
    /// every dispatch answered (or the grace time over).
    fn replan_ready(&self) -> bool {
        match &self.replan {
            Some((_, not_before)) => {
                self.dispatching.is_none()
                    && (self.tracker.n_pending() == 0 || Instant::now() >= *not_before)
            }
            None => false,
        }
    }

    async fn on_dispatch(
        &mut self,
        connection: &Connection,
        msg: &DispatchMsg,
    ) -> Result<(), Stopped> {
        let dispatch = match dispatch::convert(msg, &self.served) {
            Ok(it) => it,
            Err(Refusal::NotServed(name)) => {
                log::warn!(
                    "dispatch {}: `{name}` is not an action of the domain; ignored",
                    msg.action_id
                );
                return Ok(());
            }
            Err(refusal) => {
                log::warn!("dispatch {}: {refusal}; ignored", msg.action_id);
                return Ok(());
            }
        };
        if self.tracker.dispatch(msg) == DispatchSeen::Replayed {
            log::debug!(
                "dispatch {}: heard again on a new connection (latched); not a new action",
                msg.action_id
            );
            return Ok(());
        }
        if msg.action_id == 0 && self.dispatching.is_none() {
            // Our own plans are dispatched by us: a first action while none
            // is running is someone else's plan, a new task.
            if self.budget.used() > 0 {
                log::info!("a new plan was dispatched by another node: a new task");
            }
            self.budget.reset();
        }
        let needed = self.learner.needed(&dispatch);
        let planned = if needed.is_empty() {
            BTreeMap::new()
        } else {
            // Best effort: the action interface may already have written
            // what it sensed; this is what the plan assumed, for the log.
            match self.kb.functions(&connection.node, &mut self.stop).await {
                Ok(items) => tracker::observed(&items, &needed),
                Err(KbError::Stopped) => return Err(Stopped),
                Err(KbError::GaveUp(err)) => {
                    log::warn!(
                        "dispatch {}: cannot read the planned values: {err}",
                        msg.action_id
                    );
                    BTreeMap::new()
                }
            }
        };
        log::info!("dispatch {}: {}", msg.action_id, dispatch.to_pddl());
        let pending = Pending {
            dispatch,
            needed,
            planned,
            kb_version: self.learner.kb_version(),
        };
        if let Some(lost) = self.tracker.insert(msg.action_id, pending) {
            self.lost(lost);
        }
        Ok(())
    }

    /// A dispatch whose final feedback never came: recorded with an unknown
    /// outcome, as the executor records a robot lost mid-action (ADKRA
    /// learns nothing from it).
    fn lost(&mut self, pending: Pending) {
        let execution = tracker::execution(
            &pending,
            Outcome::FailedUnknown,
            &BTreeMap::new(),
            unix_time(),
        );
        let action = pending.dispatch.to_pddl();
        match self.learner.record(execution) {
            Ok(stored) => {
                self.recorded += 1;
                log::warn!(
                    "{action} got no final feedback; recorded as execution {} with an unknown outcome",
                    id_text(&stored)
                );
            }
            Err(err) => {
                log::error!("{action} got no final feedback, and recording it failed: {err}")
            }
        }
    }

    async fn on_feedback(
        &mut self,
        connection: &Connection,
        msg: &FeedbackMsg,
    ) -> Result<(), Stopped> {
        let (pending, outcome) = match self.tracker.feedback(msg) {
            FeedbackSeen::NotFinal => return Ok(()),
            FeedbackSeen::Replayed => {
                log::debug!(
                    "feedback {} (status {}) heard again on a new connection (latched); \
                     already recorded",
                    msg.action_id,
                    msg.status
                );
                return Ok(());
            }
            FeedbackSeen::Unknown => {
                log::warn!(
                    "feedback for action {} (status {}), which is not waiting for one; ignored",
                    msg.action_id,
                    msg.status
                );
                return Ok(());
            }
            FeedbackSeen::Finished(pending, outcome) => (*pending, outcome),
        };
        let id = msg.action_id;
        let sensed = if pending.needed.is_empty() {
            BTreeMap::new()
        } else {
            match self.kb.functions(&connection.node, &mut self.stop).await {
                Ok(items) => tracker::observed(&items, &pending.needed),
                Err(KbError::Stopped) => return Err(Stopped),
                Err(KbError::GaveUp(err)) => {
                    log::warn!(
                        "dispatch {id}: cannot read what the robot sensed ({err}); \
                         recorded without observed values"
                    );
                    BTreeMap::new()
                }
            }
        };
        for key in &pending.needed {
            if !sensed.contains_key(key) {
                log::warn!("dispatch {id}: the knowledge base holds no {key}; not recorded");
            }
        }
        let execution = tracker::execution(&pending, outcome, &sensed, unix_time());
        // The record is committed before anything else happens: whatever
        // goes wrong later, the experience is kept.
        let execution = match self.learner.record(execution) {
            Ok(it) => {
                self.recorded += 1;
                it
            }
            Err(err) => {
                log::error!(
                    "dispatch {id}: {} {outcome}; recording it failed: {err}",
                    pending.dispatch.to_pddl()
                );
                if outcome == Outcome::Failed {
                    self.schedule_replan(format!("{} failed", pending.dispatch.to_pddl()));
                }
                return Ok(());
            }
        };
        log::info!(
            "dispatch {id}: {outcome}; execution {} recorded{}",
            id_text(&execution),
            values_text(&pending.planned, &sensed)
        );
        let learning = match self.mode {
            LearnMode::Learn => self.learn(connection, &execution).await?,
            LearnMode::Record => {
                if let Err(err) = self.learner.remember(&execution) {
                    log::error!("execution {}: ADKRA: {err}", id_text(&execution));
                }
                Learning::default()
            }
            LearnMode::Store => Learning::default(),
        };
        if let Some(task) = &mut self.task {
            let status = match outcome {
                Outcome::Succeeded => FeedbackStatus::Achieved,
                Outcome::Failed => FeedbackStatus::Failed,
                Outcome::FailedUnknown => FeedbackStatus::FailedUnknown,
            };
            task.records.push(control::RecordWire {
                dispatch: pending.dispatch.clone(),
                feedback: ActionFeedback {
                    action_id: pending.dispatch.action_id,
                    status,
                    observed: sensed,
                    causes: control::causes_of(&msg.information),
                },
                execution,
                blamed: learning.blamed,
                changed: learning.changed,
            });
        }
        if outcome == Outcome::Failed {
            self.schedule_replan(format!("{} failed", pending.dispatch.to_pddl()));
        }
        Ok(())
    }

    /// Algorithm 1 on one execution, and what a change of knowledge means
    /// for ROSPlan; what was learned.
    async fn learn(
        &mut self,
        connection: &Connection,
        execution: &Execution,
    ) -> Result<Learning, Stopped> {
        let learned = match self.learner.learn(execution) {
            Ok(it) => it,
            Err(err) => {
                log::error!("execution {}: ADKRA: {err}", id_text(execution));
                return Ok(Learning::default());
            }
        };
        for line in learned.events.iter().filter_map(refinement::describe) {
            log::info!("execution {}: {line}", id_text(execution));
        }
        let learning = experiment::adkra_learner::learning_of(&learned.events);
        if !learned.changed {
            return Ok(learning);
        }
        match self.learner.refined_texts() {
            Ok(texts) => match self.files.write(&texts.domain, &texts.problem) {
                Ok((domain, problem)) => log::info!(
                    "wrote the refined knowledge to {} and {}",
                    domain.display(),
                    problem.display()
                ),
                Err(err) => log::error!("writing the refined files: {err}"),
            },
            Err(err) => log::error!("the refined files: {err}"),
        }
        if learned.domain_changed {
            self.restart_knowledge_base(connection).await?;
        }
        self.push_bounds(connection).await?;
        Ok(learning)
    }

    /// Every refined init bound into the knowledge base, as AP_ASSIGN of
    /// FUNCTION items (idempotent, so it is repeated whenever the knowledge
    /// base may have lost them).
    async fn push_bounds(&mut self, connection: &Connection) -> Result<(), Stopped> {
        let bounds = self.learner.bound_assignments();
        if bounds.is_empty() {
            return Ok(());
        }
        let (request, undeclared) = refinement::bound_request(&self.kb_domain, &bounds);
        for fluent in undeclared {
            log::warn!(
                "{fluent} is refined, but the knowledge base's domain does not declare it; not written"
            );
        }
        if request.knowledge.is_empty() {
            return Ok(());
        }
        let shown: Vec<String> = request
            .knowledge
            .iter()
            .zip(&bounds)
            .map(|(_, (key, value))| format!("{key} = {value}"))
            .collect();
        match self
            .kb
            .update(&connection.node, &request, &mut self.stop)
            .await
        {
            Ok(response) if response.success => {
                log::info!("knowledge base: {}", shown.join(", "));
                self.kb_provider = connection.provider(self.kb.update_service()).await;
                Ok(())
            }
            Ok(_) => {
                log::warn!("the knowledge base refused the refined bounds");
                Ok(())
            }
            Err(KbError::GaveUp(err)) => {
                log::error!("the refined bounds did not reach the knowledge base: {err}");
                Ok(())
            }
            Err(KbError::Stopped) => Err(Stopped),
        }
    }

    /// A knowledge base that restarted (another provider of its services)
    /// reloaded its files: the refined bounds are pushed again.
    async fn watch_knowledge_base(&mut self, connection: &Connection) -> Result<(), Stopped> {
        let Some(known) = self.kb_provider.clone() else {
            return Ok(());
        };
        match connection.provider(self.kb.update_service()).await {
            Some(now) if now != known => {
                log::warn!(
                    "the knowledge base restarted ({known} is now {now}); pushing the refined bounds again"
                );
                self.kb.forget();
                self.push_bounds(connection).await
            }
            _ => Ok(()),
        }
    }

    /// Restarts the knowledge base on the refined domain with the state it
    /// holds now (see docs/ROS.md): the state is read, written as a problem
    /// with the refined bounds, and the configured command is run with
    /// `DOMAIN` and `PROBLEM` replaced; the node waits until another
    /// provider advertises the knowledge base's services.
    async fn restart_knowledge_base(&mut self, connection: &Connection) -> Result<(), Stopped> {
        let changes: Vec<String> = self
            .learner
            .domain_changes()
            .iter()
            .map(|it| match it {
                adkra::apply::Change::Bound(bound) => format!("{} = {}", bound.target, bound.new),
                adkra::apply::Change::Precondition(new) => {
                    format!("{}: {}", new.action, new.text())
                }
            })
            .collect();
        let Some(command) = self.config.restart_knowledge_base.clone() else {
            log::warn!(
                "the domain changed ({}), but no --restart-knowledge-base command is given: \
                 ROSPlan keeps planning with the domain it loaded",
                changes.join("; ")
            );
            return Ok(());
        };
        let state = match self.read_state(connection).await? {
            Ok(it) => it,
            Err(err) => {
                log::error!("not restarting the knowledge base: {err}");
                return Ok(());
            }
        };
        let paths = self
            .learner
            .refined_texts()
            .map_err(|err| err.to_string())
            .and_then(|texts| self.files.write(&texts.domain, &texts.problem))
            .and_then(|(domain, _)| Ok((domain, self.files.write_state(&state)?)));
        let (domain_path, state_path) = match paths {
            Ok(it) => it,
            Err(err) => {
                log::error!("not restarting the knowledge base: {err}");
                return Ok(());
            }
        };
        let why = format!("the domain changed ({})", changes.join("; "));
        self.start_knowledge_base(connection, &command, &domain_path, &state_path, &why)
            .await
            .map(|_| ())
    }

    /// Runs the restart `command` on `domain_path` and `state_path` and
    /// waits until a new knowledge base advertises its services; whether
    /// one did.
    async fn start_knowledge_base(
        &mut self,
        connection: &Connection,
        command: &str,
        domain_path: &Path,
        state_path: &Path,
        why: &str,
    ) -> Result<bool, Stopped> {
        let before = connection.provider(self.kb.update_service()).await;
        let script = command
            .replace("DOMAIN", &shell_quote(domain_path))
            .replace("PROBLEM", &shell_quote(state_path));
        log::info!("{why}: restarting the knowledge base: {script}");
        // In the node's process group, so whoever stops the node stops the
        // knowledge base it started; never waited for (it may be the
        // knowledge base itself).
        let spawned = tokio::process::Command::new("sh")
            .arg("-c")
            .arg(&script)
            .stdin(std::process::Stdio::null())
            .spawn();
        if let Err(err) = spawned {
            log::error!("cannot run the knowledge base restart command: {err}");
            return Ok(false);
        }
        let deadline = Instant::now() + KB_RESTART_TIMEOUT;
        loop {
            let now = connection.provider(self.kb.update_service()).await;
            if now.is_some() && now != before {
                break;
            }
            if Instant::now() >= deadline {
                log::error!(
                    "no knowledge base advertised {} within {} s of the restart",
                    self.kb.update_service(),
                    KB_RESTART_TIMEOUT.as_secs()
                );
                return Ok(false);
            }
            pause(Duration::from_millis(200), &mut self.stop).await?;
        }
        self.kb.forget();
        self.kb_domain = self.learner.domain().clone();
        self.planner_domain = Some(domain_path.to_path_buf());
        log::info!(
            "the knowledge base runs on {} from {}",
            domain_path.display(),
            state_path.display()
        );
        Ok(true)
    }

    /// The knowledge base's state as a problem on the refined domain.
    async fn read_state(
        &mut self,
        connection: &Connection,
    ) -> Result<Result<String, String>, Stopped> {
        let node = &connection.node;
        let (facts, functions, goals) = match self.kb.snapshot(node, &mut self.stop).await {
            Ok(it) => it,
            Err(KbError::Stopped) => return Err(Stopped),
            Err(KbError::GaveUp(err)) => return Ok(Err(format!("reading its state: {err}"))),
        };
        let bounds = self.learner.bound_assignments();
        Ok(refinement::state_problem(
            self.learner.domain(),
            self.learner.problem(),
            &facts,
            &functions,
            &goals,
            &bounds,
        )
        .map_err(|err| err.to_string()))
    }

    fn schedule_replan(&mut self, reason: String) {
        if self.replan.is_none() {
            self.replan = Some((reason, Instant::now() + FEEDBACK_GRACE));
        }
    }

    fn on_dispatch_done(
        &mut self,
        done: Result<Result<DispatchServiceResponse, String>, tokio::task::JoinError>,
    ) {
        match done {
            Ok(Ok(response)) if response.goal_achieved => {
                log::info!(
                    "task achieved: the goal holds after {} replan{}",
                    self.budget.used(),
                    if self.budget.used() == 1 { "" } else { "s" }
                );
                self.budget.reset();
                if let Some(task) = &mut self.task {
                    task.achieved_by = Some(Instant::now() + FEEDBACK_GRACE);
                }
            }
            Ok(Ok(response)) => {
                log::info!(
                    "the plan ended without the goal (dispatch {})",
                    if response.success {
                        "completed"
                    } else {
                        "interrupted"
                    }
                );
                self.schedule_replan("the plan ended without the goal".to_owned());
            }
            Ok(Err(err)) => {
                log::error!("dispatch_plan: {err}");
                self.schedule_replan("the plan could not be dispatched".to_owned());
            }
            Err(err) => log::error!("dispatch_plan: {err}"),
        }
    }

    /// Problem generation, planning, parsing and dispatch, as the paper's
    /// loop replans after a failure.
    async fn replan(&mut self, connection: &mut Connection) -> Result<(), Stopped> {
        let Some((reason, _)) = self.replan.take() else {
            return Ok(());
        };
        // Dispatches of the plan that ended will not be answered now.
        for pending in self.tracker.drain() {
            self.lost(pending);
        }
        if std::mem::take(&mut self.fresh_task) {
            log::info!("{reason}: planning");
        } else if self.budget.take() {
            log::info!(
                "{reason}: replan {} of {}",
                self.budget.used(),
                self.budget.max()
            );
        } else {
            log::warn!(
                "{reason}: giving up the task, its {} replan{} are spent",
                self.budget.max(),
                if self.budget.max() == 1 { "" } else { "s" }
            );
            self.budget.reset();
            self.finish_task(OutcomeWire::GaveUp);
            return Ok(());
        }
        let ended = match self.plan(connection).await {
            Ok(()) => None,
            Err(ReplanError::Stopped) => return Err(Stopped),
            Err(ReplanError::Ends(why)) => Some(OutcomeWire::PlannerStopped(why)),
            Err(ReplanError::NoPlan { proved: true }) => Some(OutcomeWire::Unsolvable),
            Err(ReplanError::NoPlan { proved: false }) => Some(OutcomeWire::PlannerStopped(
                "the planner found no plan".to_owned(),
            )),
        };
        if let Some(outcome) = ended {
            log::warn!("the task ends without its goal: {outcome:?}");
            self.budget.reset();
            self.finish_task(outcome);
            return Ok(());
        }
        let node = connection.node.clone();
        let service = self.services.dispatch_plan.clone();
        log::info!("replan {}: dispatching", self.budget.used());
        self.dispatching = Some(tokio::spawn(dispatch_plan(node, service)));
        Ok(())
    }

    /// Generation, planning and parsing, each result heard on its topic
    /// before the next step; again when the parsed plan cannot be
    /// dispatched.
    async fn plan(&mut self, connection: &mut Connection) -> Result<(), ReplanError> {
        let mut attempt = 1;
        loop {
            match self.plan_once(connection).await? {
                None => {
                    // The dispatcher hears the plan on its own connection.
                    pause(HANDOFF_SETTLE, &mut self.stop)
                        .await
                        .map_err(|Stopped| ReplanError::Stopped)?;
                    return Ok(());
                }
                Some(why) if attempt < PLAN_ATTEMPTS => {
                    log::warn!("{why}; planning again");
                    attempt += 1;
                    pause(Duration::from_secs(1), &mut self.stop)
                        .await
                        .map_err(|Stopped| ReplanError::Stopped)?;
                }
                Some(why) => return Err(ReplanError::Ends(why)),
            }
        }
    }

    /// One generate-plan-parse sequence; `Some(why)` when its plan cannot
    /// be dispatched.
    async fn plan_once(
        &mut self,
        connection: &mut Connection,
    ) -> Result<Option<String>, ReplanError> {
        // ROSPlan's problem generator writes whatever a missing knowledge
        // base gives it (an empty state), and the planner would take that
        // for the task: the knowledge base must answer first. It may be a
        // new one, reloaded from its files: the refined bounds go in again
        // at every attempt.
        match self.kb.functions(&connection.node, &mut self.stop).await {
            Ok(_) => {}
            Err(KbError::Stopped) => return Err(ReplanError::Stopped),
            Err(KbError::GaveUp(err)) => {
                return Err(ReplanError::Ends(format!(
                    "the knowledge base does not answer: {err}"
                )))
            }
        }
        self.push_bounds(connection)
            .await
            .map_err(|Stopped| ReplanError::Stopped)?;
        let node = &connection.node;
        let handoffs = &mut connection.handoffs;
        handoffs.clear().await;
        let steady = Retry {
            retries: KB_RETRIES,
            refusals: true,
            timeout: CALL_TIMEOUT,
        };
        let service = self.services.problem_generation.clone();
        call_with(
            node,
            &mut self.services.problem_slot,
            &service,
            &Default::default(),
            &mut self.stop,
            steady,
        )
        .await
        .map_err(ends)?;
        let problem_heard = heard(&mut handoffs.problems, HANDOFF_TIMEOUT)
            .await
            .is_some();
        if !problem_heard {
            log::warn!(
                "no problem heard from {service} within {} s; planning anyway",
                HANDOFF_TIMEOUT.as_secs()
            );
        }
        // A planner that answers "false" found no plan: that is an answer,
        // unless no problem was heard, when it most likely had no problem
        // file to read: that stack cannot plan, whatever the task.
        let planning = Retry {
            retries: KB_RETRIES,
            refusals: false,
            timeout: PLANNING_TIMEOUT,
        };
        let no_plan = || {
            if problem_heard {
                ReplanError::NoPlan { proved: false }
            } else {
                ReplanError::Ends(no_problem_reason(&service))
            }
        };
        match &self.planner_domain {
            None => {
                let service = self.services.planning.clone();
                call_with(
                    node,
                    &mut self.services.planning_slot,
                    &service,
                    &Default::default(),
                    &mut self.stop,
                    planning,
                )
                .await
                .map_err(|err| match err {
                    CallError::Refused(_) => no_plan(),
                    other => ends(other),
                })?;
            }
            Some(domain) => {
                let data = self.files.planning_dir();
                let request = PlanningServiceRequest {
                    domain_path: path_text(domain),
                    problem_path: path_text(&data.join("problem.pddl")),
                    data_path: format!("{}/", path_text(&data)),
                    planner_command: self.config.planner_command.clone(),
                    use_problem_topic: true,
                };
                let service = self.services.planning_params.clone();
                let response = call_with(
                    node,
                    &mut self.services.planning_params_slot,
                    &service,
                    &request,
                    &mut self.stop,
                    planning,
                )
                .await
                .map_err(ends)?;
                if !response.plan_found {
                    // ROSPlan says only "unsolvable"; the planner's own
                    // output (`; reason: proved unsolvable`) tells a proof
                    // from a limit.
                    let output =
                        std::fs::read_to_string(data.join("plan.pddl")).unwrap_or_default();
                    if output.contains("proved unsolvable") {
                        return Err(ReplanError::NoPlan { proved: true });
                    }
                    return Err(no_plan());
                }
            }
        }
        if heard(&mut handoffs.planner_output, HANDOFF_TIMEOUT)
            .await
            .is_none()
        {
            log::warn!(
                "no planner output heard within {} s; parsing anyway",
                HANDOFF_TIMEOUT.as_secs()
            );
        }
        let service = self.services.parse_plan.clone();
        let mut plan = None;
        for _ in 0..PLAN_ATTEMPTS {
            call_with(
                node,
                &mut self.services.parse_slot,
                &service,
                &Default::default(),
                &mut self.stop,
                steady,
            )
            .await
            .map_err(ends)?;
            // A parser that had not heard the planner yet parsed nothing;
            // asked again, it parses what it has heard since.
            plan = heard(&mut handoffs.plans, HANDOFF_TIMEOUT / 2).await;
            if plan.is_some() {
                break;
            }
        }
        let Some(plan) = plan else {
            return Ok(Some(format!("{service} published no plan")));
        };
        Ok(dispatch::check_plan(&plan.plan, &self.served)
            .err()
            .map(|refusal| format!("the parsed plan cannot be dispatched: {refusal}")))
    }
}

impl Session<'_> {
    /// A driver's request on `~control`; a `run-task` is answered when the
    /// task ends.
    async fn on_control(
        &mut self,
        connection: &mut Connection,
        pending: control::Pending,
    ) -> Result<(), Stopped> {
        let command: AdkraCommand = match serde_json::from_str(&pending.request) {
            Ok(it) => it,
            Err(err) => {
                pending.answer(Err(format!("not a request of this node: {err}")));
                return Ok(());
            }
        };
        if self.task.is_some() || self.dispatching.is_some() || self.replan.is_some() {
            pending.answer(Err("a task is running; ask again when it ends".to_owned()));
            return Ok(());
        }
        match command {
            AdkraCommand::Begin(begin) => {
                let begun = self.begin(connection, *begin).await?;
                pending.answer(begun.map(|()| "{}".to_owned()));
            }
            AdkraCommand::RunTask { mode, problem } => {
                match self.load_task(connection, &problem, mode).await? {
                    Ok(()) => {
                        self.mode = mode;
                        self.budget.reset();
                        self.fresh_task = true;
                        self.replan = Some(("a task from the driver".to_owned(), Instant::now()));
                        self.task = Some(DrivenTask {
                            pending,
                            records: Vec::new(),
                            achieved_by: None,
                        });
                    }
                    Err(err) => pending.answer(Err(err)),
                }
            }
            AdkraCommand::Knowledge => {
                let wire = KnowledgeWire {
                    domain: pddl_parse::print_domain(self.learner.domain()),
                    problem: pddl_parse::print_problem(self.learner.problem()),
                    intervals: self.learner.intervals(),
                };
                pending.answer(serde_json::to_string(&wire).map_err(|err| err.to_string()));
            }
        }
        Ok(())
    }

    /// A fresh learner for a driver, its files written, and the knowledge
    /// base on its domain.
    async fn begin(
        &mut self,
        connection: &Connection,
        begin: BeginRequest,
    ) -> Result<Result<(), String>, Stopped> {
        let prepared = (|| {
            let (domain_tree, problem_tree) =
                kitchen::parse_checked_pair(&begin.domain, &begin.problem)?;
            let knowledge = KnowledgeFunctions::new(
                begin.bound_functions.iter().cloned().collect(),
                &domain_tree,
            );
            let inputs = refinement::LearnerInputs {
                domain: domain_tree,
                problem: problem_tree,
                domain_text: begin.domain.clone(),
                problem_text: begin.problem.clone(),
                config: begin.config.clone(),
                sensed: self.learner.observed().iter().cloned().collect(),
            };
            let (mut learner, _) =
                Learner::new(inputs, Path::new(&begin.store)).map_err(|err| err.to_string())?;
            learner
                .set_noise(&begin.noise_margins, &begin.sensor_noise)
                .map_err(|err| err.to_string())?;
            let (domain_path, _) = self.files.write(&begin.domain, &begin.problem)?;
            Ok::<_, String>((learner, knowledge, domain_path))
        })();
        let (learner, knowledge, domain_path) = match prepared {
            Ok(it) => it,
            Err(err) => return Ok(Err(err)),
        };
        let same_domain =
            pddl_parse::print_domain(learner.domain()) == pddl_parse::print_domain(&self.kb_domain);
        self.learner = learner;
        self.driven = Some(knowledge);
        self.mode = LearnMode::Learn;
        self.budget = ReplanBudget::new(begin.max_replans);
        if same_domain {
            // Planned through `planning_server_params`, whose output file
            // tells a proof of unsolvability from a limit.
            self.planner_domain = Some(domain_path);
        } else {
            let Some(command) = self.config.restart_knowledge_base.clone() else {
                return Ok(Err(
                    "the knowledge base runs another domain, and no --restart-knowledge-base \
                     command is given"
                        .to_owned(),
                ));
            };
            let state_path = match self.files.write_state(&begin.problem) {
                Ok(it) => it,
                Err(err) => return Ok(Err(err)),
            };
            let why = "a driver began on another domain";
            if !self
                .start_knowledge_base(connection, &command, &domain_path, &state_path, why)
                .await?
            {
                return Ok(Err("the knowledge base did not restart".to_owned()));
            }
        }
        log::info!(
            "a driver began: store {}, {} bound functions",
            begin.store,
            begin.bound_functions.len()
        );
        Ok(Ok(()))
    }

    /// The knowledge base set to the task's problem: `problem` itself in
    /// `record` mode, with the learner's knowledge otherwise.
    async fn load_task(
        &mut self,
        connection: &Connection,
        problem: &str,
        mode: LearnMode,
    ) -> Result<Result<(), String>, Stopped> {
        let Some(knowledge) = &self.driven else {
            return Ok(Err("no `begin` yet".to_owned()));
        };
        let episode = match kitchen::parse_problem_text(problem).and_then(|episode| {
            kitchen::check_problem_against(self.learner.domain(), &episode).map(|()| episode)
        }) {
            Ok(it) => it,
            Err(err) => return Ok(Err(err)),
        };
        let target = match mode {
            LearnMode::Record => episode,
            LearnMode::Learn | LearnMode::Store => experiment::learner::transplant_knowledge(
                self.learner.problem(),
                &episode,
                knowledge,
            ),
        };
        let node = &connection.node;
        let (facts, functions, goals) = match self.kb.snapshot(node, &mut self.stop).await {
            Ok(it) => it,
            Err(KbError::Stopped) => return Err(Stopped),
            Err(KbError::GaveUp(err)) => {
                return Ok(Err(format!("reading the knowledge base: {err}")))
            }
        };
        let request = match crate::knowledge::load_request(
            &self.kb_domain,
            &target,
            &facts,
            &functions,
            &goals,
        ) {
            Ok(it) => it,
            Err(err) => return Ok(Err(err)),
        };
        match self.kb.update(node, &request, &mut self.stop).await {
            Ok(response) if response.success => Ok(Ok(())),
            Ok(_) => Ok(Err("the knowledge base refused the task's state".to_owned())),
            Err(KbError::Stopped) => Err(Stopped),
            Err(KbError::GaveUp(err)) => Ok(Err(format!("writing the knowledge base: {err}"))),
        }
    }

    /// Answers the driven task, if any.
    fn finish_task(&mut self, outcome: OutcomeWire) {
        let Some(task) = self.task.take() else {
            return;
        };
        self.mode = LearnMode::Learn;
        let wire = TaskWire {
            outcome,
            records: task.records,
        };
        task.pending
            .answer(serde_json::to_string(&wire).map_err(|err| err.to_string()));
    }

    /// An achieved driven task is answered once every dispatch got its
    /// feedback (or the grace time is over).
    fn finish_task_when_quiet(&mut self) {
        let Some(at) = self.task.as_ref().and_then(|it| it.achieved_by) else {
            return;
        };
        if self.tracker.n_pending() == 0 || Instant::now() >= at {
            self.finish_task(OutcomeWire::Achieved);
        }
    }
}

fn ends(err: CallError) -> ReplanError {
    match err {
        CallError::Stopped => ReplanError::Stopped,
        CallError::Refused(message) | CallError::GaveUp(message) => ReplanError::Ends(message),
    }
}

/// `dispatch_plan`, in a task of its own (it answers when the plan ends,
/// and the node keeps listening meanwhile). A refusal is retried: the
/// dispatcher refuses while the plan that failed is still winding down.
async fn dispatch_plan(
    node: NodeHandle,
    service: String,
) -> Result<DispatchServiceResponse, String> {
    let mut backoff = Backoff::new(Duration::from_millis(250), Duration::from_secs(4));
    loop {
        let attempt = async {
            let client = node
                .service_client::<DispatchService>(&service)
                .await
                .map_err(|it| format!("cannot connect ({it})"))?;
            client
                .call(&DispatchServiceRequest::default())
                .await
                .map_err(|it| format!("call failed ({it})"))
        };
        let err = match tokio::time::timeout(DISPATCH_TIMEOUT, attempt).await {
            Ok(Ok(response)) => return Ok(response),
            Ok(Err(err)) => err,
            Err(_) => {
                return Err(format!(
                    "{service}: no answer within {} s",
                    DISPATCH_TIMEOUT.as_secs()
                ))
            }
        };
        if backoff.attempts() >= KB_RETRIES {
            return Err(format!("{service}: {err}"));
        }
        let delay = backoff.next_delay();
        log::debug!("{service}: {err}; retrying in {:.2} s", delay.as_secs_f64());
        tokio::time::sleep(delay).await;
    }
}

/// Waits for the running dispatch (pending forever when there is none).
async fn wait<T>(task: &mut Option<JoinHandle<T>>) -> Result<T, tokio::task::JoinError> {
    match task {
        Some(task) => task.await,
        None => std::future::pending().await,
    }
}

fn id_text(execution: &Execution) -> String {
    execution
        .id
        .map_or_else(|| "?".to_owned(), |it| it.to_string())
}

/// ` (f a) = 26 (planned 25)` for each sensed fluent.
fn values_text(planned: &BTreeMap<GroundAtom, f64>, sensed: &BTreeMap<GroundAtom, f64>) -> String {
    let mut res = String::new();
    for (key, value) in sensed {
        res.push_str(&format!(", {key} = {value}"));
        if let Some(before) = planned.get(key).filter(|it| *it != value) {
            res.push_str(&format!(" (planned {before})"));
        }
    }
    res
}

fn path_text(path: &Path) -> String {
    path.display().to_string()
}

/// `path` as one shell word.
fn shell_quote(path: &Path) -> String {
    format!("'{}'", path.display().to_string().replace('\'', r"'\''"))
}

fn unix_time() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |it| it.as_secs_f64())
}
