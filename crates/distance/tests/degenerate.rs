//! Must-show 5: degenerate input never panics, and gives a right answer or a typed error.

use crate::common;

use common::flat_sole;
use nalgebra::{Isometry3, Translation3, Vector3};
use proptest::prelude::*;
use wrenchwalk_cone::{Contact, FlatSole, FrictionModel, Wrench, WrenchCone, static_demand};
use wrenchwalk_distance::{
    AutoProjector, ClarabelProjector, ConeProjector, DistanceError, ZhengChew, ray_interval,
};

fn agree(name: &str, cone: &WrenchCone, p: &Wrench) {
    let a = ZhengChew::default().project(cone, p).unwrap();
    let b = ClarabelProjector::default().project(cone, p).unwrap();
    assert!(
        a.certify(cone, p).holds(1e-9),
        "{name}: {:?}",
        a.certify(cone, p)
    );
    assert!(
        b.certify(cone, p).holds(1e-6),
        "{name}: {:?}",
        b.certify(cone, p)
    );
    assert!(
        (a.distance - b.distance).abs() <= 1e-6 * p.norm().max(1.0),
        "{name}: native {} vs Clarabel {}",
        a.distance,
        b.distance
    );
}

fn probes() -> Vec<Wrench> {
    let mut out = vec![
        Wrench::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0),
        Wrench::new(0.3, -0.2, 1.0, 0.05, -0.02, 0.01),
        Wrench::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        Wrench::new(0.0, 0.0, -1.0, 0.0, 0.0, 0.0),
        Wrench::new(0.1, 0.2, 0.3, 0.4, 0.5, 0.6),
        Wrench::new(-0.5, 0.5, 0.2, -0.1, 0.3, -0.7),
    ];
    out.extend(out.clone().iter().map(|w| w * 750.0));
    out
}

/// The paper robot's one flat sole (0.31 × 0.14 m, μ = 0.5) centred at the origin, exact cone.
fn paper_sole_cone() -> WrenchCone {
    WrenchCone::about_centroid(&flat_sole(0.0, 0.0, 0.31, 0.14, 0.5), FrictionModel::Exact).unwrap()
}

#[test]
fn apex_inside_and_far_outside() {
    let cone = paper_sole_cone();
    for solver in [
        &ZhengChew::default() as &dyn ConeProjector,
        &ClarabelProjector::default(),
        &AutoProjector::default(),
    ] {
        // The apex.
        let p = solver.project(&cone, &Wrench::zeros()).unwrap();
        assert_eq!(p.distance, 0.0);
        // Its certificate holds (it divided by ‖p‖² = 0 once, and the fallback answered).
        assert!(p.certify(&cone, &Wrench::zeros()).holds(solver.tolerance()));
        assert!(p.forces.iter().all(|f| f.norm() == 0.0));
        // Deep inside: the weight over the sole centre.
        let w = static_demand(75.0, &Vector3::new(0.0, 0.0, 0.8), &cone.reference()).unwrap();
        let p = solver.project(&cone, &w).unwrap();
        assert!(p.is_inside(&w));
        // Far outside, in the polar cone: the nearest point is the apex.
        let far = Wrench::new(0.0, 0.0, -1e9, 0.0, 0.0, 0.0);
        let p = solver.project(&cone, &far).unwrap();
        assert!((p.distance - 1e9).abs() <= 1e-6 * 1e9);
        assert!(p.nearest.norm() <= 1e-6 * 1e9);
    }
}

#[test]
fn single_duplicate_collinear_and_coplanar_contacts() {
    let c = |x: f64, y: f64, z: f64, n: Vector3<f64>| {
        Contact::new(Vector3::new(x, y, z), n, 0.6).unwrap()
    };
    let z = Vector3::z();
    let tilted = Vector3::new(0.2, -0.1, 1.0);
    let sets: Vec<(&str, Vec<Contact>)> = vec![
        ("single", vec![c(0.1, 0.0, 0.0, z)]),
        ("single tilted", vec![c(0.1, 0.2, 0.3, tilted)]),
        ("duplicate", vec![c(0.1, 0.0, 0.0, z), c(0.1, 0.0, 0.0, z)]),
        (
            "duplicate sole",
            [
                flat_sole(0.0, 0.0, 0.31, 0.14, 0.6),
                flat_sole(0.0, 0.0, 0.31, 0.14, 0.6),
            ]
            .concat(),
        ),
        (
            "collinear",
            vec![
                c(-0.1, 0.0, 0.0, z),
                c(0.0, 0.0, 0.0, z),
                c(0.1, 0.0, 0.0, z),
            ],
        ),
        (
            "collinear mixed normals",
            vec![
                c(-0.1, 0.0, 0.0, z),
                c(0.0, 0.0, 0.0, tilted),
                c(0.1, 0.0, 0.0, z),
            ],
        ),
        (
            "coplanar grid",
            (0..9)
                .map(|k| c(0.1 * (k % 3) as f64, 0.05 * (k / 3) as f64, 0.0, z))
                .collect(),
        ),
    ];
    for (name, contacts) in &sets {
        let cone = WrenchCone::about_centroid(contacts, FrictionModel::Exact).unwrap();
        for p in probes() {
            agree(name, &cone, &p);
        }
    }
    // Duplicating contacts does not change the cone.
    let once =
        WrenchCone::about_centroid(&flat_sole(0.0, 0.0, 0.31, 0.14, 0.6), FrictionModel::Exact)
            .unwrap();
    let twice = WrenchCone::about_centroid(&sets[3].1, FrictionModel::Exact).unwrap();
    for p in probes() {
        let a = ZhengChew::default().project(&once, &p).unwrap();
        let b = ZhengChew::default().project(&twice, &p).unwrap();
        assert!((a.distance - b.distance).abs() <= 1e-9 * p.norm());
    }
}

