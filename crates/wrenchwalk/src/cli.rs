//! The command line: its arguments, and which module runs each command.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use wrenchwalk_io::IoError;

use crate::console;
use crate::error::CliError;
use crate::export;
use crate::replay::{self, ReplayArgs};
use crate::walk;
use wrenchwalk_io::query::{self, ConeQuery, RayQuery};

/// Walking patterns for biped robots on uneven terrain, by the contact-wrench-cone criterion.
#[derive(Debug, Parser)]
#[command(name = "wrenchwalk", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Generate a stable walking pattern for a scenario (robot, terrain, footsteps, gait).
    ///
    /// Writes pattern.csv (or pattern.json), summary.json, timing.json (how long it took: the
    /// one file that differs between two runs), com.svg (CoM x, y, z against time) and top.svg
    /// (footholds, static CoM domains, CoM path) into --out. With no scenario it runs the
    /// built-in one, the paper's first slope set; a built-in's input files are written under
    /// OUT/scenario/ for you to read and copy. Several scenarios are generated in parallel
    /// (--jobs), each into OUT/NAME/ (a built-in's name, a file's name without .toml); the
    /// patterns are the ones each gives alone. --out is written whole or not at all (see
    /// README, "Output folders").
    ///
    /// Examples:
    ///   wrenchwalk walk                                  # built-in slope-set-1 → ./wrenchwalk-out/
    ///   wrenchwalk walk cylinders-60deg --out cyl        # another built-in
    ///   wrenchwalk walk my/scenario.toml --solver native # your own (see docs/scenarios.md)
    ///   wrenchwalk walk flat slope-set-1 slope-set-2 --jobs 2 --out all  # all/flat/, …
    ///
    /// Built-in scenarios: slope-set-1, slope-set-2, cylinders-60deg, flat.
    #[command(verbatim_doc_comment)]
    Walk {
        /// Scenario TOML files or names of built-in scenarios (default: slope-set-1).
        scenarios: Vec<String>,
        /// How many scenarios to generate at once (default: one per core).
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
        jobs: Option<u16>,
        /// Folder for the outputs, replaced whole (created if missing; an existing one must be
        /// empty or an earlier walk's: wrenchwalk refuses to replace a folder it did not write).
        #[arg(long, default_value = "wrenchwalk-out")]
        out: PathBuf,
        /// Which solver decides stability.
        #[arg(long, value_enum, default_value = "auto")]
        solver: SolverArg,
        /// The pattern's file format.
        #[arg(long, value_enum, default_value = "csv")]
        format: FormatArg,
        /// Leave the legs' angular momentum (w_A) out of the criterion (point-mass robot).
        #[arg(long)]
        no_angular_momentum: bool,
        /// Carry the CoM as a point fixed in the pelvis frame, as the paper does (§8.3),
        /// instead of placing the pelvis so that the whole-body CoM follows the plan.
        #[arg(long)]
        pelvis_com: bool,
        /// The stability margin every swing sample keeps, as a fraction of the margin of the
        /// weight alone over the support foot; swings are slowed until it holds. 0 is the
        /// paper's criterion (only inside the cone), which leaves a supporting foot on the
        /// verge of slipping or twisting.
        #[arg(long, value_name = "FRACTION", default_value_t = wrenchwalk_pattern::SWING_MARGIN_FRACTION, value_parser = swing_margin)]
        swing_margin: f64,
    },
    /// Write a ready scenario folder for a robot's URDF, as it comes (no edits to the file).
    ///
    /// Surveys the robot (root link and its axes, legs and whether the closed-form IK covers
    /// them, soles, mass, standing CoM height, leg reach), scales the gait to it (step length,
    /// swing height and duration against the paper's 1.75 m robot), then tries CoM heights
    /// from 95 % of standing down to 70 %, steps down to a third, lower and slower swings until one walks and passes
    /// `wrenchwalk check`. Prints what it found and chose, one line each, and writes
    /// OUT/scenarios/TERRAIN.toml, OUT/terrains/, OUT/footsteps/ (the URDF referenced by its
    /// absolute path, not copied). OUT is written whole or not at all.
    ///
    /// Examples:
    ///   wrenchwalk init talos_reduced.urdf --out talos
    ///   wrenchwalk walk talos/scenarios/flat.toml --out talos-walk
    ///   wrenchwalk init romeo.urdf --out romeo-slopes --terrain slope-set-1
    ///
    /// Sole links are found by name (l_sole, left_sole_link, ...); the sole rectangle comes
    /// from the foot's collision box, else it is guessed from the leg's reach and said so.
    #[command(verbatim_doc_comment)]
    Init {
        /// The robot's URDF file.
        urdf: PathBuf,
        /// The scenario folder to write (created if missing; an existing one must be empty or
        /// an earlier init's).
        #[arg(long)]
        out: PathBuf,
        /// The built-in terrain to place the robot on.
        #[arg(long, value_enum, default_value = "flat")]
        terrain: crate::init::TerrainChoice,
    },
    /// Audit a pattern independently: recompute the motion from its pelvis poses and joint
    /// angles alone and test every sample.
    ///
    /// By forward kinematics: the whole-body CoM, its velocity and acceleration (finite
    /// differences), the centroidal angular momentum rate L̇, the sole poses and so the
    /// contacts of the feet the pattern says are in support; then −w_G + w_L + w_A ∈ W_c by
    /// Clarabel. Also: feet below the terrain, support feet lifting, sliding or turning,
    /// joints beyond their URDF limits or speeds; the pattern complete (start → transfer ⇄
    /// swing → end, at rest on both feet at either end); no time step longer than the
    /// scenario's gait.time_step (rows missing); the CoM and sole columns the forward
    /// kinematics of the joint columns; the velocity and acceleration columns the rates of
    /// the position and velocity columns; the footholds those of the plan and the phase; unit
    /// quaternions; every joint torque (inverse dynamics) within its URDF effort limit, and
    /// no step in the CoM acceleration faster than the jerk bound (gait.max_jerk or
    /// --max-jerk). Every check and tolerance: docs/validation.md. Prints per phase the
    /// smallest margin and every failing sample with its reason; exit code 0 only when
    /// everything holds (1 otherwise, 2 for unreadable input or a bad option). The samples
    /// are decided in parallel on every core (RAYON_NUM_THREADS=N limits them to N); the
    /// report is the same whatever their number.
    ///
    /// Examples:
    ///   wrenchwalk walk && wrenchwalk check wrenchwalk-out/pattern.csv --scenario slope-set-1
    ///   wrenchwalk check my/pattern.csv --scenario my/scenario.toml --json > audit.json
    ///   wrenchwalk check wrenchwalk-out/pattern.csv --scenario flat --out audit  # + torque SVGs
    #[command(verbatim_doc_comment)]
    Check {
        /// The pattern CSV (columns as `wrenchwalk walk` writes them).
        pattern: PathBuf,
        /// The scenario the pattern is for: a scenario TOML file or a built-in name.
        #[arg(long)]
        scenario: String,
        /// Print the full report as JSON instead of the table.
        #[arg(long)]
        json: bool,
        /// How far a sole corner may be below the terrain (or above it in support, or from
        /// its foothold), m: a finite number in [0, 0.01].
        #[arg(
            long,
            value_name = "METRES",
            default_value = "0.0001",
            allow_hyphen_values = true
        )]
        contact_tolerance: String,
        /// How far the CoM and sole columns may be from the forward kinematics of the pelvis
        /// and joint columns, m: a finite number in [0, 0.01]. The default admits any tool that
        /// writes seven significant digits; `wrenchwalk walk` writes every bit.
        #[arg(
            long,
            value_name = "METRES",
            default_value = "0.000001",
            allow_hyphen_values = true
        )]
        column_tolerance: String,
        /// How far a joint's |torque| may exceed its URDF effort limit, relative to the limit:
        /// a finite number in [0, 0.01].
        #[arg(
            long,
            value_name = "FRACTION",
            default_value = "0.000001",
            allow_hyphen_values = true
        )]
        torque_tolerance: String,
        /// The bound on the CoM jerk |Δp̈|/Δt between samples, m/s³, instead of the scenario's
        /// gait.max_jerk: a positive number, or inf (unbounded, only reported).
        #[arg(long, value_name = "M/S3", allow_hyphen_values = true)]
        max_jerk: Option<String>,
        /// Skip the joint torque pass (inverse dynamics per sample): faster, and no
        /// joint_torque failures; the report then has no torques.
        #[arg(long, conflicts_with = "out")]
        no_torques: bool,
        /// A folder for audit.json (the --json report) and the torque pictures per joint group
        /// (torques-left-leg.svg, torques-right-leg.svg, torques-rest.svg: τ / effort limit
        /// against time, swings shaded), replaced whole as walk's --out.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Play a pattern on a physics simulator (rapier) and check it walks (the paper's §8).
    ///
    /// The robot of the scenario is simulated as built: a multibody with a free-floating pelvis
    /// and a position servo on every joint (5000 N·m/rad, 50 N·m·s/rad, capped at the URDF's
    /// effort limits), standing on the scenario's terrain with its friction and the engine's
    /// soft contact. The pattern's joint angles are played at the simulation rate through a
    /// stabiliser that feeds the measured CoM back through the support's exact contact wrench
    /// cone into joint torques (--open-loop: without it; --ideal: stiff, unlimited servos,
    /// still joints welded, open loop, as earlier versions replayed). Prints whether the robot fell
    /// (pelvis tilt over 30°, pelvis 0.2 m below plan, or a non-foot link on the ground), how far
    /// each foot slid while in support, and the simulated CoM against the planned CoM and
    /// against the commanded joint angles' whole-body CoM (max and RMS per axis). Writes
    /// replay.json, timing.json (wall-clock time) and replay.svg (CoM x, y, z against time:
    /// planned dashed, simulated solid, as the paper's Fig. 6) into --out. Exits with 1 when
    /// the robot fell.
    ///
    /// Example:
    ///   wrenchwalk walk flat --out flat
    ///   wrenchwalk replay flat/pattern.csv --scenario flat --out flat/replay
    ///   wrenchwalk replay flat/pattern.csv --scenario flat --push 4.0,0,-30,0
    ///   wrenchwalk replay p.csv --scenario my/scenario.toml --ideal --time-step 0.0005
    #[command(verbatim_doc_comment)]
    Replay(ReplayArgs),
    /// The statically stable CoM region over a set of contacts (paper §5), JSON in and out.
    ///
    /// Example:
    ///   echo '{"contacts":[{"position":[0.15,0.07,0],"normal":[0,0,1],"friction":0.5},
    ///     {"position":[-0.15,0.07,0],"normal":[0,0,1],"friction":0.5},
    ///     {"position":[-0.15,-0.07,0],"normal":[0,0,1],"friction":0.5},
    ///     {"position":[0.15,-0.07,0],"normal":[0,0,1],"friction":0.5}]}' | wrenchwalk domain
    ///
    /// Input: {"contacts":[...], "mass":75, "directions":64} (mass and directions optional).
    /// Output: {"empty":bool, "interior":[x,y], "center":[x,y], "polygon":[[x,y],...],
    /// "clipped":bool, "clip_radius":10}: the point the rays start from (the contacts'
    /// centroid), the chosen CoM target (the polygon's centroid), the boundary,
    /// counter-clockwise, and whether a direction was unbounded (walls, say) and so cut at
    /// clip_radius metres from the centroid.
    ///
    /// Bounds (else exit 2 naming the field): 1 to 1024 contacts; positions finite, at most
    /// 1e7 m per coordinate; normals finite, non-zero; 0 < friction <= 1e3; 0 < mass <= 1e6;
    /// directions from 3 to 4096. Trailing text after the JSON document is an error.
    #[command(verbatim_doc_comment)]
    Domain {
        /// Read the query from this file instead of stdin.
        #[arg(long, value_name = "FILE")]
        input: Option<PathBuf>,
    },
    /// Queries on a contact wrench cone, JSON in and out (for scripting from any language).
    #[command(subcommand)]
    Cone(ConeCommand),
    /// A generated pattern with its robot and terrain, for other tools.
    #[command(subcommand)]
    Export(ExportCommand),
}

