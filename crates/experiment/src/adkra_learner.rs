//! ADKRA's engine ([`adkra::Adkra`], Algorithm 1) as the experiment's
//! [`Learner`].

use adkra::experience::{Execution, ExecutionId};
use adkra::metrics::{found_per_failure, Found};
use adkra::store::ExperienceStore;
use adkra::{Adkra, Event};
use nao_exec::exec::{ExecError, Learning};
use pddl_parse::{Domain, Problem};

use crate::learner::CatchUp;
use crate::{ExperimentError, Learner};

/// The engine, fed one execution at a time, and the store it commits to.
pub struct AdkraLearner {
    engine: Adkra,
    store: Option<ExperienceStore>,
    /// The newest execution the engine has taken in (its own or, in a
    /// fleet, another robot's): where [`Learner::catch_up`] reads on.
    seen: Option<ExecutionId>,
}

impl AdkraLearner {
    /// An engine over `domain` and `problem`; with a store, it records its
    /// KB versions and refinements there (the executions are the
    /// executor's to insert, through its own connection).
    pub fn new(
        domain: Domain,
        problem: Problem,
        config: adkra::Config,
        store: Option<ExperienceStore>,
    ) -> Result<AdkraLearner, ExperimentError> {
        let model = |error: adkra::AdkraError| ExperimentError::Model(format!("ADKRA: {error}"));
        let Some(store) = store else {
            let engine = Adkra::new(domain, problem, config).map_err(model)?;
            return Ok(AdkraLearner {
                engine,
                store: None,
                seen: None,
            });
        };
        let snapshot = store.snapshot().map_err(|error| model(error.into()))?;
        AdkraLearner::over_snapshot(domain, problem, config, store, snapshot, true)
    }

    /// One robot's engine of a fleet sharing `store`: every engine starts
    /// from the same `snapshot` (taken before any of them wrote), and only
    /// the first (`writes_start`) commits the start's writes (the input
    /// knowledge as the first KB version), which every engine computes
    /// alike. From then on the engines are replicas of one engine over the
    /// store's executions, in id order ([`Learner::catch_up`]).
    pub fn over_snapshot(
        domain: Domain,
        problem: Problem,
        config: adkra::Config,
        mut store: ExperienceStore,
        snapshot: adkra::store::StoreSnapshot,
        writes_start: bool,
    ) -> Result<AdkraLearner, ExperimentError> {
        let model = |error: adkra::AdkraError| ExperimentError::Model(format!("ADKRA: {error}"));
        let (engine, start) =
            Adkra::over_store(domain, problem, config, snapshot).map_err(model)?;
        if writes_start {
            store.commit(&start).map_err(|error| model(error.into()))?;
        }
        Ok(AdkraLearner {
            engine,
            store: Some(store),
            seen: None,
        })
    }

    fn saw(&mut self, execution: &Execution) {
        self.seen = self.seen.max(execution.id);
    }

    /// The engine.
    pub fn engine(&self) -> &Adkra {
        &self.engine
    }
}

impl Learner for AdkraLearner {
    fn domain(&self) -> &Domain {
        self.engine.domain()
    }

    fn problem(&self) -> &Problem {
        self.engine.problem()
    }

    fn observe(&mut self, execution: &Execution) -> Result<Learning, ExecError> {
        let step = self
            .engine
            .observe(execution)
            .map_err(|error| ExecError::Refine(error.to_string()))?;
        if let Some(store) = &mut self.store {
            store
                .commit(&step.ops)
                .map_err(|error| ExecError::Refine(error.to_string()))?;
        }
        self.saw(execution);
        Ok(learning_of(&step.events))
    }

    fn set_noise_margins(&mut self, margins: &[(String, f64)]) -> Result<(), ExecError> {
        for (function, margin) in margins {
            self.engine
                .set_margin(function, *margin)
                .map_err(|error| ExecError::Refine(error.to_string()))?;
        }
        Ok(())
    }

