//! `validate(...)`: the binary's `validate --format json` in process.

use planner::Plan;
use serde_json::{json, Value};

use crate::source::{input_error, Inputs};

pub struct Options {
    pub tolerance: Option<f64>,
    pub epsilon: f64,
    pub strict: bool,
}

pub fn run(
    domain: (&str, Vec<u8>),
    problem: (&str, Vec<u8>),
    plan: (&str, &str),
    options: &Options,
) -> Value {
    let tolerance = driver::json::tolerance(options.tolerance);
    let mode = driver::json::judged_by(tolerance, options.strict);
    let mut inputs = Inputs::default();
    let (_, domain) = inputs.domain(domain.0, domain.1);
    let (_, problem) = inputs.problem(problem.0, problem.1);
    inputs.check(&domain, &[&problem]);
    if inputs.has_errors() {
        return input_error(&inputs, "the plan was not validated");
    }
    let (plan_name, plan_text) = plan;
    let plan = match Plan::parse(plan_text) {
        Ok(plan) => plan,
        Err(error) => {
            // Located like a diagnostic, so Python raises it as one.
            let mut answer = input_error(&inputs, "the plan was not validated");
            answer["reason"] = json!(format!("{plan_name}:{error}"));
            if let Some(list) = answer["diagnostics"].as_array_mut() {
                list.push(json!({
                    "severity": "error",
                    "code": "plan-syntax",
                    "message": error.message,
                    "label": "",
                    "help": null,
                    "notes": [],
                    "file": plan_name,
                    "line": error.line,
                    "column": error.column,
                    "end_line": error.line,
                    "end_column": error.column,
                }));
            }
            return answer;
        }
    };
    let report = planner::validate::World::new(&domain, &problem)
        .with_tolerance(tolerance)
        .with_epsilon(options.epsilon)
        .with_strict(options.strict)
        .validate(&plan);
    let mut res = driver::json::validation(&report, &mode, inputs.diagnostics_json());
    // Beside the binary's members: whether the validator judged the plan at
    // all, so a plan it cannot evaluate is no "invalid" to UP.
    use planner::validate::{Outcome, StepFailure};
    let judged = !matches!(
        report.outcome(),
        Outcome::BadTask(_)
            | Outcome::StepFailed {
                failure: StepFailure::Unsupported { .. },
                ..
            }
    );
    res["judged"] = json!(judged);
    res
}
