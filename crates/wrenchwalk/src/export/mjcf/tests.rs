//! The MJCF writer on robots and terrains the built-in scenarios do not have: rotated joint
//! and shape origins, prismatic, continuous and mimic joints, full inertia tensors, meshes, a
//! height field and a user's triangle surface. Read back with an independent XML parser.

// The parser the command-line tests read scenes with, shared rather than copied.
#[path = "../../../tests/common/mod.rs"]
mod common;

use std::collections::BTreeMap;

use common::{Node, angle, mjcf_state, parse};
use nalgebra::{DVector, Isometry3, Matrix3, Translation3, UnitQuaternion, Vector2, Vector3};
use wrenchwalk_kinematics::{Geometry, Robot, SoleFrame};
use wrenchwalk_terrain::{HeightGrid, Solid, Surface, Terrain, TriangleSoup};

use super::robot::collision_plan;
use super::terrain::SURFACE_PRISM_DEPTH;
use super::{SceneInput, Servo, Start, scene, terrain_mjcf};
use wrenchwalk_io::xml::{Element, XmlWriter};
use wrenchwalk_kinematics::PackagePaths;
use wrenchwalk_sim::{FootCollision, FootSource};

const ROBOT: &str = r#"<robot name="testbot">
  <link name="base">
    <inertial><origin xyz="0.01 0.02 0.03" rpy="0.1 0.2 0.3"/><mass value="3"/>
      <inertia ixx="0.3" ixy="0.01" ixz="0.02" iyy="0.4" iyz="0.03" izz="0.5"/></inertial>
    <collision><origin xyz="0 0 0.1" rpy="0.3 -0.2 0.1"/><geometry><box size="0.2 0.3 0.4"/></geometry></collision>
  </link>
  <link name="arm">
    <inertial><origin xyz="0 0 -0.2"/><mass value="1"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.001"/></inertial>
    <collision><origin xyz="0 0 -0.2" rpy="0 0.5 0"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision>
    <collision><origin xyz="0.1 0 0"/><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
  <link name="slider">
    <inertial><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <collision><geometry><capsule radius="0.02" length="0.1"/></geometry></collision>
  </link>
  <link name="follower">
    <inertial><origin xyz="0.05 0 0"/><mass value="0.2"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/></inertial>
  </link>
  <link name="wheel">
    <inertial><mass value="0.3"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.002"/></inertial>
  </link>
  <link name="tip"/>
  <link name="pad">
    <inertial><mass value="0.1"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
    <collision><geometry><box size="0.1 0.05 0.01"/></geometry></collision>
  </link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.4 -0.3 0.2"/><axis xyz="0 0.6 0.8"/>
    <limit lower="-1.5" upper="2" effort="10" velocity="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="arm"/><child link="slider"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0.7"/><axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.2" effort="10" velocity="1"/></joint>
  <joint name="follow" type="revolute"><parent link="slider"/><child link="follower"/>
    <origin xyz="0.02 0 0" rpy="0.1 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
    <mimic joint="shoulder" multiplier="2" offset="0.1"/></joint>
  <joint name="spin" type="continuous"><parent link="base"/><child link="wheel"/>
    <origin xyz="0 -0.2 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
  <joint name="tip_joint" type="fixed"><parent link="follower"/><child link="tip"/>
    <origin xyz="0.1 0 0.02" rpy="0 0.3 0"/></joint>
  <joint name="pad_joint" type="fixed"><parent link="arm"/><child link="pad"/>
    <origin xyz="0 0.05 -0.3" rpy="0.2 0 0"/></joint>
</robot>"#;

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "wrenchwalk-mjcf-scene-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Feet that keep the URDF's own collision elements (none fell back).
fn own_feet(soles: [&str; 2]) -> [FootCollision; 2] {
    soles.map(|s| FootCollision {
        sole_link: s.into(),
        source: FootSource::Urdf {
            primitives: 1,
            meshes: 0,
        },
        shapes: Vec::new(),
    })
}

fn servo() -> Servo {
    Servo {
        kp: 123.0,
        damping_ratio: 0.7,
        armature: 0.02,
    }
}

fn robot_scene(robot: &Robot, start: Start) -> Node {
    parse(&robot_scene_text(robot, start).xml)
}

