//! Every command in the README is run, by this test or by `.ci/run`, so that none of them rots.
//!
//! The README's `sh` blocks are run in order as one bash script in a scratch copy of the
//! repository's inputs, as a new user would run them from a clone, with three substitutions
//! that change only how the program is built, never what runs:
//!
//! - `cargo run --release -p wrenchwalk -- ARGS` runs this test's build of the program with the
//!   same ARGS;
//! - `cargo run ... -p CRATE --example NAME` must be an example that CRATE declares with
//!   `test = true` (so `cargo test` runs it); the line itself is skipped;
//! - any other `cargo` command must be run by a line of `.ci/run` (possibly with more
//!   arguments: `cargo xtask docs` is run as `cargo xtask docs --check`); the line is skipped.
//!
//! Commands quoted in the prose (`` `cargo …` `` spans) are held to the same rules; the few
//! that neither this test nor CI runs are listed in [`NOT_RUN`] with the reason.
//!
//! The README's flat walk replayed as built (`replay flat-out/pattern.csv --scenario flat`) is
//! also the flat scenario's physics test: its `replay.json` is held to the bounds the sim
//! crate's scenario tests hold the other built-in walks to (walks to the end, each foot slips
//! under 5 mm once per foothold, the CoM within 2 cm of the plan per axis, every stabiliser
//! command certified), so that minute of physics runs once, not here and again there.
//!
//! The module is named so that it sorts first: libtest starts a binary's tests in name order,
//! and this, its longest test (that replay), then runs beside the others instead of after
//! them.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Commands the README names that are run neither here nor in CI, and why.
const NOT_RUN: [(&str, &str); 2] = [
    ("bash .ci/run", "it is CI itself"),
    (
        "cargo xtask bench",
        "takes minutes on a quiet machine; its parsing and page are unit tests of xtask",
    ),
];

const RUN_PREFIX: &str = "cargo run --release -p wrenchwalk -- ";

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The `sh` blocks of a Markdown text, and the text outside any fenced block.
fn split(markdown: &str) -> (Vec<String>, String) {
    let (mut blocks, mut prose) = (Vec::new(), String::new());
    let mut current: Option<(bool, String)> = None;
    for line in markdown.lines() {
        let fence = line.trim_start().starts_with("```");
        match (&mut current, fence) {
            (None, true) => {
                let info = line.trim_start().trim_start_matches('`').trim();
                current = Some((matches!(info, "sh" | "bash" | "shell"), String::new()));
            }
            (Some((is_sh, text)), true) => {
                if *is_sh {
                    blocks.push(std::mem::take(text));
                }
                current = None;
            }
            (Some((_, text)), false) => {
                text.push_str(line);
                text.push('\n');
            }
            (None, false) => {
                prose.push_str(line);
                prose.push('\n');
            }
        }
    }
    assert!(current.is_none(), "README: a fenced block is not closed");
    (blocks, prose)
}

/// Inline code spans of `prose` that are shell commands, whitespace normalised.
fn inline_commands(prose: &str) -> Vec<String> {
    prose
        .split('`')
        .skip(1)
        .step_by(2)
        .map(|span| span.split_whitespace().collect::<Vec<_>>().join(" "))
        .filter(|span| {
            ["cargo ", "wrenchwalk ", "bash "]
                .iter()
                .any(|p| span.starts_with(p))
        })
        .collect()
}

/// Whether `command` is run by a line of `.ci/run` (as a whole command within the line).
fn in_ci(ci: &str, command: &str) -> bool {
    ci.lines().map(str::trim).any(|line| {
        !line.starts_with('#')
            && line.match_indices(command).any(|(at, _)| {
                let after = &line[at + command.len()..];
                after.is_empty() || after.starts_with(' ')
            })
    })
}

/// Whether `crate_dir`'s manifest declares example `name` with `test = true`.
fn example_is_tested(package: &str, name: &str) -> bool {
    let dir = package.strip_prefix("wrenchwalk-").unwrap_or("wrenchwalk");
    let manifest = read(&root().join("crates").join(dir).join("Cargo.toml"));
    manifest.split("[[example]]").skip(1).any(|section| {
        let section = section.split("\n[").next().unwrap_or("");
        section.contains(&format!("name = \"{name}\"")) && section.contains("test = true")
    })
}

