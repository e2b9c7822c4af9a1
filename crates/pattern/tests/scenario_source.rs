//! Scenarios read through a file source: every file in memory gives the scenario the files on
//! disk give, and a missing file is the same error in memory as on disk.

use std::path::{Path, PathBuf};

use wrenchwalk_pattern::{PatternError, Scenario};
use wrenchwalk_terrain::{FileError, FileSource, FileSystem, InMemory, Surface};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every fixture file a scenario may name, in memory under `prefix` + its path in the repository.
fn fixtures_in_memory(prefix: &Path) -> InMemory {
    let mut files = InMemory::new();
    for dir in ["scenarios", "terrains", "footsteps", "robots"] {
        let on_disk = root().join("fixtures").join(dir);
        for entry in std::fs::read_dir(&on_disk).unwrap() {
            let path = entry.unwrap().path();
            let rel = path.strip_prefix(root()).unwrap();
            files.insert(prefix.join(rel), std::fs::read(&path).unwrap());
        }
    }
    files
}

const SCENARIOS: [&str; 4] = ["flat", "slope-set-1", "slope-set-2", "cylinders-60deg"];

#[test]
fn a_scenario_in_memory_is_the_scenario_on_disk() {
    // Under the same paths, the two loads agree to the last field (paths in errors too).
    let files = fixtures_in_memory(&root());
    for name in SCENARIOS {
        let path = root().join(format!("fixtures/scenarios/{name}.toml"));
        let disk = Scenario::from_file(&path).unwrap();
        let memory = Scenario::from_source(&files, &path).unwrap();
        assert_eq!(format!("{memory:?}"), format!("{disk:?}"), "{name}");
        assert_eq!(
            memory.robot.urdf_text,
            std::fs::read_to_string(&disk.robot.urdf).unwrap()
        );
    }
}

#[test]
fn relative_paths_in_memory_resolve_as_on_disk() {
    let files = fixtures_in_memory(Path::new(""));
    for name in SCENARIOS {
        let disk =
            Scenario::from_file(root().join(format!("fixtures/scenarios/{name}.toml"))).unwrap();
        let path = format!("fixtures/scenarios/{name}.toml");
        let memory = Scenario::from_source(&files, &path).unwrap();
        assert_eq!(
            memory.terrain_file,
            Path::new(&format!("fixtures/scenarios/../terrains/{name}.toml"))
        );
        assert_eq!(memory.robot.urdf_text, disk.robot.urdf_text);
        assert_eq!(memory.gait, disk.gait);
        assert_eq!(memory.footsteps.steps, disk.footsteps.steps);
        assert_eq!(memory.terrain.kind(), disk.terrain.kind());
        for x in [0.0, 0.5, 1.0, 1.7] {
            assert_eq!(
                memory.terrain.height_at(x, 0.1),
                disk.terrain.height_at(x, 0.1)
            );
        }
        // The robot is built from the text read with the scenario, the same model.
        let (a, b) = (memory.robot.model().unwrap(), disk.robot.model().unwrap());
        assert_eq!(
            a.dof_names().collect::<Vec<_>>(),
            b.dof_names().collect::<Vec<_>>()
        );
    }
}

#[test]
fn a_mesh_terrain_reads_its_mesh_through_the_source() {
    let files = fixtures_in_memory(Path::new("/in-memory"));
    let path = Path::new("/in-memory/fixtures/terrains/slope-set-1-mesh.toml");
    let memory = wrenchwalk_terrain::Terrain::from_source(&files, path).unwrap();
    let disk = wrenchwalk_terrain::Terrain::from_file(
        root().join("fixtures/terrains/slope-set-1-mesh.toml"),
    )
    .unwrap();
    assert_eq!(memory.kind(), "mesh");
    for x in [0.3, 0.8, 1.4] {
        assert_eq!(memory.height_at(x, 0.0), disk.height_at(x, 0.0));
    }
}

/// The same scenario text in `dir` of `source`, naming a terrain file that is not there.
fn missing_terrain(source: &dyn FileSource, dir: &Path) -> PatternError {
    Scenario::from_source(source, dir.join("s.toml")).unwrap_err()
}

const NAMES_A_MISSING_TERRAIN: &str = "terrain = \"absent.toml\"\nfootsteps = \"plan.toml\"\n\
    [robot]\nurdf = \"robot.urdf\"\nleft_sole = \"l\"\nright_sole = \"r\"\n[gait]\ncom_height = 0.7\n";

#[test]
fn a_missing_file_is_the_same_error_in_memory_as_on_disk() {
    let dir = std::env::temp_dir().join(format!("wrenchwalk-source-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("s.toml"), NAMES_A_MISSING_TERRAIN).unwrap();
    std::fs::write(dir.join("robot.urdf"), "<robot name=\"r\"/>").unwrap();
    let files = InMemory::new()
        .with(dir.join("s.toml"), NAMES_A_MISSING_TERRAIN)
        .with(dir.join("robot.urdf"), "<robot name=\"r\"/>");

    let (disk, memory) = (
        missing_terrain(&FileSystem, &dir),
        missing_terrain(&files, &dir),
    );
    assert_eq!(memory.to_string(), disk.to_string());
    assert!(
        matches!(&memory, PatternError::File(FileError { line: 1, field, .. }) if field == "terrain"),
        "{memory}"
    );
    assert!(
        memory.to_string().ends_with(&format!(
            "no such file: {}",
            dir.join("absent.toml").display()
        )),
        "{memory}"
    );

    // A scenario file that is not there at all: a read error naming it, in both.
    let absent = dir.join("absent-scenario.toml");
    for source in [&FileSystem as &dyn FileSource, &files] {
        match Scenario::from_source(source, &absent).unwrap_err() {
            PatternError::Io(e) => {
                assert_eq!(e.file, absent.display().to_string());
                assert_eq!(e.source.kind(), std::io::ErrorKind::NotFound);
            }
            other => panic!("expected a read error, got {other}"),
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
