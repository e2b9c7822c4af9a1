//! Must-show 3: ray intervals by the iteration of eq. (10)–(11) have their end points on the
//! boundary and agree with the two conic programs solved directly by Clarabel; unbounded and
//! empty rays are recognised, and an empty answer carries a valid separating hyperplane.

use crate::common;

use common::{SplitMix, cone_and_point, flat_sole};
use nalgebra::Vector3;
use proptest::prelude::*;
use wrenchwalk_cone::{FrictionModel, Wrench, WrenchCone, static_demand};
use wrenchwalk_distance::{
    AutoProjector, ClarabelProjector, ConeProjector, RayHint, RayInterval, RaySettings, ZhengChew,
    ray_interval, ray_interval_direct, ray_interval_hinted, ray_interval_warm, ray_interval_with,
};

/// How close to the boundary an end point is, relative to its norm, as re-measured by a cold
/// native projection. The walk itself stops within 1e-9; a cold projection of a point that
/// close to the boundary may stop on round-off, accepted when the polar violation is at most
/// `absolute_tolerance = 1e-12` relative to `‖p‖`, which bounds its distance by
/// `sqrt(2 · 1e-12) ≈ 1.4e-6` (`‖d‖² − δ² ≤ 2 ‖p‖ · 1e-12`).
const BOUNDARY: f64 = 1.5e-6;

/// Distance from `w` to the cone, relative to `‖w‖`.
fn rel_distance(cone: &WrenchCone, w: &Wrench) -> f64 {
    let p = ZhengChew::default().project(cone, w).unwrap();
    p.distance / w.norm().max(f64::MIN_POSITIVE)
}

/// As [`rel_distance`], the smaller of the native and Clarabel's: each nearest point is in the
/// cone, so either bounds the distance, and Clarabel's is not limited by the round-off that
/// can stop a cold native projection of a boundary point near `BOUNDARY`.
fn nearest_distance(cone: &WrenchCone, w: &Wrench) -> f64 {
    let clarabel = ClarabelProjector::default()
        .project(cone, w)
        .map_or(f64::INFINITY, |p| {
            p.distance / w.norm().max(f64::MIN_POSITIVE)
        });
    rel_distance(cone, w).min(clarabel)
}

