//! CoM-following rates: the root twist and joint rates that move the whole-body CoM as asked
//! while the soles follow their twists, checked against the velocity code (which computes CoM
//! and link velocities from any rates) and against finite differences of IK placements.

use crate::common;

use nalgebra::{DVector, Isometry3, Vector3};
use proptest::prelude::*;
use wrenchwalk_kinematics::{Leg, Robot, RobotState, Twist};

/// A crouched posture: the pelvis `drop` below standing, shifted and turned, with the soles
/// where standing upright put them (moved by `shift`), legs solved.
fn crouched(
    robot: &Robot,
    legs: &[Leg; 2],
    drop: f64,
    shift: [f64; 2],
    yaw: f64,
) -> (Isometry3<f64>, [Isometry3<f64>; 2], DVector<f64>) {
    let q0 = robot.zero_configuration();
    let standing = common::standing_root();
    let soles = [0, 1].map(|i| legs[i].sole_pose(robot, &standing, &q0).unwrap());
    let pelvis = common::pose(shift[0], shift[1], 0.95 - drop, 0.0, 0.0, yaw);
    let mut q = q0;
    for (leg, sole) in legs.iter().zip(&soles) {
        leg.solve(robot, &pelvis, sole, &mut q).unwrap();
    }
    (pelvis, soles, q)
}

