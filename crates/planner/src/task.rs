//! The ground task: what search and heuristics see. Everything is indexed by
//! dense ids; nothing here refers to the AST.
//!
//! Numeric semantics are those of [`crate::numeric`] (exact up to float
//! rounding): every comparison is normalised to `expr >= 0` or `expr > 0`
//! and decided by [`crate::numeric::non_negative`] /
//! [`crate::numeric::positive`] against the magnitude of the numbers that
//! produced `expr`; an undefined fluent is `NaN`, any comparison reading it
//! is false and any effect whose right-hand side reads it makes the action
//! inapplicable; division by zero is undefined; an update of an unset
//! target starts from 0.

use crate::axioms::Axioms;
use crate::monitor::Monitor;
use pddl_parse::ast::AssignOp;

/// A ground proposition that some action can change.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FactId(pub u32);

/// A ground numeric fluent that some action can change and something reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FluentId(pub u32);

/// A ground operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct OpId(pub u32);

/// A normalised numeric condition, shared between operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NumCondId(pub u32);

/// `constant + sum(weight * fluent)`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LinExpr {
    /// Terms, sorted by fluent, no zero weights, no duplicates.
    pub terms: Vec<(FluentId, f64)>,
    /// The constant part.
    pub constant: f64,
    /// The sum of the absolute values of the numbers folded into
    /// `constant`: the size against which its rounding is judged.
    pub magnitude: f64,
}

impl LinExpr {
    /// A constant.
    pub fn constant(value: f64) -> LinExpr {
        LinExpr {
            terms: Vec::new(),
            constant: value,
            magnitude: value.abs(),
        }
    }

    /// Whether no fluent occurs.
    pub fn is_constant(&self) -> bool {
        self.terms.is_empty()
    }

    /// The value in `values` (NaN if a read fluent is undefined).
    #[inline]
    pub fn eval(&self, values: &[f64]) -> f64 {
        let mut res = self.constant;
        for &(fluent, weight) in &self.terms {
            res += weight * values[fluent.0 as usize];
        }
        res
    }

    /// The value and the magnitude of what it was computed from.
    #[inline]
    pub fn eval_scaled(&self, values: &[f64]) -> (f64, f64) {
        let mut res = self.constant;
        let mut scale = self.magnitude;
        for &(fluent, weight) in &self.terms {
            let term = weight * values[fluent.0 as usize];
            res += term;
            scale += term.abs();
        }
        (res, scale)
    }
}

/// A ground numeric expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// Linear (the common case, evaluated without recursion).
    Linear(LinExpr),
    /// Anything else.
    Tree(Box<ExprTree>),
}

/// A non-linear expression tree.
#[derive(Clone, Debug, PartialEq)]
pub enum ExprTree {
    /// A literal or folded static value.
    Const(f64),
    /// A fluent.
    Fluent(FluentId),
    /// `a + b`.
    Add(Expr, Expr),
    /// `a - b`.
    Sub(Expr, Expr),
    /// `a * b`.
    Mul(Expr, Expr),
    /// `a / b`; NaN when `b` is 0.
    Div(Expr, Expr),
}

impl Expr {
    /// The value in `values`; NaN when undefined or dividing by zero.
    #[inline]
    pub fn eval(&self, values: &[f64]) -> f64 {
        match self {
            Expr::Linear(lin) => lin.eval(values),
            Expr::Tree(tree) => tree.eval(values),
        }
    }

    /// The value and the magnitude of the numbers it was computed from
    /// (see [`crate::numeric`]).
    pub fn eval_scaled(&self, values: &[f64]) -> (f64, f64) {
        match self {
            Expr::Linear(lin) => lin.eval_scaled(values),
            Expr::Tree(tree) => tree.eval_scaled(values),
        }
    }

    /// The linear form, if it has one.
    pub fn as_linear(&self) -> Option<&LinExpr> {
        match self {
            Expr::Linear(lin) => Some(lin),
            Expr::Tree(_) => None,
        }
    }

    /// Every fluent read.
    pub fn fluents(&self, out: &mut Vec<FluentId>) {
        match self {
            Expr::Linear(lin) => out.extend(lin.terms.iter().map(|it| it.0)),
            Expr::Tree(tree) => match &**tree {
                ExprTree::Const(_) => {}
                ExprTree::Fluent(fluent) => out.push(*fluent),
                ExprTree::Add(a, b)
                | ExprTree::Sub(a, b)
                | ExprTree::Mul(a, b)
                | ExprTree::Div(a, b) => {
                    a.fluents(out);
                    b.fluents(out);
                }
            },
        }
    }

