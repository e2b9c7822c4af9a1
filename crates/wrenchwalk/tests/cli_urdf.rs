//! A robot file as real robots come (issue #13, item 4): the fixture robot with an empty
//! texture, a gazebo block and iCub-style 1e-20 inertia entries on a hand. `walk`, `check` and
//! `export mjcf` take it as it is and print the repair once each, as `warning: <file>: <text>`.

use crate::cli::{run, run_out, scratch};

use std::path::{Path, PathBuf};

fn fixture(path: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(path);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// A scenario folder like the built-ins' whose robot is the fixture, edited; its URDF's path.
fn edited_flat(dir: &Path) -> PathBuf {
    let hand = r#"<inertia ixx="0.00408" ixy="0" ixz="0" iyy="0.00534" iyz="0" izz="0.00174"/>"#;
    let urdf = fixture("robots/paper_humanoid.urdf");
    assert!(urdf.contains(hand));
    let urdf = urdf
        // The first of the two hands (the left one comes first in the file).
        .replacen(
            hand,
            r#"<inertia ixx="1e-20" ixy="2e-20" ixz="0" iyy="1e-20" iyz="0" izz="1e-20"/>"#,
            1,
        )
        .replacen(
            "<link ",
            r#"<material name="skin"><texture/></material>
  <gazebo reference="l_hand"><mu1>0.9</mu1><sensor name="s" type="contact"/></gazebo>
  <link "#,
            1,
        );
    for (file, text) in [
        ("scenarios/flat.toml", fixture("scenarios/flat.toml")),
        ("terrains/flat.toml", fixture("terrains/flat.toml")),
        ("footsteps/flat.toml", fixture("footsteps/flat.toml")),
        ("robots/paper_humanoid.urdf", urdf),
    ] {
        let p = dir.join(file);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    dir.join("robots/paper_humanoid.urdf")
}

/// The `warning:` lines of `stderr`: exactly one, about the hand, naming the URDF file.
fn assert_one_warning(command: &str, stderr: &str) {
    let warnings: Vec<&str> = stderr
        .lines()
        .filter(|l| l.starts_with("warning: "))
        .collect();
    assert_eq!(warnings.len(), 1, "{command}: {stderr}");
    let w = warnings[0];
    assert!(
        w.contains("paper_humanoid.urdf: link `l_hand` (1.8 kg): inertia tensor")
            && w.contains("raised"),
        "{command}: {w}"
    );
}

#[test]
fn walk_check_and_export_take_the_file_as_it_is_and_say_what_was_repaired() {
    let dir = scratch("urdf-warnings");
    edited_flat(&dir);
    let scenario = dir.join("scenarios/flat.toml");
    let scenario = scenario.to_str().unwrap();
    let out = dir.join("walk");
    let (code, stdout, stderr) = run(&["walk", scenario, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("wrote"), "{stdout}");
    assert_one_warning("walk", &stderr);
    let pattern = out.join("pattern.csv");
    let pattern = pattern.to_str().unwrap();
    let (code, stdout, stderr) = run(&["check", pattern, "--scenario", scenario]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(stdout.starts_with("audit: PASSED"), "{stdout}");
    assert_one_warning("check", &stderr);
    let mjcf = dir.join("mjcf");
    let export = ["export", "mjcf", pattern, "--scenario", scenario];
    let (code, _, stderr) = run_out(&export, &mjcf);
    assert_eq!(code, 0, "{stderr}");
    assert_one_warning("export mjcf", &stderr);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_file_that_is_not_a_urdf_is_refused_naming_it() {
    let dir = scratch("urdf-robox");
    let urdf = edited_flat(&dir);
    std::fs::write(&urdf, "<?xml version=\"1.0\"?>\n<robox name=\"r\"/>\n").unwrap();
    let scenario = dir.join("scenarios/flat.toml");
    let out = dir.join("walk");
    let (code, _, stderr) = run_out(&["walk", scenario.to_str().unwrap()], &out);
    assert_ne!(code, 0);
    assert!(
        stderr.contains("paper_humanoid.urdf: not a URDF: the root element is <robox> (line 2)"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
