//! The static part of a task as the validator needs it: objects with their
//! types, the type hierarchy, and variable bindings.

use super::derived::Axioms;
use super::eval::EvalError;
use crate::numeric::Tolerance;
use pddl_parse::model::Typing;

use pddl_parse::ast::{self, Domain, Problem};

/// Variable bindings: `?x` (key with `?`, lower case) to an object name
/// (lower case). Later bindings shadow earlier ones, as nested quantifiers
/// do. Inside a durative action `?duration` is bound too, to a number.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Bindings {
    pairs: Vec<(String, String)>,
    duration: Option<f64>,
}

impl Bindings {
    /// Binds `variable` (with or without its `?`) to `object`.
    pub fn bind(&mut self, variable: &str, object: &str) {
        let key = if variable.starts_with('?') {
            variable.to_ascii_lowercase()
        } else {
            format!("?{}", variable.to_ascii_lowercase())
        };
        self.pairs.push((key, object.to_ascii_lowercase()));
    }

    /// The object bound to `variable` (its key, with `?`).
    pub fn get(&self, variable_key: &str) -> Option<&str> {
        self.pairs
            .iter()
            .rev()
            .find(|(var, _)| var == variable_key)
            .map(|(_, object)| object.as_str())
    }

    /// A copy with one more binding.
    pub(crate) fn with(&self, variable: &ast::Name, object: &str) -> Bindings {
        let mut res = self.clone();
        res.pairs
            .push((variable.key().into_owned(), object.to_string()));
        res
    }

    /// The same bindings with `?duration` standing for `duration`.
    pub(crate) fn with_duration(mut self, duration: f64) -> Bindings {
        self.duration = Some(duration);
        self
    }

    /// What `?duration` stands for, if it is bound.
    pub(crate) fn duration(&self) -> Option<f64> {
        self.duration
    }
}

/// Objects, constants and types of a domain/problem pair.
#[derive(Clone, Debug)]
pub struct World<'a> {
    pub(crate) domain: &'a Domain,
    pub(crate) problem: &'a Problem,
    /// Objects and their types (quantifiers enumerate in its order).
    typing: Typing,
    /// How comparisons decide (exact by default, see [`crate::numeric`]).
    pub(crate) tolerance: Tolerance,
    /// The derived predicates' rules in strata, or why they cannot be
    /// evaluated.
    pub(crate) axioms: Result<Axioms<'a>, EvalError>,
    /// How far apart happenings of a temporal plan must be to count as
    /// separate (see `temporal`).
    pub(crate) epsilon: f64,
    /// Whether an update of a fluent with no value fails the step (PDDL
    /// 2.1, unified-planning) instead of starting it from 0 (VAL).
    pub(crate) strict: bool,
}

impl<'a> World<'a> {
    /// Collects objects and types. Never fails: unknown types simply have
    /// no supertype but `object`.
    pub fn new(domain: &'a Domain, problem: &'a Problem) -> World<'a> {
        World {
            domain,
            problem,
            typing: Typing::new(domain, problem),
            tolerance: Tolerance::Exact,
            axioms: Axioms::of(domain),
            epsilon: super::temporal::DEFAULT_EPSILON,
            strict: false,
        }
    }

    /// The same world judging an `increase`, `decrease` or `scale-*` of a
    /// fluent that has no value as PDDL 2.1 and unified-planning do: the
    /// step fails. By default such an update starts from 0, as in VAL and
    /// the planner, and the report names each fluent it happened to.
    pub fn with_strict(mut self, strict: bool) -> World<'a> {
        self.strict = strict;
        self
    }

    /// Whether updates of fluents with no value fail (see
    /// [`World::with_strict`]).
    pub fn strict(&self) -> bool {
        self.strict
    }

    /// The same world judging comparisons by `tolerance` (VAL's slack, for
    /// reproducing VAL's verdicts).
    pub fn with_tolerance(mut self, tolerance: Tolerance) -> World<'a> {
        self.tolerance = tolerance;
        self
    }

    /// How comparisons decide.
    pub fn tolerance(&self) -> Tolerance {
        self.tolerance
    }

    /// The same world separating the happenings of temporal plans by
    /// `epsilon` (VAL's default is [`DEFAULT_EPSILON`](super::DEFAULT_EPSILON)):
    /// happenings less than `epsilon / 2` apart form one happening set. A
    /// negative or NaN `epsilon` counts as 0, so only equal times coincide.
    pub fn with_epsilon(mut self, epsilon: f64) -> World<'a> {
        self.epsilon = epsilon.max(0.0);
        self
    }

    /// How far apart happenings of a temporal plan must be.
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// The domain.
    pub fn domain(&self) -> &'a Domain {
        self.domain
    }

    /// The problem.
    pub fn problem(&self) -> &'a Problem {
        self.problem
    }

    /// Whether `object` is a declared object or constant.
    pub(crate) fn has_object(&self, object: &str) -> bool {
        self.typing.object(object).is_some()
    }

    /// Whether `object` has type `ty` (`None` means `object`), following
    /// the type hierarchy; `either` accepts any of its members.
    pub fn has_type(&self, object: &str, ty: Option<&ast::Type>) -> bool {
        self.typing.has_type(object, ty)
    }

    /// The objects of type `ty` (keys), in declaration order.
    pub fn objects_of_type(&self, ty: Option<&ast::Type>) -> Vec<&str> {
        self.typing
            .objects_of(ty)
            .into_iter()
            .map(|id| self.typing.keys()[id.0 as usize].as_str())
            .collect()
    }

    /// Every binding of `variables` to objects of their types, extending
    /// `base`, in lexicographic declaration order.
    pub(crate) fn instantiations(
        &self,
        variables: &[ast::TypedName],
        base: &Bindings,
    ) -> Vec<Bindings> {
        let mut res = vec![base.clone()];
        for variable in variables {
            let candidates = self.objects_of_type(variable.ty.as_ref());
            res = res
                .iter()
                .flat_map(|partial| {
                    candidates
                        .iter()
                        .map(|object| partial.with(&variable.name, object))
                })
                .collect();
        }
        res
    }
}

/// `t`, or `(either a b)`, for messages.
pub(crate) fn print_type(ty: Option<&ast::Type>) -> String {
    match ty {
        None => pddl_parse::model::ROOT_TYPE.to_string(),
        Some(ast::Type::Name(name)) => name.text.clone(),
        Some(ast::Type::Either(names, _)) => {
            let members: Vec<&str> = names.iter().map(|it| it.text.as_str()).collect();
            format!("(either {})", members.join(" "))
        }
    }
}
