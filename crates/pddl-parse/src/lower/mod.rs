//! Lowering of the s-expression tree to the typed AST, with diagnostics.
//!
//! Second parsing level (STYLE.md section 4). Each nonterminal has one small
//! function returning `Option<T>`: `None` means a diagnostic was emitted and
//! the caller skips the node. Recovery happens at list boundaries, so a
//! broken `(:action ...)` costs only that action, and inside a conjunction
//! every broken conjunct is reported before the action is given up.
//!
//! Readings worth knowing (all lenient, so IPC files parse):
//! - `(= t1 t2)` with two names or `?variables` is an equality atom; any
//!   other `=` is a numeric comparison.
//! - `(assign (f ...) x)` with a bare name or variable `x` is an object
//!   assignment; a 0-ary numeric fluent must be written `(g)` there.
//! - A list headed by a PDDL 3 modal word (`always`, `within`, ...) whose
//!   last argument is a list is a modal goal wherever it appears.
//! - `(at start ...)`/`(at end ...)` effects are accepted outside durative
//!   actions; judging that is the check pass's business.
//! - Comments inside nodes without trivia (expressions, atoms, keywords)
//!   become trailing comments of the nearest enclosing node with trivia.
//!
//! Not supported: nested function terms as arguments (`(f (g ?x))`, PDDL
//! 3.1) and numbers as object names; they give `expected-term` (or
//! `expected-name` in declarations).
//!
//! Recursion here follows the nesting of the s-expression tree, which the
//! first level caps at [`crate::MAX_NESTING_DEPTH`]; deep trees are lowered
//! on a thread with a large stack (see `lowered`), so no input can overflow
//! the caller's stack.
mod domain;
mod effect;
mod expr;
mod gd;
mod problem;
mod typed;

use crate::ast::{Comment, Domain, Name, Number, PddlFile, Problem, Term, Trivia};
use crate::diagnostic::{Code, Diagnostic, Parse};
use crate::sexpr::{parse_sexprs, AtomKind, NodeKind, Sexpr, SexprTree};
use crate::span::{FileId, Span};

/// Files nesting deeper than this are lowered on a thread of their own
/// with [`DEEP_STACK_BYTES`] of stack: lowering recurses once per level
/// and debug builds spend a few KB per level. Real files nest about 10 deep
/// and never pay for the thread.
const SHALLOW_DEPTH: usize = 32;

/// Enough for [`crate::MAX_NESTING_DEPTH`] levels with a wide margin.
const DEEP_STACK_BYTES: usize = 64 << 20;

