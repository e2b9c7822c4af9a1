//! What the program leaves behind, whatever happens: a closed stdout ends it quietly, `--out`
//! is written whole or not at all and never where wrenchwalk did not write before, two runs of
//! the same walk give the same bytes but for `timing.json`, and the options of `replay` and
//! `export` are bounded.

use crate::cli;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::sync::OnceLock;

use cli::{run, scratch, wrenchwalk};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The flat walk, written once for the tests of this file.
fn flat() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = scratch("outputs-flat");
        let (code, _, err) = run(&["walk", "flat", "--out", s(&dir)]);
        assert_eq!(code, 0, "{err}");
        dir
    })
}

/// Every file under `dir` (relative path, `/`-separated) with its bytes.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut found = BTreeMap::new();
    let mut pending = vec![PathBuf::new()];
    while let Some(rel) = pending.pop() {
        for entry in std::fs::read_dir(dir.join(&rel)).unwrap() {
            let entry = entry.unwrap();
            let path = rel.join(entry.file_name());
            if entry.file_type().unwrap().is_dir() {
                pending.push(path);
            } else {
                let bytes = std::fs::read(entry.path()).unwrap();
                found.insert(path.to_string_lossy().replace('\\', "/"), bytes);
            }
        }
    }
    found
}

fn names(dir: &Path) -> Vec<String> {
    files(dir).into_keys().collect()
}

/// The names in `dir` itself, hidden ones included.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Runs `wrenchwalk ARGS` with stdout a pipe whose reader is already gone, and `stdin` fed
/// in: exit code and stderr.
fn into_closed_pipe(args: &[&str], stdin: Option<&str>) -> (Option<i32>, String) {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let mut child = cli::spawn(args, Stdio::piped(), writer);
    if let Some(text) = stdin {
        use std::io::Write;
        let _ = child.stdin.take().unwrap().write_all(text.as_bytes());
    }
    drop(child.stdin.take());
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const NEAREST: &str = r#"{"contacts":[{"position":[0,0,0],"normal":[0,0,1],"friction":0.5}],
    "point":[0,0,100,0,0,0]}"#;

const RAY: &str = r#"{"contacts":[{"position":[0,0,0],"normal":[0,0,1],"friction":0.5}],
    "origin":[0,0,-1,0,0,0], "direction":[0,0,1,0,0,0]}"#;

const DOMAIN: &str = r#"{"contacts":[{"position":[0.15,0.07,0],"normal":[0,0,1],"friction":0.5},
    {"position":[-0.15,0.07,0],"normal":[0,0,1],"friction":0.5},
    {"position":[-0.15,-0.07,0],"normal":[0,0,1],"friction":0.5},
    {"position":[0.15,-0.07,0],"normal":[0,0,1],"friction":0.5}]}"#;

/// `export mjcf PATTERN --scenario flat --out OUT`.
fn export_into<'a>(pattern: &'a Path, out: &'a Path) -> Vec<&'a str> {
    let (pattern, out) = (s(pattern), s(out));
    vec![
        "export",
        "mjcf",
        pattern,
        "--scenario",
        "flat",
        "--out",
        out,
    ]
}

#[test]
fn a_closed_stdout_ends_every_command_quietly() {
    let root = scratch("closed-pipe");
    let pattern = flat().join("pattern.csv");
    let walk = root.join("walk");
    let mjcf = root.join("mjcf");
    let cases: Vec<(Vec<&str>, Option<&str>)> = vec![
        (vec!["--help"], None),
        (vec!["walk", "--help"], None),
        (vec!["cone", "nearest"], Some(NEAREST)),
        (vec!["cone", "ray"], Some(RAY)),
        (vec!["domain"], Some(DOMAIN)),
        (vec!["walk", "flat", "--out", s(&walk)], None),
        (export_into(&pattern, &mjcf), None),
    ];
    for (args, stdin) in cases {
        let (code, err) = into_closed_pipe(&args, stdin);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(!err.to_lowercase().contains("pipe"), "{args:?}: {err}");
        assert_eq!(code, Some(141), "{args:?}: {err}");
    }
    // The files were complete before the program printed.
    assert!(walk.join("pattern.csv").is_file() && mjcf.join("scene.xml").is_file());
}

#[test]
fn two_runs_differ_in_timing_json_alone() {
    let b = scratch("outputs-flat-again");
    let (code, _, err) = run(&["walk", "flat", "--out", s(&b)]);
    assert_eq!(code, 0, "{err}");
    let (mut a, mut b) = (files(flat()), files(&b));
    for timing in [a.remove("timing.json"), b.remove("timing.json")] {
        let timing: serde_json::Value = serde_json::from_slice(&timing.unwrap()).unwrap();
        assert!(timing["generation_seconds"].as_f64().unwrap() >= 0.0);
    }
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (name, bytes) in &a {
        assert!(*bytes == b[name], "{name} differs between two runs");
    }
    let summary = String::from_utf8(a["summary.json"].clone()).unwrap();
    assert!(!summary.contains("seconds\""), "no timing in summary.json");
}

