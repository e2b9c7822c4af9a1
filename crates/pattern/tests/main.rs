//! The crate's integration tests, linked into one test binary (one link instead of one per
//! file: the test command's build time on 2 cores). Each file is a module; shared helpers are
//! the directories' `mod.rs`.

mod scenario_docs;
mod scenario_errors;
mod scenario_fixtures;
mod scenario_source;
mod torque_limits;
mod torques;
mod walk;
