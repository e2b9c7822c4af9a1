//! A flat foot sole: a rectangle whose corners are its point contacts (paper §4.1).

use nalgebra::{Isometry3, Point3, Vector3};

use crate::contact::Contact;
use crate::error::ConeError;

/// A rectangular sole, `length` along its local x axis (toe direction) and `width` along its
/// local y axis, centred on its frame's origin, with its contact normal along local +z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatSole {
    length: f64,
    width: f64,
}

impl FlatSole {
    /// A sole of the given sides in metres; both must be positive and finite.
    pub fn new(length: f64, width: f64) -> Result<Self, ConeError> {
        if length.is_finite() && width.is_finite() && length > 0.0 && width > 0.0 {
            Ok(Self { length, width })
        } else {
            Err(ConeError::InvalidSole { length, width })
        }
    }

    /// Length along local x, metres.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Width along local y, metres.
    pub fn width(&self) -> f64 {
        self.width
    }

    /// Corners in the sole's own frame, counter-clockwise seen from above:
    /// front-left, rear-left, rear-right, front-right.
    pub fn local_corners(&self) -> [Vector3<f64>; 4] {
        let (a, b) = (0.5 * self.length, 0.5 * self.width);
        [
            Vector3::new(a, b, 0.0),
            Vector3::new(-a, b, 0.0),
            Vector3::new(-a, -b, 0.0),
            Vector3::new(a, -b, 0.0),
        ]
    }

    /// Corners in the world frame for a sole at `pose` (sole frame → world).
    pub fn corners(&self, pose: &Isometry3<f64>) -> [Vector3<f64>; 4] {
        self.local_corners()
            .map(|c| pose.transform_point(&Point3::from(c)).coords)
    }

    /// The four corner contacts of the sole at `pose`, each with the sole's normal
    /// (the pose's z axis) and friction `friction`.
    ///
    /// ```
    /// use nalgebra::{Isometry3, Vector3};
    /// use wrenchwalk_cone::FlatSole;
    /// let sole = FlatSole::new(0.31, 0.14).unwrap();
    /// let contacts = sole.contacts(&Isometry3::translation(1.0, 0.0, 0.2), 0.5).unwrap();
    /// assert_eq!(contacts.len(), 4);
    /// assert!((contacts[0].position() - Vector3::new(1.155, 0.07, 0.2)).norm() < 1e-12);
    /// ```
    pub fn contacts(
        &self,
        pose: &Isometry3<f64>,
        friction: f64,
    ) -> Result<[Contact; 4], ConeError> {
        let normal = pose.rotation * Vector3::z();
        let [a, b, c, d] = self.corners(pose);
        Ok([
            Contact::new(a, normal, friction)?,
            Contact::new(b, normal, friction)?,
            Contact::new(c, normal, friction)?,
            Contact::new(d, normal, friction)?,
        ])
    }

    /// The corner contacts of this sole at each of `poses`, in that order, all with friction
    /// `friction`: both feet of a double support (or more soles, hands) in one list.
    ///
    /// ```
    /// use nalgebra::Isometry3;
    /// use wrenchwalk_cone::{FlatSole, FrictionModel, WrenchCone};
    /// let sole = FlatSole::new(0.31, 0.14).unwrap();
    /// let feet = [Isometry3::translation(0.0, 0.1, 0.0), Isometry3::translation(0.0, -0.1, 0.0)];
    /// let contacts = sole.contacts_at(&feet, 0.5).unwrap();
    /// assert_eq!(contacts.len(), 8);
    /// let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap();
    /// assert!(cone.reference().y.abs() < 1e-12);
    /// ```
    pub fn contacts_at(
        &self,
        poses: &[Isometry3<f64>],
        friction: f64,
    ) -> Result<Vec<Contact>, ConeError> {
        let mut all = Vec::with_capacity(4 * poses.len());
        for pose in poses {
            all.extend(self.contacts(pose, friction)?);
        }
        Ok(all)
    }

    /// Whether a point's projection along the sole normal falls inside the sole rectangle,
    /// with `margin` metres of slack (negative margin shrinks the rectangle).
    pub fn contains_projection(
        &self,
        pose: &Isometry3<f64>,
        point: &Vector3<f64>,
        margin: f64,
    ) -> bool {
        let local = pose.inverse_transform_point(&Point3::from(*point));
        local.x.abs() <= 0.5 * self.length + margin && local.y.abs() <= 0.5 * self.width + margin
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn tilted_sole_contacts_carry_the_pose_normal() {
        let sole = FlatSole::new(0.3, 0.1).unwrap();
        let pose = Isometry3::from_parts(
            Vector3::new(0.5, 0.2, 0.1).into(),
            UnitQuaternion::from_euler_angles(0.0, 0.3, 0.2),
        );
        let n = pose.rotation * Vector3::z();
        for c in sole.contacts(&pose, 0.5).unwrap() {
            assert!((c.normal() - n).norm() < 1e-15);
            // Corners lie in the sole plane through the pose origin.
            assert!((c.position() - pose.translation.vector).dot(&n).abs() < 1e-15);
        }
    }

    #[test]
    fn rejects_bad_sides_and_friction() {
        assert!(FlatSole::new(0.0, 0.1).is_err());
        assert!(FlatSole::new(0.3, f64::NAN).is_err());
        let sole = FlatSole::new(0.3, 0.1).unwrap();
        assert!(sole.contacts(&Isometry3::identity(), 0.0).is_err());
    }
}
