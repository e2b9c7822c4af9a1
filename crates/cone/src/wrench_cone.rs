//! The contact wrench cone `W_c = Σ G_i F_i` (paper §4.1), its support mapping and its polar.

use std::f64::consts::PI;

use nalgebra::Vector3;

use crate::contact::{Contact, centroid, tangent_basis};
use crate::error::{ConeError, ensure_finite};
use crate::friction::FrictionModel;
use crate::wrench::{Wrench, force_of, moment_of, shift_reference, wrench};

/// A contact as the cone sees it: position relative to the reference point and a local frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactFrame {
    /// Contact position minus the reference point.
    pub r: Vector3<f64>,
    /// Unit inward normal.
    pub n: Vector3<f64>,
    /// First unit tangent.
    pub t1: Vector3<f64>,
    /// Second unit tangent, `n × t1`.
    pub t2: Vector3<f64>,
    /// Tangential reach of a generator per unit normal force (`μ`, or `μ/cos(π/k)` for a
    /// circumscribed pyramid).
    pub reach: f64,
    /// An upper bound on `‖G_i f‖` over generators `f` with unit normal component:
    /// `sqrt((1 + reach²)(1 + ‖r‖²))`. Used to make tolerances scale-free.
    pub scale: f64,
}

impl ContactFrame {
    /// The wrench `G_i f = [f; r × f]` of a force at this contact.
    #[inline]
    pub fn wrench_of(&self, f: &Vector3<f64>) -> Wrench {
        wrench(*f, self.r.cross(f))
    }

    /// `G_iᵀ d = d_f + d_m × r`: the force-space image of a wrench-space direction.
    #[inline]
    pub fn pull_back(&self, d: &Wrench) -> Vector3<f64> {
        force_of(d) + moment_of(d).cross(&self.r)
    }

    /// The force `n + reach (cos θ t1 + sin θ t2)`: the boundary generator at angle `θ`.
    #[inline]
    pub fn generator_at(&self, theta: f64) -> Vector3<f64> {
        let (s, c) = theta.sin_cos();
        self.n + self.reach * (c * self.t1 + s * self.t2)
    }
}

/// The best generator of one contact for a direction `d` (see [`WrenchCone::support`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Support {
    /// Index of the contact.
    pub contact: usize,
    /// The generator's force: unit normal component, on the cone's boundary.
    pub force: Vector3<f64>,
    /// `G_i force`.
    pub wrench: Wrench,
    /// `⟨d, G_i force⟩ = u_n + μ‖u_t‖` for the exact cone.
    pub score: f64,
}

/// The convex cone of wrenches that a set of contacts can exert, moments about a stated
/// reference point.
///
/// ```
/// use nalgebra::Vector3;
/// use wrenchwalk_cone::{Contact, FrictionModel, WrenchCone, Wrench};
/// let contacts: Vec<Contact> = [(0.1, 0.05), (0.1, -0.05), (-0.1, -0.05), (-0.1, 0.05)]
///     .iter()
///     .map(|&(x, y)| Contact::new(Vector3::new(x, y, 0.0), Vector3::z(), 0.5).unwrap())
///     .collect();
/// let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap();
/// // Pulling the foot off the ground (a downward contact force) is in the polar cone:
/// assert!(cone.is_in_polar(&Wrench::new(0.0, 0.0, -1.0, 0.0, 0.0, 0.0), 1e-12));
/// assert!(!cone.is_in_polar(&Wrench::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0), 1e-12));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct WrenchCone {
    contacts: Vec<Contact>,
    frames: Vec<ContactFrame>,
    reference: Vector3<f64>,
    model: FrictionModel,
}

