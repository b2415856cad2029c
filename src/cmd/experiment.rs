//! `pddl-refine experiment`: the paper's testing procedure (section 5.1) on
//! the kitchen's four fault scenarios and on benchmark domains with an
//! injected fault; writes `report.json`, the refined files, the experience
//! databases and Figure 18, and prints the summary table.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use adkra::store::ExperienceStore;
use clap::{Args, ValueEnum};
use experiment::adkra_learner::AdkraLearner;
use experiment::benchmark::{self, BenchmarkInput};
use experiment::fleet::FleetComparison;
use experiment::report::{self, ScenarioResult, Target};
use experiment::{
    run_kitchen, ExperimentError, KitchenConfig, KitchenRobot, KitchenScenario, Learner,
};
use indicatif::{ProgressBar, ProgressStyle};
use pddl_parse::{Domain, Problem};
use serde_json::json;

use crate::cmd::{print_stdout, CliError};
use crate::fsutil::write_atomic;

#[derive(Debug, Args)]
pub struct ExperimentArgs {
    /// `distance`, `angle`, `collective`, `group`, `all` (the four),
    /// `benchmark:<domain>` (delivery, counters) or `benchmarks` (both);
    /// several comma-separated.
    #[arg(long, default_value = "all")]
    pub scenario: String,
    /// Random problems per kitchen scenario (benchmarks use at most this
    /// many of their first problems, and never more than 5).
    #[arg(long, default_value_t = 100)]
    pub episodes: usize,
    /// Seed of the problems and the sensor noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Simulated NAO sensor noise; `both` runs the kitchen twice.
    #[arg(long, value_enum, default_value_t = NoiseArg::Both)]
    pub noise: NoiseArg,
    /// ADKRA's learner: `estimate` fits each bound to all the evidence
    /// under noise (issue 25); `paper` reproduces the paper.
    #[arg(long, value_enum, default_value_t = LearnerArg::Estimate)]
    pub learner: LearnerArg,
    /// ADKRA's anomaly detector.
    #[arg(long, value_enum, default_value_t = DetectorArg::Collective)]
    pub detector: DetectorArg,
    /// The kitchen's robot: the kinematic simulator or the true model.
    #[arg(long, value_enum, default_value_t = RobotArg::Sim)]
    pub robot: RobotArg,
    /// Output directory.
    #[arg(long, default_value = "experiment-out")]
    pub out: PathBuf,
    /// The benchmark folder, holding delivery/ and counters/ (default:
    /// ../shared/benchmarks/numeric).
    #[arg(long, value_name = "DIR")]
    pub benchmarks: Option<PathBuf>,
    /// With noise: how many standard deviations of the readings' noise
    /// ADKRA keeps inside its learned bounds and lines (fewer: more tasks
    /// attempted, more of them fail).
    #[arg(long, default_value_t = experiment::kitchen::DEFAULT_MARGIN_SD, value_parser = parse_margin_sd)]
    pub margin_sd: f64,
    /// Exploration's risk budget (the estimate learner): at most F expected
    /// failures per 100 tasks from trying refused tasks with optimistic
    /// knowledge; 0 never explores [default: 1; 0 with --ros, whose nodes
    /// do not explore].
    #[arg(long, value_name = "F", value_parser = parse_margin_sd)]
    pub explore_budget: Option<f64>,
    /// How many times the robot walks again when the reading it takes on
    /// arriving puts it where the knowledge in force forbids the grip; 0
    /// grips from wherever the walk ended, as the paper's robot [default:
    /// 2; 0 with --learner paper, and with --ros, whose dispatcher does not
    /// check readings].
    #[arg(long, value_name = "N")]
    pub reapproach: Option<usize>,
    /// Run the kitchen scenarios through ROS 1: ROSPlan generates, plans
    /// (with pddl-refine) and dispatches each task, `ros nao` executes it
    /// and `ros adkra` learns (crates/ros/launch/experiment.launch starts
    /// them all; docs/ROS.md).
    #[arg(long)]
    pub ros: bool,
    /// With --ros: the ROS master [default: $ROS_MASTER_URI, else http://127.0.0.1:11311].
    #[arg(long, value_name = "URI", requires = "ros")]
    pub master: Option<String>,
    /// With --ros: the `ros nao` node.
    #[arg(long, value_name = "NODE", default_value = "nao_action_interface")]
    pub nao_node: String,
    /// With --ros: the `ros adkra` node.
    #[arg(long, value_name = "NODE", default_value = "adkra")]
    pub adkra_node: String,
    /// Also run each kitchen scenario with a fleet of N simulated robots
    /// sharing one experience store (tasks dealt round-robin), and the same
    /// N robots each learning alone; reports failures per robot beside the
    /// one-robot run and draws fleet-learning.svg/png.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=64))]
    pub fleet: Option<u16>,
    /// With --fleet: the fleet's store, a new SQLite file or an empty
    /// PostgreSQL database (`postgres://...`) [default: fleet.db beside
    /// each scenario's results]. It holds one run: select one scenario and
    /// one noise setting.
    #[arg(long, value_name = "STORE", requires = "fleet")]
    pub store: Option<PathBuf>,
}

