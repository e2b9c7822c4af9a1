//! `walk`, `walk_many`, `check` and `replay`: the command line's `walk`, `check` and `replay`
//! on a scenario given by name, path or dict, returning a `Pattern` with numpy columns and
//! the reports as dicts (the same numbers as the files the command line writes).

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wrenchwalk_distance::{AutoProjector, ClarabelProjector, ZhengChew};
use wrenchwalk_io::check::{AuditSettings, audit};
use wrenchwalk_io::query::SolverChoice;
use wrenchwalk_io::{
    IoError, LoadedScenario, PatternTable, read_pattern, replay_json, replay_pattern, summary,
    to_csv,
};
use wrenchwalk_kinematics::PackagePaths;
use wrenchwalk_pattern::{Generated, Options, PatternError, generate};
use wrenchwalk_sim::{PUSH_DURATION, Push, RobotMeshes, SimError, SimSettings};

use crate::cone::solver_named;
use crate::errors::{input, invalid, io};
use crate::json::to_python;
use crate::scenario;

/// A generated walking pattern: one row per sample (every `T` seconds), as numpy columns.
#[pyclass(frozen, module = "wrenchwalk")]
pub(crate) struct Pattern {
    generated: Generated,
    /// `built-in NAME`, the file, or `scenario dict`: the label of the summary.
    label: String,
}

/// One row per sample of `width` numbers.
fn rows<'py>(
    py: Python<'py>,
    p: &Pattern,
    width: usize,
    row: impl Fn(&wrenchwalk_pattern::Sample) -> Vec<f64>,
) -> Bound<'py, PyArray2<f64>> {
    let samples = &p.generated.pattern.samples;
    let flat: Vec<f64> = samples.iter().flat_map(row).collect();
    Array2::from_shape_vec((samples.len(), width), flat)
        .expect("one row per sample")
        .into_pyarray(py)
}

/// A pose as the pattern file's seven columns `x, y, z, qw, qx, qy, qz`.
fn pose7(p: &nalgebra::Isometry3<f64>) -> Vec<f64> {
    wrenchwalk_io::PoseColumns::from_isometry(p)
        .values()
        .to_vec()
}

