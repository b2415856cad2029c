//! Diagnostic data and a plain-text renderer.
//!
//! Diagnostics are structured (severity, code, message, labelled spans,
//! help, notes) and rendered late, against a [`SourceMap`]. Colour is not
//! this crate's business: [`render`] takes a [`Palette`] and the binary
//! passes one that emits ANSI escapes on a terminal.

pub use crate::code::Code;
use crate::span::{FileId, Span};

/// How bad it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Severity {
    /// Worth knowing; does not change the exit code.
    Warning,
    /// The input is wrong; `check` exits 1.
    Error,
}

/// A labelled source range.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    /// The range.
    pub span: Span,
    /// Short text shown under the carets (may be empty).
    pub text: String,
}

/// One problem found in the input.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// What kind of problem it is, e.g. [`Code::UnknownPredicate`],
    /// rendered as its stable kebab-case text (`unknown-predicate`).
    pub code: Code,
    /// One line, lower case, no trailing period, in PDDL terms: what is
    /// wrong, then what was expected.
    pub message: String,
    /// Where it is.
    pub primary: Label,
    /// Related places (the earlier definition of a duplicate, ...).
    pub secondary: Vec<Label>,
    /// The expected syntax, shown as `help:`.
    pub help: Option<String>,
    /// Free-form notes, shown as `note:`.
    pub notes: Vec<String>,
}

impl Diagnostic {
    /// An error at `span`.
    pub fn error(code: Code, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Error,
            code,
            message: message.into(),
            primary: Label {
                span,
                text: String::new(),
            },
            secondary: Vec::new(),
            help: None,
            notes: Vec::new(),
        }
    }

    /// A warning at `span`.
    pub fn warning(code: Code, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(code, span, message)
        }
    }

    /// Sets the text under the primary carets.
    pub(crate) fn with_label(mut self, text: impl Into<String>) -> Diagnostic {
        self.primary.text = text.into();
        self
    }

    /// Adds a related place.
    pub(crate) fn with_secondary(mut self, span: Span, text: impl Into<String>) -> Diagnostic {
        self.secondary.push(Label {
            span,
            text: text.into(),
        });
        self
    }

    /// Sets the `help:` line.
    pub(crate) fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// Adds a `note:` line.
    pub(crate) fn with_note(mut self, note: impl Into<String>) -> Diagnostic {
        self.notes.push(note.into());
        self
    }

    /// Whether this is an error.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// The result of parsing: always a tree, plus everything that was wrong.
#[derive(Clone, Debug)]
pub struct Parse<T> {
    /// The tree, with error nodes skipped.
    pub tree: T,
    /// All diagnostics, in source order.
    pub diagnostics: Vec<Diagnostic>,
}

impl<T> Parse<T> {
    /// Whether any diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

/// One source file.
#[derive(Clone, Debug)]
pub struct SourceFile {
    /// The path or name shown in diagnostics.
    pub name: String,
    /// The full text.
    pub text: String,
    line_starts: Vec<u32>,
}

impl SourceFile {
    /// Indexes `text` for line/column lookup.
    pub fn new(name: impl Into<String>, text: impl Into<String>) -> SourceFile {
        let text = text.into();
        let line_starts = std::iter::once(0)
            .chain(
                text.bytes()
                    .enumerate()
                    .filter(|(_, byte)| *byte == b'\n')
                    .map(|(idx, _)| idx as u32 + 1),
            )
            .collect();
        SourceFile {
            name: name.into(),
            text,
            line_starts,
        }
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn line_col(&self, offset: u32) -> (usize, usize) {
        let offset = offset.min(self.text.len() as u32);
        let line_idx = self.line_starts.partition_point(|start| *start <= offset) - 1;
        let line_start = self.line_starts[line_idx] as usize;
        let before = &self.text[line_start..offset as usize];
        // Editors do not count a byte-order mark as a column.
        let before = before.strip_prefix('\u{feff}').unwrap_or(before);
        (line_idx + 1, before.chars().count() + 1)
    }

    /// The text of a 1-based line, without its line break.
    pub(crate) fn line_text(&self, line: usize) -> &str {
        let start = self.line_starts[line - 1] as usize;
        let end = self
            .line_starts
            .get(line)
            .map_or(self.text.len(), |next| *next as usize);
        let text = self.text[start..end].trim_end_matches(['\n', '\r']);
        text.strip_prefix('\u{feff}').unwrap_or(text)
    }
}

/// All files a session has loaded, indexed by [`FileId`].
#[derive(Clone, Debug, Default)]
pub struct SourceMap {
    files: Vec<SourceFile>,
}

impl SourceMap {
    /// Adds a file and returns its id.
    pub fn add(&mut self, name: impl Into<String>, text: impl Into<String>) -> FileId {
        self.files.push(SourceFile::new(name, text));
        FileId(self.files.len() as u32 - 1)
    }

