//! The grounder against a naive reference: enumerate every parameter tuple
//! by type, keep those whose precondition can hold given the static facts
//! and fluents of the initial state, then run relaxed reachability over
//! them. Written from the PDDL semantics alone (it shares no code with
//! `planner::ground`), so a join that drops or invents a binding shows as a
//! difference in the two sets.

use pddl_parse::{ast, parse_domain, parse_problem, FileId, Severity};
use planner::ground::{instances, Instances};
use proptest::prelude::*;
use std::collections::{BTreeSet, HashMap, HashSet};

/// A ground literal `(pred args)` with its sign, or a numeric comparison
/// whose truth depends on the state.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
enum Lit {
    Fact(String, bool),
    Numeric,
}

/// A ground condition with the static parts decided.
#[derive(Clone, Debug)]
enum Formula {
    Const(bool),
    Lit(Lit),
    And(Vec<Formula>),
    Or(Vec<Formula>),
}

/// A formula with more clauses than this is not expanded: the task is
/// skipped (its actions are left to the random tasks).
const MAX_CLAUSES: usize = 4096;

struct Reference {
    /// Objects (domain constants and problem objects), lowercased.
    objects: Vec<String>,
    /// Every type of each object, supertypes and `object` included.
    object_types: HashMap<String, HashSet<String>>,
    static_preds: HashSet<String>,
    static_funcs: HashSet<String>,
    init_atoms: HashSet<String>,
    init_values: HashMap<String, f64>,
    /// A DNF was cut at [`MAX_CLAUSES`].
    inexact: bool,
}

fn atom_key(pred: &str, args: &[String]) -> String {
    let mut key = format!("({pred}");
    for arg in args {
        key.push(' ');
        key.push_str(arg);
    }
    key.push(')');
    key
}

fn type_list(ty: Option<&ast::Type>) -> Vec<String> {
    match ty {
        None => vec!["object".to_string()],
        Some(ast::Type::Name(name)) => vec![name.key().into_owned()],
        Some(ast::Type::Either(names, _)) => names.iter().map(|it| it.key().into_owned()).collect(),
    }
}

fn effect_symbols(effect: &ast::Effect, preds: &mut HashSet<String>, funcs: &mut HashSet<String>) {
    match &effect.kind {
        ast::EffectKind::Add(atom) | ast::EffectKind::Delete(atom) => {
            preds.insert(atom.predicate.key().into_owned());
        }
        ast::EffectKind::And(list) => list.iter().for_each(|it| effect_symbols(it, preds, funcs)),
        ast::EffectKind::Forall(_, inner)
        | ast::EffectKind::When(_, inner)
        | ast::EffectKind::Timed(_, inner) => effect_symbols(inner, preds, funcs),
        ast::EffectKind::Assign(_, fluent, _) | ast::EffectKind::AssignObject(fluent, _) => {
            funcs.insert(fluent.function.key().into_owned());
        }
    }
}

fn actions(domain: &ast::Domain) -> impl Iterator<Item = &ast::Action> {
    domain.structures.iter().filter_map(|it| match it {
        ast::Structure::Action(action) => Some(action),
        _ => None,
    })
}

fn rules(domain: &ast::Domain) -> impl Iterator<Item = &ast::Derived> {
    domain.structures.iter().filter_map(|it| match it {
        ast::Structure::Derived(rule) => Some(rule),
        _ => None,
    })
}

