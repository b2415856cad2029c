//! The canonical printer.
//!
//! One layout, no options, so that `fmt` output never depends on who ran
//! it. The printer first turns the tree into a small layout document (atoms,
//! lists, and "lines" of nodes that belong together, such as `:parameters
//! (...)` or a typed group `a b - t`), then lays that document out:
//!
//! - Indentation is 2 spaces per nesting level. The children of a broken
//!   list are indented 2 spaces more than the line on which the list opens.
//! - A list is printed on one line when it holds no comment and fits: the
//!   column where it starts plus its one-line width is at most [`WIDTH`]
//!   (80) characters. Otherwise it is broken: its head (the keyword and the
//!   fixed leading operands, e.g. `forall (?x - t)`) stays on the opening
//!   line and every other item goes on a line of its own. Closing
//!   parentheses follow the last item (Lisp style).
//! - `(define ...)` and every action, process, event and durative action
//!   are always broken; a blank line separates structures.
//! - Sections come in canonical order: domain: `:requirements :types
//!   :constants :predicates :functions :constraints`, then the structures in
//!   source order; problem: `:domain :requirements :objects :init :goal
//!   :constraints :metric`. A section is printed when it has content or
//!   was written (even empty) in the source.
//! - Typed lists group consecutive entries with the same type (`a b - t`).
//!   A group longer than the line is filled: names wrap onto continuation
//!   lines indented 2 more.
//! - Numbers print their lexeme, names their spelling; keywords print in
//!   lower case.
//! - Comments: leading comments go on lines of their own before their
//!   node, a trailing comment goes after its node on the same line and
//!   forces a line break after it. A node with a comment inside is never
//!   printed on one line.
//!
//! The output is idempotent (`print(parse(print(x))) == print(x)`) because
//! the layout depends on the tree alone, never on spans.
//!
//! # Limitations
//!
//! - A list with several trailing comments prints all but the last on
//!   lines of their own before its `)` (where the parser finds them again)
//!   and the last after the `)`. A non-list node (a typed group) with
//!   several trailing comments prints the later ones on lines of their own
//!   after it; reparsing attaches those to the next node.
//! - A typed list where an untyped entry precedes a typed one (`[a, b - t]`
//!   with `a` untyped) cannot be written as one list: `a b - t` gives `a`
//!   the type `t` too. The parser produces such lists only for a section
//!   written twice, and the printer then writes several sections of that
//!   kind (which the parser reads as one again, with a warning). The same
//!   holds for `:functions` entries without `- number` followed by typed
//!   ones. Hand-built parameter lists of that shape print as one list.
//! - 0-ary fluents written without parentheses (`total-cost`) print with
//!   them (`(total-cost)`), except a bare operator (`-`) that the parser
//!   read as a 0-ary fluent; `()` for an empty conjunction prints as `(and)`.
//! - Lines can exceed [`WIDTH`] when a single atom or comment is longer.

use crate::ast::*;

/// The line width the printer aims for.
pub const WIDTH: usize = 80;

const INDENT: usize = 2;

/// Prints a domain in canonical layout, ending with a line break.
pub fn print_domain(domain: &Domain) -> String {
    let mut res = render(&domain_doc(domain), 0, 0);
    res.push('\n');
    res
}

/// Prints a problem in canonical layout, ending with a line break.
pub fn print_problem(problem: &Problem) -> String {
    let mut res = render(&problem_doc(problem), 0, 0);
    res.push('\n');
    res
}

/// Prints a goal description (with its comments) starting at column 0.
pub fn print_gd(gd: &Gd) -> String {
    render(&gd_node(gd), 0, 0)
}

/// Prints an effect (with its comments) starting at column 0.
pub fn print_effect(effect: &Effect) -> String {
    render(&effect_node(effect), 0, 0)
}

/// Prints a numeric expression starting at column 0.
pub fn print_num_expr(expr: &NumExpr) -> String {
    render(&num_expr_node(expr), 0, 0)
}

