//! Servo torques: standing still, the legs' servos carry the weight within the URDF's effort
//! limits and the report says so; with the legs' limits cut below what that takes, capping the
//! servos at them lets the robot sink.

use crate::common;

use common::{fixture_robot, replay_all_servoed, stand};
use wrenchwalk_kinematics::Robot;
use wrenchwalk_sim::FallReason;

#[test]
fn standing_the_leg_servos_stay_within_their_effort_limits() {
    let robot = fixture_robot();
    let reference = stand(&robot, 1.0);
    let report = replay_all_servoed(&robot, &reference, true);
    assert!(report.fell.is_none(), "{:?}", report.fell);
    for p in &report.peak_torques {
        println!(
            "{}: {:.1} N·m (limit {:?})",
            p.joint, p.torque, p.effort_limit
        );
        let limit = p
            .effort_limit
            .expect("every joint of the fixture has a limit");
        assert!(p.torque < limit, "{p:?}");
    }
    // The bent knees hold the body up: each carries a real load.
    for knee in ["l_knee_pitch", "r_knee_pitch"] {
        let p = report
            .peak_torques
            .iter()
            .find(|p| p.joint == knee)
            .unwrap();
        assert!(p.torque > 5.0, "{p:?}");
    }
}

#[test]
#[ignore = "slow physics (seconds of simulated standing): CI-only stage (cargo test --workspace --release -- --ignored)"]
fn servos_capped_below_the_load_let_the_robot_sink() {
    // The fixture with the legs' effort limits (200 N·m, the knees 300) cut to 5 N·m.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/paper_humanoid.urdf"
    ))
    .unwrap()
    .replace("effort=\"200\"", "effort=\"5\"")
    .replace("effort=\"300\"", "effort=\"5\"");
    let dir = std::env::temp_dir().join(format!("wrenchwalk-sim-torques-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("weak.urdf");
    std::fs::write(&path, text).unwrap();
    let robot = Robot::from_urdf_file(&path).unwrap();
    let reference = stand(&robot, 1.0);
    let run = |effort_limits| replay_all_servoed(&robot, &reference, effort_limits);
    // Uncapped, the same robot stands: the limits are only in the URDF.
    assert!(run(false).fell.is_none());
    let capped = run(true);
    let fall = capped.fell.expect("the capped robot sinks");
    println!("capped at 5 N·m: {} at {:.3} s", fall.reason, fall.time);
    assert!(
        matches!(
            fall.reason,
            FallReason::PelvisLow { .. } | FallReason::BodyContact { .. } | FallReason::Tilt { .. }
        ),
        "{:?}",
        fall.reason
    );
    std::fs::remove_dir_all(&dir).ok();
}
