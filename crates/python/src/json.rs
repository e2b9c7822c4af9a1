//! JSON documents (the command line's reports) as Python objects, through Python's own `json`
//! module: the same numbers, bit for bit, as the files the command line writes.

use pyo3::prelude::*;
use serde_json::Value;

/// `value` as dicts, lists, floats, ints, strings, booleans and `None`.
pub(crate) fn to_python<'py>(py: Python<'py>, value: &Value) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?
        .call_method1("loads", (value.to_string(),))
}
