//! The whole-body centre of mass when only some joints move.
//!
//! A walking pattern moves the legs; the waist, arms and head keep their values. The links those
//! joints do not move keep their pose in the root frame, so their first moment `Σ m c` there is
//! found once, and each evaluation runs forward kinematics over the moving links only (half the
//! links of a typical humanoid). A generator that places the pelvis by iterating on the CoM
//! evaluates it thousands of times per walk.

use nalgebra::{DVector, Isometry3, Point3, Vector3};

use crate::error::{KinematicsError, Result};
use crate::model::{Robot, check_pose};

/// The first moment of a robot's links that given joints do not move, for
/// [`MovingCom::center_of_mass`]. Built by [`Robot::moving_com`].
///
/// ```
/// use nalgebra::{DVector, Isometry3};
/// use wrenchwalk_kinematics::Robot;
///
/// let robot = Robot::from_urdf_str(r#"<robot name="r">
///   <link name="base"><inertial><origin xyz="0 0 0"/><mass value="2"/>
///     <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
///   <link name="leg"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
///     <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
///   <link name="arm"><inertial><origin xyz="0.3 0 0"/><mass value="1"/>
///     <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
///   <joint name="hip" type="continuous"><parent link="base"/><child link="leg"/>
///     <axis xyz="0 1 0"/></joint>
///   <joint name="shoulder" type="continuous"><parent link="base"/><child link="arm"/>
///     <axis xyz="0 0 1"/></joint>
/// </robot>"#)?;
/// let hip = robot.joint_index("hip").unwrap();
/// let q0 = robot.zero_configuration();
/// let com = robot.moving_com(&[hip], &q0)?;
/// let q = DVector::from_vec(vec![0.4, 0.0]);
/// let root = Isometry3::translation(1.0, 0.0, 1.0);
/// let fast = com.center_of_mass(&robot, &root, &q)?;
/// assert!((fast - robot.center_of_mass(&root, &q)?).norm() < 1e-15);
/// # Ok::<(), wrenchwalk_kinematics::KinematicsError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MovingCom {
    /// The joints whose child links move, in the robot's (topological) joint order.
    moving: Vec<usize>,
    /// Root-frame pose of every link at the reference configuration.
    poses: Vec<Isometry3<f64>>,
    /// `Σ m c` of the links that do not move, root frame.
    fixed_moment: Vector3<f64>,
    /// Per link, its position in `moving` when its parent joint moves it.
    slot: Vec<Option<usize>>,
    /// Configuration indices the moving links do not depend on, and their reference values.
    held: Vec<(usize, f64)>,
}

impl Robot {
    /// Prepares [`MovingCom`] for configurations that differ from `q` only in `joints` (indices
    /// into [`Robot::joints`]) — e.g. a leg's [`crate::Leg::free_joints`]. Every joint below one of
    /// them moves too; so does a joint that mimics a moving one.
    pub fn moving_com(&self, joints: &[usize], q: &DVector<f64>) -> Result<MovingCom> {
        self.check_vector("configuration", q)?;
        self.ensure_mass()?;
        if let Some(&bad) = joints.iter().find(|&&j| j >= self.joints.len()) {
            return Err(KinematicsError::InvalidArgument {
                what: "moving joints".to_owned(),
                reason: format!(
                    "joint index {bad} is out of range ({} joints)",
                    self.joints.len()
                ),
            });
        }
        // Joints are stored parents first, joint i moving link i + 1.
        let mut moves = vec![false; self.joints.len()];
        for (i, joint) in self.joints.iter().enumerate() {
            let parent_moves = self.links[joint.parent]
                .parent_joint
                .is_some_and(|p| moves[p]);
            let master_moves = joint.mimic.is_some_and(|m| moves[m.master]);
            moves[i] = joints.contains(&i) || parent_moves || master_moves;
        }
        let poses = self.fk_unchecked(&Isometry3::identity(), q);
        let mut fixed_moment = Vector3::zeros();
        for (l, link) in self.links.iter().enumerate() {
            let moving = link.parent_joint.is_some_and(|j| moves[j]);
            if !moving {
                fixed_moment +=
                    link.inertial.mass * (poses[l] * Point3::from(link.inertial.com)).coords;
            }
        }
        let moving: Vec<usize> = (0..self.joints.len()).filter(|&j| moves[j]).collect();
        let mut slot = vec![None; self.links.len()];
        for (k, &j) in moving.iter().enumerate() {
            slot[self.joints[j].child] = Some(k);
        }
        let mut used = vec![false; self.dof_count()];
        for &j in &moving {
            let joint = &self.joints[j];
            if let Some(d) = joint.dof {
                used[d] = true;
            }
            if let Some(d) = joint.mimic.and_then(|m| self.joints[m.master].dof) {
                used[d] = true;
            }
        }
        let held = (0..self.dof_count())
            .filter(|&d| !used[d])
            .map(|d| (d, q[d]))
            .collect();
        Ok(MovingCom {
            moving,
            poses,
            fixed_moment,
            slot,
            held,
        })
    }
}

