//! wrenchwalk: stable walking patterns for biped robots on uneven terrain, by the
//! contact-wrench-cone criterion of Zheng, Lin, Manocha, Adiwahono and Chew.
//!
//! This crate is the command-line program `wrenchwalk` (its commands are private modules) and
//! a facade over the workspace's crates: [`cone`] (contact wrench cones), [`distance`]
//! (projections and ray intervals), [`terrain`], [`kinematics`], [`pattern`] (the generator),
//! [`sim`] (physics replay) and [`io`] (pattern files, summaries, built-in scenarios, plots).
//! It re-exports the JSON queries the program answers ([`parse`], [`nearest`], [`ray`],
//! [`domain`], from [`io::query`]) and the independent auditor of `wrenchwalk check`
//! ([`audit`], from [`io::check`]); of its own it offers the physics settings of the MuJoCo
//! scenes `wrenchwalk export mjcf` writes ([`mjcf_scene_settings`]).
//!
//! ```
//! use wrenchwalk::{ConeQuery, nearest, parse};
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

mod check;
mod cli;
mod console;
mod error;
mod export;
mod init;
mod outdir;
mod replay;
mod walk;

pub use error::CliError;
pub use export::{SceneSetting, mjcf_scene_settings};
pub use wrenchwalk_cone as cone;
pub use wrenchwalk_distance as distance;
pub use wrenchwalk_io as io;
pub use wrenchwalk_io::check::{
    AuditReport, AuditSettings, FIGURE_NAMES, Failure, FailureKind, Figure, JerkAudit, JointTorque,
    LOAD_WORTH_DRAWING, LandingAudit, PhaseAudit, TorqueAudit, TorqueSample, audit, torque_figures,
};
pub use wrenchwalk_io::query::{
    ConeQuery, ContactIn, DomainQuery, Nearest, PreparedCone, RayQuery, SolverChoice, domain,
    nearest, parse, ray, ray_json,
};
pub use wrenchwalk_kinematics as kinematics;
pub use wrenchwalk_pattern as pattern;
pub use wrenchwalk_sim as sim;
pub use wrenchwalk_terrain as terrain;

/// Runs the command-line program on this process's arguments: prints the output (an error as
/// one line on stderr) and returns the exit code. `src/main.rs` is this call alone. A stdout
/// closed early (`wrenchwalk walk | head -1`) ends it quietly with exit code 141.
pub fn run_command_line() -> std::process::ExitCode {
    cli::main()
}

/// The Rust examples of the README, run as doc tests so that it cannot rot.
#[doc = include_str!("../../../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
