//! Leg IK: round trips over reachable sole poses, closed form against damped least squares,
//! and the typed errors for poses out of reach or past the joint limits.

use crate::common;

use nalgebra::{DVector, Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use wrenchwalk_kinematics::{
    ClosedForm, DampedLeastSquares, IkMethod, KinematicsError, LegIk, Robot,
};

fn bent_seed(r: &Robot) -> DVector<f64> {
    let mut q = r.zero_configuration();
    for n in ["l_knee_pitch", "r_knee_pitch"] {
        q[r.dof_index(n).unwrap()] = 0.8;
    }
    q
}

#[test]
fn both_fixture_legs_have_the_closed_form_structure() {
    let r = common::paper_robot();
    let legs = r.default_legs().unwrap();
    assert_eq!(legs[0].name(), "left");
    assert_eq!(
        legs[0].free_joint_names(&r),
        [
            "l_hip_yaw",
            "l_hip_roll",
            "l_hip_pitch",
            "l_knee_pitch",
            "l_ankle_pitch",
            "l_ankle_roll"
        ]
    );
    for leg in &legs {
        assert!(leg.has_closed_form(&r, &r.zero_configuration()));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// FK(IK(pose)) = pose to 1e-9 m and 1e-9 rad, by the closed form; damped least squares
    /// from the same seed finds the same joint angles. At the edge of the sampled range a
    /// target can need an angle just past a limit (an ankle pitched beyond −1.5 rad): then
    /// both methods refuse it, naming a joint limit.
    #[test]
    fn round_trip_and_agreement(
        pelvis in common::pelvis_pose(),
        left in common::sole_target(1.0),
        right in common::sole_target(-1.0),
    ) {
        let r = common::paper_robot();
        let legs = r.default_legs().unwrap();
        for (leg, local) in legs.iter().zip([left, right]) {
            let sole = pelvis * local;
            let mut q = bent_seed(&r);
            let report = match leg.solve(&r, &pelvis, &sole, &mut q) {
                Err(e @ KinematicsError::JointLimit { .. }) => {
                    let mut q_dls = bent_seed(&r);
                    let dls = DampedLeastSquares::default().solve(&r, leg, &pelvis, &sole, &mut q_dls);
                    prop_assert!(
                        matches!(dls, Err(KinematicsError::JointLimit { .. })),
                        "closed form: {e}; damped least squares: {dls:?}"
                    );
                    continue;
                }
                other => other.unwrap(),
            };
            prop_assert_eq!(report.method, IkMethod::ClosedForm);
            let (dp, dr) = common::pose_gap(&leg.sole_pose(&r, &pelvis, &q).unwrap(), &sole);
            prop_assert!(dp < 1e-9 && dr < 1e-9, "closed form: {dp:e} m, {dr:e} rad");
            // Within limits.
            let outside = common::joint_outside_limits(&r, leg, &q, 1e-12);
            prop_assert!(outside.is_none(), "{outside:?}");
            let mut q_dls = bent_seed(&r);
            let rep = DampedLeastSquares::default().solve(&r, leg, &pelvis, &sole, &mut q_dls).unwrap();
            prop_assert_eq!(rep.method, IkMethod::DampedLeastSquares);
            let (dp, dr) = common::pose_gap(&leg.sole_pose(&r, &pelvis, &q_dls).unwrap(), &sole);
            prop_assert!(dp < 1e-9 && dr < 1e-9, "dls: {dp:e} m, {dr:e} rad");
            for d in leg.free_dofs(&r) {
                prop_assert!((q[d] - q_dls[d]).abs() < 1e-8, "joint {d}: {} vs {}", q[d], q_dls[d]);
            }
        }
    }

    /// From any joint angles within limits: the pose they reach is solved back, whatever the
    /// seed, and the solution reproduces the pose.
    #[test]
    fn joint_space_round_trip(
        f in prop::collection::vec(0.02..0.98f64, 30),
        seed in prop::collection::vec(0.0..1.0f64, 30),
    ) {
        let r = common::paper_robot();
        let q_true = common::config_from_fractions(&r, &f);
        let pelvis = common::pose(0.2, 0.1, 0.9, 0.1, -0.05, 0.3);
        for leg in &r.default_legs().unwrap() {
            let sole = leg.sole_pose(&r, &pelvis, &q_true).unwrap();
            let mut q = common::config_from_fractions(&r, &seed);
            ClosedForm.solve(&r, leg, &pelvis, &sole, &mut q).unwrap();
            let (dp, dr) = common::pose_gap(&leg.sole_pose(&r, &pelvis, &q).unwrap(), &sole);
            prop_assert!(dp < 1e-9 && dr < 1e-9, "{dp:e} m, {dr:e} rad");
        }
    }

    /// Any target, even absurd ones, gives a solution that reproduces it or a typed error.
    #[test]
    fn arbitrary_targets_never_panic(
        t in prop::array::uniform3(-2.0..2.0f64),
        rpy in prop::array::uniform3(-4.0..4.0f64),
        f in prop::collection::vec(0.0..1.0f64, 30),
    ) {
        let r = common::paper_robot();
        let pelvis = common::standing_root();
        let sole = common::pose(t[0], t[1], t[2], rpy[0], rpy[1], rpy[2]);
        for leg in &r.default_legs().unwrap() {
            for dls in [false, true] {
                let mut q = common::config_from_fractions(&r, &f);
                let res = if dls {
                    DampedLeastSquares::default().solve(&r, leg, &pelvis, &sole, &mut q)
                } else {
                    ClosedForm.solve(&r, leg, &pelvis, &sole, &mut q)
                };
                match res {
                    Ok(_) => {
                        let (dp, dr) = common::pose_gap(&leg.sole_pose(&r, &pelvis, &q).unwrap(), &sole);
                        prop_assert!(dp < 1e-9 && dr < 1e-9);
                    }
                    Err(KinematicsError::OutOfReach { .. } | KinematicsError::JointLimit { .. }) => {}
                    Err(e) => prop_assert!(false, "unexpected error {e}"),
                }
            }
        }
    }
}

#[test]
fn out_of_reach_names_the_leg_and_the_knee() {
    let r = common::paper_robot();
    let [left, _] = r.default_legs().unwrap();
    let pelvis = common::standing_root();
    // One metre below the hip: the straight leg is 0.42 + 0.42 + 0.11 = 0.95 m long.
    let sole = Isometry3::translation(0.0, 0.09, -1.0);
    let mut q = bent_seed(&r);
    let before = q.clone();
    match left.solve(&r, &pelvis, &sole, &mut q) {
        Err(KinematicsError::OutOfReach { leg, joint, .. }) => {
            assert_eq!(leg, "left");
            assert_eq!(joint, "l_knee_pitch");
        }
        other => panic!("expected OutOfReach, got {other:?}"),
    }
    assert_eq!(q, before, "q is unchanged on error");
    match DampedLeastSquares::default().solve(&r, &left, &pelvis, &sole, &mut q) {
        Err(KinematicsError::OutOfReach { leg, joint, .. }) => {
            assert_eq!(leg, "left");
            assert_eq!(joint, "l_knee_pitch");
        }
        other => panic!("expected OutOfReach, got {other:?}"),
    }
}

#[test]
fn past_the_limits_names_the_joint() {
    let r = common::paper_robot();
    let [_, right] = r.default_legs().unwrap();
    let pelvis = common::standing_root();
    // The sole turned 1.4 rad about z: the hip yaw joint stops at 1.0 rad.
    let sole = Isometry3::from_parts(
        Translation3::new(0.0, -0.09, 0.1),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1.4),
    );
    for solver in [&ClosedForm as &dyn LegIk, &DampedLeastSquares::default()] {
        let mut q = bent_seed(&r);
        match solver.solve(&r, &right, &pelvis, &sole, &mut q) {
            Err(KinematicsError::JointLimit {
                leg,
                joint,
                value,
                upper,
                ..
            }) => {
                assert_eq!(leg, "right");
                assert_eq!(joint, "r_hip_yaw");
                assert!((value - 1.4).abs() < 1e-9, "{value}");
                assert_eq!(upper, 1.0);
            }
            other => panic!("expected JointLimit, got {other:?}"),
        }
    }
}

#[test]
fn non_finite_targets_are_errors() {
    let r = common::paper_robot();
    let [left, _] = r.default_legs().unwrap();
    let mut q = r.zero_configuration();
    let mut sole = Isometry3::translation(0.0, 0.09, -0.7);
    sole.translation.vector.x = f64::NAN;
    assert!(matches!(
        left.solve(&r, &common::standing_root(), &sole, &mut q),
        Err(KinematicsError::NonFiniteInput { .. })
    ));
    let mut bad_q = r.zero_configuration();
    bad_q[3] = f64::INFINITY;
    let sole = Isometry3::translation(0.0, 0.09, -0.7);
    assert!(
        left.solve(&r, &common::standing_root(), &sole, &mut bad_q)
            .is_err()
    );
}

/// The fixture's whole-body CoM standing upright, in the pelvis frame: 0.84 m high with the
/// hip joints at 0.95 m. A pattern generator carries the CoM fixed there.
const COM_IN_PELVIS_Z: f64 = 0.84 - 0.95;

/// A 0.45 m step at CoM height `com_h` (carried in the pelvis frame, so the level pelvis is
/// `com_h + 0.11` above the rear sole), feet 0.2 m apart, the rear sole flat and the front
/// sole 0.225 m ahead of the pelvis, `rise` higher, pitched `slope` (positive: toes up).
fn step_soles(
    com_h: f64,
    rise: f64,
    slope: f64,
    left_ahead: bool,
) -> (Isometry3<f64>, Isometry3<f64>, Isometry3<f64>) {
    let pelvis = Isometry3::translation(0.0, 0.0, com_h - COM_IN_PELVIS_Z);
    let (yf, yr) = if left_ahead { (0.1, -0.1) } else { (-0.1, 0.1) };
    let front = Isometry3::from_parts(
        Translation3::new(0.225, yf, rise),
        UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -slope),
    );
    let rear = Isometry3::translation(-0.225, yr, 0.0);
    if left_ahead {
        (pelvis, front, rear)
    } else {
        (pelvis, rear, front)
    }
}

