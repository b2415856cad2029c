//! Mutations of a PDDL file, on its s-expression tokens and on its bytes.
//!
//! The tokenizer is our own, over bytes, rather than `pddl-parse`'s
//! s-expression layer: a mutant is often not UTF-8 or not balanced any
//! more, and a second mutation must still find tokens in it; and a
//! fuzzer that shared the parser's idea of a token would be blind where
//! the parser is wrong.

use crate::rng::Rng;

/// What a token is, as far as mutations care.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TokenKind {
    /// `(`
    Open,
    /// `)`
    Close,
    /// A literal that reads as a number (`3`, `-0.5`, `1e3`).
    Number,
    /// `?x`
    Variable,
    /// `:init`
    Keyword,
    /// Anything else: names, `-`, `=`, `<=`, `and`.
    Name,
}

/// One token: its kind and byte range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Token {
    /// Its kind.
    pub kind: TokenKind,
    /// First byte.
    pub start: usize,
    /// One past its last byte.
    pub end: usize,
}

/// The tokens of `text`; comments (`;` to the end of the line) and
/// whitespace are skipped.
pub fn tokenize(text: &[u8]) -> Vec<Token> {
    let mut res = Vec::new();
    let mut at = 0;
    while at < text.len() {
        let byte = text[at];
        if byte.is_ascii_whitespace() {
            at += 1;
        } else if byte == b';' {
            while at < text.len() && text[at] != b'\n' {
                at += 1;
            }
        } else if byte == b'(' || byte == b')' {
            let kind = if byte == b'(' {
                TokenKind::Open
            } else {
                TokenKind::Close
            };
            res.push(Token {
                kind,
                start: at,
                end: at + 1,
            });
            at += 1;
        } else {
            let start = at;
            while at < text.len() && !is_delimiter(text[at]) {
                at += 1;
            }
            res.push(Token {
                kind: atom_kind(&text[start..at]),
                start,
                end: at,
            });
        }
    }
    res
}

fn is_delimiter(byte: u8) -> bool {
    byte.is_ascii_whitespace() || matches!(byte, b'(' | b')' | b';')
}

fn atom_kind(atom: &[u8]) -> TokenKind {
    let digits_follow = |rest: &[u8]| rest.first().is_some_and(u8::is_ascii_digit);
    let numeric_start = match atom.first() {
        Some(b'0'..=b'9') => true,
        Some(b'-' | b'+' | b'.') => {
            digits_follow(&atom[1..]) || (atom.get(1) == Some(&b'.') && digits_follow(&atom[2..]))
        }
        _ => false,
    };
    // `inf` and `nan` parse as f64 too, but in PDDL they are names.
    let parses = std::str::from_utf8(atom).is_ok_and(|it| it.parse::<f64>().is_ok());
    match atom.first() {
        _ if numeric_start && parses => TokenKind::Number,
        Some(b'?') => TokenKind::Variable,
        Some(b':') => TokenKind::Keyword,
        _ => TokenKind::Name,
    }
}

/// A balanced list: the token indices of its `(` and `)`, and its parent.
#[derive(Clone, Copy, Debug)]
struct List {
    open: usize,
    close: usize,
    parent: Option<usize>,
}

/// The balanced lists of `tokens`, in the order of their `(`. Parentheses
/// without a partner (in a truncated mutant) belong to none.
fn lists(tokens: &[Token]) -> Vec<List> {
    let mut res: Vec<List> = Vec::new();
    let mut stack: Vec<usize> = Vec::new();
    for (index, token) in tokens.iter().enumerate() {
        match token.kind {
            TokenKind::Open => {
                res.push(List {
                    open: index,
                    close: usize::MAX,
                    parent: stack.last().copied(),
                });
                stack.push(res.len() - 1);
            }
            TokenKind::Close => {
                if let Some(list) = stack.pop() {
                    res[list].close = index;
                }
            }
            _ => {}
        }
    }
    // Lists still open at the end are unbalanced: drop them, and make
    // their children orphans rather than children of nothing.
    let keep: Vec<bool> = res.iter().map(|it| it.close != usize::MAX).collect();
    let mut renumber = vec![None; res.len()];
    let mut kept = 0;
    for (index, keep) in keep.iter().enumerate() {
        if *keep {
            renumber[index] = Some(kept);
            kept += 1;
        }
    }
    res.iter()
        .zip(&keep)
        .filter(|(_, keep)| **keep)
        .map(|(list, _)| List {
            parent: list.parent.and_then(|it| renumber[it]),
            ..*list
        })
        .collect()
}

