//! The result of projecting a point onto a cone, the solver trait, and the Moreau certificate.

use nalgebra::Vector3;
use wrenchwalk_cone::{Wrench, WrenchCone};

use crate::error::DistanceError;
use crate::magnitude::magnitude;
use crate::recentre::Recentred;
use crate::warm::WarmStart;

/// What a projection query answers: the projection, or why there is none. Short so that the
/// solver trait's methods and their implementations read on one line.
pub type Projected = Result<Projection, DistanceError>;

/// Which solver produced an answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolverKind {
    /// The native Zheng–Chew iteration.
    Native,
    /// The Clarabel conic program.
    Clarabel,
}

impl SolverKind {
    /// `"native"` or `"clarabel"`.
    pub fn name(&self) -> &'static str {
        match self {
            SolverKind::Native => "native",
            SolverKind::Clarabel => "clarabel",
        }
    }
}

/// The nearest point `v` of a cone `W_c` to a point `p`, with the contact forces that produce
/// it, so that a caller can check it without trusting the solver (see [`Projection::certify`]).
///
/// All wrenches have their moment about the cone's reference point.
#[derive(Debug, Clone, PartialEq)]
pub struct Projection {
    /// The nearest point `v ∈ W_c`.
    pub nearest: Wrench,
    /// `‖p − v‖`.
    pub distance: f64,
    /// One force per contact, in the contact's friction cone, with `Σ G_i f_i = v`.
    pub forces: Vec<Vector3<f64>>,
    /// Iterations the solver took.
    pub iterations: usize,
    /// Which solver answered.
    pub solver: SolverKind,
    /// The scale-free accuracy the answering solver guarantees (its
    /// [`ConeProjector::tolerance`]).
    pub tolerance: f64,
}

/// How well a projection satisfies the Moreau decomposition `p = v + (p − v)`,
/// `v ∈ W_c`, `p − v ∈ W_c°`, `⟨v, p − v⟩ = 0`.
///
/// All figures are relative to the size of the query `‖p‖`, so they stay meaningful when the
/// residual `p − v` is itself round-off (a point inside the cone).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoreauCheck {
    /// `‖Σ G_i f_i − v‖ / max(‖p‖, tiny)`.
    pub resultant_error: f64,
    /// Largest friction-cone violation of a returned force in wrench terms,
    /// `(‖f_t‖ − μ f_n)⁺ · scale_i / ‖p‖` (pyramids: infinite if any force is outside).
    pub cone_violation: f64,
    /// [`WrenchCone::polar_violation`] of `d = p − v`, times `‖d‖/‖p‖`: the largest
    /// `⟨d, g⟩ / (scale_i ‖p‖)` over generators `g` (non-positive when `d` is exactly polar).
    pub polar_violation: f64,
    /// `|⟨v, p − v⟩| / ‖p‖²`.
    pub complementarity: f64,
}

impl MoreauCheck {
    /// Whether every figure is within `tol`.
    pub fn holds(&self, tol: f64) -> bool {
        self.resultant_error <= tol
            && self.cone_violation <= tol
            && self.polar_violation <= tol
            && self.complementarity <= tol
    }

    /// The largest of the figures.
    pub fn worst(&self) -> f64 {
        self.resultant_error
            .max(self.cone_violation)
            .max(self.polar_violation)
            .max(self.complementarity)
    }
}

impl Projection {
    /// Whether the point was inside the cone, to the answering solver's accuracy:
    /// `distance ≤ tolerance · ‖p‖` (always, for `p = 0`).
    pub fn is_inside(&self, point: &Wrench) -> bool {
        self.distance <= self.tolerance * magnitude(point)
    }