#[test]
fn walking_posture_on_a_slope_is_within_limits() {
    let r = common::paper_robot();
    let legs = r.default_legs().unwrap();
    for left_ahead in [true, false] {
        // CoM 0.72 m, so the pelvis is 0.83 m up; front foot on a 20° slope, 0.12 m higher.
        let (pelvis, l_sole, r_sole) = step_soles(0.72, 0.12, 20f64.to_radians(), left_ahead);
        assert!((pelvis.translation.vector.z - 0.83).abs() < 1e-15);
        let mut q = bent_seed(&r);
        for (leg, sole) in legs.iter().zip([l_sole, r_sole]) {
            let report = leg.solve(&r, &pelvis, &sole, &mut q).unwrap();
            assert_eq!(report.method, IkMethod::ClosedForm);
            let (dp, dr) = common::pose_gap(&leg.sole_pose(&r, &pelvis, &q).unwrap(), &sole);
            assert!(dp < 1e-9 && dr < 1e-9, "{dp:e} m, {dr:e} rad");
            let outside = common::joint_outside_limits(&r, leg, &q, 0.0);
            assert!(outside.is_none(), "{outside:?}");
        }
        // Knees bent, not near the straight-leg singularity.
        for n in ["l_knee_pitch", "r_knee_pitch"] {
            assert!(q[r.dof_index(n).unwrap()] > 0.4, "{n}");
        }
    }
}

