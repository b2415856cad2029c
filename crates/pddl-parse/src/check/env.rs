//! Everything a domain declares, in hash maps keyed by lower-case name,
//! built once per domain and shared by the checks of all its problems.

use super::names::{skeleton_text, typed_list_text};
use super::requirements::{Feature, FeatureUse};
use super::types::{Ty, TypeTable};
use crate::ast::{Domain, FunctionDecl, FunctionType, Name, Skeleton, Structure, TypedName};
use crate::diagnostic::{Code, Diagnostic};
use crate::model::name_map::NameMap;
use crate::model::Symbols;

/// A declared constant or object.
pub(super) struct Entity<'a> {
    /// The declaring name (for "declared here").
    pub name: &'a Name,
    /// Its type.
    pub ty: Ty,
}

/// A declared predicate or function.
pub(super) struct Signature<'a> {
    /// The declaration as written, for messages.
    pub skeleton: &'a Skeleton,
    /// One resolved type per parameter.
    pub params: Vec<Ty>,
    /// For object fluents, the value type; `None` for numeric ones and
    /// predicates.
    pub value: Option<Ty>,
}

/// The declarations of one domain.
pub(super) struct DomainEnv<'a> {
    pub domain: &'a Domain,
    pub types: TypeTable,
    pub constants: NameMap<Entity<'a>>,
    /// The ids the signatures below are indexed by.
    pub symbols: Symbols,
    /// By [`crate::model::PredicateId`].
    pub predicates: Vec<Signature<'a>>,
    /// By [`crate::model::FunctionId`].
    pub functions: Vec<Signature<'a>>,
}

impl<'a> DomainEnv<'a> {
    /// Indexes `domain`. Problems with the declarations themselves
    /// (duplicates, unknown types) go to `out`; features the declarations
    /// use go to `features`.
    pub(super) fn build(
        domain: &'a Domain,
        out: &mut Vec<Diagnostic>,
        features: &mut FeatureUse,
    ) -> DomainEnv<'a> {
        if let Some(first) = domain.types.first() {
            features.note(Feature::Typing, first.name.span);
        }
        let types = TypeTable::build(&domain.types, out);
        let mut env = DomainEnv {
            domain,
            types,
            constants: NameMap::default(),
            symbols: Symbols::new(domain),
            predicates: Vec::new(),
            functions: Vec::new(),
        };
        env.constants = entities(&env.types, &domain.constants, "constant", out, features);
        for (idx, skeleton) in domain.predicates.iter().enumerate() {
            // A duplicate's types are still checked, so resolve it first.
            let signature = env.signature(skeleton, None, out, features);
            let first = env
                .symbols
                .predicate(&skeleton.name.text)
                .map(|id| &env.symbols[id]);
            match first {
                Some(first) if first.declaration != idx => {
                    let first = &domain.predicates[first.declaration];
                    out.push(duplicate_signature(
                        skeleton,
                        first,
                        "predicate",
                        ":predicates",
                    ));
                }
                _ => env.predicates.push(signature),
            }
        }
        for (idx, function) in domain.functions.iter().enumerate() {
            note_function_features(function, features);
            let value = match &function.ty {
                FunctionType::Implicit | FunctionType::Number(_) => None,
                FunctionType::Object(ty) => Some(env.types.resolve(Some(ty), out)),
            };
            let signature = env.signature(&function.skeleton, value, out, features);
            let name = &function.skeleton.name.text;
            let first = env.symbols.function(name).map(|id| &env.symbols[id]);
            match first {
                Some(first) if first.declaration != idx => {
                    let first = &domain.functions[first.declaration].skeleton;
                    out.push(duplicate_signature(
                        &function.skeleton,
                        first,
                        "function",
                        ":functions",
                    ));
                }
                _ => env.functions.push(signature),
            }
        }
        check_duplicate_structures(domain, out);
        env
    }

    fn signature(
        &self,
        skeleton: &'a Skeleton,
        value: Option<Ty>,
        out: &mut Vec<Diagnostic>,
        features: &mut FeatureUse,
    ) -> Signature<'a> {
        check_declared_parameters(skeleton, out);
        let params = skeleton
            .params
            .iter()
            .map(|param| {
                if let Some(ty) = &param.ty {
                    features.note(Feature::Typing, type_span(ty));
                }
                self.types.resolve(param.ty.as_ref(), out)
            })
            .collect();
        Signature {
            skeleton,
            params,
            value,
        }
    }

    /// The predicate named `name`, any case.
    pub(super) fn predicate(&self, name: &str) -> Option<&Signature<'a>> {
        let id = self.symbols.predicate(name)?;
        Some(&self.predicates[id.0 as usize])
    }

    /// The function named `name`, any case.
    pub(super) fn function(&self, name: &str) -> Option<&Signature<'a>> {
        let id = self.symbols.function(name)?;
        Some(&self.functions[id.0 as usize])
    }

    /// The constant named `name`, any case.
    pub(super) fn constant(&self, name: &str) -> Option<&Entity<'a>> {
        self.constants.get(name)
    }
}

