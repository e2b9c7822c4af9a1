//! Generated robot fixtures and figures (`fixtures/robots/`, `docs/figures/robot-*.svg`).
//!
//! The fixture is the humanoid of Zheng et al., §8.1 and Fig. 3, written as URDF from the
//! constants below. How the figure's numbers were reconciled is written into the URDF's
//! header comment and into `docs/robot.md`.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use wrenchwalk_io::plot::{Color, Plot, convex_hull};
use wrenchwalk_io::xml::{Element, XmlWriter};
use wrenchwalk_kinematics::{Geometry, Robot};

use crate::generated::GeneratedFile;

/// This generator, as generated files name it.
const SOURCE: &str = "xtask/src/robot.rs";

/// Where the fixture URDF is written.
pub(crate) const URDF_PATH: &str = "fixtures/robots/paper_humanoid.urdf";

// ---- Dimensions (m) and masses (kg) -------------------------------------------------------

/// Height of the hip joints above the soles when standing upright: foot 0.11 + shank 0.42 +
/// thigh 0.42 = 0.95 m.
const HIP_HEIGHT: f64 = 0.95;
/// Height of the whole-body CoM when standing upright (§8.1), 0.11 m below the hip joints.
const COM_HEIGHT: f64 = 0.84;
/// Ankle joint height above the sole (the foot's stated height).
const ANKLE_HEIGHT: f64 = 0.11;
/// Thigh and shank joint-to-joint lengths, as in Fig. 3.
const THIGH: f64 = 0.42;
const SHANK: f64 = 0.42;
/// Lateral offset of each hip joint from the pelvis centre.
const HIP_Y: f64 = 0.09;
/// Foot: 0.31 m long, 0.14 m wide; the ankle sits above the sole's centre.
const FOOT_LENGTH: f64 = 0.31;
const FOOT_WIDTH: f64 = 0.14;
/// The toe joint is this far ahead of the sole centre (toe segment 0.06 m long).
const TOE_X: f64 = 0.095;
const TOE_HEIGHT: f64 = 0.05;
/// The trunk, hip joints to neck joints (Fig. 3): the pelvis (hip joints to waist joints)
/// and the torso above it.
const TRUNK: f64 = 0.58;
const PELVIS_HEIGHT: f64 = 0.08;
const TORSO: f64 = TRUNK - PELVIS_HEIGHT;
const TORSO_BOX: [f64; 3] = [0.22, 0.34, TORSO];
/// Pelvis block (hip actuators, battery): drawn size; nominally centred on the hip joints.
const PELVIS_BOX: [f64; 3] = [0.24, 0.30, 0.16];
const HEAD: f64 = 0.22;
const SHOULDER_Y: f64 = 0.22;
/// Shoulder joints below the top of the trunk.
const SHOULDER_DROP: f64 = 0.05;
const UPPER_ARM: f64 = 0.32;
const LOWER_ARM: f64 = 0.28;
const HAND: f64 = 0.16;

/// The trunk's 24 kg: most of it in the pelvis block, so that the whole-body CoM is 0.11 m
/// below the hip joints; the torso above the waist is a light shell.
const M_PELVIS: f64 = 19.5;
const M_TORSO: f64 = 4.5;
const M_HEAD: f64 = 4.0;
const M_UPPER_ARM: f64 = 3.5;
const M_LOWER_ARM: f64 = 2.0;
const M_HAND: f64 = 1.8;
const M_THIGH: f64 = 8.0;
const M_SHANK: f64 = 6.0;
const M_FOOT: f64 = 1.8;
const M_TOE: f64 = 0.4;

// ---- A tiny URDF writer --------------------------------------------------------------------

#[derive(Clone, Copy)]
enum Solid {
    Box([f64; 3]),
    /// Radius and length along z.
    Cylinder(f64, f64),
}

impl Solid {
    /// Inertia about the centre, principal axes = frame axes (uniform density).
    fn inertia(self, m: f64) -> [f64; 3] {
        match self {
            Solid::Box([a, b, c]) => [
                m * (b * b + c * c) / 12.0,
                m * (a * a + c * c) / 12.0,
                m * (a * a + b * b) / 12.0,
            ],
            Solid::Cylinder(r, l) => {
                let t = m * (3.0 * r * r + l * l) / 12.0;
                [t, t, m * r * r / 2.0]
            }
        }
    }

