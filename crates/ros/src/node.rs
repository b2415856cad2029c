//! The node's IO: register with the master, take dispatches one at a time,
//! publish feedback, write the knowledge base; keep at it when the master
//! or the knowledge base goes away.
//!
//! Per served dispatch, in `RPActionInterface`'s order: feedback "enabled"
//! (1); a durative action's start effects; the action on the backend; the
//! sensed fluents (always) and the end effects (on success) in one
//! `update_array` call; feedback "succeeded" (2) or "failed" (10).
//!
//! A master that stops answering, or that no longer lists this node (it
//! was restarted), makes the node register again, with backoff. A
//! knowledge base call that fails is retried with a fresh connection (the
//! knowledge base may have been restarted), with backoff, a bounded number
//! of times so the dispatcher still gets its feedback.

use std::collections::BTreeMap;
use std::time::Duration;

use adkra::experience::GroundAtom;
use nao_exec::exec::{ActionDispatch, Backend, FeedbackStatus};
use pddl_parse::ast::{Domain, Problem};
use planner::validate::{Bindings, State, World};
use roslibrust::ros1::{
    MasterClient, NodeHandle, Publisher, ServiceClient, ServiceServer, Subscriber,
};
use roslibrust::RosServiceType;
use tokio::sync::{mpsc, watch};

use crate::control::{self, NaoCommand};
use crate::dispatch::{self, Refusal, Served};
use crate::effects::{self, Change, Operator, Phase};
use crate::knowledge;
use crate::msg::diagnostic_msgs::KeyValue;
use crate::msg::rosplan_dispatch_msgs::{
    ActionDispatch as DispatchMsg, ActionFeedback as FeedbackMsg,
};
use crate::msg::rosplan_knowledge_msgs::{
    GetAttributeService, GetAttributeServiceRequest, KnowledgeItem, KnowledgeUpdateServiceArray,
};
use crate::retry::Backoff;

/// ROSPlan's topic for dispatches.
pub const DEFAULT_DISPATCH_TOPIC: &str = "/rosplan_plan_dispatcher/action_dispatch";
/// ROSPlan's topic for feedback.
pub const DEFAULT_FEEDBACK_TOPIC: &str = "/rosplan_plan_dispatcher/action_feedback";
/// The knowledge base's node name in ROSPlan's launch files.
pub const DEFAULT_KNOWLEDGE_BASE: &str = "rosplan_knowledge_base";

/// How long registering with the master may take before it counts as
/// unreachable (an HTTP request to a vanished host can hang for minutes).
pub(crate) const CONNECT_TIMEOUT: Duration = Duration::from_secs(10);
/// How often the master is asked whether it still knows this node.
pub(crate) const HEALTH_PERIOD: Duration = Duration::from_secs(1);
/// How long one master query or knowledge base call may take.
pub(crate) const CALL_TIMEOUT: Duration = Duration::from_secs(10);
/// Retries of one knowledge base call (delays 0.25 s doubling to 4 s:
/// about 12 s in all), after which the update is given up and the
/// dispatcher gets its feedback, as `RPActionInterface` does after its
/// single failed call.
pub(crate) const KB_RETRIES: u32 = 6;

/// Where the node registers and what it listens to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NodeConfig {
    /// The master, e.g. `http://127.0.0.1:11311`.
    pub master_uri: String,
    /// The node's name.
    pub name: String,
    /// Where dispatches arrive.
    pub action_dispatch_topic: String,
    /// Where feedback goes.
    pub action_feedback_topic: String,
    /// The knowledge base node whose `update_array` and `state/*`
    /// services are called.
    pub knowledge_base: String,
    /// Log ignored dispatches and other details too.
    pub verbose: bool,
}

/// Why the node stopped other than by a signal.
#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    /// A name or URI that can never work; retrying would not help.
    #[error("{0}")]
    Config(String),
    /// The async runtime could not start.
    #[error("cannot start the node's runtime: {0}")]
    Runtime(std::io::Error),
    /// The master told the node to stop (as it does when another node
    /// takes the same name).
    #[error("the ROS master shut this node down ({0})")]
    ShutDown(String),
}

