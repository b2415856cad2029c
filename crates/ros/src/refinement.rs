//! ADKRA beside ROSPlan, without ROS: the experience store and the engine
//! ([`Learner`]), and what a change of knowledge becomes for ROSPlan: bound
//! assignments for the knowledge base, refined files, and a problem that
//! holds the knowledge base's state for one restarted on a refined domain.
//!
//! ```text
//!  Execution ──record──▶ store (committed first) ──learn──▶ Adkra::observe
//!                                                   │ knowledge changed
//!        refined texts ◀── Learner::refined_texts ──┤
//!        (= (maxdis grp) 25) ◀── bound_assignments ─┤ problem side
//!        restart the KB ◀──── Learned::domain_changed ┘ domain side
//! ```
//!
//! One connection serves both: the node inserts each execution in its own
//! transaction before the engine sees it, and commits what the engine
//! decided about it (KB versions, refinements) in the next.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use adkra::apply::{self, ApplyError, Change, RefinedTexts};
use adkra::attributes::BoundTarget;
use adkra::engine::Event;
use adkra::experience::{Execution, ExecutionId, GroundAtom, KbVersionId};
use adkra::store::{ExecutionFilter, ExperienceStore, StoreError};
use adkra::{Adkra, AdkraError};
use nao_exec::exec::ActionDispatch;
use pddl_parse::ast::{Domain, Problem, Trivia};

use crate::msg::rosplan_knowledge_msgs::{
    KnowledgeItem, KnowledgeUpdateServiceArrayRequest as UpdateRequest,
};

/// What the learner starts from.
pub struct LearnerInputs {
    /// The domain the planning system starts with, parsed from `domain_text`.
    pub domain: Domain,
    /// The problem whose `:init` holds the bounds, parsed from `problem_text`.
    pub problem: Problem,
    /// The domain file's text (refined files are rewritten from it).
    pub domain_text: String,
    /// The problem file's text.
    pub problem_text: String,
    /// ADKRA's settings; its `observed` names the functions the robot senses.
    pub config: adkra::Config,
    /// More functions the robot senses, read from the knowledge base after
    /// each action but not handed to the engine as configuration (the
    /// experiment's engine learns them from the executions, as in process).
    pub sensed: Vec<String>,
}

/// Why the learner cannot start.
#[derive(Debug, thiserror::Error)]
pub enum LearnerError {
    /// The experience store cannot be opened or read.
    #[error("experience store: {0}")]
    Store(#[from] StoreError),
    /// The engine refuses the inputs.
    #[error("ADKRA: {0}")]
    Engine(#[from] AdkraError),
    /// Nothing says which functions are sensed.
    #[error("no observed functions: name the functions the robot senses (--observe, or `observed` in the configuration)")]
    NothingObserved,
}

/// What the store held when the learner started.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct History {
    /// Executions handed to the engine as experience.
    pub replayed: usize,
    /// Executions of another domain, with why.
    pub skipped: Vec<(Option<ExecutionId>, String)>,
}

/// What learning from one execution did.
#[derive(Debug, Clone, PartialEq)]
pub struct Learned {
    /// The engine's events.
    pub events: Vec<Event>,
    /// Whether the knowledge changed (a refinement made, rejected into a
    /// revert, or reverted).
    pub changed: bool,
    /// Whether the domain side changed (a domain number or a learned
    /// precondition): the knowledge base must load the refined domain.
    pub domain_changed: bool,
}

/// ADKRA over the robot's experience store.
pub struct Learner {
    engine: Adkra,
    store: ExperienceStore,
    domain_text: String,
    problem_text: String,
    observed: BTreeSet<String>,
    /// Every init bound ever refined, so a revert to the input value is
    /// pushed too.
    touched: BTreeSet<GroundAtom>,
}

impl Learner {
    /// Opens the store at `store_path` (created if absent) twice, starts
    /// the engine on the inputs and hands it every stored execution of the
    /// domain as experience (successes become training data; nothing is
    /// refined from the past, as in the experiment's pass without ADKRA).
    pub fn new(
        inputs: LearnerInputs,
        store_path: &Path,
    ) -> Result<(Learner, History), LearnerError> {
        let mut store = ExperienceStore::open(store_path)?;
        let stored = store.executions(&ExecutionFilter::default())?;
        let mut observed: BTreeSet<String> = inputs
            .config
            .observed
            .iter()
            .chain(&inputs.sensed)
            .map(|it| it.to_ascii_lowercase())
            .collect();
        for execution in &stored {
            observed.extend(execution.observed.keys().map(|it| it.name().to_owned()));
        }
        if observed.is_empty() {
            return Err(LearnerError::NothingObserved);
        }
        let (mut engine, start) = Adkra::over_store(
            inputs.domain,
            inputs.problem,
            inputs.config,
            store.snapshot()?,
        )?;
        store.commit(&start)?;
        let mut history = History::default();
        for execution in &stored {
            match engine.record(execution) {
                Ok(_) => history.replayed += 1,
                // Checked before the engine changes anything.
                Err(
                    err @ (AdkraError::UnknownAction { .. }
                    | AdkraError::Arity { .. }
                    | AdkraError::ObservedFluent { .. }),
                ) => history.skipped.push((execution.id, err.to_string())),
                Err(err) => return Err(err.into()),
            }
        }
        let learner = Learner {
            engine,
            store,
            domain_text: inputs.domain_text,
            problem_text: inputs.problem_text,
            observed,
            touched: BTreeSet::new(),
        };
        Ok((learner, history))
    }

