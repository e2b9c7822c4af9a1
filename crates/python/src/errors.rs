//! wrenchwalk's errors as Python exceptions: input the caller can fix (a bad array, a
//! scenario that does not load, an infeasible walk, a robot without the asked-for link, a
//! pattern the simulator refuses) is a `ValueError`, a solver that failed on valid input a
//! `RuntimeError`; the message is the command line's one line.

use pyo3::PyErr;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use wrenchwalk_io::IoError;

/// The exception for a query's or a file's error: `ValueError` but for a solver's failure
/// on valid input (where the command line exits with 1).
pub(crate) fn io(e: IoError) -> PyErr {
    match e {
        IoError::Distance(_) => PyRuntimeError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// A `ValueError` with the error's one line: a robot, scenario or pattern the caller gave.
pub(crate) fn input(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A `ValueError` with `message`, for an argument the Python side checks (a shape, a name).
pub(crate) fn invalid(message: String) -> PyErr {
    PyValueError::new_err(message)
}
