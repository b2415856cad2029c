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
//!    normal form, one operator per disjunct (a disjunction too large to
//!    multiply out becomes an auxiliary derived fact); rules of derived
//!    predicates are instantiated like actions that add their head;
//! 3. [`reach`]: relaxed reachability, propositional plus optimistic interval
//!    arithmetic for fluents (increases go straight to infinity, as in
//!    AIBR's asymptotic relaxation), dropping unreachable operators;
//! 4. [`finish`]: fold fluents no reachable operator changes, derive action
//!    costs from the metric, drop fluents nothing reads, and renumber facts
//!    and fluents densely;
//! 5. [`relevance`]: backward relevance analysis, dropping operators whose
//!    effects cannot matter for the goal.

mod compress;
mod finish;
mod instantiate;
mod lifted;
mod reach;
mod relevance;

use crate::search::{Limits, Status};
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
    /// The problem has no `:goal`.
    #[error("the problem has no :goal")]
    MissingGoal {
        /// The problem's span.
        span: Span,
    },
    /// An `:init` value that is undefined (a division by zero) or not
    /// finite.
    #[error("the initial value of `{fluent}` is undefined (division by zero) or not finite")]
    UndefinedInit {
        /// The function.
        fluent: String,
        /// The value's expression.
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
            | GroundError::MissingGoal { span }
            | GroundError::UndefinedInit { span, .. } => *span,
        }
    }
}

/// Why grounding stopped without a task.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Halt {
    /// The input cannot be grounded.
    Error(GroundError),
    /// A time or memory limit, or cancellation ([`Status::Timeout`],
    /// [`Status::MemoryLimit`], [`Status::Cancelled`]).
    Limit(Status),
}

impl From<GroundError> for Halt {
    fn from(error: GroundError) -> Halt {
        Halt::Error(error)
    }
}

/// Counts reported by grounding.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct GroundStats {
    /// Operators instantiated before reachability pruning.
    pub n_instantiated: usize,
    /// Operators left after pruning.
    pub n_ops: usize,
}

/// The ground actions of a task as names, `(action, [object, ...])`,
/// lowercased: for checking the grounder against an independent reference.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Instances {
    /// Every binding instantiation kept (its static preconditions can hold).
    pub instantiated: std::collections::BTreeSet<(String, Vec<String>)>,
    /// Those the relaxed reachability analysis keeps.
    pub reachable: std::collections::BTreeSet<(String, Vec<String>)>,
}

/// The instantiated and the relaxed-reachable ground actions of a task
/// (before fluent folding and relevance pruning, which drop actions for
/// reasons a reference grounder need not model).
pub fn instances(domain: &ast::Domain, problem: &ast::Problem) -> Result<Instances, GroundError> {
    let (lifted, raw, reached) =
        instantiate_and_reach(domain, problem, &Limits::none(), false, false).map_err(unlimited)?;
    let name = |op: &instantiate::RawOp| {
        (
            lifted.actions[op.action as usize].name.to_ascii_lowercase(),
            op.args
                .iter()
                .map(|&it| lifted.objects[it as usize].to_ascii_lowercase())
                .collect::<Vec<_>>(),
        )
    };
    let mut res = Instances::default();
    for (op, &reachable) in raw.ops.iter().zip(&reached.ops) {
        if reachable {
            res.reachable.insert(name(op));
        }
        res.instantiated.insert(name(op));
    }
    Ok(res)
}

/// Grounds `problem` against `domain`.
pub fn ground(domain: &ast::Domain, problem: &ast::Problem) -> Result<Task, GroundError> {
    ground_with_stats(domain, problem).map(|it| it.0)
}

/// [`ground`], also returning counts.
pub(crate) fn ground_with_stats(
    domain: &ast::Domain,
    problem: &ast::Problem,
) -> Result<(Task, GroundStats), GroundError> {
    ground_within(domain, problem, &Limits::none()).map_err(unlimited)
}

/// The error of a grounding run without limits, which no limit can stop.
fn unlimited(halt: Halt) -> GroundError {
    match halt {
        Halt::Error(error) => error,
        Halt::Limit(status) => unreachable!("grounding without limits stopped: {status:?}"),
    }
}

/// Steps 1-3 of the pipeline: the lifted task, its instantiation and what
/// relaxed reachability keeps of it.
fn instantiate_and_reach(
    domain: &ast::Domain,
    problem: &ast::Problem,
    limits: &Limits,
    snap: bool,
    tils: bool,
) -> Result<(lifted::LiftedTask, instantiate::RawTask, reach::Reached), Halt> {
    let mut lifted = lifted::LiftedTask::build(domain, problem)?;
    // Timed literals need a search that orders them and a schedule that
    // puts them at their times: the snap actions', or the compression's
    // scheduled on snap actions (`ground_timed`).
    if let Some(til) = lifted.tils.first().filter(|_| !snap && !tils) {
        return Err(Halt::Error(GroundError::Unsupported {
            construct: "timed initial literals in a sequential plan".into(),
            span: til.span,
        }));
    }
    lifted.snap = snap && (lifted.temporal || !lifted.tils.is_empty());
    lifted.emit_tils = tils;
    let raw = instantiate::instantiate(&lifted, limits)?;
    let reached = reach::reachable(&raw, limits)?;
    Ok((lifted, raw, reached))
}

/// [`ground_with_stats`] under `limits` (polled while bindings are
/// enumerated and during reachability).
pub(crate) fn ground_within(
    domain: &ast::Domain,
    problem: &ast::Problem,
    limits: &Limits,
) -> Result<(Task, GroundStats), Halt> {
    ground_as(domain, problem, limits, false)
}

/// [`ground_within`], durative actions as snap actions (a start and an
/// end operator each, for the temporal search) when `snap` is set, else
/// compressed into one operator each.
pub(crate) fn ground_as(
    domain: &ast::Domain,
    problem: &ast::Problem,
    limits: &Limits,
    snap: bool,
) -> Result<(Task, GroundStats), Halt> {
    ground_mode(domain, problem, limits, snap, false)
}

/// [`ground_within`] with the timed literals as operators (each requires
/// the one before, so a sequential plan applies them in time order): the
/// compressed task of the temporally simple path for a problem with
/// timed literals, whose plans are scheduled on the snap actions.
pub(crate) fn ground_timed(
    domain: &ast::Domain,
    problem: &ast::Problem,
    limits: &Limits,
) -> Result<(Task, GroundStats), Halt> {
    ground_mode(domain, problem, limits, false, true)
}

fn ground_mode(
    domain: &ast::Domain,
    problem: &ast::Problem,
    limits: &Limits,
    snap: bool,
    tils: bool,
) -> Result<(Task, GroundStats), Halt> {
    let (lifted, raw, reached) = instantiate_and_reach(domain, problem, limits, snap, tils)?;
    let n_instantiated = raw.ops.len();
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
