//! The scripting interface: JSON in, JSON out, for the library's queries.
//!
//! Each query reads a JSON document, validates every field (naming the field on error), runs
//! the computation and returns a JSON value. The command-line program only adds file handling.

mod cone;
mod domain;

pub use cone::{ConeQuery, ContactIn, RayQuery, SolverChoice, nearest, ray};
pub use domain::{DomainQuery, domain};

use serde::de::DeserializeOwned;

use crate::error::CliError;

/// Parses `text` as `T`, naming the offending field on error.
pub fn parse<T: DeserializeOwned>(text: &str, source: &str) -> Result<T, CliError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        CliError::Parse {
            file: source.to_string(),
            field: if path == "." || path == "?" {
                "(document)".into()
            } else {
                path
            },
            source: e.into_inner(),
        }
    })
}
