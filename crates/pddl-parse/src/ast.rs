//! The owned PDDL syntax tree.
//!
//! Every node has a [`Span`]; nodes that can carry comments have a
//! [`Trivia`]. Identifiers keep their spelling (for printing) and compare
//! case-insensitively through [`Name::key`] and [`Name::is`]. Number
//! literals keep their lexeme so that reprinting `1.50` does not turn it
//! into `1.5`. The tree holds no lifetimes and no analysis results, so the
//! `adkra` crate can edit it freely.
//!
//! Comment attachment: a comment on a line of its own leads the next node
//! that has a `Trivia`; an end-of-line comment trails the node it follows.
//! Comments inside nodes without trivia (numeric expressions, atoms, typed
//! lists of an action's parameters) attach to the nearest enclosing node
//! that has one.

use std::borrow::Cow;

use crate::span::Span;

/// A `;` comment, with its text exactly as written (starting at `;`, without
/// the line break).
#[derive(Clone, Debug, PartialEq)]
pub struct Comment {
    /// The comment text, starting with `;`.
    pub text: String,
    /// Where it was.
    pub span: Span,
}

/// Comments attached to a node.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trivia {
    /// Whole-line comments before the node.
    pub leading: Vec<Comment>,
    /// Comments after the node on the same line as its end.
    pub trailing: Vec<Comment>,
}

impl Trivia {
    /// Whether no comment is attached.
    pub fn is_empty(&self) -> bool {
        self.leading.is_empty() && self.trailing.is_empty()
    }
}

/// An identifier: a name, a `?variable` (the text keeps the `?`), or a
/// `:keyword` (the text keeps the `:`).
#[derive(Clone, Debug, PartialEq)]
pub struct Name {
    /// The spelling from the source.
    pub text: String,
    /// Where it was.
    pub span: Span,
}

impl Name {
    /// A name with no source position, for nodes built by edits.
    pub fn synthetic(text: impl Into<String>) -> Name {
        Name {
            text: text.into(),
            span: Span::SYNTHETIC,
        }
    }

    /// The case-folded form used for every comparison and lookup. Borrowed
    /// when the spelling is lower case already, as nearly every PDDL file
    /// writes it, so lookups allocate only for the rare upper-case name.
    pub fn key(&self) -> Cow<'_, str> {
        if self.text.bytes().any(|it| it.is_ascii_uppercase()) {
            Cow::Owned(self.text.to_ascii_lowercase())
        } else {
            Cow::Borrowed(&self.text)
        }
    }

    /// Case-insensitive comparison with a string.
    pub fn is(&self, other: &str) -> bool {
        self.text.eq_ignore_ascii_case(other)
    }
}

/// A number literal. BNF: `<number>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Number {
    /// The value as `f64`.
    pub value: f64,
    /// The spelling from the source (`1.50`, `-3`, `.5`, `1e3`). Edits set
    /// it to the shortest spelling that round-trips the new value.
    pub lexeme: String,
    /// Where it was.
    pub span: Span,
}

impl Number {
    /// A literal built by an edit, spelled the shortest way that reads back
    /// as exactly `value` (integers without a decimal point).
    pub fn synthetic(value: f64) -> Number {
        Number {
            value,
            lexeme: format_number(value),
            span: Span::SYNTHETIC,
        }
    }
}

/// The spelling the printer and edits use for a computed value: integers
/// without a fraction, otherwise Rust's shortest round-trip form.
pub fn format_number(value: f64) -> String {
    if value == value.trunc() && value.abs() < 1e15 {
        format!("{}", value as i64)
    } else {
        format!("{value}")
    }
}

/// A type: BNF `<type>`, a primitive name or `(either t1 t2 ...)`.
#[derive(Clone, Debug, PartialEq)]
pub enum Type {
    /// A single type name.
    Name(Name),
    /// `(either t1 t2 ...)`, with the span of the whole list.
    Either(Vec<Name>, Span),
}

