//! `wrenchwalk export`: a generated pattern, its robot and its terrain for other tools.
//!
//! `export mjcf` writes a MuJoCo scene (`scene.xml`: the terrain as geoms, the robot from its
//! URDF with position servos on every joint, the scenario's friction, a keyframe at the
//! pattern's first sample), the joint references (`reference.csv`) and a `README.md` saying how
//! to play them. Nothing is written unless everything could be read and checked.

mod mjcf;
mod readme;
mod reference;

use std::path::PathBuf;

use wrenchwalk_kinematics::Robot;

use wrenchwalk_io::{IoError, PatternTable, load_scenario, read_pattern};

use crate::error::CliError;
pub(crate) use mjcf::Servo;
use mjcf::{SceneInput, Start};
pub(crate) use readme::readme;
use reference::reference_csv;

/// The default position gain of the servos, N·m/rad: the fixture humanoid (75 kg) tracks its
/// joint references to within about 0.01 rad with it.
pub(crate) const DEFAULT_KP: f64 = 20000.0;
/// The default armature of every joint, kg·m²: a geared motor's reflected rotor inertia.
pub(crate) const DEFAULT_ARMATURE: f64 = 0.01;
/// The default damping ratio of the servos (critical).
pub(crate) const DEFAULT_DAMPING_RATIO: f64 = 1.0;
/// The default simulation time step, seconds.
pub(crate) const DEFAULT_TIMESTEP: f64 = 0.001;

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

fn option_value(value: f64, option: &str, ok: bool, what: &str) -> Result<f64, CliError> {
    if value.is_finite() && ok {
        Ok(value)
    } else {
        Err(CliError::Invalid {
            file: "command line".into(),
            field: option.into(),
            message: format!("must be a {what} number, got {value}"),
        })
    }
}

fn positive(value: f64, option: &str) -> Result<f64, CliError> {
    option_value(value, option, value > 0.0, "positive")
}

fn non_negative(value: f64, option: &str) -> Result<f64, CliError> {
    option_value(value, option, value >= 0.0, "non-negative")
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

/// Loads the pattern and the scenario, builds the scene, the references and the README, and
/// writes them (with any mesh files the robot needs) into `request.out`.
pub(crate) fn run_mjcf(request: &MjcfRequest) -> Result<ExportOutcome, CliError> {
    let servo = Servo {
        kp: positive(request.servo.kp, "--kp")?,
        damping_ratio: positive(request.servo.damping_ratio, "--damping-ratio")?,
        armature: non_negative(request.servo.armature, "--armature")?,
    };
    let timestep = positive(request.timestep, "--timestep")?;
    let pattern_file = request.pattern.display().to_string();
    let text = std::fs::read_to_string(&request.pattern)
        .map_err(|e| IoError::file(&request.pattern, e))?;
    let table = read_pattern(&text, &pattern_file)?;
    let loaded = load_scenario(&request.scenario)?;
    let (scenario, robot, label) = (&loaded.scenario, &loaded.robot, loaded.label.as_str());
    let urdf = &scenario.robot.urdf;
    for sole in [&scenario.robot.left_sole, &scenario.robot.right_sole] {
        robot.link_index(sole)?;
    }
    let columns = joint_columns(robot, &table, &pattern_file)?;
    let first = &table.rows[0];
    let norm = first.pelvis.values()[3..]
        .iter()
        .map(|x| x * x)
        .sum::<f64>()
        .sqrt();
    if (norm - 1.0).abs() > 1e-6 {
        return Err(CliError::Invalid {
            file: pattern_file.clone(),
            field: "first sample, pelvis_qw..pelvis_qz".into(),
            message: format!("not a unit quaternion (norm {norm})"),
        });
    }
    let (robot_meshes, meshes) = mjcf::mesh_assets(robot, urdf)?;
    let solids = scenario.terrain.solids();
    let title = scenario.name.clone().unwrap_or_else(|| label.to_string());
    let joints = &first.joints;
    let input = SceneInput {
        title: format!("{} on {title}", robot.name()),
        provenance: format!(
            "Written by wrenchwalk export mjcf from the pattern {pattern_file} and the \
             scenario {label}: the robot from its URDF, the terrain and friction from the \
             scenario. How to play it: README.md beside this file."
        ),
        robot,
        robot_meshes,
        soles: [&scenario.robot.left_sole, &scenario.robot.right_sole],
        solids: &solids,
        friction: scenario.gait.friction,
        servo,
        timestep,
        start: Start {
            t: first.t,
            pelvis: first.pelvis.isometry(),
            q: columns
                .iter()
                .map(|&c| joints[c])
                .collect::<Vec<_>>()
                .into(),
        },
    };
    let scene = mjcf::scene(&input);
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

    let mut written = Vec::new();
    for (name, bytes) in files {
        let target = request.out.join(name);
        if let Some(dir) = target.parent() {
            std::fs::create_dir_all(dir).map_err(|e| IoError::file(dir, e))?;
        }
        std::fs::write(&target, bytes).map_err(|e| IoError::file(&target, e))?;
        written.push(target);
    }
    Ok(ExportOutcome {
        written,
        actuators,
        samples: table.len(),
    })
}