/// A random ray: the origin from `cone_and_point`, the direction a random mix of a cone
/// element (so bounded and unbounded rays occur) and noise.
fn cone_and_ray() -> impl Strategy<Value = (WrenchCone, Wrench, Wrench)> {
    (
        cone_and_point(FrictionModel::Exact),
        any::<u64>(),
        -1.0..=1.0f64,
    )
        .prop_map(|((cone, origin), seed, mix)| {
            let mut rng = SplitMix(seed);
            let fr = cone.frames()[0];
            let inside = fr.wrench_of(&fr.n);
            let noise = Wrench::from_fn(|_, _| rng.uniform(-1.0, 1.0));
            let direction = mix * inside / inside.norm() + noise;
            (cone, origin, direction)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn end_points_lie_on_the_boundary((cone, w0, u) in cone_and_ray()) {
        let interval = ray_interval(&ZhengChew::default(), &cone, &w0, &u).unwrap();
        let scale = w0.norm() / u.norm();
        let eps = 1e-4 * scale.max(1e-3);
        match interval {
            RayInterval::Empty { separator } => {
                prop_assert!(cone.is_in_polar(&separator, 1e-9));
                prop_assert!(separator.dot(&w0) > 0.0);
                prop_assert!(separator.dot(&u) >= -1e-12 * separator.norm() * u.norm());
            }
            RayInterval::Bounded { min, max } => {
                prop_assert!(0.0 <= min && min <= max);
                for lambda in [min, max] {
                    let r = rel_distance(&cone, &(w0 + lambda * u));
                    prop_assert!(r <= BOUNDARY, "{r:e} at {lambda} of [{min}, {max}]");
                }
                if min > eps {
                    prop_assert!(rel_distance(&cone, &(w0 + (min - eps) * u)) > 0.0);
                }
                prop_assert!(rel_distance(&cone, &(w0 + (max + eps) * u)) > 0.0);
                if max - min > 2.0 * eps {
                    prop_assert!(rel_distance(&cone, &(w0 + 0.5 * (min + max) * u)) <= BOUNDARY);
                }
            }
            RayInterval::Unbounded { min } => {
                prop_assert!(rel_distance(&cone, &(w0 + min * u)) <= BOUNDARY);
                prop_assert!(rel_distance(&cone, &u) <= BOUNDARY);
                prop_assert!(rel_distance(&cone, &(w0 + (min + 1e3 * scale.max(1.0)) * u)) <= BOUNDARY);
            }
        }
    }

    #[test]
    fn agrees_with_direct_conic_programs((cone, w0, u) in cone_and_ray()) {
        let native = ray_interval(&ZhengChew::default(), &cone, &w0, &u).unwrap();
        // The oracle answers only when Clarabel reports Solved or a certificate (not "Almost").
        let direct = ray_interval_direct(&cone, &w0, &u);
        prop_assume!(direct.is_ok());
        let direct = direct.unwrap();
        let scale = (w0.norm() / u.norm()).max(1e-9);
        // Where the ray grazes the cone the classification is ill-posed: skip cases whose
        // answers sit within Clarabel's accuracy of the other class.
        let graze = |lambda: f64| rel_distance(&cone, &(w0 + lambda * u));
        match (native, direct) {
            (RayInterval::Empty { .. }, RayInterval::Empty { .. }) => {}
            // Both find boundary crossings: the direct end points lie on the boundary to
            // Clarabel's accuracy as measured by the native solver. (That the native interval
            // is the right one, the other property test shows independently.) λ agrees where the
            // ray crosses the boundary steeply; where it grazes, λ is ill-conditioned for both.
            (RayInterval::Bounded { min: a, max: b }, RayInterval::Bounded { min: c, max: d }) => {
                for (mine, theirs) in [(a, c), (b, d)] {
                    prop_assert!(rel_distance(&cone, &(w0 + theirs * u)) <= 1e-6, "direct {theirs} vs native {mine}");
                }
                let slack = 1e-9 * scale.max(b);
                prop_assert!(b >= c - slack && d >= a - slack, "intervals [{a}, {b}] and [{c}, {d}] overlap");
            }
            (RayInterval::Unbounded { min: a }, RayInterval::Unbounded { min: c }) => {
                prop_assert!(rel_distance(&cone, &(w0 + c * u)) <= 1e-6, "direct {c} vs native {a}");
            }
            (RayInterval::Empty { .. }, RayInterval::Bounded { min, max }) => {
                prop_assume!(max - min < 1e-6 * scale && graze(min) < 1e-6);
            }
            (RayInterval::Bounded { min, max }, RayInterval::Empty { .. }) => {
                prop_assume!(max - min < 1e-6 * scale);
            }
            (RayInterval::Bounded { .. }, RayInterval::Unbounded { .. })
            | (RayInterval::Unbounded { .. }, RayInterval::Bounded { .. }) => {
                prop_assume!(rel_distance(&cone, &u) < 1e-6);
            }
            (a, b) => prop_assert!(false, "native {a:?} vs direct {b:?}"),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]
    /// A hint of λmax, right or wrong, changes no answer: the hinted exit point is on the
    /// boundary and just beyond it is outside, like the plain one.
    #[test]
    fn hints_change_no_answer((cone, w0, u) in cone_and_ray(), factor in prop_oneof![Just(0.0), 0.0..3.0f64, Just(1e6)]) {
        let solver = ZhengChew::default();
        let plain = ray_interval(&solver, &cone, &w0, &u).unwrap();
        let hint = plain.max().filter(|m| m.is_finite()).map(|m| m * factor).unwrap_or(factor);
        let hinted = ray_interval_hinted(&solver, &cone, &w0, &u, &RaySettings::default(), Some(hint)).unwrap();
        match (plain, hinted) {
            (RayInterval::Bounded { min: a, max: b }, RayInterval::Bounded { min: c, max: d }) => {
                prop_assert_eq!(a, c);
                let scale = w0.norm() / u.norm();
                prop_assert!(rel_distance(&cone, &(w0 + d * u)) <= BOUNDARY, "hinted exit {d} vs {b}");
                prop_assert!(rel_distance(&cone, &(w0 + (d + 1e-4 * scale.max(d)) * u)) > 0.0);
            }
            (a, b) => prop_assert_eq!(a.is_empty(), b.is_empty(), "{:?} vs {:?}", a, b),
        }
    }
}

/// The walk finished by Newton (see `RaySettings::newton`): the default.
fn with_newton() -> RaySettings {
    RaySettings::default()
}

/// The plain walk, without Newton's finish.
fn walk_only() -> RaySettings {
    RaySettings {
        newton: false,
        ..RaySettings::default()
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    /// Warm starts carried along a sequence of nearby rays (a CoM transfer's time steps), with
    /// the hint the last answer leaves (and so Newton's continuation of the last exit, and its
    /// finish of the exit walk), change no answer: the entry is the plain walk's, just inside
    /// the exit is in the cone and just beyond it is outside, and where the ray crosses the
    /// boundary steeply the exit is the direct conic programs'.
    #[test]
    fn warm_sequences_change_no_answer(
        (cone, w0, u) in cone_and_ray(),
        drift in proptest::array::uniform6(-0.02f64..0.02),
    ) {
        let solver = ZhengChew::default();
        let mut hint = RayHint::default();
        let step = Wrench::from_row_slice(&drift) * w0.norm();
        for i in 0..6 {
            let origin = w0 + f64::from(i) * step;
            let warm = ray_interval_warm(&solver, &cone, &origin, &u, &with_newton(), &mut hint).unwrap();
            let walked = ray_interval_with(&solver, &cone, &origin, &u, &walk_only()).unwrap();
            let scale = origin.norm() / u.norm();
            match (walked, warm) {
                (RayInterval::Bounded { min: a, max: b }, RayInterval::Bounded { min: c, max: d }) => {
                    prop_assert!((a - c).abs() <= 1e-6 * scale.max(a), "entry {c} vs {a}");
                    prop_assert_eq!(hint.max, Some(d));
                    // Projecting the exit point itself measures its distance only to about
                    // `BOUNDARY` (the square root of a projection's accuracy): a point just
                    // inside and one just beyond are measured instead.
                    let inside = origin + (d - 1e-6 * scale.max(d)).max(c) * u;
                    prop_assert!(nearest_distance(&cone, &inside) <= BOUNDARY, "exit {d} vs {b}");
                    prop_assert!(rel_distance(&cone, &(origin + (d + 1e-4 * scale.max(d)) * u)) > 0.0);
                    // Where a thousandth further out the distance to the cone is at least a
                    // hundredth of that step, a point within the tolerance of the boundary fixes
                    // λ to about 1e-8 (Clarabel's to about 1e-6). Where the ray grazes the cone λ
                    // is ill-conditioned for any method. (The plain walk may stop short by a few
                    // 1e-6, inside the cone: it is not the oracle.)
                    let further = 1e-3 * scale.max(d);
                    let beyond = origin + (d + further) * u;
                    if rel_distance(&cone, &beyond) * beyond.norm() >= 1e-2 * further * u.norm()
                        && let Ok(RayInterval::Bounded { max, .. }) = ray_interval_direct(&cone, &origin, &u)
                    {
                        prop_assert!((max - d).abs() <= 1e-6 * scale.max(d), "exit {d} vs the direct programs' {max} (the walk's {b})");
                    }
                }
                (a, b) => prop_assert_eq!(a.is_empty(), b.is_empty(), "{:?} vs {:?}", a, b),
            }
        }
    }
}

#[test]
fn clarabel_backed_iteration_agrees_with_native() {
    let contacts = flat_sole(0.0, 0.0, 0.31, 0.14, 0.5);
    let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap();
    let w0 = static_demand(75.0, &Vector3::new(0.02, 0.01, 0.8), &cone.reference()).unwrap();
    let u = Wrench::new(75.0, 0.0, 0.0, 0.0, 75.0 * 0.8, 0.0);
    let a = ray_interval(&ZhengChew::default(), &cone, &w0, &u).unwrap();
    let b = ray_interval(&ClarabelProjector::default(), &cone, &w0, &u).unwrap();
    let c = ray_interval(&AutoProjector::default(), &cone, &w0, &u).unwrap();
    let (a, b, c) = (a.max().unwrap(), b.max().unwrap(), c.max().unwrap());
    // The Clarabel-backed walk stops once within Clarabel's accuracy (1e-6 relative) of the
    // cone, approaching from outside: its exit point is an upper bound, on the boundary to
    // that accuracy.
    // The ZMP bound g (x_com − x_back) / h for this ray.
    assert!((a - 9.81 * (0.02 + 0.155) / 0.8).abs() < 1e-9, "{a}");
    // Walking on a 1e-6-accurate projector gives the exit point to about 1e-3 here, where the
    // ray meets the boundary at a shallow angle; it stays on the boundary to that accuracy.
    assert!((a - b).abs() <= 1e-3 * a, "{a} vs {b}");
    assert!(rel_distance(&cone, &(w0 + b * u)) <= 1e-6);
    assert_eq!(a, c, "auto answers natively");
}

#[test]
fn unbounded_and_empty_are_recognised() {
    let contacts = flat_sole(0.0, 0.0, 0.31, 0.14, 0.5);
    let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap();
    let weight = static_demand(75.0, &Vector3::new(0.0, 0.0, 0.8), &cone.reference()).unwrap();
    let solver = ZhengChew::default();
    // Pushing down harder is always possible: unbounded, from 0.
    let up = Wrench::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
    assert_eq!(
        ray_interval(&solver, &cone, &weight, &up).unwrap(),
        RayInterval::Unbounded { min: 0.0 }
    );
    // Pulling the robot up from below the ground: never feasible.
    let pull = Wrench::new(0.0, 0.0, -1.0, 0.0, 0.0, 0.0);
    let interval = ray_interval(&solver, &cone, &pull, &pull).unwrap();
    assert!(interval.is_empty());
    assert!(ray_interval_direct(&cone, &pull, &pull).unwrap().is_empty());
    // Entering late: from a pure pull, add weight until the contacts can carry the result.
    let interval = ray_interval(&solver, &cone, &(-weight), &weight).unwrap();
    let direct = ray_interval_direct(&cone, &(-weight), &weight).unwrap();
    assert!((interval.min().unwrap() - 1.0).abs() < 1e-9);
    assert!((direct.min().unwrap() - 1.0).abs() < 1e-6);
    assert_eq!(interval.max(), Some(f64::INFINITY));
}

#[test]
fn invalid_rays_are_errors() {
    let contacts = flat_sole(0.0, 0.0, 0.31, 0.14, 0.5);
    let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap();
    let w = Wrench::repeat(1.0);
    let solver = ZhengChew::default();
    assert!(ray_interval(&solver, &cone, &w, &Wrench::zeros()).is_err());
    assert!(ray_interval(&solver, &cone, &Wrench::repeat(f64::NAN), &w).is_err());
    assert!(ray_interval(&solver, &cone, &w, &Wrench::repeat(f64::INFINITY)).is_err());
    assert!(ray_interval_direct(&cone, &w, &Wrench::zeros()).is_err());
}
