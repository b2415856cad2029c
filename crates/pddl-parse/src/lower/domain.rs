//! Domain sections and structures. BNF: `<domain>`, `<structure-def>`.
use super::gd::GdContext;
use super::typed::Entries;
use super::{describe, describe_opt, Lowerer};
use crate::ast::{
    Action, ActionKind, Derived, Domain, DurativeAction, Gd, GdKind, Name, Requirement, Section,
    SectionKind, Structure, Trivia, TypedName,
};
use crate::diagnostic::{Code, Diagnostic};
use crate::sexpr::{AtomKind, NodeKind, Sexpr};
use crate::span::Span;

const DOMAIN_HELP: &str = "a domain is `(define (domain NAME) (:requirements ...) (:types ...) (:predicates ...) (:action ...) ...)`";
const REQUIREMENTS_HELP: &str = "write `(:requirements :strips :typing :numeric-fluents ...)`";
const TYPES_HELP: &str = "write `(:types truck car - vehicle vehicle - object)`";
const CONSTANTS_HELP: &str = "write `(:constants a b - type c - other)`";
const PREDICATES_HELP: &str = "write `(:predicates (at ?x - locatable ?l - location) ...)`";
const FUNCTIONS_HELP: &str = "write `(:functions (fuel ?v - vehicle) (total-cost) - number ...)`";
pub(crate) const ACTION_HELP: &str =
    "write `(:action NAME :parameters (?x - type ...) :precondition GD :effect EFFECT)`";
const DURATIVE_HELP: &str = "write `(:durative-action NAME :parameters (?x - type ...) :duration (= ?duration E) :condition DA-GD :effect DA-EFFECT)`";
const DERIVED_HELP: &str = "write `(:derived (PREDICATE ?x - type ...) GD)`";
const PARAMETERS_HELP: &str = "write `:parameters (?x ?y - type ?z - other)`";

/// Sections that belong to problems, reported as misplaced in a domain.
pub(crate) const PROBLEM_SECTIONS: &[&str] = &[":domain", ":objects", ":init", ":goal", ":metric"];

/// Every section a domain may have, for "did you mean" suggestions.
const DOMAIN_KEYWORDS: &[&str] = &[
    ":requirements",
    ":types",
    ":constants",
    ":predicates",
    ":functions",
    ":constraints",
    ":action",
    ":durative-action",
    ":derived",
    ":process",
    ":event",
];

