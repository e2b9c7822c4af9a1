//! Whole-body centre of mass and the composite inertia about it.

use nalgebra::{DVector, Isometry3, Matrix3, Vector3};

use crate::error::{KinematicsError, Result};
use crate::model::Robot;

impl Robot {
    /// The whole-body centre of mass in the world, for root pose `root` and configuration `q`.
    pub fn center_of_mass(&self, root: &Isometry3<f64>, q: &DVector<f64>) -> Result<Vector3<f64>> {
        let poses = self.forward_kinematics(root, q)?;
        self.com_from_poses(&poses)
    }

    /// The whole-body centre of mass from link poses already computed.
    pub fn com_from_poses(&self, poses: &[Isometry3<f64>]) -> Result<Vector3<f64>> {
        self.ensure_mass()?;
        Ok(self.com_from_link_coms(&self.link_coms(poses)))
    }

    /// A centre of mass needs a positive total mass.
    pub(crate) fn ensure_mass(&self) -> Result<()> {
        if self.total_mass > 0.0 {
            Ok(())
        } else {
            Err(KinematicsError::Massless {
                robot: self.name.clone(),
            })
        }
    }

    /// The whole-body centre of mass from the links' world CoMs (the mass already checked by
    /// [`Self::ensure_mass`]).
    pub(crate) fn com_from_link_coms(&self, coms: &[Vector3<f64>]) -> Vector3<f64> {
        let mut sum = Vector3::zeros();
        for (l, c) in self.links.iter().zip(coms) {
            sum += l.inertial.mass * c;
        }
        sum / self.total_mass
    }

    /// World centre of mass of each link (its frame origin for massless links).
    pub(crate) fn link_coms(&self, poses: &[Isometry3<f64>]) -> Vec<Vector3<f64>> {
        self.links
            .iter()
            .zip(poses)
            .map(|(l, p)| (p * nalgebra::Point3::from(l.inertial.com)).coords)
            .collect()
    }

    /// The composite (locked) inertia of the whole robot about its centre of mass, world axes:
    /// `Σ R_j I_j R_jᵀ + m_j ([c_j − p0]×)ᵀ [c_j − p0]×`.
    pub fn centroidal_inertia(
        &self,
        root: &Isometry3<f64>,
        q: &DVector<f64>,
    ) -> Result<Matrix3<f64>> {
        let poses = self.forward_kinematics(root, q)?;
        let p0 = self.com_from_poses(&poses)?;
        let coms = self.link_coms(&poses);
        let mut total = Matrix3::zeros();
        for ((l, pose), c) in self.links.iter().zip(&poses).zip(&coms) {
            let r = pose.rotation.to_rotation_matrix();
            let d = c - p0;
            let dx = d.cross_matrix();
            total += r.matrix() * l.inertial.inertia * r.matrix().transpose()
                - l.inertial.mass * dx * dx;
        }
        Ok(total)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_masses_on_a_rod() {
        let urdf = r#"<robot name="rod">
          <link name="a"><inertial><origin xyz="0 0 0"/><mass value="1"/>
            <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
          <link name="b"><inertial><origin xyz="0 0 0.5"/><mass value="3"/>
            <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
          <joint name="j" type="continuous"><parent link="a"/><child link="b"/>
            <origin xyz="1 0 0"/><axis xyz="1 0 0"/></joint>
        </robot>"#;
        let r = Robot::from_urdf_str(urdf).unwrap();
        let q = DVector::from_vec(vec![std::f64::consts::FRAC_PI_2]);
        let c = r.center_of_mass(&Isometry3::identity(), &q).unwrap();
        // b's CoM rotates from (1,0,0.5) to (1,-0.5,0) under +90° about x.
        let expect = Vector3::new(0.75, -0.375, 0.0);
        assert!((c - expect).norm() < 1e-15, "{c}");
        // Point masses: I about the CoM along z of the pair separated by d = (1,-0.5,0):
        // reduced mass 3/4 times |d_perp|².
        let i = r.centroidal_inertia(&Isometry3::identity(), &q).unwrap();
        assert!((i[(2, 2)] - 0.75 * 1.25).abs() < 1e-14);
    }
}
