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
