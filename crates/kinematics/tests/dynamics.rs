//! Inverse dynamics (recursive Newton–Euler) against independent methods: the composite-rigid-
//! body mass matrix and Kane's bias forces (`M ν̇ + h − Σ Jᵀ w`), the kinetic energy summed link
//! by link, the potential energy's gradient, the energy balance along a smooth motion, the
//! momentum balance of a fixed base, and a two-link arm's static torques by hand.

use crate::common;

use nalgebra::{DMatrix, DVector, Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use wrenchwalk_kinematics::{
    BASE_DOF, ExternalWrench, KinematicsError, Robot, RobotMotion, RobotState, Twist,
};

const G: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// A small tree exercising what the fixture lacks: tilted axes, a prismatic joint, a mimic
/// joint, a fixed joint with a turned origin, full inertia tensors, a massless link.
const TREE: &str = include_str!("data/dynamics_tree.urdf");

fn tree() -> Robot {
    Robot::from_urdf_str(TREE).expect("the test tree loads")
}

/// A random motion of `robot`: postures inside the limits, speeds and accelerations of a few
/// rad/s and rad/s², the root anywhere, turned and moving.
fn motion_strategy(dof: usize) -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>, [f64; 18])> {
    (
        prop::collection::vec(0.0..1.0f64, dof),
        prop::collection::vec(-3.0..3.0f64, dof),
        prop::collection::vec(-10.0..10.0f64, dof),
        prop::array::uniform18(-1.0..1.0f64),
    )
}

fn motion_of(
    robot: &Robot,
    (f, qd, qdd, root): &(Vec<f64>, Vec<f64>, Vec<f64>, [f64; 18]),
) -> RobotMotion {
    let v = |i: usize, s: f64| Vector3::new(root[i], root[i + 1], root[i + 2]) * s;
    RobotMotion {
        root: Isometry3::from_parts(
            Translation3::from(v(0, 2.0) + Vector3::new(0.0, 0.0, 1.0)),
            UnitQuaternion::from_scaled_axis(v(3, 2.0)),
        ),
        root_twist: Twist::new(v(6, 1.0), v(9, 2.0)),
        root_acceleration: Twist::new(v(12, 5.0), v(15, 8.0)),
        q: common::config_from_fractions(robot, f),
        qd: DVector::from_column_slice(&qd[..robot.dof_count()]),
        qdd: DVector::from_column_slice(&qdd[..robot.dof_count()]),
    }
}

/// Wrenches on the given links from numbers in [−1, 1]: forces up to 800 N, moments up to
/// 80 N·m.
fn wrenches(links: &[usize], numbers: &[f64]) -> Vec<ExternalWrench> {
    links
        .iter()
        .enumerate()
        .map(|(k, &link)| {
            let x = |i: usize| numbers[(6 * k + i) % numbers.len()];
            ExternalWrench {
                link,
                force: Vector3::new(x(0), x(1), x(2) + 0.5) * 800.0,
                moment: Vector3::new(x(3), x(4), x(5)) * 80.0,
            }
        })
        .collect()
}

/// `M ν̇ + h − Σ Jᵀ w` and a scale for relative comparisons (the sum of the terms' norms).
fn second_method(
    robot: &Robot,
    m: &RobotMotion,
    external: &[ExternalWrench],
) -> (DVector<f64>, f64) {
    let mass = robot.mass_matrix(&m.root, &m.q).unwrap();
    let h = robot.bias_forces(m.state(), &G).unwrap();
    let inertial = &mass * m.acceleration();
    let mut scale = inertial.norm() + h.norm();
    let mut total = inertial + h;
    for w in external {
        let j = robot.jacobian(&m.root, &m.q, w.link).unwrap();
        let mut wrench = nalgebra::Vector6::zeros();
        wrench.fixed_rows_mut::<3>(0).copy_from(&w.force);
        wrench.fixed_rows_mut::<3>(3).copy_from(&w.moment);
        let g = j.transpose() * wrench;
        scale += g.norm();
        total -= g;
    }
    (total, scale)
}

