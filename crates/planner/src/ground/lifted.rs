//! Name resolution and compilation of the lifted domain into an
//! intermediate form with numeric ids and resolved variables.

use super::GroundError;
use crate::fxhash::{FxHashMap, FxHashSet};
use pddl_parse::ast::{self, ArithOp, AssignOp, CompOp, ModalOp};
use pddl_parse::model::{Symbols, Typing};
use pddl_parse::Span;

mod durative;
pub use durative::LTemporal;

/// A term with its variable or object resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum LTerm {
    /// An object id.
    Obj(u32),
    /// A variable slot of the binding array.
    Var(u32),
}

/// A numeric expression with resolved names.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum LExpr {
    Const(f64),
    Fluent(u32, Vec<LTerm>),
    Op(ArithOp, Vec<LExpr>),
    Neg(Box<LExpr>),
}

/// A condition in negation normal form.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum LCond {
    Atom {
        pred: u32,
        args: Vec<LTerm>,
        positive: bool,
    },
    Eq(LTerm, LTerm, bool),
    Cmp(CompOp, LExpr, LExpr),
    And(Vec<LCond>),
    Or(Vec<LCond>),
    /// Variables (slot, candidate objects) and body.
    Forall(Vec<(u32, Vec<u32>)>, Box<LCond>),
    Exists(Vec<(u32, Vec<u32>)>, Box<LCond>),
}

/// An effect with resolved names.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum LEffect {
    Add(u32, Vec<LTerm>),
    Del(u32, Vec<LTerm>),
    Num(AssignOp, u32, Vec<LTerm>, LExpr),
    Forall(Vec<(u32, Vec<u32>)>, Vec<LEffect>),
    When(LCond, Vec<LEffect>),
}

/// A state-trajectory constraint (PDDL 3 `:constraints`) with resolved
/// names.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum LConstraint {
    /// `always`, `sometime`, `at end`, `at-most-once` (one condition) or
    /// `sometime-after`, `sometime-before` (two).
    Modal(ModalOp, Vec<LCond>),
    /// `(forall (?x - t) C)`.
    Forall(Vec<(u32, Vec<u32>)>, Vec<LConstraint>),
}

/// A lifted action ready to instantiate (also the rule of a derived
/// predicate: its parameters are the head's, its precondition the body,
/// its one effect adds the head).
pub(crate) struct LAction {
    pub name: String,
    pub span: Span,
    /// Candidate objects of each parameter (by type).
    pub params: Vec<Vec<u32>>,
    /// Size of the binding array (parameters plus quantified variables).
    pub(crate) n_vars: usize,
    pub pre: LCond,
    pub effects: Vec<LEffect>,
    /// For a durative action: its parts by time (`pre` is then its `at
    /// start` condition and `effects` is empty).
    pub temporal: Option<LTemporal>,
}

/// One timed initial literal or fluent: at `time`, an atom (`[pred,
/// objects...]`) becomes true or false, or a fluent (`[func,
/// objects...]`) takes a value.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct LTil {
    pub time: f64,
    pub span: Span,
    pub kind: LTilKind,
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum LTilKind {
    Add(Vec<u32>),
    Delete(Vec<u32>),
    Assign(Vec<u32>, f64),
}

/// A predicate or function symbol.
pub(crate) struct Symbol {
    pub name: String,
    pub arity: usize,
    /// No effect of any action mentions it, and no rule derives it.
    pub(crate) is_static: bool,
}

