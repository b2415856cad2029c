//! `pddl-refine validate DOMAIN PROBLEM PLAN [--tolerance EPS] [--epsilon S]
//! [--strict] [--format text|json]`.
//!
//! Comparisons are exact by default (`planner::numeric::Tolerance::Exact`);
//! `--tolerance EPS` judges them with VAL's absolute slack. The verdict line
//! ends with the rules that judged it: `(exact comparisons)` or
//! `(VAL's tolerance 0.0001)`, and `, strict` under `--strict`. A valid plan
//! that updated a fluent with no value (started from 0, as VAL reads it)
//! gets a second line saying that PDDL 2.1 and unified-planning call it
//! invalid.

use std::path::Path;
use std::process::ExitCode;

use planner::validate::ValidationReport;
use planner::Plan;

use crate::cli::{ReportFormat, ValidatePlanArgs};
use crate::cmd::{exit, print_stdout, CliError};
use crate::load::Loaded;

pub fn run(
    domain_path: &Path,
    problem_path: &Path,
    plan_args: &ValidatePlanArgs,
) -> Result<ExitCode, CliError> {
    let json = plan_args.format == ReportFormat::Json;
    let tolerance = driver::json::tolerance(plan_args.tolerance);
    let mode = driver::json::judged_by(tolerance, plan_args.strict);
    let mut loaded = Loaded {
        hold: json,
        ..Loaded::default()
    };
    let (domain, problem) = match loaded.checked_pair(domain_path, problem_path)? {
        Ok(pair) => pair,
        Err(rejected) => {
            if json {
                let verdict = rejected.into_error("the plan was not validated");
                print_json(&serde_json::json!({
                    "valid": false,
                    "verdict": verdict.to_string(),
                    "diagnostics": loaded.diagnostics_json(),
                }))?;
            }
            return Ok(ExitCode::from(exit::INPUT));
        }
    };
    let plan_path = plan_args.plan.as_path();
    let plan = crate::load::read_text(plan_path).and_then(|text| {
        Plan::parse(&text).map_err(|err| CliError::Message {
            message: format!("{}:{err}", plan_path.display()),
            code: exit::INPUT,
        })
    });
    let plan = match plan {
        Ok(plan) => plan,
        Err(error) if json => {
            print_json(&serde_json::json!({
                "valid": false,
                "verdict": error.to_string(),
                "diagnostics": loaded.diagnostics_json(),
            }))?;
            return Ok(ExitCode::from(error.exit_code()));
        }
        Err(error) => return Err(error),
    };
    let report = planner::validate::World::new(&domain, &problem)
        .with_tolerance(tolerance)
        .with_epsilon(plan_args.epsilon)
        .with_strict(plan_args.strict)
        .validate(&plan);
    if json {
        print_json(&report_json(&report, &mode, &loaded))?;
    } else {
        let mut text = format!("{report} ({mode})\n");
        if let Some(note) = report.lenient_note() {
            text.push_str(&format!("note: {note}\n"));
        }
        print_stdout(&text)?;
    }
    Ok(if report.is_valid() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(exit::INPUT)
    })
}

fn report_json(report: &ValidationReport, mode: &str, loaded: &Loaded) -> serde_json::Value {
    driver::json::validation(report, mode, loaded.diagnostics_json())
}

fn print_json(value: &serde_json::Value) -> Result<(), CliError> {
    print_stdout(&format!("{value}\n"))
}
