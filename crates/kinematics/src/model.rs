//! The kinematic tree: links with mass properties, joints with axes and limits, and the
//! joint-configuration vector (indexed inside, keyed by URDF joint name at the edge).

use std::collections::BTreeMap;

use nalgebra::{DVector, Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::{KinematicsError, Result};

/// Mass properties of a link, in the link's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Inertial {
    /// Mass in kg (zero for a massless frame link).
    pub mass: f64,
    /// Centre of mass in the link frame, m.
    pub com: Vector3<f64>,
    /// Inertia tensor about the link's centre of mass, in link-frame axes, kg m².
    pub inertia: Matrix3<f64>,
}

impl Inertial {
    /// No mass, no inertia.
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        }
    }
}

/// Something a URDF said that was not taken as written, to be shown to the user: the robot
/// loaded, but a value of the file was changed. [`Robot::warnings`] lists them; the text names
/// the element and what was done (the file name is the caller's to add).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum UrdfWarning {
    /// A link's inertia tensor was zero to round-off, semi-definite or slightly indefinite
    /// (the floating-point noise of a tool that wrote it, e.g. iCub's 1e-20 entries): its
    /// eigenvalues below `floor` were raised to `floor`, in the tensor's own eigenvectors.
    InertiaRepaired {
        /// The link's name.
        link: String,
        /// Its mass, kg.
        mass: f64,
        /// The eigenvalues as written, ascending, kg m².
        eigenvalues: [f64; 3],
        /// The eigenvalue floor, kg m²: the link's mass at 1 mm (zero for a massless link).
        floor: f64,
    },
}

impl std::fmt::Display for UrdfWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::InertiaRepaired {
                link,
                mass,
                eigenvalues,
                floor,
            } => write!(
                f,
                "link `{link}` ({mass} kg): inertia tensor is not positive definite (eigenvalues \
                 {} kg m²); raised the eigenvalues below {floor:.2e} kg m² (the link's mass at \
                 1 mm) to that value",
                crate::error::eigenvalue_list(eigenvalues)
            ),
        }
    }
}

/// A geometric primitive of a visual or collision element.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// A box with the given full side lengths, centred on its frame.
    Box {
        /// Side lengths along x, y, z, m.
        size: Vector3<f64>,
    },
    /// A cylinder along its frame's z axis, centred on its frame.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Length along z, m.
        length: f64,
    },
    /// A capsule along its frame's z axis (cylinder length without the caps).
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Length of the cylindrical part, m.
        length: f64,
    },
    /// A sphere centred on its frame.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// A mesh file (kept as a reference; never opened by this crate).
    Mesh {
        /// The file name as written, e.g. a `package://` URI.
        filename: String,
        /// Scale along x, y, z.
        scale: Vector3<f64>,
    },
}

/// A visual or collision element: a geometry placed in its link's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// Pose of the geometry's frame in the link frame.
    pub origin: Isometry3<f64>,
    /// The primitive.
    pub geometry: Geometry,
}

/// A rigid body of the tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// The URDF name.
    pub name: String,
    /// Mass, centre of mass and inertia.
    pub inertial: Inertial,
    /// Visual elements (for drawings).
    pub visuals: Vec<Shape>,
    /// Collision elements (for simulation and contact).
    pub collisions: Vec<Shape>,
    /// Index of the joint whose child this link is; `None` for the root.
    pub parent_joint: Option<usize>,
    /// Indices of the joints whose parent this link is, in file order.
    pub child_joints: Vec<usize>,
}

/// How a joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum JointKind {
    /// No motion.
    Fixed,
    /// Rotation about the axis, with limits.
    Revolute,
    /// Rotation about the axis, without limits.
    Continuous,
    /// Translation along the axis, with limits.
    Prismatic,
}

impl JointKind {
    /// True for the kinds that move (revolute, continuous, prismatic).
    pub fn is_movable(self) -> bool {
        !matches!(self, JointKind::Fixed)
    }
}

/// Position limits of a joint (rad or m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
}

impl Limits {
    /// True when `value` lies within the limits, widened by `tol`.
    pub fn contains(&self, value: f64, tol: f64) -> bool {
        value >= self.lower - tol && value <= self.upper + tol
    }
}

