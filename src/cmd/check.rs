//! `pddl-refine check DOMAIN [PROBLEM...]`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use crate::cmd::{exit, CliError};
use crate::load::Loaded;

pub fn run(domain_path: &Path, problem_paths: &[PathBuf]) -> Result<ExitCode, CliError> {
    let mut loaded = Loaded::default();
    let (_, domain) = loaded.domain(domain_path)?;
    let mut problems = Vec::with_capacity(problem_paths.len());
    for problem_path in problem_paths {
        problems.push(loaded.problem(problem_path)?.1);
    }
    let problem_refs: Vec<_> = problems.iter().collect();
    // One pass builds the domain's name index once for all problems.
    let semantic = pddl_parse::check::check_all(&domain, &problem_refs);
    loaded.diagnostics.extend(semantic);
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
