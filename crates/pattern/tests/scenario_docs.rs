//! Every TOML example in `docs/scenarios.md` parses as what it documents.

use std::path::{Path, PathBuf};

use wrenchwalk_pattern::{FootstepPlan, Scenario};
use wrenchwalk_terrain::Terrain;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn toml_blocks(md: &str) -> Vec<String> {
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in md.lines() {
        match (&mut current, line.trim_start()) {
            (None, "```toml") => current = Some(String::new()),
            (Some(b), "```") => {
                blocks.push(std::mem::take(b));
                current = None;
            }
            (Some(b), _) => {
                b.push_str(line);
                b.push('\n');
            }
            _ => {}
        }
    }
    blocks
}

#[test]
fn the_documented_examples_parse() {
    let md = std::fs::read_to_string(root().join("docs/scenarios.md")).unwrap();
    let blocks = toml_blocks(&md);
    let (mut terrains, mut plans, mut scenarios) = (0, 0, 0);
    let fixtures = root().join("fixtures");
    for b in &blocks {
        if b.contains("[robot]") {
            let dir = std::env::temp_dir().join(format!("wrenchwalk-docs-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let text = b.replace("\"../", &format!("\"{}/", fixtures.display()));
            let path = dir.join("scenario.toml");
            std::fs::write(&path, text).unwrap();
            let s = Scenario::from_file(&path).unwrap_or_else(|e| panic!("{e}\n{b}"));
            // The documented held posture is one the shipped robot takes.
            assert_eq!(s.robot.posture.len(), 2, "{b}");
            let body = s.body().unwrap_or_else(|e| panic!("{e}\n{b}"));
            let elbow = body.robot.dof_index("l_elbow_pitch").unwrap();
            assert_eq!(body.rest[elbow], -0.3);
            std::fs::remove_dir_all(&dir).ok();
            scenarios += 1;
        } else if b.contains("max_step_length") {
            FootstepPlan::from_toml_str(b, "docs/scenarios.md")
                .unwrap_or_else(|e| panic!("{e}\n{b}"));
            plans += 1;
        } else {
            Terrain::from_toml_str(b, "docs/scenarios.md", &fixtures.join("terrains"))
                .unwrap_or_else(|e| panic!("{e}\n{b}"));
            terrains += 1;
        }
    }
    assert_eq!((scenarios, plans, terrains), (1, 1, 5));
}

#[test]
fn every_bound_is_in_the_table_of_docs_scenarios_md() {
    use wrenchwalk_pattern::bounds::*;
    use wrenchwalk_terrain::bounds::*;
    let md = std::fs::read_to_string(root().join("docs/scenarios.md")).unwrap();
    let table = &md[md
        .find("## Bounds on every field")
        .expect("a bounds section")..];
    // Each constant's name, and its value as the table writes it.
    #[rustfmt::skip]
    let bounds = [
        ("MIN_TIME_STEP", MIN_TIME_STEP.to_string()), ("MAX_TIME_STEP", MAX_TIME_STEP.to_string()),
        ("MIN_SWING_SAMPLES", format!("/ {MIN_SWING_SAMPLES}")),
        ("MAX_SWING_DURATION", format!("{MAX_SWING_DURATION} s")),
        ("MIN_DIRECTIONS", format!("{MIN_DIRECTIONS} to")), ("MAX_DIRECTIONS", MAX_DIRECTIONS.to_string()),
        ("MIN_K", MIN_K.to_string()),
        ("MIN_FRICTION", MIN_FRICTION.to_string()), ("MAX_FRICTION", format!("to {MAX_FRICTION}")),
        ("MAX_COM_HEIGHT", format!("{MAX_COM_HEIGHT} m")), ("MAX_SWING_HEIGHT", format!("{MAX_SWING_HEIGHT} m")),
        ("MAX_LANDING_HEIGHT", format!("to {MAX_LANDING_HEIGHT} m")),
        ("MIN_LANDING_SPEED", format!("{MIN_LANDING_SPEED} to")), ("MAX_LANDING_SPEED", format!("to {MAX_LANDING_SPEED} m/s")),
        ("MIN_SOLE_SIZE", MIN_SOLE_SIZE.to_string()), ("MAX_SOLE_SIZE", format!("{MAX_SOLE_SIZE} m")),
        ("MAX_SOLE_OFFSET", format!("±{MAX_SOLE_OFFSET} m")), ("MAX_SOLE_RPY", format!("±{MAX_SOLE_RPY:.4} rad")),
        ("ROOT_AXES_TOLERANCE_DEG", format!("within {ROOT_AXES_TOLERANCE_DEG}°")),
        ("MAX_STEPS", MAX_STEPS.to_string()), ("MAX_STEP_LENGTH", format!("{MAX_STEP_LENGTH} m")),
        ("MAX_COORDINATE", "10⁶ m".to_string()), ("MAX_YAW_DEG", format!("{MAX_YAW_DEG}°")),
        ("MAX_TRANSFER_DURATION", format!("{MAX_TRANSFER_DURATION} s")),
        ("MAX_SLOPE_DEG", format!("{MAX_SLOPE_DEG}°")),
        ("MAX_SLOPE_PIECES", MAX_SLOPE_PIECES.to_string()), ("MAX_CYLINDERS", MAX_CYLINDERS.to_string()),
        ("MAX_HEIGHTFIELD_NODES", "10⁶ nodes".to_string()), ("MIN_HEIGHTFIELD_SPACING", "1 mm".to_string()),
        ("MAX_MESH_TRIANGLES", "2·10⁶".to_string()),
    ];
    for (name, value) in bounds {
        assert!(table.contains(name), "{name} is not in the table");
        assert!(
            table.contains(&value),
            "{name}: `{value}` is not in the table"
        );
    }
    assert_eq!(MAX_COORDINATE, 1e6);
    assert_eq!(MAX_HEIGHTFIELD_NODES, 1_000_000);
    assert_eq!(MIN_HEIGHTFIELD_SPACING, 1e-3);
    assert_eq!(MAX_MESH_TRIANGLES, 2_000_000);
}
