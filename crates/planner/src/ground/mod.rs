//! Grounding: AST -> [`Task`].
//!
//! Pipeline (each step in its own module):
//! 1. [`lifted`]: resolve names to ids, build the type table, decide which
//!    predicates and functions are static (no effect mentions them), and
//!    compile conditions to negation normal form with resolved variables;
//! 2. [`instantiate`]: enumerate parameter bindings one parameter at a time,
//!    checking static preconditions as soon as their variables are bound,
//!    then instantiate conditions (static atoms and fluents folded into
//!    constants, quantifiers expanded) and split them into disjunctive
//!    normal form, one operator per disjunct;
//! 3. [`reach`]: relaxed reachability, propositional plus optimistic interval
//!    arithmetic for fluents (increases go straight to infinity, as in
//!    AIBR's asymptotic relaxation), dropping unreachable operators;
//! 4. [`finish`]: fold fluents no reachable operator changes, derive action
//!    costs from the metric, drop fluents nothing reads, and renumber facts
//!    and fluents densely;
//! 5. [`relevance`]: backward relevance analysis, dropping operators whose
//!    effects cannot matter for the goal.

mod finish;
mod instantiate;
mod lifted;
mod reach;
mod relevance;

use crate::task::Task;
pub(crate) use instantiate::add_linear;
use pddl_parse::ast;
use pddl_parse::Span;

/// Why a domain/problem pair could not be grounded.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GroundError {
    /// A construct the planner cannot plan with.
    #[error("the planner does not support {construct}")]
    Unsupported {
        /// What it is, in PDDL terms (`durative actions`, `:process`, ...).
        construct: String,
        /// Where it was.
        span: Span,
    },
    /// A name that is not declared.
    #[error("undefined {kind} `{name}`")]
    Undefined {
        /// `predicate`, `function`, `object`, `variable`, `type`.
        kind: &'static str,
        /// The name as written.
        name: String,
        /// Where it was.
        span: Span,
    },
    /// Wrong number of arguments.
    #[error("`{name}` takes {expected} arguments, found {found}")]
    Arity {
        /// The predicate or function.
        name: String,
        /// Declared arity.
        expected: usize,
        /// Given.
        found: usize,
        /// Where it was.
        span: Span,
    },
    /// One action assigns a fluent twice (or assigns and updates it).
    #[error("action `{action}` assigns `{fluent}` more than once")]
    DoubleAssignment {
        /// The ground action, `(name args)`.
        action: String,
        /// The fluent, `(f args)`.
        fluent: String,
        /// The action's span.
        span: Span,
    },
    /// The problem has no `:goal`.
    #[error("the problem has no :goal")]
    MissingGoal {
        /// The problem's span.
        span: Span,
    },
    /// A condition's disjunctive normal form is too large.
    #[error("a condition expands to more than {limit} disjuncts")]
    TooLarge {
        /// The cap.
        limit: usize,
        /// The condition.
        span: Span,
    },
}

impl GroundError {
    /// Where the error is.
    pub fn span(&self) -> Span {
        match self {
            GroundError::Unsupported { span, .. }
            | GroundError::Undefined { span, .. }
            | GroundError::Arity { span, .. }
            | GroundError::DoubleAssignment { span, .. }
            | GroundError::MissingGoal { span }
            | GroundError::TooLarge { span, .. } => *span,
        }
    }
}

/// Counts reported by grounding.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GroundStats {
    /// Operators instantiated before reachability pruning.
    pub n_instantiated: usize,
    /// Operators left after pruning.
    pub n_ops: usize,
}

/// Grounds `problem` against `domain`.
pub fn ground(domain: &ast::Domain, problem: &ast::Problem) -> Result<Task, GroundError> {
    ground_with_stats(domain, problem).map(|it| it.0)
}

/// [`ground`], also returning counts.
pub fn ground_with_stats(
    domain: &ast::Domain,
    problem: &ast::Problem,
) -> Result<(Task, GroundStats), GroundError> {
    let lifted = lifted::LiftedTask::build(domain, problem)?;
    let raw = instantiate::instantiate(&lifted)?;
    let n_instantiated = raw.ops.len();
    let reached = reach::reachable(&raw);
    let mut task = finish::finish(&lifted, raw, &reached)?;
    relevance::prune_irrelevant(&mut task);
    let n_ops = task.ops.len();
    Ok((
        task,
        GroundStats {
            n_instantiated,
            n_ops,
        },
    ))
}