/// Each sole frame moves with its wanted twist under root twist `root` and joint rates `qd`
/// (measured by `link_twists`).
fn soles_move_as_asked(
    robot: &Robot,
    legs: &[Leg; 2],
    pelvis: &Isometry3<f64>,
    q: &DVector<f64>,
    root: &Twist,
    qd: &DVector<f64>,
    wanted: &[Twist; 2],
) -> Result<(), TestCaseError> {
    let poses = robot.forward_kinematics(pelvis, q).unwrap();
    let link_twists = robot
        .link_twists(RobotState::new(pelvis, root, q, qd))
        .unwrap();
    for (leg, wanted) in legs.iter().zip(wanted) {
        let link = leg.sole_link();
        let sole = (poses[link] * leg.sole_offset()).translation.vector;
        let t = link_twists[link];
        let linear = t.point_velocity(&poses[link].translation.vector, &sole);
        prop_assert!(
            (linear - wanted.linear).norm() < 1e-10,
            "{linear} vs {}",
            wanted.linear
        );
        prop_assert!((t.angular - wanted.angular).norm() < 1e-10);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The rates do what they were asked: the whole-body CoM moves at the requested velocity
    /// and each sole frame at its requested twist (measured by `com_velocity` and
    /// `link_twists`, which take any rates).
    #[test]
    fn rates_move_the_com_and_the_soles_as_asked(
        drop in 0.04f64..0.2,
        shift in prop::array::uniform2(-0.05f64..0.05),
        yaw in -0.3f64..0.3,
        com_v in prop::array::uniform3(-0.5f64..0.5),
        turn in -0.5f64..0.5,
        sole_v in prop::array::uniform3(-0.5f64..0.5),
        sole_w in prop::array::uniform3(-1.0f64..1.0),
    ) {
        let robot = common::paper_robot();
        let legs = robot.default_legs().unwrap();
        let (pelvis, _, q) = crouched(&robot, &legs, drop, shift, yaw);
        let omega = Vector3::new(0.0, 0.0, turn);
        let twists = [Twist::zero(), Twist::new(Vector3::from(sole_v), Vector3::from(sole_w))];
        let com_v = Vector3::from(com_v);
        let rates = robot
            .com_following_rates(&legs, &pelvis, &q, &omega, &com_v, &twists)
            .unwrap();
        let v = robot.com_velocity(RobotState::new(&pelvis, &rates.root, &q, &rates.qd)).unwrap();
        prop_assert!((v - com_v).norm() < 1e-10, "CoM velocity {v} vs {com_v}");
        let l = robot.centroidal_angular_momentum(RobotState::new(&pelvis, &rates.root, &q, &rates.qd)).unwrap();
        prop_assert!((l - rates.angular_momentum).norm() < 1e-12 * (1.0 + l.norm()));
        soles_move_as_asked(&robot, &legs, &pelvis, &q, &rates.root, &rates.qd, &twists)?;
        // Only the legs' joints move.
        let leg_dofs: Vec<usize> = legs.iter().flat_map(|l| l.free_dofs(&robot)).collect();
        for d in 0..robot.dof_count() {
            if !leg_dofs.contains(&d) {
                prop_assert_eq!(rates.qd[d], 0.0);
            }
        }
    }

    /// For a root moving at a given twist (the paper's CoM fixed at the hip), the legs' rates
    /// move each sole frame at its requested twist.
    #[test]
    fn leg_rates_keep_the_soles_on_their_twists(
        drop in 0.04f64..0.2,
        yaw in -0.3f64..0.3,
        root_v in prop::array::uniform3(-0.5f64..0.5),
        root_w in prop::array::uniform3(-0.5f64..0.5),
        sole_v in prop::array::uniform3(-0.5f64..0.5),
    ) {
        let robot = common::paper_robot();
        let legs = robot.default_legs().unwrap();
        let (pelvis, _, q) = crouched(&robot, &legs, drop, [0.0, 0.0], yaw);
        let root = Twist::new(Vector3::from(root_v), Vector3::from(root_w));
        let twists = [Twist::new(Vector3::from(sole_v), Vector3::zeros()), Twist::zero()];
        let qd = robot.leg_joint_rates(&legs, &pelvis, &q, &root, &twists).unwrap();
        soles_move_as_asked(&robot, &legs, &pelvis, &q, &root, &qd, &twists)?;
    }

    /// `com_jacobian` is `∂ CoM / ∂ pelvis translation` with the soles held: central
    /// differences of the CoM over IK placements of a displaced pelvis agree.
    #[test]
    fn com_jacobian_matches_finite_differences_of_placements(
        drop in 0.04f64..0.2,
        shift in prop::array::uniform2(-0.05f64..0.05),
        yaw in -0.3f64..0.3,
    ) {
        let robot = common::paper_robot();
        let legs = robot.default_legs().unwrap();
        let (pelvis, soles, q) = crouched(&robot, &legs, drop, shift, yaw);
        let still = [Twist::zero(), Twist::zero()];
        let rates = robot
            .com_following_rates(&legs, &pelvis, &q, &Vector3::zeros(), &Vector3::zeros(), &still)
            .unwrap();
        let h = 1e-5;
        let com_at = |offset: Vector3<f64>| {
            let mut p = pelvis;
            p.translation.vector += offset;
            let mut qq = q.clone();
            for (leg, sole) in legs.iter().zip(&soles) {
                leg.solve(&robot, &p, sole, &mut qq).unwrap();
            }
            robot.center_of_mass(&p, &qq).unwrap()
        };
        for axis in 0..3 {
            let mut e = Vector3::zeros();
            e[axis] = h;
            let column = (com_at(e) - com_at(-e)) / (2.0 * h);
            let analytic = rates.com_jacobian.column(axis).into_owned();
            prop_assert!((column - analytic).norm() < 1e-7, "axis {axis}: {column} vs {analytic}");
        }
    }
}

/// Standing upright the knees are straight: the legs' Jacobians are singular and the rates
/// are refused with a named error rather than returned huge.
#[test]
fn stretched_legs_are_a_named_error() {
    let robot = common::paper_robot();
    let legs = robot.default_legs().unwrap();
    let q = robot.zero_configuration();
    let (root, still) = (common::standing_root(), [Twist::zero(), Twist::zero()]);
    let (not_turning, forward) = (Vector3::zeros(), Vector3::new(0.1, 0.0, 0.0));
    let err = robot
        .com_following_rates(&legs, &root, &q, &not_turning, &forward, &still)
        .unwrap_err();
    assert!(err.to_string().contains("singular"), "{err}");
}

/// Mismatched inputs are errors, not panics.
#[test]
fn one_twist_per_leg() {
    let robot = common::paper_robot();
    let legs = robot.default_legs().unwrap();
    let (pelvis, _, q) = crouched(&robot, &legs, 0.1, [0.0, 0.0], 0.0);
    let err = robot
        .com_following_rates(
            &legs,
            &pelvis,
            &q,
            &Vector3::zeros(),
            &Vector3::zeros(),
            &[Twist::zero()],
        )
        .unwrap_err();
    assert!(
        err.to_string().contains("2 legs but 1 sole twists"),
        "{err}"
    );
    let nan = Vector3::new(f64::NAN, 0.0, 0.0);
    assert!(
        robot
            .com_following_rates(
                &legs,
                &pelvis,
                &q,
                &Vector3::zeros(),
                &nan,
                &[Twist::zero(); 2]
            )
            .is_err()
    );
}

/// A leg built for another (smaller) robot is an error, not an index out of bounds.
#[test]
fn a_leg_of_another_robot_is_an_error() {
    let robot = common::paper_robot();
    let legs = robot.default_legs().unwrap();
    let tiny = Robot::from_urdf_str(
        r#"<robot name="tiny"><link name="pelvis"><inertial><origin xyz="0 0 0"/>
        <mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
        </inertial></link></robot>"#,
    )
    .unwrap();
    let q = tiny.zero_configuration();
    let err = tiny
        .leg_joint_rates(
            &legs,
            &Isometry3::identity(),
            &q,
            &Twist::zero(),
            &[Twist::zero(), Twist::zero()],
        )
        .unwrap_err();
    assert!(err.to_string().contains("another robot"), "{err}");
}
