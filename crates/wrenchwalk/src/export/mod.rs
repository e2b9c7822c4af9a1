//! `wrenchwalk export`: a generated pattern, its robot and its terrain for other tools.
//!
//! `export mjcf` writes a MuJoCo scene (`scene.xml`: the terrain as geoms, the robot from its
//! URDF with position servos on every joint, the scenario's friction, a keyframe at the
//! pattern's first sample), the joint references (`reference.csv`) and a `README.md` saying how
//! to play them. Nothing is written unless everything could be read and checked, and `--out`
//! is replaced whole ([`crate::outdir`]).

mod mjcf;
mod readme;
mod reference;
mod settings;

use std::path::PathBuf;

use wrenchwalk_kinematics::{PackagePaths, Robot};

use wrenchwalk_io::{IoError, PatternTable, load_scenario, read_pattern};

use crate::error::CliError;
use crate::outdir::OutputFolder;
pub(crate) use mjcf::Servo;
use mjcf::{SceneInput, Start};
pub(crate) use readme::readme;
use reference::reference_csv;
pub use settings::SceneSetting;

/// The default position gain of the servos, N·m/rad: an open-loop playback keeps the planned
/// posture under load through the joints' stiffness alone; at 2e4 the whole robot rocks on its
/// stance foot and the built-in walks drift centimetres off the plan (the reason in full:
/// [`settings`]).
pub(crate) const DEFAULT_KP: f64 = 1e5;
/// The default armature of every joint, kg·m²: a geared motor's reflected rotor inertia.
pub(crate) const DEFAULT_ARMATURE: f64 = 0.01;
/// The default damping ratio of the servos (critical).
pub(crate) const DEFAULT_DAMPING_RATIO: f64 = 1.0;
/// The default simulation time step, seconds: short enough for [`DEFAULT_KP`] on the
/// lightest joints (about ten steps per period of a toe's servo).
pub(crate) const DEFAULT_TIMESTEP: f64 = 2e-4;

/// The largest `--kp`, N·m/rad: 100 times [`DEFAULT_KP`]. At it, a joint of the default
/// armature alone oscillates with a period of 0.2 ms, twenty steps of [`MIN_TIMESTEP`]; a stiffer
/// servo has no time step MuJoCo integrates stably.
pub(crate) const MAX_KP: f64 = 1e7;
/// The largest `--damping-ratio`: ten times critical; beyond it a servo barely moves within a
/// step's time and tracks nothing.
pub(crate) const MAX_DAMPING_RATIO: f64 = 10.0;
/// The largest `--armature`, kg·m²: about the whole 75 kg robot's inertia about a hip; more
/// would be the motors' dynamics, not the robot's.
pub(crate) const MAX_ARMATURE: f64 = 10.0;
/// The smallest `--timestep`, seconds: as the replay's [`wrenchwalk_sim::MIN_TIME_STEP`], ten
/// times any servo loop's rate.
pub(crate) const MIN_TIMESTEP: f64 = wrenchwalk_sim::MIN_TIME_STEP;
/// The largest `--timestep`, seconds: as the replay's [`wrenchwalk_sim::MAX_TIME_STEP`]; coarser,
/// a landing foot sinks into the terrain.
pub(crate) const MAX_TIMESTEP: f64 = wrenchwalk_sim::MAX_TIME_STEP;
/// The most MuJoCo steps the exported reference lasts (its duration over `--timestep`): the
/// replay's cap, [`wrenchwalk_sim::MAX_STEPS`], so that the README's playing loop ends in
/// the same bounded time. The pattern's samples and duration are bounded as a replay's too
/// ([`wrenchwalk_sim::MAX_SAMPLES`], [`wrenchwalk_sim::MAX_DURATION`]).
pub(crate) const MAX_STEPS: usize = wrenchwalk_sim::MAX_STEPS;

/// What `wrenchwalk export mjcf` was asked for.
#[derive(Debug, Clone)]
pub(crate) struct MjcfRequest {
    /// The pattern CSV written by `wrenchwalk walk`.
    pub pattern: PathBuf,
    /// The scenario the pattern was generated for: a file, or a built-in name.
    pub scenario: String,
    /// Output directory.
    pub out: PathBuf,
    /// The servos' gains.
    pub servo: Servo,
    /// Simulation time step, seconds.
    pub timestep: f64,
    /// Explicit package directories for the URDF's mesh references, searched first.
    pub package_paths: Vec<PathBuf>,
    /// Write primitive collision shapes only (no mesh assets).
    pub no_meshes: bool,
}

/// The files written by an export.
#[derive(Debug, Clone)]
pub(crate) struct ExportOutcome {
    /// Files written, in order.
    pub written: Vec<PathBuf>,
    /// Number of position servos in the scene.
    pub actuators: usize,
    /// Number of reference samples.
    pub samples: usize,
}

