//! `wrenchwalk replay`: play a pattern on the physics simulator (rapier) and report whether the
//! robot fell, how far its feet slipped and how closely its CoM followed the plan (paper §8).

use std::path::PathBuf;

use wrenchwalk_io::{
    IoError, com_tracking, load_scenario, read_pattern, replay_json, replay_pattern, replay_timing,
};
use wrenchwalk_kinematics::PackagePaths;
use wrenchwalk_sim::{Deviation, ReplayReport, RobotMeshes, SimError, SimSettings};

use crate::error::CliError;
use crate::outdir::OutputFolder;

/// Arguments of `wrenchwalk replay`.
#[derive(Debug, Clone, clap::Args)]
pub(crate) struct ReplayArgs {
    /// A pattern.csv written by `wrenchwalk walk`: at most 100000 samples, lasting at most
    /// 2000 s from a start within ±2000 s.
    pub pattern: PathBuf,
    /// The scenario the pattern was made for (robot, terrain, friction): a scenario TOML file
    /// or the name of a built-in scenario.
    #[arg(long)]
    pub scenario: String,
    /// Folder for replay.json, timing.json and replay.svg, replaced whole (created if missing;
    /// an existing one must be empty or an earlier replay's, never a walk's folder).
    #[arg(long, default_value = "wrenchwalk-out/replay")]
    pub out: PathBuf,
    /// Physics time step, s, from 1e-5 to 0.01. The replay takes at most 2000000 steps
    /// (settle, pattern and hold), so a finer step allows a shorter pattern.
    #[arg(long, default_value_t = wrenchwalk_sim::DEFAULT_TIME_STEP)]
    pub time_step: f64,
    /// Solver substeps per time step, from 1 to 64.
    #[arg(long, default_value_t = wrenchwalk_sim::DEFAULT_SUBSTEPS)]
    pub substeps: usize,
    /// Joint servo stiffness, N·m/rad, above 0 and at most 1e8 [default: 5000, the order of a
    /// real humanoid's position servos; 100000 with --ideal].
    #[arg(long)]
    pub stiffness: Option<f64>,
    /// Joint servo damping, N·m·s/rad, from 0 to 2e6 [default: 50; 2000 with --ideal].
    #[arg(long)]
    pub damping: Option<f64>,
    /// Play the joint angles open loop, without the stabiliser (default: closed loop, the
    /// measured CoM fed back through the support's exact contact wrench cone into joint
    /// torques added to the servos). At the default servo gains the open-loop robot falls.
    #[arg(long)]
    pub open_loop: bool,
    /// Servos without torque limits (default: each capped at its URDF effort limit).
    #[arg(long)]
    pub no_effort_limits: bool,
    /// Weld rigid the joints the pattern holds still (arms, waist, head, toes) at their value
    /// (default: every joint servoed, as the robot is built). About 7× faster.
    #[arg(long)]
    pub weld_still_joints: bool,
    /// The ideal robot of earlier versions, to judge the pattern's balance alone: stiff servos
    /// (100000 N·m/rad, 2000 N·m·s/rad unless --stiffness/--damping say otherwise), no torque
    /// limits, the still joints welded, open loop.
    #[arg(long, conflicts_with_all = ["open_loop", "no_effort_limits", "weld_still_joints"])]
    pub ideal: bool,
    /// Push the pelvis: `T,IX,IY,IZ` is an impulse (IX, IY, IZ) N·s, world axes, spread over
    /// 0.1 s from reference time T s (e.g. `--push 4.0,0,-30,0`: 300 N to the right for 0.1 s
    /// at 4 s), to see whether the robot recovers.
    #[arg(long, value_name = "T,IX,IY,IZ", value_parser = parse_push)]
    pub push: Option<wrenchwalk_sim::Push>,
    /// Print the report as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// A folder to look for the URDF's `package://` and relative mesh files in (repeatable),
    /// searched first; then ROS_PACKAGE_PATH, AMENT_PREFIX_PATH (its share/ folders) and the
    /// URDF's own folder and its ancestors. Links other than the feet collide as the convex
    /// hulls of their STL and OBJ meshes; feet without primitives as the sole rectangle.
    #[arg(long = "package-path", value_name = "DIR")]
    pub package_path: Vec<PathBuf>,
    /// Collide the URDF's primitive shapes only (and the feet's sole rectangles), no meshes.
    #[arg(long)]
    pub no_meshes: bool,
}

