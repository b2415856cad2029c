//! `pddl-refine revert EXP.db --to VERSION`: a new confirmed KB version equal
//! to VERSION.

use std::path::Path;
use std::process::ExitCode;

use adkra::experience::KbVersionId;

use crate::cmd::{exit, print_stdout, CliError};

pub fn run(store: &Path, to: i64) -> Result<ExitCode, CliError> {
    let mut opened = super::refine::open_existing(store)?;
    let id = opened
        .revert_to(KbVersionId(to))
        .map_err(|err| CliError::Message {
            message: err.to_string(),
            code: exit::INPUT,
        })?;
    print_stdout(&format!("KB version {id} reverts to KB version {to}\n"))?;
    Ok(ExitCode::SUCCESS)
}