fn robot_scene_text(robot: &Robot, start: Start) -> super::Scene {
    let solids = [Solid::Ground { height: -1.0 }];
    let input = SceneInput {
        title: "test <scene> & \"quotes\"".into(),
        provenance: "a test -- with dashes".into(),
        robot,
        collisions: collision_plan(
            robot,
            std::path::Path::new("robot.urdf"),
            &PackagePaths::default(),
            true,
            &own_feet(["tip", "pad"]),
        )
        .unwrap(),
        soles: [&SoleFrame::link("tip"), &SoleFrame::link("pad")],
        solids: &solids,
        friction: 0.8,
        servo: servo(),
        timestep: 0.002,
        start,
    };
    scene(&input)
}

fn start(robot: &Robot) -> Start {
    Start {
        t: 0.25,
        pelvis: Isometry3::from_parts(
            Translation3::new(0.3, -0.2, 1.1),
            UnitQuaternion::from_euler_angles(0.2, -0.1, 0.8),
        ),
        q: DVector::from_iterator(robot.dof_count(), [0.7, 0.15, -2.0]),
    }
}

#[test]
fn body_tree_reproduces_the_robots_kinematics_and_mass_properties() {
    let robot = Robot::from_urdf_str(ROBOT).unwrap();
    assert_eq!(
        robot.dof_names().collect::<Vec<_>>(),
        ["shoulder", "slide", "spin"]
    );
    let start = start(&robot);
    let root = robot_scene(&robot, start.clone());
    assert_eq!(root.attr("model"), Some("test <scene> & \"quotes\""));
    let (key, ctrl) = {
        let k = root.child("keyframe").child("key");
        (k.nums("qpos"), k.nums("ctrl"))
    };
    assert_eq!(ctrl, start.q.as_slice());

    // Every link's pose from the XML alone equals our forward kinematics.
    let state = mjcf_state(root.child("worldbody"), &key);
    let poses = robot.forward_kinematics(&start.pelvis, &start.q).unwrap();
    for (link, pose) in robot.links().iter().zip(&poses) {
        let got = match (state.bodies.get(&link.name), state.sites.get(&link.name)) {
            (Some(b), _) => b,
            (None, Some(s)) => s,
            _ => panic!("link {} is neither a body nor a site", link.name),
        };
        let gap = (got.translation.vector - pose.translation.vector).norm();
        assert!(
            gap < 1e-12 && angle(got, pose) < 1e-12,
            "{}: {gap}",
            link.name
        );
    }
    // `tip` (a bare frame) is a site, not a body; `pad` (a sole with mass) is both.
    assert!(!state.bodies.contains_key("tip") && state.sites.contains_key("tip"));
    assert!(state.bodies.contains_key("pad") && state.sites.contains_key("pad"));

    // Mass properties: mass, centre of mass and the full tensor, in each body's frame.
    let bodies: BTreeMap<&str, &Node> = root
        .descendants("body")
        .into_iter()
        .map(|b| (b.attr("name").unwrap(), b))
        .collect();
    for link in robot
        .links()
        .iter()
        .filter(|l| bodies.contains_key(l.name.as_str()))
    {
        let inertial = bodies[link.name.as_str()].child("inertial");
        assert_eq!(inertial.nums("mass"), [link.inertial.mass]);
        assert_eq!(Vector3::from_vec(inertial.nums("pos")), link.inertial.com);
        let m = match (inertial.attr("diaginertia"), inertial.attr("fullinertia")) {
            (Some(_), None) => {
                Matrix3::from_diagonal(&Vector3::from_vec(inertial.nums("diaginertia")))
            }
            (None, Some(_)) => {
                let f = inertial.nums("fullinertia");
                Matrix3::new(f[0], f[3], f[4], f[3], f[1], f[5], f[4], f[5], f[2])
            }
            other => panic!("{}: {other:?}", link.name),
        };
        assert_eq!(m, link.inertial.inertia, "{}", link.name);
    }
    assert!(
        bodies["base"]
            .child("inertial")
            .attr("fullinertia")
            .is_some()
    );
    let com = robot.center_of_mass(&start.pelvis, &start.q).unwrap();
    assert!((state.com() - com).norm() < 1e-12);
    assert!((state.mass - robot.total_mass()).abs() < 1e-12);
}

