//! Edits on parsed files, written back canonically or span-preserving.
//!
//! A [`DomainEdit`] or [`ProblemEdit`] holds the original source text and
//! its tree. Every operation changes the tree (new nodes get
//! [`Span::SYNTHETIC`]) and records a [`TextEdit`] on the original text.
//! The result can be written two ways:
//!
//! - [`DomainEdit::to_canonical`]: the canonical printer on the edited tree.
//! - [`DomainEdit::to_preserving`]: the original text with only the edited
//!   ranges replaced, so a reviewer's diff shows just the change. Inserted
//!   conjuncts and init elements copy the separator (line break and
//!   indentation) their neighbours use.
//!
//! Both reparse to the edited tree (ignoring spans).
//!
//! ```
//! use pddl_parse::edit::{self, ProblemEdit};
//!
//! let text = "(define (problem p) (:domain d)\n  (:objects grp - gripper)\n  (:init\n    (= (maxdis grp) 27) ; measured\n    (free grp))\n  (:goal (free grp)))\n";
//! let mut problem = ProblemEdit::parse(text).unwrap();
//! problem.set_init_fluent("maxdis", &["grp"], 23.0).unwrap();
//! assert_eq!(problem.to_preserving(), text.replace("27", "23"));
//! ```
//!
//! # Addressing nodes in a precondition
//!
//! A [`NodePath`] is a list of child indices from the precondition's root:
//! the conjuncts of `and`/`or`, the body of `not`/`exists`/`forall`/timed
//! goals, `0`/`1` for the two sides of `imply` and of a comparison, the
//! operands of an arithmetic expression. [`DomainEdit::find_in_precondition`]
//! finds paths with a predicate over [`NodeRef`]; [`gd`] and [`num_expr`]
//! parse templates to compare against or to insert.
//!
//! # Limitations
//!
//! - A replaced node keeps the comments written around it; the replacement's
//!   own outer comments are dropped.
//! - Editing inside a node that an earlier edit created (or replacing the
//!   last conjunct and then appending one) re-prints the nearest enclosing
//!   node that still has source text, canonically. In the worst case (a
//!   precondition created by [`DomainEdit::add_precondition`] and edited
//!   again) that is the whole action, or for a problem without `:init`,
//!   the whole problem.
//! - A precondition created where there was none drops the outer comments
//!   of the goal given.
//! - The spans of the tree must point into the source text given.

use std::collections::HashMap;
use std::fmt;
use std::ops::Range;

use crate::ast::*;
use crate::print::{print_at, Placement, Printable};
use crate::span::{FileId, Span};
use crate::visit;

/// What can go wrong when editing.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum EditError {
    /// The source text does not parse cleanly.
    #[error("the source has {count} parse error(s), the first: {first}")]
    Parse {
        /// How many errors.
        count: usize,
        /// The first error's message.
        first: String,
    },
    /// No action, process or event has this name.
    #[error("no action named `{0}`")]
    NoSuchAction(String),
    /// The action has no `:precondition`.
    #[error("action `{0}` has no precondition")]
    NoPrecondition(String),
    /// No `:init` element assigns this fluent.
    #[error("no initial value for `{0}` in `:init`")]
    NoSuchFluent(String),
    /// `:init` already assigns this fluent.
    #[error("`:init` already assigns `{0}`")]
    DuplicateFluent(String),
    /// The path leads nowhere.
    #[error("no node at path {path} in the precondition of `{action}`")]
    NoSuchPath {
        /// The action.
        action: String,
        /// The path.
        path: NodePath,
    },
    /// The path leads to a node of the other kind.
    #[error("the node at path {path} in `{action}` is not a {expected}")]
    WrongNodeKind {
        /// The action.
        action: String,
        /// The path.
        path: NodePath,
        /// What the operation needs: `goal` or `numeric expression`.
        expected: &'static str,
    },
    /// No node satisfies the predicate.
    #[error("no matching node in the precondition of `{0}`")]
    NodeNotFound(String),
    /// A snippet given to [`gd`] or [`num_expr`] does not parse.
    #[error("cannot read `{text}` as a {what}")]
    BadSnippet {
        /// The snippet.
        text: String,
        /// What it should have been.
        what: &'static str,
    },
}

/// One replacement in the original text. An empty range is an insertion.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct TextEdit {
    /// Byte range of the original text.
    pub range: Range<usize>,
    /// What replaces it.
    pub(crate) replacement: String,
    /// Marks the one insertion that holds a container's appended children,
    /// so it can be regenerated.
    tag: Option<usize>,
}

/// A path of child indices from a precondition's root (see the module
/// docs). The empty path is the precondition itself.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct NodePath(pub Vec<usize>);

impl fmt::Display for NodePath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[")?;
        for (idx, step) in self.0.iter().enumerate() {
            if idx > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{step}")?;
        }
        write!(f, "]")
    }
}

