//! `wrenchwalk replay`, run as a user would: on a pattern `wrenchwalk walk` wrote, on the same
//! pattern bent so that the robot must fall, and on bad input.

use crate::cli;

use std::path::Path;

use cli::{run, scratch};
use serde_json::Value;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `wrenchwalk replay PATTERN --scenario SCENARIO --out OUT` and any further arguments.
fn replay(pattern: &Path, scenario: &str, out: &Path, more: &[&str]) -> (i32, String, String) {
    let mut args = vec![
        "replay",
        s(pattern),
        "--scenario",
        scenario,
        "--out",
        s(out),
    ];
    args.extend(more);
    run(&args)
}

/// `pattern.csv` with both ankles pitched forward by up to 0.5 rad from 1 s on (over 0.5 s):
/// the whole robot leans forward over its toes.
fn bend_ankles(csv: &str) -> String {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let ankles: Vec<usize> = ["l_ankle_pitch", "r_ankle_pitch"]
        .iter()
        .map(|n| header.iter().position(|c| c == n).unwrap())
        .collect();
    let mut out = header.join(",") + "\n";
    for line in lines {
        let mut cells: Vec<String> = line.split(',').map(str::to_owned).collect();
        let t: f64 = cells[0].parse().unwrap();
        let lean = 0.5 * ((t - 1.0) / 0.5).clamp(0.0, 1.0);
        for &k in &ankles {
            let v: f64 = cells[k].parse().unwrap();
            cells[k] = (v + lean).to_string();
        }
        out += &(cells.join(",") + "\n");
    }
    out
}

/// The built-in flat scenario cut to its first two steps (a stride, then the feet side by
/// side), written into `dir` as `scenario.toml` with its own plan: a 7 s walk in place of the
/// 25 s one. What this file tests is the command's files, exit codes and report; the built-in
/// walks replayed whole, as built, and their bounds are the sim crate's scenario tests.
fn two_steps_on_flat_ground(dir: &Path) -> std::path::PathBuf {
    cli::flat_with_plan(dir, |flat| {
        let head = &flat[..flat.find("[[step]]").unwrap()];
        let steps = "[[step]]\nfoot = \"left\"\nx = 0.25\ny = 0.1\nyaw_deg = 0.0\n\n\
                     [[step]]\nfoot = \"right\"\nx = 0.25\ny = -0.1\nyaw_deg = 0.0\n";
        format!("{head}{steps}")
    })
}

#[test]
#[ignore = "slow physics (a walk and a fall replayed): CI-only stage (cargo test --workspace --release -- --ignored)"]
fn replays_a_walked_pattern_and_a_falling_one() {
    let dir = scratch("flat");
    let scenario = two_steps_on_flat_ground(&dir.join("scenario"));
    let scenario = s(&scenario);
    let walked = dir.join("walk");
    let (code, _, err) = run(&["walk", scenario, "--out", s(&walked)]);
    assert_eq!(code, 0, "{err}");
    let pattern = walked.join("pattern.csv");

    // Into a folder of its own: a walk's folder is the walk's.
    let replayed = dir.join("replay");
    let (code, out, err) = replay(&pattern, scenario, &replayed, &[]);
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(out.contains("walked to the end"), "{out}");
    assert!(
        out.contains("slip left") && out.contains("CoM − planned"),
        "{out}"
    );
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(replayed.join("replay.json")).unwrap())
            .unwrap();
    assert!(report["fell"].is_null());
    // The wall-clock time is in timing.json, so that replay.json is the same run after run.
    assert!(report.get("wall_time").is_none(), "{report}");
    let timing: Value =
        serde_json::from_str(&std::fs::read_to_string(replayed.join("timing.json")).unwrap())
            .unwrap();
    assert!(timing["wall_time"].as_f64().unwrap() > 0.0);
    let samples = report["samples"]["t"].as_array().unwrap().len();
    let rows = std::fs::read_to_string(&pattern).unwrap().lines().count() - 1;
    assert_eq!(samples, rows, "one tracked sample per pattern row");
    for side in 0..2 {
        let slip = report["slip"][side]["max"].as_f64().unwrap();
        assert!(slip.is_finite() && slip >= 0.0);
    }
    let svg = std::fs::read_to_string(replayed.join("replay.svg")).unwrap();
    assert_eq!(
        svg.matches("CoM x").count() + svg.matches("CoM y").count(),
        2
    );
    assert!(svg.contains("stroke-dasharray"), "planned CoM dashed");

    let bent = dir.join("bent.csv");
    std::fs::write(
        &bent,
        bend_ankles(&std::fs::read_to_string(&pattern).unwrap()),
    )
    .unwrap();
    let (code, out, err) = replay(&bent, scenario, &dir.join("bent"), &["--json"]);
    assert_eq!(code, 1, "{out}\n{err}");
    let json: Value = serde_json::from_str(out.split("\nwrote ").next().unwrap()).unwrap();
    assert!(json["fell"]["reason"].is_string(), "{json}");
    let time = json["fell"]["time"].as_f64().unwrap();
    assert!(time > 1.0, "fell at {time}, before the ankles bent");
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    let dir = scratch("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("missing.csv");
    let (code, _, err) = replay(&missing, "flat", &dir, &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("missing.csv") && err.lines().count() == 1,
        "{err}"
    );

    let garbled = dir.join("garbled.csv");
    std::fs::write(&garbled, "t,left_foothold\n0,1\n").unwrap();
    let (code, _, err) = replay(&garbled, "flat", &dir, &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("garbled.csv:1") && err.contains("phase"),
        "{err}"
    );

    let (code, _, err) = replay(&garbled, "no-such-scenario", &dir, &[]);
    assert_eq!(code, 2);
    assert!(err.contains("no-such-scenario"), "{err}");
}
