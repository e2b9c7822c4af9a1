//! The joint-space mass matrix `M(q)` by the composite-rigid-body algorithm.
//!
//! Spatial quantities here are 6-vectors `[angular; linear]` in world axes about one point, the
//! root frame's origin `o`: a link's motion is `[ω; velocity of the point of the link at o]`, a
//! revolute joint's motion subspace is `[a; (p − o) × a]` (axis `a` through `p`), a prismatic
//! one's `[0; a]`. A link's spatial inertia about `o` with mass `m`, centre of mass at
//! `o + c`, rotational inertia `I` about its centre of mass is
//! `[[I − m [c]×², m [c]×], [−m [c]×, m 1]]`; a subtree's composite inertia is the sum over its
//! links. `M[j][k] = S_jᵀ I^c S_k`, with `I^c` the composite inertia of the deeper joint's
//! subtree when one joint is the other's ancestor, zero otherwise.

use nalgebra::{DMatrix, DVector, Isometry3, Matrix3, Matrix6, Vector3, Vector6};

use super::BASE_DOF;
use crate::error::Result;
use crate::model::{JointKind, Robot, check_pose};

/// Spatial inertia about `o` of a body: mass `m`, centre of mass `c` relative to `o`,
/// rotational inertia `i` about its centre of mass (world axes).
fn spatial_inertia(m: f64, c: &Vector3<f64>, i: &Matrix3<f64>) -> Matrix6<f64> {
    let cx = c.cross_matrix();
    let mut s = Matrix6::zeros();
    s.fixed_view_mut::<3, 3>(0, 0).copy_from(&(i - m * cx * cx));
    s.fixed_view_mut::<3, 3>(0, 3).copy_from(&(m * cx));
    s.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-m * cx));
    s.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(Matrix3::identity() * m));
    s
}

/// The base's motion subspace: `ν`'s first six entries `[v_o; ω]` as spatial motions
/// `[angular; linear]` about `o`.
fn base_subspace() -> Matrix6<f64> {
    let mut b = Matrix6::zeros();
    for k in 0..3 {
        b[(3 + k, k)] = 1.0;
        b[(k, 3 + k)] = 1.0;
    }
    b
}

impl Robot {
    /// The mass matrix `M(q)` over `ν = [v_o; ω; q̇]` (a symmetric (6 + dof)² matrix, positive
    /// definite when every link's inertia is), by the composite-rigid-body algorithm: the
    /// kinetic energy is `½ νᵀ M ν`. In world axes it depends on the root's orientation, not
    /// on its position.
    pub fn mass_matrix(&self, root: &Isometry3<f64>, q: &DVector<f64>) -> Result<DMatrix<f64>> {
        check_pose("root pose", root)?;
        self.check_vector("configuration", q)?;
        let poses = self.fk_unchecked(root, q);
        let o = root.translation.vector;
        let mut composite: Vec<Matrix6<f64>> = self
            .links
            .iter()
            .zip(&poses)
            .map(|(link, pose)| {
                let rotation = pose.rotation.to_rotation_matrix();
                let c = pose * nalgebra::Point3::from(link.inertial.com);
                let i = rotation.matrix() * link.inertial.inertia * rotation.matrix().transpose();
                spatial_inertia(link.inertial.mass, &(c.coords - o), &i)
            })
            .collect();
        for joint in self.joints.iter().rev() {
            let child = composite[joint.child];
            composite[joint.parent] += child;
        }
        // Each movable joint: its ν column, factor (mimic multiplier) and motion subspace.
        let mut subspace: Vec<Option<(usize, f64, Vector6<f64>)>> = vec![None; self.joints.len()];
        for (j, joint) in self.joints.iter().enumerate() {
            if !joint.kind.is_movable() {
                continue;
            }
            let column = if let Some(d) = joint.dof {
                Some((BASE_DOF + d, 1.0))
            } else {
                joint.mimic.and_then(|m| {
                    self.joints[m.master]
                        .dof
                        .map(|d| (BASE_DOF + d, m.multiplier))
                })
            };
            let Some((column, factor)) = column else {
                continue;
            };
            let (axis, origin) = self.joint_axis(&poses, j);
            let s = match joint.kind {
                JointKind::Prismatic => Vector6::new(0.0, 0.0, 0.0, axis.x, axis.y, axis.z),
                _ => {
                    let v = (origin - o).cross(&axis);
                    Vector6::new(axis.x, axis.y, axis.z, v.x, v.y, v.z)
                }
            };
            subspace[j] = Some((column, factor, s));
        }
        let n = BASE_DOF + self.dof_count();
        let mut m = DMatrix::zeros(n, n);
        let b = base_subspace();
        m.fixed_view_mut::<6, 6>(0, 0)
            .copy_from(&(b.transpose() * composite[0] * b));
        for (j, joint) in self.joints.iter().enumerate() {
            let Some((col, factor, s)) = subspace[j] else {
                continue;
            };
            let f = composite[joint.child] * s * factor;
            m[(col, col)] += factor * s.dot(&f);
            // Ancestors: every movable joint between this one's parent link and the root.
            let mut at = joint.parent;
            while let Some(k) = self.links[at].parent_joint {
                if let Some((kcol, kfactor, ks)) = subspace[k] {
                    let value = kfactor * ks.dot(&f);
                    m[(kcol, col)] += value;
                    m[(col, kcol)] += value;
                }
                at = self.joints[k].parent;
            }
            let base = b.transpose() * f;
            for r in 0..BASE_DOF {
                m[(r, col)] += base[r];
                m[(col, r)] += base[r];
            }
        }
        Ok(m)
    }
}
