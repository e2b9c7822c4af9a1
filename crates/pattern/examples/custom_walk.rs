//! A walk generated from Rust code: a terrain and footholds built in code, the paper's robot.
//! `cargo run --release -p wrenchwalk-pattern --example custom_walk`
//!
//! The terrain is a small hill of connected slopes; the footholds are computed from it: both
//! feet stop on each slope in turn, every sole wholly on one slope. Only the robot's URDF is
//! read from a file.
use std::path::PathBuf;

use nalgebra::{UnitQuaternion, Vector3};
use wrenchwalk_distance::AutoProjector;
use wrenchwalk_pattern::{
    ComHeight, DEFAULT_DIRECTIONS, DEFAULT_LANDING_HEIGHT, DEFAULT_LANDING_SPEED, DEFAULT_MAX_JERK,
    DEFAULT_SWING_DURATION, DEFAULT_SWING_HEIGHT, DEFAULT_TIME_STEP, Foot, Footstep, FootstepPlan,
    Gait, Options, RobotSpec, Scenario, generate,
};
use wrenchwalk_terrain::{Foothold, SlopePiece, SlopeRun, Terrain};

/// Half the sole length plus 2 cm clear of each crease, metres along the slope.
const KEEP_CLEAR: f64 = 0.155 + 0.02;
/// Largest distance along x between two stops: with the feet 0.2 m apart a step stays within
/// the plan's 0.45 m limit.
const STOP_SPACING: f64 = 0.38;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The terrain: flat, 8° up for 0.8 m, a 0.5 m top, 6° down for 0.8 m, flat again.
    let pieces = [(0.0, 0.5), (8.0, 0.8), (0.0, 0.5), (-6.0, 0.8), (0.0, 0.7)];
    let run = SlopeRun::new(
        Vector3::new(-0.5, 0.0, 0.0), // where the run starts (x, y, z); it heads along +x
        0.0,
        1.2,
        pieces
            .iter()
            .map(|&(deg, len)| SlopePiece::degrees(deg, len))
            .collect(),
    )?;

    // The footholds: stops (x of both sole centres) spread over each piece, clear of creases.
    let mut stops = Vec::new();
    let mut start = -0.5;
    for &(deg, length) in &pieces {
        let (run_x, clear) = (
            length * f64::cos(deg.to_radians()),
            KEEP_CLEAR * f64::cos(deg.to_radians()),
        );
        let (lo, hi) = (start + clear, start + run_x - clear);
        let n = ((hi - lo) / STOP_SPACING).ceil() as usize;
        stops.extend((0..=n).map(|i| lo + (hi - lo) * i as f64 / n.max(1) as f64));
        start += run_x;
    }
    let plan = format!(
        "max_step_length = 0.45\n[start]\nleft = {{ x = {0}, y = 0.1, yaw_deg = 0 }}\n\
         right = {{ x = {0}, y = -0.1, yaw_deg = 0 }}\n",
        stops[0]
    );
    let mut footsteps = FootstepPlan::from_toml_str(&plan, "footholds built in code")?;
    for &x in &stops[1..] {
        for (foot, y) in [(Foot::Left, 0.1), (Foot::Right, -0.1)] {
            let foothold = Foothold::new(x, y, 0.0);
            footsteps.steps.push(Footstep {
                foot,
                foothold,
                line: 0,
            });
        }
    }

    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/paper_humanoid.urdf"
    );
    let here = PathBuf::from(file!()); // errors name this file
    let scenario = Scenario {
        file: here.clone(),
        name: Some("a small hill".into()),
        robot: RobotSpec {
            urdf: urdf.into(),
            urdf_text: std::fs::read_to_string(urdf)?,
            root_link: Some("pelvis".into()),
            left_sole: "l_sole".into(),
            right_sole: "r_sole".into(),
            root_orientation: UnitQuaternion::identity(), // the root link is x-forward, z-up
            sole_length: 0.31,
            sole_width: 0.14,
            posture: Vec::new(), // joints off the legs at zero, clamped into their limits
        },
        terrain_file: here.clone(),
        terrain: Terrain::Slopes(run),
        footsteps_file: here,
        footsteps,
        gait: Gait {
            com_height: ComHeight::AboveFeet(0.72), // the CoM follows the hill
            k: 0.3,
            time_step: DEFAULT_TIME_STEP,
            directions: DEFAULT_DIRECTIONS,
            friction: 0.5,
            swing_height: DEFAULT_SWING_HEIGHT,
            swing_duration: DEFAULT_SWING_DURATION,
            landing_height: DEFAULT_LANDING_HEIGHT,
            landing_speed: DEFAULT_LANDING_SPEED,
            max_jerk: DEFAULT_MAX_JERK,
            max_slope: 30f64.to_radians(),
            torque_limits: true, // joint torques within the URDF's effort limits
        },
    };

    let walk = generate(&scenario, &AutoProjector::default(), &Options::default())?;
    let p = &walk.pattern;
    println!(
        "{} steps, {:.2} m in {:.2} s of motion: {} samples of {} joint angles",
        p.steps,
        p.walked_distance(),
        p.duration(),
        p.samples.len(),
        p.joint_names.len()
    );
    for (phase, stats) in &walk.stats {
        println!(
            "{:<9} {:>5} samples, smallest margin {:7.2}",
            phase.name(),
            stats.samples,
            stats.min_margin
        );
        assert!(stats.min_margin > 0.0, "{phase:?}");
    }
    // Over the hill and down: the CoM ends between the feet at the last stop.
    let end = p.samples.last().map(|s| s.com.position).unwrap_or_default();
    println!("the CoM ends at {:.3?}", end.as_slice());
    assert!((end.x - stops[stops.len() - 1]).abs() < 0.01 && end.y.abs() < 0.01);
    Ok(())
}
