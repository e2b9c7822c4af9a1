//! The robot as a rapier multibody, built from our own kinematic model (not from rapier's URDF
//! loader, which resets joints and ignores limits): one rigid body per group of links welded by
//! fixed joints, a free-floating root, one motorised revolute or prismatic multibody joint per
//! movable URDF joint, the URDF's primitive collision shapes.

use nalgebra::{DVector, Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::glamx::{DMat3, DPose3, DVec3};
use rapier3d_f64::prelude::*;
use wrenchwalk_kinematics::{Geometry, Joint, JointKind, Robot, Shape};

use crate::foot_model::{FootCollision, foot_links};

use crate::error::{Result, SimError};
use crate::reference::Reference;
use crate::settings::{RobotMeshes, SimSettings};

/// Collision group of the robot's colliders; they collide with the terrain's group only, so
/// the robot never collides with itself.
pub(crate) const ROBOT_GROUP: Group = Group::GROUP_1;
/// Collision group of the terrain's colliders.
pub(crate) const TERRAIN_GROUP: Group = Group::GROUP_2;

/// Where a motorised joint's target comes from.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Source {
    /// A column of the reference.
    Column(usize),
    /// A URDF mimic joint: `multiplier · column + offset`.
    Mimic {
        column: usize,
        multiplier: f64,
        offset: f64,
    },
}

/// One motorised joint.
#[derive(Debug, Clone)]
pub(crate) struct Motor {
    /// The URDF joint's name.
    pub name: String,
    /// The joint's index in the kinematic model.
    pub joint: usize,
    /// The multibody joint (the handle of its child body).
    pub handle: MultibodyJointHandle,
    /// The joint's one free axis in rapier's joint frame.
    pub axis: JointAxis,
    /// Where its target comes from.
    pub source: Source,
}

impl Motor {
    /// The target (and its rate) from the reference's interpolated columns.
    pub(crate) fn target(&self, q: &DVector<f64>, rate: &DVector<f64>) -> (f64, f64) {
        match self.source {
            Source::Column(c) => (q[c], rate[c]),
            Source::Mimic {
                column,
                multiplier,
                offset,
            } => (multiplier * q[column] + offset, multiplier * rate[column]),
        }
    }
}

/// A collider of the robot: its handle, its link, and the foot (0 left, 1 right) it is part
/// of, if any.
pub(crate) type RobotCollider = (ColliderHandle, usize, Option<usize>);

/// The robot in the physics world.
#[derive(Debug, Clone)]
pub(crate) struct Articulation {
    /// One rigid body per group of welded links; body 0 holds the root link.
    pub bodies: Vec<RigidBodyHandle>,
    /// Per kinematic link: its body and the link frame's pose in that body's frame.
    pub link_frames: Vec<(usize, Isometry3<f64>)>,
    /// The motorised joints.
    pub motors: Vec<Motor>,
    /// Per collider of the robot: the link it belongs to, and the foot (0 left, 1 right) it is
    /// part of, if any.
    pub colliders: Vec<RobotCollider>,
    /// The left and right sole links (kinematic link indices).
    pub sole_links: [usize; 2],
    /// The sole frames in those links' frames.
    pub sole_offsets: [Isometry3<f64>; 2],
    /// The links (not of a foot) whose mesh collision shapes are not simulated.
    pub meshes_left_out: Vec<String>,
}

pub(crate) fn to_pose(iso: &Isometry3<f64>) -> DPose3 {
    (*iso).into()
}

pub(crate) fn from_pose(pose: &DPose3) -> Isometry3<f64> {
    (*pose).into()
}

fn to_vec(v: &Vector3<f64>) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

/// A rotation taking the x axis onto `axis` (rapier's revolute and prismatic joints act along
/// their frame's x axis).
fn x_onto(axis: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        // `axis` is −x: half a turn about z.
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}

