//! The stabiliser: its commands stay inside the support's exact contact wrench cone whatever
//! it is asked (certified force by force), and closing the loop keeps a walk with soft servos
//! on its plan where playing the same angles open loop strays; pushes act on the pelvis.

use crate::common;

use common::{fixture_robot as robot, flat_ground as flat, stand};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3, Vector6};
use proptest::prelude::*;
use wrenchwalk_cone::FlatSole;
use wrenchwalk_cone::{Contact, FrictionModel, WrenchCone};
use wrenchwalk_distance::{AutoProjector, ClarabelProjector, ConeProjector, WarmStart};
use wrenchwalk_sim::{FRICTION_RESERVE, Push, ReplayReport, SimSettings, command_wrench, replay};

/// Open loop, every joint servoed at 10⁴ N·m/rad and 300 N·m·s/rad, capped at the URDF's
/// effort limits (standing still, every joint would otherwise be welded).
fn soft(push: Option<Push>) -> SimSettings {
    SimSettings {
        stiffness: 1e4,
        damping: 300.0,
        stabiliser: None,
        push,
        hold_time: 0.0,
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
        let contacts = sole.contacts_at(&[left, right], mu).unwrap();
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

/// The largest share of its friction any commanded force asks for, `‖f_t‖ / (μ f_n)`.
fn largest_friction_share(contacts: &[Contact], forces: &[Vector3<f64>]) -> f64 {
    contacts
        .iter()
        .zip(forces)
        .map(|(c, f)| {
            let normal = f.dot(&c.normal());
            let tangential = (f - normal * c.normal()).norm();
            if tangential <= 1e-9 * f.norm().max(1e-9) {
                0.0
            } else {
                tangential / (c.friction() * normal)
            }
        })
        .fold(0.0, f64::max)
}

/// Whether the contacts with their friction scaled by `share` can bear `w` (moment about the
/// world origin), decided by Clarabel's conic program: independent of the native solver that
/// picked the forces.
fn bears_with_share(contacts: &[Contact], w: &Vector6<f64>, share: f64) -> bool {
    let reduced: Vec<Contact> = contacts
        .iter()
        .map(|c| Contact::new(c.position(), c.normal(), share * c.friction()).unwrap())
        .collect();
    let cone = WrenchCone::new(&reduced, Vector3::zeros(), FrictionModel::Exact).unwrap();
    let p = ClarabelProjector::default().project(&cone, w).unwrap();
    p.distance <= 1e-8 * w.norm().max(1.0)
}

/// A sole `x` ahead of the other, 3 cm up and pitched by `tilt`, the other flat, both of
/// friction `mu`; and a wish of 735 N up (a 75 kg robot's weight) with a horizontal `push` at
/// a CoM 0.8 m above the soles' middle, plus a turning moment `turn` (N·m).
fn stance_and_wish(
    x: f64,
    tilt: f64,
    mu: f64,
    push: [f64; 2],
    turn: f64,
) -> (Vec<Contact>, Vector6<f64>) {
    let sole = FlatSole::new(0.31, 0.14).unwrap();
    let pitched = UnitQuaternion::from_euler_angles(0.0, tilt, 0.0);
    let left = Isometry3::from_parts(Translation3::new(x, 0.1, 0.03), pitched);
    let right = Isometry3::translation(0.0, -0.1, 0.0);
    let contacts = sole.contacts_at(&[left, right], mu).unwrap();
    let force = Vector3::new(push[0], push[1], 735.0);
    let com = Vector3::new(0.5 * x, 0.0, 0.8);
    let moment = com.cross(&force) + Vector3::new(0.0, 0.0, turn);
    (contacts, wrenchwalk_cone::wrench(force, moment))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A tilted sole and a flat one, any friction, a desired wrench of the robot's weight with
    /// any horizontal push and turning moment: the commanded forces ask each contact for at
    /// most [`FRICTION_RESERVE`] of its friction when the commanded wrench allows it (decided
    /// by Clarabel), and otherwise for no more than the wrench needs (to the bisection's
    /// 0.2 / 2⁶): with a share 0.004 smaller the contacts could not bear it.
    #[test]
    fn forces_keep_a_friction_reserve_when_the_wrench_allows(
        x in 0.0..0.3f64, tilt in -0.3..0.3f64, mu in 0.3..1.0f64,
        push in prop::array::uniform2(-300.0..300.0f64), turn in -40.0..40.0f64,
    ) {
        let (contacts, desired) = stance_and_wish(x, tilt, mu, push, turn);
        let c = command_wrench(&AutoProjector::default(), contacts, &desired, 0.1, &mut WarmStart::default()).unwrap();
        let share = largest_friction_share(&c.contacts, &c.forces);
        prop_assert!(share <= 1.0 + 1e-9, "{share}");
        if bears_with_share(&c.contacts, &c.wrench, FRICTION_RESERVE * (1.0 - 1e-6)) {
            prop_assert!(share <= FRICTION_RESERVE + 1e-6, "asked for {share} where {FRICTION_RESERVE} would do");
        } else if share > FRICTION_RESERVE + 0.004 {
            prop_assert!(!bears_with_share(&c.contacts, &c.wrench, share - 0.004), "asked for {share}, more than needed");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { max_global_rejects: 100_000, ..ProptestConfig::with_cases(64) })]

    /// The same double support as above asked for two desired wrenches a millinewton apart
    /// (both borne with a quarter of the friction to spare, decided by Clarabel): the forces
    /// commanded differ by little more than the wrenches do. A certificate of the projection
    /// alone can jump by hundreds of newtons between such neighbours, and fed forward that
    /// jump is what made feet slide.
    #[test]
    fn neighbouring_wishes_get_neighbouring_forces(
        x in 0.0..0.3f64, tilt in -0.3..0.3f64, mu in 0.3..1.0f64,
        push in prop::array::uniform2(-300.0..300.0f64), turn in -40.0..40.0f64,
        nudge in prop::array::uniform6(-1.0..1.0f64),
    ) {
        let (contacts, desired) = stance_and_wish(x, tilt, mu, push, turn);
        prop_assume!(bears_with_share(&contacts, &desired, 0.75 * FRICTION_RESERVE));
        let delta = 1e-3 * Vector6::from_row_slice(&nudge).normalize();
        let command = |d: &Vector6<f64>| {
            command_wrench(&AutoProjector::default(), contacts.clone(), d, 0.1, &mut WarmStart::default()).unwrap()
        };
        let (a, b) = (command(&desired), command(&(desired + delta)));
        let moved: f64 = a.forces.iter().zip(&b.forces).map(|(f, g)| (f - g).norm_squared()).sum::<f64>().sqrt();
        prop_assert!(moved <= 0.1, "forces moved {moved} N for a wish moved 1 mN");
    }
}

/// Two soles side by side bearing the weight over their centroid: the spread forces are the
/// least-squares ones, the weight shared equally by the eight corners, no friction asked for.
#[test]
fn a_centred_weight_is_shared_equally() {
    let sole = FlatSole::new(0.31, 0.14).unwrap();
    let feet = [0.1, -0.1].map(|y| Isometry3::translation(0.1, y, 0.0));
    let contacts = sole.contacts_at(&feet, 0.7).unwrap();
    let centre = Vector3::new(0.1, 0.0, 0.8);
    let force = Vector3::new(0.0, 0.0, 800.0);
    let desired = wrenchwalk_cone::wrench(force, centre.cross(&force));
    let c = command_wrench(
        &AutoProjector::default(),
        contacts,
        &desired,
        0.1,
        &mut WarmStart::default(),
    )
    .unwrap();
    assert!(c.correction < 1e-9, "{}", c.correction);
    for f in &c.forces {
        assert!((f - Vector3::new(0.0, 0.0, 100.0)).norm() < 1e-6, "{f:?}");
    }
}

/// Slope set 1 with the replay's defaults, the robot as built (servos of a real humanoid's
/// position controllers, capped at the URDF's effort limits, every joint servoed): closed
/// loop it walks within 2 cm of the plan per axis, the feet slipping under 5 mm, every command
/// certified inside the cone; open loop at the same gains it falls. (The closed-loop replay is
/// the scenario sweep's, made once per binary; the flat walk's, the README's, is held to the
/// same bounds by the wrenchwalk crate's README test. Measured: closed loop CoM max 7/8/3 mm,
/// slip 2.5 mm; open loop it tips past 30° at 8.5 s.)
#[test]
#[ignore = "a 40 s replay of slope set 1 as built: CI-only stage (cargo test --workspace --release -- --ignored)"]
fn closing_the_loop_walks_a_robot_as_built_that_falls_open_loop() {
    let s = common::scenario("slope-set-1");
    // The closed-loop replay is the scenario sweep's (tests/scenarios.rs), made once.
    let replayed = common::replayed_as_built("slope-set-1");
    let (pattern, closed) = (&replayed.0, &replayed.1);
    let open = replay(
        &common::robot(&s),
        &s.terrain,
        s.gait.friction,
        &common::reference(&s, pattern),
        &SimSettings {
            stabiliser: None,
            ..SimSettings::default()
        },
    )
    .unwrap();
    println!(
        "closed loop: CoM − plan max {:?} mm, slip {:.1} mm; open loop: fell {:?}",
        1e3 * closed.com_vs_plan.max,
        1e3 * closed.max_slip(),
        open.fell
    );
    assert!(open.stabiliser.is_none());
    assert!(open.fell.is_some(), "open loop at a real robot's gains");
    assert!(closed.fell.is_none(), "{:?}", closed.fell);
    assert!(
        closed.com_vs_plan.max.amax() < 0.02,
        "{:?}",
        closed.com_vs_plan.max
    );
    assert!(closed.max_slip() < 5e-3, "slip {}", closed.max_slip());
    let summary = closed.stabiliser.as_ref().expect("closed loop");
    assert!(summary.commands > 20_000, "{summary:?}");
    assert!(summary.max_friction_excess <= 1e-6, "{summary:?}");
    assert!(summary.min_normal_force >= 0.0, "{summary:?}");
    assert!(summary.max_resultant_error <= 1e-6, "{summary:?}");
}

/// A 30 N·s push at the pelvis mid double support (300 N for 0.1 s at 4 s, to the right,
/// toward the foot the CoM is leaving) on the flat walk, as built: closed loop the robot
/// brings its CoM back over the next support in time and walks on through the next step;
/// open loop it falls (at these gains it does unpushed too: the test above). (Pushed the other way, toward the next support,
/// the capture point lands beyond that sole's outer edge: no ankle strategy recovers that
/// without a step, and neither loop does.)
#[test]
#[ignore = "a 9 s replay of the flat walk as built: CI-only stage (cargo test --workspace --release -- --ignored)"]
fn closing_the_loop_recovers_from_a_push_mid_double_support() {
    let s = common::scenario("flat");
    let robot = common::robot(&s);
    let mut reference = common::reference(&s, &common::pattern(&s));
    // Through the push's double support, the next step and into the double support after it.
    let keep = reference.times.iter().take_while(|&&t| t <= 8.3).count();
    reference.times.truncate(keep);
    reference.q.truncate(keep);
    reference.pelvis.truncate(keep);
    reference.com.truncate(keep);
    reference.support.truncate(keep);
    assert_eq!(reference.support.last(), Some(&[true, true]));
    let push = Some(Push {
        time: 4.0,
        duration: 0.1,
        impulse: Vector3::new(0.0, -30.0, 0.0),
    });
    let walk = |settings: &SimSettings| {
        replay(&robot, &s.terrain, s.gait.friction, &reference, settings).unwrap()
    };
    let closed = walk(&SimSettings {
        push,
        ..SimSettings::default()
    });
    let open = walk(&SimSettings {
        push,
        stabiliser: None,
        ..SimSettings::default()
    });
    println!(
        "pushed: closed loop CoM − plan max {:?} mm; open loop fell {:?}",
        1e3 * closed.com_vs_plan.max,
        open.fell
    );
    assert!(closed.fell.is_none(), "{:?}", closed.fell);
    assert!(open.fell.is_some(), "open loop, pushed");
    // Back on the plan by the end: within 2 cm at the last sample.
    let last = closed.samples.last().unwrap();
    assert!(
        (last.simulated_com - last.planned_com).amax() < 0.02,
        "{last:?}"
    );
}

/// A push moves the robot: standing open loop with soft servos, 10 N·s forward at the pelvis
/// is absorbed and 40 N·s topples it (measured: it falls about 1 s after the push).
#[test]
#[ignore = "two 3 s replays with every joint servoed: CI-only stage (cargo test --workspace --release -- --ignored)"]
fn a_hard_push_topples_a_standing_robot_and_a_light_one_does_not() {
    let push = |j: f64| {
        Some(Push {
            time: 0.5,
            duration: 0.1,
            impulse: Vector3::new(j, 0.0, 0.0),
        })
    };
    assert!(run(&soft(push(10.0)), 3.0).fell.is_none());
    let fell = run(&soft(push(40.0)), 3.0).fell.expect("40 N·s topples it");
    assert!(fell.time > 0.6, "{fell:?}");
}
