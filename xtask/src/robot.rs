//! Generated robot fixtures and figures (`fixtures/robots/`, `docs/figures/robot-*.svg`).

use crate::generated::GeneratedFile;

/// The robot fixture files.
pub fn fixtures() -> Result<Vec<GeneratedFile>, String> {
    Ok(Vec::new())
}

/// The robot figures for `docs/`.
pub fn figures() -> Result<Vec<GeneratedFile>, String> {
    Ok(Vec::new())
}