impl WrenchCone {
    /// Builds the cone of `contacts` with moments about `reference`.
    pub fn new(
        contacts: &[Contact],
        reference: Vector3<f64>,
        model: FrictionModel,
    ) -> Result<Self, ConeError> {
        if contacts.is_empty() {
            return Err(ConeError::NoContacts);
        }
        ensure_finite(&reference, "reference point")?;
        model.validate()?;
        let frames = contacts
            .iter()
            .map(|c| {
                let n = c.normal();
                let (t1, t2) = tangent_basis(&n);
                let r = c.position() - reference;
                let reach = model.edge_reach(c.friction());
                ContactFrame {
                    r,
                    n,
                    t1,
                    t2,
                    reach,
                    scale: ((1.0 + reach * reach) * (1.0 + r.norm_squared())).sqrt(),
                }
            })
            .collect();
        Ok(Self {
            contacts: contacts.to_vec(),
            frames,
            reference,
            model,
        })
    }

    /// The cone with moments about the centroid of the contacts (the well-conditioned default).
    pub fn about_centroid(contacts: &[Contact], model: FrictionModel) -> Result<Self, ConeError> {
        Self::new(contacts, centroid(contacts), model)
    }

    /// The contacts, in the order given.
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// The local frames, one per contact.
    pub fn frames(&self) -> &[ContactFrame] {
        &self.frames
    }

    /// The point moments are taken about.
    pub fn reference(&self) -> Vector3<f64> {
        self.reference
    }

    /// The friction model.
    pub fn model(&self) -> FrictionModel {
        self.model
    }

    /// Number of contacts.
    pub fn len(&self) -> usize {
        self.contacts.len()
    }

    /// Always false: a cone has at least one contact.
    pub fn is_empty(&self) -> bool {
        self.contacts.is_empty()
    }

    /// The same contacts with moments about another point.
    pub fn with_reference(&self, reference: Vector3<f64>) -> Result<Self, ConeError> {
        Self::new(&self.contacts, reference, self.model)
    }

    /// Re-expresses a wrench with moment about the world origin about this cone's reference.
    pub fn from_world(&self, w: &Wrench) -> Wrench {
        shift_reference(w, &Vector3::zeros(), &self.reference)
    }

    /// Re-expresses a wrench with moment about this cone's reference about the world origin.
    pub fn to_world(&self, w: &Wrench) -> Wrench {
        shift_reference(w, &self.reference, &Vector3::zeros())
    }

    /// The resultant `Σ G_i f_i` (eq. 1) of one force per contact, about the reference.
    pub fn resultant(&self, forces: &[Vector3<f64>]) -> Result<Wrench, ConeError> {
        if forces.len() != self.frames.len() {
            return Err(ConeError::ForceCount {
                expected: self.frames.len(),
                got: forces.len(),
            });
        }
        Ok(self
            .frames
            .iter()
            .zip(forces)
            .map(|(fr, f)| fr.wrench_of(f))
            .sum())
    }

    /// The pyramid edges of contact `i` as forces with unit normal component (empty for the
    /// exact model).
    pub fn edges(&self, i: usize) -> Vec<Vector3<f64>> {
        let Some(k) = self.model.edges() else {
            return Vec::new();
        };
        let fr = &self.frames[i];
        (0..k)
            .map(|j| fr.generator_at(2.0 * PI * j as f64 / k as f64))
            .collect()
    }

    /// The generator of contact `i` that maximises `⟨d, G_i f⟩` over forces `f` in the friction
    /// model with unit normal component.
    ///
    /// For the exact cone, with `u = G_iᵀ d`, `u_n = nᵀu`, `u_t = u − u_n n`, it is
    /// `n + μ u_t/‖u_t‖` with score `u_n + μ‖u_t‖` (any tangent when `u_t = 0`).
    pub fn contact_support(&self, i: usize, d: &Wrench) -> Support {
        let fr = &self.frames[i];
        let u = fr.pull_back(d);
        let force = match self.model.edges() {
            None => {
                // The tangential part in the contact's own basis: exactly tangent however
                // nearly `u` points along the normal (`u − u_n n` would keep a round-off
                // normal component of relative size ε‖u‖/‖u_t‖).
                let (a, b) = (u.dot(&fr.t1), u.dot(&fr.t2));
                let norm = (a * a + b * b).sqrt();
                let dir = if norm > 0.0 {
                    (a / norm) * fr.t1 + (b / norm) * fr.t2
                } else {
                    fr.t1
                };
                fr.n + fr.reach * dir
            }
            Some(k) => {
                // The best edge is the one nearest in angle to u_t.
                let step = 2.0 * PI / k as f64;
                let j = (u.dot(&fr.t2).atan2(u.dot(&fr.t1)) / step).round();
                fr.generator_at(j * step)
            }
        };
        let w = fr.wrench_of(&force);
        Support {
            contact: i,
            force,
            wrench: w,
            score: d.dot(&w),
        }
    }

