//! Semantic checks after parsing: names, arities, types, requirements.
//!
//! What is reported (codes in brackets):
//!
//! * errors: unknown predicate, function, type, constant or object
//!   (`unknown-predicate`, `unknown-function`, `unknown-type`,
//!   `unknown-constant`, `unknown-object`); wrong number of arguments
//!   (`wrong-arity`); an argument whose type does not fit the declared one,
//!   following `:types`, `either` and `object` as the root
//!   (`wrong-argument-type`); a `?variable` not in scope
//!   (`undeclared-parameter`); a fluent assigned by an effect but never
//!   declared (`undeclared-fluent`); duplicate constants, objects,
//!   predicates, functions, actions and action parameters (`duplicate-*`); a
//!   problem naming another domain (`domain-name-mismatch`); a cyclic
//!   `:types` hierarchy (`type-cycle`); an unknown requirement flag
//!   (`unknown-requirement`, with the closest flag suggested).
//! * warnings: a feature used without its requirement flag
//!   (`missing-requirement`, once per feature at its first use); a domain
//!   with no `:requirements` section at all (`no-requirements`, see below);
//!   `:init` assigning a function the domain never declares
//!   (`undeclared-init-function`, once per function); a problem object
//!   repeating a domain constant (`object-redeclares-constant`); a type
//!   declared twice (`duplicate-type`; with different supertypes it has
//!   all of them, see `TypeTable::build`); a predicate or function
//!   declaration naming a parameter twice (`duplicate-parameter`, an error
//!   in an action or a quantifier); a problem naming its domain with `-`
//!   for `_` (`domain-name-mismatch`,
//!   an error for any other difference).
//!
//! **Missing `:requirements`.** Several benchmark domains have the section
//! commented out. Instead of one `missing-requirement` per feature, such a
//! domain gets ONE `no-requirements` warning whose `help:` lists every flag
//! the domain needs; a plain STRIPS domain without the section gets none.
//! Problems of such a domain get no requirement warnings of their own
//! unless the problem declares `:requirements` itself.
//!
//! All names compare case-insensitively. Declarations are indexed once per
//! domain in hash maps keyed by lower-case name ([`check_all`] shares that
//! index between problems), so checking is linear in the size of the input.

mod domain;
mod effects;
mod env;
mod formula;
mod grammar;
pub(crate) mod names;
mod problem;
mod requirements;
#[cfg(test)]
mod tests;
mod types;
mod values;

use crate::ast::{Domain, Problem, SectionKind};
use crate::diagnostic::Diagnostic;
use env::DomainEnv;
use formula::Walker;
use requirements::{Declared, FeatureUse};

/// Checks a domain on its own.
pub fn check_domain(domain: &Domain) -> Vec<Diagnostic> {
    let mut res = Vec::new();
    requirements::check_flags(&domain.requirements, &mut res);
    grammar::domain_names(domain, &mut res);
    let mut features = FeatureUse::default();
    let env = DomainEnv::build(domain, &mut res, &mut features);
    {
        let mut walker = Walker::new(&env, None, &mut res, &mut features);
        domain::check_structures(domain, &mut walker);
    }
    match domain.section(SectionKind::Requirements) {
        Some(section) => {
            let declared = Declared {
                flags: domain.requirements.iter().collect(),
                section: Some(section.span),
            };
            requirements::report_missing(&features, &declared, &mut res);
        }
        None => requirements::report_absent(&features, domain.name.span, &mut res),
    }
    res
}

/// Checks a problem against its domain. Only problems of the problem are
/// reported; run [`check_domain`] for the domain's own.
pub fn check_problem(domain: &Domain, problem: &Problem) -> Vec<Diagnostic> {
    let mut res = Vec::new();
    // The domain's own diagnostics are `check_domain`'s business.
    let mut ignored = Vec::new();
    let env = DomainEnv::build(domain, &mut ignored, &mut FeatureUse::default());
    problem::check(&env, problem, &mut res);
    res
}

/// Checks a domain and each of its problems, indexing the domain once:
/// the domain's diagnostics first, then each problem's in order.
pub fn check_all(domain: &Domain, problems: &[&Problem]) -> Vec<Diagnostic> {
    let mut res = check_domain(domain);
    let mut ignored = Vec::new();
    let env = DomainEnv::build(domain, &mut ignored, &mut FeatureUse::default());
    for problem in problems {
        problem::check(&env, problem, &mut res);
    }
    res
}