fn parse_margin_sd(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(value) if value.is_finite() && value >= 0.0 => Ok(value),
        _ => Err(format!(
            "`{text}` is not a number >= 0 of standard deviations"
        )),
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum NoiseArg {
    Off,
    Nao,
    Both,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LearnerArg {
    Paper,
    Safe,
    VersionSpace,
    Estimate,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum DetectorArg {
    Paper,
    Density,
    Collective,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum RobotArg {
    Sim,
    Truth,
}

/// What to run, decoded from `--scenario`.
#[derive(Debug, Default)]
struct Selection {
    kitchen: Vec<KitchenScenario>,
    benchmarks: Vec<&'static benchmark::BenchmarkFault>,
}

fn select(text: &str) -> Result<Selection, CliError> {
    let mut res = Selection::default();
    for item in text.split(',').map(str::trim).filter(|it| !it.is_empty()) {
        match item.to_ascii_lowercase().as_str() {
            "all" | "kitchen" => res.kitchen.extend(KitchenScenario::ALL),
            "benchmarks" => res.benchmarks.extend(benchmark::FAULTS.iter()),
            other => {
                if let Some(domain) = other.strip_prefix("benchmark:") {
                    let fault = benchmark::fault_for(domain).ok_or_else(|| {
                        CliError::usage(format!(
                            "no fault defined for benchmark `{domain}`, expected one of: {}",
                            benchmark::FAULTS.map(|it| it.domain).join(", ")
                        ))
                    })?;
                    res.benchmarks.push(fault);
                } else if let Some(scenario) = KitchenScenario::from_name(other) {
                    res.kitchen.push(scenario);
                } else {
                    return Err(CliError::usage(format!(
                        "unknown scenario `{item}`, expected distance, angle, collective, group, kitchen, benchmark:<domain>, benchmarks or all"
                    )));
                }
            }
        }
    }
    res.kitchen.dedup();
    res.benchmarks.dedup_by_key(|it| it.domain);
    if res.kitchen.is_empty() && res.benchmarks.is_empty() {
        return Err(CliError::usage("no scenario selected"));
    }
    Ok(res)
}

/// The exploration budget in force: the estimate learner's, in process
/// (`ros adkra` tries no task its knowledge refuses: over ROS the run
/// matches the in-process one at budget 0).
fn explore_budget(args: &ExperimentArgs) -> Result<f64, CliError> {
    if args.learner != LearnerArg::Estimate {
        return Ok(0.0);
    }
    if args.ros {
        return match args.explore_budget {
            Some(budget) if budget > 0.0 => Err(CliError::usage(
                "--explore-budget with --ros: the ROS nodes do not explore (`ros adkra` tries no task its knowledge refuses); explore in process, or pass --explore-budget 0",
            )),
            _ => Ok(0.0),
        };
    }
    Ok(args
        .explore_budget
        .unwrap_or(experiment::kitchen::DEFAULT_EXPLORE_BUDGET))
}

/// How many walks a grip from a forbidden place is worth: ours by default,
/// none for the paper's robot and over ROS (ROSPlan's dispatcher sends the
/// plan as it is).
fn reapproaches(args: &ExperimentArgs) -> Result<usize, CliError> {
    if args.ros {
        return match args.reapproach {
            Some(count) if count > 0 => Err(CliError::usage(
                "--reapproach with --ros: ROSPlan's dispatcher does not check the robot's readings before a step; re-approach in process, or pass --reapproach 0",
            )),
            _ => Ok(0),
        };
    }
    Ok(args.reapproach.unwrap_or(match args.learner {
        LearnerArg::Paper => 0,
        _ => experiment::kitchen::DEFAULT_REAPPROACHES,
    }))
}

pub fn run(args: &ExperimentArgs) -> Result<ExitCode, CliError> {
    let started = Instant::now();
    let selection = select(&args.scenario)?;
    if args.ros && !selection.benchmarks.is_empty() {
        return Err(CliError::usage(
            "--ros runs the kitchen scenarios only (the benchmarks run on the true-model backend)",
        ));
    }
    if args.fleet.is_some() && (args.ros || !selection.benchmarks.is_empty()) {
        return Err(CliError::usage(
            "--fleet runs the kitchen scenarios in process (not --ros, not the benchmarks)",
        ));
    }
    let noise_runs = if args.noise == NoiseArg::Both { 2 } else { 1 };
    if args.store.is_some() && selection.kitchen.len() * noise_runs > 1 {
        // One store per run: runs sharing one would learn from each
        // other's scenarios, and a second run would find the store used.
        return Err(CliError::usage(format!(
            "--store holds one fleet run, but {} scenario(s) x {noise_runs} noise setting(s) are selected; pass one --scenario and --noise off or nao (or leave out --store: each run gets its own fleet.db under --out)",
            selection.kitchen.len()
        )));
    }
    if args.ros && args.robot == RobotArg::Truth {
        return Err(CliError::usage(
            "--ros drives the simulated NAO of `ros nao`; --robot truth runs in process only",
        ));
    }
    let explore_budget = explore_budget(args)?;
    let reapproaches = reapproaches(args)?;
    let benchmark_dir = args
        .benchmarks
        .clone()
        .unwrap_or_else(|| PathBuf::from("../shared/benchmarks/numeric"));
    let mut benchmark_inputs = Vec::new();
    for fault in &selection.benchmarks {
        let dir = benchmark_dir.join(fault.domain);
        // A newcomer without the shared folder would otherwise see only a
        // missing domain.pddl, with no hint of the flag that names it.
        if !dir.is_dir() {
            return Err(CliError::Message {
                message: format!(
                    "benchmark folder {} not found (benchmark:{} reads its domain.pddl and p*.pddl); pass --benchmarks DIR, the folder holding {}/",
                    dir.display(),
                    fault.domain,
                    fault.domain
                ),
                code: crate::cmd::exit::INPUT,
            });
        }
        let n_problems = args.episodes.min(benchmark::MAX_PROBLEMS);
        refuse_out_holding(&args.out, &dir)?;
        benchmark_inputs.push((*fault, read_benchmark(&dir, n_problems)?));
    }
    let noise_settings: &[bool] = match args.noise {
        NoiseArg::Off => &[false],
        NoiseArg::Nao => &[true],
        NoiseArg::Both => &[false, true],
    };
    let n_kitchen_runs = selection.kitchen.len() * noise_settings.len();
    // A fleet runs each kitchen scenario twice more: the fleet, and its
    // robots alone.
    let kitchen_runs_each = if args.fleet.is_some() { 3 } else { 1 };
    let total_episodes = 3
        * (n_kitchen_runs * kitchen_runs_each * args.episodes
            + benchmark_inputs
                .iter()
                .map(|(_, input)| input.problem_texts.len())
                .sum::<usize>());
    let progress = progress_bar(total_episodes as u64);

    std::fs::create_dir_all(&args.out).map_err(|err| CliError::io(&args.out, err))?;
    let adkra_config = adkra::Config {
        detector: match args.detector {
            DetectorArg::Paper => adkra::DetectorKind::Paper,
            DetectorArg::Density => adkra::DetectorKind::Density,
            DetectorArg::Collective => adkra::DetectorKind::Collective,
        },
        learner: match args.learner {
            LearnerArg::Paper => adkra::LearnerKind::Paper,
            LearnerArg::Safe => adkra::LearnerKind::Safe,
            LearnerArg::VersionSpace => adkra::LearnerKind::VersionSpace,
            LearnerArg::Estimate => adkra::LearnerKind::Estimate,
        },
        ..adkra::Config::default()
    };
    let planner_config = planner::Config {
        timeout: Some(Duration::from_secs(2)),
        ..planner::Config::default()
    };

    let mut driver = if args.ros {
        let config = ros::experiment::DriverConfig {
            master_uri: crate::cmd::ros::master_uri(args.master.as_ref()),
            nao_node: args.nao_node.clone(),
            adkra_node: args.adkra_node.clone(),
        };
        Some(
            ros::experiment::Driver::connect(&config).map_err(|message| CliError::Message {
                message,
                code: crate::cmd::exit::INPUT,
            })?,
        )
    } else {
        None
    };
    let mut by_noise: Vec<(bool, Vec<ScenarioResult>)> = Vec::new();
    let mut fleets: Vec<(bool, Vec<FleetComparison>)> = Vec::new();
    for &noise in noise_settings {
        let label = if noise { "noise-nao" } else { "noise-off" };
        let mut results = Vec::new();
        let mut comparisons = Vec::new();
        for &scenario in &selection.kitchen {
            progress.set_message(format!("{} ({label})", scenario.name()));
            let dir = args.out.join(label).join(scenario.name());
            let config = KitchenConfig {
                episodes: args.episodes,
                seed: args.seed,
                noise,
                robot: match args.robot {
                    RobotArg::Sim => KitchenRobot::Sim,
                    RobotArg::Truth => KitchenRobot::TrueModel,
                },
                planner: planner_config.clone(),
                margin_sd: args.margin_sd,
                explore_budget,
                reapproaches,
            };
            let result = match &mut driver {
                None => {
                    let (mut store, engine_store) = open_stores(&dir)?;
                    let mut engine_store = Some(engine_store);
                    let mut make_learner = learner_factory(&adkra_config, &mut engine_store);
                    run_kitchen(
                        scenario,
                        &config,
                        &mut make_learner,
                        Some(&mut store),
                        &mut |_, _| progress.inc(1),
                    )
                }
                Some(driver) => {
                    // The ADKRA node opens the store, from its own working
                    // directory.
                    let store = std::path::absolute(fresh_store(&dir)?)
                        .map_err(|err| CliError::io(&dir, err))?;
                    ros::experiment::run_kitchen(
                        driver,
                        scenario,
                        &config,
                        &adkra_config,
                        &store,
                        &mut |_, _| progress.inc(1),
                    )
                }
            }
            .map_err(experiment_error)?;
            write_scenario(&dir, &result)?;
            if let Some(robots) = args.fleet {
                let comparison = run_fleet(
                    args,
                    usize::from(robots),
                    scenario,
                    &config,
                    &adkra_config,
                    &dir,
                    result.clone(),
                    &progress,
                )?;
                write_fleet_figure(&dir, &comparison)?;
                comparisons.push(comparison);
            }
            results.push(result);
        }
        by_noise.push((noise, results));
        fleets.push((noise, comparisons));
    }

    let mut benchmark_results = Vec::new();
    for (fault, input) in &benchmark_inputs {
        progress.set_message(format!("benchmark:{}", fault.domain));
        let dir = args.out.join(format!("benchmark-{}", fault.domain));
        let (mut store, engine_store) = open_stores(&dir)?;
        let mut engine_store = Some(engine_store);
        let mut make_learner = learner_factory(&adkra_config, &mut engine_store);
        let result = benchmark::run_benchmark(
            fault,
            input,
            planner_config.clone(),
            &mut make_learner,
            Some(&mut store),
            &mut |_, _| progress.inc(1),
        )
        .map_err(experiment_error)?;
        write_scenario(&dir, &result)?;
        benchmark_results.push(result);
    }
    progress.finish_and_clear();

    let mut targets: Vec<Target> = Vec::new();
    for (noise, results) in &by_noise {
        targets.extend(report::kitchen_targets(results, *noise));
    }
    let settings = json!({
        "episodes": args.episodes,
        "seed": args.seed,
        "noise": format!("{:?}", args.noise).to_ascii_lowercase(),
        "learner": format!("{:?}", args.learner).to_ascii_lowercase(),
        "detector": format!("{:?}", args.detector).to_ascii_lowercase(),
        "robot": format!("{:?}", args.robot).to_ascii_lowercase(),
        "margin_sd": args.margin_sd,
        "explore_budget": explore_budget,
        "reapproach": reapproaches,
        "ros": args.ros,
    });
    // `scenarios` holds the first noise setting's kitchen rows and the
    // benchmarks; with `--noise both`, the noisy kitchen rows go to
    // `noisy_scenarios`.
    let mut main_rows: Vec<ScenarioResult> = by_noise
        .first()
        .map(|(_, results)| results.clone())
        .unwrap_or_default();
    main_rows.extend(benchmark_results.iter().cloned());
    let mut report_value = report::report_json(&main_rows, &targets, settings);
    if let Some((_, noisy)) = by_noise.get(1) {
        report_value["noisy_scenarios"] = noisy
            .iter()
            .map(ScenarioResult::to_json)
            .collect::<Vec<_>>()
            .into();
    }
    if args.fleet.is_some() {
        report_value["fleet"] = fleets
            .iter()
            .flat_map(|(noise, comparisons)| {
                comparisons.iter().map(move |it| {
                    let mut value = it.to_json();
                    value["noise"] = (*noise).into();
                    value
                })
            })
            .collect::<Vec<_>>()
            .into();
    }
    let report_path = args.out.join("report.json");
    let mut report_text = serde_json::to_string_pretty(&report_value).unwrap_or_default();
    report_text.push('\n');
    write_atomic(&report_path, report_text.as_bytes())
        .map_err(|err| CliError::io(&report_path, err))?;

    let mut summary = String::new();
    for (noise, results) in by_noise.iter().filter(|(_, results)| !results.is_empty()) {
        let label = if *noise {
            "kitchen, simulated NAO sensor noise"
        } else {
            "kitchen, noise-free"
        };
        summary.push_str(&format!("== {label}\n"));
        let own_targets = report::kitchen_targets(results, *noise);
        summary.push_str(&report::summary_table(results, &own_targets));
        summary.push('\n');
    }
    for (noise, comparisons) in fleets.iter().filter(|(_, it)| !it.is_empty()) {
        let label = if *noise {
            "simulated NAO sensor noise"
        } else {
            "noise-free"
        };
        summary.push_str(&format!(
            "== fleet of {} sharing one store, {label}\n",
            comparisons[0].robots
        ));
        summary.push_str(&experiment::fleet::fleet_table(comparisons));
        summary.push('\n');
    }
    if !benchmark_results.is_empty() {
        summary.push_str("== benchmarks (true-model backend, injected faults)\n");
        summary.push_str(&report::summary_table(&benchmark_results, &[]));
        for (fault, _) in &benchmark_inputs {
            summary.push_str(&format!("  {}: {}\n", fault.domain, fault.description));
        }
        summary.push('\n');
    }
    summary.push_str(&format!(
        "wrote {} in {:.1} s\n",
        args.out.display(),
        started.elapsed().as_secs_f64()
    ));
    let summary_path = args.out.join("summary.txt");
    write_atomic(&summary_path, summary.as_bytes())
        .map_err(|err| CliError::io(&summary_path, err))?;
    print_stdout(&summary)?;
    Ok(ExitCode::SUCCESS)
}

fn progress_bar(total: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total);
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} episodes  {msg}  [{elapsed}]")
    {
        bar.set_style(style);
    }
    bar
}

/// The path of one scenario's experience database, the previous run's
/// removed.
fn fresh_store(dir: &Path) -> Result<PathBuf, CliError> {
    fresh_store_named(dir, "experience.db")
}

/// The path of the store `name` under `dir` (the experiment's own output),
/// the previous run's removed.
fn fresh_store_named(dir: &Path, name: &str) -> Result<PathBuf, CliError> {
    std::fs::create_dir_all(dir).map_err(|err| CliError::io(dir, err))?;
    let path = dir.join(name);
    for suffix in ["", "-wal", "-shm"] {
        let file = PathBuf::from(format!("{}{suffix}", path.display()));
        if file.exists() {
            std::fs::remove_file(&file).map_err(|err| CliError::io(&file, err))?;
        }
    }
    Ok(path)
}

/// The experience database of one scenario, fresh: one connection for the
/// executor's executions, one for the engine's KB versions and refinements.
fn open_stores(dir: &Path) -> Result<(ExperienceStore, ExperienceStore), CliError> {
    let path = fresh_store(dir)?;
    let open = |path: &Path| {
        ExperienceStore::open(path).map_err(|err| CliError::Message {
            message: format!("{}: {err}", path.display()),
            code: crate::cmd::exit::INPUT,
        })
    };
    Ok((open(&path)?, open(&path)?))
}

/// Makes the ADKRA learner, handing it the engine's store connection once.
fn learner_factory<'a>(
    config: &'a adkra::Config,
    engine_store: &'a mut Option<ExperienceStore>,
) -> impl FnMut(&Domain, &Problem) -> Result<Box<dyn Learner>, ExperimentError> + 'a {
    move |domain: &Domain, problem: &Problem| -> Result<Box<dyn Learner>, ExperimentError> {
        let learner = AdkraLearner::new(
            domain.clone(),
            problem.clone(),
            config.clone(),
            engine_store.take(),
        )?;
        Ok(Box::new(learner))
    }
}