    /// The support score of contact `i` alone, `max ⟨d, G_i f⟩` over generators with unit normal
    /// component, without building the generator (the cheap inner loop of the support mapping).
    #[inline]
    pub fn contact_score(&self, i: usize, d: &Wrench) -> f64 {
        let fr = &self.frames[i];
        let u = fr.pull_back(d);
        match self.model.edges() {
            None => {
                let (a, b) = (u.dot(&fr.t1), u.dot(&fr.t2));
                u.dot(&fr.n) + fr.reach * (a * a + b * b).sqrt()
            }
            Some(_) => self.contact_support(i, d).score,
        }
    }

    /// The generator of `W_c` most aligned with `d`: the contact whose best generator has the
    /// largest score relative to [`ContactFrame::scale`].
    pub fn support(&self, d: &Wrench) -> Support {
        let mut best = 0;
        let mut best_rel = f64::NEG_INFINITY;
        for i in 0..self.frames.len() {
            let rel = self.contact_score(i, d) / self.frames[i].scale;
            if rel > best_rel {
                best = i;
                best_rel = rel;
            }
        }
        self.contact_support(best, d)
    }

    /// How far `d` is from the polar cone `W_c°`, scale-free:
    /// `max_i score_i(d) / (scale_i ‖d‖)`, at most about the cosine of the smallest angle between
    /// `d` and a generator. Non-positive exactly when `d ∈ W_c°` (closed-form polar test). Zero
    /// for `d = 0`.
    pub fn polar_violation(&self, d: &Wrench) -> f64 {
        let norm = d.norm();
        if norm == 0.0 || !norm.is_finite() {
            return if norm == 0.0 { 0.0 } else { f64::INFINITY };
        }
        (0..self.frames.len())
            .map(|i| self.contact_score(i, d) / (self.frames[i].scale * norm))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The closed-form polar test: `d ∈ W_c°` (to `tol`, see [`Self::polar_violation`]), that is
    /// `⟨d, w⟩ ≤ 0` for every `w ∈ W_c`.
    pub fn is_in_polar(&self, d: &Wrench, tol: f64) -> bool {
        self.polar_violation(d) <= tol
    }

    /// Whether `f` lies in contact `i`'s friction cone under this cone's model, with a tolerance
    /// relative to `‖f‖`.
    pub fn force_in_cone(&self, i: usize, f: &Vector3<f64>, tol: f64) -> bool {
        let fr = &self.frames[i];
        let fn_ = fr.n.dot(f);
        let slack = tol * f.norm();
        match self.model {
            FrictionModel::Exact => {
                let ft = (f - fn_ * fr.n).norm();
                ft <= fr.reach * fn_ + slack
            }
            FrictionModel::Pyramid { edges, .. } => {
                if fn_ < -slack {
                    return false;
                }
                // Facet j lies between edges j and j+1; its outward direction in the tangent
                // plane bisects them, at distance reach·cos(π/k) from the axis per unit f_n.
                let half = PI / edges as f64;
                let inradius = fr.reach * half.cos();
                let (a, b) = (f.dot(&fr.t1), f.dot(&fr.t2));
                (0..edges).all(|j| {
                    let phi = 2.0 * PI * j as f64 / edges as f64 + half;
                    a * phi.cos() + b * phi.sin() <= inradius * fn_ + slack
                })
            }
        }
    }

    /// Checks a membership certificate: every force in its cone and `Σ G_i f_i = w`, both to
    /// `tol` relative to the size of the forces and of `w`.
    pub fn certifies_membership(
        &self,
        w: &Wrench,
        forces: &[Vector3<f64>],
        tol: f64,
    ) -> Result<bool, ConeError> {
        if !(tol.is_finite() && tol >= 0.0) {
            return Err(ConeError::InvalidTolerance { value: tol });
        }
        let sum = self.resultant(forces)?;
        let size: f64 = forces
            .iter()
            .zip(&self.frames)
            .map(|(f, fr)| f.norm() * fr.scale)
            .sum::<f64>()
            .max(w.norm());
        let in_cones = forces
            .iter()
            .enumerate()
            .all(|(i, f)| self.force_in_cone(i, f, tol));
        Ok(in_cones && (sum - w).norm() <= tol * size.max(f64::MIN_POSITIVE))
    }

    /// Checks an exclusion certificate: `d` in the polar cone and `⟨d, w⟩ > 0` prove `w ∉ W_c`
    /// (the hyperplane `⟨d, ·⟩ = 0` separates them).
    pub fn certifies_exclusion(&self, w: &Wrench, d: &Wrench, tol: f64) -> bool {
        self.is_in_polar(d, tol) && d.dot(w) > tol * d.norm() * w.norm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat_square(mu: f64) -> Vec<Contact> {
        [(0.1, 0.05), (0.1, -0.05), (-0.1, -0.05), (-0.1, 0.05)]
            .iter()
            .map(|&(x, y)| Contact::new(Vector3::new(x, y, 0.0), Vector3::z(), mu).unwrap())
            .collect()
    }

    #[test]
    fn exact_support_matches_brute_force() {
        let cone = WrenchCone::new(
            &flat_square(0.7),
            Vector3::new(0.02, 0.0, 0.0),
            FrictionModel::Exact,
        )
        .unwrap();
        let d = Wrench::new(0.3, -0.2, 0.5, 0.1, 0.4, -0.3);
        for i in 0..cone.len() {
            let s = cone.contact_support(i, &d);
            let fr = cone.frames()[i];
            let brute = (0..20000)
                .map(|k| {
                    let f = fr.generator_at(k as f64 * 2.0 * PI / 20000.0);
                    d.dot(&fr.wrench_of(&f))
                })
                .fold(f64::NEG_INFINITY, f64::max);
            assert!(s.score >= brute - 1e-12);
            assert!(s.score - brute < 1e-6);
            // Closed form u_n + μ‖u_t‖.
            let u = fr.pull_back(&d);
            let un = u.dot(&fr.n);
            let closed = un + 0.7 * (u - un * fr.n).norm();
            assert!((s.score - closed).abs() < 1e-12);
            assert!(cone.force_in_cone(i, &s.force, 1e-12));
        }
    }

    #[test]
    fn pyramid_support_is_best_edge_and_edges_are_in_cone() {
        for model in [FrictionModel::inscribed(4), FrictionModel::circumscribed(6)] {
            let cone = WrenchCone::about_centroid(&flat_square(0.5), model).unwrap();
            let d = Wrench::new(0.3, -0.2, 0.5, 0.1, 0.4, -0.3);
            for i in 0..cone.len() {
                let s = cone.contact_support(i, &d);
                let fr = cone.frames()[i];
                let best = cone
                    .edges(i)
                    .iter()
                    .map(|e| d.dot(&fr.wrench_of(e)))
                    .fold(f64::NEG_INFINITY, f64::max);
                assert!((s.score - best).abs() < 1e-12);
                for e in cone.edges(i) {
                    assert!(cone.force_in_cone(i, &e, 1e-12));
                    assert!(!cone.force_in_cone(i, &(e + 1e-3 * (e - fr.n)), 1e-12));
                }
            }
        }
    }

    #[test]
    fn inscribed_pyramid_lies_inside_exact_cone_and_circumscribed_contains_it() {
        let contacts = flat_square(0.5);
        let exact = WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap();
        let ins = WrenchCone::about_centroid(&contacts, FrictionModel::inscribed(4)).unwrap();
        let circ = WrenchCone::about_centroid(&contacts, FrictionModel::circumscribed(4)).unwrap();
        for k in 0..64 {
            let phi = k as f64 * 2.0 * PI / 64.0;
            let f = Vector3::new(0.5 * phi.cos(), 0.5 * phi.sin(), 1.0);
            assert!(exact.force_in_cone(0, &f, 1e-12));
            assert!(circ.force_in_cone(0, &f, 1e-12));
            let on_edge = k % 16 == 0;
            assert_eq!(ins.force_in_cone(0, &f, 1e-12), on_edge, "k = {k}");
        }
    }

    #[test]
    fn empty_and_invalid_cones_are_errors() {
        assert_eq!(
            WrenchCone::new(&[], Vector3::zeros(), FrictionModel::Exact),
            Err(ConeError::NoContacts)
        );
        assert!(
            WrenchCone::new(
                &flat_square(0.5),
                Vector3::zeros(),
                FrictionModel::inscribed(2)
            )
            .is_err()
        );
        assert!(
            WrenchCone::new(
                &flat_square(0.5),
                Vector3::new(f64::NAN, 0.0, 0.0),
                FrictionModel::Exact
            )
            .is_err()
        );
        let cone = WrenchCone::about_centroid(&flat_square(0.5), FrictionModel::Exact).unwrap();
        assert!(matches!(
            cone.resultant(&[Vector3::zeros()]),
            Err(ConeError::ForceCount {
                expected: 4,
                got: 1
            })
        ));
    }

    #[test]
    fn certificates() {
        let cone = WrenchCone::about_centroid(&flat_square(0.5), FrictionModel::Exact).unwrap();
        let forces = vec![Vector3::new(0.1, 0.0, 1.0); 4];
        let w = cone.resultant(&forces).unwrap();
        assert!(cone.certifies_membership(&w, &forces, 1e-12).unwrap());
        assert!(
            !cone
                .certifies_membership(&(w * 1.01), &forces, 1e-9)
                .unwrap()
        );
        let pull = Wrench::new(0.0, 0.0, -1.0, 0.0, 0.0, 0.0);
        assert!(cone.certifies_exclusion(&(-w), &pull, 1e-12));
        assert!(!cone.certifies_exclusion(&w, &pull, 1e-12));
    }

    proptest::proptest! {
        /// The exact cone's best generator lies on the cone's surface to round-off even when
        /// the direction pulled back to the contact points almost along its normal (there,
        /// `u − u_n n` keeps a normal component of relative size ε‖u‖/‖u_t‖, which put the
        /// generator off the surface, so that sums of generators failed the certificate).
        #[test]
        fn exact_support_is_on_the_surface_for_nearly_normal_directions(
            tilt in -0.6f64..0.6,
            heading in -PI..PI,
            tangent in -PI..PI,
            exponent in -15.0f64..-3.0,
            mu in 0.1f64..1.5,
        ) {
            let n = Vector3::new(tilt.sin() * heading.cos(), tilt.sin() * heading.sin(), tilt.cos());
            let contact = Contact::new(Vector3::new(0.1, -0.04, 0.02), n, mu).unwrap();
            let cone = WrenchCone::new(&[contact], Vector3::zeros(), FrictionModel::Exact).unwrap();
            let fr = cone.frames()[0];
            let eps = 10f64.powf(exponent);
            let u = fr.n + eps * (tangent.cos() * fr.t1 + tangent.sin() * fr.t2);
            // A pure force direction pulls back to itself.
            let s = cone.contact_support(0, &wrench(u, Vector3::zeros()));
            let normal = s.force.dot(&fr.n);
            let tangential = s.force.cross(&fr.n).norm();
            proptest::prop_assert!((normal - 1.0).abs() <= 1e-14, "normal part {normal}");
            proptest::prop_assert!((tangential - mu * normal).abs() <= 1e-14 * mu.max(1.0),
                "off the surface by {}", tangential - mu * normal);
        }
    }
}