    fn element(self) -> Element {
        match self {
            Solid::Box([a, b, c]) => {
                Element::new("box").attr("size", format!("{} {} {}", f(a), f(b), f(c)))
            }
            Solid::Cylinder(r, l) => Element::new("cylinder")
                .attr("radius", f(r))
                .attr("length", f(l)),
        }
    }
}

/// Shortest decimal that reads back to the same f64, with tiny rounding noise removed.
fn f(x: f64) -> String {
    let r = (x * 1e12).round() / 1e12;
    let v = if (r - x).abs() < 1e-14 { r } else { x };
    if v == 0.0 {
        "0".to_owned()
    } else {
        format!("{v}")
    }
}

struct Body {
    name: String,
    mass: f64,
    /// Centre of the shape (and, unless overridden, of mass) in the link frame.
    centre: [f64; 3],
    com: Option<[f64; 3]>,
    solid: Option<Solid>,
    comment: Option<String>,
}

struct JointDef {
    name: String,
    kind: &'static str,
    parent: String,
    child: String,
    xyz: [f64; 3],
    axis: [f64; 3],
    limit: Option<(f64, f64, f64)>,
}

#[derive(Default)]
struct Urdf {
    bodies: Vec<Body>,
    joints: Vec<JointDef>,
}

const X: [f64; 3] = [1.0, 0.0, 0.0];
const Y: [f64; 3] = [0.0, 1.0, 0.0];
const Z: [f64; 3] = [0.0, 0.0, 1.0];

impl Urdf {
    fn body(&mut self, name: &str, mass: f64, centre: [f64; 3], solid: Solid) {
        self.bodies.push(Body {
            name: name.to_owned(),
            mass,
            centre,
            com: None,
            solid: Some(solid),
            comment: None,
        });
    }

    /// A limb segment: a cylinder of `length` hanging below its joint.
    fn segment(&mut self, name: &str, mass: f64, radius: f64, length: f64) {
        let solid = Solid::Cylinder(radius, length);
        self.body(name, mass, [0.0, 0.0, -length / 2.0], solid);
    }

    /// A massless link between two joints of a chain (`from` and `to` name the joints).
    fn between(&mut self, name: &str, from: &str, to: &str) {
        self.frame(name, &format!("massless link between {from} and {to}"));
    }

    fn frame(&mut self, name: &str, comment: &str) {
        self.bodies.push(Body {
            name: name.to_owned(),
            mass: 0.0,
            centre: [0.0; 3],
            com: None,
            solid: None,
            comment: Some(comment.to_owned()),
        });
    }

    #[allow(clippy::too_many_arguments)]
    fn joint(
        &mut self,
        name: &str,
        parent: &str,
        child: &str,
        xyz: [f64; 3],
        axis: [f64; 3],
        lower: f64,
        upper: f64,
        effort: f64,
    ) {
        self.joints.push(JointDef {
            name: name.to_owned(),
            kind: "revolute",
            parent: parent.to_owned(),
            child: child.to_owned(),
            xyz,
            axis,
            limit: Some((lower, upper, effort)),
        });
    }

    fn fixed(&mut self, name: &str, parent: &str, child: &str, xyz: [f64; 3]) {
        self.joints.push(JointDef {
            name: name.to_owned(),
            kind: "fixed",
            parent: parent.to_owned(),
            child: child.to_owned(),
            xyz,
            axis: X,
            limit: None,
        });
    }

