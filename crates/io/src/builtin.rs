//! The scenarios compiled into the program: the paper's terrains and flat ground, with the
//! robot, terrain and footstep files they refer to.

use std::path::{Path, PathBuf};

use wrenchwalk_terrain::InMemory;

use crate::error::IoError;

/// The built-in scenarios by name, each with a line saying what it is.
pub const BUILT_IN: [(&str, &str); 4] = [
    (
        "slope-set-1",
        "the paper's first set of connected slopes (Table 1), CoM at 0.72 m",
    ),
    (
        "slope-set-2",
        "the paper's second set of connected slopes (Table 1), CoM at 0.75 m",
    ),
    (
        "cylinders-60deg",
        "12 cylinders with sloped tops on a 60° arc (Table 2), turning 60°",
    ),
    ("flat", "flat ground, straight"),
];

/// The built-in run by `wrenchwalk walk` with no scenario.
pub const DEFAULT_SCENARIO: &str = "slope-set-1";

macro_rules! fixture {
    ($path:literal) => {
        ($path, include_str!(concat!("../../../fixtures/", $path)))
    };
}

/// Every embedded file, by its path under `fixtures/`.
const FILES: [(&str, &str); 13] = [
    fixture!("scenarios/slope-set-1.toml"),
    fixture!("scenarios/slope-set-2.toml"),
    fixture!("scenarios/cylinders-60deg.toml"),
    fixture!("scenarios/flat.toml"),
    fixture!("terrains/slope-set-1.toml"),
    fixture!("terrains/slope-set-2.toml"),
    fixture!("terrains/cylinders-60deg.toml"),
    fixture!("terrains/flat.toml"),
    fixture!("footsteps/slope-set-1.toml"),
    fixture!("footsteps/slope-set-2.toml"),
    fixture!("footsteps/cylinders-60deg.toml"),
    fixture!("footsteps/flat.toml"),
    fixture!("robots/paper_humanoid.urdf"),
];

/// The files of the built-in scenario `name`, by path relative to the fixtures directory: the
/// scenario first, then its terrain, footstep plan and robot. An error when `name` is no
/// built-in.
pub fn built_in_files(name: &str) -> Result<Vec<(&'static str, &'static str)>, IoError> {
    let wanted = format!("scenarios/{name}.toml");
    if !FILES.iter().any(|(p, _)| *p == wanted) {
        return Err(IoError::Invalid {
            file: name.to_string(),
            field: "scenario".into(),
            message: format!(
                "no such file, and not a built-in scenario (built-in: {})",
                BUILT_IN
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        });
    }
    Ok(FILES
        .into_iter()
        .filter(|(path, _)| {
            *path == wanted
                || path.starts_with("robots/")
                || *path == format!("terrains/{name}.toml")
                || *path == format!("footsteps/{name}.toml")
        })
        .collect())
}

/// The path of the built-in scenario `name`'s file among [`built_in_files`].
pub fn built_in_path(name: &str) -> PathBuf {
    PathBuf::from(format!("scenarios/{name}.toml"))
}

/// The built-in scenario `name`'s files in memory, under the paths of [`built_in_files`]: load
/// [`built_in_path`] from it.
pub fn built_in_source(name: &str) -> Result<InMemory, IoError> {
    Ok(built_in_files(name)?
        .into_iter()
        .fold(InMemory::new(), |files, (path, text)| {
            files.with(path, text)
        }))
}

/// Writes the built-in scenario `name` (and the files it refers to) under `dir`; returns the
/// scenario file's path.
pub fn write_built_in(name: &str, dir: &Path) -> Result<PathBuf, IoError> {
    for (path, text) in built_in_files(name)? {
        let target = dir.join(path);
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(|e| IoError::file(parent, e))?;
        }
        std::fs::write(&target, text).map_err(|e| IoError::file(&target, e))?;
    }
    Ok(dir.join(built_in_path(name)))
}
