//! Replays of the generated patterns for the bundled scenarios.

mod common;

use wrenchwalk_sim::{SimSettings, replay};

fn run(name: &str) {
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
    println!(
        "{name}: fell {:?}\n slip L {:?}\n slip R {:?}\n com vs plan max {:?} rms {:?}\n com vs commanded max {:?} rms {:?}\n plan vs commanded max {:?}\n joint {:?}\n {} steps, {:.2} s wall, rtf {:.2}",
        report.fell,
        report.slip[0],
        report.slip[1],
        report.com_vs_plan.max.as_slice(),
        report.com_vs_plan.rms.as_slice(),
        report.com_vs_commanded.max.as_slice(),
        report.com_vs_commanded.rms.as_slice(),
        report.plan_vs_commanded.max.as_slice(),
        report.max_joint_error,
        report.steps,
        report.wall_time,
        report.real_time_factor()
    );
    assert!(report.fell.is_none(), "{name}: {:?}", report.fell);
}

#[test]
fn flat_walks() {
    run("flat");
}