/// One entry of a typed list: BNF `<typed list (x)>` flattened, so that
/// `a b - t` becomes two entries of type `t`. `ty` is `None` when no type
/// was written (the printer groups consecutive entries of equal type).
#[derive(Clone, Debug, PartialEq)]
pub struct TypedName {
    /// The declared name or variable.
    pub name: Name,
    /// Its type, if one was written.
    pub ty: Option<Type>,
    /// Comments on this entry.
    pub trivia: Trivia,
}

/// A term: BNF `<term>`, a constant/object name or a `?variable`.
#[derive(Clone, Debug, PartialEq)]
pub enum Term {
    /// An object or constant.
    Name(Name),
    /// A `?variable` (text includes the `?`).
    Variable(Name),
}

impl Term {
    /// The underlying name.
    pub fn name(&self) -> &Name {
        match self {
            Term::Name(name) | Term::Variable(name) => name,
        }
    }
}

/// `(predicate t1 ... tn)`. BNF: `<atomic formula(t)>`. Equality between
/// terms is an atom whose predicate is `=`.
#[derive(Clone, Debug, PartialEq)]
pub struct Atom {
    /// The predicate name (or `=`).
    pub predicate: Name,
    /// The arguments.
    pub args: Vec<Term>,
    /// The whole `( ... )`.
    pub span: Span,
}

/// A function application `(f t1 ... tn)`, also used for 0-ary fluents
/// such as `(total-cost)`. BNF: `<f-head>`.
#[derive(Clone, Debug, PartialEq)]
pub struct FluentTerm {
    /// The function name.
    pub function: Name,
    /// The arguments.
    pub args: Vec<Term>,
    /// The whole `( ... )` (or the bare name when written without parens).
    pub span: Span,
}

/// A predicate or function declaration: BNF `<atomic formula skeleton>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Skeleton {
    /// The declared name.
    pub name: Name,
    /// Typed parameters.
    pub params: Vec<TypedName>,
    /// The whole `( ... )`.
    pub span: Span,
    /// Comments on this declaration.
    pub trivia: Trivia,
}

/// The declared result type of a function.
#[derive(Clone, Debug, PartialEq)]
pub enum FunctionType {
    /// No `- type` written (PDDL 2.1 default: number).
    Implicit,
    /// `- number`.
    Number(Span),
    /// `- <type>`: an object fluent (PDDL 3.1).
    Object(Type),
}

/// One entry of `:functions`. BNF: `<function typed list>`.
#[derive(Clone, Debug, PartialEq)]
pub struct FunctionDecl {
    /// Name and parameters.
    pub skeleton: Skeleton,
    /// Result type.
    pub ty: FunctionType,
}

/// Binary operators of numeric expressions. BNF: `<binary-op>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ArithOp {
    /// `+` (n-ary).
    Add,
    /// `-` (binary; unary minus is [`NumExprKind::Neg`]).
    Sub,
    /// `*` (n-ary).
    Mul,
    /// `/` (binary).
    Div,
}

impl ArithOp {
    /// The PDDL spelling.
    pub fn symbol(self) -> &'static str {
        match self {
            ArithOp::Add => "+",
            ArithOp::Sub => "-",
            ArithOp::Mul => "*",
            ArithOp::Div => "/",
        }
    }
}

/// A numeric expression. BNF: `<f-exp>`.
#[derive(Clone, Debug, PartialEq)]
pub struct NumExpr {
    /// What it is.
    pub kind: NumExprKind,
    /// Where it was.
    pub span: Span,
}

