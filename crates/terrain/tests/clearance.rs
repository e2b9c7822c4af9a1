//! Swing-foot clearance: a box moved along a path, against each kind of terrain.

use crate::common;

use common::run;

use nalgebra::{Isometry3, Vector2, Vector3};
use wrenchwalk_terrain::{CylinderField, Flat, HeightGrid, MeshTerrain, SlopedCylinder, Terrain};

fn straight(from: Vector3<f64>, to: Vector3<f64>, n: usize) -> Vec<Isometry3<f64>> {
    (0..=n)
        .map(|i| {
            let p = from + (to - from) * (i as f64 / n as f64);
            Isometry3::translation(p.x, p.y, p.z)
        })
        .collect()
}

const HALF: Vector3<f64> = Vector3::new(0.155, 0.07, 0.05);

#[test]
fn over_flat_ground_the_clearance_is_the_gap() {
    let g = Terrain::Flat(Flat::new(0.1).unwrap());
    let path = straight(
        Vector3::new(0.0, 0.0, 0.3),
        Vector3::new(1.0, 0.0, 0.25),
        20,
    );
    let c = g.clearance(&path, &HALF).unwrap();
    assert!((c.distance - (0.25 - 0.05 - 0.1)).abs() < 1e-9, "{c:?}");
    assert_eq!(c.at, 20);
    assert!(c.is_clear(0.05) && !c.is_clear(0.2));
}

#[test]
fn a_path_into_a_slope_reports_where_it_first_touches() {
    // Flat 1 m, then up 20°: a box gliding level at 0.1 m (bottom at 0.05 m) meets the slope
    // where the slope has risen 0.05 m (its front face leads by half a length).
    let run = run(&[(0.0, 1.0), (20.0, 1.0)]);
    let t = Terrain::Slopes(run);
    let path = straight(Vector3::new(0.2, 0.0, 0.1), Vector3::new(1.6, 0.0, 0.1), 14);
    let c = t.clearance(&path, &HALF).unwrap();
    let front_at_contact = 1.0 + 0.05 / 20f64.to_radians().tan();
    let centre_at_contact = front_at_contact - 0.155;
    let s = c.first_contact.expect("must touch");
    let x = 0.2 + 0.1 * s;
    assert!(
        (x - centre_at_contact).abs() < 1e-6,
        "contact at x = {x}, expected {centre_at_contact}"
    );
    assert_eq!(c.distance, 0.0);
}

#[test]
fn cylinders_height_fields_and_meshes_are_supported() {
    let c = SlopedCylinder {
        center: Vector2::new(1.0, 0.0),
        radius: 0.2,
        central_height: 0.3,
        inclination: 0.0,
        facing: 0.0,
    };
    let field = Terrain::Cylinders(CylinderField::new(Some(0.0), vec![c]).unwrap());
    let path = straight(Vector3::new(0.0, 0.0, 0.5), Vector3::new(2.0, 0.0, 0.5), 40);
    let got = field.clearance(&path, &HALF).unwrap();
    assert!((got.distance - (0.5 - 0.05 - 0.3)).abs() < 1e-6, "{got:?}");
    assert!(got.first_contact.is_none());

    let grid = HeightGrid::sample(
        Vector2::new(-1.0, -1.0),
        Vector2::new(0.1, 0.1),
        31,
        21,
        |x, _| Some(0.1 * x),
    )
    .unwrap();
    let grid = Terrain::HeightField(grid);
    let c = grid
        .clearance(
            &straight(Vector3::new(0.0, 0.0, 0.5), Vector3::new(0.0, 0.0, 0.4), 2),
            &HALF,
        )
        .unwrap();
    // Distance from the box's lowest front edge to the plane z = 0.1 x, along its normal.
    let n = Vector3::new(-0.1, 0.0, 1.0).normalize();
    let corner = Vector3::new(0.155, 0.0, 0.35);
    assert!((c.distance - corner.dot(&n) + 0.0).abs() < 1e-6, "{c:?}");

    let run = run(&[(0.0, 2.0)]);
    let mesh = Terrain::Mesh(MeshTerrain::new(run.top_soup()).unwrap());
    let c = mesh
        .clearance(
            &straight(Vector3::new(0.5, 0.0, 0.2), Vector3::new(1.5, 0.0, 0.2), 5),
            &HALF,
        )
        .unwrap();
    assert!((c.distance - 0.15).abs() < 1e-6);
}

#[test]
fn bad_paths_are_errors() {
    let g = Terrain::Flat(Flat::new(0.0).unwrap());
    assert!(g.clearance(&[], &HALF).is_err());
    assert!(
        g.clearance(&[Isometry3::identity()], &Vector3::new(0.0, 0.1, 0.1))
            .is_err()
    );
    assert!(
        g.clearance(&[Isometry3::translation(f64::NAN, 0.0, 0.0)], &HALF)
            .is_err()
    );
}
