//! A point contact with Coulomb friction (paper §4.1).

use nalgebra::Vector3;

use crate::error::{ConeError, ensure_finite};

/// The largest friction coefficient a [`Contact`] accepts: a friction angle of 89.94°.
///
/// Physical coefficients are below 2. Far above, the friction cone approaches a half-space and
/// its generators `n ± μ t` nearly cancel: a normal force is their difference, with a round-off
/// of `μ ε` relative. At μ = 1e3 that is 2e-13, well inside the solvers' 1e-9 certificates; at
/// μ = 1e12 it is 2e-4 and a point inside the cone is called outside. A larger μ can only
/// enlarge the cone, so a caller with a larger one loses nothing physical by passing this.
pub const MAX_FRICTION: f64 = 1e3;

/// A hard point contact with friction: position `r`, unit inward normal `n`, coefficient `μ`.
///
/// The normal points into the robot (the direction in which the ground can push). Values are
/// checked when the contact is built, so every `Contact` in existence is valid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    position: Vector3<f64>,
    normal: Vector3<f64>,
    friction: f64,
}

impl Contact {
    /// Builds a contact; the normal is normalised.
    ///
    /// Errors on non-finite values, a normal shorter than `1e-12`, `μ ≤ 0` or
    /// `μ >` [`MAX_FRICTION`].
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use wrenchwalk_cone::Contact;
    /// let c = Contact::new(Vector3::new(0.1, 0.0, 0.0), Vector3::new(0.0, 0.0, 2.0), 0.5).unwrap();
    /// assert_eq!(c.normal(), Vector3::z());
    /// assert!(Contact::new(Vector3::zeros(), Vector3::zeros(), 0.5).is_err());
    /// ```
    pub fn new(
        position: Vector3<f64>,
        normal: Vector3<f64>,
        friction: f64,
    ) -> Result<Self, ConeError> {
        ensure_finite(&position, "contact position")?;
        ensure_finite(&normal, "contact normal")?;
        if !(friction.is_finite() && friction > 0.0) {
            return Err(ConeError::InvalidFriction { value: friction });
        }
        if friction > MAX_FRICTION {
            return Err(ConeError::FrictionAboveBound {
                value: friction,
                max: MAX_FRICTION,
            });
        }
        // Scale by the largest component first so that huge normals do not overflow.
        let largest = normal.amax();
        if largest == 0.0 {
            return Err(ConeError::ZeroNormal);
        }
        let scaled = normal / largest;
        if largest * scaled.norm() < 1e-12 {
            return Err(ConeError::ZeroNormal);
        }
        Ok(Self {
            position,
            normal: scaled.normalize(),
            friction,
        })
    }

    /// Position of the contact point in the world frame, metres.
    pub fn position(&self) -> Vector3<f64> {
        self.position
    }

    /// Unit inward normal.
    pub fn normal(&self) -> Vector3<f64> {
        self.normal
    }

    /// Coulomb friction coefficient `μ > 0`.
    pub fn friction(&self) -> f64 {
        self.friction
    }

    /// Whether `force` lies in this contact's exact friction cone (eq. 2), with a tolerance
    /// relative to the force's magnitude: `‖f_t‖ ≤ μ f_n + tol·‖f‖`.
    pub fn force_in_cone(&self, force: &Vector3<f64>, tol: f64) -> bool {
        let fn_ = self.normal.dot(force);
        let ft = (force - fn_ * self.normal).norm();
        ft <= self.friction * fn_ + tol * force.norm()
    }
}

