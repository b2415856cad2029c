//! Lossless s-expression layer: atoms, lists, comments, with spans.
//!
//! This is the first of the two parsing levels (STYLE.md section 4): it only
//! knows parentheses, atoms and `;` comments. The typed lowering in
//! `lower/` interprets the tree as a domain or problem.
//!
//! The tree is a flat arena in preorder: a list's first child is the next
//! node and its next sibling is `next`, so walking it allocates nothing and
//! the builder needs no recursion (100k nested parentheses give a
//! `nesting-too-deep` diagnostic, not a stack overflow).
//!
//! Comments are kept with an *owner*, decided here because only this layer
//! sees line structure and sibling order: an end-of-line comment is owned by
//! the sibling it follows on the same line (role trailing); any other
//! comment is owned by the next sibling in the same list (role leading), or
//! by the enclosing list when nothing follows it there, or by nobody at top
//! level when nothing follows. The lowering hands owned comments to the
//! nearest AST node that has a `Trivia`.
//!
//! ```
//! use pddl_parse::sexpr::{parse_sexprs, AtomKind, NodeKind};
//! use pddl_parse::FileId;
//!
//! let (tree, diagnostics) = parse_sexprs("(p ?x -1.5) ; done", FileId(0));
//! assert!(diagnostics.is_empty());
//! let list = tree.roots().next().unwrap();
//! let kinds: Vec<_> = list.children().map(|it| it.kind()).collect();
//! assert_eq!(
//!     kinds,
//!     [
//!         NodeKind::Atom(AtomKind::Name),
//!         NodeKind::Atom(AtomKind::Variable),
//!         NodeKind::Atom(AtomKind::Number),
//!     ]
//! );
//! assert_eq!(tree.comments().len(), 1);
//! ```

use nom::bytes::complete::take_till;
use nom::IResult;
use nom::Parser;

use crate::diagnostic::{Code, Diagnostic};
use crate::span::{FileId, Span};
use crate::MAX_NESTING_DEPTH;

/// What an atom looks like. Classification is lexical only.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AtomKind {
    /// A name or symbol: `truck`, `-`, `<=`, `#t`, `at`.
    Name,
    /// `?x`.
    Variable,
    /// `:keyword`.
    Keyword,
    /// A number literal in any spelling [`lex_number`] accepts.
    Number,
}

/// What a node is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NodeKind {
    /// An atom.
    Atom(AtomKind),
    /// A `( ... )` list.
    List,
    /// A region the parser skipped after reporting it (a list nested too
    /// deeply). The lowering ignores it; its diagnostic is already out.
    Error,
}

#[derive(Clone, Copy, Debug)]
struct Node {
    kind: NodeKind,
    start: u32,
    end: u32,
    /// Index one past this node's subtree: its next sibling, if any.
    next: u32,
}

/// Whether a comment leads its owner (it comes before it) or trails it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum CommentRole {
    /// The comment precedes its owner, or is dangling inside it.
    Leading,
    /// End-of-line comment after its owner.
    Trailing,
}

/// A `;` comment and the node it belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RawComment {
    /// Byte range, from `;` to before the line break.
    pub start: u32,
    /// One past the last byte.
    pub end: u32,
    /// Owning node index, `None` at top level with nothing after it.
    pub owner: Option<u32>,
    /// Leading or trailing.
    pub(crate) role: CommentRole,
}

/// The s-expression tree of one file.
#[derive(Clone, Debug)]
pub struct SexprTree<'src> {
    text: &'src str,
    file: FileId,
    nodes: Vec<Node>,
    comments: Vec<RawComment>,
    max_depth: usize,
}

/// A borrowed view of one node.
#[derive(Clone, Copy)]
pub struct Sexpr<'t> {
    tree: &'t SexprTree<'t>,
    idx: u32,
}

impl std::fmt::Debug for Sexpr<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}@{}..{}", self.kind(), self.start(), self.end())
    }
}

impl<'src> SexprTree<'src> {
    /// The source text.
    pub fn text(&self) -> &'src str {
        self.text
    }

    /// The file the spans point into.
    pub fn file(&self) -> FileId {
        self.file
    }

    /// Top-level nodes in order.
    pub fn roots(&self) -> Children<'_> {
        Children {
            tree: self,
            next: 0,
            end: self.nodes.len() as u32,
        }
    }

    /// Every comment, in source order.
    pub fn comments(&self) -> &[RawComment] {
        &self.comments
    }

    /// How deeply lists nest (0 when there is no list), at most
    /// [`MAX_NESTING_DEPTH`].
    pub(crate) fn max_depth(&self) -> usize {
        self.max_depth
    }

    /// Number of nodes (atoms, lists, error regions).
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the file holds no node at all.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The view of node `idx`.
    pub fn node(&self, idx: u32) -> Sexpr<'_> {
        Sexpr { tree: self, idx }
    }
}

