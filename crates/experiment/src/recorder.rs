//! The executor's executions recorded in ADKRA's experience store.

use adkra::store::ExperienceStore;
use nao_exec::exec::{RecordError, Recorder};
use planner::trace::{Execution, ExecutionId};

/// An experience store as the executor's [`Recorder`]: one row per
/// dispatched action.
pub struct StoreRecorder<'s> {
    store: &'s mut ExperienceStore,
}

impl<'s> StoreRecorder<'s> {
    /// Records into `store`.
    pub fn new(store: &'s mut ExperienceStore) -> StoreRecorder<'s> {
        StoreRecorder { store }
    }
}

impl Recorder for StoreRecorder<'_> {
    fn record(&mut self, execution: &Execution) -> Result<ExecutionId, RecordError> {
        Ok(self.store.insert_execution(execution)?)
    }
}
