//! Semantic checks after parsing: names, arities, types, requirements.
use crate::ast::{Domain, Problem};
use crate::diagnostic::Diagnostic;

/// Checks a domain on its own.
pub fn check_domain(domain: &Domain) -> Vec<Diagnostic> {
    let _ = domain;
    Vec::new()
}

/// Checks a problem against its domain.
pub fn check_problem(domain: &Domain, problem: &Problem) -> Vec<Diagnostic> {
    let _ = (domain, problem);
    Vec::new()
}