/// The whole lifted task.
pub(crate) struct LiftedTask {
    pub objects: Vec<String>,
    pub preds: Vec<Symbol>,
    pub funcs: Vec<Symbol>,
    /// `[pred, args...]` of every initially true atom.
    pub init_atoms: FxHashSet<Vec<u32>>,
    /// `[func, args...]` -> initial value.
    pub init_values: FxHashMap<Vec<u32>, f64>,
    pub actions: Vec<LAction>,
    /// The rules of derived predicates.
    pub axioms: Vec<LAction>,
    /// Whether any action is durative.
    pub temporal: bool,
    /// The metric is (or reads) `total-time`.
    pub(crate) makespan_metric: bool,
    /// Why the domain needs overlapping actions by its structure (see
    /// `durative::required_concurrency`).
    pub(crate) required_concurrency: Option<(String, Span)>,
    /// Timed initial literals and fluents (`(at T (p))`, `(at T (not
    /// (p)))`, `(at T (= (f) v))`), in the order written.
    pub(crate) tils: Vec<LTil>,
    /// Ground durative actions as snap actions (a start and an end
    /// operator each) rather than compressed into one operator.
    pub(crate) snap: bool,
    /// Emit the timed literals' operators (always with `snap`; with the
    /// compression for the temporally simple path, whose sequential plan
    /// orders them and whose schedule puts them at their times).
    pub(crate) emit_tils: bool,
    pub goal: LCond,
    pub(crate) goal_n_vars: usize,
    /// The domain's and the problem's constraints, all of which hold.
    pub constraints: Vec<LConstraint>,
    /// Size of the binding array the constraints' variables need.
    pub(crate) constraints_n_vars: usize,
    pub(crate) goal_span: Span,
    /// `minimize` expression (maximize is negated); `None` = plan length.
    pub metric: Option<LExpr>,
}

struct Scope<'a> {
    typing: &'a Typing,
    symbols: &'a Symbols,
    /// Ground function numbers are the model's ids plus this: 1 when a
    /// synthetic `total-time` takes number 0.
    func_shift: u32,
    preds: &'a [Symbol],
    funcs: &'a [Symbol],
    vars: Vec<(String, u32)>,
    n_vars: usize,
    /// What `?duration` stands for inside a durative action.
    duration: Option<LExpr>,
    /// Whether `?duration` was read since the action began.
    duration_read: std::cell::Cell<bool>,
}

fn unsupported(construct: &str, span: Span) -> GroundError {
    GroundError::Unsupported {
        construct: construct.to_string(),
        span,
    }
}

