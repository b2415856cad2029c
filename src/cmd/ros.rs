//! `pddl-refine ros nao`: the simulated NAO of `nao serve` as a ROS 1
//! node answering ROSPlan's dispatches; `pddl-refine ros adkra`: ADKRA
//! learning from what ROSPlan dispatches, refining and replanning
//! (docs/ROS.md).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::Subcommand;
use ros::adkra_node::{
    AdkraNodeConfig, RefinedFiles, DEFAULT_PARSING_INTERFACE, DEFAULT_PLANNER_INTERFACE,
    DEFAULT_PLAN_DISPATCHER, DEFAULT_PROBLEM_INTERFACE,
};
use ros::node::{DEFAULT_DISPATCH_TOPIC, DEFAULT_FEEDBACK_TOPIC, DEFAULT_KNOWLEDGE_BASE};
use ros::refinement::{Learner, LearnerError, LearnerInputs};
use ros::{NodeConfig, NodeError};

use crate::cmd::nao::{simulated_kitchen, DEFAULT_PROBLEM};
use crate::cmd::{exit, CliError};
use crate::load::Loaded;

/// The master without `--master` or `ROS_MASTER_URI`.
const DEFAULT_MASTER: &str = "http://127.0.0.1:11311";

#[derive(Debug, Subcommand)]
pub enum RosCommand {
    /// The simulated NAO as a ROSPlan action interface for `goto` and `grip`.
    Nao(NaoArgs),
    /// ADKRA over ROSPlan: record every dispatched action, refine after a failure, replan.
    Adkra(Box<AdkraArgs>),
}

/// Flags of `ros nao`.
#[derive(Debug, clap::Args)]
pub struct NaoArgs {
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
}

pub fn run(command: &RosCommand) -> Result<ExitCode, CliError> {
    match command {
        RosCommand::Nao(args) => nao(args),
        RosCommand::Adkra(args) => adkra(args),
    }
}