/// A collider for a URDF primitive, placed at `at` in its body's frame; `None` for meshes.
fn collider_for(shape: &Shape, at: &Isometry3<f64>) -> Result<Option<ColliderBuilder>> {
    let degenerate = |what: &str| SimError::Robot(format!("a collision {what} has a size ≤ 0"));
    let pose = at * shape.origin;
    let (builder, pose) = match &shape.geometry {
        Geometry::Box { size } => {
            if size.iter().any(|s| !(*s > 0.0)) {
                return Err(degenerate("box"));
            }
            (
                ColliderBuilder::cuboid(size.x / 2.0, size.y / 2.0, size.z / 2.0),
                pose,
            )
        }
        Geometry::Cylinder { radius, length } => {
            if !(*radius > 0.0 && *length > 0.0) {
                return Err(degenerate("cylinder"));
            }
            // URDF cylinders run along z, parry's along y: a quarter turn about x maps y to z.
            let turn =
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
            (
                ColliderBuilder::cylinder(length / 2.0, *radius),
                pose * Isometry3::from_parts(Translation3::identity(), turn),
            )
        }
        Geometry::Capsule { radius, length } => {
            if !(*radius > 0.0 && *length >= 0.0) {
                return Err(degenerate("capsule"));
            }
            (ColliderBuilder::capsule_z(length / 2.0, *radius), pose)
        }
        Geometry::Sphere { radius } => {
            if !(*radius > 0.0) {
                return Err(degenerate("sphere"));
            }
            (ColliderBuilder::ball(*radius), pose)
        }
        Geometry::Mesh { .. } => return Ok(None),
    };
    Ok(Some(builder.position(to_pose(&pose))))
}

/// The convex hull of a URDF mesh (STL or OBJ, scaled), placed at `at` in its body's frame;
/// `None` without `meshes` or for another format. A mesh that cannot be found or read is an
/// error naming the link and the file.
fn mesh_collider(
    shape: &Shape,
    at: &Isometry3<f64>,
    link: &str,
    meshes: Option<&RobotMeshes>,
) -> Result<Option<ColliderBuilder>> {
    let (Geometry::Mesh { filename, scale }, Some(m)) = (&shape.geometry, meshes) else {
        return Ok(None);
    };
    let path = m.paths.resolve(filename, &m.urdf, link)?;
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    if !["stl", "obj"].contains(&ext.as_str()) {
        return Ok(None);
    }
    let soup = wrenchwalk_terrain::load_mesh(&path).map_err(|e| {
        SimError::Robot(format!(
            "link `{link}`: collision mesh {}: {e}",
            path.display()
        ))
    })?;
    let points: Vec<DVec3> = soup
        .vertices
        .iter()
        .map(|v| to_vec(&v.component_mul(scale)))
        .collect();
    let builder = ColliderBuilder::convex_hull(&points).ok_or_else(|| {
        SimError::Robot(format!(
            "link `{link}`: collision mesh {} has no convex hull (flat or empty)",
            path.display()
        ))
    })?;
    Ok(Some(builder.position(to_pose(&(at * shape.origin)))))
}

/// Which reference column drives each degree of freedom; every robot joint must be in the
/// reference and every reference joint in the robot.
fn columns(robot: &Robot, reference: &Reference) -> Result<Vec<usize>> {
    for name in &reference.joint_names {
        if robot.dof_index(name).is_err() {
            return Err(SimError::JointMismatch {
                joint: name.clone(),
                message: format!(
                    "is in the reference but is not a movable joint of robot `{}`",
                    robot.name()
                ),
            });
        }
    }
    robot
        .dof_names()
        .map(|name| {
            reference
                .joint_names
                .iter()
                .position(|n| n == name)
                .ok_or_else(|| SimError::JointMismatch {
                    joint: name.to_owned(),
                    message: "is a joint of the robot but has no column in the reference".into(),
                })
        })
        .collect()
}

