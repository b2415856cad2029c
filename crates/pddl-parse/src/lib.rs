//! `pddl-parse`: PDDL domains and problems as an owned, editable syntax tree.
//!
//! Parsing never fails: [`parse_domain`] and [`parse_problem`] return a
//! [`Parse`] holding the tree and every [`Diagnostic`] found, so a single run
//! reports all mistakes. [`check_domain`] and [`check_problem`] then look for
//! semantic mistakes (unknown names, wrong arity, wrong types). The
//! canonical printer ([`print_domain`], [`print_problem`]) is idempotent and
//! round-trips; the [`edit`] module changes a tree and writes it back either
//! canonically or with every byte outside the edited nodes kept.
//!
//! ```
//! use pddl_parse::{parse_domain, print_domain, FileId};
//!
//! let text = "(define (domain d) (:predicates (p)) (:action a :parameters () :effect (p)))";
//! let parse = parse_domain(text, FileId(0));
//! assert!(parse.diagnostics.is_empty());
//! assert_eq!(parse.tree.name.text, "d");
//! let printed = print_domain(&parse.tree);
//! assert_eq!(print_domain(&parse_domain(&printed, FileId(0)).tree), printed);
//! ```
//!
//! # Limitations
//!
//! See `README.md` of this crate for what the printer and the span-preserving
//! writer do not preserve.
#![warn(missing_docs)]

pub mod ast;
pub mod check;
mod code;
pub mod diagnostic;
pub mod edit;
mod lower;
pub mod model;
pub mod print;
pub mod sexpr;
mod span;
pub mod visit;

pub use ast::{Domain, PddlFile, Problem};
pub use check::{check_domain, check_problem};
pub use code::Code;
pub use diagnostic::{Diagnostic, Parse, Severity, SourceFile, SourceMap};
pub use lower::{parse_domain, parse_file, parse_problem};
pub use print::{print_domain, print_problem};
pub use span::{FileId, Span};

/// How deep lists may nest before the parser reports `nesting-too-deep`
/// instead of recursing further (protects the stack against hostile input).
pub const MAX_NESTING_DEPTH: usize = 256;
