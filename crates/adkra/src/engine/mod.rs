//! Algorithm 1 as a library: feed one execution at a time.
//!
//! ```text
//! on failure:  anomalies = detect(FD, TD)            (Algorithm 2)
//!              out       = refinement_rule(anomalies) (rules.rs)
//!              lv        = learn(out)                 (Algorithm 3)
//!              refine(lv, out)                        (Algorithm 4: temporary, or rejected + revert)
//! on success:  TD += execution; confirm (or reject) the temporary refinements of that action
//! ```
//!
//! The engine does no IO. A step ([`Adkra::observe`]) returns its events
//! and the store operations they imply ([`StoreOp`]); the caller commits
//! those in one transaction ([`ExperienceStore::commit`]), so a killed
//! process leaves either the step whole or nothing of it. Over a store
//! ([`Adkra::over_store`]) the engine starts from a [`StoreSnapshot`] and
//! keeps its own picture of it (`ledger`): it numbers the versions and
//! refinements it creates, as the store will. It does not insert the
//! executions it is fed: they are the caller's (a refinement refers to its
//! failed execution by id, so that execution must be stored first, or have
//! no id).

use std::collections::{BTreeMap, BTreeSet};

use pddl_parse::ast;
use planner::validate::State;
use serde::Serialize;

use crate::apply::{self, BoundChange, Change, NewPrecondition};
use crate::attributes::{
    expr_text, fluent_names, ActionAttributes, ActionId, AttributeId, AttributeIdx, AttributeNames,
    BoundKind, BoundTarget, DomainAttributes, Grounding, Handle, ObservedFunctions,
};
use crate::config::{Config, LearnerKind};
use crate::detect::{self, Anomaly, AnomalyKind, DetectionInput};
use crate::error::AdkraError;
use crate::experience::{Execution, ExecutionId, GroundAtom, KbVersionId, Outcome};
use crate::learn::{self, BoundProblem, LineFit};
use crate::rules::{RelationKind, RelationshipGraph};
mod boundary;
mod explore;
mod failure;
mod ledger;
mod line;
mod lines;
mod pair;
mod point;
mod replay;
mod success;
mod verdict;

#[cfg(doc)]
use crate::store::ExperienceStore;
use crate::store::{
    RefinementId, RefinementSpec, RefinementStatus, RelationshipSpec, StoreOp, StoreSnapshot,
};
use ledger::Ledger;
use verdict::PendingCheck;

/// Status of a refinement in reports.
pub use crate::store::RefinementStatus as Status;

/// An anomaly as reported.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnomalyReport {
    /// The attribute's canonical text.
    pub attribute: String,
    /// Its value in the failed execution.
    pub value: f64,
    /// For a collective anomaly, the other attribute and its value.
    pub(crate) partner: Option<(String, f64)>,
    /// Detector score.
    pub score: f64,
    /// Point or collective.
    pub kind: AnomalyKind,
}

impl std::fmt::Display for AnomalyReport {
    /// `(dist_to ?a ?b) = 24`, or with the partner of a collective anomaly.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.partner {
            Some((partner, value)) => write!(
                f,
                "{} = {} with {partner} = {value} (collective)",
                self.attribute, self.value
            ),
            None => write!(f, "{} = {}", self.attribute, self.value),
        }
    }
}

/// What the detection of one failure found, for people: `anomalous a = 1,
/// b = 2`, or `no anomaly`.
pub fn detection_text(anomalies: &[AnomalyReport]) -> String {
    if anomalies.is_empty() {
        return "no anomaly".to_owned();
    }
    let list: Vec<String> = anomalies.iter().map(ToString::to_string).collect();
    format!("anomalous {}", list.join(", "))
}

/// An [`Event::Reverted`] for people.
pub fn reverted_text(kb_version: Option<i64>) -> String {
    format!(
        "reverted to the last confirmed knowledge{}",
        kb_version
            .map(|it| format!(" (KB version {it})"))
            .unwrap_or_default()
    )
}