    /// Re-checks this projection of `point` onto `cone` from first principles, trusting nothing
    /// the solver computed except the forces.
    pub fn certify(&self, cone: &WrenchCone, point: &Wrench) -> MoreauCheck {
        let scale = magnitude(point).max(f64::MIN_POSITIVE);
        let resultant_error = match cone.resultant(&self.forces) {
            Ok(sum) => (sum - self.nearest).norm() / scale,
            Err(_) => f64::INFINITY,
        };
        let cone_violation = self
            .forces
            .iter()
            .zip(cone.frames())
            .map(|(f, fr)| {
                let fn_ = fr.n.dot(f);
                let ft = (f - fn_ * fr.n).norm();
                (ft - fr.reach * fn_).max(0.0) * fr.scale / scale
            })
            .fold(0.0, f64::max);
        let d = point - self.nearest;
        let polar_violation = cone.polar_violation(&d) * magnitude(&d) / scale;
        // Divided twice: `scale²` underflows to 0 for the zero point.
        let complementarity = ((self.nearest / scale).dot(&(d / scale))).abs();
        MoreauCheck {
            resultant_error,
            cone_violation: if cone.model().edges().is_some() {
                // Pyramid forces are checked against the pyramid.
                let all_in = self
                    .forces
                    .iter()
                    .enumerate()
                    .all(|(i, f)| cone.force_in_cone(i, f, 1e-9));
                if all_in { 0.0 } else { f64::INFINITY }
            } else {
                cone_violation
            },
            polar_violation,
            complementarity,
        }
    }
}

/// A method of projecting a point onto a contact wrench cone.
///
/// Implementations must return a [`Projection`] whose [`Projection::certify`] holds to
/// [`ConeProjector::tolerance`].
pub trait ConeProjector {
    /// The nearest point of `cone` to `point` (moment about `cone.reference()`).
    fn project(&self, cone: &WrenchCone, point: &Wrench) -> Projected;

    /// The same, reusing and updating a warm start from a previous nearby query. Solvers that
    /// cannot use one ignore it.
    fn project_warm(&self, cone: &WrenchCone, point: &Wrench, warm: &mut WarmStart) -> Projected {
        let _ = warm;
        self.project(cone, point)
    }

    /// The scale-free accuracy this solver guarantees for its certificate and for
    /// [`Projection::is_inside`].
    fn tolerance(&self) -> f64;

    /// The smallest distance, relative to `‖p‖`, that this solver resolves reliably (the
    /// ray walk stops this close to the boundary). Defaults to [`ConeProjector::tolerance`].
    fn resolution(&self) -> f64 {
        self.tolerance()
    }

    /// Whether `point` lies in `cone`, to [`ConeProjector::tolerance`]. Membership does not
    /// depend on the cone's reference point, so it is decided about the contacts' centroid,
    /// where the tolerance relative to `‖p‖` means the same for forces and moments.
    fn contains(&self, cone: &WrenchCone, point: &Wrench) -> Result<bool, DistanceError> {
        let local = Recentred::new(cone, false)?;
        let point = local.wrench(point);
        Ok(self.project(local.cone(), &point)?.is_inside(&point))
    }

    /// The same, reusing and updating a warm start: for a sequence of nearby membership tests
    /// (one per time step, say), where the previous answer's generators usually prove the
    /// next point inside at once.
    fn contains_warm(
        &self,
        cone: &WrenchCone,
        point: &Wrench,
        warm: &mut WarmStart,
    ) -> Result<bool, DistanceError> {
        // A warm start's forces do not depend on the reference point either.
        let local = Recentred::new(cone, false)?;
        let point = local.wrench(point);
        Ok(self
            .project_warm(local.cone(), &point, warm)?
            .is_inside(&point))
    }
}

/// Implements the cone crate's [`Membership`] oracle for projectors.
macro_rules! membership_via_projection {
    ($($t:ty),*) => {$(
        impl wrenchwalk_cone::Membership for $t {
            type Error = $crate::DistanceError;
            fn contains(
                &self,
                cone: &wrenchwalk_cone::WrenchCone,
                w: &wrenchwalk_cone::Wrench,
            ) -> Result<bool, $crate::DistanceError> {
                $crate::ConeProjector::contains(self, cone, w)
            }
        }
    )*};
}
pub(crate) use membership_via_projection;