/// The kinds of mutation, each a column of the fuzzer's coverage.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// Remove one token.
    DeleteToken,
    /// Remove one balanced sub-list.
    DeleteList,
    /// Repeat one token after itself.
    DuplicateToken,
    /// Repeat one balanced sub-list after itself.
    DuplicateList,
    /// Exchange two sub-lists of the same list.
    SwapSiblings,
    /// A number becomes an extreme: huge, tiny, signed zero, non-finite.
    ExtremeNumber,
    /// NUL, non-ASCII or invalid UTF-8 bytes inside or between tokens.
    InsertBytes,
    /// The file ends at a random byte.
    Truncate,
    /// A name becomes a near miss (a typo), at one place or everywhere.
    RenameTypo,
    /// A name becomes a reserved word, at one place or everywhere.
    RenameReserved,
}

impl Kind {
    /// Every kind, in the order they are drawn.
    pub const ALL: [Kind; 10] = [
        Kind::DeleteToken,
        Kind::DeleteList,
        Kind::DuplicateToken,
        Kind::DuplicateList,
        Kind::SwapSiblings,
        Kind::ExtremeNumber,
        Kind::InsertBytes,
        Kind::Truncate,
        Kind::RenameTypo,
        Kind::RenameReserved,
    ];
}

/// Number literals a planner must refuse or survive: beyond f64 in both
/// directions, below its smallest subnormal, signed zero, and the words
/// Rust's float parser (but not PDDL) reads as numbers.
pub const EXTREME_NUMBERS: [&str; 9] = [
    "1e400",
    "-1e400",
    "1e-400",
    "0",
    "-0",
    "nan",
    "inf",
    "-inf",
    // A 400-digit literal: finite in the grammar, infinite as an f64.
    "4000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000",
];

/// Words PDDL gives a meaning, used where the file had a name.
pub const RESERVED_WORDS: [&str; 6] = ["either", "number", "object", "undefined", "and", "-"];

/// Bytes no PDDL file should hold: NUL, non-ASCII letters, invisible and
/// look-alike characters, and sequences that are not UTF-8 at all.
const ODD_BYTES: [&[u8]; 11] = [
    b"\0",
    "\u{e9}".as_bytes(),
    "\u{3bb}".as_bytes(),
    "\u{200b}".as_bytes(),
    "\u{feff}".as_bytes(),
    "\u{ff08}".as_bytes(),
    b"\xff",
    b"\xc3",
    b"\x80",
    b"\xed\xa0\x80",
    b"\xc0\xaf",
];

