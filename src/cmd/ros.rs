//! `pddl-refine ros nao`: the simulated NAO of `nao serve` as a ROS 1
//! node answering ROSPlan's dispatches (docs/ROS.md).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Subcommand;
use nao_exec::backend::{KitchenWorld, NaoBackend};
use nao_exec::sim::scene::SceneConfig;
use nao_exec::sim::sensors::SensorConfig;
use nao_exec::sim::NaoSim;
use ros::node::{DEFAULT_DISPATCH_TOPIC, DEFAULT_FEEDBACK_TOPIC, DEFAULT_KNOWLEDGE_BASE};
use ros::{NodeConfig, NodeError};

use crate::cmd::{exit, CliError};
use crate::load::Loaded;

/// The world without `--problem`, as for `nao serve`: the paper's Figure 11 task.
const DEFAULT_PROBLEM: &str = include_str!("../../corpus/nao-kitchen/p01.pddl");
/// The master without `--master` or `ROS_MASTER_URI`.
const DEFAULT_MASTER: &str = "http://127.0.0.1:11311";

#[derive(Debug, Subcommand)]
pub enum RosCommand {
    /// The simulated NAO as a ROSPlan action interface for `goto` and `grip`.
    Nao {
        /// The ROS master [default: $ROS_MASTER_URI, else http://127.0.0.1:11311].
        #[arg(long, value_name = "URI")]
        master: Option<String>,
        /// Kitchen domain (default: the corpus's), the one ROSPlan's knowledge base loaded.
        #[arg(long, requires = "problem")]
        domain: Option<PathBuf>,
        /// Kitchen problem giving waypoints, cup and angle (default: corpus p01).
        #[arg(long)]
        problem: Option<PathBuf>,
        /// Simulate the NAO's camera noise and placement error.
        #[arg(long)]
        noisy: bool,
        /// Seed of the noise.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// The node's name.
        #[arg(long, value_name = "NODE", default_value = "nao_action_interface")]
        name: String,
        /// Where ROSPlan's dispatcher publishes actions.
        #[arg(long, value_name = "TOPIC", default_value = DEFAULT_DISPATCH_TOPIC)]
        action_dispatch_topic: String,
        /// Where the dispatcher reads feedback.
        #[arg(long, value_name = "TOPIC", default_value = DEFAULT_FEEDBACK_TOPIC)]
        action_feedback_topic: String,
        /// The knowledge base node whose services are called.
        #[arg(long, value_name = "NODE", default_value = DEFAULT_KNOWLEDGE_BASE)]
        knowledge_base: String,
        /// Also log ignored dispatches and knowledge base writes.
        #[arg(long, short)]
        verbose: bool,
    },
}

pub fn run(command: &RosCommand) -> Result<ExitCode, CliError> {
    let RosCommand::Nao {
        master,
        domain,
        problem,
        noisy,
        seed,
        name,
        action_dispatch_topic,
        action_feedback_topic,
        knowledge_base,
        verbose,
    } = command;
    let model_error = |message: String| CliError::Message {
        message,
        code: exit::INPUT,
    };
    let mut loaded = Loaded::default();
    let domain = match domain {
        Some(path) => loaded.domain(path)?.1,
        None => nao_exec::experiment::kitchen::parse_domain_text(
            nao_exec::experiment::kitchen::KB_DOMAIN,
        )
        .map_err(model_error)?,
    };
    let problem = match problem {
        Some(path) => loaded.problem(path)?.1,
        None => nao_exec::experiment::kitchen::parse_problem_text(DEFAULT_PROBLEM)
            .map_err(model_error)?,
    };
    if loaded.has_errors() {
        loaded.report();
        return Ok(ExitCode::from(exit::INPUT));
    }
    let world = KitchenWorld::from_problem(&domain, &problem)
        .map_err(|err| model_error(err.to_string()))?;
    let sensors = if *noisy {
        SensorConfig::noisy(*seed)
    } else {
        SensorConfig::exact(*seed)
    };
    let mut backend = NaoBackend::new(NaoSim::new(SceneConfig::calibrated(), sensors), world);
    let master_uri = master
        .clone()
        .or_else(|| std::env::var("ROS_MASTER_URI").ok())
        .filter(|it| !it.is_empty())
        .unwrap_or_else(|| DEFAULT_MASTER.to_owned());
    let config = NodeConfig {
        master_uri,
        name: name.clone(),
        action_dispatch_topic: action_dispatch_topic.clone(),
        action_feedback_topic: action_feedback_topic.clone(),
        knowledge_base: knowledge_base.clone(),
        verbose: *verbose,
    };
    let robot = ros::node::Robot {
        domain: &domain,
        problem: &problem,
        backend: &mut backend,
        backend_actions: &ros::NAO_ACTIONS,
    };
    match ros::run(&config, robot) {
        Ok(()) => Ok(ExitCode::SUCCESS),
        Err(err @ NodeError::Config(_)) => Err(CliError::usage(err.to_string())),
        Err(err) => Err(CliError::Message {
            message: err.to_string(),
            code: exit::INPUT,
        }),
    }
}
