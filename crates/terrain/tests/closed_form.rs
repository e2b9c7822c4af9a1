//! Heights and normals of every built-in terrain equal their closed forms at sampled points.

use crate::common;

use common::{SLOPE_SET_1, run_at};

use nalgebra::{Vector2, Vector3};
use wrenchwalk_terrain::{
    Arc, ArcCylinder, CylinderField, Facing, Flat, HeightGrid, MeshTerrain, RIM_SIDES, Side,
    SlopeRun, Surface,
};

/// A deterministic sequence in [0, 1) (a Weyl sequence), so the tests need no RNG.
fn weyl(k: usize, a: f64) -> f64 {
    (k as f64 * a).fract()
}

fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) -> bool {
    (a - b).norm() <= tol
}

#[test]
fn flat_ground() {
    let g = Flat::new(-0.25).unwrap();
    for k in 0..200 {
        let (x, y) = (40.0 * weyl(k, 0.618) - 20.0, 40.0 * weyl(k, 0.414) - 20.0);
        assert!((g.height_at(x, y).unwrap() + 0.25).abs() < 1e-12);
        assert!(close(&g.normal_at(x, y).unwrap(), &Vector3::z(), 1e-15));
    }
}

/// Closed form of a slope run: height and normal at world (x, y), `None` off the run.
fn slope_closed_form(
    start: Vector3<f64>,
    heading: f64,
    width: f64,
    pieces: &[(f64, f64)],
    x: f64,
    y: f64,
) -> Option<(f64, Vector3<f64>)> {
    let (s, c) = heading.sin_cos();
    let d = Vector2::new(x - start.x, y - start.y);
    let (u, v) = (c * d.x + s * d.y, -s * d.x + c * d.y);
    if v.abs() > 0.5 * width || u < 0.0 {
        return None;
    }
    let (mut u0, mut z0) = (0.0, start.z);
    for &(deg, len) in pieces {
        let t = f64::to_radians(deg);
        let run = len * t.cos();
        if u <= u0 + run {
            let n_local = Vector3::new(-t.sin(), 0.0, t.cos());
            let n = Vector3::new(c * n_local.x, s * n_local.x, n_local.z);
            return Some((z0 + (u - u0) * t.tan(), n));
        }
        u0 += run;
        z0 += len * t.sin();
    }
    None
}

#[test]
fn slope_runs_match_their_closed_form() {
    let pieces = SLOPE_SET_1;
    for (start, heading) in [
        (Vector3::new(0.0, 0.0, 0.0), 0.0),
        (Vector3::new(1.5, -2.0, 0.3), 0.7),
        (Vector3::new(-3.0, 4.0, -1.0), -2.5),
    ] {
        let run = run_at(start, heading, 1.0, &pieces).unwrap();
        let total: f64 = pieces
            .iter()
            .map(|&(d, l)| l * f64::to_radians(d).cos())
            .sum();
        let (s, c) = heading.sin_cos();
        for k in 0..500 {
            let u = (total + 0.4) * weyl(k, 0.7548776662) - 0.2;
            let v = 1.2 * weyl(k, 0.5698402910) - 0.6;
            let (x, y) = (start.x + c * u - s * v, start.y + s * u + c * v);
            let expected = slope_closed_form(start, heading, 1.0, &pieces, x, y);
            let got = run.surface_at(x, y);
            match (expected, got) {
                (None, None) => {}
                (Some((z, n)), Some(hit)) => {
                    // Within 1e-9 of a crease either side's normal is right.
                    assert!(
                        (hit.point.z - z).abs() < 1e-9,
                        "u = {u}, v = {v}: {} vs {z}",
                        hit.point.z
                    );
                    let near_crease = pieces
                        .iter()
                        .scan(0.0, |acc, &(d, l)| {
                            *acc += l * f64::to_radians(d).cos();
                            Some(*acc)
                        })
                        .any(|e| (u - e).abs() < 1e-9);
                    assert!(
                        near_crease || close(&hit.normal, &n, 1e-12),
                        "u = {u}: {:?} vs {n:?}",
                        hit.normal
                    );
                }
                (e, g) => {
                    // Only exactly on the boundary may the two disagree.
                    let edge =
                        (v.abs() - 0.5).abs() < 1e-9 || u.abs() < 1e-9 || (u - total).abs() < 1e-9;
                    assert!(edge, "u = {u}, v = {v}: closed form {e:?}, ray {g:?}");
                }
            }
        }
    }
}

