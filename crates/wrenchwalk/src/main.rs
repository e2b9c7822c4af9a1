//! The `wrenchwalk` command-line program.

use std::io::Read;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use wrenchwalk::CliError;
use wrenchwalk::query::{self, ConeQuery, RayQuery};

/// Walking patterns for biped robots on uneven terrain, by the contact-wrench-cone criterion.
#[derive(Debug, Parser)]
#[command(name = "wrenchwalk", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Queries on a contact wrench cone, JSON in and out (for scripting from any language).
    #[command(subcommand)]
    Cone(ConeCommand),
}

/// Input is a JSON document on stdin or in `--input FILE`; the answer is JSON on stdout.
/// Wrenches are `[fx, fy, fz, mx, my, mz]` in N and N·m, moments about `"reference"` (default
/// the world origin). `"solver"` is `"auto"` (native with Clarabel fallback, the default),
/// `"native"` or `"clarabel"`. Bad input: one line on stderr naming the field, exit code 2.
#[derive(Debug, Subcommand)]
enum ConeCommand {
    /// The nearest point of the cone to a wrench, its distance and the contact forces.
    ///
    /// Example:
    ///   echo '{"contacts":[{"position":[0,0,0],"normal":[0,0,1],"friction":0.5}],
    ///          "point":[0,0,100,0,0,0]}' | wrenchwalk cone nearest
    ///
    /// Output: {"nearest":[6],"distance":d,"inside":bool,"forces":[[fx,fy,fz],...],
    ///          "iterations":n,"solver":"native"|"clarabel"}
    #[command(verbatim_doc_comment)]
    Nearest {
        /// Read the query from this file instead of stdin.
        #[arg(long, value_name = "FILE")]
        input: Option<PathBuf>,
    },
    /// Where the ray origin + λ·direction (λ ≥ 0) enters and leaves the cone (paper §7).
    ///
    /// Example:
    ///   echo '{"contacts":[{"position":[0,0,0],"normal":[0,0,1],"friction":0.5}],
    ///          "origin":[0,0,-1,0,0,0],"direction":[0,0,1,0,0,0]}' | wrenchwalk cone ray
    ///
    /// Output: {"lambda_min":a,"lambda_max":b|null,"empty":bool}; null λmax means unbounded;
    /// an empty ray also carries "separator", the normal of a hyperplane that proves it.
    #[command(verbatim_doc_comment)]
    Ray {
        /// Read the query from this file instead of stdin.
        #[arg(long, value_name = "FILE")]
        input: Option<PathBuf>,
    },
}

fn read_input(input: &Option<PathBuf>) -> Result<(String, String), CliError> {
    match input {
        Some(path) => {
            let name = path.display().to_string();
            std::fs::read_to_string(path)
                .map(|text| (text, name.clone()))
                .map_err(|e| CliError::Io {
                    path: name,
                    message: e.to_string(),
                })
        }
        None => {
            let mut text = String::new();
            std::io::stdin()
                .read_to_string(&mut text)
                .map_err(|e| CliError::Io {
                    path: "<stdin>".into(),
                    message: e.to_string(),
                })?;
            Ok((text, "<stdin>".into()))
        }
    }
}

fn run(cli: Cli) -> Result<String, CliError> {
    match cli.command {
        Command::Cone(ConeCommand::Nearest { input }) => {
            let (text, source) = read_input(&input)?;
            let q: ConeQuery = query::parse(&text, &source)?;
            Ok(query::nearest(&q, &source)?.to_string())
        }
        Command::Cone(ConeCommand::Ray { input }) => {
            let (text, source) = read_input(&input)?;
            let q: RayQuery = query::parse(&text, &source)?;
            Ok(query::ray(&q, &source)?.to_string())
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(out) => {
            println!("{out}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("wrenchwalk: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