/// Applies one mutation of `kind` to `text`: the new text and what was
/// done, or `None` when the file has nothing it applies to (no number, no
/// list with two sub-lists, an empty file).
pub fn apply(kind: Kind, text: &[u8], rng: &mut Rng) -> Option<(Vec<u8>, String)> {
    let tokens = tokenize(text);
    let lists = lists(&tokens);
    let at = |offset: usize| position(text, offset);
    let show = |range: std::ops::Range<usize>| quote(&text[range]);
    match kind {
        Kind::DeleteToken => {
            let token = *pick(&tokens, rng)?;
            Some((
                splice(text, token.start..token.end, b""),
                format!(
                    "deleted token {} at {}",
                    show(token.start..token.end),
                    at(token.start)
                ),
            ))
        }
        Kind::DeleteList => {
            let list = inner(&lists, rng)?;
            let range = tokens[list.open].start..tokens[list.close].end;
            Some((
                splice(text, range.clone(), b""),
                format!(
                    "deleted list {} at {}",
                    show(range.clone()),
                    at(range.start)
                ),
            ))
        }
        Kind::DuplicateToken => {
            let atoms: Vec<Token> = tokens
                .iter()
                .filter(|it| !matches!(it.kind, TokenKind::Open | TokenKind::Close))
                .copied()
                .collect();
            let token = *pick(&atoms, rng)?;
            let copy = [b" ", &text[token.start..token.end]].concat();
            Some((
                splice(text, token.end..token.end, &copy),
                format!(
                    "duplicated token {} at {}",
                    show(token.start..token.end),
                    at(token.start)
                ),
            ))
        }
        Kind::DuplicateList => {
            let list = inner(&lists, rng)?;
            let range = tokens[list.open].start..tokens[list.close].end;
            let copy = [b" ", &text[range.clone()]].concat();
            Some((
                splice(text, range.end..range.end, &copy),
                format!(
                    "duplicated list {} at {}",
                    show(range.clone()),
                    at(range.start)
                ),
            ))
        }
        Kind::SwapSiblings => {
            // One pass: a large problem file has tens of thousands of lists.
            let mut children_of = vec![0usize; lists.len()];
            for list in &lists {
                if let Some(parent) = list.parent {
                    children_of[parent] += 1;
                }
            }
            let parents: Vec<usize> = (0..lists.len())
                .filter(|it| children_of[*it] >= 2)
                .collect();
            let parent = *pick(&parents, rng)?;
            let children: Vec<&List> = lists
                .iter()
                .filter(|it| it.parent == Some(parent))
                .collect();
            let first = rng.below(children.len() - 1);
            let second = first + 1 + rng.below(children.len() - first - 1);
            let a = tokens[children[first].open].start..tokens[children[first].close].end;
            let b = tokens[children[second].open].start..tokens[children[second].close].end;
            let swapped = [
                &text[..a.start],
                &text[b.clone()],
                &text[a.end..b.start],
                &text[a.clone()],
                &text[b.end..],
            ]
            .concat();
            Some((
                swapped,
                format!(
                    "swapped {} at {} with {} at {}",
                    show(a.clone()),
                    at(a.start),
                    show(b.clone()),
                    at(b.start)
                ),
            ))
        }
        Kind::ExtremeNumber => {
            let numbers: Vec<Token> = tokens
                .iter()
                .filter(|it| it.kind == TokenKind::Number)
                .copied()
                .collect();
            let token = *pick(&numbers, rng)?;
            let old = &text[token.start..token.end];
            let others: Vec<&str> = EXTREME_NUMBERS
                .iter()
                .copied()
                .filter(|it| it.as_bytes() != old)
                .collect();
            let extreme = rng.pick(&others);
            Some((
                splice(text, token.start..token.end, extreme.as_bytes()),
                format!(
                    "replaced number {} at {} with {}",
                    show(token.start..token.end),
                    at(token.start),
                    quote(extreme.as_bytes())
                ),
            ))
        }
        Kind::InsertBytes => {
            // Inside or at the edge of a token, where a reader is in the
            // middle of something, more often than a random byte would be.
            let token = *pick(&tokens, rng)?;
            let offset = token.start + rng.below(token.end - token.start + 1);
            let bytes = rng.pick(&ODD_BYTES);
            Some((
                splice(text, offset..offset, bytes),
                format!("inserted {} at {}", quote(bytes), at(offset)),
            ))
        }
        Kind::Truncate => {
            if text.len() < 2 {
                return None;
            }
            let offset = 1 + rng.below(text.len() - 1);
            Some((
                text[..offset].to_vec(),
                format!("truncated at {} (of {} bytes)", at(offset), text.len()),
            ))
        }
        Kind::RenameTypo | Kind::RenameReserved => {
            let names: Vec<Token> = tokens
                .iter()
                .filter(|it| {
                    matches!(it.kind, TokenKind::Name | TokenKind::Variable)
                        && text[it.start..it.end].iter().any(u8::is_ascii_alphabetic)
                })
                .copied()
                .collect();
            let token = *pick(&names, rng)?;
            let old = &text[token.start..token.end];
            let new = if kind == Kind::RenameTypo {
                typo(old, rng)
            } else {
                rng.pick(&RESERVED_WORDS).as_bytes().to_vec()
            };
            // Everywhere keeps the file consistent with itself, so what
            // is left is the clash with the other file or a reserved word.
            if rng.chance(1, 3) {
                let mut res = text.to_vec();
                let mut count = 0;
                for other in tokens.iter().rev() {
                    if other.kind == token.kind
                        && text[other.start..other.end].eq_ignore_ascii_case(old)
                    {
                        res.splice(other.start..other.end, new.iter().copied());
                        count += 1;
                    }
                }
                Some((
                    res,
                    format!(
                        "renamed {} to {} everywhere ({count} places)",
                        quote(old),
                        quote(&new)
                    ),
                ))
            } else {
                Some((
                    splice(text, token.start..token.end, &new),
                    format!(
                        "renamed {} at {} to {}",
                        quote(old),
                        at(token.start),
                        quote(&new)
                    ),
                ))
            }
        }
    }
}

/// A near miss of `name`: a letter dropped, doubled, swapped with the
/// next, changed or added, or the case changed (PDDL ignores case, so
/// that one must change nothing).
fn typo(name: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut res = name.to_vec();
    // Only ASCII letters are edited, so a typo never splits a character.
    let letters: Vec<usize> = (0..name.len())
        .filter(|it| name[*it].is_ascii_alphabetic())
        .collect();
    let Some(&at) = (!letters.is_empty()).then(|| rng.pick(&letters)) else {
        res.push(b'z');
        return res;
    };
    match rng.below(6) {
        0 if letters.len() > 1 => {
            res.remove(at);
        }
        1 => res.insert(at, name[at]),
        2 if at + 1 < name.len()
            && name[at + 1].is_ascii_alphabetic()
            && name[at] != name[at + 1] =>
        {
            res.swap(at, at + 1);
        }
        3 => {
            let letter = b'a' + rng.below(26) as u8;
            res[at] = if letter == name[at].to_ascii_lowercase() {
                b'q'
            } else {
                letter
            };
        }
        4 => res.make_ascii_uppercase(),
        _ => res.extend_from_slice(b"_z"),
    }
    res
}

