//! Attributes and bounds of the actions of an arbitrary numeric domain.
//!
//! Every top-level conjunct of an action's precondition that compares two
//! numeric expressions is a *constraint*: one side is the **attribute** (what
//! the executor senses, e.g. `(dist_to ?waypoint1 ?waypoint2)`), the other
//! the **bound** it is compared against (`(maxdis ?g)`, set in the problem's
//! init, or a number written in the domain).
//!
//! Which side is the attribute, in order:
//! 1. a side that is a number literal is the bound;
//! 2. a side whose fluents are *observed* (named in the config's `observed`
//!    list or recorded in the experience) is the attribute; when both sides
//!    have observed fluents, the left side is the attribute (that is the form
//!    ADKRA writes its own learned preconditions in);
//! 3. fallback: the left side is the attribute, PDDL's usual `(< x B)`.
//!
//! Constraints are kept *normalised* to `attribute OP bound`: `(> B x)` is
//! stored as `x < B`, with [`Constraint::attribute_side`] recording where the
//! attribute was written.
//!
//! The **handle** of a bound is the node a refinement edits: the bound itself
//! when it is a fluent or a number; for `(+ t1 t2 ...)` the first operand that
//! is a fluent with no observed function, or a number; for `(- t1 t2)` its
//! first operand when that qualifies. The handle enters the bound with
//! coefficient +1, so moving the bound by `delta` moves the handle by `delta`.

use std::collections::{BTreeSet, HashMap};
use std::fmt;

use pddl_parse::ast::{self, CompOp, GdKind, NumExpr, NumExprKind};
pub(crate) use pddl_parse::model::ActionId;
use planner::validate::{eval_num_expr, State};

use crate::error::AdkraError;
use crate::experience::GroundAtom;

/// Which side of a comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Side {
    /// The first operand.
    Left,
    /// The second operand.
    Right,
}

/// What a normalised constraint `attribute OP bound` says about the attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BoundKind {
    /// `x < B` (strict) or `x <= B`.
    Upper {
        /// Whether the comparison is strict.
        strict: bool,
    },
    /// `x > B` (strict) or `x >= B`.
    Lower {
        /// Whether the comparison is strict.
        strict: bool,
    },
    /// `x = B`: not refined (a bound that must be hit exactly is not learned
    /// by moving it), only listed.
    Equal,
}

impl BoundKind {
    /// The kind of `attribute OP bound`.
    pub fn of(op: CompOp) -> BoundKind {
        match op {
            CompOp::Lt => BoundKind::Upper { strict: true },
            CompOp::Le => BoundKind::Upper { strict: false },
            CompOp::Gt => BoundKind::Lower { strict: true },
            CompOp::Ge => BoundKind::Lower { strict: false },
            CompOp::Eq => BoundKind::Equal,
        }
    }

    /// Whether `value OP bound` holds, exactly (no tolerance).
    pub fn admits(self, value: f64, bound: f64) -> bool {
        match self {
            BoundKind::Upper { strict: true } => value < bound,
            BoundKind::Upper { strict: false } => value <= bound,
            BoundKind::Lower { strict: true } => value > bound,
            BoundKind::Lower { strict: false } => value >= bound,
            BoundKind::Equal => value == bound,
        }
    }
}

/// Flips a comparison so that its operands can be swapped: `a < b` is `b > a`.
pub fn flip(op: CompOp) -> CompOp {
    match op {
        CompOp::Lt => CompOp::Gt,
        CompOp::Le => CompOp::Ge,
        CompOp::Gt => CompOp::Lt,
        CompOp::Ge => CompOp::Le,
        CompOp::Eq => CompOp::Eq,
    }
}

/// An attribute by its canonical text, interned: one id for one expression
/// across the re-extractions of the attribute tables, which may renumber an
/// action's [`AttributeIdx`]s (a learned precondition adds attributes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) struct AttributeId(u32);

/// The interner of [`AttributeId`]s.
#[derive(Debug, Clone, Default)]
pub(crate) struct AttributeNames {
    names: Vec<String>,
    ids: HashMap<String, AttributeId>,
}

impl AttributeNames {
    /// The id of the attribute with canonical text `name`, new if unseen.
    pub(crate) fn intern(&mut self, name: &str) -> AttributeId {
        if let Some(id) = self.ids.get(name) {
            return *id;
        }
        let id = AttributeId(u32::try_from(self.names.len()).expect("fewer than 2^32 attributes"));
        self.names.push(name.to_owned());
        self.ids.insert(name.to_owned(), id);
        id
    }

