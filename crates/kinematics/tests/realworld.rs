//! A URDF in the style of real robot descriptions (package:// meshes, materials,
//! transmissions, gazebo blocks, ros2_control, fixed sensor frames, toe joints) loads; its
//! legs solve by closed form where the structure allows, by damped least squares elsewhere.

use crate::common;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use wrenchwalk_kinematics::{
    AutoIk, ClosedForm, ClosedFormLeg, DampedLeastSquares, Geometry, IkMethod, KinematicsError,
    LegIk, LegSpec, NotClosedForm, Robot,
};

fn robot() -> Robot {
    Robot::from_urdf_str_named(&common::data("ros_biped.urdf"), "ros_biped.urdf").unwrap()
}

fn seed(r: &Robot) -> nalgebra::DVector<f64> {
    let mut q = r.zero_configuration();
    for n in ["left_knee_joint", "right_knee_joint"] {
        q[r.dof_index(n).unwrap()] = 0.6;
    }
    q
}

#[test]
fn loads_and_keeps_what_is_needed() {
    let r = robot();
    assert_eq!(r.name(), "ros_biped");
    assert_eq!(r.root().name, "base_link");
    assert_eq!(r.dof_count(), 14);
    assert_eq!(r.links().len(), 1 + 3 + 2 * 10);
    let imu = &r.links()[r.link_index("imu_link").unwrap()];
    assert_eq!(imu.inertial.mass, 0.0);
    let pelvis = r.root();
    assert!(matches!(
        &pelvis.visuals[0].geometry,
        Geometry::Mesh { filename, scale }
            if filename == "package://ros_biped_description/meshes/visual/pelvis.dae" && scale.x == 0.001
    ));
    let expected_mass = 6.5 + 2.0 * (0.6 + 0.9 + 3.2 + 2.1 + 0.3 + 0.8 + 0.1);
    assert!((r.total_mass() - expected_mass).abs() < 1e-12);
    // The optical frame: z forward, x right, y down (rpy −π/2, 0, −π/2) below a 0.3 rad pitch.
    let q = r.zero_configuration();
    let optical = r
        .link_pose(&Isometry3::identity(), &q, "camera_optical_frame")
        .unwrap();
    let z = optical.rotation * Vector3::z();
    let expect = UnitQuaternion::from_euler_angles(0.0, 0.3, 0.0) * Vector3::x();
    assert!((z - expect).norm() < 1e-15);
}

#[test]
fn hip_frames_turned_by_rpy_still_meet() {
    let r = robot();
    let [left, right] = r.default_legs().unwrap();
    assert_eq!(left.free_joint_names(&r).len(), 6);
    let q = r.zero_configuration();
    assert!(left.has_closed_form(&r, &q));
    assert!(
        !right.has_closed_form(&r, &q),
        "right ankle axes do not meet"
    );
    let err = ClosedForm
        .solve(
            &r,
            &right,
            &Isometry3::identity(),
            &Isometry3::translation(0.0, -0.08, -0.65),
            &mut q.clone(),
        )
        .unwrap_err();
    assert!(
        matches!(err, KinematicsError::NotClosedForm { ref leg, .. } if leg == "right"),
        "{err}"
    );
    // The prepared solver says why, typed; the message reads as it always did.
    let why = ClosedFormLeg::new(&r, &right).unwrap_err();
    assert!(
        matches!(why, NotClosedForm::AxesApart { ref first, gap, .. } if first.contains("ankle") && gap > 1e-9),
        "{why:?}"
    );
    assert!(err.to_string().ends_with(&why.to_string()), "{err}");
    assert!(why.to_string().contains("do not meet"), "{why}");
    // The left leg's prepared solver answers as the leg's own closed form, bit for bit.
    let prepared = ClosedFormLeg::new(&r, &left).unwrap();
    let sole = Isometry3::translation(0.02, 0.08, -0.62);
    let (mut a, mut b) = (q.clone(), q.clone());
    let ra = prepared
        .solve(&r, &left, &Isometry3::identity(), &sole, &mut a)
        .unwrap();
    let rb = ClosedForm
        .solve(&r, &left, &Isometry3::identity(), &sole, &mut b)
        .unwrap();
    assert_eq!((a, ra), (b, rb));
    // Prepared for the left leg, asked about the right one: it does not pretend.
    let err = prepared
        .solve(&r, &right, &Isometry3::identity(), &sole, &mut q.clone())
        .unwrap_err();
    assert!(
        matches!(err, KinematicsError::NotClosedForm { .. }),
        "{err}"
    );
}

