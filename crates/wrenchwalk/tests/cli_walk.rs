//! `wrenchwalk walk` and `wrenchwalk domain`, run as a user would.

use crate::cli;

use std::path::Path;

use cli::{scratch, wrenchwalk};
use serde_json::Value;

fn read(dir: &Path, file: &str) -> Vec<u8> {
    std::fs::read(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

#[test]
fn walk_writes_pattern_summary_and_pictures_deterministically() {
    let (a, b) = (scratch("flat-a"), scratch("flat-b"));
    for dir in [&a, &b] {
        let (code, out, err) = wrenchwalk(&["walk", "flat", "--out", dir.to_str().unwrap()], None);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains("transfer") && out.contains("swing"), "{out}");
    }
    for file in ["pattern.csv", "com.svg", "top.svg"] {
        assert_eq!(
            read(&a, file),
            read(&b, file),
            "{file} differs between runs"
        );
    }
    let csv = String::from_utf8(read(&a, "pattern.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert!(
        csv.starts_with("t,phase,step,left_foothold,right_foothold,com_x,com_y,com_z,"),
        "{}",
        &csv[..80]
    );
    assert!(
        header.contains(&"com_vx")
            && header.contains(&"com_az")
            && header.contains(&"l_knee_pitch")
    );
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert!(rows.len() > 100);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    // Swings have one foot in the air (foothold −1).
    assert!(
        rows.iter()
            .any(|r| r[1] == "swing" && (r[3] == "-1" || r[4] == "-1"))
    );
    assert!(
        rows.iter()
            .filter(|r| r[1] != "swing")
            .all(|r| r[3] != "-1" && r[4] != "-1")
    );
    // The summary describes every foothold with its contacts, and only timing may differ.
    let sa: Value = serde_json::from_slice(&read(&a, "summary.json")).unwrap();
    let sb: Value = serde_json::from_slice(&read(&b, "summary.json")).unwrap();
    let strip = |mut v: Value| {
        v["generation_seconds"] = Value::Null;
        v["real_time_factor"] = Value::Null;
        v
    };
    assert_eq!(strip(sa.clone()), strip(sb));
    let footholds = sa["footholds"].as_array().unwrap();
    assert_eq!(footholds.len(), 2 + sa["steps"].as_u64().unwrap() as usize);
    assert_eq!(footholds[0]["contacts"].as_array().unwrap().len(), 4);
    assert!(sa["phases"]["transfer"]["min_margin"].as_f64().unwrap() > 0.0);
    // JSON format on request.
    let c = scratch("flat-json");
    let (code, _, err) = wrenchwalk(
        &[
            "walk",
            "flat",
            "--format",
            "json",
            "--out",
            c.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code, 0, "{err}");
    let j: Value = serde_json::from_slice(&read(&c, "pattern.json")).unwrap();
    assert_eq!(j["columns"].as_array().unwrap().len(), header.len());
    assert_eq!(j["rows"].as_array().unwrap().len(), rows.len());
    for d in [a, b, c] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn an_infeasible_walk_names_the_step_and_writes_nothing() {
    let dir = scratch("unreachable");
    // The flat scenario with its second step moved 0.9 m ahead: beyond the leg's reach.
    let scenario = cli::flat_with_plan(&dir, |plan| {
        let mut lines: Vec<String> = plan.lines().map(str::to_string).collect();
        // Raise the plan's step limit so that the generator, not the plan check, refuses.
        for l in lines.iter_mut() {
            if l.starts_with("max_step_length") {
                *l = "max_step_length = 2.0".into();
            }
        }
        let steps: Vec<usize> = lines
            .iter()
            .enumerate()
            .filter(|(_, l)| l.starts_with("[[step]]"))
            .map(|(i, _)| i)
            .collect();
        let second = steps[1];
        for l in lines[second..].iter_mut() {
            if l.starts_with("x = ") {
                *l = "x = 1.2".into();
                break;
            }
        }
        lines.join("\n")
    });
    let out = dir.join("out");
    let (code, stdout, err) = wrenchwalk(
        &[
            "walk",
            scenario.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        None,
    );
    assert_ne!(code, 0);
    assert!(stdout.is_empty());
    assert!(err.contains("step 2"), "{err}");
    // One line says what is wrong (a progress line may precede it: the retries take a while).
    let lines: Vec<&str> = err
        .trim()
        .lines()
        .filter(|l| !l.starts_with("wrenchwalk: generating"))
        .collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(!out.exists(), "nothing written");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn domain_of_a_flat_sole_is_its_rectangle() {
    let c =
        |x: f64, y: f64| format!(r#"{{"position":[{x},{y},0],"normal":[0,0,1],"friction":0.5}}"#);
    let input = format!(
        r#"{{"contacts":[{},{},{},{}],"directions":128}}"#,
        c(0.155, 0.07),
        c(-0.155, 0.07),
        c(-0.155, -0.07),
        c(0.155, -0.07)
    );
    let (code, out, err) = wrenchwalk(&["domain"], Some(&input));
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["empty"], false);
    let polygon = v["polygon"].as_array().unwrap();
    for p in polygon {
        let (x, y) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
        assert!(x.abs() <= 0.155 + 1e-6 && y.abs() <= 0.07 + 1e-6);
    }
    assert!(v["center"][0].as_f64().unwrap().abs() < 1e-6);
    // A sole tilted past the friction angle (atan 0.5 = 26.6°) holds nothing still.
    let s = 30f64.to_radians().sin();
    let n = format!("[{},0,{}]", -s, 30f64.to_radians().cos());
    let t = |x: f64, y: f64| {
        format!(
            r#"{{"position":[{x},{y},{}],"normal":{n},"friction":0.5}}"#,
            x * 30f64.to_radians().tan()
        )
    };
    let input = format!(
        r#"{{"contacts":[{},{},{},{}]}}"#,
        t(0.155, 0.07),
        t(-0.155, 0.07),
        t(-0.155, -0.07),
        t(0.155, -0.07)
    );
    let (code, out, _) = wrenchwalk(&["domain"], Some(&input));
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["empty"], true);
    let (code, _, err) = wrenchwalk(&["domain"], Some(r#"{"contacts":[],"directions":2}"#));
    assert_eq!(code, 2);
    assert!(err.contains("contacts"));
}

#[test]
fn several_scenarios_walk_in_parallel_into_subfolders_as_each_alone() {
    let dir = scratch("several");
    let all = dir.join("all");
    let run = |args: &[&str]| {
        let (code, out, err) = wrenchwalk(args, None);
        assert_eq!(code, 0, "{args:?}: {err}");
        out
    };
    let out = run(&[
        "walk",
        "flat",
        "slope-set-1",
        "--jobs",
        "2",
        "--out",
        all.to_str().unwrap(),
    ]);
    assert!(
        out.starts_with("== flat\n") && out.contains("\n== slope-set-1\n"),
        "{out}"
    );
    for name in ["flat", "slope-set-1"] {
        let alone = dir.join(name);
        run(&["walk", name, "--out", alone.to_str().unwrap()]);
        for file in ["pattern.csv", "summary.json", "com.svg", "top.svg"] {
            assert!(
                read(&all.join(name), file) == read(&alone, file),
                "{name}/{file} differs from the walk alone"
            );
        }
        assert!(all.join(name).join("scenario").is_dir());
    }
    // Two scenarios that would write the same subfolder, or one that does not load: nothing
    // is written, and the error says which.
    let fixture = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenarios/flat.toml");
    for (args, says) in [
        (vec!["flat", fixture.to_str().unwrap()], "distinct names"),
        (vec!["flat", "no-such-scenario"], "built-in"),
    ] {
        let out = dir.join("refused");
        let mut command = vec!["walk"];
        command.extend(&args);
        command.extend(["--out", out.to_str().unwrap()]);
        let (code, stdout, err) = wrenchwalk(&command, None);
        assert_eq!(code, 2, "{args:?}: {stdout}{err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?}: nothing written");
    }
    let (code, _, err) = wrenchwalk(&["walk", "flat", "--jobs", "0"], None);
    assert_eq!(code, 2, "{err}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn walk_help_explains_with_examples() {
    let (code, out, _) = wrenchwalk(&["walk", "--help"], None);
    assert_eq!(code, 0);
    assert!(out.contains("Examples") && out.contains("slope-set-1"));
    let (code, _, err) = wrenchwalk(
        &[
            "walk",
            "no-such-scenario",
            "--out",
            scratch("none").to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code, 2);
    assert!(err.contains("built-in"), "{err}");
}