    /// The id of `name`, if it was interned.
    pub(crate) fn get(&self, name: &str) -> Option<AttributeId> {
        self.ids.get(name).copied()
    }

    /// The canonical text of `id`.
    pub(crate) fn name(&self, id: AttributeId) -> &str {
        &self.names[id.0 as usize]
    }
}

/// Index of an attribute in [`ActionAttributes::attributes`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct AttributeIdx(pub usize);

/// Where the handle of a bound is: a path of operand indices from the bound
/// expression down to the handle node (empty: the bound itself).
pub(crate) type HandlePath = Vec<usize>;

/// The handle of a bound, lifted.
#[derive(Debug, Clone, PartialEq)]
pub enum Handle {
    /// A fluent, set in the problem's init (per grounding).
    Fluent(ast::FluentTerm),
    /// A number written in the domain (shared by every grounding).
    Number(ast::Number),
}

/// One numeric comparison in an action's precondition.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    /// Position among the top-level conjuncts of the precondition (0-based).
    pub(crate) conjunct_idx: usize,
    /// The attribute compared.
    pub attribute: AttributeIdx,
    /// Where the attribute was written.
    pub(crate) attribute_side: Side,
    /// The operator of the normalised form `attribute OP bound`.
    pub op: CompOp,
    /// The bound expression, lifted.
    pub bound: NumExpr,
    /// The node of `bound` a refinement edits, if any.
    pub handle: Option<(HandlePath, Handle)>,
}

impl Constraint {
    /// What the constraint says about its attribute.
    pub fn kind(&self) -> BoundKind {
        BoundKind::of(self.op)
    }
}

/// The attributes and constraints of one action.
#[derive(Debug, Clone, PartialEq)]
pub struct ActionAttributes {
    /// The action's place in the domain.
    pub(crate) id: ActionId,
    /// The action name, lower case.
    pub action: String,
    /// Parameter variables (`?r`), lower case, in order.
    pub params: Vec<String>,
    /// Parameter types (`robot`), lower case; `object` when untyped.
    pub(crate) param_types: Vec<String>,
    /// Distinct attribute expressions, lifted, in order of first use.
    pub attributes: Vec<NumExpr>,
    /// Canonical text of each attribute (see [`expr_text`]).
    pub attribute_names: Vec<String>,
    /// The comparisons.
    pub constraints: Vec<Constraint>,
}

/// Which fluents (function names, lower case) an executor observes.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ObservedFunctions(pub BTreeSet<String>);

impl ObservedFunctions {
    /// Whether `function` is observed.
    pub fn contains(&self, function: &str) -> bool {
        self.0.contains(&function.to_ascii_lowercase())
    }

    /// Adds the function names of observed ground fluents.
    pub fn extend_from_keys<'a>(&mut self, keys: impl IntoIterator<Item = &'a GroundAtom>) {
        self.0
            .extend(keys.into_iter().map(|key| key.name().to_owned()));
    }
}

/// The attribute table of a domain.
#[derive(Debug, Clone, PartialEq)]
pub struct DomainAttributes {
    /// Per action, in domain order (actions without numeric comparisons too).
    pub actions: Vec<ActionAttributes>,
}

impl std::ops::Index<ActionId> for DomainAttributes {
    type Output = ActionAttributes;

    fn index(&self, id: ActionId) -> &ActionAttributes {
        &self.actions[id.0 as usize]
    }
}

impl DomainAttributes {
    /// Extracts the attributes of every action of `domain`.
    pub fn extract(domain: &ast::Domain, observed: &ObservedFunctions) -> DomainAttributes {
        DomainAttributes {
            actions: domain
                .actions()
                .enumerate()
                .map(|(idx, action)| action_attributes(ActionId(idx as u32), action, observed))
                .collect(),
        }
    }

    /// The table of one action.
    pub fn action(&self, name: &str) -> Option<&ActionAttributes> {
        self.actions
            .iter()
            .find(|it| it.action.eq_ignore_ascii_case(name))
    }

    /// Function names that appear in some bound handle: the fluents the KB
    /// holds as bound values.
    pub fn bound_functions(&self) -> BTreeSet<String> {
        self.actions
            .iter()
            .flat_map(|action| &action.constraints)
            .filter_map(|constraint| match &constraint.handle {
                Some((_, Handle::Fluent(fluent))) => Some(fluent.function.key().into_owned()),
                _ => None,
            })
            .collect()
    }
}