impl<'t> Sexpr<'t> {
    /// Index in the arena (preorder).
    pub fn idx(self) -> u32 {
        self.idx
    }

    /// Index one past this node's subtree.
    pub(crate) fn subtree_end(self) -> u32 {
        self.raw().next
    }

    fn raw(self) -> &'t Node {
        &self.tree.nodes[self.idx as usize]
    }

    /// What it is.
    pub fn kind(self) -> NodeKind {
        self.raw().kind
    }

    /// First byte.
    pub fn start(self) -> u32 {
        self.raw().start
    }

    /// One past the last byte.
    pub fn end(self) -> u32 {
        self.raw().end
    }

    /// The span in the tree's file.
    pub fn span(self) -> Span {
        Span {
            file: self.tree.file,
            start: self.start(),
            end: self.end(),
        }
    }

    /// The source text of the node.
    pub fn text(self) -> &'t str {
        &self.tree.text[self.start() as usize..self.end() as usize]
    }

    /// Whether this is a list.
    pub(crate) fn is_list(self) -> bool {
        self.kind() == NodeKind::List
    }

    /// Whether this is an atom of any kind.
    pub(crate) fn is_atom(self) -> bool {
        matches!(self.kind(), NodeKind::Atom(_))
    }

    /// The atom kind, if an atom.
    pub fn atom_kind(self) -> Option<AtomKind> {
        match self.kind() {
            NodeKind::Atom(kind) => Some(kind),
            _ => None,
        }
    }

    /// Whether this is an atom spelled `word`, ignoring ASCII case.
    pub(crate) fn is_word(self, word: &str) -> bool {
        self.is_atom() && self.text().eq_ignore_ascii_case(word)
    }

    /// The children of a list (empty for atoms).
    pub fn children(self) -> Children<'t> {
        let node = self.raw();
        // An atom's subtree is itself, so its child range is empty.
        let next = if node.kind == NodeKind::List {
            self.idx + 1
        } else {
            node.next
        };
        Children {
            tree: self.tree,
            next,
            end: node.next,
        }
    }

    /// The first child of a list.
    pub fn head(self) -> Option<Sexpr<'t>> {
        self.children().next()
    }
}

/// Iterator over sibling nodes.
#[derive(Clone)]
pub struct Children<'t> {
    tree: &'t SexprTree<'t>,
    next: u32,
    end: u32,
}

impl<'t> Iterator for Children<'t> {
    type Item = Sexpr<'t>;

    fn next(&mut self) -> Option<Sexpr<'t>> {
        if self.next >= self.end {
            return None;
        }
        let res = Sexpr {
            tree: self.tree,
            idx: self.next,
        };
        self.next = res.raw().next;
        Some(res)
    }
}

impl Children<'_> {
    /// Whether no sibling is left.
    pub fn is_empty(&self) -> bool {
        self.clone().next().is_none()
    }
}

/// Parses `text` into an s-expression tree. Never fails: problems become
/// diagnostics (`unclosed-list`, `unexpected-close-paren`,
/// `unexpected-character`, `nesting-too-deep`) and the tree holds what could
/// be read.
pub fn parse_sexprs(text: &str, file: FileId) -> (SexprTree<'_>, Vec<Diagnostic>) {
    let mut builder = Builder {
        text,
        file,
        nodes: Vec::with_capacity(text.len() / 4),
        comments: Vec::new(),
        diagnostics: Vec::new(),
        open: Vec::new(),
        pending: Vec::new(),
        last_sibling: None,
        max_depth: 0,
    };
    builder.run();
    let tree = SexprTree {
        text,
        file,
        nodes: builder.nodes,
        comments: builder.comments,
        max_depth: builder.max_depth,
    };
    (tree, builder.diagnostics)
}

/// Validates a number literal and returns its value: an optional sign,
/// digits with an optional fraction (`3`, `3.`, `.5`, `1.50`), and an
/// optional exponent (`1e3`, `2.5E-2`). Rejects `inf`, `nan`, `.`, `1e`.
pub fn lex_number(text: &str) -> Option<f64> {
    match number_lexeme(text) {
        Ok(("", _)) => text.parse().ok(),
        _ => None,
    }
}

