//! `pddl-refine check DOMAIN [PROBLEM...] [--format text|json]`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::cli::ReportFormat;
use crate::cmd::{exit, print_stdout, CliError};
use crate::load::Loaded;

pub fn run(
    domain_path: &Path,
    problem_paths: &[PathBuf],
    format: ReportFormat,
) -> Result<ExitCode, CliError> {
    let mut loaded = Loaded {
        hold: format == ReportFormat::Json,
        ..Loaded::default()
    };
    let (_, domain) = loaded.domain(domain_path)?;
    let mut problems = Vec::with_capacity(problem_paths.len());
    for problem_path in problem_paths {
        problems.push(loaded.problem(problem_path)?.1);
    }
    let problem_refs: Vec<_> = problems.iter().collect();
    loaded.check(&domain, &problem_refs);
    let n_errors = loaded.diagnostics.iter().filter(|it| it.is_error()).count();
    let n_warnings = loaded.diagnostics.len() - n_errors;
    let failed = loaded.has_errors();
    let n_files = 1 + problem_paths.len();
    match format {
        ReportFormat::Json => {
            let report = serde_json::json!({
                "ok": !failed,
                "files": n_files,
                "errors": n_errors,
                "warnings": n_warnings,
                "diagnostics": loaded.diagnostics_json(),
            });
            print_stdout(&format!("{report}\n"))?;
        }
        ReportFormat::Text => {
            loaded.report();
            if failed {
                eprintln!(
                    "{n_files} file(s) checked: {n_errors} error(s), {n_warnings} warning(s)"
                );
            } else {
                eprintln!("{n_files} file(s) checked: ok, {n_warnings} warning(s)");
            }
        }
    }
    Ok(if failed {
        ExitCode::from(exit::INPUT)
    } else {
        ExitCode::SUCCESS
    })
}