#[test]
fn collision_shapes_keep_their_sizes_and_placements() {
    let robot = Robot::from_urdf_str(ROBOT).unwrap();
    let root = robot_scene(&robot, start(&robot));
    let bodies: BTreeMap<&str, &Node> = root
        .descendants("body")
        .into_iter()
        .map(|b| (b.attr("name").unwrap(), b))
        .collect();
    let mut shapes = 0;
    for link in robot.links() {
        let geoms: Vec<&Node> = bodies
            .get(link.name.as_str())
            .map_or(Vec::new(), |b| b.children_named("geom").collect());
        assert_eq!(geoms.len(), link.collisions.len(), "{}", link.name);
        for (g, shape) in geoms.iter().zip(&link.collisions) {
            let (kind, size) = match &shape.geometry {
                Geometry::Box { size } => ("box", (size / 2.0).as_slice().to_vec()),
                Geometry::Cylinder { radius, length } => ("cylinder", vec![*radius, length / 2.0]),
                Geometry::Capsule { radius, length } => ("capsule", vec![*radius, length / 2.0]),
                Geometry::Sphere { radius } => ("sphere", vec![*radius]),
                Geometry::Mesh { .. } => unreachable!(),
            };
            assert_eq!(g.attr("type"), Some(kind));
            assert_eq!(g.nums("size"), size);
            let pose = g.pose();
            assert!((pose.translation.vector - shape.origin.translation.vector).norm() < 1e-15);
            assert!(angle(&pose, &shape.origin) < 1e-15);
            shapes += 1;
        }
    }
    assert_eq!(shapes, 5);
}

#[test]
fn joints_servos_and_mimic_constraints_follow_the_urdf() {
    let robot = Robot::from_urdf_str(ROBOT).unwrap();
    let start = start(&robot);
    let root = robot_scene(&robot, start.clone());
    let joints: BTreeMap<&str, &Node> = root
        .descendants("joint")
        .into_iter()
        .filter_map(|j| Some((j.attr("name")?, j)))
        .collect();
    assert_eq!(joints["shoulder"].attr("type"), Some("hinge"));
    assert_eq!(joints["shoulder"].nums("range"), [-1.5, 2.0]);
    assert_eq!(joints["slide"].attr("type"), Some("slide"));
    assert_eq!(joints["slide"].nums("range"), [-0.1, 0.2]);
    assert_eq!(joints["spin"].attr("range"), None, "continuous: unlimited");
    assert_eq!(joints["follow"].nums("range"), [-3.0, 3.0]);

    let servos: Vec<&Node> = root.child("actuator").children.iter().collect();
    let driven: Vec<&str> = servos.iter().map(|s| s.attr("joint").unwrap()).collect();
    assert_eq!(
        driven,
        ["shoulder", "slide", "spin"],
        "mimic joints have no servo"
    );
    for s in &servos {
        assert_eq!(
            (s.nums("kp"), s.nums("dampratio")),
            (vec![123.0], vec![0.7])
        );
    }
    assert_eq!(servos[0].nums("ctrlrange"), [-1.5, 2.0]);
    assert_eq!(servos[0].nums("forcerange"), [-10.0, 10.0]);
    assert_eq!(servos[2].attr("ctrlrange"), None);
    assert_eq!(
        servos[2].attr("forcerange"),
        None,
        "no <limit>: no effort limit"
    );

    let notes = robot_scene_text(&robot, start.clone()).notes;
    assert!(
        notes
            .iter()
            .any(|n| n.contains("no effort limit for spin:")),
        "{notes:?}"
    );

    let mimic = root.child("equality").child("joint");
    assert_eq!(mimic.attr("joint1"), Some("follow"));
    assert_eq!(mimic.attr("joint2"), Some("shoulder"));
    assert_eq!(mimic.nums("polycoef"), [0.1, 2.0, 0.0, 0.0, 0.0]);
    // The keyframe holds the mimic joint at its master's value through the same rule.
    let qpos = root.child("keyframe").child("key").nums("qpos");
    let names: Vec<&str> = root
        .descendants("joint")
        .into_iter()
        .filter(|j| j.attr("type").is_some())
        .map(|j| j.attr("name").unwrap())
        .collect();
    let at = |n: &str| qpos[7 + names.iter().position(|x| *x == n).unwrap()];
    assert_eq!(at("follow"), 0.1 + 2.0 * at("shoulder"));
    assert_eq!(at("slide"), start.q[1]);

    let defaults = root.child("default");
    let robot_class = defaults
        .children_named("default")
        .find(|d| d.attr("class") == Some("robot"))
        .unwrap();
    assert_eq!(robot_class.child("geom").nums("friction")[0], 0.8);
    assert_eq!(robot_class.child("joint").nums("armature"), [0.02]);
    assert_eq!(root.child("option").nums("timestep"), [0.002]);
    // The terrain's class has the robot's contact model: the pair's parameters are the same
    // whichever side MuJoCo takes them from.
    let terrain_class = defaults
        .children_named("default")
        .find(|d| d.attr("class") == Some("terrain"))
        .unwrap();
    for attr in ["condim", "friction", "solref", "solimp"] {
        assert_eq!(
            robot_class.child("geom").attr(attr),
            terrain_class.child("geom").attr(attr),
            "{attr}"
        );
    }
}

