//! Contact wrench cones for legged robots (Zheng et al., *A Walking Pattern Generator for Biped
//! Robots on Uneven Terrains*, §4).
//!
//! A robot touching its environment at point contacts with Coulomb friction can receive any
//! wrench in the convex cone `W_c = Σ G_i F_i`, where `F_i` is contact `i`'s friction cone and
//! `G_i = [I; [r_i]×]` its wrench map. This crate builds that cone from contacts (exactly, or as
//! a linearised pyramid for comparison), provides its support mapping and the closed-form test
//! for its polar cone, the gravity and inertia wrenches of eq. (3)–(5), and the static and
//! dynamic stability criteria. Nearest points and ray intervals live in `wrenchwalk-distance`.
//!
//! Moments are taken about a reference point that each cone states (the contacts' centroid by
//! default), not about the world origin: that keeps the numbers well conditioned far from the
//! origin and changes no membership answer.
//!
//! ```
//! use nalgebra::{Isometry3, Vector3};
//! use wrenchwalk_cone::{FlatSole, FrictionModel, WrenchCone, static_demand};
//!
//! // A 0.31 m x 0.14 m sole flat on the ground, μ = 0.5.
//! let sole = FlatSole::new(0.31, 0.14)?;
//! let contacts = sole.contacts(&Isometry3::identity(), 0.5)?;
//! let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact)?;
//!
//! // What the contacts must supply to hold 75 kg with its CoM 0.8 m above the sole's centre.
//! let demand = static_demand(75.0, &Vector3::new(0.0, 0.0, 0.8), &cone.reference())?;
//! // Straight weight is in W_c: no generator direction separates it. The direction that pulls
//! // the foot down is in the polar cone and has a negative product with the demand.
//! let pull_down = wrenchwalk_cone::Wrench::new(0.0, 0.0, -1.0, 0.0, 0.0, 0.0);
//! assert!(cone.is_in_polar(&pull_down, 1e-12));
//! assert!(pull_down.dot(&demand) < 0.0);
//! # Ok::<(), wrenchwalk_cone::ConeError>(())
//! ```

mod contact;
mod criterion;
mod error;
mod friction;
mod sole;
#[cfg(feature = "proptest-support")]
pub mod strategies;
mod wrench;
mod wrench_cone;

pub use contact::{Contact, MAX_FRICTION, centroid, onto_friction_cone, tangent_basis};
pub use criterion::{
    CentroidalState, Membership, dynamic_demand, is_dynamically_stable, is_statically_stable,
    static_demand,
};
pub use error::ConeError;
pub use friction::{FrictionModel, PyramidFit};
pub use sole::FlatSole;
pub use wrench::{
    GRAVITY, Wrench, angular_inertia_wrench, force_of, gravity_wrench, linear_inertia_wrench,
    moment_of, point_force_wrench, shift_reference, wrench,
};
pub use wrench_cone::{ContactFrame, Support, WrenchCone};