/// The results go under `--out`, where stores are removed and files
/// replaced: it must not hold the inputs.
fn refuse_out_holding(out: &Path, input_dir: &Path) -> Result<(), CliError> {
    let (Ok(out_resolved), Ok(input_resolved)) = (out.canonicalize(), input_dir.canonicalize())
    else {
        return Ok(());
    };
    if input_resolved.starts_with(&out_resolved) {
        return Err(CliError::usage(format!(
            "refusing to write into --out {}: it holds the input {}; write the results elsewhere",
            out.display(),
            input_dir.display()
        )));
    }
    Ok(())
}

fn read_benchmark(dir: &Path, max_problems: usize) -> Result<BenchmarkInput, CliError> {
    let domain_path = dir.join("domain.pddl");
    let domain_text = crate::load::read_text(&domain_path)?;
    let mut problem_paths: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|err| CliError::io(dir, err))?
        .filter_map(|entry| entry.ok().map(|it| it.path()))
        .filter(|path| {
            path.file_name()
                .and_then(|it| it.to_str())
                .is_some_and(|name| name.starts_with('p') && name.ends_with(".pddl"))
        })
        .collect();
    problem_paths.sort();
    problem_paths.truncate(max_problems);
    let problem_texts = problem_paths
        .iter()
        .map(|path| crate::load::read_text(path))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(BenchmarkInput {
        domain_text,
        problem_texts,
    })
}

