//! Replays of the generated patterns for the bundled scenarios (paper §8, Fig. 6) on the robot
//! as built, the replay's default (every joint servoed at a real position controller's gains,
//! every servo capped at its URDF effort limit, closed loop): the robot walks to the end, its
//! feet slip less than 5 mm, and the simulated CoM stays within 2 cm of the plan on every
//! axis.
//!
//! Measured as built (5000 N·m/rad, 50 N·m·s/rad, closed loop): every walk with slip under
//! 3.2 mm per foot and the CoM within 1.2 cm of the plan on every axis (docs/validation.md),
//! and slope set 2 the same to 0.5 mm with its pattern perturbed by 1e-8 (where, before the
//! stabiliser's forces were the nearest reserved ones, such noise moved its slip between 1.4
//! and 7.5 mm).
//! Before the stabiliser spread its forces, the foot the CoM was leaving slid 6–8 mm, held at
//! its friction limit by the projection's certificate. Open loop at these gains every walk
//! falls. With the ideal robot's stiff servos open loop (the generator bounding the jerk at
//! 20 m/s³ and keeping within the effort limits), slope sets 1 and 2 walked with slip under
//! 1 mm per foot; before the jerk bound, slope set 2 slid 6.8 mm and its CoM left the plan by
//! 28.7 mm (a knee saturating at 26.1 s); before the torque limits, slope set 1 fell at
//! 16.2 s with the servos capped. With ideal servos (`SimSettings::ideal`, whole-body CoM
//! tracking on, the generator's default swing margin floor): all four walk to the end with
//! slip under 3 mm per foot and the CoM within 1.7 cm of the plan on every axis. Before the
//! floor, slope set 1's left foot slid 7.1 mm in a swing whose yaw-moment margin was 0.1 N·m
//! (2.0 mm with μ doubled in the simulator only: it was friction, not solver creep); before
//! the cylinder tops were meshed, a sole on one had a single contact point and the robot fell
//! at 8.3 s.

use crate::common;

use wrenchwalk_pattern::{Pattern, Scenario};
use wrenchwalk_sim::{ReplayReport, SimSettings, replay};

/// Slip allowed while a foot is in support, m.
const MAX_SLIP: f64 = 5e-3;

fn replay_pattern(name: &str, s: &Scenario, p: &Pattern) -> ReplayReport {
    replay_with(name, s, p, &SimSettings::ideal())
}

fn replay_with(name: &str, s: &Scenario, p: &Pattern, settings: &SimSettings) -> ReplayReport {
    let robot = common::robot(s);
    let reference = common::reference(s, p);
    let report = replay(&robot, &s.terrain, s.gait.friction, &reference, settings).unwrap();
    print_report(name, &report);
    report
}

/// What a replay measured, for the test's output.
fn print_report(name: &str, report: &ReplayReport) {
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
}

