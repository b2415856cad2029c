//! An operator's effects, ground with a dispatch's parameters, as the
//! changes to write into ROSPlan's knowledge base.
//!
//! `RPActionInterface` sends an operator's `at start` effects right after
//! "enabled" and its `at end` effects after success, deletes before adds
//! in each batch (so an atom both deleted and added stays true, as in
//! PDDL). We do the same; an instantaneous `:action` has only end effects,
//! applied on success. (ROSPlan's own parser files the effects of a plain
//! `:action` under whatever time its last durative effect had, usually
//! `at start`, so its interface may write them before the action has even
//! run; we do not copy that.)
//!
//! Right-hand sides and `when` conditions are read in the state before the
//! action (the knowledge base's, fetched only when an effect needs it, see
//! [`needs_state`]), through the planner's evaluator, the one numeric
//! semantics of the workspace.

use pddl_parse::ast::{self, AssignOp, Domain, EffectKind, NumExprKind, TimeSpec};
use planner::validate::{self, Bindings, EvalError, GroundAtom, State, World};

/// An operator of the domain: an instantaneous or a durative action.
#[derive(Debug, Clone, Copy)]
pub struct Operator<'d> {
    /// Its name.
    pub name: &'d ast::Name,
    /// Its parameters.
    pub parameters: &'d [ast::TypedName],
    /// Its effect, if written.
    pub effect: Option<&'d ast::Effect>,
    /// Whether it is a `:durative-action` (its effects are timed).
    pub durative: bool,
}

impl<'d> Operator<'d> {
    /// The `:action` or `:durative-action` called `name` (case-insensitive);
    /// an `:action` wins, as in the validator.
    pub fn find(domain: &'d Domain, name: &str) -> Option<Operator<'d>> {
        let mut durative = None;
        for structure in &domain.structures {
            match structure {
                ast::Structure::Action(action)
                    if action.kind == ast::ActionKind::Action && action.name.is(name) =>
                {
                    return Some(Operator {
                        name: &action.name,
                        parameters: &action.parameters,
                        effect: action.effect.as_ref(),
                        durative: false,
                    });
                }
                ast::Structure::Durative(action) if action.name.is(name) => {
                    durative = durative.or(Some(Operator {
                        name: &action.name,
                        parameters: &action.parameters,
                        effect: action.effect.as_ref(),
                        durative: true,
                    }));
                }
                _ => {}
            }
        }
        durative
    }
}

/// When a change is written: after "enabled" or after success.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// `at start` effects of a durative action.
    Start,
    /// `at end` effects, and every effect of an instantaneous action.
    End,
}

/// How a numeric change is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NumericOp {
    /// Set the value (`AP_ASSIGN`).
    Assign,
    /// Add to the value (`AP_INCREASE`).
    Increase,
    /// Subtract from the value (`AP_DECREASE`).
    Decrease,
}

/// One change to the knowledge base's state.
#[derive(Debug, Clone, PartialEq)]
pub enum Change {
    /// A fact becomes false.
    Delete(GroundAtom),
    /// A fact becomes true.
    Add(GroundAtom),
    /// A function changes.
    Numeric {
        /// The ground function.
        fluent: GroundAtom,
        /// How.
        op: NumericOp,
        /// The operand, evaluated in the state before the action.
        value: f64,
    },
}

/// Why the effects could not be ground.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EffectError {
    /// A right-hand side or `when` condition cannot be evaluated.
    #[error("{0}")]
    Eval(#[from] EvalError),
    /// A construct the knowledge base has no item for.
    #[error("{0} cannot be written to ROSPlan's knowledge base")]
    Unsupported(String),
}

/// The changes of `operator` in `phase`: deletes, then adds, then numeric
/// changes. `state` is the state before the action (only read when
/// [`needs_state`] says so; otherwise an empty state will do).
pub fn ground(
    world: &World<'_>,
    state: &State,
    operator: &Operator<'_>,
    bindings: &Bindings,
    phase: Phase,
) -> Result<Vec<Change>, EffectError> {
    let Some(effect) = operator.effect else {
        return Ok(Vec::new());
    };
    let mut walk = Walk {
        world,
        state,
        wanted: phase,
        deletes: Vec::new(),
        adds: Vec::new(),
        numeric: Vec::new(),
    };
    // Untimed effects of a durative action are not PDDL; reading them as
    // end effects errs on the side of "only after success".
    walk.effect(effect, bindings, Phase::End)?;
    let mut res = walk.deletes;
    res.extend(walk.adds);
    res.extend(walk.numeric);
    Ok(res)
}

/// Whether grounding `operator` reads the state: a `when`, a right-hand
/// side with a fluent, or a scaling (which is sent as an assignment of the
/// product: ROSPlan's knowledge base adds where it should multiply).
pub(crate) fn needs_state(operator: &Operator<'_>) -> bool {
    operator.effect.is_some_and(effect_reads_state)
}

fn effect_reads_state(effect: &ast::Effect) -> bool {
    match &effect.kind {
        EffectKind::Add(_) | EffectKind::Delete(_) | EffectKind::AssignObject(..) => false,
        EffectKind::And(parts) => parts.iter().any(effect_reads_state),
        EffectKind::Forall(_, inner) | EffectKind::Timed(_, inner) => effect_reads_state(inner),
        EffectKind::When(..) => true,
        EffectKind::Assign(op, _, expr) => {
            matches!(op, AssignOp::ScaleUp | AssignOp::ScaleDown) || expr_reads_state(expr)
        }
    }
}