/// The first sample's joint angles in the robot's degree-of-freedom order.
fn first_configuration(robot: &Robot, reference: &Reference, cols: &[usize]) -> DVector<f64> {
    let mut q = robot.zero_configuration();
    for (dof, &c) in cols.iter().enumerate() {
        q[dof] = reference.q[0][c];
    }
    q
}

/// The first sample's joint angles of `reference` on `robot` (every robot joint must be in it).
pub(crate) fn start_configuration(robot: &Robot, reference: &Reference) -> Result<DVector<f64>> {
    Ok(first_configuration(
        robot,
        reference,
        &columns(robot, reference)?,
    ))
}

/// Per joint: true when it is welded (fixed, or held still by the reference when `constant`).
fn welded_joints(
    robot: &Robot,
    reference: &Reference,
    cols: &[usize],
    constant: bool,
) -> Vec<bool> {
    let still = |dof: usize| {
        let c = cols[dof];
        let first = reference.q[0][c];
        reference.q.iter().all(|q| (q[c] - first).abs() <= 1e-12)
    };
    robot
        .joints()
        .iter()
        .map(|j| {
            j.kind == JointKind::Fixed
                || (constant
                    && match (j.dof, j.mimic) {
                        (Some(d), _) => still(d),
                        (None, Some(m)) => robot.joints()[m.master].dof.is_none_or(still),
                        (None, None) => true,
                    })
        })
        .collect()
}

/// The links grouped into rigid bodies: fixed children (and, if asked, joints the reference
/// holds still) welded into their parent's body.
struct Welding {
    /// Per joint: welded.
    welded: Vec<bool>,
    /// Per kinematic link: its body and the link frame's pose in that body's frame.
    link_frames: Vec<(usize, Isometry3<f64>)>,
    /// Per body: the link whose frame is the body's.
    body_links: Vec<usize>,
}

impl Welding {
    /// The bodies of `robot` at the joint values `q0`, with the joints `welded`.
    fn new(robot: &Robot, welded: Vec<bool>, q0: &DVector<f64>) -> Self {
        let mut link_frames: Vec<(usize, Isometry3<f64>)> = vec![(0, Isometry3::identity())];
        let mut body_links: Vec<usize> = vec![0];
        for (i, j) in robot.joints().iter().enumerate() {
            let frame = if welded[i] {
                let (b, at) = link_frames[j.parent];
                (b, at * j.origin * j.motion(robot.joint_value(i, q0)))
            } else {
                body_links.push(i + 1);
                (body_links.len() - 1, Isometry3::identity())
            };
            link_frames.push(frame);
        }
        Welding {
            welded,
            link_frames,
            body_links,
        }
    }

    /// The mass properties of body `b` from the URDF inertials of its links (colliders carry
    /// no density).
    fn mass_of(&self, robot: &Robot, b: usize) -> MassProperties {
        let mut mass = MassProperties::default();
        for (l, link) in robot.links().iter().enumerate() {
            let (lb, at) = self.link_frames[l];
            if lb != b || !(link.inertial.mass > 0.0) {
                continue;
            }
            let i = &link.inertial.inertia;
            let m = DMat3::from_cols(
                DVec3::new(i[(0, 0)], i[(1, 0)], i[(2, 0)]),
                DVec3::new(i[(0, 1)], i[(1, 1)], i[(2, 1)]),
                DVec3::new(i[(0, 2)], i[(1, 2)], i[(2, 2)]),
            );
            let local = MassProperties::with_inertia_matrix(
                to_vec(&link.inertial.com),
                link.inertial.mass,
                m,
            );
            mass += local.transform_by(&to_pose(&at));
        }
        mass
    }

    /// Inserts the bodies into `world`, each at its link's pose among `poses`.
    fn add_bodies(
        &self,
        world: &mut PhysicsWorld,
        robot: &Robot,
        poses: &[Isometry3<f64>],
    ) -> Vec<RigidBodyHandle> {
        let mut bodies = Vec::with_capacity(self.body_links.len());
        for (b, &main) in self.body_links.iter().enumerate() {
            let body = RigidBodyBuilder::dynamic()
                .pose(to_pose(&poses[main]))
                .additional_mass_properties(self.mass_of(robot, b))
                .can_sleep(false)
                .build();
            bodies.push(world.bodies.insert(body));
        }
        bodies
    }