impl Reference {
    fn new(domain: &ast::Domain, problem: &ast::Problem) -> Reference {
        let mut parents: HashMap<String, HashSet<String>> = HashMap::new();
        for entry in &domain.types {
            parents
                .entry(entry.name.key().into_owned())
                .or_default()
                .extend(type_list(entry.ty.as_ref()));
        }
        let mut objects = Vec::new();
        let mut object_types: HashMap<String, HashSet<String>> = HashMap::new();
        for entry in domain.constants.iter().chain(&problem.objects) {
            let name = entry.name.key().into_owned();
            if !object_types.contains_key(&name) {
                objects.push(name.clone());
            }
            let types = object_types.entry(name).or_default();
            let mut todo = type_list(entry.ty.as_ref());
            todo.push("object".to_string());
            while let Some(ty) = todo.pop() {
                if types.insert(ty.clone()) {
                    todo.extend(parents.get(&ty).into_iter().flatten().cloned());
                }
            }
        }
        let mut dynamic_preds = HashSet::new();
        let mut dynamic_funcs = HashSet::new();
        for action in actions(domain) {
            if let Some(effect) = &action.effect {
                effect_symbols(effect, &mut dynamic_preds, &mut dynamic_funcs);
            }
        }
        // Derived predicates change with the state; their atoms in :init
        // mean nothing (they are recomputed).
        let derived: HashSet<String> = rules(domain)
            .map(|it| it.head.name.key().into_owned())
            .collect();
        dynamic_preds.extend(derived.iter().cloned());
        let static_preds = domain
            .predicates
            .iter()
            .map(|it| it.name.key().into_owned())
            .filter(|it| !dynamic_preds.contains(it))
            .collect();
        let static_funcs = domain
            .functions
            .iter()
            .map(|it| it.skeleton.name.key().into_owned())
            .filter(|it| !dynamic_funcs.contains(it))
            .collect();
        let ground_args = |args: &[ast::Term]| -> Vec<String> {
            args.iter()
                .map(|it| match it {
                    ast::Term::Name(name) | ast::Term::Variable(name) => name.key().into_owned(),
                })
                .collect()
        };
        let mut init_atoms = HashSet::new();
        let mut init_values = HashMap::new();
        for element in &problem.init {
            match &element.kind {
                ast::InitKind::Atom(atom)
                    if !derived.contains(&atom.predicate.key().into_owned()) =>
                {
                    init_atoms.insert(atom_key(&atom.predicate.key(), &ground_args(&atom.args)));
                }
                ast::InitKind::Assign(fluent, expr) => {
                    if let ast::NumExprKind::Number(number) = &expr.kind {
                        let key = atom_key(&fluent.function.key(), &ground_args(&fluent.args));
                        init_values.insert(key, number.value);
                    }
                }
                _ => {}
            }
        }
        Reference {
            objects,
            object_types,
            static_preds,
            static_funcs,
            init_atoms,
            init_values,
            inexact: false,
        }
    }

    fn candidates(&self, ty: Option<&ast::Type>) -> Vec<String> {
        let wanted = type_list(ty);
        self.objects
            .iter()
            .filter(|obj| wanted.iter().any(|ty| self.object_types[*obj].contains(ty)))
            .cloned()
            .collect()
    }

    /// Every tuple of `vars` by type, in the order of `vars`.
    fn tuples(&self, vars: &[ast::TypedName]) -> Vec<Vec<String>> {
        let mut res = vec![Vec::new()];
        for var in vars {
            let candidates = self.candidates(var.ty.as_ref());
            res = res
                .into_iter()
                .flat_map(|prefix| {
                    candidates.iter().map(move |obj| {
                        let mut next = prefix.clone();
                        next.push(obj.clone());
                        next
                    })
                })
                .collect();
        }
        res
    }

    fn term(&self, term: &ast::Term, env: &[(String, String)]) -> String {
        match term {
            ast::Term::Variable(name) => {
                let key = name.key().into_owned();
                env.iter()
                    .rev()
                    .find(|it| it.0 == key)
                    .map(|it| it.1.clone())
                    .unwrap_or(key)
            }
            ast::Term::Name(name) => name.key().into_owned(),
        }
    }

    fn bind(
        env: &[(String, String)],
        vars: &[ast::TypedName],
        tuple: &[String],
    ) -> Vec<(String, String)> {
        let mut env = env.to_vec();
        env.extend(
            vars.iter()
                .map(|it| it.name.key().into_owned())
                .zip(tuple.iter().cloned()),
        );
        env
    }