    fn to_xml(&self, header: &str) -> String {
        let mut w = XmlWriter::with_declaration("<?xml version=\"1.0\"?>");
        w.comment_block(header);
        w.open(Element::new("robot").attr("name", "paper_humanoid"));
        let origin = |xyz: [f64; 3]| {
            Element::new("origin")
                .attr("xyz", format!("{} {} {}", f(xyz[0]), f(xyz[1]), f(xyz[2])))
                .attr("rpy", "0 0 0")
        };
        for b in &self.bodies {
            w.blank_line();
            if let Some(c) = &b.comment {
                w.comment(c);
            }
            w.open(Element::new("link").attr("name", &b.name));
            let i = b.solid.map_or([0.0; 3], |sh| sh.inertia(b.mass));
            w.open(Element::new("inertial"));
            w.leaf(origin(b.com.unwrap_or(b.centre)));
            w.leaf(Element::new("mass").attr("value", f(b.mass)));
            w.leaf(
                Element::new("inertia")
                    .attr("ixx", f(i[0]))
                    .attr("ixy", "0")
                    .attr("ixz", "0")
                    .attr("iyy", f(i[1]))
                    .attr("iyz", "0")
                    .attr("izz", f(i[2])),
            );
            w.close();
            if let Some(sh) = b.solid {
                for tag in ["visual", "collision"] {
                    w.open(Element::new(tag));
                    w.leaf(origin(b.centre));
                    w.wrapped_leaf(Element::new("geometry"), sh.element());
                    w.close();
                }
            }
            w.close();
        }
        for j in &self.joints {
            w.blank_line();
            w.open(
                Element::new("joint")
                    .attr("name", &j.name)
                    .attr("type", j.kind),
            );
            w.leaf(Element::new("parent").attr("link", &j.parent));
            w.leaf(Element::new("child").attr("link", &j.child));
            w.leaf(origin(j.xyz));
            if let Some((lo, hi, effort)) = j.limit {
                let axis = format!("{} {} {}", f(j.axis[0]), f(j.axis[1]), f(j.axis[2]));
                w.leaf(Element::new("axis").attr("xyz", axis));
                w.leaf(
                    Element::new("limit")
                        .attr("lower", f(lo))
                        .attr("upper", f(hi))
                        .attr("effort", f(effort))
                        .attr("velocity", "10"),
                );
            }
            w.close();
        }
        w.finish()
    }
}

/// The knees' effort limit, N·m: TALOS's knee rating (`leg_*_4_joint`, 300 N·m, for a 90 kg
/// robot). At 200 N·m, the other leg joints' limit, the paper's gaits need up to 233 N·m at a
/// knee, and up to 205 N·m holding still in a single-support posture of a slope walk, which no
/// slower motion reduces (see the header).
const KNEE_EFFORT: f64 = 300.0;

