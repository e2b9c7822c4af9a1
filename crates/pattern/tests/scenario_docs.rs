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
            Scenario::from_file(&path).unwrap_or_else(|e| panic!("{e}\n{b}"));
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
