//! The robot as an MJCF body tree, its position servos, its mimic constraints and the joint
//! values of a keyframe, from the kinematic model read from its URDF.
//!
//! Each URDF link is a `<body>` placed by its parent joint's origin, carrying that joint
//! (`hinge` or `slide`, range from the URDF limits), its inertial and its collision geoms.
//! A link that is only a frame (fixed joint, no mass, no geometry, no children, like a sole
//! frame) is a `<site>` of its parent instead. The root gets a free joint.

use std::path::{Path, PathBuf};

use nalgebra::{DVector, Isometry3, Matrix3, UnitQuaternion, Vector3};
use wrenchwalk_kinematics::{Geometry, Inertial, JointKind, Link, Robot, Shape};

use crate::error::CliError;
use wrenchwalk_io::xml::{Element, XmlWriter, num, nums};

/// The class the robot's bodies use (contact flags, friction, colour), defined by the scene.
pub(crate) const ROBOT_CLASS: &str = "robot";

/// Mesh formats MuJoCo reads.
const MESH_FORMATS: [&str; 3] = ["stl", "obj", "msh"];

/// The position servo on every actuated joint: torque `kp·(q_ref − q) − kv·q̇`, with `kv`
/// chosen by MuJoCo for the damping ratio `damping_ratio` at the joint's inertia, and the
/// motor's reflected rotor inertia `armature` on every joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Servo {
    /// Position gain, N·m/rad (N/m for a prismatic joint).
    pub kp: f64,
    /// Damping ratio (1 = critical), from which MuJoCo derives the velocity gain.
    pub damping_ratio: f64,
    /// Rotor inertia reflected through the gearbox, kg·m² (kg for a prismatic joint): it
    /// keeps a stiff servo on a light link (a toe, a wrist) stable at millisecond steps.
    pub armature: f64,
}

/// A mesh file a collision geom needs, to be copied beside the scene.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MeshFile {
    /// The file the URDF names, resolved.
    pub source: PathBuf,
    /// Where the scene expects it, relative to the scene file.
    pub target: String,
}

/// The name of the free joint of the root body: `floating_base`, made unique against the
/// robot's joint names.
pub(super) fn free_joint_name(robot: &Robot) -> String {
    let mut name = "floating_base".to_string();
    while robot.joint_index(&name).is_some() {
        name.push('_');
    }
    name
}

/// True for a link written as a site: a leaf frame on a fixed joint, without mass or shapes.
fn is_frame(robot: &Robot, link: &Link) -> bool {
    let fixed = link
        .parent_joint
        .is_some_and(|j| robot.joints()[j].kind == JointKind::Fixed);
    fixed
        && link.child_joints.is_empty()
        && link.collisions.is_empty()
        && link.inertial.mass == 0.0
        && link.inertial.inertia == Matrix3::zeros()
}

/// The lower bounds MuJoCo puts on every body's mass (kg) and principal inertia (kg·m²)
/// through `<compiler boundmass boundinertia>`: it refuses a moving body without mass, such
/// as the massless link between the yaw and roll joints of a hip.
pub(super) const MASS_BOUND: (f64, f64) = (1e-6, 1e-9);

/// The links MuJoCo will give [`MASS_BOUND`]: moving bodies with no mass of their own.
pub(super) fn massless_moving_links(robot: &Robot) -> Vec<&str> {
    robot
        .links()
        .iter()
        .filter(|l| {
            l.parent_joint
                .is_some_and(|j| robot.joints()[j].kind.is_movable())
                && l.inertial.mass < MASS_BOUND.0
        })
        .map(|l| l.name.as_str())
        .collect()
}

/// `pos` and `quat` attributes of a pose (left out when zero / identity).
fn placed(mut e: Element, pose: &Isometry3<f64>) -> Element {
    let t = pose.translation.vector;
    if t != Vector3::zeros() {
        e = e.attr("pos", nums([t.x, t.y, t.z]));
    }
    if pose.rotation != UnitQuaternion::identity() {
        let q = pose.rotation.quaternion();
        e = e.attr("quat", nums([q.w, q.i, q.j, q.k]));
    }
    e
}

fn inertial(i: &Inertial) -> Option<Element> {
    if i.mass == 0.0 && i.inertia == Matrix3::zeros() {
        return None;
    }
    let c = i.com;
    let m = &i.inertia;
    let e = Element::new("inertial")
        .attr("pos", nums([c.x, c.y, c.z]))
        .attr("mass", num(i.mass));
    let diagonal = m[(0, 1)] == 0.0 && m[(0, 2)] == 0.0 && m[(1, 2)] == 0.0;
    Some(if diagonal {
        e.attr("diaginertia", nums([m[(0, 0)], m[(1, 1)], m[(2, 2)]]))
    } else {
        // MJCF's order: Ixx Iyy Izz Ixy Ixz Iyz (the model is symmetric by construction).
        e.attr(
            "fullinertia",
            nums([
                m[(0, 0)],
                m[(1, 1)],
                m[(2, 2)],
                m[(0, 1)],
                m[(0, 2)],
                m[(1, 2)],
            ]),
        )
    })
}

