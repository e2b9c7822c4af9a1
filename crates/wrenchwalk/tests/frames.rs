//! Sole frames and root frames (issue #13, items 2 and 3): the fixture robot with its sole given
//! as the foot link plus an offset (its sole links removed from the URDF), and with its root
//! link's frame rotated (the physical robot unchanged), walks the same pattern as the fixture
//! itself, and `check` passes it; `replay` and `export mjcf` take the offset sole.

use std::path::{Path, PathBuf};

use crate::cli::{run_out, scratch};
use crate::urdf::without_sole_links;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use wrenchwalk::distance::AutoProjector;
use wrenchwalk::io::{PatternTable, load_scenario};
use wrenchwalk::pattern::{Options, Pattern, Scenario, generate};
use wrenchwalk::{AuditSettings, audit};

const FIXTURE_URDF: &str = include_str!("../../../fixtures/robots/paper_humanoid.urdf");

/// A short walk on flat ground with a turn: two steps and the feet side by side.
const PLAN: &str = "max_step_length = 0.45\n\
    [start]\n\
    left = { x = 0.0, y = 0.1, yaw_deg = 0.0 }\n\
    right = { x = 0.0, y = -0.1, yaw_deg = 0.0 }\n\
    [[step]]\nfoot = \"left\"\nx = 0.2\ny = 0.1\nyaw_deg = 10.0\n\
    [[step]]\nfoot = \"right\"\nx = 0.22\ny = -0.1\nyaw_deg = 10.0\n";

/// Writes a scenario folder `name` (robot.urdf, scenario.toml, plan.toml, flat.toml) whose
/// `[robot]` table has the lines `robot`; returns the scenario file.
fn folder(name: &str, urdf: &str, robot: &str) -> PathBuf {
    let dir = scratch(name);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("robot.urdf"), urdf).unwrap();
    std::fs::write(dir.join("plan.toml"), PLAN).unwrap();
    std::fs::write(dir.join("flat.toml"), "[flat]\n").unwrap();
    let scenario = format!(
        "terrain = \"flat.toml\"\nfootsteps = \"plan.toml\"\n\
         [robot]\nurdf = \"robot.urdf\"\nsole_length = 0.31\nsole_width = 0.14\n{robot}\n\
         [gait]\ncom_height = 0.72\n"
    );
    let file = dir.join("scenario.toml");
    std::fs::write(&file, scenario).unwrap();
    file
}

/// The pattern the scenario walks, and check's verdict on it (no failures).
fn walk_and_check(file: &Path) -> Pattern {
    let scenario = Scenario::from_file(file).unwrap_or_else(|e| panic!("{e}"));
    let generated = generate(&scenario, &AutoProjector::default(), &Options::default())
        .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    let table = PatternTable::from_pattern(&generated.pattern, "pattern.csv");
    let loaded = load_scenario(file.to_str().unwrap()).unwrap();
    let report = audit(&table, &loaded, &AuditSettings::default()).unwrap();
    assert!(
        report.failures.is_empty(),
        "{}: check fails: {:?}",
        file.display(),
        report.failures.first()
    );
    generated.pattern
}

/// Both patterns sample for sample: joints, CoM, soles equal within `tol`, and the pelvis
/// (root link) pose of `b` that of `a` turned by `root` in the root frame.
fn assert_same_walk(a: &Pattern, b: &Pattern, root: &UnitQuaternion<f64>, tol: f64) {
    assert_eq!(a.samples.len(), b.samples.len());
    let pose = |x: &Isometry3<f64>, y: &Isometry3<f64>| {
        (x.translation.vector - y.translation.vector).norm() + x.rotation.angle_to(&y.rotation)
    };
    let turned = Isometry3::from_parts(Translation3::identity(), *root);
    for (k, (s, t)) in a.samples.iter().zip(&b.samples).enumerate() {
        assert!((&s.q - &t.q).amax() < tol, "sample {k}: joints");
        assert!(
            (s.com.position - t.com.position).norm() < tol,
            "sample {k}: CoM"
        );
        for side in 0..2 {
            assert!(
                pose(&s.soles[side], &t.soles[side]) < tol,
                "sample {k}: sole {side}"
            );
        }
        assert!(
            pose(&(s.pelvis * turned), &t.pelvis) < tol,
            "sample {k}: pelvis {:?} vs {:?}",
            s.pelvis,
            t.pelvis
        );
    }
}

const SOLE_LINKS: &str = "left_sole = \"l_sole\"\nright_sole = \"r_sole\"";

