//! ADKRA's engine ([`adkra::Adkra`], Algorithm 1) as the experiment's
//! [`Learner`].

use adkra::experience::Execution;
use adkra::metrics::{found_per_failure, Found};
use adkra::store::ExperienceStore;
use adkra::{Adkra, Event};
use nao_exec::exec::{ExecError, Learning};
use pddl_parse::{Domain, Problem};

use crate::{ExperimentError, Learner};

/// The engine, fed one execution at a time, and the store it commits to.
pub struct AdkraLearner {
    engine: Adkra,
    store: Option<ExperienceStore>,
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
        let Some(mut store) = store else {
            let engine = Adkra::new(domain, problem, config).map_err(model)?;
            return Ok(AdkraLearner {
                engine,
                store: None,
            });
        };
        let snapshot = store.snapshot().map_err(|error| model(error.into()))?;
        let (engine, start) =
            Adkra::over_store(domain, problem, config, snapshot).map_err(model)?;
        store.commit(&start).map_err(|error| model(error.into()))?;
        Ok(AdkraLearner {
            engine,
            store: Some(store),
        })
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
        Ok(())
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
