//! The scripting interface: JSON in, JSON out, for the library's queries.
//!
//! Each query reads a JSON document, validates every field (naming the field on error), runs
//! the computation and returns a JSON value. The command-line program only adds file handling.

mod bounds;
mod cone;
mod domain;
mod output;

pub use cone::{
    ConeQuery, ContactIn, Nearest, PreparedCone, RayQuery, SolverChoice, nearest, ray, ray_json,
};
pub use domain::{DomainQuery, domain};

use std::sync::Arc;

use serde::de::DeserializeOwned;

use crate::error::IoError;

/// Parses `text` as `T`, naming the offending field on error. The document must be one JSON
/// value: trailing characters (a second document, garbage) are an error with line and column.
pub fn parse<T: DeserializeOwned>(text: &str, source: &str) -> Result<T, IoError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let value = serde_path_to_error::deserialize(&mut *de).map_err(|e| {
        let path = e.path().to_string();
        IoError::Parse {
            file: source.to_string(),
            field: if path == "." || path == "?" {
                "(document)".into()
            } else {
                path
            },
            source: Arc::new(e.into_inner()),
        }
    })?;
    de.end().map_err(|e| IoError::Parse {
        file: source.to_string(),
        field: "(document)".into(),
        source: Arc::new(e),
    })?;
    Ok(value)
}
