//! Geometric Jacobians over the generalised velocity `ν = [v_o; ω; q̇]`: how a point of a link
//! moves and how the link turns.

use nalgebra::{DVector, Isometry3, Matrix6xX, Vector3};

use super::BASE_DOF;
use crate::error::Result;
use crate::model::{JointKind, Robot, check_pose};

/// One column's contribution of a joint on a link's chain: the `ν` column it lands in, the
/// factor (1, or a mimic's multiplier), the joint's index.
pub(super) struct ChainColumn {
    pub(super) column: usize,
    pub(super) factor: f64,
    pub(super) joint: usize,
}

impl Robot {
    /// The Jacobian of link `link` at `root` and `q`: a 6 × (6 + dof) matrix whose rows are the
    /// world velocity of the link frame's origin and the link's world angular velocity, and
    /// whose columns are `ν = [v_o; ω; q̇]` (see [`crate::RobotMotion::velocity`]).
    ///
    /// Its transpose maps a wrench `[force; moment about the link's origin]` on the link to the
    /// generalised forces it exerts (what [`Robot::inverse_dynamics`] subtracts).
    pub fn jacobian(
        &self,
        root: &Isometry3<f64>,
        q: &DVector<f64>,
        link: usize,
    ) -> Result<Matrix6xX<f64>> {
        check_pose("root pose", root)?;
        self.check_vector("configuration", q)?;
        if link >= self.links.len() {
            return Err(crate::error::KinematicsError::InvalidArgument {
                what: "link".to_owned(),
                reason: format!(
                    "index {link} is out of range (the robot `{}` has {} links)",
                    self.name,
                    self.links.len()
                ),
            });
        }
        let poses = self.fk_unchecked(root, q);
        Ok(self.point_jacobian(&poses, link, &poses[link].translation.vector))
    }

    /// The movable joints on the chain to `link` with the `ν` column each drives.
    pub(super) fn chain_columns(&self, link: usize) -> Vec<ChainColumn> {
        self.chain_to(link)
            .into_iter()
            .filter_map(|j| {
                let joint = &self.joints[j];
                if !joint.kind.is_movable() {
                    return None;
                }
                if let Some(d) = joint.dof {
                    return Some(ChainColumn {
                        column: BASE_DOF + d,
                        factor: 1.0,
                        joint: j,
                    });
                }
                let mimic = joint.mimic?;
                let d = self.joints[mimic.master].dof?;
                Some(ChainColumn {
                    column: BASE_DOF + d,
                    factor: mimic.multiplier,
                    joint: j,
                })
            })
            .collect()
    }

    /// The world axis and origin of joint `j` (its child link's frame) at `poses`.
    pub(super) fn joint_axis(
        &self,
        poses: &[Isometry3<f64>],
        j: usize,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let joint = &self.joints[j];
        let pose = &poses[joint.child];
        (
            pose.rotation * joint.axis.into_inner(),
            pose.translation.vector,
        )
    }

    /// The Jacobian of the point `point` (world) moving with link `link`.
    pub(super) fn point_jacobian(
        &self,
        poses: &[Isometry3<f64>],
        link: usize,
        point: &Vector3<f64>,
    ) -> Matrix6xX<f64> {
        let mut jac = Matrix6xX::zeros(BASE_DOF + self.dof_count());
        let r = point - poses[0].translation.vector;
        for k in 0..3 {
            jac[(k, k)] = 1.0;
            let e = Vector3::ith(k, 1.0);
            jac.fixed_view_mut::<3, 1>(0, 3 + k).copy_from(&e.cross(&r));
            jac[(3 + k, 3 + k)] = 1.0;
        }
        for c in self.chain_columns(link) {
            let (axis, origin) = self.joint_axis(poses, c.joint);
            let (linear, angular) = match self.joints[c.joint].kind {
                JointKind::Prismatic => (axis, Vector3::zeros()),
                _ => (axis.cross(&(point - origin)), axis),
            };
            let mut col = jac.column_mut(c.column);
            for k in 0..3 {
                col[k] += c.factor * linear[k];
                col[3 + k] += c.factor * angular[k];
            }
        }
        jac
    }
}
