//! Centroidal angular momentum: a rigidly turning robot, and `L̇` by finite differences
//! against the analytic rate, with the convergence order checked.

use crate::common;

use nalgebra::{DVector, Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use wrenchwalk_kinematics::{Robot, Twist, momentum_rates};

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
            .centroidal_angular_momentum(&root, &Twist::new(Vector3::from(v), w), &q, &r.zero_configuration())
            .unwrap();
        let i = r.centroidal_inertia(&root, &q).unwrap();
        prop_assert!((l - i * w).norm() < 1e-12 * (1.0 + (i * w).norm()), "{l} vs {}", i * w);
    }
}

/// A smooth whole-body motion: every joint swinging, the root translating with constant
/// acceleration and turning about two axes.
struct Motion {
    q0: DVector<f64>,
    amp: DVector<f64>,
    freq: DVector<f64>,
    phase: DVector<f64>,
}

impl Motion {
    fn new(r: &Robot) -> Self {
        let n = r.dof_count();
        let k = |i: usize, a: f64, b: f64| a + b * ((i * 7 + 3) % 11) as f64 / 11.0;
        Self {
            q0: DVector::from_fn(n, |i, _| k(i, -0.3, 0.6)),
            amp: DVector::from_fn(n, |i, _| k(i, 0.1, 0.3)),
            freq: DVector::from_fn(n, |i, _| k(i, 1.0, 3.0)),
            phase: DVector::from_fn(n, |i, _| k(i, 0.0, 6.0)),
        }
    }

    /// (root, root twist, root acceleration, q, qd, qdd) at time t.
    fn at(
        &self,
        t: f64,
    ) -> (
        Isometry3<f64>,
        Twist,
        Twist,
        DVector<f64>,
        DVector<f64>,
        DVector<f64>,
    ) {
        let arg = self.freq.map(|w| w * t) + &self.phase;
        let q = &self.q0 + self.amp.component_mul(&arg.map(f64::sin));
        let qd = self
            .amp
            .component_mul(&self.freq)
            .component_mul(&arg.map(f64::cos));
        let qdd = -self
            .amp
            .component_mul(&self.freq.map(|w| w * w))
            .component_mul(&arg.map(f64::sin));
        let (p0, v0, a0) = (
            Vector3::new(0.1, -0.2, 0.8),
            Vector3::new(0.4, 0.1, -0.05),
            Vector3::new(-0.3, 0.2, 0.1),
        );
        let p = p0 + v0 * t + a0 * (0.5 * t * t);
        let v = v0 + a0 * t;
        // R = Rz(θ) Ry(β), θ = 0.4 sin 2t, β = 0.3 sin 3t.
        let (th, thd, thdd) = (
            0.4 * (2.0 * t).sin(),
            0.8 * (2.0 * t).cos(),
            -1.6 * (2.0 * t).sin(),
        );
        let (be, bed, bedd) = (
            0.3 * (3.0 * t).sin(),
            0.9 * (3.0 * t).cos(),
            -2.7 * (3.0 * t).sin(),
        );
        let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), th);
        let ry = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), be);
        let y_w = rz * Vector3::y();
        let z = Vector3::z();
        let w = z * thd + y_w * bed;
        let wd = z * thdd + z.cross(&y_w) * (thd * bed) + y_w * bedd;
        let root = Isometry3::from_parts(Translation3::from(p), rz * ry);
        (root, Twist::new(v, w), Twist::new(a0, wd), q, qd, qdd)
    }

    fn momentum(&self, r: &Robot, t: f64) -> Vector3<f64> {
        let (root, tw, _, q, qd, _) = self.at(t);
        r.centroidal_angular_momentum(&root, &tw, &q, &qd).unwrap()
    }
}

#[test]
fn twist_of_the_test_motion_is_consistent() {
    // Sanity of the motion itself: the root's angular velocity is the derivative of its rotation.
    let r = common::paper_robot();
    let m = Motion::new(&r);
    let h = 1e-6;
    let (a, _, _, _, _, _) = m.at(0.7 - h);
    let (b, _, _, _, _, _) = m.at(0.7 + h);
    let (_, tw, _, _, _, _) = m.at(0.7);
    let w_fd = (b.rotation * a.rotation.inverse()).scaled_axis() / (2.0 * h);
    assert!((w_fd - tw.angular).norm() < 1e-8);
}

#[test]
fn central_differences_of_l_converge_at_second_order_to_the_analytic_rate() {
    let r = common::paper_robot();
    let m = Motion::new(&r);
    for &t in &[0.0, 0.37, 1.1] {
        let (root, tw, acc, q, qd, qdd) = m.at(t);
        let exact = r
            .centroidal_angular_momentum_rate(&root, &tw, &acc, &q, &qd, &qdd)
            .unwrap();
        let err =
            |h: f64| ((m.momentum(&r, t + h) - m.momentum(&r, t - h)) / (2.0 * h) - exact).norm();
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
    let m = Motion::new(&r);
    let max_err = |n: usize| {
        let times: Vec<f64> = (0..=n).map(|k| 0.5 * k as f64 / n as f64).collect();
        let l: Vec<Vector3<f64>> = times.iter().map(|&t| m.momentum(&r, t)).collect();
        let rates = momentum_rates(&times, &l).unwrap();
        times
            .iter()
            .zip(&rates)
            .map(|(&t, d)| {
                let (root, tw, acc, q, qd, qdd) = m.at(t);
                (d - r
                    .centroidal_angular_momentum_rate(&root, &tw, &acc, &q, &qd, &qdd)
                    .unwrap())
                .norm()
            })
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
    let m = Motion::new(&r);
    let h = 1e-6;
    let com = |t: f64| {
        let (root, _, _, q, _, _) = m.at(t);
        r.center_of_mass(&root, &q).unwrap()
    };
    let (root, tw, _, q, qd, _) = m.at(0.4);
    let v = r.com_velocity(&root, &tw, &q, &qd).unwrap();
    assert!(((com(0.4 + h) - com(0.4 - h)) / (2.0 * h) - v).norm() < 1e-8);
}