impl Lowerer<'_> {
    /// Lowers `(define (domain NAME) section*)`.
    pub(crate) fn domain(&mut self, define: Sexpr<'_>) -> Domain {
        let mut res = self.empty_domain(define.span());
        let mut children = define.children();
        children.next();
        if let Some(header) = children.next() {
            if let Some(name) = self.header_name(header, "domain") {
                res.name = name;
            }
            let trivia = self.trivia(header);
            res.sections.push(Section {
                kind: SectionKind::Name,
                span: header.span(),
                trivia,
            });
        }
        for node in children {
            self.domain_section(node, &mut res);
        }
        res.trivia = self.trivia(define);
        res
    }

    /// `(domain NAME)` or `(problem NAME)`.
    pub(crate) fn header_name(&mut self, header: Sexpr<'_>, word: &str) -> Option<Name> {
        let help = format!("write `({word} NAME)`");
        let name = self.name(
            header.children().nth(1),
            &format!("the {word} name after `{word}`"),
            &help,
            header,
        )?;
        if let Some(extra) = header.children().nth(2) {
            self.diag(
                Diagnostic::error(
                    Code::UnexpectedItem,
                    extra.span(),
                    format!(
                        "unexpected {} after the {word} name, expected `)`",
                        describe(extra)
                    ),
                )
                .with_help(help),
            );
        }
        Some(name)
    }

    /// The keyword of a section list, or a diagnostic.
    pub(crate) fn section_keyword<'a>(&mut self, node: Sexpr<'a>, help: &str) -> Option<Sexpr<'a>> {
        match node.kind() {
            NodeKind::Error => None,
            NodeKind::List if node.head().and_then(Sexpr::atom_kind) == Some(AtomKind::Keyword) => {
                node.head()
            }
            _ => {
                let found = if node.is_list() {
                    describe_opt(node.head())
                } else {
                    describe(node)
                };
                let span = if node.is_list() {
                    node.head().map_or(node.span(), Sexpr::span)
                } else {
                    node.span()
                };
                self.fail(
                    Code::ExpectedSection,
                    span,
                    format!("expected a section such as `(:predicates ...)`, found {found}"),
                    help,
                )
            }
        }
    }

    fn domain_section(&mut self, node: Sexpr<'_>, res: &mut Domain) {
        let Some(keyword) = self.section_keyword(node, DOMAIN_HELP) else {
            return;
        };
        let items = node.children().skip(1);
        let word = keyword.text().to_ascii_lowercase();
        let kind = match word.as_str() {
            ":requirements" => {
                let flags = self.requirements(items);
                res.requirements.extend(flags);
                SectionKind::Requirements
            }
            ":types" => {
                let types = self.typed_list(items, Entries::Names, TYPES_HELP);
                res.types.extend(self.or_release(node, types));
                SectionKind::Types
            }
            ":constants" => {
                let constants = self.typed_list(items, Entries::Names, CONSTANTS_HELP);
                res.constants.extend(self.or_release(node, constants));
                SectionKind::Constants
            }
            ":predicates" => {
                for item in items {
                    match self.skeleton(item, "predicate", PREDICATES_HELP) {
                        Some(it) => res.predicates.push(it),
                        None => self.release(item),
                    }
                }
                SectionKind::Predicates
            }
            ":functions" => {
                let decls = self.function_decls(items, FUNCTIONS_HELP);
                res.functions.extend(decls);
                SectionKind::Functions
            }
            ":constraints" => {
                res.constraints = self.constraints(node);
                SectionKind::Constraints
            }
            ":action" | ":process" | ":event" => {
                let kind = match word.as_str() {
                    ":action" => ActionKind::Action,
                    ":process" => ActionKind::Process,
                    _ => ActionKind::Event,
                };
                self.structure(
                    node,
                    |this| this.action(node, kind).map(Structure::Action),
                    res,
                );
                return;
            }
            ":durative-action" => {
                self.structure(
                    node,
                    |this| this.durative(node).map(Structure::Durative),
                    res,
                );
                return;
            }
            ":derived" => {
                self.structure(node, |this| this.derived(node).map(Structure::Derived), res);
                return;
            }
            other => {
                let known = SectionNames {
                    file_kind: "domain",
                    own: DOMAIN_KEYWORDS,
                    misplaced: PROBLEM_SECTIONS,
                };
                self.other_section(keyword, other, &known, DOMAIN_HELP);
                return;
            }
        };
        self.push_section(node, kind, keyword, &mut res.sections);
    }

    /// The entries of a typed-list section, or none after an error; then
    /// the comments the entries took go back to the section.
    pub(crate) fn or_release<T>(&mut self, node: Sexpr<'_>, entries: Option<Vec<T>>) -> Vec<T> {
        entries.unwrap_or_else(|| {
            self.release(node);
            Vec::new()
        })
    }

    /// Records a section's metadata; warns when it was already there.
    pub(crate) fn push_section(
        &mut self,
        node: Sexpr<'_>,
        kind: SectionKind,
        keyword: Sexpr<'_>,
        sections: &mut Vec<Section>,
    ) {
        if let Some(earlier) = sections.iter().find(|it| it.kind == kind) {
            self.diag(
                Diagnostic::warning(
                    Code::DuplicateSection,
                    keyword.span(),
                    format!(
                        "`{}` appears twice, expected each section once",
                        keyword.text()
                    ),
                )
                .with_secondary(earlier.span, "first here")
                .with_help("merge the two sections; their contents are read as one"),
            );
        }
        let trivia = self.trivia(node);
        sections.push(Section {
            kind,
            span: node.span(),
            trivia,
        });
    }

    /// Unknown or misplaced sections, both errors: skipping a misspelt
    /// `(:acton ...)` would drop an action without a word, and the planner
    /// would later call the task unsolvable. Their comments go to the file.
    pub(crate) fn other_section(
        &mut self,
        keyword: Sexpr<'_>,
        word: &str,
        known: &SectionNames,
        help: &str,
    ) {
        let file_kind = known.file_kind;
        if known.misplaced.contains(&word) {
            let other = if file_kind == "domain" {
                "problem"
            } else {
                "domain"
            };
            self.diag(
                Diagnostic::error(
                    Code::MisplacedSection,
                    keyword.span(),
                    format!(
                        "`{}` belongs in a {other} file, expected a {file_kind} section",
                        keyword.text()
                    ),
                )
                .with_help(help),
            );
        } else {
            let diagnostic = Diagnostic::error(
                Code::UnknownSection,
                keyword.span(),
                format!(
                    "unknown section `{}` in a {file_kind}, expected a {file_kind} section",
                    keyword.text()
                ),
            )
            .with_label("not a PDDL section")
            .with_help(help);
            self.diag(with_suggestion(diagnostic, word, known.own));
        }
    }

    fn structure(
        &mut self,
        node: Sexpr<'_>,
        lower: impl FnOnce(&mut Self) -> Option<Structure>,
        res: &mut Domain,
    ) {
        match lower(self) {
            Some(it) => res.structures.push(it),
            None => self.release(node),
        }
    }

    pub(crate) fn requirements<'a>(
        &mut self,
        items: impl Iterator<Item = Sexpr<'a>>,
    ) -> Vec<Requirement> {
        let mut res = Vec::new();
        for item in items {
            if item.atom_kind() == Some(AtomKind::Keyword) {
                res.push(self.to_name(item));
            } else if item.kind() != NodeKind::Error {
                self.diag(
                    Diagnostic::error(
                        Code::ExpectedRequirement,
                        item.span(),
                        format!(
                            "expected a requirement flag such as `:typing`, found {}",
                            describe(item)
                        ),
                    )
                    .with_help(REQUIREMENTS_HELP),
                );
            }
        }
        res
    }

    /// `(:constraints C)`, or `(:constraints C1 C2 ...)` read as the
    /// conjunction of the Ci, as unified-planning writes it and its peers
    /// read it. The conjunction spans from `C1` to `Cn` and prints as
    /// `(and C1 C2 ...)`.
    pub(crate) fn constraints(&mut self, node: Sexpr<'_>) -> Option<Gd> {
        let help = "write `(:constraints CON-GD)`, e.g. `(:constraints (always (p)))`";
        let args: Vec<_> = node.children().skip(1).collect();
        let (first, last) = match args.as_slice() {
            [] => {
                self.arity::<1>(node, &args, help)?;
                return None;
            }
            [only] => (*only, *only),
            [first, .., last] => (*first, *last),
        };
        let mut parts = Vec::with_capacity(args.len());
        for arg in &args {
            match self.gd(*arg, GdContext::Plain) {
                Some(it) => parts.push(it),
                None => self.release(*arg),
            }
        }
        if parts.len() != args.len() {
            return None;
        }
        if let [_] = parts.as_slice() {
            return parts.pop();
        }
        Some(Gd {
            kind: GdKind::And(parts),
            span: Span {
                end: last.end(),
                ..first.span()
            },
            trivia: Trivia::default(),
        })
    }

    /// Splits `:key value` pairs after a structure's name.
    fn keyed<'a>(
        &mut self,
        node: Sexpr<'a>,
        keys: &[&'static str],
        help: &str,
    ) -> Option<Vec<(&'static str, Sexpr<'a>)>> {
        let mut res: Vec<(&'static str, Sexpr<'a>)> = Vec::new();
        let mut items = node.children().skip(2);
        let mut ok = true;
        let expected = expected_keys(keys);
        while let Some(item) = items.next() {
            if item.kind() == NodeKind::Error {
                ok = false;
                continue;
            }
            let key = keys
                .iter()
                .find(|key| item.atom_kind() == Some(AtomKind::Keyword) && item.is_word(key));
            let Some(key) = key else {
                let (code, message) = if item.atom_kind() == Some(AtomKind::Keyword) {
                    (
                        Code::UnexpectedKey,
                        format!(
                            "unknown `{}` in this structure, expected {expected}",
                            item.text()
                        ),
                    )
                } else if res.is_empty() {
                    (
                        Code::ExpectedKey,
                        format!(
                            "expected `{}` after the {} name, found {}",
                            keys[0],
                            structure_noun(node),
                            describe(item)
                        ),
                    )
                } else {
                    (
                        Code::ExpectedKey,
                        format!("expected {expected}, found {}", describe(item)),
                    )
                };
                let diagnostic = Diagnostic::error(code, item.span(), message).with_help(help);
                let diagnostic = if code == Code::UnexpectedKey {
                    with_suggestion(diagnostic, item.text(), keys)
                } else {
                    diagnostic
                };
                self.diag(diagnostic);
                // The value of an unknown key is skipped with it.
                if item.atom_kind() == Some(AtomKind::Keyword) {
                    items.next();
                }
                ok = false;
                continue;
            };
            let Some(value) = items.next() else {
                self.diag(
                    Diagnostic::error(
                        Code::MissingValue,
                        item.span(),
                        format!("expected a value after `{}`, found `)`", item.text()),
                    )
                    .with_help(help),
                );
                ok = false;
                break;
            };
            if let Some((_, earlier)) = res.iter().find(|(it, _)| it == key) {
                let earlier_span = earlier.span();
                self.diag(
                    Diagnostic::error(
                        Code::DuplicateKey,
                        item.span(),
                        format!("`{}` given twice, expected it at most once", item.text()),
                    )
                    .with_secondary(earlier_span, "first value here")
                    .with_help(help),
                );
                ok = false;
                continue;
            }
            res.push((key, value));
        }
        ok.then_some(res)
    }

    fn structure_name(&mut self, node: Sexpr<'_>, help: &str) -> Option<Name> {
        let keyword = node.head().map_or("", Sexpr::text).to_owned();
        self.name(
            node.children().nth(1),
            &format!("the {} name after `{keyword}`", structure_noun(node)),
            help,
            node,
        )
    }

    fn parameters(&mut self, value: Sexpr<'_>) -> Option<Vec<TypedName>> {
        if !value.is_list() {
            return self.fail(
                Code::ExpectedVariable,
                value.span(),
                format!(
                    "expected a parameter list `(?x - type ...)` after `:parameters`, found {}",
                    describe(value)
                ),
                PARAMETERS_HELP,
            );
        }
        self.typed_list(value.children(), Entries::Variables, PARAMETERS_HELP)
    }

    /// `(:action ...)`, `(:process ...)`, `(:event ...)`.
    fn action(&mut self, node: Sexpr<'_>, kind: ActionKind) -> Option<Action> {
        let name = self.structure_name(node, ACTION_HELP);
        let pairs = self.keyed(
            node,
            &[":parameters", ":precondition", ":effect"],
            ACTION_HELP,
        );
        let (name, pairs) = (name?, pairs?);
        let mut res = Action {
            kind,
            name,
            parameters: Vec::new(),
            precondition: None,
            effect: None,
            span: node.span(),
            trivia: Default::default(),
        };
        let mut ok = true;
        for (key, value) in pairs {
            match key {
                ":parameters" => match self.parameters(value) {
                    Some(it) => res.parameters = it,
                    None => ok = false,
                },
                ":precondition" => match self.gd(value, GdContext::Plain) {
                    Some(it) => res.precondition = Some(it),
                    None => ok = false,
                },
                _ => match self.effect(value, false) {
                    Some(it) => res.effect = Some(it),
                    None => ok = false,
                },
            }
        }
        if !ok {
            return None;
        }
        res.trivia = self.trivia(node);
        Some(res)
    }

    fn durative(&mut self, node: Sexpr<'_>) -> Option<DurativeAction> {
        let name = self.structure_name(node, DURATIVE_HELP);
        let pairs = self.keyed(
            node,
            &[":parameters", ":duration", ":condition", ":effect"],
            DURATIVE_HELP,
        );
        let (name, pairs) = (name?, pairs?);
        let mut res = DurativeAction {
            name,
            parameters: Vec::new(),
            duration: None,
            condition: None,
            effect: None,
            span: node.span(),
            trivia: Default::default(),
        };
        let mut ok = true;
        for (key, value) in pairs {
            match key {
                ":parameters" => match self.parameters(value) {
                    Some(it) => res.parameters = it,
                    None => ok = false,
                },
                ":duration" => match self.gd(value, GdContext::Durative) {
                    Some(it) => res.duration = Some(it),
                    None => ok = false,
                },
                ":condition" => match self.gd(value, GdContext::Durative) {
                    Some(it) => res.condition = Some(it),
                    None => ok = false,
                },
                _ => match self.effect(value, true) {
                    Some(it) => res.effect = Some(it),
                    None => ok = false,
                },
            }
        }
        if !ok {
            return None;
        }
        res.trivia = self.trivia(node);
        Some(res)
    }

    fn derived(&mut self, node: Sexpr<'_>) -> Option<Derived> {
        let args: Vec<_> = node.children().skip(1).collect();
        let [head, body] = self.arity::<2>(node, &args, DERIVED_HELP)?;
        let head = self.skeleton(head, "derived predicate", DERIVED_HELP);
        let body = self.gd(body, GdContext::Plain);
        let (head, body) = (head?, body?);
        let trivia = self.trivia(node);
        Some(Derived {
            head,
            body,
            span: node.span(),
            trivia,
        })
    }
}

/// The sections one kind of file has, and those of the other kind.
pub(crate) struct SectionNames {
    /// `domain` or `problem`, for messages.
    pub(crate) file_kind: &'static str,
    /// Sections of this kind of file.
    pub(crate) own: &'static [&'static str],
    /// Sections of the other kind, reported as misplaced.
    pub(crate) misplaced: &'static [&'static str],
}

/// Adds "did you mean `X`?" when a keyword is close to a known one.
pub(crate) fn with_suggestion(diagnostic: Diagnostic, word: &str, known: &[&str]) -> Diagnostic {
    match crate::check::names::similar(word, known.iter().copied()) {
        Some(near) => diagnostic.with_note(format!("did you mean `{near}`?")),
        None => diagnostic,
    }
}

fn structure_noun(node: Sexpr<'_>) -> &'static str {
    match node.head() {
        Some(head) if head.is_word(":durative-action") => "durative action",
        Some(head) if head.is_word(":process") => "process",
        Some(head) if head.is_word(":event") => "event",
        _ => "action",
    }
}

fn expected_keys(keys: &[&str]) -> String {
    let quoted: Vec<String> = keys.iter().map(|it| format!("`{it}`")).collect();
    match quoted.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => quoted.join(""),
    }
}
