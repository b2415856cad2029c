//! Which `:requirements` flag each language feature needs, and the
//! warnings for features used without it.
//!
//! Each feature is reported once, at its first use: a domain that uses
//! `or` in twenty actions gets one warning, not twenty.

use crate::ast::Requirement;
use crate::diagnostic::{Code, Diagnostic};
use crate::span::Span;

/// A language feature that needs a requirement flag beyond `:strips`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Feature {
    Typing,
    NegativePreconditions,
    DisjunctivePreconditions,
    ExistentialPreconditions,
    UniversalPreconditions,
    ConditionalEffects,
    Equality,
    NumericFluents,
    ObjectFluents,
    ActionCosts,
    DurativeActions,
    DurationInequalities,
    ContinuousEffects,
    DerivedPredicates,
    TimedInitialLiterals,
    Preferences,
    Constraints,
    Processes,
}

const N_FEATURES: usize = Feature::Processes as usize + 1;

impl Feature {
    /// What the feature is, in words, for messages.
    fn description(self) -> &'static str {
        match self {
            Feature::Typing => "typed names",
            Feature::NegativePreconditions => "a negative condition `(not ...)`",
            Feature::DisjunctivePreconditions => "a disjunctive condition (`or` / `imply`)",
            Feature::ExistentialPreconditions => "an existential condition `(exists ...)`",
            Feature::UniversalPreconditions => "a universal condition `(forall ...)`",
            Feature::ConditionalEffects => "a conditional or universal effect (`when` / `forall`)",
            Feature::Equality => "equality `(= t1 t2)`",
            Feature::NumericFluents => "numeric fluents",
            Feature::ObjectFluents => "object-valued fluents",
            Feature::ActionCosts => "the `total-cost` fluent",
            Feature::DurativeActions => "a durative action",
            Feature::DurationInequalities => "a duration inequality",
            Feature::ContinuousEffects => "a continuous effect with `#t`",
            Feature::DerivedPredicates => "a derived predicate",
            Feature::TimedInitialLiterals => "a timed initial literal `(at n ...)`",
            Feature::Preferences => "a preference",
            Feature::Constraints => "`:constraints`",
            Feature::Processes => "a process or event",
        }
    }

    /// The flag to suggest, then the umbrella flags that also cover it.
    fn flags(self) -> &'static [&'static str] {
        match self {
            Feature::Typing => &[":typing", ":adl"],
            Feature::NegativePreconditions => &[":negative-preconditions", ":adl"],
            Feature::DisjunctivePreconditions => &[":disjunctive-preconditions", ":adl"],
            Feature::ExistentialPreconditions => &[
                ":existential-preconditions",
                ":quantified-preconditions",
                ":adl",
            ],
            Feature::UniversalPreconditions => &[
                ":universal-preconditions",
                ":quantified-preconditions",
                ":adl",
            ],
            Feature::ConditionalEffects => &[":conditional-effects", ":adl"],
            Feature::Equality => &[":equality", ":adl"],
            Feature::NumericFluents => &[":numeric-fluents", ":fluents"],
            Feature::ObjectFluents => &[":object-fluents", ":fluents"],
            Feature::ActionCosts => &[":action-costs", ":numeric-fluents", ":fluents"],
            Feature::DurativeActions => &[":durative-actions", ":timed-initial-literals"],
            Feature::DurationInequalities => &[":duration-inequalities"],
            Feature::ContinuousEffects => &[":continuous-effects", ":time"],
            Feature::DerivedPredicates => &[":derived-predicates"],
            Feature::TimedInitialLiterals => &[":timed-initial-literals"],
            Feature::Preferences => &[":preferences"],
            Feature::Constraints => &[":constraints"],
            Feature::Processes => &[":time"],
        }
    }
}

/// Every flag of PDDL 1.2 to 3.1 and PDDL+; anything else is a typo.
const KNOWN_FLAGS: &[&str] = &[
    ":strips",
    ":typing",
    ":negative-preconditions",
    ":disjunctive-preconditions",
    ":equality",
    ":existential-preconditions",
    ":universal-preconditions",
    ":quantified-preconditions",
    ":conditional-effects",
    ":fluents",
    ":numeric-fluents",
    ":object-fluents",
    ":adl",
    ":durative-actions",
    ":duration-inequalities",
    ":continuous-effects",
    ":derived-predicates",
    ":timed-initial-literals",
    ":preferences",
    ":constraints",
    ":action-costs",
    ":time",
    ":expression-evaluation",
    ":domain-axioms",
    ":safety-constraints",
    ":open-world",
    ":true-negation",
    ":ucpop",
    ":action-expansions",
    ":foreach-expansions",
    ":dag-expansions",
    ":subgoals-through-axioms",
    ":non-deterministic",
];