    /// Adds a file as read from disk. PDDL files are UTF-8; when these
    /// bytes are not, the file is added with each bad sequence replaced by
    /// U+FFFD (so it still parses and renders) and the first one is
    /// returned as an `invalid-utf8` error. Its span starts at the byte
    /// offset of the first bad byte, which is the same in both texts
    /// because everything before it is valid.
    pub fn add_bytes(
        &mut self,
        name: impl Into<String>,
        bytes: Vec<u8>,
    ) -> (FileId, Option<Diagnostic>) {
        match String::from_utf8(bytes) {
            Ok(text) => (self.add(name, text), None),
            Err(err) => {
                let bad_at = err.utf8_error().valid_up_to();
                let bytes = err.into_bytes();
                let text = String::from_utf8_lossy(&bytes).into_owned();
                let file = self.add(name, text);
                (file, Some(invalid_utf8(file, bad_at, bytes[bad_at])))
            }
        }
    }

    /// The file with this id.
    pub fn get(&self, file: FileId) -> Option<&SourceFile> {
        self.files.get(file.0 as usize)
    }
}

fn invalid_utf8(file: FileId, offset: usize, byte: u8) -> Diagnostic {
    let replacement_len = '\u{fffd}'.len_utf8();
    Diagnostic::error(
        Code::InvalidUtf8,
        Span::new(file, offset, offset + replacement_len),
        format!("byte 0x{byte:02X} at offset {offset} is not UTF-8, expected a UTF-8 text file"),
    )
    .with_label("first byte that is not UTF-8")
    .with_help("save the file as UTF-8, e.g. `iconv -f latin1 -t utf-8 FILE`")
}

/// How rendered text is decorated. The default adds nothing.
pub trait Palette {
    /// Decorates the severity word (`error`, `warning`).
    fn severity(&self, severity: Severity, text: &str) -> String {
        let _ = severity;
        text.to_owned()
    }
    /// Decorates the gutter, arrows and `help:`/`note:` words.
    fn accent(&self, text: &str) -> String {
        text.to_owned()
    }
    /// Decorates the carets under the primary span.
    fn carets(&self, severity: Severity, text: &str) -> String {
        let _ = severity;
        text.to_owned()
    }
}

/// A palette with no decoration, for pipes and snapshots.
pub struct Plain;

impl Palette for Plain {}

/// The most characters of a source line a snippet shows: a minified file
/// or a 400-digit literal would otherwise fill the terminal.
const SNIPPET_WIDTH: usize = 160;

/// Which characters of a long line a snippet shows: `first..last` (0-based
/// characters), with `…` standing for what is cut on either side.
struct SnippetWindow {
    first: usize,
    last: usize,
    cut_before: bool,
    cut_after: bool,
}

impl SnippetWindow {
    /// The window over a line of `line_chars` characters that starts a
    /// little before the 1-based `column`.
    fn around(line_chars: usize, column: usize) -> SnippetWindow {
        if line_chars <= SNIPPET_WIDTH {
            return SnippetWindow {
                first: 0,
                last: line_chars,
                cut_before: false,
                cut_after: false,
            };
        }
        let first = column
            .saturating_sub(1)
            .saturating_sub(SNIPPET_WIDTH / 5)
            .min(line_chars - SNIPPET_WIDTH);
        let last = first + SNIPPET_WIDTH;
        SnippetWindow {
            first,
            last,
            cut_before: first > 0,
            cut_after: last < line_chars,
        }
    }