fn pick<'a, T>(items: &'a [T], rng: &mut Rng) -> Option<&'a T> {
    (!items.is_empty()).then(|| rng.pick(items))
}

/// A list below the top level (the `(define ...)` itself is too coarse).
fn inner<'a>(lists: &'a [List], rng: &mut Rng) -> Option<&'a List> {
    let inner: Vec<&List> = lists.iter().filter(|it| it.parent.is_some()).collect();
    pick(&inner, rng).copied()
}

fn splice(text: &[u8], range: std::ops::Range<usize>, with: &[u8]) -> Vec<u8> {
    [&text[..range.start], with, &text[range.end..]].concat()
}

/// `line:column` of a byte offset (1-based; columns in bytes).
pub fn position(text: &[u8], offset: usize) -> String {
    let before = &text[..offset.min(text.len())];
    let line = 1 + before.iter().filter(|it| **it == b'\n').count();
    let column = 1 + before.iter().rev().take_while(|it| **it != b'\n').count();
    format!("{line}:{column}")
}

/// Bytes as a short, printable quotation: at most 60 characters, anything
/// outside printable ASCII as `\xNN`.
pub fn quote(bytes: &[u8]) -> String {
    const MAX: usize = 60;
    let mut res = String::from("`");
    for byte in bytes.iter().take(MAX) {
        match byte {
            b'\n' => res.push_str("\\n"),
            b' '..=b'~' => res.push(*byte as char),
            _ => res.push_str(&format!("\\x{byte:02x}")),
        }
    }
    if bytes.len() > MAX {
        res.push_str(&format!("...` ({} bytes)", bytes.len()));
    } else {
        res.push('`');
    }
    res
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOMAIN: &str = "(define (domain d) ; a comment (with parens)\n  (:functions (f ?x - obj))\n  (:action a :parameters (?x - obj)\n   :effect (increase (f ?x) 2.5)))\n";

    fn kinds(text: &str) -> Vec<TokenKind> {
        tokenize(text.as_bytes()).iter().map(|it| it.kind).collect()
    }

    #[test]
    fn tokens_skip_comments_and_classify_atoms() {
        use TokenKind::*;
        assert_eq!(
            kinds("(f ?x :init - 2.5 -3 .5 1e3 inf nan -) ; (x"),
            [
                Open, Name, Variable, Keyword, Name, Number, Number, Number, Number, Name, Name,
                Name, Close
            ]
        );
    }

    #[test]
    fn unbalanced_parens_belong_to_no_list() {
        let tokens = tokenize(b"(a (b) (c");
        let lists = lists(&tokens);
        assert_eq!(lists.len(), 1);
        assert_eq!(lists[0].parent, None);
    }

    #[test]
    fn every_kind_applies_to_a_small_domain_and_changes_it() {
        for kind in Kind::ALL {
            for seed in 0..20 {
                let mut rng = Rng::new(seed);
                let (text, what) = apply(kind, DOMAIN.as_bytes(), &mut rng)
                    .unwrap_or_else(|| panic!("{kind:?} does not apply"));
                // A case change is the one mutation meant to change nothing
                // PDDL sees.
                if text.eq_ignore_ascii_case(DOMAIN.as_bytes()) {
                    continue;
                }
                assert_ne!(text, DOMAIN.as_bytes(), "{kind:?}: {what}");
            }
        }
    }

    #[test]
    fn the_same_stream_gives_the_same_mutant() {
        let run = || {
            let mut rng = Rng::new(42);
            apply(Kind::SwapSiblings, DOMAIN.as_bytes(), &mut rng)
        };
        assert_eq!(run(), run());
    }

    #[test]
    fn swap_exchanges_siblings() {
        let mut rng = Rng::new(1);
        let (text, _) = apply(Kind::SwapSiblings, b"(x (a) (b))", &mut rng).unwrap();
        assert_eq!(text, b"(x (b) (a))");
    }

    #[test]
    fn extreme_numbers_replace_numbers_only() {
        let mut rng = Rng::new(5);
        assert!(apply(Kind::ExtremeNumber, b"(a b)", &mut rng).is_none());
        let (text, _) = apply(Kind::ExtremeNumber, b"(= (f) 3)", &mut rng).unwrap();
        let text = String::from_utf8(text).unwrap();
        assert!(
            EXTREME_NUMBERS
                .iter()
                .any(|it| text == format!("(= (f) {it})")),
            "{text}"
        );
    }

    #[test]
    fn positions_and_quotes() {
        assert_eq!(position(b"ab\ncd", 4), "2:2");
        assert_eq!(quote(b"a\0\xff"), "`a\\x00\\xff`");
    }
}
