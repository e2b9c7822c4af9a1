//! TALOS and Romeo from `example-robot-data` 6.0.0, unmodified, on flat ground: `walk`, then
//! `export mjcf` with and without meshes (every mesh file the scene names exists; with
//! `--no-meshes`, none is named; each foot's sole is in the scene's README). Their replays (the
//! mesh feet falling back to the sole rectangles, the robot as built keeping to the plan) are
//! `cli_init`'s tests of the same robots.

use crate::cli;

use std::path::{Path, PathBuf};

use cli::{run, scratch};

/// The `robots/` directory of an unpacked example-robot-data, from the environment.
fn robots_dir() -> PathBuf {
    let dir = std::env::var_os("WRENCHWALK_EXAMPLE_ROBOT_DATA").unwrap_or_else(|| {
        panic!(
            "WRENCHWALK_EXAMPLE_ROBOT_DATA is not set: set it to the robots/ directory of an \
             unpacked example-robot-data 6.0.0 (pip download --no-deps \
             example-robot-data==6.0.0, unzip, then …/cmeel.prefix/share/example-robot-data/robots)"
        )
    });
    let dir = PathBuf::from(dir);
    assert!(
        dir.is_dir(),
        "WRENCHWALK_EXAMPLE_ROBOT_DATA={} is not a directory",
        dir.display()
    );
    dir
}

struct RealRobot {
    name: &'static str,
    urdf: &'static str,
    root: &'static str,
    soles: [&'static str; 2],
    /// The CoM height of a walk of the fixture robot's flat footsteps; `None`: the folder
    /// `wrenchwalk init` writes (footholds and gait for this robot).
    com_height: Option<f64>,
}

/// The robots walked and exported. Romeo walks init's folder: its ankles allow 30°
/// of dorsiflexion, too little for the fixture's 0.25 m steps and 0.06 m swing (the rear foot
/// lifting flat behind the hip folds the knee past `LAnklePitch`).
const ROBOTS: [RealRobot; 2] = [
    RealRobot {
        name: "talos",
        urdf: "talos_data/robots/talos_reduced.urdf",
        root: "base_link",
        soles: ["left_sole_link", "right_sole_link"],
        com_height: Some(0.8),
    },
    RealRobot {
        name: "romeo",
        urdf: "romeo_description/urdf/romeo.urdf",
        root: "base_link",
        soles: ["l_sole", "r_sole"],
        com_height: None,
    },
];

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A scenario folder for `robot` on the built-in flat ground (its terrain and footsteps
/// copied from the fixtures, or init's), the robot's URDF referenced where it is.
fn scenario(robot: &RealRobot, urdf: &Path, dir: &Path) -> Result<PathBuf, String> {
    let Some(com_height) = robot.com_height else {
        let out = dir.join("init");
        let (code, stdout, err) = run(&["init", s(urdf), "--out", s(&out)]);
        if code != 0 {
            return Err(format!("{}: init failed: {stdout}{err}", robot.name));
        }
        return Ok(out.join("scenarios/flat.toml"));
    };
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures");
    for sub in ["scenarios", "terrains", "footsteps"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
    }
    for f in ["terrains/flat.toml", "footsteps/flat.toml"] {
        std::fs::copy(fixtures.join(f), dir.join(f)).unwrap();
    }
    let text = std::fs::read_to_string(fixtures.join("scenarios/flat.toml")).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        let key = line.split('=').next().unwrap_or("").trim();
        let value = match key {
            "urdf" => format!("{:?}", urdf.display().to_string()),
            "root_link" => format!("{:?}", robot.root),
            "left_sole" => format!("{:?}", robot.soles[0]),
            "right_sole" => format!("{:?}", robot.soles[1]),
            "sole_length" => "0.2".into(),
            "sole_width" => "0.1".into(),
            "com_height" => com_height.to_string(),
            _ => {
                out += line;
                out += "\n";
                continue;
            }
        };
        out += &format!("{key} = {value}\n");
    }
    let file = dir.join("scenarios/flat.toml");
    std::fs::write(&file, out).unwrap();
    Ok(file)
}

/// The mesh files `scene.xml` in `dir` names.
fn mesh_files(dir: &Path) -> Vec<String> {
    let xml = std::fs::read_to_string(dir.join("scene.xml")).unwrap();
    xml.split("<mesh ")
        .skip(1)
        .filter_map(|m| {
            let rest = m.split_once("file=\"")?.1;
            Some(rest.split('"').next()?.to_owned())
        })
        .collect()
}

/// Walks and exports `robot`; what went wrong, if anything.
fn try_robot(robot: &RealRobot, robots: &Path) -> Result<(), String> {
    let urdf = robots.join(robot.urdf);
    let dir = scratch(&format!("real-{}", robot.name));
    let file = scenario(robot, &urdf, &dir)?;
    let walk = dir.join("walk");
    let (code, _, err) = run(&["walk", s(&file), "--out", s(&walk)]);
    if code != 0 {
        return Err(format!("{}: walk failed: {err}", robot.name));
    }
    let pattern = walk.join("pattern.csv");
    for (folder, flag) in [("mjcf", None), ("mjcf-primitives", Some("--no-meshes"))] {
        let mj = dir.join(folder);
        let mut args = vec![
            "export",
            "mjcf",
            s(&pattern),
            "--scenario",
            s(&file),
            "--out",
            s(&mj),
        ];
        args.extend(flag);
        let (code, _, err) = run(&args);
        if code != 0 {
            return Err(format!(
                "{}: export mjcf {flag:?} failed: {err}",
                robot.name
            ));
        }
        let meshes = mesh_files(&mj);
        for m in &meshes {
            assert!(
                mj.join(m).is_file(),
                "{}: {m} is not in {folder}",
                robot.name
            );
        }
        if flag.is_some() {
            assert!(meshes.is_empty(), "{}: {meshes:?}", robot.name);
        }
        let readme = std::fs::read_to_string(mj.join("README.md")).unwrap();
        for sole in robot.soles {
            assert!(readme.contains(&format!("Foot {sole}")), "{readme}");
        }
        println!(
            "{}: export {folder}: {} mesh files",
            robot.name,
            meshes.len()
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
    Ok(())
}

#[test]
#[ignore = "needs example-robot-data: CI-only stage (cargo test --workspace --release -- --ignored)"]
fn talos_and_romeo_walk_and_export_with_their_mesh_feet() {
    let robots = robots_dir();
    let failures: Vec<String> = ROBOTS
        .iter()
        .filter_map(|r| try_robot(r, &robots).err())
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
