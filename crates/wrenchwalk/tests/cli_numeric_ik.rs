//! A walk on legs the closed-form IK does not cover (issue #13, item 6): the fixture robot with
//! each hip pitch joint 2 cm below the hip yaw and roll axes (so the three hip axes no longer
//! meet; the knee 2 cm higher keeps the leg's length), each ankle roll joint 2 cm below the
//! ankle pitch, and knees allowed to hyper-extend to −0.8 rad. `walk` solves the legs by damped least squares, its pattern passes `check`, and
//! every knee angle of the pattern is on the bent side.

use crate::cli::{run, scratch};

use std::path::{Path, PathBuf};

use wrenchwalk_kinematics::{LegSpec, NotClosedForm, Robot};

fn fixture(path: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(path);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// `urdf` with the tag `tag` (`<origin`, `<limit`) of joint `joint` replaced by `new`.
fn set_tag(urdf: &str, joint: &str, tag: &str, new: &str) -> String {
    let start = urdf
        .find(&format!("<joint name=\"{joint}\""))
        .unwrap_or_else(|| panic!("no joint {joint}"));
    let end = start + urdf[start..].find("</joint>").unwrap();
    let t0 = urdf[start..end]
        .find(tag)
        .unwrap_or_else(|| panic!("{joint} has no {tag}"));
    let t1 = t0 + urdf[start + t0..].find("/>").unwrap() + 2;
    format!("{}{new}{}", &urdf[..start + t0], &urdf[start + t1..])
}

/// The fixture robot with offset hip pitch and ankle roll joints and knees that may
/// hyper-extend.
fn offset_hips() -> String {
    // The ankle roll 2 cm below the ankle pitch (their axes no longer meet either), the sole
    // and the toe 2 cm higher on the foot: the same leg length and sole.
    let edits = [
        ("hip_pitch", r#"<origin xyz="0 0 -0.02" rpy="0 0 0"/>"#),
        ("knee_pitch", r#"<origin xyz="0 0 -0.40" rpy="0 0 0"/>"#),
        ("ankle_roll", r#"<origin xyz="0 0 -0.02" rpy="0 0 0"/>"#),
        ("sole_joint", r#"<origin xyz="0 0 -0.09" rpy="0 0 0"/>"#),
        ("toe_pitch", r#"<origin xyz="0.095 0 -0.065" rpy="0 0 0"/>"#),
        (
            "knee_pitch",
            r#"<limit lower="-0.8" upper="2.6" effort="200" velocity="10"/>"#,
        ),
    ];
    let mut u = fixture("robots/paper_humanoid.urdf");
    for s in ["l", "r"] {
        for (joint, new) in edits {
            // The tag replaced is the new one's (`<origin`, `<limit`).
            let tag = new.split(' ').next().unwrap();
            u = set_tag(&u, &format!("{s}_{joint}"), tag, new);
        }
    }
    u
}

/// A scenario folder like the built-ins' (flat ground) whose robot is `urdf`; its scenario.
fn scenario_folder(dir: &Path, urdf: &str) -> PathBuf {
    for (file, text) in [
        ("scenarios/flat.toml", fixture("scenarios/flat.toml")),
        ("terrains/flat.toml", fixture("terrains/flat.toml")),
        ("footsteps/flat.toml", fixture("footsteps/flat.toml")),
        ("robots/paper_humanoid.urdf", urdf.to_owned()),
    ] {
        let p = dir.join(file);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    dir.join("scenarios/flat.toml")
}

#[test]
fn a_robot_whose_hip_axes_do_not_meet_walks_and_passes_check() {
    let urdf = offset_hips();
    let robot = Robot::from_urdf_str(&urdf).unwrap();
    for sole in ["l_sole", "r_sole"] {
        let leg = robot.leg(&LegSpec::new("leg", sole)).unwrap();
        assert!(
            matches!(
                leg.closed_form_gap(),
                Some(NotClosedForm::HipAxisMisses { .. })
            ),
            "{sole}: {:?}",
            leg.closed_form_gap()
        );
    }
    let dir = scratch("numeric-ik");
    let scenario = scenario_folder(&dir, &urdf);
    let scenario = scenario.to_str().unwrap();
    let out = dir.join("walk");
    let (code, stdout, stderr) = run(&["walk", scenario, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let pattern = out.join("pattern.csv");
    let (code, stdout, stderr) = run(&["check", pattern.to_str().unwrap(), "--scenario", scenario]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(stdout.starts_with("audit: PASSED"), "{stdout}");
    // Every knee angle of the pattern bent (or straight), never hyper-extended.
    let csv = std::fs::read_to_string(&pattern).unwrap();
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let knees: Vec<usize> = ["l_knee_pitch", "r_knee_pitch"]
        .iter()
        .map(|n| {
            header
                .iter()
                .position(|h| h.trim() == *n || h.trim() == format!("q_{n}"))
                .unwrap_or_else(|| panic!("no column {n} in {header:?}"))
        })
        .collect();
    let mut rows = 0;
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        for &k in &knees {
            let v: f64 = cells[k].trim().parse().unwrap();
            assert!(v >= 0.0, "knee {v} in {line}");
        }
        rows += 1;
    }
    assert!(rows > 1000, "{rows} rows");
    let _ = std::fs::remove_dir_all(&dir);
}
