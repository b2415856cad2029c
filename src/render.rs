//! Terminal rendering: colour on a terminal, plain text when piped.

use std::io::IsTerminal;

use pddl_parse::diagnostic::{Palette, Plain, Severity};
use pddl_parse::{Diagnostic, SourceMap};

/// ANSI colours in the spirit of rustc's output.
struct Ansi;

impl Palette for Ansi {
    fn severity(&self, severity: Severity, text: &str) -> String {
        match severity {
            Severity::Error => format!("\x1b[1;31m{text}\x1b[0m"),
            Severity::Warning => format!("\x1b[1;33m{text}\x1b[0m"),
        }
    }
    fn accent(&self, text: &str) -> String {
        format!("\x1b[1;34m{text}\x1b[0m")
    }
    fn carets(&self, severity: Severity, text: &str) -> String {
        self.severity(severity, text)
    }
}

/// Whether stderr is a terminal that wants colour (`NO_COLOR` turns it off).
pub fn stderr_wants_colour() -> bool {
    std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
}

/// Renders diagnostics for stderr.
pub fn diagnostics(diagnostics: &[Diagnostic], sources: &SourceMap) -> String {
    let palette: &dyn Palette = if stderr_wants_colour() { &Ansi } else { &Plain };
    diagnostics
        .iter()
        .map(|it| pddl_parse::diagnostic::render(it, sources, palette))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The one-line `error: ...` shown for failures that are not diagnostics.
pub fn error_line(message: &str) -> String {
    if stderr_wants_colour() {
        format!("\x1b[1;31merror\x1b[0m: {message}")
    } else {
        format!("error: {message}")
    }
}

/// Diagnostics as JSON for `--format json`: one object each with the
/// severity, the code, the message, where the primary span starts and
/// ends (file, 1-based line and column in characters), and the label,
/// help and notes shown in text.
pub fn diagnostics_json(diagnostics: &[Diagnostic], sources: &SourceMap) -> serde_json::Value {
    let place = |span: pddl_parse::Span| match sources.get(span.file) {
        Some(file) => {
            let (line, column) = file.line_col(span.start);
            let (end_line, end_column) = file.line_col(span.end);
            serde_json::json!({
                "file": file.name,
                "line": line,
                "column": column,
                "end_line": end_line,
                "end_column": end_column,
            })
        }
        None => serde_json::Value::Null,
    };
    diagnostics
        .iter()
        .map(|it| {
            let severity = match it.severity {
                Severity::Error => "error",
                Severity::Warning => "warning",
            };
            let mut value = serde_json::json!({
                "severity": severity,
                "code": it.code.as_str(),
                "message": it.message,
                "label": it.primary.text,
                "help": it.help,
                "notes": it.notes,
            });
            if let (Some(object), serde_json::Value::Object(at)) =
                (value.as_object_mut(), place(it.primary.span))
            {
                object.extend(at);
            }
            value
        })
        .collect()
}