/// What one refinement did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RefinementReport {
    /// The failed execution.
    pub execution: Option<i64>,
    /// The action and its arguments.
    pub action: String,
    /// Ground arguments.
    pub args: Vec<String>,
    /// The anomalous attribute refined (the slave, for a collective anomaly).
    pub attribute: String,
    /// The outlier's value.
    pub value: f64,
    /// Point or collective.
    pub kind: AnomalyKind,
    /// The refined constraint, as `attribute OP bound`.
    pub constraint: String,
    /// The bound (store name).
    pub bound: String,
    /// Its value before (`None`: introduced by this refinement).
    pub old_value: Option<f64>,
    /// Its value after (for a rejected refinement: what it would have been).
    pub new_value: f64,
    /// The learned value LV.
    pub(crate) learned_value: f64,
    /// Temporary, confirmed or rejected.
    #[serde(serialize_with = "serialize_status")]
    pub status: RefinementStatus,
    /// Why.
    pub reason: String,
    /// The refinement's id in the store.
    pub refinement: Option<i64>,
    /// The estimate learner's fit behind the new value: the boundary, the
    /// readings' noise and the boundary's 95% interval.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub estimate: Option<Box<learn::Estimate>>,
}

fn serialize_status<S: serde::Serializer>(
    status: &RefinementStatus,
    serializer: S,
) -> Result<S::Ok, S::Error> {
    serializer.serialize_str(status.as_str())
}

/// What observing one execution did.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "event", rename_all = "kebab-case")]
pub enum Event {
    /// A success joined the training data.
    TrainingData {
        /// The execution.
        execution: Option<i64>,
        /// Its action.
        action: String,
    },
    /// An execution with unknown outcome, ignored.
    Ignored {
        /// The execution.
        execution: Option<i64>,
        /// Why.
        reason: String,
    },
    /// A failure's anomalies.
    Detected {
        /// The execution.
        execution: Option<i64>,
        /// Its action.
        action: String,
        /// Most unusual first.
        anomalies: Vec<AnomalyReport>,
    },
    /// A failure that led to no refinement.
    NotRefined {
        /// The execution.
        execution: Option<i64>,
        /// Its action.
        action: String,
        /// Why.
        reason: String,
    },
    /// A refinement made, confirmed or rejected.
    Refinement(RefinementReport),
    /// The KB went back to the last confirmed knowledge.
    Reverted {
        /// The store's new KB version, if there is a store.
        kb_version: Option<i64>,
    },
}

/// What one step of Algorithm 1 decided: its events, and the writes to
/// commit together ([`ExperienceStore::commit`]; none without a store).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Step {
    /// What happened, in order.
    pub events: Vec<Event>,
    /// The store operations, in order.
    pub ops: Vec<StoreOp>,
}

/// The refined knowledge: bound values that differ from the input files and
/// learned preconditions.
#[derive(Debug, Clone, Default, PartialEq)]
struct Knowledge {
    bounds: BTreeMap<BoundTarget, f64>,
    learned: Vec<Learned>,
}

#[derive(Debug, Clone, PartialEq)]
struct Learned {
    precondition: NewPrecondition,
    master: AttributeId,
    slave: AttributeId,
}

/// A temporary refinement waiting for a success of its action.
#[derive(Debug, Clone)]
struct Pending {
    action: ActionId,
    report: RefinementReport,
    refinement_ids: Vec<RefinementId>,
    attribute: AttributeId,
    targets: Vec<BoundTarget>,
    learned: Option<Learned>,
    check: PendingCheck,
}

/// What the engine has seen: the training data and every failure, per
/// action, and the failure values each refinement was learned from.
#[derive(Debug, Default)]
struct Experience {
    successes: BTreeMap<ActionId, Vec<Execution>>,
    /// Every failure per action, refined or only recorded: what a learned
    /// line must keep excluding.
    failures: BTreeMap<ActionId, Vec<Execution>>,
    /// Failure values refined on each bound, for the version space.
    bound_failures: BTreeMap<BoundTarget, Vec<f64>>,
    /// Collective failures per (action, master, slave).
    pair_failures: BTreeMap<(ActionId, AttributeId, AttributeId), Vec<(f64, f64)>>,
}

