//! `pddl-refine check DOMAIN [PROBLEM...]`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::cmd::{exit, CliError};
use crate::load::Loaded;

pub fn run(domain_path: &Path, problem_paths: &[PathBuf]) -> Result<ExitCode, CliError> {
    let mut loaded = Loaded::default();
    let (_, domain) = loaded.domain(domain_path)?;
    let domain_diagnostics = pddl_parse::check_domain(&domain);
    loaded.diagnostics.extend(domain_diagnostics);
    for problem_path in problem_paths {
        let (_, problem) = loaded.problem(problem_path)?;
        let problem_diagnostics = pddl_parse::check_problem(&domain, &problem);
        loaded.diagnostics.extend(problem_diagnostics);
    }
    let n_errors = loaded.diagnostics.iter().filter(|it| it.is_error()).count();
    let n_warnings = loaded.diagnostics.len() - n_errors;
    let failed = loaded.has_errors();
    loaded.report();
    let n_files = 1 + problem_paths.len();
    if failed {
        eprintln!("{n_files} file(s) checked: {n_errors} error(s), {n_warnings} warning(s)");
        Ok(ExitCode::from(exit::INPUT))
    } else {
        eprintln!("{n_files} file(s) checked: ok, {n_warnings} warning(s)");
        Ok(ExitCode::SUCCESS)
    }
}
