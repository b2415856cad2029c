//! Backward relevance pruning: drops operators that cannot matter for the
//! goal. A fact or fluent is relevant when the goal mentions it, or a
//! relevant operator's precondition (positive, negative or numeric) or
//! conditional-effect condition does, or the right-hand side of a relevant
//! operator's numeric effect on a relevant fluent reads it. An operator is
//! relevant when one of its effects (add, delete or numeric, conditional
//! or not) touches a relevant fact or fluent. The body of a rule whose
//! derived fact is relevant is relevant; rules of irrelevant derived facts
//! are dropped too.
//!
//! Sound: removing every irrelevant step from a plan leaves the values of
//! all relevant facts and fluents unchanged at every remaining step, so
//! the remaining steps stay applicable and the goal still holds (and the
//! plan gets no more expensive). Irrelevant facts and fluents stay in the
//! task (ids unchanged); only operators are removed.

use crate::task::{Conjunction, Effects, Task};

/// Removes the irrelevant operators of `task`; returns how many went.
pub(crate) fn prune_irrelevant(task: &mut Task) -> usize {
    let mut marks = Marks {
        facts: vec![false; task.n_facts()],
        fluents: vec![false; task.n_fluents()],
        changed: false,
        buffer: Vec::new(),
    };
    for conj in task.goal.iter().chain(task.goal_clauses.iter().flatten()) {
        marks.condition(task, conj);
    }
    // Constraints judge every state, so all they read matters.
    for monitor in &task.monitors {
        for fact in monitor.facts() {
            marks.fact(fact.0);
        }
    }
    let mut relevant = vec![false; task.ops.len()];
    let mut relevant_rules = vec![false; task.axioms.rules().len()];
    loop {
        marks.changed = false;
        for (idx, rule) in task.axioms.rules().iter().enumerate() {
            if !relevant_rules[idx] && marks.facts[rule.head.0 as usize] {
                relevant_rules[idx] = true;
                marks.changed = true;
                marks.condition(task, &rule.body);
            }
        }
        for (idx, op) in task.ops.iter().enumerate() {
            if !relevant[idx] {
                let touches = marks.touches(&op.effects)
                    || op.cond_effects.iter().any(|it| marks.touches(&it.effects));
                if !touches {
                    continue;
                }
                relevant[idx] = true;
                marks.changed = true;
                marks.condition(task, &op.pre);
                for cond in &op.cond_effects {
                    for conj in &cond.condition {
                        marks.condition(task, conj);
                    }
                }
            }
            // Again on every pass: a fluent that became relevant later
            // makes what this operator's effect on it reads relevant.
            marks.effect_inputs(&op.effects);
            for cond in &op.cond_effects {
                marks.effect_inputs(&cond.effects);
            }
        }
        if !marks.changed {
            break;
        }
    }
    if relevant_rules.contains(&false) {
        let rules = task
            .axioms
            .rules()
            .iter()
            .zip(&relevant_rules)
            .filter(|it| *it.1)
            .map(|it| it.0.clone())
            .collect();
        // A subset of stratified rules is stratified, so this cannot fail.
        if let Ok(axioms) = crate::axioms::Axioms::new(rules, task.n_facts()) {
            task.axioms = axioms;
        }
    }
    let before = task.ops.len();
    let mut idx = 0;
    task.ops.retain(|_| {
        idx += 1;
        relevant[idx - 1]
    });
    before - task.ops.len()
}

struct Marks {
    facts: Vec<bool>,
    fluents: Vec<bool>,
    changed: bool,
    buffer: Vec<crate::task::FluentId>,
}

impl Marks {
    fn fact(&mut self, fact: u32) {
        if !self.facts[fact as usize] {
            self.facts[fact as usize] = true;
            self.changed = true;
        }
    }

    fn fluent(&mut self, fluent: u32) {
        if !self.fluents[fluent as usize] {
            self.fluents[fluent as usize] = true;
            self.changed = true;
        }
    }

    fn condition(&mut self, task: &Task, conj: &Conjunction) {
        for fact in conj.pos.iter().chain(&conj.neg) {
            self.fact(fact.0);
        }
        for cond in &conj.num {
            self.buffer.clear();
            task.num_conds[cond.0 as usize]
                .expr
                .fluents(&mut self.buffer);
            let buffer = std::mem::take(&mut self.buffer);
            for fluent in &buffer {
                self.fluent(fluent.0);
            }
            self.buffer = buffer;
        }
    }

    /// Marks what the numeric effects on relevant fluents read.
    fn effect_inputs(&mut self, effects: &Effects) {
        for effect in &effects.num {
            if !self.fluents[effect.target.0 as usize] {
                continue;
            }
            self.buffer.clear();
            effect.rhs.fluents(&mut self.buffer);
            let buffer = std::mem::take(&mut self.buffer);
            for fluent in &buffer {
                self.fluent(fluent.0);
            }
            self.buffer = buffer;
        }
    }

    fn touches(&self, effects: &Effects) -> bool {
        effects
            .add
            .iter()
            .chain(&effects.del)
            .any(|it| self.facts[it.0 as usize])
            || effects
                .num
                .iter()
                .any(|it| self.fluents[it.target.0 as usize])
    }
}

#[cfg(test)]
mod tests {
    use pddl_parse::{parse_domain, parse_problem, FileId};

    #[test]
    fn operators_that_cannot_reach_the_goal_are_dropped() {
        // `fuel` matters (the goal reads `x`, `go` needs fuel), `noise`
        // only feeds `junk` and `paint` only adds `shiny`, which nothing
        // reads.
        let domain = parse_domain(
            "(define (domain d) (:requirements :numeric-fluents)
               (:predicates (shiny))
               (:functions (x) (fuel) (junk))
               (:action go :parameters () :precondition (>= (fuel) 1)
                 :effect (and (increase (x) 1) (decrease (fuel) 1)))
               (:action refuel :parameters () :effect (increase (fuel) 2))
               (:action noise :parameters () :effect (increase (junk) 1))
               (:action paint :parameters () :effect (shiny)))",
            FileId(0),
        );
        let problem = parse_problem(
            "(define (problem p) (:domain d)
               (:init (= (x) 0) (= (fuel) 0) (= (junk) 0)) (:goal (>= (x) 2)))",
            FileId(1),
        );
        let task = crate::ground(&domain.tree, &problem.tree).unwrap();
        let mut names: Vec<&str> = task
            .ops
            .iter()
            .map(|it| task.action_names[it.action as usize].as_str())
            .collect();
        names.sort_unstable();
        assert_eq!(names, ["go", "refuel"]);
    }
}
