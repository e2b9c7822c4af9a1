//! Extreme but finite inputs: friction coefficients up to the bound, and wrenches of any
//! finite size. A larger μ can only enlarge the cone; a huge wrench has a finite distance.

use crate::common;

use common::SplitMix;
use nalgebra::Vector3;
use proptest::prelude::*;
use wrenchwalk_cone::{ConeError, Contact, FrictionModel, MAX_FRICTION, Wrench, WrenchCone};
use wrenchwalk_distance::{
    AutoProjector, ClarabelProjector, ConeProjector, RayInterval, ZhengChew, ray_interval,
};

/// Contacts with random positions and normals, every one with friction `mu`.
fn contacts_with(seed: u64, count: usize, mu: f64) -> Vec<Contact> {
    let mut rng = SplitMix(seed);
    (0..count)
        .map(|_| {
            let p = Vector3::from_fn(|_, _| rng.uniform(-0.3, 0.3));
            let tilt = rng.uniform(0.0, 1.0);
            let az = rng.uniform(0.0, std::f64::consts::TAU);
            let n = Vector3::new(tilt.sin() * az.cos(), tilt.sin() * az.sin(), tilt.cos());
            Contact::new(p, n, mu).unwrap()
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// Raising every contact's μ (up to the bound) keeps every point of the cone in it, and
    /// every ray interval can only grow.
    #[test]
    fn a_larger_friction_coefficient_only_enlarges_the_cone(
        seed in any::<u64>(),
        count in 1usize..=6,
        log_mu in -1.0f64..=0.3,
        gain in prop_oneof![0.0f64..=1.0, Just(1.0)],
        point in prop::array::uniform6(-1.0..=1.0f64),
        direction in prop::array::uniform6(-1.0..=1.0f64),
    ) {
        let mu = 10f64.powf(log_mu);
        // From μ up to the bound (the bound itself often), log-uniformly.
        let larger = (mu * (MAX_FRICTION / mu).powf(gain)).min(MAX_FRICTION);
        let narrow = WrenchCone::about_centroid(&contacts_with(seed, count, mu), FrictionModel::Exact).unwrap();
        let wide = WrenchCone::about_centroid(&contacts_with(seed, count, larger), FrictionModel::Exact).unwrap();
        let solver = AutoProjector::default();
        // A point of the narrow cone: the sum of its forces with unit normal parts, plus
        // some of the query point.
        let mut inside = Wrench::zeros();
        for fr in narrow.frames() {
            inside += fr.wrench_of(&(fr.n + 0.9 * fr.reach * fr.t1));
        }
        // Pressing along the normals: inside every cone of these contacts, and for a wide
        // one a sum of nearly opposite generators.
        let pressing: Wrench = narrow.frames().iter().map(|fr| fr.wrench_of(&fr.n)).sum();
        for w in [inside, pressing, Wrench::from(point), inside + 0.1 * Wrench::from(point)] {
            if solver.contains(&narrow, &w).unwrap() {
                prop_assert!(solver.contains(&wide, &w).unwrap(), "μ {mu} → {larger}: {w:?} left the cone");
            }
        }
        let u = Wrench::from(direction);
        prop_assume!(u.norm() > 1e-3);
        let a = ray_interval(&solver, &narrow, &inside, &u).unwrap();
        let b = ray_interval(&solver, &wide, &inside, &u).unwrap();
        let slack = 1e-6 * (inside.norm() / u.norm());
        match (a.min(), b.min()) {
            (Some(a_min), Some(b_min)) => {
                prop_assert!(b_min <= a_min + slack, "entry {a_min} → {b_min}");
                let grown = if a.room().is_finite() {
                    b.room() >= a.room() - slack * (1.0 + a.room())
                } else {
                    b.room().is_infinite()
                };
                prop_assert!(grown, "exit {} → {}", a.room(), b.room());
            }
            (Some(_), None) => prop_assert!(false, "μ {mu} → {larger}: the ray {a:?} became empty"),
            _ => {}
        }
    }
}

#[test]
fn friction_above_the_bound_is_refused_by_name() {
    let p = Vector3::zeros();
    assert!(Contact::new(p, Vector3::z(), MAX_FRICTION).is_ok());
    for mu in [MAX_FRICTION * (1.0 + 1e-15), 1e12, 1.7e308] {
        let e = Contact::new(p, Vector3::z(), mu).unwrap_err();
        assert!(
            matches!(e, ConeError::FrictionAboveBound { .. }),
            "{mu}: {e}"
        );
        assert!(e.to_string().contains("bound"), "{e}");
    }
}

/// At the bound the cone still answers right: a push sideways with a tiny normal part is held.
#[test]
fn at_the_bound_a_nearly_tangential_push_is_inside() {
    let cone = WrenchCone::about_centroid(&contacts_with(7, 4, MAX_FRICTION), FrictionModel::Exact)
        .unwrap();
    let mut w = Wrench::zeros();
    for fr in cone.frames() {
        w += fr.wrench_of(&(fr.n + 0.999 * MAX_FRICTION * fr.t2));
    }
    for solver in [
        &ZhengChew::default() as &dyn ConeProjector,
        &AutoProjector::default(),
    ] {
        assert!(solver.contains(&cone, &w).unwrap());
        assert!(
            !ray_interval(
                solver,
                &cone,
                &w,
                &Wrench::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0)
            )
            .unwrap()
            .is_empty()
        );
    }
}

/// A wrench of 1e300 has a finite distance and the right membership (it had "distance": NaN,
/// which the JSON writer printed as null, and "inside": true).
#[test]
fn huge_wrenches_have_finite_answers() {
    let cone = WrenchCone::about_centroid(&contacts_with(3, 4, 0.5), FrictionModel::Exact).unwrap();
    // Minus a point of the cone: outside, since every force pushes up.
    let inside: Wrench = cone.frames().iter().map(|fr| fr.wrench_of(&fr.n)).sum();
    let down = -inside / inside.norm();
    let solvers = [
        &ZhengChew::default() as &dyn ConeProjector,
        &ClarabelProjector::default(),
        &AutoProjector::default(),
    ];
    for solver in solvers {
        let unit = solver.project(&cone, &down).unwrap().distance;
        for s in [1e300, 1e-300] {
            let p = solver.project(&cone, &(down * s)).unwrap();
            assert!(
                p.distance.is_finite() && (p.distance / s - unit).abs() < 1e-6,
                "{s}: {} vs {unit}",
                p.distance
            );
            assert!(!p.is_inside(&(down * s)));
            assert!(p.forces.iter().all(|f| f.iter().all(|x| x.is_finite())));
            assert!(!solver.contains(&cone, &(down * s)).unwrap());
            assert!(solver.contains(&cone, &(-down * s)).unwrap());
        }
    }
    for s in [1e300, 1e-300] {
        let ray = ray_interval(&ZhengChew::default(), &cone, &(down * s), &(-down * s)).unwrap();
        match ray {
            RayInterval::Unbounded { min } => assert!((min - 1.0).abs() < 1e-6, "{min}"),
            other => panic!("{other:?}"),
        }
    }
}
