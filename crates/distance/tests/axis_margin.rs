//! The twelve-axis margin: the same numbers as walking the twelve rays by hand, the first
//! error stops it, and a caller may answer a ray its own way.

use std::convert::Infallible;

use nalgebra::{Isometry3, Vector3};
use wrenchwalk_cone::{FlatSole, FrictionModel, Wrench, WrenchCone, static_demand};
use wrenchwalk_distance::{
    AutoProjector, DistanceError, RayInterval, ZhengChew, axis_margin, axis_margin_by, ray_interval,
};

fn cone(tilt: f64) -> WrenchCone {
    let pose = Isometry3::new(Vector3::zeros(), Vector3::new(tilt, 0.0, 0.0));
    let contacts = FlatSole::new(0.31, 0.14)
        .unwrap()
        .contacts(&pose, 0.5)
        .unwrap();
    WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap()
}

#[test]
fn the_margin_is_the_smallest_exit_of_the_axis_rays() {
    let projector = ZhengChew::default();
    for (k, (x, y, tilt)) in [(0.0, 0.0, 0.0), (0.08, -0.03, 0.1), (-0.1, 0.04, -0.25)]
        .into_iter()
        .enumerate()
    {
        let cone = cone(tilt);
        let demand = static_demand(75.0, &Vector3::new(x, y, 0.8), &cone.reference()).unwrap();
        let got = axis_margin(&projector, &cone, &demand).unwrap();
        let mut by_hand = [f64::INFINITY; 2];
        for axis in 0..6 {
            for sign in [1.0, -1.0] {
                let mut e = Wrench::zeros();
                e[axis] = sign;
                let room = match ray_interval(&projector, &cone, &demand, &e).unwrap() {
                    RayInterval::Bounded { max, .. } => max,
                    RayInterval::Unbounded { .. } => f64::INFINITY,
                    RayInterval::Empty { .. } => 0.0,
                };
                by_hand[axis / 3] = by_hand[axis / 3].min(room);
            }
        }
        assert_eq!(
            (got.force.to_bits(), got.moment.to_bits()),
            (by_hand[0].to_bits(), by_hand[1].to_bits()),
            "case {k}: {got:?} vs {by_hand:?}"
        );
        assert!(got.force > 0.0 && got.moment > 0.0, "case {k}: {got:?}");
        assert_eq!(got.min(), got.force.min(got.moment));
    }
}

#[test]
fn a_caller_answers_each_ray_and_the_first_error_stops() {
    let mut asked = Vec::new();
    let margin = axis_margin_by(|e| {
        asked.push(*e);
        Ok::<f64, DistanceError>(if e[3] < 0.0 { 2.0 } else { 5.0 })
    })
    .unwrap();
    assert_eq!((margin.force, margin.moment), (5.0, 2.0));
    assert_eq!(asked.len(), 12);
    // +x, −x, +y, … of force first, then of moment.
    assert_eq!(asked[1], -Wrench::x());
    assert_eq!(asked[6][3], 1.0);
    let mut calls = 0;
    let stopped = axis_margin_by(|_| {
        calls += 1;
        if calls == 3 {
            Err(DistanceError::ZeroDirection)
        } else {
            Ok(1.0)
        }
    });
    assert!(stopped.is_err());
    assert_eq!(calls, 3);
}

#[test]
fn a_ray_no_solver_answers_can_be_left_out() {
    // As the auditor reads a margin: the default projector, the native one when it fails, and
    // a ray neither answers left out (infinite room) rather than an error.
    let cone = cone(0.1);
    let demand = static_demand(75.0, &Vector3::new(0.05, 0.0, 0.8), &cone.reference()).unwrap();
    let (auto, native) = (AutoProjector::default(), ZhengChew::default());
    let Ok(lenient) = axis_margin_by(|e| {
        let ray = ray_interval(&auto, &cone, &demand, e)
            .or_else(|_| ray_interval(&native, &cone, &demand, e));
        Ok::<f64, Infallible>(ray.map_or(f64::INFINITY, |r| r.room()))
    });
    let strict = axis_margin(&auto, &cone, &demand).unwrap();
    assert_eq!(lenient, strict);
    // A zero axis is not a ray: every query fails, so every ray is left out.
    let Ok(none) = axis_margin_by(|_| {
        let ray = ray_interval(&auto, &cone, &demand, &Wrench::zeros());
        Ok::<f64, Infallible>(ray.map_or(f64::INFINITY, |r| r.room()))
    });
    assert_eq!(none.min(), f64::INFINITY);
}
