//! `plan(...)`: the binary's `plan --format json` in process. The same
//! engines and defaults as the flags (`src/cmd/plan.rs`), the same check of
//! the plan found by the independent validator before it is returned, the
//! same statuses.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::{Duration, Instant};

use planner::{
    AStar, Config, Engine, Greedy, GroundError, HelpfulMode, HeuristicKind, Lazy, Portfolio,
    Status, TieBreaking, WeightedAStar,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use serde_json::{json, Value};

use crate::interrupt::{self, Finished};
use crate::source::{input_error, Inputs};

/// The engine options `plan(...)` takes, named as the CLI's flags.
pub struct Options {
    pub search: Option<String>,
    pub heuristic: Option<String>,
    pub helpful: Option<String>,
    pub weight: Option<f64>,
    pub tie_breaking: Option<String>,
    pub timeout: Option<f64>,
    pub memory_limit: Option<f64>,
    pub epsilon: f64,
}

/// The least time the validator gets to check a plan found just before
/// the time limit (as the binary).
const MIN_CHECK_TIME: Duration = Duration::from_millis(500);

pub fn run(
    py: Python<'_>,
    domain: (&str, Vec<u8>),
    problem: (&str, Vec<u8>),
    options: &Options,
) -> PyResult<Value> {
    let started = Instant::now();
    let cancel = Arc::new(AtomicBool::new(false));
    let config = Config {
        cancel: Some(cancel.clone()),
        ..config(options)?
    };
    let mut inputs = Inputs::default();
    let (_, domain) = inputs.domain(domain.0, domain.1);
    let (_, problem) = inputs.problem(problem.0, problem.1);
    inputs.check(&domain, &[&problem]);
    if inputs.has_errors() {
        return Ok(input_error(&inputs, "nothing planned"));
    }
    let worker_config = config.clone();
    let found = interrupt::run(py, &cancel, move || {
        let outcome = planner::solve(&domain, &problem, &worker_config);
        let check = match &outcome.status {
            Status::Solved { plan, .. } => {
                let budget = worker_config
                    .timeout
                    .map(|limit| limit.saturating_sub(started.elapsed()).max(MIN_CHECK_TIME));
                Some(own_check(
                    &domain,
                    &problem,
                    plan,
                    worker_config.epsilon,
                    budget,
                ))
            }
            _ => None,
        };
        (outcome, check)
    })?;
    let (outcome, check) = match found {
        Finished::Done(it) => it,
        Finished::Panicked(message) => {
            return Ok(no_plan(
                "internal-error",
                &format!("internal error: the planner panicked: {message}"),
                &inputs,
            ))
        }
    };
    let statistics = statistics_json(&outcome.statistics);
    let mut answer = match outcome.status {
        Status::Solved { plan, cost } => match check {
            Some(Err(rejection)) => no_plan(
                "internal-error",
                &format!("internal error: {rejection}"),
                &inputs,
            ),
            warnings => solved(&plan, cost.into_inner(), warnings, &inputs),
        },
        Status::Unsolvable => no_plan("unsolvable", "proved unsolvable", &inputs),
        Status::Timeout => no_plan("timeout", "timeout", &inputs),
        Status::MemoryLimit => no_plan("memory-limit", "memory limit", &inputs),
        Status::Cancelled => no_plan("timeout", "cancelled", &inputs),
        Status::Error(error) => {
            inputs.push_error(error.span(), error.to_string());
            // A construct outside the planner's fragment is not the input's
            // fault; an undefined name or a double assignment is.
            let status = match error {
                GroundError::Unsupported { .. } => "unsupported",
                _ => "input-error",
            };
            no_plan(status, &error.to_string(), &inputs)
        }
    };
    if let Some(object) = answer.as_object_mut() {
        object.insert("statistics".to_owned(), statistics);
        object.insert("time".to_owned(), json!(started.elapsed().as_secs_f64()));
    }
    Ok(answer)
}

/// `{"status":"solved","cost":C,"steps":[...]}` as the binary prints it,
/// with the warnings it would print on stderr.
fn solved(
    plan: &planner::Plan,
    cost: f64,
    check: Option<Result<Vec<String>, String>>,
    inputs: &Inputs,
) -> Value {
    let steps = serde_json::from_str::<Value>(&plan.to_json())
        .ok()
        .and_then(|mut it| it.get_mut("steps").map(Value::take))
        .unwrap_or_default();
    // A whole cost as an integer (`3`, not `3.0`), as the plan formats print it.
    let cost = if cost.fract() == 0.0 && cost.abs() < 9_007_199_254_740_992.0 {
        json!(cost as i64)
    } else {
        json!(cost)
    };
    json!({
        "status": "solved",
        "cost": cost,
        "steps": steps,
        "warnings": check.and_then(Result::ok).unwrap_or_default(),
        "diagnostics": inputs.diagnostics_json(),
    })
}

fn no_plan(status: &str, reason: &str, inputs: &Inputs) -> Value {
    json!({
        "status": status,
        "reason": reason,
        "diagnostics": inputs.diagnostics_json(),
    })
}

fn statistics_json(stats: &planner::Statistics) -> Value {
    json!({
        "grounded": stats.grounded,
        "grounding_time": stats.grounding_time.as_secs_f64(),
        "search_time": stats.search_time.as_secs_f64(),
        "ground_actions": stats.n_ops,
        "instantiated": stats.n_instantiated,
        "facts": stats.n_facts,
        "fluents": stats.n_fluents,
        "expanded": stats.expanded,
        "generated": stats.generated,
        "evaluated": stats.evaluated,
    })
}

/// The plan found, judged by the independent validator under the same
/// semantics before it is handed out, as the binary's `own_check`: `Err`
/// is a rejection (a planner bug: no plan is returned); `Ok` carries the
/// warnings of a plan the validator could not judge, or not in time.
fn own_check(
    domain: &pddl_parse::Domain,
    problem: &pddl_parse::Problem,
    plan: &planner::Plan,
    epsilon: f64,
    budget: Option<Duration>,
) -> Result<Vec<String>, String> {
    use planner::validate::{Outcome, StepFailure, World};
    let (domain, problem, plan) = (domain.clone(), problem.clone(), plan.clone());
    let (sender, receiver) = std::sync::mpsc::channel();
    // Heavy derived predicates take the lifted validator seconds where the
    // search took milliseconds: past the budget it is abandoned.
    std::thread::spawn(move || {
        let report = World::new(&domain, &problem)
            .with_epsilon(epsilon)
            .validate(&plan);
        let _ = sender.send(report);
    });
    let report = match budget {
        Some(budget) => receiver.recv_timeout(budget),
        None => receiver
            .recv()
            .map_err(|_| std::sync::mpsc::RecvTimeoutError::Disconnected),
    };
    let report = match report {
        Ok(report) => report,
        Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
            return Ok(vec![
                "the validator did not finish checking the plan within the time limit; it is returned unchecked".to_owned(),
            ])
        }
        // A validator that panicked judged nothing: no plan goes out unjudged
        // for want of a verdict.
        Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
            return Err("the validator failed while checking the plan found; it is not returned. This is a bug: please report it with the domain and problem".to_owned())
        }
    };
    match report.outcome() {
        Outcome::Valid { .. } => Ok(report
            .lenient_note()
            .map(|note| format!("the plan is {note}"))
            .into_iter()
            .collect()),
        Outcome::BadTask(error) => Ok(vec![format!(
            "the validator cannot check this plan: {error}"
        )]),
        Outcome::StepFailed {
            failure: StepFailure::Unsupported { construct },
            ..
        } => Ok(vec![format!(
            "the validator cannot check this plan: it does not evaluate {construct}"
        )]),
        _ => Err(format!(
            "the plan found fails validation ({report}); it is not returned. This is a bug in the planner: please report it with the domain and problem"
        )),
    }
}

