//! Problem sections. BNF: `<problem>`, `<init-el>`, `<metric-spec>`.
use super::domain::SectionNames;
use super::gd::GdContext;
use super::typed::Entries;
use super::{describe, Lowerer};
use crate::ast::{InitElement, InitKind, Metric, Optimization, Problem, SectionKind};
use crate::diagnostic::{Code, Diagnostic};
use crate::sexpr::{AtomKind, NodeKind, Sexpr};

const PROBLEM_HELP: &str = "a problem is `(define (problem NAME) (:domain NAME) (:objects ...) (:init ...) (:goal GD) (:metric minimize E))`";
const OBJECTS_HELP: &str = "write `(:objects truck1 truck2 - truck depot0 - place)`";
const INIT_HELP: &str = "an initial fact is `(PREDICATE obj ...)`, a fluent value `(= (f obj ...) NUMBER)` or a timed literal `(at NUMBER (PREDICATE obj ...))`";
const GOAL_HELP: &str = "write `(:goal GD)`, e.g. `(:goal (and (at truck1 depot0)))`";
const METRIC_HELP: &str = "write `(:metric minimize (total-cost))`, `(:metric minimize total-time)` or `(:metric maximize E)`";

/// Sections that belong to domains, reported as misplaced in a problem.
const DOMAIN_SECTIONS: &[&str] = &[
    ":types",
    ":constants",
    ":predicates",
    ":functions",
    ":action",
    ":durative-action",
    ":derived",
    ":process",
    ":event",
];

/// Every section a problem may have, for "did you mean" suggestions.
const PROBLEM_KEYWORDS: &[&str] = &[
    ":domain",
    ":requirements",
    ":objects",
    ":init",
    ":goal",
    ":constraints",
    ":metric",
];

impl Lowerer<'_> {
    /// Lowers `(define (problem NAME) section*)`.
    pub(crate) fn problem(&mut self, define: Sexpr<'_>) -> Problem {
        let mut res = self.empty_problem(define.span());
        let mut children = define.children();
        children.next();
        if let Some(header) = children.next() {
            if let Some(name) = self.header_name(header, "problem") {
                res.name = name;
            }
            let trivia = self.trivia(header);
            res.sections.push(crate::ast::Section {
                kind: SectionKind::Name,
                span: header.span(),
                trivia,
            });
        }
        for node in children {
            self.problem_section(node, &mut res);
        }
        // Without it the problem cannot be matched to a domain, and the
        // printer would have nothing to write back.
        if res.section(SectionKind::DomainRef).is_none() {
            self.diag(
                Diagnostic::error(
                    Code::MissingDomainRef,
                    self.end_of(define),
                    "missing `(:domain NAME)` in the problem, expected it after the problem name"
                        .to_owned(),
                )
                .with_help("write `(define (problem NAME) (:domain DOMAIN-NAME) ...)`"),
            );
        }
        res.trivia = self.trivia(define);
        res
    }

    fn problem_section(&mut self, node: Sexpr<'_>, res: &mut Problem) {
        let Some(keyword) = self.section_keyword(node, PROBLEM_HELP) else {
            return;
        };
        let items = node.children().skip(1);
        let word = keyword.text().to_ascii_lowercase();
        let kind = match word.as_str() {
            ":domain" => {
                if let Some(name) = self.name(
                    node.children().nth(1),
                    "the domain name after `:domain`",
                    "write `(:domain NAME)`",
                    node,
                ) {
                    res.domain = name;
                }
                SectionKind::DomainRef
            }
            ":requirements" => {
                let flags = self.requirements(items);
                res.requirements.extend(flags);
                SectionKind::Requirements
            }
            ":objects" => {
                let objects = self.typed_list(items, Entries::Names, OBJECTS_HELP);
                res.objects.extend(self.or_release(node, objects));
                SectionKind::Objects
            }
            ":init" => {
                for item in items {
                    match self.init_element(item) {
                        Some(it) => res.init.push(it),
                        None => self.release(item),
                    }
                }
                SectionKind::Init
            }
            ":goal" => {
                let args: Vec<_> = items.collect();
                if let Some([body]) = self.arity::<1>(node, &args, GOAL_HELP) {
                    res.goal = self.gd(body, GdContext::Plain);
                    if res.goal.is_none() {
                        self.release(body);
                    }
                }
                SectionKind::Goal
            }
            ":constraints" => {
                res.constraints = self.constraints(node);
                SectionKind::Constraints
            }
            ":metric" => {
                res.metric = self.metric(node);
                SectionKind::Metric
            }
            other => {
                let known = SectionNames {
                    file_kind: "problem",
                    own: PROBLEM_KEYWORDS,
                    misplaced: DOMAIN_SECTIONS,
                };
                self.other_section(keyword, other, &known, PROBLEM_HELP);
                return;
            }
        };
        self.push_section(node, kind, keyword, &mut res.sections);
    }

    fn init_element(&mut self, node: Sexpr<'_>) -> Option<InitElement> {
        let kind = self.init_kind(node)?;
        let trivia = self.trivia(node);
        Some(InitElement {
            kind,
            span: node.span(),
            trivia,
        })
    }

    fn init_kind(&mut self, node: Sexpr<'_>) -> Option<InitKind> {
        if node.kind() == NodeKind::Error {
            return None;
        }
        let head = node.head().filter(|_| node.is_list());
        let Some(head) = head else {
            return self.fail(
                Code::ExpectedInitElement,
                node.span(),
                format!(
                    "expected an initial fact `( ... )`, found {}",
                    describe(node)
                ),
                INIT_HELP,
            );
        };
        let args: Vec<_> = node.children().skip(1).collect();
        if head.is_word("not") {
            let [inner] = self.arity::<1>(node, &args, INIT_HELP)?;
            return self.atom_parts(inner).map(InitKind::Not);
        }
        if head.is_word("=") {
            let [target, value] = self.arity::<2>(node, &args, INIT_HELP)?;
            let fluent = self.fluent_term(target);
            if value.atom_kind() == Some(AtomKind::Name) {
                return Some(InitKind::AssignObject(fluent?, self.to_name(value)));
            }
            let value = self.num_expr(value);
            return Some(InitKind::Assign(fluent?, value?));
        }
        if let [time, literal] = args.as_slice() {
            if head.is_word("at") && time.atom_kind() == Some(AtomKind::Number) && literal.is_list()
            {
                let inner = self.init_element(*literal)?;
                return Some(InitKind::At(self.to_number(*time), Box::new(inner)));
            }
        }
        self.atom_parts(node).map(InitKind::Atom)
    }

    fn metric(&mut self, node: Sexpr<'_>) -> Option<Metric> {
        let args: Vec<_> = node.children().skip(1).collect();
        let [direction, expr] = self.arity::<2>(node, &args, METRIC_HELP)?;
        let optimization = if direction.is_word("minimize") {
            Optimization::Minimize
        } else if direction.is_word("maximize") {
            Optimization::Maximize
        } else {
            self.diag(
                Diagnostic::error(
                    Code::ExpectedMetric,
                    direction.span(),
                    format!(
                        "expected `minimize` or `maximize`, found {}",
                        describe(direction)
                    ),
                )
                .with_help(METRIC_HELP),
            );
            return None;
        };
        let expr = self.num_expr(expr)?;
        Some(Metric {
            optimization,
            expr,
            span: node.span(),
        })
    }
}