impl Experience {
    /// Keeps a success as training data and a failure as one to exclude;
    /// an unknown outcome teaches nothing.
    fn record(&mut self, action: ActionId, execution: &Execution) {
        let by_action = match execution.outcome {
            Outcome::Succeeded => &mut self.successes,
            Outcome::Failed => &mut self.failures,
            Outcome::FailedUnknown => return,
        };
        by_action.entry(action).or_default().push(execution.clone());
    }

    fn successes_of(&self, action: ActionId) -> &[Execution] {
        self.successes.get(&action).map_or(&[], Vec::as_slice)
    }

    fn failures_of(&self, action: ActionId) -> &[Execution] {
        self.failures.get(&action).map_or(&[], Vec::as_slice)
    }
}

/// The TD of one action: its rows, and each attribute's column kept for
/// the density detector, for the attribute names they were computed for.
#[derive(Debug, Clone, Default)]
struct TdTable {
    attribute_names: Vec<String>,
    /// One per success, a value per attribute (`None`: not observed).
    rows: Vec<Vec<Option<f64>>>,
    /// Per attribute, its observed values in row order.
    columns: Vec<detect::TdColumn>,
}

/// The ADKRA engine over one domain and problem.
pub struct Adkra {
    original_domain: ast::Domain,
    original_problem: ast::Problem,
    domain: ast::Domain,
    problem: ast::Problem,
    config: Config,
    observed: ObservedFunctions,
    attributes: DomainAttributes,
    /// Ids of the attributes refinements are keyed by.
    attribute_ids: AttributeNames,
    state: State,
    knowledge: Knowledge,
    confirmed: Knowledge,
    experience: Experience,
    pending: Vec<Pending>,
    /// TD rows per action, with the attribute names they were computed for.
    /// Shared, not copied, with each step that reads it: a store of many
    /// executions reads its TD on every one.
    td_cache: std::cell::RefCell<BTreeMap<ActionId, std::rc::Rc<TdTable>>>,
    reports: Vec<RefinementReport>,
    /// The store's picture, when the engine runs over one.
    ledger: Option<Ledger>,
    /// The readings' own noise margin per function (sensing only, without
    /// execution error): what tells a collective anomaly from noise.
    sensor_noise: BTreeMap<String, f64>,
    /// The estimate learner's latest fit per bound: what exploration
    /// reads to offer optimistic knowledge and to price a probe.
    fits: BTreeMap<BoundTarget, Fit>,
    /// The estimate learner's piecewise limits of attribute pairs (noisy
    /// readings).
    boundaries: Vec<boundary::PairBoundary>,
}

/// The estimate learner's latest fit of one bound.
#[derive(Debug, Clone, Copy)]
struct Fit {
    action: ActionId,
    bound: learn::explore::FittedBound,
    /// The handle's value minus the whole bound's, when fitted: what moves
    /// a bound value to the handle value that makes it.
    handle_offset: f64,
}

impl Adkra {
    /// An engine starting from the input knowledge, keeping no store.
    pub fn new(
        domain: ast::Domain,
        problem: ast::Problem,
        config: Config,
    ) -> Result<Adkra, AdkraError> {
        Adkra::start(domain, problem, config, None)
    }

    /// An engine over a store: the observed fluents recorded there count as
    /// observed, its relationships feed the refinement rules, and the input
    /// knowledge becomes a new (confirmed) KB version. Returns the writes
    /// that start makes (the engineer's relationships and that version), to
    /// commit before the first step.
    pub fn over_store(
        domain: ast::Domain,
        problem: ast::Problem,
        config: Config,
        snapshot: StoreSnapshot,
    ) -> Result<(Adkra, Vec<StoreOp>), AdkraError> {
        let mut engine = Adkra::start(domain, problem, config, Some(snapshot))?;
        let ops = engine.take_ops();
        Ok((engine, ops))
    }