/// Runs `lower` on the tree of `text`, on a big stack if the tree is deep.
fn lowered<R: Send>(
    text: &str,
    file: FileId,
    lower: fn(&SexprTree<'_>, Vec<Diagnostic>) -> R,
) -> R {
    let (tree, diagnostics) = parse_sexprs(text, file);
    if tree.max_depth() <= SHALLOW_DEPTH {
        return lower(&tree, diagnostics);
    }
    let tree = &tree;
    let for_thread = diagnostics.clone();
    let res = std::thread::scope(|scope| {
        let handle = std::thread::Builder::new()
            .stack_size(DEEP_STACK_BYTES)
            .spawn_scoped(scope, move || lower(tree, for_thread))
            .ok()?;
        match handle.join() {
            Ok(res) => Some(res),
            Err(panic) => std::panic::resume_unwind(panic),
        }
    });
    // No thread to be had: the current stack is the best there is.
    res.unwrap_or_else(|| lower(tree, diagnostics))
}

/// Parses a domain file.
pub fn parse_domain(text: &str, file: FileId) -> Parse<Domain> {
    lowered(text, file, lower_domain)
}

fn lower_domain(tree: &SexprTree<'_>, diagnostics: Vec<Diagnostic>) -> Parse<Domain> {
    let file = tree.file();
    let mut lowerer = Lowerer::new(tree, diagnostics);
    let res = match lowerer.define() {
        Some((define, header)) if header.is_word("problem") => {
            lowerer.diag(
                Diagnostic::error(
                    Code::WrongFileKind,
                    header.span(),
                    "expected a domain file, found a problem",
                )
                .with_help("a domain starts with `(define (domain NAME) ...)`"),
            );
            lowerer.empty_domain(define.span())
        }
        Some((define, _)) => lowerer.domain(define),
        None => lowerer.empty_domain(Span::new(file, 0, 0)),
    };
    lowerer.finish_domain(res)
}

/// Parses a problem file.
pub fn parse_problem(text: &str, file: FileId) -> Parse<Problem> {
    lowered(text, file, lower_problem)
}

fn lower_problem(tree: &SexprTree<'_>, diagnostics: Vec<Diagnostic>) -> Parse<Problem> {
    let file = tree.file();
    let mut lowerer = Lowerer::new(tree, diagnostics);
    let res = match lowerer.define() {
        Some((define, header)) if header.is_word("domain") => {
            lowerer.diag(
                Diagnostic::error(
                    Code::WrongFileKind,
                    header.span(),
                    "expected a problem file, found a domain",
                )
                .with_help("a problem starts with `(define (problem NAME) (:domain NAME) ...)`"),
            );
            lowerer.empty_problem(define.span())
        }
        Some((define, _)) => lowerer.problem(define),
        None => lowerer.empty_problem(Span::new(file, 0, 0)),
    };
    lowerer.finish_problem(res)
}

/// Parses a file that may be either; `None` when it is neither.
pub fn parse_file(text: &str, file: FileId) -> Parse<Option<PddlFile>> {
    lowered(text, file, lower_file)
}

fn lower_file(tree: &SexprTree<'_>, diagnostics: Vec<Diagnostic>) -> Parse<Option<PddlFile>> {
    let mut lowerer = Lowerer::new(tree, diagnostics);
    match lowerer.define() {
        Some((define, header)) if header.is_word("domain") => {
            let domain = lowerer.domain(define);
            let parse = lowerer.finish_domain(domain);
            Parse {
                tree: Some(PddlFile::Domain(parse.tree)),
                diagnostics: parse.diagnostics,
            }
        }
        Some((define, _)) => {
            let problem = lowerer.problem(define);
            let parse = lowerer.finish_problem(problem);
            Parse {
                tree: Some(PddlFile::Problem(parse.tree)),
                diagnostics: parse.diagnostics,
            }
        }
        None => {
            let mut diagnostics = lowerer.diagnostics;
            sort_diagnostics(&mut diagnostics);
            Parse {
                tree: None,
                diagnostics,
            }
        }
    }
}

fn sort_diagnostics(diagnostics: &mut [Diagnostic]) {
    diagnostics.sort_by_key(|it| (it.primary.span.start, it.primary.span.end));
}

/// Lowering state: diagnostics and which comments have found a home.
pub(crate) struct Lowerer<'t> {
    tree: &'t SexprTree<'t>,
    file: FileId,
    diagnostics: Vec<Diagnostic>,
    /// Comment indices sorted by owner node index (ownerless ones last).
    by_owner: Vec<u32>,
    /// Owner of `by_owner[i]`, for binary search (`u32::MAX` = none).
    owner_keys: Vec<u32>,
    claimed: Vec<bool>,
}