#[derive(Debug, Subcommand)]
enum ExportCommand {
    /// A MuJoCo scene that plays a pattern: scene.xml, reference.csv and README.md in --out.
    ///
    /// scene.xml is one MJCF file MuJoCo loads as is: the scenario's terrain as geoms (world
    /// frame), the robot from its URDF (free root joint, hinge and slide joints with the URDF
    /// ranges, inertials, collision geoms, the soles as sites), a position servo on every joint
    /// the pattern drives, the scenario's friction, and the keyframe "start" at the pattern's
    /// first sample. reference.csv holds the joint references in actuator order (and the pelvis
    /// pose); README.md says how to play them with the mujoco Python package, and gives every
    /// setting of the scene with the reason for its value.
    ///
    /// The defaults make the built-in walks flat and slope-set-1 walk to their end when played
    /// open loop as README.md says (measured with MuJoCo 4.1; docs/validation.md):
    ///   time step 0.2 ms, integrator implicitfast: short enough for stiff servos;
    ///   servos kp 1e5 N·m/rad, critically damped, armature 0.01 kg·m²: at 2e4 the whole robot
    ///     rocks on its stance foot during every swing and the walks drift centimetres;
    ///   forcerange = the URDF's effort limits;
    ///   contacts: elliptic cones with impratio 10 (at 1 the stance feet creep down slopes),
    ///     condim 3 (sliding friction, the criterion's point contacts), the scenario's friction,
    ///     solref 0.01 1 (a sole sinks half as much as at MuJoCo's 0.02), solimp MuJoCo's.
    ///
    /// Examples:
    ///   wrenchwalk walk slope-set-1 --out walk1
    ///   wrenchwalk export mjcf walk1/pattern.csv --scenario slope-set-1 --out walk1/mjcf
    ///   python -m mujoco.viewer --mjcf=walk1/mjcf/scene.xml
    ///
    /// The scenario must be the one the pattern was generated for (a file, or a built-in:
    /// slope-set-1, slope-set-2, cylinders-60deg, flat).
    #[command(verbatim_doc_comment)]
    Mjcf {
        /// The pattern.csv written by `wrenchwalk walk`.
        pattern: PathBuf,
        /// The scenario the pattern was generated for: a TOML file or a built-in name.
        #[arg(long)]
        scenario: String,
        /// Folder for the outputs, replaced whole (created if missing; an existing one must be
        /// empty or an earlier export's).
        #[arg(long, default_value = "wrenchwalk-out/mjcf")]
        out: PathBuf,
        /// Position gain of every servo, N·m/rad (N/m for prismatic joints), above 0 and at
        /// most 1e7. The default keeps the planned posture under load in an open-loop
        /// playback; stiffer than about 3e4 needs a time step of 0.2 ms or less.
        #[arg(long, default_value_t = export::DEFAULT_KP)]
        kp: f64,
        /// Damping ratio of every servo (MuJoCo derives the velocity gain from it at the
        /// joint's inertia in the starting pose), above 0 and at most 10; more than critical
        /// lags the references.
        #[arg(long, default_value_t = export::DEFAULT_DAMPING_RATIO)]
        damping_ratio: f64,
        /// Armature of every joint (reflected rotor inertia), kg·m², from 0 to 10: without it
        /// a stiff servo on a light link (a toe, a wrist) has no stable time step.
        #[arg(long, default_value_t = export::DEFAULT_ARMATURE)]
        armature: f64,
        /// Simulation time step, seconds, from 1e-5 to 0.01; the pattern may last at most
        /// 2000000 of them (and 2000 s, 100000 samples). The default gives the lightest joint's
        /// servo at the default kp about ten steps per period.
        #[arg(long, default_value_t = export::DEFAULT_TIMESTEP)]
        timestep: f64,
        /// A folder to look for the URDF's `package://` and relative mesh files in
        /// (repeatable), searched first; then ROS_PACKAGE_PATH, AMENT_PREFIX_PATH (its share/
        /// folders) and the URDF's own folder and its ancestors. A `package://NAME/rest` is
        /// DIR/NAME/rest, or DIR/rest when DIR is named NAME.
        #[arg(long = "package-path", value_name = "DIR")]
        package_path: Vec<PathBuf>,
        /// Write the robot's primitive collision shapes only, no meshes (feet without
        /// primitives still collide as their sole rectangle).
        #[arg(long)]
        no_meshes: bool,
    },
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum SolverArg {
    /// Native Zheng-Chew solver, falling back to Clarabel.
    Auto,
    /// The native solver only.
    Native,
    /// Clarabel only (slow; the reference).
    Clarabel,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum FormatArg {
    /// One row per sample, with a header.
    Csv,
    /// {"columns": [...], "rows": [[...], ...]}.
    Json,
}

/// Input is a JSON document on stdin or in `--input FILE`; the answer is JSON on stdout.
/// Wrenches are `[fx, fy, fz, mx, my, mz]` in N and N·m, moments about `"reference"` (default
/// the world origin). `"solver"` is `"auto"` (native with Clarabel fallback, the default),
/// `"native"` or `"clarabel"`. Bad input: one line on stderr naming the field, exit code 2.
#[derive(Debug, Subcommand)]
enum ConeCommand {
    /// The nearest point of the cone to a wrench, its distance and the contact forces.
    ///
    /// Example:
    ///   echo '{"contacts":[{"position":[0,0,0],"normal":[0,0,1],"friction":0.5}],
    ///          "point":[0,0,100,0,0,0]}' | wrenchwalk cone nearest
    ///
    /// Output: {"nearest":[6],"distance":d,"inside":bool,"forces":[[fx,fy,fz],...],
    ///          "iterations":n,"solver":"native"|"clarabel"}
    ///
    /// Input: {"contacts":[{"position","normal","friction"},...], "point":[6],
    /// "solver":"auto"|"native"|"clarabel" (default auto), "reference":[x,y,z] (default the
    /// world origin; moments of point and nearest are about it)}. Membership ("inside") is
    /// decided about the contacts' centroid whatever the reference; the distance is about it.
    ///
    /// Bounds (else exit 2 naming the field): 1 to 1024 contacts; positions and reference
    /// finite, at most 1e7 m per coordinate; normals finite, non-zero; 0 < friction <= 1e3;
    /// point components at most 1e15; every contact within 1e4 m of the reference (the
    /// distance is measured about it). Trailing text after the JSON document is an error.
    /// Every number of the output is finite (never null).
    #[command(verbatim_doc_comment)]
    Nearest {
        /// Read the query from this file instead of stdin.
        #[arg(long, value_name = "FILE")]
        input: Option<PathBuf>,
    },
    /// Where the ray origin + λ·direction (λ ≥ 0) enters and leaves the cone (paper §7).
    ///
    /// Example:
    ///   echo '{"contacts":[{"position":[0,0,0],"normal":[0,0,1],"friction":0.5}],
    ///          "origin":[0,0,-1,0,0,0],"direction":[0,0,1,0,0,0]}' | wrenchwalk cone ray
    ///
    /// Output: {"lambda_min":a,"lambda_max":b|null,"empty":bool}; null λmax means unbounded;
    /// an empty ray also carries "separator", the normal of a hyperplane that proves it.
    /// λ is in units of the direction as given.
    ///
    /// Input: {"contacts":[...], "origin":[6], "direction":[6], "solver", "reference"} as
    /// for `cone nearest`. The interval does not depend on the reference: it is computed
    /// about the contacts' centroid, whatever the reference.
    ///
    /// Bounds (else exit 2 naming the field): as for `cone nearest`, origin and direction
    /// components at most 1e15, and the direction's largest component at least 1e-15.
    #[command(verbatim_doc_comment)]
    Ray {
        /// Read the query from this file instead of stdin.
        #[arg(long, value_name = "FILE")]
        input: Option<PathBuf>,
    },
}

fn read_input(input: &Option<PathBuf>) -> Result<(String, String), CliError> {
    match input {
        Some(path) => std::fs::read_to_string(path)
            .map(|text| (text, path.display().to_string()))
            .map_err(|e| IoError::file(path, e).into()),
        None => {
            let mut text = String::new();
            std::io::stdin()
                .read_to_string(&mut text)
                .map_err(|e| IoError::file(Path::new("<stdin>"), e))?;
            Ok((text, "<stdin>".into()))
        }
    }
}

/// `--swing-margin`: a fraction in [0, 1).
fn swing_margin(text: &str) -> Result<f64, String> {
    let value: f64 = text
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))?;
    if (0.0..1.0).contains(&value) {
        Ok(value)
    } else {
        Err(format!(
            "{value} is not in [0, 1): 0 is the paper's criterion, 1 allows no swing"
        ))
    }
}