fn assert_methods_agree(robot: &Robot, m: &RobotMotion, external: &[ExternalWrench]) {
    let id = robot.inverse_dynamics(m, &G, external).unwrap();
    let (expect, scale) = second_method(robot, m, external);
    let err = (id.generalized_forces() - &expect).norm();
    assert!(
        err <= 1e-9 * scale,
        "RNEA vs CRBA + bias: error {err:e}, scale {scale:e}\nRNEA {}\nsecond {}",
        id.generalized_forces().transpose(),
        expect.transpose()
    );
}

/// Kinetic energy summed over links: `Σ ½ (m |ċ|² + ωᵀ I ω)`.
fn kinetic_energy(
    robot: &Robot,
    root: &Isometry3<f64>,
    tw: &Twist,
    q: &DVector<f64>,
    qd: &DVector<f64>,
) -> f64 {
    let poses = robot.forward_kinematics(root, q).unwrap();
    let twists = robot.link_twists(RobotState::new(root, tw, q, qd)).unwrap();
    robot
        .links()
        .iter()
        .zip(&poses)
        .zip(&twists)
        .map(|((link, pose), t)| {
            let c = pose * nalgebra::Point3::from(link.inertial.com);
            let v = t.point_velocity(&pose.translation.vector, &c.coords);
            let r = pose.rotation.to_rotation_matrix();
            let i = r.matrix() * link.inertial.inertia * r.matrix().transpose();
            0.5 * (link.inertial.mass * v.norm_squared() + t.angular.dot(&(i * t.angular)))
        })
        .sum()
}

/// Potential energy `−Σ m g·c`.
fn potential_energy(robot: &Robot, root: &Isometry3<f64>, q: &DVector<f64>) -> f64 {
    robot.total_mass() * -G.dot(&robot.center_of_mass(root, q).unwrap())
}

/// A derivative by central differences with one Richardson step (error O(h⁴)).
fn derivative<T>(f: impl Fn(f64) -> T, h: f64) -> T
where
    T: std::ops::Sub<Output = T> + std::ops::Mul<f64, Output = T> + Clone,
{
    let d = |h: f64| (f(h) - f(-h)) * (0.5 / h);
    let (coarse, fine) = (d(h), d(h / 2.0));
    (fine.clone() * 4.0 - coarse) * (1.0 / 3.0)
}