impl MovingCom {
    /// The whole-body CoM in the world for root pose `root` and configuration `q`: the same as
    /// [`Robot::center_of_mass`], which it falls back to when a joint it takes as fixed has
    /// changed since [`Robot::moving_com`].
    pub fn center_of_mass(
        &self,
        robot: &Robot,
        root: &Isometry3<f64>,
        q: &DVector<f64>,
    ) -> Result<Vector3<f64>> {
        check_pose("root pose", root)?;
        robot.check_vector("configuration", q)?;
        if self.poses.len() != robot.links.len() {
            return Err(KinematicsError::InvalidArgument {
                what: "moving CoM".to_owned(),
                reason: "prepared for another robot".to_owned(),
            });
        }
        if self.held.iter().any(|&(d, v)| q[d] != v) {
            return robot.center_of_mass(root, q);
        }
        // Only the moving links' poses change: the others are read from the reference.
        let mut moved: Vec<Isometry3<f64>> = Vec::with_capacity(self.moving.len());
        let mut moment = self.fixed_moment;
        for &j in &self.moving {
            let joint = &robot.joints[j];
            let parent = match self.slot[joint.parent] {
                Some(k) => moved[k],
                None => self.poses[joint.parent],
            };
            let pose = parent * joint.origin * joint.motion(robot.joint_value(j, q));
            let link = &robot.links[joint.child];
            moment += link.inertial.mass * (pose * Point3::from(link.inertial.com)).coords;
            moved.push(pose);
        }
        Ok((root * Point3::from(moment / robot.total_mass())).coords)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn humanoid() -> Robot {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/robots/paper_humanoid.urdf"
        );
        Robot::from_urdf_file(path).unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// With the legs' joints moved anywhere, the moving-links sum equals the full one; with
        /// an arm joint moved too, it falls back to the full sum.
        #[test]
        fn equals_the_full_sum(
            angles in proptest::collection::vec(-1.0f64..1.0, 32),
            x in -1.0f64..1.0,
            yaw in -3.0f64..3.0,
            arm in -1.0f64..1.0,
        ) {
            let robot = humanoid();
            let legs = robot.default_legs().unwrap();
            let joints: Vec<usize> =
                legs.iter().flat_map(|l| l.free_joints().to_vec()).collect();
            let q0 = robot.zero_configuration();
            let com = robot.moving_com(&joints, &q0).unwrap();
            let mut q = q0.clone();
            for (k, &j) in joints.iter().enumerate() {
                q[robot.joints[j].dof.unwrap()] = angles[k];
            }
            let root = Isometry3::new(Vector3::new(x, 0.2, 0.9), Vector3::new(0.0, 0.0, yaw));
            let full = robot.center_of_mass(&root, &q).unwrap();
            prop_assert!((com.center_of_mass(&robot, &root, &q).unwrap() - full).norm() < 1e-14);
            let shoulder = robot.joint_index("l_shoulder_pitch").unwrap();
            q[robot.joints[shoulder].dof.unwrap()] = arm;
            let full = robot.center_of_mass(&root, &q).unwrap();
            prop_assert!((com.center_of_mass(&robot, &root, &q).unwrap() - full).norm() < 1e-14);
        }
    }

    #[test]
    fn bad_joint_indices_are_errors() {
        let robot = humanoid();
        let q0 = robot.zero_configuration();
        assert!(robot.moving_com(&[1000], &q0).is_err());
    }
}
