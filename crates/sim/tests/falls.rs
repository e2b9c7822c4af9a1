//! Fall detection can fail: a pattern that drives the CoM past the toes falls in replay, at a
//! time after the CoM has left the middle of the feet; the same motion kept inside the feet
//! stands; standing still, the simulated CoM sits on the commanded one and the feet stay put.

use crate::common;

use common::{empty_reference, fixture_robot as robot, flat_ground as flat, push_sample, smooth};
use nalgebra::{Isometry3, Vector3};
use wrenchwalk_kinematics::Robot;
use wrenchwalk_sim::{FallReason, Reference, SimSettings, replay};

const SOLE_HALF_LENGTH: f64 = 0.155;

/// Both feet flat under the hips; the pelvis, 0.85 m up, slides forward by `shift` over 1 s
/// (smoothstep), then holds for 1 s. Joint angles by leg IK; planned CoM by forward kinematics.
fn lean(robot: &Robot, shift: f64) -> Reference {
    let legs = robot.default_legs().unwrap();
    let soles = [
        Isometry3::translation(0.0, 0.09, 0.0),
        Isometry3::translation(0.0, -0.09, 0.0),
    ];
    let (dt, n) = (0.005, 401);
    let mut q = robot.zero_configuration();
    let mut r = empty_reference(robot);
    for k in 0..n {
        let t = k as f64 * dt;
        let pelvis = Isometry3::translation(shift * smooth(t, 0.0, 1.0), 0.0, 0.85);
        for (leg, sole) in legs.iter().zip(&soles) {
            leg.solve(robot, &pelvis, sole, &mut q).unwrap();
        }
        push_sample(&mut r, robot, t, pelvis, &q, [true, true]);
    }
    r
}

#[test]
fn com_driven_past_the_toes_falls() {
    let robot = robot();
    let reference = lean(&robot, 0.28);
    let past = reference
        .com
        .iter()
        .zip(&reference.times)
        .find(|(c, _)| c.x > SOLE_HALF_LENGTH)
        .map(|(_, t)| *t)
        .expect("the planned CoM passes the toes");
    let report = replay(&robot, &flat(), 0.5, &reference, &SimSettings::ideal()).unwrap();
    let fall = report.fell.expect("the robot falls");
    println!(
        "CoM past the toes at {past:.3} s; fell at {:.3} s: {}",
        fall.time, fall.reason
    );
    assert!(
        matches!(
            fall.reason,
            FallReason::Tilt { .. } | FallReason::BodyContact { .. }
        ),
        "{:?}",
        fall.reason
    );
    // It tips over the toes, not before the CoM is well forward.
    let forward = reference
        .com
        .iter()
        .zip(&reference.times)
        .find(|(c, _)| c.x > 0.5 * SOLE_HALF_LENGTH)
        .map(|(_, t)| *t)
        .unwrap();
    assert!(
        fall.time > forward,
        "fell at {} before {forward}",
        fall.time
    );
    assert!(fall.time < reference.duration() + 0.5);
    assert!(
        report.samples.len() < reference.len(),
        "stopped at the fall"
    );
}

#[test]
fn the_same_lean_inside_the_feet_stands() {
    let robot = robot();
    let reference = lean(&robot, 0.04);
    assert!(reference.com.iter().all(|c| c.x < 0.5 * SOLE_HALF_LENGTH));
    let report = replay(&robot, &flat(), 0.5, &reference, &SimSettings::ideal()).unwrap();
    assert!(report.fell.is_none(), "{:?}", report.fell);
    assert_eq!(report.samples.len(), reference.len());
    // The reference's CoM is the commanded one here: the two deviations agree.
    assert_eq!(report.com_vs_plan, report.com_vs_commanded);
    println!(
        "lean 4 cm: CoM max {:?} m, slip {:.2e} {:.2e} m",
        report.com_vs_commanded.max.as_slice(),
        report.slip[0].max,
        report.slip[1].max
    );
    assert!(report.com_vs_commanded.max.norm() < 0.01);
    assert!(report.max_slip() < 2e-4);
}

#[test]
#[ignore = "slow physics (seconds of simulated standing): CI-only stage (cargo test --workspace --release -- --ignored)"]
fn standing_still_the_com_stays_on_the_commanded_one() {
    let robot = robot();
    let reference = lean(&robot, 0.0);
    // Every joint servoed (none welded, though none moves): the servos carry the weight.
    let report = common::replay_all_servoed(&robot, &reference, false);
    assert!(report.fell.is_none());
    let last = report.samples.last().unwrap();
    let off: Vector3<f64> = last.simulated_com - last.commanded_com;
    println!(
        "standing: CoM off by {:?} m, slip {:.2e} m, joint error {:?}",
        off.as_slice(),
        report.max_slip(),
        report.max_joint_error
    );
    // Servo sag under the robot's weight only: a few millimetres, and no drift sideways.
    assert!(off.xy().norm() < 3e-3 && off.z.abs() < 5e-3);
    assert!(report.max_slip() < 2e-4);
    let peak = report.max_joint_error.expect("servoed joints");
    assert!(peak.error > 0.0 && peak.error < 0.01, "{peak:?}");
    assert_eq!(report.slip[0].supports, 1);
}
