//! `pddl-refine experience import|export|stats|delete EXP.db ...`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use adkra::experience::{Execution, ExecutionId};
use adkra::store::ExperienceStore;

use crate::cmd::{exit, print_stdout, CliError};
use crate::load::Loaded;

/// Subcommands of `experience`.
#[derive(Debug, clap::Subcommand)]
pub enum Action {
    /// Import executions from JSON Lines (creates the store if absent), or
    /// restore a whole store written by `export --all` into an empty one.
    Import {
        /// The experience store.
        store: PathBuf,
        /// The JSON Lines file.
        file: PathBuf,
        /// Refuse executions of actions this domain lacks, or with the wrong number of arguments.
        #[arg(long, value_name = "DOMAIN")]
        domain: Option<PathBuf>,
    },
    /// Export every execution as JSON Lines (to FILE or stdout).
    Export {
        /// The experience store.
        store: PathBuf,
        /// The output file; stdout when absent.
        file: Option<PathBuf>,
        /// Every table (KB versions, refinements, relationships, deletions
        /// too), for `import` into another store, on either back end.
        #[arg(long)]
        all: bool,
    },
    /// Counts per action and outcome.
    Stats {
        /// The experience store.
        store: PathBuf,
    },
    /// Delete executions by id (kept on record: `history` lists them with their JSON line).
    Delete {
        /// The experience store.
        store: PathBuf,
        /// Ids of the executions to delete.
        #[arg(long = "id", value_name = "N", required = true, num_args = 1..)]
        ids: Vec<i64>,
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
        Action::Import {
            store,
            file,
            domain,
        } => import(store, file, domain.as_deref())?,
        Action::Export { store, file, all } => {
            if let Some(path) = file {
                crate::fsutil::check_output_not_input(path, &[store])?;
            }
            let opened = open_to_read(store)?;
            let mut out = Vec::new();
            if *all {
                opened.export_all(&mut out).map_err(store_error)?;
            } else {
                opened.export_jsonl(&mut out).map_err(store_error)?;
            }
            match file {
                Some(path) => crate::fsutil::write_atomic(path, &out)
                    .map_err(|err| CliError::io(path, err))?,
                None => print_stdout(&String::from_utf8_lossy(&out))?,
            }
        }
        Action::Stats { store } => {
            let opened = open_to_read(store)?;
            let stats = opened.stats().map_err(store_error)?;
            let rows: Vec<[String; 4]> = stats
                .per_action
                .iter()
                .map(|it| {
                    [
                        it.action.clone(),
                        it.succeeded.to_string(),
                        it.failed.to_string(),
                        it.failed_unknown.to_string(),
                    ]
                })
                .collect();
            let mut text = stats_table(&rows);
            text.push_str(&format!(
                "KB versions: {}, refinements: {}, relationships: {}\n",
                stats.n_kb_versions, stats.n_refinements, stats.n_relationships
            ));
            print_stdout(&text)?;
        }
        Action::Delete { store, ids } => {
            let mut opened = super::refine::open_existing(store)?;
            let ids: Vec<ExecutionId> = ids.iter().copied().map(ExecutionId).collect();
            let deleted = opened.delete_executions(&ids).map_err(store_error)?;
            let mut text = String::new();
            for deletion in &deleted {
                text.push_str(&format!("deleted execution {}\n", deletion.execution));
            }
            print_stdout(&text)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The per-action counts as columns: names left-aligned, counts
/// right-aligned under their headers, two spaces between columns.
fn stats_table(rows: &[[String; 4]]) -> String {
    let header = ["action", "succeeded", "failed", "failed-unknown"].map(str::to_owned);
    let mut widths = [0; 4];
    for row in std::iter::once(&header).chain(rows) {
        for (width, cell) in widths.iter_mut().zip(row) {
            *width = (*width).max(cell.chars().count());
        }
    }
    let mut text = String::new();
    for row in std::iter::once(&header).chain(rows) {
        let [name, cells @ ..] = row;
        let mut line = format!("{name:<width$}", width = widths[0]);
        for (cell, width) in cells.iter().zip(&widths[1..]) {
            line.push_str(&format!("  {cell:>width$}"));
        }
        text.push_str(line.trim_end());
        text.push('\n');
    }
    text
}

fn import(store: &Path, file: &Path, domain: Option<&Path>) -> Result<(), CliError> {
    crate::fsutil::check_output_not_input(store, &[file])?;
    let domain = match domain {
        Some(path) => {
            let mut loaded = Loaded::default();
            let (_, domain) = loaded.domain(path)?;
            loaded.check(&domain, &[]);
            let rejected = loaded.rejection();
            loaded.report();
            if let Some(rejected) = rejected {
                return Err(rejected.into_error("nothing imported"));
            }
            Some((path, domain))
        }
        None => None,
    };
    let reader = std::fs::File::open(file).map_err(|err| CliError::io(file, err))?;
    let mut reader = std::io::BufReader::new(reader);
    // The header is the first line and short: the first chunk holds it.
    let is_dump = std::io::BufRead::fill_buf(&mut reader).is_ok_and(|chunk| {
        String::from_utf8_lossy(chunk)
            .lines()
            .find(|it| !it.trim().is_empty())
            .is_some_and(adkra::store::is_dump)
    });
    if is_dump {
        if domain.is_some() {
            return Err(CliError::Message {
                message: format!(
                    "{}: a whole-store export is restored as it is; --domain checks files of executions",
                    file.display()
                ),
                code: exit::USAGE,
            });
        }
        let mut opened = ExperienceStore::open(store).map_err(store_error)?;
        let n_rows = opened.import_all(reader).map_err(|err| CliError::Message {
            message: format!("{}: {err}; nothing imported", file.display()),
            code: exit::INPUT,
        })?;
        return print_stdout(&format!(
            "restored {n_rows} rows into {}\n",
            store_name(store)
        ));
    }
    let mut opened = ExperienceStore::open(store).map_err(store_error)?;
    let check = |execution: &Execution| match &domain {
        Some((path, domain)) => match misfit(execution, domain) {
            Some(reason) => Err(format!("{reason} (in {})", path.display())),
            None => Ok(()),
        },
        None => Ok(()),
    };
    // The file's name keys its lines (see `import_jsonl_checked`), so the
    // same log is known wherever the command runs from.
    let source = std::fs::canonicalize(file).unwrap_or_else(|_| file.to_owned());
    let imported = opened
        .import_jsonl_checked(reader, &source.to_string_lossy(), check)
        .map_err(|err| CliError::Message {
            message: format!("{}: {err}; nothing imported", file.display()),
            code: exit::INPUT,
        })?;
    let mut message = format!(
        "imported {} executions into {}",
        imported.stored,
        store_name(store)
    );
    if imported.already_stored > 0 {
        message.push_str(&format!(
            "; {} were stored already by an earlier import of this file, and are not stored twice",
            imported.already_stored
        ));
    }
    print_stdout(&format!("{message}\n"))
}

pub use driver::refine::misfit;

/// How messages name a store: its path, or its URL without the password.
pub fn store_name(path: &Path) -> String {
    adkra::store::redact(&path.display().to_string())
}

/// Opens a store that must exist, for reading only (no file is created or
/// changed, so a store on a read-only disk can be read).
pub fn open_to_read(path: &Path) -> Result<ExperienceStore, CliError> {
    super::refine::require_store(path)?;
    ExperienceStore::open_read_only(path).map_err(store_error)
}
