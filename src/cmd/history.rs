//! `pddl-refine history EXP.db`: KB versions and refinements with statuses.

use std::fmt::Write as _;
use std::path::Path;
use std::process::ExitCode;

use crate::cmd::{exit, print_stdout, CliError};

pub fn run(store: &Path) -> Result<ExitCode, CliError> {
    let opened = super::experience::open_to_read(store)?;
    let history = opened.history().map_err(|err| CliError::Message {
        message: err.to_string(),
        code: exit::INPUT,
    })?;
    let mut res = String::new();
    for version in &history.versions {
        let parent = version
            .parent
            .map(|it| format!(" (from {it})"))
            .unwrap_or_default();
        let _ = writeln!(
            res,
            "KB version {}{parent} [{}]: {}",
            version.id, version.status, version.note
        );
        for refinement in history
            .refinements
            .iter()
            .filter(|it| it.kb_version == Some(version.id))
        {
            let _ = writeln!(res, "  {}", refinement_line(refinement));
        }
    }
    let unapplied: Vec<_> = history
        .refinements
        .iter()
        .filter(|it| it.kb_version.is_none())
        .collect();
    if !unapplied.is_empty() {
        let _ = writeln!(res, "rejected without a KB version:");
        for refinement in unapplied {
            let _ = writeln!(res, "  {}", refinement_line(refinement));
        }
    }
    let deletions = opened.deletions().map_err(|err| CliError::Message {
        message: err.to_string(),
        code: exit::INPUT,
    })?;
    for deletion in &deletions {
        let _ = writeln!(
            res,
            "execution {} deleted: {}",
            deletion.execution, deletion.record
        );
    }
    if res.is_empty() {
        res.push_str("no KB versions\n");
    }
    print_stdout(&res)?;
    Ok(ExitCode::SUCCESS)
}

fn refinement_line(refinement: &adkra::store::Refinement) -> String {
    let spec = &refinement.spec;
    let old = spec
        .old_value
        .map_or_else(|| "(new)".to_owned(), |it| it.to_string());
    let execution = spec
        .execution
        .map(|it| format!(", execution {it}"))
        .unwrap_or_default();
    // How sure a fitted value is: the boundary's interval and the noise
    // the fit found in the readings.
    let fit = spec
        .fit
        .map(|it| {
            format!(
                ", 95% interval {:.3} to {:.3}, reading noise sd {:.3}",
                it.interval.0, it.interval.1, it.noise_sd
            )
        })
        .unwrap_or_default();
    format!(
        "refinement {}: {} {} {old} -> {} [{}]{execution}{fit}",
        refinement.id, spec.action, spec.bound, spec.new_value, refinement.status
    )
}
