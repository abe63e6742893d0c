//! Library values to Python objects through their JSON form (the form
//! summary.json holds): Python's `json.loads` keeps the key order of the
//! structs (params in declaration order, observables as reported); JSON
//! `null` (a non-finite number) becomes `None`.

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use serde::Serialize;

/// Parse JSON text into Python objects with Python's own `json` module.
pub fn loads<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.getattr("loads")?.call1((text,))
}

/// Any serialisable library value (Params, Counters, ...) as a Python
/// object, with the same keys as in summary.json.
pub fn to_py<'py, T: Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    loads(py, &text)
}