#[pymethods]
impl Pattern {
    /// Sample times, s, `(n,)`.
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let s = &self.generated.pattern.samples;
        s.iter().map(|s| s.t).collect::<Vec<_>>().into_pyarray(py)
    }

    /// Each sample's phase: `"start"`, `"transfer"`, `"swing"` or `"end"`.
    #[getter]
    fn phase(&self) -> Vec<&'static str> {
        let s = &self.generated.pattern.samples;
        s.iter().map(|s| s.phase.name()).collect()
    }

    /// The index of the footstep being prepared or made, `(n,)`.
    #[getter]
    fn step<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let s = &self.generated.pattern.samples;
        s.iter()
            .map(|s| s.step as i64)
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    /// The foothold each foot stands on (left, right), −1 in the air, `(n, 2)`.
    #[getter]
    fn footholds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let s = &self.generated.pattern.samples;
        let index = |f: Option<usize>| f.map_or(-1, |i| i as i64);
        let flat: Vec<i64> = s
            .iter()
            .flat_map(|s| [index(s.left_foothold), index(s.right_foothold)])
            .collect();
        Array2::from_shape_vec((s.len(), 2), flat)
            .expect("two per sample")
            .into_pyarray(py)
    }

    /// CoM position, m, `(n, 3)`.
    #[getter]
    fn com<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self, 3, |s| s.com.position.as_slice().to_vec())
    }

    /// CoM velocity, m/s, `(n, 3)`.
    #[getter]
    fn com_velocity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self, 3, |s| s.com.velocity.as_slice().to_vec())
    }

    /// CoM acceleration, m/s², `(n, 3)`.
    #[getter]
    fn com_acceleration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self, 3, |s| s.com.acceleration.as_slice().to_vec())
    }

    /// Rate of the centroidal angular momentum `L̇`, N·m, `(n, 3)`.
    #[getter]
    fn angular_momentum_rate<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self, 3, |s| s.angular_momentum_rate.as_slice().to_vec())
    }

    /// Pelvis pose `x, y, z, qw, qx, qy, qz`, `(n, 7)`.
    #[getter]
    fn pelvis<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self, 7, |s| pose7(&s.pelvis))
    }

    /// Left sole pose `x, y, z, qw, qx, qy, qz`, `(n, 7)`.
    #[getter]
    fn left_sole<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self, 7, |s| pose7(&s.soles[0]))
    }

    /// Right sole pose `x, y, z, qw, qx, qy, qz`, `(n, 7)`.
    #[getter]
    fn right_sole<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows(py, self, 7, |s| pose7(&s.soles[1]))
    }

    /// Every joint angle, rad, `(n, dof)`, columns in `joint_names` order.
    #[getter]
    fn joints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let width = self.generated.pattern.joint_names.len();
        rows(py, self, width, |s| s.q.as_slice().to_vec())
    }

    /// The joints' URDF names, in the order of `joints`' columns.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.generated.pattern.joint_names.clone()
    }

    /// Number of footsteps.
    #[getter]
    fn steps(&self) -> usize {
        self.generated.pattern.steps
    }

    /// Duration walked, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.generated.pattern.duration()
    }

    /// The walk's `summary.json` as a dict: every foothold with its sole pose and contacts,
    /// each static CoM domain, the per-phase statistics, the CoM heights and slowdowns.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_python(py, &summary(&self.generated, &self.label))
    }

    /// The pattern as `wrenchwalk walk` writes `pattern.csv` (the text).
    fn csv(&self) -> String {
        to_csv(&self.generated.pattern)
    }

    /// Writes the pattern to `path` as `wrenchwalk walk` writes `pattern.csv`.
    fn to_csv(&self, path: std::path::PathBuf) -> PyResult<()> {
        std::fs::write(&path, to_csv(&self.generated.pattern))
            .map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("{}: {e}", path.display())))
    }

    fn __len__(&self) -> usize {
        self.generated.pattern.samples.len()
    }

    fn __repr__(&self) -> String {
        let p = &self.generated.pattern;
        format!(
            "Pattern({}: {} steps, {:.2} s, {} samples)",
            self.label,
            p.steps,
            p.duration(),
            p.samples.len()
        )
    }
}

/// The generator's options as `wrenchwalk walk`'s flags give them.
#[derive(Clone, Copy)]
struct WalkOptions {
    options: Options,
    solver: SolverChoice,
}

fn walk_options(
    solver: &str,
    angular_momentum: bool,
    whole_body_com: bool,
    swing_margin: Option<f64>,
) -> PyResult<WalkOptions> {
    let solver = solver_named(solver)?;
    let defaults = Options::default();
    Ok(WalkOptions {
        options: Options {
            angular_momentum,
            whole_body_com,
            swing_margin: swing_margin.unwrap_or(defaults.swing_margin),
            ..defaults
        },
        solver,
    })
}

/// Generates the pattern of a loaded scenario (no Python objects touched: runs detached).
fn generate_loaded(loaded: &LoadedScenario, o: &WalkOptions) -> Result<Generated, PatternError> {
    let s = &loaded.scenario;
    match o.solver {
        SolverChoice::Auto => generate(s, &AutoProjector::default(), &o.options),
        SolverChoice::Native => generate(s, &ZhengChew::default(), &o.options),
        SolverChoice::Clarabel => generate(s, &ClarabelProjector::default(), &o.options),
    }
}

/// Generates the walking pattern of `scenario` (a built-in's name, a scenario file's path, or
/// a dict of its fields), as `wrenchwalk walk` does with the same options.
#[pyfunction]
#[pyo3(signature = (scenario = None, *, solver = "auto", angular_momentum = true, whole_body_com = true, swing_margin = None))]
pub(crate) fn walk(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    solver: &str,
    angular_momentum: bool,
    whole_body_com: bool,
    swing_margin: Option<f64>,
) -> PyResult<Pattern> {
    let options = walk_options(solver, angular_momentum, whole_body_com, swing_margin)?;
    let loaded = match scenario {
        Some(s) => scenario::load(s)?,
        None => wrenchwalk_io::load_scenario(wrenchwalk_io::DEFAULT_SCENARIO).map_err(io)?,
    };
    let generated = py
        .detach(|| generate_loaded(&loaded, &options))
        .map_err(input)?;
    Ok(Pattern {
        generated,
        label: loaded.label,
    })
}