fn sole_links(robot: &Robot) -> Vec<usize> {
    vec![
        robot.link_index("l_sole").unwrap(),
        robot.link_index("r_sole").unwrap(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// The fixture robot, both soles pushed by arbitrary wrenches: RNEA equals
    /// `M ν̇ + h − Σ Jᵀ w` to 1e-9 relative.
    #[test]
    fn rnea_equals_mass_matrix_and_bias_on_the_fixture(
        m in motion_strategy(40),
        w in prop::collection::vec(-1.0..1.0f64, 12),
    ) {
        let robot = common::paper_robot();
        let motion = motion_of(&robot, &m);
        assert_methods_agree(&robot, &motion, &wrenches(&sole_links(&robot), &w));
    }

    /// The same on a tree with tilted axes, a prismatic and a mimic joint, a wrench on every link.
    #[test]
    fn rnea_equals_mass_matrix_and_bias_on_a_tree_with_mimic_and_prismatic_joints(
        m in motion_strategy(4),
        w in prop::collection::vec(-1.0..1.0f64, 42),
    ) {
        let robot = tree();
        let motion = motion_of(&robot, &m);
        let links: Vec<usize> = (0..robot.links().len()).collect();
        assert_methods_agree(&robot, &motion, &wrenches(&links, &w));
    }

    /// `½ νᵀ M ν` is the kinetic energy summed link by link, and `M` is symmetric positive
    /// definite.
    #[test]
    fn mass_matrix_gives_the_kinetic_energy(m in motion_strategy(40)) {
        for robot in [common::paper_robot(), tree()] {
            let motion = motion_of(&robot, &m);
            let mass = robot.mass_matrix(&motion.root, &motion.q).unwrap();
            let nu = motion.velocity();
            let t = 0.5 * nu.dot(&(&mass * &nu));
            let direct = kinetic_energy(&robot, &motion.root, &motion.root_twist, &motion.q, &motion.qd);
            prop_assert!((t - direct).abs() <= 1e-12 * direct.max(1.0), "{t} vs {direct}");
            prop_assert!((&mass - mass.transpose()).norm() <= 1e-12 * mass.norm());
            prop_assert!(mass.clone().cholesky().is_some(), "not positive definite");
        }
    }
}

/// At rest, the bias forces are the gradient of the potential energy: along each joint, and
/// for the base along a translation and a rotation about the root's origin.
#[test]
fn bias_at_rest_is_the_gradient_of_the_potential_energy() {
    for robot in [common::paper_robot(), tree()] {
        let n = robot.dof_count();
        let q = common::config_from_fractions(&robot, &[0.3, 0.7, 0.45, 0.6, 0.2]);
        let root = common::pose(0.3, -0.2, 0.9, 0.1, -0.2, 0.4);
        let h = robot
            .bias_forces(
                RobotState::new(&root, &Twist::zero(), &q, &DVector::zeros(n)),
                &G,
            )
            .unwrap();
        let scale = robot.total_mass() * 9.81;
        for d in 0..n {
            let grad = derivative(
                |e| {
                    let mut q = q.clone();
                    q[d] += e;
                    potential_energy(&robot, &root, &q)
                },
                1e-3,
            );
            assert!(
                (h[BASE_DOF + d] - grad).abs() < 1e-9 * scale,
                "dof {d}: {} vs {grad}",
                h[BASE_DOF + d]
            );
        }
        for k in 0..3 {
            let e_k = Vector3::ith(k, 1.0);
            let along = derivative(
                |e| {
                    potential_energy(
                        &robot,
                        &(Isometry3::translation(e * e_k.x, e * e_k.y, e * e_k.z) * root),
                        &q,
                    )
                },
                1e-3,
            );
            assert!((h[k] - along).abs() < 1e-9 * scale, "base force {k}");
            let o = root.translation.vector;
            let turn = derivative(
                |e| {
                    let spin = UnitQuaternion::from_scaled_axis(e_k * e);
                    let turned = Isometry3::from_parts(Translation3::from(o), spin * root.rotation);
                    potential_energy(&robot, &turned, &q)
                },
                1e-3,
            );
            assert!((h[3 + k] - turn).abs() < 1e-9 * scale, "base moment {k}");
        }
    }
}

/// A planar two-link arm held still: the torques are gravity's moments, by hand.
#[test]
fn static_two_link_torques_are_the_moments_of_gravity() {
    let (m1, m2, l1, c1, c2) = (2.0, 1.5, 0.5, 0.2, 0.3);
    let urdf = format!(
        r#"<robot name="arm">
      <link name="base"/>
      <link name="upper"><inertial><origin xyz="{c1} 0 0"/><mass value="{m1}"/>
        <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
      <link name="lower"><inertial><origin xyz="{c2} 0 0"/><mass value="{m2}"/>
        <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/></inertial></link>
      <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
        <origin xyz="0 0 1"/><axis xyz="0 -1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
      <joint name="elbow" type="revolute"><parent link="upper"/><child link="lower"/>
        <origin xyz="{l1} 0 0"/><axis xyz="0 -1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
    </robot>"#
    );
    let robot = Robot::from_urdf_str(&urdf).unwrap();
    for (a, b) in [
        (0.0, 0.0),
        (0.4, -0.9),
        (-1.2, 2.0),
        (std::f64::consts::FRAC_PI_2, 0.3),
    ] {
        let id = robot
            .inverse_dynamics(
                &RobotMotion::at_rest(Isometry3::identity(), DVector::from_vec(vec![a, b])),
                &G,
                &[],
            )
            .unwrap();
        // About −y a positive angle raises the arm (x toward z): the motor holds the weight's
        // moment, g times the horizontal reach of each mass.
        let g = 9.81;
        let lower = m2 * g * c2 * (a + b).cos();
        let shoulder = (m1 * c1 + m2 * l1) * g * a.cos() + lower;
        assert!(
            (id.torques[0] - shoulder).abs() < 1e-12,
            "{a} {b}: {} vs {shoulder}",
            id.torques[0]
        );
        assert!(
            (id.torques[1] - lower).abs() < 1e-12,
            "{a} {b}: {} vs {lower}",
            id.torques[1]
        );
        // The base holds the arm's weight.
        let weight = Vector3::new(0.0, 0.0, (m1 + m2) * g);
        assert!((id.residual_force() - weight).norm() < 1e-12);
    }
}

/// Along a smooth motion with constant external wrenches on the soles, the rate of kinetic plus
/// potential energy (by finite differences) is the power of the joint torques, of the base
/// residual and of the external wrenches.
#[test]
fn energy_rate_is_the_power_of_torques_and_external_wrenches() {
    let robot = common::paper_robot();
    let path = common::Smooth::new(&robot, false);
    let soles = sole_links(&robot);
    let external = wrenches(
        &soles,
        &[
            0.3, -0.2, 0.4, 0.1, -0.5, 0.2, -0.1, 0.3, 0.6, -0.3, 0.2, 0.4,
        ],
    );
    let energy = |t: f64| {
        let m = path.at(t);
        kinetic_energy(&robot, &m.root, &m.root_twist, &m.q, &m.qd)
            + potential_energy(&robot, &m.root, &m.q)
    };
    for &t in &[0.0, 0.23, 0.71, 1.4] {
        let m = path.at(t);
        let id = robot.inverse_dynamics(&m, &G, &external).unwrap();
        let nu = m.velocity();
        let actuators = id.generalized_forces().dot(&nu);
        let twists = robot.link_twists(m.state()).unwrap();
        let outside: f64 = external
            .iter()
            .map(|w| w.force.dot(&twists[w.link].linear) + w.moment.dot(&twists[w.link].angular))
            .sum();
        let rate = derivative(|e| energy(t + e), 1e-3);
        let scale = actuators.abs() + outside.abs();
        assert!(
            (rate - actuators - outside).abs() < 1e-8 * scale,
            "t = {t}: dE/dt {rate} vs power {actuators} + {outside}"
        );
    }
}

/// A base held still: its residual is the rate of the robot's momentum less gravity, i.e. the
/// total gravity and inertia wrench `[M (p̈ − g); L̇_o − (p − o) × M g]` about the root's origin
/// `o`, with `p̈` and `L̇_o` by finite differences of the CoM velocity and of the momentum.
#[test]
fn fixed_base_residual_is_the_gravity_and_inertia_wrench() {
    for robot in [common::paper_robot(), tree()] {
        let path = common::Smooth::new(&robot, true);
        let mass = robot.total_mass();
        let m0 = path.at(0.0);
        let o = m0.root.translation.vector;
        let momentum = |t: f64| {
            let m = path.at(t);
            let c = robot.center_of_mass(&m.root, &m.q).unwrap();
            let v = robot.com_velocity(m.state()).unwrap();
            let l = robot.centroidal_angular_momentum(m.state()).unwrap();
            (mass * v, l + (c - o).cross(&(mass * v)))
        };
        for &t in &[0.1, 0.6, 1.3] {
            let m = path.at(t);
            let id = robot.inverse_dynamics(&m, &G, &[]).unwrap();
            let p_dot = derivative(|e| momentum(t + e).0, 1e-3);
            let l_dot = derivative(|e| momentum(t + e).1, 1e-3);
            let c = robot.center_of_mass(&m.root, &m.q).unwrap();
            let force = p_dot - mass * G;
            let moment = l_dot - (c - o).cross(&(mass * G));
            let scale = force.norm() + moment.norm();
            assert!(
                (id.residual_force() - force).norm() < 1e-8 * scale,
                "{} vs {force}",
                id.residual_force()
            );
            assert!(
                (id.residual_moment_about(&o) - moment).norm() < 1e-8 * scale,
                "{} vs {moment}",
                id.residual_moment_about(&o)
            );
        }
    }
}

/// The external wrenches that the residual asks for make the residual vanish: the certificate.
#[test]
fn the_residual_as_an_external_wrench_on_the_root_cancels() {
    let robot = common::paper_robot();
    let m = common::Smooth::new(&robot, false).at(0.4);
    let free = robot.inverse_dynamics(&m, &G, &[]).unwrap();
    let push = ExternalWrench {
        link: 0,
        force: free.residual_force(),
        moment: free.residual_moment_about(&m.root.translation.vector),
    };
    let held = robot.inverse_dynamics(&m, &G, &[push]).unwrap();
    assert!(held.base_residual.norm() < 1e-10 * free.base_residual.norm());
    assert!((&held.torques - &free.torques).norm() < 1e-10 * (1.0 + free.torques.norm()));
}

#[test]
fn refuses_bad_input() {
    let robot = tree();
    let n = robot.dof_count();
    let good = RobotMotion::at_rest(Isometry3::identity(), DVector::zeros(n));
    let mut short = good.clone();
    short.qdd = DVector::zeros(n + 1);
    assert!(matches!(
        robot.inverse_dynamics(&short, &G, &[]),
        Err(KinematicsError::WrongLength { .. })
    ));
    let mut nan = good.clone();
    nan.root_acceleration.angular.y = f64::NAN;
    assert!(matches!(
        robot.inverse_dynamics(&nan, &G, &[]),
        Err(KinematicsError::NonFiniteInput { .. })
    ));
    assert!(
        robot
            .inverse_dynamics(&good, &Vector3::new(0.0, f64::INFINITY, 0.0), &[])
            .is_err()
    );
    let stray = ExternalWrench {
        link: 99,
        force: Vector3::zeros(),
        moment: Vector3::zeros(),
    };
    let e = robot.inverse_dynamics(&good, &G, &[stray]).unwrap_err();
    assert!(e.to_string().contains("99"), "{e}");
    assert!(
        robot
            .jacobian(&Isometry3::identity(), &DVector::zeros(n), 99)
            .is_err()
    );
    assert!(
        robot
            .mass_matrix(&Isometry3::identity(), &DVector::zeros(n + 2))
            .is_err()
    );
    let _: DMatrix<f64> = robot
        .mass_matrix(&Isometry3::identity(), &DVector::zeros(n))
        .unwrap();
}

/// TALOS as published: RNEA against the mass matrix and bias at random motions with both soles
/// pushed.
#[test]
#[ignore = "needs example-robot-data: CI-only stage (cargo test --workspace --release -- --ignored)"]
fn rnea_equals_mass_matrix_and_bias_on_talos() {
    let dir = crate::real_files::example_robot_data();
    let robot = Robot::from_urdf_file(dir.join("talos_data/robots/talos_reduced.urdf")).unwrap();
    let soles = vec![
        robot.link_index("left_sole_link").unwrap(),
        robot.link_index("right_sole_link").unwrap(),
    ];
    let n = robot.dof_count();
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    for _ in 0..24 {
        let m = motion_strategy(n).new_tree(&mut runner).unwrap().current();
        let w = prop::collection::vec(-1.0..1.0f64, 12)
            .new_tree(&mut runner)
            .unwrap()
            .current();
        assert_methods_agree(&robot, &motion_of(&robot, &m), &wrenches(&soles, &w));
    }
}