fn targets() -> Vec<Isometry3<f64>> {
    let mut v = Vec::new();
    for (k, h) in [0.55, 0.6, 0.66].iter().enumerate() {
        for (yaw, roll, pitch) in [(0.0, 0.0, 0.0), (0.3, 0.2, -0.3), (-0.25, -0.35, 0.4)] {
            v.push(Isometry3::from_parts(
                Translation3::new(0.03 * k as f64 - 0.03, 0.0, -h),
                UnitQuaternion::from_euler_angles(roll, pitch, yaw),
            ));
        }
    }
    v
}

#[test]
fn auto_picks_the_solver_and_both_round_trip() {
    let r = robot();
    let [left, right] = r.default_legs().unwrap();
    let pelvis = Isometry3::from_parts(
        Translation3::new(0.5, -0.3, 0.7),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.8),
    );
    for t in targets() {
        for (leg, y) in [(&left, 0.08), (&right, -0.08)] {
            let mut local = t;
            local.translation.vector.y += y;
            let sole = pelvis * local;
            let mut q = seed(&r);
            let rep = AutoIk::default()
                .solve(&r, leg, &pelvis, &sole, &mut q)
                .unwrap();
            let expected = if leg.name() == "left" {
                IkMethod::ClosedForm
            } else {
                IkMethod::DampedLeastSquares
            };
            assert_eq!(rep.method, expected);
            let (dp, dr) = common::pose_gap(&leg.sole_pose(&r, &pelvis, &q).unwrap(), &sole);
            assert!(dp < 1e-9 && dr < 1e-9, "{}: {dp:e} {dr:e}", leg.name());
            if leg.name() == "left" {
                let mut q2 = seed(&r);
                DampedLeastSquares::default()
                    .solve(&r, leg, &pelvis, &sole, &mut q2)
                    .unwrap();
                for d in leg.free_dofs(&r) {
                    assert!((q[d] - q2[d]).abs() < 1e-8);
                }
            }
        }
    }
}

#[test]
fn a_chain_through_the_toe_holds_the_toe() {
    let r = robot();
    let toe = r.dof_index("left_toe_joint").unwrap();
    let held = r
        .leg(&LegSpec::new("left", "left_toe_tip").holding("left_toe_joint"))
        .unwrap();
    let free = r.leg(&LegSpec::new("left", "left_toe_tip")).unwrap();
    assert_eq!(held.free_joint_names(&r).len(), 6);
    assert_eq!(free.free_joint_names(&r).len(), 7);
    let pelvis = Isometry3::identity();
    for t in targets() {
        let mut local = t;
        local.rotation = t.rotation.powf(0.6);
        local.translation.vector += Vector3::new(0.12, 0.08, 0.0);
        let mut q = seed(&r);
        q[toe] = -0.2;
        assert!(held.has_closed_form(&r, &q));
        let rep = held.solve(&r, &pelvis, &local, &mut q).unwrap();
        assert_eq!(rep.method, IkMethod::ClosedForm);
        assert_eq!(q[toe], -0.2, "held joint untouched");
        let (dp, dr) = common::pose_gap(&held.sole_pose(&r, &pelvis, &q).unwrap(), &local);
        assert!(dp < 1e-9 && dr < 1e-9);
        let mut q2 = seed(&r);
        q2[toe] = -0.2;
        DampedLeastSquares::default()
            .solve(&r, &held, &pelvis, &local, &mut q2)
            .unwrap();
        for d in held.free_dofs(&r) {
            assert!((q[d] - q2[d]).abs() < 1e-8, "{d}: {} vs {}", q[d], q2[d]);
        }
        // Seven free joints: redundant, damped least squares still reaches the pose.
        let mut q3 = seed(&r);
        let rep = free.solve(&r, &pelvis, &local, &mut q3).unwrap();
        assert_eq!(rep.method, IkMethod::DampedLeastSquares);
        let (dp, dr) = common::pose_gap(&free.sole_pose(&r, &pelvis, &q3).unwrap(), &local);
        assert!(dp < 1e-9 && dr < 1e-9);
    }
}

#[test]
fn leg_specs_are_checked() {
    let r = robot();
    assert!(matches!(
        r.leg(&LegSpec::new("x", "nope")),
        Err(KinematicsError::UnknownLink { .. })
    ));
    assert!(matches!(
        r.leg(&LegSpec::new("x", "base_link")),
        Err(KinematicsError::InvalidLeg { .. })
    ));
    assert!(matches!(
        r.leg(&LegSpec::new("x", "left_sole").holding("right_knee_joint")),
        Err(KinematicsError::InvalidLeg { .. })
    ));
    assert!(matches!(
        r.leg(&LegSpec::new("x", "imu_link")),
        Err(KinematicsError::InvalidLeg { .. })
    ));
}