/// A joint whose value follows another joint: `q = multiplier · q_master + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    /// Index of the master joint (an independent movable joint).
    pub master: usize,
    /// Gain.
    pub multiplier: f64,
    /// Offset (rad or m).
    pub offset: f64,
}

/// A joint of the tree: the child link's frame is `parent frame · origin · motion(q)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The URDF name.
    pub name: String,
    /// How it moves.
    pub kind: JointKind,
    /// Index of the parent link.
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// Pose of the joint frame (= child link frame at q = 0) in the parent link frame.
    pub origin: Isometry3<f64>,
    /// Unit axis in the joint frame.
    pub axis: Unit<Vector3<f64>>,
    /// Position limits, when the joint has them.
    pub limits: Option<Limits>,
    /// The URDF's largest speed (rad/s or m/s), when it gives a positive one.
    pub velocity_limit: Option<f64>,
    /// The URDF's largest torque or force (N·m or N), when it gives a positive one.
    pub effort_limit: Option<f64>,
    /// Index in the configuration vector, for independent movable joints.
    pub dof: Option<usize>,
    /// Set when the joint mimics another one (it then has no `dof`).
    pub mimic: Option<Mimic>,
}

impl Joint {
    /// The joint's motion at value `value`: a rotation about or a translation along the axis.
    pub fn motion(&self, value: f64) -> Isometry3<f64> {
        match self.kind {
            JointKind::Fixed => Isometry3::identity(),
            JointKind::Revolute | JointKind::Continuous => Isometry3::from_parts(
                Translation3::identity(),
                UnitQuaternion::from_axis_angle(&self.axis, value),
            ),
            JointKind::Prismatic => Isometry3::from_parts(
                Translation3::from(self.axis.into_inner() * value),
                UnitQuaternion::identity(),
            ),
        }
    }

    /// True for revolute and continuous joints.
    pub fn is_rotational(&self) -> bool {
        matches!(self.kind, JointKind::Revolute | JointKind::Continuous)
    }
}

/// A robot: a tree of links joined by joints, with the root link first.
///
/// Links are stored parent-before-child (a depth-first order from the root), so one pass over
/// them computes forward kinematics; link `i > 0` is the child of joint `i - 1`.
/// The configuration vector `q` has one entry per independent movable joint, in link order;
/// [`Robot::dof_names`] gives its column names.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub(crate) name: String,
    pub(crate) links: Vec<Link>,
    pub(crate) joints: Vec<Joint>,
    pub(crate) dofs: Vec<usize>,
    pub(crate) link_index: BTreeMap<String, usize>,
    pub(crate) joint_index: BTreeMap<String, usize>,
    pub(crate) total_mass: f64,
    pub(crate) warnings: Vec<UrdfWarning>,
}

impl Robot {
    /// The robot's name from the URDF.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// All links, root first, parents before children.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// All joints; joint `i` has child link `i + 1`.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The root link (the pelvis of a humanoid).
    pub fn root(&self) -> &Link {
        &self.links[0]
    }

    /// What loading changed in the URDF's values (each with the element it is about), in
    /// link order (root first); empty when the file was taken as written.
    pub fn warnings(&self) -> &[UrdfWarning] {
        &self.warnings
    }

    /// Sum of the link masses, kg.
    pub fn total_mass(&self) -> f64 {
        self.total_mass
    }

    /// Index of the link called `name`.
    pub fn link_index(&self, name: &str) -> Result<usize> {
        self.link_index
            .get(name)
            .copied()
            .ok_or_else(|| KinematicsError::UnknownLink {
                link: name.to_owned(),
            })
    }