/// What the node executes: dispatches are checked against `domain`,
/// ground in `problem`'s objects and run on `backend`, which serves
/// `backend_actions`.
pub struct Robot<'a> {
    /// The domain the dispatcher plans with.
    pub domain: &'a Domain,
    /// The problem (its objects, for `forall` effects).
    pub problem: &'a Problem,
    /// The robot.
    pub backend: &'a mut dyn Backend,
    /// The actions the backend has controllers for.
    pub backend_actions: &'a [&'a str],
    /// Makes a new robot for a `reset` request on `~control` (a problem's
    /// text, noisy sensors, a seed); `None`: the node refuses resets.
    pub reset: Option<Box<ResetRobot<'a>>>,
}

/// See [`Robot::reset`].
pub(crate) type ResetRobot<'a> =
    dyn FnMut(&str, bool, u64) -> Result<Box<dyn Backend>, String> + 'a;

/// Runs the node until SIGINT or SIGTERM (`Ok`), or until it cannot go on.
pub fn run(config: &NodeConfig, robot: Robot<'_>) -> Result<(), NodeError> {
    crate::logger::init(config.verbose);
    check_names(config)?;
    let served = Served::new(robot.domain, robot.backend_actions);
    if served.names().next().is_none() {
        return Err(NodeError::Config(format!(
            "the domain defines none of the robot's actions ({})",
            robot.backend_actions.join(", ")
        )));
    }
    for name in served.missing() {
        log::warn!("the domain has no action `{name}`; its dispatches are not served");
    }
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(NodeError::Runtime)?;
    runtime.block_on(async {
        let mut session = Session {
            config,
            domain: robot.domain,
            world: World::new(robot.domain, robot.problem),
            served,
            backend: robot.backend,
            replaced: None,
            reset: robot.reset,
            stop: stop_signal(),
            kb: KnowledgeBase::new(&config.knowledge_base),
        };
        session.serve().await
    })
}

/// Names the master would refuse, found before the first attempt rather
/// than retried forever.
fn check_names(config: &NodeConfig) -> Result<(), NodeError> {
    check_graph_names(
        &[
            ("--name", config.name.as_str(), false),
            ("dispatch topic", &config.action_dispatch_topic, true),
            ("feedback topic", &config.action_feedback_topic, true),
            ("--knowledge-base", &config.knowledge_base, false),
        ],
        &config.master_uri,
    )
}

/// Each `(what, name, private_ok)` must be a ROS graph name (a letter, `/`
/// or, where private names are fine, `~` first, then letters, digits, `_`
/// and `/`, not ending in `/`), and the master URI an `http://` one.
pub(crate) fn check_graph_names(
    checks: &[(&str, &str, bool)],
    master_uri: &str,
) -> Result<(), NodeError> {
    let valid = |name: &str, private_ok: bool| {
        let mut chars = name.chars();
        let first_ok = chars
            .next()
            .is_some_and(|it| it.is_ascii_alphabetic() || it == '/' || (private_ok && it == '~'));
        first_ok
            && name.len() > 1
            && !name.ends_with('/')
            && !name.contains("//")
            && chars.all(|it| it.is_ascii_alphanumeric() || it == '_' || it == '/')
    };
    for (what, name, private_ok) in checks {
        if !valid(name, *private_ok) {
            return Err(NodeError::Config(format!(
                "{what} `{name}` is not a ROS graph name"
            )));
        }
    }
    if !master_uri.starts_with("http://") {
        return Err(NodeError::Config(format!(
            "the master URI `{master_uri}` does not start with http://"
        )));
    }
    Ok(())
}

/// The global form of `name` for a node called `node` (`/node`) in the
/// root namespace, as the master lists it.
pub(crate) fn global(name: &str, node: &str) -> String {
    if name.starts_with('/') {
        name.to_owned()
    } else if let Some(private) = name.strip_prefix('~') {
        format!("{node}/{}", private.trim_start_matches('/'))
    } else {
        format!("/{name}")
    }
}

/// A SIGINT or SIGTERM arrived.
pub(crate) struct Stopped;

