//! Refinements as edits: bound values in the problem's init, numbers in the
//! domain, learned preconditions with their coefficient fluents.
//!
//! A refinement is data ([`Change`]). It is applied twice: to the AST (so the
//! engine and the planner see the refined knowledge) and to the original
//! *text* as a span-preserving rewrite, where only the changed numbers and
//! the added conjuncts, declarations and init facts differ from the input;
//! comments and layout are kept. Writing the files is the caller's job.

use pddl_parse::ast::{self, CompOp, GdKind, NumExpr, NumExprKind};
use pddl_parse::{edit, Span};
use serde::Serialize;

use crate::attributes::{BoundTarget, Side};
use crate::experience::GroundAtom;

/// One difference between the original and the refined knowledge.
// Changes are few (one per refinement); boxing would only add noise.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum Change {
    /// A bound value.
    Bound(BoundChange),
    /// A learned precondition.
    Precondition(NewPrecondition),
}

/// A bound moved from `old` to `new`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundChange {
    /// What changed.
    #[serde(serialize_with = "serialize_display")]
    pub target: BoundTarget,
    /// The value in the input files (`None` for a learned coefficient).
    pub old: Option<f64>,
    /// The refined value.
    pub new: f64,
}

/// A new conjunct of an action's precondition, comparing a slave attribute
/// with a linear function of its master whose coefficients are new fluents;
/// with a `range`, only where the master lies in it:
/// `(imply (and (>= master lo) (<= master hi)) (OP slave line))`.
#[derive(Debug, Clone, PartialEq)]
pub struct NewPrecondition {
    /// The action, lower case.
    pub action: String,
    /// The comparison `slave OP (+ c0 (* c1 master))`.
    pub op: CompOp,
    /// The slave attribute, lifted.
    pub slave: NumExpr,
    /// The master attribute, lifted.
    pub master: NumExpr,
    /// The intercept fluent, lifted (`(grip_hwangle_c0 ?r)`).
    pub c0: ast::FluentTerm,
    /// The slope fluent, lifted.
    pub c1: ast::FluentTerm,
    /// The fluents of the master's interval `[lo, hi]` the comparison holds
    /// on, lifted (`None`: it holds everywhere).
    pub range: Option<(ast::FluentTerm, ast::FluentTerm)>,
    /// Declarations to add to `:functions`: name and typed parameters.
    pub functions: Vec<(String, Vec<(String, String)>)>,
    /// Init facts to add: the ground coefficient fluents (their values are
    /// the current bound values).
    pub init: Vec<GroundAtom>,
}

impl NewPrecondition {
    /// The bound expression `(+ c0 (* c1 master))`.
    pub fn bound(&self) -> NumExpr {
        let fluent = |term: &ast::FluentTerm| NumExpr {
            kind: NumExprKind::Fluent(term.clone()),
            span: Span::SYNTHETIC,
        };
        NumExpr {
            kind: NumExprKind::Op(
                ast::ArithOp::Add,
                vec![
                    fluent(&self.c0),
                    NumExpr {
                        kind: NumExprKind::Op(
                            ast::ArithOp::Mul,
                            vec![fluent(&self.c1), self.master.clone()],
                        ),
                        span: Span::SYNTHETIC,
                    },
                ],
            ),
            span: Span::SYNTHETIC,
        }
    }

    /// The conjunct as an AST node.
    pub fn gd(&self) -> ast::Gd {
        let gd = |kind| ast::Gd {
            kind,
            span: Span::SYNTHETIC,
            trivia: ast::Trivia::default(),
        };
        let comparison = gd(GdKind::Compare(self.op, self.slave.clone(), self.bound()));
        let Some((lo, hi)) = &self.range else {
            return comparison;
        };
        let fluent = |term: &ast::FluentTerm| NumExpr {
            kind: NumExprKind::Fluent(term.clone()),
            span: Span::SYNTHETIC,
        };
        let within = gd(GdKind::And(vec![
            gd(GdKind::Compare(CompOp::Ge, self.master.clone(), fluent(lo))),
            gd(GdKind::Compare(CompOp::Le, self.master.clone(), fluent(hi))),
        ]));
        gd(GdKind::Imply(Box::new(within), Box::new(comparison)))
    }

