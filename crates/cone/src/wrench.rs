//! Wrenches `[force; moment]` and the wrenches of eq. (1), (3), (4) and (5).
//!
//! Every function that produces a moment takes the point the moment is taken about. The paper
//! takes moments about the world origin; far from the origin that ruins conditioning, so the
//! cones of this crate work about a reference point near the contacts. The map between the two,
//! [`shift_reference`], is a linear bijection: membership is unchanged, distances are not.

use nalgebra::{Vector3, Vector6};

use crate::error::{ConeError, ensure_finite};

/// A wrench `[fx, fy, fz, mx, my, mz]`: force in newtons, moment in newton-metres.
pub type Wrench = Vector6<f64>;

/// Standard gravity as a vector, world z up: `(0, 0, -9.81)` m/s².
pub const GRAVITY: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// The force part of a wrench.
pub fn force_of(w: &Wrench) -> Vector3<f64> {
    w.fixed_rows::<3>(0).into_owned()
}

/// The moment part of a wrench.
pub fn moment_of(w: &Wrench) -> Vector3<f64> {
    w.fixed_rows::<3>(3).into_owned()
}

/// Stacks a force and a moment into a wrench.
pub fn wrench(force: Vector3<f64>, moment: Vector3<f64>) -> Wrench {
    Wrench::new(force.x, force.y, force.z, moment.x, moment.y, moment.z)
}

/// The wrench of `force` applied at `point`, moment about `reference`: `[f; (r − c) × f]`
/// (one term of eq. 1).
pub fn point_force_wrench(
    force: &Vector3<f64>,
    point: &Vector3<f64>,
    reference: &Vector3<f64>,
) -> Wrench {
    wrench(*force, (point - reference).cross(force))
}

/// Re-expresses a wrench whose moment is about `from` as one whose moment is about `to`:
/// `m_to = m_from + (from − to) × f`.
pub fn shift_reference(w: &Wrench, from: &Vector3<f64>, to: &Vector3<f64>) -> Wrench {
    let f = force_of(w);
    wrench(f, moment_of(w) + (from - to).cross(&f))
}

fn check_mass(mass: f64) -> Result<(), ConeError> {
    if mass.is_finite() && mass > 0.0 {
        Ok(())
    } else {
        Err(ConeError::InvalidMass { value: mass })
    }
}

/// The gravity wrench `w_G = [M g; (p0 − c) × M g]` of eq. (3), moment about `reference`:
/// the linear inertia wrench of eq. (4) at the acceleration of gravity.
pub fn gravity_wrench(
    mass: f64,
    com: &Vector3<f64>,
    reference: &Vector3<f64>,
) -> Result<Wrench, ConeError> {
    linear_inertia_wrench(mass, com, &GRAVITY, reference)
}

/// The linear inertia wrench `w_L = [M a; (p0 − c) × M a]` of eq. (4), moment about `reference`.
pub fn linear_inertia_wrench(
    mass: f64,
    com: &Vector3<f64>,
    acceleration: &Vector3<f64>,
    reference: &Vector3<f64>,
) -> Result<Wrench, ConeError> {
    check_mass(mass)?;
    ensure_finite(com, "centre of mass")?;
    ensure_finite(acceleration, "centre-of-mass acceleration")?;
    ensure_finite(reference, "reference point")?;
    Ok(point_force_wrench(&(mass * acceleration), com, reference))
}

/// The angular inertia wrench `w_A = [0; L̇]` of eq. (5). A pure moment: the same about every
/// reference point.
pub fn angular_inertia_wrench(angular_momentum_rate: &Vector3<f64>) -> Result<Wrench, ConeError> {
    ensure_finite(angular_momentum_rate, "angular momentum rate")?;
    Ok(wrench(Vector3::zeros(), *angular_momentum_rate))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shift_is_a_bijection_and_matches_direct_formula() {
        let f = Vector3::new(1.0, -2.0, 30.0);
        let r = Vector3::new(0.3, 0.1, 0.0);
        let a = Vector3::new(5.0, 1.0, 0.0);
        let b = Vector3::new(-2.0, 0.5, 1.0);
        let wa = point_force_wrench(&f, &r, &a);
        let wb = point_force_wrench(&f, &r, &b);
        assert!((shift_reference(&wa, &a, &b) - wb).norm() < 1e-12);
        assert!((shift_reference(&wb, &b, &a) - wa).norm() < 1e-12);
    }

    #[test]
    fn gravity_wrench_about_com_is_pure_force() {
        let com = Vector3::new(1.0, 2.0, 0.8);
        let w = gravity_wrench(75.0, &com, &com).unwrap();
        assert_eq!(force_of(&w), Vector3::new(0.0, 0.0, -75.0 * 9.81));
        assert_eq!(moment_of(&w), Vector3::zeros());
        // About the origin: p0 × M g (eq. 3).
        let w0 = gravity_wrench(75.0, &com, &Vector3::zeros()).unwrap();
        assert!((moment_of(&w0) - com.cross(&(75.0 * GRAVITY))).norm() < 1e-12);
    }

    #[test]
    fn invalid_inputs_are_errors() {
        let z = Vector3::zeros();
        assert!(gravity_wrench(0.0, &z, &z).is_err());
        assert!(gravity_wrench(-1.0, &z, &z).is_err());
        assert!(gravity_wrench(f64::NAN, &z, &z).is_err());
        assert!(gravity_wrench(1.0, &Vector3::new(f64::NAN, 0.0, 0.0), &z).is_err());
        assert!(
            linear_inertia_wrench(1.0, &z, &Vector3::new(0.0, f64::INFINITY, 0.0), &z).is_err()
        );
        assert!(angular_inertia_wrench(&Vector3::new(f64::NAN, 0.0, 0.0)).is_err());
    }
}