/// The refined files and Figure 18 of one scenario.
fn write_scenario(dir: &Path, result: &ScenarioResult) -> Result<(), CliError> {
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        write_atomic(&path, bytes).map_err(|err| CliError::io(&path, err))
    };
    if let Some(domain) = &result.refined_domain {
        write(
            "refined-domain.pddl",
            pddl_parse::print_domain(domain).as_bytes(),
        )?;
    }
    if let Some(problem) = &result.refined_problem {
        write(
            "refined-problem.pddl",
            pddl_parse::print_problem(problem).as_bytes(),
        )?;
    }
    let curves = report::failure_curves(result);
    let title = format!(
        "{}: failures per {} tasks (paper Figure 18)",
        result.name,
        report::FIGURE_BLOCK
    );
    let y_label = format!("failures per {} tasks", report::FIGURE_BLOCK);
    let svg = experiment::figure::line_plot_svg(&title, "tasks", &y_label, &curves);
    write("failures.svg", svg.as_bytes())?;
    let png =
        experiment::figure::line_plot_png(&title, "tasks", &y_label, &curves).map_err(|err| {
            CliError::Message {
                message: format!("{}: {err}", dir.join("failures.png").display()),
                code: crate::cmd::exit::INPUT,
            }
        })?;
    write("failures.png", &png)?;
    // How far each bound the learner moved is from the robot's truth
    // after each learning-pass task; with noise it should fall towards
    // the readings' noise.
    let errors = result.bound_error_curves();
    if errors.is_empty() {
        return Ok(());
    }
    let title = format!(
        "{}: |learned bound - truth| over the learning pass",
        result.name
    );
    let svg = experiment::figure::line_plot_svg(&title, "tasks", "bound error", &errors);
    write("bound-error.svg", svg.as_bytes())?;
    let png = experiment::figure::line_plot_png(&title, "tasks", "bound error", &errors).map_err(
        |err| CliError::Message {
            message: format!("{}: {err}", dir.join("bound-error.png").display()),
            code: crate::cmd::exit::INPUT,
        },
    )?;
    write("bound-error.png", &png)
}

