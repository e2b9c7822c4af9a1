//! wrenchwalk-io: the files of wrenchwalk, read and written in one place.
//!
//! A walking pattern is a table of samples: [`FIXED_COLUMNS`] (time, phase, step, footholds,
//! the CoM's position, velocity and acceleration, the angular momentum rate, the pelvis and the
//! sole poses) and then one column per joint. [`PatternRow`] is one sample, typed; the same
//! schema writes it ([`write_csv`], [`write_json`]) and reads it back ([`read_pattern`]), with
//! numbers in Rust's `{}` of f64 so that a file reads back to the same bits. Besides: the walk's
//! `summary.json` ([`summary`]) and `timing.json` ([`timing`]), the scenarios compiled into the program ([`BUILT_IN`],
//! [`load_scenario`]) and the deterministic SVG figures ([`plot`], [`com_plot`], [`top_view`],
//! [`com_tracking`], [`torque_plot`]) that the command-line program and the documentation share;
//! the JSON queries of `wrenchwalk cone` and `wrenchwalk domain` ([`query`]: JSON in, JSON
//! out, every field validated); the independent auditor of a pattern file that `wrenchwalk
//! check` runs ([`check`]); a replay's report as `replay.json` ([`replay_json`]); and the
//! scheduling of several scenarios generated at once ([`longest_first`]).
//!
//! ```
//! use wrenchwalk_io::{load_scenario, read_pattern, to_csv};
//! use wrenchwalk_distance::AutoProjector;
//! use wrenchwalk_pattern::{Options, generate};
//!
//! let loaded = load_scenario("flat")?;
//! let generated = generate(&loaded.scenario, &AutoProjector::default(), &Options::default())?;
//! let text = to_csv(&generated.pattern);
//! let table = read_pattern(&text, "pattern.csv")?;
//! assert_eq!(table.len(), generated.pattern.samples.len());
//! assert_eq!(table.rows[0].com, generated.pattern.samples[0].com.position);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod batch;
mod builtin;
pub mod check;
mod csv;
mod error;
mod figures;
mod json;
pub mod plot;
pub mod query;
mod reference;
mod replay_report;
mod row;
mod scenario;
mod summary;
mod table;
pub mod toml;
mod torque_figure;
pub mod xml;

pub use batch::longest_first;
pub use builtin::{
    BUILT_IN, DEFAULT_SCENARIO, built_in_files, built_in_path, built_in_source, write_built_in,
};
pub use csv::{QUATERNION_TOLERANCE, csv_header, read_pattern, to_csv, write_csv};
pub use error::IoError;
pub use figures::{com_plot, com_tracking, top_view};
pub use json::{to_json, write_json};
pub use reference::reference;
pub use replay_report::{replay_json, replay_pattern, replay_timing};
pub use row::{FIXED_COLUMNS, PHASES, PatternRow, PoseColumns, phase_named};
pub use scenario::{LoadedScenario, load_scenario};
pub use summary::{MARGIN_DEFINITION, summary, summary_table, timing};
pub use table::PatternTable;
pub use toml::{InlineTable, TomlValue, TomlWriter};
pub use torque_figure::{JOINTS_PER_PANEL, TorqueSeries, torque_plot};
