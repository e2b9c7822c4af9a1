//! Joint torques within the URDF's effort limits (`gait.torque_limits`): on the flat walk with
//! the fixture's knees made weaker, transfers are refused samples and swings are slowed until
//! every sample's torques, recomputed from the output alone, are within the limits; a posture
//! no timing can hold is an error naming the joint, the torque and the limit; the switch off
//! gives the walk the limits never touch.

use std::path::{Path, PathBuf};

use wrenchwalk_distance::AutoProjector;
use wrenchwalk_kinematics::Robot;
use wrenchwalk_pattern::{
    Generated, Options, PatternError, Phase, Scenario, SlowdownCause, StanceSole, generate,
    sample_torques, sampled_motion,
};
use wrenchwalk_terrain::InMemory;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const URDF: &str = "fixtures/robots/paper_humanoid.urdf";
const FLAT: &str = "fixtures/scenarios/flat.toml";

/// The flat scenario from the fixture files in memory, the robot's knees given `knee_effort`
/// N·m (the fixture's: 300) and `gait_line` appended to the scenario (its `[gait]` table is
/// the last).
fn flat_with(knee_effort: f64, gait_line: &str) -> Scenario {
    let mut files = InMemory::new();
    for dir in ["scenarios", "terrains", "footsteps", "robots"] {
        for entry in std::fs::read_dir(root().join("fixtures").join(dir)).unwrap() {
            let path = entry.unwrap().path();
            let rel = path.strip_prefix(root()).unwrap().to_path_buf();
            let mut text = std::fs::read_to_string(&path).unwrap();
            if rel == Path::new(URDF) {
                for knee in ["l_knee_pitch", "r_knee_pitch"] {
                    let at = text.find(&format!("<joint name=\"{knee}\"")).unwrap();
                    let value = at + text[at..].find("effort=\"").unwrap() + "effort=\"".len();
                    let end = value + text[value..].find('"').unwrap();
                    text.replace_range(value..end, &knee_effort.to_string());
                }
            }
            if rel == Path::new(FLAT) {
                assert!(text.trim_end().lines().any(|l| l.starts_with("[gait]")));
                text = format!("{text}\n{gait_line}\n");
            }
            files.insert(&rel, text);
        }
    }
    Scenario::from_source(&files, FLAT).unwrap()
}

/// Every sample's joint torques recomputed from the pattern alone (finite differences of its
/// pelvis poses and joint angles, the soles its footholds name), as `check` computes them: per
/// joint with an effort limit, the largest `|τ| / limit` and where.
fn worst_torques(scenario: &Scenario, g: &Generated) -> Vec<(String, f64, f64)> {
    let robot: Robot = scenario.robot.model().unwrap();
    let p = &g.pattern;
    let times: Vec<f64> = p.samples.iter().map(|s| s.t).collect();
    let pelvis: Vec<_> = p.samples.iter().map(|s| s.pelvis).collect();
    let qs: Vec<_> = p.samples.iter().map(|s| s.q.clone()).collect();
    let soles = [
        robot.link_index("l_sole").unwrap(),
        robot.link_index("r_sole").unwrap(),
    ];
    let projector = AutoProjector::default();
    let mut worst: Vec<(String, f64, f64)> = robot
        .dof_names()
        .map(|n| (n.to_string(), 0.0, 0.0))
        .collect();
    for (k, s) in p.samples.iter().enumerate() {
        let motion = sampled_motion(&times, &pelvis, &qs, k).unwrap();
        let stance: Vec<StanceSole> = [s.left_foothold, s.right_foothold]
            .iter()
            .zip(soles)
            .filter_map(|(f, link)| {
                f.map(|i| StanceSole {
                    link,
                    contacts: &p.footholds[i].contacts,
                })
            })
            .collect();
        let torques = sample_torques(&robot, &projector, &motion, &stance).unwrap();
        for (dof, tau) in torques.torques.iter().enumerate() {
            let Some(limit) = robot.dof_joint(dof).unwrap().effort_limit else {
                continue;
            };
            if tau.abs() / limit > worst[dof].1 {
                worst[dof].1 = tau.abs() / limit;
                worst[dof].2 = s.t;
            }
        }
    }
    worst
}

