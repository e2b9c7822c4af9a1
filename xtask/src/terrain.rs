//! Generated terrain, footstep-plan and scenario fixtures and figures (`fixtures/terrains/`, `fixtures/footsteps/`, `fixtures/scenarios/`, `docs/figures/terrain-*.svg`).

use crate::generated::GeneratedFile;

/// The terrain fixture files.
pub fn fixtures() -> Result<Vec<GeneratedFile>, String> {
    Ok(Vec::new())
}

/// The terrain figures for `docs/`.
pub fn figures() -> Result<Vec<GeneratedFile>, String> {
    Ok(Vec::new())
}