    /// Inserts the URDF's primitives as colliders on `bodies`, colliding with the terrain only,
    /// and the sole boxes of the `feet` that fell back to them; returns each collider with its
    /// link and foot, and the links whose mesh collisions are left out (feet excluded).
    fn add_colliders(
        &self,
        world: &mut PhysicsWorld,
        robot: &Robot,
        bodies: &[RigidBodyHandle],
        feet: &[FootCollision; 2],
        sole_links: [usize; 2],
        (friction, meshes): (f64, Option<&RobotMeshes>),
    ) -> Result<(Vec<RobotCollider>, Vec<String>)> {
        let links = robot.links();
        let inside = sole_links.map(|sole| foot_links(robot, sole));
        let groups = InteractionGroups::new(ROBOT_GROUP, TERRAIN_GROUP, InteractionTestMode::And);
        let mut colliders = Vec::new();
        let mut meshes_left_out = Vec::new();
        let insert = |world: &mut PhysicsWorld,
                      colliders: &mut Vec<(ColliderHandle, usize, Option<usize>)>,
                      builder: ColliderBuilder,
                      l: usize,
                      foot: Option<usize>| {
            let collider = builder
                .density(0.0)
                .friction(friction)
                .restitution(0.0)
                .collision_groups(groups)
                .build();
            let (b, _) = self.link_frames[l];
            let handle = world
                .colliders
                .insert_with_parent(collider, bodies[b], &mut world.bodies);
            colliders.push((handle, l, foot));
        };
        for (l, link) in links.iter().enumerate() {
            let (_, at) = self.link_frames[l];
            let foot = (0..2).find(|&side| inside[side][l]);
            if foot.is_some_and(|side| feet[side].fell_back()) {
                continue;
            }
            for shape in &link.collisions {
                let builder = match collider_for(shape, &at)? {
                    Some(b) => Some(b),
                    None if foot.is_none() => mesh_collider(shape, &at, &link.name, meshes)?,
                    None => None,
                };
                let Some(builder) = builder else {
                    if foot.is_none() && !meshes_left_out.contains(&link.name) {
                        meshes_left_out.push(link.name.clone());
                    }
                    continue;
                };
                insert(world, &mut colliders, builder, l, foot);
            }
        }
        for (side, foot) in feet.iter().enumerate() {
            if !foot.fell_back() {
                continue;
            }
            for (l, shape) in &foot.shapes {
                let (_, at) = self.link_frames[*l];
                if let Some(builder) = collider_for(shape, &at)? {
                    insert(world, &mut colliders, builder, *l, Some(side));
                }
            }
        }
        for (side, sole) in sole_links.iter().enumerate() {
            if !colliders.iter().any(|&(_, _, foot)| foot == Some(side)) {
                return Err(SimError::Foot {
                    link: links[*sole].name.clone(),
                    message: "has no collision shape on its foot".into(),
                });
            }
        }
        Ok((colliders, meshes_left_out))
    }