#[test]
fn a_sole_given_as_the_foot_link_and_an_offset_walks_as_the_sole_link() {
    let named = walk_and_check(&folder("sole-named", FIXTURE_URDF, SOLE_LINKS));
    // The fixture's sole joints: 0.11 m below the foot link, not turned.
    let offset = folder(
        "sole-offset",
        &without_sole_links(FIXTURE_URDF),
        "left_sole = { link = \"l_foot\", xyz = [0, 0, -0.11] }\n\
         right_sole = { link = \"r_foot\", xyz = [0.0, 0.0, -0.11], rpy = [0, 0, 0] }",
    );
    let moved = walk_and_check(&offset);
    assert_same_walk(&named, &moved, &UnitQuaternion::identity(), 1e-9);

    // Replay and export take the offset sole (the foot's own box collides; the sole frames
    // are measured at the offset).
    let out = offset.parent().unwrap();
    let pattern = out.join("pattern.csv");
    std::fs::write(&pattern, wrenchwalk::io::to_csv(&moved)).unwrap();
    let (scenario, csv) = (offset.to_str().unwrap(), pattern.to_str().unwrap());
    let mjcf = out.join("mjcf");
    let (code, _, err) = run_out(&["export", "mjcf", csv, "--scenario", scenario], &mjcf);
    assert_eq!(code, 0, "{err}");
    let scene = std::fs::read_to_string(mjcf.join("scene.xml")).unwrap();
    for site in ["l_foot_sole", "r_foot_sole"] {
        let at = scene
            .find(&format!("<site name=\"{site}\""))
            .unwrap_or_else(|| panic!("{site}"));
        assert!(
            scene[at..].starts_with(&format!("<site name=\"{site}\" pos=\"0 0 -0.11\"")),
            "{}",
            &scene[at..at + 60]
        );
    }
}

/// `urdf` with the root link `pelvis`'s frame turned by `q` (new frame = old frame · q): every
/// origin written in the pelvis frame (its inertial, visual and collision origins, the origins
/// of the joints whose parent it is) re-expressed, so that the physical robot is the same.
fn rotated_root(urdf: &str, q: &UnitQuaternion<f64>) -> String {
    let inv = Isometry3::from_parts(Translation3::identity(), q.inverse());
    let rewrite = |block: &str| -> String {
        let start = block.find("<origin").unwrap();
        let end = start + block[start..].find("/>").unwrap() + 2;
        let attr = |name: &str| -> Vector3<f64> {
            let tag = &block[start..end];
            let a = tag.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
            let v: Vec<f64> = tag[a..a + tag[a..].find('"').unwrap()]
                .split_whitespace()
                .map(|x| x.parse().unwrap())
                .collect();
            Vector3::new(v[0], v[1], v[2])
        };
        let (xyz, rpy) = (attr("xyz"), attr("rpy"));
        let old = Isometry3::from_parts(
            Translation3::from(xyz),
            UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z),
        );
        let new = inv * old;
        let t = new.translation.vector;
        let (r, p, y) = new.rotation.euler_angles();
        let origin = format!(
            "<origin xyz=\"{} {} {}\" rpy=\"{r} {p} {y}\"/>",
            t.x, t.y, t.z
        );
        format!("{}{origin}{}", &block[..start], &block[end..])
    };
    let mut out = String::new();
    let mut rest = urdf;
    // The pelvis link: each of its elements' origins.
    let link = rest.find("<link name=\"pelvis\">").unwrap();
    let link_end = link + rest[link..].find("</link>").unwrap();
    out.push_str(&rest[..link]);
    let mut body = &rest[link..link_end];
    while let Some(i) = body.find("<origin") {
        let block_end = i + body[i..].find("/>").unwrap() + 2;
        out.push_str(&rewrite(&body[..block_end]));
        body = &body[block_end..];
    }
    out.push_str(body);
    rest = &rest[link_end..];
    // The joints whose parent is the pelvis.
    while let Some(j) = rest.find("<joint ") {
        let end = j + rest[j..].find("</joint>").unwrap();
        out.push_str(&rest[..j]);
        let joint = &rest[j..end];
        if joint.contains("<parent link=\"pelvis\"/>") {
            out.push_str(&rewrite(joint));
        } else {
            out.push_str(joint);
        }
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

#[test]
fn a_rotated_root_frame_walks_the_same_pattern_its_root_turned() {
    let named = walk_and_check(&folder("root-plain", FIXTURE_URDF, SOLE_LINKS));
    for (name, q, axes) in [
        (
            "root-yaw",
            UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::PI),
            "root_forward = \"-x\"\nroot_up = \"+z\"",
        ),
        (
            "root-roll",
            UnitQuaternion::from_euler_angles(std::f64::consts::FRAC_PI_2, 0.0, 0.0),
            "root_forward = \"+x\"\nroot_up = \"+y\"",
        ),
    ] {
        let urdf = rotated_root(FIXTURE_URDF, &q);
        assert_ne!(urdf, FIXTURE_URDF);
        let file = folder(name, &urdf, &format!("{SOLE_LINKS}\n{axes}"));
        let turned = walk_and_check(&file);
        assert_same_walk(&named, &turned, &q, 1e-9);
    }
}