/// The scenario's default pattern replayed on the robot as built (the replay's defaults:
/// every joint servoed, the arms, waist, head and toes included, at a real position
/// controller's gains, capped at its URDF effort limit, the loop closed by the stabiliser;
/// [`common::replayed_as_built`]); asserts it
/// walks to the end without slipping.
fn walks(name: &'static str) -> ReplayReport {
    let replayed = common::replayed_as_built(name);
    let (p, report) = (&replayed.0, replayed.1.clone());
    print_report(name, &report);
    assert!(report.fell.is_none(), "{name}: {:?}", report.fell);
    assert_eq!(report.samples.len(), p.samples.len());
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

/// Replays the scenario's default pattern; asserts it walks to the end without slipping and
/// with the simulated CoM within 2 cm of the plan on every axis.
fn walks_on_plan(name: &'static str) {
    let report = walks(name);
    for axis in 0..3 {
        assert!(
            report.com_vs_plan.max[axis] < 0.02,
            "{name} axis {axis}: {:?}",
            report.com_vs_plan.max
        );
    }
}

// The flat walk as built, to the same bounds, is the README's replay command, which the
// wrenchwalk crate's README test runs and holds to them (tests/all_readme_commands.rs): that
// minute of physics runs once in CI, not twice.

#[test]
#[ignore = "slow physics sweep: run by the CI-only stage (cargo test --workspace --release -- --ignored)"]
fn slope_set_2_walks_to_the_end_with_the_com_on_the_plan() {
    walks_on_plan("slope-set-2");
}

#[test]
#[ignore = "slow physics sweep: run by the CI-only stage (cargo test --workspace --release -- --ignored)"]
fn slope_set_1_walks_to_the_end_with_the_com_on_the_plan() {
    walks_on_plan("slope-set-1");
}

#[test]
#[ignore = "slow physics sweep: run by the CI-only stage (cargo test --workspace --release -- --ignored)"]
fn cylinders_walk_to_the_end_with_the_com_on_the_plan() {
    walks_on_plan("cylinders-60deg");
}

/// How far the slip may move when the pattern moves by round-off, m: measured 0.2 mm at most
/// over five noisy copies of slope set 2's pattern; before the stabiliser's forces were the
/// nearest reserved ones, such copies moved it by up to 4.9 mm.
const SLIP_SPREAD: f64 = 5e-4;

/// Slope set 2 as built, its pattern's joint angles, pelvis positions and CoM each moved by
/// up to 1e-8 (rad, m; a fixed pseudo-random sequence): the robot slides within
/// [`SLIP_SPREAD`] of the unperturbed replay, foot by foot. A replay whose slip hangs on
/// round-off would let any change of the generator, however exact, fail the slip bound.
#[test]
#[ignore = "slow physics sweep: run by the CI-only stage (cargo test --workspace --release -- --ignored)"]
fn slope_set_2_slides_alike_with_its_pattern_moved_by_round_off() {
    let base = common::replayed_as_built("slope-set-2");
    let s = common::scenario("slope-set-2");
    let mut reference = common::reference(&s, &base.0);
    // xorshift64: uniform in [-1, 1), the same every run.
    let mut state = 0x9E37_79B9_7F4A_7C15_u64;
    let mut noise = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        1e-8 * ((state >> 11) as f64 / (1u64 << 52) as f64 - 1.0)
    };
    for q in &mut reference.q {
        q.iter_mut().for_each(|v| *v += noise());
    }
    for (c, pelvis) in reference.com.iter_mut().zip(&mut reference.pelvis) {
        c.iter_mut().for_each(|v| *v += noise());
        pelvis
            .translation
            .vector
            .iter_mut()
            .for_each(|v| *v += noise());
    }
    let robot = common::robot(&s);
    let moved = replay(
        &robot,
        &s.terrain,
        s.gait.friction,
        &reference,
        &SimSettings::default(),
    )
    .unwrap();
    print_report("slope set 2, moved by round-off", &moved);
    assert!(moved.fell.is_none(), "{:?}", moved.fell);
    for (side, (a, b)) in ["left", "right"]
        .iter()
        .zip(base.1.slip.iter().zip(&moved.slip))
    {
        assert!(
            (a.max - b.max).abs() < SLIP_SPREAD && b.max < MAX_SLIP,
            "{side} foot: {:.2} mm, {:.2} mm unperturbed",
            b.max * 1e3,
            a.max * 1e3
        );
    }
}

/// The paper's model (CoM fixed at the hip) against whole-body CoM tracking, on flat ground:
/// tracking brings the simulated CoM several times closer to the plan on every axis.
#[test]
#[ignore = "slow physics sweep: run by the CI-only stage (cargo test --workspace --release -- --ignored)"]
fn whole_body_com_tracking_brings_the_simulated_com_onto_the_plan() {
    let s = common::scenario("flat");
    let on = replay_pattern("flat, tracking", &s, &common::pattern_with(&s, true));
    let off = replay_pattern("flat, CoM at the hip", &s, &common::pattern_with(&s, false));
    for axis in 0..3 {
        assert!(
            on.com_vs_plan.max[axis] < off.com_vs_plan.max[axis]
                && on.com_vs_plan.rms[axis] < off.com_vs_plan.rms[axis],
            "axis {axis}: on {:?} off {:?}",
            on.com_vs_plan,
            off.com_vs_plan
        );
    }
    // Off, the plan's CoM is not the robot's: the simulation follows the robot's.
    assert!(off.plan_vs_commanded.max.norm() > 0.02);
    assert!(on.plan_vs_commanded.max.norm() < 1e-3);
}