    /// The conjunct as PDDL text.
    pub fn text(&self) -> String {
        let comparison = format!(
            "({} {} {})",
            self.op.symbol(),
            crate::attributes::expr_text(&self.slave),
            crate::attributes::expr_text(&self.bound())
        );
        let Some((lo, hi)) = &self.range else {
            return comparison;
        };
        let master = crate::attributes::expr_text(&self.master);
        let fluent = |term: &ast::FluentTerm| {
            crate::attributes::expr_text(&NumExpr {
                kind: NumExprKind::Fluent(term.clone()),
                span: Span::SYNTHETIC,
            })
        };
        format!(
            "(imply (and (>= {master} {}) (<= {master} {})) {comparison})",
            fluent(lo),
            fluent(hi)
        )
    }

    /// Whether the conjunct needs `:disjunctive-preconditions`.
    pub(crate) fn is_disjunctive(&self) -> bool {
        self.range.is_some()
    }
}

fn serialize_display<S: serde::Serializer, T: std::fmt::Display>(
    value: &T,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    serializer.collect_str(value)
}

/// Why an edit could not be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ApplyError {
    /// The bound's node is not in the tree.
    #[error("cannot find `{0}` to refine")]
    Missing(String),
    /// The edit API refused an edit.
    #[error("editing the refined files: {0}")]
    Edit(String),
}

// ---------------------------------------------------------------------------
// AST edits

/// Sets a bound in the ASTs.
pub(crate) fn set_bound(
    domain: &mut ast::Domain,
    problem: &mut ast::Problem,
    target: &BoundTarget,
    value: f64,
) -> Result<(), ApplyError> {
    let missing = || ApplyError::Missing(target.store_name());
    let number = match target {
        BoundTarget::InitFluent(key) => init_value_mut(problem, key).ok_or_else(missing)?,
        BoundTarget::DomainNumber { .. } => {
            domain_number_mut(domain, target).ok_or_else(missing)?
        }
    };
    let span = number.span;
    *number = NumExpr {
        kind: NumExprKind::Number(ast::Number::synthetic(value)),
        span,
    };
    Ok(())
}

fn init_value_mut<'a>(problem: &'a mut ast::Problem, key: &GroundAtom) -> Option<&'a mut NumExpr> {
    problem
        .init
        .iter_mut()
        .find_map(|element| match &mut element.kind {
            ast::InitKind::Assign(fluent, expr) if fluent_key(fluent).as_ref() == Some(key) => {
                Some(expr)
            }
            _ => None,
        })
}

fn init_value<'a>(problem: &'a ast::Problem, key: &GroundAtom) -> Option<&'a NumExpr> {
    problem.init.iter().find_map(|element| match &element.kind {
        ast::InitKind::Assign(fluent, expr) if fluent_key(fluent).as_ref() == Some(key) => {
            Some(expr)
        }
        _ => None,
    })
}

/// The ground key of an init fluent.
pub fn fluent_key(fluent: &ast::FluentTerm) -> Option<GroundAtom> {
    let args: Vec<String> = fluent
        .args
        .iter()
        .map(|it| it.name().key().into_owned())
        .collect();
    GroundAtom::checked(&fluent.function.key(), &args).ok()
}

