//! Project automation, run as `cargo xtask <command>` (alias in `.cargo/config.toml`).
//!
//! - `cargo xtask fixtures [--check]`: write (or compare) everything under `fixtures/` that is
//!   generated from code.
//! - `cargo xtask docs [--check]`: write (or compare) the generated figures and tables under
//!   `docs/`.
//!
//! Each generator returns the files it would write; this file only writes or compares them, so
//! `--check` is exactly "would writing change anything".

mod generated;
mod robot;
mod terrain;

use std::process::ExitCode;

use generated::GeneratedFile;

fn usage() -> &'static str {
    "usage: cargo xtask <fixtures|docs> [--check]\n\
     \n  fixtures   regenerate fixtures/ (robots, terrains, footstep plans, scenarios)\
     \n  docs       regenerate the generated parts of docs/ (figures, tables)\
     \n  --check    write nothing; exit 1 if a committed file differs from what would be written"
}

/// Every generated fixture file, in a fixed order.
fn fixtures() -> Result<Vec<GeneratedFile>, String> {
    let mut files = robot::fixtures()?;
    files.extend(terrain::fixtures()?);
    Ok(files)
}

/// Every generated documentation file, in a fixed order.
fn docs() -> Result<Vec<GeneratedFile>, String> {
    let mut files = robot::figures()?;
    files.extend(terrain::figures()?);
    Ok(files)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let check = args.iter().any(|a| a == "--check");
    let unknown: Vec<&String> = args
        .iter()
        .skip(1)
        .filter(|a| a.as_str() != "--check")
        .collect();
    if !unknown.is_empty() {
        eprintln!("xtask: unknown argument {:?}\n{}", unknown[0], usage());
        return ExitCode::from(2);
    }
    let result = match args.first().map(String::as_str) {
        Some("fixtures") => fixtures(),
        Some("docs") => docs(),
        Some("-h" | "--help") => {
            println!("{}", usage());
            return ExitCode::SUCCESS;
        }
        _ => {
            eprintln!("{}", usage());
            return ExitCode::from(2);
        }
    };
    let files = match result {
        Ok(f) => f,
        Err(e) => {
            eprintln!("xtask: {e}");
            return ExitCode::FAILURE;
        }
    };
    let root = generated::workspace_root();
    if check {
        let stale = generated::stale(&root, &files);
        if stale.is_empty() {
            println!("xtask: {} generated files are up to date", files.len());
            ExitCode::SUCCESS
        } else {
            for s in &stale {
                eprintln!(
                    "xtask: stale or missing: {s} (run `cargo xtask {}`)",
                    args[0]
                );
            }
            ExitCode::FAILURE
        }
    } else {
        match generated::write_all(&root, &files) {
            Ok(n) => {
                println!("xtask: wrote {n} of {} files", files.len());
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("xtask: {e}");
                ExitCode::FAILURE
            }
        }
    }
}
