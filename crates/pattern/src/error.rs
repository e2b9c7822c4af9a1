//! The one error type of this crate.

use thiserror::Error;
use wrenchwalk_cone::ConeError;
use wrenchwalk_terrain::TerrainError;

/// Everything that can go wrong while loading a scenario or generating a pattern.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum PatternError {
    /// A scenario or footstep-plan file is malformed: names the file, the field and the line
    /// (1-based; 0 when unknown).
    #[error("{file}:{line}:{column}: {field}: {message}")]
    File {
        /// The file, as given (resolved against the scenario's directory).
        file: String,
        /// 1-based line, 0 if unknown.
        line: usize,
        /// 1-based column, 0 if unknown.
        column: usize,
        /// The field (TOML key) at fault.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A file could not be opened or read.
    #[error("{file}: {message}")]
    Io {
        /// The file, as given.
        file: String,
        /// The operating system's message.
        message: String,
    },
    /// A step of a footstep plan breaks the plan's rules (step length, alternation, ending).
    #[error("{file}:{line}: {step}: {message}")]
    Footstep {
        /// The footstep-plan file.
        file: String,
        /// 1-based line of the step's table.
        line: usize,
        /// The step (e.g. `step 4 (right foot)`).
        step: String,
        /// What is wrong.
        message: String,
    },
    /// The terrain refused something (a terrain file, or a foothold: its message names the
    /// footstep-plan file, line and step).
    #[error(transparent)]
    Terrain(#[from] TerrainError),
    /// A contact or cone could not be built.
    #[error(transparent)]
    Cone(#[from] ConeError),
}
