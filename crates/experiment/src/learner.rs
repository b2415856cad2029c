//! The learning side of an experiment: one learner (ADKRA) carries its
//! knowledge across the episodes, each of which is a different problem.
//!
//! A learner works on one domain and one problem (the first episode's),
//! and it refines the *knowledge* part of that problem: the bound fluents in
//! `:init` (and any coefficients it adds). Each episode's problem differs in
//! the *world* part only (waypoint distances, the cup's angle), so the
//! problem an episode plans with is the episode's problem with every
//! knowledge fluent of the learner's problem copied over
//! ([`transplant_knowledge`]). The knowledge fluents are the bounds the
//! scenario names, plus any function the learner added to the domain (a
//! learned relationship's coefficients).

use std::collections::BTreeSet;

use adkra::experience::Execution;
use nao_exec::exec::{ExecError, Knowledge, Learning};
use pddl_parse::ast::{self, Domain, InitKind, Problem};

/// Refines a domain and problem from executions (ADKRA's Algorithm 1).
pub trait Learner {
    /// The domain in force.
    fn domain(&self) -> &Domain;
    /// The learner's problem, holding the refined bounds.
    fn problem(&self) -> &Problem;
    /// Learns from one stored execution.
    fn observe(&mut self, execution: &Execution) -> Result<Learning, ExecError>;
    /// Adds one execution to the experience without learning from it (a
    /// pass without ADKRA: successes become training data, failures are
    /// only recorded).
    fn record(&mut self, execution: &Execution) -> Result<(), ExecError>;
    /// Tells the learner the sensors' noise margin per observed function
    /// (the engineer's knowledge of the robot); a learner without a noise
    /// model ignores it.
    fn set_noise_margins(&mut self, _margins: &[(String, f64)]) -> Result<(), ExecError> {
        Ok(())
    }
    /// Tells the learner the readings' own sensing noise margin per
    /// observed function (the camera alone, without placement error).
    fn set_sensor_noise(&mut self, _margins: &[(String, f64)]) -> Result<(), ExecError> {
        Ok(())
    }
    /// Exploration: optimistic knowledge, every fitted bound out to where
    /// a plan fails with probability `risk`; `None` when there is nothing
    /// to explore (the default).
    fn probe_knowledge(&self, _risk: f64) -> Option<(Domain, Problem)> {
        None
    }
    /// Knowledge to plan with first, every fitted bound drawn in to where
    /// a plan fails with probability [`adkra::PREFERRED_RISK`]
    /// ([`nao_exec::exec::Knowledge::preferred`]); `None` when no bound
    /// moves (no fit, exact execution) and by default.
    fn preferred_knowledge(&self) -> Option<(Domain, Problem)> {
        None
    }
    /// Exploration: a planned step's failure probability and how much its
    /// outcome would tell (`(0, 0)` by default).
    fn probe_risk(&self, _step: &Execution) -> (f64, f64) {
        (0.0, 0.0)
    }
    /// The latest fit per bound (store name): the fitted boundary's 95%
    /// interval (empty for a learner that fits nothing).
    fn intervals(&self) -> std::collections::BTreeMap<String, (f64, f64)> {
        std::collections::BTreeMap::new()
    }
    /// A fleet's learner, before its robot plans: takes in, as `how` says,
    /// the executions the other robots stored since it last looked, and
    /// returns how many. A learner that shares no store has none (the
    /// default).
    fn catch_up(&mut self, _how: CatchUp) -> Result<usize, ExecError> {
        Ok(0)
    }
}

/// How a fleet's learner takes the executions other robots stored: as the
/// robot that ran them did in that pass of the procedure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CatchUp {
    /// Learning: run ADKRA on each ([`Learner::observe`]).
    Observe,
    /// History only: successes join TD, nothing is refined
    /// ([`Learner::record`]).
    Record,
    /// Not at all (the repeat pass measures the knowledge, it does not
    /// learn).
    Skip,
}

