//! Diagnostic codes: one [`Code`] per kind of problem, so a code is
//! written once and a typo in one is a compile error.
//!
//! ```
//! use pddl_parse::{parse_domain, Code, FileId};
//!
//! let parse = parse_domain("(define (domain d) (:predicates (p))", FileId(0));
//! assert_eq!(parse.diagnostics[0].code, Code::UnclosedList);
//! assert_eq!(Code::UnclosedList.to_string(), "unclosed-list");
//! ```

/// Declares [`Code`] with its text and [`Code::ALL`] from one list, so the
/// three cannot disagree.
macro_rules! codes {
    ($($(#[$doc:meta])* $variant:ident => $text:literal,)*) => {
        /// A diagnostic's stable code: shown in brackets after the severity
        /// (`error[unknown-predicate]: ...`), and what tests and scripts
        /// match on. The text of a code never changes; a new kind of
        /// problem gets a new code.
        ///
        /// Each variant is the text's words in PascalCase (`unknown-type`
        /// is `UnknownType`). Severities are given where a code is raised;
        /// a code is an error unless its doc says otherwise.
        #[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Code {
            $($(#[$doc])* $variant,)*
        }

        impl Code {
            /// Every code, in declaration order.
            pub const ALL: &'static [Code] = &[$(Code::$variant),*];

            /// The kebab-case text, e.g. `unknown-predicate`.
            pub const fn as_str(self) -> &'static str {
                match self {
                    $(Code::$variant => $text,)*
                }
            }

            #[cfg(test)]
            fn variant_name(self) -> &'static str {
                match self {
                    $(Code::$variant => stringify!($variant),)*
                }
            }
        }
    };
}

codes! {
    // Reading the bytes and the s-expression layer (`SourceMap`, `sexpr`).
    /// A file's bytes are not UTF-8; it is read with each bad sequence
    /// replaced by U+FFFD.
    InvalidUtf8 => "invalid-utf8",
    /// A character that no PDDL token starts with, outside a comment.
    UnexpectedCharacter => "unexpected-character",
    /// A `(` that is still open at the end of the file.
    UnclosedList => "unclosed-list",
    /// A `)` with no `(` to close.
    UnexpectedCloseParen => "unexpected-close-paren",
    /// Lists nested deeper than `MAX_NESTING_DEPTH`; the list is skipped.
    NestingTooDeep => "nesting-too-deep",
    /// Warning: a `?variable` glued to the atom before it, as in
    /// `(at?r)`, read as two atoms.
    MissingSpace => "missing-space",

    // Lowering the tree into a domain or problem (`lower`).
    /// A domain where a problem was expected, or the other way round.
    WrongFileKind => "wrong-file-kind",
    /// Anything after the `(define ...)` form.
    ExtraTopLevel => "extra-top-level",
    /// A file that does not start with `(define ...)`, or is empty.
    ExpectedDefine => "expected-define",
    /// `define` not followed by `(domain NAME)` or `(problem NAME)`.
    ExpectedHeader => "expected-header",
    /// Something after the name in a `(domain NAME)` or `(problem NAME)`
    /// header.
    UnexpectedItem => "unexpected-item",
    /// A problem without `(:domain NAME)`.
    MissingDomainRef => "missing-domain-ref",
    /// A body element that is not a `(:keyword ...)` section.
    ExpectedSection => "expected-section",
    /// Warning: a section given twice; both are read.
    DuplicateSection => "duplicate-section",
    /// A problem section in a domain, or a domain section in a problem.
    MisplacedSection => "misplaced-section",
    /// A `(:keyword ...)` section that PDDL does not define.
    UnknownSection => "unknown-section",
    /// Something other than a `:flag` in `:requirements`.
    ExpectedRequirement => "expected-requirement",
    /// A `:keyword` that the action (or other structure) does not take.
    UnexpectedKey => "unexpected-key",
    /// Something other than a `:keyword` where a structure's next key was
    /// expected.
    ExpectedKey => "expected-key",
    /// A structure's `:keyword` with no value after it.
    MissingValue => "missing-value",
    /// A structure's `:keyword` given twice.
    DuplicateKey => "duplicate-key",
    /// Something other than a name in a typed list of names, or a `-`
    /// with no name before it.
    ExpectedName => "expected-name",
    /// Something other than a `?variable` in a parameter or variable list,
    /// or no list at all.
    ExpectedVariable => "expected-variable",
    /// Warning: `-type` written without a space in a typed list, read as
    /// `- type`.
    DashedTypeName => "dashed-type-name",
    /// A missing or malformed type after `-` or in `(either ...)`.
    ExpectedType => "expected-type",
    /// A malformed predicate or function declaration
    /// `(NAME ?x - type ...)`.
    ExpectedSkeleton => "expected-skeleton",
    /// Something other than an object name or a `?variable` as an
    /// argument.
    ExpectedTerm => "expected-term",
    /// A malformed goal or precondition.
    ExpectedGoal => "expected-goal",
    /// A malformed atom `(PREDICATE ...)`.
    ExpectedAtom => "expected-atom",
    /// A malformed effect.
    ExpectedEffect => "expected-effect",
    /// A malformed numeric expression.
    ExpectedExpression => "expected-expression",
    /// Something other than a fluent `(f ...)` where one is assigned or
    /// read.
    ExpectedFluent => "expected-fluent",
    /// An operator with the wrong number of arguments: a connective or
    /// comparison of fixed arity, an arithmetic operator, a modal
    /// operator, `preference`.
    WrongOperandCount => "wrong-operand-count",
    /// Warning: `(+ x)` or `(* x)` with one operand, read as the operand.
    SingleOperand => "single-operand",
    /// Something other than a number where a trajectory constraint takes
    /// one (`within`, `hold-after`, ...).
    ExpectedNumber => "expected-number",
    /// A malformed element of `:init`.
    ExpectedInitElement => "expected-init-element",
    /// A `:metric` that is not `minimize` or `maximize`.
    ExpectedMetric => "expected-metric",

    // Semantic checks (`check_domain`, `check_problem`).
    /// A type that is its own supertype.
    TypeCycle => "type-cycle",
    /// Warning: a type declared twice in `:types`.
    DuplicateType => "duplicate-type",
    /// A type used but not declared in `:types`.
    UnknownType => "unknown-type",
    /// A problem object declared twice; a warning when the second
    /// declaration gives another type (the object then has both, as VAL
    /// reads it). Constants follow the same rule.
    DuplicateObject => "duplicate-object",
    /// A domain constant declared twice.
    DuplicateConstant => "duplicate-constant",
    /// A predicate declared twice.
    DuplicatePredicate => "duplicate-predicate",
    /// A function declared twice.
    DuplicateFunction => "duplicate-function",
    /// A `?variable` listed twice in one list: an error where it binds
    /// variables (an action's, a quantifier's), a warning in a predicate
    /// or function declaration.
    DuplicateParameter => "duplicate-parameter",
    /// Two actions (or durative actions, processes, events) with one
    /// name.
    DuplicateAction => "duplicate-action",
    /// A `?variable` used where no parameter or quantifier binds it.
    UndeclaredParameter => "undeclared-parameter",
    /// A name in a problem that is neither an object nor a domain
    /// constant.
    UnknownObject => "unknown-object",
    /// A name in a domain that is not one of its `:constants`.
    UnknownConstant => "unknown-constant",
    /// A predicate or function given the wrong number of arguments.
    WrongArity => "wrong-arity",
    /// An argument whose type does not fit its parameter's.
    WrongArgumentType => "wrong-argument-type",
    /// A predicate not declared in `:predicates`.
    UnknownPredicate => "unknown-predicate",
    /// A fluent that an effect assigns but `:functions` does not declare.
    UndeclaredFluent => "undeclared-fluent",
    /// A function read but not declared in `:functions`.
    UnknownFunction => "unknown-function",
    /// A `:requirements` flag that PDDL does not define.
    UnknownRequirement => "unknown-requirement",
    /// Warning: a feature used without the requirement flag that
    /// declares it.
    MissingRequirement => "missing-requirement",
    /// Warning: a domain that uses features beyond `:strips` and has no
    /// `:requirements` section (one warning listing every flag needed).
    NoRequirements => "no-requirements",
    /// A problem's `(:domain NAME)` that names another domain; a warning
    /// when the names differ only in `-` and `_`.
    DomainNameMismatch => "domain-name-mismatch",
    /// Warning: `:init` assigns a function the domain does not declare
    /// (once per function).
    UndeclaredInitFunction => "undeclared-init-function",
    /// Warning: a problem object with the name of a domain constant.
    ObjectRedeclaresConstant => "object-redeclares-constant",
    /// One action writing one fluent twice, an `assign` among the writes,
    /// with identical arguments in one happening.
    ConflictingEffects => "conflicting-effects",
    /// An effect that adds or deletes `(= a b)`.
    EqualityInEffect => "equality-in-effect",
    /// A problem without a `:goal` section.
    MissingGoal => "missing-goal",
    /// A number literal beyond the largest finite 64-bit float (`1e400`).
    NumberOutOfRange => "number-out-of-range",
    /// An `:init` value that is not a finite number (`(/ 1 0)`).
    UndefinedInitValue => "undefined-init-value",
    /// Warning: a function read by an action or the goal that never has
    /// a value (no `:init` entry, no effect assigns it).
    NeverDefinedFunction => "never-defined-function",
    /// Warning: a function updated by `increase`, `decrease` or
    /// `scale-*` that `:init` never sets (VAL's reading starts it at 0).
    UpdateOfUnsetFluent => "update-of-unset-fluent",
    /// Warning: an object or constant named by a PDDL keyword (`number`,
    /// `either`, `undefined`), which other tools may misread.
    ReservedName => "reserved-name",
    /// Warning: a declared name (domain, problem, type, constant, object,
    /// predicate, function, action) outside PDDL's grammar (a letter, then
    /// letters, digits, `-`, `_`), such as `open-5-9.01`, which VAL's
    /// parser cannot read.
    NameOutsideGrammar => "name-outside-grammar",

    // Raised by the binary.
    /// `plan`: the planner cannot ground the task (a construct outside
    /// its fragment, an undefined name, a double assignment, no goal).
    CannotPlan => "cannot-plan",
}

impl std::fmt::Display for Code {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// The text, quoted, as `Debug` showed the code when it was a string: a
/// `{:?}` of a diagnostic prints what the user sees in brackets.
impl std::fmt::Debug for Code {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(self.as_str(), f)
    }
}

#[cfg(test)]
mod tests {
    use super::Code;

    #[test]
    fn texts_are_unique_kebab_case() {
        let mut seen = std::collections::HashSet::new();
        for code in Code::ALL {
            let text = code.as_str();
            assert!(seen.insert(text), "`{text}` is the text of two codes");
            let words_ok = text.split('-').all(|word| {
                word.starts_with(|ch: char| ch.is_ascii_lowercase())
                    && word
                        .chars()
                        .all(|ch| ch.is_ascii_lowercase() || ch.is_ascii_digit())
            });
            assert!(words_ok, "`{text}` is not kebab-case");
            assert_eq!(code.to_string(), text);
            assert_eq!(format!("{code:?}"), format!("{text:?}"));
        }
        assert_eq!(seen.len(), Code::ALL.len());
    }

    /// The scan for the parser's codes in `tests/it/invalid.rs` relies
    /// on this.
    #[test]
    fn variants_are_their_text_in_pascal_case() {
        for code in Code::ALL {
            let pascal: String = code
                .as_str()
                .split('-')
                .map(|word| word[..1].to_ascii_uppercase() + &word[1..])
                .collect();
            assert_eq!(code.variant_name(), pascal);
        }
    }
}
