//! The paper's experiment over ROS: the procedure of
//! the `experiment` crate with every task run by the planning system.
//!
//! ```text
//!  driver ── reset (world, noise seed) ──▶ ros nao  ~control
//!         ── run-task (mode, episode) ──▶ ros adkra ~control
//!              ros adkra: knowledge base ← episode (+ learned knowledge);
//!              problem generation, planning (pddl-refine), parsing,
//!              dispatch ─▶ ros nao ─▶ feedback ─▶ record, learn
//!         ◀─ the task's records (outcome, blamed, causes) ─┘
//! ```
//!
//! The episodes, the simulated NAO of each (its noise seed) and ADKRA are
//! the in-process experiment's, so at the same seed the failures and
//! refinements are the same; what differs is that ROSPlan generates each
//! problem from its knowledge base, plans through `pddl-refine plan`, and
//! dispatches over topics.

use std::path::Path;
use std::time::Duration;

use experiment::{
    kitchen, run_passes, ExperimentError, KitchenConfig, KitchenScenario, KitchenSetup, Pass,
    ScenarioResult, TaskRunner,
};
use nao_exec::exec::{TaskOutcome, TaskReport};
use pddl_parse::{Domain, Problem};
use roslibrust::ros1::{NodeHandle, ServiceClient};
use tokio::sync::watch;

use crate::control::{AdkraCommand, BeginRequest, KnowledgeWire, LearnMode, NaoCommand, TaskWire};
use crate::msg::pddl_refine_msgs::{Command, CommandRequest};
use crate::node::{call_with, global, stop_signal, CallError, Retry};

/// How long a task may take end to end (planning, a plan on the robot).
const TASK_TIMEOUT: Duration = Duration::from_secs(600);
/// How many first tasks all ending for want of a problem stop the run.
const FAIL_FAST_TASKS: usize = 3;
/// How long the nodes may take to come up.
const STARTUP: Duration = Duration::from_secs(60);

/// Where the driver registers and whom it drives.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DriverConfig {
    /// The master.
    pub master_uri: String,
    /// The `ros nao` node.
    pub nao_node: String,
    /// The `ros adkra` node.
    pub adkra_node: String,
}

/// A connection to the two nodes.
pub struct Driver {
    runtime: tokio::runtime::Runtime,
    node: NodeHandle,
    nao: Control,
    adkra: Control,
    stop: watch::Receiver<bool>,
}

/// One node's `~control`, connected once it is up.
struct Control {
    service: String,
    client: Option<ServiceClient<Command>>,
}

impl Driver {
    /// Registers with the master and waits (a minute at most) for both
    /// nodes' `~control` services.
    pub fn connect(config: &DriverConfig) -> Result<Driver, String> {
        crate::logger::init(false);
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .map_err(|err| err.to_string())?;
        let node = runtime.block_on(async {
            tokio::time::timeout(
                crate::node::CONNECT_TIMEOUT,
                NodeHandle::new(&config.master_uri, "pddl_refine_experiment"),
            )
            .await
            .map_err(|_| format!("the ROS master at {} does not answer", config.master_uri))?
            .map_err(|err| format!("registering with {}: {err}", config.master_uri))
        })?;
        let stop = runtime.block_on(async { stop_signal() });
        let control = |name: &str| Control {
            service: format!("{}/control", global(name, "")),
            client: None,
        };
        let mut driver = Driver {
            runtime,
            node,
            nao: control(&config.nao_node),
            adkra: control(&config.adkra_node),
            stop,
        };
        driver.wait_for_nodes()?;
        Ok(driver)
    }

    fn wait_for_nodes(&mut self) -> Result<(), String> {
        let Driver {
            runtime,
            node,
            nao,
            adkra,
            ..
        } = self;
        runtime.block_on(async {
            let deadline = tokio::time::Instant::now() + STARTUP;
            for control in [nao, adkra] {
                loop {
                    if let Ok(client) = node.service_client::<Command>(&control.service).await {
                        control.client = Some(client);
                        break;
                    }
                    if tokio::time::Instant::now() >= deadline {
                        return Err(format!(
                            "no node provides {} (start `pddl-refine ros nao` and \
                             `pddl-refine ros adkra`, e.g. with crates/ros/launch/experiment.launch)",
                            control.service
                        ));
                    }
                    tokio::time::sleep(Duration::from_millis(250)).await;
                }
            }
            Ok(())
        })
    }

    /// One request to the NAO node.
    fn nao(&mut self, command: &NaoCommand) -> Result<String, String> {
        let request = serde_json::to_string(command).map_err(|err| err.to_string())?;
        self.runtime
            .block_on(ask(&self.node, &mut self.nao, request, &mut self.stop))
    }

    /// One request to the ADKRA node.
    fn adkra(&mut self, command: &AdkraCommand) -> Result<String, String> {
        let request = serde_json::to_string(command).map_err(|err| err.to_string())?;
        self.runtime
            .block_on(ask(&self.node, &mut self.adkra, request, &mut self.stop))
    }
}

async fn ask(
    node: &NodeHandle,
    control: &mut Control,
    request: String,
    stop: &mut watch::Receiver<bool>,
) -> Result<String, String> {
    let retry = Retry {
        retries: 2,
        refusals: false,
        timeout: TASK_TIMEOUT,
    };
    let service = &control.service;
    let response = call_with(
        node,
        &mut control.client,
        service,
        &CommandRequest { request },
        stop,
        retry,
    )
    .await
    .map_err(|err| match err {
        CallError::Stopped => "stopped".to_owned(),
        CallError::Refused(message) | CallError::GaveUp(message) => {
            format!("{service}: {message}")
        }
    })?;
    if response.success {
        Ok(response.response)
    } else {
        Err(format!("{service}: {}", response.message))
    }
}