/// The result of a replay: the report, what it was run with, the files written.
pub(crate) struct ReplayOutcome {
    /// The simulator's report.
    pub report: ReplayReport,
    /// The settings used.
    pub settings: SimSettings,
    /// What was replayed, for titles: `PATTERN on SCENARIO`.
    pub label: String,
    /// Files written.
    pub written: Vec<PathBuf>,
}

/// `--push T,IX,IY,IZ`.
fn parse_push(text: &str) -> Result<wrenchwalk_sim::Push, String> {
    let values: Vec<f64> = text
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("`{text}`: {e}; expected four numbers T,IX,IY,IZ"))?;
    let [time, ix, iy, iz] = values[..] else {
        return Err(format!(
            "`{text}`: {} numbers; expected four, T,IX,IY,IZ",
            values.len()
        ));
    };
    Ok(wrenchwalk_sim::Push {
        time,
        duration: wrenchwalk_sim::PUSH_DURATION,
        impulse: nalgebra::Vector3::new(ix, iy, iz),
    })
}

/// The settings of `args`, each checked against its bound; an error names the option.
fn settings(args: &ReplayArgs) -> Result<SimSettings, CliError> {
    let base = if args.ideal {
        SimSettings::ideal()
    } else {
        SimSettings::default()
    };
    let settings = SimSettings {
        time_step: args.time_step,
        substeps: args.substeps,
        stiffness: args.stiffness.unwrap_or(base.stiffness),
        damping: args.damping.unwrap_or(base.damping),
        effort_limits: base.effort_limits && !args.no_effort_limits,
        weld_constant_joints: base.weld_constant_joints || args.weld_still_joints,
        stabiliser: base.stabiliser.filter(|_| !args.open_loop),
        push: args.push,
        ..base
    };
    match settings.validate() {
        Ok(()) => Ok(settings),
        Err(SimError::InvalidSetting { field, message }) => Err(CliError::Invalid {
            file: "command line".into(),
            field: format!("--{}", field.replace('_', "-")),
            message,
        }),
        Err(source) => Err(CliError::Replay {
            file: "command line".into(),
            source,
        }),
    }
}

/// Loads the scenario and the pattern, replays it, writes `replay.json`, `timing.json` and
/// `replay.svg` into `--out`, replacing it whole ([`crate::outdir`]).
pub(crate) fn run(args: &ReplayArgs) -> Result<ReplayOutcome, CliError> {
    let mut settings = settings(args)?;
    let loaded = load_scenario(&args.scenario)?;
    crate::console::robot_warnings(&loaded.scenario.robot.urdf, &loaded.robot);
    let scenario = &loaded.scenario;
    settings.meshes = (!args.no_meshes).then(|| RobotMeshes {
        urdf: scenario.robot.urdf.clone(),
        paths: PackagePaths::from_env(args.package_path.clone()),
    });
    let file = args.pattern.display().to_string();
    let text =
        std::fs::read_to_string(&args.pattern).map_err(|e| IoError::file(&args.pattern, e))?;
    let table = read_pattern(&text, &file)?;
    let mut folder = OutputFolder::create(&args.out, "wrenchwalk replay")?;
    // Feet whose collision is meshes only collide as the plan's sole rectangle.
    let report = replay_pattern(&table, &loaded, &settings).map_err(|source| CliError::Replay {
        file: file.clone(),
        source,
    })?;
    settings.sole_rectangle = Some([scenario.robot.sole_length, scenario.robot.sole_width]);
    let label = format!(
        "{} on {}",
        args.pattern
            .file_name()
            .map_or_else(|| file.clone(), |n| n.to_string_lossy().into_owned()),
        scenario
            .name
            .clone()
            .unwrap_or_else(|| args.scenario.clone())
    );
    let written = vec![
        folder.write(
            "replay.json",
            format!("{:#}\n", replay_json(&report, &settings, &label)),
        )?,
        folder.write_varying("timing.json", format!("{:#}\n", replay_timing(&report)))?,
        folder.write("replay.svg", com_tracking(&report, &label))?,
    ];
    folder.commit()?;
    Ok(ReplayOutcome {
        report,
        settings,
        label,
        written,
    })
}