fn expr_reads_state(expr: &ast::NumExpr) -> bool {
    match &expr.kind {
        NumExprKind::Number(_) => false,
        NumExprKind::Op(_, operands) => operands.iter().any(expr_reads_state),
        NumExprKind::Neg(inner) => expr_reads_state(inner),
        _ => true,
    }
}

struct Walk<'w, 's> {
    world: &'w World<'w>,
    state: &'s State,
    wanted: Phase,
    deletes: Vec<Change>,
    adds: Vec<Change>,
    numeric: Vec<Change>,
}

impl Walk<'_, '_> {
    fn effect(
        &mut self,
        effect: &ast::Effect,
        bindings: &Bindings,
        phase: Phase,
    ) -> Result<(), EffectError> {
        match &effect.kind {
            EffectKind::And(parts) => {
                for part in parts {
                    self.effect(part, bindings, phase)?;
                }
            }
            EffectKind::Timed(spec, inner) => {
                let phase = match spec {
                    TimeSpec::AtStart => Phase::Start,
                    TimeSpec::AtEnd => Phase::End,
                    other => {
                        return Err(EffectError::Unsupported(format!(
                            "an effect timed `{other:?}`"
                        )))
                    }
                };
                self.effect(inner, bindings, phase)?;
            }
            _ if phase != self.wanted => {}
            EffectKind::Add(atom) => self.adds.push(Change::Add(ground_atom(atom, bindings)?)),
            EffectKind::Delete(atom) => self
                .deletes
                .push(Change::Delete(ground_atom(atom, bindings)?)),
            EffectKind::When(condition, inner) => {
                if validate::holds(self.world, self.state, condition, bindings)? {
                    self.effect(inner, bindings, phase)?;
                }
            }
            EffectKind::Forall(variables, inner) => {
                for extended in self.instances(variables, bindings) {
                    self.effect(inner, &extended, phase)?;
                }
            }
            EffectKind::Assign(op, fluent, expr) => {
                let fluent = ground_fluent(fluent, bindings)?;
                let value = validate::eval_num_expr(self.state, expr, bindings)?;
                self.numeric.push(self.numeric_change(*op, fluent, value)?);
            }
            EffectKind::AssignObject(..) => {
                return Err(EffectError::Unsupported(
                    "an object fluent assignment".into(),
                ))
            }
        }
        Ok(())
    }

    fn numeric_change(
        &self,
        op: AssignOp,
        fluent: GroundAtom,
        value: f64,
    ) -> Result<Change, EffectError> {
        let (op, value) = match op {
            AssignOp::Assign => (NumericOp::Assign, value),
            AssignOp::Increase => (NumericOp::Increase, value),
            AssignOp::Decrease => (NumericOp::Decrease, value),
            AssignOp::ScaleUp | AssignOp::ScaleDown => {
                let current = self
                    .state
                    .value(&fluent)
                    .ok_or_else(|| EvalError::Undefined(fluent.clone()))?;
                let scaled = if op == AssignOp::ScaleUp {
                    current * value
                } else if value == 0.0 {
                    return Err(
                        EvalError::DivisionByZero(format!("(scale-down {fluent} 0)")).into(),
                    );
                } else {
                    current / value
                };
                (NumericOp::Assign, scaled)
            }
        };
        Ok(Change::Numeric { fluent, op, value })
    }

    /// Every extension of `bindings` by objects of the variables' types.
    fn instances(&self, variables: &[ast::TypedName], bindings: &Bindings) -> Vec<Bindings> {
        let mut res = vec![bindings.clone()];
        for variable in variables {
            let objects = self.world.objects_of_type(variable.ty.as_ref());
            res = res
                .iter()
                .flat_map(|partial| {
                    objects.iter().map(move |object| {
                        let mut extended = partial.clone();
                        extended.bind(&variable.name.text, object);
                        extended
                    })
                })
                .collect();
        }
        res
    }
}

fn resolve(term: &ast::Term, bindings: &Bindings) -> Result<String, EvalError> {
    match term {
        ast::Term::Name(name) => Ok(name.key().into_owned()),
        ast::Term::Variable(name) => bindings
            .get(&name.key())
            .map(str::to_owned)
            .ok_or_else(|| EvalError::UnboundVariable(name.text.clone())),
    }
}

fn ground_atom(atom: &ast::Atom, bindings: &Bindings) -> Result<GroundAtom, EvalError> {
    Ok(GroundAtom {
        name: atom.predicate.key().into_owned(),
        args: atom
            .args
            .iter()
            .map(|it| resolve(it, bindings))
            .collect::<Result<_, _>>()?,
    })
}

fn ground_fluent(fluent: &ast::FluentTerm, bindings: &Bindings) -> Result<GroundAtom, EvalError> {
    Ok(GroundAtom {
        name: fluent.function.key().into_owned(),
        args: fluent
            .args
            .iter()
            .map(|it| resolve(it, bindings))
            .collect::<Result<_, _>>()?,
    })
}