/// A node in a precondition: a goal or a numeric expression.
#[derive(Clone, Copy, Debug)]
pub enum NodeRef<'a> {
    /// A goal description.
    Gd(&'a Gd),
    /// A numeric expression (inside a comparison).
    NumExpr(&'a NumExpr),
}

impl<'a> NodeRef<'a> {
    /// The node's span.
    pub fn span(self) -> Span {
        match self {
            NodeRef::Gd(gd) => gd.span,
            NodeRef::NumExpr(expr) => expr.span,
        }
    }

    /// Whether this is the goal `template`, ignoring spans, comments, the
    /// case of names and the spelling of numbers.
    pub fn is_gd(self, template: &Gd) -> bool {
        match self {
            NodeRef::Gd(gd) => same_for_matching(gd, template),
            NodeRef::NumExpr(_) => false,
        }
    }

    /// Whether this is a number literal of value `value`.
    pub fn is_number(self, value: f64) -> bool {
        matches!(self, NodeRef::NumExpr(NumExpr { kind: NumExprKind::Number(number), .. }) if number.value == value)
    }

    /// Whether this is an application of fluent `function` (any arguments).
    pub fn is_fluent(self, function: &str) -> bool {
        matches!(self, NodeRef::NumExpr(NumExpr { kind: NumExprKind::Fluent(fluent), .. }) if fluent.function.is(function))
    }

    fn child(self, idx: usize) -> Option<NodeRef<'a>> {
        match self {
            NodeRef::Gd(gd) => match &gd.kind {
                GdKind::Atom(_) => None,
                GdKind::Not(inner)
                | GdKind::Timed(_, inner)
                | GdKind::Exists(_, inner)
                | GdKind::Forall(_, inner)
                | GdKind::Preference(_, inner) => (idx == 0).then_some(NodeRef::Gd(inner)),
                GdKind::And(parts) | GdKind::Or(parts) | GdKind::Modal(_, _, parts) => {
                    parts.get(idx).map(NodeRef::Gd)
                }
                GdKind::Imply(condition, consequence) => match idx {
                    0 => Some(NodeRef::Gd(condition)),
                    1 => Some(NodeRef::Gd(consequence)),
                    _ => None,
                },
                GdKind::Compare(_, lhs, rhs) => match idx {
                    0 => Some(NodeRef::NumExpr(lhs)),
                    1 => Some(NodeRef::NumExpr(rhs)),
                    _ => None,
                },
            },
            NodeRef::NumExpr(expr) => match &expr.kind {
                NumExprKind::Op(_, operands) => operands.get(idx).map(NodeRef::NumExpr),
                NumExprKind::Neg(operand) => (idx == 0).then_some(NodeRef::NumExpr(operand)),
                _ => None,
            },
        }
    }

    fn n_children(self) -> usize {
        (0..).take_while(|idx| self.child(*idx).is_some()).count()
    }

    fn printable(self) -> Printable<'a> {
        match self {
            NodeRef::Gd(gd) => Printable::Gd(gd),
            NodeRef::NumExpr(expr) => Printable::NumExpr(expr),
        }
    }
}

enum NodeMut<'a> {
    Gd(&'a mut Gd),
    NumExpr(&'a mut NumExpr),
}

impl<'a> NodeMut<'a> {
    fn child(self, idx: usize) -> Option<NodeMut<'a>> {
        match self {
            NodeMut::Gd(gd) => match &mut gd.kind {
                GdKind::Atom(_) => None,
                GdKind::Not(inner)
                | GdKind::Timed(_, inner)
                | GdKind::Exists(_, inner)
                | GdKind::Forall(_, inner)
                | GdKind::Preference(_, inner) => (idx == 0).then_some(NodeMut::Gd(inner)),
                GdKind::And(parts) | GdKind::Or(parts) | GdKind::Modal(_, _, parts) => {
                    parts.get_mut(idx).map(NodeMut::Gd)
                }
                GdKind::Imply(condition, consequence) => match idx {
                    0 => Some(NodeMut::Gd(condition)),
                    1 => Some(NodeMut::Gd(consequence)),
                    _ => None,
                },
                GdKind::Compare(_, lhs, rhs) => match idx {
                    0 => Some(NodeMut::NumExpr(lhs)),
                    1 => Some(NodeMut::NumExpr(rhs)),
                    _ => None,
                },
            },
            NodeMut::NumExpr(expr) => match &mut expr.kind {
                NumExprKind::Op(_, operands) => operands.get_mut(idx).map(NodeMut::NumExpr),
                NumExprKind::Neg(operand) => (idx == 0).then_some(NodeMut::NumExpr(operand)),
                _ => None,
            },
        }
    }
}

fn node_at<'a>(root: &'a Gd, path: &[usize]) -> Option<NodeRef<'a>> {
    path.iter()
        .try_fold(NodeRef::Gd(root), |node, idx| node.child(*idx))
}

fn node_at_mut<'a>(root: &'a mut Gd, path: &[usize]) -> Option<NodeMut<'a>> {
    path.iter()
        .try_fold(NodeMut::Gd(root), |node, idx| node.child(*idx))
}

fn same_for_matching<T: visit::Walk + Clone + PartialEq>(a: &T, b: &T) -> bool {
    let (mut a, mut b) = (a.clone(), b.clone());
    visit::normalize_for_matching(&mut a);
    visit::normalize_for_matching(&mut b);
    a == b
}

/// Parses a goal description snippet such as `(<= (dist_to ?a ?b) 23)`,
/// for inserting or as a template. Its spans are synthetic.
pub fn gd(text: &str) -> Result<Gd, EditError> {
    let wrapped = format!(
        "(define (domain snippet) (:action snippet :parameters () :precondition {text}\n))"
    );
    let parse = crate::parse_domain(&wrapped, FileId(0));
    let bad = || EditError::BadSnippet {
        text: text.to_string(),
        what: "goal description",
    };
    if parse.has_errors() {
        return Err(bad());
    }
    let mut res = parse
        .tree
        .action("snippet")
        .and_then(|action| action.precondition.clone())
        .ok_or_else(bad)?;
    visit::make_synthetic(&mut res);
    Ok(res)
}

/// Parses a numeric expression snippet such as `(+ (dist_to ?a ?b) 2)`.
/// Its spans are synthetic.
pub fn num_expr(text: &str) -> Result<NumExpr, EditError> {
    let wrapped = format!(
        "(define (domain snippet) (:action snippet :parameters () :effect (increase (snippet) {text}\n)))"
    );
    let parse = crate::parse_domain(&wrapped, FileId(0));
    let bad = || EditError::BadSnippet {
        text: text.to_string(),
        what: "numeric expression",
    };
    if parse.has_errors() {
        return Err(bad());
    }
    let effect = parse
        .tree
        .action("snippet")
        .and_then(|action| action.effect.clone())
        .ok_or_else(bad)?;
    let EffectKind::Assign(_, _, mut res) = effect.kind else {
        return Err(bad());
    };
    visit::make_synthetic(&mut res);
    Ok(res)
}