/// The span of a written type, for pointing at a use of typing.
pub(super) fn type_span(ty: &crate::ast::Type) -> crate::span::Span {
    match ty {
        crate::ast::Type::Name(name) => name.span,
        crate::ast::Type::Either(_, span) => *span,
    }
}

/// `total-cost` alone needs only `:action-costs`; any other function
/// needs numeric or object fluents.
fn note_function_features(function: &FunctionDecl, features: &mut FeatureUse) {
    let span = function.skeleton.span;
    match function.ty {
        FunctionType::Object(_) => features.note(Feature::ObjectFluents, span),
        _ if function.skeleton.name.is("total-cost") && function.skeleton.params.is_empty() => {
            features.note(Feature::ActionCosts, span)
        }
        _ => features.note(Feature::NumericFluents, span),
    }
}

/// Indexes constants or objects, reporting duplicates and unknown types.
pub(super) fn entities<'a>(
    types: &TypeTable,
    list: &'a [TypedName],
    what: &str,
    out: &mut Vec<Diagnostic>,
    features: &mut FeatureUse,
) -> NameMap<Entity<'a>> {
    let mut res: NameMap<Entity<'a>> = NameMap::with_capacity(list.len());
    let section = if what == "object" {
        ":objects"
    } else {
        ":constants"
    };
    for entry in list {
        if let Some(ty) = &entry.ty {
            features.note(Feature::Typing, type_span(ty));
        }
        let ty = types.resolve(entry.ty.as_ref(), out);
        super::values::reserved_name(&entry.name, what, out);
        let entity = Entity {
            name: &entry.name,
            ty: ty.clone(),
        };
        if let Err(first) = res.insert(&entry.name.text, entity) {
            let code = if what == "object" {
                Code::DuplicateObject
            } else {
                Code::DuplicateConstant
            };
            let first_span = first.name.span;
            let name = &entry.name.text;
            // IPC-2011's temporal machine shop gives an object two types
            // this way; VAL and the model (`Typing`) read it as one object
            // with both. The checker stops judging its arguments' types
            // rather than pick one of the two.
            let other_type = first.ty != ty;
            let diagnostic = if other_type {
                Diagnostic::warning(
                    code,
                    entry.name.span,
                    format!("{what} `{name}` is declared again with another type, expected each {what} declared once in `{section}`"),
                )
                .with_note("it has the types of both declarations, as VAL reads it")
                .with_help(format!("declare it once, with both types: ({section} {name} - (either ...))"))
            } else {
                Diagnostic::error(
                    code,
                    entry.name.span,
                    format!("{what} `{name}` is declared twice, expected each {what} declared once in `{section}`"),
                )
                .with_help(format!("declare it once: ({section} {name} - type ...)"))
            };
            out.push(
                diagnostic
                    .with_label("declared again")
                    .with_secondary(first_span, "first declared here"),
            );
            if other_type {
                if let Some(entity) = res.get_mut(name) {
                    entity.ty = Ty::Any;
                }
            }
        }
    }
    res
}

