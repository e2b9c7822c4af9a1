//! A scenario given as a file or as the name of a built-in, loaded with its robot.

use std::path::Path;

use wrenchwalk_kinematics::Robot;
use wrenchwalk_pattern::{PatternError, Scenario};
use wrenchwalk_terrain::{FileSource, FileSystem};

use crate::builtin::{built_in_path, built_in_source};
use crate::error::IoError;

/// A scenario with its robot, ready for the commands that take a pattern and its scenario.
#[derive(Debug)]
pub struct LoadedScenario {
    /// The scenario.
    pub scenario: Scenario,
    /// Its robot, built from the URDF the scenario read.
    pub robot: Robot,
    /// `built-in NAME` or the file given, for messages and titles.
    pub label: String,
}

impl LoadedScenario {
    /// Loads the scenario at `path` in `source` (and the files it names, from the same source)
    /// with its robot.
    pub fn from_source(
        source: &dyn FileSource,
        path: &Path,
        label: impl Into<String>,
    ) -> Result<Self, IoError> {
        let scenario = Scenario::from_source(source, path)?;
        let robot = scenario.robot.model().map_err(PatternError::from)?;
        Ok(Self {
            scenario,
            robot,
            label: label.into(),
        })
    }
}

/// Loads a scenario given as a file path or as the name of a built-in (from the embedded
/// files, nothing written), with its robot.
pub fn load_scenario(name_or_path: &str) -> Result<LoadedScenario, IoError> {
    let path = Path::new(name_or_path);
    if path.is_file() {
        return LoadedScenario::from_source(&FileSystem, path, name_or_path);
    }
    LoadedScenario::from_source(
        &built_in_source(name_or_path)?,
        &built_in_path(name_or_path),
        format!("built-in {name_or_path}"),
    )
}
