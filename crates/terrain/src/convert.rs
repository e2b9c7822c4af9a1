//! Conversions between nalgebra (the public API) and parry's glam types (kept inside).

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose, Rotation, Vector};

/// nalgebra vector → glam vector.
pub(crate) fn to_glam(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// nalgebra point → glam vector.
pub(crate) fn point_to_glam(p: &Point3<f64>) -> Vector {
    Vector::new(p.x, p.y, p.z)
}

/// glam vector → nalgebra vector.
pub(crate) fn from_glam(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// nalgebra isometry → glam pose.
pub(crate) fn pose_to_glam(iso: &Isometry3<f64>) -> Pose {
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        to_glam(&iso.translation.vector),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// glam pose → nalgebra isometry.
#[allow(dead_code)]
pub(crate) fn pose_from_glam(pose: &Pose) -> Isometry3<f64> {
    let r = pose.rotation;
    Isometry3::from_parts(
        Translation3::from(from_glam(pose.translation)),
        UnitQuaternion::new_normalize(Quaternion::new(r.w, r.x, r.y, r.z)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poses_round_trip_and_act_alike() {
        let iso = Isometry3::from_parts(
            Translation3::new(1.0, -2.0, 0.5),
            UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1),
        );
        let pose = pose_to_glam(&iso);
        let p = Point3::new(0.2, 0.7, -0.4);
        let a = iso.transform_point(&p).coords;
        let b = from_glam(pose.transform_point(point_to_glam(&p)));
        assert!((a - b).norm() < 1e-14);
        let back = pose_from_glam(&pose);
        assert!((back.to_homogeneous() - iso.to_homogeneous()).norm() < 1e-14);
    }
}
