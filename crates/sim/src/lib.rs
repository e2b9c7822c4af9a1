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

mod articulation;
mod error;
mod ground;
mod reference;
mod replay;
mod report;
mod settings;

pub use error::{Result, SimError};
pub use reference::Reference;
pub use replay::replay;
pub use report::{Deviation, Fall, FallReason, FootSlip, JointError, ReplayReport, TrackedSample};
pub use settings::{DEFAULT_DAMPING, DEFAULT_STIFFNESS, DEFAULT_TIME_STEP, SimSettings};
