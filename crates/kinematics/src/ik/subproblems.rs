//! Paden–Kahan subproblems for rotations about axes through a point. Vectors are relative to a
//! point on the axes; axes are unit vectors.

use nalgebra::{Unit, UnitQuaternion, Vector3};

const EPS: f64 = 1e-12;

/// At most two solutions, on the stack (the solvers run thousands of times per walk).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct UpToTwo<T> {
    items: [T; 2],
    len: usize,
}

impl<T: Copy> UpToTwo<T> {
    fn none(fill: T) -> Self {
        Self {
            items: [fill; 2],
            len: 0,
        }
    }
    fn one(a: T) -> Self {
        Self {
            items: [a; 2],
            len: 1,
        }
    }
    fn two(a: T, b: T) -> Self {
        Self {
            items: [a, b],
            len: 2,
        }
    }
    /// The solutions as a slice.
    pub(super) fn as_slice(&self) -> &[T] {
        &self.items[..self.len]
    }
    /// No solution.
    pub(super) fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// Rotation by `theta` about unit axis `w`.
pub(crate) fn rot(w: &Vector3<f64>, theta: f64) -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Unit::new_unchecked(*w), theta)
}

/// Subproblem 1: the angle about `w` that turns `u` onto `v` (in the plane normal to `w`).
/// `None` when either vector lies on the axis (any angle will do).
pub(crate) fn sp1(w: &Vector3<f64>, u: &Vector3<f64>, v: &Vector3<f64>) -> Option<f64> {
    let up = u - w * w.dot(u);
    let vp = v - w * w.dot(v);
    if up.norm() < EPS || vp.norm() < EPS {
        return None;
    }
    Some(w.dot(&up.cross(&vp)).atan2(up.dot(&vp)))
}

/// Subproblem 2: every `(a, b)` with `rot(wa, a) · rot(wb, b) · u = v` for non-parallel axes
/// `wa`, `wb`. `seed` fills in angles that any value satisfies.
pub(crate) fn sp2(
    wa: &Vector3<f64>,
    wb: &Vector3<f64>,
    u: &Vector3<f64>,
    v: &Vector3<f64>,
    seed: (f64, f64),
) -> UpToTwo<(f64, f64)> {
    let k = wa.dot(wb);
    let cross = wa.cross(wb);
    let cn2 = cross.norm_squared();
    if cn2 < EPS {
        return UpToTwo::none((0.0, 0.0));
    }
    let (av, bu) = (wa.dot(v), wb.dot(u));
    let den = 1.0 - k * k;
    let alpha = (av - k * bu) / den;
    let beta = (bu - k * av) / den;
    let scale = u.norm_squared().max(v.norm_squared()).max(EPS);
    let g2 = (u.norm_squared() - alpha * alpha - beta * beta - 2.0 * alpha * beta * k) / cn2;
    if g2 < -1e-9 * scale {
        return UpToTwo::none((0.0, 0.0));
    }
    let angles = |g: f64| {
        let z = wa * alpha + wb * beta + cross * g;
        let b = sp1(wb, u, &z).unwrap_or(seed.1);
        let a = sp1(wa, &z, v).unwrap_or(seed.0);
        (a, b)
    };
    if g2 <= 1e-14 * scale {
        UpToTwo::one(angles(0.0))
    } else {
        let g = g2.sqrt();
        UpToTwo::two(angles(g), angles(-g))
    }
}

/// Subproblem 3: every angle about `w` with `|rot(w, θ) u − v| = delta`. On failure returns the
/// reachable range of distances `(min, max)`.
pub(crate) fn sp3(
    w: &Vector3<f64>,
    u: &Vector3<f64>,
    v: &Vector3<f64>,
    delta: f64,
) -> Result<UpToTwo<f64>, (f64, f64)> {
    let up = u - w * w.dot(u);
    let vp = v - w * w.dot(v);
    let axial = w.dot(&(u - v));
    let (nu, nv) = (up.norm(), vp.norm());
    let range = (
        ((nu - nv).powi(2) + axial * axial).sqrt(),
        ((nu + nv).powi(2) + axial * axial).sqrt(),
    );
    if nu < EPS || nv < EPS {
        return Err(range);
    }
    let d2 = delta * delta - axial * axial;
    let c = (nu * nu + nv * nv - d2) / (2.0 * nu * nv);
    if !c.is_finite() || c.abs() > 1.0 + 1e-12 {
        return Err(range);
    }
    let theta0 = w.dot(&up.cross(&vp)).atan2(up.dot(&vp));
    let phi = c.clamp(-1.0, 1.0).acos();
    if phi < 1e-15 {
        Ok(UpToTwo::one(theta0))
    } else {
        Ok(UpToTwo::two(theta0 - phi, theta0 + phi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sp1_recovers_an_angle() {
        let w = Vector3::new(1.0, 2.0, 2.0) / 3.0;
        let u = Vector3::new(0.3, -0.2, 0.9);
        let v = rot(&w, 1.234) * u;
        assert!((sp1(&w, &u, &v).unwrap() - 1.234).abs() < 1e-14);
        assert!(sp1(&w, &(w * 2.0), &v).is_none());
    }

    #[test]
    fn sp2_recovers_both_branches() {
        let wa = Vector3::z();
        let wb = Vector3::x();
        let u = Vector3::new(0.1, 0.4, -0.7);
        let v = rot(&wa, 0.7) * (rot(&wb, -0.4) * u);
        let sols = sp2(&wa, &wb, &u, &v, (0.0, 0.0));
        assert_eq!(sols.as_slice().len(), 2);
        assert!(
            sols.as_slice()
                .iter()
                .any(|&(a, b)| (a - 0.7).abs() < 1e-12 && (b + 0.4).abs() < 1e-12)
        );
        for &(a, b) in sols.as_slice() {
            assert!((rot(&wa, a) * (rot(&wb, b) * u) - v).norm() < 1e-12);
        }
    }

    #[test]
    fn sp3_recovers_an_angle_and_reports_reach() {
        let w = Vector3::y();
        let u = Vector3::new(0.0, 0.0, -0.4);
        let v = Vector3::new(0.0, 0.0, 0.4);
        let target = (rot(&w, 0.5) * u - v).norm();
        let sols = sp3(&w, &u, &v, target).unwrap();
        assert!(sols.as_slice().iter().any(|t| (t - 0.5).abs() < 1e-12));
        let (lo, hi) = sp3(&w, &u, &v, 0.9).unwrap_err();
        assert!(lo.abs() < 1e-15 && (hi - 0.8).abs() < 1e-15);
    }
}