impl LiftedTask {
    pub fn build(domain: &ast::Domain, problem: &ast::Problem) -> Result<LiftedTask, GroundError> {
        let typing = Typing::new(domain, problem);
        let objects = typing.spellings().to_vec();
        let symbols = Symbols::new(domain);
        // `total-time` in the metric of a non-temporal domain means plan
        // length: model it as a fluent every action increases by 1.
        let uses_total_time = problem
            .metric
            .as_ref()
            .is_some_and(|metric| mentions_total_time(&metric.expr))
            && symbols.function("total-time").is_none();
        let mut funcs = Vec::new();
        if uses_total_time {
            funcs.push(Symbol {
                name: "total-time".to_string(),
                arity: 0,
                is_static: false,
            });
        }
        if let Some(decl) = domain
            .functions
            .iter()
            .find(|it| matches!(it.ty, ast::FunctionType::Object(_)))
        {
            return Err(unsupported("object fluents", decl.skeleton.span));
        }
        let lifted_symbol = |symbol: &pddl_parse::model::Symbol| Symbol {
            name: symbol.spelling.clone(),
            arity: symbol.arity,
            is_static: symbol.is_static,
        };
        funcs.extend(symbols.functions().iter().map(lifted_symbol));
        let mut preds: Vec<Symbol> = symbols.predicates().iter().map(lifted_symbol).collect();
        // What a timed literal changes is not static, whatever the
        // domain's effects say.
        for element in &problem.init {
            let ast::InitKind::At(_, inner) = &element.kind else {
                continue;
            };
            match &inner.kind {
                ast::InitKind::Atom(atom) | ast::InitKind::Not(atom) => {
                    if let Some(id) = symbols.predicate(&atom.predicate.text) {
                        preds[id.0 as usize].is_static = false;
                    }
                }
                ast::InitKind::Assign(fluent, _) => {
                    if let Some(id) = symbols.function(&fluent.function.text) {
                        funcs[id.0 as usize + usize::from(uses_total_time)].is_static = false;
                    }
                }
                _ => {}
            }
        }
        let mut scope = Scope {
            typing: &typing,
            symbols: &symbols,
            func_shift: u32::from(uses_total_time),
            preds: &preds,
            funcs: &funcs,
            vars: Vec::new(),
            n_vars: 0,
            duration: None,
            duration_read: std::cell::Cell::new(false),
        };
        let mut init_atoms = FxHashSet::default();
        let mut init_values = FxHashMap::default();
        let mut tils = Vec::new();
        for element in &problem.init {
            match &element.kind {
                // Atoms and values of undeclared symbols cannot influence
                // anything; some benchmark files have them, so skip them.
                // Derived atoms are recomputed in every state, the initial
                // one included (as the validator does).
                ast::InitKind::Atom(atom)
                    if symbols
                        .predicate(&atom.predicate.text)
                        .is_none_or(|id| symbols.is_derived(id)) => {}
                ast::InitKind::Assign(fluent, _)
                    if symbols.function(&fluent.function.text).is_none() => {}
                ast::InitKind::Atom(atom) => {
                    let (pred, args) = scope.atom(atom)?;
                    let mut key = vec![pred];
                    key.extend(args.iter().map(|it| match it {
                        LTerm::Obj(obj) => *obj,
                        LTerm::Var(_) => u32::MAX,
                    }));
                    init_atoms.insert(key);
                }
                ast::InitKind::Not(_) => {}
                ast::InitKind::Assign(fluent, expr) => {
                    let (func, args) = scope.fluent(fluent)?;
                    let lifted = scope.expr(expr)?;
                    let value = constant_value(&lifted)
                        .ok_or_else(|| unsupported("a non-constant initial value", expr.span))?;
                    if !value.is_finite() {
                        return Err(GroundError::UndefinedInit {
                            fluent: fluent.function.text.clone(),
                            span: expr.span,
                        });
                    }
                    let mut key = vec![func];
                    key.extend(args.iter().map(|it| match it {
                        LTerm::Obj(obj) => *obj,
                        LTerm::Var(_) => u32::MAX,
                    }));
                    init_values.insert(key, value);
                }
                ast::InitKind::AssignObject(..) => {
                    return Err(unsupported("object fluents", element.span))
                }
                ast::InitKind::At(time, inner) => {
                    if let Some(til) = scope.til(time, inner)? {
                        tils.push(til);
                    }
                }
            }
        }
        let mut actions = Vec::new();
        let mut axioms = Vec::new();
        for structure in &domain.structures {
            match structure {
                ast::Structure::Durative(action) => actions.push(scope.durative(action)?),
                ast::Structure::Derived(rule) => axioms.push(scope.derived(rule)?),
                ast::Structure::Action(action) => match action.kind {
                    ast::ActionKind::Process => return Err(unsupported(":process", action.span)),
                    ast::ActionKind::Event => return Err(unsupported(":event", action.span)),
                    ast::ActionKind::Action => actions.push(scope.action(action)?),
                },
            }
        }
        if uses_total_time {
            init_values.insert(vec![0], 0.0);
            for action in &mut actions {
                // A durative action's share of the time is its duration (the
                // schedule's makespan is reported; this is the search's cost).
                match &mut action.temporal {
                    Some(temporal) => temporal.start_effects.push(LEffect::Num(
                        AssignOp::Increase,
                        0,
                        Vec::new(),
                        temporal.duration.clone(),
                    )),
                    None => action.effects.push(LEffect::Num(
                        AssignOp::Increase,
                        0,
                        Vec::new(),
                        LExpr::Const(1.0),
                    )),
                }
            }
        }
        let goal_gd = problem
            .goal
            .as_ref()
            .ok_or(GroundError::MissingGoal { span: problem.span })?;
        scope.vars.clear();
        scope.n_vars = 0;
        let goal = scope.cond(goal_gd, true)?;
        let goal_n_vars = scope.n_vars;
        scope.vars.clear();
        scope.n_vars = 0;
        let mut constraints = Vec::new();
        for gd in domain.constraints.iter().chain(&problem.constraints) {
            scope.constraint(gd, &mut constraints)?;
        }
        let constraints_n_vars = scope.n_vars;
        let metric = match &problem.metric {
            None => None,
            // A metric that does not resolve is ignored (plan length), as
            // it cannot change which plans are valid.
            Some(metric) => scope
                .expr(&metric.expr)
                .ok()
                .map(|expr| match metric.optimization {
                    ast::Optimization::Minimize => expr,
                    ast::Optimization::Maximize => LExpr::Neg(Box::new(expr)),
                }),
        };
        Ok(LiftedTask {
            objects,
            preds,
            funcs,
            init_atoms,
            init_values,
            temporal: actions.iter().any(|it| it.temporal.is_some()),
            makespan_metric: uses_total_time,
            required_concurrency: durative::required_concurrency(domain),
            tils,
            snap: false,
            emit_tils: false,
            actions,
            axioms,
            goal,
            goal_n_vars,
            constraints,
            constraints_n_vars,
            goal_span: goal_gd.span,
            metric,
        })
    }
}

