//! Bounded exploration in the procedure: a task the learner's safe
//! knowledge refuses may be tried with its optimistic knowledge, when the
//! risk budget ([`adkra::learn::explore::ExploreBudget`]) covers the plan's
//! predicted failure probability and its outcome tells enough about a
//! bound. The probe's executions are marked as probes, in the store and to
//! the learner, whose fit they move like any other evidence.

use nao_exec::exec::{ExecError, Knowledge, Learning, RecordError, Recorder};
use pddl_parse::{Domain, Problem};
use planner::trace::{Execution, ExecutionId, Outcome};

use crate::learner::{KnowledgeFunctions, Learner};

/// A probe never plans where it fails more often than not: beyond the
/// fitted boundary every outcome is likely a failure, and the failure
/// confirms what the fit already says.
pub const MAX_PROBE_RISK: f64 = 0.5;

/// Active learning among refused tasks: a probe is taken only where its
/// outcome says at least this much about a bound (the information of one
/// probit outcome relative to its peak at the fitted boundary); a task far
/// beyond or far inside tells little and would spend the budget for
/// nothing. 0.25 is within about 1.6 spreads of the boundary.
pub const MIN_INFORMATION: f64 = 0.25;

/// A planned probe: the knowledge to plan it with and its price.
pub(crate) struct Probe {
    pub(crate) domain: Domain,
    pub(crate) problem: Problem,
    pub(crate) risk: f64,
}

/// The probe for `episode` within `allowance` (expected failures the
/// budget can still pay): the learner's optimistic knowledge, a plan under
/// it, and that plan's predicted failure probability. `None` when there
/// is nothing to explore, no plan, or the plan is uninformative.
pub(crate) fn plan_probe(
    learner: &dyn Learner,
    episode: &Problem,
    knowledge: &KnowledgeFunctions,
    allowance: f64,
    planner: &planner::Config,
) -> Option<Probe> {
    if allowance <= 0.0 {
        return None;
    }
    let (domain, optimistic) = learner.probe_knowledge(allowance.min(MAX_PROBE_RISK))?;
    let problem = crate::learner::transplant_knowledge(&optimistic, episode, knowledge);
    let planner::Status::Solved { plan, .. } = planner::solve(&domain, &problem, planner).status
    else {
        return None;
    };
    let state = planner::validate::initial_state(&domain, &problem).ok()?;
    // The world's values, as the robot would sense them at dispatch.
    let observed: std::collections::BTreeMap<_, _> = state
        .fluents()
        .filter(|(key, _)| !knowledge.contains(&key.name().to_ascii_lowercase()))
        .map(|(key, value)| (key.clone(), value))
        .collect();
    let (mut survives, mut information) = (1.0, 0.0f64);
    for step in &plan.steps {
        let planned = Execution {
            id: None,
            action: step.action.to_ascii_lowercase(),
            args: step.args.iter().map(|it| it.to_ascii_lowercase()).collect(),
            outcome: Outcome::Succeeded,
            observed: observed.clone(),
            time: None,
            kb_version: None,
            probe: true,
        };
        let (risk, step_information) = learner.probe_risk(&planned);
        survives *= 1.0 - risk;
        information = information.max(step_information);
    }
    let risk = 1.0 - survives;
    (information >= MIN_INFORMATION && risk <= allowance).then_some(Probe {
        domain,
        problem,
        risk,
    })
}

/// The knowledge of a probe: fixed optimistic knowledge to plan with; every
/// execution goes to the learner marked as a probe.
pub(crate) struct ProbeKnowledge<'l> {
    pub(crate) learner: &'l mut dyn Learner,
    pub(crate) domain: Domain,
    pub(crate) problem: Problem,
}

impl Knowledge for ProbeKnowledge<'_> {
    fn domain(&self) -> &Domain {
        &self.domain
    }

    fn problem(&self) -> &Problem {
        &self.problem
    }

    fn observe(&mut self, execution: &Execution) -> Result<Learning, ExecError> {
        let mut execution = execution.clone();
        execution.probe = true;
        self.learner.observe(&execution)
    }
}

/// A recorder that marks every execution as a probe before storing it.
pub(crate) struct ProbeRecorder<'r> {
    pub(crate) inner: &'r mut dyn Recorder,
}

impl Recorder for ProbeRecorder<'_> {
    fn record(&mut self, execution: &Execution) -> Result<ExecutionId, RecordError> {
        let mut execution = execution.clone();
        execution.probe = true;
        self.inner.record(&execution)
    }
}
