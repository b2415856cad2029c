//! `ExperienceStore`: adkra's SQLite store, for a robot loop in Python to
//! record what it executed (the records `experience import` reads).

use std::path::PathBuf;
use std::sync::Mutex;

use adkra::experience::parse_json_line;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

/// Store errors are `ValueError`s in Python only when the record is at
/// fault; an unusable file is an `OSError` like any other file problem.
fn store_error(err: adkra::store::StoreError) -> PyErr {
    pyo3::exceptions::PyOSError::new_err(err.to_string())
}

#[pyclass(module = "pddl_refine._native", frozen)]
pub struct ExperienceStore {
    pub path: PathBuf,
    // SQLite's connection may move between threads but not be shared.
    store: Mutex<adkra::store::ExperienceStore>,
}

impl ExperienceStore {
    fn with<T>(
        &self,
        work: impl FnOnce(&mut adkra::store::ExperienceStore) -> PyResult<T>,
    ) -> PyResult<T> {
        let mut store = self
            .store
            .lock()
            .map_err(|_| PyRuntimeError::new_err("the store was poisoned by a panic"))?;
        work(&mut store)
    }
}

#[pymethods]
impl ExperienceStore {
    /// Opens the store at `path`, creating it when there is no file.
    #[new]
    fn new(path: PathBuf) -> PyResult<Self> {
        let store = adkra::store::ExperienceStore::open(&path).map_err(store_error)?;
        Ok(ExperienceStore {
            path,
            store: Mutex::new(store),
        })
    }

    /// Stores one execution given as its JSON Lines record; returns its id.
    fn record_json(&self, line: &str) -> PyResult<i64> {
        let execution = parse_json_line(line)
            .map_err(|err| {
                PyValueError::new_err(format!("column {}: {}", err.column, err.message))
            })?
            .validated()
            .map_err(|err| PyValueError::new_err(err.to_string()))?;
        self.with(|store| {
            store
                .insert_execution(&execution)
                .map(|id| id.0)
                .map_err(store_error)
        })
    }

    /// Every stored execution as JSON Lines, in id order.
    fn export_jsonl(&self) -> PyResult<String> {
        self.with(|store| {
            let mut out = Vec::new();
            store.export_jsonl(&mut out).map_err(store_error)?;
            String::from_utf8(out).map_err(|err| PyRuntimeError::new_err(err.to_string()))
        })
    }

    /// Imports JSON Lines in one transaction; returns how many were stored.
    fn import_jsonl(&self, text: &str) -> PyResult<usize> {
        self.with(|store| {
            store
                .import_jsonl(text.as_bytes())
                .map_err(|err| PyValueError::new_err(err.to_string()))
        })
    }

    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }
}