impl Scope<'_> {
    /// A timed initial literal or fluent (`None` for one of an undeclared
    /// symbol, which cannot influence anything, as in `:init`).
    fn til(
        &mut self,
        time: &ast::Number,
        inner: &ast::InitElement,
    ) -> Result<Option<LTil>, GroundError> {
        if !time.value.is_finite() || time.value < 0.0 {
            return Err(unsupported(
                "a timed initial literal at a negative time",
                time.span,
            ));
        }
        let key = |pred: u32, args: &[LTerm]| {
            let mut key = vec![pred];
            key.extend(args.iter().map(|it| match it {
                LTerm::Obj(obj) => *obj,
                LTerm::Var(_) => u32::MAX,
            }));
            key
        };
        let kind = match &inner.kind {
            ast::InitKind::Atom(atom) | ast::InitKind::Not(atom) => {
                match self.symbols.predicate(&atom.predicate.text) {
                    None => return Ok(None),
                    Some(id) if self.symbols.is_derived(id) => {
                        return Err(unsupported(
                            "a timed initial literal of a derived predicate",
                            inner.span,
                        ))
                    }
                    Some(_) => {}
                }
                let (pred, args) = self.atom(atom)?;
                if matches!(inner.kind, ast::InitKind::Atom(_)) {
                    LTilKind::Add(key(pred, &args))
                } else {
                    LTilKind::Delete(key(pred, &args))
                }
            }
            ast::InitKind::Assign(fluent, expr) => {
                if self.symbols.function(&fluent.function.text).is_none() {
                    return Ok(None);
                }
                let (func, args) = self.fluent(fluent)?;
                let lifted = self.expr(expr)?;
                let value = constant_value(&lifted)
                    .filter(|it| it.is_finite())
                    .ok_or_else(|| {
                        unsupported("a timed fluent whose value is not a number", expr.span)
                    })?;
                LTilKind::Assign(key(func, &args), value)
            }
            _ => return Err(unsupported("this timed initial literal", inner.span)),
        };
        Ok(Some(LTil {
            time: time.value,
            span: inner.span,
            kind,
        }))
    }
}

fn mentions_total_time(expr: &ast::NumExpr) -> bool {
    match &expr.kind {
        ast::NumExprKind::TotalTime(_) => true,
        ast::NumExprKind::Fluent(fluent) => fluent.function.is("total-time"),
        ast::NumExprKind::Op(_, args) => args.iter().any(mentions_total_time),
        ast::NumExprKind::Neg(inner) => mentions_total_time(inner),
        _ => false,
    }
}

/// The value of an expression without fluents or variables.
pub(crate) fn constant_value(expr: &LExpr) -> Option<f64> {
    Some(match expr {
        LExpr::Const(value) => *value,
        LExpr::Fluent(..) => return None,
        LExpr::Neg(inner) => -constant_value(inner)?,
        LExpr::Op(op, args) => {
            let values: Option<Vec<f64>> = args.iter().map(constant_value).collect();
            let values = values?;
            let first = *values.first()?;
            values[1..].iter().fold(first, |acc, &it| match op {
                ArithOp::Add => acc + it,
                ArithOp::Sub => acc - it,
                ArithOp::Mul => acc * it,
                ArithOp::Div => crate::numeric::divide(acc, it).unwrap_or(f64::NAN),
            })
        }
    })
}