    /// Renames fluents (used when grounding drops irrelevant ones).
    pub(crate) fn map_fluents(&mut self, map: &dyn Fn(FluentId) -> FluentId) {
        match self {
            Expr::Linear(lin) => {
                for term in &mut lin.terms {
                    term.0 = map(term.0);
                }
            }
            Expr::Tree(tree) => match &mut **tree {
                ExprTree::Const(_) => {}
                ExprTree::Fluent(fluent) => *fluent = map(*fluent),
                ExprTree::Add(a, b)
                | ExprTree::Sub(a, b)
                | ExprTree::Mul(a, b)
                | ExprTree::Div(a, b) => {
                    a.map_fluents(map);
                    b.map_fluents(map);
                }
            },
        }
    }
}

impl ExprTree {
    fn eval_scaled(&self, values: &[f64]) -> (f64, f64) {
        match self {
            ExprTree::Const(value) => (*value, value.abs()),
            ExprTree::Fluent(fluent) => {
                let value = values[fluent.0 as usize];
                (value, value.abs())
            }
            ExprTree::Add(a, b) | ExprTree::Sub(a, b) => {
                let ((a_value, a_scale), (b_value, b_scale)) =
                    (a.eval_scaled(values), b.eval_scaled(values));
                let value = if matches!(self, ExprTree::Add(..)) {
                    a_value + b_value
                } else {
                    a_value - b_value
                };
                (value, a_scale + b_scale)
            }
            // The operands' rounding, carried through the product/quotient.
            ExprTree::Mul(a, b) => {
                let ((a_value, a_scale), (b_value, b_scale)) =
                    (a.eval_scaled(values), b.eval_scaled(values));
                (
                    a_value * b_value,
                    a_scale * b_value.abs() + b_scale * a_value.abs(),
                )
            }
            ExprTree::Div(a, b) => {
                let ((a_value, a_scale), (b_value, b_scale)) =
                    (a.eval_scaled(values), b.eval_scaled(values));
                match crate::numeric::divide(a_value, b_value) {
                    Some(value) => (
                        value,
                        a_scale / b_value.abs() + b_scale * (value / b_value).abs(),
                    ),
                    None => (f64::NAN, 0.0),
                }
            }
        }
    }

    fn eval(&self, values: &[f64]) -> f64 {
        match self {
            ExprTree::Const(value) => *value,
            ExprTree::Fluent(fluent) => values[fluent.0 as usize],
            ExprTree::Add(a, b) => a.eval(values) + b.eval(values),
            ExprTree::Sub(a, b) => a.eval(values) - b.eval(values),
            ExprTree::Mul(a, b) => a.eval(values) * b.eval(values),
            ExprTree::Div(a, b) => {
                let divisor = b.eval(values);
                if divisor == 0.0 {
                    f64::NAN
                } else {
                    a.eval(values) / divisor
                }
            }
        }
    }
}

/// `expr >= 0` (or `> 0` when `strict`), decided by [`crate::numeric`].
#[derive(Clone, Debug, PartialEq)]
pub struct NumCond {
    /// The normalised left-hand side.
    pub expr: Expr,
    /// `>` rather than `>=`.
    pub strict: bool,
}

impl NumCond {
    /// Whether the expression's `value`, computed from numbers of total
    /// magnitude `scale`, satisfies the condition.
    #[inline]
    pub fn holds_for(&self, value: f64, scale: f64) -> bool {
        if self.strict {
            crate::numeric::positive(value, scale)
        } else {
            crate::numeric::non_negative(value, scale)
        }
    }

    /// Whether the condition holds in `values`.
    #[inline]
    pub fn holds(&self, values: &[f64]) -> bool {
        let (value, scale) = self.expr.eval_scaled(values);
        self.holds_for(value, scale)
    }
}

/// A conjunction of literals and numeric conditions.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Conjunction {
    /// Facts that must be true.
    pub pos: Vec<FactId>,
    /// Facts that must be false.
    pub neg: Vec<FactId>,
    /// Numeric conditions that must hold.
    pub num: Vec<NumCondId>,
}

/// `(op target rhs)`, the right-hand side read in the pre-state.
#[derive(Clone, Debug, PartialEq)]
pub struct NumEffect {
    /// The updated fluent.
    pub target: FluentId,
    /// `assign`, `increase`, ...
    pub op: AssignOp,
    /// The right-hand side.
    pub rhs: Expr,
}

/// The effects that fire unconditionally or under one condition.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Effects {
    /// Facts made true.
    pub add: Vec<FactId>,
    /// Facts made false.
    pub del: Vec<FactId>,
    /// Numeric updates.
    pub num: Vec<NumEffect>,
}

/// `(when condition effects)`: the condition is a disjunction of
/// conjunctions, evaluated in the pre-state.
#[derive(Clone, Debug, PartialEq)]
pub struct CondEffect {
    /// Disjuncts; the effect fires when any holds.
    pub condition: Vec<Conjunction>,
    /// What happens then.
    pub effects: Effects,
}

