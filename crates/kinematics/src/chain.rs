//! A leg's chain of joints as indices into a robot, and its geometry at a configuration: the
//! sole frame, the free joints' axes, the sole's Jacobian. The IK solvers work on this alone,
//! so that they need not know how a [`crate::Leg`] is built or what it caches.

use nalgebra::{DVector, Isometry3, Matrix6xX, Vector3};

use crate::error::{KinematicsError, Result};
use crate::model::{Limits, Robot};

/// The joints from the root (pelvis) link to a sole link, resolved against a robot.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Chain {
    /// The leg's name, used in errors.
    pub name: String,
    /// Index of the sole link.
    pub sole_link: usize,
    /// Pose of the sole frame in the sole link's frame.
    pub sole_offset: Isometry3<f64>,
    /// All joints from the root to the sole link (fixed ones included), root side first.
    pub joints: Vec<usize>,
    /// The joints IK solves for, root side first.
    pub free: Vec<usize>,
    /// Configuration indices of the values that move the chain other than the free joints
    /// (held joints, masters of mimic joints).
    pub held_dofs: Vec<usize>,
}

/// The leg chain evaluated at a configuration, in the root link's frame.
#[derive(Debug, Clone)]
pub(crate) struct ChainState {
    /// World (root-frame) axis and a point on it for each free joint, chain order.
    pub axes: Vec<(Vector3<f64>, Vector3<f64>, bool)>,
    /// The sole frame in the root frame.
    pub sole: Isometry3<f64>,
}

impl Chain {
    /// An error unless the chain's indices fit `robot` (a leg built for another robot would
    /// index out of bounds).
    pub(crate) fn check_robot(&self, robot: &Robot) -> Result<()> {
        let foreign = self.sole_link >= robot.links.len()
            || self.free.iter().any(|&j| j >= robot.joints.len());
        if foreign {
            return Err(KinematicsError::InvalidArgument {
                what: format!("leg `{}`", self.name),
                reason: "built for another robot".to_owned(),
            });
        }
        Ok(())
    }

    /// Configuration indices of the free joints.
    pub(crate) fn free_dofs(&self, robot: &Robot) -> Vec<usize> {
        self.free
            .iter()
            .filter_map(|&j| robot.joints[j].dof)
            .collect()
    }

    /// Limits of the free joints, chain order.
    pub(crate) fn free_limits(&self, robot: &Robot) -> Vec<Option<Limits>> {
        self.free.iter().map(|&j| robot.joints[j].limits).collect()
    }

    /// Name of the `k`-th free joint.
    pub(crate) fn free_name(&self, robot: &Robot, k: usize) -> String {
        robot.joints[self.free[k]].name.clone()
    }

    /// The chain at configuration `q` (already checked), in the root frame.
    pub(crate) fn state(&self, robot: &Robot, q: &DVector<f64>) -> ChainState {
        let mut t = Isometry3::identity();
        let mut axes = Vec::with_capacity(self.free.len());
        for &j in &self.joints {
            let joint = &robot.joints[j];
            t *= joint.origin;
            if self.free.contains(&j) {
                axes.push((
                    t.rotation * joint.axis.into_inner(),
                    t.translation.vector,
                    joint.is_rotational(),
                ));
            }
            t *= joint.motion(robot.joint_value(j, q));
        }
        ChainState {
            axes,
            sole: t * self.sole_offset,
        }
    }

    /// The sole frame in the root frame at configuration `q` (already checked): [`Self::state`]
    /// without the joint axes.
    pub(crate) fn sole_in_root(&self, robot: &Robot, q: &DVector<f64>) -> Isometry3<f64> {
        let mut t = Isometry3::identity();
        for &j in &self.joints {
            let joint = &robot.joints[j];
            t *= joint.origin;
            t *= joint.motion(robot.joint_value(j, q));
        }
        t * self.sole_offset
    }
}

impl ChainState {
    /// The sole frame's geometric Jacobian in the root frame (rows: linear velocity of the sole
    /// frame's origin, then angular velocity; one column per free joint).
    pub(crate) fn jacobian(&self) -> Matrix6xX<f64> {
        let p = self.sole.translation.vector;
        let mut jac = Matrix6xX::zeros(self.axes.len());
        for (k, (axis, point, rotational)) in self.axes.iter().enumerate() {
            let (lin, ang) = joint_column(axis, point, *rotational, &p);
            jac.fixed_view_mut::<3, 1>(0, k).copy_from(&lin);
            jac.fixed_view_mut::<3, 1>(3, k).copy_from(&ang);
        }
        jac
    }
}

/// One joint's column of a geometric Jacobian: the (linear, angular) velocity of a frame at
/// `tip` per unit rate of a joint with unit `axis` through `point` (rotational) or along `axis`
/// (prismatic).
pub(crate) fn joint_column(
    axis: &Vector3<f64>,
    point: &Vector3<f64>,
    rotational: bool,
    tip: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    if rotational {
        (axis.cross(&(tip - point)), *axis)
    } else {
        (*axis, Vector3::zeros())
    }
}