/// A receiver that turns true on SIGINT or SIGTERM.
pub(crate) fn stop_signal() -> watch::Receiver<bool> {
    let (sender, receiver) = watch::channel(false);
    tokio::spawn(async move {
        let interrupt = async {
            // A handler that cannot be installed must not read as a signal.
            if tokio::signal::ctrl_c().await.is_err() {
                std::future::pending::<()>().await;
            }
        };
        let terminate = async {
            match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
                Ok(mut it) => {
                    it.recv().await;
                }
                Err(_) => std::future::pending::<()>().await,
            }
        };
        tokio::select! {
            () = interrupt => {}
            () = terminate => {}
        }
        let _ = sender.send(true);
    });
    receiver
}

/// Waits `delay`, or less when a stop signal arrives.
pub(crate) async fn pause(
    delay: Duration,
    stop: &mut watch::Receiver<bool>,
) -> Result<(), Stopped> {
    if *stop.borrow() {
        return Err(Stopped);
    }
    tokio::select! {
        () = tokio::time::sleep(delay) => Ok(()),
        _ = stop.changed() => Err(Stopped),
    }
}

/// Opens a connection to the master at `uri` with `open`, waiting
/// `backoff`'s next delay after each failure so a master that is down is
/// polled at a slow steady pace; the backoff is reset on success.
/// `Err(Stopped)` when a stop signal comes first.
pub(crate) async fn register<C, E, F>(
    uri: &str,
    backoff: &mut Backoff,
    stop: &mut watch::Receiver<bool>,
    mut open: impl FnMut() -> F,
) -> Result<C, Stopped>
where
    E: std::fmt::Display,
    F: std::future::Future<Output = Result<C, E>>,
{
    loop {
        match open().await {
            Ok(connection) => {
                backoff.reset();
                return Ok(connection);
            }
            Err(err) => {
                let delay = backoff.next_delay();
                log::warn!(
                    "cannot register with the ROS master at {uri}: {err}; retrying in {:.1} s",
                    delay.as_secs_f64()
                );
                pause(delay, stop).await?;
            }
        }
    }
}

/// Why listening on one connection ended.
pub(crate) enum Ended {
    Stopped,
    Lost(String),
    ShutDown(String),
}

/// The registrations of one connection to the master.
struct Connection {
    node: NodeHandle,
    dispatches: Subscriber<DispatchMsg>,
    feedback: Publisher<FeedbackMsg>,
    /// `~control`, alive as long as the connection.
    _control: ServiceServer,
    requests: mpsc::UnboundedReceiver<control::Pending>,
    master: MasterClient,
    node_name: String,
    dispatch_topic: String,
}

impl Connection {
    async fn open(config: &NodeConfig) -> Result<Connection, String> {
        let node_name = global(&config.name, "");
        let attempt = async {
            let node = NodeHandle::new(&config.master_uri, &config.name)
                .await
                .map_err(|it| it.to_string())?;
            let dispatches = node
                .subscribe::<DispatchMsg>(&config.action_dispatch_topic, 1000)
                .await
                .map_err(|it| it.to_string())?;
            // Latched with a queue of 10, as RPActionInterface advertises it.
            let feedback = node
                .advertise::<FeedbackMsg>(&config.action_feedback_topic, 10, true)
                .await
                .map_err(|it| it.to_string())?;
            let control = control::advertise(&node, &format!("{node_name}/control")).await?;
            let client_uri = node.get_client_uri().await.map_err(|it| it.to_string())?;
            let master = MasterClient::new(&config.master_uri, client_uri, node_name.clone())
                .await
                .map_err(|it| it.to_string())?;
            Ok::<_, String>((node, dispatches, feedback, control, master))
        };
        let (node, dispatches, feedback, (control, requests), master) =
            tokio::time::timeout(CONNECT_TIMEOUT, attempt)
                .await
                .map_err(|_| format!("no answer within {} s", CONNECT_TIMEOUT.as_secs()))??;
        Ok(Connection {
            node,
            dispatches,
            feedback,
            _control: control,
            requests,
            master,
            dispatch_topic: global(&config.action_dispatch_topic, &node_name),
            node_name,
        })
    }

    /// Whether the master still answers and still lists our subscription.
    async fn check(&self) -> Result<(), Ended> {
        check_registration(
            &self.node,
            &self.master,
            &self.dispatch_topic,
            &self.node_name,
        )
        .await
    }

