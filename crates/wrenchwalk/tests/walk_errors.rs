//! Every error `walk` can give on a broken scenario, one case each: the message is one line
//! and names the file, the field or step, and says why.

use crate::walk_scenarios::Files;

const FLAT: &str = "scenarios/flat.toml";
const PLAN: &str = "footsteps/flat.toml";
const URDF: &str = "robots/paper_humanoid.urdf";
const TERRAIN: &str = "terrains/flat.toml";

/// How a case breaks the flat walk: set `key = value` in `[table]` of a file (`""`: the
/// top), remove a key, or replace the first occurrence of a text.
enum Edit {
    Set(&'static str, &'static str, &'static str, &'static str),
    Remove(&'static str, &'static str, &'static str),
    Replace(&'static str, &'static str, &'static str),
    /// Several edits, in order.
    All(&'static [Edit]),
}

use Edit::{All, Remove, Replace, Set};

/// `[robot.posture]` with one `joint = value` line, before `[gait]`.
macro_rules! posture {
    ($line:literal) => {
        Replace(
            FLAT,
            "[gait]",
            concat!("[robot.posture]\n", $line, "\n\n[gait]"),
        )
    };
}

impl Edit {
    fn apply(&self, files: &mut Files) {
        match *self {
            Set(file, table, key, value) => {
                files.set(file, table, key, value);
            }
            Remove(file, table, key) => {
                files.remove(file, table, key);
            }
            Replace(file, from, to) => {
                let text = files.text(file);
                assert!(text.contains(from), "{file} has no `{from}`");
                *text = text.replacen(from, to, 1);
            }
            All(edits) => {
                for edit in edits {
                    edit.apply(files);
                }
            }
        }
    }
}

/// The broken scenarios: what is broken, how, and what the message must name.
#[rustfmt::skip]
const CASES: &[(&str, Edit, &[&str])] = &[
    ("k = 0", Set(FLAT, "gait", "k", "0"), &["scenarios/flat.toml", "gait.k", "never moves"]),
    ("a CoM above the legs' reach", Set(FLAT, "gait", "com_height", "5"), &["scenarios/flat.toml", "gait.com_height", "reach", "above the robot's standing CoM 0.840 m", "lower gait.com_height to at most 0.830 m"]),
    ("a CoM above the feet beyond reach", Replace(FLAT, "com_height = 0.72", "com_height_above_feet = 1.2"), &["scenarios/flat.toml", "gait.com_height_above_feet", "reach"]),
    ("a CoM too low for the knees", Set(FLAT, "gait", "com_height", "0.2"), &["footsteps/flat.toml", "start", "gait.com_height", "start at t = ", "raise it"]),
    ("a step longer than the leg reaches", All(&[Set(PLAN, "", "max_step_length", "2.0"), Replace(PLAN, "x = 0.250000", "x = 0.900000")]), &["footsteps/flat.toml", "step 1", "t = ", "leg", "the leg reaches", "shorten the step"]),
    ("a swing above the leg's reach", Set(FLAT, "gait", "swing_height", "0.95"), &["footsteps/flat.toml", "step 1", "swing at t = ", "lower gait.swing_height"]),
    ("a knee too slow for any squat", Replace(URDF, "lower=\"0\" upper=\"2.6\" effort=\"300\" velocity=\"10\"", "lower=\"0\" upper=\"2.6\" effort=\"300\" velocity=\"0.01\""), &["footsteps/flat.toml", "start (squat)", "start at t = ", "l_knee_pitch", "velocity limit 0.01/s", "ask less of the joint"]),
    ("a hip too slow for any swing", Replace(URDF, "lower=\"-2.2\" upper=\"0.9\" effort=\"200\" velocity=\"10\"", "lower=\"-2.2\" upper=\"0.9\" effort=\"200\" velocity=\"0.05\""), &["footsteps/flat.toml", "swing at t = ", "l_hip_pitch", "velocity limit 0.05/s", "lower gait.swing_height"]),
    ("a held joint the URDF lacks", posture!("l_elbo = -1.0"), &["scenarios/flat.toml", "robot.posture.l_elbo", "names no joint", "paper_humanoid.urdf"]),
    ("a held joint of a leg", posture!("l_knee_pitch = 0.5"), &["scenarios/flat.toml", "robot.posture.l_knee_pitch", "left leg", "leave it out"]),
    ("a held joint past its limit", posture!("l_elbow_pitch = 1.0"), &["scenarios/flat.toml", "robot.posture.l_elbow_pitch", "[-2.6, 0]", "within them"]),
    ("a held joint in words", posture!("l_elbow_pitch = \"bent\""), &["scenarios/flat.toml", "l_elbow_pitch"]),
    ("a left sole link the URDF lacks", Set(FLAT, "robot", "left_sole", "\"l_soul\""), &["scenarios/flat.toml", "robot.left_sole", "paper_humanoid.urdf", "l_soul"]),
    ("a right sole that ends no leg", Set(FLAT, "robot", "right_sole", "\"pelvis\""), &["scenarios/flat.toml", "robot.right_sole", "leg"]),
    ("a URDF link defined twice", Replace(URDF, "<link name=\"l_sole\">", "<link name=\"head\"/><link name=\"l_sole\">"), &["scenarios/flat.toml", "robot.urdf", "paper_humanoid.urdf", "head"]),
    ("a URDF joint whose child is missing", Replace(URDF, "<child link=\"l_shank\"/>", "<child link=\"l_shin\"/>"), &["scenarios/flat.toml", "robot.urdf", "l_shin"]),
    ("a URDF joint with its limits crossed", Replace(URDF, "lower=\"0\" upper=\"2.6\"", "lower=\"2.6\" upper=\"0\""), &["scenarios/flat.toml", "robot.urdf", "l_knee_pitch"]),
    ("URDF text that is not XML", Replace(URDF, "<robot name=", "<robot <robot name="), &["scenarios/flat.toml", "robot.urdf", "paper_humanoid.urdf"]),
    ("a root link the URDF lacks", Set(FLAT, "robot", "root_link", "\"hips\""), &["scenarios/flat.toml", "robot.root_link", "hips", "pelvis"]),
    ("a missing terrain file", Set(FLAT, "", "terrain", "\"../terrains/none.toml\""), &["scenarios/flat.toml", "terrain", "none.toml"]),
    ("a missing footsteps file", Set(FLAT, "", "footsteps", "\"none.toml\""), &["scenarios/flat.toml", "footsteps", "none.toml"]),
    ("an unknown gait field", Set(FLAT, "gait", "step_time", "0.1"), &["scenarios/flat.toml", "step_time"]),
    ("too few directions", Set(FLAT, "gait", "directions", "2"), &["scenarios/flat.toml", "gait.directions"]),
    ("a negative friction", Set(FLAT, "gait", "friction", "-0.5"), &["scenarios/flat.toml", "gait.friction"]),
    ("a NaN time step", Set(FLAT, "gait", "time_step", "nan"), &["scenarios/flat.toml", "gait.time_step", "NaN"]),
    ("an infinite swing height", Set(FLAT, "gait", "swing_height", "inf"), &["scenarios/flat.toml", "gait.swing_height"]),
    ("a swing duration in words", Set(FLAT, "gait", "swing_duration", "\"long\""), &["scenarios/flat.toml", "swing_duration"]),
    ("a slope limit past vertical", Set(FLAT, "gait", "max_slope_deg", "95"), &["scenarios/flat.toml", "gait.max_slope_deg"]),
    ("a zero sole width", Set(FLAT, "robot", "sole_width", "0"), &["scenarios/flat.toml", "robot.sole_width"]),
    ("no URDF", Remove(FLAT, "robot", "urdf"), &["scenarios/flat.toml", "urdf"]),
    ("a zero step limit", Set(PLAN, "", "max_step_length", "0"), &["footsteps/flat.toml", "max_step_length"]),
    ("a foot that is neither", Replace(PLAN, "foot = \"left\"", "foot = \"middle\""), &["footsteps/flat.toml", "middle"]),
    ("one foot twice", Replace(PLAN, "foot = \"right\"", "foot = \"left\""), &["footsteps/flat.toml", "step 2", "alternate"]),
    ("a step too long", Replace(PLAN, "x = 0.500000", "x = 0.900000"), &["footsteps/flat.toml", "step 2", "max_step_length"]),
    ("a NaN foothold", Replace(PLAN, "x = 0.500000", "x = nan"), &["footsteps/flat.toml", "step[1].x", "NaN"]),
    ("a start foothold out of bounds", Replace(PLAN, "left = { x = 0.000000", "left = { x = 1e9"), &["footsteps/flat.toml", "start.left.x"]),
    ("a plan that does not end side by side", Replace(PLAN, "x = 1.500000\ny = 0.100000", "x = 1.750000\ny = 0.100000"), &["footsteps/flat.toml", "step 7", "side by side"]),
    ("a terrain height in words", Set(TERRAIN, "flat", "height", "\"low\""), &["terrains/flat.toml", "height"]),
    ("a terrain of two kinds", Replace(TERRAIN, "[flat]", "[mesh]\nfile = \"x.obj\"\n[flat]"), &["terrains/flat.toml", "terrain"]),
];

#[test]
fn every_walk_error_names_the_file_the_field_or_step_and_why() {
    let mut failures = Vec::new();
    for (what, edit, names) in CASES {
        let mut files = Files::fixtures();
        edit.apply(&mut files);
        let message = match files.walk("flat") {
            Ok(_) => {
                failures.push(format!("{what}: walked"));
                continue;
            }
            Err(e) => e.to_string(),
        };
        let missing: Vec<&str> = names
            .iter()
            .copied()
            .filter(|n| !message.contains(n))
            .collect();
        if !missing.is_empty() || message.lines().count() != 1 {
            failures.push(format!("{what}: {missing:?} not in `{message}`"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
