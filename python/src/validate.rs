//! `validate(...)`: the binary's `validate --format json` in process.

use planner::numeric::Tolerance;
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
    let tolerance = match options.tolerance {
        Some(epsilon) if epsilon > 0.0 => Tolerance::Val(epsilon),
        _ => Tolerance::Exact,
    };
    let mut mode = match tolerance {
        Tolerance::Exact => "exact comparisons".to_owned(),
        Tolerance::Val(epsilon) => format!("VAL's tolerance {epsilon}"),
    };
    if options.strict {
        mode.push_str(", strict");
    }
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
    let lenient: Vec<String> = report
        .lenient_starts()
        .iter()
        .map(ToString::to_string)
        .collect();
    json!({
        "valid": report.is_valid(),
        "verdict": report.to_string(),
        "cost": report.cost().filter(|it| it.is_finite()),
        "judged_by": mode,
        "lenient_starts": lenient,
        "note": report.lenient_note(),
        "diagnostics": inputs.diagnostics_json(),
    })
}
