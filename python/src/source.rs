//! PDDL handed over from Python (text or a file's bytes, with the name its
//! diagnostics carry), parsed and checked as the binary's `load.rs` does,
//! and diagnostics in the shape of `render::diagnostics_json`.

use pddl_parse::diagnostic::Severity;
use pddl_parse::{ast, Diagnostic, SourceMap, Span};
use serde_json::{json, Value};

/// Everything one call has read, with every diagnostic found so far.
#[derive(Default)]
pub struct Inputs {
    pub sources: SourceMap,
    pub diagnostics: Vec<Diagnostic>,
}

impl Inputs {
    /// Bytes that are not UTF-8 get a located `invalid-utf8` error and are
    /// parsed with the bad bytes replaced, as the binary reads files.
    fn add(&mut self, name: &str, bytes: Vec<u8>) -> pddl_parse::FileId {
        let (file, invalid) = self.sources.add_bytes(name.to_owned(), bytes);
        self.diagnostics.extend(invalid);
        file
    }

    fn text(&self, file: pddl_parse::FileId) -> &str {
        self.sources.get(file).map_or("", |it| it.text.as_str())
    }

    pub fn domain(&mut self, name: &str, bytes: Vec<u8>) -> (pddl_parse::FileId, ast::Domain) {
        let file = self.add(name, bytes);
        let parse = pddl_parse::parse_domain(self.text(file), file);
        self.diagnostics.extend(parse.diagnostics);
        (file, parse.tree)
    }

    pub fn problem(&mut self, name: &str, bytes: Vec<u8>) -> (pddl_parse::FileId, ast::Problem) {
        let file = self.add(name, bytes);
        let parse = pddl_parse::parse_problem(self.text(file), file);
        self.diagnostics.extend(parse.diagnostics);
        (file, parse.tree)
    }

    /// A file of either kind, parsed only.
    pub fn any(&mut self, name: &str, bytes: Vec<u8>) -> Option<ast::PddlFile> {
        let file = self.add(name, bytes);
        let parse = pddl_parse::parse_file(self.text(file), file);
        self.diagnostics.extend(parse.diagnostics);
        parse.tree
    }

    /// The checker's verdict on top of the parser's, as every command that
    /// reads PDDL gets it: the same errors stop the call.
    pub fn check(&mut self, domain: &ast::Domain, problems: &[&ast::Problem]) {
        self.diagnostics
            .extend(pddl_parse::check::check_all(domain, problems));
    }

    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }

    pub fn n_errors(&self) -> usize {
        self.diagnostics.iter().filter(|it| it.is_error()).count()
    }

    /// A failure of the planner's or validator's located at `span`, among
    /// the other diagnostics.
    pub fn push_error(&mut self, span: Span, message: String) {
        self.diagnostics.push(Diagnostic::error(
            pddl_parse::Code::CannotPlan,
            span,
            message,
        ));
    }

    /// The diagnostics as `check --format json` writes them.
    pub fn diagnostics_json(&self) -> Value {
        diagnostics_json(&self.diagnostics, &self.sources)
    }
}

/// One object per diagnostic: severity, code, message, label, help, notes
/// and where the primary span starts and ends (file, 1-based line and
/// column in characters). The same members as the binary's
/// `render::diagnostics_json`, which `tests/test_api.py` compares with.
pub fn diagnostics_json(diagnostics: &[Diagnostic], sources: &SourceMap) -> Value {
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
            if let (Some(object), Some(file)) =
                (value.as_object_mut(), sources.get(it.primary.span.file))
            {
                let (line, column) = file.line_col(it.primary.span.start);
                let (end_line, end_column) = file.line_col(it.primary.span.end);
                object.extend([
                    ("file".to_owned(), json!(file.name)),
                    ("line".to_owned(), json!(line)),
                    ("column".to_owned(), json!(column)),
                    ("end_line".to_owned(), json!(end_line)),
                    ("end_column".to_owned(), json!(end_column)),
                ]);
            }
            value
        })
        .collect()
}

/// `{"status":"input-error","reason":...,"diagnostics":[...]}`: what every
/// call answers when the checker stops it.
pub fn input_error(inputs: &Inputs, nothing_done: &str) -> Value {
    json!({
        "status": "input-error",
        "reason": format!(
            "the input has {} error(s); {nothing_done}",
            inputs.n_errors()
        ),
        "diagnostics": inputs.diagnostics_json(),
    })
}