    /// `None`: the value depends on the state.
    fn value(&self, expr: &ast::NumExpr, env: &[(String, String)]) -> Option<f64> {
        Some(match &expr.kind {
            ast::NumExprKind::Number(number) => number.value,
            ast::NumExprKind::Fluent(fluent) => {
                let name = fluent.function.key().into_owned();
                if !self.static_funcs.contains(&name) {
                    return None;
                }
                let args: Vec<String> = fluent.args.iter().map(|it| self.term(it, env)).collect();
                self.init_values
                    .get(&atom_key(&name, &args))
                    .copied()
                    .unwrap_or(f64::NAN)
            }
            ast::NumExprKind::Neg(inner) => -self.value(inner, env)?,
            ast::NumExprKind::Op(op, args) => {
                let values: Vec<f64> = args
                    .iter()
                    .map(|it| self.value(it, env))
                    .collect::<Option<_>>()?;
                let (first, rest) = values.split_first()?;
                rest.iter().fold(*first, |acc, &it| match op {
                    ast::ArithOp::Add => acc + it,
                    ast::ArithOp::Sub => acc - it,
                    ast::ArithOp::Mul => acc * it,
                    ast::ArithOp::Div if it == 0.0 => f64::NAN,
                    ast::ArithOp::Div => acc / it,
                })
            }
            _ => return None,
        })
    }

    fn formula(&self, gd: &ast::Gd, env: &[(String, String)], positive: bool) -> Formula {
        match &gd.kind {
            ast::GdKind::Atom(atom) => {
                let args: Vec<String> = atom.args.iter().map(|it| self.term(it, env)).collect();
                let name = atom.predicate.key().into_owned();
                if name == "=" && args.len() == 2 {
                    return Formula::Const((args[0] == args[1]) == positive);
                }
                if self.static_preds.contains(&name) {
                    let holds = self.init_atoms.contains(&atom_key(&name, &args));
                    Formula::Const(holds == positive)
                } else {
                    Formula::Lit(Lit::Fact(atom_key(&name, &args), positive))
                }
            }
            ast::GdKind::Not(inner) => self.formula(inner, env, !positive),
            ast::GdKind::And(list) | ast::GdKind::Or(list) => {
                let parts = list
                    .iter()
                    .map(|it| self.formula(it, env, positive))
                    .collect();
                if matches!(gd.kind, ast::GdKind::And(_)) == positive {
                    Formula::And(parts)
                } else {
                    Formula::Or(parts)
                }
            }
            ast::GdKind::Imply(a, b) => {
                let parts = vec![
                    self.formula(a, env, !positive),
                    self.formula(b, env, positive),
                ];
                if positive {
                    Formula::Or(parts)
                } else {
                    Formula::And(parts)
                }
            }
            ast::GdKind::Exists(vars, body) | ast::GdKind::Forall(vars, body) => {
                let parts = self
                    .tuples(vars)
                    .iter()
                    .map(|tuple| self.formula(body, &Self::bind(env, vars, tuple), positive))
                    .collect();
                if matches!(gd.kind, ast::GdKind::Forall(..)) == positive {
                    Formula::And(parts)
                } else {
                    Formula::Or(parts)
                }
            }
            ast::GdKind::Compare(op, left, right) => {
                match (self.value(left, env), self.value(right, env)) {
                    (Some(a), Some(b)) => {
                        if a.is_nan() || b.is_nan() {
                            return Formula::Const(false);
                        }
                        let holds = match op {
                            ast::CompOp::Lt => a < b,
                            ast::CompOp::Le => a <= b,
                            ast::CompOp::Gt => a > b,
                            ast::CompOp::Ge => a >= b,
                            ast::CompOp::Eq => a == b,
                        };
                        Formula::Const(holds == positive)
                    }
                    _ => Formula::Lit(Lit::Numeric),
                }
            }
            _ => Formula::Lit(Lit::Numeric),
        }
    }

    /// The satisfiable clauses of `formula`: sets of literals with no fact
    /// both positive and negative.
    fn clauses(&mut self, formula: &Formula) -> Vec<BTreeSet<Lit>> {
        let res = match formula {
            Formula::Const(true) => vec![BTreeSet::new()],
            Formula::Const(false) => Vec::new(),
            Formula::Lit(lit) => vec![BTreeSet::from([lit.clone()])],
            Formula::Or(list) => {
                let mut res = Vec::new();
                for part in list {
                    res.extend(self.clauses(part));
                    if res.len() > MAX_CLAUSES {
                        self.inexact = true;
                        return vec![BTreeSet::new()];
                    }
                }
                res
            }
            Formula::And(list) => {
                let mut res = vec![BTreeSet::new()];
                for part in list {
                    let part = self.clauses(part);
                    if res.len() * part.len() > MAX_CLAUSES {
                        self.inexact = true;
                        return vec![BTreeSet::new()];
                    }
                    let mut next = Vec::new();
                    for clause in &res {
                        for other in &part {
                            let merged: BTreeSet<Lit> = clause.union(other).cloned().collect();
                            if consistent(&merged) {
                                next.push(merged);
                            }
                        }
                    }
                    res = next;
                }
                res
            }
        };
        res.into_iter().filter(consistent).collect()
    }

