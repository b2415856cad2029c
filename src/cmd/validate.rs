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

use planner::numeric::Tolerance;
use planner::validate::ValidationReport;
use planner::Plan;

use crate::cli::{ReportFormat, ValidatePlanArgs};
use crate::cmd::{exit, print_stdout, CliError};
use crate::load::Loaded;

/// The rule `--tolerance` selects: absent or 0 is exact.
fn tolerance(flag: Option<f64>) -> Tolerance {
    match flag {
        Some(epsilon) if epsilon > 0.0 => Tolerance::Val(epsilon),
        _ => Tolerance::Exact,
    }
}

/// How the verdict line names the rules that judged.
fn mode_text(tolerance: Tolerance, strict: bool) -> String {
    let comparisons = match tolerance {
        Tolerance::Exact => "exact comparisons".to_string(),
        Tolerance::Val(epsilon) => format!("VAL's tolerance {epsilon}"),
    };
    if strict {
        format!("{comparisons}, strict")
    } else {
        comparisons
    }
}

pub fn run(
    domain_path: &Path,
    problem_path: &Path,
    plan_args: &ValidatePlanArgs,
) -> Result<ExitCode, CliError> {
    let json = plan_args.format == ReportFormat::Json;
    let tolerance = tolerance(plan_args.tolerance);
    let mode = mode_text(tolerance, plan_args.strict);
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
    let lenient: Vec<String> = report
        .lenient_starts()
        .iter()
        .map(ToString::to_string)
        .collect();
    serde_json::json!({
        "valid": report.is_valid(),
        "verdict": report.to_string(),
        "cost": report.cost().filter(|it| it.is_finite()),
        "judged_by": mode,
        "lenient_starts": lenient,
        "note": report.lenient_note(),
        "diagnostics": loaded.diagnostics_json(),
    })
}

fn print_json(value: &serde_json::Value) -> Result<(), CliError> {
    print_stdout(&format!("{value}\n"))
}