/// The URDF header comment; `pelvis_centre` is where the pelvis block ended up.
fn header(pelvis_centre: [f64; 3]) -> String {
    format!(
        "  The humanoid of Zheng, Lin, Manocha, Adiwahono and Chew (ICRA 2010), Sec. 8.1 and Fig. 3.
  Generated by `cargo xtask fixtures` (xtask/src/robot.rs); do not edit by hand.

  Stated: 1.75 m tall, 75 kg, 30 DoF (per leg hip yaw/roll/pitch, knee pitch, ankle pitch/roll,
  toe pitch; per arm shoulder pitch/roll/yaw, elbow pitch, wrist pitch/roll; waist roll/yaw;
  neck pitch/yaw). Masses (kg): head 4, trunk 24, upper arm 3.5, lower arm 2, hand 1.8, thigh 8,
  shank 6, foot 2.2. Lengths (m): head 0.22, trunk 0.58, upper arm 0.32, lower arm 0.28,
  hand 0.16, thigh 0.42, shank 0.42, foot 0.31 long and 0.11 high. \"The CoM is fixed at the hip
  and 0.84 m high when the robot stands upright.\"

  Reconciliation. The stated lengths stack up to the stated height exactly: foot 0.11 + shank
  0.42 + thigh 0.42 + trunk 0.58 + head 0.22 = 1.75 m. All of them are kept, so the hip joints
  are 0.95 m above the soles standing upright, the neck joints 1.53 m. \"The CoM is fixed at the
  hip\" is read as: the CoM is fixed relative to the pelvis (hip) body (a walking-pattern
  generator carries it at a constant offset in the pelvis frame), and it is 0.84 m high
  standing, i.e. {drop} m below the hip joints. That needs the upper body's mass low in the
  trunk: of the trunk's 24 kg, {mp} kg are a pelvis block (hip actuators, battery) around the
  hip joints, {pb} m, and {mt} kg a light torso shell from the waist joints
  (0.08 m above the hip joints) to the neck joints, {tb} m. The pelvis block is
  centred ({px}, 0, {pz}) m from the hip-joint midpoint (the pelvis frame), chosen so that
  the whole-body CoM with all joints zero is at (0, 0, -{drop}) m in the pelvis frame: 0.84 m
  above the soles and over the midpoint of the soles. All stated masses are kept (sum 75 kg);
  the foot's 2.2 kg is split into foot 1.8 kg and toe 0.4 kg (about their volumes). Links
  between the joints of one multi-axis joint (hip, ankle, shoulder, wrist, waist, neck) are
  massless. Every body is a uniform box or cylinder of its drawn size, its CoM at the shape's
  centre and its inertia that of the shape.

  Effort limits (not stated; chosen): 200 N·m for the hips, ankles and waist, 300 N·m for the
  knees (TALOS's knee rating, for a 90 kg robot), 80 N·m for the shoulders and elbows, 50 N·m
  for the toes, 30 N·m for the wrists and neck.
  The knees were 200 N·m at first: the paper's gaits on its slopes need up to 233 N·m at a knee,
  and up to 205 N·m with the robot at rest in a single-support posture at the CoM height 0.72 m,
  which no slower motion reduces.

  Frames. World and every link at zero angles: x forward, y left, z up. The root link is
  `pelvis`, its origin at the midpoint of the hip joints. Sole frames `l_sole` / `r_sole`: at the
  centre of the sole's bottom face, z along the sole normal, x toward the toe; the ankle joints
  are 0.11 m straight above them, the hip joints 0.95 m above them, 0.09 m either side of the
  pelvis centre.
",
        drop = f(HIP_HEIGHT - COM_HEIGHT),
        mp = f(M_PELVIS),
        mt = f(M_TORSO),
        pb = dims(PELVIS_BOX),
        tb = dims(TORSO_BOX),
        px = f(pelvis_centre[0]),
        pz = f(pelvis_centre[2]),
    )
}

fn dims(d: [f64; 3]) -> String {
    format!("{} x {} x {}", f(d[0]), f(d[1]), f(d[2]))
}

