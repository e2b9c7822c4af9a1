//! Link velocities: the linear velocity of each link frame's origin and the angular velocity
//! of each link, in the world, for given root twist and joint velocities.

use nalgebra::{DVector, Isometry3, Vector3};

use crate::error::Result;
use crate::model::{JointKind, Robot, check_pose, check_vec3};

/// A rigid-body velocity (or, for accelerations, its time derivative) in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Twist {
    /// Linear velocity of the frame's origin, m/s (world).
    pub linear: Vector3<f64>,
    /// Angular velocity, rad/s (world).
    pub angular: Vector3<f64>,
}

/// The posture and velocity of the whole robot at one instant, borrowed: the root's world pose
/// and twist (velocity of the root frame's origin, angular velocity), the joint positions and
/// their rates in [`Robot::dof_names`] order. [`crate::RobotMotion::state`] lends one.
#[derive(Debug, Clone, Copy)]
pub struct RobotState<'a> {
    /// World pose of the root link.
    pub root: &'a Isometry3<f64>,
    /// Velocity of the root frame's origin and the root's angular velocity (world).
    pub root_twist: &'a Twist,
    /// Joint positions.
    pub q: &'a DVector<f64>,
    /// Joint rates.
    pub qd: &'a DVector<f64>,
}

impl<'a> RobotState<'a> {
    /// From the root's pose and twist, joint positions `q` and rates `qd`.
    pub fn new(
        root: &'a Isometry3<f64>,
        root_twist: &'a Twist,
        q: &'a DVector<f64>,
        qd: &'a DVector<f64>,
    ) -> Self {
        Self {
            root,
            root_twist,
            q,
            qd,
        }
    }

    /// Checks every entry against the robot: lengths, finiteness.
    pub(crate) fn check(&self, robot: &Robot) -> Result<()> {
        check_pose("root pose", self.root)?;
        self.root_twist.check("root twist")?;
        robot.check_vector("configuration", self.q)?;
        robot.check_vector("joint velocities", self.qd)
    }
}

impl Twist {
    /// At rest.
    pub fn zero() -> Self {
        Self {
            linear: Vector3::zeros(),
            angular: Vector3::zeros(),
        }
    }

    /// From linear and angular parts.
    pub fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
        Self { linear, angular }
    }

    /// Velocity of a point `point` fixed to the body whose frame origin is at `origin`
    /// (both in world coordinates).
    pub fn point_velocity(&self, origin: &Vector3<f64>, point: &Vector3<f64>) -> Vector3<f64> {
        self.linear + self.angular.cross(&(point - origin))
    }

    pub(crate) fn check(&self, what: &str) -> Result<()> {
        check_vec3(what, &self.linear)?;
        check_vec3(what, &self.angular)
    }
}

impl Robot {
    /// World twists of all links (indexed like [`Robot::links`]): the velocity of each link
    /// frame's origin and the link's angular velocity, for the robot in `state`.
    pub fn link_twists(&self, state: RobotState<'_>) -> Result<Vec<Twist>> {
        Ok(self.poses_and_twists(state)?.1)
    }

    /// Link poses and twists together, inputs checked.
    pub(crate) fn poses_and_twists(
        &self,
        state: RobotState<'_>,
    ) -> Result<(Vec<Isometry3<f64>>, Vec<Twist>)> {
        state.check(self)?;
        let poses = self.fk_unchecked(state.root, state.q);
        let twists = self.twists_unchecked(&poses, state.root_twist, state.qd);
        Ok((poses, twists))
    }

    pub(crate) fn twists_unchecked(
        &self,
        poses: &[Isometry3<f64>],
        root_twist: &Twist,
        qd: &DVector<f64>,
    ) -> Vec<Twist> {
        let mut twists = Vec::with_capacity(self.links.len());
        twists.push(*root_twist);
        for (i, j) in self.joints.iter().enumerate() {
            let parent = twists[j.parent];
            let r = poses[j.child].translation.vector - poses[j.parent].translation.vector;
            let mut t = Twist {
                linear: parent.linear + parent.angular.cross(&r),
                angular: parent.angular,
            };
            if j.kind.is_movable() {
                let axis = poses[j.child].rotation * j.axis.into_inner();
                let rate = self.joint_rate(i, qd);
                match j.kind {
                    JointKind::Prismatic => t.linear += axis * rate,
                    _ => t.angular += axis * rate,
                }
            }
            twists.push(t);
        }
        twists
    }

    /// Time derivatives of the link twists (origin accelerations and angular accelerations),
    /// given the twists and the root's acceleration.
    pub(crate) fn accelerations_unchecked(
        &self,
        poses: &[Isometry3<f64>],
        twists: &[Twist],
        root_accel: &Twist,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
    ) -> Vec<Twist> {
        let mut acc = Vec::with_capacity(self.links.len());
        acc.push(*root_accel);
        for (i, j) in self.joints.iter().enumerate() {
            let (pa, pt, ct) = (acc[j.parent], twists[j.parent], twists[j.child]);
            let r = poses[j.child].translation.vector - poses[j.parent].translation.vector;
            let r_dot = ct.linear - pt.linear;
            let mut a = Twist {
                linear: pa.linear + pa.angular.cross(&r) + pt.angular.cross(&r_dot),
                angular: pa.angular,
            };
            if j.kind.is_movable() {
                let axis = poses[j.child].rotation * j.axis.into_inner();
                let axis_dot = pt.angular.cross(&axis);
                let (rate, rate_dot) = (self.joint_rate(i, qd), self.joint_rate(i, qdd));
                match j.kind {
                    // r_dot already holds the slide; only the axis' turning is new.
                    JointKind::Prismatic => a.linear += axis_dot * rate + axis * rate_dot,
                    _ => a.angular += axis_dot * rate + axis * rate_dot,
                }
            }
            acc.push(a);
        }
        acc
    }
}
