//! The native solver: a GJK-like iteration over a small active set of generators
//! (Zheng & Chew 2009, ref. [14] of the paper).
//!
//! With `d = p − v` the current residual, the support mapping of the cone gives the generator
//! most aligned with `d`. If no generator makes a positive angle with `d` beyond the tolerance,
//! `d` is in the polar cone and `v` is the nearest point (Moreau). Otherwise the generator joins
//! the active set, the nearest point of the cone spanned by the active set is recomputed by a
//! tiny non-negative least-squares solve, and generators with zero weight leave. `‖p − v‖`
//! decreases strictly at every step; at most six generators stay active in 6-D. Everything lives
//! on the stack: no allocation per iteration.

use nalgebra::{Matrix6, Vector3};
use wrenchwalk_cone::{FrictionModel, Wrench, WrenchCone};

use crate::error::{DistanceError, ensure_finite};
use crate::magnitude::magnitude;
use crate::nnls::{ActiveSet, Stall};
use crate::polish::polish;
use crate::projection::{
    ConeProjector, Projected, Projection, SolverKind, membership_via_projection,
};
use crate::warm::{MAX_GENERATORS, WarmStart};

/// The native projector. Fast (microseconds), certified, allocation-free per iteration.
///
/// ```
/// use nalgebra::{Isometry3, Vector3};
/// use wrenchwalk_cone::{FlatSole, FrictionModel, WrenchCone, static_demand};
/// use wrenchwalk_distance::{ConeProjector, ZhengChew};
///
/// let contacts = FlatSole::new(0.31, 0.14)?.contacts(&Isometry3::identity(), 0.5)?;
/// let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact)?;
/// // CoM 0.3 m ahead of the sole centre: outside the support, so not statically stable.
/// let demand = static_demand(75.0, &Vector3::new(0.3, 0.0, 0.8), &cone.reference())?;
/// let projection = ZhengChew::default().project(&cone, &demand)?;
/// assert!(projection.distance > 1.0);
/// assert!(projection.certify(&cone, &demand).holds(1e-9));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZhengChew {
    /// Stop when the polar test's violation relative to the residual (see
    /// [`WrenchCone::polar_violation`]) is at most this.
    pub stop_tolerance: f64,
    /// Near the cone's boundary the residual is tiny and its direction is known only to
    /// round-off, so the relative test cannot always be met. When round-off stops all progress
    /// (a new generator is dependent or gets no weight), the answer is accepted if the
    /// violation relative to the query `‖p‖` is at most this, which bounds the certificate's
    /// figures; otherwise the solver reports [`DistanceError::NotConverged`].
    pub absolute_tolerance: f64,
    /// Give up (error [`DistanceError::NotConverged`]) after this many iterations.
    pub max_iterations: usize,
    /// Finish with Newton's method on the active contacts' forces once the active set has
    /// settled (see the `polish` module); on by default. Off, the solver is the plain
    /// iteration, for comparison.
    pub polish: bool,
}

impl Default for ZhengChew {
    fn default() -> Self {
        Self {
            stop_tolerance: 1e-11,
            absolute_tolerance: 1e-12,
            max_iterations: 500,
            polish: true,
        }
    }
}

/// The accuracy the native solver guarantees for its certificate.
pub(crate) const NATIVE_TOLERANCE: f64 = 1e-9;

/// Residuals below this fraction of `‖p‖` mean the point is inside the cone.
const INSIDE: f64 = 1e-14;

impl ZhengChew {
    fn solve(&self, cone: &WrenchCone, point: &Wrench, warm: &mut WarmStart) -> Projected {
        ensure_finite(point, "query point")?;
        let scale = magnitude(point);
        if !scale.is_finite() {
            return Err(DistanceError::Overflow {
                what: "query point",
            });
        }
        let mut forces = vec![Vector3::zeros(); cone.len()];
        if scale == 0.0 {
            return Ok(Projection {
                nearest: Wrench::zeros(),
                distance: 0.0,
                forces,
                iterations: 0,
                solver: SolverKind::Native,
                tolerance: NATIVE_TOLERANCE,
            });
        }
        let q = point / scale;
        if let Some(answer) = inside_by_warm_start(cone, warm, &q, scale) {
            return Ok(answer);
        }
        let mut set = ActiveSet::new();
        let mut v = Wrench::zeros();
        // Seed with the previous answer's generators that still point towards q.
        for (c, f) in warm.generators() {
            if c >= cone.len() {
                continue;
            }
            let g = cone.frames()[c].wrench_of(&f);
            let norm = g.norm();
            if norm > 0.0 && g.dot(&(q - v)) > 0.0 && set.admit(g / norm, c, f / norm, &q).is_ok() {
                v = set.combination();
            }
        }
        let mut iterations = 0;
        let mut polishes = 0;
        // Newton's parametrisation is that of the exact circular cone.
        let polishable = self.polish && cone.model() == FrictionModel::Exact;
        loop {
            let d = q - v;
            let dn = d.norm();
            // Six independent columns span wrench space: the residual is round-off.
            if dn <= INSIDE || set.len == 6 {
                break;
            }
            let sup = cone.support(&d);
            let violation = sup.score / (cone.frames()[sup.contact].scale * dn);
            if violation <= self.stop_tolerance {
                break;
            }
            // A contact already active asks to be refined: its force direction slides. Once the
            // active contacts are known, Newton on their forces finishes in a few steps.
            let refining = set.contact[..set.len].contains(&sup.contact);
            if polishable && refining && iterations >= POLISH_AFTER * (polishes + 1) {
                polishes += 1;
                if let Some(answer) = self.try_polish(cone, &set, &q, scale, warm) {
                    return Ok(Projection {
                        iterations,
                        ..answer
                    });
                }
            }
            if iterations >= self.max_iterations {
                return Err(DistanceError::NotConverged {
                    iterations,
                    violation,
                });
            }
            iterations += 1;
            let norm = sup.wrench.norm();
            match set.admit(sup.wrench / norm, sup.contact, sup.force / norm, &q) {
                Ok(()) => {}
                Err(Stall::Dependent | Stall::NoDescent | Stall::Full) => {
                    if polishable && let Some(answer) = self.try_polish(cone, &set, &q, scale, warm)
                    {
                        return Ok(Projection {
                            iterations,
                            ..answer
                        });
                    }
                    // Round-off stops progress; only a small remaining violation is an answer
                    // (well inside the certificate's tolerance, which is relative to ‖p‖).
                    if violation * dn <= self.absolute_tolerance {
                        break;
                    }
                    return Err(DistanceError::NotConverged {
                        iterations,
                        violation,
                    });
                }
            }
            v = set.combination();
        }
        warm.len = set.len.min(MAX_GENERATORS);
        for j in 0..warm.len {
            warm.contact[j] = set.contact[j];
            warm.force[j] = set.force[j];
        }
        for j in 0..set.len {
            forces[set.contact[j]] += (set.weight[j] * scale) * set.force[j];
        }
        Ok(Projection {
            nearest: v * scale,
            distance: (q - v).norm() * scale,
            forces,
            iterations,
            solver: SolverKind::Native,
            tolerance: NATIVE_TOLERANCE,
        })
    }
}