    fn start(
        domain: ast::Domain,
        problem: ast::Problem,
        config: Config,
        snapshot: Option<StoreSnapshot>,
    ) -> Result<Adkra, AdkraError> {
        let config = config.validated()?;
        let mut observed = ObservedFunctions::default();
        observed
            .0
            .extend(config.observed.iter().map(|it| it.to_ascii_lowercase()));
        if let Some(snapshot) = &snapshot {
            observed.0.extend(snapshot.observed.iter().cloned());
        }
        let attributes = DomainAttributes::extract(&domain, &observed);
        let state = planner::validate::initial_state(&domain, &problem)
            .map_err(|err| AdkraError::Model(err.to_string()))?;
        let mut engine = Adkra {
            original_domain: domain.clone(),
            original_problem: problem.clone(),
            domain,
            problem,
            config,
            observed,
            attributes,
            attribute_ids: AttributeNames::default(),
            state,
            knowledge: Knowledge::default(),
            confirmed: Knowledge::default(),
            experience: Experience::default(),
            pending: Vec::new(),
            td_cache: Default::default(),
            reports: Vec::new(),
            ledger: snapshot.map(Ledger::new),
            sensor_noise: BTreeMap::new(),
            fits: BTreeMap::new(),
            boundaries: Vec::new(),
        };
        for (attribute, noise) in &engine.config.sensor_noise {
            engine
                .sensor_noise
                .insert(attribute.to_ascii_lowercase(), *noise);
        }
        let bounds = engine.kb_bounds();
        let note = format!(
            "input knowledge: domain {}, problem {}",
            engine.domain.name.text, engine.problem.name.text
        );
        if let Some(ledger) = &mut engine.ledger {
            // The engineer's relationships join the store's, so later runs
            // and other tools see the same graph.
            for relationship in &engine.config.relationships {
                ledger.add_relationship(&RelationshipSpec {
                    action: relationship.action.clone(),
                    master: normalise_attribute(&relationship.master),
                    slave: normalise_attribute(&relationship.slave),
                    kind: "master-slave".into(),
                    params: serde_json::Value::Null,
                })?;
            }
            ledger.create_kb_version(&bounds, &note, true)?;
        }
        Ok(engine)
    }

    fn take_ops(&mut self) -> Vec<StoreOp> {
        self.ledger
            .as_mut()
            .map(Ledger::take_ops)
            .unwrap_or_default()
    }

