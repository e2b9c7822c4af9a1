//! Walking patterns for biped robots on uneven terrain (Zheng et al., Algorithm 1): static CoM
//! domains, CoM transfers, swings and joint trajectories, judged by the contact-wrench-cone
//! criterion.
//!
//! A walk is described by a [`Scenario`] file: the robot (URDF and sole links), the terrain
//! file, the footstep-plan file and the gait parameters (CoM height rule, `k`, time step `T`,
//! `K` directions, friction μ, swing height and duration). The generator itself is being
//! written; this crate so far loads and checks scenarios.
//!
//! ```
//! use wrenchwalk_pattern::{ComHeight, Scenario};
//!
//! let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
//! let scenario = Scenario::from_file(format!("{root}/fixtures/scenarios/slope-set-1.toml"))?;
//! assert_eq!(scenario.gait.com_height, ComHeight::Constant(0.72));
//! assert_eq!(scenario.gait.friction, 0.5);
//!
//! // Every foothold of the plan rests wholly on one surface of the terrain.
//! let placed = scenario.place_footsteps()?;
//! let (left, right) = placed.stance_after(placed.steps.len());
//! assert!((left.pose.translation.vector - right.pose.translation.vector).norm() < 0.3);
//! # Ok::<(), wrenchwalk_pattern::PatternError>(())
//! ```

mod body;
mod domain;
mod error;
mod generator;
pub mod margin;
mod scenario;
mod swing;
mod transfer;
mod walk;

pub use body::{Body, BodyTracker, Posture};
pub use domain::{StaticDomain, UNBOUNDED_RADIUS, static_domain};
pub use generator::{Generated, KNEE_BEND, Options, generate, generate_with_body, sample_demand};
pub use swing::{SwingPath, plan_swing, smoothstep};
pub use transfer::{
    AngularMomentum, ComState, MAX_ACCELERATION, PointMass, TransferSample, TransferSettings,
    transfer,
};
pub use walk::{FootholdRecord, Pattern, Phase, PhaseStats, Sample};

pub use error::PatternError;
pub use scenario::{
    ComHeight, DEFAULT_DIRECTIONS, DEFAULT_FRICTION, DEFAULT_K, DEFAULT_MAX_SLOPE_DEG,
    DEFAULT_SOLE_LENGTH, DEFAULT_SOLE_WIDTH, DEFAULT_SWING_DURATION, DEFAULT_SWING_HEIGHT,
    DEFAULT_TIME_STEP, Foot, Footstep, FootstepPlan, Gait, PlacedPlan, RobotSpec, Scenario,
};
