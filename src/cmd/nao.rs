//! `pddl-refine nao serve|region`: the simulated NAO on the robot protocol
//! (docs/PROTOCOL.md), and a picture of where its right hand can grip.

use std::net::TcpListener;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use clap::Subcommand;
use nao_exec::backend::{KitchenWorld, NaoBackend};
use nao_exec::remote::{serve_with, ServeOptions};
use nao_exec::sim::region::Grid;
use nao_exec::sim::NaoSim;

use crate::cmd::{exit, CliError};
use crate::fsutil::write_atomic;
use crate::load::Loaded;

/// The world `serve` uses without `--problem`: the paper's Figure 11 task.
pub(crate) const DEFAULT_PROBLEM: &str = include_str!("../../corpus/nao-kitchen/p01.pddl");

#[derive(Debug, Subcommand)]
pub enum NaoCommand {
    /// Serve the simulated NAO on the JSON-lines robot protocol over TCP.
    Serve {
        /// Port to listen on (0: any free port, printed on stderr).
        #[arg(long, default_value_t = 9559)]
        port: u16,
        /// Address to listen on.
        #[arg(long, default_value = "127.0.0.1")]
        host: String,
        /// Kitchen domain (default: the corpus's) for reading `--problem`.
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
        /// Disconnect a client that sends nothing for this many seconds (0: never), so a
        /// client that went quiet frees the robot for the next.
        #[arg(long, value_name = "SECONDS", default_value_t = 60.0)]
        idle_timeout: f64,
    },
    /// Draw the region where a grip succeeds (SVG, or PNG for a `.png` path).
    Region {
        /// Output file.
        #[arg(long, default_value = "region.svg")]
        out: PathBuf,
    },
}

pub fn run(command: &NaoCommand) -> Result<ExitCode, CliError> {
    match command {
        NaoCommand::Serve {
            port,
            host,
            domain,
            problem,
            noisy,
            seed,
            idle_timeout,
        } => {
            let idle_timeout = idle_timeout_from(*idle_timeout)?;
            run_serve(
                host,
                *port,
                domain.as_ref(),
                problem.as_ref(),
                *noisy,
                *seed,
                idle_timeout,
            )
        }
        NaoCommand::Region { out } => {
            let region = NaoSim::default().success_region(&Grid::picture());
            let is_png = out
                .extension()
                .is_some_and(|it| it.eq_ignore_ascii_case("png"));
            let bytes = if is_png {
                experiment::figure::region_png(&region).map_err(|err| CliError::Message {
                    message: format!("{}: {err}", out.display()),
                    code: exit::INPUT,
                })?
            } else {
                experiment::figure::region_svg(&region).into_bytes()
            };
            write_atomic(out, &bytes).map_err(|err| CliError::io(out, err))?;
            eprintln!("wrote {}", out.display());
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// `--idle-timeout` as a duration: 0 is none, and so is a number of
/// seconds beyond what a `Duration` holds.
fn idle_timeout_from(seconds: f64) -> Result<Option<Duration>, CliError> {
    if seconds.is_nan() || seconds < 0.0 {
        return Err(CliError::usage(format!(
            "--idle-timeout must be a number of seconds, 0 or more, found {seconds}"
        )));
    }
    Ok(if seconds == 0.0 {
        None
    } else {
        // A socket refuses a zero timeout, which a tiny number rounds to.
        Duration::try_from_secs_f64(seconds.max(0.001)).ok()
    })
}

/// The simulated kitchen a command serves: the domain and problem (the
/// corpus kitchen's without files), the world they place, and the simulator
/// on it with exact or noisy sensors.
pub(crate) struct SimulatedKitchen {
    pub domain: pddl_parse::Domain,
    pub problem: pddl_parse::Problem,
    pub world: KitchenWorld,
    pub robot: NaoBackend<NaoSim>,
}

/// Loads the files (reporting their errors: `Ok(None)`) and builds the
/// simulator, for `nao serve` and `ros nao`.
pub(crate) fn simulated_kitchen(
    domain_path: Option<&PathBuf>,
    problem_path: Option<&PathBuf>,
    noisy: bool,
    seed: u64,
) -> Result<Option<SimulatedKitchen>, CliError> {
    let model_error = |message: String| CliError::Message {
        message,
        code: exit::INPUT,
    };
    let mut loaded = Loaded::default();
    let domain = match domain_path {
        Some(path) => loaded.domain(path)?.1,
        None => experiment::kitchen::parse_domain_text(experiment::kitchen::KB_DOMAIN)
            .map_err(model_error)?,
    };
    let problem = match problem_path {
        Some(path) => loaded.problem(path)?.1,
        None => experiment::kitchen::parse_problem_text(DEFAULT_PROBLEM).map_err(model_error)?,
    };
    loaded.check(&domain, &[&problem]);
    let failed = loaded.has_errors();
    loaded.report();
    if failed {
        return Ok(None);
    }
    let world = KitchenWorld::from_problem(&domain, &problem)
        .map_err(|err| model_error(err.to_string()))?;
    let robot = experiment::simulated_nao(&domain, &problem, noisy, seed)
        .map_err(|err| model_error(err.to_string()))?;
    Ok(Some(SimulatedKitchen {
        domain,
        problem,
        world,
        robot,
    }))
}

fn run_serve(
    host: &str,
    port: u16,
    domain_path: Option<&PathBuf>,
    problem_path: Option<&PathBuf>,
    noisy: bool,
    seed: u64,
    idle_timeout: Option<Duration>,
) -> Result<ExitCode, CliError> {
    let Some(kitchen) = simulated_kitchen(domain_path, problem_path, noisy, seed)? else {
        return Ok(ExitCode::from(exit::INPUT));
    };
    let world = kitchen.world;
    let mut robot = kitchen.robot;
    let listener = TcpListener::bind((host, port)).map_err(|err| CliError::Message {
        message: format!("cannot listen on {host}:{port}: {err}"),
        code: exit::INPUT,
    })?;
    let address = listener
        .local_addr()
        .map_or_else(|_| format!("{host}:{port}"), |it| it.to_string());
    eprintln!(
        "serving the simulated NAO on {address} (protocol {})",
        nao_exec::remote::PROTOCOL
    );
    let options = ServeOptions {
        robot_name: "nao-sim".to_owned(),
        max_connections: None,
    };
    serve_with(
        &listener,
        &mut robot,
        &mut |robot| robot.reset(world.clone()),
        &options,
        idle_timeout,
    )
    .map_err(|err| CliError::Message {
        message: format!("serving on {address}: {err}"),
        code: exit::INPUT,
    })?;
    Ok(ExitCode::SUCCESS)
}
