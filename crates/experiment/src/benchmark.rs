//! The same procedure through the true-model backend on benchmark domains,
//! with a fault injected into a bound: the KB keeps the benchmark's value,
//! the truth (the robot) has a tighter one.
//!
//! The episodes are the benchmark's own problems (in file order), so unlike
//! the kitchen they are not random; the bound has the same value in each,
//! so what is learned on one carries over to the next. Observations are
//! the fluents on the left-hand side of the action's comparisons, the
//! true-model backend's default.

use std::collections::BTreeSet;

use adkra::store::ExperienceStore;
use nao_exec::backend::TrueModelBackend;
use nao_exec::exec::Backend;
use pddl_parse::ast::{InitKind, Problem};
use pddl_parse::edit;

use crate::kitchen::{parse_domain_text, parse_problem_text};
use crate::{run_procedure, ExperimentError, LearnerFactory, Pass, Procedure, ScenarioResult};

/// How many of a benchmark's problems (its first, the small ones) an
/// experiment uses: each is planned four times (truth, three passes).
pub const MAX_PROBLEMS: usize = 5;

/// A fault: every `:init` value of `function` is `truth_value` on the
/// robot, while the KB keeps the benchmark's value.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchmarkFault {
    /// The benchmark folder's name.
    pub domain: &'static str,
    /// The bound function.
    pub function: &'static str,
    /// Its true value.
    pub(crate) truth_value: f64,
    /// What the fault means, for reports.
    pub description: &'static str,
}

/// The faults we inject.
pub const FAULTS: [BenchmarkFault; 2] = [
    BenchmarkFault {
        domain: "delivery",
        function: "load_limit",
        truth_value: 3.0,
        description: "the bots' load limit is 3, the KB says 4",
    },
    BenchmarkFault {
        domain: "counters",
        function: "max_int",
        truth_value: 6.0,
        description: "counters overflow above 6, the KB says 8 (or more)",
    },
];

/// The fault for a benchmark folder name.
pub fn fault_for(domain: &str) -> Option<&'static BenchmarkFault> {
    FAULTS
        .iter()
        .find(|it| it.domain.eq_ignore_ascii_case(domain))
}

/// The benchmark's files, read by the caller.
#[derive(Debug, Clone)]
pub struct BenchmarkInput {
    /// `domain.pddl`.
    pub domain_text: String,
    /// The problems, in order.
    pub problem_texts: Vec<String>,
}

/// `problem` with every `:init` value of `function` set to `value`.
pub(crate) fn with_bound(problem: &Problem, function: &str, value: f64) -> Problem {
    let mut res = problem.clone();
    for element in &mut res.init {
        if let InitKind::Assign(term, expr) = &mut element.kind {
            if term.function.is(function) {
                *expr = edit::number(value);
            }
        }
    }
    res
}

/// Runs the procedure on one benchmark.
pub fn run_benchmark(
    fault: &BenchmarkFault,
    input: &BenchmarkInput,
    planner: planner::Config,
    make_learner: &mut LearnerFactory<'_>,
    store: Option<&mut ExperienceStore>,
    on_episode: &mut dyn FnMut(Pass, usize),
) -> Result<ScenarioResult, ExperimentError> {
    let model = |error: String| ExperimentError::Model(format!("{}: {error}", fault.domain));
    let domain = parse_domain_text(&input.domain_text).map_err(model)?;
    let problems = input
        .problem_texts
        .iter()
        .map(|text| {
            let problem = parse_problem_text(text).map_err(model)?;
            // The benchmark files are judged as `check` judges them.
            crate::kitchen::check_problem_against(&domain, &problem).map_err(model)?;
            Ok::<_, ExperimentError>(problem)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let truths: Vec<Problem> = problems
        .iter()
        .map(|it| with_bound(it, fault.function, fault.truth_value))
        .collect();
    let truth_domain = domain.clone();
    let verdicts: Vec<Option<bool>> = truths
        .iter()
        .map(|truth| crate::solvable(&truth_domain, truth, &planner))
        .collect();
    let mut robot = |_pass: Pass, index: usize| -> Result<Box<dyn Backend>, ExperimentError> {
        let backend = TrueModelBackend::new(truth_domain.clone(), truths[index].clone())
            .map_err(|it| ExperimentError::Model(it.to_string()))?;
        Ok(Box::new(backend))
    };
    let procedure = Procedure {
        name: format!("benchmark:{}", fault.domain),
        domain,
        problems,
        bound_functions: BTreeSet::from([fault.function.to_ascii_lowercase()]),
        robot: &mut robot,
        planner,
        noise_margins: Vec::new(),
        sensor_noise: Vec::new(),
        explore_budget: 0.0,
        reapproaches: 0,
    };
    let mut result = run_procedure(procedure, make_learner, store, on_episode)?;
    result.set_truth(&verdicts);
    Ok(result)
}
