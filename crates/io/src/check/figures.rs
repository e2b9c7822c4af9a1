//! The torque pictures `wrenchwalk check --out` writes: one per joint group — the left leg,
//! the right leg, and the rest of the body (arms, torso, head): those of its joints that move
//! or bear a load (a peak of 1 % of the effort limit or more) — each joint's torque against
//! time with the swing phases shaded ([`crate::torque_plot`]).
//!
//! A leg is the joints with a degree of freedom on the chain from the root to its sole link
//! (as the scenario's `robot.left_sole` / `robot.right_sole` resolve it); a joint on both
//! chains (a waist, for a robot rooted above it) belongs to the rest.

use crate::{LoadedScenario, PatternTable, TorqueSeries, torque_plot};
use wrenchwalk_kinematics::Robot;
use wrenchwalk_pattern::Phase;

use super::torques::{JointTorque, TorqueAudit};
use crate::error::IoError;

/// A file of `check --out`: its name and contents.
pub type Figure = (String, String);

/// The degrees of freedom of each leg's chain, left and right, and the rest.
fn groups(loaded: &LoadedScenario) -> Result<[Vec<usize>; 3], IoError> {
    let robot: &Robot = &loaded.robot;
    let spec = &loaded.scenario.robot;
    let mut chains: [Vec<usize>; 2] = [Vec::new(), Vec::new()];
    for (side, leg) in spec.leg_specs().iter().enumerate() {
        let leg = robot.leg(leg)?;
        chains[side] = leg
            .chain()
            .iter()
            .filter_map(|&j| robot.joints()[j].dof)
            .collect();
    }
    let dofs = robot.dof_names().count();
    let mut out: [Vec<usize>; 3] = [Vec::new(), Vec::new(), Vec::new()];
    for d in 0..dofs {
        let (l, r) = (chains[0].contains(&d), chains[1].contains(&d));
        let group = match (l, r) {
            (true, false) => 0,
            (false, true) => 1,
            _ => 2,
        };
        out[group].push(d);
    }
    Ok(out)
}

/// The `[start, end]` times of the swing phases of `table`.
fn swings(table: &PatternTable) -> Vec<[f64; 2]> {
    let mut spans: Vec<[f64; 2]> = Vec::new();
    let mut open: Option<f64> = None;
    let mut last = 0.0;
    for row in &table.rows {
        match (row.phase == Phase::Swing, open) {
            (true, None) => open = Some(row.t),
            (false, Some(start)) => {
                spans.push([start, last]);
                open = None;
            }
            _ => {}
        }
        last = row.t;
    }
    if let Some(start) = open {
        spans.push([start, last]);
    }
    spans
}

/// The names of the files [`torque_figures`] writes, per group.
pub const FIGURE_NAMES: [&str; 3] = [
    "torques-left-leg.svg",
    "torques-right-leg.svg",
    "torques-rest.svg",
];

/// The torque pictures of `table`'s audit (`torques`, from [`crate::check::audit()`] of `table` against
/// `loaded`), titled `title`: file names ([`FIGURE_NAMES`]) and SVG documents, both legs
/// always, the rest when one of its joints moves or bears a load ([`LOAD_WORTH_DRAWING`]). As
/// `check --out` writes them.
pub fn torque_figures(
    table: &PatternTable,
    loaded: &LoadedScenario,
    torques: &TorqueAudit,
    title: &str,
) -> Result<Vec<Figure>, IoError> {
    let groups = groups(loaded)?;
    let swings = swings(table);
    let series = |d: usize| TorqueSeries {
        joint: torques.joints[d].joint.clone(),
        limit: torques.joints[d].limit,
        points: torques
            .samples
            .iter()
            .map(|s| [s.t, s.torques[d]])
            .collect(),
    };
    let names = ["left leg", "right leg", "rest of the body"];
    let mut figures = Vec::new();
    for (g, dofs) in groups.iter().enumerate() {
        let shown: Vec<usize> = if g < 2 {
            dofs.clone()
        } else {
            dofs.iter()
                .copied()
                .filter(|&d| {
                    bears_load(&torques.joints[d]) || moves(table, &torques.joints[d].joint)
                })
                .collect()
        };
        if shown.is_empty() {
            continue;
        }
        let all: Vec<TorqueSeries> = shown.into_iter().map(series).collect();
        figures.push((
            FIGURE_NAMES[g].to_string(),
            torque_plot(
                &format!("{title}: {} joint torques", names[g]),
                &all,
                &swings,
            ),
        ));
    }
    Ok(figures)
}

/// A joint off the legs bears a load worth drawing when its peak is at least this share of its
/// effort limit (or this many N·m without one).
pub const LOAD_WORTH_DRAWING: f64 = 0.01;

/// Whether a joint's peak torque is worth drawing: [`LOAD_WORTH_DRAWING`] of its limit.
fn bears_load(joint: &JointTorque) -> bool {
    joint.peak >= LOAD_WORTH_DRAWING * joint.limit.unwrap_or(1.0)
}

/// Whether the joint named `joint` moves over the pattern.
fn moves(table: &PatternTable, joint: &str) -> bool {
    let Some(c) = table.joint_names.iter().position(|n| n == joint) else {
        return false;
    };
    table
        .rows
        .windows(2)
        .any(|w| w[0].joints[c] != w[1].joints[c])
}