    /// Sets the sensor-noise margin of an attribute (its canonical text or
    /// a function it reads), as the config's `margin` does: the engineer's
    /// knowledge of the sensors, given once the engine runs.
    pub fn set_margin(&mut self, attribute: &str, margin: f64) -> Result<(), AdkraError> {
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(AdkraError::Config(format!(
                "margin of `{attribute}` is {margin}, expected a finite number >= 0"
            )));
        }
        self.config
            .margin
            .insert(attribute.to_ascii_lowercase(), margin);
        Ok(())
    }

    /// Sets the sensing noise margin of an observed function or attribute
    /// (e.g. two standard deviations of the camera's distance estimate).
    /// Unlike [`Adkra::set_margin`], which covers everything between the
    /// planned value and the reading (placement error too), this is only
    /// the reading's scatter about where the robot really is: a failed pair
    /// that this much noise on each attribute would move into the hull of
    /// the successes is not a collective anomaly. Default 0.
    pub fn set_sensor_noise(&mut self, attribute: &str, margin: f64) -> Result<(), AdkraError> {
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(AdkraError::Config(format!(
                "sensor noise of `{attribute}` is {margin}, expected a finite number >= 0"
            )));
        }
        self.sensor_noise
            .insert(attribute.to_ascii_lowercase(), margin);
        Ok(())
    }

    pub(super) fn sensor_noise_of(&self, attribute: &str) -> f64 {
        if let Some(value) = self.sensor_noise.get(attribute) {
            return *value;
        }
        crate::attributes::functions_in_text(attribute)
            .iter()
            .find_map(|function| self.sensor_noise.get(function))
            .copied()
            .unwrap_or(0.0)
    }

    /// Whether `attribute` is read with noise: a sensor noise or an
    /// execution margin is configured for it (the rules that weigh noise
    /// apply only then).
    pub(super) fn noisy_attribute(&self, attribute: &str) -> bool {
        self.sensor_noise_of(attribute) > 0.0 || self.config.margin_of(attribute) > 0.0
    }

    /// The refined domain.
    pub fn domain(&self) -> &ast::Domain {
        &self.domain
    }

    /// The refined problem.
    pub fn problem(&self) -> &ast::Problem {
        &self.problem
    }

    /// The attribute table of the refined domain.
    pub fn attributes(&self) -> &DomainAttributes {
        &self.attributes
    }

    /// Every refinement report so far (made, rejected, confirmed), in order.
    pub fn reports(&self) -> &[RefinementReport] {
        &self.reports
    }

    /// The 95% interval of the latest fit behind each refined bound, by
    /// store name (the estimate learner's; empty for the others): what
    /// `refine --json`, `history` and the experiment's `report.json` give.
    pub fn intervals(&self) -> BTreeMap<String, (f64, f64)> {
        self.reports
            .iter()
            .filter_map(|report| Some((report.bound.clone(), report.estimate.as_ref()?.interval)))
            .collect()
    }

    /// The store's current KB version.
    pub fn kb_version(&self) -> Option<KbVersionId> {
        self.ledger.as_ref().and_then(|it| it.current)
    }

    /// The differences between the input and the refined knowledge: learned
    /// preconditions first, then bound values in target order.
    pub fn changes(&self) -> Vec<Change> {
        let mut res: Vec<Change> = self
            .knowledge
            .learned
            .iter()
            .map(|it| Change::Precondition(it.precondition.clone()))
            .collect();
        for (target, value) in &self.knowledge.bounds {
            let old = apply::bound_value(&self.original_domain, &self.original_problem, target);
            if old != Some(*value) {
                res.push(Change::Bound(BoundChange {
                    target: target.clone(),
                    old,
                    new: *value,
                }));
            }
        }
        res
    }

    /// [`Adkra::changes`] as `refine --json` and the Python module print
    /// them: a bound change carries the 95% interval of the fit behind it
    /// (`null` when its learner fits none), so one reading of the output
    /// tells how sure the new value is.
    pub fn changes_json(&self) -> Vec<serde_json::Value> {
        let intervals = self.intervals();
        self.changes()
            .iter()
            .map(|change| match change {
                Change::Bound(bound) => {
                    let name = bound.target.to_string();
                    let interval = intervals.get(&name).map(|(lo, hi)| [lo, hi]);
                    serde_json::json!({
                        "kind": "bound",
                        "bound": name,
                        "old": bound.old,
                        "new": bound.new,
                        "interval": interval,
                    })
                }
                Change::Precondition(new) => serde_json::json!({
                    "kind": "precondition",
                    "action": new.action,
                    "precondition": new.text(),
                }),
            })
            .collect()
    }

    /// The refined files as text, rewritten from the input texts (which must
    /// be the texts the input ASTs were parsed from).
    pub fn refined_texts(
        &self,
        domain_text: &str,
        problem_text: &str,
    ) -> Result<apply::RefinedTexts, apply::ApplyError> {
        apply::rewrite(
            domain_text,
            &self.original_domain,
            problem_text,
            &self.original_problem,
            &self.changes(),
        )
    }

    /// Algorithm 1, one step. On an error nothing of the step is to be
    /// committed, and the engine, part way through it, is to be dropped.
    pub fn observe(&mut self, execution: &Execution) -> Result<Step, AdkraError> {
        let action = self.check_execution(execution)?;
        let id = execution.id.map(|it| it.0);
        let mut events = Vec::new();
        match execution.outcome {
            Outcome::FailedUnknown => events.push(Event::Ignored {
                execution: id,
                reason: "the outcome is unknown".into(),
            }),
            Outcome::Succeeded => {
                self.experience.record(action, execution);
                events.push(Event::TrainingData {
                    execution: id,
                    action: self.attributes[action].action.clone(),
                });
                self.validate_pending(action, execution, &mut events)?;
                if self.config.learner == LearnerKind::Estimate {
                    self.reestimate(action, execution, &mut events)?;
                    self.refit_boundaries(action, execution, None, &mut events)?;
                } else {
                    self.drop_contradicted(action, execution, &mut events)?;
                }
            }
            Outcome::Failed => {
                self.experience.record(action, execution);
                let refitted = self.on_failure(action, execution, &mut events)?;
                if self.config.learner == LearnerKind::Estimate {
                    self.refit_boundaries(action, execution, refitted, &mut events)?;
                }
                if execution.probe && self.config.learner == LearnerKind::Estimate {
                    self.probe_failed(action, execution, &mut events)?;
                } else if self.config.learner == LearnerKind::Estimate {
                    self.reestimate(action, execution, &mut events)?;
                }
                if self.config.learner == LearnerKind::Estimate {
                    self.blame_fitted(action, execution, &mut events);
                    // Rule "contradicted bound" again, on the bounds as this
                    // failure left them: one it moved (from its input
                    // value) may still not account for it.
                    if success::reported_anomalies(&mut events, execution)
                        .is_some_and(|it| it.is_empty())
                    {
                        let table = self.attributes[action].clone();
                        self.limit_contradicted_bound(&table, execution, &mut events)?;
                    }
                    self.blame_refitted_limits(action, execution, &mut events);
                }
            }
        }
        Ok(Step {
            events,
            ops: self.take_ops(),
        })
    }

    /// Adds an execution to the experience without running ADKRA on it
    /// (the paper's section 5.1, step 4, in a pass without ADKRA): a success
    /// joins the training data, a failure is only recorded. Nothing is
    /// detected, refined, confirmed or rejected. Used to give the engine
    /// the robot's history before it starts learning.
    pub fn record(&mut self, execution: &Execution) -> Result<Vec<Event>, AdkraError> {
        let action = self.check_execution(execution)?;
        let id = execution.id.map(|it| it.0);
        let event = match execution.outcome {
            Outcome::Succeeded => {
                self.experience.record(action, execution);
                Event::TrainingData {
                    execution: id,
                    action: self.attributes[action].action.clone(),
                }
            }
            Outcome::Failed => {
                self.experience.record(action, execution);
                Event::Ignored {
                    execution: id,
                    reason: "recorded without ADKRA".into(),
                }
            }
            Outcome::FailedUnknown => Event::Ignored {
                execution: id,
                reason: "recorded without ADKRA".into(),
            },
        };
        Ok(vec![event])
    }

    fn check_execution(&mut self, execution: &Execution) -> Result<ActionId, AdkraError> {
        let table =
            self.attributes
                .action(&execution.action)
                .ok_or_else(|| AdkraError::UnknownAction {
                    action: execution.action.to_ascii_lowercase(),
                })?;
        let action = table.id;
        Grounding::new(table, &execution.args)?;
        let mut new_names = false;
        for key in execution.observed.keys() {
            let declaration =
                self.domain
                    .function(key.name())
                    .ok_or_else(|| AdkraError::ObservedFluent {
                        fluent: key.to_string(),
                        reason: format!("the domain declares no function `{}`", key.name()),
                    })?;
            if declaration.skeleton.params.len() != key.args().len() {
                return Err(AdkraError::ObservedFluent {
                    fluent: key.to_string(),
                    reason: format!(
                        "`{}` takes {} arguments, {} given",
                        key.name(),
                        declaration.skeleton.params.len(),
                        key.args().len()
                    ),
                });
            }
            new_names |= !self.observed.contains(key.name());
        }
        if new_names {
            self.observed.extend_from_keys(execution.observed.keys());
            self.attributes = DomainAttributes::extract(&self.domain, &self.observed);
        }
        Ok(action)
    }

    /// The readings of `execution` on the fitted bounds of its own action:
    /// each constraint's attribute, its value and the bound's fit (an
    /// execution whose arguments do not ground the action has none).
    fn fitted_readings<'a>(
        &'a self,
        table: &ActionAttributes,
        execution: &Execution,
    ) -> Vec<(AttributeIdx, f64, &'a Fit)> {
        let Ok(grounding) = Grounding::new(table, &execution.args) else {
            return Vec::new();
        };
        let values = self.values(table, execution);
        let state = self.execution_state(execution);
        table
            .constraints
            .iter()
            .filter_map(|constraint| {
                let value = values[constraint.attribute.0]?;
                let ground = constraint.ground_bound(&table.action, &grounding, &state)?;
                let fit = self.fits.get(&ground.target)?;
                (fit.action == table.id).then_some((constraint.attribute, value, fit))
            })
            .collect()
    }

    /// Attribute values of an execution: each attribute evaluated in the
    /// refined initial state overridden by the observed values; `None` for
    /// an attribute none of whose fluents was observed.
    fn values(&self, table: &ActionAttributes, execution: &Execution) -> Vec<Option<f64>> {
        let Ok(grounding) = Grounding::new(table, &execution.args) else {
            return vec![None; table.attributes.len()];
        };
        let state = self.execution_state(execution);
        table
            .attributes
            .iter()
            .map(|attribute| {
                let observed = fluent_names(attribute)
                    .iter()
                    .any(|name| execution.observed.keys().any(|key| key.name() == name));
                if observed {
                    grounding.eval(&state, attribute)
                } else {
                    None
                }
            })
            .collect()
    }

    /// The TD of an action over its current attributes. Rows and columns
    /// are cached and only computed for new successes, unless the
    /// attributes changed; refining a bound does not change an attribute's
    /// value.
    fn td_rows(&self, table: &ActionAttributes) -> std::rc::Rc<TdTable> {
        let successes = self.experience.successes_of(table.id);
        let mut cache = self.td_cache.borrow_mut();
        let entry = cache.entry(table.id).or_default();
        if entry.attribute_names != table.attribute_names {
            *entry = std::rc::Rc::new(TdTable {
                attribute_names: table.attribute_names.clone(),
                rows: Vec::new(),
                columns: (0..table.attribute_names.len())
                    .map(|_| detect::TdColumn::new(&[], self.config.density_k))
                    .collect(),
            });
        }
        if entry.rows.len() < successes.len() {
            // Copied only if a step still holds the old one.
            let td = std::rc::Rc::make_mut(entry);
            for success in &successes[td.rows.len()..] {
                let row = self.values(table, success);
                for (column, value) in td.columns.iter_mut().zip(&row) {
                    if let Some(value) = value {
                        column.push(*value);
                    }
                }
                td.rows.push(row);
            }
        }
        std::rc::Rc::clone(entry)
    }

    fn execution_state(&self, execution: &Execution) -> State {
        let mut state = self.state.clone();
        for (key, value) in &execution.observed {
            state.set_value(key.clone(), *value);
        }
        state
    }

    /// Recomputes the refined ASTs, the attribute table and the state.
    fn rebuild(&mut self) -> Result<(), AdkraError> {
        let mut domain = self.original_domain.clone();
        let mut problem = self.original_problem.clone();
        for learned in &self.knowledge.learned {
            apply::add_precondition(&mut domain, &mut problem, &learned.precondition)
                .map_err(|err| AdkraError::Model(err.to_string()))?;
        }
        for (target, value) in &self.knowledge.bounds {
            apply::set_bound(&mut domain, &mut problem, target, *value)
                .map_err(|err| AdkraError::Model(err.to_string()))?;
        }
        self.state = planner::validate::initial_state(&domain, &problem)
            .map_err(|err| AdkraError::Model(err.to_string()))?;
        self.attributes = DomainAttributes::extract(&domain, &self.observed);
        self.domain = domain;
        self.problem = problem;
        Ok(())
    }

    /// Every bound value of the refined knowledge, by store name: the init
    /// values of bound functions and the numbers bounds are written with.
    pub fn kb_bounds(&self) -> BTreeMap<String, f64> {
        let mut functions: BTreeSet<String> = self.attributes.bound_functions();
        // Learned coefficients are bounds too, the slope included.
        for learned in &self.knowledge.learned {
            functions.extend(
                learned
                    .precondition
                    .init
                    .iter()
                    .map(|it| it.name().to_owned()),
            );
        }
        let mut res = BTreeMap::new();
        for element in &self.problem.init {
            if let ast::InitKind::Assign(fluent, expr) = &element.kind {
                if let (true, Some(key), ast::NumExprKind::Number(number)) = (
                    functions.contains(&*fluent.function.key()),
                    apply::fluent_key(fluent),
                    &expr.kind,
                ) {
                    res.insert(key.to_string(), number.value);
                }
            }
        }
        for table in &self.attributes.actions {
            for constraint in &table.constraints {
                if let Some((path, Handle::Number(number))) = &constraint.handle {
                    let target = BoundTarget::DomainNumber {
                        action: table.action.clone(),
                        conjunct_idx: constraint.conjunct_idx,
                        side: match constraint.attribute_side {
                            crate::attributes::Side::Left => crate::attributes::Side::Right,
                            crate::attributes::Side::Right => crate::attributes::Side::Left,
                        },
                        path: path.clone(),
                    };
                    res.insert(target.store_name(), number.value);
                }
            }
        }
        res
    }

    /// The sensor-noise margin of a bound (rule "noise margin"): the
    /// config's `margin` of the attribute (0 by default, so noise-free the
    /// learners behave exactly as without the rule). It is not estimated
    /// from the data: the overlap of successes and failures along one
    /// attribute is as often a missing relationship as noise (in the
    /// collective fault a failure at -20 deg and a success at -22 deg are
    /// both right, at different distances), and treating it as noise
    /// would keep bounds that successes contradict.
    pub(super) fn noise_margin(&self, table: &ActionAttributes, attribute: AttributeIdx) -> f64 {
        self.config.margin_of(&table.attribute_names[attribute.0])
    }

    fn graph(&self, table: &ActionAttributes) -> Result<RelationshipGraph, AdkraError> {
        let mut graph = RelationshipGraph::new(table.attributes.len());
        let idx_of = |name: &str| {
            let name = normalise_attribute(name);
            table
                .attribute_names
                .iter()
                .position(|it| *it == name)
                .map(AttributeIdx)
        };
        for relationship in &self.config.relationships {
            if !relationship.action.eq_ignore_ascii_case(&table.action) {
                continue;
            }
            if let (Some(master), Some(slave)) =
                (idx_of(&relationship.master), idx_of(&relationship.slave))
            {
                graph.add(master, slave, RelationKind::MasterSlave);
            }
        }
        if let Some(ledger) = &self.ledger {
            for relationship in ledger.relationships_of(&table.action) {
                let kind = if relationship.kind == "linear" {
                    RelationKind::Linear
                } else {
                    RelationKind::MasterSlave
                };
                if let (Some(master), Some(slave)) =
                    (idx_of(&relationship.master), idx_of(&relationship.slave))
                {
                    graph.add(master, slave, kind);
                }
            }
        }
        Ok(graph)
    }
}

