//! Rigid-body dynamics of the URDF tree on a floating base: inverse dynamics by the recursive
//! Newton–Euler algorithm ([`Robot::inverse_dynamics`]), and an independent second method, the
//! joint-space equation of motion `M(q) ν̇ + h(q, ν) = [r; τ] + Σ J_iᵀ w_i` with the mass
//! matrix by composite rigid bodies ([`Robot::mass_matrix`]) and the bias forces in Kane's form
//! over geometric Jacobians ([`Robot::bias_forces`], [`Robot::jacobian`]).
//!
//! Generalised velocities `ν = [v_o; ω; q̇]` (length `6 + dof_count`): the world velocity of the
//! root link frame's origin, the root's world angular velocity, then the joint rates in
//! [`Robot::dof_names`] order; `ν̇` is their time derivative (the root entries are a
//! [`Twist`] of accelerations, as in [`Robot::centroidal_angular_momentum_rate`]). The dual
//! generalised forces are `[force; moment about the root frame's origin]` (world axes) on the
//! base, then one torque (N·m) or force (N) per degree of freedom. A mimic joint's torque is
//! carried by its master, times the multiplier.

mod bias;
mod crba;
mod jacobian;
mod rnea;
mod sampled;

use nalgebra::{DVector, Isometry3, Vector3};

pub use rnea::InverseDynamics;
pub use sampled::{sampled_motion, window_motion};

use crate::error::Result;
use crate::model::{Robot, check_vec3};
use crate::velocity::{RobotState, Twist};

/// Number of base coordinates in `ν`: the root's linear and angular velocity.
pub const BASE_DOF: usize = 6;

/// A wrench applied to the robot by its surroundings (the ground on a sole): a force and a
/// moment about the link frame's origin, both in world axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExternalWrench {
    /// Index (into [`Robot::links`]) of the link it acts on.
    pub link: usize,
    /// Force on the link, N (world).
    pub force: Vector3<f64>,
    /// Moment on the link about its frame's origin, N·m (world axes).
    pub moment: Vector3<f64>,
}

impl ExternalWrench {
    /// The same wrench with its moment about `point` (world) instead of the link's origin at
    /// `origin`: `m_point = m + (origin − point) × f`.
    pub fn moment_about(&self, origin: &Vector3<f64>, point: &Vector3<f64>) -> Vector3<f64> {
        self.moment + (origin - point).cross(&self.force)
    }
}

/// The motion of the whole robot at one instant: the root's pose, twist and acceleration and
/// the joints' positions, rates and accelerations (see the module's conventions).
#[derive(Debug, Clone, PartialEq)]
pub struct RobotMotion {
    /// World pose of the root link.
    pub root: Isometry3<f64>,
    /// Velocity of the root frame's origin and the root's angular velocity (world).
    pub root_twist: Twist,
    /// Their time derivatives (world).
    pub root_acceleration: Twist,
    /// Joint positions, [`Robot::dof_names`] order.
    pub q: DVector<f64>,
    /// Joint rates.
    pub qd: DVector<f64>,
    /// Joint accelerations.
    pub qdd: DVector<f64>,
}

impl RobotMotion {
    /// The robot at rest at `root` and `q`.
    pub fn at_rest(root: Isometry3<f64>, q: DVector<f64>) -> Self {
        let n = q.len();
        Self {
            root,
            root_twist: Twist::zero(),
            root_acceleration: Twist::zero(),
            q,
            qd: DVector::zeros(n),
            qdd: DVector::zeros(n),
        }
    }

    /// The posture and velocity part, borrowed (for [`Robot::bias_forces`],
    /// [`Robot::link_twists`], [`Robot::centroidal_angular_momentum`] and the like).
    pub fn state(&self) -> RobotState<'_> {
        RobotState::new(&self.root, &self.root_twist, &self.q, &self.qd)
    }

    /// The generalised velocity `ν = [v_o; ω; q̇]`.
    pub fn velocity(&self) -> DVector<f64> {
        stack(&self.root_twist, &self.qd)
    }

    /// The generalised acceleration `ν̇ = [a_o; ω̇; q̈]`.
    pub fn acceleration(&self) -> DVector<f64> {
        stack(&self.root_acceleration, &self.qdd)
    }

    /// Checks every entry against the robot: lengths, finiteness.
    pub(crate) fn check(&self, robot: &Robot) -> Result<()> {
        self.state().check(robot)?;
        self.root_acceleration.check("root acceleration")?;
        robot.check_vector("joint accelerations", &self.qdd)
    }
}

impl Robot {
    /// Link poses, twists and their time derivatives (indexed like [`Robot::links`]) along a
    /// motion already checked.
    pub(crate) fn link_motion_unchecked(
        &self,
        motion: &RobotMotion,
    ) -> (Vec<Isometry3<f64>>, Vec<Twist>, Vec<Twist>) {
        let poses = self.fk_unchecked(&motion.root, &motion.q);
        let twists = self.twists_unchecked(&poses, &motion.root_twist, &motion.qd);
        let acc = self.accelerations_unchecked(
            &poses,
            &twists,
            &motion.root_acceleration,
            &motion.qd,
            &motion.qdd,
        );
        (poses, twists, acc)
    }
}

/// `[linear; angular; joints]`.
pub(crate) fn stack(t: &Twist, joints: &DVector<f64>) -> DVector<f64> {
    let mut v = DVector::zeros(BASE_DOF + joints.len());
    v.fixed_rows_mut::<3>(0).copy_from(&t.linear);
    v.fixed_rows_mut::<3>(3).copy_from(&t.angular);
    v.rows_mut(BASE_DOF, joints.len()).copy_from(joints);
    v
}

/// Checks external wrenches: known links, finite values.
pub(crate) fn check_external(robot: &Robot, external: &[ExternalWrench]) -> Result<()> {
    for (i, e) in external.iter().enumerate() {
        if e.link >= robot.links.len() {
            return Err(crate::error::KinematicsError::InvalidArgument {
                what: format!("external wrench {i}"),
                reason: format!(
                    "link index {} is out of range (the robot `{}` has {} links)",
                    e.link,
                    robot.name,
                    robot.links.len()
                ),
            });
        }
        let what = format!(
            "external wrench {i} (on link `{}`)",
            robot.links[e.link].name
        );
        check_vec3(&what, &e.force)?;
        check_vec3(&what, &e.moment)?;
    }
    Ok(())
}