/// A ground action instance (one per disjunct of a disjunctive
/// precondition; several operators may then share name and arguments).
#[derive(Clone, Debug, PartialEq)]
pub struct Operator {
    /// Index into [`Task::action_names`].
    pub action: u32,
    /// Indices into [`Task::object_names`].
    pub args: Vec<u32>,
    /// The precondition.
    pub pre: Conjunction,
    /// Unconditional effects.
    pub effects: Effects,
    /// Conditional effects.
    pub cond_effects: Vec<CondEffect>,
    /// Cost under the metric (1 when the metric is absent or unusable).
    pub cost: f64,
    /// The duration of the durative action this operator compresses, in
    /// the state it starts in (`None`: an instantaneous action).
    pub duration: Option<Expr>,
    /// Facts the durative action writes at its start or end, with a net
    /// effect or none (changed and changed back, added while required):
    /// the schedule must not let another action use them at the same time.
    pub(crate) touched: Vec<FactId>,
    /// For a snap action (the start or the end of a durative action
    /// grounded for the temporal search): which, and what it runs.
    pub(crate) snap: Option<Box<Snap>>,
    /// For the operator of timed initial literals: their time (it is not
    /// an action of the plan).
    pub(crate) at: Option<f64>,
}

/// A snap action: a durative action's start (which adds its `running`
/// fact) or end (which requires and deletes it). See [`crate::search::temporal`].
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Snap {
    /// A start, or else an end.
    pub start: bool,
    /// The fact that holds while the action runs.
    pub running: FactId,
    /// A start's bounds on the duration, read in the state it starts in
    /// (`None`: unbounded; the network always keeps an end after its
    /// start).
    pub lower: Option<Expr>,
    pub upper: Option<Expr>,
    /// A start's `over all` condition, a disjunction of conjunctions: it
    /// must hold in every state while the action runs.
    pub invariant: Vec<Conjunction>,
}

/// How operator costs were obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum CostModel {
    /// No usable metric: every action costs 1 (plan length).
    Unit,
    /// `:metric minimize` of a linear expression over fluents that actions
    /// only increase by state-independent amounts.
    Metric,
}

/// The ground task.
#[derive(Clone, Debug)]
pub struct Task {
    /// Lifted action names, as written.
    pub action_names: Vec<String>,
    /// Object names, as written.
    pub object_names: Vec<String>,
    /// Fact names, `(pred a b)`.
    pub fact_names: Vec<String>,
    /// Fluent names, `(f a b)`.
    pub fluent_names: Vec<String>,
    /// Normalised numeric conditions, referenced by id.
    pub num_conds: Vec<NumCond>,
    /// Operators.
    pub ops: Vec<Operator>,
    /// Initially true facts.
    pub(crate) init_facts: Vec<FactId>,
    /// Initial fluent values (NaN = undefined).
    pub init_values: Vec<f64>,
    /// The goal, a disjunction of conjunctions (empty = unreachable).
    pub goal: Vec<Conjunction>,
    /// Further conditions of the goal, each a disjunction of conjunctions,
    /// all of which must hold besides `goal`. Empty unless the goal's
    /// normal form would be too large: a conjunction of disjunctions is
    /// kept as one clause per conjunct, never multiplied out.
    pub goal_clauses: Vec<Vec<Conjunction>>,
    /// The rules of derived facts (derived predicates, and auxiliary
    /// facts standing for disjunctions too large to multiply out),
    /// evaluated after every state is built.
    pub axioms: Axioms,
    /// State-trajectory constraints, updated after the axioms of every
    /// state (see [`crate::monitor`]).
    pub monitors: Vec<Monitor>,
    /// Whether the domain has durative actions: plans are then scheduled
    /// into temporal plans (see [`crate::schedule`]).
    pub temporal: bool,
    /// Why the sequential compression may miss plans that need actions to
    /// overlap: a "no plan" is then no proof.
    pub(crate) concurrency_risk: Option<(String, pddl_parse::Span)>,
    /// Why no plan runs the actions one at a time (a fact holds only while
    /// another action runs): the compression is then not searched.
    pub(crate) required_concurrency: Option<(String, pddl_parse::Span)>,
    /// The metric is `total-time`: the cost of a temporal plan is its
    /// makespan.
    pub(crate) makespan_metric: bool,
    /// Where operator costs came from.
    pub(crate) cost_model: CostModel,
    /// Metric value contributed by fluents dropped from the state, in the
    /// initial state (added to the plan cost when reporting the metric).
    pub(crate) metric_offset: f64,
}

impl Task {
    /// Number of facts.
    pub fn n_facts(&self) -> usize {
        self.fact_names.len()
    }

    /// Number of fluents.
    pub fn n_fluents(&self) -> usize {
        self.fluent_names.len()
    }
}