fn mm(v: f64) -> String {
    format!("{:.1}", v * 1e3)
}

fn axes(d: &Deviation) -> String {
    format!(
        "max x {} y {} z {} mm   rms x {} y {} z {} mm",
        mm(d.max.x),
        mm(d.max.y),
        mm(d.max.z),
        mm(d.rms.x),
        mm(d.rms.y),
        mm(d.rms.z)
    )
}

/// The one-screen summary's lines after the first: a label in a column of its own, the text
/// after it.
struct Rows(String);

impl Rows {
    fn row(&mut self, label: &str, text: impl std::fmt::Display) {
        self.0 += &format!("{label:<18} {text}\n");
    }
}

/// The one-screen summary.
pub(crate) fn table(outcome: &ReplayOutcome) -> String {
    let (r, s) = (&outcome.report, &outcome.settings);
    let mut t = Rows(format!(
        "replay of {} (rapier, dt {} ms x {} substeps, servo k {} N·m/rad, d {} N·m·s/rad)\n",
        outcome.label,
        s.time_step * 1e3,
        s.substeps,
        s.stiffness,
        s.damping
    ));
    let servos = match s.effort_limits {
        true => "servos capped at the URDF effort limits",
        false => "servos uncapped",
    };
    let joints = match s.weld_constant_joints {
        true => "the joints the pattern holds still welded",
        false => "every joint servoed",
    };
    let lp = match s.stabiliser {
        Some(_) => "closed loop (stabiliser)",
        None => "open loop",
    };
    t.row("robot", format_args!("{servos}, {joints}, {lp}"));
    let outcome_line = match &r.fell {
        None => "walked to the end".to_string(),
        Some(f) => format!("FELL at {:.3} s: {}", f.time, f.reason),
    };
    t.row(
        "result",
        format_args!(
            "{outcome_line} ({:.1} s simulated in {:.1} s, {:.2}x real time)",
            r.simulated_time,
            r.wall_time,
            r.real_time_factor()
        ),
    );
    for (side, foot) in ["left", "right"].iter().zip(&r.feet) {
        let fallback = if foot.fell_back() { " (fell back)" } else { "" };
        t.row(
            &format!("foot {side}"),
            format_args!("{}{fallback}", foot.describe()),
        );
    }
    if r.start_lift != 0.0 {
        let way = if r.start_lift > 0.0 {
            "raised"
        } else {
            "lowered"
        };
        let lift = mm(r.start_lift.abs());
        t.row(
            "start",
            format_args!("{way} {lift} mm so the lowest foot collision point is on the terrain"),
        );
    }
    if !r.meshes_left_out.is_empty() {
        let n = r.meshes_left_out.len();
        let mut named = r.meshes_left_out[..n.min(4)].join(", ");
        if n > 4 {
            named += &format!(", … {} more in replay.json", n - 4);
        }
        t.row(
            "not simulated",
            format_args!("the mesh collisions of {n} links ({named}): a fall on them shows as the pelvis's only"),
        );
    }
    for (side, slip) in ["left", "right"].iter().zip(&r.slip) {
        let (yaw, supports) = (slip.max_yaw.to_degrees(), slip.supports);
        let worst = if slip.worst_support > 0 {
            format!(
                ", the most in support {} at {:.3} s",
                slip.worst_support, slip.time
            )
        } else {
            String::new()
        };
        t.row(
            &format!("slip {side}"),
            format_args!(
                "{} mm, yaw {yaw:.2}° (over {supports} supports{worst})",
                mm(slip.max)
            ),
        );
    }
    for (side, strike) in ["left", "right"].iter().zip(&r.swing_strikes) {
        if let Some(st) = strike {
            t.row(
                &format!("swing strike {side}"),
                format_args!(
                    "touched the terrain at {:.3} s, {:.3} s before landing",
                    st.time, st.lead
                ),
            );
        }
    }
    t.row("CoM − planned", axes(&r.com_vs_plan));
    t.row("CoM − commanded", axes(&r.com_vs_commanded));
    t.row("planned − cmd. FK", axes(&r.plan_vs_commanded));
    if let Some(e) = &r.max_joint_error {
        t.row(
            "joint tracking",
            format_args!("peak {:.4} rad ({} at {:.3} s)", e.error, e.joint, e.time),
        );
    }
    if let Some(p) = r
        .peak_torques
        .iter()
        .max_by(|a, b| a.torque.total_cmp(&b.torque))
    {
        let over = r
            .peak_torques
            .iter()
            .filter(|p| p.effort_limit.is_some_and(|l| p.torque > l))
            .count();
        let limit = p.effort_limit.map_or_else(
            || "no URDF limit".to_string(),
            |l| format!("URDF limit {l:.0}"),
        );
        let capped = if s.effort_limits {
            "capped at it"
        } else {
            "uncapped"
        };
        t.row(
            "servo torque",
            format_args!(
                "peak demanded {:.0} N·m ({} at {:.3} s, {limit}); {over} joints asked for more than their limit ({capped})",
                p.torque, p.joint, p.time
            ),
        );
    }
    if let Some(s) = &r.stabiliser {
        let held = match s.max_friction_excess <= 1e-6 {
            true => "every force inside its friction cone",
            false => "A FORCE OUTSIDE ITS FRICTION CONE",
        };
        t.row(
            "stabiliser",
            format_args!(
                "{} commands ({} projected onto the cone), {held} (largest ‖f_t‖ − μ f_n {:.1e} N)",
                s.commands, s.projected, s.max_friction_excess
            ),
        );
        t.row(
            "friction asked",
            format_args!(
                "at most {:.0} % of μ by any contact (at most {:.0} % wherever the wrench allows); {} commands not spread evenly",
                100.0 * s.max_friction_share,
                100.0 * wrenchwalk_sim::FRICTION_RESERVE,
                s.uneven
            ),
        );
    }
    t.0
}