/// The terrain's elements as a document, parsed back: assets first, then geoms.
fn terrain_doc(solids: &[Solid]) -> (Node, Vec<String>) {
    let t = terrain_mjcf(solids);
    let mut w = XmlWriter::new();
    w.open(Element::new("terrain"));
    for e in t.assets.iter().chain(&t.geoms) {
        w.leaf(e.clone());
    }
    (parse(&w.finish()), t.notes)
}

#[test]
fn height_field_nodes_land_on_the_grids_nodes() {
    let (nx, ny) = (4, 3);
    let heights = vec![
        0.1, 0.2, 0.15, 0.3, //
        0.0, -0.05, 0.25, 0.2, //
        0.4, 0.35, 0.1, 0.05,
    ];
    let origin = Vector2::new(-1.0, 2.0);
    let spacing = Vector2::new(0.5, 0.25);
    let grid = HeightGrid::new(origin, spacing, nx, ny, heights.clone()).unwrap();
    let terrain = Terrain::HeightField(grid);
    let solids = terrain.solids();
    let Solid::HeightField { base, .. } = solids[0] else {
        panic!("{solids:?}")
    };
    let (doc, notes) = terrain_doc(&solids);
    assert!(notes[0].contains("single precision"), "{notes:?}");
    let hf = doc.child("hfield");
    assert_eq!((hf.attr("nrow"), hf.attr("ncol")), (Some("3"), Some("4")));
    let size = hf.nums("size");
    let e = hf.nums("elevation");
    let geom = doc.child("geom");
    assert_eq!(geom.attr("hfield"), hf.attr("name"));
    let pos = geom.nums("pos");
    assert!(e.iter().all(|v| (0.0..=1.0).contains(v)));
    // MuJoCo's layout (checked against MuJoCo 4.1's own ray casts): the attribute's row r at
    // y = pos.y + size[1]·(1 − 2r/(nrow − 1)), the first row at the highest y; column c at
    // x = pos.x + size[0]·(2c/(ncol − 1) − 1); height pos.z + size[2]·e[r·ncol + c]; the
    // solid reaches size[3] below pos.z.
    for r in 0..ny {
        for c in 0..nx {
            let x = pos[0] + size[0] * (2.0 * c as f64 / (nx - 1) as f64 - 1.0);
            let y = pos[1] + size[1] * (1.0 - 2.0 * r as f64 / (ny - 1) as f64);
            let iy = ny - 1 - r;
            let z = pos[2] + size[2] * e[r * nx + c];
            assert!((x - (origin.x + c as f64 * spacing.x)).abs() < 1e-12);
            assert!((y - (origin.y + iy as f64 * spacing.y)).abs() < 1e-12);
            assert!((z - heights[iy * nx + c]).abs() < 1e-12, "node ({c}, {iy})");
            // Independently: the terrain's own surface passes through the node.
            let (xi, yi) = (x.clamp(-0.999, 0.499), y.clamp(2.001, 2.499));
            if (xi, yi) == (x, y) {
                assert!((terrain.height_at(x, y).unwrap() - z).abs() < 1e-9);
            }
        }
    }
    assert!((pos[2] - size[3] - base).abs() < 1e-12);
}