/// The knowledge of one episode: the learner's domain, and the episode's
/// problem with the learner's knowledge fluents.
pub struct EpisodeKnowledge<'l> {
    learner: &'l mut dyn Learner,
    episode: Problem,
    knowledge: KnowledgeFunctions,
    problem: Problem,
    preferred: Option<(Domain, Problem)>,
}

/// Which `:init` functions are knowledge (as opposed to the world).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct KnowledgeFunctions {
    /// The bound functions (lower case), e.g. `maxdis`.
    pub bounds: BTreeSet<String>,
    /// The functions of the KB domain before learning (lower case); any
    /// other function the learner's domain declares is knowledge too.
    pub original: BTreeSet<String>,
}

impl KnowledgeFunctions {
    /// Bounds `bounds` in a domain that starts as `domain`.
    pub fn new(bounds: BTreeSet<String>, domain: &Domain) -> KnowledgeFunctions {
        KnowledgeFunctions {
            bounds,
            original: declared_functions(domain),
        }
    }

    /// Whether `function` is knowledge.
    pub fn contains(&self, function: &str) -> bool {
        self.bounds.contains(function) || !self.original.contains(function)
    }
}

/// The functions a domain declares, lower case.
pub(crate) fn declared_functions(domain: &Domain) -> BTreeSet<String> {
    domain
        .functions
        .iter()
        .map(|it| it.skeleton.name.key().into_owned())
        .collect()
}

impl<'l> EpisodeKnowledge<'l> {
    /// Plans `episode` with what `learner` knows.
    pub fn new(
        learner: &'l mut dyn Learner,
        episode: Problem,
        knowledge: KnowledgeFunctions,
    ) -> EpisodeKnowledge<'l> {
        let problem = transplant_knowledge(learner.problem(), &episode, &knowledge);
        let preferred = preferred_for(&*learner, &episode, &knowledge);
        EpisodeKnowledge {
            learner,
            episode,
            knowledge,
            problem,
            preferred,
        }
    }
}

/// The learner's preferred knowledge for `episode`.
pub fn preferred_for(
    learner: &dyn Learner,
    episode: &Problem,
    knowledge: &KnowledgeFunctions,
) -> Option<(Domain, Problem)> {
    learner
        .preferred_knowledge()
        .map(|(domain, problem)| (domain, transplant_knowledge(&problem, episode, knowledge)))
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
                transplant_knowledge(self.learner.problem(), &self.episode, &self.knowledge);
            self.preferred = preferred_for(&*self.learner, &self.episode, &self.knowledge);
        }
        Ok(learning)
    }

    fn preferred(&self) -> Option<(&Domain, &Problem)> {
        self.preferred
            .as_ref()
            .map(|(domain, problem)| (domain, problem))
    }
}

/// `episode` with every numeric `:init` value of `learned` whose function
/// is knowledge set (or added) in it.
pub fn transplant_knowledge(
    learned: &Problem,
    episode: &Problem,
    knowledge: &KnowledgeFunctions,
) -> Problem {
    let mut res = episode.clone();
    for element in &learned.init {
        let InitKind::Assign(term, expr) = &element.kind else {
            continue;
        };
        if !knowledge.contains(&term.function.key()) {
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
    fn record(&mut self, _execution: &Execution) -> Result<(), ExecError> {
        Ok(())
    }
}

/// The knowledge of one episode of the pass without ADKRA: the faulty KB,
/// unchanged, with every execution handed to the learner as experience
/// only ([`Learner::record`]), as the paper's robot builds its history.
pub struct RecordingKnowledge<'l> {
    /// The learner that keeps the experience.
    pub learner: &'l mut dyn Learner,
    /// The faulty KB's domain.
    pub domain: Domain,
    /// The episode's problem under the faulty KB.
    pub problem: Problem,
}

impl Knowledge for RecordingKnowledge<'_> {
    fn domain(&self) -> &Domain {
        &self.domain
    }

    fn problem(&self) -> &Problem {
        &self.problem
    }

    fn observe(&mut self, execution: &Execution) -> Result<Learning, ExecError> {
        self.learner.record(execution)?;
        Ok(Learning::default())
    }
}
