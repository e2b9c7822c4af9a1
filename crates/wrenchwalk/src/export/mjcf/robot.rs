//! The robot as an MJCF body tree, its position servos, its mimic constraints and the joint
//! values of a keyframe, from the kinematic model read from its URDF.
//!
//! Each URDF link is a `<body>` placed by its parent joint's origin, carrying that joint
//! (`hinge` or `slide`, range from the URDF limits), its inertial and its collision geoms.
//! A link that is only a frame (fixed joint, no mass, no geometry, no children, like a sole
//! frame) is a `<site>` of its parent instead. The root gets a free joint.

use std::path::{Path, PathBuf};

use wrenchwalk_kinematics::{PackagePaths, SoleFrame};
use wrenchwalk_sim::{FootCollision, FootSource, SOLE_BOX_THICKNESS};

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

/// The robot's collision geoms as the scene writes them: per link, the geoms of its body; the
/// `<mesh>` assets and the files to copy beside the scene; one note per simplification.
#[derive(Debug, Clone, Default)]
pub(crate) struct CollisionPlan {
    /// Per kinematic link, the geoms written in its body (a frame link's in its parent's).
    pub per_link: Vec<Vec<Element>>,
    /// The `<mesh>` assets.
    pub assets: Vec<Element>,
    /// The mesh files to copy.
    pub files: Vec<MeshFile>,
    /// What was left out or replaced, one sentence each (for the README).
    pub notes: Vec<String>,
}

/// Which collision geoms the scene gets: the URDF's primitives; its meshes, resolved through
/// `paths` (an error names the link and every place looked at), unless `no_meshes` or MuJoCo
/// cannot read their format (left out, said in a note); and for each foot that fell back to
/// the sole rectangle (`feet`, [`wrenchwalk_sim::foot_collisions`]), that box in place of the
/// foot's own collision elements.
pub(crate) fn collision_plan(
    robot: &Robot,
    urdf: &Path,
    paths: &PackagePaths,
    no_meshes: bool,
    feet: &[FootCollision; 2],
) -> Result<CollisionPlan, CliError> {
    let links = robot.links();
    let mut plan = CollisionPlan {
        per_link: vec![Vec::new(); links.len()],
        ..CollisionPlan::default()
    };
    let replaced: Vec<usize> = feet
        .iter()
        .filter(|f| f.fell_back())
        .flat_map(|f| foot_link_indices(robot, f))
        .collect();
    let (mut left_out, mut unreadable) = (0usize, Vec::new());
    for (l, link) in links.iter().enumerate() {
        if replaced.contains(&l) {
            continue;
        }
        for (k, shape) in link.collisions.iter().enumerate() {
            let name = geom_name(link, k);
            let Geometry::Mesh { filename, scale } = &shape.geometry else {
                plan.per_link[l].push(geom(&name, shape));
                continue;
            };
            if no_meshes {
                left_out += 1;
                continue;
            }
            let source = paths.resolve(filename, urdf, &link.name)?;
            let ext = source
                .extension()
                .map(|e| e.to_string_lossy().to_lowercase())
                .unwrap_or_default();
            if !MESH_FORMATS.contains(&ext.as_str()) {
                unreadable.push(format!("{} ({filename})", link.name));
                continue;
            }
            let target = format!("meshes/{name}.{ext}");
            plan.assets.push(
                Element::new("mesh")
                    .attr("name", &name)
                    .attr("file", &target)
                    .attr("scale", nums(scale.iter().copied())),
            );
            plan.files.push(MeshFile { source, target });
            plan.per_link[l].push(geom(&name, shape));
        }
    }
    for foot in feet.iter().filter(|f| f.fell_back()) {
        for (k, (l, shape)) in foot.shapes.iter().enumerate() {
            let name = format!("{}_sole_box_{k}", links[*l].name);
            // A frame link is a site of its parent's body: the box goes there.
            let (body, shape) = match links[*l].parent_joint {
                Some(j) if is_frame(robot, &links[*l]) => {
                    let joint = &robot.joints()[j];
                    let moved = Shape {
                        origin: joint.origin * shape.origin,
                        geometry: shape.geometry.clone(),
                    };
                    (joint.parent, moved)
                }
                _ => (*l, shape.clone()),
            };
            plan.per_link[body].push(geom(&name, &shape));
        }
        if let FootSource::SoleRectangle { length, width, .. } = foot.source {
            plan.notes.push(format!(
                "Foot {}: its collision has no primitive shape, so it collides as the sole \
                 rectangle, a box {} × {} m and {} m deep whose bottom face is centred on the \
                 sole frame (as in `wrenchwalk replay`).",
                foot.sole_link,
                num(length),
                num(width),
                num(SOLE_BOX_THICKNESS)
            ));
        }
    }
    if left_out > 0 {
        plan.notes.push(format!(
            "--no-meshes: the robot's {left_out} collision meshes are left out; it collides \
             through its primitive shapes (and the feet's sole boxes) only."
        ));
    }
    if !unreadable.is_empty() {
        plan.notes.push(format!(
            "MuJoCo reads only {} meshes: the collision meshes of {} links are left out \
             ({}); convert them to STL or OBJ to collide them.",
            MESH_FORMATS.join(", "),
            unreadable.len(),
            unreadable.join(", ")
        ));
    }
    Ok(plan)
}

