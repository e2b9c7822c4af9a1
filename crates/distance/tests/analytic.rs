//! Must-show 4: analytic cases with known answers.
//! (a) one flat sole on flat ground: statically stable exactly when the CoM is above the sole;
//! (b) the sole on a slope: above its horizontal projection when the slope is below the
//!     friction angle, never above it;
//! (c) two soles on flat ground, horizontal acceleration along x: the largest feasible
//!     acceleration from the ray interval equals the ZMP (cart-table) bound
//!     `min(μ g, g (x_com − x_back) / h)`.

use crate::common;

use common::flat_sole;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use wrenchwalk_cone::{
    Contact, FlatSole, FrictionModel, WrenchCone, is_statically_stable, linear_inertia_wrench,
    static_demand,
};
use wrenchwalk_distance::{ClarabelProjector, ConeProjector, RayInterval, ZhengChew, ray_interval};

const M: f64 = 75.0;
const G: f64 = 9.81;

fn sole_cone(pose: &Isometry3<f64>, mu: f64) -> WrenchCone {
    let contacts = FlatSole::new(0.31, 0.14)
        .unwrap()
        .contacts(pose, mu)
        .unwrap();
    WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// (a) A sole at a random place and yaw on flat ground; the CoM at a random point at
    /// least 1 mm inside or outside the sole's rectangle.
    #[test]
    fn flat_sole_stable_iff_com_above_sole(
        x in -2.0..2.0f64, y in -2.0..2.0f64, yaw in -3.2..3.2f64,
        u in -0.3..0.3f64, v in -0.2..0.2f64, h in 0.3..1.2f64,
    ) {
        let pose = Isometry3::from_parts(Translation3::new(x, y, 0.0), UnitQuaternion::from_euler_angles(0.0, 0.0, yaw));
        let inside = u.abs() < 0.155 && v.abs() < 0.07;
        let margin = (u.abs() - 0.155).abs().min((v.abs() - 0.07).abs());
        prop_assume!(margin > 1e-3 || (inside && u.abs() < 0.154 && v.abs() < 0.069));
        let com = pose.transform_point(&nalgebra::Point3::new(u, v, h)).coords;
        let cone = sole_cone(&pose, 0.5);
        prop_assert_eq!(is_statically_stable(&cone, M, &com, &ZhengChew::default()).unwrap(), inside);
        prop_assert_eq!(is_statically_stable(&cone, M, &com, &ClarabelProjector::default()).unwrap(), inside);
    }

    /// (b) The sole pitched or rolled by α on a slope, the CoM anywhere above or below it.
    #[test]
    fn sloped_sole_stable_iff_below_friction_angle_and_above_projection(
        alpha_deg in 1.0..40.0f64, about_x in any::<bool>(), yaw in -3.2..3.2f64,
        u in -0.3..0.3f64, v in -0.2..0.2f64, h in 0.3..1.2f64,
    ) {
        let mu: f64 = 0.5;
        let alpha = alpha_deg.to_radians();
        let friction_angle = mu.atan();
        prop_assume!((alpha - friction_angle).abs() > 1e-3);
        let tilt = if about_x {
            UnitQuaternion::from_euler_angles(alpha, 0.0, 0.0)
        } else {
            UnitQuaternion::from_euler_angles(0.0, alpha, 0.0)
        };
        let pose = Isometry3::from_parts(Translation3::new(0.4, -0.3, 0.2), UnitQuaternion::from_euler_angles(0.0, 0.0, yaw) * tilt);
        // The CoM straight above the point (u, v) of the sole plane.
        let on_sole = pose.transform_point(&nalgebra::Point3::new(u, v, 0.0)).coords;
        let com = on_sole + Vector3::new(0.0, 0.0, h);
        let in_projection = u.abs() < 0.155 && v.abs() < 0.07;
        let margin = (u.abs() - 0.155).abs().min((v.abs() - 0.07).abs());
        prop_assume!(margin > 1e-3);
        let expected = in_projection && alpha < friction_angle;
        let cone = sole_cone(&pose, mu);
        prop_assert_eq!(is_statically_stable(&cone, M, &com, &ZhengChew::default()).unwrap(), expected);
    }
}

/// The rear and front boundaries of the convex hull of `points` at `y` on the ground plane:
/// the smallest and largest x over all chords between two points that straddle `y`.
fn hull_edges(points: &[Vector3<f64>], y: f64) -> (f64, f64) {
    let (mut back, mut front) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in points {
        for q in points {
            if p.y <= y && y <= q.y {
                let x = if q.y == p.y {
                    p.x
                } else {
                    p.x + (q.x - p.x) * (y - p.y) / (q.y - p.y)
                };
                back = back.min(x);
                front = front.max(x);
            }
        }
    }
    (back, front)
}

