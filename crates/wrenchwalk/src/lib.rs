//! wrenchwalk: stable walking patterns for biped robots on uneven terrain, by the
//! contact-wrench-cone criterion of Zheng, Lin, Manocha, Adiwahono and Chew.
//!
//! This crate is the command-line program `wrenchwalk` and a facade over the workspace's
//! crates: [`cone`] (contact wrench cones), [`distance`] (projections and ray intervals),
//! [`terrain`], [`kinematics`] and [`pattern`] (the generator), plus the JSON scripting
//! interface in [`query`], the `walk` command's outputs in [`walk`] and deterministic SVG plots
//! in [`plot`].
//!
//! ```
//! use wrenchwalk::query::{ConeQuery, nearest, parse};
//! let input = r#"{"contacts": [
//!     {"position": [0.1, 0.05, 0], "normal": [0, 0, 1], "friction": 0.5},
//!     {"position": [-0.1, 0.05, 0], "normal": [0, 0, 1], "friction": 0.5},
//!     {"position": [-0.1, -0.05, 0], "normal": [0, 0, 1], "friction": 0.5},
//!     {"position": [0.1, -0.05, 0], "normal": [0, 0, 1], "friction": 0.5}],
//!   "point": [0, 0, 735.75, 0, 0, 0]}"#;
//! let query: ConeQuery = parse(input, "example")?;
//! let answer = nearest(&query, "example")?;
//! assert_eq!(answer["inside"], true);
//! # Ok::<(), wrenchwalk::CliError>(())
//! ```

pub mod check;
mod error;
pub mod plot;
pub mod query;
pub mod walk;

pub use error::CliError;
pub use wrenchwalk_cone as cone;
pub use wrenchwalk_distance as distance;
pub use wrenchwalk_kinematics as kinematics;
pub use wrenchwalk_pattern as pattern;
pub use wrenchwalk_terrain as terrain;

/// The Rust examples of the README, run as doc tests so that it cannot rot.
#[doc = include_str!("../../../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
