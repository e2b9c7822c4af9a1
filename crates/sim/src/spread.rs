//! How the stabiliser spreads a commanded wrench over its contacts: the forces nearest an
//! even sharing of the load that make the wrench with every contact keeping a friction
//! reserve, unique and continuous where the projection's certificate is neither.
//!
//! The projection's forces are one decomposition among many, and an arbitrary one: a foot the
//! plan is unloading may come out held at its friction limit, and a contact point appearing
//! or leaving between two physics steps can move the whole decomposition by hundreds of
//! newtons. Fed forward, either makes a foot slide, and by how much then depends on which
//! decomposition the solver happened to return: on slope set 2 as built, perturbations of
//! 1e-8 in the pattern moved the largest slip between 1.4 and 7.5 mm. So:
//! 1. **Share** ([`reserved_forces`]): the contacts' friction scaled by [`FRICTION_RESERVE`]
//!    if their cone so scaled still holds the wrench (decided by projecting onto it), else
//!    the least share that does, by bisection.
//! 2. **Aim** ([`shared`]): the least-squares forces of the wrench, each contact asked for
//!    friction in proportion to its load; some may pull or leave their cones.
//! 3. **Forces** ([`nearest_within`]): the forces nearest the aim that make the wrench with
//!    each force within its share of its friction cone, by semismooth Newton on the
//!    problem's six-dimensional dual.
//! 4. Where Newton finds none (a wrench on the edge of what the share allows), the scaled
//!    cone's certificate moved toward the aim as far as the scaled cones allow ([`spread`]).

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use wrenchwalk_cone::{Contact, FrictionModel, Wrench, WrenchCone, onto_friction_cone};
use wrenchwalk_distance::ConeProjector;

use crate::error::Result;

/// The share of each contact's friction the stabiliser's forces ask for at most when the
/// commanded wrench can be made so: a real contact's friction coefficient is known only to
/// some tens of per cent, and a soft contact creeps near its limit. A wrench that needs more
/// gets the least share that makes it (to six bisections, within 0.003), at most the whole.
pub const FRICTION_RESERVE: f64 = 0.8;

/// Bisections of the friction share between [`FRICTION_RESERVE`] and 1 for a wrench that
/// needs more than the reserve: the share is then found to within 0.2 / 2⁶ ≈ 0.003.
const SHARE_STEPS: usize = 6;

/// Forces that make `point` (a wrench of `cone`, in its reference and units) on `cone`'s
/// contacts with the least friction share in `[FRICTION_RESERVE, 1]` that allows it, and that
/// share: the certificate of `point`'s projection onto the contacts' cone with their friction
/// scaled by the share. `forces` (the full cone's certificate) answer, with the whole share,
/// when no share the bisection tries below 1 allows it.
pub(crate) fn reserved_forces<P: ConeProjector + ?Sized>(
    projector: &P,
    cone: &WrenchCone,
    point: &Wrench,
    forces: Vec<Vector3<f64>>,
) -> Result<(Vec<Vector3<f64>>, f64)> {
    let tolerance = 1e-9 * point.norm().max(1.0);
    let within = |share: f64| -> Result<Option<Vec<Vector3<f64>>>> {
        let contacts: Vec<Contact> = cone
            .contacts()
            .iter()
            .map(|c| Contact::new(c.position(), c.normal(), share * c.friction()))
            .collect::<std::result::Result<_, _>>()?;
        let reduced = WrenchCone::new(&contacts, cone.reference(), FrictionModel::Exact)?;
        let p = projector.project(&reduced, point)?;
        Ok((p.distance <= tolerance).then_some(p.forces))
    };
    if let Some(f) = within(FRICTION_RESERVE)? {
        return Ok((f, FRICTION_RESERVE));
    }
    let (mut lo, mut hi, mut best) = (FRICTION_RESERVE, 1.0, forces);
    for _ in 0..SHARE_STEPS {
        let mid = 0.5 * (lo + hi);
        match within(mid)? {
            Some(f) => (hi, best) = (mid, f),
            None => lo = mid,
        }
    }
    Ok((best, hi))
}

