//! The crate's integration tests, linked into one test binary (one link instead of one per
//! file: the test command's build time on 2 cores). Each file is a module; shared helpers are
//! the directories' `mod.rs`.

mod cli;
mod common;
// Not a module of `common`: the lib's MJCF tests include `common/mod.rs`, `init::feet`'s unit
// tests this file.
#[path = "common/urdf.rs"]
mod urdf;

// First in name order, so that libtest starts it first: see the module's doc.
mod all_readme_commands;
mod check;
mod check_limits;
mod check_tamper;
mod cli_cone;
mod cli_export;
mod cli_init;
mod cli_numeric_ik;
mod cli_outputs;
mod cli_query_input;
mod cli_replay;
mod cli_urdf;
mod cli_walk;
mod frames;
mod query_fuzz;
mod real_robots_export;
mod walk_errors;
mod walk_fuzz;
mod walk_hardening;
mod walk_limits;
mod walk_scenarios;