/// `value` of `option` if it is finite and in `[least, most]` (above `least` unless
/// `least_allowed`); the error names the option and the bound.
fn bounded(
    value: f64,
    option: &str,
    least: f64,
    least_allowed: bool,
    most: f64,
) -> Result<f64, CliError> {
    let low_ok = if least_allowed {
        value >= least
    } else {
        value > least
    };
    if value.is_finite() && low_ok && value <= most {
        Ok(value)
    } else {
        let low = if least_allowed { "from" } else { "above" };
        Err(CliError::Invalid {
            file: "command line".into(),
            field: option.into(),
            message: format!(
                "must be a number {low} {least:?} and at most {most:?}, got {value:?}"
            ),
        })
    }
}

/// Refuses a pattern longer than a replay takes: samples, duration, MuJoCo steps.
fn check_length(table: &PatternTable, timestep: f64, file: &str) -> Result<(), CliError> {
    let n = table.len();
    let duration = table.rows[n - 1].t - table.rows[0].t;
    let start = table.rows[0].t;
    let steps = duration / timestep;
    let problem = if n > wrenchwalk_sim::MAX_SAMPLES {
        Some((
            "rows",
            format!("{n} samples, more than {}", wrenchwalk_sim::MAX_SAMPLES),
        ))
    } else if !(start.abs() <= wrenchwalk_sim::MAX_DURATION) {
        Some((
            "t",
            format!(
                "starts at {start:?} s, not within ±{} s",
                wrenchwalk_sim::MAX_DURATION
            ),
        ))
    } else if !(duration <= wrenchwalk_sim::MAX_DURATION) {
        Some((
            "t",
            format!(
                "lasts {duration:?} s, longer than {} s",
                wrenchwalk_sim::MAX_DURATION
            ),
        ))
    } else if !(steps <= MAX_STEPS as f64) {
        Some((
            "t",
            format!(
                "lasts {duration:?} s, {steps:.0} steps of --timestep {timestep:?} s, more than \
                 {MAX_STEPS}; use a coarser --timestep"
            ),
        ))
    } else {
        None
    };
    match problem {
        Some((field, message)) => Err(CliError::Invalid {
            file: file.into(),
            field: field.into(),
            message,
        }),
        None => Ok(()),
    }
}

/// For each degree of freedom of `robot`, the pattern column holding its values. The columns
/// must be exactly the robot's degrees of freedom.
fn joint_columns(robot: &Robot, table: &PatternTable, file: &str) -> Result<Vec<usize>, CliError> {
    let missing: Vec<&str> = robot
        .dof_names()
        .filter(|n| !table.joint_names.iter().any(|c| c == n))
        .collect();
    let unknown: Vec<&str> = table
        .joint_names
        .iter()
        .map(String::as_str)
        .filter(|c| robot.dof_index(c).is_err())
        .collect();
    let repeated = table.joint_names.len() > robot.dof_count() && unknown.is_empty();
    if !missing.is_empty() || !unknown.is_empty() || repeated {
        let mut parts = Vec::new();
        if repeated {
            parts.push("a joint column appears twice".to_string());
        }
        if !missing.is_empty() {
            parts.push(format!("missing {}", missing.join(", ")));
        }
        if !unknown.is_empty() {
            parts.push(format!("not joints of the robot: {}", unknown.join(", ")));
        }
        return Err(CliError::Invalid {
            file: file.into(),
            field: "joint columns".into(),
            message: format!(
                "do not match the degrees of freedom of robot `{}` ({}); was the pattern \
                 generated for this scenario?",
                robot.name(),
                parts.join("; ")
            ),
        });
    }
    Ok(robot
        .dof_names()
        .map(|n| table.joint_names.iter().position(|c| c == n).unwrap_or(0))
        .collect())
}

/// The physics settings of a scene exported with the defaults of `wrenchwalk export mjcf`, each
/// with its value and the reason for it, as the export's README lists them.
pub fn mjcf_scene_settings() -> Vec<SceneSetting> {
    let servo = Servo {
        kp: DEFAULT_KP,
        damping_ratio: DEFAULT_DAMPING_RATIO,
        armature: DEFAULT_ARMATURE,
    };
    settings::scene_settings(&servo, DEFAULT_TIMESTEP, None)
}