    fn set_sensor_noise(&mut self, margins: &[(String, f64)]) -> Result<(), ExecError> {
        for (function, margin) in margins {
            self.engine
                .set_sensor_noise(function, *margin)
                .map_err(|error| ExecError::Refine(error.to_string()))?;
        }
        Ok(())
    }

    fn probe_knowledge(&self, risk: f64) -> Option<(Domain, Problem)> {
        self.engine.probe_knowledge(risk)
    }

    fn preferred_knowledge(&self) -> Option<(Domain, Problem)> {
        self.engine.preferred_knowledge(adkra::PREFERRED_RISK)
    }

    fn probe_risk(&self, step: &Execution) -> (f64, f64) {
        self.engine.probe_risk(step)
    }

    fn intervals(&self) -> std::collections::BTreeMap<String, (f64, f64)> {
        self.engine.intervals()
    }

    fn record(&mut self, execution: &Execution) -> Result<(), ExecError> {
        self.engine
            .record(execution)
            .map_err(|error| ExecError::Refine(error.to_string()))?;
        self.saw(execution);
        Ok(())
    }

    /// Replays the other robots' new executions. Their writer committed
    /// each step's writes already; this engine, in the state the writer was
    /// in, decides the same step, so its writes are dropped, not stored
    /// twice. That the replay agrees is checked, not assumed: afterwards
    /// the engine's KB version and bounds must be the store's newest.
    fn catch_up(&mut self, how: CatchUp) -> Result<usize, ExecError> {
        let refine = |error: String| ExecError::Refine(error);
        let Some(store) = &self.store else {
            return Ok(0);
        };
        let news = store
            .executions_after(self.seen)
            .map_err(|error| refine(error.to_string()))?;
        for execution in &news {
            match how {
                CatchUp::Observe => {
                    self.engine
                        .observe(execution)
                        .map_err(|error| refine(error.to_string()))?;
                }
                CatchUp::Record => {
                    self.engine
                        .record(execution)
                        .map_err(|error| refine(error.to_string()))?;
                }
                CatchUp::Skip => {}
            }
            self.seen = self.seen.max(execution.id);
        }
        if !news.is_empty() {
            self.check_agrees_with_store()?;
        }
        Ok(news.len())
    }
}

impl AdkraLearner {
    /// A replica whose knowledge is not the store's newest has decided a
    /// step differently from the robot that stored it: going on would
    /// learn from a history no robot had.
    fn check_agrees_with_store(&self) -> Result<(), ExecError> {
        let Some(store) = &self.store else {
            return Ok(());
        };
        let latest = store
            .latest_kb_version()
            .map_err(|error| ExecError::Refine(error.to_string()))?;
        let ours = self.engine.kb_version();
        let agrees = match &latest {
            Some(version) => Some(version.id) == ours && version.bounds == self.engine.kb_bounds(),
            None => ours.is_none(),
        };
        if agrees {
            return Ok(());
        }
        Err(ExecError::Refine(format!(
            "fleet: this robot's engine is at KB version {}, the store's newest is {}; \
             the engines replaying the store disagree (was the store written by \
             something outside the fleet?)",
            ours.map_or_else(|| "none".to_owned(), |it| it.0.to_string()),
            latest.map_or_else(|| "none".to_owned(), |it| it.id.0.to_string()),
        )))
    }
}

/// What the engine's events for one execution say, as the executor
/// reports it: the attributes blamed for a failure, and whether the
/// knowledge changed.
pub fn learning_of(events: &[Event]) -> Learning {
    let blamed = found_per_failure(events, Found::Detected)
        .into_iter()
        .flat_map(|(_, attributes)| attributes)
        .collect();
    let changed = events
        .iter()
        .any(|event| matches!(event, Event::Refinement(_) | Event::Reverted { .. }));
    let notes = events
        .iter()
        .map(|event| serde_json::to_string(event).unwrap_or_default())
        .collect();
    Learning {
        blamed,
        changed,
        notes,
    }
}
