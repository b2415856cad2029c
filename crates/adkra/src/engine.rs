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
//! The engine does no IO except through the optional [`ExperienceStore`]:
//! every KB version and refinement it makes is recorded there, each in one
//! transaction ([`ExperienceStore::apply_refinement`]), so a killed process
//! leaves either the old or the new version. It does not insert the
//! executions it is fed: they are the caller's (a refinement refers to its
//! failed execution by id, so that execution must be stored first, or have no
//! id).

use std::collections::{BTreeMap, BTreeSet};

use pddl_parse::ast::{self, CompOp};
use planner::validate::State;
use serde::Serialize;

use crate::apply::{self, BoundChange, Change, NewPrecondition};
use crate::attributes::{
    expr_text, fluent_names, ActionAttributes, AttributeIdx, BoundKind, BoundTarget,
    DomainAttributes, Grounding, Handle, ObservedFunctions,
};
use crate::config::{Config, LearnerKind};
use crate::detect::{self, Anomaly, AnomalyKind, DetectionInput};
use crate::error::AdkraError;
use crate::experience::{Execution, ExecutionId, FluentKey, KbVersionId, Outcome};
use crate::learn::{self, BoundProblem, LineFit};
use crate::rules::{RelationKind, RelationshipGraph};
use crate::store::{
    ExperienceStore, RefinementId, RefinementSpec, RefinementStatus, RelationshipSpec,
};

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
    pub partner: Option<(String, f64)>,
    /// Detector score.
    pub score: f64,
    /// Point or collective.
    pub kind: AnomalyKind,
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
    pub learned_value: f64,
    /// Temporary, confirmed or rejected.
    #[serde(serialize_with = "serialize_status")]
    pub status: RefinementStatus,
    /// Why.
    pub reason: String,
    /// The refinement's id in the store.
    pub refinement: Option<i64>,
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
    master: String,
    slave: String,
}

/// A temporary refinement waiting for a success of its action.
#[derive(Debug, Clone)]
struct Pending {
    report: RefinementReport,
    refinement_ids: Vec<RefinementId>,
    attribute: String,
    targets: Vec<BoundTarget>,
    learned: Option<Learned>,
    check: PendingCheck,
}

#[derive(Debug, Clone)]
enum PendingCheck {
    Bound {
        kind: BoundKind,
        bound: f64,
        resolution: f64,
    },
    Line {
        master: String,
        fit: LineFit,
    },
}

/// TD rows of one action and the attribute names they were computed for.
type CachedRows = (Vec<String>, Vec<Vec<Option<f64>>>);

/// The ADKRA engine over one domain and problem.
pub struct Adkra {
    original_domain: ast::Domain,
    original_problem: ast::Problem,
    domain: ast::Domain,
    problem: ast::Problem,
    config: Config,
    observed: ObservedFunctions,
    attributes: DomainAttributes,
    state: State,
    knowledge: Knowledge,
    confirmed: Knowledge,
    confirmed_version: Option<KbVersionId>,
    current_version: Option<KbVersionId>,
    successes: BTreeMap<String, Vec<Execution>>,
    /// Failure values refined on each bound, for the version space.
    bound_failures: BTreeMap<BoundTarget, Vec<f64>>,
    /// Collective failures per (action, master, slave).
    pair_failures: BTreeMap<(String, String, String), Vec<(f64, f64)>>,
    pending: Vec<Pending>,
    /// TD rows per action, with the attribute names they were computed for.
    td_cache: std::cell::RefCell<BTreeMap<String, CachedRows>>,
    /// Stored refinements that set each bound, for rejecting them later.
    refinements_of: BTreeMap<BoundTarget, Vec<RefinementId>>,
    reports: Vec<RefinementReport>,
    store: Option<ExperienceStore>,
}

