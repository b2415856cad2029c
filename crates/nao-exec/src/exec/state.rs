//! Replanning from where the robot is: the problem with its `:init`
//! replaced by the state the achieved steps lead to.

use pddl_parse::ast::{self, Domain, InitElement, InitKind, Problem};
use pddl_parse::edit;
use pddl_parse::Span;
use planner::validate::{State, World};
use planner::PlanStep;

/// `problem` with `:init` replaced by the state reached from it by
/// `achieved`; `problem` itself when nothing was achieved yet.
///
/// The robot did perform the achieved steps, so if the knowledge has since
/// changed so much that one of them no longer applies in the model, the
/// state stops at the last step that does (the best the model can say).
pub fn problem_at_state(domain: &Domain, problem: &Problem, achieved: &[PlanStep]) -> Problem {
    if achieved.is_empty() {
        return problem.clone();
    }
    let world = World::new(domain, problem);
    let Ok(mut state) = world.initial_state() else {
        return problem.clone();
    };
    for step in achieved {
        match world.apply(&state, step) {
            Ok(next) => state = next,
            Err(_) => break,
        }
    }
    let mut res = problem.clone();
    res.init = init_of(&state);
    res
}

/// The `:init` entries describing `state`.
pub(crate) fn init_of(state: &State) -> Vec<InitElement> {
    let element = |kind| InitElement {
        kind,
        span: Span::SYNTHETIC,
        trivia: ast::Trivia::default(),
    };
    let mut res = Vec::new();
    for atom in state.atoms() {
        let args: Vec<&str> = atom.args.iter().map(String::as_str).collect();
        res.push(element(InitKind::Atom(edit::ground_atom(
            &atom.name, &args,
        ))));
    }
    for (fluent, value) in state.fluents() {
        let args: Vec<&str> = fluent.args.iter().map(String::as_str).collect();
        let atom = edit::ground_atom(&fluent.name, &args);
        let term = ast::FluentTerm {
            function: atom.predicate,
            args: atom.args,
            span: Span::SYNTHETIC,
        };
        res.push(element(InitKind::Assign(term, edit::number(value))));
    }
    res
}
