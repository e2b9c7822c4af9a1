//! Forward kinematics: the world pose of every link for a root pose and a configuration.

use nalgebra::{DVector, Isometry3};

use crate::error::Result;
use crate::model::{Robot, check_pose};

impl Robot {
    /// World poses of all links (indexed like [`Robot::links`]) when the root link is at `root`
    /// and the joints at `q`.
    pub fn forward_kinematics(
        &self,
        root: &Isometry3<f64>,
        q: &DVector<f64>,
    ) -> Result<Vec<Isometry3<f64>>> {
        check_pose("root pose", root)?;
        self.check_vector("configuration", q)?;
        Ok(self.fk_unchecked(root, q))
    }

    /// World pose of the link called `link`.
    pub fn link_pose(
        &self,
        root: &Isometry3<f64>,
        q: &DVector<f64>,
        link: &str,
    ) -> Result<Isometry3<f64>> {
        let i = self.link_index(link)?;
        Ok(self.forward_kinematics(root, q)?[i])
    }

    /// Forward kinematics without input checks (inputs already validated).
    pub(crate) fn fk_unchecked(
        &self,
        root: &Isometry3<f64>,
        q: &DVector<f64>,
    ) -> Vec<Isometry3<f64>> {
        let mut poses = Vec::with_capacity(self.links.len());
        poses.push(*root);
        for (i, j) in self.joints.iter().enumerate() {
            let value = self.joint_value(i, q);
            let pose = poses[j.parent] * j.origin * j.motion(value);
            poses.push(pose);
        }
        poses
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};

    const ARM: &str = r#"<robot name="arm">
      <link name="base"/>
      <link name="upper"/>
      <link name="lower"/>
      <joint name="shoulder" type="revolute">
        <parent link="base"/><child link="upper"/>
        <origin xyz="0 0 1" rpy="0 0 0"/><axis xyz="0 1 0"/>
        <limit lower="-3" upper="3" effort="1" velocity="1"/>
      </joint>
      <joint name="elbow" type="revolute">
        <parent link="upper"/><child link="lower"/>
        <origin xyz="0.5 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
        <limit lower="-3" upper="3" effort="1" velocity="1"/>
      </joint>
    </robot>"#;

    #[test]
    fn planar_two_link_matches_hand_computation() {
        let r = Robot::from_urdf_str(ARM).unwrap();
        let (a, b) = (0.3_f64, -0.7_f64);
        let q = DVector::from_vec(vec![a, b]);
        let root =
            Isometry3::from_parts(Translation3::new(1.0, 2.0, 0.0), UnitQuaternion::identity());
        let poses = r.forward_kinematics(&root, &q).unwrap();
        // Rotation about +y by a maps x to (cos a, 0, -sin a).
        let elbow = Vector3::new(1.0 + 0.5 * a.cos(), 2.0, 1.0 - 0.5 * a.sin());
        assert!((poses[2].translation.vector - elbow).norm() < 1e-15);
        let angle = poses[2]
            .rotation
            .angle_to(&UnitQuaternion::from_axis_angle(&Vector3::y_axis(), a + b));
        assert!(angle < 1e-15);
    }

    #[test]
    fn rejects_wrong_length_and_nan() {
        let r = Robot::from_urdf_str(ARM).unwrap();
        let root = Isometry3::identity();
        assert!(r.forward_kinematics(&root, &DVector::zeros(3)).is_err());
        assert!(
            r.forward_kinematics(&root, &DVector::from_vec(vec![f64::NAN, 0.0]))
                .is_err()
        );
        let mut bad = Isometry3::identity();
        bad.translation.vector.x = f64::INFINITY;
        assert!(r.forward_kinematics(&bad, &DVector::zeros(2)).is_err());
    }
}
