//! `experiment`: the paper's experiments, run through `nao-exec`'s executor
//! with `adkra`'s engine as the learner. It is the one crate that puts the
//! two together; the executor knows no ADKRA, and ADKRA knows no robot.
//!
//! The paper's testing procedure (section 5.1), reproduced:
//!
//! 1. make the KB faulty (a scenario's bounds);
//! 2. generate N random problems;
//! 3. plan each;
//! 4. execute each plan: **without ADKRA** (count failures), then again
//!    **with ADKRA** (the learning pass: every execution is stored and fed
//!    to the learner, which refines after each failure);
//! 5. the **repeat pass**: plan and execute the same N problems with the
//!    refined knowledge, counting failures.
//!
//! Each task ends at its first failure (no replanning), as in the paper,
//! so a pass's failure count is the number of episodes that failed. Every
//! pass is recorded in the experience store (step 4: every success joins
//! TD, in every pass); the pass without ADKRA hands its executions to the
//! learner as history only ([`Learner::record`]), so the learning pass
//! starts with that TD, and the repeat pass does not learn. Detection is scored per failure of the learning pass against
//! the causes the robot reports (the simulator and the true model know
//! them): the paper's Table 1.
//!
//! [`run_procedure`] is domain-independent: [`kitchen`] builds the NAO
//! scenarios ([`run_kitchen`] runs one), [`benchmark`] the true-model runs
//! on benchmark domains. [`report`] holds the results, Table 1 and
//! `report.json`; [`figure`] draws the success region and Figure 18.
//! [`StoreRecorder`] records the executor's executions in ADKRA's
//! experience store; [`fleet`] runs a kitchen scenario with several robots
//! (one engine each) sharing one store.
//!
//! ```
//! use experiment::{run_kitchen, KitchenConfig, KitchenScenario, Learner, NoLearning};
//! use experiment::ExperimentError;
//! use pddl_parse::{Domain, Problem};
//!
//! let config = KitchenConfig { episodes: 2, ..KitchenConfig::default() };
//! let mut make_learner =
//!     |domain: &Domain, problem: &Problem| -> Result<Box<dyn Learner>, ExperimentError> {
//!         let (domain, problem) = (domain.clone(), problem.clone());
//!         Ok(Box::new(NoLearning { domain, problem }))
//!     };
//! let result =
//!     run_kitchen(KitchenScenario::Distance, &config, &mut make_learner, None, &mut |_, _| {})
//!         .unwrap();
//! assert_eq!(result.repeat.failed.len(), 2);
//! ```

pub mod adkra_learner;
pub mod benchmark;
mod explore;
pub mod figure;
pub mod fleet;
pub mod kitchen;
mod kitchen_run;
pub mod learner;
mod procedure;
mod recorder;
pub mod report;

use nao_exec::exec::ExecError;

pub use kitchen::KitchenScenario;
pub use kitchen_run::{
    kitchen_bound_functions, run_kitchen, simulated_nao, KitchenConfig, KitchenRobot, KitchenSetup,
};
pub use learner::{
    CatchUp, EpisodeKnowledge, KnowledgeFunctions, Learner, NoLearning, RecordingKnowledge,
};
pub use procedure::{
    run_passes, run_procedure, solvable, task_failed, InProcess, LearnerFactory, Pass, Procedure,
    RobotFactory, TaskRunner,
};
pub use recorder::StoreRecorder;
pub use report::{DetectionCounts, FailureObservation, PassResult, ScenarioResult};

/// Why an experiment could not run.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// The loop failed.
    #[error(transparent)]
    Exec(#[from] ExecError),
    /// A generated or given model is unusable.
    #[error("{0}")]
    Model(String),
}