fn nao(args: &NaoArgs) -> Result<ExitCode, CliError> {
    let NaoArgs {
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
    } = args;
    let Some(kitchen) = simulated_kitchen(domain.as_ref(), problem.as_ref(), *noisy, *seed)? else {
        return Ok(ExitCode::from(exit::INPUT));
    };
    let (domain, problem, mut backend) = (kitchen.domain, kitchen.problem, kitchen.robot);
    let master_uri = master_uri(master.as_ref());
    let config = NodeConfig {
        master_uri,
        name: name.clone(),
        action_dispatch_topic: action_dispatch_topic.clone(),
        action_feedback_topic: action_feedback_topic.clone(),
        knowledge_base: knowledge_base.clone(),
        verbose: *verbose,
    };
    let reset_domain = domain.clone();
    let reset = move |text: &str, noisy: bool, seed: u64| {
        let problem = experiment::kitchen::parse_problem_text(text)?;
        let robot = experiment::simulated_nao(&reset_domain, &problem, noisy, seed)
            .map_err(|err| err.to_string())?;
        Ok(Box::new(robot) as Box<dyn nao_exec::exec::Backend>)
    };
    let robot = ros::node::Robot {
        domain: &domain,
        problem: &problem,
        backend: &mut backend,
        backend_actions: &ros::NAO_ACTIONS,
        reset: Some(Box::new(reset)),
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

/// Flags of `ros adkra`.
#[derive(Debug, clap::Args)]
pub struct AdkraArgs {
    /// The robot's experience store (created if absent); every execution is recorded there.
    #[arg(long, value_name = "EXP.db")]
    experience: PathBuf,
    /// The domain ROSPlan's knowledge base loaded (default: the corpus kitchen's).
    #[arg(long, requires = "problem")]
    domain: Option<PathBuf>,
    /// The problem whose init holds the bounds (default: corpus p01).
    #[arg(long)]
    problem: Option<PathBuf>,
    /// Write the refined files as DIR/<domain file name> and DIR/<problem file name>
    /// [default: the experience store's folder].
    #[arg(long, value_name = "DIR")]
    out_dir: Option<PathBuf>,
    /// ADKRA configuration (JSON, as for `refine`).
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Anomaly detector [default: collective, or the configuration's].
    #[arg(long, value_enum)]
    detector: Option<super::refine::Detector>,
    /// Learner [default: estimate, or the configuration's]; `paper`
    /// reproduces the paper. The node does not explore: it runs the plans
    /// ROSPlan makes with the knowledge it holds and never tries a task
    /// that knowledge refuses (no `--explore-budget`; `experiment` explores
    /// in process).
    #[arg(long, value_enum)]
    learner: Option<super::refine::Learner>,
    /// Functions the robot senses and writes to the knowledge base before its final feedback.
    #[arg(
        long,
        value_name = "FUNCTION",
        value_delimiter = ',',
        default_value = "dist_to,hwangle"
    )]
    observe: Vec<String>,
    /// Replans per task after failures.
    #[arg(long, value_name = "N", default_value_t = 3)]
    max_replans: usize,
    /// Planner for `planning_server_params` once the domain is refined
    /// [default: timeout 10 <this binary> plan DOMAIN PROBLEM].
    #[arg(long, value_name = "CMD")]
    planner_command: Option<String>,
    /// Shell command that restarts the knowledge base on a refined domain; DOMAIN and
    /// PROBLEM are replaced by the refined domain and a problem holding the current state.
    #[arg(long, value_name = "CMD")]
    restart_knowledge_base: Option<String>,
    /// The ROS master [default: $ROS_MASTER_URI, else http://127.0.0.1:11311].
    #[arg(long, value_name = "URI")]
    master: Option<String>,
    /// The node's name.
    #[arg(long, value_name = "NODE", default_value = "adkra")]
    name: String,
    /// Where ROSPlan's dispatcher publishes actions.
    #[arg(long, value_name = "TOPIC", default_value = DEFAULT_DISPATCH_TOPIC)]
    action_dispatch_topic: String,
    /// Where action interfaces publish feedback.
    #[arg(long, value_name = "TOPIC", default_value = DEFAULT_FEEDBACK_TOPIC)]
    action_feedback_topic: String,
    /// The knowledge base node.
    #[arg(long, value_name = "NODE", default_value = DEFAULT_KNOWLEDGE_BASE)]
    knowledge_base: String,
    /// The problem interface node.
    #[arg(long, value_name = "NODE", default_value = DEFAULT_PROBLEM_INTERFACE)]
    problem_interface: String,
    /// The planner interface node.
    #[arg(long, value_name = "NODE", default_value = DEFAULT_PLANNER_INTERFACE)]
    planner_interface: String,
    /// The plan parser node.
    #[arg(long, value_name = "NODE", default_value = DEFAULT_PARSING_INTERFACE)]
    parsing_interface: String,
    /// The plan dispatcher node.
    #[arg(long, value_name = "NODE", default_value = DEFAULT_PLAN_DISPATCHER)]
    plan_dispatcher: String,
    /// Also log replayed messages and retries in detail.
    #[arg(long, short)]
    verbose: bool,
}

/// The files the node writes: the refined pair, the state a restarted
/// knowledge base loads, and the planner interface's folder.
struct OutDir {
    domain: PathBuf,
    problem: PathBuf,
    state: PathBuf,
    planning: PathBuf,
}

impl RefinedFiles for OutDir {
    fn write(&mut self, domain: &str, problem: &str) -> Result<(PathBuf, PathBuf), String> {
        // Both staged before either is renamed: never one refined file
        // beside the other's older version for longer than two renames.
        crate::fsutil::stage(&[
            (&self.domain, domain.as_bytes()),
            (&self.problem, problem.as_bytes()),
        ])
        .and_then(crate::fsutil::Staged::rename_all)
        .map_err(|err| format!("{}: {err}", self.domain.display()))?;
        Ok((self.domain.clone(), self.problem.clone()))
    }

    fn write_state(&mut self, problem: &str) -> Result<PathBuf, String> {
        crate::fsutil::write_atomic(&self.state, problem.as_bytes())
            .map_err(|err| format!("{}: {err}", self.state.display()))?;
        Ok(self.state.clone())
    }

    fn planning_dir(&self) -> PathBuf {
        self.planning.clone()
    }
}

fn adkra(args: &AdkraArgs) -> Result<ExitCode, CliError> {
    let planner_command = match &args.planner_command {
        Some(it) => it.clone(),
        None => {
            let exe = std::env::current_exe().map_err(|err| {
                input_error(format!(
                    "cannot find this binary for --planner-command: {err}"
                ))
            })?;
            format!(
                "timeout 10 '{}' plan DOMAIN PROBLEM",
                exe.display().to_string().replace('\'', r"'\''")
            )
        }
    };
    let node_config = AdkraNodeConfig {
        master_uri: master_uri(args.master.as_ref()),
        name: args.name.clone(),
        action_dispatch_topic: args.action_dispatch_topic.clone(),
        action_feedback_topic: args.action_feedback_topic.clone(),
        knowledge_base: args.knowledge_base.clone(),
        problem_interface: args.problem_interface.clone(),
        planner_interface: args.planner_interface.clone(),
        parsing_interface: args.parsing_interface.clone(),
        plan_dispatcher: args.plan_dispatcher.clone(),
        max_replans: args.max_replans,
        planner_command,
        restart_knowledge_base: args.restart_knowledge_base.clone(),
        verbose: args.verbose,
    };
    // Before anything is opened or created.
    ros::adkra_node::check(&node_config).map_err(|err| CliError::usage(err.to_string()))?;
    let mut loaded = Loaded::default();
    let (domain, domain_text, domain_name) = match &args.domain {
        Some(path) => {
            let (file, domain) = loaded.domain(path)?;
            let text = loaded.sources.get(file).expect("loaded").text.clone();
            (domain, text, file_name(path)?)
        }
        None => {
            let text = experiment::kitchen::KB_DOMAIN;
            let domain = experiment::kitchen::parse_domain_text(text).map_err(input_error)?;
            (domain, text.to_owned(), "domain.pddl".into())
        }
    };
    let (problem, problem_text, problem_name) = match &args.problem {
        Some(path) => {
            let (file, problem) = loaded.problem(path)?;
            let text = loaded.sources.get(file).expect("loaded").text.clone();
            (problem, text, file_name(path)?)
        }
        None => {
            let problem =
                experiment::kitchen::parse_problem_text(DEFAULT_PROBLEM).map_err(input_error)?;
            (problem, DEFAULT_PROBLEM.to_owned(), "p01.pddl".into())
        }
    };
    loaded.check(&domain, &[&problem]);
    if loaded.has_errors() {
        loaded.report();
        return Ok(ExitCode::from(exit::INPUT));
    }
    loaded.report();
    let mut files = out_dir(args, &domain_name, &problem_name)?;
    let mut config = match &args.config {
        Some(path) => {
            let text = crate::load::read_text(path)?;
            adkra::Config::from_json(&text)
                .map_err(|err| input_error(format!("{}: {err}", path.display())))?
        }
        None => adkra::Config::default(),
    };
    if let Some(detector) = args.detector {
        config.detector = match detector {
            super::refine::Detector::Paper => adkra::DetectorKind::Paper,
            super::refine::Detector::Density => adkra::DetectorKind::Density,
            super::refine::Detector::Collective => adkra::DetectorKind::Collective,
        };
    }
    if let Some(learner) = args.learner {
        config.learner = match learner {
            super::refine::Learner::Paper => adkra::LearnerKind::Paper,
            super::refine::Learner::Safe => adkra::LearnerKind::Safe,
            super::refine::Learner::VersionSpace => adkra::LearnerKind::VersionSpace,
            super::refine::Learner::Estimate => adkra::LearnerKind::Estimate,
        };
    }
    config
        .observed
        .extend(args.observe.iter().filter(|it| !it.is_empty()).cloned());
    let inputs = LearnerInputs {
        domain,
        problem,
        domain_text,
        problem_text,
        config,
        sensed: Vec::new(),
    };
    let (learner, history) = Learner::new(inputs, &args.experience).map_err(|err| match err {
        LearnerError::NothingObserved => CliError::usage(err.to_string()),
        other => input_error(format!(
            "{}: {other}",
            super::experience::store_name(&args.experience)
        )),
    })?;
    for (id, reason) in &history.skipped {
        let id = id.map_or_else(|| "?".to_owned(), |it| it.to_string());
        eprintln!("warning: skipped stored execution {id}: {reason}");
    }
    eprintln!(
        "info: {} stored executions from {} are the experience ADKRA starts with",
        history.replayed,
        super::experience::store_name(&args.experience)
    );
    match ros::adkra_node::run(&node_config, learner, &mut files) {
        Ok(()) => Ok(ExitCode::SUCCESS),
        Err(err @ NodeError::Config(_)) => Err(CliError::usage(err.to_string())),
        Err(err) => Err(input_error(err.to_string())),
    }
}

/// The output files, checked before anything runs: none is an input, and
/// their folder takes new files.
fn out_dir(args: &AdkraArgs, domain: &str, problem: &str) -> Result<OutDir, CliError> {
    let dir = match &args.out_dir {
        Some(dir) => dir.clone(),
        // A store on a server has no folder: the current one.
        None if adkra::store::ServerUrl::from_store_arg(&args.experience).is_some() => {
            PathBuf::from(".")
        }
        None => args
            .experience
            .parent()
            .filter(|it| !it.as_os_str().is_empty())
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf),
    };
    if dir.exists() && !dir.is_dir() {
        return Err(CliError::usage(format!(
            "--out-dir {}: not a directory",
            dir.display()
        )));
    }
    let stem = Path::new(problem)
        .file_stem()
        .map_or_else(|| "problem".into(), |it| it.to_string_lossy().into_owned());
    let files = OutDir {
        domain: dir.join(domain),
        problem: dir.join(problem),
        state: dir.join(format!("{stem}.state.pddl")),
        planning: dir.join("planning"),
    };
    if files.domain == files.problem {
        return Err(CliError::usage(format!(
            "the domain and the problem would both be written to {}",
            files.domain.display()
        )));
    }
    std::fs::create_dir_all(&files.planning).map_err(|err| CliError::io(&files.planning, err))?;
    let mut inputs: Vec<&Path> = vec![&args.experience];
    inputs.extend(args.domain.as_deref());
    inputs.extend(args.problem.as_deref());
    inputs.extend(args.config.as_deref());
    for output in [&files.domain, &files.problem, &files.state] {
        crate::fsutil::check_output_not_input(output, &inputs)?;
        for removed in crate::fsutil::remove_stale_temporaries(output) {
            eprintln!(
                "removed {}, left behind by an interrupted run",
                removed.display()
            );
        }
    }
    // Fails now, not at the first refinement, when the folder is read-only.
    let probe = dir.join(format!(".pddl-refine-probe{}", std::process::id()));
    crate::fsutil::stage(&[(&probe, b"")])
        .map(drop)
        .map_err(|err| CliError::io(&dir, err))?;
    Ok(files)
}

fn file_name(path: &Path) -> Result<String, CliError> {
    path.file_name()
        .map(|it| it.to_string_lossy().into_owned())
        .ok_or_else(|| CliError::usage(format!("{}: not a file name", path.display())))
}

pub(crate) fn master_uri(master: Option<&String>) -> String {
    master
        .cloned()
        .or_else(|| std::env::var("ROS_MASTER_URI").ok())
        .filter(|it| !it.is_empty())
        .unwrap_or_else(|| DEFAULT_MASTER.to_owned())
}

fn input_error(message: String) -> CliError {
    CliError::Message {
        message,
        code: exit::INPUT,
    }
}
