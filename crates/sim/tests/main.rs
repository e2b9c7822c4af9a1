//! The crate's integration tests, linked into one test binary (one link instead of one per
//! file: the test command's build time on 2 cores). Each file is a module; shared helpers are
//! the directories' `mod.rs`.

mod common;

mod falls;
mod real_feet;
mod real_robots;
mod scenarios;
mod stabiliser;
mod swing;
mod torques;