#[test]
fn sloped_cylinders_on_an_arc_match_their_closed_form() {
    let arc = Arc::from_start(Vector2::new(0.0, 0.0), 0.0, 4.0, 60f64.to_radians());
    let facings = [
        Facing::Inward,
        Facing::Outward,
        Facing::Forward,
        Facing::Backward,
    ];
    let specs: Vec<ArcCylinder> = (0..8)
        .map(|i| ArcCylinder {
            side: if i % 2 == 0 { Side::Right } else { Side::Left },
            arc_angle: (5.0 + 6.0 * i as f64).to_radians(),
            central_height: 0.05 + 0.03 * i as f64,
            inclination: (5.0 + 2.0 * i as f64).to_radians(),
            facing: facings[i % 4],
            radius: 0.19,
        })
        .collect();
    let field = CylinderField::on_arc(arc, 0.12, Some(0.0), &specs).unwrap();
    let inscribed = (std::f64::consts::PI / RIM_SIDES as f64).cos();
    for (i, spec) in specs.iter().enumerate() {
        // Closed form from the arc, independent of the crate's placement code.
        let phi = -90f64.to_radians() + spec.arc_angle; // start angle about the centre (0, 4)
        let u = Vector2::new(phi.cos(), phi.sin());
        let lateral = if spec.side == Side::Left { 0.12 } else { -0.12 };
        let centre = Vector2::new(0.0, 4.0) + (4.0 - lateral) * u;
        let tangent = Vector2::new(-u.y, u.x);
        let f = match spec.facing {
            Facing::Outward => u,
            Facing::Inward => -u,
            Facing::Forward => tangent,
            Facing::Backward => -tangent,
        };
        let (sa, ca) = spec.inclination.sin_cos();
        let n = Vector3::new(sa * f.x, sa * f.y, ca);
        assert!((field.cylinders()[i].center - centre).norm() < 1e-12);
        for k in 0..100 {
            let r = 0.19 * inscribed * 0.999 * weyl(k, 0.618).sqrt();
            let t = std::f64::consts::TAU * weyl(k, 0.414);
            let p = centre + r * Vector2::new(t.cos(), t.sin());
            let z = spec.central_height - spec.inclination.tan() * f.dot(&(p - centre));
            let hit = field.surface_at(p.x, p.y).unwrap();
            assert_eq!(hit.body, i);
            assert!(
                (hit.point.z - z).abs() < 1e-9,
                "cylinder {i}: {} vs {z}",
                hit.point.z
            );
            assert!(
                close(&hit.normal, &n, 1e-12),
                "cylinder {i}: {:?} vs {n:?}",
                hit.normal
            );
        }
        // Just outside the rim: the ground.
        let out = centre + 0.2 * f;
        let hit = field.surface_at(out.x, out.y).unwrap();
        assert_eq!(hit.body, specs.len());
        assert!(hit.point.z.abs() < 1e-12);
    }
}

#[test]
fn height_fields_match_planes_and_nodes() {
    // A tilted plane sampled on a grid is that plane everywhere inside the grid.
    let plane = |x: f64, y: f64| 0.3 + 0.12 * x - 0.05 * y;
    let n = Vector3::new(-0.12, 0.05, 1.0).normalize();
    let grid = HeightGrid::sample(
        Vector2::new(-1.0, -0.5),
        Vector2::new(0.1, 0.05),
        31,
        21,
        |x, y| Some(plane(x, y)),
    )
    .unwrap();
    for k in 1..300 {
        let x = -1.0 + 3.0 * weyl(k, 0.7548776662);
        let y = -0.5 + 1.0 * weyl(k, 0.5698402910);
        let hit = grid.surface_at(x, y).unwrap();
        assert!((hit.point.z - plane(x, y)).abs() < 1e-9, "({x}, {y})");
        assert!(close(&hit.normal, &n, 1e-9));
    }
    // Exactly on grid lines and cell diagonals too, where a ray can slip between triangles
    // (parry's height-field ray missed about 1 % of such points).
    for ix in 0..=60 {
        for iy in 0..=40 {
            let (x, y) = (-1.0 + 0.05 * ix as f64, -0.5 + 0.025 * iy as f64);
            let hit = grid
                .surface_at(x, y)
                .unwrap_or_else(|| panic!("no surface at grid point ({x}, {y})"));
            assert!((hit.point.z - plane(x, y)).abs() < 1e-9, "({x}, {y})");
            assert!(close(&hit.normal, &n, 1e-9));
        }
    }
    assert!(grid.surface_at(2.05, 0.0).is_none());
    assert!(grid.surface_at(0.0, 0.55).is_none());
    // A bumpy surface equals its samples at the nodes.
    let bumpy = |x: f64, y: f64| 0.1 * (3.0 * x).sin() * (2.0 * y).cos();
    let (nx, ny) = (17, 9);
    let grid = HeightGrid::sample(
        Vector2::new(0.0, 0.0),
        Vector2::new(0.125, 0.25),
        nx,
        ny,
        |x, y| Some(bumpy(x, y)),
    )
    .unwrap();
    // Every node, the outer boundary's included.
    for iy in 0..ny {
        for ix in 0..nx {
            let (x, y) = (0.125 * ix as f64, 0.25 * iy as f64);
            let z = grid.height_at(x, y).unwrap();
            assert!((z - bumpy(x, y)).abs() < 1e-9, "node ({ix}, {iy})");
        }
    }
}

