//! `pddl-refine validate DOMAIN PROBLEM PLAN`.

use std::path::Path;
use std::process::ExitCode;

use planner::Plan;

use crate::cmd::{exit, print_stdout, CliError};
use crate::load::Loaded;

pub fn run(
    domain_path: &Path,
    problem_path: &Path,
    plan_path: &Path,
) -> Result<ExitCode, CliError> {
    let mut loaded = Loaded::default();
    let (_, domain) = loaded.domain(domain_path)?;
    let (_, problem) = loaded.problem(problem_path)?;
    let failed = loaded.has_errors();
    loaded.report();
    if failed {
        return Ok(ExitCode::from(exit::INPUT));
    }
    let plan_text =
        std::fs::read_to_string(plan_path).map_err(|err| CliError::io(plan_path, err))?;
    let plan = Plan::parse(&plan_text).map_err(|err| CliError::Message {
        message: format!("{}:{err}", plan_path.display()),
        code: exit::INPUT,
    })?;
    let report = planner::validate::validate(&domain, &problem, &plan);
    print_stdout(&format!("{report}\n"))?;
    Ok(if report.is_valid() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(exit::INPUT)
    })
}