#[test]
fn a_level_height_field_keeps_a_positive_elevation_scale() {
    let grid =
        HeightGrid::new(Vector2::zeros(), Vector2::new(1.0, 1.0), 2, 2, vec![0.3; 4]).unwrap();
    let (doc, _) = terrain_doc(&Terrain::HeightField(grid).solids());
    let size = doc.child("hfield").nums("size");
    assert!(size[2] > 0.0 && size[3] > 0.0);
    assert_eq!(doc.child("hfield").nums("elevation"), [0.0; 4]);
    assert_eq!(doc.child("geom").nums("pos")[2], 0.3);
}

#[test]
fn a_surface_becomes_one_prism_under_each_triangle() {
    let soup = TriangleSoup {
        vertices: vec![
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(1.0, 1.0, 0.5),
            Vector3::new(2.0, 2.0, 1.0),
        ],
        // Up-facing, tilted, and one of zero area (collinear).
        triangles: vec![[0, 1, 2], [1, 3, 2], [0, 3, 4]],
    };
    let (doc, notes) = terrain_doc(&[Solid::Surface { soup: soup.clone() }]);
    let meshes: Vec<&Node> = doc.children_named("mesh").collect();
    assert_eq!(meshes.len(), 2);
    assert!(
        notes[0].contains("2 prisms") && notes[0].contains("1 triangles of zero area"),
        "{notes:?}"
    );
    for (mesh, t) in meshes.iter().zip(&soup.triangles) {
        let v: Vec<Vector3<f64>> = mesh
            .nums("vertex")
            .chunks(3)
            .map(Vector3::from_column_slice)
            .collect();
        let [a, b, c] = t.map(|i| soup.vertices[i as usize]);
        assert_eq!(&v[..3], &[a, b, c], "the top face is the triangle");
        let n = (b - a).cross(&(c - a)).normalize();
        assert!(n.z > 0.0, "these triangles face up");
        for k in 0..3 {
            let drop = v[k] - v[k + 3];
            assert!(
                (drop - SURFACE_PRISM_DEPTH * n).norm() < 1e-12,
                "below its triangle"
            );
        }
    }
    let geoms: Vec<&Node> = doc.children_named("geom").collect();
    assert_eq!(geoms[0].attr("mesh"), meshes[0].attr("name"));
}

#[test]
fn collision_meshes_are_resolved_beside_the_urdf_or_refused_clearly() {
    let dir = scratch("meshes");
    let package = dir.join("my_robot");
    std::fs::create_dir_all(package.join("urdf")).unwrap();
    std::fs::create_dir_all(package.join("meshes")).unwrap();
    std::fs::write(
        package.join("meshes/part.stl"),
        "solid part\nendsolid part\n",
    )
    .unwrap();
    std::fs::write(package.join("meshes/part.dae"), "<COLLADA/>").unwrap();
    let urdf_with = |filename: &str| {
        format!(
            r#"<robot name="m"><link name="base"><collision><origin xyz="0 0 0.1"/>
            <geometry><mesh filename="{filename}" scale="1 2 3"/></geometry></collision></link></robot>"#
        )
    };
    let load = |filename: &str| {
        let path = package.join("urdf/robot.urdf");
        std::fs::write(&path, urdf_with(filename)).unwrap();
        let robot = Robot::from_urdf_file(&path).unwrap();
        collision_plan(
            &robot,
            &path,
            &PackagePaths::default(),
            false,
            &own_feet(["base", "base"]),
        )
    };
    for filename in ["../meshes/part.stl", "package://my_robot/meshes/part.stl"] {
        let plan = load(filename).unwrap();
        let (assets, files) = (&plan.assets, &plan.files);
        assert_eq!(files.len(), 1);
        assert_eq!(
            files[0].source.canonicalize().unwrap(),
            package.join("meshes/part.stl").canonicalize().unwrap()
        );
        assert_eq!(files[0].target, "meshes/base_collision_0.stl");
        let mut w = XmlWriter::new();
        w.leaf(assets[0].clone());
        let mesh = parse(&w.finish());
        assert_eq!(mesh.attr("file"), Some("meshes/base_collision_0.stl"));
        assert_eq!(mesh.nums("scale"), [1.0, 2.0, 3.0]);
        assert_eq!(plan.per_link[0].len(), 1);
    }
    // A format MuJoCo does not read is left out, said in a note; nothing refers to it.
    let plan = load("../meshes/part.dae").unwrap();
    assert!(plan.files.is_empty() && plan.assets.is_empty() && plan.per_link[0].is_empty());
    assert!(
        plan.notes
            .iter()
            .any(|n| n.contains("MuJoCo reads only") && n.contains("part.dae")),
        "{:?}",
        plan.notes
    );
    for (filename, says) in [
        ("../meshes/missing.stl", "not found"),
        ("package://other_pkg/part.stl", "other_pkg"),
    ] {
        let err = load(filename).unwrap_err().to_string();
        assert!(
            err.contains(says) && err.contains("link `base`") && err.contains("looked at"),
            "{err}"
        );
        assert_eq!(err.lines().count(), 1);
    }
}