    /// The functions the robot senses.
    pub fn observed(&self) -> &BTreeSet<String> {
        &self.observed
    }

    /// The refined domain.
    pub fn domain(&self) -> &Domain {
        self.engine.domain()
    }

    /// The refined problem.
    pub fn problem(&self) -> &Problem {
        self.engine.problem()
    }

    /// The 95% interval of the estimate learner's latest fit per refined
    /// bound, by store name.
    pub fn intervals(&self) -> std::collections::BTreeMap<String, (f64, f64)> {
        self.engine.intervals()
    }

    /// The KB version in force.
    pub fn kb_version(&self) -> Option<KbVersionId> {
        self.engine.kb_version()
    }

    /// The sensed fluents `dispatch`'s execution record needs.
    pub fn needed(&self, dispatch: &ActionDispatch) -> Vec<GroundAtom> {
        crate::tracker::needed_fluents(self.engine.attributes(), &self.observed, dispatch)
    }

    /// Commits `execution` to the store, in its own transaction; returns it
    /// with its id.
    pub fn record(&mut self, mut execution: Execution) -> Result<Execution, StoreError> {
        execution.id = Some(self.store.insert_execution(&execution)?);
        Ok(execution)
    }

    /// Hands one stored execution to the engine as experience only (the
    /// experiment's pass without ADKRA).
    pub fn remember(&mut self, execution: &Execution) -> Result<(), AdkraError> {
        self.engine.record(execution).map(|_| ())
    }

    /// Tells the engine the robot's noise margins and its readings' sensing
    /// noise, per observed function.
    pub(crate) fn set_noise(
        &mut self,
        margins: &[(String, f64)],
        sensor_noise: &[(String, f64)],
    ) -> Result<(), AdkraError> {
        for (function, margin) in margins {
            self.engine.set_margin(function, *margin)?;
        }
        for (function, margin) in sensor_noise {
            self.engine.set_sensor_noise(function, *margin)?;
        }
        Ok(())
    }

    /// Algorithm 1 on one stored execution; what the engine decided (KB
    /// versions, refinements) is committed in one transaction.
    pub fn learn(&mut self, execution: &Execution) -> Result<Learned, AdkraError> {
        let before = domain_side(&self.engine.changes());
        let step = self.engine.observe(execution)?;
        self.store.commit(&step.ops)?;
        let events = step.events;
        let changes = self.engine.changes();
        for change in &changes {
            if let Change::Bound(bound) = change {
                if let BoundTarget::InitFluent(key) = &bound.target {
                    self.touched.insert(key.clone());
                }
            }
        }
        let changed = events
            .iter()
            .any(|event| matches!(event, Event::Refinement(_) | Event::Reverted { .. }));
        Ok(Learned {
            events,
            changed,
            domain_changed: domain_side(&changes) != before,
        })
    }

    /// The refined files, rewritten from the input texts (only the edited
    /// bytes differ).
    pub fn refined_texts(&self) -> Result<RefinedTexts, ApplyError> {
        self.engine
            .refined_texts(&self.domain_text, &self.problem_text)
    }

    /// The refinements so far that change the domain.
    pub(crate) fn domain_changes(&self) -> Vec<Change> {
        domain_side(&self.engine.changes())
    }

