//! The crate's integration tests, linked into one test binary (one link instead of one per
//! file: the test command's build time on 2 cores). Each file is a module; shared helpers are
//! the directories' `mod.rs`.

mod common;

mod com_rates;
mod dynamics;
mod errors;
mod fk_com;
mod ik;
mod ik_any_leg;
mod momentum;
mod real_files;
mod realworld;