    async fn publish(&self, action_id: u64, status: FeedbackStatus, causes: &[GroundAtom]) {
        let mut msg = dispatch::feedback(action_id, status);
        msg.information = causes
            .iter()
            .map(|cause| KeyValue {
                key: control::CAUSE_KEY.to_owned(),
                value: cause.to_string(),
            })
            .collect();
        if let Err(err) = self.feedback.publish(&msg).await {
            log::warn!("dispatch {action_id}: cannot publish feedback {status:?}: {err}");
        }
    }
}

/// Whether the master still answers and still lists `node_name` as a
/// subscriber of `topic`: a restarted master answers but knows nothing of
/// the nodes registered with its predecessor.
pub(crate) async fn check_registration(
    node: &NodeHandle,
    master: &MasterClient,
    topic: &str,
    node_name: &str,
) -> Result<(), Ended> {
    if !node.is_ok() {
        return Err(Ended::ShutDown(format!(
            "another node named {node_name} may have started"
        )));
    }
    match tokio::time::timeout(CALL_TIMEOUT, master.get_system_state()).await {
        Err(_) => Err(Ended::Lost(format!(
            "no answer within {} s",
            CALL_TIMEOUT.as_secs()
        ))),
        Ok(Err(err)) => Err(Ended::Lost(err.to_string())),
        Ok(Ok(state)) if !state.is_subscribed(topic, node_name) => Err(Ended::Lost(
            "it no longer lists this node (restarted?)".to_owned(),
        )),
        Ok(Ok(_)) => Ok(()),
    }
}