#[cfg(test)]
mod tests {
    use wrenchwalk_sim::{
        MAX_DAMPING, MAX_DURATION, MAX_SAMPLES, MAX_STEPS, MAX_STIFFNESS, MAX_SUBSTEPS,
        MAX_TIME_STEP, MIN_TIME_STEP,
    };

    #[test]
    fn a_push_is_four_numbers_spread_over_a_tenth_of_a_second() {
        let p = super::parse_push("3.0, 30,0,-1").unwrap();
        assert_eq!(p.time, 3.0);
        assert_eq!(p.duration, wrenchwalk_sim::PUSH_DURATION);
        assert_eq!(p.impulse, nalgebra::Vector3::new(30.0, 0.0, -1.0));
        for bad in ["1,2", "1,2,3,4,5", "a,0,0,0", ""] {
            let e = super::parse_push(bad).unwrap_err();
            assert!(e.contains("T,IX,IY,IZ"), "{bad}: {e}");
        }
    }

    #[test]
    fn the_help_states_every_bound() {
        let help = crate::cli::long_help(&["replay"]);
        crate::cli::assert_states_bounds(
            &help,
            &[
                ("1e-5 to", MIN_TIME_STEP),
                ("0.01", MAX_TIME_STEP),
                ("2000000 steps", MAX_STEPS as f64),
                ("64", MAX_SUBSTEPS as f64),
                ("1e8", MAX_STIFFNESS),
                ("2e6", MAX_DAMPING),
                ("100000 samples", MAX_SAMPLES as f64),
                ("2000 s", MAX_DURATION),
            ],
        );
        // The defaults the help states are the library's.
        for (said, value) in [
            ("[default: 5000,", wrenchwalk_sim::DEFAULT_STIFFNESS),
            ("[default: 50;", wrenchwalk_sim::DEFAULT_DAMPING),
            ("100000 with --ideal", wrenchwalk_sim::IDEAL_STIFFNESS),
            ("2000 with --ideal", wrenchwalk_sim::IDEAL_DAMPING),
        ] {
            assert!(help.contains(said), "{said} in:\n{help}");
            assert!(said.contains(&format!("{value}")), "{said} vs {value}");
        }
    }
}