fn config(options: &Options) -> PyResult<Config> {
    let mut config = Config {
        engine: engine(options)?,
        ..Config::default()
    };
    if let Some(seconds) = options.timeout {
        if !(seconds.is_finite() && seconds > 0.0) {
            return Err(PyValueError::new_err(format!(
                "timeout must be a positive number of seconds, found {seconds}"
            )));
        }
        config.timeout = Duration::try_from_secs_f64(seconds).ok();
    }
    if let Some(megabytes) = options.memory_limit {
        if !(megabytes.is_finite() && megabytes > 0.0) {
            return Err(PyValueError::new_err(format!(
                "memory_limit must be a positive number of megabytes, found {megabytes}"
            )));
        }
        // No counting allocator in someone else's process: the limit is
        // the search's own estimate of its data.
        config.memory_limit = Some((megabytes * 1024.0 * 1024.0) as usize);
    }
    let epsilon = options.epsilon;
    if !(epsilon.is_finite() && epsilon > 0.0 && epsilon < 1.0) {
        return Err(PyValueError::new_err(format!(
            "epsilon must be a positive number of seconds below 1, found {epsilon}"
        )));
    }
    config.epsilon = epsilon;
    Ok(config)
}

fn choice<T: Copy>(what: &str, given: &str, table: &[(&str, T)]) -> PyResult<T> {
    table
        .iter()
        .find(|(name, _)| name.eq_ignore_ascii_case(given))
        .map(|(_, value)| *value)
        .ok_or_else(|| {
            let names: Vec<&str> = table.iter().map(|(name, _)| *name).collect();
            PyValueError::new_err(format!(
                "unknown {what} '{given}', expected one of {}",
                names.join(", ")
            ))
        })
}