fn action_attributes(
    id: ActionId,
    action: &ast::Action,
    observed: &ObservedFunctions,
) -> ActionAttributes {
    let mut res = ActionAttributes {
        id,
        action: action.name.key().into_owned(),
        params: action
            .parameters
            .iter()
            .map(|it| it.name.key().into_owned())
            .collect(),
        param_types: action
            .parameters
            .iter()
            .map(|it| match &it.ty {
                Some(ast::Type::Name(name)) => name.key().into_owned(),
                Some(ast::Type::Either(names, _)) => names
                    .first()
                    .map_or_else(|| "object".to_owned(), |it| it.key().into_owned()),
                None => "object".to_owned(),
            })
            .collect(),
        attributes: Vec::new(),
        attribute_names: Vec::new(),
        constraints: Vec::new(),
    };
    for (conjunct_idx, conjunct) in ast::Gd::conjuncts_of(action.precondition.as_ref())
        .into_iter()
        .enumerate()
    {
        let GdKind::Compare(op, lhs, rhs) = &conjunct.kind else {
            continue;
        };
        let Some(attribute_side) = attribute_side(lhs, rhs, observed) else {
            continue;
        };
        let (attribute, bound, op) = match attribute_side {
            Side::Left => (lhs, rhs, *op),
            Side::Right => (rhs, lhs, flip(*op)),
        };
        let name = expr_text(attribute);
        let attribute_idx = match res.attribute_names.iter().position(|it| *it == name) {
            Some(idx) => idx,
            None => {
                res.attributes.push(attribute.clone());
                res.attribute_names.push(name);
                res.attributes.len() - 1
            }
        };
        res.constraints.push(Constraint {
            conjunct_idx,
            attribute: AttributeIdx(attribute_idx),
            attribute_side,
            op,
            bound: bound.clone(),
            handle: find_handle(bound, observed),
        });
    }
    res
}

fn attribute_side(lhs: &NumExpr, rhs: &NumExpr, observed: &ObservedFunctions) -> Option<Side> {
    let lhs_fluents = fluent_names(lhs);
    let rhs_fluents = fluent_names(rhs);
    match (lhs_fluents.is_empty(), rhs_fluents.is_empty()) {
        (true, true) => None,
        (false, true) => Some(Side::Left),
        (true, false) => Some(Side::Right),
        (false, false) => {
            let lhs_observed = lhs_fluents.iter().any(|it| observed.contains(it));
            let rhs_observed = rhs_fluents.iter().any(|it| observed.contains(it));
            if rhs_observed && !lhs_observed {
                Some(Side::Right)
            } else {
                Some(Side::Left)
            }
        }
    }
}

/// Function names (lower case) used in an expression.
pub fn fluent_names(expr: &NumExpr) -> BTreeSet<String> {
    let mut res = BTreeSet::new();
    collect_fluents(expr, &mut |fluent| {
        res.insert(fluent.function.key().into_owned());
    });
    res
}

fn collect_fluents(expr: &NumExpr, visit: &mut impl FnMut(&ast::FluentTerm)) {
    match &expr.kind {
        NumExprKind::Fluent(fluent) => visit(fluent),
        NumExprKind::Op(_, operands) => {
            for operand in operands {
                collect_fluents(operand, visit);
            }
        }
        NumExprKind::Neg(inner) => collect_fluents(inner, visit),
        _ => {}
    }
}

fn find_handle(bound: &NumExpr, observed: &ObservedFunctions) -> Option<(HandlePath, Handle)> {
    let as_handle = |expr: &NumExpr| match &expr.kind {
        NumExprKind::Number(number) => Some(Handle::Number(number.clone())),
        NumExprKind::Fluent(fluent) if !observed.contains(&fluent.function.key()) => {
            Some(Handle::Fluent(fluent.clone()))
        }
        _ => None,
    };
    if let Some(handle) = as_handle(bound) {
        return Some((Vec::new(), handle));
    }
    match &bound.kind {
        NumExprKind::Op(ast::ArithOp::Add, operands) => operands
            .iter()
            .enumerate()
            .find_map(|(idx, operand)| as_handle(operand).map(|handle| (vec![idx], handle))),
        NumExprKind::Op(ast::ArithOp::Sub, operands) if operands.len() == 2 => {
            as_handle(&operands[0]).map(|handle| (vec![0], handle))
        }
        _ => None,
    }
}

/// Canonical text of a numeric expression: lower-case names, single spaces,
/// numbers as written. `(dist_to ?waypoint1 ?waypoint2)`.
pub fn expr_text(expr: &NumExpr) -> String {
    pddl_parse::print::num_expr_key(expr)
}

/// Parameter -> object bindings of one ground action.
#[derive(Debug, Clone, PartialEq)]
pub struct Grounding {
    bindings: planner::validate::Bindings,
    pairs: Vec<(String, String)>,
}