struct Session<'a> {
    config: &'a NodeConfig,
    domain: &'a Domain,
    world: World<'a>,
    served: Served,
    backend: &'a mut dyn Backend,
    /// The robot of the last `reset`, which replaces `backend`.
    replaced: Option<Box<dyn Backend>>,
    reset: Option<Box<ResetRobot<'a>>>,
    stop: watch::Receiver<bool>,
    kb: KnowledgeBase,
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
            let actions: Vec<&str> = self.served.names().collect();
            log::info!(
                "{} registered with {uri}: serving {} from {}, feedback on {}, knowledge base /{}",
                connection.node_name,
                actions.join(", "),
                connection.dispatch_topic,
                self.config.action_feedback_topic,
                self.config.knowledge_base
            );
            let ended = self.listen(&mut { connection }).await;
            // Service connections belong to the old registration.
            self.kb.forget();
            match ended {
                Ended::Stopped => return Ok(()),
                Ended::ShutDown(reason) => return Err(NodeError::ShutDown(reason)),
                Ended::Lost(reason) => {
                    log::warn!("lost the ROS master at {uri}: {reason}; registering again");
                }
            }
        }
    }

    async fn listen(&mut self, connection: &mut Connection) -> Ended {
        let mut health = tokio::time::interval(HEALTH_PERIOD);
        health.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
        loop {
            tokio::select! {
                msg = connection.dispatches.next() => match msg {
                    Some(Ok(msg)) => {
                        if self.handle(connection, &msg).await.is_err() {
                            return Ended::Stopped;
                        }
                    }
                    Some(Err(err)) => log::warn!(
                        "unreadable message on {}: {err}",
                        connection.dispatch_topic
                    ),
                    None => return Ended::Lost("the dispatch subscription closed".to_owned()),
                },
                pending = control::next(&mut connection.requests) => {
                    let answer = self.on_control(&pending.request);
                    pending.answer(answer);
                }
                _ = health.tick() => {
                    if let Err(ended) = connection.check().await {
                        return ended;
                    }
                }
                _ = self.stop.changed() => return Ended::Stopped,
            }
        }
    }

    /// A `~control` request: a reset replaces the robot.
    fn on_control(&mut self, request: &str) -> Result<String, String> {
        let command: NaoCommand = serde_json::from_str(request)
            .map_err(|err| format!("not a request of this node: {err}"))?;
        match command {
            NaoCommand::Reset {
                problem,
                noisy,
                seed,
            } => {
                let Some(reset) = self.reset.as_deref_mut() else {
                    return Err("this robot cannot be reset".to_owned());
                };
                let robot = reset(&problem, noisy, seed)?;
                self.replaced = Some(robot);
                log::info!(
                    "reset: a new world, sensors {} (seed {seed})",
                    if noisy { "noisy" } else { "exact" }
                );
                Ok("{}".to_owned())
            }
        }
    }

    async fn handle(&mut self, connection: &Connection, msg: &DispatchMsg) -> Result<(), Stopped> {
        let dispatch = match dispatch::convert(msg, &self.served) {
            Ok(it) => it,
            Err(refusal @ Refusal::NotServed(_)) => {
                log::debug!("ignoring dispatch {}: {refusal}", msg.action_id);
                return Ok(());
            }
            Err(refusal) => {
                log::warn!("not executing dispatch {}: {refusal}", msg.action_id);
                return Ok(());
            }
        };
        let Some(operator) = Operator::find(self.domain, &dispatch.name) else {
            return Ok(());
        };
        let id = dispatch.action_id;
        let bindings = dispatch::bindings(&dispatch);
        log::info!("dispatch {id}: {}", dispatch.to_pddl());
        connection.publish(id, FeedbackStatus::Enabled, &[]).await;
        if operator.durative {
            let changes = self
                .effects(
                    connection,
                    &operator,
                    &bindings,
                    Phase::Start,
                    &BTreeMap::new(),
                )
                .await?;
            self.write(connection, id, &changes).await?;
        }
        let (status, observed, causes) = self.execute(&dispatch);
        let (mut changes, undeclared) = knowledge::sensed(self.domain, &observed);
        for fluent in undeclared {
            log::warn!(
                "dispatch {id}: sensed {fluent} is not a function of the domain; not written"
            );
        }
        if status == FeedbackStatus::Achieved {
            let effects = self
                .effects(connection, &operator, &bindings, Phase::End, &observed)
                .await?;
            changes.extend(effects);
        }
        self.write(connection, id, &changes).await?;
        log::info!("dispatch {id}: {}", status_word(status));
        connection.publish(id, status, &causes).await;
        Ok(())
    }

    /// The action on the backend: its final status, what it sensed, and
    /// what caused a failure when the robot knows.
    fn execute(
        &mut self,
        dispatch: &ActionDispatch,
    ) -> (FeedbackStatus, BTreeMap<GroundAtom, f64>, Vec<GroundAtom>) {
        let id = dispatch.action_id;
        let backend: &mut dyn Backend = match &mut self.replaced {
            Some(it) => &mut **it,
            None => &mut *self.backend,
        };
        match backend.dispatch(dispatch) {
            Ok(feedback) => {
                if feedback.action_id != id {
                    log::warn!(
                        "dispatch {id}: the robot answered for action {}; taken as this one's",
                        feedback.action_id
                    );
                }
                let status = match feedback.status {
                    // A backend that stops at "enabled" never said it succeeded.
                    FeedbackStatus::Enabled => FeedbackStatus::FailedUnknown,
                    other => other,
                };
                (status, feedback.observed, feedback.causes)
            }
            Err(err) => {
                log::error!("dispatch {id}: the robot did not start it: {err}");
                (FeedbackStatus::Failed, BTreeMap::new(), Vec::new())
            }
        }
    }

    /// The operator's changes in `phase`, read in the knowledge base's
    /// state with the sensed values over it; none (after an error line)
    /// when they cannot be ground.
    async fn effects(
        &mut self,
        connection: &Connection,
        operator: &Operator<'_>,
        bindings: &Bindings,
        phase: Phase,
        observed: &BTreeMap<GroundAtom, f64>,
    ) -> Result<Vec<Change>, Stopped> {
        let mut state = State::default();
        if effects::needs_state(operator) {
            match self.kb.state(&connection.node, &mut self.stop).await {
                Ok(it) => state = it,
                Err(KbError::Stopped) => return Err(Stopped),
                Err(KbError::GaveUp(err)) => {
                    log::error!(
                        "cannot read the knowledge base's state ({err}); the effects of `{}` are not written",
                        operator.name.text
                    );
                    return Ok(Vec::new());
                }
            }
            for (key, value) in observed {
                state.set_value(key.clone(), *value);
            }
        }
        match effects::ground(&self.world, &state, operator, bindings, phase) {
            Ok(changes) => Ok(changes),
            Err(err) => {
                log::error!(
                    "the effects of `{}` cannot be written: {err}",
                    operator.name.text
                );
                Ok(Vec::new())
            }
        }
    }

    async fn write(
        &mut self,
        connection: &Connection,
        id: u64,
        changes: &[Change],
    ) -> Result<(), Stopped> {
        if changes.is_empty() {
            return Ok(());
        }
        let request = knowledge::update_request(self.domain, changes);
        match self
            .kb
            .update(&connection.node, &request, &mut self.stop)
            .await
        {
            Ok(response) if response.success => {
                log::debug!("dispatch {id}: {} knowledge items written", changes.len());
                Ok(())
            }
            Ok(_) => {
                log::warn!("dispatch {id}: the knowledge base refused the update");
                Ok(())
            }
            Err(KbError::GaveUp(err)) => {
                log::error!("dispatch {id}: the knowledge base update is lost: {err}");
                Ok(())
            }
            Err(KbError::Stopped) => Err(Stopped),
        }
    }
}

