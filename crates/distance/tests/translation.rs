//! Ray intervals and membership do not depend on the point moments are taken about: the same
//! query with its contacts moved 1e2–1e5 m away and its wrenches stated about the world origin
//! gives the same answer (it was off by up to 3.5e-3 natively and 7 % with Clarabel, because
//! the tolerances relative to `‖w‖` were dominated by the moments).

use crate::common;

use common::SplitMix;
use nalgebra::Vector3;
use proptest::prelude::*;
use wrenchwalk_cone::strategies;
use wrenchwalk_cone::{Contact, FrictionModel, Wrench, WrenchCone, centroid, shift_reference};
use wrenchwalk_distance::{
    ClarabelProjector, ConeProjector, RayInterval, ZhengChew, ray_interval, ray_interval_direct,
};

/// A random cone about its centroid, a ray on it (an origin mixing generators and noise, a
/// direction mixing a generator and noise), and a translation of 1e2–1e5 m.
fn translated_ray() -> impl Strategy<Value = (Vec<Contact>, Wrench, Wrench, Vector3<f64>)> {
    (strategies::contacts(1..=8), any::<u64>(), 2.0..=5.0f64).prop_map(
        |(contacts, seed, log_offset)| {
            let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap();
            let mut rng = SplitMix(seed);
            let mut w0 = Wrench::zeros();
            for fr in cone.frames() {
                let a = rng.uniform(0.0, std::f64::consts::TAU);
                let f =
                    fr.n + fr.reach * rng.uniform(0.0, 1.0) * (a.cos() * fr.t1 + a.sin() * fr.t2);
                w0 += rng.uniform(0.0, 1.0) * fr.wrench_of(&f);
            }
            w0 += Wrench::from_fn(|_, _| rng.uniform(-0.3, 0.3));
            let fr = cone.frames()[0];
            let g = fr.wrench_of(&fr.n);
            let u = rng.uniform(-1.0, 1.0) * g / g.norm()
                + Wrench::from_fn(|_, _| rng.uniform(-1.0, 1.0));
            let heading = Vector3::from_fn(|_, _| rng.uniform(-1.0, 1.0)).normalize();
            (contacts, w0, u, heading * 10f64.powf(log_offset))
        },
    )
}

/// The same contacts moved by `offset`, their cone about the world origin, and a wrench about
/// the original centroid restated about the world origin for the moved contacts.
fn moved(contacts: &[Contact], offset: &Vector3<f64>) -> (WrenchCone, impl Fn(&Wrench) -> Wrench) {
    let moved: Vec<Contact> = contacts
        .iter()
        .map(|c| Contact::new(c.position() + offset, c.normal(), c.friction()).unwrap())
        .collect();
    let c = centroid(&moved);
    let cone = WrenchCone::new(&moved, Vector3::zeros(), FrictionModel::Exact).unwrap();
    (cone, move |w: &Wrench| {
        shift_reference(w, &c, &Vector3::zeros())
    })
}

/// Distance from `w` to the cone, relative to `‖w‖`, by a cold native projection.
fn rel_distance(cone: &WrenchCone, w: &Wrench) -> f64 {
    let p = ZhengChew::default().project(cone, w).unwrap();
    p.distance / w.norm().max(f64::MIN_POSITIVE)
}

