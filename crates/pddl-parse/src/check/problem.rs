//! The checks of a problem against its (already indexed) domain.

use super::env::{entities, DomainEnv};
use super::formula::Walker;
use std::collections::HashMap;

use super::names::placeholder_skeleton;
use super::requirements::{self, Declared, Feature, FeatureUse};
use crate::ast::{Domain, FluentTerm, InitElement, InitKind, Name, Problem, SectionKind, Term};
use crate::diagnostic::{Code, Diagnostic};

/// A function `:init` assigns although the domain never declares it.
struct UndeclaredInit<'p> {
    first: &'p Name,
    arity: usize,
    n_assignments: usize,
}

/// Everything `check_problem` reports, given the domain's index.
pub(super) fn check(env: &DomainEnv<'_>, problem: &Problem, out: &mut Vec<Diagnostic>) {
    let domain = env.domain;
    check_domain_name(problem, domain, out);
    super::grammar::problem_names(problem, out);
    requirements::check_flags(&problem.requirements, out);
    let mut features = FeatureUse::default();
    let objects = entities(&env.types, &problem.objects, "object", out, &mut features);
    report_redeclared_constants(env, &problem.objects, out);
    let mut undeclared: HashMap<String, UndeclaredInit<'_>> = HashMap::new();
    {
        let mut walker = Walker::new(env, Some(&objects), out, &mut features);
        walker.enter(String::new(), false);
        for element in &problem.init {
            init_element(&mut walker, element, &mut undeclared);
        }
        match &problem.goal {
            Some(goal) => {
                walker.enter("the goal".to_owned(), false);
                walker.gd(goal);
            }
            // A problem is its goal: nothing plans or validates without one.
            None if !problem.name.text.is_empty() => walker.out.push(
                Diagnostic::error(
                    Code::MissingGoal,
                    problem.name.span,
                    format!(
                        "problem `{}` has no `:goal`, expected a `(:goal ...)` section",
                        problem.name.text
                    ),
                )
                .with_label("no goal")
                .with_help("add one: (:goal (and ...))"),
            ),
            None => {}
        }
        if let Some(constraints) = &problem.constraints {
            walker.features.note(Feature::Constraints, constraints.span);
            walker.enter("the problem's `:constraints`".to_owned(), false);
            walker.gd(constraints);
        }
        if let Some(metric) = &problem.metric {
            walker.enter("the metric".to_owned(), false);
            walker.num(&metric.expr);
        }
    }
    report_undeclared_init(undeclared, out);
    super::values::definitions(domain, problem, out);
    let domain_section = domain.section(SectionKind::Requirements);
    let problem_section = problem.section(SectionKind::Requirements);
    // A domain without `:requirements` already got its one warning from
    // `check_domain`; repeating it for every problem would be noise.
    if domain_section.is_some() || problem_section.is_some() {
        let declared = Declared {
            flags: domain
                .requirements
                .iter()
                .chain(&problem.requirements)
                .collect(),
            section: problem_section.or(domain_section).map(|it| it.span),
        };
        requirements::report_missing(&features, &declared, out);
    }
}

/// The problem's `(:domain NAME)` must name the domain. Names that differ
/// only in `-` versus `_` (`sailing-ln` for `sailing_ln`, as in one
/// benchmark problem) are surely meant to match, so they get a warning.
fn check_domain_name(problem: &Problem, domain: &Domain, out: &mut Vec<Diagnostic>) {
    let wanted = &domain.name.text;
    let found = &problem.domain;
    // An empty name means the header did not parse; the parser said so.
    if found.is(wanted) || found.text.is_empty() {
        return;
    }
    let normalise = |text: &str| text.to_ascii_lowercase().replace('_', "-");
    let message = format!(
        "problem is for domain `{}`, expected `{wanted}` (the name of the domain it is checked against)",
        found.text
    );
    let diagnostic = if normalise(&found.text) == normalise(wanted) {
        Diagnostic::warning(Code::DomainNameMismatch, found.span, message)
            .with_note("the names differ only in `-` and `_`")
    } else {
        Diagnostic::error(Code::DomainNameMismatch, found.span, message)
    };
    out.push(
        diagnostic
            .with_label("names another domain")
            .with_secondary(domain.name.span, "the domain is named here")
            .with_help(format!("(:domain {wanted})")),
    );
}

