//! A scenario given as a file or as the name of a built-in, loaded with its robot.

use std::path::{Path, PathBuf};

use wrenchwalk_kinematics::Robot;
use wrenchwalk_pattern::{PatternError, Scenario};

use crate::builtin::write_built_in;
use crate::error::IoError;

/// A scenario with its robot, ready for the commands that take a pattern and its scenario.
#[derive(Debug)]
pub struct LoadedScenario {
    /// The scenario.
    pub scenario: Scenario,
    /// Its robot, loaded from the scenario's URDF.
    pub robot: Robot,
    /// `built-in NAME` or the file given, for messages and titles.
    pub label: String,
    /// A built-in's files, written to a temporary directory that lives as long as this value
    /// (the scenario's paths point into it).
    _files: Option<TemporaryDirectory>,
}

/// A directory removed when dropped.
#[derive(Debug)]
struct TemporaryDirectory(PathBuf);

impl Drop for TemporaryDirectory {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn load(path: &Path) -> Result<(Scenario, Robot), IoError> {
    let scenario = Scenario::from_file(path)?;
    let robot = Robot::from_urdf_file(&scenario.robot.urdf).map_err(PatternError::from)?;
    Ok((scenario, robot))
}

/// Loads a scenario given as a file path or as the name of a built-in, with its robot.
/// A built-in's files are written to a temporary directory, removed when the result is dropped.
pub fn load_scenario(name_or_path: &str) -> Result<LoadedScenario, IoError> {
    if Path::new(name_or_path).is_file() {
        let (scenario, robot) = load(Path::new(name_or_path))?;
        return Ok(LoadedScenario {
            scenario,
            robot,
            label: name_or_path.to_string(),
            _files: None,
        });
    }
    static COUNTER: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let dir = TemporaryDirectory(std::env::temp_dir().join(format!(
        "wrenchwalk-{}-{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        name_or_path.replace(['/', '\\', '.'], "_")
    )));
    let (scenario, robot) = write_built_in(name_or_path, &dir.0).and_then(|path| load(&path))?;
    Ok(LoadedScenario {
        scenario,
        robot,
        label: format!("built-in {name_or_path}"),
        _files: Some(dir),
    })
}