/// A synthetic number expression.
pub fn number(value: f64) -> NumExpr {
    NumExpr {
        kind: NumExprKind::Number(Number::synthetic(value)),
        span: Span::SYNTHETIC,
    }
}

/// A synthetic ground atom `(predicate args...)`.
pub fn ground_atom(predicate: &str, args: &[&str]) -> Atom {
    Atom {
        predicate: Name::synthetic(predicate),
        args: args
            .iter()
            .map(|it| Term::Name(Name::synthetic(*it)))
            .collect(),
        span: Span::SYNTHETIC,
    }
}

fn ground_fluent(function: &str, args: &[&str]) -> FluentTerm {
    let atom = ground_atom(function, args);
    FluentTerm {
        function: atom.predicate,
        args: atom.args,
        span: Span::SYNTHETIC,
    }
}

fn fluent_label(function: &str, args: &[&str]) -> String {
    let mut res = format!("({function}");
    for arg in args {
        res.push(' ');
        res.push_str(arg);
    }
    res.push(')');
    res
}

fn parse_error<T>(parse: &crate::Parse<T>) -> Option<EditError> {
    let mut errors = parse.diagnostics.iter().filter(|it| it.is_error());
    let first = errors.next()?;
    Some(EditError::Parse {
        count: 1 + errors.count(),
        first: first.message.clone(),
    })
}

// ---------------------------------------------------------------------
// Text edits on the original source.

/// The original text and the edits recorded on it.
#[derive(Clone, Debug)]
struct Recorder {
    source: String,
    edits: Vec<TextEdit>,
}

impl Recorder {
    /// Whether `range` lies inside an edit that replaces more than it (so
    /// the text to change is not in the output as written).
    fn is_covered(&self, range: &Range<usize>) -> bool {
        self.edits.iter().any(|edit| {
            let edit = &edit.range;
            if edit.is_empty() {
                // An insertion inside `range` is not a conflict: it belongs to
                // the node being replaced and is replaced with it.
                return false;
            }
            if range.is_empty() {
                return edit.start < range.start && range.start < edit.end;
            }
            let overlaps = edit.start < range.end && range.start < edit.end;
            overlaps && *edit != *range && !(range.start <= edit.start && edit.end <= range.end)
        })
    }

    /// Replaces `range`, dropping the edits inside it (the new text renders
    /// the node with them).
    fn replace(&mut self, range: Range<usize>, replacement: String) {
        self.edits.retain(|edit| {
            let inside = range.start <= edit.range.start && edit.range.end <= range.end;
            let at_boundary = edit.range.is_empty()
                && (edit.range.start == range.start || edit.range.start == range.end);
            !inside || at_boundary
        });
        self.edits.push(TextEdit {
            range,
            replacement,
            tag: None,
        });
    }

    /// Replaces `range`, dropping every edit inside it including insertions
    /// at its ends.
    fn replace_closed(&mut self, range: Range<usize>, replacement: String) {
        self.edits
            .retain(|edit| !(range.start <= edit.range.start && edit.range.end <= range.end));
        self.edits.push(TextEdit {
            range,
            replacement,
            tag: None,
        });
    }

    fn insert(&mut self, offset: usize, text: String) {
        self.edits.push(TextEdit {
            range: offset..offset,
            replacement: text,
            tag: None,
        });
    }

    /// Whether the insertion tagged `tag` still exists (a later, larger
    /// replacement may have swallowed it).
    fn has_tag(&self, tag: usize) -> bool {
        self.edits.iter().any(|it| it.tag == Some(tag))
    }

    /// Sets the text of the insertion tagged `tag`, creating it at `offset`.
    fn set_tagged_insert(&mut self, tag: usize, offset: usize, text: String) {
        match self.edits.iter_mut().find(|it| it.tag == Some(tag)) {
            Some(edit) => edit.replacement = text,
            None => self.edits.push(TextEdit {
                range: offset..offset,
                replacement: text,
                tag: Some(tag),
            }),
        }
    }

    fn apply(&self) -> String {
        let mut edits: Vec<&TextEdit> = self.edits.iter().collect();
        // Stable: insertions at one offset keep the order they were made in.
        edits.sort_by_key(|edit| (edit.range.start, edit.range.end));
        let mut res = String::with_capacity(self.source.len());
        let mut cursor = 0;
        for edit in edits {
            let start = self.clamp(edit.range.start).max(cursor);
            res.push_str(&self.source[cursor..start]);
            res.push_str(&edit.replacement);
            cursor = cursor.max(self.clamp(edit.range.end));
        }
        res.push_str(&self.source[cursor..]);
        res
    }

    /// `offset` moved into the text and onto a character boundary, so that
    /// a tree whose spans do not belong to this text cannot cause a panic.
    fn clamp(&self, offset: usize) -> usize {
        let mut offset = offset.min(self.source.len());
        while !self.source.is_char_boundary(offset) {
            offset -= 1;
        }
        offset
    }

    /// Column and line indentation of `offset` in the original text.
    fn placement(&self, offset: usize) -> Placement {
        let offset = self.clamp(offset);
        let line_start = self.line_start(offset);
        Placement {
            column: self.source[line_start..offset].chars().count(),
            line_indent: self.indent_of_line(offset).chars().count(),
        }
    }

    fn line_start(&self, offset: usize) -> usize {
        let offset = self.clamp(offset);
        self.source[..offset].rfind('\n').map_or(0, |idx| idx + 1)
    }

    /// The whitespace that starts the line holding `offset`.
    fn indent_of_line(&self, offset: usize) -> &str {
        let line_start = self.line_start(offset);
        let rest = &self.source[line_start..];
        let n_ws = rest.len() - rest.trim_start_matches([' ', '\t']).len();
        &rest[..n_ws]
    }

    /// The start of the whitespace run that ends at `offset`.
    fn whitespace_start(&self, offset: usize) -> usize {
        let offset = self.clamp(offset);
        self.source[..offset].trim_end().len()
    }

