//! The one error type of this crate.

use thiserror::Error;
use wrenchwalk_cone::ConeError;
use wrenchwalk_distance::DistanceError;
use wrenchwalk_kinematics::KinematicsError;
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
    /// A projection or ray interval failed (a solver did not converge, say).
    #[error(transparent)]
    Distance(#[from] DistanceError),
    /// The robot model or its inverse kinematics refused (a foothold out of the leg's reach,
    /// a joint past its limit: the message names the leg and the joint).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// A generator parameter is out of range.
    #[error("{name}: {message}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The motion asked for cannot be made stable.
    #[error("{message}")]
    Infeasible {
        /// Why.
        message: String,
    },
    /// A failure while generating one part of the walk: names the step (file, line, foot).
    #[error("{step}: {message}")]
    AtStep {
        /// The step, e.g. `plan.toml:12: step 3 (left foot at …)`, or `start (squat)`.
        step: String,
        /// What went wrong.
        message: String,
    },
}