/// The forms of [`NumExpr`].
#[derive(Clone, Debug, PartialEq)]
pub enum NumExprKind {
    /// A literal.
    Number(Number),
    /// A fluent `(f t1 ... tn)`.
    Fluent(FluentTerm),
    /// `(op e1 e2 ...)`; `-` and `/` have exactly two operands.
    Op(ArithOp, Vec<NumExpr>),
    /// Unary minus `(- e)`.
    Neg(Box<NumExpr>),
    /// `?duration` in durative actions.
    Duration(Span),
    /// `#t` in continuous effects.
    TimeSharp(Span),
    /// `total-time`, in metrics.
    TotalTime(Span),
    /// `(is-violated pref)`, in metrics.
    IsViolated(Name),
}

/// The five comparisons. BNF: `<binary-comp>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CompOp {
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `=`
    Eq,
    /// `>=`
    Ge,
    /// `>`
    Gt,
}

impl CompOp {
    /// The PDDL spelling.
    pub fn symbol(self) -> &'static str {
        match self {
            CompOp::Lt => "<",
            CompOp::Le => "<=",
            CompOp::Eq => "=",
            CompOp::Ge => ">=",
            CompOp::Gt => ">",
        }
    }
}

/// When a durative condition or effect applies. BNF: `<time-specifier>`
/// and `<interval>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TimeSpec {
    /// `at start`
    AtStart,
    /// `at end`
    AtEnd,
    /// `over all`
    OverAll,
}

/// PDDL 3 modal operators in `:constraints` and goals.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModalOp {
    /// `(at end GD)`
    AtEnd,
    /// `(always GD)`
    Always,
    /// `(sometime GD)`
    Sometime,
    /// `(within n GD)`
    Within,
    /// `(at-most-once GD)`
    AtMostOnce,
    /// `(sometime-after GD GD)`
    SometimeAfter,
    /// `(sometime-before GD GD)`
    SometimeBefore,
    /// `(always-within n GD GD)`
    AlwaysWithin,
    /// `(hold-during n n GD)`
    HoldDuring,
    /// `(hold-after n GD)`
    HoldAfter,
}

impl ModalOp {
    /// The PDDL spelling.
    pub fn keyword(self) -> &'static str {
        match self {
            ModalOp::AtEnd => "at end",
            ModalOp::Always => "always",
            ModalOp::Sometime => "sometime",
            ModalOp::Within => "within",
            ModalOp::AtMostOnce => "at-most-once",
            ModalOp::SometimeAfter => "sometime-after",
            ModalOp::SometimeBefore => "sometime-before",
            ModalOp::AlwaysWithin => "always-within",
            ModalOp::HoldDuring => "hold-during",
            ModalOp::HoldAfter => "hold-after",
        }
    }
}

/// A goal description. BNF: `<GD>`, also `<pre-GD>`, `<da-GD>`, `<con-GD>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Gd {
    /// What it is.
    pub kind: GdKind,
    /// Where it was.
    pub span: Span,
    /// Comments on it.
    pub trivia: Trivia,
}

impl Gd {
    /// The conjuncts of this condition, nested `and`s opened: what must all
    /// hold. Anything else (an atom, `or`, `not`, a quantifier) is one
    /// conjunct; `(and)` has none. Every tool that reads a condition
    /// conjunct by conjunct (the validator's goal report, ADKRA's bounds,
    /// the executor's truth model) counts them this way.
    pub fn conjuncts(&self) -> Vec<&Gd> {
        let mut res = Vec::new();
        self.collect_conjuncts(&mut res);
        res
    }

    /// [`Gd::conjuncts`] of an optional precondition (none: no conjunct).
    pub fn conjuncts_of(gd: Option<&Gd>) -> Vec<&Gd> {
        gd.map(Gd::conjuncts).unwrap_or_default()
    }

    fn collect_conjuncts<'g>(&'g self, res: &mut Vec<&'g Gd>) {
        match &self.kind {
            GdKind::And(parts) => parts.iter().for_each(|it| it.collect_conjuncts(res)),
            _ => res.push(self),
        }
    }
}

