//! Distance from a point to a contact wrench cone, and where a ray enters and leaves it
//! (Zheng et al., §7; Zheng & Chew 2009).
//!
//! Every stability question of the walking pattern generator reduces to two queries on the cone
//! `W_c` of `wrenchwalk-cone`: the nearest point of `W_c` to a wrench (how far from stable),
//! and the interval of `λ` for which `w0 + λ ū` lies in `W_c` (how much acceleration, how far
//! the CoM may move). This crate answers both behind one trait, [`ConeProjector`]:
//!
//! - [`ZhengChew`], the native solver: microseconds, no allocation per iteration, warm starts;
//! - [`ClarabelProjector`], the same projection as a second-order cone program (feature
//!   `clarabel`, on by default): slower, independent, the reference in tests;
//! - [`AutoProjector`], the default: native, falling back to Clarabel when the native iteration
//!   does not converge or its certificate does not check, reporting which one answered.
//!
//! Every [`Projection`] carries the contact forces that produce its nearest point, so
//! [`Projection::certify`] can check the Moreau decomposition without trusting the solver.
//!
//! ```
//! use nalgebra::{Isometry3, Vector3};
//! use wrenchwalk_cone::{FlatSole, FrictionModel, WrenchCone, Wrench, static_demand};
//! use wrenchwalk_distance::{AutoProjector, ConeProjector, RayInterval, ray_interval};
//!
//! // One 0.31 m x 0.14 m sole flat on the ground, μ = 0.5, a 75 kg robot.
//! let contacts = FlatSole::new(0.31, 0.14)?.contacts(&Isometry3::identity(), 0.5)?;
//! let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact)?;
//! let solver = AutoProjector::default();
//!
//! // Statically stable with the CoM above the sole: distance zero.
//! let demand = static_demand(75.0, &Vector3::new(0.05, 0.0, 0.8), &cone.reference())?;
//! let p = solver.project(&cone, &demand)?;
//! assert!(p.is_inside(&demand));
//!
//! // How far can the CoM move along +x at this height and stay statically stable?
//! // The demand moves along the ray -w_G(p0) + ρ [0; e_x × (-M g)].
//! let m = 75.0 * 9.81;
//! let direction = Wrench::new(0.0, 0.0, 0.0, 0.0, -m, 0.0);
//! let start = static_demand(75.0, &Vector3::new(0.0, 0.0, 0.8), &cone.reference())?;
//! match ray_interval(&solver, &cone, &start, &direction)? {
//!     RayInterval::Bounded { min, max, .. } => {
//!         assert!(min.abs() < 1e-9);
//!         assert!((max - 0.155).abs() < 1e-6); // the sole's front edge
//!     }
//!     other => panic!("unexpected {other:?}"),
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod axis_margin;
#[cfg(feature = "clarabel")]
mod clarabel_projector;
#[cfg(feature = "clarabel")]
mod clarabel_ray;
mod error;
mod fallback;
mod magnitude;
mod nnls;
mod polish;
mod projection;
mod ray;
mod ray_exit;
mod recentre;
mod warm;
mod zheng_chew;

pub use axis_margin::{AxisMargin, axis_margin, axis_margin_by};
#[cfg(feature = "clarabel")]
pub use clarabel_projector::ClarabelProjector;
#[cfg(feature = "clarabel")]
pub use clarabel_ray::ray_interval_direct;
pub use error::DistanceError;
pub use fallback::AutoProjector;
pub use projection::{ConeProjector, MoreauCheck, Projected, Projection, SolverKind};
pub use ray::{
    RayHint, RayInterval, RaySettings, ray_interval, ray_interval_hinted, ray_interval_warm,
    ray_interval_with,
};
pub use warm::WarmStart;
pub use zheng_chew::ZhengChew;

/// The examples of `docs/cones.md`, compiled and run as doc tests so that the page cannot rot.
#[doc = include_str!("../../../docs/cones.md")]
#[cfg(doctest)]
pub struct ConesGuide;