/// Forces making the same wrench as `forces` (whose resultant, moments about `centre`, is the
/// wrench), each within `share` of its friction cone (`‖f_t‖ ≤ share·μ f_n`, as `forces`
/// are): the ones nearest the even sharing ([`shared`], [`nearest_within`]), and whether they
/// were found. When not, `forces` moved as far as those cones allow toward the even sharing:
/// every force on that segment has the same resultant, and each cone is convex, so the
/// segment's point nearest the even end whose every force is within its share is kept (found
/// by bisection; the start always is).
pub(crate) fn spread(
    contacts: &[Contact],
    centre: &Vector3<f64>,
    forces: Vec<Vector3<f64>>,
    share: f64,
) -> (Vec<Vector3<f64>>, bool) {
    let m = contacts.len();
    let mut g = DMatrix::<f64>::zeros(6, 3 * m);
    let mut w = DVector::<f64>::zeros(6);
    for (i, (c, f)) in contacts.iter().zip(&forces).enumerate() {
        let r = c.position() - centre;
        for a in 0..3 {
            let e = Vector3::ith(a, 1.0);
            g.fixed_view_mut::<3, 1>(0, 3 * i + a).copy_from(&e);
            g.fixed_view_mut::<3, 1>(3, 3 * i + a)
                .copy_from(&r.cross(&e));
        }
        let moment = r.cross(f);
        for a in 0..3 {
            w[a] += f[a];
            w[3 + a] += moment[a];
        }
    }
    let Some(least) = shared(contacts, &g, &w) else {
        return (forces, false);
    };
    if let Some(nearest) = nearest_within(contacts, share, &g, &w, &least) {
        return (nearest, true);
    }
    let at = |alpha: f64, i: usize| {
        let target = Vector3::new(least[3 * i], least[3 * i + 1], least[3 * i + 2]);
        forces[i] + alpha * (target - forces[i])
    };
    let inside = |alpha: f64| {
        contacts.iter().enumerate().all(|(i, c)| {
            let f = at(alpha, i);
            let normal = f.dot(&c.normal());
            (f - normal * c.normal()).norm() <= share * c.friction() * normal
        })
    };
    let alpha = if inside(1.0) {
        1.0
    } else {
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..30 {
            let mid = 0.5 * (lo + hi);
            if inside(mid) { lo = mid } else { hi = mid }
        }
        lo
    };
    ((0..m).map(|i| at(alpha, i)).collect(), false)
}

/// Newton iterations at most for [`nearest_within`]; it converges in a handful where the
/// forces exist.
const NEWTON_STEPS: usize = 60;

/// The forces nearest `target` (Euclidean, all contacts' components together) that make `w`
/// (`g f = w`) with every force within `share` of its friction cone, or `None` when Newton's
/// method does not find them (no such forces, or too close to none).
///
/// The problem is strictly convex, so its answer is unique and moves continuously with `w`,
/// `target` and the contacts, unlike a certificate. Its dual is six-dimensional: the answer
/// is `P_K(target + gᵀy)` (`P_K`, the projection onto the product of the scaled friction cones,
/// in closed form) for the `y` that maximises the concave, once-differentiable
/// `yᵀw − ½‖P_K(target + gᵀy)‖²`, whose gradient is the resultant's error `w − g f`. Semismooth
/// Newton on it, the generalised Jacobian of each cone's projection in closed form, with a
/// backtracking line search, stops when the resultant is within 10⁻⁹ of `‖w‖`.
fn nearest_within(
    contacts: &[Contact],
    share: f64,
    g: &DMatrix<f64>,
    w: &DVector<f64>,
    target: &DVector<f64>,
) -> Option<Vec<Vector3<f64>>> {
    let m = contacts.len();
    let tolerance = 1e-9 * w.norm().max(1.0);
    let gt = g.transpose();
    // The forces for dual `y`, and the dual objective there.
    let forces_at = |y: &DVector<f64>| -> (Vec<Vector3<f64>>, f64) {
        let v = target + &gt * y;
        let forces: Vec<Vector3<f64>> = contacts
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let f = Vector3::new(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
                onto_friction_cone(&f, &c.normal(), share * c.friction())
            })
            .collect();
        let squared: f64 = forces.iter().map(|f| f.norm_squared()).sum();
        (forces, y.dot(w) - 0.5 * squared)
    };
    let resultant = |forces: &[Vector3<f64>]| {
        let f = DVector::from_iterator(3 * m, forces.iter().flat_map(|f| f.iter().copied()));
        g * f
    };
    let mut y = DVector::<f64>::zeros(6);
    let (mut forces, mut value) = forces_at(&y);
    for _ in 0..NEWTON_STEPS {
        let error = w - resultant(&forces);
        if error.norm() <= tolerance {
            return Some(forces);
        }
        // −Hessian of the dual: g J gᵀ, J block diagonal (each cone's projection Jacobian).
        let v = target + &gt * &y;
        let mut jgt = DMatrix::<f64>::zeros(3 * m, 6);
        for (i, c) in contacts.iter().enumerate() {
            let f = Vector3::new(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
            let j = cone_jacobian(&f, &c.normal(), share * c.friction());
            let rows = gt.fixed_rows::<3>(3 * i);
            jgt.fixed_rows_mut::<3>(3 * i).copy_from(&(j * rows));
        }
        let mut h = g * jgt;
        let ridge = 1e-12 * h.trace().max(f64::MIN_POSITIVE);
        for d in 0..6 {
            h[(d, d)] += ridge;
        }
        let step = h.cholesky()?.solve(&error);
        let slope = error.dot(&step);
        let mut t = 1.0;
        loop {
            let trial = &y + t * &step;
            let (f, v) = forces_at(&trial);
            // Near the answer the objective's change drowns in its round-off: a step that
            // shrinks the resultant's error is then taken on that merit.
            let shrinks = (w - resultant(&f)).norm() <= (1.0 - 1e-4 * t) * error.norm();
            if v >= value + 1e-4 * t * slope || shrinks {
                (y, forces, value) = (trial, f, v);
                break;
            }
            t *= 0.5;
            if t < 1e-8 {
                return None;
            }
        }
    }
    None
}