    /// `(condition clauses, added facts)` of every add effect of a ground action.
    fn adds(
        &mut self,
        effect: &ast::Effect,
        env: &[(String, String)],
        condition: &[BTreeSet<Lit>],
        out: &mut Vec<(Vec<BTreeSet<Lit>>, String)>,
    ) {
        match &effect.kind {
            ast::EffectKind::Add(atom) => {
                let args: Vec<String> = atom.args.iter().map(|it| self.term(it, env)).collect();
                out.push((condition.to_vec(), atom_key(&atom.predicate.key(), &args)));
            }
            ast::EffectKind::And(list) => {
                for part in list {
                    self.adds(part, env, condition, out);
                }
            }
            ast::EffectKind::Forall(vars, inner) => {
                for tuple in self.tuples(vars) {
                    self.adds(inner, &Self::bind(env, vars, &tuple), condition, out);
                }
            }
            ast::EffectKind::When(gd, inner) => {
                let formula = self.formula(gd, env, true);
                let own = self.clauses(&formula);
                let mut both = Vec::new();
                for a in condition {
                    for b in &own {
                        both.push(a.union(b).cloned().collect());
                    }
                }
                self.adds(inner, env, &both, out);
            }
            _ => {}
        }
    }
}

fn consistent(clause: &BTreeSet<Lit>) -> bool {
    !clause.iter().any(|lit| match lit {
        Lit::Fact(fact, true) => clause.contains(&Lit::Fact(fact.clone(), false)),
        _ => false,
    })
}

/// What the reference finds, with whether its reachable set is comparable
/// (propositional tasks only: the grounder's numeric reachability uses
/// interval arithmetic that the reference does not model).
struct Expected {
    instances: Instances,
    reach_comparable: bool,
}