/// nom parser for the lexeme of a number literal (see [`lex_number`]).
pub(crate) fn number_lexeme(input: &str) -> IResult<&str, &str> {
    let bytes = input.as_bytes();
    let fail = || {
        Err(nom::Err::Error(nom::error::Error::new(
            input,
            nom::error::ErrorKind::Float,
        )))
    };
    let mut idx = 0;
    if matches!(bytes.first(), Some(b'+' | b'-')) {
        idx += 1;
    }
    let digits_from = |mut idx: usize| {
        while bytes.get(idx).is_some_and(u8::is_ascii_digit) {
            idx += 1;
        }
        idx
    };
    let int_end = digits_from(idx);
    let n_int = int_end - idx;
    idx = int_end;
    let mut n_frac = 0;
    if bytes.get(idx) == Some(&b'.') {
        let frac_end = digits_from(idx + 1);
        n_frac = frac_end - idx - 1;
        idx = frac_end;
    }
    if n_int == 0 && n_frac == 0 {
        return fail();
    }
    if matches!(bytes.get(idx), Some(b'e' | b'E')) {
        let mut exp_idx = idx + 1;
        if matches!(bytes.get(exp_idx), Some(b'+' | b'-')) {
            exp_idx += 1;
        }
        let exp_end = digits_from(exp_idx);
        if exp_end > exp_idx {
            idx = exp_end;
        }
    }
    Ok((&input[idx..], &input[..idx]))
}

/// The UTF-8 byte-order mark.
const BOM: &str = "\u{feff}";

fn is_space(ch: char) -> bool {
    matches!(ch, ' ' | '\t' | '\n' | '\r' | '\x0c')
}

/// Characters that never belong to a PDDL token. Everything else that is
/// not a delimiter (space, parentheses, `;`) is part of an atom, including
/// non-ASCII letters.
fn is_stray(ch: char) -> bool {
    matches!(
        ch,
        '"' | '\'' | ',' | '[' | ']' | '{' | '}' | '|' | '\\' | '`'
    ) || (ch.is_ascii_control() && !is_space(ch))
}

/// Byte classes for the hot scanning loops: one table lookup per byte
/// instead of decoding characters. Every byte of a multi-byte UTF-8
/// character is >= 0x80 and counts as an atom byte, so token boundaries
/// always fall on ASCII bytes and slicing stays on character boundaries.
const SPACE: u8 = 1;
const ATOM: u8 = 2;

const BYTE_CLASS: [u8; 256] = {
    let mut table = [0u8; 256];
    let mut idx = 0;
    while idx < 256 {
        let byte = idx as u8;
        table[idx] = if matches!(byte, b' ' | b'\t' | b'\n' | b'\r' | 0x0c) {
            SPACE
        } else if byte >= 0x80 {
            ATOM
        } else if matches!(
            byte,
            b'(' | b')'
                | b';'
                | b'"'
                | b'\''
                | b','
                | b'['
                | b']'
                | b'{'
                | b'}'
                | b'|'
                | b'\\'
                | b'`'
        ) || byte < 0x20
            || byte == 0x7f
        {
            0
        } else {
            ATOM
        };
        idx += 1;
    }
    table
};

/// The length of the run of bytes of class `class` at the start of `input`.
fn run_of(input: &str, class: u8) -> usize {
    input
        .as_bytes()
        .iter()
        .position(|byte| BYTE_CLASS[*byte as usize] != class)
        .unwrap_or(input.len())
}

/// nom parser: optional whitespace.
fn whitespace(input: &str) -> IResult<&str, &str> {
    let len = run_of(input, SPACE);
    Ok((&input[len..], &input[..len]))
}

/// nom parser: a `;` comment up to (not including) the line break.
fn comment(input: &str) -> IResult<&str, &str> {
    let (rest, _) = nom::character::complete::char(';').parse(input)?;
    let (rest, _) = take_till(|ch| ch == '\n' || ch == '\r').parse(rest)?;
    Ok((rest, &input[..input.len() - rest.len()]))
}

/// nom parser: one atom token (at least one byte).
fn atom(input: &str) -> IResult<&str, &str> {
    match run_of(input, ATOM) {
        0 => Err(nom::Err::Error(nom::error::Error::new(
            input,
            nom::error::ErrorKind::TakeWhile1,
        ))),
        len => Ok((&input[len..], &input[..len])),
    }
}