    /// Inserts a motorised multibody joint per joint not welded, parent before child, so the
    /// root link's body is the multibody's root; `cols` maps degrees of freedom to reference
    /// columns.
    fn add_motors(
        &self,
        world: &mut PhysicsWorld,
        robot: &Robot,
        bodies: &[RigidBodyHandle],
        cols: &[usize],
        settings: &SimSettings,
    ) -> Result<Vec<Motor>> {
        let mut motors = Vec::new();
        for (i, j) in robot.joints().iter().enumerate() {
            if self.welded[i] {
                continue;
            }
            let (parent_body, parent_at) = self.link_frames[j.parent];
            let (child_body, _) = self.link_frames[i + 1];
            let (joint, axis) = motor_joint(j, &parent_at, settings);
            let source = match (j.dof, j.mimic) {
                (Some(d), _) => Source::Column(cols[d]),
                (None, Some(m)) => Source::Mimic {
                    column: cols[robot.joints()[m.master].dof.unwrap_or(0)],
                    multiplier: m.multiplier,
                    offset: m.offset,
                },
                (None, None) => continue,
            };
            let handle = world
                .multibody_joints
                .insert(bodies[parent_body], bodies[child_body], joint, true)
                .ok_or_else(|| {
                    SimError::Robot(format!("joint `{}` closes a kinematic loop", j.name))
                })?;
            motors.push(Motor {
                name: j.name.clone(),
                joint: i,
                handle,
                axis,
                source,
            });
        }
        Ok(motors)
    }
}

/// The multibody joint for URDF joint `j` (its parent link's frame at `parent_at` in the
/// parent body), force-based motor on its one free axis, capped as `settings` ask, with the
/// URDF's limits; and that axis.
fn motor_joint(
    j: &Joint,
    parent_at: &Isometry3<f64>,
    settings: &SimSettings,
) -> (GenericJoint, JointAxis) {
    let align = Isometry3::from_parts(Translation3::identity(), x_onto(&j.axis));
    let (mask, axis) = match j.kind {
        JointKind::Prismatic => (JointAxesMask::LOCKED_PRISMATIC_AXES, JointAxis::LinX),
        _ => (JointAxesMask::LOCKED_REVOLUTE_AXES, JointAxis::AngX),
    };
    let mut joint = GenericJointBuilder::new(mask)
        .local_frame1(to_pose(&(parent_at * j.origin * align)))
        .local_frame2(to_pose(&align))
        .motor_model(axis, MotorModel::ForceBased)
        .build();
    let effort = j.effort_limit.filter(|_| settings.effort_limits);
    let cap = match (settings.max_torque, effort) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    };
    if let Some(max) = cap {
        joint.set_motor_max_force(axis, max);
    }
    if let (Some(limits), true) = (j.limits, j.kind != JointKind::Continuous) {
        joint.set_limits(axis, [limits.lower, limits.upper]);
    }
    (joint, axis)
}

impl Articulation {
    /// Builds the robot in `world`, its root at `root` and its joints at the first sample's
    /// angles, its feet colliding as `feet`.
    pub(crate) fn build(
        world: &mut PhysicsWorld,
        robot: &Robot,
        reference: &Reference,
        settings: &SimSettings,
        (feet, friction): (&[FootCollision; 2], f64),
        root: &Isometry3<f64>,
    ) -> Result<Self> {
        if !(robot.total_mass() > 0.0) {
            return Err(SimError::Robot(format!(
                "`{}` has no mass to simulate",
                robot.name()
            )));
        }
        let cols = columns(robot, reference)?;
        let [(left, left_offset), (right, right_offset)] = [
            reference.sole_links[0].resolve(robot)?,
            reference.sole_links[1].resolve(robot)?,
        ];
        let sole_links = [left, right];
        let q0 = first_configuration(robot, reference, &cols);
        let poses = robot.forward_kinematics(root, &q0)?;
        let welded = welded_joints(robot, reference, &cols, settings.weld_constant_joints);
        let welding = Welding::new(robot, welded, &q0);
        let bodies = welding.add_bodies(world, robot, &poses);
        let (colliders, meshes_left_out) = welding.add_colliders(
            world,
            robot,
            &bodies,
            feet,
            sole_links,
            (friction, settings.meshes.as_ref()),
        )?;
        let motors = welding.add_motors(world, robot, &bodies, &cols, settings)?;
        let articulation = Self {
            bodies,
            link_frames: welding.link_frames,
            motors,
            colliders,
            sole_links,
            sole_offsets: [left_offset, right_offset],
            meshes_left_out,
        };
        articulation.place(world, robot, &q0)?;
        Ok(articulation)
    }

