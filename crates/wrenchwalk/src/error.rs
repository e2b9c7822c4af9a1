//! The one error type of the command-line program and its facade.

use thiserror::Error;

/// What can go wrong running a command. Each variant renders as one line that says what is
/// wrong and where; [`CliError::exit_code`] separates bad input (2) from failures (1). Errors
/// of the crates below are kept as the source, not as their text.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum CliError {
    /// A field parsed but its value is not acceptable.
    #[error("{file}: {field}: {message}")]
    Invalid {
        /// The file (or `<stdin>`).
        file: String,
        /// The path to the offending field.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The robot could not do what the pattern asks (a link or joint it lacks, say).
    #[error(transparent)]
    Kinematics(#[from] wrenchwalk_kinematics::KinematicsError),
    /// The simulator refused a pattern.
    #[error("{file}: replay: {source}")]
    Replay {
        /// The pattern file.
        file: String,
        /// Why.
        #[source]
        source: wrenchwalk_sim::SimError,
    },
    /// A pattern file, a scenario or a built-in name was not acceptable, or a file could not
    /// be read or written.
    #[error(transparent)]
    File(#[from] wrenchwalk_io::IoError),
    /// A computation failed (a solver did not converge, say).
    #[error("{0}")]
    Distance(#[from] wrenchwalk_distance::DistanceError),
    /// Loading a scenario or generating a pattern failed; the message names the file, line
    /// and step.
    #[error("{0}")]
    Pattern(#[from] wrenchwalk_pattern::PatternError),
    /// `wrenchwalk init` could not make a scenario for the robot: what it found and what
    /// would make it work.
    #[error("{file}: init: {message}")]
    Init {
        /// The URDF.
        file: String,
        /// What stopped it, and what to change.
        message: String,
    },
}

impl CliError {
    /// 2 for input the user can fix, 1 for everything else.
    pub fn exit_code(&self) -> u8 {
        match self {
            // A solver that failed on a valid query (the queries live in wrenchwalk-io).
            CliError::File(wrenchwalk_io::IoError::Distance(_)) => 1,
            CliError::Invalid { .. } | CliError::File(_) => 2,
            // A robot without the scenario's links, and a pattern the simulator refuses, are
            // input as well.
            CliError::Kinematics(_) | CliError::Replay { .. } => 2,
            CliError::Distance(_) => 1,
            // A scenario the user wrote is input: malformed files and infeasible requests
            // alike are theirs to fix.
            CliError::Pattern(_) => 2,
            // The robot file, or what was asked of it.
            CliError::Init { .. } => 2,
        }
    }
}