/// Builds the URDF with the pelvis block (its shape and CoM) centred at `pelvis_centre`.
fn build(pelvis_centre: [f64; 3]) -> Urdf {
    let mut u = Urdf::default();
    u.body("pelvis", M_PELVIS, pelvis_centre, Solid::Box(PELVIS_BOX));
    if let Some(b) = u.bodies.last_mut() {
        b.comment = Some(format!(
            "pelvis block (hip actuators, battery), centred ({}, 0, {}) m from the hip-joint midpoint so that the whole-body CoM is {} m below it",
            f(pelvis_centre[0]),
            f(pelvis_centre[2]),
            f(HIP_HEIGHT - COM_HEIGHT)
        ));
    }
    u.frame(
        "waist_roll_link",
        "massless link between the waist roll and yaw joints",
    );
    u.body(
        "torso",
        M_TORSO,
        [0.0, 0.0, TORSO / 2.0],
        Solid::Box(TORSO_BOX),
    );
    u.frame(
        "neck_pitch_link",
        "massless link between the neck pitch and yaw joints",
    );
    u.body(
        "head",
        M_HEAD,
        [0.0, 0.0, HEAD / 2.0],
        Solid::Box([0.18, 0.16, HEAD]),
    );
    u.joint(
        "waist_roll",
        "pelvis",
        "waist_roll_link",
        [0.0, 0.0, PELVIS_HEIGHT],
        X,
        -0.5,
        0.5,
        200.0,
    );
    u.joint(
        "waist_yaw",
        "waist_roll_link",
        "torso",
        [0.0; 3],
        Z,
        -1.0,
        1.0,
        200.0,
    );
    u.joint(
        "neck_pitch",
        "torso",
        "neck_pitch_link",
        [0.0, 0.0, TORSO],
        Y,
        -0.8,
        0.8,
        30.0,
    );
    u.joint(
        "neck_yaw",
        "neck_pitch_link",
        "head",
        [0.0; 3],
        Z,
        -1.2,
        1.2,
        30.0,
    );
    for (p, s) in [("l", 1.0), ("r", -1.0)] {
        let n = |x: &str| format!("{p}_{x}");
        // Leg.
        u.between(&n("hip_yaw_link"), "hip yaw", "roll");
        u.between(&n("hip_roll_link"), "hip roll", "pitch");
        u.segment(&n("thigh"), M_THIGH, 0.06, THIGH);
        u.segment(&n("shank"), M_SHANK, 0.05, SHANK);
        u.between(&n("ankle_pitch_link"), "ankle pitch", "roll");
        let heel_len = FOOT_LENGTH / 2.0 + TOE_X;
        u.body(
            &n("foot"),
            M_FOOT,
            [TOE_X - heel_len / 2.0, 0.0, -ANKLE_HEIGHT / 2.0],
            Solid::Box([heel_len, FOOT_WIDTH, ANKLE_HEIGHT]),
        );
        u.frame(
            &n("sole"),
            "sole frame: centre of the sole's bottom face, z normal to the sole, x toward the toe",
        );
        let toe_len = FOOT_LENGTH / 2.0 - TOE_X;
        u.body(
            &n("toe"),
            M_TOE,
            [toe_len / 2.0, 0.0, 0.0],
            Solid::Box([toe_len, FOOT_WIDTH, TOE_HEIGHT]),
        );
        u.joint(
            &n("hip_yaw"),
            "pelvis",
            &n("hip_yaw_link"),
            [0.0, s * HIP_Y, 0.0],
            Z,
            -1.0,
            1.0,
            200.0,
        );
        u.joint(
            &n("hip_roll"),
            &n("hip_yaw_link"),
            &n("hip_roll_link"),
            [0.0; 3],
            X,
            -0.8,
            0.8,
            200.0,
        );
        u.joint(
            &n("hip_pitch"),
            &n("hip_roll_link"),
            &n("thigh"),
            [0.0; 3],
            Y,
            -2.2,
            0.9,
            200.0,
        );
        u.joint(
            &n("knee_pitch"),
            &n("thigh"),
            &n("shank"),
            [0.0, 0.0, -THIGH],
            Y,
            0.0,
            2.6,
            KNEE_EFFORT,
        );
        u.joint(
            &n("ankle_pitch"),
            &n("shank"),
            &n("ankle_pitch_link"),
            [0.0, 0.0, -SHANK],
            Y,
            -1.5,
            1.2,
            200.0,
        );
        u.joint(
            &n("ankle_roll"),
            &n("ankle_pitch_link"),
            &n("foot"),
            [0.0; 3],
            X,
            -0.8,
            0.8,
            200.0,
        );
        u.fixed(
            &n("sole_joint"),
            &n("foot"),
            &n("sole"),
            [0.0, 0.0, -ANKLE_HEIGHT],
        );
        u.joint(
            &n("toe_pitch"),
            &n("foot"),
            &n("toe"),
            [TOE_X, 0.0, -ANKLE_HEIGHT + TOE_HEIGHT / 2.0],
            Y,
            -0.8,
            0.8,
            50.0,
        );
        // Arm.
        u.between(&n("shoulder_pitch_link"), "shoulder pitch", "roll");
        u.between(&n("shoulder_roll_link"), "shoulder roll", "yaw");
        u.segment(&n("upper_arm"), M_UPPER_ARM, 0.045, UPPER_ARM);
        u.segment(&n("lower_arm"), M_LOWER_ARM, 0.04, LOWER_ARM);
        u.between(&n("wrist_pitch_link"), "wrist pitch", "roll");
        u.body(
            &n("hand"),
            M_HAND,
            [0.0, 0.0, -HAND / 2.0],
            Solid::Box([0.1, 0.04, HAND]),
        );
        u.joint(
            &n("shoulder_pitch"),
            "torso",
            &n("shoulder_pitch_link"),
            [0.0, s * SHOULDER_Y, TORSO - SHOULDER_DROP],
            Y,
            -3.0,
            3.0,
            80.0,
        );
        u.joint(
            &n("shoulder_roll"),
            &n("shoulder_pitch_link"),
            &n("shoulder_roll_link"),
            [0.0; 3],
            X,
            -1.6,
            1.6,
            80.0,
        );
        u.joint(
            &n("shoulder_yaw"),
            &n("shoulder_roll_link"),
            &n("upper_arm"),
            [0.0; 3],
            Z,
            -1.6,
            1.6,
            80.0,
        );
        u.joint(
            &n("elbow_pitch"),
            &n("upper_arm"),
            &n("lower_arm"),
            [0.0, 0.0, -UPPER_ARM],
            Y,
            -2.6,
            0.0,
            80.0,
        );
        u.joint(
            &n("wrist_pitch"),
            &n("lower_arm"),
            &n("wrist_pitch_link"),
            [0.0, 0.0, -LOWER_ARM],
            Y,
            -1.2,
            1.2,
            30.0,
        );
        u.joint(
            &n("wrist_roll"),
            &n("wrist_pitch_link"),
            &n("hand"),
            [0.0; 3],
            X,
            -1.2,
            1.2,
            30.0,
        );
    }
    u
}