/// The links of `foot`'s foot: its sole link's foot body and everything below it (the links
/// whose collision elements its fallback replaces).
fn foot_link_indices(robot: &Robot, foot: &FootCollision) -> Vec<usize> {
    let Ok(sole) = robot.link_index(&foot.sole_link) else {
        return Vec::new();
    };
    // The simulator's own foot: the links its fallback replaces there.
    let inside = wrenchwalk_sim::foot_links(robot, sole);
    (0..inside.len()).filter(|&l| inside[l]).collect()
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
/// Sole links (of `sites`) that are bodies also get a site at their origin, so that every sole
/// frame is a site whichever way the URDF writes it; a sole away from its link's frame is a
/// site `<link>_sole` at its offset.
pub(super) fn write_bodies(
    w: &mut XmlWriter,
    robot: &Robot,
    root: &Isometry3<f64>,
    sites: &[&SoleFrame],
    geoms: &[Vec<Element>],
) {
    write_body(w, robot, 0, root, (sites, geoms));
}

fn write_body(
    w: &mut XmlWriter,
    robot: &Robot,
    l: usize,
    pose: &Isometry3<f64>,
    (sites, geoms): (&[&SoleFrame], &[Vec<Element>]),
) {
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
    for g in geoms.get(l).into_iter().flatten() {
        w.leaf(g.clone());
    }
    for sole in sites.iter().filter(|s| s.link == link.name) {
        w.leaf(sole_site(sole, &Isometry3::identity()));
    }
    for &j in &link.child_joints {
        let joint = &robot.joints()[j];
        let child = &robot.links()[joint.child];
        if is_frame(robot, child) {
            w.leaf(placed(
                Element::new("site").attr("name", &child.name),
                &joint.origin,
            ));
            for sole in sites.iter().filter(|s| s.link == child.name) {
                if !sole.is_link_frame() {
                    w.leaf(sole_site(sole, &joint.origin));
                }
            }
        } else {
            write_body(w, robot, joint.child, &joint.origin, (sites, geoms));
        }
    }
    w.close();
}

/// The site of `sole` in a body where its link's frame is at `link`: the link's name at its
/// frame, or `<link>_sole` at the sole's offset.
fn sole_site(sole: &SoleFrame, link: &Isometry3<f64>) -> Element {
    if sole.is_link_frame() {
        placed(Element::new("site").attr("name", &sole.link), link)
    } else {
        placed(
            Element::new("site").attr("name", format!("{}_sole", sole.link)),
            &(link * sole.offset),
        )
    }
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