#[test]
fn weaker_knees_slow_the_walk_until_every_torque_is_within_its_limit() {
    let options = Options::default();
    let projector = AutoProjector::default();
    let fixture = flat_with(200.0, "");
    let before = generate(&fixture, &projector, &options).unwrap();
    assert!(
        before
            .slowdowns
            .iter()
            .flat_map(|s| &s.causes)
            .all(|c| !matches!(c, SlowdownCause::Torque { .. })),
        "the flat walk stays within 200 N·m at the knees as planned"
    );
    // The fixture's flat walk needs more than 150 N·m at the knees (about 190), in swings and
    // transfers alike.
    let knees = |w: &[(String, f64, f64)]| {
        w.iter()
            .filter(|(n, _, _)| n.contains("knee"))
            .map(|(_, r, _)| r * 200.0)
            .fold(0.0, f64::max)
    };
    let peak = knees(&worst_torques(&fixture, &before));
    assert!(peak > 180.0, "the fixture's knees peak at {peak:.1} N·m");

    let weak = flat_with(150.0, "");
    let after = generate(&weak, &projector, &options).unwrap();
    for (joint, ratio, t) in worst_torques(&weak, &after) {
        assert!(
            ratio <= 1.0,
            "{joint} at t = {t:.3} s: {ratio:.6} of its limit"
        );
    }
    // Slowed for it: a transfer (a sample refused, k lowered) and swings, said so in the
    // slowdowns with the knee, its torque beyond 150 N·m and the limit.
    let torque_slowdowns = |phase: Phase| {
        after
            .slowdowns
            .iter()
            .filter(|s| s.phase == phase)
            .flat_map(|s| &s.causes)
            .filter(|c| match c {
                SlowdownCause::Torque {
                    joint,
                    torque,
                    limit,
                } => {
                    assert!(joint.contains("knee"), "{joint}");
                    assert!(torque.abs() > 150.0 * (1.0 - 1e-6) && *limit == 150.0);
                    true
                }
                _ => false,
            })
            .count()
    };
    assert!(
        torque_slowdowns(Phase::Transfer) >= 1,
        "{:?}",
        after.slowdowns
    );
    assert!(torque_slowdowns(Phase::Swing) >= 3, "{:?}", after.slowdowns);
    assert!(after.pattern.duration() > before.pattern.duration());
    // Where the CoM height rule's posture alone needs more than 150 N·m, the step is redone
    // higher, and the reason names the knee and its limit.
    assert!(
        after.com_heights.iter().any(|h| h
            .reason
            .as_deref()
            .is_some_and(|r| r.contains("knee_pitch") && r.contains("effort limit 150"))),
        "{:?}",
        after.com_heights
    );
}

#[test]
fn a_squat_too_deep_for_the_knees_names_the_joint_the_torque_and_the_limit() {
    // Standing at 0.72 m takes ~68 N·m at each knee.
    let scenario = flat_with(60.0, "");
    let e = generate(&scenario, &AutoProjector::default(), &Options::default()).unwrap_err();
    let text = e.to_string();
    for part in [
        "start (squat)",
        "knee_pitch",
        "effort limit 60 N·m",
        "at rest",
        "raise gait.com_height",
        "gait.torque_limits = false",
    ] {
        assert!(text.contains(part), "`{part}` not in: {text}");
    }
    // The cause is kept, as a typed error, under the step and the phase.
    let mut cause = &e;
    let mut found = None;
    loop {
        match cause {
            PatternError::AtStep { source, .. } | PatternError::InPhase { source, .. } => {
                assert!(std::error::Error::source(cause).is_some());
                cause = source;
            }
            PatternError::JointTorque {
                joint,
                torque,
                limit,
                ..
            } => {
                found = Some((joint.clone(), *torque, *limit));
                break;
            }
            _ => break,
        }
    }
    let (joint, torque, limit) = found.expect("a JointTorque error in the chain");
    assert!(joint.ends_with("knee_pitch"), "{joint}");
    assert!(torque.abs() > 60.0 && torque.abs() < 80.0, "{torque}");
    assert_eq!(limit, 60.0);
}

#[test]
fn without_torque_limits_the_walk_is_the_one_they_never_touch() {
    let options = Options::default();
    let projector = AutoProjector::default();
    let weak_off = flat_with(150.0, "torque_limits = false");
    assert!(!weak_off.gait.torque_limits);
    let fixture = Scenario::from_file(root().join(FLAT)).unwrap();
    assert!(fixture.gait.torque_limits, "on by default");
    let off = generate(&weak_off, &projector, &options).unwrap();
    // The fixture's flat walk never reaches its knees' 300 N·m: the limits leave it as it is,
    // and the weak robot walks it with them off.
    let fixture = generate(&fixture, &projector, &options).unwrap();
    assert_eq!(off.pattern.samples, fixture.pattern.samples);
    assert!(
        off.slowdowns
            .iter()
            .flat_map(|s| &s.causes)
            .all(|c| !matches!(c, SlowdownCause::Torque { .. }))
    );
}