/// The standing pose of the root: pelvis frame (hip-joint midpoint) 0.95 m above the ground.
pub(crate) fn standing_root() -> Isometry3<f64> {
    Isometry3::translation(0.0, 0.0, HIP_HEIGHT)
}

/// The fixture URDF text, with the pelvis block placed so that the whole-body CoM standing
/// upright is 0.84 m high, over the midpoint of the soles.
pub(crate) fn urdf_text() -> Result<String, String> {
    let centre = [0.0; 3];
    let first =
        Robot::from_urdf_str(&build(centre).to_xml(&header(centre))).map_err(|e| e.to_string())?;
    let q = first.zero_configuration();
    let com = first
        .center_of_mass(&standing_root(), &q)
        .map_err(|e| e.to_string())?;
    // The CoM is linear in the pelvis's CoM: shift it by M/m_pelvis times the miss.
    let miss = Vector3::new(0.0, 0.0, COM_HEIGHT) - com;
    let shift = miss * (first.total_mass() / M_PELVIS);
    let tuned = [centre[0] + shift.x, 0.0, centre[2] + shift.z];
    let rounded = tuned.map(|v| (v * 1e9).round() / 1e9);
    Ok(build(rounded).to_xml(&header(rounded)))
}

/// The robot fixture files.
pub(crate) fn fixtures() -> Result<Vec<GeneratedFile>, String> {
    Ok(vec![GeneratedFile::text(URDF_PATH, urdf_text()?)])
}

// ---- Figures --------------------------------------------------------------------------------

/// Points on the surface outline of a shape, in the world.
fn shape_points(pose: &Isometry3<f64>, g: &Geometry) -> Vec<Vector3<f64>> {
    let mut local = Vec::new();
    match g {
        Geometry::Box { size } => {
            for i in 0..8 {
                let sx = if i & 1 == 0 { -0.5 } else { 0.5 };
                let sy = if i & 2 == 0 { -0.5 } else { 0.5 };
                let sz = if i & 4 == 0 { -0.5 } else { 0.5 };
                local.push(Vector3::new(sx * size.x, sy * size.y, sz * size.z));
            }
        }
        Geometry::Cylinder { radius, length } | Geometry::Capsule { radius, length } => {
            for k in 0..24 {
                let a = k as f64 * std::f64::consts::TAU / 24.0;
                for z in [-0.5 * length, 0.5 * length] {
                    local.push(Vector3::new(radius * a.cos(), radius * a.sin(), z));
                }
            }
        }
        Geometry::Sphere { radius } => {
            for k in 0..24 {
                let a = k as f64 * std::f64::consts::TAU / 24.0;
                let (c, s) = (radius * a.cos(), radius * a.sin());
                local.extend([
                    Vector3::new(c, s, 0.0),
                    Vector3::new(c, 0.0, s),
                    Vector3::new(0.0, c, s),
                ]);
            }
        }
        Geometry::Mesh { .. } => {}
    }
    local
        .into_iter()
        .map(|p| (pose * Point3::from(p)).coords)
        .collect()
}