/// `None` when the task has more parameter tuples than `max_tuples`.
fn reference(domain: &ast::Domain, problem: &ast::Problem, max_tuples: usize) -> Option<Expected> {
    let mut reference = Reference::new(domain, problem);
    let mut total = 0usize;
    let heads = rules(domain).map(|it| &it.head.params);
    for params in actions(domain).map(|it| &it.parameters).chain(heads) {
        let mut count = 1usize;
        for param in params {
            count = count.saturating_mul(reference.candidates(param.ty.as_ref()).len());
        }
        total = total.saturating_add(count);
    }
    if total > max_tuples {
        return None;
    }
    let mut ground = Vec::new();
    for action in actions(domain) {
        for tuple in reference.tuples(&action.parameters) {
            if reference.inexact {
                return None;
            }
            let env = Reference::bind(&[], &action.parameters, &tuple);
            let pre = match &action.precondition {
                Some(gd) => reference.formula(gd, &env, true),
                None => Formula::Const(true),
            };
            let pre = reference.clauses(&pre);
            if pre.is_empty() {
                continue;
            }
            let mut adds = Vec::new();
            if let Some(effect) = &action.effect {
                reference.adds(effect, &env, &[BTreeSet::new()], &mut adds);
            }
            ground.push((Some((action.name.key().into_owned(), tuple)), pre, adds));
        }
    }
    // A rule is an action adding its head, with no instance of its own.
    for rule in rules(domain) {
        for tuple in reference.tuples(&rule.head.params) {
            let env = Reference::bind(&[], &rule.head.params, &tuple);
            let body = reference.formula(&rule.body, &env, true);
            let body = reference.clauses(&body);
            if reference.inexact {
                return None;
            }
            let head = atom_key(&rule.head.name.key(), &tuple);
            ground.push((None, body, vec![(vec![BTreeSet::new()], head)]));
        }
    }
    let mut instances = Instances::default();
    let mut reached: HashSet<String> = reference
        .init_atoms
        .iter()
        .filter(|it| !reference.static_preds.contains(&predicate_of(it)))
        .cloned()
        .collect();
    let possible = |clauses: &[BTreeSet<Lit>], reached: &HashSet<String>| {
        clauses.iter().any(|clause| {
            clause.iter().all(|lit| match lit {
                Lit::Fact(fact, true) => reached.contains(fact),
                _ => true,
            })
        })
    };
    let mut applicable = vec![false; ground.len()];
    loop {
        let mut changed = false;
        for (idx, (_, pre, adds)) in ground.iter().enumerate() {
            if !applicable[idx] {
                if !possible(pre, &reached) {
                    continue;
                }
                applicable[idx] = true;
                changed = true;
            }
            for (condition, fact) in adds {
                if !reached.contains(fact) && possible(condition, &reached) {
                    reached.insert(fact.clone());
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    for (&applicable, (instance, _, _)) in applicable.iter().zip(&ground) {
        let Some(instance) = instance else {
            continue;
        };
        if applicable {
            instances.reachable.insert(instance.clone());
        }
        instances.instantiated.insert(instance.clone());
    }
    let reach_comparable = domain.functions.iter().all(|it| {
        reference
            .static_funcs
            .contains(&it.skeleton.name.key().into_owned())
    });
    if reference.inexact {
        return None;
    }
    Some(Expected {
        instances,
        reach_comparable,
    })
}

fn predicate_of(key: &str) -> String {
    key.trim_start_matches('(')
        .split([' ', ')'])
        .next()
        .unwrap_or_default()
        .to_string()
}

/// How the grounder departs from the reference.
#[derive(Debug, PartialEq)]
enum Mismatch {
    /// The grounder refuses a construct (its error tests cover that).
    Unsupported,
    Differs(String),
}

/// Compares the grounder with the reference's `expected` sets.
fn check(
    expected: &Expected,
    domain: &ast::Domain,
    problem: &ast::Problem,
) -> Result<(), Mismatch> {
    let actual = match instances(domain, problem) {
        Ok(actual) => actual,
        Err(planner::GroundError::Unsupported { .. }) => return Err(Mismatch::Unsupported),
        Err(err) => return Err(Mismatch::Differs(format!("grounding failed: {err}"))),
    };
    let diff = |label: &str,
                want: &BTreeSet<(String, Vec<String>)>,
                got: &BTreeSet<(String, Vec<String>)>| {
        let missing: Vec<_> = want.difference(got).take(5).collect();
        let extra: Vec<_> = got.difference(want).take(5).collect();
        if missing.is_empty() && extra.is_empty() {
            Ok(())
        } else {
            Err(Mismatch::Differs(format!(
                "{label}: {} missing (e.g. {missing:?}), {} extra (e.g. {extra:?})",
                want.difference(got).count(),
                got.difference(want).count()
            )))
        }
    };
    diff(
        "instantiated",
        &expected.instances.instantiated,
        &actual.instantiated,
    )?;
    if expected.reach_comparable {
        diff(
            "reachable",
            &expected.instances.reachable,
            &actual.reachable,
        )?;
    }
    Ok(())
}

/// Compares the grounder with the reference on one task: `Ok(false)` when
/// the task is too large for the reference.
fn compare(
    domain: &ast::Domain,
    problem: &ast::Problem,
    max_tuples: usize,
) -> Result<bool, String> {
    let Some(expected) = reference(domain, problem, max_tuples) else {
        return Ok(false);
    };
    match check(&expected, domain, problem) {
        Ok(()) => Ok(true),
        Err(mismatch) => Err(format!("{mismatch:?}")),
    }
}

fn parse_pair(domain: &str, problem: &str) -> (ast::Domain, ast::Problem) {
    let domain = parse_domain(domain, FileId(0));
    let problem = parse_problem(problem, FileId(1));
    for diagnostic in domain.diagnostics.iter().chain(&problem.diagnostics) {
        assert!(diagnostic.severity != Severity::Error, "{diagnostic:?}");
    }
    (domain.tree, problem.tree)
}

#[test]
fn a_static_predicate_used_twice_keeps_every_pair() {
    let (domain, problem) = parse_pair(
        "(define (domain rep) (:requirements :strips :typing) (:types obj)
           (:predicates (ok ?x - obj) (done))
           (:action pair :parameters (?a - obj ?b - obj)
             :precondition (and (ok ?a) (ok ?b)) :effect (done)))",
        "(define (problem r2) (:domain rep) (:objects a b - obj)
           (:init (ok a) (ok b)) (:goal (done)))",
    );
    let actual = instances(&domain, &problem).unwrap();
    assert_eq!(actual.reachable.len(), 4, "{:?}", actual.reachable);
    assert_eq!(compare(&domain, &problem, 1000), Ok(true));
}

#[test]
fn repeated_variables_constants_equality_and_supertypes() {
    let (domain, problem) = parse_pair(
        "(define (domain j) (:requirements :adl :typing)
           (:types loc - place truck car - vehicle vehicle place)
           (:constants depot - loc)
           (:predicates (link ?a ?b - place) (at ?v - vehicle ?p - place) (blocked ?p - place))
           (:action drive :parameters (?v - (either truck car) ?a ?b - place)
             :precondition (and (at ?v ?a) (link ?a ?b) (link ?b ?a) (not (= ?a ?b))
                                (not (blocked ?b)) (link ?a depot))
             :effect (and (not (at ?v ?a)) (at ?v ?b)))
           (:action stay :parameters (?a - place) :precondition (link ?a ?a) :effect (blocked ?a))
           (:action bell :parameters () :effect (blocked depot)))",
        "(define (problem j1) (:domain j) (:objects x y - loc t - truck c - car)
           (:init (link x y) (link y x) (link x depot) (link y depot) (link depot x)
                  (link x x) (at t x) (at c y) (blocked y))
           (:goal (at c x)))",
    );
    assert_eq!(compare(&domain, &problem, 10_000), Ok(true));
}

