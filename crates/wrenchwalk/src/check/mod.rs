//! `wrenchwalk check`: an independent stability auditor for a walking pattern.
//!
//! It reads a pattern file (as `wrenchwalk walk` writes it, or any tool that writes the same
//! columns) and the scenario it is meant for, recomputes the motion from the pelvis poses and
//! joint angles alone ([`audit`]), and reports per phase the smallest stability margin, every
//! sample that fails and why, and how far the pattern's own CoM columns are from the whole-body
//! CoM of its joint angles. Besides the per-sample physics it checks the file itself: that it
//! is whole (`completeness`), that no rows are missing (`timing`), that its columns agree
//! with its joint angles and with each other (`columns`) and its footholds with the plan
//! (`footholds`); every tolerance is finite and bounded (`settings`). It also reports each
//! joint's peak torque against its URDF effort limit (`torques`; not yet a failure).

mod audit;
mod columns;
mod completeness;
mod doc;
mod footholds;
mod landing;
mod report;
mod settings;
mod timing;
mod torques;

use std::path::PathBuf;

pub use audit::{AuditReport, Failure, FailureKind, PhaseAudit, audit};
pub use landing::LandingAudit;
pub use settings::AuditSettings;
pub(crate) use settings::tolerance_option;
pub use torques::{JointTorque, TorqueAudit};
use wrenchwalk_io::{IoError, load_scenario, read_pattern};

use crate::error::CliError;

/// What `wrenchwalk check` was asked for.
#[derive(Debug, Clone)]
pub(crate) struct CheckRequest {
    /// The pattern file (CSV).
    pub(crate) pattern: PathBuf,
    /// A scenario file or the name of a built-in.
    pub(crate) scenario: String,
    /// Tolerances.
    pub(crate) settings: AuditSettings,
}

/// Reads the pattern and the scenario and audits.
pub(crate) fn run(request: &CheckRequest) -> Result<AuditReport, CliError> {
    let name = request.pattern.display().to_string();
    let text = std::fs::read_to_string(&request.pattern)
        .map_err(|e| IoError::file(&request.pattern, e))?;
    let table = read_pattern(&text, &name)?;
    let loaded = load_scenario(&request.scenario)?;
    crate::console::robot_warnings(&loaded.scenario.robot.urdf, &loaded.robot);
    audit(&table, &loaded, &request.settings)
}