impl Adkra {
    /// An engine starting from the input knowledge. With a store, the
    /// observed fluents recorded there count as observed, its relationships
    /// feed the refinement rules, and the input knowledge becomes a new
    /// (confirmed) KB version.
    pub fn new(
        domain: ast::Domain,
        problem: ast::Problem,
        config: Config,
        store: Option<ExperienceStore>,
    ) -> Result<Adkra, AdkraError> {
        let config = config.validated()?;
        let mut observed = ObservedFunctions::default();
        observed
            .0
            .extend(config.observed.iter().map(|it| it.to_ascii_lowercase()));
        if let Some(store) = &store {
            for execution in store.executions(&crate::store::ExecutionFilter::default())? {
                observed.extend_from_keys(execution.observed.keys());
            }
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
            state,
            knowledge: Knowledge::default(),
            confirmed: Knowledge::default(),
            confirmed_version: None,
            current_version: None,
            successes: BTreeMap::new(),
            bound_failures: BTreeMap::new(),
            pair_failures: BTreeMap::new(),
            pending: Vec::new(),
            td_cache: Default::default(),
            refinements_of: BTreeMap::new(),
            reports: Vec::new(),
            store,
        };
        let bounds = engine.kb_bounds();
        let note = format!(
            "input knowledge: domain {}, problem {}",
            engine.domain.name.text, engine.problem.name.text
        );
        if let Some(store) = &mut engine.store {
            let parent = store.latest_kb_version()?.map(|it| it.id);
            let id = store.create_kb_version(parent, &bounds, &note)?;
            engine.confirmed_version = Some(id);
            engine.current_version = Some(id);
        }
        Ok(engine)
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

    /// The store, if any.
    pub fn store(&self) -> Option<&ExperienceStore> {
        self.store.as_ref()
    }

    /// Gives the store back.
    pub fn into_store(self) -> Option<ExperienceStore> {
        self.store
    }

    /// The store's current KB version.
    pub fn kb_version(&self) -> Option<KbVersionId> {
        self.current_version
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

    /// Algorithm 1, one step.
    pub fn observe(&mut self, execution: &Execution) -> Result<Vec<Event>, AdkraError> {
        let action = self.check_execution(execution)?;
        let id = execution.id.map(|it| it.0);
        let mut events = Vec::new();
        match execution.outcome {
            Outcome::FailedUnknown => events.push(Event::Ignored {
                execution: id,
                reason: "the outcome is unknown".into(),
            }),
            Outcome::Succeeded => {
                self.successes
                    .entry(action.clone())
                    .or_default()
                    .push(execution.clone());
                events.push(Event::TrainingData {
                    execution: id,
                    action: action.clone(),
                });
                self.validate_pending(&action, execution, &mut events)?;
                self.drop_contradicted(&action, execution, &mut events)?;
            }
            Outcome::Failed => self.on_failure(&action, execution, &mut events)?,
        }
        Ok(events)
    }

    fn check_execution(&mut self, execution: &Execution) -> Result<String, AdkraError> {
        let action = execution.action.to_ascii_lowercase();
        let table = self
            .attributes
            .action(&action)
            .ok_or_else(|| AdkraError::UnknownAction {
                action: action.clone(),
            })?;
        Grounding::new(table, &execution.args)?;
        let mut new_names = false;
        for key in execution.observed.keys() {
            let declaration = self
                .domain
                .functions
                .iter()
                .find(|it| it.skeleton.name.is(key.name()))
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

    /// The TD rows of an action over its current attributes. Rows are
    /// cached and only computed for new successes, unless the attributes
    /// changed; refining a bound does not change an attribute's value.
    fn td_rows(&self, table: &ActionAttributes) -> Vec<Vec<Option<f64>>> {
        let successes = self
            .successes
            .get(&table.action)
            .map_or(&[][..], Vec::as_slice);
        let mut cache = self.td_cache.borrow_mut();
        let entry = cache
            .entry(table.action.clone())
            .or_insert_with(|| (table.attribute_names.clone(), Vec::new()));
        if entry.0 != table.attribute_names {
            *entry = (table.attribute_names.clone(), Vec::new());
        }
        for success in &successes[entry.1.len()..] {
            entry.1.push(self.values(table, success));
        }
        entry.1.clone()
    }

    fn execution_state(&self, execution: &Execution) -> State {
        let mut state = self.state.clone();
        for (key, value) in &execution.observed {
            let args: Vec<&str> = key.args().iter().map(String::as_str).collect();
            state.set_value(
                planner::validate::GroundAtom::new(key.name(), &args),
                *value,
            );
        }
        state
    }

    fn on_failure(
        &mut self,
        action: &str,
        execution: &Execution,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let id = execution.id.map(|it| it.0);
        let table = self.attributes.action(action).expect("checked").clone();
        let td_rows = self.td_rows(&table);
        if td_rows.is_empty() {
            events.push(Event::NotRefined {
                execution: id,
                action: action.to_owned(),
                reason: format!(
                    "no successful execution of `{action}` yet: the training data is empty"
                ),
            });
            return Ok(());
        }
        let failed = self.values(&table, execution);
        let resolution: Vec<f64> = table
            .attribute_names
            .iter()
            .map(|it| self.config.resolution_of(it))
            .collect();
        let input = DetectionInput {
            td_rows: &td_rows,
            failed: &failed,
            resolution: &resolution,
        };
        let anomalies = detect::detector(&self.config).detect(&input);
        events.push(Event::Detected {
            execution: id,
            action: action.to_owned(),
            anomalies: anomalies
                .iter()
                .map(|it| anomaly_report(&table, it))
                .collect(),
        });
        if anomalies.is_empty() {
            events.push(Event::NotRefined {
                execution: id,
                action: action.to_owned(),
                reason: "no anomaly".into(),
            });
            return Ok(());
        }
        let graph = self.graph(&table)?;
        let grounding = Grounding::new(&table, &execution.args)?;
        let state = self.execution_state(execution);
        let ranked = graph.rank(&anomalies, |anomaly| match anomaly.kind {
            AnomalyKind::Collective => true,
            AnomalyKind::Point => self
                .point_target(&table, &grounding, &state, &input, anomaly)
                .is_some(),
        });
        let Some(chosen) = ranked.first().copied().cloned() else {
            events.push(Event::NotRefined {
                execution: id,
                action: action.to_owned(),
                reason: "no anomalous attribute has a bound on the side of its outlier".into(),
            });
            return Ok(());
        };
        match chosen.kind {
            AnomalyKind::Point => {
                let (constraint_idx, kind, ground) = self
                    .point_target(&table, &grounding, &state, &input, &chosen)
                    .expect("ranked as refinable");
                self.refine_point(
                    &table,
                    execution,
                    &input,
                    &chosen,
                    constraint_idx,
                    kind,
                    ground,
                    events,
                )
            }
            AnomalyKind::Collective => {
                let (partner, partner_value) = chosen.partner.expect("collective has a partner");
                let (master, slave) = graph.orient(chosen.attribute, partner);
                let value_of = |idx: AttributeIdx| {
                    if idx == chosen.attribute {
                        chosen.value
                    } else {
                        partner_value
                    }
                };
                self.refine_pair(
                    &table,
                    execution,
                    &td_rows,
                    (master, value_of(master)),
                    (slave, value_of(slave)),
                    chosen.score,
                    events,
                )
            }
        }
    }

    /// For a point anomaly: the tightest constraint on the outlier's side,
    /// with a groundable bound.
    fn point_target(
        &self,
        table: &ActionAttributes,
        grounding: &Grounding,
        state: &State,
        input: &DetectionInput<'_>,
        anomaly: &Anomaly,
    ) -> Option<(usize, BoundKind, crate::attributes::GroundBound)> {
        let column = input.column(anomaly.attribute);
        let nearest = learn::nearest_neighbour(&column, anomaly.value)?;
        let upper = if anomaly.value > nearest {
            true
        } else if anomaly.value < nearest {
            false
        } else {
            return None;
        };
        let mut best: Option<(usize, BoundKind, crate::attributes::GroundBound)> = None;
        for (idx, constraint) in table.constraints.iter().enumerate() {
            if constraint.attribute != anomaly.attribute {
                continue;
            }
            let kind = constraint.kind();
            let matches = match kind {
                BoundKind::Upper { .. } => upper,
                BoundKind::Lower { .. } => !upper,
                BoundKind::Equal => false,
            };
            if !matches {
                continue;
            }
            let Some(ground) = constraint.ground_bound(&table.action, grounding, state) else {
                continue;
            };
            let tighter = match &best {
                None => true,
                Some((_, _, it)) => {
                    if upper {
                        ground.bound_value < it.bound_value
                    } else {
                        ground.bound_value > it.bound_value
                    }
                }
            };
            if tighter {
                best = Some((idx, kind, ground));
            }
        }
        best
    }

    #[allow(clippy::too_many_arguments)]
    fn refine_point(
        &mut self,
        table: &ActionAttributes,
        execution: &Execution,
        input: &DetectionInput<'_>,
        anomaly: &Anomaly,
        constraint_idx: usize,
        kind: BoundKind,
        ground: crate::attributes::GroundBound,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let constraint = &table.constraints[constraint_idx];
        let attribute = table.attribute_names[anomaly.attribute.0].clone();
        let column = input.column(anomaly.attribute);
        let earlier = self
            .bound_failures
            .get(&ground.target)
            .cloned()
            .unwrap_or_default();
        let problem = BoundProblem {
            kind,
            outlier: anomaly.value,
            td: &column,
            earlier_failures: &earlier,
            learning_rate: self.config.learning_rate_of(&attribute),
            resolution: self.config.resolution_of(&attribute),
            margin: self.config.margin_of(&attribute),
        };
        let learner = self.config.learner;
        let Some(learned) = learn::learn(learner, &problem) else {
            events.push(Event::NotRefined {
                execution: execution.id.map(|it| it.0),
                action: table.action.clone(),
                reason: format!("the outlier of `{attribute}` equals its nearest success"),
            });
            return Ok(());
        };
        self.bound_failures
            .entry(ground.target.clone())
            .or_default()
            .push(anomaly.value);
        if !kind.admits(anomaly.value, ground.bound_value) {
            events.push(Event::NotRefined {
                execution: execution.id.map(|it| it.0),
                action: table.action.clone(),
                reason: format!(
                    "the current bound {} = {} already excludes the outlier {} of `{attribute}`",
                    ground.target, ground.bound_value, anomaly.value
                ),
            });
            return Ok(());
        }
        let new_handle = ground.handle_value + (learned.value - ground.bound_value);
        let mut report = RefinementReport {
            execution: execution.id.map(|it| it.0),
            action: table.action.clone(),
            args: execution.args.clone(),
            attribute: attribute.clone(),
            value: anomaly.value,
            kind: AnomalyKind::Point,
            constraint: constraint.describe(&attribute),
            bound: ground.target.store_name(),
            old_value: Some(ground.handle_value),
            new_value: new_handle,
            learned_value: learned.value,
            status: RefinementStatus::Temporary,
            reason: format!(
                "{} learner: outlier {} of `{attribute}`, nearest success {}",
                learner_name(learner),
                anomaly.value,
                learned.nearest
            ),
            refinement: None,
        };
        let spec = spec_of(&report, execution.id);
        match learn::accept(learner, &problem, learned.value) {
            Err(rejection) => {
                report.status = RefinementStatus::Rejected;
                report.reason = format!("{}; rejected: {}", report.reason, rejection.as_str());
                if let Some(store) = &mut self.store {
                    let mut spec = spec;
                    spec.reason = report.reason.clone();
                    report.refinement = Some(
                        store
                            .record_refinement(&spec, RefinementStatus::Rejected)?
                            .0,
                    );
                }
                self.reports.push(report.clone());
                events.push(Event::Refinement(report));
                self.revert(events)?;
            }
            Ok(()) => {
                let mut ids = Vec::new();
                if let (Some(store), Some(parent)) = (&mut self.store, self.current_version) {
                    let applied = store.apply_refinement(
                        parent,
                        &spec,
                        &format!("refine {} of {}", report.bound, report.action),
                    )?;
                    self.current_version = Some(applied.kb_version);
                    report.refinement = Some(applied.refinement.0);
                    ids.push(applied.refinement);
                    self.refinements_of
                        .entry(ground.target.clone())
                        .or_default()
                        .push(applied.refinement);
                }
                self.knowledge
                    .bounds
                    .insert(ground.target.clone(), new_handle);
                self.rebuild()?;
                self.pending.push(Pending {
                    report: report.clone(),
                    refinement_ids: ids,
                    attribute,
                    targets: vec![ground.target.clone()],
                    learned: None,
                    check: PendingCheck::Bound {
                        kind,
                        bound: learned.value,
                        resolution: problem.resolution,
                    },
                });
                self.reports.push(report.clone());
                events.push(Event::Refinement(report));
            }
        }
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    fn refine_pair(
        &mut self,
        table: &ActionAttributes,
        execution: &Execution,
        td_rows: &[Vec<Option<f64>>],
        (master, master_value): (AttributeIdx, f64),
        (slave, slave_value): (AttributeIdx, f64),
        score: f64,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let master_name = table.attribute_names[master.0].clone();
        let slave_name = table.attribute_names[slave.0].clone();
        let successes: Vec<(f64, f64)> = td_rows
            .iter()
            .filter_map(|row| Some((row[master.0]?, row[slave.0]?)))
            .collect();
        let key = (
            table.action.clone(),
            master_name.clone(),
            slave_name.clone(),
        );
        let failures = self.pair_failures.get(&key).cloned().unwrap_or_default();
        self.pair_failures
            .entry(key)
            .or_default()
            .push((master_value, slave_value));
        let Some(mut fit) = learn::fit_line(&successes, &failures, (master_value, slave_value))
        else {
            events.push(Event::NotRefined {
                execution: execution.id.map(|it| it.0),
                action: table.action.clone(),
                reason: format!(
                    "no line separates the successes of `{slave_name}` against `{master_name}` from this failure"
                ),
            });
            return Ok(());
        };
        // The sensed values' resolution bounds how finely a coefficient means anything.
        fit.c0 = round_to(fit.c0, 1e-6);
        fit.c1 = round_to(fit.c1, 1e-6);
        let existing = self
            .knowledge
            .learned
            .iter()
            .find(|it| {
                it.master == master_name
                    && it.slave == slave_name
                    && it.precondition.action == table.action
            })
            .cloned();
        let grounding = Grounding::new(table, &execution.args)?;
        let precondition = match &existing {
            Some(learned) => learned.precondition.clone(),
            None => self.new_precondition(table, &grounding, master, slave, fit.lower),
        };
        let (Some(c0_key), Some(c1_key)) = (
            grounding.ground_fluent(&precondition.c0),
            grounding.ground_fluent(&precondition.c1),
        ) else {
            return Ok(());
        };
        let old_c0 = self
            .knowledge
            .bounds
            .get(&BoundTarget::InitFluent(c0_key.clone()))
            .copied();
        let old_c1 = self
            .knowledge
            .bounds
            .get(&BoundTarget::InitFluent(c1_key.clone()))
            .copied();
        let op = if fit.lower { CompOp::Gt } else { CompOp::Lt };
        let constraint = format!(
            "{slave_name} {} {}",
            op.symbol(),
            expr_text(&precondition.bound())
        );
        let reason = format!(
            "collective anomaly ({master_name} = {master_value}, {slave_name} = {slave_value}, score {score:.3}): \
             learned {slave_name} {} {} + {} * {master_name}",
            op.symbol(),
            fit.c0,
            fit.c1
        );
        let make_report = |bound: &FluentKey, old: Option<f64>, new: f64| RefinementReport {
            execution: execution.id.map(|it| it.0),
            action: table.action.clone(),
            args: execution.args.clone(),
            attribute: slave_name.clone(),
            value: slave_value,
            kind: AnomalyKind::Collective,
            constraint: constraint.clone(),
            bound: bound.to_string(),
            old_value: old,
            new_value: new,
            learned_value: new,
            status: RefinementStatus::Temporary,
            reason: reason.clone(),
            refinement: None,
        };
        let mut reports = vec![
            make_report(&c0_key, old_c0, fit.c0),
            make_report(&c1_key, old_c1, fit.c1),
        ];
        if existing.is_some() && old_c0 == Some(fit.c0) && old_c1 == Some(fit.c1) {
            events.push(Event::NotRefined {
                execution: execution.id.map(|it| it.0),
                action: table.action.clone(),
                reason: "the learned relationship already excludes this failure".into(),
            });
            return Ok(());
        }
        let mut ids = Vec::new();
        if let (Some(store), Some(parent)) = (&mut self.store, self.current_version) {
            let specs: Vec<RefinementSpec> =
                reports.iter().map(|it| spec_of(it, execution.id)).collect();
            let applied = store.apply_refinements(
                parent,
                &specs,
                &format!(
                    "learned relationship {slave_name} / {master_name} of {}",
                    table.action
                ),
            )?;
            for (report, applied) in reports.iter_mut().zip(&applied) {
                report.refinement = Some(applied.refinement.0);
                ids.push(applied.refinement);
                self.current_version = Some(applied.kb_version);
            }
            if existing.is_none() {
                let spec = RelationshipSpec {
                    action: table.action.clone(),
                    master: master_name.clone(),
                    slave: slave_name.clone(),
                    kind: "linear".into(),
                    params: serde_json::json!({ "c0": c0_key.to_string(), "c1": c1_key.to_string() }),
                };
                match store.add_relationship(&spec) {
                    Ok(_) | Err(crate::store::StoreError::DuplicateRelationship { .. }) => {}
                    Err(err) => return Err(err.into()),
                }
            }
        }
        if existing.is_none() {
            self.knowledge.learned.push(Learned {
                precondition,
                master: master_name.clone(),
                slave: slave_name.clone(),
            });
        }
        let targets = vec![
            BoundTarget::InitFluent(c0_key),
            BoundTarget::InitFluent(c1_key),
        ];
        self.knowledge.bounds.insert(targets[0].clone(), fit.c0);
        self.knowledge.bounds.insert(targets[1].clone(), fit.c1);
        self.rebuild()?;
        let learned = self
            .knowledge
            .learned
            .iter()
            .find(|it| it.master == master_name && it.slave == slave_name)
            .cloned();
        self.pending.push(Pending {
            report: reports[0].clone(),
            refinement_ids: ids,
            attribute: slave_name,
            targets,
            learned,
            check: PendingCheck::Line {
                master: master_name,
                fit,
            },
        });
        for report in reports {
            self.reports.push(report.clone());
            events.push(Event::Refinement(report));
        }
        Ok(())
    }

    /// The learned precondition for a pair: coefficient fluents named
    /// `<action>_<slave function>_c0/c1`, with the parameters of the slave's
    /// existing bound fluent on the same side (none if it has none).
    fn new_precondition(
        &self,
        table: &ActionAttributes,
        grounding: &Grounding,
        master: AttributeIdx,
        slave: AttributeIdx,
        lower: bool,
    ) -> NewPrecondition {
        let slave_expr = table.attributes[slave.0].clone();
        let slave_function = fluent_names(&slave_expr)
            .into_iter()
            .next()
            .unwrap_or_else(|| "attribute".into());
        let params: Vec<ast::Term> = table
            .constraints
            .iter()
            .filter(|it| it.attribute == slave)
            .filter(|it| {
                matches!(
                    (it.kind(), lower),
                    (BoundKind::Lower { .. }, true) | (BoundKind::Upper { .. }, false)
                )
            })
            .find_map(|it| match &it.handle {
                Some((_, Handle::Fluent(fluent))) => Some(fluent.args.clone()),
                _ => None,
            })
            .unwrap_or_default();
        let typed: Vec<(String, String)> = params
            .iter()
            .filter_map(|term| {
                let key = term.name().key();
                let idx = table.params.iter().position(|it| *it == key)?;
                Some((key, table.param_types[idx].clone()))
            })
            .collect();
        let unique = |suffix: &str| {
            let mut name = format!("{}_{slave_function}_{suffix}", table.action);
            while self
                .domain
                .functions
                .iter()
                .any(|it| it.skeleton.name.is(&name))
            {
                name.push('_');
            }
            name
        };
        let (c0_name, c1_name) = (unique("c0"), unique("c1"));
        let term = |name: &str| ast::FluentTerm {
            function: ast::Name::synthetic(name),
            args: params.clone(),
            span: pddl_parse::Span::SYNTHETIC,
        };
        let c0 = term(&c0_name);
        let c1 = term(&c1_name);
        let init = [&c0, &c1]
            .into_iter()
            .filter_map(|it| grounding.ground_fluent(it))
            .collect();
        NewPrecondition {
            action: table.action.clone(),
            op: if lower { CompOp::Gt } else { CompOp::Lt },
            slave: slave_expr,
            master: table.attributes[master.0].clone(),
            c0,
            c1,
            functions: vec![(c0_name, typed.clone()), (c1_name, typed)],
            init,
        }
    }

    /// On a success: confirm the temporary refinements of this action whose
    /// refined constraint admits the success, reject (and revert) the ones it
    /// contradicts.
    fn validate_pending(
        &mut self,
        action: &str,
        execution: &Execution,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let table = self.attributes.action(action).expect("checked").clone();
        let values = self.values(&table, execution);
        let value_of = |name: &str| {
            table
                .attribute_names
                .iter()
                .position(|it| it == name)
                .and_then(|idx| values[idx])
        };
        let mut contradicted = false;
        let mut idx = 0;
        while idx < self.pending.len() {
            if self.pending[idx].report.action != action {
                idx += 1;
                continue;
            }
            let pending = &self.pending[idx];
            let Some(value) = value_of(&pending.attribute) else {
                idx += 1;
                continue;
            };
            let admitted = match &pending.check {
                PendingCheck::Bound {
                    kind,
                    bound,
                    resolution,
                } => match kind {
                    BoundKind::Upper { .. } => value <= bound + resolution,
                    BoundKind::Lower { .. } => value >= bound - resolution,
                    BoundKind::Equal => true,
                },
                PendingCheck::Line { master, fit } => match value_of(master) {
                    Some(master_value) => fit.admits(master_value, value),
                    None => {
                        idx += 1;
                        continue;
                    }
                },
            };
            let pending = self.pending.remove(idx);
            let status = if admitted {
                RefinementStatus::Confirmed
            } else {
                contradicted = true;
                RefinementStatus::Rejected
            };
            if let Some(store) = &mut self.store {
                for id in &pending.refinement_ids {
                    store.set_refinement_status(*id, status)?;
                }
            }
            let mut report = pending.report.clone();
            report.status = status;
            report.reason = if admitted {
                format!(
                    "confirmed by the success of execution {}",
                    describe_id(execution.id)
                )
            } else {
                format!(
                    "rejected: execution {} succeeded with `{}` = {value}, outside the refined bound",
                    describe_id(execution.id),
                    pending.attribute
                )
            };
            if admitted {
                self.confirm(&pending);
            }
            self.reports.push(report.clone());
            events.push(Event::Refinement(report));
        }
        if contradicted {
            self.revert(events)?;
        }
        Ok(())
    }

    /// A success that a refined bound excludes (by more than the resolution)
    /// shows the refinement went too far, even a confirmed one (experience
    /// recorded under other knowledge arrives in any order): the bound goes
    /// back to its input value, its refinements are rejected, and the result
    /// is stored as a new confirmed KB version. Learned coefficients are left
    /// alone: the line was fitted with a margin from all successes then known.
    fn drop_contradicted(
        &mut self,
        action: &str,
        execution: &Execution,
        events: &mut Vec<Event>,
    ) -> Result<(), AdkraError> {
        let table = self.attributes.action(action).expect("checked").clone();
        let values = self.values(&table, execution);
        let grounding = Grounding::new(&table, &execution.args)?;
        let state = self.execution_state(execution);
        let learned_targets: BTreeSet<BoundTarget> = self
            .knowledge
            .learned
            .iter()
            .flat_map(|it| {
                it.precondition
                    .init
                    .iter()
                    .cloned()
                    .map(BoundTarget::InitFluent)
            })
            .collect();
        let mut dropped = Vec::new();
        for constraint in &table.constraints {
            let Some(value) = values[constraint.attribute.0] else {
                continue;
            };
            let Some(ground) = constraint.ground_bound(&table.action, &grounding, &state) else {
                continue;
            };
            if !self.knowledge.bounds.contains_key(&ground.target)
                || learned_targets.contains(&ground.target)
            {
                continue;
            }
            let attribute = &table.attribute_names[constraint.attribute.0];
            let resolution = self.config.resolution_of(attribute);
            let excluded = match constraint.kind() {
                BoundKind::Upper { .. } => value > ground.bound_value + resolution,
                BoundKind::Lower { .. } => value < ground.bound_value - resolution,
                BoundKind::Equal => false,
            };
            if excluded {
                dropped.push((
                    ground,
                    value,
                    attribute.clone(),
                    constraint.describe(attribute),
                ));
            }
        }
        if dropped.is_empty() {
            return Ok(());
        }
        for (ground, value, attribute, constraint) in dropped {
            let Some(input_value) = apply::bound_value(
                &self.original_domain,
                &self.original_problem,
                &ground.target,
            ) else {
                continue;
            };
            self.knowledge.bounds.remove(&ground.target);
            self.confirmed.bounds.remove(&ground.target);
            self.pending
                .retain(|it| !it.targets.contains(&ground.target));
            let ids = self
                .refinements_of
                .remove(&ground.target)
                .unwrap_or_default();
            if let Some(store) = &mut self.store {
                for id in &ids {
                    store.set_refinement_status(*id, RefinementStatus::Rejected)?;
                }
            }
            let report = RefinementReport {
                execution: execution.id.map(|it| it.0),
                action: table.action.clone(),
                args: execution.args.clone(),
                attribute: attribute.clone(),
                value,
                kind: AnomalyKind::Point,
                constraint,
                bound: ground.target.store_name(),
                old_value: Some(ground.handle_value),
                new_value: input_value,
                learned_value: input_value,
                status: RefinementStatus::Rejected,
                reason: format!(
                    "contradicted by the success of execution {} with `{attribute}` = {value}: back to the input value",
                    describe_id(execution.id)
                ),
                refinement: ids.last().map(|it| it.0),
            };
            self.reports.push(report.clone());
            events.push(Event::Refinement(report));
        }
        self.rebuild()?;
        let bounds = self.kb_bounds();
        if let Some(store) = &mut self.store {
            let id = store.create_kb_version(
                self.current_version,
                &bounds,
                "refined bounds contradicted by a success, back to their input values",
            )?;
            self.current_version = Some(id);
            if self.pending.is_empty() {
                self.confirmed_version = Some(id);
            }
        }
        Ok(())
    }

    /// Adds a confirmed refinement's change to the confirmed knowledge.
    fn confirm(&mut self, pending: &Pending) {
        if let Some(learned) = &pending.learned {
            if !self.confirmed.learned.contains(learned) {
                self.confirmed.learned.push(learned.clone());
            }
        }
        for target in &pending.targets {
            if let Some(value) = self.knowledge.bounds.get(target) {
                self.confirmed.bounds.insert(target.clone(), *value);
            }
        }
        if self.pending.is_empty() && self.confirmed == self.knowledge {
            self.confirmed_version = self.current_version;
        }
    }

    /// Algorithm 4's revert: back to the last confirmed knowledge.
    fn revert(&mut self, events: &mut Vec<Event>) -> Result<(), AdkraError> {
        // Temporary refinements made after the confirmed knowledge go with it.
        for pending in std::mem::take(&mut self.pending) {
            if let Some(store) = &mut self.store {
                for id in &pending.refinement_ids {
                    store.set_refinement_status(*id, RefinementStatus::Rejected)?;
                }
            }
            let mut report = pending.report;
            report.status = RefinementStatus::Rejected;
            report.reason = "rejected: reverted to the last confirmed knowledge".into();
            self.reports.push(report.clone());
            events.push(Event::Refinement(report));
        }
        if self.knowledge == self.confirmed && self.current_version == self.confirmed_version {
            return Ok(());
        }
        self.knowledge = self.confirmed.clone();
        self.rebuild()?;
        let mut kb_version = None;
        let bounds = self.kb_bounds();
        if let Some(store) = &mut self.store {
            // The confirmed knowledge is a stored version unless confirmations
            // arrived out of order; then it is stored as a new version.
            let stored = match self.confirmed_version {
                Some(confirmed) if store.kb_version(confirmed)?.bounds == bounds => Some(confirmed),
                _ => None,
            };
            let id = match stored {
                Some(confirmed) => store.revert_to(confirmed)?,
                None => store.create_kb_version(
                    self.current_version,
                    &bounds,
                    "revert to the last confirmed knowledge",
                )?,
            };
            self.current_version = Some(id);
            self.confirmed_version = Some(id);
            kb_version = Some(id.0);
        }
        events.push(Event::Reverted { kb_version });
        Ok(())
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
                    functions.contains(&fluent.function.key()),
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
        if let Some(store) = &self.store {
            for relationship in store.relationships(Some(&table.action))? {
                let kind = if relationship.spec.kind == "linear" {
                    RelationKind::Linear
                } else {
                    RelationKind::MasterSlave
                };
                if let (Some(master), Some(slave)) = (
                    idx_of(&relationship.spec.master),
                    idx_of(&relationship.spec.slave),
                ) {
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
    }
}

fn learner_name(learner: LearnerKind) -> &'static str {
    match learner {
        LearnerKind::Paper => "paper",
        LearnerKind::Safe => "safe",
        LearnerKind::VersionSpace => "version-space",
    }
}

fn describe_id(id: Option<ExecutionId>) -> String {
    id.map_or_else(|| "(unstored)".to_owned(), |it| it.to_string())
}

/// Rounds to six decimals, printed the shortest way.
fn round_to(value: f64, _step: f64) -> f64 {
    format!("{value:.6}").parse().unwrap_or(value)
}