fn status_word(status: FeedbackStatus) -> &'static str {
    match status {
        FeedbackStatus::Enabled => "enabled",
        FeedbackStatus::Achieved => "achieved",
        FeedbackStatus::Failed => "failed",
        FeedbackStatus::FailedUnknown => "outcome unknown, reported as failed",
    }
}

pub(crate) enum KbError {
    Stopped,
    GaveUp(String),
}

/// The knowledge base's services, connected on first use and again after
/// a failure.
pub(crate) struct KnowledgeBase {
    update_service: String,
    propositions_service: String,
    functions_service: String,
    goals_service: String,
    update: Option<ServiceClient<KnowledgeUpdateServiceArray>>,
    propositions: Option<ServiceClient<GetAttributeService>>,
    functions: Option<ServiceClient<GetAttributeService>>,
    goals: Option<ServiceClient<GetAttributeService>>,
}

impl KnowledgeBase {
    pub(crate) fn new(name: &str) -> KnowledgeBase {
        let name = global(name, "");
        KnowledgeBase {
            update_service: format!("{name}/update_array"),
            propositions_service: format!("{name}/state/propositions"),
            functions_service: format!("{name}/state/functions"),
            goals_service: format!("{name}/state/goals"),
            update: None,
            propositions: None,
            functions: None,
            goals: None,
        }
    }

    /// The service whose provider tells one knowledge base from the next.
    pub(crate) fn update_service(&self) -> &str {
        &self.update_service
    }

    pub(crate) fn forget(&mut self) {
        self.update = None;
        self.propositions = None;
        self.functions = None;
        self.goals = None;
    }

    pub(crate) async fn update(
        &mut self,
        node: &NodeHandle,
        request: &<KnowledgeUpdateServiceArray as RosServiceType>::Request,
        stop: &mut watch::Receiver<bool>,
    ) -> Result<<KnowledgeUpdateServiceArray as RosServiceType>::Response, KbError> {
        call(node, &mut self.update, &self.update_service, request, stop).await
    }

    /// Every fact and function the knowledge base holds.
    pub(crate) async fn state(
        &mut self,
        node: &NodeHandle,
        stop: &mut watch::Receiver<bool>,
    ) -> Result<State, KbError> {
        let facts = self.facts(node, stop).await?;
        let functions = self.functions(node, stop).await?;
        Ok(knowledge::state_of(&facts, &functions))
    }

    /// Its facts, functions and goals, read one after another.
    pub(crate) async fn snapshot(
        &mut self,
        node: &NodeHandle,
        stop: &mut watch::Receiver<bool>,
    ) -> Result<(Vec<KnowledgeItem>, Vec<KnowledgeItem>, Vec<KnowledgeItem>), KbError> {
        let facts = self.facts(node, stop).await?;
        let functions = self.functions(node, stop).await?;
        let goals = self.goals(node, stop).await?;
        Ok((facts, functions, goals))
    }

    /// The knowledge base's fact items (an empty name asks for all).
    pub(crate) async fn facts(
        &mut self,
        node: &NodeHandle,
        stop: &mut watch::Receiver<bool>,
    ) -> Result<Vec<KnowledgeItem>, KbError> {
        let all = GetAttributeServiceRequest::default();
        let service = &self.propositions_service;
        Ok(call(node, &mut self.propositions, service, &all, stop)
            .await?
            .attributes)
    }

