//! A pattern file written and read back: the flat built-in walked, its rows as CSV, the CSV
//! read into typed rows, and a few of them printed.
//! `cargo run --release -p wrenchwalk-io --example pattern_file`

use wrenchwalk_distance::AutoProjector;
use wrenchwalk_io::{PatternTable, load_scenario, read_pattern, write_csv};
use wrenchwalk_pattern::{Options, generate};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let loaded = load_scenario("flat")?;
    let generated = generate(
        &loaded.scenario,
        &AutoProjector::default(),
        &Options::default(),
    )?;
    let table = PatternTable::from_pattern(&generated.pattern, "pattern.csv");
    let text = write_csv(&table);
    // The file reads back to the same bits: every number is written as Rust's `{}` of f64.
    let read = read_pattern(&text, "pattern.csv")?;
    assert_eq!(read, table);
    println!(
        "{} rows, {} joints; every 200th sample:",
        read.len(),
        read.joint_names.len()
    );
    for row in read.rows.iter().step_by(200) {
        println!(
            "t {:5.2} s  {:<8}  CoM ({:.3}, {:.3}, {:.3}) m  feet down {:?}",
            row.t,
            row.phase.name(),
            row.com.x,
            row.com.y,
            row.com.z,
            row.footholds.map(|f| f.is_some())
        );
    }
    Ok(())
}