    /// Sets the joints' coordinates to `q` (the root stays where its body is), moves the bodies
    /// accordingly, and turns the multibody's self-contacts off.
    fn place(&self, world: &mut PhysicsWorld, robot: &Robot, q: &DVector<f64>) -> Result<()> {
        let ids: Vec<Option<usize>> = self
            .motors
            .iter()
            .map(|m| world.multibody_joints.get(m.handle).map(|(_, id)| id))
            .collect();
        let Some(first) = self.motors.first() else {
            return Ok(());
        };
        let Some((mb, _)) = world.multibody_joints.get_mut(first.handle) else {
            return Err(SimError::Robot("the multibody was not created".into()));
        };
        mb.set_self_contacts_enabled(false);
        let mut disp = vec![0.0; mb.ndofs()];
        for (m, id) in self.motors.iter().zip(ids) {
            let Some(link) = id.and_then(|id| mb.link(id)) else {
                return Err(SimError::Robot(format!(
                    "joint `{}` is not in the multibody",
                    m.name
                )));
            };
            disp[link.assembly_id()] = robot.joint_value(m.joint, q);
        }
        mb.apply_displacements(&disp);
        mb.forward_kinematics(&world.bodies, true);
        mb.update_rigid_bodies(&mut world.bodies, true);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wrenchwalk_kinematics::PackagePaths;

    /// A cube from 0 to 1 on each axis as ASCII STL (the hull needs only its vertices).
    fn cube_stl() -> String {
        let mut s = String::from("solid cube\n");
        let v = |k: usize| [(k & 1) as f64, ((k >> 1) & 1) as f64, ((k >> 2) & 1) as f64];
        for tri in [
            [0, 1, 3],
            [0, 3, 2],
            [4, 6, 7],
            [4, 7, 5],
            [0, 4, 5],
            [0, 5, 1],
        ] {
            s += "facet normal 0 0 0\nouter loop\n";
            for k in tri {
                let p = v(k);
                s += &format!("vertex {} {} {}\n", p[0], p[1], p[2]);
            }
            s += "endloop\nendfacet\n";
        }
        s + "endsolid cube\n"
    }

    #[test]
    fn a_mesh_collides_as_its_scaled_convex_hull_and_a_missing_one_is_named() {
        let dir = std::env::temp_dir().join(format!("wrenchwalk-sim-mesh-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("meshes")).unwrap();
        std::fs::write(dir.join("meshes/cube.stl"), cube_stl()).unwrap();
        let meshes = RobotMeshes {
            urdf: dir.join("robot.urdf"),
            paths: PackagePaths::default(),
        };
        let shape = Shape {
            origin: Isometry3::translation(0.0, 0.0, 1.0),
            geometry: Geometry::Mesh {
                filename: "meshes/cube.stl".into(),
                scale: Vector3::new(0.1, 0.2, 0.3),
            },
        };
        let at = Isometry3::translation(1.0, 0.0, 0.0);
        let c = mesh_collider(&shape, &at, "torso", Some(&meshes))
            .unwrap()
            .unwrap()
            .build();
        let aabb = c.compute_aabb();
        let (lo, hi) = (aabb.mins, aabb.maxs);
        for (got, want) in [lo.x, lo.y, lo.z, hi.x, hi.y, hi.z]
            .iter()
            .zip([1.0, 0.0, 1.0, 1.1, 0.2, 1.3])
        {
            assert!((got - want).abs() < 1e-9, "{lo:?} {hi:?}");
        }
        // Without meshes: none, as before.
        assert!(mesh_collider(&shape, &at, "torso", None).unwrap().is_none());
        let missing = Shape {
            geometry: Geometry::Mesh {
                filename: "package://nowhere/x.stl".into(),
                scale: Vector3::repeat(1.0),
            },
            ..shape
        };
        let e = mesh_collider(&missing, &at, "torso", Some(&meshes)).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("`torso`") && text.contains("looked at"),
            "{text}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