#[test]
fn a_mesh_foot_is_written_as_its_sole_box_and_no_meshes_writes_none() {
    let dir = scratch("mesh-foot");
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    std::fs::write(dir.join("meshes/part.stl"), "solid p\nendsolid p\n").unwrap();
    let mesh = r#"<collision><geometry><mesh filename="meshes/part.stl"/></geometry></collision>"#;
    let leg = |side: &str, y: f64| {
        format!(
            r#"<link name="{side}_foot"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>{mesh}</link>
            <link name="{side}_sole"/>
            <joint name="{side}_ankle" type="revolute"><parent link="base"/><child link="{side}_foot"/>
              <origin xyz="0 {y} -0.5"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
            <joint name="{side}_sole_joint" type="fixed"><parent link="{side}_foot"/><child link="{side}_sole"/>
              <origin xyz="0 0 -0.05"/></joint>"#
        )
    };
    let text = format!(
        r#"<robot name="m"><link name="base"><inertial><mass value="5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>{mesh}</link>{}{}</robot>"#,
        leg("l", 0.1),
        leg("r", -0.1)
    );
    let path = dir.join("robot.urdf");
    std::fs::write(&path, text).unwrap();
    let robot = Robot::from_urdf_file(&path).unwrap();
    let feet = wrenchwalk_sim::foot_collisions(
        &robot,
        [&SoleFrame::link("l_sole"), &SoleFrame::link("r_sole")],
        Some([0.2, 0.1]),
    )
    .unwrap();
    assert!(feet.iter().all(FootCollision::fell_back));
    let foot = robot.link_index("l_foot").unwrap();
    let base = robot.link_index("base").unwrap();
    for no_meshes in [false, true] {
        let plan =
            collision_plan(&robot, &path, &PackagePaths::default(), no_meshes, &feet).unwrap();
        // The foot's mesh is replaced by the box, written in the foot's body (the sole is a
        // site): bottom face on the sole frame, 5 cm below the ankle.
        assert_eq!(plan.per_link[foot].len(), 1);
        let mut w = XmlWriter::new();
        w.leaf(plan.per_link[foot][0].clone());
        let g = parse(&w.finish());
        assert_eq!(g.attr("type"), Some("box"));
        assert_eq!(g.nums("size"), [0.1, 0.05, 0.01]);
        let z = g.nums("pos")[2];
        assert!((z - (-0.05 + 0.01)).abs() < 1e-15, "{z}");
        // The base's mesh: copied with meshes, left out (and said) without.
        assert_eq!(plan.per_link[base].len(), usize::from(!no_meshes));
        assert_eq!(plan.assets.len(), usize::from(!no_meshes));
        assert_eq!(plan.files.len(), usize::from(!no_meshes));
        assert!(plan.notes.iter().any(|n| n.contains("Foot l_sole")));
        assert_eq!(
            plan.notes.iter().any(|n| n.contains("--no-meshes")),
            no_meshes
        );
    }
}