    fn text(&self, line_text: &str) -> String {
        let mut res = String::new();
        if self.cut_before {
            res.push('…');
        }
        res.extend(
            line_text
                .chars()
                .skip(self.first)
                .take(self.last - self.first),
        );
        if self.cut_after {
            res.push('…');
        }
        res
    }

    /// The 1-based column and the width of the carets under
    /// `column..end_column` within the window (at least one caret).
    fn span(&self, column: usize, end_column: usize) -> (usize, usize) {
        let shift = usize::from(self.cut_before);
        let start = (column - 1).clamp(self.first, self.last) - self.first + shift;
        let end = (end_column - 1).clamp(self.first, self.last) - self.first + shift;
        (start + 1, end.saturating_sub(start).max(1))
    }
}

/// Renders one diagnostic:
///
/// ```text
/// error[unknown-predicate]: unknown predicate `atrobot`, expected one declared in `:predicates`
///   --> corpus/x.pddl:12:20
///    |
/// 12 |  :precondition (atrobot ?r ?from)
///    |                 ^^^^^^^ not declared
///    = help: declare it: (:predicates (atrobot ?r - robot ?x - waypoint) ...)
/// ```
pub fn render(diagnostic: &Diagnostic, sources: &SourceMap, palette: &dyn Palette) -> String {
    use std::fmt::Write;
    let severity_word = match diagnostic.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    };
    let mut res = String::new();
    let _ = writeln!(
        res,
        "{}: {}",
        palette.severity(
            diagnostic.severity,
            &format!("{severity_word}[{}]", diagnostic.code)
        ),
        diagnostic.message
    );
    let primary = &diagnostic.primary;
    let snippet = |res: &mut String, label: &Label, caret: char, is_primary: bool| {
        let Some(file) = sources.get(label.span.file) else {
            return;
        };
        if label.span.is_synthetic() {
            return;
        }
        let (line, column) = file.line_col(label.span.start);
        let line_text = file.line_text(line);
        let gutter_width = line.to_string().len();
        let pad = " ".repeat(gutter_width);
        let arrow = if is_primary { "-->" } else { ":::" };
        let _ = writeln!(
            res,
            "{pad}{} {}:{line}:{column}",
            palette.accent(arrow),
            file.name
        );
        let _ = writeln!(res, "{pad} {}", palette.accent("|"));
        let line_chars = line_text.chars().count();
        let (end_line, end_column) = file.line_col(label.span.end);
        let end_column = if end_line == line {
            end_column
        } else {
            line_chars + 1
        };
        let window = SnippetWindow::around(line_chars, column);
        let _ = writeln!(
            res,
            "{} {} {}",
            palette.accent(&line.to_string()),
            palette.accent("|"),
            window.text(line_text).replace('\t', " ")
        );
        let (caret_column, width) = window.span(column, end_column);
        let carets: String = std::iter::repeat_n(caret, width).collect();
        let mut under = format!("{}{}", " ".repeat(caret_column - 1), carets);
        if !label.text.is_empty() {
            under.push(' ');
            under.push_str(&label.text);
        }
        let _ = writeln!(
            res,
            "{pad} {} {}",
            palette.accent("|"),
            palette.carets(diagnostic.severity, &under)
        );
    };
    snippet(&mut res, primary, '^', true);
    for label in &diagnostic.secondary {
        snippet(&mut res, label, '-', false);
    }
    if let Some(help) = &diagnostic.help {
        let _ = writeln!(res, "   {} {help}", palette.accent("= help:"));
    }
    for note in &diagnostic.notes {
        let _ = writeln!(res, "   {} {note}", palette.accent("= note:"));
    }
    res
}
