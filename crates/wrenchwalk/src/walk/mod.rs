//! `wrenchwalk walk`: generate a walking pattern and write it with its summary and pictures.

mod csv;
mod figures;
mod read;
mod summary;

use std::path::{Path, PathBuf};
use std::time::Instant;

use wrenchwalk_pattern::{Generated, Options, Scenario, generate};

use crate::error::CliError;
use crate::query::SolverChoice;

pub use csv::{header, to_csv, to_json};
pub use figures::{com_plot, top_view};
pub use read::{FIXED_COLUMNS, PHASES, PatternTable, read_pattern};
pub use summary::{MARGIN_DEFINITION, summary, table};

/// The scenarios compiled into the program, by name: the paper's terrains and flat ground.
/// Each is written out next to the results (`<out>/scenario/`) so that a user sees the inputs
/// and can edit a copy.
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
        ($path, include_str!(concat!("../../../../fixtures/", $path)))
    };
}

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

/// Writes each `(file name, contents)` into `dir` (created if missing); returns the paths.
pub(crate) fn write_outputs(
    dir: &Path,
    files: impl IntoIterator<Item = (&'static str, String)>,
) -> Result<Vec<PathBuf>, CliError> {
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
    let mut written = Vec::new();
    for (name, text) in files {
        let target = dir.join(name);
        std::fs::write(&target, text).map_err(|e| io(&target, e))?;
        written.push(target);
    }
    Ok(written)
}

/// An I/O error on `path` as the CLI reports it.
pub(crate) fn io(path: &Path, e: std::io::Error) -> CliError {
    CliError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Writes the built-in scenario `name` (and the files it refers to) under `dir`; returns the
/// scenario file's path.
pub fn write_built_in(name: &str, dir: &Path) -> Result<PathBuf, CliError> {
    let wanted = format!("scenarios/{name}.toml");
    if !FILES.iter().any(|(p, _)| *p == wanted) {
        return Err(CliError::Invalid {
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
    let stem = name;
    for (path, text) in FILES {
        let needed = path == wanted
            || path.starts_with("robots/")
            || path == format!("terrains/{stem}.toml")
            || path == format!("footsteps/{stem}.toml");
        if needed {
            let target = dir.join(path);
            if let Some(parent) = target.parent() {
                std::fs::create_dir_all(parent).map_err(|e| io(parent, e))?;
            }
            std::fs::write(&target, text).map_err(|e| io(&target, e))?;
        }
    }
    Ok(dir.join(wanted))
}

/// A scenario with its robot, ready for the commands that take a pattern and its scenario.
#[derive(Debug)]
pub struct LoadedScenario {
    /// The scenario.
    pub scenario: Scenario,
    /// Its robot, loaded from the scenario's URDF.
    pub robot: wrenchwalk_kinematics::Robot,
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

/// Loads a scenario given as a file path or as the name of a built-in, with its robot.
/// A built-in's files are written to a temporary directory, removed when the result is dropped.
pub fn load_scenario(name_or_path: &str) -> Result<LoadedScenario, CliError> {
    let load = |path: &Path| -> Result<(Scenario, wrenchwalk_kinematics::Robot), CliError> {
        let scenario = Scenario::from_file(path)?;
        let robot = wrenchwalk_kinematics::Robot::from_urdf_file(&scenario.robot.urdf)
            .map_err(wrenchwalk_pattern::PatternError::from)?;
        Ok((scenario, robot))
    };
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

/// What `wrenchwalk walk` was asked for.
#[derive(Debug, Clone)]
pub struct WalkRequest {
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
pub struct WalkOutcome {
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
pub fn run(request: &WalkRequest) -> Result<WalkOutcome, CliError> {
    let (path, label) = match &request.scenario {
        Some(s) if Path::new(s).is_file() => (PathBuf::from(s), s.clone()),
        Some(name) => (
            write_built_in(name, &request.out.join("scenario"))?,
            format!("built-in {name}"),
        ),
        None => (
            write_built_in(DEFAULT_SCENARIO, &request.out.join("scenario"))?,
            format!("built-in {DEFAULT_SCENARIO}"),
        ),
    };
    let scenario = Scenario::from_file(&path).map_err(CliError::from)?;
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
