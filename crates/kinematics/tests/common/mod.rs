//! Shared helpers and proptest strategies for the integration tests.
#![allow(dead_code)]

use nalgebra::{DVector, Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use wrenchwalk_kinematics::{Leg, Robot, RobotMotion, Twist};

/// The committed fixture robot (`cargo xtask fixtures`).
pub(crate) fn fixture_path() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/robots/paper_humanoid.urdf")
}

/// The paper's robot.
pub(crate) fn paper_robot() -> Robot {
    Robot::from_urdf_file(fixture_path()).expect("fixture loads")
}

/// A test URDF under `tests/data`.
pub(crate) fn data(name: &str) -> String {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    std::fs::read_to_string(p).expect("test data")
}

/// The pelvis of the standing fixture robot: hip joints at foot 0.11 + shank 0.42 + thigh 0.42.
pub(crate) fn standing_root() -> Isometry3<f64> {
    Isometry3::translation(0.0, 0.0, 0.95)
}

/// Rotation angle between two poses and translation distance.
pub(crate) fn pose_gap(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation),
    )
}

/// A configuration with every joint uniformly inside its limits (±π when unlimited), from
/// fractions in [0, 1].
pub(crate) fn config_from_fractions(robot: &Robot, fractions: &[f64]) -> DVector<f64> {
    let mut q = robot.zero_configuration();
    for i in 0..robot.dof_count() {
        let j = robot.dof_joint(i).unwrap();
        let (lo, hi) = j.limits.map_or((-3.0, 3.0), |l| (l.lower, l.upper));
        q[i] = lo + (hi - lo) * fractions[i % fractions.len()];
    }
    q
}

/// A world pose from a translation and yaw, roll, pitch.
pub(crate) fn pose(x: f64, y: f64, z: f64, roll: f64, pitch: f64, yaw: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

/// A sole orientation on a slope: yaw about the world z, then a tilt of `tilt` about the
/// horizontal direction at angle `dir`.
pub(crate) fn slope_rotation(yaw: f64, tilt: f64, dir: f64) -> UnitQuaternion<f64> {
    let axis = nalgebra::Unit::new_normalize(Vector3::new(dir.cos(), dir.sin(), 0.0));
    UnitQuaternion::from_axis_angle(&axis, tilt)
        * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw)
}

/// Reachable sole targets relative to a level pelvis for the fixture robot: sole yaw
/// ±0.4 rad, slopes up to 25° in any direction, hip-to-sole heights from a squat to a walk
/// (0.62–0.86 m; the straight leg is 0.95 m),
/// forward/back ±0.08 m and a little sideways.
pub(crate) fn sole_target(side: f64) -> impl Strategy<Value = Isometry3<f64>> {
    (
        -0.08..0.08f64,
        -0.03..0.06f64,
        0.62..0.86f64,
        -0.4..0.4f64,
        0.0..25f64.to_radians(),
        0.0..std::f64::consts::TAU,
    )
        .prop_map(move |(x, dy, h, yaw, tilt, dir)| {
            Isometry3::from_parts(
                Translation3::new(x, side * (0.09 + dy), -h),
                slope_rotation(yaw, tilt, dir),
            )
        })
}

/// A pelvis pose in the world: anywhere nearby, any heading, level.
pub(crate) fn pelvis_pose() -> impl Strategy<Value = Isometry3<f64>> {
    (-2.0..2.0f64, -2.0..2.0f64, 0.5..1.5f64, -3.1..3.1f64)
        .prop_map(|(x, y, z, yaw)| pose(x, y, z, 0.0, 0.0, yaw))
}

/// A smooth whole-body motion: every joint swinging, the root accelerating and turning about
/// two axes (or, with `fixed_root`, held still at one pose); positions, velocities and
/// accelerations in closed form.
pub(crate) struct Smooth {
    q0: DVector<f64>,
    amp: DVector<f64>,
    freq: DVector<f64>,
    phase: DVector<f64>,
    fixed_root: bool,
}

impl Smooth {
    pub(crate) fn new(robot: &Robot, fixed_root: bool) -> Self {
        let n = robot.dof_count();
        let k = |i: usize, a: f64, b: f64| a + b * ((i * 7 + 3) % 11) as f64 / 11.0;
        Self {
            q0: DVector::from_fn(n, |i, _| k(i, -0.3, 0.6)),
            amp: DVector::from_fn(n, |i, _| k(i, 0.1, 0.3)),
            freq: DVector::from_fn(n, |i, _| k(i, 1.0, 3.0)),
            phase: DVector::from_fn(n, |i, _| k(i, 0.0, 6.0)),
            fixed_root,
        }
    }

    pub(crate) fn at(&self, t: f64) -> RobotMotion {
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
        if self.fixed_root {
            let root = pose(0.2, -0.1, 0.9, 0.1, 0.2, -0.3);
            return RobotMotion {
                root,
                root_twist: Twist::zero(),
                root_acceleration: Twist::zero(),
                q,
                qd,
                qdd,
            };
        }
        let (p0, v0, a0) = (
            Vector3::new(0.1, -0.2, 0.8),
            Vector3::new(0.4, 0.1, -0.05),
            Vector3::new(-0.3, 0.2, 0.1),
        );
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
        RobotMotion {
            root: Isometry3::from_parts(
                Translation3::from(p0 + v0 * t + a0 * (0.5 * t * t)),
                rz * ry,
            ),
            root_twist: Twist::new(v0 + a0 * t, w),
            root_acceleration: Twist::new(a0, wd),
            q,
            qd,
            qdd,
        }
    }
}

/// The first free joint of `leg` whose value in `q` is outside its limits widened by `tol`, as
/// `name = value`; `None` when every one is within.
pub(crate) fn joint_outside_limits(
    robot: &Robot,
    leg: &Leg,
    q: &DVector<f64>,
    tol: f64,
) -> Option<String> {
    leg.free_joints().iter().find_map(|&j| {
        let joint = &robot.joints()[j];
        let v = q[joint.dof.unwrap()];
        (!joint.limits.unwrap().contains(v, tol)).then(|| format!("{} = {v}", joint.name))
    })
}
