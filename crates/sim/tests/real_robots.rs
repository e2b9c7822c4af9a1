//! TALOS and Romeo from `example-robot-data` 6.0.0, unmodified, standing still for a second at
//! their zero posture (soles on flat ground): their feet's collision is meshes, so they stand on
//! the sole rectangle, and the report says so. Whether they stay up is printed, not asserted
//! (a zero posture is not a balanced one for every robot; falls and torque limits: issue 14).

use crate::common;

use common::{empty_reference, flat_ground, push_sample};
use nalgebra::Isometry3;
use wrenchwalk_kinematics::{Robot, SoleFrame};
use wrenchwalk_sim::{SimSettings, replay};

fn robots_dir() -> std::path::PathBuf {
    let dir = std::env::var_os("WRENCHWALK_EXAMPLE_ROBOT_DATA").unwrap_or_else(|| {
        panic!(
            "WRENCHWALK_EXAMPLE_ROBOT_DATA is not set: set it to the robots/ directory of an \
             unpacked example-robot-data 6.0.0"
        )
    });
    std::path::PathBuf::from(dir)
}

#[test]
#[ignore = "needs example-robot-data: CI-only stage (cargo test --workspace --release -- --ignored)"]
fn talos_and_romeo_stand_on_their_sole_rectangles() {
    let dir = robots_dir();
    for (urdf, soles) in [
        (
            "talos_data/robots/talos_reduced.urdf",
            ["left_sole_link", "right_sole_link"],
        ),
        ("romeo_description/urdf/romeo.urdf", ["l_sole", "r_sole"]),
    ] {
        let robot = Robot::from_urdf_file(dir.join(urdf)).unwrap();
        let q = robot.zero_configuration();
        // The root placed so that the lower sole frame is on the ground.
        let poses = robot
            .forward_kinematics(&Isometry3::identity(), &q)
            .unwrap();
        let low = soles
            .iter()
            .map(|s| poses[robot.link_index(s).unwrap()].translation.z)
            .fold(f64::INFINITY, f64::min);
        let pelvis = Isometry3::translation(0.0, 0.0, -low);
        let mut reference = empty_reference(&robot);
        reference.sole_links = soles.map(SoleFrame::from);
        for t in [0.0, 1.0] {
            push_sample(&mut reference, &robot, t, pelvis, &q, [true, true]);
        }
        let settings = SimSettings {
            sole_rectangle: Some([0.2, 0.1]),
            ..SimSettings::ideal()
        };
        let report = replay(&robot, &flat_ground(), 0.7, &reference, &settings).unwrap();
        for f in &report.feet {
            println!("{}: {}", robot.name(), f.describe());
            assert!(f.fell_back(), "{}: {}", robot.name(), f.describe());
        }
        println!(
            "{}: start lift {:.4} m, {} links' meshes not simulated, fell: {:?}, max slip {:.4} m, \
             CoM − plan max {:?}",
            robot.name(),
            report.start_lift,
            report.meshes_left_out.len(),
            report.fell,
            report.max_slip(),
            report.com_vs_plan.max.as_slice()
        );
        assert!(report.steps > 0);
    }
}
