//! `wrenchwalk check`: the auditor of wrenchwalk-io ([`wrenchwalk_io::check`]) on a pattern
//! file and a scenario, its report printed and, with `--out`, written with the torque
//! pictures.

use std::path::PathBuf;

use wrenchwalk_io::check::{AuditReport, AuditSettings, audit, torque_figures};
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
        for (file, svg) in torque_figures(&table, &loaded, torques, &title)? {
            folder.write(&file, svg)?;
        }
    }
    let written = folder.commit()?;
    Ok((report, written))
}
