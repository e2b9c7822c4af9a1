//! `wrenchwalk check`: an independent stability auditor for a walking pattern.
//!
//! It reads a pattern file (as `wrenchwalk walk` writes it, or any tool that writes the same
//! columns) and the scenario it is meant for, recomputes the motion from the pelvis poses and
//! joint angles alone ([`audit`]), and reports per phase the smallest stability margin, every
//! sample that fails and why, and how far the pattern's own CoM columns are from the whole-body
//! CoM of its joint angles. Besides the per-sample physics it checks the file itself: that it
//! is whole (`completeness`), that no rows are missing (`timing`), that its columns agree
//! with its joint angles and with each other (`columns`) and its footholds with the plan
//! (`footholds`); every tolerance is finite and bounded (`settings`). It fails a pattern whose
//! joint torques exceed their URDF effort limits (`torques`) or whose CoM acceleration steps
//! faster than the jerk bound (`jerk`), and reports each joint's peak torque and the largest
//! jerk.

mod audit;
mod columns;
mod completeness;
mod doc;
mod figures;
mod footholds;
mod jerk;
mod landing;
mod report;
mod settings;
mod timing;
mod torques;

use std::path::PathBuf;

pub(crate) use audit::audit_torques;
pub use audit::{AuditReport, Failure, FailureKind, PhaseAudit, audit};
pub use figures::{FIGURE_NAMES, Figure, LOAD_WORTH_DRAWING, torque_figures};
pub use jerk::JerkAudit;
pub use landing::LandingAudit;
pub use settings::AuditSettings;
pub(crate) use settings::{jerk_option, tolerance_option};
pub use torques::{JointTorque, TorqueAudit, TorqueSample};
use wrenchwalk_io::{IoError, load_scenario, read_pattern};

use crate::error::CliError;
use crate::outdir::OutputFolder;

/// What `wrenchwalk check` was asked for.
#[derive(Debug, Clone)]
pub(crate) struct CheckRequest {
    /// The pattern file (CSV).
    pub(crate) pattern: PathBuf,
    /// A scenario file or the name of a built-in.
    pub(crate) scenario: String,
    /// Tolerances.
    pub(crate) settings: AuditSettings,
    /// A folder for the report (`audit.json`) and the torque pictures, when asked for.
    pub(crate) out: Option<PathBuf>,
}

/// The report file of `check --out`.
const REPORT_FILE: &str = "audit.json";

/// Reads the pattern and the scenario and audits; writes `--out` when asked for, and returns
/// the files written there.
pub(crate) fn run(request: &CheckRequest) -> Result<(AuditReport, Vec<PathBuf>), CliError> {
    let name = request.pattern.display().to_string();
    // The folder is checked before the (long) audit: a refused --out costs nothing.
    let mut folder = match &request.out {
        Some(out) => Some(OutputFolder::create(out, "wrenchwalk check")?),
        None => None,
    };
    let text = std::fs::read_to_string(&request.pattern)
        .map_err(|e| IoError::file(&request.pattern, e))?;
    let table = read_pattern(&text, &name)?;
    let loaded = load_scenario(&request.scenario)?;
    crate::console::robot_warnings(&loaded.scenario.robot.urdf, &loaded.robot);
    let report = audit(&table, &loaded, &request.settings)?;
    let Some(mut folder) = folder.take() else {
        return Ok((report, Vec::new()));
    };
    folder.write(REPORT_FILE, format!("{:#}\n", report.to_json()))?;
    if let Some(torques) = &report.torques {
        let title = loaded.scenario.name.clone().unwrap_or(name);
        for (file, svg) in figures::torque_figures(&table, &loaded, torques, &title)? {
            folder.write(&file, svg)?;
        }
    }
    let written = folder.commit()?;
    Ok((report, written))
}