impl Grounding {
    /// Binds the action's parameters to `args`; the arity must match.
    pub fn new(action: &ActionAttributes, args: &[String]) -> Result<Grounding, AdkraError> {
        if action.params.len() != args.len() {
            return Err(AdkraError::Arity {
                action: action.action.clone(),
                expected: action.params.len(),
                found: args.len(),
            });
        }
        let mut bindings = planner::validate::Bindings::default();
        let mut pairs = Vec::new();
        for (param, arg) in action.params.iter().zip(args) {
            bindings.bind(param, arg);
            pairs.push((param.clone(), arg.to_ascii_lowercase()));
        }
        Ok(Grounding { bindings, pairs })
    }

    /// The planner's bindings.
    pub fn bindings(&self) -> &planner::validate::Bindings {
        &self.bindings
    }

    /// The ground fluent a lifted fluent term denotes, if every variable is bound.
    pub fn ground_fluent(&self, fluent: &ast::FluentTerm) -> Option<GroundAtom> {
        let mut args = Vec::new();
        for term in &fluent.args {
            match term {
                ast::Term::Name(name) => args.push(name.key().into_owned()),
                ast::Term::Variable(variable) => {
                    let key = variable.key();
                    let (_, object) = self.pairs.iter().find(|(param, _)| *param == key)?;
                    args.push(object.clone());
                }
            }
        }
        GroundAtom::checked(&fluent.function.key(), &args).ok()
    }

    /// The value of a lifted expression in `state`.
    pub fn eval(&self, state: &State, expr: &NumExpr) -> Option<f64> {
        eval_num_expr(state, expr, &self.bindings).ok()
    }
}

/// The bound of a constraint grounded for one execution.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct GroundBound {
    /// What a refinement edits.
    pub target: BoundTarget,
    /// The handle's current value.
    pub(crate) handle_value: f64,
    /// The whole bound expression's current value.
    pub bound_value: f64,
}

/// The node a refinement changes.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum BoundTarget {
    /// A fluent set in the problem's init, e.g. `(maxdis grp)`.
    InitFluent(GroundAtom),
    /// A number in an action's precondition.
    DomainNumber {
        /// The action, lower case.
        action: String,
        /// Top-level conjunct index.
        conjunct_idx: usize,
        /// Side of the comparison the number is on.
        side: Side,
        /// Operand path from that side down to the number.
        path: HandlePath,
    },
}

impl BoundTarget {
    /// The name the experience store keeps the bound under: the ground fluent,
    /// or `action/pre<N>` (1-based conjunct) with the side and path for a
    /// domain number.
    pub(crate) fn store_name(&self) -> String {
        match self {
            BoundTarget::InitFluent(key) => key.to_string(),
            BoundTarget::DomainNumber {
                action,
                conjunct_idx,
                side,
                path,
            } => {
                let side = match side {
                    Side::Left => "left",
                    Side::Right => "right",
                };
                let mut res = format!("{action}/pre{}/{side}", conjunct_idx + 1);
                for idx in path {
                    res.push_str(&format!("/{}", idx + 1));
                }
                res
            }
        }
    }
}

impl fmt::Display for BoundTarget {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.store_name())
    }
}

impl Constraint {
    /// Grounds the bound for an execution, reading values from `state`.
    pub(crate) fn ground_bound(
        &self,
        action: &str,
        grounding: &Grounding,
        state: &State,
    ) -> Option<GroundBound> {
        let (path, handle) = self.handle.as_ref()?;
        let bound_value = grounding.eval(state, &self.bound)?;
        let (target, handle_value) = match handle {
            Handle::Fluent(fluent) => {
                let key = grounding.ground_fluent(fluent)?;
                let value = state.fluent(
                    key.name(),
                    &key.args().iter().map(String::as_str).collect::<Vec<_>>(),
                )?;
                (BoundTarget::InitFluent(key), value)
            }
            Handle::Number(number) => {
                let bound_side = match self.attribute_side {
                    Side::Left => Side::Right,
                    Side::Right => Side::Left,
                };
                (
                    BoundTarget::DomainNumber {
                        action: action.to_owned(),
                        conjunct_idx: self.conjunct_idx,
                        side: bound_side,
                        path: path.clone(),
                    },
                    number.value,
                )
            }
        };
        Some(GroundBound {
            target,
            handle_value,
            bound_value,
        })
    }

    /// The comparison as written for display: `(dist_to ?a ?b) < (maxdis ?g)`.
    pub fn describe(&self, attribute_name: &str) -> String {
        format!(
            "{attribute_name} {} {}",
            self.op.symbol(),
            expr_text(&self.bound)
        )
    }
}