fn domain_number_mut<'a>(
    domain: &'a mut ast::Domain,
    target: &BoundTarget,
) -> Option<&'a mut NumExpr> {
    let BoundTarget::DomainNumber {
        action,
        conjunct_idx,
        side,
        path,
    } = target
    else {
        return None;
    };
    let action = domain.action_mut(action)?;
    let precondition = action.precondition.as_mut()?;
    let conjunct = if matches!(precondition.kind, GdKind::And(_)) {
        match &mut precondition.kind {
            GdKind::And(parts) => parts.get_mut(*conjunct_idx)?,
            _ => return None,
        }
    } else if *conjunct_idx == 0 {
        precondition
    } else {
        return None;
    };
    let GdKind::Compare(_, lhs, rhs) = &mut conjunct.kind else {
        return None;
    };
    let mut expr = match side {
        Side::Left => lhs,
        Side::Right => rhs,
    };
    for idx in path {
        expr = match &mut expr.kind {
            NumExprKind::Op(_, operands) => operands.get_mut(*idx)?,
            _ => return None,
        };
    }
    matches!(expr.kind, NumExprKind::Number(_)).then_some(expr)
}

fn domain_number<'a>(domain: &'a ast::Domain, target: &BoundTarget) -> Option<&'a NumExpr> {
    let BoundTarget::DomainNumber {
        action,
        conjunct_idx,
        side,
        path,
    } = target
    else {
        return None;
    };
    let action = domain.action(action)?;
    let conjunct = *ast::Gd::conjuncts_of(action.precondition.as_ref()).get(*conjunct_idx)?;
    let GdKind::Compare(_, lhs, rhs) = &conjunct.kind else {
        return None;
    };
    let mut expr = match side {
        Side::Left => lhs,
        Side::Right => rhs,
    };
    for idx in path {
        expr = match &expr.kind {
            NumExprKind::Op(_, operands) => operands.get(*idx)?,
            _ => return None,
        };
    }
    matches!(expr.kind, NumExprKind::Number(_)).then_some(expr)
}

/// Adds a learned precondition, its declarations and init facts (value 0;
/// the bounds are set afterwards) to the ASTs.
pub fn add_precondition(
    domain: &mut ast::Domain,
    problem: &mut ast::Problem,
    new: &NewPrecondition,
) -> Result<(), ApplyError> {
    for (name, params) in &new.functions {
        if domain.function(name).is_some() {
            continue;
        }
        domain.functions.push(ast::FunctionDecl {
            skeleton: ast::Skeleton {
                name: ast::Name::synthetic(name.clone()),
                params: params
                    .iter()
                    .map(|(var, ty)| ast::TypedName {
                        name: ast::Name::synthetic(var.clone()),
                        ty: Some(ast::Type::Name(ast::Name::synthetic(ty.clone()))),
                        trivia: ast::Trivia::default(),
                    })
                    .collect(),
                span: Span::SYNTHETIC,
                trivia: ast::Trivia::default(),
            },
            ty: ast::FunctionType::Implicit,
        });
    }
    if new.is_disjunctive() && needs_disjunctive_flag(domain) {
        domain
            .requirements
            .push(ast::Name::synthetic(DISJUNCTIVE_FLAG));
    }
    let action = domain
        .action_mut(&new.action)
        .ok_or_else(|| ApplyError::Missing(new.action.clone()))?;
    let gd = new.gd();
    match &mut action.precondition {
        Some(ast::Gd {
            kind: GdKind::And(parts),
            ..
        }) => parts.push(gd),
        Some(other) => {
            let old = other.clone();
            *other = ast::Gd {
                kind: GdKind::And(vec![old, gd]),
                span: other.span,
                trivia: ast::Trivia::default(),
            };
        }
        None => action.precondition = Some(gd),
    }
    for key in &new.init {
        if init_value(problem, key).is_some() {
            continue;
        }
        problem.init.push(ast::InitElement {
            kind: ast::InitKind::Assign(
                ast::FluentTerm {
                    function: ast::Name::synthetic(key.name()),
                    args: key
                        .args()
                        .iter()
                        .map(|it| ast::Term::Name(ast::Name::synthetic(it.clone())))
                        .collect(),
                    span: Span::SYNTHETIC,
                },
                NumExpr {
                    kind: NumExprKind::Number(ast::Number::synthetic(0.0)),
                    span: Span::SYNTHETIC,
                },
            ),
            span: Span::SYNTHETIC,
            trivia: ast::Trivia::default(),
        });
    }
    Ok(())
}

