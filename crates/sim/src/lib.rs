//! Physics replay of walking patterns on rapier: the validation of the paper's §8 (Fig. 6).
//!
//! [`replay`] builds the robot from its kinematic model ([`wrenchwalk_kinematics::Robot`]) as
//! a rapier multibody with a free-floating pelvis and a position servo on every joint, stands
//! it on the terrain's colliders with the scenario's friction, and plays a [`Reference`] (joint
//! angles per sample, with the planned pelvis pose, CoM and feet in support) at the simulation
//! rate. The [`ReplayReport`] says whether the robot fell (pelvis tilt, pelvis height, a
//! non-foot link on the ground), how far each foot slid while in support, and how far the
//! simulated whole-body CoM strayed from the planned CoM and from the CoM of the commanded
//! joint angles, per axis.
//!
//! The crate knows nothing of pattern files or generators: build a [`Reference`] from
//! whatever produced the motion.
//!
//! **What is simulated.** By default the robot as built, executing the pattern the way a real
//! humanoid does: one rigid body per group of links welded by fixed joints (and, with
//! [`SimSettings::weld_constant_joints`], by joints the reference never moves), with
//! the URDF's inertials; one revolute or prismatic multibody joint per moving URDF joint, its
//! limits enforced, driven by a force-based servo `τ = k (q* − q) + d (q̇* − q̇)` with `q*`
//! interpolated linearly between samples at the simulation rate and `q̇*` the segment's rate
//! (gains and their reasons: [`DEFAULT_STIFFNESS`], [`DEFAULT_DAMPING`]). The robot's
//! collision shapes are the URDF's primitives (and, with [`SimSettings::meshes`], the convex
//! hulls of the STL and OBJ meshes of links other than the feet), colliding with the terrain
//! only, never with each other; a foot without primitives collides as the sole rectangle
//! ([`SimSettings::sole_rectangle`], [`foot_collisions`]), and the robot starts with its lowest
//! foot collision point on the terrain ([`start_lift`]). The terrain is
//! [`wrenchwalk_terrain::Terrain::solids`] as fixed colliders: a half-space for the ground,
//! convex hulls for slope pieces, triangle meshes for sloped-top cylinders (parry clips contacts
//! against at most four vertices of a hull's face, so a sole on a 64-sided top would get one
//! contact point), height fields and user meshes; friction is the scenario's μ, restitution
//! zero. Servos are capped at the URDF's effort limits ([`SimSettings::effort_limits`]); the
//! report gives each servo's peak torque either way. [`SimSettings::ideal`] is the ideal robot
//! instead: stiff unlimited servos, the still joints welded, open loop. Bodies never sleep,
//! contacts are re-detected every step, and friction acts in rapier's position-correction pass
//! too (without it the feet creep about 1 mm per second of double support).
//!
//! **Closing the loop.** By default ([`SimSettings::stabiliser`]) a [`Stabiliser`] feeds
//! the measured CoM back at every step: the contact wrench the reference needs plus a CoM
//! feedback force, projected onto the exact contact wrench cone of the feet's contact points
//! as the engine found them (so every commanded contact force is inside its friction cone:
//! [`command_wrench`], certified in [`StabiliserSummary`]), turned into joint torques by
//! inverse dynamics and fed forward to the servos as target offsets. At a real robot's servo
//! gains it is what makes the pattern walk: the flat walk stays within 6 mm of the plan, the
//! feet within 2 mm, where open loop it falls at the first single support.
//! [`SimSettings::push`] shoves the pelvis, to test balance.
//!
//! **What is measured.** A fall: the pelvis tilted from its planned orientation by more than
//! [`SimSettings::max_tilt`], or sunk more than [`SimSettings::max_height_drop`] below its
//! planned height, or a link other than a foot on the terrain; the run stops there. Slip: the
//! horizontal travel (and yaw) of each sole frame while its foot is in support, from where it
//! was at touch-down. Swing strikes: a swinging foot back on the terrain before its planned
//! landing. CoM: the whole-body CoM of the simulated link poses, against the planned CoM and
//! against the CoM of the commanded joint angles at the planned pelvis pose.
//!
//! ```
//! use nalgebra::Isometry3;
//! use wrenchwalk_kinematics::Robot;
//! use wrenchwalk_sim::{Reference, SimSettings, replay};
//! use wrenchwalk_terrain::{Flat, Terrain};
//!
//! let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/robots/paper_humanoid.urdf");
//! let robot = Robot::from_urdf_file(urdf)?;
//! // Standing upright for half a second: every joint at zero, the hips 0.95 m up.
//! let pelvis = Isometry3::translation(0.0, 0.0, 0.95);
//! let q = robot.zero_configuration();
//! let com = robot.center_of_mass(&pelvis, &q)?;
//! let reference = Reference {
//!     times: vec![0.0, 0.5],
//!     joint_names: robot.dof_names().map(str::to_owned).collect(),
//!     q: vec![q.clone(), q],
//!     pelvis: vec![pelvis; 2],
//!     com: vec![com; 2],
//!     support: vec![[true, true]; 2],
//!     sole_links: ["l_sole".into(), "r_sole".into()],
//! };
//! let settings = SimSettings { hold_time: 0.0, ..SimSettings::default() };
//! let ground = Terrain::Flat(Flat::new(0.0)?);
//! let report = replay(&robot, &ground, 0.5, &reference, &settings)?;
//! assert!(report.fell.is_none());
//! assert!(report.max_slip() < 1e-3);
//! assert!(report.com_vs_plan.max.norm() < 5e-3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod articulation;
mod error;
mod falls;
mod feet;
mod foot_model;
mod ground;
mod readout;
mod reference;
mod replay;
mod report;
mod servos;
mod settings;
mod spread;
mod stabiliser;

pub use error::{Result, SimError};
pub use foot_model::{
    FootCollision, FootSource, LIFT_TOLERANCE, SOLE_BOX_THICKNESS, foot_collisions, foot_links,
    start_lift,
};
pub use reference::{MAX_DURATION, MAX_SAMPLES, Reference};
pub use replay::replay;
pub use report::{
    Deviation, Fall, FallReason, FootSlip, JointError, JointTorque, ReplayReport, SwingStrike,
    TrackedSample,
};
pub use settings::{
    DEFAULT_DAMPING, DEFAULT_STIFFNESS, DEFAULT_SUBSTEPS, DEFAULT_TIME_STEP, IDEAL_DAMPING,
    IDEAL_STIFFNESS, MAX_DAMPING, MAX_HOLD_TIME, MAX_STEPS, MAX_STIFFNESS, MAX_SUBSTEPS,
    MAX_TIME_STEP, MIN_TIME_STEP, PUSH_DURATION, Push, RobotMeshes, SimSettings,
};
pub use spread::FRICTION_RESERVE;
pub use stabiliser::{
    CommandedWrench, DEFAULT_COM_DAMPING, DEFAULT_COM_STIFFNESS, DEFAULT_MOMENT_LENGTH,
    MAX_COM_GAIN, Stabiliser, StabiliserSummary, command_wrench,
};