    /// The separator to put before a new last child: the one used between
    /// the last two children, or after the list's head when there is one
    /// child. A trailing comment on the last child forces a line break.
    fn separator(&self, children: &[Range<usize>], last_has_trailing: bool) -> String {
        let last = &children[children.len() - 1];
        let gap_start = match children.len() {
            1 => self.whitespace_start(last.start),
            n => children[n - 2].end,
        };
        let gap_end = self.clamp(last.start);
        let gap = &self.source[self.clamp(gap_start).min(gap_end)..gap_end];
        if gap.contains('\n') || last_has_trailing {
            format!("\n{}", self.indent_of_line(last.start))
        } else {
            " ".to_string()
        }
    }
}

/// A node's range extended over its comments.
fn extent(span: Span, trivia: &Trivia) -> Range<usize> {
    let mut range = span.range();
    for comment in trivia.leading.iter().chain(&trivia.trailing) {
        if !comment.span.is_synthetic() {
            range.start = range.start.min(comment.span.start as usize);
            range.end = range.end.max(comment.span.end as usize);
        }
    }
    range
}

/// Children appended after the last child that has source text. They
/// live in one tagged insertion at `offset`, regenerated from the tree
/// whenever they change, so appending many keeps their order and the
/// neighbours' layout.
#[derive(Clone, Debug)]
struct Appended {
    /// Where the insertion goes: the end of the last original child.
    offset: usize,
    /// What separates children, copied from the original neighbours.
    separator: String,
    /// Index of the first appended child.
    first: usize,
    /// Start of the container, for the indentation of a closing line.
    container_start: usize,
}

impl Appended {
    /// Starts appending after `children` (ranges of the original children
    /// with their comments, at least one) of a container starting at
    /// `container_start`; `n_children` is how many the container has.
    fn new(
        recorder: &Recorder,
        children: &[Range<usize>],
        last_has_trailing: bool,
        n_children: usize,
        container_start: usize,
    ) -> Appended {
        Appended {
            offset: children[children.len() - 1].end,
            separator: recorder.separator(children, last_has_trailing),
            first: n_children,
            container_start,
        }
    }

