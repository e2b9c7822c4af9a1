//! Swing-foot strikes: a foot that touches the terrain again before its planned landing is
//! reported, with how early; a foot that never leaves the ground is not.

use crate::common;

use common::{empty_reference, fixture_robot as robot, flat_ground, push_sample, smooth};
use nalgebra::Isometry3;
use wrenchwalk_kinematics::Robot;
use wrenchwalk_sim::{Reference, SimSettings, replay};

/// The CoM moves over the right foot (0–1 s, smoothly); the left foot rises `lift` m (1.2–1.4 s) and
/// comes back down (1.6–1.8 s); the plan says it is off the ground from 1.2 s to 2.5 s.
fn step_in_place(robot: &Robot, lift: f64) -> Reference {
    let legs = robot.default_legs().unwrap();
    let right = Isometry3::translation(0.0, -0.09, 0.0);
    let (dt, n) = (0.005, 601);
    let mut q = robot.zero_configuration();
    let mut r = empty_reference(robot);
    // The pelvis offset that puts the whole-body CoM over the right sole, both feet down.
    let mut shift = -0.09;
    for _ in 0..20 {
        let pelvis = Isometry3::translation(0.0, shift, 0.85);
        legs[0]
            .solve(
                robot,
                &pelvis,
                &Isometry3::translation(0.0, 0.09, 0.0),
                &mut q,
            )
            .unwrap();
        legs[1].solve(robot, &pelvis, &right, &mut q).unwrap();
        shift += -0.09 - robot.center_of_mass(&pelvis, &q).unwrap().y;
    }
    for k in 0..n {
        let t = k as f64 * dt;
        let left = Isometry3::translation(
            0.0,
            0.09,
            lift * (smooth(t, 1.2, 1.4) - smooth(t, 1.6, 1.8)),
        );
        let pelvis = Isometry3::translation(0.0, shift * smooth(t, 0.0, 1.0), 0.85);
        legs[0].solve(robot, &pelvis, &left, &mut q).unwrap();
        legs[1].solve(robot, &pelvis, &right, &mut q).unwrap();
        push_sample(
            &mut r,
            robot,
            t,
            pelvis,
            &q,
            [!(1.2..2.5).contains(&t), true],
        );
    }
    r
}

#[test]
fn an_early_landing_is_a_strike_and_a_foot_left_down_is_not() {
    let robot = robot();
    let ground = flat_ground();
    let settings = SimSettings::ideal();

    let lifted = replay(
        &robot,
        &ground,
        0.5,
        &step_in_place(&robot, 0.03),
        &settings,
    )
    .unwrap();
    assert!(lifted.fell.is_none(), "{:?}", lifted.fell);
    let strike = lifted.swing_strikes[0].expect("the left foot came down early");
    println!("lifted: {strike:?}");
    // Down by about 1.8 s, planned at 2.5 s: about 0.7 s early.
    assert!(strike.time > 1.6 && strike.time < 1.85, "{strike:?}");
    assert!(
        (strike.lead - (2.5 - strike.time)).abs() < 0.01,
        "{strike:?}"
    );
    assert!(lifted.swing_strikes[1].is_none());

    let kept = replay(&robot, &ground, 0.5, &step_in_place(&robot, 0.0), &settings).unwrap();
    assert!(kept.fell.is_none(), "{:?}", kept.fell);
    assert_eq!(kept.swing_strikes, [None, None]);
}
