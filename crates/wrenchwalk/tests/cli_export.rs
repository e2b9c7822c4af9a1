//! `wrenchwalk export mjcf`, run as a user would, its files read back with an independent XML
//! parser and checked against the robot, the scenario and the pattern they came from.

use crate::cli;
use crate::common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use cli::{run, scratch};
use common::{Node, angle, mjcf_state, parse};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use wrenchwalk::io::{BUILT_IN, write_built_in};
use wrenchwalk::kinematics::Robot;
use wrenchwalk::pattern::Scenario;
use wrenchwalk::terrain::{Solid, Surface};

/// The flat walk's pattern, generated once for all tests of this file.
fn flat_pattern() -> &'static Path {
    static PATTERN: OnceLock<PathBuf> = OnceLock::new();
    PATTERN.get_or_init(|| {
        let dir = scratch("walk-flat");
        let (code, _, err) = run(&["walk", "flat", "--out", dir.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
        dir.join("pattern.csv")
    })
}

/// Exports `pattern` for `scenario` into a fresh directory; returns it.
fn export(pattern: &Path, scenario: &str, name: &str) -> PathBuf {
    let out = scratch(name);
    let (code, stdout, err) = run(&[
        "export",
        "mjcf",
        pattern.to_str().unwrap(),
        "--scenario",
        scenario,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("scene.xml"), "{stdout}");
    out
}

fn read(dir: &Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn built_in(name: &str) -> Scenario {
    let dir = scratch(&format!("scenario-{name}"));
    Scenario::from_file(write_built_in(name, &dir).unwrap()).unwrap()
}

fn robot() -> Robot {
    Robot::from_urdf_file(built_in("flat").robot.urdf).unwrap()
}

/// A CSV as a header and rows of fields.
fn csv(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

fn column(header: &[String], row: &[String], name: &str) -> f64 {
    let i = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    row[i].parse().unwrap()
}

fn pose_of(header: &[String], row: &[String], prefix: &str) -> Isometry3<f64> {
    let v = |c: &str| column(header, row, &format!("{prefix}_{c}"));
    Isometry3::from_parts(
        Translation3::new(v("x"), v("y"), v("z")),
        UnitQuaternion::from_quaternion(Quaternion::new(v("qw"), v("qx"), v("qy"), v("qz"))),
    )
}

#[test]
fn export_is_well_formed_complete_and_deterministic() {
    let a = export(flat_pattern(), "flat", "det-a");
    let b = export(flat_pattern(), "flat", "det-b");
    for file in ["scene.xml", "reference.csv", "README.md"] {
        assert_eq!(
            read(&a, file),
            read(&b, file),
            "{file} differs between runs"
        );
    }
    let root = parse(&read(&a, "scene.xml"));
    assert_eq!(root.name, "mujoco");
    let option = root.child("option");
    assert_eq!(option.nums("gravity"), [0.0, 0.0, -9.81]);
    assert_eq!(option.nums("timestep"), [0.0002]);
    assert_eq!(option.attr("cone"), Some("elliptic"));
    assert_eq!(option.attr("integrator"), Some("implicitfast"));
    assert_eq!(option.nums("impratio"), [10.0]);
    assert_eq!(root.child("compiler").attr("angle"), Some("radian"));
    assert_eq!(root.descendants("freejoint").len(), 1);
    // Robot and terrain geoms share the contact model: MuJoCo mixes the two sides' solref and
    // solimp and takes the larger condim and friction, so equal values are the values.
    let classes: Vec<&Node> = root.child("default").children_named("default").collect();
    assert_eq!(classes.len(), 2, "the robot's and the terrain's classes");
    for class in classes {
        let geom = class.child("geom");
        assert_eq!(geom.attr("condim"), Some("3"), "{:?}", class.attr("class"));
        assert_eq!(geom.nums("solref"), [0.01, 1.0]);
        assert_eq!(geom.nums("solimp"), [0.9, 0.95, 0.001, 0.5, 2.0]);
        assert_eq!(geom.nums("friction")[0], 0.5, "the scenario's μ");
    }
    let readme = read(&a, "README.md");
    for needle in [
        "mj_resetDataKeyframe",
        "reference.csv",
        "| `position kp` | 100000 N·m/rad |",
        "| `option timestep` | 0.0002 s |",
        "| `option impratio` | 10 |",
        "| `geom solref` | 0.01 1 |",
        "approximate",
    ] {
        assert!(readme.contains(needle), "README lacks `{needle}`");
    }
    assert!(
        !readme.contains("set on the command line"),
        "every value is the default"
    );
    // Every setting the library documents is in the README's table with its reason.
    for setting in wrenchwalk::mjcf_scene_settings() {
        let row = readme
            .lines()
            .find(|l| l.starts_with(&format!("| `{}` |", setting.name)))
            .unwrap_or_else(|| panic!("README has no row for {}", setting.name));
        assert!(row.ends_with(&format!("| {} |", setting.reason)), "{row}");
    }
}

/// The README's playback code: the one ```python block.
fn python_block(readme: &str) -> &str {
    let start = readme.find("```python\n").expect("a python block") + "```python\n".len();
    let end = start + readme[start..].find("```").expect("the block ends");
    &readme[start..end]
}

#[test]
fn the_playback_interpolates_once_and_steps_without_a_python_loop_per_actuator() {
    let readme = read(&export(flat_pattern(), "flat", "play"), "README.md");
    let code = python_block(&readme);
    let lines: Vec<&str> = code.lines().collect();
    // The stepping loop: its body is indented under the one `for` over the targets.
    let head = lines
        .iter()
        .position(|l| l.starts_with("for ") && l.contains("targets"))
        .expect("a loop over the precomputed targets");
    let body: Vec<&str> = lines[head + 1..]
        .iter()
        .take_while(|l| l.starts_with("    "))
        .copied()
        .collect();
    assert!(
        body.iter()
            .any(|l| l.contains("mujoco.mj_step(model, data)")),
        "{body:?}"
    );
    assert!(
        body.iter()
            .all(|l| !l.contains("for ") && !l.contains("interp") && !l.contains("range(")),
        "no per-actuator work in the step loop: {body:?}"
    );
    // The interpolation happens before it, once per actuator over every time step.
    let before = lines[..head].join("\n");
    assert!(
        before.contains("np.interp(steps, t, ref[:, j]) for j in range(model.nu)"),
        "{before}"
    );
    assert!(before.contains("model.key(\"start\")"), "{before}");
}

#[test]
fn settings_set_on_the_command_line_say_so_beside_the_defaults_reason() {
    let out = scratch("changed-settings");
    let (code, _, err) = run(&[
        "export",
        "mjcf",
        flat_pattern().to_str().unwrap(),
        "--scenario",
        "flat",
        "--kp",
        "50000",
        "--timestep",
        "0.0005",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let readme = read(&out, "README.md");
    let row = |name: &str| {
        readme
            .lines()
            .find(|l| l.starts_with(&format!("| `{name}` |")))
            .unwrap_or_else(|| panic!("no row {name}"))
            .to_string()
    };
    assert!(
        row("position kp").contains(
            "50000 N·m/rad (set on the command line; the default, which the reason is for: \
             100000 N·m/rad)"
        ),
        "{}",
        row("position kp")
    );
    assert!(row("option timestep").contains("0.0005 s (set on the command line"));
    assert!(!row("joint armature").contains("command line"));
    let root = parse(&read(&out, "scene.xml"));
    assert_eq!(root.child("option").nums("timestep"), [0.0005]);
}

#[test]
fn every_degree_of_freedom_is_a_joint_with_one_servo_over_its_urdf_range() {
    let root = parse(&read(
        &export(flat_pattern(), "flat", "joints"),
        "scene.xml",
    ));
    let robot = robot();
    let joints: BTreeMap<&str, &Node> = root
        .descendants("joint")
        .into_iter()
        .filter(|j| j.attr("type").is_some())
        .map(|j| (j.attr("name").unwrap(), j))
        .collect();
    let servos = root.child("actuator");
    assert_eq!(
        servos.children.len(),
        robot.dof_count(),
        "one actuator per dof"
    );
    for (d, name) in robot.dof_names().enumerate() {
        let urdf = robot.dof_joint(d).unwrap();
        let joint = joints
            .get(name)
            .unwrap_or_else(|| panic!("joint {name} missing"));
        assert_eq!(joint.attr("type"), Some("hinge"), "{name}");
        let axis = joint.nums("axis");
        assert_eq!(Vector3::from_vec(axis), urdf.axis.into_inner(), "{name}");
        let limits = urdf.limits.unwrap();
        assert_eq!(joint.nums("range"), [limits.lower, limits.upper], "{name}");
        let mine: Vec<&Node> = servos
            .children
            .iter()
            .filter(|s| s.attr("joint") == Some(name))
            .collect();
        assert_eq!(mine.len(), 1, "{name}: one servo");
        assert_eq!(mine[0].name, "position");
        assert_eq!(mine[0].nums("ctrlrange"), [limits.lower, limits.upper]);
        assert_eq!(mine[0].nums("kp"), [100000.0]);
        let effort = urdf.effort_limit.unwrap();
        assert_eq!(mine[0].nums("forcerange"), [-effort, effort]);
    }
    assert_eq!(joints.len(), robot.dof_count(), "no other joints");
    // The soles are sites.
    let sites: Vec<&str> = root
        .descendants("site")
        .iter()
        .filter_map(|s| s.attr("name"))
        .collect();
    assert!(
        sites.contains(&"l_sole") && sites.contains(&"r_sole"),
        "{sites:?}"
    );
}

/// The vertices of a convex piece with a partner straight below: the top face.
fn top_face(vertices: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let top: Vec<Vector3<f64>> = vertices
        .iter()
        .filter(|v| {
            vertices
                .iter()
                .any(|w| (w.xy() - v.xy()).norm() < 1e-12 && w.z < v.z - 1e-6)
        })
        .copied()
        .collect();
    assert_eq!(
        2 * top.len(),
        vertices.len(),
        "a prism: every top vertex above a bottom one"
    );
    top
}

#[test]
fn terrain_geoms_are_where_each_built_in_scenario_puts_them() {
    // The terrain does not depend on the pattern: the flat walk's pattern (same robot) serves
    // for every scenario here.
    for (name, _) in BUILT_IN {
        let scenario = built_in(name);
        let root = parse(&read(
            &export(flat_pattern(), name, &format!("terrain-{name}")),
            "scene.xml",
        ));
        let meshes: BTreeMap<&str, Vec<Vector3<f64>>> = root
            .child("asset")
            .children_named("mesh")
            .map(|m| {
                let v = m.nums("vertex");
                (
                    m.attr("name").unwrap(),
                    v.chunks(3).map(Vector3::from_column_slice).collect(),
                )
            })
            .collect();
        let geoms: Vec<&Node> = root
            .child("worldbody")
            .children_named("geom")
            .filter(|g| g.attr("class") == Some("terrain"))
            .collect();
        let solids = scenario.terrain.solids();
        assert_eq!(geoms.len(), solids.len(), "{name}: one geom per solid");
        for (solid, geom) in solids.iter().zip(&geoms) {
            match solid {
                Solid::Ground { height } => {
                    assert_eq!(geom.attr("type"), Some("plane"));
                    assert_eq!(geom.nums("pos"), [0.0, 0.0, *height], "{name}");
                    assert!(geom.attr("quat").is_none());
                }
                Solid::Convex { vertices, .. } => {
                    assert_eq!(geom.attr("type"), Some("mesh"));
                    assert!(geom.attr("pos").is_none() && geom.attr("quat").is_none());
                    let written = &meshes[geom.attr("mesh").unwrap()];
                    assert_eq!(written.len(), vertices.len());
                    for (w, v) in written.iter().zip(vertices) {
                        assert!((w - v).norm() < 1e-12, "{name}: {w} vs {v}");
                    }
                    // Independently of solids(): the top face lies on the terrain's surface.
                    let top = top_face(written);
                    let c = top.iter().sum::<Vector3<f64>>() / top.len() as f64;
                    for v in &top {
                        let p = c + 0.999 * (v - c);
                        let h = scenario.terrain.height_at(p.x, p.y).unwrap();
                        assert!((h - p.z).abs() < 1e-9, "{name}: {p} vs terrain {h}");
                    }
                }
                other => panic!("{name}: unexpected solid {other:?}"),
            }
        }
    }
}

/// The keyframe's `qpos` and `ctrl`.
fn keyframe(root: &Node) -> (Vec<f64>, Vec<f64>) {
    let key = root.child("keyframe").child("key");
    assert_eq!(key.attr("name"), Some("start"));
    (key.nums("qpos"), key.nums("ctrl"))
}

#[test]
fn the_keyframe_stands_the_robot_where_the_pattern_starts() {
    let root = parse(&read(
        &export(flat_pattern(), "flat", "keyframe"),
        "scene.xml",
    ));
    let (header, rows) = csv(&std::fs::read_to_string(flat_pattern()).unwrap());
    let first = &rows[0];
    let (qpos, ctrl) = keyframe(&root);

    // MuJoCo's kinematics on the XML alone puts the sole sites at the pattern's soles.
    let state = mjcf_state(root.child("worldbody"), &qpos);
    for (site, prefix) in [("l_sole", "left_sole"), ("r_sole", "right_sole")] {
        let want = pose_of(&header, first, prefix);
        let got = state.sites[site];
        let gap = (got.translation.vector - want.translation.vector).norm();
        assert!(gap < 1e-9 && angle(&got, &want) < 1e-9, "{site}: {gap}");
    }

    // Our kinematics, from the keyframe's values keyed by the XML's joint names, agrees.
    let robot = robot();
    let names: Vec<&str> = root
        .descendants("joint")
        .into_iter()
        .filter_map(|j| j.attr("name"))
        .collect();
    assert_eq!(names.len() + 7, qpos.len());
    let values: BTreeMap<String, f64> = names
        .iter()
        .zip(&qpos[7..])
        .map(|(n, v)| (n.to_string(), *v))
        .collect();
    let q = robot.configuration_from_map(&values).unwrap();
    let pelvis = Isometry3::from_parts(
        Translation3::new(qpos[0], qpos[1], qpos[2]),
        UnitQuaternion::from_quaternion(Quaternion::new(qpos[3], qpos[4], qpos[5], qpos[6])),
    );
    let want_pelvis = pose_of(&header, first, "pelvis");
    assert!((pelvis.translation.vector - want_pelvis.translation.vector).norm() < 1e-12);
    for (link, prefix) in [("l_sole", "left_sole"), ("r_sole", "right_sole")] {
        let got = robot.link_pose(&pelvis, &q, link).unwrap();
        let want = pose_of(&header, first, prefix);
        let gap = (got.translation.vector - want.translation.vector).norm();
        assert!(gap < 1e-9 && angle(&got, &want) < 1e-9, "{link}: {gap}");
    }
    // The XML's inertials carry the robot's mass where the model has it.
    assert!((state.mass - robot.total_mass()).abs() < 1e-9);
    let com = robot.center_of_mass(&pelvis, &q).unwrap();
    assert!(
        (state.com() - com).norm() < 1e-9,
        "{} vs {com}",
        state.com()
    );
    // The servos start at the first sample's joint values, in actuator order.
    let servos: Vec<&str> = root
        .child("actuator")
        .children
        .iter()
        .map(|s| s.attr("joint").unwrap())
        .collect();
    let want: Vec<f64> = servos.iter().map(|j| column(&header, first, j)).collect();
    assert_eq!(ctrl, want);
}

#[test]
fn reference_has_one_column_per_servo_in_order_with_the_patterns_values() {
    let dir = export(flat_pattern(), "flat", "reference");
    let root = parse(&read(&dir, "scene.xml"));
    let servos: Vec<String> = root
        .child("actuator")
        .children
        .iter()
        .map(|s| s.attr("joint").unwrap().to_string())
        .collect();
    let (ref_header, ref_rows) = csv(&read(&dir, "reference.csv"));
    let mut want = vec!["t".to_string()];
    want.extend(servos.iter().cloned());
    want.extend(
        ["x", "y", "z", "qw", "qx", "qy", "qz"]
            .iter()
            .map(|c| format!("pelvis_{c}")),
    );
    assert_eq!(ref_header, want);
    let (header, rows) = csv(&std::fs::read_to_string(flat_pattern()).unwrap());
    assert_eq!(ref_rows.len(), rows.len());
    for (r, p) in ref_rows.iter().zip(&rows) {
        for name in &ref_header {
            assert_eq!(
                column(&ref_header, r, name),
                column(&header, p, name),
                "{name} at t = {}",
                r[0]
            );
        }
    }
}

/// Runs an export expected to fail: one line on stderr, exit code 2, nothing written.
fn refused(args: &[&str], out: &Path) -> String {
    let (code, stdout, err) = run(args);
    assert_eq!(code, 2, "stdout: {stdout}\nstderr: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(!out.exists(), "{} was written", out.display());
    err
}

#[test]
fn bad_inputs_are_one_line_errors_and_write_nothing() {
    let out = scratch("refused");
    let o = out.to_str().unwrap();
    let err = refused(
        &[
            "export",
            "mjcf",
            "/no/such/pattern.csv",
            "--scenario",
            "flat",
            "--out",
            o,
        ],
        &out,
    );
    assert!(err.contains("/no/such/pattern.csv"), "{err}");

    let text = std::fs::read_to_string(flat_pattern()).unwrap();
    let bad = scratch("renamed-column.csv");
    std::fs::write(&bad, text.replacen(",l_knee_pitch,", ",left_knee,", 1)).unwrap();
    let b = bad.to_str().unwrap();
    let err = refused(
        &["export", "mjcf", b, "--scenario", "flat", "--out", o],
        &out,
    );
    assert!(
        err.contains("l_knee_pitch") && err.contains("left_knee"),
        "{err}"
    );

    let err = refused(
        &[
            "export",
            "mjcf",
            flat_pattern().to_str().unwrap(),
            "--scenario",
            "moon",
            "--out",
            o,
        ],
        &out,
    );
    assert!(err.contains("moon"), "{err}");
    let p = flat_pattern().to_str().unwrap();
    let err = refused(
        &[
            "export",
            "mjcf",
            p,
            "--scenario",
            "flat",
            "--out",
            o,
            "--kp",
            "0",
        ],
        &out,
    );
    assert!(err.contains("--kp"), "{err}");
}