/// Generates every scenario's pattern, `threads` at a time (default: one per core), the GIL
/// released: the same patterns as `walk` one after the other, in the order given. The first
/// scenario that fails raises its error.
#[pyfunction]
#[pyo3(signature = (scenarios, threads = None, *, solver = "auto", angular_momentum = true, whole_body_com = true, swing_margin = None))]
pub(crate) fn walk_many(
    py: Python<'_>,
    scenarios: &Bound<'_, PyAny>,
    threads: Option<usize>,
    solver: &str,
    angular_momentum: bool,
    whole_body_com: bool,
    swing_margin: Option<f64>,
) -> PyResult<Vec<Pattern>> {
    let options = walk_options(solver, angular_momentum, whole_body_com, swing_margin)?;
    let loaded = scenarios
        .try_iter()?
        .map(|s| scenario::load(&s?))
        .collect::<PyResult<Vec<_>>>()?;
    if threads == Some(0) {
        return Err(invalid("threads: must be at least 1".into()));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    // Longest first (a scenario's cost grows with its steps), as `wrenchwalk walk` does.
    let steps = |l: &LoadedScenario| l.scenario.footsteps.steps.len();
    let generated = py
        .detach(|| {
            wrenchwalk_io::longest_first(&pool, &loaded, steps, |l| generate_loaded(l, &options))
        })
        .into_iter()
        .collect::<Result<Vec<_>, _>>()
        .map_err(input)?;
    Ok(generated
        .into_iter()
        .zip(loaded)
        .map(|(generated, l)| Pattern {
            generated,
            label: l.label,
        })
        .collect())
}

/// A pattern argument: a `Pattern`, or the path of a pattern CSV file.
fn table(pattern: &Bound<'_, PyAny>) -> PyResult<(PatternTable, String)> {
    if let Ok(p) = pattern.cast::<Pattern>() {
        let text = to_csv(&p.get().generated.pattern);
        let table = read_pattern(&text, "pattern").map_err(io)?;
        return Ok((table, "pattern".into()));
    }
    let path: std::path::PathBuf = pattern
        .extract()
        .map_err(|_| invalid("pattern: must be a Pattern or a pattern CSV file's path".into()))?;
    let name = path.display().to_string();
    let text = std::fs::read_to_string(&path).map_err(|e| io(IoError::file(&path, e)))?;
    let table = read_pattern(&text, &name).map_err(io)?;
    let file = path
        .file_name()
        .map_or(name.clone(), |n| n.to_string_lossy().into_owned());
    Ok((table, file))
}

/// Audits `pattern` (a `Pattern` or a pattern CSV file) against `scenario` as `wrenchwalk
/// check` does: the report (`audit.json`) as a dict; `report["passed"]` says whether it
/// passed. Keyword arguments override the auditor's tolerances (the `AuditSettings` fields,
/// e.g. `cone_tolerance=1e-6`).
#[pyfunction]
#[pyo3(signature = (pattern, scenario, **tolerances))]
pub(crate) fn check<'py>(
    py: Python<'py>,
    pattern: &Bound<'py, PyAny>,
    scenario: &Bound<'py, PyAny>,
    tolerances: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let (table, _) = table(pattern)?;
    let loaded = scenario::load(scenario)?;
    let mut settings = AuditSettings::default();
    for (k, v) in tolerances.into_iter().flat_map(|t| t.iter()) {
        let key: String = k.extract()?;
        let field = match key.as_str() {
            "contact_tolerance" => &mut settings.contact_tolerance,
            "slip_tolerance" => &mut settings.slip_tolerance,
            "joint_limit_tolerance" => &mut settings.joint_limit_tolerance,
            "cone_tolerance" => &mut settings.cone_tolerance,
            "column_tolerance" => &mut settings.column_tolerance,
            "time_step_tolerance" => &mut settings.time_step_tolerance,
            "derivative_tolerance" => &mut settings.derivative_tolerance,
            "rest_tolerance" => &mut settings.rest_tolerance,
            "torque_tolerance" => &mut settings.torque_tolerance,
            "jerk_tolerance" => &mut settings.jerk_tolerance,
            other => {
                return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                    "check() got an unexpected keyword argument {other:?}"
                )));
            }
        };
        *field = v
            .extract()
            .map_err(|_| invalid(format!("{key}: must be a number")))?;
    }
    let report = py
        .detach(|| audit(&table, &loaded, &settings))
        .map_err(io)?;
    to_python(py, &report.to_json())
}