/// The forms of [`Gd`].
#[derive(Clone, Debug, PartialEq)]
pub enum GdKind {
    /// A predicate atom, or `(= t1 t2)` between objects.
    Atom(Atom),
    /// `(not GD)`
    Not(Box<Gd>),
    /// `(and GD*)`; `()` is an empty `And`.
    And(Vec<Gd>),
    /// `(or GD*)`
    Or(Vec<Gd>),
    /// `(imply GD GD)`
    Imply(Box<Gd>, Box<Gd>),
    /// `(exists (typed vars) GD)`
    Exists(Vec<TypedName>, Box<Gd>),
    /// `(forall (typed vars) GD)`
    Forall(Vec<TypedName>, Box<Gd>),
    /// `(op e1 e2)`: a numeric comparison.
    Compare(CompOp, NumExpr, NumExpr),
    /// `(preference [name] GD)`
    Preference(Option<Name>, Box<Gd>),
    /// `(at start GD)`, `(at end GD)`, `(over all GD)` in durative actions.
    Timed(TimeSpec, Box<Gd>),
    /// PDDL 3 modal constraint with its number arguments (`within`,
    /// `always-within`, `hold-during`, `hold-after`) and sub-goals.
    Modal(ModalOp, Vec<Number>, Vec<Gd>),
}

/// Numeric assignment operators. BNF: `<assign-op>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AssignOp {
    /// `assign`
    Assign,
    /// `increase`
    Increase,
    /// `decrease`
    Decrease,
    /// `scale-up`
    ScaleUp,
    /// `scale-down`
    ScaleDown,
}

impl AssignOp {
    /// The PDDL spelling.
    pub fn keyword(self) -> &'static str {
        match self {
            AssignOp::Assign => "assign",
            AssignOp::Increase => "increase",
            AssignOp::Decrease => "decrease",
            AssignOp::ScaleUp => "scale-up",
            AssignOp::ScaleDown => "scale-down",
        }
    }
}

/// An effect. BNF: `<effect>`, `<c-effect>`, `<da-effect>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Effect {
    /// What it is.
    pub kind: EffectKind,
    /// Where it was.
    pub span: Span,
    /// Comments on it.
    pub trivia: Trivia,
}

/// The forms of [`Effect`].
#[derive(Clone, Debug, PartialEq)]
pub enum EffectKind {
    /// An atom made true.
    Add(Atom),
    /// `(not atom)`: an atom made false.
    Delete(Atom),
    /// `(and effect*)`
    And(Vec<Effect>),
    /// `(forall (typed vars) effect)`
    Forall(Vec<TypedName>, Box<Effect>),
    /// `(when GD effect)`
    When(Gd, Box<Effect>),
    /// `(op fluent expr)`
    Assign(AssignOp, FluentTerm, NumExpr),
    /// `(assign fluent object)` for object fluents, or `(assign f undefined)`.
    AssignObject(FluentTerm, Term),
    /// `(at start effect)` / `(at end effect)` in durative actions.
    Timed(TimeSpec, Box<Effect>),
}

/// Which instantaneous structure an [`Action`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ActionKind {
    /// `:action`
    Action,
    /// `:process` (PDDL+)
    Process,
    /// `:event` (PDDL+)
    Event,
}

/// `(:action ...)`, `(:process ...)` or `(:event ...)`. BNF: `<action-def>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Action {
    /// Which keyword introduced it.
    pub kind: ActionKind,
    /// The action name.
    pub name: Name,
    /// `:parameters`.
    pub parameters: Vec<TypedName>,
    /// `:precondition`, absent when not written.
    pub precondition: Option<Gd>,
    /// `:effect`, absent when not written.
    pub effect: Option<Effect>,
    /// The whole `(:action ...)`.
    pub span: Span,
    /// Comments on the action.
    pub trivia: Trivia,
}

