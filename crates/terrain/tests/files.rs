//! Terrain files that load meshes: OBJ and STL, y-up and scaled, and their errors.

use std::path::PathBuf;

use wrenchwalk_terrain::{FileError, Surface, Terrain, TerrainError};

fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("wrenchwalk-terrain-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A 2 m square at height 0.25 (y-up: the second coordinate is up), as ASCII STL.
fn square_stl_y_up() -> String {
    let tri = |a: [f64; 3], b: [f64; 3], c: [f64; 3]| {
        format!(
            " facet normal 0 1 0\n  outer loop\n   vertex {} {} {}\n   vertex {} {} {}\n   vertex {} {} {}\n  endloop\n endfacet\n",
            a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]
        )
    };
    let (p, q, r, s) = (
        [-1.0, 0.25, 1.0],
        [1.0, 0.25, 1.0],
        [1.0, 0.25, -1.0],
        [-1.0, 0.25, -1.0],
    );
    format!("solid sq\n{}{}endsolid sq\n", tri(p, q, r), tri(p, r, s))
}

#[test]
fn stl_y_up_and_scaled_obj_load_through_terrain_files() {
    let dir = scratch("meshes");
    std::fs::write(dir.join("square.stl"), square_stl_y_up()).unwrap();
    std::fs::write(
        dir.join("y.toml"),
        "[mesh]\nfile = \"square.stl\"\nup = \"y\"\n",
    )
    .unwrap();
    let t = Terrain::from_file(dir.join("y.toml")).unwrap();
    // y-up (x, y, z) becomes z-up (x, -z, y): the square is at z = 0.25.
    assert!((t.height_at(0.3, -0.7).unwrap() - 0.25).abs() < 1e-12);
    assert!((t.normal_at(0.3, -0.7).unwrap() - nalgebra::Vector3::z()).norm() < 1e-12);

    std::fs::write(
        dir.join("tri.obj"),
        "v 0 0 1\nv 10 0 1\nv 0 10 1\nf 1 2 3\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("s.toml"),
        "[mesh]\nfile = \"tri.obj\"\nscale = 0.1\n",
    )
    .unwrap();
    let t = Terrain::from_file(dir.join("s.toml")).unwrap();
    assert!((t.height_at(0.2, 0.2).unwrap() - 0.1).abs() < 1e-12);
    assert_eq!(t.height_at(0.9, 0.9), None);

    std::fs::write(dir.join("missing.toml"), "[mesh]\nfile = \"nope.obj\"\n").unwrap();
    assert!(matches!(
        Terrain::from_file(dir.join("missing.toml")),
        Err(TerrainError::Io { .. })
    ));
    std::fs::write(dir.join("ext.toml"), "[mesh]\nfile = \"tri.ply\"\n").unwrap();
    assert!(matches!(
        Terrain::from_file(dir.join("ext.toml")),
        Err(TerrainError::File { .. })
    ));
    std::fs::write(dir.join("bad.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 3\n").unwrap();
    std::fs::write(dir.join("bad.toml"), "[mesh]\nfile = \"bad.obj\"\n").unwrap();
    let e = Terrain::from_file(dir.join("bad.toml")).unwrap_err();
    assert!(
        matches!(&e, TerrainError::File(FileError { line: 3, field, .. }) if field == "f"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_committed_terrain_fixtures_load() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/terrains");
    for (name, kind) in [
        ("flat", "flat"),
        ("slope-set-1", "slopes"),
        ("slope-set-2", "slopes"),
        ("cylinders-60deg", "cylinders"),
        ("slope-set-1-mesh", "mesh"),
    ] {
        let t =
            Terrain::from_file(root.join(format!("{name}.toml"))).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(t.kind(), kind);
    }
}