fn init_element<'p>(
    walker: &mut Walker<'_>,
    element: &'p InitElement,
    undeclared: &mut HashMap<String, UndeclaredInit<'p>>,
) {
    match &element.kind {
        InitKind::Atom(atom) | InitKind::Not(atom) => walker.atom(atom),
        InitKind::Assign(fluent, value) => {
            if init_fluent(walker, fluent, undeclared) {
                walker.num(value);
                super::values::init_value(fluent, value, walker.out);
            }
        }
        InitKind::AssignObject(fluent, value) => {
            walker.features.note(Feature::ObjectFluents, element.span);
            if init_fluent(walker, fluent, undeclared) {
                walker.object_value(fluent, &Term::Name(value.clone()));
            }
        }
        InitKind::At(time, inner) => {
            super::values::number(time, walker.out);
            walker
                .features
                .note(Feature::TimedInitialLiterals, element.span);
            init_element(walker, inner, undeclared);
        }
    }
}

/// Checks the fluent an init element assigns; `false` when the domain does
/// not declare it (then the value is not checked either).
fn init_fluent<'p>(
    walker: &mut Walker<'_>,
    fluent: &'p FluentTerm,
    undeclared: &mut HashMap<String, UndeclaredInit<'p>>,
) -> bool {
    let env = walker.env();
    if let Some(signature) = env.function(&fluent.function.text) {
        walker.arguments(
            "function",
            signature,
            &fluent.function,
            &fluent.args,
            fluent.span,
        );
        return true;
    }
    // Still make sure the arguments are real objects.
    for arg in &fluent.args {
        walker.term(arg);
    }
    let key = fluent.function.key().into_owned();
    match undeclared.get_mut(&*key) {
        Some(entry) => entry.n_assignments += 1,
        None => {
            undeclared.insert(
                key,
                UndeclaredInit {
                    first: &fluent.function,
                    arity: fluent.args.len(),
                    n_assignments: 1,
                },
            );
        }
    }
    false
}

/// One warning per undeclared function, not one per init element: the
/// benchmark files that do this assign such functions hundreds of times.
fn report_undeclared_init(
    undeclared: HashMap<String, UndeclaredInit<'_>>,
    out: &mut Vec<Diagnostic>,
) {
    let mut entries: Vec<UndeclaredInit<'_>> = undeclared.into_values().collect();
    entries.sort_by_key(|entry| entry.first.span.start);
    for entry in entries {
        let name = entry.first;
        let mut diagnostic = Diagnostic::warning(
            Code::UndeclaredInitFunction,
            name.span,
            format!(
                "`:init` assigns function `{}` that the domain never declares, expected it in the domain's `:functions`",
                name.text
            ),
        )
        .with_label("not declared in the domain")
        .with_help(format!(
            "declare it in the domain: (:functions ... {})",
            placeholder_skeleton(&name.text, entry.arity)
        ));
        if entry.n_assignments > 1 {
            diagnostic = diagnostic.with_note(format!(
                "`{}` is assigned {} times in `:init`; only the first is shown",
                name.text, entry.n_assignments
            ));
        }
        out.push(diagnostic);
    }
}

/// An object that repeats a domain constant is harmless when the types
/// agree (several benchmark problems do it), so this is only a warning.
fn report_redeclared_constants(
    env: &DomainEnv<'_>,
    objects: &[crate::ast::TypedName],
    out: &mut Vec<Diagnostic>,
) {
    if env.constants.is_empty() {
        return;
    }
    for object in objects {
        if let Some(constant) = env.constant(&object.name.text) {
            out.push(
                Diagnostic::warning(
                    Code::ObjectRedeclaresConstant,
                    object.name.span,
                    format!(
                        "object `{}` repeats a domain constant, expected objects distinct from `:constants`",
                        object.name.text
                    ),
                )
                .with_label("already a constant")
                .with_secondary(constant.name.span, "declared as a constant here")
                .with_help("remove it from (:objects ...); constants are available in every problem"),
            );
        }
    }
}