#[test]
fn extreme_friction() {
    for mu in [1e-6, 1e3] {
        let cone =
            WrenchCone::about_centroid(&flat_sole(0.0, 0.0, 0.31, 0.14, mu), FrictionModel::Exact)
                .unwrap();
        for p in probes() {
            let a = ZhengChew::default().project(&cone, &p).unwrap();
            assert!(
                a.certify(&cone, &p).holds(1e-9),
                "μ = {mu}: {:?}",
                a.certify(&cone, &p)
            );
            if let Ok(b) = ClarabelProjector::default().project(&cone, &p) {
                assert!(
                    (a.distance - b.distance).abs() <= 1e-6 * p.norm().max(1.0),
                    "μ = {mu}: {} vs {}",
                    a.distance,
                    b.distance
                );
            }
        }
        // With μ → 0 a sideways push cannot be resisted; with μ → ∞ it always can, if pressed.
        let sideways = Wrench::new(1.0, 0.0, 1.0, 0.0, 0.0, 0.0);
        let inside = ZhengChew::default()
            .project(&cone, &sideways)
            .unwrap()
            .is_inside(&sideways);
        assert_eq!(inside, mu > 1.0, "μ = {mu}");
    }
}

#[test]
fn far_from_the_origin_the_reference_point_keeps_accuracy() {
    // The same sole and CoM at the origin and 1 km away along a diagonal.
    let sole = FlatSole::new(0.31, 0.14).unwrap();
    for offset in [Vector3::zeros(), Vector3::new(700.0, -700.0, 30.0)] {
        let pose = Isometry3::from_parts(
            Translation3::from(offset),
            nalgebra::UnitQuaternion::identity(),
        );
        let cone =
            WrenchCone::about_centroid(&sole.contacts(&pose, 0.5).unwrap(), FrictionModel::Exact)
                .unwrap();
        for (dx, stable) in [
            (0.1549, true),
            (0.1551, false),
            (0.0, true),
            (-0.1551, false),
        ] {
            let com = offset + Vector3::new(dx, 0.01, 0.8);
            let w = static_demand(75.0, &com, &cone.reference()).unwrap();
            let p = ZhengChew::default().project(&cone, &w).unwrap();
            assert_eq!(p.is_inside(&w), stable, "offset {offset:?}, dx {dx}");
            // The distance is the same as at the origin to 1e-9 relative: it is a function of
            // the CoM relative to the sole only.
            let at_origin = {
                let cone0 = WrenchCone::about_centroid(
                    &sole.contacts(&Isometry3::identity(), 0.5).unwrap(),
                    FrictionModel::Exact,
                )
                .unwrap();
                let w0 = static_demand(75.0, &(com - offset), &cone0.reference()).unwrap();
                ZhengChew::default().project(&cone0, &w0).unwrap().distance
            };
            assert!(
                (p.distance - at_origin).abs() <= 1e-9 * w.norm(),
                "{} vs {}",
                p.distance,
                at_origin
            );
        }
    }
}

#[test]
fn non_finite_input_is_a_typed_error() {
    let cone = paper_sole_cone();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let p = Wrench::new(0.0, bad, 1.0, 0.0, 0.0, 0.0);
        for solver in [
            &ZhengChew::default() as &dyn ConeProjector,
            &ClarabelProjector::default(),
            &AutoProjector::default(),
        ] {
            assert!(matches!(
                solver.project(&cone, &p),
                Err(DistanceError::NonFinite { .. })
            ));
        }
        assert!(ray_interval(&ZhengChew::default(), &cone, &p, &Wrench::repeat(1.0)).is_err());
    }
}

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![prop::num::f64::ANY, -1e3..1e3f64, Just(0.0)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]
    /// Arbitrary numbers (NaN, infinities, zeros, huge) never panic anywhere in the pipeline.
    #[test]
    fn arbitrary_input_never_panics(
        raw in prop::collection::vec((prop::array::uniform3(any_f64()), prop::array::uniform3(any_f64()), any_f64()), 0..6),
        point in prop::array::uniform6(any_f64()),
        direction in prop::array::uniform6(any_f64()),
    ) {
        let contacts: Vec<Contact> = raw.iter().filter_map(|(p, n, mu)| Contact::new(Vector3::from(*p), Vector3::from(*n), *mu).ok()).collect();
        let Ok(cone) = WrenchCone::about_centroid(&contacts, FrictionModel::Exact) else { return Ok(()); };
        let p = Wrench::from(point);
        let u = Wrench::from(direction);
        for solver in [&ZhengChew::default() as &dyn ConeProjector, &ClarabelProjector::default(), &AutoProjector::default()] {
            let _ = solver.project(&cone, &p);
            let _ = ray_interval(solver, &cone, &p, &u);
        }
    }
}