fn classify(token: &str) -> AtomKind {
    match token.as_bytes()[0] {
        b'?' => AtomKind::Variable,
        b':' => AtomKind::Keyword,
        b'0'..=b'9' | b'.' | b'+' | b'-' if lex_number(token).is_some() => AtomKind::Number,
        _ => AtomKind::Name,
    }
}

struct Builder<'src> {
    text: &'src str,
    file: FileId,
    nodes: Vec<Node>,
    comments: Vec<RawComment>,
    diagnostics: Vec<Diagnostic>,
    /// Indices of the lists still open, innermost last.
    open: Vec<u32>,
    /// Comments waiting for the next sibling in the current list.
    pending: Vec<usize>,
    /// The last completed node in the current list (or top level).
    last_sibling: Option<u32>,
    max_depth: usize,
}

impl Builder<'_> {
    fn span(&self, start: usize, end: usize) -> Span {
        Span::new(self.file, start, end)
    }

    fn offset(&self, rest: &str) -> usize {
        self.text.len() - rest.len()
    }

    fn run(&mut self) {
        // Editors on Windows start UTF-8 files with a byte-order mark, and
        // every other planner reads past it. Spans stay offsets into the
        // whole text, so the span-preserving writer keeps the mark.
        let mut rest = self.text.strip_prefix(BOM).unwrap_or(self.text);
        loop {
            if let Ok((after, _)) = whitespace(rest) {
                rest = after;
            }
            let Some(first) = rest.chars().next() else {
                break;
            };
            let start = self.offset(rest);
            match first {
                '(' => {
                    rest = &rest[1..];
                    if self.open.len() >= MAX_NESTING_DEPTH {
                        rest = self.skip_too_deep(start, rest);
                    } else {
                        self.begin_node(NodeKind::List, start, start + 1);
                        let idx = self.nodes.len() as u32 - 1;
                        self.open.push(idx);
                        self.max_depth = self.max_depth.max(self.open.len());
                        self.last_sibling = None;
                    }
                }
                ')' => {
                    rest = &rest[1..];
                    self.close(start);
                }
                ';' => {
                    let (after, _) = comment(rest).unwrap_or((&rest[1..], ""));
                    let end = self.offset(after);
                    self.add_comment(start, end);
                    rest = after;
                }
                ch if is_stray(ch) => {
                    let width = ch.len_utf8();
                    self.diagnostics.push(
                        Diagnostic::error(
                            Code::UnexpectedCharacter,
                            self.span(start, start + width),
                            format!("unexpected character `{}`, expected a name, a number, `(` or `)`", ch.escape_default()),
                        )
                        .with_help("PDDL is made of `( ... )` lists of names, `?variables`, `:keywords` and numbers; comments start with `;`"),
                    );
                    rest = &rest[width..];
                }
                _ => {
                    let width = first.len_utf8();
                    let (_, token) = atom(rest).unwrap_or((&rest[width..], &rest[..width]));
                    let len = self.split_before_variable(token, start);
                    let (token, after) = rest.split_at(len);
                    let end = self.offset(after);
                    self.begin_node(NodeKind::Atom(classify(token)), start, end);
                    let idx = self.nodes.len() as u32 - 1;
                    self.finish_node(idx, end);
                    rest = after;
                }
            }
        }
        let eof = self.text.len();
        while let Some(idx) = self.open.pop() {
            let start = self.nodes[idx as usize].start as usize;
            self.diagnostics.push(
                Diagnostic::error(
                    Code::UnclosedList,
                    self.span(start, start + 1),
                    "unclosed list, expected `)` before the end of the file",
                )
                .with_label("this `(` is never closed")
                .with_help("every `(` needs a matching `)`"),
            );
            self.flush_pending_into(Some(idx));
            self.finish_node(idx, eof);
            // The list just finished is the last sibling in its parent.
            self.last_sibling = Some(idx);
        }
        self.flush_pending_into(None);
        self.diagnostics
            .sort_by_key(|it| (it.primary.span.start, it.primary.span.end));
    }

    /// `(aircraft?a)` is `(aircraft ?a)` to every other reader (Fast
    /// Downward splits before each `?`), and no PDDL name contains a `?`:
    /// the atom ends before its first `?` that does not start it, with a
    /// warning, and the rest is lexed as the next atom.
    fn split_before_variable(&mut self, token: &str, start: usize) -> usize {
        let Some(at) = token.bytes().skip(1).position(|it| it == b'?') else {
            return token.len();
        };
        let (head, tail) = token.split_at(at + 1);
        let variable = &tail[..tail[1..].find('?').map_or(tail.len(), |it| it + 1)];
        let variable_start = start + head.len();
        self.diagnostics.push(
            Diagnostic::warning(
                Code::MissingSpace,
                self.span(variable_start, variable_start + variable.len()),
                format!(
                    "`{variable}` follows `{head}` without a space, read as `{head} {variable}`"
                ),
            )
            .with_label("a new term starts here")
            .with_help("separate names and `?variables` with a space"),
        );
        head.len()
    }

    /// Adds a node that starts here; attaches pending leading comments.
    fn begin_node(&mut self, kind: NodeKind, start: usize, end: usize) {
        let idx = self.nodes.len() as u32;
        self.nodes.push(Node {
            kind,
            start: start as u32,
            end: end as u32,
            next: idx + 1,
        });
        for comment_idx in self.pending.drain(..) {
            self.comments[comment_idx].owner = Some(idx);
        }
    }

    fn finish_node(&mut self, idx: u32, end: usize) {
        let n_nodes = self.nodes.len() as u32;
        let node = &mut self.nodes[idx as usize];
        node.end = end as u32;
        node.next = n_nodes;
        self.last_sibling = Some(idx);
    }

    fn flush_pending_into(&mut self, owner: Option<u32>) {
        for comment_idx in self.pending.drain(..) {
            self.comments[comment_idx].owner = owner;
        }
    }

    fn close(&mut self, start: usize) {
        match self.open.pop() {
            Some(idx) => {
                // Comments before `)` with no sibling after them dangle in
                // the list itself.
                self.flush_pending_into(Some(idx));
                self.finish_node(idx, start + 1);
            }
            None => self.diagnostics.push(
                Diagnostic::error(
                    Code::UnexpectedCloseParen,
                    self.span(start, start + 1),
                    "unexpected `)`, expected `(` or the end of the file",
                )
                .with_label("no `(` matches this")
                .with_help("remove it, or add the `(` it was meant to close"),
            ),
        }
    }

    fn add_comment(&mut self, start: usize, end: usize) {
        let line_start = self.text[..start].rfind('\n').map_or(0, |it| it + 1);
        let own_line = self.text[line_start..start]
            .bytes()
            .all(|it| it == b' ' || it == b'\t' || it == b'\r');
        let trailing_owner = match self.last_sibling {
            Some(prev) if !own_line => {
                let prev_end = self.nodes[prev as usize].end as usize;
                (!self.text[prev_end..start].contains('\n')).then_some(prev)
            }
            _ => None,
        };
        let comment_idx = self.comments.len();
        self.comments.push(RawComment {
            start: start as u32,
            end: end as u32,
            owner: trailing_owner,
            role: if trailing_owner.is_some() {
                CommentRole::Trailing
            } else {
                CommentRole::Leading
            },
        });
        if trailing_owner.is_none() {
            self.pending.push(comment_idx);
        }
    }

    /// Reports a list opened deeper than [`MAX_NESTING_DEPTH`] and skips to
    /// its matching `)` without recursion, keeping comments on the way.
    fn skip_too_deep<'r>(&mut self, start: usize, mut rest: &'r str) -> &'r str {
        self.diagnostics.push(
            Diagnostic::error(
                Code::NestingTooDeep,
                self.span(start, start + 1),
                format!("lists nested more than {MAX_NESTING_DEPTH} deep, expected a flatter expression"),
            )
            .with_label("this list is skipped")
            .with_help("split the expression, e.g. turn nested `(and (and ...))` into one `(and ...)`"),
        );
        self.begin_node(NodeKind::Error, start, start + 1);
        let idx = self.nodes.len() as u32 - 1;
        let mut depth = 1usize;
        while depth > 0 {
            let bytes = rest.as_bytes();
            let Some(pos) = bytes.iter().position(|it| matches!(it, b'(' | b')' | b';')) else {
                rest = &rest[rest.len()..];
                break;
            };
            let at = self.offset(rest) + pos;
            rest = &rest[pos..];
            match bytes[pos] {
                b'(' => {
                    depth += 1;
                    rest = &rest[1..];
                }
                b')' => {
                    depth -= 1;
                    rest = &rest[1..];
                }
                _ => {
                    let (after, _) = comment(rest).unwrap_or((&rest[1..], ""));
                    let end = self.offset(after);
                    self.comments.push(RawComment {
                        start: at as u32,
                        end: end as u32,
                        owner: Some(idx),
                        role: CommentRole::Leading,
                    });
                    rest = after;
                }
            }
        }
        let end = self.offset(rest);
        self.finish_node(idx, end);
        rest
    }
}