/// How a README command is covered; `None` when it is not.
fn coverage(command: &str, ci: &str) -> Option<String> {
    if let Some((_, why)) = NOT_RUN.iter().find(|(c, _)| *c == command) {
        return Some(format!("not run: {why}"));
    }
    if let Some(args) = command.strip_prefix(RUN_PREFIX) {
        return Some(format!("run here as `wrenchwalk {args}`"));
    }
    let words: Vec<&str> = command.split_whitespace().collect();
    if words.first() == Some(&"cargo") && words.get(1) == Some(&"run") {
        let after = |flag: &str| {
            words
                .iter()
                .position(|w| *w == flag)
                .and_then(|i| words.get(i + 1))
        };
        if let (Some(package), Some(example)) = (after("-p"), after("--example")) {
            return example_is_tested(package, example)
                .then(|| format!("example run by `cargo test` ({package})"));
        }
    }
    if words.first() == Some(&"cargo") {
        return in_ci(ci, command).then(|| "run by .ci/run".to_string());
    }
    None
}

/// The bash script of one README block: covered `cargo` lines skipped, program runs mapped.
fn script(block: &str, ci: &str, report: &mut Vec<String>) -> String {
    let mut out = String::new();
    for line in block.lines() {
        let command = line.trim();
        assert!(
            !command.ends_with('\\'),
            "README: write each command on one line ({command})"
        );
        let rewritten = if let Some(args) = command.strip_prefix(RUN_PREFIX) {
            format!("\"$WRENCHWALK\" {args}")
        } else if command.starts_with("cargo ") {
            ": skipped".to_string()
        } else {
            line.to_string()
        };
        if command.starts_with("cargo ") {
            let how = coverage(command, ci)
                .unwrap_or_else(|| panic!("README command `{command}` is run by nothing"));
            report.push(format!("{command}: {how}"));
        }
        out.push_str(&rewritten);
        out.push('\n');
    }
    out
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

#[test]
fn are_run_by_this_test_or_by_ci() {
    let readme = read(&root().join("README.md"));
    let ci = read(&root().join(".ci/run"));
    let (blocks, prose) = split(&readme);
    assert!(!blocks.is_empty(), "the README has no sh blocks");

    let mut report = Vec::new();
    let mut full = String::from("set -euo pipefail\n");
    for block in &blocks {
        full.push_str(&script(block, &ci, &mut report));
    }
    // Program runs quoted in the prose run after the blocks; other commands need coverage.
    for command in inline_commands(&prose) {
        let how = coverage(&command, &ci)
            .unwrap_or_else(|| panic!("README command `{command}` is run by nothing"));
        if let Some(args) = command.strip_prefix(RUN_PREFIX) {
            full.push_str(&format!("\"$WRENCHWALK\" {args}\n"));
        }
        report.push(format!("{command}: {how}"));
    }
    // The set-up commands are CI's.
    assert!(in_ci(&ci, "cargo run --release -p wrenchwalk -- walk"));
    assert!(in_ci(&ci, "cargo test --workspace --release"));

    // A fresh place with what a clone has that the commands read: the fixtures.
    let dir = std::env::temp_dir().join(format!("wrenchwalk-readme-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    copy_dir(&root().join("fixtures"), &dir.join("fixtures"));
    let out = Command::new("bash")
        .arg("-c")
        .arg(&full)
        .current_dir(&dir)
        .env("WRENCHWALK", env!("CARGO_BIN_EXE_wrenchwalk"))
        .output()
        .expect("bash runs the README's commands");
    let log = format!(
        "script:\n{full}\nstdout:\n{}\nstderr:\n{}\ncoverage:\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
        report.join("\n")
    );
    assert!(out.status.success(), "{log}");
    // The walks wrote their results: the default's and the user's own scenario's.
    let walks = full.matches("\"$WRENCHWALK\" walk").count();
    let summaries = ["wrenchwalk-out", "wet-out"]
        .iter()
        .filter(|d| dir.join(d).join("summary.json").is_file())
        .count();
    assert!(walks >= 2 && summaries == 2, "{log}");
    flat_replay_walks_on_plan(&dir.join("flat-out"));
    eprintln!("{}", report.join("\n"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The README's flat walk replayed as built (`flat-out/replay/replay.json`), held to the sim
/// crate's bounds for the built-in walks (crates/sim/tests/scenarios.rs): no fall, every
/// sample replayed, each foot slipping under 5 mm with one support phase per foothold, the
/// simulated CoM within 2 cm of the plan on every axis, and the stabiliser's commands all
/// inside the cone (at most 1e-6 N outside a friction cone, no pulling contact, the resultant
/// met to 1e-6).
fn flat_replay_walks_on_plan(walk: &Path) {
    let json = |path: PathBuf| -> serde_json::Value {
        serde_json::from_str(&read(&path)).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    };
    let report = json(walk.join("replay/replay.json"));
    let summary = json(walk.join("summary.json"));
    assert!(
        report["fell"].is_null(),
        "flat as built fell: {}",
        report["fell"]
    );
    let rows = read(&walk.join("pattern.csv")).lines().count() - 1;
    let replayed = report["samples"]["t"].as_array().map(Vec::len);
    assert_eq!(
        replayed,
        Some(rows),
        "flat: one replayed sample per pattern row"
    );
    let footholds = summary["footholds"]
        .as_array()
        .expect("summary.json lists the footholds");
    for slip in report["slip"].as_array().expect("slip per foot") {
        let foot = slip["foot"].as_str().unwrap();
        let max = slip["max"].as_f64().unwrap();
        assert!(max < 5e-3, "flat: the {foot} foot slid {:.2} mm", max * 1e3);
        let on = footholds.iter().filter(|f| f["side"] == foot).count();
        assert_eq!(
            slip["supports"].as_u64(),
            Some(on as u64),
            "flat: one support phase per foothold of the {foot} foot"
        );
    }
    let off = &report["com_vs_plan"]["max"];
    for axis in 0..3 {
        let m = off[axis].as_f64().unwrap();
        assert!(
            m < 0.02,
            "flat: the CoM left the plan by {:.1} mm on axis {axis}",
            m * 1e3
        );
    }
    let stabiliser = &report["stabiliser"];
    assert!(
        stabiliser["commands"].as_u64().unwrap() > 20_000,
        "{stabiliser}"
    );
    assert!(
        stabiliser["max_friction_excess"].as_f64().unwrap() <= 1e-6,
        "{stabiliser}"
    );
    assert!(
        stabiliser["min_normal_force"].as_f64().unwrap() >= 0.0,
        "{stabiliser}"
    );
    assert!(
        stabiliser["max_resultant_error"].as_f64().unwrap() <= 1e-6,
        "{stabiliser}"
    );
}

#[test]
fn the_checker_catches_an_uncovered_command() {
    let ci = "cargo test --workspace\ncargo xtask fixtures --check\n";
    assert!(coverage("cargo test --workspace", ci).is_some());
    assert!(coverage("cargo test", ci).is_some());
    assert!(coverage("cargo xtask fixtures", ci).is_some());
    assert!(coverage("cargo xtask fixtures --check --verbose", ci).is_none());
    assert!(coverage("cargo clippy --workspace", ci).is_none());
    assert!(
        coverage(
            "cargo run -p wrenchwalk-distance --example static_stability",
            ci
        )
        .is_some()
    );
    assert!(
        coverage(
            "cargo run -p wrenchwalk-distance --example no_such_example",
            ci
        )
        .is_none()
    );
    assert!(coverage("cargo run --release -p wrenchwalk -- walk flat", ci).is_some());
    let mut report = Vec::new();
    let s = script(
        "cargo run --release -p wrenchwalk -- walk\nls out\n",
        ci,
        &mut report,
    );
    assert_eq!(s, "\"$WRENCHWALK\" walk\nls out\n");
    let (blocks, prose) =
        split("a `cargo doc --workspace\n--no-deps` b\n```sh\nx\n```\n```text\ny\n```\n");
    assert_eq!(blocks, ["x\n"]);
    assert_eq!(inline_commands(&prose), ["cargo doc --workspace --no-deps"]);
}
