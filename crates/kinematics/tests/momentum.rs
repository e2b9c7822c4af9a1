//! Centroidal angular momentum: a rigidly turning robot, and `L̇` by finite differences
//! against the analytic rate, with the convergence order checked.

use crate::common;

use nalgebra::Vector3;
use proptest::prelude::*;
use wrenchwalk_kinematics::{Robot, RobotState, Twist, momentum_rates};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Turning rigidly at ω (joints still), L = I_total ω about the CoM, whatever the root's
    /// linear velocity.
    #[test]
    fn rigid_rotation_gives_inertia_times_omega(
        f in prop::collection::vec(0.0..1.0f64, 30),
        v in prop::array::uniform3(-2.0..2.0f64),
        w in prop::array::uniform3(-3.0..3.0f64),
    ) {
        let r = common::paper_robot();
        let q = common::config_from_fractions(&r, &f);
        let root = common::pose(1.0, 2.0, 0.8, 0.2, 0.1, -0.4);
        let w = Vector3::from(w);
        let l = r
            .centroidal_angular_momentum(RobotState::new(&root, &Twist::new(Vector3::from(v), w), &q, &r.zero_configuration()))
            .unwrap();
        let i = r.centroidal_inertia(&root, &q).unwrap();
        prop_assert!((l - i * w).norm() < 1e-12 * (1.0 + (i * w).norm()), "{l} vs {}", i * w);
    }
}

/// `L` along the shared smooth motion at time `t`.
fn momentum(r: &Robot, path: &common::Smooth, t: f64) -> Vector3<f64> {
    r.centroidal_angular_momentum(path.at(t).state()).unwrap()
}

#[test]
fn twist_of_the_test_motion_is_consistent() {
    // Sanity of the motion itself: the root's angular velocity is the derivative of its rotation.
    let r = common::paper_robot();
    let m = common::Smooth::new(&r, false);
    let h = 1e-6;
    let (a, b) = (m.at(0.7 - h).root, m.at(0.7 + h).root);
    let tw = m.at(0.7).root_twist;
    let w_fd = (b.rotation * a.rotation.inverse()).scaled_axis() / (2.0 * h);
    assert!((w_fd - tw.angular).norm() < 1e-8);
}

#[test]
fn central_differences_of_l_converge_at_second_order_to_the_analytic_rate() {
    let r = common::paper_robot();
    let m = common::Smooth::new(&r, false);
    for &t in &[0.0, 0.37, 1.1] {
        let exact = r.centroidal_angular_momentum_rate(&m.at(t)).unwrap();
        let err = |h: f64| {
            ((momentum(&r, &m, t + h) - momentum(&r, &m, t - h)) / (2.0 * h) - exact).norm()
        };
        let hs = [0.02, 0.01, 0.005, 0.0025];
        let errs: Vec<f64> = hs.iter().map(|&h| err(h)).collect();
        for k in 1..hs.len() {
            let order = (errs[k - 1] / errs[k]).log2();
            assert!(
                (order - 2.0).abs() < 0.15,
                "t={t}: errors {errs:?}, order {order}"
            );
        }
        assert!(
            err(1e-4) < 1e-6 * (1.0 + exact.norm()),
            "t={t}: {}",
            err(1e-4)
        );
    }
}

#[test]
fn sampled_rates_converge_at_second_order() {
    let r = common::paper_robot();
    let m = common::Smooth::new(&r, false);
    let max_err = |n: usize| {
        let times: Vec<f64> = (0..=n).map(|k| 0.5 * k as f64 / n as f64).collect();
        let l: Vec<Vector3<f64>> = times.iter().map(|&t| momentum(&r, &m, t)).collect();
        let rates = momentum_rates(&times, &l).unwrap();
        times
            .iter()
            .zip(&rates)
            .map(|(&t, d)| (d - r.centroidal_angular_momentum_rate(&m.at(t)).unwrap()).norm())
            .fold(0.0, f64::max)
    };
    let (e1, e2, e3) = (max_err(25), max_err(50), max_err(100));
    let (o1, o2) = ((e1 / e2).log2(), (e2 / e3).log2());
    assert!(
        o1 > 1.7 && o2 > 1.85,
        "errors {e1:e} {e2:e} {e3:e}: orders {o1} {o2}"
    );
}

#[test]
fn com_velocity_is_the_derivative_of_the_com() {
    let r = common::paper_robot();
    let m = common::Smooth::new(&r, false);
    let h = 1e-6;
    let com = |t: f64| {
        let s = m.at(t);
        r.center_of_mass(&s.root, &s.q).unwrap()
    };
    let v = r.com_velocity(m.at(0.4).state()).unwrap();
    assert!(((com(0.4 + h) - com(0.4 - h)) / (2.0 * h) - v).norm() < 1e-8);
}
