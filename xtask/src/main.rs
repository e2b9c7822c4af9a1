//! Project automation, run as `cargo xtask <command>` (alias in `.cargo/config.toml`; built in
//! release, because `docs` generates four whole walks).
//!
//! - `cargo xtask fixtures [--check]`: write (or compare) everything under `fixtures/` that is
//!   generated from code.
//! - `cargo xtask docs [--check]`: write (or compare) the generated figures, pages and tables
//!   under `docs/`. The Python walkthrough of `docs/python.md` runs under the interpreter
//!   `WRENCHWALK_PYTHON` names (with the `wrenchwalk` package and matplotlib), and is left as
//!   committed without it.
//! - `cargo xtask bench`: run the criterion benches and write `docs/benchmarks.md`.
//! - `cargo xtask msrv`: check that every package of the dependency graph accepts the
//!   workspace's `rust-version`.
//!
//! Each generator returns the files it would write; this file only writes or compares them, so
//! `--check` is exactly "would writing change anything".

mod architecture;
mod bench;
mod domains;
mod generated;
mod latency_figure;
mod msrv;
mod robot;
mod terrain;
mod validation;
mod validation_mujoco;
mod walks;
mod walkthrough;

use std::path::Path;
use std::process::ExitCode;

use generated::GeneratedFile;

fn usage() -> &'static str {
    "usage: cargo xtask <fixtures|docs> [--check]\n       cargo xtask bench\n       cargo xtask msrv\n\
     \n  fixtures   regenerate fixtures/ (robots, terrains, footstep plans, scenarios)\
     \n  docs       regenerate the generated parts of docs/ (figures, pages, tables); the Python\
     \n             walkthrough of docs/python.md only with WRENCHWALK_PYTHON set to a Python\
     \n             that has the wrenchwalk package and matplotlib\
     \n  --check    write nothing; exit 1 if a committed file differs from what would be written\
     \n  bench      run the criterion benches and write docs/benchmarks.md (takes minutes)\
     \n  msrv       check that every dependency accepts the workspace's rust-version"
}

/// Every generated fixture file, in a fixed order.
fn fixtures() -> Result<Vec<GeneratedFile>, String> {
    let mut files = robot::fixtures()?;
    files.extend(terrain::fixtures()?);
    Ok(files)
}

/// One generator of documentation files.
type Generator<'a> = Box<dyn FnOnce() -> Result<Vec<GeneratedFile>, String> + Send + 'a>;

/// Every generated documentation file, in a fixed order. Sections of hand-written pages are
/// spliced into the pages as they are under `root`.
fn docs(root: &Path) -> Result<Vec<GeneratedFile>, String> {
    // The generators are independent (each writes files of its own and reads only committed
    // ones), so their files are those a run one after the other gives.
    let generators: Vec<Generator<'_>> = vec![
        Box::new(robot::figures),
        Box::new(terrain::figures),
        Box::new(walks::docs),
        Box::new(validation::docs),
        Box::new(|| domains::docs(root)),
        Box::new(|| architecture::docs(root)),
        Box::new(|| {
            Ok(walkthrough::docs(root)?.unwrap_or_else(|| {
                eprintln!(
                    "xtask: docs/python.md's walkthrough is left as committed: set {}=<a Python \
                     with the wrenchwalk package and matplotlib> to run {}",
                    walkthrough::PYTHON,
                    walkthrough::SCRIPT
                );
                Vec::new()
            }))
        }),
    ];
    generated::in_parallel(generators).map(|files| files.into_iter().flatten().collect())
}

/// What `--check` found, or what writing did.
#[derive(Debug, PartialEq)]
enum Outcome {
    /// Every file is up to date (`--check`), or this many were written out of the total.
    Done { written: usize, total: usize },
    /// `--check` found these files stale or missing.
    Stale(Vec<String>),
}