/// The fleet beside `single`: `robots` robots sharing `--store` (or a
/// fresh `fleet.db` under `dir`), then the same robots each alone.
#[allow(clippy::too_many_arguments)]
fn run_fleet(
    args: &ExperimentArgs,
    robots: usize,
    scenario: KitchenScenario,
    config: &KitchenConfig,
    adkra_config: &adkra::Config,
    dir: &Path,
    single: ScenarioResult,
    progress: &ProgressBar,
) -> Result<FleetComparison, CliError> {
    let store = match &args.store {
        Some(store) => store.clone(),
        None => fresh_store_named(dir, "fleet.db")?,
    };
    progress.set_message(format!("{} (fleet of {robots})", scenario.name()));
    let fleet = experiment::fleet::run_kitchen_fleet(
        scenario,
        config,
        robots,
        &store,
        adkra_config,
        &mut |_, _| progress.inc(1),
    )
    .map_err(experiment_error)?;
    progress.set_message(format!("{} ({robots} robots alone)", scenario.name()));
    let alone = experiment::fleet::run_kitchen_alone(
        scenario,
        config,
        robots,
        adkra_config,
        &mut |_, _| progress.inc(1),
    )
    .map_err(experiment_error)?;
    Ok(FleetComparison {
        robots,
        single,
        fleet,
        alone,
    })
}