/// Prints one `:init` element (with its comments) starting at column 0.
pub fn print_init_element(element: &InitElement) -> String {
    render(&init_node(element), 0, 0)
}

/// Where a piece of text is placed: the column of its first character and
/// the indentation of the line it starts on. Lines after the first are
/// indented relative to `line_indent`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Placement {
    /// Column of the first character.
    pub column: usize,
    /// Indentation (in spaces) of the line the text starts on.
    pub(crate) line_indent: usize,
}

/// What to print, for [`print_at`].
#[derive(Clone, Copy, Debug)]
pub(crate) enum Printable<'a> {
    /// A goal description.
    Gd(&'a Gd),
    /// A numeric expression.
    NumExpr(&'a NumExpr),
    /// An init element.
    InitElement(&'a InitElement),
    /// An action, durative action or derived predicate.
    Structure(&'a Structure),
    /// A whole `(:init ...)` section.
    InitSection(&'a [InitElement]),
}

/// Prints a node as it would appear at `placement` inside a larger text,
/// optionally without its own comments (the span-preserving writer keeps
/// those in the source text). No line break at the end.
pub(crate) fn print_at(
    node: Printable<'_>,
    placement: Placement,
    with_own_comments: bool,
) -> String {
    let mut doc = match node {
        Printable::Gd(gd) => gd_node(gd),
        Printable::NumExpr(expr) => num_expr_node(expr),
        Printable::InitElement(element) => init_node(element),
        Printable::Structure(structure) => structure_node(structure),
        Printable::InitSection(elements) => init_section(elements, &Trivia::default()),
    };
    if !with_own_comments {
        doc.leading.clear();
        doc.trailing.clear();
    }
    render(&doc, placement.column, placement.line_indent)
}

/// The position of a section in canonical order.
pub(crate) fn section_rank(kind: SectionKind) -> usize {
    match kind {
        SectionKind::Name => 0,
        SectionKind::DomainRef => 1,
        SectionKind::Requirements => 2,
        SectionKind::Types => 3,
        SectionKind::Constants => 4,
        SectionKind::Objects => 5,
        SectionKind::Predicates => 6,
        SectionKind::Functions => 7,
        SectionKind::Init => 8,
        SectionKind::Goal => 9,
        SectionKind::Constraints => 10,
        SectionKind::Metric => 11,
    }
}

/// The PDDL spelling of a time specifier.
pub(crate) fn time_spec_keyword(spec: TimeSpec) -> &'static str {
    match spec {
        TimeSpec::AtStart => "at start",
        TimeSpec::AtEnd => "at end",
        TimeSpec::OverAll => "over all",
    }
}

// ---------------------------------------------------------------------
// The layout document.

/// A node of the layout document with the comments attached to it.
#[derive(Clone, Debug)]
struct Node {
    doc: Doc,
    leading: Vec<String>,
    trailing: Vec<String>,
    /// An empty line before this node when it starts a line of its own.
    blank_before: bool,
    /// Width of the doc on one line, without this node's own comments;
    /// `None` when something inside forces a break.
    flat: Option<usize>,
}

#[derive(Clone, Debug)]
enum Doc {
    Text(String),
    /// `( items )`; the first `head` items stay on the opening line.
    List {
        items: Vec<Node>,
        head: usize,
        always_break: bool,
    },
    /// Nodes kept on one line, separated by spaces (filled when too long).
    Line(Vec<Node>),
}

impl Node {
    fn new(doc: Doc) -> Node {
        let flat = match &doc {
            Doc::Text(text) => Some(text.chars().count()),
            Doc::List {
                items,
                always_break,
                ..
            } => {
                if *always_break {
                    None
                } else {
                    sum_flat(items).map(|width| width + 2)
                }
            }
            Doc::Line(nodes) => sum_flat(nodes),
        };
        Node {
            doc,
            leading: Vec::new(),
            trailing: Vec::new(),
            blank_before: false,
            flat,
        }
    }

    fn with_trivia(mut self, trivia: &Trivia) -> Node {
        self.leading = trivia.leading.iter().map(|it| it.text.clone()).collect();
        self.trailing = trivia.trailing.iter().map(|it| it.text.clone()).collect();
        self
    }

    fn has_leading(&self) -> bool {
        !self.leading.is_empty()
    }
}

/// Total width of nodes separated by single spaces.
fn sum_flat(nodes: &[Node]) -> Option<usize> {
    let mut total = nodes.len().saturating_sub(1);
    for node in nodes {
        if !node.leading.is_empty() || !node.trailing.is_empty() {
            return None;
        }
        total += node.flat?;
    }
    Some(total)
}

fn text(text: impl Into<String>) -> Node {
    Node::new(Doc::Text(text.into()))
}

fn list(items: Vec<Node>, head: usize) -> Node {
    Node::new(Doc::List {
        items,
        head,
        always_break: false,
    })
}

fn broken_list(items: Vec<Node>, head: usize) -> Node {
    Node::new(Doc::List {
        items,
        head,
        always_break: true,
    })
}

fn line(nodes: Vec<Node>) -> Node {
    Node::new(Doc::Line(nodes))
}

// ---------------------------------------------------------------------
// Tree to document.

fn name_node(name: &Name) -> Node {
    text(name.text.clone())
}

fn term_node(term: &Term) -> Node {
    name_node(term.name())
}

fn atom_node(atom: &Atom) -> Node {
    let mut items = vec![name_node(&atom.predicate)];
    items.extend(atom.args.iter().map(term_node));
    list(items, 1)
}

fn fluent_node(fluent: &FluentTerm) -> Node {
    fluent_spelled(fluent, Spelling::AsWritten)
}

fn fluent_spelled(fluent: &FluentTerm, spelling: Spelling) -> Node {
    // The parser reads a bare operator such as `-` in an expression as a
    // 0-ary fluent; with parentheses it would be an arithmetic operation
    // without operands, so such a fluent stays bare.
    let is_operator = ["+", "-", "*", "/"].contains(&fluent.function.text.as_str());
    if fluent.args.is_empty() && is_operator {
        return spelled(&fluent.function, spelling);
    }
    let mut items = vec![spelled(&fluent.function, spelling)];
    items.extend(
        fluent
            .args
            .iter()
            .map(|term| spelled(term.name(), spelling)),
    );
    list(items, 1)
}

fn type_node(ty: &Type) -> Node {
    match ty {
        Type::Name(name) => name_node(name),
        Type::Either(names, _) => {
            let mut items = vec![text("either")];
            items.extend(names.iter().map(name_node));
            list(items, 1)
        }
    }
}

/// Splits `entries` into runs that share a type and can share one line: a
/// leading comment starts a new run, a trailing comment ends one.
fn runs<T>(
    entries: &[T],
    same_type: impl Fn(&T, &T) -> bool,
    trivia: impl Fn(&T) -> &Trivia,
) -> Vec<&[T]> {
    let mut res = Vec::new();
    let mut start = 0;
    for idx in 1..=entries.len() {
        let ends = idx == entries.len()
            || !same_type(&entries[idx - 1], &entries[idx])
            || !trivia(&entries[idx - 1]).trailing.is_empty()
            || !trivia(&entries[idx]).leading.is_empty();
        if ends {
            res.push(&entries[start..idx]);
            start = idx;
        }
    }
    res
}

/// Trivia of a run: the leading comments of its first entry and the
/// trailing comments of its last.
fn run_trivia(first: &Trivia, last: &Trivia) -> Trivia {
    Trivia {
        leading: first.leading.clone(),
        trailing: last.trailing.clone(),
    }
}

fn typed_names(entries: &[TypedName]) -> Vec<Node> {
    let same_type = |a: &TypedName, b: &TypedName| crate::visit::eq_ignoring_spans(&a.ty, &b.ty);
    runs(entries, same_type, |it| &it.trivia)
        .into_iter()
        .map(|run| {
            let mut nodes: Vec<Node> = run.iter().map(|it| name_node(&it.name)).collect();
            let (first, last) = (&run[0], &run[run.len() - 1]);
            if let Some(ty) = &last.ty {
                nodes.push(text("-"));
                nodes.push(type_node(ty));
            }
            line(nodes).with_trivia(&run_trivia(&first.trivia, &last.trivia))
        })
        .collect()
}

fn skeleton_bare(skeleton: &Skeleton) -> Node {
    let mut items = vec![name_node(&skeleton.name)];
    items.extend(typed_names(&skeleton.params));
    list(items, 1)
}

fn skeleton_node(skeleton: &Skeleton) -> Node {
    skeleton_bare(skeleton).with_trivia(&skeleton.trivia)
}

fn function_decls(decls: &[FunctionDecl]) -> Vec<Node> {
    let same_type =
        |a: &FunctionDecl, b: &FunctionDecl| crate::visit::eq_ignoring_spans(&a.ty, &b.ty);
    runs(decls, same_type, |it| &it.skeleton.trivia)
        .into_iter()
        .map(|run| {
            let (first, last) = (&run[0], &run[run.len() - 1]);
            let mut nodes: Vec<Node> = run.iter().map(|it| skeleton_bare(&it.skeleton)).collect();
            match &last.ty {
                FunctionType::Implicit => {}
                FunctionType::Number(_) => {
                    nodes.push(text("-"));
                    nodes.push(text("number"));
                }
                FunctionType::Object(ty) => {
                    nodes.push(text("-"));
                    nodes.push(type_node(ty));
                }
            }
            let trivia = run_trivia(&first.skeleton.trivia, &last.skeleton.trivia);
            line(nodes).with_trivia(&trivia)
        })
        .collect()
}

fn variables_node(vars: &[TypedName]) -> Node {
    list(typed_names(vars), 0)
}

fn num_expr_node(expr: &NumExpr) -> Node {
    num_expr_spelled(expr, Spelling::AsWritten)
}

/// How names are printed.
#[derive(Clone, Copy)]
enum Spelling {
    /// As the source spells them.
    AsWritten,
    /// As [`Name::key`] compares them (lower case).
    Key,
}

fn spelled(name: &Name, spelling: Spelling) -> Node {
    match spelling {
        Spelling::AsWritten => name_node(name),
        Spelling::Key => text(name.key()),
    }
}

fn num_expr_spelled(expr: &NumExpr, spelling: Spelling) -> Node {
    let recurse = |operand: &NumExpr| num_expr_spelled(operand, spelling);
    match &expr.kind {
        NumExprKind::Number(number) => text(number.lexeme.clone()),
        NumExprKind::Fluent(fluent) => fluent_spelled(fluent, spelling),
        NumExprKind::Op(op, operands) => {
            let mut items = vec![text(op.symbol())];
            items.extend(operands.iter().map(recurse));
            list(items, 1)
        }
        NumExprKind::Neg(operand) => list(vec![text("-"), recurse(operand)], 1),
        NumExprKind::Duration(_) => text("?duration"),
        NumExprKind::TimeSharp(_) => text("#t"),
        NumExprKind::TotalTime(_) => text("total-time"),
        NumExprKind::IsViolated(name) => {
            list(vec![text("is-violated"), spelled(name, spelling)], 1)
        }
    }
}

/// A numeric expression as a key: on one line, names in lower case (as
/// [`Name::key`] compares them), numbers as written:
/// `(dist_to ?waypoint1 ?waypoint2)`. Tables keyed by expression text
/// (ADKRA's attributes, stored by name) use this.
pub fn num_expr_key(expr: &NumExpr) -> String {
    let mut out = Out {
        buf: String::new(),
        column: 0,
        after_comment: false,
    };
    out.flat(&num_expr_spelled(expr, Spelling::Key));
    out.buf
}

fn keyword_list(keyword: &str, rest: impl IntoIterator<Item = Node>, head: usize) -> Node {
    let mut items = vec![text(keyword)];
    items.extend(rest);
    list(items, head)
}

fn gd_node(gd: &Gd) -> Node {
    let node = match &gd.kind {
        GdKind::Atom(atom) => atom_node(atom),
        GdKind::Not(inner) => keyword_list("not", [gd_node(inner)], 1),
        GdKind::And(parts) => keyword_list("and", parts.iter().map(gd_node), 1),
        GdKind::Or(parts) => keyword_list("or", parts.iter().map(gd_node), 1),
        GdKind::Imply(condition, consequence) => {
            keyword_list("imply", [gd_node(condition), gd_node(consequence)], 1)
        }
        GdKind::Exists(vars, body) => {
            keyword_list("exists", [variables_node(vars), gd_node(body)], 2)
        }
        GdKind::Forall(vars, body) => {
            keyword_list("forall", [variables_node(vars), gd_node(body)], 2)
        }
        GdKind::Compare(op, lhs, rhs) => {
            keyword_list(op.symbol(), [num_expr_node(lhs), num_expr_node(rhs)], 1)
        }
        GdKind::Preference(name, body) => {
            let mut rest: Vec<Node> = name.iter().map(name_node).collect();
            let head = 1 + rest.len();
            rest.push(gd_node(body));
            keyword_list("preference", rest, head)
        }
        GdKind::Timed(spec, body) => keyword_list(time_spec_keyword(*spec), [gd_node(body)], 1),
        GdKind::Modal(op, numbers, goals) => {
            let mut rest: Vec<Node> = numbers.iter().map(|it| text(it.lexeme.clone())).collect();
            let head = 1 + rest.len();
            rest.extend(goals.iter().map(gd_node));
            keyword_list(op.keyword(), rest, head)
        }
    };
    node.with_trivia(&gd.trivia)
}

fn effect_node(effect: &Effect) -> Node {
    let node = match &effect.kind {
        EffectKind::Add(atom) => atom_node(atom),
        EffectKind::Delete(atom) => keyword_list("not", [atom_node(atom)], 1),
        EffectKind::And(parts) => keyword_list("and", parts.iter().map(effect_node), 1),
        EffectKind::Forall(vars, body) => {
            keyword_list("forall", [variables_node(vars), effect_node(body)], 2)
        }
        EffectKind::When(condition, body) => {
            keyword_list("when", [gd_node(condition), effect_node(body)], 1)
        }
        EffectKind::Assign(op, fluent, expr) => {
            keyword_list(op.keyword(), [fluent_node(fluent), num_expr_node(expr)], 1)
        }
        EffectKind::AssignObject(fluent, term) => {
            keyword_list("assign", [fluent_node(fluent), term_node(term)], 1)
        }
        EffectKind::Timed(spec, body) => {
            keyword_list(time_spec_keyword(*spec), [effect_node(body)], 1)
        }
    };
    node.with_trivia(&effect.trivia)
}

fn init_node(element: &InitElement) -> Node {
    let node = match &element.kind {
        InitKind::Atom(atom) => atom_node(atom),
        InitKind::Not(atom) => keyword_list("not", [atom_node(atom)], 1),
        InitKind::Assign(fluent, expr) => {
            keyword_list("=", [fluent_node(fluent), num_expr_node(expr)], 1)
        }
        InitKind::AssignObject(fluent, value) => {
            keyword_list("=", [fluent_node(fluent), name_node(value)], 1)
        }
        InitKind::At(time, inner) => {
            keyword_list("at", [text(time.lexeme.clone()), init_node(inner)], 2)
        }
    };
    node.with_trivia(&element.trivia)
}

/// `:keyword value` kept together on one line.
fn field(keyword: &str, value: Node) -> Node {
    line(vec![text(keyword), value])
}

fn action_node(action: &Action) -> Node {
    let keyword = match action.kind {
        ActionKind::Action => ":action",
        ActionKind::Process => ":process",
        ActionKind::Event => ":event",
    };
    let mut items = vec![text(keyword), name_node(&action.name)];
    items.push(field(":parameters", variables_node(&action.parameters)));
    if let Some(precondition) = &action.precondition {
        items.push(field(":precondition", gd_node(precondition)));
    }
    if let Some(effect) = &action.effect {
        items.push(field(":effect", effect_node(effect)));
    }
    broken_list(items, 2).with_trivia(&action.trivia)
}

fn durative_node(action: &DurativeAction) -> Node {
    let mut items = vec![text(":durative-action"), name_node(&action.name)];
    items.push(field(":parameters", variables_node(&action.parameters)));
    if let Some(duration) = &action.duration {
        items.push(field(":duration", gd_node(duration)));
    }
    if let Some(condition) = &action.condition {
        items.push(field(":condition", gd_node(condition)));
    }
    if let Some(effect) = &action.effect {
        items.push(field(":effect", effect_node(effect)));
    }
    broken_list(items, 2).with_trivia(&action.trivia)
}

fn derived_node(derived: &Derived) -> Node {
    let items = vec![
        text(":derived"),
        skeleton_node(&derived.head),
        gd_node(&derived.body),
    ];
    list(items, 2).with_trivia(&derived.trivia)
}

fn structure_node(structure: &Structure) -> Node {
    match structure {
        Structure::Action(action) => action_node(action),
        Structure::Durative(action) => durative_node(action),
        Structure::Derived(derived) => derived_node(derived),
    }
}

/// The comments of the section `kind`, if it was written. A section written
/// twice is read as one, so its comments are merged.
fn section_trivia(sections: &[Section], kind: SectionKind) -> Option<Trivia> {
    merge_trivia(
        sections
            .iter()
            .filter(|it| it.kind == kind)
            .map(|it| &it.trivia),
    )
}

/// All leading comments, then all trailing comments; `None` for no trivia.
pub(crate) fn merge_trivia<'a>(trivias: impl Iterator<Item = &'a Trivia>) -> Option<Trivia> {
    let mut res: Option<Trivia> = None;
    for trivia in trivias {
        let merged = res.get_or_insert_with(Trivia::default);
        merged.leading.extend(trivia.leading.iter().cloned());
        merged.trailing.extend(trivia.trailing.iter().cloned());
    }
    res
}

/// A section node when the section has content or was written.
fn section(sections: &[Section], kind: SectionKind, keyword: &str, items: Vec<Node>) -> Vec<Node> {
    let trivia = section_trivia(sections, kind);
    if items.is_empty() && trivia.is_none() {
        return Vec::new();
    }
    let node = keyword_list(keyword, items, 1);
    vec![match &trivia {
        Some(trivia) => node.with_trivia(trivia),
        None => node,
    }]
}

/// A typed-list section. An untyped entry followed by a typed one (which
/// a section written twice can produce) cannot share one list, since
/// `a b - t` gives `a` the type `t` too, so such a list is written as
/// several sections of the same kind, which the parser reads as one.
fn typed_section(
    sections: &[Section],
    kind: SectionKind,
    keyword: &str,
    entries: &[TypedName],
) -> Vec<Node> {
    let mut chunks: Vec<&[TypedName]> = Vec::new();
    let mut start = 0;
    for idx in 1..entries.len() {
        if entries[idx - 1].ty.is_none() && entries[idx].ty.is_some() {
            chunks.push(&entries[start..idx]);
            start = idx;
        }
    }
    chunks.push(&entries[start..]);
    let mut res = section(sections, kind, keyword, typed_names(chunks[0]));
    for chunk in &chunks[1..] {
        res.push(keyword_list(keyword, typed_names(chunk), 1));
    }
    res
}

/// `:functions`, split like [`typed_section`] where an untyped declaration
/// precedes a typed one.
fn function_section(sections: &[Section], decls: &[FunctionDecl]) -> Vec<Node> {
    let mut chunks: Vec<&[FunctionDecl]> = Vec::new();
    let mut start = 0;
    for idx in 1..decls.len() {
        let untyped_then_typed =
            decls[idx - 1].ty == FunctionType::Implicit && decls[idx].ty != FunctionType::Implicit;
        if untyped_then_typed {
            chunks.push(&decls[start..idx]);
            start = idx;
        }
    }
    chunks.push(&decls[start..]);
    let keyword = ":functions";
    let mut res = section(
        sections,
        SectionKind::Functions,
        keyword,
        function_decls(chunks[0]),
    );
    for chunk in &chunks[1..] {
        res.push(keyword_list(keyword, function_decls(chunk), 1));
    }
    res
}

fn init_section(elements: &[InitElement], trivia: &Trivia) -> Node {
    keyword_list(":init", elements.iter().map(init_node), 1).with_trivia(trivia)
}

fn header(keyword: &str, name: &Name, trivia: Option<Trivia>) -> Node {
    let node = list(vec![text(keyword), name_node(name)], 1);
    match trivia {
        Some(trivia) => node.with_trivia(&trivia),
        None => node,
    }
}

fn domain_doc(domain: &Domain) -> Node {
    let sections = &domain.sections;
    let mut items = vec![
        text("define"),
        header(
            "domain",
            &domain.name,
            section_trivia(sections, SectionKind::Name),
        ),
    ];
    let requirements = domain.requirements.iter().map(name_node).collect();
    let predicates = domain.predicates.iter().map(skeleton_node).collect();
    let constraints = domain.constraints.iter().map(gd_node).collect();
    items.extend(
        [
            section(
                sections,
                SectionKind::Requirements,
                ":requirements",
                requirements,
            ),
            typed_section(sections, SectionKind::Types, ":types", &domain.types),
            typed_section(
                sections,
                SectionKind::Constants,
                ":constants",
                &domain.constants,
            ),
            section(sections, SectionKind::Predicates, ":predicates", predicates),
            function_section(sections, &domain.functions),
            section(
                sections,
                SectionKind::Constraints,
                ":constraints",
                constraints,
            ),
        ]
        .into_iter()
        .flatten(),
    );
    for structure in &domain.structures {
        let mut node = structure_node(structure);
        node.blank_before = true;
        items.push(node);
    }
    broken_list(items, 2).with_trivia(&domain.trivia)
}

fn problem_doc(problem: &Problem) -> Node {
    let sections = &problem.sections;
    let mut items = vec![
        text("define"),
        header(
            "problem",
            &problem.name,
            section_trivia(sections, SectionKind::Name),
        ),
    ];
    // A problem without `(:domain ...)` parses to an empty name; printing
    // `(:domain )` would not read back.
    let domain_trivia = section_trivia(sections, SectionKind::DomainRef);
    if domain_trivia.is_some() || !problem.domain.text.is_empty() {
        items.push(header(":domain", &problem.domain, domain_trivia));
    }
    let requirements = problem.requirements.iter().map(name_node).collect();
    items.extend(
        [
            section(
                sections,
                SectionKind::Requirements,
                ":requirements",
                requirements,
            ),
            typed_section(sections, SectionKind::Objects, ":objects", &problem.objects),
            section(
                sections,
                SectionKind::Init,
                ":init",
                problem.init.iter().map(init_node).collect(),
            ),
            section(
                sections,
                SectionKind::Goal,
                ":goal",
                problem.goal.iter().map(gd_node).collect(),
            ),
            section(
                sections,
                SectionKind::Constraints,
                ":constraints",
                problem.constraints.iter().map(gd_node).collect(),
            ),
            problem
                .metric
                .iter()
                .map(|metric| {
                    let direction = match metric.optimization {
                        Optimization::Minimize => "minimize",
                        Optimization::Maximize => "maximize",
                    };
                    let node =
                        keyword_list(":metric", [text(direction), num_expr_node(&metric.expr)], 2);
                    match section_trivia(sections, SectionKind::Metric) {
                        Some(trivia) => node.with_trivia(&trivia),
                        None => node,
                    }
                })
                .collect(),
        ]
        .into_iter()
        .flatten(),
    );
    broken_list(items, 2).with_trivia(&problem.trivia)
}

// ---------------------------------------------------------------------
// Layout.

fn render(node: &Node, column: usize, line_indent: usize) -> String {
    let mut out = Out {
        buf: String::new(),
        column,
        after_comment: false,
    };
    out.node(node, line_indent);
    out.buf
}

struct Out {
    buf: String,
    column: usize,
    /// The last thing written was a comment: the next token needs a new line.
    after_comment: bool,
}

impl Out {
    fn write(&mut self, text: &str) {
        self.buf.push_str(text);
        self.column += text.chars().count();
    }

    fn newline(&mut self, indent: usize, blank: bool) {
        if blank {
            self.buf.push('\n');
        }
        self.buf.push('\n');
        self.buf.extend(std::iter::repeat_n(' ', indent));
        self.column = indent;
        self.after_comment = false;
    }

    /// Writes `node` with its comments. The caller has put the cursor at the
    /// start of a line (indented `indent`) when the node has leading comments.
    fn node(&mut self, node: &Node, indent: usize) {
        for comment in &node.leading {
            self.write(comment);
            self.newline(indent, false);
        }
        // The parser attaches comments before a list's `)` to the list as
        // trailing comments, so all but the last trailing comment of a list
        // go there; the last one follows the `)`.
        let n_dangling = match node.doc {
            Doc::List { .. } => node.trailing.len().saturating_sub(1),
            _ => 0,
        };
        let (dangling, after) = node.trailing.split_at(n_dangling);
        self.doc(node, indent, dangling);
        for (idx, comment) in after.iter().enumerate() {
            if idx == 0 {
                self.write(" ");
            } else {
                self.newline(indent, false);
            }
            self.write(comment);
            self.after_comment = true;
        }
    }

    fn doc(&mut self, node: &Node, indent: usize, dangling: &[String]) {
        match &node.doc {
            Doc::Text(text) => self.write(text),
            Doc::Line(nodes) => self.line(nodes, indent),
            Doc::List { items, head, .. } => match node.flat {
                Some(width) if dangling.is_empty() && self.column + width <= WIDTH => {
                    self.flat(node)
                }
                _ => self.broken(items, *head, indent, dangling),
            },
        }
    }

    fn line(&mut self, nodes: &[Node], indent: usize) {
        let continuation = indent + INDENT;
        let mut line_indent = indent;
        for (idx, node) in nodes.iter().enumerate() {
            if idx > 0 {
                let too_long = matches!(node.doc, Doc::Text(_))
                    && node
                        .flat
                        .is_some_and(|width| self.column + 1 + width > WIDTH);
                if self.after_comment || node.has_leading() || too_long {
                    self.newline(continuation, false);
                    line_indent = continuation;
                } else {
                    self.write(" ");
                }
            }
            self.node(node, line_indent);
        }
    }

    fn broken(&mut self, items: &[Node], head: usize, indent: usize, dangling: &[String]) {
        let body_indent = indent + INDENT;
        // A head item with a comment before it cannot stay on the opening line.
        let head = items
            .iter()
            .take(head)
            .position(Node::has_leading)
            .unwrap_or(head.min(items.len()));
        self.write("(");
        let mut line_indent = indent;
        for (idx, item) in items.iter().enumerate() {
            if idx < head {
                if idx > 0 {
                    if self.after_comment {
                        self.newline(body_indent, false);
                        line_indent = body_indent;
                    } else {
                        self.write(" ");
                    }
                }
                self.node(item, line_indent);
            } else {
                self.newline(body_indent, item.blank_before);
                self.node(item, body_indent);
            }
        }
        for comment in dangling {
            self.newline(body_indent, false);
            self.write(comment);
            self.after_comment = true;
        }
        if self.after_comment {
            self.newline(indent, false);
        }
        self.write(")");
    }

    fn flat(&mut self, node: &Node) {
        match &node.doc {
            Doc::Text(text) => self.write(text),
            Doc::Line(nodes) => {
                for (idx, node) in nodes.iter().enumerate() {
                    if idx > 0 {
                        self.write(" ");
                    }
                    self.flat(node);
                }
            }
            Doc::List { items, .. } => {
                self.write("(");
                for (idx, item) in items.iter().enumerate() {
                    if idx > 0 {
                        self.write(" ");
                    }
                    self.flat(item);
                }
                self.write(")");
            }
        }
    }
}