/// The Euclidean projection of `f` onto the circular cone `‖f_t‖ ≤ μ f_n` about the unit
/// normal `n`, in closed form: `f` itself inside, zero in the polar cone, else the nearest
/// point of the boundary's ray in `f`'s tangential direction.
///
/// ```
/// use nalgebra::Vector3;
/// let f = wrenchwalk_cone::onto_friction_cone(&Vector3::new(2.0, 0.0, 1.0), &Vector3::z(), 0.5);
/// // (2, 0, 1) lands on the boundary ray through (0.5, 0, 1) at (1 + 0.5·2) / (1 + 0.5²) = 1.6.
/// assert!((f - Vector3::new(0.8, 0.0, 1.6)).norm() < 1e-12);
/// ```
pub fn onto_friction_cone(f: &Vector3<f64>, n: &Vector3<f64>, mu: f64) -> Vector3<f64> {
    let a = n.dot(f);
    let ft = f - a * n;
    let b = ft.norm();
    if b <= mu * a {
        *f
    } else if mu * b <= -a {
        Vector3::zeros()
    } else {
        let t = (a + mu * b) / (1.0 + mu * mu);
        t * n + (mu * t / b) * ft
    }
}

/// An orthonormal tangent basis `(t1, t2)` completing a unit normal `n` to a right-handed frame
/// `(t1, t2, n)`. Deterministic and continuous except where `n` is near the x axis.
pub fn tangent_basis(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    // Cross with the axis least aligned with n, for conditioning.
    let a = n.abs();
    let helper = if a.x <= a.y && a.x <= a.z {
        Vector3::x()
    } else if a.y <= a.z {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let t1 = helper.cross(n).normalize();
    let t2 = n.cross(&t1);
    (t1, t2)
}

/// The centroid of a set of contact positions: a good default reference point for moments.
///
/// Returns the origin for an empty slice.
pub fn centroid(contacts: &[Contact]) -> Vector3<f64> {
    if contacts.is_empty() {
        return Vector3::zeros();
    }
    let sum: Vector3<f64> = contacts.iter().map(|c| c.position).sum();
    sum / contacts.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_input() {
        let p = Vector3::zeros();
        let n = Vector3::z();
        assert_eq!(
            Contact::new(p, n, 0.0),
            Err(ConeError::InvalidFriction { value: 0.0 })
        );
        assert!(Contact::new(p, n, -1.0).is_err());
        assert!(Contact::new(p, n, f64::NAN).is_err());
        assert!(Contact::new(p, n, f64::INFINITY).is_err());
        assert!(Contact::new(p, n, MAX_FRICTION).is_ok());
        assert_eq!(
            Contact::new(p, n, 1e12),
            Err(ConeError::FrictionAboveBound {
                value: 1e12,
                max: MAX_FRICTION
            })
        );
        assert!(Contact::new(Vector3::new(f64::NAN, 0.0, 0.0), n, 0.5).is_err());
        assert!(Contact::new(p, Vector3::new(0.0, f64::INFINITY, 0.0), 0.5).is_err());
        assert_eq!(
            Contact::new(p, Vector3::new(0.0, 0.0, 1e-300), 0.5),
            Err(ConeError::ZeroNormal)
        );
        // A huge but finite normal normalises fine.
        assert!(Contact::new(p, Vector3::new(0.0, 0.0, 1e300), 0.5).is_ok());
    }

    #[test]
    fn tangent_basis_is_orthonormal_and_right_handed() {
        for n in [
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            -Vector3::z(),
            Vector3::new(1.0, 2.0, 3.0).normalize(),
        ] {
            let (t1, t2) = tangent_basis(&n);
            assert!((t1.norm() - 1.0).abs() < 1e-15);
            assert!((t2.norm() - 1.0).abs() < 1e-15);
            assert!(t1.dot(&n).abs() < 1e-15 && t2.dot(&n).abs() < 1e-15);
            assert!((t1.cross(&t2) - n).norm() < 1e-15);
        }
    }

    #[test]
    fn friction_cone_membership() {
        let c = Contact::new(Vector3::zeros(), Vector3::z(), 0.5).unwrap();
        assert!(c.force_in_cone(&Vector3::new(0.5, 0.0, 1.0), 1e-12));
        assert!(!c.force_in_cone(&Vector3::new(0.51, 0.0, 1.0), 1e-12));
        assert!(!c.force_in_cone(&Vector3::new(0.0, 0.0, -1.0), 1e-12));
        assert!(c.force_in_cone(&Vector3::zeros(), 0.0));
    }
}