const DISJUNCTIVE_FLAG: &str = ":disjunctive-preconditions";

/// Whether a domain that declares its requirements lacks the flag an
/// `imply` needs (`:adl` implies it; a domain declaring none gets none).
fn needs_disjunctive_flag(domain: &ast::Domain) -> bool {
    !domain.requirements.is_empty()
        && !domain
            .requirements
            .iter()
            .any(|it| it.is(DISJUNCTIVE_FLAG) || it.is(":adl"))
}

/// The value of a bound in the ASTs.
pub fn bound_value(
    domain: &ast::Domain,
    problem: &ast::Problem,
    target: &BoundTarget,
) -> Option<f64> {
    let expr = match target {
        BoundTarget::InitFluent(key) => init_value(problem, key)?,
        BoundTarget::DomainNumber { .. } => domain_number(domain, target)?,
    };
    match &expr.kind {
        NumExprKind::Number(number) => Some(number.value),
        _ => None,
    }
}

// ---------------------------------------------------------------------------
// Span-preserving text rewrite

/// The refined texts of the input files.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RefinedTexts {
    /// The domain file.
    pub domain: String,
    /// The problem file.
    pub problem: String,
}

struct Patch {
    start: usize,
    end: usize,
    text: String,
}

/// Rewrites the original texts through [`pddl_parse::edit`]'s
/// span-preserving writer: each changed number is replaced in place, learned
/// conjuncts and init facts are appended after the last existing item with
/// its separator. The edit API has no call for `:functions` declarations, so
/// those are inserted first, on lines of their own after the last declaration
/// with its indentation, and the domain is parsed again before editing.
/// Everything else is kept byte for byte.
pub(crate) fn rewrite(
    domain_text: &str,
    domain: &ast::Domain,
    problem_text: &str,
    _problem: &ast::Problem,
    changes: &[Change],
) -> Result<RefinedTexts, ApplyError> {
    let mut declarations = String::new();
    for change in changes {
        let Change::Precondition(new) = change else {
            continue;
        };
        for (name, params) in &new.functions {
            if domain.function(name).is_some() {
                continue;
            }
            let mut text = format!("({name}");
            for (var, ty) in params {
                text.push_str(&format!(" {var} - {ty}"));
            }
            text.push(')');
            if !declarations.is_empty() {
                declarations.push('\n');
            }
            declarations.push_str(&text);
        }
    }
    let mut patches = Vec::new();
    if !declarations.is_empty() {
        let last = domain
            .functions
            .last()
            .map(|it| it.skeleton.span)
            .ok_or_else(|| ApplyError::Missing(":functions".into()))?;
        patches.push(insert_after_item(domain_text, last, &declarations));
    }
    let disjunctive = changes
        .iter()
        .any(|it| matches!(it, Change::Precondition(new) if new.is_disjunctive()));
    if disjunctive && needs_disjunctive_flag(domain) {
        if let Some(last) = domain.requirements.last() {
            let end = last.span.end as usize;
            patches.push(Patch {
                start: end,
                end,
                text: format!(" {DISJUNCTIVE_FLAG}"),
            });
        }
    }
    let domain_source = if patches.is_empty() {
        domain_text.to_owned()
    } else {
        apply_patches(domain_text, patches)
    };
    let mut domain_edit = edit::DomainEdit::parse(domain_source).map_err(edit_error)?;
    let mut problem_edit = edit::ProblemEdit::parse(problem_text).map_err(edit_error)?;
    let learned_init: Vec<&GroundAtom> = changes
        .iter()
        .filter_map(|it| match it {
            Change::Precondition(new) => Some(&new.init),
            Change::Bound(_) => None,
        })
        .flatten()
        .collect();
    let value_of = |key: &GroundAtom| {
        changes.iter().find_map(|it| match it {
            Change::Bound(change) if change.target == BoundTarget::InitFluent(key.clone()) => {
                Some(change.new)
            }
            _ => None,
        })
    };
    for change in changes {
        match change {
            Change::Bound(change) => match &change.target {
                BoundTarget::InitFluent(key) => {
                    if learned_init.contains(&key) {
                        continue;
                    }
                    let args: Vec<&str> = key.args().iter().map(String::as_str).collect();
                    problem_edit
                        .set_init_fluent(key.name(), &args, change.new)
                        .map_err(edit_error)?;
                }
                BoundTarget::DomainNumber { action, .. } => {
                    let path = node_path(domain, &change.target)
                        .ok_or_else(|| ApplyError::Missing(change.target.store_name()))?;
                    domain_edit
                        .set_number(action, &path, change.new)
                        .map_err(edit_error)?;
                }
            },
            Change::Precondition(new) => {
                domain_edit
                    .add_precondition(&new.action, new.gd())
                    .map_err(edit_error)?;
                for key in &new.init {
                    let args: Vec<&str> = key.args().iter().map(String::as_str).collect();
                    problem_edit
                        .set_or_add_init_fluent(key.name(), &args, value_of(key).unwrap_or(0.0))
                        .map_err(edit_error)?;
                }
            }
        }
    }
    Ok(RefinedTexts {
        domain: domain_edit.to_preserving(),
        problem: problem_edit.to_preserving(),
    })
}

