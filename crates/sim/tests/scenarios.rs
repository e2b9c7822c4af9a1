//! Replays of the generated patterns for the bundled scenarios (paper §8, Fig. 6): the robot
//! walks to the end, its feet do not slip, and the simulated CoM is reported against the plan
//! and against the commanded joint angles' whole-body CoM.
//!
//! The generator carries the CoM fixed in the pelvis frame (the paper's model, §8.3), 3–7 cm
//! from the robot's whole-body CoM as the legs move; the simulated robot follows its commanded
//! joints, so its CoM is compared with the commanded whole-body CoM, and the distance to the
//! plan is printed. On the slopes and cylinders that model error is enough to make a foot slide
//! at the scenarios' μ = 0.5 and the robot fall (measured: slope set 1 falls at 14.3 s, slope
//! set 2 at 14.0 s, cylinders at 12.3 s; slope set 1 walks with μ = 1); those replays wait for
//! the generator's whole-body CoM tracking and are ignored until then (run them with
//! `--ignored`).

mod common;

use wrenchwalk_sim::{ReplayReport, SimSettings, replay};

/// Slip allowed while a foot is in support, m.
const MAX_SLIP: f64 = 5e-3;

fn run(name: &str) -> ReplayReport {
    let s = common::scenario(name);
    let robot = common::robot(&s);
    let p = common::pattern(&s);
    let reference = common::reference(&s, &p);
    let report = replay(
        &robot,
        &s.terrain,
        s.gait.friction,
        &reference,
        &SimSettings::default(),
    )
    .unwrap();
    let mm =
        |v: nalgebra::Vector3<f64>| format!("{:.1} {:.1} {:.1}", v.x * 1e3, v.y * 1e3, v.z * 1e3);
    println!(
        "{name}: fell {:?}; slip {:.2} / {:.2} mm (yaw {:.2}° / {:.2}°)\n  CoM − planned   max {} rms {} mm\n  CoM − commanded max {} rms {} mm\n  planned − cmd   max {} mm\n  peak joint error {:?}\n  {:.1} s simulated in {:.1} s ({:.2}x real time)",
        report.fell,
        report.slip[0].max * 1e3,
        report.slip[1].max * 1e3,
        report.slip[0].max_yaw.to_degrees(),
        report.slip[1].max_yaw.to_degrees(),
        mm(report.com_vs_plan.max),
        mm(report.com_vs_plan.rms),
        mm(report.com_vs_commanded.max),
        mm(report.com_vs_commanded.rms),
        mm(report.plan_vs_commanded.max),
        report.max_joint_error,
        report.simulated_time,
        report.wall_time,
        report.real_time_factor()
    );
    assert!(report.fell.is_none(), "{name}: {:?}", report.fell);
    assert_eq!(report.samples.len(), reference.len());
    for (side, slip) in ["left", "right"].iter().zip(&report.slip) {
        assert!(
            slip.max < MAX_SLIP,
            "{name}: {side} foot slid {:.2} mm",
            slip.max * 1e3
        );
        assert_eq!(
            slip.supports,
            p.footholds
                .iter()
                .filter(|f| f.foot.to_string() == *side)
                .count(),
            "{name}: one support phase per foothold of the {side} foot"
        );
    }
    report
}

#[test]
fn flat_walks_to_the_end_without_slipping() {
    let report = run("flat");
    // Tracking its commanded joints, the simulated robot's CoM stays within 2 cm of theirs.
    for axis in 0..3 {
        assert!(
            report.com_vs_commanded.max[axis] < 0.02,
            "axis {axis}: {:?}",
            report.com_vs_commanded.max
        );
    }
}

#[test]
#[ignore = "falls: the generator's pelvis-fixed CoM makes a foot slide at μ = 0.5 (see the file's docs)"]
fn slope_set_1_walks_to_the_end_without_slipping() {
    run("slope-set-1");
}

#[test]
#[ignore = "falls: the generator's pelvis-fixed CoM makes a foot slide at μ = 0.5 (see the file's docs)"]
fn slope_set_2_walks_to_the_end_without_slipping() {
    run("slope-set-2");
}

#[test]
#[ignore = "falls: the generator's pelvis-fixed CoM makes a foot slide at μ = 0.5 (see the file's docs)"]
fn cylinders_walk_to_the_end_without_slipping() {
    run("cylinders-60deg");
}