    /// The value of every init bound refined so far (a reverted one back at
    /// its input value), for the knowledge base; learned coefficients too.
    pub fn bound_assignments(&self) -> Vec<(GroundAtom, f64)> {
        self.touched
            .iter()
            .filter_map(|key| {
                let target = BoundTarget::InitFluent(key.clone());
                apply::bound_value(self.domain(), self.problem(), &target)
                    .map(|value| (key.clone(), value))
            })
            .collect()
    }
}

/// The changes that edit the domain file.
fn domain_side(changes: &[Change]) -> Vec<Change> {
    changes
        .iter()
        .filter(|it| match it {
            Change::Precondition(_) => true,
            Change::Bound(bound) => matches!(bound.target, BoundTarget::DomainNumber { .. }),
        })
        .cloned()
        .collect()
}

/// One `update_array` request assigning `bounds` (FUNCTION items,
/// ADD_KNOWLEDGE with AP_ASSIGN), keyed by `domain`'s declarations; bounds
/// of functions `domain` does not declare are returned apart (a knowledge
/// base on that domain would keep them, and the problems it generates
/// would then not parse).
pub(crate) fn bound_request(
    domain: &Domain,
    bounds: &[(GroundAtom, f64)],
) -> (UpdateRequest, Vec<String>) {
    let observed: BTreeMap<GroundAtom, f64> = bounds.iter().cloned().collect();
    // Assigned like sensed values, and left out for the same reason.
    let (changes, undeclared) = crate::knowledge::sensed(domain, &observed);
    (
        crate::knowledge::update_request(domain, &changes),
        undeclared,
    )
}

/// One line per event worth a log line, in the words of `refine`'s report.
pub fn describe(event: &Event) -> Option<String> {
    match event {
        Event::Detected { anomalies, .. } => Some(adkra::engine::detection_text(anomalies)),
        Event::NotRefined { reason, .. } => Some(format!("not refined: {reason}")),
        Event::Refinement(report) => {
            let old = report
                .old_value
                .map_or_else(|| "(new)".to_owned(), |it| it.to_string());
            Some(format!(
                "refinement: {} {old} -> {} [{}] ({})",
                report.bound, report.new_value, report.status, report.reason
            ))
        }
        Event::Reverted { kb_version } => Some(adkra::engine::reverted_text(*kb_version)),
        Event::TrainingData { .. } | Event::Ignored { .. } => None,
    }
}

/// Why the state problem cannot be written.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("the knowledge base's state as a problem: {0}")]
pub(crate) struct StateError(String);

/// A problem holding what the knowledge base holds now, for a knowledge
/// base restarted on the refined domain: `problem`'s name, objects and
/// metric; the knowledge base's true facts and the function values of
/// functions `domain` declares, with `bounds` over them (and added where
/// the knowledge base lacks them: a learned coefficient it could not hold);
/// its goals, or `problem`'s goal when it has none.
pub(crate) fn state_problem(
    domain: &Domain,
    problem: &Problem,
    facts: &[KnowledgeItem],
    functions: &[KnowledgeItem],
    goals: &[KnowledgeItem],
    bounds: &[(GroundAtom, f64)],
) -> Result<String, StateError> {
    let ground = |item: &KnowledgeItem| {
        let mut res = format!("({}", item.attribute_name);
        for pair in &item.values {
            res.push(' ');
            res.push_str(&pair.value);
        }
        res.push(')');
        res
    };
    let mut init = Vec::new();
    for item in facts {
        if item.knowledge_type == KnowledgeItem::FACT && !item.is_negative {
            init.push(ground(item));
        }
    }
    let declared = |name: &str| domain.function(name).is_some();
    let mut values: BTreeMap<GroundAtom, f64> = BTreeMap::new();
    for item in functions {
        if item.knowledge_type != KnowledgeItem::FUNCTION || !declared(&item.attribute_name) {
            continue;
        }
        let args: Vec<&str> = item.values.iter().map(|it| it.value.as_str()).collect();
        let key = GroundAtom::checked(&item.attribute_name, &args)
            .map_err(|err| StateError(err.to_string()))?;
        if !item.function_value.is_finite() {
            return Err(StateError(format!("{key} is {}", item.function_value)));
        }
        values.insert(key, item.function_value);
    }
    for (key, value) in bounds {
        if declared(key.name()) {
            values.insert(key.clone(), *value);
        }
    }
    for (key, value) in &values {
        init.push(format!("(= {key} {value})"));
    }
    let goal: Vec<String> = goals
        .iter()
        .filter(|it| it.knowledge_type == KnowledgeItem::FACT)
        .map(|it| {
            if it.is_negative {
                format!("(not {})", ground(it))
            } else {
                ground(it)
            }
        })
        .collect();
    // The init and goal are written as text and parsed back, so they go
    // through the one PDDL reader; the rest is the refined problem's.
    let snippet = format!(
        "(define (problem state) (:domain state)\n (:init {})\n (:goal (and {})))",
        init.join("\n  "),
        goal.join(" ")
    );
    let parsed = pddl_parse::parse_problem(&snippet, pddl_parse::FileId(0));
    if parsed.has_errors() {
        return Err(StateError(format!(
            "the knowledge base holds what PDDL cannot say: {:?}",
            parsed.diagnostics
        )));
    }
    let mut res = problem.clone();
    res.init = parsed.tree.init;
    if !goal.is_empty() {
        res.goal = parsed.tree.goal;
    }
    // The input's comments describe its own initial state, not this one.
    res.trivia = Trivia::default();
    for section in &mut res.sections {
        section.trivia = Trivia::default();
    }
    for object in &mut res.objects {
        object.trivia = Trivia::default();
    }
    Ok(format!(
        "; The knowledge base's state when its domain was refined, with the refined\n\
         ; bounds (written by pddl-refine ros adkra for the restarted knowledge base).\n{}",
        pddl_parse::print::print_problem(&res)
    ))
}

/// How many replans one task may still make.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct ReplanBudget {
    max: usize,
    used: usize,
}

impl ReplanBudget {
    /// `max` replans per task.
    pub fn new(max: usize) -> ReplanBudget {
        ReplanBudget { max, used: 0 }
    }

    /// Takes one replan; `false` when the task has spent them all.
    pub fn take(&mut self) -> bool {
        if self.used >= self.max {
            return false;
        }
        self.used += 1;
        true
    }

    /// Replans the task made.
    pub fn used(&self) -> usize {
        self.used
    }

    /// The most replans per task.
    pub fn max(&self) -> usize {
        self.max
    }

    /// A new task.
    pub fn reset(&mut self) {
        self.used = 0;
    }
}
