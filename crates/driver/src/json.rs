//! The JSON answers of `plan --format json`, `validate --format json`,
//! `refine --json` and the diagnostics of every `--format json`. The Python
//! module answers with the same objects and adds its own members beside
//! them (`python/tests/test_cli_parity.py` holds the two together).

use pddl_parse::diagnostic::Severity;
use pddl_parse::{Diagnostic, SourceMap};
use serde_json::{json, Value};

/// Diagnostics as JSON: one object each with the severity, the code, the
/// message, where the primary span starts and ends (file, 1-based line and
/// column in characters), and the label, help and notes shown in text.
pub fn diagnostics(diagnostics: &[Diagnostic], sources: &SourceMap) -> Value {
    let place = |span: pddl_parse::Span| match sources.get(span.file) {
        Some(file) => {
            let (line, column) = file.line_col(span.start);
            let (end_line, end_column) = file.line_col(span.end);
            json!({
                "file": file.name,
                "line": line,
                "column": column,
                "end_line": end_line,
                "end_column": end_column,
            })
        }
        None => Value::Null,
    };
    diagnostics
        .iter()
        .map(|it| {
            let severity = match it.severity {
                Severity::Error => "error",
                Severity::Warning => "warning",
            };
            let mut value = json!({
                "severity": severity,
                "code": it.code.as_str(),
                "message": it.message,
                "label": it.primary.text,
                "help": it.help,
                "notes": it.notes,
            });
            if let (Some(object), Value::Object(at)) =
                (value.as_object_mut(), place(it.primary.span))
            {
                object.extend(at);
            }
            value
        })
        .collect()
}

/// `{"status":"solved","cost":C,"steps":[...]}` on one line, in that order
/// (written by hand: a `Value` would sort the members): the steps as
/// [`planner::Plan::to_json`] writes them (`time` and `duration` on the
/// steps of a temporal plan).
pub fn plan_solved(plan: &planner::Plan, cost: f64) -> String {
    let steps = serde_json::from_str::<Value>(&plan.to_json())
        .ok()
        .and_then(|mut it| it.get_mut("steps").map(Value::take))
        .unwrap_or_default();
    // A whole cost as an integer (`3`, not `3.0`), as the plan formats print it.
    let cost = if cost.fract() == 0.0 && cost.abs() < 9_007_199_254_740_992.0 {
        Value::from(cost as i64)
    } else {
        Value::from(cost)
    };
    format!("{{\"status\":\"solved\",\"cost\":{cost},\"steps\":{steps}}}")
}

/// `{"status":S,"reason":R}` on one line, for every answer but a plan:
/// `unsolvable`, `timeout`, `memory-limit`, `unsupported`, `input-error`,
/// `internal-error`.
pub fn plan_not_solved(status: &str, reason: &str) -> String {
    let (status, reason) = (Value::from(status), Value::from(reason));
    format!("{{\"status\":{status},\"reason\":{reason}}}")
}

/// The rule a validation tolerance selects: absent or 0 is exact.
pub fn tolerance(given: Option<f64>) -> planner::numeric::Tolerance {
    match given {
        Some(epsilon) if epsilon > 0.0 => planner::numeric::Tolerance::Val(epsilon),
        _ => planner::numeric::Tolerance::Exact,
    }
}

/// How a verdict names the rules that judged it: `exact comparisons` or
/// `VAL's tolerance 0.0001`, with `, strict` under strict validation.
pub fn judged_by(tolerance: planner::numeric::Tolerance, strict: bool) -> String {
    let comparisons = match tolerance {
        planner::numeric::Tolerance::Exact => "exact comparisons".to_string(),
        planner::numeric::Tolerance::Val(epsilon) => format!("VAL's tolerance {epsilon}"),
    };
    if strict {
        format!("{comparisons}, strict")
    } else {
        comparisons
    }
}

/// `validate --format json` of a plan that was replayed.
pub fn validation(
    report: &planner::validate::ValidationReport,
    judged_by: &str,
    diagnostics: Value,
) -> Value {
    let lenient: Vec<String> = report
        .lenient_starts()
        .iter()
        .map(ToString::to_string)
        .collect();
    json!({
        "valid": report.is_valid(),
        "verdict": report.to_string(),
        "cost": report.cost().filter(|it| it.is_finite()),
        "judged_by": judged_by,
        "lenient_starts": lenient,
        "note": report.lenient_note(),
        "diagnostics": diagnostics,
    })
}
