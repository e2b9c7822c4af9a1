//! Every error `walk` can give on a broken scenario, one case each: the message is one line
//! and names the file, the field or step, and says why.

use crate::walk_scenarios::Files;

const FLAT: &str = "scenarios/flat.toml";
const PLAN: &str = "footsteps/flat.toml";
const URDF: &str = "robots/paper_humanoid.urdf";
const TERRAIN: &str = "terrains/flat.toml";

/// One broken scenario: how to break the flat walk, and what the message must name.
struct Case {
    what: &'static str,
    edit: fn(&mut Files),
    names: &'static [&'static str],
}

fn replace(files: &mut Files, file: &str, from: &str, to: &str) {
    let text = files.text(file);
    assert!(text.contains(from), "{file} has no `{from}`");
    *text = text.replacen(from, to, 1);
}

const CASES: &[Case] = &[
    Case {
        what: "k = 0",
        edit: |f| {
            f.set(FLAT, "gait", "k", "0");
        },
        names: &["scenarios/flat.toml", "gait.k", "never moves"],
    },
    Case {
        what: "a CoM above the legs' reach",
        edit: |f| {
            f.set(FLAT, "gait", "com_height", "5");
        },
        names: &["scenarios/flat.toml", "gait.com_height", "reach", "0.840 m"],
    },
    Case {
        what: "a CoM above the feet beyond reach",
        edit: |f| {
            f.remove(FLAT, "gait", "com_height");
            f.set(FLAT, "gait", "com_height_above_feet", "1.2");
        },
        names: &["scenarios/flat.toml", "gait.com_height_above_feet", "reach"],
    },
    Case {
        what: "a CoM too low for the knees",
        edit: |f| {
            f.set(FLAT, "gait", "com_height", "0.2");
        },
        names: &["footsteps/flat.toml", "start", "gait.com_height"],
    },
    Case {
        what: "a left sole link the URDF lacks",
        edit: |f| {
            f.set(FLAT, "robot", "left_sole", "\"l_soul\"");
        },
        names: &[
            "scenarios/flat.toml",
            "robot.left_sole",
            "paper_humanoid.urdf",
            "l_soul",
        ],
    },
    Case {
        what: "a right sole that ends no leg",
        edit: |f| {
            f.set(FLAT, "robot", "right_sole", "\"pelvis\"");
        },
        names: &["scenarios/flat.toml", "robot.right_sole", "leg"],
    },
    Case {
        what: "a URDF link defined twice",
        edit: |f| {
            replace(
                f,
                URDF,
                "<link name=\"l_sole\">",
                "<link name=\"head\"></link>\n<link name=\"l_sole\">",
            )
        },
        names: &[
            "scenarios/flat.toml",
            "robot.urdf",
            "paper_humanoid.urdf",
            "head",
        ],
    },
    Case {
        what: "a URDF joint whose child is missing",
        edit: |f| {
            replace(
                f,
                URDF,
                "<child link=\"l_shank\"/>",
                "<child link=\"l_shin\"/>",
            )
        },
        names: &["scenarios/flat.toml", "robot.urdf", "l_shin"],
    },
    Case {
        what: "a URDF joint with its limits crossed",
        edit: |f| {
            replace(
                f,
                URDF,
                "<limit lower=\"0\" upper=\"2.6\"",
                "<limit lower=\"2.6\" upper=\"0\"",
            )
        },
        names: &["scenarios/flat.toml", "robot.urdf", "l_knee_pitch"],
    },
    Case {
        what: "URDF text that is not XML",
        edit: |f| *f.text(URDF) = "<robot name=\"r\"><link".into(),
        names: &["scenarios/flat.toml", "robot.urdf", "paper_humanoid.urdf"],
    },
    Case {
        what: "a root link the URDF lacks",
        edit: |f| {
            f.set(FLAT, "robot", "root_link", "\"hips\"");
        },
        names: &["scenarios/flat.toml", "robot.root_link", "hips", "pelvis"],
    },
    Case {
        what: "a missing terrain file",
        edit: |f| {
            f.set(FLAT, "", "terrain", "\"../terrains/none.toml\"");
        },
        names: &["scenarios/flat.toml", "terrain", "none.toml"],
    },
    Case {
        what: "a missing footsteps file",
        edit: |f| {
            f.set(FLAT, "", "footsteps", "\"none.toml\"");
        },
        names: &["scenarios/flat.toml", "footsteps", "none.toml"],
    },
    Case {
        what: "an unknown gait field",
        edit: |f| {
            f.set(FLAT, "gait", "step_time", "0.1");
        },
        names: &["scenarios/flat.toml", "step_time"],
    },
    Case {
        what: "too few directions",
        edit: |f| {
            f.set(FLAT, "gait", "directions", "2");
        },
        names: &["scenarios/flat.toml", "gait.directions"],
    },
    Case {
        what: "a negative friction",
        edit: |f| {
            f.set(FLAT, "gait", "friction", "-0.5");
        },
        names: &["scenarios/flat.toml", "gait.friction"],
    },
    Case {
        what: "a NaN time step",
        edit: |f| {
            f.set(FLAT, "gait", "time_step", "nan");
        },
        names: &["scenarios/flat.toml", "gait.time_step", "NaN"],
    },
    Case {
        what: "an infinite swing height",
        edit: |f| {
            f.set(FLAT, "gait", "swing_height", "inf");
        },
        names: &["scenarios/flat.toml", "gait.swing_height"],
    },
    Case {
        what: "a swing duration in words",
        edit: |f| {
            f.set(FLAT, "gait", "swing_duration", "\"long\"");
        },
        names: &["scenarios/flat.toml", "swing_duration"],
    },
    Case {
        what: "a slope limit past vertical",
        edit: |f| {
            f.set(FLAT, "gait", "max_slope_deg", "95");
        },
        names: &["scenarios/flat.toml", "gait.max_slope_deg"],
    },
    Case {
        what: "a zero sole width",
        edit: |f| {
            f.set(FLAT, "robot", "sole_width", "0");
        },
        names: &["scenarios/flat.toml", "robot.sole_width"],
    },
    Case {
        what: "no URDF",
        edit: |f| {
            f.remove(FLAT, "robot", "urdf");
        },
        names: &["scenarios/flat.toml", "urdf"],
    },
    Case {
        what: "a zero step limit",
        edit: |f| {
            f.set(PLAN, "", "max_step_length", "0");
        },
        names: &["footsteps/flat.toml", "max_step_length"],
    },
    Case {
        what: "a foot that is neither",
        edit: |f| replace(f, PLAN, "foot = \"left\"", "foot = \"middle\""),
        names: &["footsteps/flat.toml", "middle"],
    },
    Case {
        what: "one foot twice",
        edit: |f| replace(f, PLAN, "foot = \"right\"", "foot = \"left\""),
        names: &["footsteps/flat.toml", "step 2", "alternate"],
    },
    Case {
        what: "a step too long",
        edit: |f| replace(f, PLAN, "x = 0.500000", "x = 0.900000"),
        names: &["footsteps/flat.toml", "step 2", "max_step_length"],
    },
    Case {
        what: "a NaN foothold",
        edit: |f| replace(f, PLAN, "x = 0.500000", "x = nan"),
        names: &["footsteps/flat.toml", "step[1].x", "NaN"],
    },
    Case {
        what: "a start foothold out of bounds",
        edit: |f| replace(f, PLAN, "left = { x = 0.000000", "left = { x = 1e9"),
        names: &["footsteps/flat.toml", "start.left.x"],
    },
    Case {
        what: "a plan that does not end side by side",
        edit: |f| {
            replace(
                f,
                PLAN,
                "x = 1.500000\ny = 0.100000",
                "x = 1.750000\ny = 0.100000",
            )
        },
        names: &["footsteps/flat.toml", "step 7", "side by side"],
    },
    Case {
        what: "a terrain height in words",
        edit: |f| {
            f.set(TERRAIN, "flat", "height", "\"low\"");
        },
        names: &["terrains/flat.toml", "height"],
    },
    Case {
        what: "a terrain of two kinds",
        edit: |f| f.text(TERRAIN).push_str("[mesh]\nfile = \"x.obj\"\n"),
        names: &["terrains/flat.toml", "terrain"],
    },
];

#[test]
fn every_walk_error_names_the_file_the_field_or_step_and_why() {
    let mut failures = Vec::new();
    for case in CASES {
        let mut files = Files::fixtures();
        (case.edit)(&mut files);
        let message = match files.walk("flat") {
            Ok(_) => {
                failures.push(format!("{}: walked", case.what));
                continue;
            }
            Err(e) => e.to_string(),
        };
        let missing: Vec<&str> = case
            .names
            .iter()
            .copied()
            .filter(|n| !message.contains(n))
            .collect();
        if !missing.is_empty() || message.lines().count() != 1 {
            failures.push(format!("{}: {missing:?} not in `{message}`", case.what));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