    /// Index (into [`Robot::joints`]) of the joint called `name`, of any kind.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joint_index.get(name).copied()
    }

    /// Number of degrees of freedom: the length of a configuration vector.
    pub fn dof_count(&self) -> usize {
        self.dofs.len()
    }

    /// The joint names of the configuration vector's entries, in order.
    pub fn dof_names(&self) -> impl ExactSizeIterator<Item = &str> + '_ {
        self.dofs.iter().map(move |&j| self.joints[j].name.as_str())
    }

    /// The joint behind configuration entry `dof`.
    pub fn dof_joint(&self, dof: usize) -> Option<&Joint> {
        self.dofs.get(dof).map(|&j| &self.joints[j])
    }

    /// The configuration index of the independent movable joint called `name`.
    pub fn dof_index(&self, name: &str) -> Result<usize> {
        self.joint_index(name)
            .and_then(|j| self.joints[j].dof)
            .ok_or_else(|| KinematicsError::UnknownJoint {
                joint: name.to_owned(),
            })
    }

    /// The all-zero configuration.
    pub fn zero_configuration(&self) -> DVector<f64> {
        DVector::zeros(self.dof_count())
    }

    /// A configuration from values keyed by joint name; joints not named are zero.
    ///
    /// A name that is not a degree of freedom, or a non-finite value, is an error.
    pub fn configuration_from_map(&self, values: &BTreeMap<String, f64>) -> Result<DVector<f64>> {
        let mut q = self.zero_configuration();
        for (name, &v) in values {
            let i = self.dof_index(name)?;
            if !v.is_finite() {
                return Err(KinematicsError::NonFiniteInput {
                    what: format!("joint `{name}`"),
                });
            }
            q[i] = v;
        }
        Ok(q)
    }

    /// The configuration as values keyed by joint name (sorted by name).
    pub fn configuration_to_map(&self, q: &DVector<f64>) -> Result<BTreeMap<String, f64>> {
        self.check_vector("configuration", q)?;
        Ok(self
            .dof_names()
            .zip(q.iter())
            .map(|(n, &v)| (n.to_owned(), v))
            .collect())
    }

    /// Checks that `v` has one finite entry per degree of freedom.
    pub fn check_vector(&self, what: &str, v: &DVector<f64>) -> Result<()> {
        if v.len() != self.dof_count() {
            return Err(KinematicsError::WrongLength {
                what: what.to_owned(),
                expected: self.dof_count(),
                got: v.len(),
            });
        }
        if let Some(i) = v.iter().position(|x| !x.is_finite()) {
            return Err(KinematicsError::NonFiniteInput {
                what: format!("{what}[{i}] (joint `{}`)", self.joints[self.dofs[i]].name),
            });
        }
        Ok(())
    }

    /// The value of joint `joint` in configuration `q` (mimic joints follow their master;
    /// fixed joints are zero). `q` must have been checked.
    pub fn joint_value(&self, joint: usize, q: &DVector<f64>) -> f64 {
        let j = &self.joints[joint];
        if let Some(d) = j.dof {
            q[d]
        } else if let Some(m) = j.mimic {
            let master = self.joints[m.master].dof.map_or(0.0, |d| q[d]);
            m.multiplier * master + m.offset
        } else {
            0.0
        }
    }

    /// The rate of joint `joint` for joint velocities `qd` (mimic joints scale their master's).
    pub fn joint_rate(&self, joint: usize, qd: &DVector<f64>) -> f64 {
        let j = &self.joints[joint];
        if let Some(d) = j.dof {
            qd[d]
        } else if let Some(m) = j.mimic {
            m.multiplier * self.joints[m.master].dof.map_or(0.0, |d| qd[d])
        } else {
            0.0
        }
    }

    /// The joints on the path from the root to `link`, root side first.
    pub fn chain_to(&self, link: usize) -> Vec<usize> {
        let mut chain = Vec::new();
        let mut at = link;
        while let Some(j) = self.links.get(at).and_then(|l| l.parent_joint) {
            chain.push(j);
            at = self.joints[j].parent;
        }
        chain.reverse();
        chain
    }
}

/// Checks a pose for NaN and infinities.
pub(crate) fn check_pose(what: &str, pose: &Isometry3<f64>) -> Result<()> {
    let t = pose.translation.vector;
    let r = pose.rotation.coords;
    if t.iter().chain(r.iter()).all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(KinematicsError::NonFiniteInput {
            what: what.to_owned(),
        })
    }
}

/// Checks a 3-vector for NaN and infinities.
pub(crate) fn check_vec3(what: &str, v: &Vector3<f64>) -> Result<()> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(KinematicsError::NonFiniteInput {
            what: what.to_owned(),
        })
    }
}