/// `skeleton` declares again what `first` declared.
fn duplicate_signature(
    skeleton: &Skeleton,
    first: &Skeleton,
    what: &str,
    section: &str,
) -> Diagnostic {
    let name = &skeleton.name;
    Diagnostic::error(
        if what == "predicate" {
            Code::DuplicatePredicate
        } else {
            Code::DuplicateFunction
        },
        name.span,
        format!(
            "{what} `{}` is declared twice, expected each {what} declared once in `{section}`",
            name.text
        ),
    )
    .with_label("declared again")
    .with_secondary(first.name.span, "first declared here")
    .with_help(format!(
        "keep one declaration: ({section} {} ...)",
        skeleton_text(first)
    ))
}

/// Reports a `?variable` listed twice in one parameter list that binds
/// variables (an action's, a quantifier's): which one a use means is
/// ambiguous, so it is an error.
pub(super) fn check_duplicate_parameters(params: &[TypedName], out: &mut Vec<Diagnostic>) {
    for (param, first) in repeated_names(params) {
        out.push(
            duplicate_parameter(Diagnostic::error, param, first).with_help(format!(
                "rename one: :parameters ({})",
                typed_list_text(params)
            )),
        );
    }
}

/// The same in a predicate or function declaration, a warning: there the
/// names only count the arguments and no use can be ambiguous, and IPC-2000
/// logistics declares `(in ?obj ?obj)`.
fn check_declared_parameters(skeleton: &Skeleton, out: &mut Vec<Diagnostic>) {
    for (param, first) in repeated_names(&skeleton.params) {
        out.push(
            duplicate_parameter(Diagnostic::warning, param, first).with_help(format!(
                "give each argument its own name: {}",
                super::names::skeleton_text(skeleton)
            )),
        );
    }
}

/// Each parameter whose name an earlier one already has, with that one.
fn repeated_names(params: &[TypedName]) -> impl Iterator<Item = (&TypedName, &TypedName)> {
    // Parameter lists are short; a quadratic scan beats hashing here.
    params.iter().enumerate().filter_map(|(idx, param)| {
        params[..idx]
            .iter()
            .find(|earlier| earlier.name.text.eq_ignore_ascii_case(&param.name.text))
            .map(|first| (param, first))
    })
}

fn duplicate_parameter(
    severity: fn(Code, crate::span::Span, String) -> Diagnostic,
    param: &TypedName,
    first: &TypedName,
) -> Diagnostic {
    let message = format!(
        "parameter `{}` is listed twice, expected distinct parameter names",
        param.name.text
    );
    severity(Code::DuplicateParameter, param.name.span, message)
        .with_label("listed again")
        .with_secondary(first.name.span, "first listed here")
}

/// Actions, durative actions, processes and events share one name space.
fn check_duplicate_structures(domain: &Domain, out: &mut Vec<Diagnostic>) {
    let mut seen: NameMap<&Name> = NameMap::default();
    for structure in &domain.structures {
        let name = match structure {
            Structure::Action(action) => &action.name,
            Structure::Durative(action) => &action.name,
            // Several `:derived` rules for one predicate are a disjunction.
            Structure::Derived(_) => continue,
        };
        if let Err(first) = seen.insert(&name.text, name) {
            out.push(
                Diagnostic::error(
                    Code::DuplicateAction,
                    name.span,
                    format!(
                        "action `{}` is defined twice, expected each action name once",
                        name.text
                    ),
                )
                .with_label("defined again")
                .with_secondary(first.span, "first defined here")
                .with_help("rename one: (:action NEW-NAME :parameters (...) :precondition GD :effect EFFECT)"),
            );
        }
    }
}
