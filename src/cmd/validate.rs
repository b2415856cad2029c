//! `pddl-refine validate DOMAIN PROBLEM PLAN [--tolerance EPS] [--epsilon S]`.
//!
//! Comparisons are exact by default (`planner::numeric::Tolerance::Exact`);
//! `--tolerance EPS` judges them with VAL's absolute slack. The verdict line
//! ends with the rule that judged it: `(exact comparisons)` or
//! `(VAL's tolerance 0.0001)`.

use std::path::Path;
use std::process::ExitCode;

use planner::numeric::Tolerance;
use planner::Plan;

use crate::cli::ValidatePlanArgs;
use crate::cmd::{exit, print_stdout, CliError};
use crate::load::Loaded;

/// The rule `--tolerance` selects: absent or 0 is exact.
fn tolerance(flag: Option<f64>) -> Tolerance {
    match flag {
        Some(epsilon) if epsilon > 0.0 => Tolerance::Val(epsilon),
        _ => Tolerance::Exact,
    }
}

/// How the verdict line names the rule that judged.
fn mode_text(tolerance: Tolerance) -> String {
    match tolerance {
        Tolerance::Exact => "exact comparisons".to_string(),
        Tolerance::Val(epsilon) => format!("VAL's tolerance {epsilon}"),
    }
}

pub fn run(
    domain_path: &Path,
    problem_path: &Path,
    plan_args: &ValidatePlanArgs,
) -> Result<ExitCode, CliError> {
    let plan_path = plan_args.plan.as_path();
    let tolerance = tolerance(plan_args.tolerance);
    let mut loaded = Loaded::default();
    let (_, domain) = loaded.domain(domain_path)?;
    let (_, problem) = loaded.problem(problem_path)?;
    let failed = loaded.has_errors();
    loaded.report();
    if failed {
        return Ok(ExitCode::from(exit::INPUT));
    }
    let plan_text = crate::load::read_text(plan_path)?;
    let plan = Plan::parse(&plan_text).map_err(|err| CliError::Message {
        message: format!("{}:{err}", plan_path.display()),
        code: exit::INPUT,
    })?;
    let report = planner::validate::World::new(&domain, &problem)
        .with_tolerance(tolerance)
        .with_epsilon(plan_args.epsilon)
        .validate(&plan);
    print_stdout(&format!("{report} ({})\n", mode_text(tolerance)))?;
    Ok(if report.is_valid() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(exit::INPUT)
    })
}