/// Compares (`check`) or writes `files` under `root`.
fn apply(root: &Path, files: &[GeneratedFile], check: bool) -> Result<Outcome, String> {
    if check {
        let stale = generated::stale(root, files);
        if stale.is_empty() {
            Ok(Outcome::Done {
                written: 0,
                total: files.len(),
            })
        } else {
            Ok(Outcome::Stale(stale))
        }
    } else {
        Ok(Outcome::Done {
            written: generated::write_all(root, files)?,
            total: files.len(),
        })
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let check = args.iter().any(|a| a == "--check");
    let command = args.first().map(String::as_str);
    let unknown: Vec<&String> = args
        .iter()
        .skip(1)
        .filter(|a| a.as_str() != "--check" || command == Some("bench"))
        .collect();
    if !unknown.is_empty() {
        eprintln!("xtask: unknown argument {:?}\n{}", unknown[0], usage());
        return ExitCode::from(2);
    }
    let root = generated::workspace_root();
    if command == Some("msrv") {
        return match msrv::run(&root) {
            Ok(line) => {
                println!("{line}");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("xtask: {e}");
                ExitCode::FAILURE
            }
        };
    }
    let result = match command {
        Some("fixtures") => fixtures(),
        Some("docs") => docs(&root),
        Some("bench") => bench::run(&root),
        Some("-h" | "--help") => {
            println!("{}", usage());
            return ExitCode::SUCCESS;
        }
        _ => {
            eprintln!("{}", usage());
            return ExitCode::from(2);
        }
    };
    let outcome = result.and_then(|files| apply(&root, &files, check));
    match outcome {
        Ok(Outcome::Done { written: 0, total }) if check => {
            println!("xtask: {total} generated files are up to date");
            ExitCode::SUCCESS
        }
        Ok(Outcome::Done { written, total }) => {
            println!("xtask: wrote {written} of {total} files");
            ExitCode::SUCCESS
        }
        Ok(Outcome::Stale(stale)) => {
            for s in &stale {
                eprintln!(
                    "xtask: stale or missing: {s} (run `cargo xtask {}`)",
                    args[0]
                );
            }
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Copies the committed files a generator claims into a scratch root.
    fn copy_committed(files: &[GeneratedFile], name: &str) -> std::path::PathBuf {
        let from = generated::workspace_root();
        let to = std::env::temp_dir().join(format!("xtask-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&to);
        for f in files {
            let target = to.join(&f.path);
            std::fs::create_dir_all(target.parent().unwrap()).unwrap();
            if let Ok(bytes) = std::fs::read(from.join(&f.path)) {
                std::fs::write(target, bytes).unwrap();
            }
        }
        to
    }

    #[test]
    fn fixtures_check_passes_on_the_committed_tree_and_fails_after_a_generator_change() {
        let mut files = fixtures().unwrap();
        let total = files.len();
        let root = generated::workspace_root();
        assert_eq!(
            apply(&root, &files, true).unwrap(),
            Outcome::Done { written: 0, total }
        );
        // A generator that now writes one more line into the slope-set-1 terrain.
        let scratch = copy_committed(&files, "fixtures-changed");
        let changed = "fixtures/terrains/slope-set-1.toml";
        let f = files.iter_mut().find(|f| f.path == changed).unwrap();
        f.contents.extend_from_slice(b"# a generator change\n");
        assert_eq!(
            apply(&scratch, &files, true).unwrap(),
            Outcome::Stale(vec![changed.to_string()])
        );
        // Writing brings the tree up to date, touching only that file.
        assert_eq!(
            apply(&scratch, &files, false).unwrap(),
            Outcome::Done { written: 1, total }
        );
        assert_eq!(
            apply(&scratch, &files, true).unwrap(),
            Outcome::Done { written: 0, total }
        );
        // A generator that adds a file reports it as missing.
        files.push(GeneratedFile::text("fixtures/new.toml", "x = 1\n"));
        assert_eq!(
            apply(&scratch, &files, true).unwrap(),
            Outcome::Stale(vec!["fixtures/new.toml".to_string()])
        );
        let _ = std::fs::remove_dir_all(&scratch);
    }

    #[test]
    fn docs_check_fails_after_a_change_to_a_figure_generator_or_a_spliced_table() {
        // The figures that need no walk: robot and terrain pictures, the static domains.
        let root = generated::workspace_root();
        let mut files = robot::figures().unwrap();
        files.extend(terrain::figures().unwrap());
        files.extend(domains::docs(&root).unwrap());
        let total = files.len();
        assert_eq!(
            apply(&root, &files, true).unwrap(),
            Outcome::Done { written: 0, total }
        );
        let scratch = copy_committed(&files, "docs-changed");
        // One figure drawn differently and one generated table with another row.
        for f in files
            .iter_mut()
            .filter(|f| f.path == "docs/figures/robot-side.svg" || f.path == "docs/algorithm.md")
        {
            let text = String::from_utf8(f.contents.clone()).unwrap();
            f.contents = text
                .replacen("<rect", "<rect data-changed=\"1\"", 1)
                .into_bytes();
            f.contents = String::from_utf8(f.contents.clone())
                .unwrap()
                .replacen("| one sole on a 0°", "| one sole on a flat 0°", 1)
                .into_bytes();
        }
        assert_eq!(
            apply(&scratch, &files, true).unwrap(),
            Outcome::Stale(vec![
                "docs/figures/robot-side.svg".to_string(),
                "docs/algorithm.md".to_string()
            ])
        );
        let _ = std::fs::remove_dir_all(&scratch);
    }
}