/// Resolves a URDF mesh reference: a path relative to the URDF's directory, an absolute path,
/// `file://` + path, or `package://NAME/rest` with `NAME` a directory at or above the URDF's.
fn resolve_mesh(filename: &str, urdf_dir: &Path) -> Result<PathBuf, String> {
    let path = if let Some(rest) = filename.strip_prefix("file://") {
        PathBuf::from(rest)
    } else if let Some(rest) = filename.strip_prefix("package://") {
        let (package, inside) = rest.split_once('/').unwrap_or((rest, ""));
        urdf_dir
            .ancestors()
            .find(|d| d.file_name().is_some_and(|n| n == package))
            .map(|d| d.join(inside))
            .ok_or_else(|| {
                format!(
                    "cannot resolve `{filename}`: no directory `{package}` at or above {}",
                    urdf_dir.display()
                )
            })?
    } else {
        urdf_dir.join(filename)
    };
    if !path.is_file() {
        return Err(format!("mesh `{filename}`: no file {}", path.display()));
    }
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    if !MESH_FORMATS.contains(&ext.as_str()) {
        return Err(format!(
            "mesh `{filename}`: MuJoCo reads only {} files; convert it",
            MESH_FORMATS.join(", ")
        ));
    }
    Ok(path)
}

fn geom_name(link: &Link, k: usize) -> String {
    format!("{}_collision_{k}", link.name)
}

/// The collision geom of `shape` (MuJoCo sizes are half-lengths; cylinders and capsules lie
/// along z in both formats).
fn geom(name: &str, shape: &Shape) -> Element {
    let e = Element::new("geom").attr("name", name);
    let e = match &shape.geometry {
        Geometry::Box { size } => e
            .attr("type", "box")
            .attr("size", nums((size * 0.5).iter().copied())),
        Geometry::Cylinder { radius, length } => e
            .attr("type", "cylinder")
            .attr("size", nums([*radius, 0.5 * length])),
        Geometry::Capsule { radius, length } => e
            .attr("type", "capsule")
            .attr("size", nums([*radius, 0.5 * length])),
        Geometry::Sphere { radius } => e.attr("type", "sphere").attr("size", num(*radius)),
        Geometry::Mesh { .. } => e.attr("type", "mesh").attr("mesh", name),
    };
    placed(e, &shape.origin)
}

/// The robot's collision meshes: `<mesh>` assets and the files to copy beside the scene.
/// Errors name the link and the file when a mesh cannot be found or read by MuJoCo.
pub(crate) fn mesh_assets(
    robot: &Robot,
    urdf: &Path,
) -> Result<(Vec<Element>, Vec<MeshFile>), CliError> {
    let urdf_dir = urdf.parent().unwrap_or(Path::new("."));
    let mut assets = Vec::new();
    let mut files = Vec::new();
    for link in robot.links() {
        for (k, shape) in link.collisions.iter().enumerate() {
            let Geometry::Mesh { filename, scale } = &shape.geometry else {
                continue;
            };
            let source = resolve_mesh(filename, urdf_dir).map_err(|message| CliError::Invalid {
                file: urdf.display().to_string(),
                field: format!("link `{}` collision {k}", link.name),
                message,
            })?;
            let name = geom_name(link, k);
            let ext = source
                .extension()
                .map(|e| e.to_string_lossy().to_lowercase())
                .unwrap_or_default();
            let target = format!("meshes/{name}.{ext}");
            assets.push(
                Element::new("mesh")
                    .attr("name", &name)
                    .attr("file", &target)
                    .attr("scale", nums(scale.iter().copied())),
            );
            files.push(MeshFile { source, target });
        }
    }
    Ok((assets, files))
}

/// The links in body order (depth first, children in file order: the order MuJoCo numbers
/// bodies and joints in).
fn body_order(robot: &Robot) -> Vec<usize> {
    let mut order = Vec::with_capacity(robot.links().len());
    let mut stack = vec![0];
    while let Some(l) = stack.pop() {
        order.push(l);
        for &j in robot.links()[l].child_joints.iter().rev() {
            stack.push(robot.joints()[j].child);
        }
    }
    order
}