/// The Jacobian of [`onto_friction_cone`] at `f` (one element of the generalised Jacobian on the
/// cone's boundary and apex, where the projection is not differentiable).
fn cone_jacobian(f: &Vector3<f64>, n: &Vector3<f64>, k: f64) -> Matrix3<f64> {
    let a = n.dot(f);
    let t = f - a * n;
    let b = t.norm();
    if b <= k * a {
        Matrix3::identity()
    } else if k * b <= -a {
        Matrix3::zeros()
    } else {
        // P = s (n + k u), s = (a + k b)/(1 + k²), u = t/b.
        let u = t / b;
        let s = (a + k * b) / (1.0 + k * k);
        let edge = n + k * u;
        let plane = Matrix3::identity() - n * n.transpose() - u * u.transpose();
        edge * edge.transpose() / (1.0 + k * k) + (s * k / b) * plane
    }
}

/// The forces of resultant `w` that share it most evenly among the contacts: least squares
/// (`min Σ f_iᵀ W_i f_i` subject to `G f = w`), then each contact's tangential force weighed by
/// the inverse of its share of the load, so that a contact the wrench barely loads is asked
/// for barely any friction. Some may pull or leave their friction cones: this is only the
/// aim of [`nearest_within`], so its resultant is not checked either (a check at round-off
/// would switch between the two solves). No contact is dropped (dropping the one pulling
/// hardest, one at a time, jumps where two pull alike): every step is continuous in `w`.
/// `None` when the decomposition fails.
fn shared(contacts: &[Contact], g: &DMatrix<f64>, w: &DVector<f64>) -> Option<DVector<f64>> {
    let m = contacts.len();
    // Smallest Σ f_iᵀ W_i f_i of resultant w, W_i⁻¹ = n nᵀ + s_i (I − n nᵀ).
    let solve = |shares: &[f64]| -> Option<DVector<f64>> {
        let mut d = DMatrix::zeros(3 * m, 3 * m);
        for (i, (c, s)) in contacts.iter().zip(shares).enumerate() {
            let n = c.normal();
            let normal = n * n.transpose();
            d.fixed_view_mut::<3, 3>(3 * i, 3 * i)
                .copy_from(&(normal + *s * (Matrix3::identity() - normal)));
        }
        let gd = g * &d;
        let normal_matrix = &gd * g.transpose();
        // Positive definite unless the contacts span less than every wrench (all on a line).
        let y = match normal_matrix.clone().cholesky() {
            Some(c) => c.solve(w),
            None => normal_matrix.svd(true, true).solve(w, 1e-12).ok()?,
        };
        Some(gd.transpose() * y)
    };
    let normal = |f: &DVector<f64>, i: usize| {
        contacts[i]
            .normal()
            .dot(&Vector3::new(f[3 * i], f[3 * i + 1], f[3 * i + 2]))
    };
    let f = solve(&vec![1.0; m])?;
    let mean = (0..m).map(|i| normal(&f, i)).sum::<f64>() / m as f64;
    if mean <= 0.0 {
        return Some(f);
    }
    let shares: Vec<f64> = (0..m).map(|i| (normal(&f, i) / mean).max(0.01)).collect();
    solve(&shares)
}