/// Attribute text as the tables write it: lower case, single spaces.
fn normalise_attribute(text: &str) -> String {
    let spaced = text.replace('(', " ( ").replace(')', " ) ");
    let tokens: Vec<String> = spaced
        .split_whitespace()
        .map(str::to_ascii_lowercase)
        .collect();
    let mut res = String::new();
    for (idx, token) in tokens.iter().enumerate() {
        let previous_open = idx > 0 && tokens[idx - 1] == "(";
        if idx > 0 && token != ")" && !previous_open {
            res.push(' ');
        }
        res.push_str(token);
    }
    res
}

fn anomaly_report(table: &ActionAttributes, anomaly: &Anomaly) -> AnomalyReport {
    AnomalyReport {
        attribute: table.attribute_names[anomaly.attribute.0].clone(),
        value: anomaly.value,
        partner: anomaly
            .partner
            .map(|(idx, value)| (table.attribute_names[idx.0].clone(), value)),
        score: anomaly.score,
        kind: anomaly.kind,
    }
}

fn spec_of(report: &RefinementReport, execution: Option<ExecutionId>) -> RefinementSpec {
    RefinementSpec {
        action: report.action.clone(),
        attribute: report.attribute.clone(),
        bound: report.bound.clone(),
        old_value: report.old_value,
        new_value: report.new_value,
        learned_value: report.learned_value,
        reason: report.reason.clone(),
        execution,
        fit: report
            .estimate
            .as_deref()
            .map(|it| crate::store::FitRecord {
                interval: it.interval,
                noise_sd: it.sd,
            }),
    }
}

fn learner_name(learner: LearnerKind) -> &'static str {
    match learner {
        LearnerKind::Paper => "paper",
        LearnerKind::Safe => "safe",
        LearnerKind::VersionSpace => "version-space",
        LearnerKind::Estimate => "estimate",
    }
}

fn describe_id(id: Option<ExecutionId>) -> String {
    id.map_or_else(|| "(unstored)".to_owned(), |it| it.to_string())
}
