//! `replay.json` and `timing.json` of a replay: the report of [`wrenchwalk_sim::replay`] as
//! the command-line program writes it and the Python package returns it, and the replay as
//! `wrenchwalk replay` runs it on a pattern file's table ([`replay_pattern`]).

use serde_json::{Value, json};
use wrenchwalk_sim::{
    Deviation, FootCollision, FootSource, ReplayReport, SOLE_BOX_THICKNESS, SimError, SimSettings,
    replay,
};

use crate::{LoadedScenario, PatternTable, reference};

/// Replays `table` on its scenario's robot and terrain with `settings`, as `wrenchwalk replay`
/// does: feet whose collision is meshes only collide as the scenario's sole rectangle.
pub fn replay_pattern(
    table: &PatternTable,
    loaded: &LoadedScenario,
    settings: &SimSettings,
) -> Result<ReplayReport, SimError> {
    let scenario = &loaded.scenario;
    let settings = SimSettings {
        sole_rectangle: Some([scenario.robot.sole_length, scenario.robot.sole_width]),
        ..settings.clone()
    };
    let reference = reference(
        table,
        [
            scenario.robot.left_sole.clone(),
            scenario.robot.right_sole.clone(),
        ],
    );
    replay(
        &loaded.robot,
        &scenario.terrain,
        scenario.gait.friction,
        &reference,
        &settings,
    )
}

/// One foot's collision model as JSON: its sole link, `"urdf"` or `"sole_rectangle"`, and the
/// counts (and the rectangle) behind it.
fn foot_json(foot: &FootCollision, side: &str) -> Value {
    match foot.source {
        FootSource::Urdf { primitives, meshes } => json!({
            "foot": side, "sole_link": foot.sole_link, "collision": "urdf",
            "primitives": primitives, "meshes_left_out": meshes,
        }),
        FootSource::SoleRectangle {
            length,
            width,
            meshes,
        } => json!({
            "foot": side, "sole_link": foot.sole_link, "collision": "sole_rectangle",
            "length": length, "width": width, "thickness": SOLE_BOX_THICKNESS,
            "meshes_replaced": meshes,
        }),
    }
}

fn deviation(d: &Deviation) -> Value {
    json!({"max": d.max.as_slice(), "rms": d.rms.as_slice()})
}

/// `timing.json`: the wall-clock time the replay took, the one output that differs between two
/// runs of the same replay.
pub fn replay_timing(report: &ReplayReport) -> Value {
    json!({
        "simulated_time": report.simulated_time,
        "wall_time": report.wall_time,
        "real_time_factor": report.real_time_factor(),
    })
}

/// The report as JSON: settings, outcome, slip, CoM deviations (m, per axis x, y, z), joint
/// tracking, steps, and the per-sample CoM series (the same for the same inputs: the time the
/// run took is in [`replay_timing`]).
pub fn replay_json(report: &ReplayReport, settings: &SimSettings, label: &str) -> Value {
    let mut v = open_loop_json(report, settings, label);
    // Closed loop only: open-loop reports stay as they were.
    if let (Some(gains), Some(s)) = (&settings.stabiliser, &report.stabiliser) {
        v["settings"]["stabiliser"] = json!({
            "com_stiffness": gains.com_stiffness,
            "com_damping": gains.com_damping,
        });
        v["stabiliser"] = json!({
            "commands": s.commands,
            "projected": s.projected,
            "max_friction_excess": s.max_friction_excess,
            "min_normal_force": s.min_normal_force,
            "max_resultant_error": s.max_resultant_error,
            "max_friction_share": s.max_friction_share,
            "uneven": s.uneven,
        });
    }
    v
}

fn open_loop_json(report: &ReplayReport, settings: &SimSettings, label: &str) -> Value {
    let series = |f: fn(&wrenchwalk_sim::TrackedSample) -> [f64; 3]| -> Vec<[f64; 3]> {
        report.samples.iter().map(f).collect()
    };
    json!({
        "replay": label,
        "settings": {
            "time_step": settings.time_step,
            "substeps": settings.substeps,
            "stiffness": settings.stiffness,
            "damping": settings.damping,
            "settle_time": settings.settle_time,
            "hold_time": settings.hold_time,
            "max_tilt_deg": settings.max_tilt.to_degrees(),
            "max_height_drop": settings.max_height_drop,
            "weld_constant_joints": settings.weld_constant_joints,
            "effort_limits": settings.effort_limits,
            "meshes": settings.meshes.is_some(),
        },
        "feet": report.feet.iter().zip(["left", "right"]).map(|(f, side)| foot_json(f, side)).collect::<Vec<_>>(),
        "start_lift": report.start_lift,
        "meshes_left_out": report.meshes_left_out,
        "fell": report.fell.as_ref().map(|f| json!({"time": f.time, "reason": f.reason.to_string()})),
        "slip": report.slip.iter().zip(["left", "right"]).map(|(s, side)| json!({
            "foot": side, "max": s.max, "max_yaw": s.max_yaw, "supports": s.supports,
            "worst_support": s.worst_support, "time": s.time,
        })).collect::<Vec<_>>(),
        "swing_strikes": report.swing_strikes.iter().zip(["left", "right"]).map(|(s, side)| json!({
            "foot": side,
            "time": s.map(|s| s.time),
            "before_landing": s.map(|s| s.lead),
        })).collect::<Vec<_>>(),
        "com_vs_plan": deviation(&report.com_vs_plan),
        "com_vs_commanded": deviation(&report.com_vs_commanded),
        "plan_vs_commanded": deviation(&report.plan_vs_commanded),
        "max_joint_error": report.max_joint_error.as_ref().map(|e| json!({
            "joint": e.joint, "error": e.error, "time": e.time,
        })),
        "peak_torques": report.peak_torques.iter().map(|p| json!({
            "joint": p.joint, "torque": p.torque, "time": p.time, "effort_limit": p.effort_limit,
        })).collect::<Vec<_>>(),
        "simulated_time": report.simulated_time,
        "steps": report.steps,
        "samples": {
            "t": report.samples.iter().map(|s| s.t).collect::<Vec<_>>(),
            "planned_com": series(|s| s.planned_com.into()),
            "commanded_com": series(|s| s.commanded_com.into()),
            "simulated_com": series(|s| s.simulated_com.into()),
        },
    })
}