/// Runs a command: its output, and the exit code when it ran (0, or 1 for a failed audit).
fn run(cli: Cli) -> Result<(String, u8), CliError> {
    match cli.command {
        Command::Check {
            pattern,
            scenario,
            json,
            contact_tolerance,
            column_tolerance,
            torque_tolerance,
            max_jerk,
            no_torques,
            out,
        } => {
            let bound = wrenchwalk_io::check::AuditSettings::MAX_DISTANCE_TOLERANCE;
            let request = crate::check::CheckRequest {
                pattern,
                scenario,
                out,
                settings: wrenchwalk_io::check::AuditSettings {
                    contact_tolerance: wrenchwalk_io::check::tolerance_option(
                        "--contact-tolerance",
                        &contact_tolerance,
                        bound,
                    )?,
                    column_tolerance: wrenchwalk_io::check::tolerance_option(
                        "--column-tolerance",
                        &column_tolerance,
                        bound,
                    )?,
                    torque_tolerance: wrenchwalk_io::check::tolerance_option(
                        "--torque-tolerance",
                        &torque_tolerance,
                        wrenchwalk_io::check::AuditSettings::MAX_RELATIVE_TOLERANCE,
                    )?,
                    max_jerk: max_jerk
                        .as_deref()
                        .map(wrenchwalk_io::check::jerk_option)
                        .transpose()?,
                    torques: !no_torques,
                    ..Default::default()
                },
            };
            let (report, written) = crate::check::run(&request)?;
            let text = if json {
                format!("{:#}", report.to_json())
            } else {
                let mut text = report.table().trim_end().to_string();
                if let Some(out) = &request.out {
                    let names: Vec<String> = written
                        .iter()
                        .filter_map(|p| p.file_name())
                        .map(|n| n.to_string_lossy().into_owned())
                        .collect();
                    text.push_str(&format!("\nwrote {}: {}", out.display(), names.join(", ")));
                }
                text
            };
            Ok((text, if report.passed() { 0 } else { 1 }))
        }
        Command::Init { urdf, out, terrain } => {
            let request = crate::init::InitRequest { urdf, out, terrain };
            let mut lines = Vec::new();
            let done = crate::init::run(&request, &mut |line| lines.push(line.to_owned()));
            if done.is_err() && !lines.is_empty() {
                // What it found is printed even when no gait works: it says why.
                let _ = console::print(&lines.join("\n"));
            }
            done?;
            Ok((lines.join("\n"), 0))
        }
        Command::Walk {
            scenarios,
            jobs,
            out,
            solver,
            format,
            no_angular_momentum,
            pelvis_com,
            swing_margin,
        } => {
            let request = walk::WalkRequest {
                scenarios,
                jobs: jobs.map(usize::from),
                out,
                solver: match solver {
                    SolverArg::Auto => query::SolverChoice::Auto,
                    SolverArg::Native => query::SolverChoice::Native,
                    SolverArg::Clarabel => query::SolverChoice::Clarabel,
                },
                json: matches!(format, FormatArg::Json),
                angular_momentum: !no_angular_momentum,
                whole_body_com: !pelvis_com,
                swing_margin,
            };
            // A progress line for runs longer than a second.
            let done = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
            let flag = done.clone();
            let what = if request.scenarios.is_empty() {
                wrenchwalk_io::DEFAULT_SCENARIO.to_string()
            } else {
                request.scenarios.join(", ")
            };
            let progress = std::thread::spawn(move || {
                for _ in 0..10 {
                    std::thread::sleep(std::time::Duration::from_millis(100));
                    if flag.load(std::sync::atomic::Ordering::Relaxed) {
                        return;
                    }
                }
                console::eprint(&format!("wrenchwalk: generating the walk for {what}…"));
            });
            let outcome = walk::run(&request);
            done.store(true, std::sync::atomic::Ordering::Relaxed);
            let _ = progress.join();
            let outcomes = outcome?;
            let several = outcomes.len() > 1;
            let mut text = String::new();
            for (k, outcome) in outcomes.iter().enumerate() {
                if several {
                    text.push_str(&format!("== {}\n", request.scenarios[k]));
                }
                text.push_str(&wrenchwalk_io::summary_table(
                    &outcome.generated,
                    outcome.seconds,
                ));
                for f in &outcome.written {
                    text.push_str(&format!("wrote {}\n", f.display()));
                }
            }
            Ok((text.trim_end().to_string(), 0))
        }
        Command::Replay(args) => {
            let outcome = replay::run(&args)?;
            let mut text = if args.json {
                let mut json =
                    wrenchwalk_io::replay_json(&outcome.report, &outcome.settings, &outcome.label);
                json["timing"] = wrenchwalk_io::replay_timing(&outcome.report);
                format!("{json:#}\n")
            } else {
                replay::table(&outcome)
            };
            for f in &outcome.written {
                text.push_str(&format!("wrote {}\n", f.display()));
            }
            // A fall is a result, not an error: the table says when and why; the exit code 1.
            let code = u8::from(outcome.report.fell.is_some());
            Ok((text.trim_end().to_string(), code))
        }
        Command::Domain { input } => {
            let (text, source) = read_input(&input)?;
            let q: query::DomainQuery = query::parse(&text, &source)?;
            Ok((query::domain(&q, &source)?.to_string(), 0))
        }
        Command::Cone(ConeCommand::Nearest { input }) => {
            let (text, source) = read_input(&input)?;
            let q: ConeQuery = query::parse(&text, &source)?;
            Ok((query::nearest(&q, &source)?.to_string(), 0))
        }
        Command::Export(ExportCommand::Mjcf {
            pattern,
            scenario,
            out,
            kp,
            damping_ratio,
            armature,
            timestep,
            package_path,
            no_meshes,
        }) => {
            let outcome = export::run_mjcf(&export::MjcfRequest {
                pattern,
                scenario,
                out,
                servo: export::Servo {
                    kp,
                    damping_ratio,
                    armature,
                },
                timestep,
                package_paths: package_path,
                no_meshes,
            })?;
            let mut text = format!(
                "MuJoCo scene with {} position servos and {} reference samples\n",
                outcome.actuators, outcome.samples
            );
            for f in &outcome.written {
                text.push_str(&format!("wrote {}\n", f.display()));
            }
            Ok((text.trim_end().to_string(), 0))
        }
        Command::Cone(ConeCommand::Ray { input }) => {
            let (text, source) = read_input(&input)?;
            let q: RayQuery = query::parse(&text, &source)?;
            Ok((query::ray(&q, &source)?.to_string(), 0))
        }
    }
}