/// Writes the robot's body tree into `w` (inside `<worldbody>`), the root placed at `root`.
/// Links named in `sites` that are bodies also get a site at their origin, so that every sole
/// frame is a site whichever way the URDF writes it.
pub(super) fn write_bodies(
    w: &mut XmlWriter,
    robot: &Robot,
    root: &Isometry3<f64>,
    sites: &[&str],
) {
    write_body(w, robot, 0, root, sites);
}

fn write_body(w: &mut XmlWriter, robot: &Robot, l: usize, pose: &Isometry3<f64>, sites: &[&str]) {
    let link = &robot.links()[l];
    let mut body = placed(Element::new("body").attr("name", &link.name), pose);
    if l == 0 {
        body = body.attr("childclass", ROBOT_CLASS);
    }
    w.open(body);
    match link.parent_joint.map(|j| &robot.joints()[j]) {
        None => w.leaf(Element::new("freejoint").attr("name", free_joint_name(robot))),
        Some(j) if j.kind.is_movable() => {
            let a = j.axis.into_inner();
            let kind = if j.kind == JointKind::Prismatic {
                "slide"
            } else {
                "hinge"
            };
            let mut e = Element::new("joint")
                .attr("name", &j.name)
                .attr("type", kind)
                .attr("axis", nums([a.x, a.y, a.z]));
            if let Some(lim) = j.limits {
                e = e.attr("range", nums([lim.lower, lim.upper]));
            }
            w.leaf(e);
        }
        Some(_) => {}
    }
    if let Some(e) = inertial(&link.inertial) {
        w.leaf(e);
    }
    for (k, shape) in link.collisions.iter().enumerate() {
        w.leaf(geom(&geom_name(link, k), shape));
    }
    if sites.contains(&link.name.as_str()) {
        w.leaf(Element::new("site").attr("name", &link.name));
    }
    for &j in &link.child_joints {
        let joint = &robot.joints()[j];
        let child = &robot.links()[joint.child];
        if is_frame(robot, child) {
            w.leaf(placed(
                Element::new("site").attr("name", &child.name),
                &joint.origin,
            ));
        } else {
            write_body(w, robot, joint.child, &joint.origin, sites);
        }
    }
    w.close();
}

/// One `<position>` servo per degree of freedom, in the robot's degree-of-freedom order,
/// named after its joint; `ctrlrange` is the joint's range and `forcerange` its URDF effort
/// limit, when it has them.
pub(super) fn actuators(robot: &Robot, servo: &Servo) -> Vec<Element> {
    (0..robot.dof_count())
        .filter_map(|d| robot.dof_joint(d))
        .map(|j| {
            let mut e = Element::new("position")
                .attr("name", &j.name)
                .attr("joint", &j.name)
                .attr("kp", num(servo.kp))
                .attr("dampratio", num(servo.damping_ratio));
            if let Some(lim) = j.limits {
                e = e.attr("ctrlrange", nums([lim.lower, lim.upper]));
            }
            if let Some(effort) = j.effort_limit {
                e = e.attr("forcerange", nums([-effort, effort]));
            }
            e
        })
        .collect()
}

/// The degrees of freedom whose URDF gives no effort limit (their servos are unlimited).
pub(super) fn unlimited_servos(robot: &Robot) -> Vec<&str> {
    (0..robot.dof_count())
        .filter_map(|d| robot.dof_joint(d))
        .filter(|j| j.effort_limit.is_none())
        .map(|j| j.name.as_str())
        .collect()
}

/// A joint equality per mimic joint: `q = offset + multiplier · q_master`.
pub(super) fn mimic_constraints(robot: &Robot) -> Vec<Element> {
    robot
        .joints()
        .iter()
        .filter_map(|j| {
            let m = j.mimic?;
            Some(
                Element::new("joint")
                    .attr("name", format!("{}_mimic", j.name))
                    .attr("joint1", &j.name)
                    .attr("joint2", &robot.joints()[m.master].name)
                    .attr("polycoef", nums([m.offset, m.multiplier, 0.0, 0.0, 0.0])),
            )
        })
        .collect()
}

/// MuJoCo's `qpos` for the root at `root` and the joints at `q` (degree-of-freedom order):
/// position, quaternion `w x y z`, then every moving joint (mimic joints included) in body
/// order. `q` must have one entry per degree of freedom.
pub(super) fn qpos(robot: &Robot, root: &Isometry3<f64>, q: &DVector<f64>) -> Vec<f64> {
    let t = root.translation.vector;
    let r = root.rotation.quaternion();
    let mut out = vec![t.x, t.y, t.z, r.w, r.i, r.j, r.k];
    for l in body_order(robot) {
        let Some(j) = robot.links()[l].parent_joint else {
            continue;
        };
        if robot.joints()[j].kind.is_movable() {
            out.push(robot.joint_value(j, q));
        }
    }
    out
}