impl ZhengChew {
    /// Polishes the active set's answer; returns it only when its polar test passes.
    fn try_polish(
        &self,
        cone: &WrenchCone,
        set: &ActiveSet,
        q: &Wrench,
        scale: f64,
        warm: &mut WarmStart,
    ) -> Option<Projection> {
        let polished = polish(cone, set, q)?;
        let d = polished.residual;
        let dn = d.norm();
        // Moreau's conditions prove optimality: v ∈ W_c (checked by `polish`), d ∈ W_c° and
        // ⟨v, d⟩ = 0 (both checked here, relative to ‖q‖ = 1).
        if !((q - d).dot(&d).abs() <= self.absolute_tolerance) {
            return None;
        }
        if dn > INSIDE {
            let sup = cone.support(&d);
            let violation = sup.score / (cone.frames()[sup.contact].scale * dn);
            if !(violation <= self.stop_tolerance) {
                return None;
            }
        }
        let mut forces = vec![Vector3::zeros(); cone.len()];
        warm.len = polished.len.min(MAX_GENERATORS);
        for k in 0..polished.len {
            let f = polished.force[k];
            forces[polished.contact[k]] += f * scale;
            if k < warm.len {
                warm.contact[k] = polished.contact[k];
                warm.force[k] = f / cone.frames()[polished.contact[k]]
                    .wrench_of(&f)
                    .norm()
                    .max(f64::MIN_POSITIVE);
            }
        }
        Some(Projection {
            nearest: (q - d) * scale,
            distance: dn * scale,
            forces,
            iterations: 0,
            solver: SolverKind::Native,
            tolerance: NATIVE_TOLERANCE,
        })
    }
}

/// A warm start of six generators whose simplicial cone holds `q` (unit) proves it inside at
/// once: one 6×6 solve with positive weights and a round-off residual, instead of admitting
/// the generators one by one (the usual case for a sequence of points deep inside).
fn inside_by_warm_start(
    cone: &WrenchCone,
    warm: &WarmStart,
    q: &Wrench,
    scale: f64,
) -> Option<Projection> {
    if warm.len != MAX_GENERATORS {
        return None;
    }
    let mut columns = Matrix6::zeros();
    let mut norms = [0.0; MAX_GENERATORS];
    for (j, (c, f)) in warm.generators().enumerate() {
        let g = cone.frames().get(c)?.wrench_of(&f);
        norms[j] = g.norm();
        if !(norms[j] > 0.0) {
            return None;
        }
        columns.set_column(j, &(g / norms[j]));
    }
    let weights = columns.lu().solve(q)?;
    let v = columns * weights;
    if !(weights.iter().all(|&w| w > 0.0) && (q - v).norm() <= INSIDE) {
        return None;
    }
    let mut forces = vec![Vector3::zeros(); cone.len()];
    for (j, (c, f)) in warm.generators().enumerate() {
        forces[c] += (weights[j] * scale / norms[j]) * f;
    }
    Some(Projection {
        nearest: v * scale,
        distance: (q - v).norm() * scale,
        forces,
        iterations: 0,
        solver: SolverKind::Native,
        tolerance: NATIVE_TOLERANCE,
    })
}

/// Polish after this many iterations (and again after twice, three times as many): most
/// queries are done sooner by the plain iteration; polishing is for the slow tail.
const POLISH_AFTER: usize = 8;

impl ConeProjector for ZhengChew {
    fn project(&self, cone: &WrenchCone, point: &Wrench) -> Projected {
        self.solve(cone, point, &mut WarmStart::new())
    }

    fn project_warm(&self, cone: &WrenchCone, point: &Wrench, warm: &mut WarmStart) -> Projected {
        self.solve(cone, point, warm)
    }

    fn tolerance(&self) -> f64 {
        NATIVE_TOLERANCE
    }

    /// Away from the boundary distances are resolved far below the certificate's tolerance;
    /// within about `1e-8 ‖p‖` of the boundary, round-off in the tiny residual's direction can
    /// stop the iteration first (see [`ZhengChew::absolute_tolerance`]).
    fn resolution(&self) -> f64 {
        NATIVE_TOLERANCE
    }
}

membership_via_projection!(ZhengChew);
