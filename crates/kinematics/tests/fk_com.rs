//! Forward kinematics, CoM and link velocities against hand-computed values and finite
//! differences.

use crate::common;

use nalgebra::{DVector, Isometry3, Matrix3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use wrenchwalk_kinematics::{JointKind, Robot, RobotState, Twist};

const CHAIN: &str = include_str!("data/chain.urdf");

#[test]
fn chain_with_prismatic_and_mimic_matches_hand_computation() {
    let r = Robot::from_urdf_str(CHAIN).unwrap();
    assert_eq!(r.dof_names().collect::<Vec<_>>(), ["j1", "slide"]);
    assert_eq!(r.joints()[2].kind, JointKind::Revolute);
    assert!(r.joints()[2].mimic.is_some());
    let (q1, d) = (0.3_f64, 0.05_f64);
    let q = DVector::from_vec(vec![q1, d]);
    let poses = r.forward_kinematics(&Isometry3::identity(), &q).unwrap();
    let phi = std::f64::consts::FRAC_PI_2 + q1;
    let psi = 2.0 * q1 + 0.1;
    let pb = Vector3::new((0.2 + d) * phi.cos(), (0.2 + d) * phi.sin(), 0.5);
    assert!((poses[2].translation.vector - pb).norm() < 1e-15);
    let cb = pb + Vector3::new(0.1 * phi.cos(), 0.1 * phi.sin(), 0.0);
    let cc = pb
        + Vector3::new(
            -0.3 * psi.sin() * phi.cos(),
            -0.3 * psi.sin() * phi.sin(),
            -0.3 * psi.cos(),
        );
    let ca = Vector3::new(0.0, 0.0, 0.5);
    let expect = (ca + cb * 2.0 + cc) / 4.0;
    let com = r.center_of_mass(&Isometry3::identity(), &q).unwrap();
    assert!((com - expect).norm() < 1e-15, "{com} vs {expect}");
    // The inertial frame's yaw of 90° swaps ixx and iyy in the link frame.
    let i = r.links()[1].inertial.inertia;
    let expect = Matrix3::from_diagonal(&Vector3::new(2.0, 1.0, 3.0));
    assert!((i - expect).norm() < 1e-15, "{i}");
}

#[test]
fn named_configuration_round_trips() {
    let r = Robot::from_urdf_str(CHAIN).unwrap();
    let mut m = std::collections::BTreeMap::new();
    m.insert("slide".to_owned(), 0.25);
    let q = r.configuration_from_map(&m).unwrap();
    assert_eq!(q.as_slice(), &[0.0, 0.25]);
    let back = r.configuration_to_map(&q).unwrap();
    assert_eq!(back.get("slide"), Some(&0.25));
    assert_eq!(back.get("j1"), Some(&0.0));
    m.insert("follow".to_owned(), 1.0);
    assert!(
        r.configuration_from_map(&m).is_err(),
        "mimic joints are not inputs"
    );
    m.remove("follow");
    m.insert("slide".to_owned(), f64::NAN);
    assert!(r.configuration_from_map(&m).is_err());
}

#[test]
fn fixture_robot_standing_upright() {
    let r = common::paper_robot();
    let q = r.zero_configuration();
    let root = common::standing_root();
    let com = r.center_of_mass(&root, &q).unwrap();
    // 0.84 m above the soles, over their midpoint: 0.11 m below the hip joints.
    assert!((com - Vector3::new(0.0, 0.0, 0.84)).norm() < 1e-8, "{com}");
    let in_pelvis = root.inverse_transform_point(&com.into());
    assert!((in_pelvis.coords - Vector3::new(0.0, 0.0, -0.11)).norm() < 1e-8);
    let poses = r.forward_kinematics(&root, &q).unwrap();
    for (name, y) in [("l_sole", 0.09), ("r_sole", -0.09)] {
        let p = poses[r.link_index(name).unwrap()];
        assert!((p.translation.vector - Vector3::new(0.0, y, 0.0)).norm() < 1e-15);
        assert!(p.rotation.angle() < 1e-15);
    }
    // Hand-computed heights of the joints standing: knee 0.95 − 0.42, ankle 0.11,
    // shoulder 0.95 + 0.58 − 0.05, neck 0.95 + 0.58, top of the head 1.53 + 0.22 = 1.75.
    let at = |link: &str| poses[r.link_index(link).unwrap()].translation.vector;
    assert!((at("l_shank").z - 0.53).abs() < 1e-15);
    assert!((at("l_foot").z - 0.11).abs() < 1e-15);
    assert!((at("r_upper_arm") - Vector3::new(0.0, -0.22, 1.48)).norm() < 1e-14);
    assert!((at("head").z - 1.53).abs() < 1e-14);
    let head = &r.links()[r.link_index("head").unwrap()];
    let wrenchwalk_kinematics::Geometry::Box { size } = head.visuals[0].geometry else {
        panic!("head is a box");
    };
    let top = at("head").z + head.visuals[0].origin.translation.vector.z + size.z / 2.0;
    assert!((top - 1.75).abs() < 1e-14, "{top}");
}

fn rotation_rate(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>, dt: f64) -> Vector3<f64> {
    (b * a.inverse()).scaled_axis() / dt
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Link twists equal central differences of forward kinematics.
    #[test]
    fn twists_match_differences_of_fk(
        f in prop::collection::vec(0.0..1.0f64, 30),
        qd in prop::collection::vec(-2.0..2.0f64, 30),
        v in prop::array::uniform3(-1.0..1.0f64),
        w in prop::array::uniform3(-1.0..1.0f64),
    ) {
        let r = common::paper_robot();
        let q = common::config_from_fractions(&r, &f);
        let qd = DVector::from_vec(qd);
        let twist = Twist::new(Vector3::from(v), Vector3::from(w));
        let root = common::pose(0.3, -0.2, 0.8, 0.1, -0.2, 0.7);
        let h = 1e-6;
        let at = |s: f64| {
            let root_s = Isometry3::from_parts(
                (root.translation.vector + twist.linear * s).into(),
                UnitQuaternion::from_scaled_axis(twist.angular * s) * root.rotation,
            );
            r.forward_kinematics(&root_s, &(&q + &qd * s)).unwrap()
        };
        let (lo, hi) = (at(-h), at(h));
        let twists = r.link_twists(RobotState::new(&root, &twist, &q, &qd)).unwrap();
        for i in 0..r.links().len() {
            let v_fd = (hi[i].translation.vector - lo[i].translation.vector) / (2.0 * h);
            let w_fd = rotation_rate(&lo[i].rotation, &hi[i].rotation, 2.0 * h);
            prop_assert!((v_fd - twists[i].linear).norm() < 1e-6, "link {i}: {v_fd} vs {}", twists[i].linear);
            prop_assert!((w_fd - twists[i].angular).norm() < 1e-6, "link {i}");
        }
    }
}