/// Runs the program on its command line: prints the output (or the error, one line on
/// stderr) and returns the exit code. Everything printed goes through [`console`]: a reader
/// that closed stdout early ends the program quietly with [`console::CLOSED_PIPE_EXIT`].
pub(crate) fn main() -> ExitCode {
    let (text, code) = match Cli::try_parse() {
        // `--help`, `--version` and usage errors: clap's text, its exit code.
        Err(e) => {
            let text = e.render().to_string();
            let code = u8::try_from(e.exit_code()).unwrap_or(2);
            if e.use_stderr() {
                console::eprint(text.trim_end());
                return ExitCode::from(code);
            }
            (text.trim_end().to_string(), code)
        }
        Ok(cli) => match run(cli) {
            Ok(done) => done,
            Err(e) => {
                console::eprint(&format!("wrenchwalk: {e}"));
                return ExitCode::from(e.exit_code());
            }
        },
    };
    match console::print(&text) {
        Ok(()) => ExitCode::from(code),
        Err(console::PrintError::Closed) => ExitCode::from(console::CLOSED_PIPE_EXIT),
        Err(console::PrintError::Failed(e)) => {
            console::eprint(&format!("wrenchwalk: <stdout>: {e}"));
            ExitCode::FAILURE
        }
    }
}

/// The long `--help` of the subcommand at `path` (e.g. `["export", "mjcf"]`), as printed.
#[cfg(test)]
pub(crate) fn long_help(path: &[&str]) -> String {
    use clap::CommandFactory;
    let mut command = Cli::command();
    for name in path {
        command = command
            .find_subcommand(name)
            .unwrap_or_else(|| panic!("no subcommand {name}"))
            .clone();
    }
    command.render_long_help().to_string()
}

/// Each `(text, value)`: `help` contains `text`, whose last number is `value`, so that a
/// bound changed in code cannot leave the help text behind.
#[cfg(test)]
pub(crate) fn assert_states_bounds(help: &str, bounds: &[(&str, f64)]) {
    for &(text, value) in bounds {
        assert!(help.contains(text), "the help does not say {text}:\n{help}");
        let number = text
            .split_whitespace()
            .filter_map(|w| w.trim_end_matches([',', '.', ';']).parse::<f64>().ok())
            .next_back();
        assert_eq!(
            number,
            Some(value),
            "the help says {text}, the bound is {value}"
        );
    }
}