/// Plays `pattern` (a `Pattern` or a pattern CSV file) on the physics simulator as `wrenchwalk
/// replay` does, on the robot as built by default (every joint servoed at 5000 N·m/rad and
/// 50 N·m·s/rad, capped at its URDF effort limit, closed loop): the report (`replay.json`) as a
/// dict; `report["fell"]` is `None` when the robot walked to the end. `ideal=True` replays
/// the stiff, unlimited, open-loop robot; `push=(t, ix, iy, iz)` pushes the pelvis with that
/// impulse (N·s) over 0.1 s from `t`; `meshes=False` collides mesh feet as the sole
/// rectangle without reading the meshes, `package_path` lists where `package://` meshes are
/// found (besides `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH`).
#[pyfunction]
#[pyo3(signature = (pattern, scenario, *, ideal = false, open_loop = false, effort_limits = true, stiffness = None, damping = None, time_step = None, substeps = None, push = None, meshes = true, package_path = Vec::new()))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn replay<'py>(
    py: Python<'py>,
    pattern: &Bound<'py, PyAny>,
    scenario: &Bound<'py, PyAny>,
    ideal: bool,
    open_loop: bool,
    effort_limits: bool,
    stiffness: Option<f64>,
    damping: Option<f64>,
    time_step: Option<f64>,
    substeps: Option<usize>,
    push: Option<(f64, f64, f64, f64)>,
    meshes: bool,
    package_path: Vec<std::path::PathBuf>,
) -> PyResult<Bound<'py, PyAny>> {
    let (table, file) = table(pattern)?;
    let loaded = scenario::load(scenario)?;
    let mut settings = if ideal {
        SimSettings::ideal()
    } else {
        SimSettings::default()
    };
    if !ideal {
        if open_loop {
            settings.stabiliser = None;
        }
        settings.effort_limits = effort_limits;
    }
    settings.stiffness = stiffness.unwrap_or(settings.stiffness);
    settings.damping = damping.unwrap_or(settings.damping);
    settings.time_step = time_step.unwrap_or(settings.time_step);
    settings.substeps = substeps.unwrap_or(settings.substeps);
    settings.push = push.map(|(time, x, y, z)| Push {
        time,
        duration: PUSH_DURATION,
        impulse: nalgebra::Vector3::new(x, y, z),
    });
    // The robot's collision meshes, found as `wrenchwalk replay --package-path` finds them.
    settings.meshes = meshes.then(|| RobotMeshes {
        urdf: loaded.scenario.robot.urdf.clone(),
        paths: PackagePaths::from_env(package_path),
    });
    match settings.validate() {
        Ok(()) => {}
        Err(SimError::InvalidSetting { field, message }) => {
            return Err(invalid(format!("{field}: {message}")));
        }
        Err(e) => return Err(input(e)),
    }
    let report = py
        .detach(|| replay_pattern(&table, &loaded, &settings))
        .map_err(|e| input(format!("{file}: replay: {e}")))?;
    let label = format!(
        "{file} on {}",
        loaded.scenario.name.clone().unwrap_or(loaded.label.clone())
    );
    to_python(py, &replay_json(&report, &settings, &label))
}
