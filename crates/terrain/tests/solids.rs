//! `Terrain::solids` describes the same surface as the terrain's own queries: every built-in
//! fixture terrain's height under sampled points equals the top of the solid found there.

use std::path::PathBuf;

use nalgebra::{Vector2, Vector3};
use wrenchwalk_terrain::{Solid, Surface, Terrain};

fn fixture(name: &str) -> Terrain {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/terrains")
        .join(name);
    Terrain::from_file(&path).unwrap()
}

/// Top vertices of a convex piece: those above its lowest vertex.
fn top(vertices: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let lo = vertices.iter().map(|v| v.z).fold(f64::INFINITY, f64::min);
    vertices
        .iter()
        .filter(|v| v.z > lo + 1e-9)
        .copied()
        .collect()
}

/// Whether `p` lies inside the convex polygon of `points` (any order), by angle sorting.
fn inside_convex(points: &[Vector3<f64>], p: Vector2<f64>) -> bool {
    let c = points.iter().map(|v| v.xy()).sum::<Vector2<f64>>() / points.len() as f64;
    let mut ring: Vec<Vector2<f64>> = points.iter().map(|v| v.xy()).collect();
    ring.sort_by(|a, b| {
        let (da, db) = (a - c, b - c);
        da.y.atan2(da.x).total_cmp(&db.y.atan2(db.x))
    });
    (0..ring.len()).all(|i| {
        let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
        let e = b - a;
        e.x * (p.y - a.y) - e.y * (p.x - a.x) >= -1e-12
    })
}

/// Height at `(x, y)` of the plane through three well-spread top vertices.
fn plane_height(points: &[Vector3<f64>], x: f64, y: f64) -> f64 {
    let a = points[0];
    let b = points[points.len() / 3];
    let c = points[2 * points.len() / 3];
    let n = (b - a).cross(&(c - a));
    a.z - (n.x * (x - a.x) + n.y * (y - a.y)) / n.z
}

fn check_against_surface(terrain: &Terrain, samples: usize) -> usize {
    let solids = terrain.solids();
    let (lo, hi) = terrain.height_range();
    assert!(hi >= lo);
    let mut hits = 0;
    for k in 0..samples {
        let x = -1.0 + 5.0 * (k as f64 * 0.618_033_988_7).fract();
        let y = -2.5 + 5.0 * (k as f64 * 0.414_213_562_3).fract();
        let Some(h) = terrain.height_at(x, y) else {
            continue;
        };
        let mut tops = Vec::new();
        for s in &solids {
            match s {
                Solid::Ground { height } => tops.push(*height),
                Solid::Convex { vertices, .. } => {
                    let t = top(vertices);
                    if inside_convex(&t, Vector2::new(x, y)) {
                        tops.push(plane_height(&t, x, y));
                    }
                }
                other => panic!("unexpected solid for a built-in terrain: {other:?}"),
            }
        }
        let best = tops.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(
            (best - h).abs() < 1e-9,
            "at ({x:.3}, {y:.3}) the terrain is at {h}, the solids' top at {best}"
        );
        hits += 1;
    }
    hits
}

#[test]
fn slope_sets_are_their_pieces() {
    for name in ["slope-set-1.toml", "slope-set-2.toml"] {
        let terrain = fixture(name);
        let solids = terrain.solids();
        let Terrain::Slopes(run) = &terrain else {
            panic!("{name} is not a slope run")
        };
        assert_eq!(solids.len(), run.pieces().len());
        assert!(
            check_against_surface(&terrain, 4000) > 500,
            "{name}: too few samples on the run"
        );
    }
}

#[test]
fn cylinders_are_their_pieces_and_the_ground() {
    let terrain = fixture("cylinders-60deg.toml");
    let Terrain::Cylinders(field) = &terrain else {
        panic!("not a cylinder field")
    };
    let solids = terrain.solids();
    let convex = solids
        .iter()
        .filter(|s| matches!(s, Solid::Convex { .. }))
        .count();
    assert_eq!(convex, field.cylinders().len());
    assert_eq!(
        solids.iter().any(|s| matches!(s, Solid::Ground { .. })),
        field.ground().is_some()
    );
    assert!(check_against_surface(&terrain, 20000) > 50);
}

#[test]
fn flat_is_ground() {
    let terrain = fixture("flat.toml");
    let [Solid::Ground { height }] = terrain.solids()[..] else {
        panic!("flat ground is one Ground solid")
    };
    assert!((terrain.height_at(0.3, -0.2).unwrap() - height).abs() < 1e-12);
}

#[test]
fn height_field_keeps_its_nodes() {
    let grid = wrenchwalk_terrain::HeightGrid::sample(
        Vector2::new(-1.0, -1.0),
        Vector2::new(0.1, 0.2),
        21,
        11,
        |x, y| Some(0.05 * x + 0.02 * y * y),
    )
    .unwrap();
    let terrain = Terrain::HeightField(grid.clone());
    let [
        Solid::HeightField {
            grid: ref solid,
            base,
        },
    ] = terrain.solids()[..]
    else {
        panic!("a height field is one HeightField solid")
    };
    assert_eq!(solid, &grid);
    assert!(base < grid.height_range().0);
}
