//! The stabiliser: its commands stay inside the support's exact contact wrench cone whatever
//! it is asked (certified force by force), and closing the loop keeps a walk with soft servos
//! on its plan where playing the same angles open loop strays; pushes act on the pelvis.

use crate::common;

use common::{fixture_robot as robot, flat_ground as flat, stand};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};
use proptest::prelude::*;
use wrenchwalk_cone::FlatSole;
use wrenchwalk_distance::{AutoProjector, WarmStart};
use wrenchwalk_sim::{Push, ReplayReport, SimSettings, Stabiliser, command_wrench, replay};

/// Servos of a position-controlled humanoid (10⁴ N·m/rad, 300 N·m·s/rad) capped at the URDF's
/// effort limits, as the replay's defaults will be.
fn soft(stabiliser: Option<Stabiliser>, push: Option<Push>) -> SimSettings {
    SimSettings {
        stiffness: 1e4,
        damping: 300.0,
        effort_limits: true,
        stabiliser,
        push,
        hold_time: 0.0,
        // Standing still, every joint would be welded: servo them all.
        weld_constant_joints: false,
        ..SimSettings::default()
    }
}

fn run(settings: &SimSettings, seconds: f64) -> ReplayReport {
    let robot = robot();
    replay(&robot, &flat(), 0.8, &stand(&robot, seconds), settings).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Two soles anywhere, tilted and turned, any friction, any desired wrench (inside or far
    /// outside the cone): every commanded force is inside its friction cone, and the forces
    /// make the commanded wrench.
    #[test]
    fn commands_never_leave_the_cone(
        x in -0.3..0.3f64, yaw in -0.5..0.5f64, tilt in -0.3..0.3f64, mu in 0.1..1.2f64, length in 0.02..2.0f64,
        w in prop::array::uniform6(-2000.0..2000.0f64),
    ) {
        let sole = FlatSole::new(0.31, 0.14).unwrap();
        let turn = UnitQuaternion::from_euler_angles(tilt, 0.0, yaw);
        let left = Isometry3::from_parts(Translation3::new(x, 0.1, 0.0), turn);
        let right = Isometry3::from_parts(Translation3::new(-x, -0.1, 0.05), UnitQuaternion::identity());
        let mut contacts = sole.contacts(&left, mu).unwrap().to_vec();
        contacts.extend(sole.contacts(&right, mu).unwrap());
        let desired = Vector6::from_row_slice(&w);
        let c = command_wrench(&AutoProjector::default(), contacts, &desired, length, &mut WarmStart::default()).unwrap();
        let mut total = Vector6::zeros();
        for (contact, f) in c.contacts.iter().zip(&c.forces) {
            prop_assert!(contact.force_in_cone(f, 1e-9), "{f:?} outside at {:?}", contact.position());
            total += wrenchwalk_cone::wrench(*f, contact.position().cross(f));
        }
        prop_assert!((total - c.wrench).norm() <= 1e-6 * desired.norm().max(1.0));
        // The nearest feasible wrench (about the contacts' centroid, moments over ℓ, where the
        // projection measures) is no farther from the desired one than doing nothing, and
        // the correction is that distance.
        let centroid = wrenchwalk_cone::centroid(&c.contacts);
        let weigh = |w: &Vector6<f64>| {
            let mut v = wrenchwalk_cone::shift_reference(w, &Vector3::zeros(), &centroid);
            v.fixed_rows_mut::<3>(3).unscale_mut(length);
            v
        };
        prop_assert!(c.correction <= weigh(&desired).norm() * (1.0 + 1e-9));
        let gap = (weigh(&desired) - weigh(&c.wrench)).norm();
        prop_assert!((gap - c.correction).abs() <= 1e-6 * weigh(&desired).norm().max(1.0), "{gap} vs {}", c.correction);
    }
}

/// The flat walk with servos of a position-controlled humanoid capped at their effort limits:
/// open loop the CoM strays centimetres from the plan and the feet slide; closed loop it walks
/// within 2 cm of the plan per axis, the feet within 5 mm, every command inside the cone.
/// (Measured: open loop CoM max 24/62/6 mm, slip 13 mm; closed loop 8/14/2 mm, 3.2 mm.)
#[test]
#[ignore = "two 25 s replays of the flat walk: CI-only stage (cargo test --workspace -- --ignored)"]
fn closing_the_loop_keeps_a_soft_servoed_walk_on_its_plan() {
    let s = common::scenario("flat");
    let robot = common::robot(&s);
    let reference = common::reference(&s, &common::pattern(&s));
    let walk = |stabiliser| {
        let settings = SimSettings {
            weld_constant_joints: true,
            hold_time: 0.5,
            ..soft(stabiliser, None)
        };
        replay(&robot, &s.terrain, s.gait.friction, &reference, &settings).unwrap()
    };
    let open = walk(None);
    let closed = walk(Some(Stabiliser::default()));
    println!(
        "CoM − plan max: open {:?} mm, slip {:.1} mm; closed {:?} mm, slip {:.1} mm",
        1e3 * open.com_vs_plan.max,
        1e3 * open.max_slip(),
        1e3 * closed.com_vs_plan.max,
        1e3 * closed.max_slip()
    );
    assert!(open.stabiliser.is_none());
    assert!(closed.fell.is_none(), "{:?}", closed.fell);
    assert!(
        closed.com_vs_plan.max.amax() < 0.02,
        "{:?}",
        closed.com_vs_plan.max
    );
    assert!(closed.max_slip() < 5e-3, "{}", closed.max_slip());
    assert!(
        closed.com_vs_plan.max.amax() < open.com_vs_plan.max.amax(),
        "closed {:?} open {:?}",
        closed.com_vs_plan.max,
        open.com_vs_plan.max
    );
    let summary = closed.stabiliser.expect("closed loop");
    assert!(summary.commands > 20_000, "{summary:?}");
    assert!(summary.max_friction_excess <= 1e-6, "{summary:?}");
    assert!(summary.min_normal_force >= 0.0, "{summary:?}");
    assert!(summary.max_resultant_error <= 1e-6, "{summary:?}");
}

/// A push moves the robot: standing open loop with soft servos, 10 N·s forward at the pelvis
/// is absorbed and 40 N·s topples it (measured: it falls about 1 s after the push).
#[test]
#[ignore = "two 3 s replays with every joint servoed: CI-only stage (cargo test --workspace -- --ignored)"]
fn a_hard_push_topples_a_standing_robot_and_a_light_one_does_not() {
    let push = |j: f64| {
        Some(Push {
            time: 0.5,
            duration: 0.1,
            impulse: Vector3::new(j, 0.0, 0.0),
        })
    };
    assert!(run(&soft(None, push(10.0)), 3.0).fell.is_none());
    let fell = run(&soft(None, push(40.0)), 3.0)
        .fell
        .expect("40 N·s topples it");
    assert!(fell.time > 0.6, "{fell:?}");
}
