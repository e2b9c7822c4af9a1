//! Inverse dynamics by the recursive Newton–Euler algorithm on a floating base.
//!
//! Outward pass: every link's pose, twist and acceleration from the root's and the joints'
//! ([`Robot::forward_kinematics`] and the link twists of the velocity module). Per link, the
//! net wrench its motion needs, `F = m (c̈ − g)` at its centre of mass and
//! `N = I ω̇ + ω × I ω` about it (world axes), less the external wrenches on it. Inward pass:
//! each joint carries the sum over its subtree, moved to the joint's origin; its torque is that
//! moment (or, for a prismatic joint, that force) along its axis. What reaches the root is the
//! wrench the base itself would have to receive: the *base residual*, zero when the external
//! wrenches are the ones the motion needs.

use nalgebra::{DVector, Vector3, Vector6};

use super::{ExternalWrench, RobotMotion, check_external};
use crate::error::{KinematicsError, Result};
use crate::model::{JointKind, Robot, check_vec3};

/// What [`Robot::inverse_dynamics`] answers.
#[derive(Debug, Clone, PartialEq)]
pub struct InverseDynamics {
    /// One torque (N·m) or force (N) per degree of freedom ([`Robot::dof_names`] order): what
    /// the actuators exert on the child side of each joint.
    pub torques: DVector<f64>,
    /// The wrench the root link would have to receive besides the joints' and the external
    /// wrenches, `[force; moment about the root frame's origin]` (world axes): zero when the
    /// external wrenches are consistent with the motion, so its size certifies them. With no
    /// external wrench it is the total wrench the contacts must supply.
    pub base_residual: Vector6<f64>,
    /// The root frame's origin, world (the point `base_residual`'s moment is about).
    pub root_origin: Vector3<f64>,
}

impl InverseDynamics {
    /// The residual's force, N.
    pub fn residual_force(&self) -> Vector3<f64> {
        self.base_residual.fixed_rows::<3>(0).into_owned()
    }

    /// The residual's moment about `point` (world), N·m.
    pub fn residual_moment_about(&self, point: &Vector3<f64>) -> Vector3<f64> {
        let f = self.residual_force();
        self.base_residual.fixed_rows::<3>(3).into_owned() + (self.root_origin - point).cross(&f)
    }

    /// The torques and the residual as one generalised force `[r; τ]` (length `6 + dof`).
    pub fn generalized_forces(&self) -> DVector<f64> {
        let n = self.torques.len();
        let mut g = DVector::zeros(super::BASE_DOF + n);
        g.fixed_rows_mut::<6>(0).copy_from(&self.base_residual);
        g.rows_mut(super::BASE_DOF, n).copy_from(&self.torques);
        g
    }
}

impl Robot {
    /// Joint torques and base residual of `motion` under gravity `gravity` (m/s², world;
    /// `(0, 0, −9.81)` on Earth) with the `external` wrenches acting, by recursive
    /// Newton–Euler.
    ///
    /// With `external` the contact wrenches of the soles, the torques are what the joints must
    /// exert and [`InverseDynamics::base_residual`] what is left unexplained (zero for
    /// consistent contacts); with no external wrench the residual is the wrench the contacts
    /// must supply.
    ///
    /// Errors: wrong lengths, non-finite values, a link index out of range.
    ///
    /// ```
    /// use nalgebra::{DVector, Isometry3, Vector3};
    /// use wrenchwalk_kinematics::{Robot, RobotMotion};
    ///
    /// // A 2 kg bob on a 1 m massless rod, horizontal: the hinge holds 2 · 9.81 · 1 N·m.
    /// let urdf = r#"<robot name="pendulum">
    ///   <link name="base"/>
    ///   <link name="bob"><inertial><origin xyz="1 0 0"/><mass value="2"/>
    ///     <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
    ///   <joint name="hinge" type="continuous"><parent link="base"/><child link="bob"/>
    ///     <axis xyz="0 1 0"/></joint>
    /// </robot>"#;
    /// let robot = Robot::from_urdf_str(urdf)?;
    /// let motion = RobotMotion::at_rest(Isometry3::identity(), DVector::zeros(1));
    /// let id = robot.inverse_dynamics(&motion, &Vector3::new(0.0, 0.0, -9.81), &[])?;
    /// // About +y, a moment that lifts +x: −2 · 9.81 N·m.
    /// assert!((id.torques[0] + 2.0 * 9.81).abs() < 1e-12);
    /// // The base must carry the weight: 19.62 N up.
    /// assert!((id.residual_force() - Vector3::new(0.0, 0.0, 19.62)).norm() < 1e-12);
    /// # Ok::<(), wrenchwalk_kinematics::KinematicsError>(())
    /// ```
    pub fn inverse_dynamics(
        &self,
        motion: &RobotMotion,
        gravity: &Vector3<f64>,
        external: &[ExternalWrench],
    ) -> Result<InverseDynamics> {
        motion.check(self)?;
        check_vec3("gravity", gravity)?;
        check_external(self, external)?;
        let (poses, twists, acc) = self.link_motion_unchecked(motion);
        let n = self.links.len();
        // Per link, the wrench it receives from its parent joint: force and moment about the
        // link frame's origin (world axes); first the link's own need, then its subtree's.
        let mut force = Vec::with_capacity(n);
        let mut moment = Vec::with_capacity(n);
        for (i, link) in self.links.iter().enumerate() {
            let (pose, t, a) = (&poses[i], &twists[i], &acc[i]);
            let inertial = &link.inertial;
            let rotation = pose.rotation.to_rotation_matrix();
            let s = rotation * inertial.com;
            let c_ddot = a.linear + a.angular.cross(&s) + t.angular.cross(&t.angular.cross(&s));
            let f = inertial.mass * (c_ddot - gravity);
            let i_world = rotation.matrix() * inertial.inertia * rotation.matrix().transpose();
            let m = i_world * a.angular + t.angular.cross(&(i_world * t.angular));
            force.push(f);
            moment.push(m + s.cross(&f));
        }
        for e in external {
            force[e.link] -= e.force;
            moment[e.link] -= e.moment;
        }
        let mut torques = DVector::zeros(self.dof_count());
        for joint in self.joints.iter().rev() {
            let (child, parent) = (joint.child, joint.parent);
            let (f, m) = (force[child], moment[child]);
            if joint.kind.is_movable() {
                let axis = poses[child].rotation * joint.axis.into_inner();
                let tau = match joint.kind {
                    JointKind::Prismatic => axis.dot(&f),
                    _ => axis.dot(&m),
                };
                if let Some(d) = joint.dof {
                    torques[d] += tau;
                } else if let Some(mimic) = joint.mimic
                    && let Some(d) = self.joints[mimic.master].dof
                {
                    torques[d] += mimic.multiplier * tau;
                }
            }
            let r = poses[child].translation.vector - poses[parent].translation.vector;
            force[parent] += f;
            moment[parent] += m + r.cross(&f);
        }
        let base_residual = Vector6::new(
            force[0].x,
            force[0].y,
            force[0].z,
            moment[0].x,
            moment[0].y,
            moment[0].z,
        );
        if !base_residual
            .iter()
            .chain(torques.iter())
            .all(|x| x.is_finite())
        {
            return Err(KinematicsError::NonFiniteInput {
                what: "inverse dynamics (the motion overflows: huge values?)".to_owned(),
            });
        }
        Ok(InverseDynamics {
            torques,
            base_residual,
            root_origin: motion.root.translation.vector,
        })
    }
}
