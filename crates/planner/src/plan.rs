//! Plans as sequences of ground action instances, independent of how they
//! were found or which format they were read from.

/// One step of a sequential plan: `(name arg1 ... argn)`.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanStep {
    /// Action name, as written in the domain (compared case-insensitively).
    pub action: String,
    /// Object names, as written in the problem (compared case-insensitively).
    pub args: Vec<String>,
    /// Start time when the format gives one (POPF `0.000:`), else `None`.
    pub time: Option<f64>,
    /// Duration when the format gives one (POPF `[0.001]`), else `None`.
    pub duration: Option<f64>,
}

/// A sequential plan.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Plan {
    /// The steps, in execution order.
    pub steps: Vec<PlanStep>,
}