    /// The knowledge base's function items.
    pub(crate) async fn functions(
        &mut self,
        node: &NodeHandle,
        stop: &mut watch::Receiver<bool>,
    ) -> Result<Vec<KnowledgeItem>, KbError> {
        let all = GetAttributeServiceRequest::default();
        let service = &self.functions_service;
        Ok(call(node, &mut self.functions, service, &all, stop)
            .await?
            .attributes)
    }

    /// The knowledge base's goal items.
    pub(crate) async fn goals(
        &mut self,
        node: &NodeHandle,
        stop: &mut watch::Receiver<bool>,
    ) -> Result<Vec<KnowledgeItem>, KbError> {
        let all = GetAttributeServiceRequest::default();
        let service = &self.goals_service;
        Ok(call(node, &mut self.goals, service, &all, stop)
            .await?
            .attributes)
    }
}

/// One service call, reconnecting and retrying with backoff. A retried
/// update may be applied twice if only its answer was lost; facts and
/// assignments do not mind, an increase would count twice.
pub(crate) async fn call<T: RosServiceType>(
    node: &NodeHandle,
    slot: &mut Option<ServiceClient<T>>,
    service: &str,
    request: &T::Request,
    stop: &mut watch::Receiver<bool>,
) -> Result<T::Response, KbError> {
    let retry = Retry {
        retries: KB_RETRIES,
        refusals: true,
        timeout: CALL_TIMEOUT,
    };
    call_with(node, slot, service, request, stop, retry)
        .await
        .map_err(|err| match err {
            CallError::Stopped => KbError::Stopped,
            CallError::Refused(message) | CallError::GaveUp(message) => KbError::GaveUp(message),
        })
}

/// How [`call_with`] retries.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Retry {
    /// Attempts after the first.
    pub(crate) retries: u32,
    /// Whether a provider's "false" (ROS's failure response) is retried too,
    /// or is an answer.
    pub(crate) refusals: bool,
    /// How long one attempt may take.
    pub(crate) timeout: Duration,
}

/// Why [`call_with`] has no response.
#[derive(Debug)]
pub(crate) enum CallError {
    Stopped,
    /// The provider answered with a failure (its handler returned false).
    Refused(String),
    GaveUp(String),
}

/// roslibrust reports a provider's failure response as an IO error with
/// this text (`service_client.rs`), as opposed to a lost connection.
const FAILURE_RESPONSE: &str = "Failure response from service server";

/// One service call, reconnecting and retrying with backoff as `retry` says.
pub(crate) async fn call_with<T: RosServiceType>(
    node: &NodeHandle,
    slot: &mut Option<ServiceClient<T>>,
    service: &str,
    request: &T::Request,
    stop: &mut watch::Receiver<bool>,
    retry: Retry,
) -> Result<T::Response, CallError> {
    let mut backoff = Backoff::new(Duration::from_millis(250), Duration::from_secs(4));
    loop {
        let attempt = async {
            let client =
                match slot {
                    Some(client) => client,
                    None => slot.insert(node.service_client::<T>(service).await.map_err(|it| {
                        (false, format!("cannot connect ({it}; is it advertised?)"))
                    })?),
                };
            client.call(request).await.map_err(|it| {
                let text = it.to_string();
                (
                    text.contains(FAILURE_RESPONSE),
                    format!("call failed ({text})"),
                )
            })
        };
        let result = tokio::time::timeout(retry.timeout, attempt)
            .await
            .unwrap_or_else(|_| {
                Err((
                    false,
                    format!("no answer within {} s", retry.timeout.as_secs()),
                ))
            });
        match result {
            Ok(response) => {
                if backoff.attempts() > 0 {
                    log::info!("{service} answers again");
                }
                return Ok(response);
            }
            Err((refused, err)) => {
                *slot = None;
                if refused && !retry.refusals {
                    return Err(CallError::Refused(format!("{service}: {err}")));
                }
                if backoff.attempts() >= retry.retries {
                    let message = format!(
                        "{service}: {err} (gave up after {} attempts)",
                        retry.retries + 1
                    );
                    return Err(if refused {
                        CallError::Refused(message)
                    } else {
                        CallError::GaveUp(message)
                    });
                }
                let delay = backoff.next_delay();
                log::warn!("{service}: {err}; retrying in {:.2} s", delay.as_secs_f64());
                pause(delay, stop)
                    .await
                    .map_err(|Stopped| CallError::Stopped)?;
            }
        }
    }
}