#[test]
fn meshes_match_their_triangles() {
    let pieces = [(0.0, 0.5), (15.0, 0.5), (-10.0, 0.5)];
    let run = run_at(Vector3::new(0.2, 0.1, 0.05), 0.3, 0.8, &pieces).unwrap();
    let mesh = MeshTerrain::new(run.top_soup()).unwrap();
    for k in 0..300 {
        let u = 1.45 * weyl(k, 0.7548776662) + 0.01;
        let v = 0.78 * weyl(k, 0.5698402910) - 0.39;
        let (s, c) = 0.3f64.sin_cos();
        let (x, y) = (0.2 + c * u - s * v, 0.1 + s * u + c * v);
        let a = run.surface_at(x, y).unwrap();
        let b = mesh.surface_at(x, y).unwrap();
        assert!((a.point - b.point).norm() < 1e-12);
        assert!(
            close(&a.normal, &b.normal, 1e-12)
                || (u - 0.5).abs() < 1e-6
                || (u - 0.5 - 0.5 * 15f64.to_radians().cos()).abs() < 1e-6
        );
    }
}

#[test]
fn invalid_terrains_are_errors_not_panics() {
    assert!(Flat::new(f64::NAN).is_err());
    let origin = Vector3::zeros();
    assert!(SlopeRun::new(origin, 0.0, 1.0, vec![]).is_err());
    assert!(run_at(origin, 0.0, 1.0, &[(90.0, 0.3)]).is_err());
    assert!(run_at(origin, 0.0, 0.0, &[(5.0, 0.3)]).is_err());
    assert!(run_at(origin, f64::INFINITY, 1.0, &[(5.0, 0.3)]).is_err());
    assert!(HeightGrid::new(Vector2::zeros(), Vector2::new(0.1, 0.1), 1, 5, vec![0.0; 5]).is_err());
    assert!(HeightGrid::new(Vector2::zeros(), Vector2::new(0.1, 0.1), 2, 2, vec![0.0; 3]).is_err());
    assert!(
        HeightGrid::new(
            Vector2::zeros(),
            Vector2::new(0.1, -0.1),
            2,
            2,
            vec![0.0; 4]
        )
        .is_err()
    );
    assert!(
        HeightGrid::new(
            Vector2::zeros(),
            Vector2::new(0.1, 0.1),
            2,
            2,
            vec![0.0, f64::NAN, 0.0, 0.0]
        )
        .is_err()
    );
    let arc = Arc::from_start(Vector2::zeros(), 0.0, 3.0, 1.0);
    let low = ArcCylinder {
        side: Side::Left,
        arc_angle: 0.1,
        central_height: 0.01,
        inclination: 0.3,
        facing: Facing::Inward,
        radius: 0.2,
    };
    assert!(CylinderField::on_arc(arc, 0.1, Some(0.0), &[low]).is_err());
    let steep = ArcCylinder {
        inclination: 1.6,
        central_height: 0.3,
        ..low
    };
    assert!(CylinderField::on_arc(arc, 0.1, Some(0.0), &[steep]).is_err());
    let soup = wrenchwalk_terrain::TriangleSoup {
        vertices: vec![Vector3::zeros(); 2],
        triangles: vec![[0, 1, 2]],
    };
    assert!(MeshTerrain::new(soup).is_err());
    let g = Flat::new(0.0).unwrap();
    assert!(g.height_at(f64::NAN, 0.0).is_none());
    assert!(
        g.cast_ray(
            &nalgebra::Point3::new(0.0, 0.0, 1.0),
            &Vector3::zeros(),
            10.0
        )
        .is_none()
    );
}
