//! The learning side of an experiment: one learner (ADKRA) carries its
//! knowledge across the episodes, each of which is a different problem.
//!
//! A learner works on one domain and one problem (the first episode's),
//! and it refines the *knowledge* part of that problem: the bound fluents in
//! `:init` (and any coefficients it adds). Each episode's problem differs in
//! the *world* part only (waypoint distances, the cup's angle), so the
//! problem an episode plans with is the episode's problem with every
//! knowledge fluent of the learner's problem copied over
//! ([`transplant_knowledge`]). Which fluents are the world is known: the
//! ones the robot observes.

use std::collections::BTreeSet;

use adkra::experience::Execution;
use pddl_parse::ast::{self, Domain, InitKind, Problem};

use crate::exec::{ExecError, Knowledge, Learning};

/// Refines a domain and problem from executions (ADKRA's Algorithm 1).
pub trait Learner {
    /// The domain in force.
    fn domain(&self) -> &Domain;
    /// The learner's problem, holding the refined bounds.
    fn problem(&self) -> &Problem;
    /// Learns from one stored execution.
    fn observe(&mut self, execution: &Execution) -> Result<Learning, ExecError>;
}

/// The knowledge of one episode: the learner's domain, and the episode's
/// problem with the learner's knowledge fluents.
pub struct EpisodeKnowledge<'l> {
    learner: &'l mut dyn Learner,
    episode: Problem,
    world_functions: BTreeSet<String>,
    problem: Problem,
}

impl<'l> EpisodeKnowledge<'l> {
    /// Plans `episode` with what `learner` knows; `world_functions` are the
    /// observed functions, which stay as the episode has them.
    pub fn new(
        learner: &'l mut dyn Learner,
        episode: Problem,
        world_functions: BTreeSet<String>,
    ) -> EpisodeKnowledge<'l> {
        let problem = transplant_knowledge(learner.problem(), &episode, &world_functions);
        EpisodeKnowledge {
            learner,
            episode,
            world_functions,
            problem,
        }
    }
}

impl Knowledge for EpisodeKnowledge<'_> {
    fn domain(&self) -> &Domain {
        self.learner.domain()
    }

    fn problem(&self) -> &Problem {
        &self.problem
    }

    fn observe(&mut self, execution: &Execution) -> Result<Learning, ExecError> {
        let learning = self.learner.observe(execution)?;
        if learning.changed {
            self.problem =
                transplant_knowledge(self.learner.problem(), &self.episode, &self.world_functions);
        }
        Ok(learning)
    }
}

/// `episode` with every numeric `:init` value of `knowledge` whose function
/// is not a world function set (or added) in it.
pub fn transplant_knowledge(
    knowledge: &Problem,
    episode: &Problem,
    world_functions: &BTreeSet<String>,
) -> Problem {
    let mut res = episode.clone();
    for element in &knowledge.init {
        let InitKind::Assign(term, expr) = &element.kind else {
            continue;
        };
        if world_functions.contains(&term.function.key()) {
            continue;
        }
        let existing = res.init.iter_mut().find_map(|it| match &mut it.kind {
            InitKind::Assign(other, other_expr) if same_fluent(term, other) => Some(other_expr),
            _ => None,
        });
        match existing {
            Some(other_expr) => *other_expr = expr.clone(),
            None => res.init.push(element.clone()),
        }
    }
    res
}

fn same_fluent(left: &ast::FluentTerm, right: &ast::FluentTerm) -> bool {
    left.function.key() == right.function.key()
        && left.args.len() == right.args.len()
        && left
            .args
            .iter()
            .zip(&right.args)
            .all(|(a, b)| a.name().key() == b.name().key())
}

/// A learner that never learns: the pass without ADKRA, or a baseline.
pub struct NoLearning {
    /// The domain.
    pub domain: Domain,
    /// The problem.
    pub problem: Problem,
}

impl Learner for NoLearning {
    fn domain(&self) -> &Domain {
        &self.domain
    }
    fn problem(&self) -> &Problem {
        &self.problem
    }
    fn observe(&mut self, _execution: &Execution) -> Result<Learning, ExecError> {
        Ok(Learning::default())
    }
}