/// `(:durative-action ...)`. BNF: `<durative-action-def>`.
#[derive(Clone, Debug, PartialEq)]
pub struct DurativeAction {
    /// The action name.
    pub name: Name,
    /// `:parameters`.
    pub parameters: Vec<TypedName>,
    /// `:duration`, a comparison (or conjunction) over `?duration`.
    pub duration: Option<Gd>,
    /// `:condition`.
    pub condition: Option<Gd>,
    /// `:effect`.
    pub effect: Option<Effect>,
    /// The whole list.
    pub span: Span,
    /// Comments on it.
    pub trivia: Trivia,
}

/// `(:derived (p ?x - t) GD)`. BNF: `<derived-def>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Derived {
    /// The derived predicate and its parameters.
    pub head: Skeleton,
    /// The defining condition.
    pub body: Gd,
    /// The whole list.
    pub span: Span,
    /// Comments on it.
    pub trivia: Trivia,
}

/// A structure of a domain. BNF: `<structure-def>`.
// Boxing would make every match and edit noisier for a few hundred bytes.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum Structure {
    /// `:action`, `:process`, `:event`.
    Action(Action),
    /// `:durative-action`.
    Durative(DurativeAction),
    /// `:derived`.
    Derived(Derived),
}

impl Structure {
    /// The span of the whole structure.
    pub fn span(&self) -> Span {
        match self {
            Structure::Action(it) => it.span,
            Structure::Durative(it) => it.span,
            Structure::Derived(it) => it.span,
        }
    }
}

/// The sections a domain or problem can have, for [`Section`] metadata.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SectionKind {
    /// `(domain NAME)` / `(problem NAME)` header.
    Name,
    /// `(:domain NAME)` in a problem.
    DomainRef,
    /// `:requirements`
    Requirements,
    /// `:types`
    Types,
    /// `:constants`
    Constants,
    /// `:predicates`
    Predicates,
    /// `:functions`
    Functions,
    /// `:constraints`
    Constraints,
    /// `:objects`
    Objects,
    /// `:init`
    Init,
    /// `:goal`
    Goal,
    /// `:metric`
    Metric,
}

/// Where a section was and the comments before/after it. Structures carry
/// their own span and trivia instead.
#[derive(Clone, Debug, PartialEq)]
pub struct Section {
    /// Which section.
    pub kind: SectionKind,
    /// The whole `(:section ...)` list.
    pub span: Span,
    /// Comments attached to the section itself (not to its items).
    pub trivia: Trivia,
}

/// A `:requirements` flag, text including the `:`.
pub(crate) type Requirement = Name;

/// A domain file. BNF: `<domain>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    /// `(domain NAME)`.
    pub name: Name,
    /// Requirement flags in order.
    pub requirements: Vec<Requirement>,
    /// `:types`; each entry's `ty` is its supertype.
    pub types: Vec<TypedName>,
    /// `:constants`.
    pub constants: Vec<TypedName>,
    /// `:predicates`.
    pub predicates: Vec<Skeleton>,
    /// `:functions`.
    pub functions: Vec<FunctionDecl>,
    /// `:constraints` (PDDL 3).
    pub constraints: Option<Gd>,
    /// Actions, durative actions, processes, events, derived predicates, in
    /// source order.
    pub structures: Vec<Structure>,
    /// Section spans and comments, in source order.
    pub sections: Vec<Section>,
    /// The whole `(define ...)`.
    pub span: Span,
    /// Comments before `(define` and after the closing parenthesis, and
    /// comments in places with no nearer node.
    pub trivia: Trivia,
}

impl Domain {
    /// The instantaneous actions (not processes or events), in order.
    pub fn actions(&self) -> impl Iterator<Item = &Action> {
        self.structures.iter().filter_map(|it| match it {
            Structure::Action(action) if action.kind == ActionKind::Action => Some(action),
            _ => None,
        })
    }

    /// The predicate declared as `name` (case-insensitive; the first
    /// declaration if there are two).
    pub fn predicate(&self, name: &str) -> Option<&Skeleton> {
        self.predicates.iter().find(|it| it.name.is(name))
    }

