//! Shared by the replay tests: scenarios, generated patterns, and a pattern as a [`Reference`].

#![allow(dead_code)]

use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, OnceLock};

use nalgebra::{DVector, Isometry3};
use wrenchwalk_kinematics::Robot;
use wrenchwalk_pattern::{Options, Pattern, Scenario, generate};
use wrenchwalk_sim::{Reference, ReplayReport, SimSettings, replay};

/// A bundled scenario by name.
pub(crate) fn scenario(name: &str) -> Scenario {
    Scenario::from_file(format!(
        "{}/../../fixtures/scenarios/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// The scenario's robot.
pub(crate) fn robot(s: &Scenario) -> Robot {
    Robot::from_urdf_file(&s.robot.urdf).unwrap()
}

/// The pattern the generator makes for a scenario, with the default solver and options
/// (whole-body CoM tracking on).
pub(crate) fn pattern(s: &Scenario) -> Pattern {
    pattern_with(s, true)
}

/// The same with whole-body CoM tracking on or off (off: the paper's CoM fixed at the hip).
pub(crate) fn pattern_with(s: &Scenario, whole_body_com: bool) -> Pattern {
    let options = Options {
        whole_body_com,
        ..Options::default()
    };
    generate(s, &wrenchwalk_distance::AutoProjector::default(), &options)
        .unwrap()
        .pattern
}

/// A generated pattern as what the simulator plays.
pub(crate) fn reference(s: &Scenario, p: &Pattern) -> Reference {
    Reference {
        times: p.samples.iter().map(|x| x.t).collect(),
        joint_names: p.joint_names.clone(),
        q: p.samples.iter().map(|x| x.q.clone()).collect(),
        pelvis: p.samples.iter().map(|x| x.pelvis).collect(),
        com: p.samples.iter().map(|x| x.com.position).collect(),
        support: p
            .samples
            .iter()
            .map(|x| [x.left_foothold.is_some(), x.right_foothold.is_some()])
            .collect(),
        sole_links: [s.robot.left_sole.clone(), s.robot.right_sole.clone()],
    }
}

/// A bundled scenario's default pattern replayed on the robot as built (the replay's
/// defaults, [`SimSettings::default`]), once per test binary: the scenario sweep and the
/// stabiliser's tests assert on the same replay, which takes minutes. A test that asks while
/// another is replaying the same scenario waits for that replay.
pub(crate) fn replayed_as_built(name: &'static str) -> Arc<(Pattern, ReplayReport)> {
    type Replays = Mutex<BTreeMap<&'static str, Arc<OnceLock<Arc<(Pattern, ReplayReport)>>>>>;
    static REPLAYS: OnceLock<Replays> = OnceLock::new();
    let slot = REPLAYS
        .get_or_init(Default::default)
        .lock()
        .unwrap()
        .entry(name)
        .or_default()
        .clone();
    slot.get_or_init(|| {
        let s = scenario(name);
        let p = pattern(&s);
        let report = replay(
            &robot(&s),
            &s.terrain,
            s.gait.friction,
            &reference(&s, &p),
            &SimSettings::default(),
        )
        .unwrap();
        Arc::new((p, report))
    })
    .clone()
}

/// The fixture robot (paper_humanoid.urdf).
pub(crate) fn fixture_robot() -> Robot {
    Robot::from_urdf_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/paper_humanoid.urdf"
    ))
    .unwrap()
}

/// Flat ground at z = 0.
pub(crate) fn flat_ground() -> wrenchwalk_terrain::Terrain {
    wrenchwalk_terrain::Terrain::Flat(wrenchwalk_terrain::Flat::new(0.0).unwrap())
}

/// Replays `reference` on flat ground (μ = 0.5) open loop with the ideal robot's stiff servos
/// on every joint, none welded (a robot that stands still has joints the reference never
/// moves: the servos carry its weight), capped at the URDF's effort limits if `effort_limits`.
pub(crate) fn replay_all_servoed(
    robot: &Robot,
    reference: &Reference,
    effort_limits: bool,
) -> ReplayReport {
    let settings = SimSettings {
        effort_limits,
        weld_constant_joints: false,
        ..SimSettings::ideal()
    };
    replay(robot, &flat_ground(), 0.5, reference, &settings).unwrap()
}

/// 0 before `a`, 1 after `b`, a smoothstep between.
pub(crate) fn smooth(t: f64, a: f64, b: f64) -> f64 {
    let s = ((t - a) / (b - a)).clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

/// A reference with no samples over every joint of `robot`, soles `l_sole` and `r_sole`.
pub(crate) fn empty_reference(robot: &Robot) -> Reference {
    Reference {
        times: Vec::new(),
        joint_names: robot.dof_names().map(str::to_owned).collect(),
        q: Vec::new(),
        pelvis: Vec::new(),
        com: Vec::new(),
        support: Vec::new(),
        sole_links: ["l_sole".into(), "r_sole".into()],
    }
}

/// Appends a sample; its planned CoM is the posture's whole-body CoM.
pub(crate) fn push_sample(
    r: &mut Reference,
    robot: &Robot,
    t: f64,
    pelvis: Isometry3<f64>,
    q: &DVector<f64>,
    support: [bool; 2],
) {
    r.times.push(t);
    r.com.push(robot.center_of_mass(&pelvis, q).unwrap());
    r.q.push(q.clone());
    r.pelvis.push(pelvis);
    r.support.push(support);
}

/// Standing on both feet, knees bent (pelvis 0.85 m up, soles planned on the ground), for
/// `seconds`. Nothing moves, so a replay may servo every joint instead of welding the still
/// ones.
pub(crate) fn stand(robot: &Robot, seconds: f64) -> Reference {
    let legs = robot.default_legs().unwrap();
    let pelvis = Isometry3::translation(0.0, 0.0, 0.85);
    let mut q = robot.zero_configuration();
    for (leg, y) in legs.iter().zip([0.09, -0.09]) {
        leg.solve(robot, &pelvis, &Isometry3::translation(0.0, y, 0.0), &mut q)
            .unwrap();
    }
    let mut r = empty_reference(robot);
    for t in [0.0, seconds] {
        push_sample(&mut r, robot, t, pelvis, &q, [true, true]);
    }
    r
}
