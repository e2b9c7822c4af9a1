//! Walking patterns for biped robots on uneven terrain (Zheng et al., Algorithm 1): static CoM
//! domains, CoM transfers, swings and joint trajectories, judged by the contact-wrench-cone
//! criterion.
//!
//! A walk is described by a [`Scenario`] file: the robot (URDF and sole links), the terrain
//! file, the footstep-plan file and the gait parameters (CoM height rule, `k`, time step `T`,
//! `K` directions, friction μ, swing height and duration). [`generate`] runs Algorithm 1 on it:
//!
//! 1. squat from upright (knees unlocked by [`KNEE_BEND`]) to the scenario's CoM height;
//! 2. per footstep: the static CoM domain over the support foot by `K` ray intervals
//!    ([`static_domain`], §5) and its centroid as the target; the CoM transfer with both feet
//!    down ([`transfer`], §6: `λ = (1−k) λmin + k λmax` per time step, eq. 8–9, the full
//!    criterion with `w_A` from the legs' inverse kinematics, `k` halved when it fails, braking
//!    planned so the CoM stops on the target); the swing with the CoM held, slowed down when the
//!    swing leg's `w_A` would leave the single-support cone;
//! 3. both feet side by side, the CoM between them, rise.
//!
//! Where the paper's rule cannot be followed the generator departs from it in two documented
//! ways, and says so in errors when even that fails: a transfer whose braking cannot absorb the
//! legs' momentum is redone with `k` halved (down to 0.01), and a step whose swing leg would pass
//! near full stretch is redone with the CoM 3, 6 or 9 cm lower than the height rule. The CoM is
//! carried fixed in the pelvis frame, where it is when standing upright (the paper's model,
//! §8.3). Stability is decided only through [`wrenchwalk_distance::ConeProjector`]: the solver
//! is a parameter.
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
//!
//! // Walk it, with the native solver and its Clarabel fallback deciding stability.
//! let walk = wrenchwalk_pattern::generate(
//!     &scenario,
//!     &wrenchwalk_distance::AutoProjector::default(),
//!     &wrenchwalk_pattern::Options::default(),
//! )?;
//! assert!(walk.stats.values().all(|phase| phase.min_margin > 0.0));
//! # Ok::<(), wrenchwalk_pattern::PatternError>(())
//! ```

mod body;
pub mod bounds;
mod contact_split;
mod domain;
mod error;
mod frame;
mod generator;
pub mod margin;
mod overlap;
mod robot;
mod scenario;
mod speed;
mod stance;
mod stop_plan;
mod swing;
mod torques;
mod transfer;
mod walk;

pub use body::{Body, BodyTracker, Posture};
pub use contact_split::{
    ContactSplit, SplitRule, SupportFoot, split_contact_wrench, torque_minimising_split,
};
pub use domain::{StaticDomain, UNBOUNDED_RADIUS, static_domain};
pub use generator::{
    Generated, KNEE_BEND, Options, SWING_MARGIN_FRACTION, generate, generate_with_body,
    sample_demand,
};
pub use swing::{SMOOTHSTEP_PEAK_SPEED, SwingPath, plan_swing, smoothstep};
pub use torques::{SampleTorques, StanceSole, sample_torques};
pub use transfer::{
    AngularMomentum, ComState, LateLanding, MAX_ACCELERATION, PointMass, TransferSample,
    TransferSettings, transfer, transfer_after_landing,
};
pub use walk::{
    ComHeightUsed, FootholdRecord, Pattern, Phase, PhaseStats, Sample, Slowdown, SlowdownCause,
};
/// Moved to the kinematics crate (the replay's stabiliser needs it too); kept here for users
/// of this crate.
pub use wrenchwalk_kinematics::sampled_motion;

pub use error::PatternError;
pub use scenario::{
    ComHeight, DEFAULT_DIRECTIONS, DEFAULT_FRICTION, DEFAULT_K, DEFAULT_LANDING_HEIGHT,
    DEFAULT_LANDING_SPEED, DEFAULT_MAX_JERK, DEFAULT_MAX_SLOPE_DEG, DEFAULT_SOLE_LENGTH,
    DEFAULT_SOLE_WIDTH, DEFAULT_SWING_DURATION, DEFAULT_SWING_HEIGHT, DEFAULT_TIME_STEP, Foot,
    Footstep, FootstepPlan, Gait, HeldJoint, PLAN_BUILT_IN_CODE, PlacedPlan, RobotSpec, Scenario,
};
