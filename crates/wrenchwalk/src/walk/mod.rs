//! `wrenchwalk walk`: generate a walking pattern and write it with its summary and pictures;
//! for several scenarios, one subfolder each, generated in parallel.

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
    /// Scenario files or built-in names; none for the default built-in. With more than one,
    /// each writes the subfolder of `out` [`folder_name`] gives it.
    pub scenarios: Vec<String>,
    /// How many scenarios are generated at once (default: one per core).
    pub jobs: Option<usize>,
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

/// The subfolder a scenario writes when several are walked: a built-in's name, a file's name
/// without its extension.
pub(crate) fn folder_name(scenario: &str) -> String {
    let path = Path::new(scenario);
    if path.is_file() {
        path.file_stem().map_or_else(
            || scenario.to_string(),
            |s| s.to_string_lossy().into_owned(),
        )
    } else {
        scenario.to_string()
    }
}

/// One scenario generated, with the files it writes (relative to its folder; `true` marks
/// the file that differs between runs).
struct Walked {
    generated: Generated,
    seconds: f64,
    files: Vec<(String, String, bool)>,
}

/// Loads the scenarios, generates their patterns (`jobs` at a time), and writes each one's
/// `pattern.csv` (or `.json`), `summary.json`, `timing.json`, `com.svg`, `top.svg` and, for a
/// built-in, its input files under `scenario/`: into `out` for one scenario, into
/// `out/<name>/` ([`folder_name`]) for several. `out` is replaced whole
/// ([`crate::outdir`]), and nothing is written unless every scenario generates; the error is
/// then the first scenario's, in the order given.
pub(crate) fn run(request: &WalkRequest) -> Result<Vec<WalkOutcome>, CliError> {
    let scenarios: Vec<Option<&str>> = if request.scenarios.is_empty() {
        vec![None]
    } else {
        request.scenarios.iter().map(|s| Some(s.as_str())).collect()
    };
    let folders: Vec<PathBuf> = if scenarios.len() == 1 {
        vec![PathBuf::new()]
    } else {
        let names: Vec<String> = request.scenarios.iter().map(|s| folder_name(s)).collect();
        for (i, name) in names.iter().enumerate() {
            if let Some(j) = names[..i].iter().position(|n| n == name) {
                return Err(CliError::Invalid {
                    file: request.scenarios[i].clone(),
                    field: "scenario".into(),
                    message: format!(
                        "writes {}, as `{}` before it does: give the scenarios distinct names",
                        request.out.join(name).display(),
                        request.scenarios[j]
                    ),
                });
            }
        }
        names.into_iter().map(PathBuf::from).collect()
    };
    let jobs = request.jobs.unwrap_or_else(rayon::current_num_threads);
    // Before the work: a `--out` that may not be replaced is refused at once.
    let mut folder = OutputFolder::create(&request.out, "wrenchwalk walk")?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| CliError::Invalid {
            file: "--jobs".into(),
            field: "jobs".into(),
            message: format!("cannot start {jobs} threads: {e}"),
        })?;
    // Loaded first (quickly, in order), then generated longest first: a scenario's cost
    // grows with its steps. A scenario that does not load keeps its error for its turn.
    let loaded: Vec<Result<Loaded, CliError>> = scenarios.iter().map(|s| load_one(*s)).collect();
    let steps = |l: &Result<Loaded, CliError>| l.as_ref().map_or(0, |l| l.0.footsteps.steps.len());
    let walked = wrenchwalk_io::longest_first(&pool, &loaded, steps, |l| {
        l.as_ref().ok().map(|l| walk_one(l, request))
    });
    // The first error in the order given, whether the scenario did not load or not generate.
    let mut generated = Vec::new();
    for (l, w) in loaded.into_iter().zip(walked) {
        l?;
        generated.extend(w.transpose()?);
    }
    let walked = generated;
    let mut outcomes = Vec::new();
    for (walk, sub) in walked.into_iter().zip(&folders) {
        let mut written = Vec::new();
        for (name, text, varying) in &walk.files {
            let path = sub.join(name);
            let path = path.to_string_lossy();
            let file = if *varying {
                folder.write_varying(&path, text)?
            } else {
                folder.write(&path, text)?
            };
            // The scenario's files are listed as their folder.
            if !name.starts_with("scenario/") {
                written.push(file);
            }
        }
        if walk
            .files
            .iter()
            .any(|(name, _, _)| name.starts_with("scenario/"))
        {
            written.push(request.out.join(sub).join("scenario"));
        }
        outcomes.push(WalkOutcome {
            generated: walk.generated,
            seconds: walk.seconds,
            written,
        });
    }
    folder.commit()?;
    Ok(outcomes)
}

/// A scenario loaded: itself, its label for messages and titles, and its built-in name.
type Loaded<'a> = (Scenario, String, Option<&'a str>);

/// Loads one scenario (`None`: the default built-in).
fn load_one(scenario: Option<&str>) -> Result<Loaded<'_>, CliError> {
    Ok(match scenario {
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
    })
}

/// Generates one loaded scenario and makes its files.
fn walk_one(
    (scenario, label, built_in): &Loaded,
    request: &WalkRequest,
) -> Result<Walked, CliError> {
    let built_in = *built_in;
    let options = Options {
        angular_momentum: request.angular_momentum,
        whole_body_com: request.whole_body_com,
        swing_margin: request.swing_margin,
        ..Options::default()
    };
    let start = Instant::now();
    let body = scenario.body().map_err(CliError::from)?;
    crate::console::robot_warnings(&scenario.robot.urdf, &body.robot);
    let generated = match request.solver {
        SolverChoice::Auto => generate_with_body(
            scenario,
            &body,
            &wrenchwalk_distance::AutoProjector::default(),
            &options,
        ),
        SolverChoice::Native => generate_with_body(
            scenario,
            &body,
            &wrenchwalk_distance::ZhengChew::default(),
            &options,
        ),
        SolverChoice::Clarabel => generate_with_body(
            scenario,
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
            format!("{:#}\n", summary(&generated, label)),
        ),
        (
            "timing.json",
            format!("{:#}\n", timing(&generated, seconds)),
        ),
        ("com.svg", com_plot(&generated.pattern, &title)),
        ("top.svg", top_view(&generated.pattern, &title)),
    ];
    let mut made: Vec<(String, String, bool)> = outputs
        .into_iter()
        .map(|(name, text)| (name.to_string(), text, name == "timing.json"))
        .collect();
    made.extend(files.into_iter().map(|(name, text)| (name, text, false)));
    Ok(Walked {
        generated,
        seconds,
        files: made,
    })
}
