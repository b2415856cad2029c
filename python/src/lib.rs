//! `pddl_refine._native`: the workspace's parser, planner, validator and
//! ADKRA as a CPython extension (abi3, CPython >= 3.9), called in process.
//!
//! Every function answers with the JSON the binary prints for the same
//! request (`plan --format json`, `validate --format json`,
//! `check --format json`'s diagnostics, `refine --json`), as a string; the
//! Python package `pddl_refine` turns it into objects and raises the
//! input errors as exceptions carrying the diagnostics. Nothing here
//! raises for a bad input file: only for options no call could take.
//!
//! Planning runs on its own thread with the GIL released; the calling
//! thread polls Python's signals, so Ctrl-C cancels the search
//! (`interrupt.rs`). A panic anywhere becomes an answer or a Python
//! exception, never an abort of the interpreter.

mod interrupt;
mod plan;
mod refine;
mod source;
mod store;
mod validate;

use pyo3::prelude::*;

/// Parse diagnostics of one file, domain or problem (which it is, is read
/// from the text).
#[pyfunction(name = "parse")]
fn py_parse(name: &str, text: Vec<u8>) -> String {
    let mut inputs = source::Inputs::default();
    let _ = inputs.any(name, text);
    inputs.diagnostics_json().to_string()
}

/// Parse and check diagnostics of a domain and, if given, a problem.
#[pyfunction(name = "check")]
#[pyo3(signature = (domain, problem=None))]
fn py_check(domain: (String, Vec<u8>), problem: Option<(String, Vec<u8>)>) -> String {
    let mut inputs = source::Inputs::default();
    let (_, domain_tree) = inputs.domain(&domain.0, domain.1);
    match problem {
        Some((name, bytes)) => {
            let (_, problem_tree) = inputs.problem(&name, bytes);
            inputs.check(&domain_tree, &[&problem_tree]);
        }
        None => inputs.check(&domain_tree, &[]),
    }
    inputs.diagnostics_json().to_string()
}

#[pyfunction(name = "plan")]
#[pyo3(signature = (
    domain, problem, *, search=None, heuristic=None, helpful=None, weight=None,
    tie_breaking=None, timeout=None, memory_limit=None, epsilon=0.001
))]
#[allow(clippy::too_many_arguments)]
fn py_plan(
    py: Python<'_>,
    domain: (String, Vec<u8>),
    problem: (String, Vec<u8>),
    search: Option<String>,
    heuristic: Option<String>,
    helpful: Option<String>,
    weight: Option<f64>,
    tie_breaking: Option<String>,
    timeout: Option<f64>,
    memory_limit: Option<f64>,
    epsilon: f64,
) -> PyResult<String> {
    let options = plan::Options {
        search,
        heuristic,
        helpful,
        weight,
        tie_breaking,
        timeout,
        memory_limit,
        epsilon,
    };
    let answer = plan::run(py, (&domain.0, domain.1), (&problem.0, problem.1), &options)?;
    Ok(answer.to_string())
}

#[pyfunction(name = "validate")]
#[pyo3(signature = (domain, problem, plan, *, tolerance=None, epsilon=0.001, strict=false))]
fn py_validate(
    py: Python<'_>,
    domain: (String, Vec<u8>),
    problem: (String, Vec<u8>),
    plan: (String, String),
    tolerance: Option<f64>,
    epsilon: f64,
    strict: bool,
) -> String {
    let options = validate::Options {
        tolerance,
        epsilon,
        strict,
    };
    // The validator has no cancel flag; it runs without the GIL so other
    // Python threads go on meanwhile.
    py.detach(move || {
        validate::run(
            (&domain.0, domain.1),
            (&problem.0, problem.1),
            (&plan.0, &plan.1),
            &options,
        )
        .to_string()
    })
}

#[pyfunction(name = "refine")]
#[pyo3(signature = (domain, problem, store, *, detector=None, learner=None, config=None))]
fn py_refine(
    py: Python<'_>,
    domain: (String, Vec<u8>),
    problem: (String, Vec<u8>),
    store: std::path::PathBuf,
    detector: Option<String>,
    learner: Option<String>,
    config: Option<String>,
) -> String {
    let options = refine::Options {
        detector,
        learner,
        config,
    };
    py.detach(move || {
        match refine::run(
            (&domain.0, domain.1),
            (&problem.0, problem.1),
            &store,
            &options,
        ) {
            Ok(answer) => answer.to_string(),
            Err(reason) => serde_json::json!({"status": "error", "reason": reason}).to_string(),
        }
    })
}

#[pymodule]
fn _native(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_function(wrap_pyfunction!(py_parse, module)?)?;
    module.add_function(wrap_pyfunction!(py_check, module)?)?;
    module.add_function(wrap_pyfunction!(py_plan, module)?)?;
    module.add_function(wrap_pyfunction!(py_validate, module)?)?;
    module.add_function(wrap_pyfunction!(py_refine, module)?)?;
    module.add_class::<store::ExperienceStore>()?;
    Ok(())
}
