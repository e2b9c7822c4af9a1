//! Robot kinematics for walking-pattern generation: a kinematic tree read from URDF, forward
//! kinematics of every link, the whole-body centre of mass, link velocities, the centroidal
//! angular momentum `L` of eq. (6) of Zheng et al. and its rate `L̇` (for the angular inertia
//! wrench `w_A = [0; L̇]`), leg inverse kinematics (closed form for the common 6-DoF leg,
//! damped least squares for any other chain), and its differential form: the root velocity
//! and leg joint rates that move the whole-body CoM as planned ([`Robot::com_following_rates`]),
//! and rigid-body dynamics on a floating base: joint torques and the base's residual wrench by
//! recursive Newton–Euler with external (contact) wrenches ([`Robot::inverse_dynamics`]), and
//! the mass matrix and bias forces of the equation of motion as an independent second method
//! ([`Robot::mass_matrix`], [`Robot::bias_forces`], [`Robot::jacobian`]).
//!
//! Conventions: f64, SI units, world z up. A root pose is the world pose of the root (pelvis)
//! link; a configuration `q` is a [`nalgebra::DVector`] with one entry per degree of freedom,
//! in the order of [`Robot::dof_names`] (use [`Robot::configuration_from_map`] /
//! [`Robot::configuration_to_map`] at the edges, where joints go by URDF name). A sole frame
//! sits at the centre of the sole's bottom face, z along the sole normal, x toward the toe.
//!
//! ```
//! use nalgebra::{Isometry3, Vector3};
//! use wrenchwalk_kinematics::{Robot, RobotState, Twist};
//!
//! let urdf = r#"<robot name="pendulum">
//!   <link name="pelvis"/>
//!   <link name="bob"><inertial><origin xyz="0 0 -1"/><mass value="2"/>
//!     <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
//!   <joint name="swing" type="continuous"><parent link="pelvis"/><child link="bob"/>
//!     <axis xyz="0 1 0"/></joint>
//! </robot>"#;
//! let robot = Robot::from_urdf_str(urdf)?;
//! let root = Isometry3::translation(0.0, 0.0, 1.0);
//! let q = robot.zero_configuration();
//! let com = robot.center_of_mass(&root, &q)?;
//! assert!((com - Vector3::zeros()).norm() < 1e-12);
//!
//! // Swinging at 1 rad/s: the bob's momentum about the CoM (the bob itself) is zero.
//! let qd = nalgebra::DVector::from_element(1, 1.0);
//! let l = robot.centroidal_angular_momentum(RobotState::new(&root, &Twist::zero(), &q, &qd))?;
//! assert!(l.norm() < 1e-12);
//! # Ok::<(), wrenchwalk_kinematics::KinematicsError>(())
//! ```

mod chain;
mod com;
mod com_rates;
mod dynamics;
mod error;
mod fk;
pub mod ik;
mod leg;
mod mesh_paths;
mod model;
mod momentum;
mod moving_com;
mod sole;
mod urdf;
mod urdf_xml;
mod velocity;

pub use com_rates::ComFollowingRates;
pub use dynamics::{
    BASE_DOF, ExternalWrench, InverseDynamics, RobotMotion, sampled_motion, window_motion,
};
pub use error::{KinematicsError, MissingMesh, NotClosedForm, Result, SharedError, UrdfElement};
pub use ik::{
    AutoIk, ClosedForm, ClosedFormLeg, DampedLeastSquares, IkGoal, IkMethod, IkReport, LegIk,
};
pub use leg::{LEFT_SOLE_NAMES, Leg, LegSpec, RIGHT_SOLE_NAMES};
pub use mesh_paths::PackagePaths;
pub use model::{
    Geometry, Inertial, Joint, JointKind, Limits, Link, Mimic, Robot, Shape, UrdfWarning,
};
pub use momentum::momentum_rates;
pub use moving_com::MovingCom;
pub use sole::SoleFrame;
pub use velocity::{RobotState, Twist};

/// The examples of `docs/robot.md`, compiled and run as doc tests so that the page cannot rot.
#[doc = include_str!("../../../docs/robot.md")]
#[cfg(doctest)]
pub struct RobotGuide;