/// Whether the answer `b` for the moved ray agrees with the answer `a` at home: the same kind,
/// and each end point of `b` within `tol` of `a`'s (in units of the ray's natural scale
/// `‖w0‖/‖ū‖`) or, where the ray grazes the cone and `λ` is ill-conditioned, on the home
/// cone's boundary to `boundary` (as re-measured by a cold projection).
fn agree(
    here: &WrenchCone,
    (w0, u): (&Wrench, &Wrench),
    a: &RayInterval,
    b: &RayInterval,
    (tol, boundary): (f64, f64),
) -> Result<(), String> {
    let scale = w0.norm() / u.norm();
    let close = |x: f64, y: f64| {
        (x - y).abs() <= tol * (scale + x.abs().max(y.abs()))
            || rel_distance(here, &(w0 + y * u)) <= boundary
    };
    match (a, b) {
        (RayInterval::Empty { .. }, RayInterval::Empty { .. }) => Ok(()),
        (RayInterval::Bounded { min: p, max: q }, RayInterval::Bounded { min: r, max: s })
            if close(*p, *r) && close(*q, *s) =>
        {
            Ok(())
        }
        (RayInterval::Unbounded { min: p }, RayInterval::Unbounded { min: r }) if close(*p, *r) => {
            Ok(())
        }
        _ => Err(format!("{a:?} vs {b:?}")),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn native_rays_do_not_depend_on_the_reference((contacts, w0, u, offset) in translated_ray()) {
        let here = WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap();
        let (there, restate) = moved(&contacts, &offset);
        let solver = ZhengChew::default();
        let a = ray_interval(&solver, &here, &w0, &u).unwrap();
        let b = ray_interval(&solver, &there, &restate(&w0), &restate(&u)).unwrap();
        // A cold re-projection resolves the boundary to 1.5e-6 (see tests/ray.rs).
        if let Err(e) = agree(&here, (&w0, &u), &a, &b, (1e-7, 1.5e-6)) {
            return Err(TestCaseError::fail(format!("offset {:.3e} m: {e}", offset.norm())));
        }
        // Membership likewise.
        for w in [w0, w0 + 0.5 * a.min().unwrap_or(0.0) * u] {
            prop_assert_eq!(solver.contains(&here, &w).unwrap(), solver.contains(&there, &restate(&w)).unwrap());
        }
    }

    #[test]
    fn clarabel_rays_do_not_depend_on_the_reference((contacts, w0, u, offset) in translated_ray()) {
        let here = WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap();
        let (there, restate) = moved(&contacts, &offset);
        // The iteration on Clarabel's projections, as `"solver": "clarabel"` runs it.
        let solver = ClarabelProjector::default();
        let a = ray_interval(&solver, &here, &w0, &u);
        prop_assume!(a.is_ok());
        let b = ray_interval(&solver, &there, &restate(&w0), &restate(&u));
        prop_assert!(b.is_ok(), "offset {:.3e} m: {b:?}", offset.norm());
        // Clarabel's projections resolve distances to 1e-6 of ‖w‖, the walk's λ to about ten
        // times that.
        if let Err(e) = agree(&here, (&w0, &u), &a.unwrap(), &b.unwrap(), (1e-5, 1e-5)) {
            return Err(TestCaseError::fail(format!("iteration, offset {:.3e} m: {e}", offset.norm())));
        }
        // The two conic programs.
        let a = ray_interval_direct(&here, &w0, &u);
        prop_assume!(a.is_ok());
        // The oracle's own status may differ by a round-off (AlmostSolved on one of two
        // nearly identical programs); it answers only when both are Solved.
        let b = ray_interval_direct(&there, &restate(&w0), &restate(&u));
        prop_assume!(b.is_ok());
        if let Err(e) = agree(&here, (&w0, &u), &a.unwrap(), &b.unwrap(), (1e-6, 1e-5)) {
            return Err(TestCaseError::fail(format!("direct, offset {:.3e} m: {e}", offset.norm())));
        }
    }
}

/// An empty ray's separator, mapped back to the caller's reference, still proves it.
#[test]
fn a_separator_about_a_far_reference_separates() {
    let contacts: Vec<Contact> = [(0.1, 0.05), (-0.1, 0.05), (-0.1, -0.05), (0.1, -0.05)]
        .iter()
        .map(|&(x, y)| Contact::new(Vector3::new(x, y, 0.0), Vector3::z(), 0.5).unwrap())
        .collect();
    let offset = Vector3::new(3e4, -2e4, 50.0);
    let (there, restate) = moved(&contacts, &offset);
    // Pulling the sole up: never in the cone.
    let w0 = restate(&Wrench::new(0.1, 0.0, -10.0, 0.0, 0.2, 0.0));
    let u = restate(&Wrench::new(0.0, 0.0, -1.0, 0.1, 0.0, 0.0));
    let RayInterval::Empty { separator } =
        ray_interval(&ZhengChew::default(), &there, &w0, &u).unwrap()
    else {
        panic!("the ray pulls the sole up");
    };
    assert!(there.is_in_polar(&separator, 1e-9));
    assert!(separator.dot(&w0) > 0.0);
    assert!(separator.dot(&u) >= -1e-12 * separator.norm() * u.norm());
}