/// A tiny deterministic generator (xorshift), so a failing case is its seed.
struct Gen(u64);

impl Gen {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn chance(&mut self, percent: u64) -> bool {
        self.next() % 100 < percent
    }
}

/// A random small typed STRIPS/ADL task exercising the join's corner
/// cases: repeated predicates and variables, constants, (in)equality,
/// negative static literals, `either`, supertypes declared twice,
/// quantifiers, disjunctions, conditional effects, zero-parameter actions,
/// and sometimes a derived predicate (recursive, read negated by actions).
fn random_task(seed: u64) -> (String, String) {
    let mut gen = Gen(seed | 1);
    let types = ["t0", "t1", "t2", "t3"];
    let type_decls = match gen.below(3) {
        0 => "t1 t2 - t0 t3".to_string(),
        1 => "t1 - t0 t2 - t1 t3 - object".to_string(),
        _ => "t1 - t0 t1 - t3 t2 t0".to_string(),
    };
    let random_type = |gen: &mut Gen| -> String {
        if gen.chance(15) {
            format!("(either {} {})", types[gen.below(4)], types[gen.below(4)])
        } else {
            types[gen.below(4)].to_string()
        }
    };
    let n_basic = 2 + gen.below(4);
    // The last predicate, when there is one more, is derived.
    let derived = gen.chance(40);
    let n_preds = n_basic + usize::from(derived);
    let arities: Vec<usize> = (0..n_preds).map(|_| gen.below(4)).collect();
    let pred_types: Vec<Vec<String>> = arities
        .iter()
        .map(|&arity| {
            (0..arity)
                .map(|_| types[gen.below(4)].to_string())
                .collect()
        })
        .collect();
    let mut predicates = String::new();
    for (idx, list) in pred_types.iter().enumerate() {
        predicates.push_str(&format!("(p{idx}"));
        for (arg, ty) in list.iter().enumerate() {
            predicates.push_str(&format!(" ?x{arg} - {ty}"));
        }
        predicates.push(')');
    }
    let dynamic: Vec<bool> = (0..n_preds)
        .map(|it| it < n_basic && gen.chance(50))
        .collect();
    let constants = ["k0", "k1"];
    let mut rules = String::new();
    if derived {
        let head = n_basic;
        let params: Vec<String> = (0..arities[head]).map(|it| format!("?h{it}")).collect();
        let term = |gen: &mut Gen| -> String {
            if params.is_empty() || gen.chance(20) {
                constants[gen.below(2)].to_string()
            } else {
                params[gen.below(params.len())].clone()
            }
        };
        let atom = |gen: &mut Gen, pred: usize| -> String {
            let args: Vec<String> = (0..arities[pred]).map(|_| term(gen)).collect();
            format!(
                "(p{pred}{}{})",
                if args.is_empty() { "" } else { " " },
                args.join(" ")
            )
        };
        let mut body = Vec::new();
        for _ in 0..1 + gen.below(3) {
            let kind = gen.below(6);
            let basic = gen.below(n_basic);
            body.push(match kind {
                // Recursion through the head itself, positively only.
                0 => atom(&mut gen, head),
                1 => format!("(not {})", atom(&mut gen, basic)),
                _ => atom(&mut gen, basic),
            });
        }
        let typed: Vec<String> = params
            .iter()
            .zip(&pred_types[head])
            .map(|(param, ty)| format!("{param} - {ty}"))
            .collect();
        let disjunct = if gen.chance(50) {
            let basic = gen.below(n_basic);
            format!(" {}", atom(&mut gen, basic))
        } else {
            String::new()
        };
        rules = format!(
            "(:derived (p{head} {}) (or (and {}){disjunct}))\n",
            typed.join(" "),
            body.join(" ")
        );
    }
    let mut actions = String::new();
    for action in 0..1 + gen.below(3) {
        let n_params = gen.below(4);
        let params: Vec<String> = (0..n_params).map(|it| format!("?v{it}")).collect();
        let mut terms: Vec<String> = params.clone();
        terms.extend(constants.iter().map(|it| it.to_string()));
        let pick = |gen: &mut Gen| -> String {
            if params.is_empty() || gen.chance(15) {
                constants[gen.below(2)].to_string()
            } else {
                params[gen.below(params.len())].clone()
            }
        };
        let atom = |gen: &mut Gen, pred: usize| -> String {
            let mut text = format!("(p{pred}");
            for _ in 0..arities[pred] {
                text.push(' ');
                text.push_str(&pick(gen));
            }
            text.push(')');
            text
        };
        let literal = |gen: &mut Gen| -> String {
            let pred = gen.below(n_preds);
            match gen.below(10) {
                0 => format!("(= {} {})", pick(gen), pick(gen)),
                1 => format!("(not (= {} {}))", pick(gen), pick(gen)),
                2 | 3 => format!("(not {})", atom(gen, pred)),
                _ => atom(gen, pred),
            }
        };
        let mut pre = Vec::new();
        for _ in 0..gen.below(5) {
            pre.push(match gen.below(12) {
                0 => format!("(or {} {})", literal(&mut gen), literal(&mut gen)),
                1 => format!("(imply {} {})", literal(&mut gen), literal(&mut gen)),
                2 => {
                    let pred = gen.below(n_preds);
                    let body = atom(&mut gen, pred).replacen(" ?v0", " ?q", 1);
                    format!("(exists (?q - {}) {body})", types[gen.below(4)])
                }
                3 => {
                    let pred = gen.below(n_preds);
                    let body = atom(&mut gen, pred).replacen(" ?v0", " ?q", 1);
                    format!(
                        "(forall (?q - {}) (or (not {body}) {}))",
                        types[gen.below(4)],
                        literal(&mut gen)
                    )
                }
                _ => literal(&mut gen),
            });
        }
        let mut effects = Vec::new();
        for _ in 0..1 + gen.below(3) {
            let candidates: Vec<usize> = (0..n_preds).filter(|&it| dynamic[it]).collect();
            if candidates.is_empty() {
                break;
            }
            let pred = candidates[gen.below(candidates.len())];
            let effect = atom(&mut gen, pred);
            effects.push(match gen.below(6) {
                0 => format!("(not {effect})"),
                1 => format!("(when {} {effect})", literal(&mut gen)),
                _ => effect,
            });
        }
        let typed: Vec<String> = params
            .iter()
            .map(|param| format!("{param} - {}", random_type(&mut gen)))
            .collect();
        actions.push_str(&format!(
            "(:action a{action} :parameters ({}) :precondition (and {}) :effect (and {}))\n",
            typed.join(" "),
            pre.join(" "),
            effects.join(" ")
        ));
    }
    let domain = format!(
        "(define (domain g) (:requirements :adl :typing :derived-predicates)\n\
         (:types {type_decls})\n(:constants k0 - t0 k1 - {})\n(:predicates {predicates})\n\
         {rules}{actions})",
        types[gen.below(4)]
    );
    let objects: Vec<String> = (0..1 + gen.below(5))
        .map(|it| format!("o{it} - {}", types[gen.below(4)]))
        .collect();
    let mut names: Vec<String> = (0..objects.len()).map(|it| format!("o{it}")).collect();
    names.extend(constants.iter().map(|it| it.to_string()));
    let mut init = String::new();
    for _ in 0..gen.below(12) {
        let pred = gen.below(n_preds);
        init.push_str(&format!("(p{pred}"));
        for _ in 0..arities[pred] {
            init.push(' ');
            init.push_str(&names[gen.below(names.len())]);
        }
        init.push(')');
    }
    let problem = format!(
        "(define (problem g1) (:domain g) (:objects {})\n(:init {init})\n(:goal (and)))",
        objects.join(" ")
    );
    (domain, problem)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn grounder_matches_the_reference_on_random_tasks(seed in any::<u64>()) {
        let (domain_text, problem_text) = random_task(seed);
        let (domain, problem) = parse_pair(&domain_text, &problem_text);
        let res = compare(&domain, &problem, 100_000);
        prop_assert!(res.is_ok(), "{}\n{domain_text}\n{problem_text}", res.unwrap_err());
    }
}