impl<'t> Lowerer<'t> {
    fn new(tree: &'t SexprTree<'t>, diagnostics: Vec<Diagnostic>) -> Lowerer<'t> {
        let comments = tree.comments();
        let mut by_owner: Vec<u32> = (0..comments.len() as u32).collect();
        let key = |idx: &u32| comments[*idx as usize].owner.unwrap_or(u32::MAX);
        by_owner.sort_by_key(key);
        let owner_keys = by_owner.iter().map(key).collect();
        Lowerer {
            tree,
            file: tree.file(),
            diagnostics,
            by_owner,
            owner_keys,
            claimed: vec![false; comments.len()],
        }
    }

    pub(crate) fn diag(&mut self, diagnostic: Diagnostic) {
        self.diagnostics.push(diagnostic);
    }

    /// Emits an error and returns `None`, for `return lowerer.fail(...)`.
    pub(crate) fn fail<T>(
        &mut self,
        code: Code,
        span: Span,
        message: String,
        help: &str,
    ) -> Option<T> {
        self.diag(Diagnostic::error(code, span, message).with_help(help));
        None
    }

    /// The span just before the closing `)` of `list`, for "missing" errors.
    pub(crate) fn end_of(&self, list: Sexpr<'_>) -> Span {
        let end = list.end() as usize;
        let closed = self.tree.text().as_bytes().get(end.wrapping_sub(1)) == Some(&b')');
        let at = if closed { end - 1 } else { end };
        Span::new(self.file, at, if closed { end } else { at })
    }

    /// Claims every unclaimed comment owned by `node`'s subtree. Called
    /// after the node's children have taken theirs, so each comment lands
    /// on the nearest node that has trivia.
    pub(crate) fn trivia(&mut self, node: Sexpr<'_>) -> Trivia {
        self.trivia_for(node.idx(), node.subtree_end(), node.start())
    }

    /// Like [`Lowerer::trivia`] for nodes `first..end` (several siblings),
    /// splitting at `anchor`: comments before it lead, the others trail.
    pub(crate) fn trivia_for(&mut self, first: u32, end: u32, anchor: u32) -> Trivia {
        let from = self.owner_keys.partition_point(|it| *it < first);
        let to = self.owner_keys.partition_point(|it| *it < end);
        self.claim_slots(from, to, anchor)
    }

    /// Claims the comments `by_owner[from..to]` that are still free.
    fn claim_slots(&mut self, from: usize, to: usize, anchor: u32) -> Trivia {
        let mut res = Trivia::default();
        if from == to {
            return res;
        }
        let comments = self.tree.comments();
        let mut picked: Vec<u32> = Vec::new();
        for slot in from..to {
            let comment_idx = self.by_owner[slot];
            if !self.claimed[comment_idx as usize] {
                self.claimed[comment_idx as usize] = true;
                picked.push(comment_idx);
            }
        }
        picked.sort_unstable();
        for comment_idx in picked {
            let raw = comments[comment_idx as usize];
            let comment = Comment {
                text: self.tree.text()[raw.start as usize..raw.end as usize].to_owned(),
                span: Span::new(self.file, raw.start as usize, raw.end as usize),
            };
            if raw.start < anchor {
                res.leading.push(comment);
            } else {
                res.trailing.push(comment);
            }
        }
        res
    }

    /// Gives back the comments of a node that was dropped after an error,
    /// so an enclosing node still gets them.
    pub(crate) fn release(&mut self, node: Sexpr<'_>) {
        let from = self.owner_keys.partition_point(|it| *it < node.idx());
        let to = self
            .owner_keys
            .partition_point(|it| *it < node.subtree_end());
        for slot in from..to {
            self.claimed[self.by_owner[slot] as usize] = false;
        }
    }

    /// Finds `(define (domain|problem ...) ...)` and reports anything else
    /// at top level. Returns the define list and its header keyword.
    fn define(&mut self) -> Option<(Sexpr<'t>, Sexpr<'t>)> {
        let tree = self.tree;
        let mut res = None;
        for root in tree.roots() {
            if res.is_some() {
                if root.kind() != NodeKind::Error {
                    self.diag(
                        Diagnostic::error(
                            Code::ExtraTopLevel,
                            root.span(),
                            format!(
                                "unexpected {} after `(define ...)`, expected the end of the file",
                                describe(root)
                            ),
                        )
                        .with_help("one file holds one `(define ...)`: put each domain or problem in its own file"),
                    );
                }
                continue;
            }
            if root.kind() == NodeKind::Error {
                continue;
            }
            let mut children = root.children();
            let keyword = children.next();
            let is_define = root.is_list() && keyword.is_some_and(|it| it.is_word("define"));
            if !is_define {
                self.diag(
                    Diagnostic::error(
                        Code::ExpectedDefine,
                        root.span(),
                        format!("expected `(define ...)`, found {}", describe(root)),
                    )
                    .with_help(DEFINE_HELP),
                );
                continue;
            }
            let header = children
                .next()
                .and_then(|it| it.head().map(|head| (it, head)));
            match header {
                Some((_, head)) if head.is_word("domain") || head.is_word("problem") => {
                    res = Some((root, head));
                }
                _ => {
                    let found = header
                        .map_or_else(|| children_after(root, 1), |(header, _)| describe(header));
                    let span = header.map_or_else(|| self.end_of(root), |(it, _)| it.span());
                    self.diag(
                        Diagnostic::error(
                            Code::ExpectedHeader,
                            span,
                            format!("expected `(domain NAME)` or `(problem NAME)` after `define`, found {found}"),
                        )
                        .with_help(DEFINE_HELP),
                    );
                    // This list was meant as the define; what follows it is
                    // not worth a second complaint.
                    break;
                }
            }
        }
        if res.is_none() && tree.is_empty() && !self.diagnostics.iter().any(Diagnostic::is_error) {
            let at = self.tree.text().len();
            self.diag(
                Diagnostic::error(
                    Code::ExpectedDefine,
                    Span::new(self.file, at, at),
                    "expected `(define ...)`, found the end of the file",
                )
                .with_help(DEFINE_HELP),
            );
        }
        res
    }

    fn empty_domain(&self, span: Span) -> Domain {
        Domain {
            name: Name {
                text: String::new(),
                span: Span::new(self.file, span.start as usize, span.start as usize),
            },
            requirements: Vec::new(),
            types: Vec::new(),
            constants: Vec::new(),
            predicates: Vec::new(),
            functions: Vec::new(),
            constraints: None,
            structures: Vec::new(),
            sections: Vec::new(),
            span,
            trivia: Trivia::default(),
        }
    }

    fn empty_problem(&self, span: Span) -> Problem {
        let empty_name = Name {
            text: String::new(),
            span: Span::new(self.file, span.start as usize, span.start as usize),
        };
        Problem {
            name: empty_name.clone(),
            domain: empty_name,
            requirements: Vec::new(),
            objects: Vec::new(),
            init: Vec::new(),
            goal: None,
            constraints: None,
            metric: None,
            sections: Vec::new(),
            span,
            trivia: Trivia::default(),
        }
    }

    /// Comments nobody claimed go to the file's root trivia.
    fn leftover_trivia(&mut self, anchor: u32) -> Trivia {
        self.claim_slots(0, self.by_owner.len(), anchor)
    }

    fn finish_domain(mut self, mut domain: Domain) -> Parse<Domain> {
        let rest = self.leftover_trivia(domain.span.start);
        merge_trivia(&mut domain.trivia, rest);
        sort_diagnostics(&mut self.diagnostics);
        Parse {
            tree: domain,
            diagnostics: self.diagnostics,
        }
    }

    fn finish_problem(mut self, mut problem: Problem) -> Parse<Problem> {
        let rest = self.leftover_trivia(problem.span.start);
        merge_trivia(&mut problem.trivia, rest);
        sort_diagnostics(&mut self.diagnostics);
        Parse {
            tree: problem,
            diagnostics: self.diagnostics,
        }
    }

    // Leaf helpers shared by all sections.

    /// A name atom (not a variable, keyword or number).
    pub(crate) fn name(
        &mut self,
        node: Option<Sexpr<'_>>,
        what: &str,
        help: &str,
        parent: Sexpr<'_>,
    ) -> Option<Name> {
        match node {
            Some(it) if it.atom_kind() == Some(AtomKind::Name) => Some(self.to_name(it)),
            Some(it) => self.fail(
                Code::ExpectedName,
                it.span(),
                format!("expected {what}, found {}", describe(it)),
                help,
            ),
            None => self.fail(
                Code::ExpectedName,
                self.end_of(parent),
                format!("expected {what}, found `)`"),
                help,
            ),
        }
    }

    pub(crate) fn to_name(&self, node: Sexpr<'_>) -> Name {
        Name {
            text: node.text().to_owned(),
            span: node.span(),
        }
    }

    pub(crate) fn to_number(&self, node: Sexpr<'_>) -> Number {
        Number {
            value: crate::sexpr::lex_number(node.text()).unwrap_or(f64::NAN),
            lexeme: node.text().to_owned(),
            span: node.span(),
        }
    }

    /// A term: an object name or a `?variable`.
    pub(crate) fn term(&mut self, node: Sexpr<'_>, help: &str) -> Option<Term> {
        match node.atom_kind() {
            Some(AtomKind::Name) => Some(Term::Name(self.to_name(node))),
            Some(AtomKind::Variable) => Some(Term::Variable(self.to_name(node))),
            _ => self.fail(
                Code::ExpectedTerm,
                node.span(),
                format!(
                    "expected an object name or a `?variable`, found {}",
                    describe(node)
                ),
                help,
            ),
        }
    }

    /// All children as terms; `None` if any is not one (each reported).
    pub(crate) fn terms<'a>(
        &mut self,
        nodes: impl Iterator<Item = Sexpr<'a>>,
        help: &str,
    ) -> Option<Vec<Term>> {
        let mut res = Vec::new();
        let mut ok = true;
        for node in nodes {
            match self.term(node, help) {
                Some(term) => res.push(term),
                None => ok = false,
            }
        }
        ok.then_some(res)
    }
}

