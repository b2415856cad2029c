//! One module per subcommand; [`run`] dispatches.

pub mod attributes;
mod check;
pub mod experience;
pub mod experiment;
mod fmt;
mod history;
pub mod nao;
mod plan;
pub mod refine;
mod revert;
pub mod ros;
mod validate;

use std::path::Path;
use std::process::ExitCode;

use crate::cli::{Cli, Command};

/// Exit codes, documented in README.md.
pub mod exit {
    /// The input is wrong: diagnostics with errors, an invalid plan, files
    /// that `fmt --check` would change, unreadable files.
    pub const INPUT: u8 = 1;
    /// Usage error (clap uses the same code for bad flags).
    pub const USAGE: u8 = 2;
    /// `plan`: the search space was exhausted, no plan exists.
    pub const UNSOLVABLE: u8 = 3;
    /// `plan`: the time limit was reached (or the run was cancelled).
    pub const TIMEOUT: u8 = 4;
    /// `plan`: the memory limit was reached.
    pub const MEMORY: u8 = 5;
    /// `plan`: the task uses a construct the planner cannot plan with.
    pub const UNSUPPORTED: u8 = 6;
    /// `plan`: the plan found failed the validator's check, a bug in the
    /// planner; no plan is printed.
    pub const INTERNAL: u8 = 7;
}

/// A failure that is not a diagnostic.
#[derive(Debug)]
pub enum CliError {
    Io {
        path: String,
        source: std::io::Error,
    },
    Message {
        message: String,
        code: u8,
    },
}

impl CliError {
    pub fn io(path: &Path, source: std::io::Error) -> CliError {
        CliError::Io {
            path: path.display().to_string(),
            source,
        }
    }

    pub fn usage(message: impl Into<String>) -> CliError {
        CliError::Message {
            message: message.into(),
            code: exit::USAGE,
        }
    }

    pub fn is_broken_pipe(&self) -> bool {
        matches!(self, CliError::Io { source, .. } if source.kind() == std::io::ErrorKind::BrokenPipe)
    }

    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Io { .. } => exit::INPUT,
            CliError::Message { code, .. } => *code,
        }
    }
}

impl From<crate::fsutil::OutputIsInput> for CliError {
    fn from(err: crate::fsutil::OutputIsInput) -> CliError {
        CliError::usage(err.to_string())
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CliError::Io { path, source } => write!(f, "{path}: {source}"),
            CliError::Message { message, .. } => f.write_str(message),
        }
    }
}

pub fn run(cli: Cli) -> Result<ExitCode, CliError> {
    match cli.command {
        Command::Check {
            domain,
            problems,
            format,
        } => check::run(&domain, &problems, format),
        Command::Fmt {
            files,
            check,
            write,
        } => fmt::run(&files, fmt::Mode::from_flags(check, write)),
        Command::Refine(args) => refine::run(&args),
        Command::Attributes(args) => attributes::run(&args),
        Command::Experience { action } => experience::run(&action),
        Command::History { store } => history::run(&store),
        Command::Revert { store, to } => revert::run(&store, to),
        Command::Plan(args) => plan::run(&args),
        Command::Validate {
            domain,
            problem,
            plan,
        } => validate::run(&domain, &problem, &plan),
        Command::Experiment(args) => experiment::run(&args),
        Command::Nao { command } => nao::run(&command),
        Command::Ros { command } => ros::run(&command),
        Command::Completions { shell } => completions(shell),
    }
}

/// Writes the completion script for `shell` to stdout.
fn completions(shell: crate::cli::ShellArg) -> Result<ExitCode, CliError> {
    use clap::CommandFactory;
    use clap_complete::Shell;
    let shell = match shell {
        crate::cli::ShellArg::Bash => Shell::Bash,
        crate::cli::ShellArg::Zsh => Shell::Zsh,
        crate::cli::ShellArg::Fish => Shell::Fish,
    };
    let mut script = Vec::new();
    clap_complete::generate(shell, &mut Cli::command(), "pddl-refine", &mut script);
    print_stdout(&String::from_utf8_lossy(&script))?;
    Ok(ExitCode::SUCCESS)
}

/// Writes to stdout, turning a closed pipe into an error `main` ignores.
pub fn print_stdout(text: &str) -> Result<(), CliError> {
    use std::io::Write;
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
        .map_err(|source| CliError::Io {
            path: "<stdout>".to_owned(),
            source,
        })
}
