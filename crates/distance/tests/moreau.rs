//! Must-show 1 and 2: the Moreau certificate of both solvers on random cones, and agreement of
//! the native solver with Clarabel, for exact cones and pyramids.

use crate::common;

use common::cone_and_point;
use proptest::prelude::*;
use wrenchwalk_cone::FrictionModel;
use wrenchwalk_distance::{
    AutoProjector, ClarabelProjector, ConeProjector, DistanceError, SolverKind, ZhengChew,
};

/// Certificate tolerance of the native solver (scale-free, see `MoreauCheck`).
const NATIVE_TOL: f64 = 1e-9;
/// Certificate tolerance of Clarabel's interior-point answers.
const CLARABEL_TOL: f64 = 1e-6;

fn agreement_bound(p: &wrenchwalk_cone::Wrench) -> f64 {
    1e-6 * p.norm().max(1.0)
}

macro_rules! moreau_and_agreement {
    ($name:ident, $model:expr) => {
        proptest! {
            #![proptest_config(ProptestConfig::with_cases(256))]
            #[test]
            fn $name((cone, p) in cone_and_point($model)) {
                let native = ZhengChew::default().project(&cone, &p).expect("native converges");
                let check = native.certify(&cone, &p);
                prop_assert!(check.holds(NATIVE_TOL), "native certificate {check:?}");
                prop_assert!((native.distance - (p - native.nearest).norm()).abs() <= 1e-12 * p.norm().max(1.0));

                // Clarabel stops short of `Solved` on a small fraction of points near the boundary;
                // such an answer is no reference, and proptest fails if that is not rare.
                let reference = ClarabelProjector::default().project(&cone, &p);
                prop_assume!(!matches!(reference, Err(DistanceError::ClarabelStatus { .. })));
                let reference = reference.expect("Clarabel accepts the problem");
                let check = reference.certify(&cone, &p);
                prop_assert!(check.holds(CLARABEL_TOL), "Clarabel certificate {check:?}");

                prop_assert!(
                    (native.distance - reference.distance).abs() <= agreement_bound(&p),
                    "native {} vs Clarabel {}", native.distance, reference.distance
                );
            }
        }
    };
}

moreau_and_agreement!(exact_cones, FrictionModel::Exact);
moreau_and_agreement!(inscribed_pyramids, FrictionModel::inscribed(4));
moreau_and_agreement!(circumscribed_pyramids, FrictionModel::circumscribed(8));

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]
    /// The default projector answers natively on ordinary input, and its answer is certified.
    #[test]
    fn auto_prefers_native((cone, p) in cone_and_point(FrictionModel::Exact)) {
        let answer = AutoProjector::default().project(&cone, &p).unwrap();
        prop_assert_eq!(answer.solver, SolverKind::Native);
        prop_assert!(answer.certify(&cone, &p).holds(NATIVE_TOL));
    }

    /// A warm start changes the iterations, never the answer.
    #[test]
    fn warm_start_gives_the_same_answer((cone, p) in cone_and_point(FrictionModel::Exact)) {
        let solver = ZhengChew::default();
        let mut warm = wrenchwalk_distance::WarmStart::new();
        let cold = solver.project_warm(&cone, &p, &mut warm).unwrap();
        let p2 = p * 1.01 + wrenchwalk_cone::Wrench::repeat(1e-3);
        let warmed = solver.project_warm(&cone, &p2, &mut warm).unwrap();
        let again = solver.project(&cone, &p2).unwrap();
        prop_assert!(warmed.certify(&cone, &p2).holds(NATIVE_TOL));
        prop_assert!((warmed.distance - again.distance).abs() <= 1e-9 * p2.norm().max(1.0));
        prop_assert!(cold.distance.is_finite());
    }

    /// Membership along a walk of nearby points, each test warm-started from the last (the
    /// previous answer's six generators prove a point inside at once where they can): the
    /// same verdicts as cold tests, and certified answers.
    #[test]
    fn warm_membership_along_a_walk(
        (cone, p) in cone_and_point(FrictionModel::Exact),
        steps in proptest::collection::vec(proptest::array::uniform6(-1.0f64..1.0), 1..12),
        size in 1e-4f64..0.2,
    ) {
        let solver = ZhengChew::default();
        let mut warm = wrenchwalk_distance::WarmStart::new();
        let mut point = p;
        for step in steps {
            let answer = solver.project_warm(&cone, &point, &mut warm).unwrap();
            prop_assert!(answer.certify(&cone, &point).holds(NATIVE_TOL));
            let cold = solver.project(&cone, &point).unwrap();
            prop_assert_eq!(answer.is_inside(&point), cold.is_inside(&point));
            point += size * point.norm() * wrenchwalk_cone::Wrench::from_row_slice(&step);
        }
    }
}

/// The weight over a sole's centre, tested again after a small change: the warm start's six
/// generators hold the new point and answer without a single iteration.
#[test]
fn a_warm_start_proves_a_nearby_inside_point_without_iterating()
-> Result<(), Box<dyn std::error::Error>> {
    use nalgebra::{Isometry3, Vector3};
    use wrenchwalk_cone::{FlatSole, WrenchCone, static_demand};
    let contacts = FlatSole::new(0.31, 0.14)?.contacts(&Isometry3::identity(), 0.5)?;
    let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact)?;
    let solver = ZhengChew::default();
    let mut warm = wrenchwalk_distance::WarmStart::new();
    let weight = static_demand(75.0, &Vector3::new(0.0, 0.0, 0.8), &cone.reference())?;
    let first = solver.project_warm(&cone, &weight, &mut warm)?;
    assert!(first.is_inside(&weight) && first.iterations > 0);
    assert_eq!(warm.len(), 6);
    let moved = static_demand(75.0, &Vector3::new(0.003, -0.002, 0.8), &cone.reference())?;
    let again = solver.project_warm(&cone, &moved, &mut warm)?;
    assert!(again.is_inside(&moved));
    assert_eq!(again.iterations, 0);
    assert!(again.certify(&cone, &moved).holds(NATIVE_TOL));
    Ok(())
}
