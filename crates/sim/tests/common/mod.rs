//! Shared by the replay tests: scenarios, generated patterns, and a pattern as a [`Reference`].

#![allow(dead_code)]

use wrenchwalk_kinematics::Robot;
use wrenchwalk_pattern::{Options, Pattern, Scenario, generate};
use wrenchwalk_sim::Reference;

/// A bundled scenario by name.
pub fn scenario(name: &str) -> Scenario {
    Scenario::from_file(format!(
        "{}/../../fixtures/scenarios/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

/// The scenario's robot.
pub fn robot(s: &Scenario) -> Robot {
    Robot::from_urdf_file(&s.robot.urdf).unwrap()
}

/// The pattern the generator makes for a scenario, with the default solver and options
/// (whole-body CoM tracking on).
pub fn pattern(s: &Scenario) -> Pattern {
    pattern_with(s, true)
}

/// The same with whole-body CoM tracking on or off (off: the paper's CoM fixed at the hip).
pub fn pattern_with(s: &Scenario, whole_body_com: bool) -> Pattern {
    let options = Options {
        whole_body_com,
        ..Options::default()
    };
    generate(s, &wrenchwalk_distance::AutoProjector::default(), &options)
        .unwrap()
        .pattern
}

/// A generated pattern as what the simulator plays.
pub fn reference(s: &Scenario, p: &Pattern) -> Reference {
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