impl Scope<'_> {
    fn action(&mut self, action: &ast::Action) -> Result<LAction, GroundError> {
        self.vars.clear();
        self.n_vars = 0;
        let params = self.bind(&action.parameters)?;
        let candidates = params.into_iter().map(|it| it.1).collect();
        let pre = match &action.precondition {
            Some(gd) => self.cond(gd, true)?,
            None => LCond::And(Vec::new()),
        };
        let effects = match &action.effect {
            Some(effect) => self.effect(effect)?,
            None => Vec::new(),
        };
        Ok(LAction {
            name: action.name.text.clone(),
            span: action.span,
            params: candidates,
            n_vars: self.n_vars,
            pre,
            effects,
            temporal: None,
        })
    }

    fn derived(&mut self, rule: &ast::Derived) -> Result<LAction, GroundError> {
        self.vars.clear();
        self.n_vars = 0;
        let params = self.bind(&rule.head.params)?;
        let pred = self
            .predicate(&rule.head.name.text)
            .ok_or_else(|| GroundError::Undefined {
                kind: "predicate",
                name: rule.head.name.text.clone(),
                span: rule.head.name.span,
            })?;
        let expected = self.preds[pred as usize].arity;
        if expected != params.len() {
            return Err(GroundError::Arity {
                name: rule.head.name.text.clone(),
                expected,
                found: params.len(),
                span: rule.head.span,
            });
        }
        let head = params.iter().map(|it| LTerm::Var(it.0)).collect();
        let pre = self.cond(&rule.body, true)?;
        Ok(LAction {
            name: rule.head.name.text.clone(),
            span: rule.span,
            params: params.into_iter().map(|it| it.1).collect(),
            n_vars: self.n_vars,
            pre,
            effects: vec![LEffect::Add(pred, head)],
            temporal: None,
        })
    }

    /// Pushes variables into scope; returns their slots and candidates.
    fn bind(&mut self, vars: &[ast::TypedName]) -> Result<Vec<(u32, Vec<u32>)>, GroundError> {
        let mut res = Vec::new();
        for var in vars {
            let slot = self.n_vars as u32;
            self.n_vars += 1;
            let candidates: Vec<u32> = self
                .typing
                .objects_of(var.ty.as_ref())
                .into_iter()
                .map(|it| it.0)
                .collect();
            self.vars.push((var.name.key().into_owned(), slot));
            res.push((slot, candidates));
        }
        Ok(res)
    }

    fn term(&self, term: &ast::Term) -> Result<LTerm, GroundError> {
        match term {
            ast::Term::Variable(name) => {
                let key = name.key();
                self.vars
                    .iter()
                    .rev()
                    .find(|it| it.0 == key)
                    .map(|it| LTerm::Var(it.1))
                    .ok_or_else(|| GroundError::Undefined {
                        kind: "variable",
                        name: name.text.clone(),
                        span: name.span,
                    })
            }
            ast::Term::Name(name) => self
                .typing
                .object(&name.text)
                .map(|it| LTerm::Obj(it.0))
                .ok_or_else(|| GroundError::Undefined {
                    kind: "object",
                    name: name.text.clone(),
                    span: name.span,
                }),
        }
    }

    /// The predicate's number in the lifted task.
    fn predicate(&self, name: &str) -> Option<u32> {
        self.symbols.predicate(name).map(|id| id.0)
    }

    /// The function's number in the lifted task; the synthetic
    /// `total-time` is number 0.
    fn function(&self, name: &str) -> Option<u32> {
        match self.symbols.function(name) {
            Some(id) => Some(id.0 + self.func_shift),
            None if self.func_shift == 1 && name.eq_ignore_ascii_case("total-time") => Some(0),
            None => None,
        }
    }

    fn terms(&self, terms: &[ast::Term]) -> Result<Vec<LTerm>, GroundError> {
        terms.iter().map(|it| self.term(it)).collect()
    }

    fn atom(&self, atom: &ast::Atom) -> Result<(u32, Vec<LTerm>), GroundError> {
        let pred = self
            .predicate(&atom.predicate.text)
            .ok_or_else(|| GroundError::Undefined {
                kind: "predicate",
                name: atom.predicate.text.clone(),
                span: atom.predicate.span,
            })?;
        let expected = self.preds[pred as usize].arity;
        if expected != atom.args.len() {
            return Err(GroundError::Arity {
                name: atom.predicate.text.clone(),
                expected,
                found: atom.args.len(),
                span: atom.span,
            });
        }
        Ok((pred, self.terms(&atom.args)?))
    }

    fn fluent(&self, fluent: &ast::FluentTerm) -> Result<(u32, Vec<LTerm>), GroundError> {
        let func = self
            .function(&fluent.function.text)
            .ok_or_else(|| GroundError::Undefined {
                kind: "function",
                name: fluent.function.text.clone(),
                span: fluent.function.span,
            })?;
        let expected = self.funcs[func as usize].arity;
        if expected != fluent.args.len() {
            return Err(GroundError::Arity {
                name: fluent.function.text.clone(),
                expected,
                found: fluent.args.len(),
                span: fluent.span,
            });
        }
        Ok((func, self.terms(&fluent.args)?))
    }

    fn expr(&self, expr: &ast::NumExpr) -> Result<LExpr, GroundError> {
        Ok(match &expr.kind {
            ast::NumExprKind::Number(number) => LExpr::Const(number.value),
            ast::NumExprKind::Fluent(fluent) => {
                let (func, args) = self.fluent(fluent)?;
                LExpr::Fluent(func, args)
            }
            ast::NumExprKind::Op(op, args) => LExpr::Op(
                *op,
                args.iter()
                    .map(|it| self.expr(it))
                    .collect::<Result<_, _>>()?,
            ),
            ast::NumExprKind::Neg(inner) => LExpr::Neg(Box::new(self.expr(inner)?)),
            ast::NumExprKind::Duration(span) => match &self.duration {
                Some(value) => {
                    self.duration_read.set(true);
                    value.clone()
                }
                None => return Err(unsupported("?duration outside a durative action", *span)),
            },
            ast::NumExprKind::TimeSharp(span) => {
                return Err(unsupported("continuous effects (#t)", *span))
            }
            ast::NumExprKind::TotalTime(span) => match self.function("total-time") {
                Some(func) => LExpr::Fluent(func, Vec::new()),
                None => return Err(unsupported("total-time in an expression", *span)),
            },
            ast::NumExprKind::IsViolated(name) => {
                return Err(unsupported("preferences (is-violated)", name.span))
            }
        })
    }

    fn quantified(
        &mut self,
        vars: &[ast::TypedName],
        body: &ast::Gd,
        positive: bool,
        universal: bool,
    ) -> Result<LCond, GroundError> {
        let depth = self.vars.len();
        let bound = self.bind(vars)?;
        let inner = self.cond(body, positive);
        self.vars.truncate(depth);
        let inner = Box::new(inner?);
        Ok(if universal == positive {
            LCond::Forall(bound, inner)
        } else {
            LCond::Exists(bound, inner)
        })
    }

    /// Compiles a constraint (a conjunction or universal quantification of
    /// modal formulas) into `out`. Temporal operators (`within`, ...),
    /// preferences and plain conditions are refused.
    fn constraint(&mut self, gd: &ast::Gd, out: &mut Vec<LConstraint>) -> Result<(), GroundError> {
        match &gd.kind {
            ast::GdKind::And(parts) => {
                for part in parts {
                    self.constraint(part, out)?;
                }
            }
            ast::GdKind::Forall(vars, body) => {
                let depth = self.vars.len();
                let bound = self.bind(vars)?;
                let mut inner = Vec::new();
                let res = self.constraint(body, &mut inner);
                self.vars.truncate(depth);
                res?;
                out.push(LConstraint::Forall(bound, inner));
            }
            ast::GdKind::Modal(op, numbers, args) => {
                let arity = match op {
                    ModalOp::Always | ModalOp::Sometime | ModalOp::AtEnd | ModalOp::AtMostOnce => 1,
                    ModalOp::SometimeAfter | ModalOp::SometimeBefore => 2,
                    ModalOp::Within
                    | ModalOp::AlwaysWithin
                    | ModalOp::HoldDuring
                    | ModalOp::HoldAfter => {
                        return Err(unsupported(
                            &format!("the temporal constraint `{}`", op.keyword()),
                            gd.span,
                        ))
                    }
                };
                if args.len() != arity || !numbers.is_empty() {
                    return Err(unsupported(
                        &format!("`{}` with {} conditions", op.keyword(), args.len()),
                        gd.span,
                    ));
                }
                let conds = args
                    .iter()
                    .map(|it| self.cond(it, true))
                    .collect::<Result<_, _>>()?;
                out.push(LConstraint::Modal(*op, conds));
            }
            ast::GdKind::Preference(..) => {
                return Err(unsupported("preferences in :constraints", gd.span))
            }
            _ => {
                return Err(unsupported(
                    "a constraint that is not a modal formula (`always`, `sometime`, ...)",
                    gd.span,
                ))
            }
        }
        Ok(())
    }

    /// Compiles `gd` (negated when `!positive`) to negation normal form.
    fn cond(&mut self, gd: &ast::Gd, positive: bool) -> Result<LCond, GroundError> {
        Ok(match &gd.kind {
            ast::GdKind::Atom(atom) if atom.predicate.is("=") && atom.args.len() == 2 => LCond::Eq(
                self.term(&atom.args[0])?,
                self.term(&atom.args[1])?,
                positive,
            ),
            ast::GdKind::Atom(atom) => {
                let (pred, args) = self.atom(atom)?;
                LCond::Atom {
                    pred,
                    args,
                    positive,
                }
            }
            ast::GdKind::Not(inner) => self.cond(inner, !positive)?,
            ast::GdKind::And(list) | ast::GdKind::Or(list) => {
                let parts = list
                    .iter()
                    .map(|it| self.cond(it, positive))
                    .collect::<Result<Vec<_>, _>>()?;
                let is_and = matches!(gd.kind, ast::GdKind::And(_));
                if is_and == positive {
                    LCond::And(parts)
                } else {
                    LCond::Or(parts)
                }
            }
            ast::GdKind::Imply(a, b) => {
                let a = self.cond(a, !positive)?;
                let b = self.cond(b, positive)?;
                if positive {
                    LCond::Or(vec![a, b])
                } else {
                    LCond::And(vec![a, b])
                }
            }
            ast::GdKind::Exists(vars, body) => self.quantified(vars, body, positive, false)?,
            ast::GdKind::Forall(vars, body) => self.quantified(vars, body, positive, true)?,
            ast::GdKind::Compare(op, left, right) => {
                let left = self.expr(left)?;
                let right = self.expr(right)?;
                if positive {
                    LCond::Cmp(*op, left, right)
                } else {
                    match op {
                        CompOp::Lt => LCond::Cmp(CompOp::Ge, left, right),
                        CompOp::Le => LCond::Cmp(CompOp::Gt, left, right),
                        CompOp::Ge => LCond::Cmp(CompOp::Lt, left, right),
                        CompOp::Gt => LCond::Cmp(CompOp::Le, left, right),
                        CompOp::Eq => LCond::Or(vec![
                            LCond::Cmp(CompOp::Lt, left.clone(), right.clone()),
                            LCond::Cmp(CompOp::Gt, left, right),
                        ]),
                    }
                }
            }
            ast::GdKind::Preference(..) => return Err(unsupported("preferences", gd.span)),
            ast::GdKind::Timed(..) => return Err(unsupported("timed conditions", gd.span)),
            ast::GdKind::Modal(op, ..) => {
                return Err(unsupported(
                    &format!("the PDDL 3 modal operator `{}`", op.keyword()),
                    gd.span,
                ))
            }
        })
    }

    fn effect(&mut self, effect: &ast::Effect) -> Result<Vec<LEffect>, GroundError> {
        let mut out = Vec::new();
        self.effect_into(effect, &mut out)?;
        Ok(out)
    }

    fn effect_into(
        &mut self,
        effect: &ast::Effect,
        out: &mut Vec<LEffect>,
    ) -> Result<(), GroundError> {
        match &effect.kind {
            ast::EffectKind::Add(atom) => {
                let (pred, args) = self.atom(atom)?;
                out.push(LEffect::Add(pred, args));
            }
            ast::EffectKind::Delete(atom) => {
                let (pred, args) = self.atom(atom)?;
                out.push(LEffect::Del(pred, args));
            }
            ast::EffectKind::And(list) => {
                for it in list {
                    self.effect_into(it, out)?;
                }
            }
            ast::EffectKind::Forall(vars, inner) => {
                let depth = self.vars.len();
                let bound = self.bind(vars)?;
                let body = self.effect(inner);
                self.vars.truncate(depth);
                out.push(LEffect::Forall(bound, body?));
            }
            ast::EffectKind::When(gd, inner) => {
                let cond = self.cond(gd, true)?;
                out.push(LEffect::When(cond, self.effect(inner)?));
            }
            ast::EffectKind::Assign(op, fluent, expr) => {
                let (func, args) = self.fluent(fluent)?;
                out.push(LEffect::Num(*op, func, args, self.expr(expr)?));
            }
            ast::EffectKind::AssignObject(..) => {
                return Err(unsupported(
                    "object fluents (or assigning `undefined`)",
                    effect.span,
                ))
            }
            ast::EffectKind::Timed(..) => return Err(unsupported("timed effects", effect.span)),
        }
        Ok(())
    }
}
