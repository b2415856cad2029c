//! The canonical printer.
use crate::ast::{Domain, Problem};

/// Prints a domain in canonical layout.
pub fn print_domain(domain: &Domain) -> String {
    let _ = domain;
    String::new()
}

/// Prints a problem in canonical layout.
pub fn print_problem(problem: &Problem) -> String {
    let _ = problem;
    String::new()
}