    /// The function declared as `name` (case-insensitive; the first
    /// declaration if there are two).
    pub fn function(&self, name: &str) -> Option<&FunctionDecl> {
        self.functions.iter().find(|it| it.skeleton.name.is(name))
    }

    /// The action, process or event named `name` (case-insensitive).
    pub fn action(&self, name: &str) -> Option<&Action> {
        self.structures.iter().find_map(|it| match it {
            Structure::Action(action) if action.name.is(name) => Some(action),
            _ => None,
        })
    }

    /// Mutable access to the action named `name`.
    pub fn action_mut(&mut self, name: &str) -> Option<&mut Action> {
        self.structures.iter_mut().find_map(|it| match it {
            Structure::Action(action) if action.name.is(name) => Some(action),
            _ => None,
        })
    }

    /// Whether `:requirements` lists `flag` (given with its `:`).
    pub fn has_requirement(&self, flag: &str) -> bool {
        self.requirements.iter().any(|it| it.is(flag))
    }

    /// The metadata of a section, if present.
    pub fn section(&self, kind: SectionKind) -> Option<&Section> {
        self.sections.iter().find(|it| it.kind == kind)
    }
}

/// One element of `:init`. BNF: `<init-el>`.
#[derive(Clone, Debug, PartialEq)]
pub struct InitElement {
    /// What it is.
    pub kind: InitKind,
    /// Where it was.
    pub span: Span,
    /// Comments on it.
    pub trivia: Trivia,
}

/// The forms of [`InitElement`].
#[derive(Clone, Debug, PartialEq)]
pub enum InitKind {
    /// A true ground atom.
    Atom(Atom),
    /// `(not atom)`, allowed by some files.
    Not(Atom),
    /// `(= (f o1 ... on) expr)`: a numeric fluent's initial value. The
    /// expression is almost always a [`NumExprKind::Number`].
    Assign(FluentTerm, NumExpr),
    /// `(= (f o1 ... on) obj)`: an object fluent's initial value.
    AssignObject(FluentTerm, Name),
    /// `(at n literal)`: a timed initial literal (PDDL 2.2).
    At(Number, Box<InitElement>),
}

/// `:metric` direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Optimization {
    /// `minimize`
    Minimize,
    /// `maximize`
    Maximize,
}

/// `(:metric minimize|maximize expr)`. BNF: `<metric-spec>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    /// Direction.
    pub optimization: Optimization,
    /// What is optimised; `total-time`, `(total-cost)` or any expression.
    pub expr: NumExpr,
    /// The whole `(:metric ...)`.
    pub span: Span,
}

/// A problem file. BNF: `<problem>`.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem {
    /// `(problem NAME)`.
    pub name: Name,
    /// `(:domain NAME)`.
    pub domain: Name,
    /// `:requirements`, if the problem has its own.
    pub requirements: Vec<Requirement>,
    /// `:objects`.
    pub objects: Vec<TypedName>,
    /// `:init`, in source order.
    pub init: Vec<InitElement>,
    /// `:goal`.
    pub goal: Option<Gd>,
    /// `:constraints` (PDDL 3).
    pub constraints: Option<Gd>,
    /// `:metric`.
    pub metric: Option<Metric>,
    /// Section spans and comments, in source order.
    pub sections: Vec<Section>,
    /// The whole `(define ...)`.
    pub span: Span,
    /// Comments before `(define` and after the closing parenthesis, and
    /// comments in places with no nearer node.
    pub trivia: Trivia,
}

impl Problem {
    /// The metadata of a section, if present.
    pub fn section(&self, kind: SectionKind) -> Option<&Section> {
        self.sections.iter().find(|it| it.kind == kind)
    }
}

/// What a file turned out to be.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq)]
pub enum PddlFile {
    /// `(define (domain ...))`.
    Domain(Domain),
    /// `(define (problem ...))`.
    Problem(Problem),
}