fn edit_error(err: edit::EditError) -> ApplyError {
    ApplyError::Edit(err.to_string())
}

/// The edit API's path to a domain number: the conjunct (when the
/// precondition is an `and`), the side (0 or 1), then the operands.
fn node_path(domain: &ast::Domain, target: &BoundTarget) -> Option<edit::NodePath> {
    let BoundTarget::DomainNumber {
        action,
        conjunct_idx,
        side,
        path,
    } = target
    else {
        return None;
    };
    let precondition = domain.action(action)?.precondition.as_ref()?;
    let mut res = Vec::new();
    if matches!(precondition.kind, GdKind::And(_)) {
        res.push(*conjunct_idx);
    }
    res.push(match side {
        Side::Left => 0,
        Side::Right => 1,
    });
    res.extend(path);
    Some(edit::NodePath(res))
}

/// Inserts `lines` after the item at `span`: on new lines with the item's
/// indentation, after an end-of-line comment of that line when there is one.
fn insert_after_item(text: &str, span: Span, lines: &str) -> Patch {
    let start = span.start as usize;
    let line_start = text[..start].rfind('\n').map_or(0, |it| it + 1);
    let before = &text[line_start..start];
    let indent: String = if before.trim().is_empty() {
        before.to_owned()
    } else {
        before
            .chars()
            .take_while(|it| it.is_whitespace())
            .collect::<String>()
            + "  "
    };
    let end = span.end as usize;
    let line_end = text[end..].find('\n').map_or(text.len(), |it| end + it);
    let rest = text[end..line_end].trim_start();
    let position = if rest.starts_with(';') { line_end } else { end };
    let mut inserted = String::new();
    for line in lines.lines() {
        inserted.push('\n');
        inserted.push_str(&indent);
        inserted.push_str(line);
    }
    Patch {
        start: position,
        end: position,
        text: inserted,
    }
}

fn apply_patches(text: &str, mut patches: Vec<Patch>) -> String {
    patches.sort_by_key(|it| (it.start, it.end));
    let mut res = String::with_capacity(text.len());
    let mut cursor = 0;
    for patch in patches {
        if patch.start < cursor {
            continue;
        }
        res.push_str(&text[cursor..patch.start]);
        res.push_str(&patch.text);
        cursor = patch.end;
    }
    res.push_str(&text[cursor..]);
    res
}