fn color_of(link: &str) -> Color {
    if link.contains("thigh") || link.contains("shank") {
        "#1f77b4"
    } else if link.contains("foot") || link.contains("toe") {
        "#17456b"
    } else if link.contains("arm") || link.contains("hand") {
        "#2ca02c"
    } else if link == "head" {
        "#ff7f0e"
    } else {
        "#7f7f7f"
    }
}

/// Draws the robot at `(root, q)` into `plot`, projecting world points by `proj`.
fn draw(
    plot: &mut Plot,
    robot: &Robot,
    root: &Isometry3<f64>,
    q: &nalgebra::DVector<f64>,
    proj: &dyn Fn(&Vector3<f64>) -> [f64; 2],
    opacity: f64,
    joints: bool,
) -> Result<(), String> {
    let poses = robot
        .forward_kinematics(root, q)
        .map_err(|e| e.to_string())?;
    // Draw far side first: for the side view, the right (y < 0) side is behind.
    let mut order: Vec<usize> = (0..robot.links().len()).collect();
    order.sort_by_key(|&i| {
        if robot.links()[i].name.starts_with("r_") {
            0
        } else {
            1
        }
    });
    for &i in &order {
        let link = &robot.links()[i];
        for s in &link.visuals {
            let pts: Vec<[f64; 2]> = shape_points(&(poses[i] * s.origin), &s.geometry)
                .iter()
                .map(proj)
                .collect();
            let c = color_of(&link.name);
            plot.polygon(convex_hull(pts), c, c, opacity);
        }
    }
    if joints {
        for j in robot.joints() {
            if j.kind.is_movable() {
                plot.marker(proj(&poses[j.child].translation.vector), 2.0, "#000000");
            }
        }
    }
    Ok(())
}