/// Function names in the canonical text of an expression: the token after
/// each `(` that is not an arithmetic operator.
pub(crate) fn functions_in_text(text: &str) -> Vec<String> {
    text.split('(')
        .skip(1)
        .filter_map(|rest| rest.split_whitespace().next())
        .map(|token| token.trim_end_matches(')').to_ascii_lowercase())
        .filter(|token| !matches!(token.as_str(), "+" | "-" | "*" | "/" | ""))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use pddl_parse::FileId;

    /// `(action attribute op bound handle)` per constraint of `precondition`.
    fn table(precondition: &str, observed: &[&str]) -> Vec<String> {
        let text = format!(
            "(define (domain d) (:functions (x ?o) (y ?o) (b ?o) (c))
              (:action a :parameters (?o) :precondition {precondition} :effect (and)))"
        );
        let domain = pddl_parse::parse_domain(&text, FileId(0)).tree;
        let observed = ObservedFunctions(observed.iter().map(|it| it.to_string()).collect());
        let extracted = DomainAttributes::extract(&domain, &observed);
        let action = extracted.action("a").unwrap();
        action
            .constraints
            .iter()
            .map(|it| {
                let handle = match &it.handle {
                    Some((path, Handle::Fluent(fluent))) => {
                        format!("{path:?} {}", fluent.function.key())
                    }
                    Some((path, Handle::Number(number))) => format!("{path:?} {}", number.lexeme),
                    None => "none".to_owned(),
                };
                format!(
                    "{} {} {} {:?} [{handle}]",
                    action.attribute_names[it.attribute.0],
                    it.op.symbol(),
                    expr_text(&it.bound),
                    it.attribute_side
                )
            })
            .collect()
    }

    #[test]
    fn a_number_is_always_the_bound() {
        assert_eq!(table("(> 3 (x ?o))", &[]), ["(x ?o) < 3 Right [[] 3]"]);
        assert_eq!(
            table("(<= (x ?o) 2.50)", &[]),
            ["(x ?o) <= 2.50 Left [[] 2.50]"]
        );
    }

    #[test]
    fn the_observed_side_is_the_attribute() {
        assert_eq!(
            table("(< (b ?o) (x ?o))", &["x"]),
            ["(x ?o) > (b ?o) Right [[] b]"]
        );
        // Neither observed: the left side, PDDL's usual form.
        assert_eq!(
            table("(< (b ?o) (x ?o))", &[]),
            ["(b ?o) < (x ?o) Left [[] x]"]
        );
        // Both observed: the left side too.
        assert_eq!(
            table("(> (y ?o) (+ (b ?o) (* (c) (x ?o))))", &["x", "y"]),
            ["(y ?o) > (+ (b ?o) (* (c) (x ?o))) Left [[0] b]"]
        );
    }

    #[test]
    fn compound_bounds_have_an_additive_handle() {
        assert_eq!(
            table(
                "(and (< (x ?o) (- (c) 2)) (< (x ?o) (* 2 (c))) (= (x ?o) (c)))",
                &["x"]
            ),
            [
                "(x ?o) < (- (c) 2) Left [[0] c]",
                "(x ?o) < (* 2 (c)) Left [none]",
                "(x ?o) = (c) Left [[] c]",
            ]
        );
    }

    #[test]
    fn bounds_ground_to_the_execution_arguments() {
        let text = "(define (domain d) (:functions (x ?o) (b ?o))
          (:action a :parameters (?o) :precondition (< (x ?o) (b ?o)) :effect (and)))";
        let problem = "(define (problem p) (:domain d) (:objects k) (:init (= (x k) 1) (= (b k) 5)) (:goal (and)))";
        let domain = pddl_parse::parse_domain(text, FileId(0)).tree;
        let problem = pddl_parse::parse_problem(problem, FileId(1)).tree;
        let state = planner::validate::initial_state(&domain, &problem).unwrap();
        let extracted = DomainAttributes::extract(&domain, &ObservedFunctions::default());
        let action = extracted.action("A").unwrap();
        let grounding = Grounding::new(action, &["K".to_owned()]).unwrap();
        let ground = action.constraints[0]
            .ground_bound("a", &grounding, &state)
            .unwrap();
        assert_eq!(ground.target.to_string(), "(b k)");
        assert_eq!((ground.handle_value, ground.bound_value), (5.0, 5.0));
        assert!(Grounding::new(action, &[]).is_err());
    }

    #[test]
    fn function_names_in_attribute_text() {
        assert_eq!(functions_in_text("(+ (dist_to ?a ?b) 1)"), ["dist_to"]);
    }
}