/// Loads the pattern and the scenario, builds the scene, the references and the README, and
/// writes them (with any mesh files the robot needs) into `request.out`.
pub(crate) fn run_mjcf(request: &MjcfRequest) -> Result<ExportOutcome, CliError> {
    let servo = Servo {
        kp: bounded(request.servo.kp, "--kp", 0.0, false, MAX_KP)?,
        damping_ratio: bounded(
            request.servo.damping_ratio,
            "--damping-ratio",
            0.0,
            false,
            MAX_DAMPING_RATIO,
        )?,
        armature: bounded(
            request.servo.armature,
            "--armature",
            0.0,
            true,
            MAX_ARMATURE,
        )?,
    };
    let timestep = bounded(
        request.timestep,
        "--timestep",
        MIN_TIMESTEP,
        true,
        MAX_TIMESTEP,
    )?;
    let pattern_file = request.pattern.display().to_string();
    let text = std::fs::read_to_string(&request.pattern)
        .map_err(|e| IoError::file(&request.pattern, e))?;
    let table = read_pattern(&text, &pattern_file)?;
    check_length(&table, timestep, &pattern_file)?;
    let loaded = load_scenario(&request.scenario)?;
    crate::console::robot_warnings(&loaded.scenario.robot.urdf, &loaded.robot);
    let (scenario, robot, label) = (&loaded.scenario, &loaded.robot, loaded.label.as_str());
    let urdf = &scenario.robot.urdf;
    for sole in [&scenario.robot.left_sole, &scenario.robot.right_sole] {
        sole.resolve(robot)?;
    }
    let columns = joint_columns(robot, &table, &pattern_file)?;
    // Every pose's quaternion is a unit one: the pattern reader checks each row.
    let first = &table.rows[0];
    let soles = [&scenario.robot.left_sole, &scenario.robot.right_sole];
    let sim_error = |source| CliError::Replay {
        file: label.to_string(),
        source,
    };
    // The feet as the replay collides them: the sole rectangle where they have no primitive.
    let feet = wrenchwalk_sim::foot_collisions(
        robot,
        soles,
        Some([scenario.robot.sole_length, scenario.robot.sole_width]),
    )
    .map_err(sim_error)?;
    let paths = PackagePaths::from_env(request.package_paths.clone());
    let collisions = mjcf::collision_plan(robot, urdf, &paths, request.no_meshes, &feet)?;
    let meshes = collisions.files.clone();
    let q0: nalgebra::DVector<f64> = columns
        .iter()
        .map(|&c| first.joints[c])
        .collect::<Vec<_>>()
        .into();
    // Started as the replay starts: the lowest foot collision point on the terrain.
    let lift = wrenchwalk_sim::start_lift(
        robot,
        &scenario.terrain,
        &feet,
        &first.pelvis.isometry(),
        &q0,
        first.footholds.map(|f| f.is_some()),
    )
    .map_err(sim_error)?;
    let pelvis = nalgebra::Isometry3::translation(0.0, 0.0, lift) * first.pelvis.isometry();
    let solids = scenario.terrain.solids();
    let title = scenario.name.clone().unwrap_or_else(|| label.to_string());
    let input = SceneInput {
        title: format!("{} on {title}", robot.name()),
        provenance: format!(
            "Written by wrenchwalk export mjcf from the pattern {pattern_file} and the \
             scenario {label}: the robot from its URDF, the terrain and friction from the \
             scenario. How to play it: README.md beside this file."
        ),
        robot,
        collisions,
        soles,
        solids: &solids,
        friction: scenario.gait.friction,
        servo,
        timestep,
        start: Start {
            t: first.t,
            pelvis,
            q: q0,
        },
    };
    let mut scene = mjcf::scene(&input);
    if lift != 0.0 {
        scene.notes.push(format!(
            "The keyframe's pelvis is {} m {} the pattern's first pelvis pose, so that the \
             lowest foot collision point starts on the terrain (as `wrenchwalk replay` starts).",
            wrenchwalk_io::xml::num(lift.abs()),
            if lift > 0.0 { "above" } else { "below" }
        ));
    }
    let dofs: Vec<&str> = robot.dof_names().collect();
    let mut files: Vec<(String, Vec<u8>)> = vec![
        ("scene.xml".into(), scene.xml.into_bytes()),
        (
            "reference.csv".into(),
            reference_csv(&table, &dofs, &columns).into_bytes(),
        ),
        (
            "README.md".into(),
            readme(&readme::ReadmeFacts {
                title: &input.title,
                pattern: &pattern_file,
                scenario: label,
                actuators: dofs.len(),
                samples: table.len(),
                duration: table.rows[table.len() - 1].t - first.t,
                servo,
                timestep,
                friction: input.friction,
                notes: &scene.notes,
            })
            .into_bytes(),
        ),
    ];
    for m in meshes {
        let bytes = std::fs::read(&m.source).map_err(|e| IoError::file(&m.source, e))?;
        files.push((m.target, bytes));
    }
    let actuators = dofs.len();

    let mut folder = OutputFolder::create(&request.out, "wrenchwalk export mjcf")?;
    let mut written = Vec::new();
    for (name, bytes) in files {
        written.push(folder.write(&name, bytes)?);
    }
    folder.commit()?;
    Ok(ExportOutcome {
        written,
        actuators,
        samples: table.len(),
    })
}

#[cfg(test)]
mod bounds_tests {
    use super::*;

    #[test]
    fn the_help_states_every_bound() {
        let help = crate::cli::long_help(&["export", "mjcf"]);
        crate::cli::assert_states_bounds(
            &help,
            &[
                ("1e7", MAX_KP),
                ("above 0 and at most 10", MAX_DAMPING_RATIO),
                ("from 0 to 10", MAX_ARMATURE),
                ("1e-5 to", MIN_TIMESTEP),
                ("0.01", MAX_TIMESTEP),
                ("2000000 of them", MAX_STEPS as f64),
                ("2000 s", wrenchwalk_sim::MAX_DURATION),
                ("100000 samples", wrenchwalk_sim::MAX_SAMPLES as f64),
            ],
        );
    }
}