/// One kitchen scenario over ROS: the ADKRA node begins a fresh learner
/// with its store at `store`, then the three passes run through ROSPlan.
pub fn run_kitchen(
    driver: &mut Driver,
    scenario: KitchenScenario,
    config: &KitchenConfig,
    adkra_config: &adkra::Config,
    store: &Path,
    on_episode: &mut dyn FnMut(Pass, usize),
) -> Result<ScenarioResult, ExperimentError> {
    let setup = KitchenSetup::new(scenario, config)?;
    let model = ExperimentError::Model;
    let first = setup
        .episodes
        .first()
        .ok_or_else(|| model("no episodes".to_owned()))?;
    driver
        .adkra(&AdkraCommand::Begin(Box::new(BeginRequest {
            store: store.display().to_string(),
            domain: kitchen::KB_DOMAIN.to_owned(),
            problem: first.kb_problem_text.clone(),
            config: adkra_config.clone(),
            bound_functions: experiment::kitchen_bound_functions().into_iter().collect(),
            noise_margins: setup.noise_margins.clone(),
            sensor_noise: setup.sensor_noise.clone(),
            max_replans: 0,
        })))
        .map_err(model)?;
    let mut runner = RosRunner {
        driver,
        setup: &setup,
        config,
        outcomes: Vec::new(),
        intervals: Default::default(),
    };
    let mut result = run_passes(scenario.name(), &setup.problems, &mut runner, on_episode)?;
    if let Some(why) = stack_cannot_plan(&runner.outcomes) {
        return Err(model(why));
    }
    // The node's fits, as the in-process learner's are read.
    result.intervals = std::mem::take(&mut runner.intervals);
    setup.finish(&mut result, config);
    Ok(result)
}

/// Why the stack could not plan at all, when every task ended without a
/// plan and without dispatching anything (no problem file, a planning
/// service that stays away): a report of such a run would hold no
/// experiment, only a stack that cannot work.
pub fn stack_cannot_plan(tasks: &[Ended]) -> Option<String> {
    let first = match &tasks.first()?.outcome {
        TaskOutcome::PlannerStopped(why) => why,
        _ => return None,
    };
    let none_planned = tasks
        .iter()
        .all(|it| it.dispatched == 0 && matches!(it.outcome, TaskOutcome::PlannerStopped(_)));
    none_planned.then(|| {
        format!(
            "ROSPlan planned none of the {} tasks, so the stack cannot run the experiment: {first}",
            tasks.len()
        )
    })
}

/// How one task ended, as [`stack_cannot_plan`] reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct Ended {
    /// The outcome.
    pub outcome: TaskOutcome,
    /// How many actions were dispatched.
    pub dispatched: usize,
}

struct RosRunner<'a> {
    driver: &'a mut Driver,
    setup: &'a KitchenSetup,
    config: &'a KitchenConfig,
    /// How each task ended, in order.
    outcomes: Vec<Ended>,
    /// The node's fitted intervals, with the refined knowledge.
    intervals: std::collections::BTreeMap<String, (f64, f64)>,
}

impl TaskRunner for RosRunner<'_> {
    fn run_task(
        &mut self,
        pass: Pass,
        index: usize,
        _problem: &Problem,
    ) -> Result<TaskReport, ExperimentError> {
        let model = ExperimentError::Model;
        let episode = &self.setup.episodes[index];
        self.driver
            .nao(&NaoCommand::Reset {
                problem: episode.kb_problem_text.clone(),
                noisy: self.config.noise,
                seed: pass.noise_seed(self.config.seed, index),
            })
            .map_err(model)?;
        let mode = match pass {
            Pass::Without => LearnMode::Record,
            Pass::Learning => LearnMode::Learn,
            Pass::Repeat => LearnMode::Store,
        };
        let answer = self
            .driver
            .adkra(&AdkraCommand::RunTask {
                mode,
                problem: episode.kb_problem_text.clone(),
            })
            .map_err(model)?;
        let wire: TaskWire = serde_json::from_str(&answer)
            .map_err(|err| model(format!("the ADKRA node's task report: {err}")))?;
        let report = wire.into_report();
        self.outcomes.push(Ended {
            outcome: report.outcome.clone(),
            dispatched: report.records.len(),
        });
        // Three first tasks none of which got a plan is a stack that
        // cannot plan: stop now rather than after every episode's timeouts.
        if self.outcomes.len() == FAIL_FAST_TASKS {
            if let Some(why) = stack_cannot_plan(&self.outcomes) {
                return Err(model(why));
            }
        }
        Ok(report)
    }

    fn refined(&mut self) -> Result<(Domain, Problem), ExperimentError> {
        let model = ExperimentError::Model;
        let answer = self.driver.adkra(&AdkraCommand::Knowledge).map_err(model)?;
        let wire: KnowledgeWire = serde_json::from_str(&answer)
            .map_err(|err| model(format!("the ADKRA node's knowledge: {err}")))?;
        self.intervals = wire.intervals;
        Ok((
            kitchen::parse_domain_text(&wire.domain).map_err(model)?,
            kitchen::parse_problem_text(&wire.problem).map_err(model)?,
        ))
    }
}