pub(crate) const DEFINE_HELP: &str =
    "a file starts with `(define (domain NAME) ...)` or `(define (problem NAME) (:domain NAME) ...)`";

fn merge_trivia(into: &mut Trivia, extra: Trivia) {
    if extra.is_empty() {
        return;
    }
    into.leading.extend(extra.leading);
    into.trailing.extend(extra.trailing);
    into.leading.sort_by_key(|it| it.span.start);
    into.trailing.sort_by_key(|it| it.span.start);
}

/// How a node is named in "found ..." messages: `(` for a list (the place
/// a list was not expected), the atom text in backticks otherwise.
pub(crate) fn describe(node: Sexpr<'_>) -> String {
    match node.kind() {
        NodeKind::List | NodeKind::Error => "`(`".to_owned(),
        NodeKind::Atom(_) => {
            let text = node.text();
            if text.chars().count() > 40 {
                let short: String = text.chars().take(40).collect();
                format!("`{short}...`")
            } else {
                format!("`{text}`")
            }
        }
    }
}

/// "found" text for the child at `idx` of `list`, or `)` when missing.
pub(crate) fn children_after(list: Sexpr<'_>, idx: usize) -> String {
    list.children()
        .nth(idx)
        .map_or_else(|| "`)`".to_owned(), describe)
}

/// Describes an optional node, `)` when absent.
pub(crate) fn describe_opt(node: Option<Sexpr<'_>>) -> String {
    node.map_or_else(|| "`)`".to_owned(), describe)
}
