//! The one error type of the file formats.

use std::path::Path;
use std::sync::Arc;

use thiserror::Error;

/// What can go wrong reading or writing a wrenchwalk file. Each variant renders as one line
/// that says what is wrong and where.
#[derive(Debug, Clone, Error)]
#[non_exhaustive]
pub enum IoError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    File {
        /// The file.
        path: String,
        /// The operating system's error (shared, so that the error can be cloned).
        #[source]
        source: Arc<std::io::Error>,
    },
    /// A pattern file is not CSV (only a reader failing midway can say so).
    #[error("{file}: {source}")]
    Csv {
        /// The file.
        file: String,
        /// The CSV reader's error.
        #[source]
        source: Arc<csv::Error>,
    },
    /// A file, or a name standing for one, is not acceptable.
    #[error("{file}: {field}: {message}")]
    Invalid {
        /// The file (with `:line` where one applies).
        file: String,
        /// The offending column, field or part.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A query is not the JSON its command reads; `field` is the path to the offending value.
    #[error("{file}: {field}: {source}")]
    Parse {
        /// The query's file (or `<stdin>`, or the caller's label).
        file: String,
        /// The JSON path of the offending value (`(document)` for the whole).
        field: String,
        /// The JSON reader's error (shared, so that the error can be cloned).
        #[source]
        source: Arc<serde_json::Error>,
    },
    /// A query's contact (or the set of them) is refused by the cone crate.
    #[error("{file}: {field}: {source}")]
    Cone {
        /// The query's file.
        file: String,
        /// The offending field (`contacts[2].normal`).
        field: String,
        /// Why.
        #[source]
        source: wrenchwalk_cone::ConeError,
    },
    /// The robot could not do what a pattern asks (a link or joint it lacks, say).
    #[error(transparent)]
    Kinematics(#[from] wrenchwalk_kinematics::KinematicsError),
    /// A solver failed on a valid query (the command line exits with 1, not 2).
    #[error("{0}")]
    Distance(#[from] wrenchwalk_distance::DistanceError),
    /// A scenario (or its robot) could not be loaded; the message names the file and line.
    #[error(transparent)]
    Pattern(#[from] wrenchwalk_pattern::PatternError),
}

impl IoError {
    /// An I/O error on `path`.
    pub fn file(path: &Path, source: std::io::Error) -> Self {
        IoError::File {
            path: path.display().to_string(),
            source: Arc::new(source),
        }
    }
}
