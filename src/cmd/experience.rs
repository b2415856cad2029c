//! `pddl-refine experience import|export|stats EXP.db [FILE]`.

use std::path::PathBuf;
use std::process::ExitCode;

use adkra::store::ExperienceStore;

use crate::cmd::{exit, print_stdout, CliError};

/// Subcommands of `experience`.
#[derive(Debug, clap::Subcommand)]
pub enum Action {
    /// Import executions from JSON Lines (creates the store if absent).
    Import {
        /// The experience store.
        store: PathBuf,
        /// The JSON Lines file.
        file: PathBuf,
    },
    /// Export every execution as JSON Lines (to FILE or stdout).
    Export {
        /// The experience store.
        store: PathBuf,
        /// The output file; stdout when absent.
        file: Option<PathBuf>,
    },
    /// Counts per action and outcome.
    Stats {
        /// The experience store.
        store: PathBuf,
    },
}

fn store_error(err: adkra::store::StoreError) -> CliError {
    CliError::Message {
        message: err.to_string(),
        code: exit::INPUT,
    }
}

pub fn run(action: &Action) -> Result<ExitCode, CliError> {
    match action {
        Action::Import { store, file } => {
            let reader = std::fs::File::open(file).map_err(|err| CliError::io(file, err))?;
            let mut opened = ExperienceStore::open(store).map_err(store_error)?;
            let n_imported = opened
                .import_jsonl(std::io::BufReader::new(reader))
                .map_err(|err| CliError::Message {
                    message: format!("{}: {err}", file.display()),
                    code: exit::INPUT,
                })?;
            print_stdout(&format!(
                "imported {n_imported} executions into {}\n",
                store.display()
            ))?;
        }
        Action::Export { store, file } => {
            let opened = super::refine::open_existing(store)?;
            let mut out = Vec::new();
            opened.export_jsonl(&mut out).map_err(store_error)?;
            match file {
                Some(path) => crate::fsutil::write_atomic(path, &out)
                    .map_err(|err| CliError::io(path, err))?,
                None => print_stdout(&String::from_utf8_lossy(&out))?,
            }
        }
        Action::Stats { store } => {
            let opened = super::refine::open_existing(store)?;
            let stats = opened.stats().map_err(store_error)?;
            let mut text = String::from("action  succeeded  failed  failed-unknown\n");
            for action in &stats.per_action {
                text.push_str(&format!(
                    "{}  {}  {}  {}\n",
                    action.action, action.succeeded, action.failed, action.failed_unknown
                ));
            }
            text.push_str(&format!(
                "KB versions: {}, refinements: {}, relationships: {}\n",
                stats.n_kb_versions, stats.n_refinements, stats.n_relationships
            ));
            print_stdout(&text)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
