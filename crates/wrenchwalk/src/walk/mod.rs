//! `wrenchwalk walk`: generate a walking pattern and write it with its summary and pictures.

use std::path::{Path, PathBuf};
use std::time::Instant;

use wrenchwalk_io::{
    DEFAULT_SCENARIO, built_in_files, built_in_path, built_in_source, com_plot, summary, timing,
    to_csv, to_json, top_view,
};
use wrenchwalk_pattern::{Generated, Options, Scenario, generate_with_body};

use crate::error::CliError;
use crate::outdir::OutputFolder;
use wrenchwalk_io::query::SolverChoice;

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
/// `summary.json`, `timing.json`, `com.svg`, `top.svg` and, for a built-in, its input files
/// under `scenario/` into `out`, replacing it whole ([`crate::outdir`]). Nothing is written
/// unless generation succeeds.
pub(crate) fn run(request: &WalkRequest) -> Result<WalkOutcome, CliError> {
    let (scenario, label, built_in) = match request.scenario.as_deref() {
        Some(file) if Path::new(file).is_file() => {
            (Scenario::from_file(file)?, file.to_string(), None)
        }
        name => {
            let name = name.unwrap_or(DEFAULT_SCENARIO);
            // A built-in loads from memory; its files are written out for the user to read.
            let files = built_in_source(name)?;
            (
                Scenario::from_source(&files, built_in_path(name))?,
                format!("built-in {name}"),
                Some(name),
            )
        }
    };
    let options = Options {
        angular_momentum: request.angular_momentum,
        whole_body_com: request.whole_body_com,
        swing_margin: request.swing_margin,
        ..Options::default()
    };
    // Before the work: a `--out` that may not be replaced is refused at once.
    let mut folder = OutputFolder::create(&request.out, "wrenchwalk walk")?;
    let start = Instant::now();
    let body = scenario.body().map_err(CliError::from)?;
    crate::console::robot_warnings(&scenario.robot.urdf, &body.robot);
    let generated = match request.solver {
        SolverChoice::Auto => generate_with_body(
            &scenario,
            &body,
            &wrenchwalk_distance::AutoProjector::default(),
            &options,
        ),
        SolverChoice::Native => generate_with_body(
            &scenario,
            &body,
            &wrenchwalk_distance::ZhengChew::default(),
            &options,
        ),
        SolverChoice::Clarabel => generate_with_body(
            &scenario,
            &body,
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
    let mut files: Vec<(String, String)> = Vec::new();
    if let Some(name) = built_in {
        for (path, text) in built_in_files(name)? {
            files.push((format!("scenario/{path}"), text.to_string()));
        }
    }
    let outputs: [(&str, String); 5] = [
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
            format!("{:#}\n", summary(&generated, &label)),
        ),
        (
            "timing.json",
            format!("{:#}\n", timing(&generated, seconds)),
        ),
        ("com.svg", com_plot(&generated.pattern, &title)),
        ("top.svg", top_view(&generated.pattern, &title)),
    ];
    let mut written = Vec::new();
    for (name, text) in &outputs {
        written.push(if *name == "timing.json" {
            folder.write_varying(name, text)?
        } else {
            folder.write(name, text)?
        });
    }
    // The scenario's files are listed as their folder.
    for (name, text) in &files {
        folder.write(name, text)?;
    }
    if !files.is_empty() {
        written.push(request.out.join("scenario"));
    }
    folder.commit()?;
    Ok(WalkOutcome {
        generated,
        seconds,
        written,
    })
}
