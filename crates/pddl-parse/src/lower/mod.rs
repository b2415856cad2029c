//! Lowering of the s-expression tree to the typed AST, with diagnostics.
use crate::ast::{Domain, PddlFile, Problem};
use crate::diagnostic::Parse;
use crate::span::FileId;

/// Parses a domain file.
pub fn parse_domain(text: &str, file: FileId) -> Parse<Domain> {
    let _ = (text, file);
    unimplemented!()
}

/// Parses a problem file.
pub fn parse_problem(text: &str, file: FileId) -> Parse<Problem> {
    let _ = (text, file);
    unimplemented!()
}

/// Parses a file that may be either; `None` when it is neither.
pub fn parse_file(text: &str, file: FileId) -> Parse<Option<PddlFile>> {
    let _ = (text, file);
    unimplemented!()
}