/// Every domain/problem pair under a benchmark folder; the domain is
/// `domain.pddl` or `domain-<problem>` beside the problem.
pub fn benchmark_pairs(root: &std::path::Path) -> Vec<(std::path::PathBuf, std::path::PathBuf)> {
    let mut pairs = Vec::new();
    let mut dirs: Vec<_> = std::fs::read_dir(root)
        .into_iter()
        .flatten()
        .flatten()
        .map(|it| it.path())
        .filter(|it| it.is_dir())
        .collect();
    dirs.sort();
    for dir in dirs {
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .into_iter()
            .flatten()
            .flatten()
            .map(|it| it.path())
            .filter(|it| it.extension().is_some_and(|ext| ext == "pddl"))
            .collect();
        files.sort();
        for problem in &files {
            let name = problem.file_name().unwrap_or_default().to_string_lossy();
            if name.starts_with("domain") {
                continue;
            }
            let own = dir.join(format!("domain-{name}"));
            let domain = if own.is_file() {
                own
            } else {
                dir.join("domain.pddl")
            };
            if domain.is_file() {
                pairs.push((domain, problem.clone()));
            }
        }
    }
    pairs
}

/// Tasks with more parameter tuples than this are left to the random
/// tasks: the reference enumerates them one by one.
const MAX_SWEEP_TUPLES: usize = 20_000;