/// `[λmin, λmax]` of forward CoM acceleration from the ray interval.
fn forward_acceleration(contacts: &[Contact], com: Vector3<f64>) -> (f64, f64) {
    let cone = WrenchCone::about_centroid(contacts, FrictionModel::Exact).unwrap();
    let c = cone.reference();
    let origin = static_demand(M, &com, &c).unwrap();
    let direction = linear_inertia_wrench(M, &com, &Vector3::x(), &c).unwrap();
    match ray_interval(&ZhengChew::default(), &cone, &origin, &direction).unwrap() {
        RayInterval::Bounded { min, max } => (min, max),
        other => panic!("expected a bounded interval, got {other:?}"),
    }
}

/// Two 0.31 m x 0.14 m soles side by side, 0.2 m apart, on flat ground, μ = 0.5.
fn feet_side_by_side() -> Vec<Contact> {
    [
        flat_sole(0.0, 0.1, 0.31, 0.14, 0.5),
        flat_sole(0.0, -0.1, 0.31, 0.14, 0.5),
    ]
    .concat()
}

#[test]
fn double_support_acceleration_equals_zmp_bound() {
    let side_by_side = feet_side_by_side();
    let staggered: Vec<Contact> = [
        flat_sole(0.15, 0.1, 0.31, 0.14, 0.5),
        flat_sole(0.0, -0.1, 0.31, 0.14, 0.5),
    ]
    .concat();
    let low_friction: Vec<Contact> = [
        flat_sole(0.15, 0.1, 0.31, 0.14, 0.3),
        flat_sole(0.0, -0.1, 0.31, 0.14, 0.3),
    ]
    .concat();
    let mut zmp_limited = 0;
    let mut friction_limited = 0;
    for (contacts, mu) in [
        (&side_by_side, 0.5),
        (&staggered, 0.5),
        (&low_friction, 0.3),
    ] {
        let points: Vec<Vector3<f64>> = contacts.iter().map(|c| c.position()).collect();
        for &(x, y) in &[
            (0.0, 0.0),
            (0.05, 0.05),
            (-0.05, -0.1),
            (0.1, 0.1),
            (0.25, 0.12),
            (0.12, -0.05),
            (0.2, -0.1),
        ] {
            for h in [0.6, 0.72, 0.84] {
                let com = Vector3::new(x, y, h);
                let (x_back, x_front) = hull_edges(&points, y);
                if !x_back.is_finite() || x <= x_back + 1e-3 {
                    continue;
                }
                // The ZMP x_com − (h/g) a must stay in [x_back, x_front]; friction caps a at μg.
                let upper = (G * (x - x_back) / h).min(mu * G);
                let lower = (G * (x - x_front) / h).max(0.0);
                if lower > upper {
                    continue;
                }
                if G * (x - x_back) / h < mu * G {
                    zmp_limited += 1
                } else {
                    friction_limited += 1
                }
                let (min, max) = forward_acceleration(contacts, com);
                assert!(
                    (max - upper).abs() <= 1e-7 * upper,
                    "com {com:?}: λmax {max}, bound {upper}"
                );
                assert!(
                    (min - lower).abs() <= 1e-7 * upper,
                    "com {com:?}: λmin {min}, bound {lower}"
                );
            }
        }
    }
    // Both regimes were exercised.
    assert!(
        zmp_limited > 10 && friction_limited > 3,
        "{zmp_limited} ZMP-limited, {friction_limited} friction-limited"
    );
}

#[test]
fn clarabel_agrees_on_the_zmp_case() {
    let contacts = feet_side_by_side();
    let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap();
    let com = Vector3::new(0.05, 0.0, 0.8);
    let c = cone.reference();
    let origin = static_demand(M, &com, &c).unwrap();
    let direction = linear_inertia_wrench(M, &com, &Vector3::x(), &c).unwrap();
    let direct = wrenchwalk_distance::ray_interval_direct(&cone, &origin, &direction).unwrap();
    let expected = G * (0.05 + 0.155) / 0.8;
    assert!((direct.max().unwrap() - expected).abs() <= 1e-6 * expected);
    // And the projection of a demand just past the bound is just outside.
    let past = origin + 1.001 * expected * direction;
    let p = ClarabelProjector::default().project(&cone, &past).unwrap();
    assert!(!p.is_inside(&past));
}