/// The fleet's learning curve: failures per 10 learning-pass tasks, one
/// robot beside the fleet and its robots alone.
fn write_fleet_figure(dir: &Path, comparison: &FleetComparison) -> Result<(), CliError> {
    let title = format!(
        "{}: failures per {} tasks while learning, fleet of {} vs one robot",
        comparison.fleet.name,
        report::FIGURE_BLOCK,
        comparison.robots
    );
    let y_label = format!("failures per {} tasks", report::FIGURE_BLOCK);
    let curves = comparison.learning_curves();
    let svg = experiment::figure::line_plot_svg(&title, "tasks (all robots)", &y_label, &curves);
    let svg_path = dir.join("fleet-learning.svg");
    write_atomic(&svg_path, svg.as_bytes()).map_err(|err| CliError::io(&svg_path, err))?;
    let png_path = dir.join("fleet-learning.png");
    let png = experiment::figure::line_plot_png(&title, "tasks (all robots)", &y_label, &curves)
        .map_err(|err| CliError::Message {
            message: format!("{}: {err}", png_path.display()),
            code: crate::cmd::exit::INPUT,
        })?;
    write_atomic(&png_path, &png).map_err(|err| CliError::io(&png_path, err))
}

fn experiment_error(error: ExperimentError) -> CliError {
    CliError::Message {
        message: error.to_string(),
        code: crate::cmd::exit::INPUT,
    }
}
