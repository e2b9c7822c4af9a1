//! The bias forces `h(q, ν)` of `M ν̇ + h = [r; τ] + Σ Jᵀ w`, in Kane's form: the sum over
//! links of the Jacobians' transposes times each link's Newton–Euler wrench at `ν̇ = 0`,
//! `h = Σ_i J_c,iᵀ m_i (J̇_c,i ν − g) + J_ω,iᵀ (I_i J̇_ω,i ν + ω_i × I_i ω_i)`, with the
//! Jacobians' time derivatives taken column by column from the joint axes' motion (an axis `a`
//! fixed in a link turning at `ω` changes at `ω × a`). No recursion over the tree and no force
//! propagation: an independent check of [`Robot::inverse_dynamics`].

use nalgebra::{DVector, Vector3};

use super::stack;
use crate::error::Result;
use crate::model::{JointKind, Robot, check_vec3};
use crate::velocity::RobotState;

impl Robot {
    /// The bias forces `h(q, ν)` (gravity, Coriolis and centrifugal; length `6 + dof`) for the
    /// robot in `state` (root pose and twist, joint positions and rates), under gravity
    /// `gravity` (world): `M ν̇ + h` are the generalised forces of the motion
    /// ([`Robot::mass_matrix`], [`Robot::inverse_dynamics`]). Costs O(links × depth); meant
    /// for tests and analysis, not for per-sample use.
    pub fn bias_forces(
        &self,
        state: RobotState<'_>,
        gravity: &Vector3<f64>,
    ) -> Result<DVector<f64>> {
        state.check(self)?;
        check_vec3("gravity", gravity)?;
        let root_twist = state.root_twist;
        let poses = self.fk_unchecked(state.root, state.q);
        let nu = stack(root_twist, state.qd);
        // Every link's twist (origin velocity, angular velocity) from its own Jacobian.
        let twists: Vec<(Vector3<f64>, Vector3<f64>)> = (0..self.links.len())
            .map(|l| {
                let v = self.point_jacobian(&poses, l, &poses[l].translation.vector) * &nu;
                (
                    v.fixed_rows::<3>(0).into_owned(),
                    v.fixed_rows::<3>(3).into_owned(),
                )
            })
            .collect();
        let (v_root, w_root) = (root_twist.linear, root_twist.angular);
        let mut h = DVector::zeros(nu.len());
        for (i, link) in self.links.iter().enumerate() {
            let inertial = &link.inertial;
            let rotation = poses[i].rotation.to_rotation_matrix();
            let c = (poses[i] * nalgebra::Point3::from(inertial.com)).coords;
            let jac = self.point_jacobian(&poses, i, &c);
            let v = &jac * &nu;
            let (c_dot, omega) = (
                v.fixed_rows::<3>(0).into_owned(),
                v.fixed_rows::<3>(3).into_owned(),
            );
            // J̇ ν, column by column.
            let mut c_ddot = w_root.cross(&(c_dot - v_root));
            let mut omega_dot = Vector3::zeros();
            for col in self.chain_columns(i) {
                let rate = col.factor * nu[col.column];
                let (axis, origin) = self.joint_axis(&poses, col.joint);
                let (origin_dot, child_omega) = twists[self.joints[col.joint].child];
                let axis_dot = child_omega.cross(&axis);
                match self.joints[col.joint].kind {
                    JointKind::Prismatic => c_ddot += rate * axis_dot,
                    _ => {
                        c_ddot += rate
                            * (axis_dot.cross(&(c - origin)) + axis.cross(&(c_dot - origin_dot)));
                        omega_dot += rate * axis_dot;
                    }
                }
            }
            let i_world = rotation.matrix() * inertial.inertia * rotation.matrix().transpose();
            let force = inertial.mass * (c_ddot - gravity);
            let moment = i_world * omega_dot + omega.cross(&(i_world * omega));
            h += jac.fixed_rows::<3>(0).transpose() * force
                + jac.fixed_rows::<3>(3).transpose() * moment;
        }
        Ok(h)
    }
}