fn sweep(folder: &str) {
    let Some(root) = super::support::shared_benchmarks(folder) else {
        return;
    };
    let (mut checked, mut skipped, mut failures) = (0, 0, Vec::new());
    for (domain_path, problem_path) in benchmark_pairs(&root) {
        let domain_text = std::fs::read_to_string(&domain_path).unwrap_or_default();
        let problem_text = std::fs::read_to_string(&problem_path).unwrap_or_default();
        let domain = parse_domain(&domain_text, FileId(0)).tree;
        let problem = parse_problem(&problem_text, FileId(1)).tree;
        // The reference first: it refuses tasks too large to enumerate,
        // which the real grounder would also take long over.
        let Some(expected) = reference(&domain, &problem, MAX_SWEEP_TUPLES) else {
            skipped += 1;
            continue;
        };
        match check(&expected, &domain, &problem) {
            Ok(()) => checked += 1,
            Err(Mismatch::Unsupported) => skipped += 1,
            Err(Mismatch::Differs(err)) => {
                eprintln!("{}: {err}", problem_path.display());
                failures.push(format!("{}: {err}", problem_path.display()));
            }
        }
    }
    eprintln!("{folder}: {checked} tasks checked against the reference, {skipped} too large or unsupported");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(checked > 0, "no task of {folder} was checked");
}

#[test]
fn grounder_matches_the_reference_on_the_classical_benchmarks() {
    sweep("classical");
}

#[test]
fn grounder_matches_the_reference_on_the_numeric_benchmarks() {
    sweep("numeric");
}