#[test]
fn a_reused_folder_keeps_nothing_of_the_earlier_run() {
    let out = scratch("reuse");
    let (code, _, err) = run(&["walk", "flat", "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    assert!(out.join("pattern.csv").is_file() && out.join("scenario").is_dir());
    // The same walk from a scenario file of the user's: no `scenario/` of the built-in, and
    // JSON instead of CSV.
    let mine = scratch("reuse-scenario");
    std::fs::rename(out.join("scenario"), &mine).unwrap();
    let (code, _, err) = run(&["walk", "flat", "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    let file = mine.join("scenarios/flat.toml");
    let (code, _, err) = run(&["walk", s(&file), "--format", "json", "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    let found = names(&out);
    assert!(found.contains(&"pattern.json".to_string()), "{found:?}");
    assert!(
        !found
            .iter()
            .any(|f| f == "pattern.csv" || f.starts_with("scenario/")),
        "stale files of the earlier run: {found:?}"
    );
    let parent = out.parent().unwrap();
    let name = out.file_name().unwrap().to_string_lossy().into_owned();
    assert!(
        !listing(parent)
            .iter()
            .any(|n| n.starts_with(&format!(".{name}."))),
        "a temporary folder was left beside --out"
    );
}

#[test]
fn an_obstacle_midway_never_leaves_a_mixed_folder() {
    let out = scratch("obstacle");
    let (code, _, err) = run(&["walk", "flat", "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    // Where summary.json was, an empty folder: a write of summary.json there fails.
    std::fs::remove_file(out.join("summary.json")).unwrap();
    std::fs::create_dir(out.join("summary.json")).unwrap();
    let before = files(&out);
    let (code, _, err) = run(&["walk", "flat", "--format", "json", "--out", s(&out)]);
    let after = files(&out);
    if code == 0 {
        assert!(after.contains_key("pattern.json") && after.contains_key("summary.json"));
        assert!(
            !after.contains_key("pattern.csv"),
            "mixed: {:?}",
            after.keys()
        );
    } else {
        assert!(before == after, "a failed run changed --out: {err}");
    }
}

#[test]
fn folders_wrenchwalk_did_not_write_are_refused_and_left_as_they_were() {
    let root = scratch("refused");
    std::fs::create_dir_all(&root).unwrap();
    // A typo such as `--out ~`: a folder of the user's.
    let home = root.join("home");
    std::fs::create_dir_all(home.join("documents")).unwrap();
    std::fs::write(home.join("documents/thesis.tex"), "mine").unwrap();
    // A regular file, and a path under it.
    let file = root.join("file.txt");
    std::fs::write(&file, "mine").unwrap();
    let under_file = file.join("out");
    // A walk's folder given to another command.
    let walk = flat();
    let walk_before = files(walk);
    let pattern = walk.join("pattern.csv");
    let before = files(&root);
    for (args, field) in [
        (vec!["walk", "flat", "--out", s(&home)], "--out"),
        (vec!["walk", "flat", "--out", s(&file)], "--out"),
        (vec!["walk", "flat", "--out", s(&under_file)], "file.txt"),
        (
            vec![
                "replay",
                s(&pattern),
                "--scenario",
                "flat",
                "--out",
                s(walk),
            ],
            "wrenchwalk walk",
        ),
        (export_into(&pattern, walk), "wrenchwalk walk"),
    ] {
        let (code, out, err) = run(&args);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert!(
            err.contains(field) && err.lines().count() == 1,
            "{args:?}: {err}"
        );
    }
    assert!(files(&root) == before, "a refused run changed something");
    assert_eq!(listing(&root), ["file.txt", "home"]);
    assert!(files(walk) == walk_before, "the walk's folder changed");
}

/// `pattern.csv` of the flat walk with `edit` applied to the cells of row `row` (0 the first
/// sample), written as `name` in a scratch folder.
fn edited(name: &str, row: usize, edit: impl Fn(&[String], &mut Vec<String>)) -> PathBuf {
    let text = std::fs::read_to_string(flat().join("pattern.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let header: Vec<String> = lines[0].split(',').map(str::to_owned).collect();
    let row = if row == usize::MAX {
        lines.len() - 2
    } else {
        row
    };
    let mut cells: Vec<String> = lines[row + 1].split(',').map(str::to_owned).collect();
    edit(&header, &mut cells);
    lines[row + 1] = cells.join(",");
    let dir = scratch(&format!("edited-{name}"));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    path
}

fn set(header: &[String], cells: &mut [String], column: &str, value: &str) {
    let k = header.iter().position(|h| h == column).unwrap();
    cells[k] = value.to_owned();
}

/// Runs `args`, killing the program if it has not ended after `limit` seconds: a guard against
/// a hang, not a measure of speed.
fn run_or_kill(args: &[&str], limit: u64) -> (i32, String) {
    let mut child = cli::spawn(args, Stdio::null(), Stdio::null());
    for _ in 0..limit * 10 {
        if child.try_wait().unwrap().is_some() {
            let out = child.wait_with_output().unwrap();
            let err = String::from_utf8_lossy(&out.stderr).into_owned();
            return (out.status.code().unwrap_or(-1), err);
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    let _ = child.kill();
    panic!("{args:?} did not end within {limit} s");
}

#[test]
fn replay_refuses_patterns_and_options_beyond_their_bounds() {
    let out = scratch("replay-bounds");
    let out = s(&out);
    let pattern = flat().join("pattern.csv");
    let late = edited("late.csv", usize::MAX, |h, c| set(h, c, "t", "1e300"));
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec![s(&late)], "lasts"),
        (vec![s(&pattern), "--time-step", "1e-9"], "--time-step"),
        (vec![s(&pattern), "--time-step", "NaN"], "--time-step"),
        (vec![s(&pattern), "--time-step=-0.001"], "--time-step"),
        (vec![s(&pattern), "--time-step", "inf"], "--time-step"),
        (vec![s(&pattern), "--substeps", "0"], "--substeps"),
        (vec![s(&pattern), "--substeps", "100000"], "--substeps"),
        (vec![s(&pattern), "--stiffness", "1e300"], "--stiffness"),
        (vec![s(&pattern), "--stiffness=-1"], "--stiffness"),
        (vec![s(&pattern), "--damping", "inf"], "--damping"),
        (vec![s(&pattern), "--damping=-5"], "--damping"),
        // Each step allowed, their product not: 20 s at 1e-5 s is 2 million steps.
        (vec![s(&pattern), "--time-step", "1e-5"], "physics steps"),
    ];
    for (mut args, want) in cases {
        let mut all = vec!["replay"];
        all.append(&mut args);
        all.extend(["--scenario", "flat", "--out", out]);
        let (code, err) = run_or_kill(&all, 300);
        assert_eq!(code, 2, "{all:?}: {err}");
        assert!(
            err.contains(want) && err.lines().count() == 1,
            "{all:?}: {err}"
        );
    }
}

#[test]
fn export_refuses_bad_quaternions_and_options_beyond_their_bounds() {
    let out = scratch("export-bounds");
    let out = s(&out);
    let pattern = flat().join("pattern.csv");
    let zero = |column: &'static str| {
        move |h: &[String], c: &mut Vec<String>| {
            for axis in ["qw", "qx", "qy", "qz"] {
                set(h, c, &format!("{column}_{axis}"), "0");
            }
        }
    };
    let zero_pelvis = edited("zero-pelvis.csv", 10, zero("pelvis"));
    let zero_sole = edited("zero-sole.csv", 0, zero("left_sole"));
    let long = edited("long.csv", 10, |h, c| set(h, c, "pelvis_qw", "1.1"));
    let late = edited("late.csv", usize::MAX, |h, c| set(h, c, "t", "1e300"));
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![s(&zero_pelvis)],
            "zero-pelvis.csv:12: pelvis_qw..pelvis_qz",
        ),
        (
            vec![s(&zero_sole)],
            "zero-sole.csv:2: left_sole_qw..left_sole_qz",
        ),
        (vec![s(&long)], "long.csv:12: pelvis_qw..pelvis_qz"),
        (vec![s(&late)], "late.csv: t"),
        (vec![s(&pattern), "--kp", "1e300"], "--kp"),
        (vec![s(&pattern), "--kp", "nan"], "--kp"),
        (
            vec![s(&pattern), "--damping-ratio", "inf"],
            "--damping-ratio",
        ),
        (vec![s(&pattern), "--damping-ratio", "0"], "--damping-ratio"),
        (vec![s(&pattern), "--armature=-1"], "--armature"),
        (vec![s(&pattern), "--armature", "1e9"], "--armature"),
        (vec![s(&pattern), "--timestep", "1e-9"], "--timestep"),
        (vec![s(&pattern), "--timestep", "1"], "--timestep"),
    ];
    for (mut args, want) in cases {
        let mut all = vec!["export", "mjcf"];
        all.append(&mut args);
        all.extend(["--scenario", "flat", "--out", out]);
        let (code, _, err) = wrenchwalk(&all, None);
        assert_eq!(code, 2, "{all:?}: {err}");
        assert!(
            err.contains(want) && err.lines().count() == 1,
            "{all:?}: {err}"
        );
    }
    assert!(!Path::new(out).exists(), "a refused export wrote {out}");
}
