//! Derived predicates (PDDL 2.2 axioms) and the auxiliary facts that stand
//! for disjunctions too large to multiply out: recomputed in every state,
//! stratified, read by the heuristics, and every plan checked by the
//! validator, which evaluates the lifted rules on its own.

use crate::support::{parse, workspace_root};
use planner::state::{successor, State};
use planner::{ground, solve, Config, GroundError, OpId, Status, Task};

fn corpus(domain_dir: &str, problem: &str) -> (pddl_parse::ast::Domain, pddl_parse::ast::Problem) {
    let dir = workspace_root().join("corpus").join(domain_dir);
    let read = |name: &str| std::fs::read_to_string(dir.join(name)).expect("corpus file");
    parse(&read("domain.pddl"), &read(problem))
}

fn holds(task: &Task, state: &State, fact: &str) -> bool {
    let idx = task
        .fact_names
        .iter()
        .position(|it| it == fact)
        .unwrap_or_else(|| panic!("no fact {fact} in {:?}", task.fact_names));
    state.has(idx as u32)
}

fn op(task: &Task, name: &str, args: &[&str]) -> OpId {
    let idx = task
        .ops
        .iter()
        .position(|op| {
            task.action_names[op.action as usize] == name
                && op
                    .args
                    .iter()
                    .map(|&it| task.object_names[it as usize].as_str())
                    .eq(args.iter().copied())
        })
        .unwrap_or_else(|| panic!("no ground op {name} {args:?}"));
    OpId(idx as u32)
}

fn solved_and_valid(domain: &str, problem: &str) -> usize {
    let (domain, problem) = parse(domain, problem);
    let outcome = solve(&domain, &problem, &Config::default());
    let Status::Solved { plan, .. } = outcome.status else {
        panic!("{:?}", outcome.status);
    };
    let report = planner::validate::validate(&domain, &problem, &plan);
    assert!(report.is_valid(), "{report}");
    plan.steps.len()
}

#[test]
fn derived_facts_follow_the_basic_ones_through_every_stratum() {
    let (domain, problem) = corpus("circuit", "p01.pddl");
    let task = ground(&domain, &problem).expect("grounds");
    assert!(task.axioms.n_strata() >= 2, "{:?}", task.axioms);
    let init = State::initial(&task);
    assert!(!holds(&task, &init, "(powered a)"));
    assert!(holds(&task, &init, "(safe)"));
    // Closing s1 powers a, and the hazard through the closed s3: no
    // longer safe, so no switch can be closed until s3 opens.
    let powered = successor(&task, op(&task, "close", &["s1"]), &init).expect("applicable");
    assert!(holds(&task, &powered, "(powered a)"));
    assert!(!holds(&task, &powered, "(safe)"));
    assert_eq!(
        successor(&task, op(&task, "close", &["s2"]), &powered),
        None
    );
    // Opening s3 makes the hazard dark again: stale derived facts go.
    let isolated = successor(&task, op(&task, "open", &["s3"]), &powered).expect("applicable");
    assert!(holds(&task, &isolated, "(powered a)"));
    assert!(holds(&task, &isolated, "(safe)"));
}

#[test]
fn a_derived_atom_listed_in_init_is_recomputed_not_believed() {
    let domain = std::fs::read_to_string(workspace_root().join("corpus/circuit/domain.pddl"))
        .expect("corpus file");
    let problem = "(define (problem lie) (:domain circuit)
      (:objects src lamp - node s1 - switch)
      (:init (source src) (wire s1 src lamp) (powered lamp))
      (:goal (powered lamp)))";
    assert_eq!(solved_and_valid(&domain, problem), 1);
}

#[test]
fn a_derived_predicate_may_read_numeric_fluents() {
    let domain = "(define (domain load) (:requirements :typing :numeric-fluents
        :derived-predicates :negative-preconditions)
      (:types crate)
      (:predicates (heavy ?c - crate) (loaded ?c - crate))
      (:functions (weight ?c - crate))
      (:derived (heavy ?c - crate) (> (weight ?c) 5))
      (:action fill :parameters (?c - crate) :effect (increase (weight ?c) 2))
      (:action lift :parameters (?c - crate)
        :precondition (and (heavy ?c) (not (loaded ?c)))
        :effect (loaded ?c)))";
    // 1 + 2 + 2 is not heavy (strictly above 5), a third fill is.
    let problem = "(define (problem p) (:domain load) (:objects c - crate)
      (:init (= (weight c) 1)) (:goal (loaded c)))";
    assert_eq!(solved_and_valid(domain, problem), 4);
}

#[test]
fn a_rule_through_its_own_negation_is_refused_by_name() {
    let domain = "(define (domain bad) (:requirements :derived-predicates :negative-preconditions)
      (:predicates (p) (q) (r))
      (:derived (p) (not (q)))
      (:derived (q) (not (p)))
      (:action go :parameters () :precondition (p) :effect (r)))";
    let problem = "(define (problem b) (:domain bad) (:init) (:goal (r)))";
    let (domain, problem) = parse(domain, problem);
    match ground(&domain, &problem) {
        Err(GroundError::Unsupported { construct, .. }) => {
            assert!(construct.contains("its own negation"), "{construct}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_huge_disjunctive_precondition_becomes_one_operator_with_auxiliary_facts() {
    let (domain, problem) = corpus("spread-check", "p01.pddl");
    let task = ground(&domain, &problem).expect("grounds");
    let certify = task
        .ops
        .iter()
        .filter(|op| task.action_names[op.action as usize] == "certify")
        .count();
    assert_eq!(certify, 1, "one operator, not one per disjunct");
    assert!(
        task.fact_names
            .iter()
            .any(|it| it.starts_with("(disjunction-")),
        "{:?}",
        task.fact_names
    );
    let outcome = solve(&domain, &problem, &Config::default());
    let Status::Solved { plan, .. } = outcome.status else {
        panic!("{:?}", outcome.status);
    };
    assert!(planner::validate::validate(&domain, &problem, &plan).is_valid());
}

#[test]
fn the_relaxation_reaches_derived_goals_through_their_rules() {
    let (domain, problem) = corpus("circuit", "p02.pddl");
    let task = ground(&domain, &problem).expect("grounds");
    let init = State::initial(&task);
    for kind in [
        planner::HeuristicKind::Hmax,
        planner::HeuristicKind::Hadd,
        planner::HeuristicKind::Hmrp,
    ] {
        let mut heuristic = planner::heuristic::Heuristic::new(&task, kind, true);
        let value = heuristic.evaluate(&task, &init, None);
        // Three switches must close; opening is free of conditions but
        // the relaxation ignores the negated `dark` it serves.
        assert!(
            value.is_some_and(|h| (1.0..=5.0).contains(&h)),
            "{kind:?}: {value:?}"
        );
    }
}
