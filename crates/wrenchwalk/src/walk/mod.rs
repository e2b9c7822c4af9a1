//! `wrenchwalk walk`: generate a walking pattern and write it with its summary and pictures.

use std::path::{Path, PathBuf};
use std::time::Instant;

use wrenchwalk_io::{
    DEFAULT_SCENARIO, IoError, built_in_path, built_in_source, com_plot, summary, to_csv, to_json,
    top_view, write_built_in,
};
use wrenchwalk_pattern::{Generated, Options, Scenario, generate};

use crate::error::CliError;
use crate::query::SolverChoice;

/// Writes each `(file name, contents)` into `dir` (created if missing); returns the paths.
pub(crate) fn write_outputs(
    dir: &Path,
    files: impl IntoIterator<Item = (&'static str, String)>,
) -> Result<Vec<PathBuf>, CliError> {
    std::fs::create_dir_all(dir).map_err(|e| IoError::file(dir, e))?;
    let mut written = Vec::new();
    for (name, text) in files {
        let target = dir.join(name);
        std::fs::write(&target, text).map_err(|e| IoError::file(&target, e))?;
        written.push(target);
    }
    Ok(written)
}

/// What `wrenchwalk walk` was asked for.
#[derive(Debug, Clone)]
pub(crate) struct WalkRequest {
    /// A scenario file, or a built-in name; `None` for the default built-in.
    pub scenario: Option<String>,
    /// Output directory.
    pub out: PathBuf,
    /// The solver.
    pub solver: SolverChoice,
    /// Write the pattern as JSON instead of CSV.
    pub json: bool,
    /// Include `w_A` in the criterion (default on).
    pub angular_momentum: bool,
    /// Track the whole-body CoM (default on); off, the paper's CoM fixed at the hip.
    pub whole_body_com: bool,
    /// The swing margin floor, a fraction of the static margin ([`Options::swing_margin`]).
    pub swing_margin: f64,
}

/// The result of a walk: the pattern and the files written.
pub(crate) struct WalkOutcome {
    /// The generated pattern.
    pub generated: Generated,
    /// Seconds spent generating.
    pub seconds: f64,
    /// Files written, in order.
    pub written: Vec<PathBuf>,
}

/// Loads the scenario, generates the pattern, and writes `pattern.csv` (or `.json`),
/// `summary.json`, `com.svg` and `top.svg` into `out`. Nothing is written unless generation
/// succeeds (a built-in's input files excepted, under `out/scenario/`).
pub(crate) fn run(request: &WalkRequest) -> Result<WalkOutcome, CliError> {
    let (scenario, label) = match request.scenario.as_deref() {
        Some(file) if Path::new(file).is_file() => (Scenario::from_file(file)?, file.to_string()),
        name => {
            let name = name.unwrap_or(DEFAULT_SCENARIO);
            // A built-in loads from memory; its files are written out for the user to read.
            write_built_in(name, &request.out.join("scenario"))?;
            let files = built_in_source(name)?;
            (
                Scenario::from_source(&files, built_in_path(name))?,
                format!("built-in {name}"),
            )
        }
    };
    let options = Options {
        angular_momentum: request.angular_momentum,
        whole_body_com: request.whole_body_com,
        swing_margin: request.swing_margin,
        ..Options::default()
    };
    let start = Instant::now();
    let generated = match request.solver {
        SolverChoice::Auto => generate(
            &scenario,
            &wrenchwalk_distance::AutoProjector::default(),
            &options,
        ),
        SolverChoice::Native => generate(
            &scenario,
            &wrenchwalk_distance::ZhengChew::default(),
            &options,
        ),
        SolverChoice::Clarabel => generate(
            &scenario,
            &wrenchwalk_distance::ClarabelProjector::default(),
            &options,
        ),
    }
    .map_err(CliError::from)?;
    let seconds = start.elapsed().as_secs_f64();
    let title = scenario.name.clone().unwrap_or_else(|| label.clone());
    let pattern_file = if request.json {
        "pattern.json"
    } else {
        "pattern.csv"
    };
    let files: Vec<(&str, String)> = vec![
        (
            pattern_file,
            if request.json {
                format!("{}\n", to_json(&generated.pattern))
            } else {
                to_csv(&generated.pattern)
            },
        ),
        (
            "summary.json",
            format!("{:#}\n", summary(&generated, &label, seconds)),
        ),
        ("com.svg", com_plot(&generated.pattern, &title)),
        ("top.svg", top_view(&generated.pattern, &title)),
    ];
    let written = write_outputs(&request.out, files)?;
    Ok(WalkOutcome {
        generated,
        seconds,
        written,
    })
}
