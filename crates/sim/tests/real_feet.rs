//! Feet as real robot files give them: a foot whose collision is a mesh collides as the sole
//! rectangle (said in the report); a foot whose collision box sits below its sole frame starts
//! on the terrain, raised by exactly that much, not inside it.

use crate::common;

use common::{flat_ground, stand};
use wrenchwalk_kinematics::{Robot, SoleFrame};
use wrenchwalk_sim::{FootSource, SimError, SimSettings, foot_collisions, replay};

const FIXTURE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../fixtures/robots/paper_humanoid.urdf"
);

/// The fixture robot's URDF with `from` replaced by `to` (every occurrence, at least one).
fn edited(from: &str, to: &str, count: usize) -> Robot {
    let text = std::fs::read_to_string(FIXTURE).unwrap();
    assert_eq!(text.matches(from).count(), count, "`{from}` in the fixture");
    Robot::from_urdf_str(&text.replace(from, to)).unwrap()
}

/// Both foot boxes and both toe boxes as meshes.
fn mesh_footed() -> Robot {
    let mut text = std::fs::read_to_string(FIXTURE).unwrap();
    for (origin, from) in [
        ("-0.03 0 -0.055", r#"<box size="0.25 0.14 0.11"/>"#),
        ("0.03 0 0", r#"<box size="0.06 0.14 0.05"/>"#),
    ] {
        let collision = |geometry: &str| {
            format!(
                "<collision>\n      <origin xyz=\"{origin}\" rpy=\"0 0 0\"/>\n      \
                 <geometry>{geometry}</geometry>"
            )
        };
        let (old, new) = (
            collision(from),
            collision(r#"<mesh filename="package://paper_humanoid/meshes/foot.stl"/>"#),
        );
        assert_eq!(text.matches(&old).count(), 2, "`{old}` in the fixture");
        text = text.replace(&old, &new);
    }
    Robot::from_urdf_str(&text).unwrap()
}

fn settings(sole: Option<[f64; 2]>) -> SimSettings {
    SimSettings {
        hold_time: 0.0,
        sole_rectangle: sole,
        ..SimSettings::ideal()
    }
}

#[test]
fn the_fixtures_feet_keep_their_urdf_boxes() {
    let robot = common::fixture_robot();
    let feet = foot_collisions(
        &robot,
        [&SoleFrame::link("l_sole"), &SoleFrame::link("r_sole")],
        Some([0.31, 0.14]),
    )
    .unwrap();
    for f in &feet {
        assert_eq!(
            f.source,
            FootSource::Urdf {
                primitives: 2,
                meshes: 0
            }
        );
        assert!(!f.fell_back());
    }
    let report = replay(
        &robot,
        &flat_ground(),
        0.5,
        &stand(&robot, 0.5),
        &settings(None),
    )
    .unwrap();
    assert_eq!(report.start_lift, 0.0);
    assert!(report.meshes_left_out.is_empty());
}

#[test]
fn a_foot_whose_collision_is_a_mesh_stands_on_the_sole_rectangle() {
    let robot = mesh_footed();
    let reference = stand(&robot, 0.5);
    // Without a rectangle to fall back to: refused, naming the sole.
    match replay(&robot, &flat_ground(), 0.5, &reference, &settings(None)) {
        Err(SimError::Foot { link, message }) => {
            assert_eq!(link, "l_sole");
            assert!(message.contains("sole rectangle"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    let report = replay(
        &robot,
        &flat_ground(),
        0.5,
        &reference,
        &settings(Some([0.31, 0.14])),
    )
    .unwrap();
    assert!(report.fell.is_none(), "{:?}", report.fell);
    for (f, sole) in report.feet.iter().zip(["l_sole", "r_sole"]) {
        assert_eq!(f.sole_link, sole);
        assert_eq!(
            f.source,
            FootSource::SoleRectangle {
                length: 0.31,
                width: 0.14,
                meshes: 2
            }
        );
        assert!(f.describe().contains("0.310 × 0.140"), "{}", f.describe());
    }
    // The box's bottom face is the sole frame: the soles stay on the ground (rapier lets a
    // resting box sink a fraction of a millimetre), and do not slide.
    assert_eq!(report.start_lift, 0.0);
    for s in &report.samples {
        for sole in &s.simulated_soles {
            assert!(sole.translation.z.abs() < 1e-3, "{:?}", sole.translation);
        }
    }
    assert!(report.max_slip() < 1e-3, "{}", report.max_slip());
}

#[test]
fn a_sole_box_3_mm_below_the_sole_frame_starts_on_the_terrain() {
    // The foot boxes lowered 3 mm (their bottoms 3 mm below the sole frames; the toes unchanged).
    let robot = edited(
        r#"<collision>
      <origin xyz="-0.03 0 -0.055" rpy="0 0 0"/>"#,
        r#"<collision>
      <origin xyz="-0.03 0 -0.058" rpy="0 0 0"/>"#,
        2,
    );
    let reference = stand(&robot, 0.5);
    // No settle time: the first sample is measured after the first physics step, before the
    // contact solver could have pushed a penetrating foot out.
    let no_settle = SimSettings {
        settle_time: 0.0,
        ..settings(None)
    };
    let report = replay(&robot, &flat_ground(), 0.5, &reference, &no_settle).unwrap();
    let first = report.samples[0].simulated_soles;
    for sole in &first {
        assert!(
            (sole.translation.z - 0.003).abs() < 2e-4,
            "after one step: {:?}",
            sole.translation
        );
    }
    assert!(
        (report.start_lift - 0.003).abs() < 1e-9,
        "{}",
        report.start_lift
    );
    assert!(report.fell.is_none(), "{:?}", report.fell);
    // Raised by the lift and resting there: the sole frames 3 mm up from the first sample on
    // (the box bottoms on the ground), not pushed out of the ground.
    for s in &report.samples {
        for sole in &s.simulated_soles {
            assert!(
                (sole.translation.z - 0.003).abs() < 1e-3,
                "{:?}",
                sole.translation
            );
        }
    }
    assert!(report.max_slip() < 1e-3, "{}", report.max_slip());
}