    /// The text for `children` (each with its comments): separator, child
    /// printed at its place, and a line break after a trailing comment so
    /// that no closing parenthesis or sibling is commented out.
    fn text(&self, recorder: &Recorder, children: &[(Printable<'_>, &Trivia)]) -> String {
        let container_indent = recorder.indent_of_line(self.container_start);
        let line_separator = if self.separator.contains('\n') {
            self.separator.clone()
        } else {
            format!("\n{container_indent}  ")
        };
        let base = recorder.placement(self.offset);
        let mut res = String::new();
        let mut after_comment = false;
        for (child, trivia) in children {
            let separator = if after_comment || !trivia.leading.is_empty() {
                &line_separator
            } else {
                &self.separator
            };
            res.push_str(separator);
            let placement = match res.rfind('\n') {
                Some(idx) => {
                    let last_line = &res[idx + 1..];
                    let indent = last_line.len() - last_line.trim_start().len();
                    Placement {
                        column: last_line.chars().count(),
                        line_indent: indent,
                    }
                }
                None => Placement {
                    column: base.column + res.chars().count(),
                    line_indent: base.line_indent,
                },
            };
            res.push_str(&print_at(*child, placement, true));
            after_comment = !trivia.trailing.is_empty();
        }
        if after_comment {
            res.push('\n');
            res.push_str(container_indent);
        }
        res
    }
}

// ---------------------------------------------------------------------
// Domains.

/// An editable domain: the original text, the tree and the edits so far.
#[derive(Clone, Debug)]
pub struct DomainEdit {
    tree: Domain,
    recorder: Recorder,
    /// Original text range of preconditions that an edit wrapped in a new
    /// `(and ...)`, per structure index: re-printing the precondition
    /// replaces exactly this range.
    wrapped: HashMap<usize, Range<usize>>,
    /// Conjuncts appended to a precondition `and`, per structure index (also
    /// the tag of their insertion).
    appended: HashMap<usize, Appended>,
}

impl DomainEdit {
    /// An editor over `tree`, whose spans point into `source`.
    pub fn new(source: impl Into<String>, tree: Domain) -> DomainEdit {
        DomainEdit {
            tree,
            recorder: Recorder {
                source: source.into(),
                edits: Vec::new(),
            },
            wrapped: HashMap::new(),
            appended: HashMap::new(),
        }
    }

    /// Parses `source`; fails when it has parse errors.
    pub fn parse(source: impl Into<String>) -> Result<DomainEdit, EditError> {
        let source = source.into();
        let parse = crate::parse_domain(&source, FileId(0));
        if let Some(error) = parse_error(&parse) {
            return Err(error);
        }
        Ok(DomainEdit::new(source, parse.tree))
    }

    /// The edited tree.
    pub fn tree(&self) -> &Domain {
        &self.tree
    }

    /// The original text.
    pub fn source(&self) -> &str {
        &self.recorder.source
    }

    /// The edited tree, printed canonically.
    pub fn to_canonical(&self) -> String {
        crate::print_domain(&self.tree)
    }

    /// The original text with only the edited ranges replaced.
    pub fn to_preserving(&self) -> String {
        self.recorder.apply()
    }

    /// The precondition of `action`, if it has one.
    pub fn precondition(&self, action: &str) -> Result<Option<&Gd>, EditError> {
        let idx = self.action_idx(action)?;
        Ok(self.action(idx).precondition.as_ref())
    }

    /// The node at `path` in the precondition of `action`.
    pub fn node(&self, action: &str, path: &NodePath) -> Result<NodeRef<'_>, EditError> {
        let root = self.precondition_of(action)?;
        node_at(root, &path.0).ok_or_else(|| EditError::NoSuchPath {
            action: action.to_string(),
            path: path.clone(),
        })
    }

    /// The path of the first node (pre-order) in the precondition of
    /// `action` for which `matches` holds.
    pub fn find_in_precondition(
        &self,
        action: &str,
        matches: impl FnMut(NodeRef<'_>) -> bool,
    ) -> Result<NodePath, EditError> {
        self.find_all_in_precondition(action, matches)?
            .into_iter()
            .next()
            .ok_or_else(|| EditError::NodeNotFound(action.to_string()))
    }

    /// The paths of every node (pre-order) in the precondition of `action`
    /// for which `matches` holds.
    pub(crate) fn find_all_in_precondition(
        &self,
        action: &str,
        mut matches: impl FnMut(NodeRef<'_>) -> bool,
    ) -> Result<Vec<NodePath>, EditError> {
        fn walk(
            node: NodeRef<'_>,
            path: &mut Vec<usize>,
            matches: &mut dyn FnMut(NodeRef<'_>) -> bool,
            res: &mut Vec<NodePath>,
        ) {
            if matches(node) {
                res.push(NodePath(path.clone()));
            }
            for idx in 0..node.n_children() {
                if let Some(child) = node.child(idx) {
                    path.push(idx);
                    walk(child, path, matches, res);
                    path.pop();
                }
            }
        }
        let root = self.precondition_of(action)?;
        let mut res = Vec::new();
        walk(NodeRef::Gd(root), &mut Vec::new(), &mut matches, &mut res);
        Ok(res)
    }

    /// Replaces the numeric expression at `path` (a number, a fluent, an
    /// arithmetic expression) in the precondition of `action`.
    pub fn replace_num_expr(
        &mut self,
        action: &str,
        path: &NodePath,
        mut expr: NumExpr,
    ) -> Result<(), EditError> {
        let idx = self.action_idx(action)?;
        let root = self.precondition_mut(idx, action)?;
        match node_at_mut(root, &path.0) {
            Some(NodeMut::NumExpr(target)) => {
                visit::make_synthetic(&mut expr);
                let old = std::mem::replace(target, expr);
                self.record_replacement(idx, &path.0, old.span);
                Ok(())
            }
            Some(NodeMut::Gd(_)) => Err(EditError::WrongNodeKind {
                action: action.to_string(),
                path: path.clone(),
                expected: "numeric expression",
            }),
            None => Err(EditError::NoSuchPath {
                action: action.to_string(),
                path: path.clone(),
            }),
        }
    }

    /// Replaces the expression at `path` with the number `value`.
    pub fn set_number(
        &mut self,
        action: &str,
        path: &NodePath,
        value: f64,
    ) -> Result<(), EditError> {
        self.replace_num_expr(action, path, number(value))
    }

    /// Replaces the goal at `path` in the precondition of `action`. The
    /// comments around the old goal stay (see the module limitations).
    pub fn replace_gd(
        &mut self,
        action: &str,
        path: &NodePath,
        mut gd: Gd,
    ) -> Result<(), EditError> {
        let idx = self.action_idx(action)?;
        let root = self.precondition_mut(idx, action)?;
        match node_at_mut(root, &path.0) {
            Some(NodeMut::Gd(target)) => {
                visit::make_synthetic(&mut gd);
                gd.trivia = std::mem::take(&mut target.trivia);
                let old = std::mem::replace(target, gd);
                self.record_replacement(idx, &path.0, old.span);
                Ok(())
            }
            Some(NodeMut::NumExpr(_)) => Err(EditError::WrongNodeKind {
                action: action.to_string(),
                path: path.clone(),
                expected: "goal",
            }),
            None => Err(EditError::NoSuchPath {
                action: action.to_string(),
                path: path.clone(),
            }),
        }
    }

    /// Adds `conjunct` at the end of the precondition of `action`: appended
    /// to an `and`, otherwise the precondition is wrapped in a new `(and ...)`;
    /// a missing `:precondition` is created.
    pub fn add_precondition(&mut self, action: &str, mut conjunct: Gd) -> Result<(), EditError> {
        let idx = self.action_idx(action)?;
        visit::make_synthetic(&mut conjunct);
        let action_ref = self.action(idx);
        match &action_ref.precondition {
            None => self.create_precondition(idx, conjunct),
            Some(Gd {
                kind: GdKind::And(_),
                ..
            }) => self.append_conjunct(idx, conjunct),
            Some(_) => self.wrap_precondition(idx, conjunct),
        }
        Ok(())
    }

    /// Removes the first top-level conjunct of the precondition of `action`
    /// for which `matches` holds and returns it. A precondition that is not
    /// an `and` counts as one conjunct; removing it leaves `(and)`.
    pub fn remove_precondition(
        &mut self,
        action: &str,
        mut matches: impl FnMut(&Gd) -> bool,
    ) -> Result<Gd, EditError> {
        let idx = self.action_idx(action)?;
        let root = self.precondition_of(action)?;
        let GdKind::And(parts) = &root.kind else {
            if !matches(root) {
                return Err(EditError::NodeNotFound(action.to_string()));
            }
            let root = self.precondition_mut(idx, action)?;
            let empty = Gd {
                kind: GdKind::And(Vec::new()),
                span: Span::SYNTHETIC,
                trivia: std::mem::take(&mut root.trivia),
            };
            let res = std::mem::replace(root, empty);
            self.record_change(idx, &[]);
            return Ok(res);
        };
        let position = parts
            .iter()
            .position(&mut matches)
            .ok_or_else(|| EditError::NodeNotFound(action.to_string()))?;
        let record = self.appended_record(idx);
        if record.as_ref().is_some_and(|it| position >= it.first) {
            let root = self.precondition_mut(idx, action)?;
            let GdKind::And(parts) = &mut root.kind else {
                unreachable!("checked above that the precondition is an and")
            };
            let res = parts.remove(position);
            self.regenerate_appended(idx);
            return Ok(res);
        }
        let removed = &parts[position];
        // The removed text runs from the end of the previous token to the end
        // of the conjunct's comments, so no blank line is left behind.
        let removal = (!root.span.is_synthetic() && !removed.span.is_synthetic())
            .then(|| {
                let range = extent(removed.span, &removed.trivia);
                self.recorder.whitespace_start(range.start)..range.end
            })
            .filter(|range| !self.recorder.is_covered(range));
        let root = self.precondition_mut(idx, action)?;
        let GdKind::And(parts) = &mut root.kind else {
            unreachable!("checked above that the precondition is an and")
        };
        let res = parts.remove(position);
        match removal {
            Some(range) => {
                self.recorder.replace(range, String::new());
                if let Some(record) = self.appended.get_mut(&idx) {
                    record.first -= 1;
                }
            }
            None => self.record_change(idx, &[]),
        }
        Ok(res)
    }

    fn action_idx(&self, name: &str) -> Result<usize, EditError> {
        self.tree
            .structures
            .iter()
            .position(|it| matches!(it, Structure::Action(action) if action.name.is(name)))
            .ok_or_else(|| EditError::NoSuchAction(name.to_string()))
    }

    fn action(&self, idx: usize) -> &Action {
        match &self.tree.structures[idx] {
            Structure::Action(action) => action,
            _ => unreachable!("action_idx only returns actions"),
        }
    }

    fn action_mut(&mut self, idx: usize) -> &mut Action {
        match &mut self.tree.structures[idx] {
            Structure::Action(action) => action,
            _ => unreachable!("action_idx only returns actions"),
        }
    }

    fn precondition_of(&self, action: &str) -> Result<&Gd, EditError> {
        let idx = self.action_idx(action)?;
        self.action(idx)
            .precondition
            .as_ref()
            .ok_or_else(|| EditError::NoPrecondition(action.to_string()))
    }

    fn precondition_mut(&mut self, idx: usize, action: &str) -> Result<&mut Gd, EditError> {
        self.action_mut(idx)
            .precondition
            .as_mut()
            .ok_or_else(|| EditError::NoPrecondition(action.to_string()))
    }

    /// Records that the node at `path` in the precondition of structure `idx`
    /// changed: re-prints the deepest node on the path that still has source
    /// text not covered by another edit, else the wrapped precondition's
    /// range, else the whole action.
    fn record_change(&mut self, idx: usize, path: &[usize]) {
        if let (Some(record), Some(top)) = (self.appended_record(idx), path.first()) {
            if *top >= record.first {
                self.regenerate_appended(idx);
                return;
            }
        }
        let action = self.action(idx);
        let root = action
            .precondition
            .as_ref()
            .expect("record_change is called after editing an existing precondition");
        for depth in (0..=path.len()).rev() {
            let Some(node) = node_at(root, &path[..depth]) else {
                continue;
            };
            let span = node.span();
            if span.is_synthetic() || self.recorder.is_covered(&span.range()) {
                continue;
            }
            let text = print_at(
                node.printable(),
                self.recorder.placement(span.range().start),
                false,
            );
            self.recorder.replace(span.range(), text);
            return;
        }
        if let Some(range) = self.wrapped.get(&idx).cloned() {
            let text = print_at(
                Printable::Gd(root),
                self.recorder.placement(range.start),
                false,
            );
            self.recorder.replace_closed(range, text);
            return;
        }
        self.reprint_structure(idx);
    }

    /// Records that the node at `path` replaced one that spanned
    /// `old_span`: the new node's text goes exactly where the old one was.
    fn record_replacement(&mut self, idx: usize, path: &[usize], old_span: Span) {
        let in_appended = self
            .appended_record(idx)
            .zip(path.first())
            .is_some_and(|(record, top)| *top >= record.first);
        let range = old_span.range();
        if in_appended || old_span.is_synthetic() || self.recorder.is_covered(&range) {
            self.record_change(idx, path);
            return;
        }
        let root = self.action(idx).precondition.as_ref().expect("just edited");
        let node = node_at(root, path).expect("the path was just edited");
        let text = print_at(
            node.printable(),
            self.recorder.placement(range.start),
            false,
        );
        self.recorder.replace(range, text);
    }

    fn reprint_structure(&mut self, idx: usize) {
        let structure = &self.tree.structures[idx];
        let range = structure.span().range();
        let text = print_at(
            Printable::Structure(structure),
            self.recorder.placement(range.start),
            false,
        );
        self.recorder.replace_closed(range, text);
    }

    fn create_precondition(&mut self, idx: usize, mut conjunct: Gd) {
        // Comments before the new goal would land on the `:precondition`
        // line; a created precondition has none (see the limitations).
        conjunct.trivia = Trivia::default();
        let action = self.action_mut(idx);
        action.precondition = Some(conjunct);
        let action = self.action(idx);
        let keyword_start = action
            .effect
            .as_ref()
            .filter(|it| !it.span.is_synthetic())
            .and_then(|effect| {
                let start = extent(effect.span, &effect.trivia).start;
                let before = self.recorder.whitespace_start(start);
                let keyword_start = before.checked_sub(":effect".len())?;
                let keyword = self.recorder.source.get(keyword_start..before)?;
                keyword
                    .eq_ignore_ascii_case(":effect")
                    .then_some(keyword_start)
            });
        match keyword_start {
            Some(keyword_start) if !action.span.is_synthetic() => {
                let separator_start = self.recorder.whitespace_start(keyword_start);
                let separator = self.recorder.source[separator_start..keyword_start].to_string();
                let mut placement = self.recorder.placement(keyword_start);
                placement.column += ":precondition ".len();
                let precondition = action.precondition.as_ref().expect("just set");
                let mut text = String::from(":precondition ");
                text.push_str(&print_at(Printable::Gd(precondition), placement, true));
                // The separator before `:effect` now also follows the new field.
                text.push_str(if separator.is_empty() {
                    " "
                } else {
                    &separator
                });
                self.recorder.insert(keyword_start, text);
            }
            _ => self.reprint_structure(idx),
        }
    }

    fn append_conjunct(&mut self, idx: usize, conjunct: Gd) {
        let root = self.action(idx).precondition.as_ref().expect("an and");
        let GdKind::And(parts) = &root.kind else {
            unreachable!("append_conjunct is called on an and")
        };
        let record = self.appended_record(idx).or_else(|| {
            let last = parts.last()?;
            let insertable = !root.span.is_synthetic()
                && !self.recorder.is_covered(&root.span.range())
                && !last.span.is_synthetic();
            insertable.then(|| {
                let children: Vec<Range<usize>> = parts[parts.len().saturating_sub(2)..]
                    .iter()
                    .filter(|it| !it.span.is_synthetic())
                    .map(|it| extent(it.span, &it.trivia))
                    .collect();
                Appended::new(
                    &self.recorder,
                    &children,
                    !last.trivia.trailing.is_empty(),
                    parts.len(),
                    root.span.range().start,
                )
            })
        });
        let root = self.action_mut(idx).precondition.as_mut().expect("an and");
        if let GdKind::And(parts) = &mut root.kind {
            parts.push(conjunct);
        }
        match record {
            Some(record) if !self.recorder.is_covered(&(record.offset..record.offset)) => {
                self.appended.insert(idx, record);
                self.regenerate_appended(idx);
            }
            _ => {
                self.appended.remove(&idx);
                self.record_change(idx, &[]);
            }
        }
    }

    /// The append record of structure `idx`, if its insertion still exists.
    fn appended_record(&self, idx: usize) -> Option<Appended> {
        self.appended
            .get(&idx)
            .filter(|_| self.recorder.has_tag(idx))
            .cloned()
    }

    fn regenerate_appended(&mut self, idx: usize) {
        let Some(record) = self.appended.get(&idx) else {
            return;
        };
        let Some(Gd {
            kind: GdKind::And(parts),
            ..
        }) = &self.action(idx).precondition
        else {
            return;
        };
        let children: Vec<(Printable<'_>, &Trivia)> = parts[record.first.min(parts.len())..]
            .iter()
            .map(|it| (Printable::Gd(it), &it.trivia))
            .collect();
        let text = record.text(&self.recorder, &children);
        let offset = record.offset;
        self.recorder.set_tagged_insert(idx, offset, text);
    }

    fn wrap_precondition(&mut self, idx: usize, conjunct: Gd) {
        let action = self.action_mut(idx);
        let mut old = action.precondition.take().expect("a precondition");
        let trivia = std::mem::take(&mut old.trivia);
        let old_span = old.span;
        action.precondition = Some(Gd {
            kind: GdKind::And(vec![old, conjunct]),
            span: Span::SYNTHETIC,
            trivia,
        });
        let range = old_span.range();
        if old_span.is_synthetic() || self.recorder.is_covered(&range) {
            self.record_change(idx, &[]);
            return;
        }
        let root = self.action(idx).precondition.as_ref().expect("just set");
        let GdKind::And(parts) = &root.kind else {
            unreachable!("just built an and")
        };
        let mut placement = self.recorder.placement(range.end);
        placement.column += 1;
        let mut closing = String::from(" ");
        closing.push_str(&print_at(Printable::Gd(&parts[1]), placement, true));
        if !parts[1].trivia.trailing.is_empty() {
            closing.push('\n');
            closing.push_str(self.recorder.indent_of_line(range.start));
        }
        closing.push(')');
        self.recorder.insert(range.start, "(and ".to_string());
        self.recorder.insert(range.end, closing);
        self.wrapped.insert(idx, range);
    }
}

// ---------------------------------------------------------------------
// Problems.

/// The tag of the insertion holding appended `:init` elements.
const INIT_TAG: usize = 0;

/// An editable problem: the original text, the tree and the edits so far.
#[derive(Clone, Debug)]
pub struct ProblemEdit {
    tree: Problem,
    recorder: Recorder,
    /// Elements appended to `:init`.
    appended: Option<Appended>,
}

impl ProblemEdit {
    /// An editor over `tree`, whose spans point into `source`.
    pub fn new(source: impl Into<String>, tree: Problem) -> ProblemEdit {
        ProblemEdit {
            tree,
            recorder: Recorder {
                source: source.into(),
                edits: Vec::new(),
            },
            appended: None,
        }
    }

    /// Parses `source`; fails when it has parse errors.
    pub fn parse(source: impl Into<String>) -> Result<ProblemEdit, EditError> {
        let source = source.into();
        let parse = crate::parse_problem(&source, FileId(0));
        if let Some(error) = parse_error(&parse) {
            return Err(error);
        }
        Ok(ProblemEdit::new(source, parse.tree))
    }

    /// The edited tree.
    pub fn tree(&self) -> &Problem {
        &self.tree
    }

    /// The original text.
    pub fn source(&self) -> &str {
        &self.recorder.source
    }

    /// The edited tree, printed canonically.
    pub fn to_canonical(&self) -> String {
        crate::print_problem(&self.tree)
    }

    /// The original text with only the edited ranges replaced.
    pub fn to_preserving(&self) -> String {
        self.recorder.apply()
    }

    /// Sets the initial value of `(function args...)` to `value`; fails when
    /// `:init` does not assign it.
    pub fn set_init_fluent(
        &mut self,
        function: &str,
        args: &[&str],
        value: f64,
    ) -> Result<(), EditError> {
        let idx = self
            .fluent_idx(function, args)
            .ok_or_else(|| EditError::NoSuchFluent(fluent_label(function, args)))?;
        let element = &mut self.tree.init[idx];
        let InitKind::Assign(_, expr) = &mut element.kind else {
            unreachable!("fluent_idx only returns assignments")
        };
        let old_span = expr.span;
        *expr = number(value);
        let element_span = element.span;
        if self.appended_record().is_some_and(|it| idx >= it.first) {
            self.regenerate_appended();
        } else if !old_span.is_synthetic() && !self.recorder.is_covered(&old_span.range()) {
            let lexeme = Number::synthetic(value).lexeme;
            self.recorder.replace(old_span.range(), lexeme);
        } else if !element_span.is_synthetic() && !self.recorder.is_covered(&element_span.range()) {
            let element = &self.tree.init[idx];
            let placement = self.recorder.placement(element_span.range().start);
            let text = print_at(Printable::InitElement(element), placement, false);
            self.recorder.replace(element_span.range(), text);
        } else {
            self.reprint_init();
        }
        Ok(())
    }

    /// Sets the initial value of `(function args...)`, adding the
    /// assignment at the end of `:init` when there is none.
    pub fn set_or_add_init_fluent(
        &mut self,
        function: &str,
        args: &[&str],
        value: f64,
    ) -> Result<(), EditError> {
        if self.fluent_idx(function, args).is_some() {
            self.set_init_fluent(function, args, value)
        } else {
            self.add_init_fluent(function, args, value)
        }
    }

    /// Adds `(= (function args...) value)` at the end of `:init`; fails when
    /// `:init` already assigns it.
    pub fn add_init_fluent(
        &mut self,
        function: &str,
        args: &[&str],
        value: f64,
    ) -> Result<(), EditError> {
        if self.fluent_idx(function, args).is_some() {
            return Err(EditError::DuplicateFluent(fluent_label(function, args)));
        }
        self.add_init_element(InitElement {
            kind: InitKind::Assign(ground_fluent(function, args), number(value)),
            span: Span::SYNTHETIC,
            trivia: Trivia::default(),
        });
        Ok(())
    }

    /// Adds the fact `(predicate args...)` at the end of `:init`.
    pub fn add_init_fact(&mut self, predicate: &str, args: &[&str]) {
        self.add_init_element(InitElement {
            kind: InitKind::Atom(ground_atom(predicate, args)),
            span: Span::SYNTHETIC,
            trivia: Trivia::default(),
        });
    }

    /// Adds `element` at the end of `:init` (creating the section when the
    /// problem has none).
    pub(crate) fn add_init_element(&mut self, mut element: InitElement) {
        visit::make_synthetic(&mut element);
        let record = self.appended_record().or_else(|| {
            let section_span = self.init_section_span()?;
            let last = self.tree.init.last()?;
            let insertable =
                !last.span.is_synthetic() && !self.recorder.is_covered(&section_span.range());
            insertable.then(|| {
                let init = &self.tree.init;
                let children: Vec<Range<usize>> = init[init.len().saturating_sub(2)..]
                    .iter()
                    .filter(|it| !it.span.is_synthetic())
                    .map(|it| extent(it.span, &it.trivia))
                    .collect();
                Appended::new(
                    &self.recorder,
                    &children,
                    !last.trivia.trailing.is_empty(),
                    init.len(),
                    section_span.range().start,
                )
            })
        });
        self.tree.init.push(element);
        match record {
            Some(record) if !self.recorder.is_covered(&(record.offset..record.offset)) => {
                self.appended = Some(record);
                self.regenerate_appended();
            }
            _ => {
                self.appended = None;
                self.reprint_init();
            }
        }
    }

    /// The append record, if its insertion still exists.
    fn appended_record(&self) -> Option<Appended> {
        self.appended
            .clone()
            .filter(|_| self.recorder.has_tag(INIT_TAG))
    }

    fn regenerate_appended(&mut self) {
        let Some(record) = &self.appended else {
            return;
        };
        let init = &self.tree.init;
        let children: Vec<(Printable<'_>, &Trivia)> = init[record.first.min(init.len())..]
            .iter()
            .map(|it| (Printable::InitElement(it), &it.trivia))
            .collect();
        let text = record.text(&self.recorder, &children);
        let offset = record.offset;
        self.recorder.set_tagged_insert(INIT_TAG, offset, text);
    }

    fn fluent_idx(&self, function: &str, args: &[&str]) -> Option<usize> {
        self.tree.init.iter().position(|it| match &it.kind {
            InitKind::Assign(fluent, _) => {
                fluent.function.is(function)
                    && fluent.args.len() == args.len()
                    && fluent.args.iter().zip(args).all(|(a, b)| a.name().is(b))
            }
            _ => false,
        })
    }

    fn init_section_span(&self) -> Option<Span> {
        self.tree
            .section(SectionKind::Init)
            .map(|it| it.span)
            .filter(|it| !it.is_synthetic())
    }

    /// Re-prints the whole `(:init ...)` section, or creates it.
    fn reprint_init(&mut self) {
        if let Some(span) = self.init_section_span() {
            if !self.recorder.is_covered(&span.range()) {
                let placement = self.recorder.placement(span.range().start);
                let text = print_at(Printable::InitSection(&self.tree.init), placement, false);
                self.recorder.replace_closed(span.range(), text);
                return;
            }
        }
        if self.tree.section(SectionKind::Init).is_none() {
            self.tree.sections.push(Section {
                kind: SectionKind::Init,
                span: Span::SYNTHETIC,
                trivia: Trivia::default(),
            });
        }
        // No `:init` in the source: put one before the first section that
        // follows it in canonical order, else before the closing parenthesis.
        let follower = self
            .tree
            .sections
            .iter()
            .filter(|it| {
                matches!(
                    it.kind,
                    SectionKind::Goal | SectionKind::Constraints | SectionKind::Metric
                ) && !it.span.is_synthetic()
            })
            .map(|it| it.span.range().start)
            .min();
        let problem_span = self.tree.span;
        if problem_span.is_synthetic() {
            return;
        }
        match follower {
            Some(offset) if !self.recorder.is_covered(&(offset..offset)) => {
                let separator_start = self.recorder.whitespace_start(offset);
                let separator = self.recorder.source[separator_start..offset].to_string();
                let placement = self.recorder.placement(offset);
                let mut text = print_at(Printable::InitSection(&self.tree.init), placement, false);
                text.push_str(if separator.is_empty() {
                    " "
                } else {
                    &separator
                });
                // Insertions keep their order, so every later element lands
                // in the same re-printed section.
                self.recorder
                    .edits
                    .retain(|it| it.range != (offset..offset));
                self.recorder.insert(offset, text);
            }
            _ => {
                let text = crate::print_problem(&self.tree);
                let range = problem_span.range();
                self.recorder
                    .replace_closed(range, text.trim_end_matches('\n').to_string());
            }
        }
    }
}