/// The engine the options ask for, by the CLI's rules: a heuristic or
/// helpful mode without a search means one greedy search with it, and an
/// option the chosen engine would not read is refused, never ignored.
fn engine(options: &Options) -> PyResult<Engine> {
    let heuristic = match &options.heuristic {
        Some(name) => choice(
            "heuristic",
            name,
            &[
                ("blind", HeuristicKind::Blind),
                ("hmax", HeuristicKind::Hmax),
                ("hadd", HeuristicKind::Hadd),
                ("hmrp", HeuristicKind::Hmrp),
                ("hlp", HeuristicKind::Hlp),
            ],
        )?,
        None => HeuristicKind::Hmrp,
    };
    let helpful = match &options.helpful {
        Some(name) => choice(
            "helpful mode",
            name,
            &[
                ("off", HelpfulMode::Off),
                ("prune", HelpfulMode::Prune),
                ("dual-queue", HelpfulMode::DualQueue),
            ],
        )?,
        None => HelpfulMode::Prune,
    };
    let tie_breaking = match &options.tie_breaking {
        Some(name) => choice(
            "tie breaking",
            name,
            &[("lifo", TieBreaking::Lifo), ("fifo", TieBreaking::Fifo)],
        )?,
        None => TieBreaking::Lifo,
    };
    let wants_greedy = options.heuristic.is_some() || options.helpful.is_some();
    let search = match &options.search {
        Some(name) => name.to_ascii_lowercase(),
        None if wants_greedy => "gbfs".to_owned(),
        None => "auto".to_owned(),
    };
    if let Some(weight) = options.weight {
        if !(weight.is_finite() && weight >= 1.0) {
            return Err(PyValueError::new_err(format!(
                "weight must be a number >= 1, found {weight}"
            )));
        }
    }
    let given = [
        ("heuristic", options.heuristic.is_some()),
        ("helpful", options.helpful.is_some()),
        ("weight", options.weight.is_some()),
    ];
    let (engine, uses): (Engine, &[&str]) = match search.as_str() {
        "auto" => (Engine::Auto(Portfolio { tie_breaking }), &[]),
        "gbfs" => (
            Engine::Greedy(Greedy {
                heuristic,
                helpful,
                alternation: false,
                novelty: false,
                tie_breaking,
            }),
            &["heuristic", "helpful"],
        ),
        "lazy-gbfs" => (
            Engine::Lazy(Lazy {
                heuristic,
                preferred: helpful != HelpfulMode::Off,
                tie_breaking,
            }),
            &["heuristic", "helpful"],
        ),
        "wastar" => (
            Engine::WeightedAStar(WeightedAStar {
                w: options.weight.unwrap_or(2.0),
                heuristic,
                helpful,
                tie_breaking,
            }),
            &["heuristic", "helpful", "weight"],
        ),
        "astar" => (
            Engine::AStar(AStar {
                heuristic,
                tie_breaking,
            }),
            &["heuristic"],
        ),
        other => {
            return Err(PyValueError::new_err(format!(
                "unknown search '{other}', expected one of auto, gbfs, lazy-gbfs, wastar, astar"
            )))
        }
    };
    if let Some((option, _)) = given
        .iter()
        .find(|(option, given)| *given && !uses.contains(option))
    {
        return Err(PyValueError::new_err(format!(
            "the option '{option}' cannot be used with search '{search}'"
        )));
    }
    if heuristic == HeuristicKind::Blind && options.helpful.is_some() && helpful != HelpfulMode::Off
    {
        return Err(PyValueError::new_err(
            "the option 'helpful' cannot be used with heuristic 'blind'; blind computes no helpful actions",
        ));
    }
    Ok(engine)
}