#[test]
fn walking_heights_and_slopes_never_hit_the_joint_limits() {
    // CoM 0.70–0.80 m, 0.45 m steps up and down 20° slopes: every pose is either solved within
    // the limits or beyond the leg's reach (long steps at a high CoM), never a joint limit.
    let r = common::paper_robot();
    let legs = r.default_legs().unwrap();
    let mut solved = 0;
    for com_h in [0.70, 0.72, 0.75, 0.78, 0.80] {
        for (rise, deg) in [(0.0, 0.0), (0.12, 20.0), (-0.12, -20.0), (0.164, 20.0)] {
            for left_ahead in [true, false] {
                let (pelvis, l_sole, r_sole) =
                    step_soles(com_h, rise, f64::to_radians(deg), left_ahead);
                let mut q = bent_seed(&r);
                for (leg, sole) in legs.iter().zip([l_sole, r_sole]) {
                    match leg.solve(&r, &pelvis, &sole, &mut q) {
                        Ok(_) => solved += 1,
                        Err(KinematicsError::OutOfReach { .. }) => {}
                        Err(e) => panic!("CoM {com_h}, rise {rise}, {deg}°: {e}"),
                    }
                }
            }
        }
    }
    assert!(solved >= 60, "{solved} of 80 legs solved");
}