/// The robot figures for `docs/`.
pub(crate) fn figures() -> Result<Vec<GeneratedFile>, String> {
    let robot = Robot::from_urdf_str(&urdf_text()?).map_err(|e| e.to_string())?;
    let root = standing_root();
    let q = robot.zero_configuration();
    let com = robot.center_of_mass(&root, &q).map_err(|e| e.to_string())?;
    let ground = |plot: &mut Plot, lo: f64, hi: f64| {
        plot.line(vec![[lo, 0.0], [hi, 0.0]], "#444444", 1.0, false);
    };

    // Front view: y to the viewer's left means plotting −y rightwards would mirror; a front
    // view looks along −x, so the robot's left (+y) appears on the viewer's right.
    let front_proj = |p: &Vector3<f64>| [p.y, p.z];
    let mut front = Plot::new(
        "Fixture robot, front view (zero joint angles)",
        520.0,
        760.0,
    )
    .labels("y (m), robot's left to the right", "z (m)")
    .equal_aspect();
    ground(&mut front, -0.45, 0.45);
    draw(&mut front, &robot, &root, &q, &front_proj, 0.55, true)?;
    front.marker([com.y, com.z], 5.0, "#d62728");
    front.label([-0.47, com.z], format!("CoM {:.2} m", com.z), "#d62728");
    front.label([-0.47, HIP_HEIGHT + 0.03], "hips 0.95 m", "#000000");
    front.label([0.12, 1.62], "head 4 kg", "#000000");
    front.label([-0.12, 1.25], "torso 4.5 kg", "#000000");
    front.label([-0.47, HIP_HEIGHT + 0.1], "pelvis 19.5 kg", "#000000");
    front.label([0.14, 0.7], "thigh 8 kg", "#000000");
    front.label([0.12, 0.3], "shank 6 kg", "#000000");
    front.label([0.26, 1.32], "upper arm 3.5", "#000000");
    front.label([0.26, 1.02], "lower arm 2", "#000000");
    front.label([0.26, 0.8], "hand 1.8", "#000000");

    // Side view: upright on the left; on the right a walking posture as a pattern generator
    // sets it, carrying the CoM fixed in the pelvis frame: pelvis 0.83 m up (CoM 0.72 m by that
    // offset), a 0.45 m step with the rear (right) sole flat and the front (left) sole on a 20°
    // slope, 0.12 m higher; the legs solved by IK.
    let shift = 0.5;
    let side_proj = |p: &Vector3<f64>| [p.x, p.z];
    let mut side = Plot::new("Fixture robot, side view", 620.0, 760.0)
        .labels("x (m), forward", "z (m)")
        .equal_aspect();
    ground(&mut side, -shift - 0.3, shift + 0.05);
    let upright_root = Isometry3::translation(-shift, 0.0, HIP_HEIGHT);
    draw(&mut side, &robot, &upright_root, &q, &side_proj, 0.55, true)?;
    side.marker([com.x - shift, com.z], 5.0, "#d62728");
    side.label(
        [-shift + 0.1, com.z],
        format!("CoM {:.2} m", com.z),
        "#d62728",
    );
    side.label([-shift - 0.16, -0.05], "upright", "#000000");

    let [left, right] = robot.default_legs().map_err(|e| e.to_string())?;
    let mut q_walk = q.clone();
    // Seed with bent knees so that the knee-forward branch is taken.
    for name in ["l_knee_pitch", "r_knee_pitch"] {
        q_walk[robot.dof_index(name).map_err(|e| e.to_string())?] = 0.8;
    }
    let carried = HIP_HEIGHT - COM_HEIGHT;
    let walk_root = Isometry3::translation(shift, 0.0, 0.72 + carried);
    let slope = 20f64.to_radians();
    let front_sole = Isometry3::from_parts(
        Translation3::new(shift + 0.225, 0.1, 0.12),
        UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -slope),
    );
    let rear_sole = Isometry3::translation(shift - 0.225, -0.1, 0.0);
    left.solve(&robot, &walk_root, &front_sole, &mut q_walk)
        .map_err(|e| e.to_string())?;
    right
        .solve(&robot, &walk_root, &rear_sole, &mut q_walk)
        .map_err(|e| e.to_string())?;
    let com_walk = robot
        .center_of_mass(&walk_root, &q_walk)
        .map_err(|e| e.to_string())?;
    // The slope under the front foot.
    let fx = front_sole.translation.vector.x;
    let (c, s_) = (slope.cos(), slope.sin());
    side.line(
        vec![
            [fx - 0.22 * c, 0.12 - 0.22 * s_],
            [fx + 0.22 * c, 0.12 + 0.22 * s_],
        ],
        "#444444",
        1.0,
        false,
    );
    side.line(
        vec![[shift - 0.35, 0.0], [fx - 0.22 * c, 0.12 - 0.22 * s_]],
        "#444444",
        1.0,
        false,
    );
    draw(
        &mut side, &robot, &walk_root, &q_walk, &side_proj, 0.55, true,
    )?;
    let pelvis_z = walk_root.translation.vector.z;
    side.marker([shift, pelvis_z - carried], 4.0, "#9467bd");
    side.label(
        [shift + 0.1, 1.25],
        format!("carried CoM {:.2} m", pelvis_z - carried),
        "#9467bd",
    );
    side.marker([com_walk.x, com_walk.z], 5.0, "#d62728");
    side.label(
        [shift + 0.1, 1.18],
        format!("CoM {:.3} m,", com_walk.z),
        "#d62728",
    );
    side.label(
        [shift + 0.1, 1.11],
        format!("{:.1} cm ahead", 100.0 * (com_walk.x - shift)),
        "#d62728",
    );
    side.label(
        [shift - 0.3, -0.05],
        format!("walking (pelvis {pelvis_z:.2} m)"),
        "#000000",
    );

    Ok(vec![
        GeneratedFile::svg(
            "docs/figures/robot-front.svg",
            &front.to_svg(),
            "docs",
            SOURCE,
        ),
        GeneratedFile::svg(
            "docs/figures/robot-side.svg",
            &side.to_svg(),
            "docs",
            SOURCE,
        ),
    ])
}