/// First use of each feature in one file.
#[derive(Default)]
pub(super) struct FeatureUse {
    first: [Option<Span>; N_FEATURES],
}

impl FeatureUse {
    /// Records a use; only the first one per feature is kept.
    pub(super) fn note(&mut self, feature: Feature, span: Span) {
        self.first[feature as usize].get_or_insert(span);
    }

    fn used(&self) -> impl Iterator<Item = (Feature, Span)> + '_ {
        ALL_FEATURES
            .iter()
            .filter_map(|feature| self.first[*feature as usize].map(|span| (*feature, span)))
    }
}

const ALL_FEATURES: [Feature; N_FEATURES] = [
    Feature::Typing,
    Feature::NegativePreconditions,
    Feature::DisjunctivePreconditions,
    Feature::ExistentialPreconditions,
    Feature::UniversalPreconditions,
    Feature::ConditionalEffects,
    Feature::Equality,
    Feature::NumericFluents,
    Feature::ObjectFluents,
    Feature::ActionCosts,
    Feature::DurativeActions,
    Feature::DurationInequalities,
    Feature::ContinuousEffects,
    Feature::DerivedPredicates,
    Feature::TimedInitialLiterals,
    Feature::Preferences,
    Feature::Constraints,
    Feature::Processes,
];

/// Reports flags no PDDL version defines, as errors: a misspelt
/// `:numeric-fluent` means the file asks for something no planner gives it.
pub(super) fn check_flags(flags: &[Requirement], out: &mut Vec<Diagnostic>) {
    for flag in flags {
        if KNOWN_FLAGS.iter().any(|known| flag.is(known)) {
            continue;
        }
        let mut diagnostic = Diagnostic::error(
            Code::UnknownRequirement,
            flag.span,
            format!(
                "unknown requirement `{}`, expected a PDDL requirement flag",
                flag.text
            ),
        )
        .with_label("not a PDDL requirement")
        .with_help("(:requirements :strips :typing :numeric-fluents ...)");
        if let Some(near) = super::names::similar(&flag.text, KNOWN_FLAGS.iter().copied()) {
            diagnostic = diagnostic.with_note(format!("did you mean `{near}`?"));
        }
        out.push(diagnostic);
    }
}

/// Where the flags of a file came from.
pub(super) struct Declared<'a> {
    /// Flags in force (a problem's own plus its domain's).
    pub flags: Vec<&'a Requirement>,
    /// The `:requirements` section the warning points at, if any.
    pub section: Option<Span>,
}

impl Declared<'_> {
    fn covers(&self, feature: Feature) -> bool {
        feature
            .flags()
            .iter()
            .any(|wanted| self.flags.iter().any(|flag| flag.is(wanted)))
    }
}

/// Emits one `missing-requirement` warning per feature used but not
/// covered by `declared`.
pub(super) fn report_missing(
    used: &FeatureUse,
    declared: &Declared<'_>,
    out: &mut Vec<Diagnostic>,
) {
    for (feature, span) in used.used() {
        if declared.covers(feature) {
            continue;
        }
        let flag = feature.flags()[0];
        let mut diagnostic = Diagnostic::warning(
            Code::MissingRequirement,
            span,
            format!(
                "{} needs requirement `{flag}`, expected it in `:requirements`",
                feature.description()
            ),
        )
        .with_label(format!("needs `{flag}`"))
        .with_help(format!("declare it: (:requirements ... {flag})"));
        if let Some(section) = declared.section {
            diagnostic = diagnostic.with_secondary(section, "requirements declared here");
        }
        out.push(diagnostic);
    }
}

/// The single warning for a domain without any `:requirements` section:
/// benchmark domains often have it commented out, and one warning that
/// lists every flag the file needs is more useful than one per feature.
pub(super) fn report_absent(used: &FeatureUse, at: Span, out: &mut Vec<Diagnostic>) {
    let mut needed: Vec<&str> = Vec::new();
    for (feature, _) in used.used() {
        let flag = feature.flags()[0];
        if !needed.contains(&flag) {
            needed.push(flag);
        }
    }
    if needed.is_empty() {
        // Plain STRIPS needs no declaration.
        return;
    }
    out.push(
        Diagnostic::warning(
            Code::NoRequirements,
            at,
            "no `:requirements` declared, expected a `:requirements` section listing the features used",
        )
        .with_label("this domain uses features beyond `:strips`")
        .with_help(format!("add (:requirements {})", needed.join(" "))),
    );
}
