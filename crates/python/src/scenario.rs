//! A scenario as Python gives it: the name of a built-in, the path of a scenario TOML file,
//! or a dict of the same fields (paths in it relative to the working directory).

use std::io;
use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use wrenchwalk_io::{IoError, LoadedScenario, load_scenario};
use wrenchwalk_terrain::FileSource;

use crate::errors::{invalid, io};

/// A scenario TOML held in memory at `path`; every other file from the disk.
struct Inline {
    path: PathBuf,
    text: String,
}

impl FileSource for Inline {
    fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        if path == self.path {
            Ok(self.text.clone().into_bytes())
        } else {
            std::fs::read(path)
        }
    }

    fn is_file(&self, path: &Path) -> bool {
        path == self.path || path.is_file()
    }
}

/// `value` as TOML, or a `ValueError` naming the key it was found at.
fn toml_value(key: &str, value: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    // bool before int: Python's True is an int too.
    if value.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(value.extract()?));
    }
    if value.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(value.extract().map_err(|_| {
            invalid(format!("scenario: {key}: an integer beyond 64 bits"))
        })?));
    }
    if value.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(value.extract()?));
    }
    if value.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(value.extract()?));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        return toml_table(key, d).map(toml::Value::Table);
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        return value
            .try_iter()?
            .enumerate()
            .map(|(i, v)| toml_value(&format!("{key}[{i}]"), &v?))
            .collect::<PyResult<Vec<_>>>()
            .map(toml::Value::Array);
    }
    Err(invalid(format!(
        "scenario: {key}: a {} has no TOML form (use numbers, strings, booleans, lists and dicts)",
        value.get_type().name()?
    )))
}

fn toml_table(
    prefix: &str,
    d: &Bound<'_, PyDict>,
) -> PyResult<toml::map::Map<String, toml::Value>> {
    let mut table = toml::map::Map::new();
    for (k, v) in d.iter() {
        let k: String = k
            .extract()
            .map_err(|_| invalid(format!("scenario: {prefix}: keys must be strings")))?;
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        table.insert(k, toml_value(&key, &v)?);
    }
    Ok(table)
}

/// Loads the scenario `scenario` names: a built-in's name, a scenario file's path, or a dict
/// of a scenario file's fields (written as TOML and read by the same loader, its relative
/// paths against the working directory).
pub(crate) fn load(scenario: &Bound<'_, PyAny>) -> PyResult<LoadedScenario> {
    if let Ok(name) = scenario.extract::<String>() {
        return load_scenario(&name).map_err(io);
    }
    let Ok(d) = scenario.cast::<PyDict>() else {
        return Err(invalid(
            "scenario: must be a built-in's name, a scenario file's path or a dict of its fields"
                .into(),
        ));
    };
    let text =
        toml::to_string(&toml_table("", d)?).map_err(|e| invalid(format!("scenario: {e}")))?;
    let dir = std::env::current_dir().map_err(|e| io(IoError::file(Path::new("."), e)))?;
    let source = Inline {
        path: dir.join("<scenario dict>.toml"),
        text,
    };
    LoadedScenario::from_source(&source, &source.path, "scenario dict").map_err(io)
}
