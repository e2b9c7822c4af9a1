//! The one error type of the command-line program and its facade.

use thiserror::Error;

/// What can go wrong running a command. Each variant renders as one line that says what is
/// wrong and where; [`CliError::exit_code`] separates bad input (2) from failures (1).
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum CliError {
    /// The input could not be read.
    #[error("{path}: {message}")]
    Io {
        /// The file (or `<stdin>`).
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The input is not valid JSON, or a field has the wrong type or length.
    #[error("{file}: {field}: {message}")]
    Parse {
        /// The file (or `<stdin>`).
        file: String,
        /// The path to the offending field, e.g. `contacts[2].normal`.
        field: String,
        /// What is wrong, with line and column.
        message: String,
    },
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
    /// A computation failed (a solver did not converge, say).
    #[error("{0}")]
    Distance(#[from] wrenchwalk_distance::DistanceError),
    /// Loading a scenario or generating a pattern failed; the message names the file, line
    /// and step.
    #[error("{0}")]
    Pattern(#[from] wrenchwalk_pattern::PatternError),
}

impl CliError {
    /// 2 for input the user can fix, 1 for everything else.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Io { .. } | CliError::Parse { .. } | CliError::Invalid { .. } => 2,
            CliError::Distance(_) => 1,
            // A scenario the user wrote is input: malformed files and infeasible requests
            // alike are theirs to fix.
            CliError::Pattern(_) => 2,
        }
    }
}
