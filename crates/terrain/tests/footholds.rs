//! Footholds: corners on the surface with its normal (property test over random slope runs),
//! rejections that name the step, and agreement between representations.

use crate::common;

use common::{SLOPE_SET_1, run};

use nalgebra::{Vector2, Vector3};
use proptest::prelude::*;
use wrenchwalk_cone::FlatSole;
use wrenchwalk_terrain::{
    CylinderField, Flat, Foothold, FootholdLimits, HeightGrid, MeshTerrain, SlopePiece, SlopeRun,
    SlopedCylinder, Surface, Terrain, TerrainError, place, place_named,
};

fn sole() -> FlatSole {
    FlatSole::new(0.31, 0.14).unwrap()
}

/// Height and normal of a run (heading 0, start `z0` at `x0`) at `x`, by closed form.
fn closed_form(x0: f64, z0: f64, pieces: &[(f64, f64)], x: f64) -> (f64, Vector3<f64>) {
    let (mut u0, mut z) = (x0, z0);
    for &(t, len) in pieces {
        let run = len * t.cos();
        if x <= u0 + run {
            return (z + (x - u0) * t.tan(), Vector3::new(-t.sin(), 0.0, t.cos()));
        }
        u0 += run;
        z += len * t.sin();
    }
    panic!("off the run");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// On random runs, a foot centred on any piece (with slack to spare) is accepted, its
    /// corners lie on the surface within 1e-9 and every contact carries the surface normal.
    #[test]
    fn corners_lie_on_random_slopes(
        pieces in prop::collection::vec((-25.0f64..25.0, 0.40f64..0.9), 1..7),
        x0 in -5.0f64..5.0,
        z0 in -1.0f64..1.0,
        y in -0.3f64..0.3,
        yaw_deg in -8.0f64..8.0,
        along in 0.0f64..1.0,
    ) {
        let pieces: Vec<(f64, f64)> = pieces.into_iter().map(|(d, l)| (d.to_radians(), l)).collect();
        let run = SlopeRun::new(
            Vector3::new(x0, 0.0, z0), 0.0, 1.0,
            pieces.iter().map(|&(t, l)| SlopePiece { inclination: t, length: l }).collect(),
        ).unwrap();
        let terrain = Terrain::Slopes(run);
        let limits = FootholdLimits::default();
        let mut u0 = x0;
        for (i, &(t, len)) in pieces.iter().enumerate() {
            let run_len = len * t.cos();
            // Horizontal half-extent of the yawed sole along x, with a 2 mm margin.
            let yaw = yaw_deg.to_radians();
            let half = 0.5 * (0.31 * yaw.cos().abs() * t.cos() + 0.14 * yaw.sin().abs()) + 0.002;
            let slack = run_len - 2.0 * half;
            prop_assume!(slack > 0.0);
            let x = u0 + half + along * slack;
            let p = place_named(&terrain, &Foothold::new(x, y, yaw), &sole(), &limits, &format!("piece {i}"));
            let p = p.map_err(|e| TestCaseError::fail(e.to_string()))?;
            let (_, n) = closed_form(x0, z0, &pieces, x);
            prop_assert!((p.normal - n).norm() < 1e-9);
            for c in p.contacts(0.5).unwrap() {
                let r = c.position();
                let (z, _) = closed_form(x0, z0, &pieces, r.x);
                prop_assert!((r.z - z).abs() < 1e-9, "corner {:?} vs surface {}", r, z);
                prop_assert!((c.normal() - n).norm() < 1e-9);
            }
            // The toe points along the yaw seen from above.
            let toe = p.pose.rotation * Vector3::x();
            prop_assert!((toe.y.atan2(toe.x) - yaw).abs() < 1e-9);
            u0 += run_len;
        }
    }

    /// Arbitrary input never panics: every query returns a value or an error.
    #[test]
    fn no_panic_on_arbitrary_footholds(
        x in prop::num::f64::ANY, y in prop::num::f64::ANY, yaw in prop::num::f64::ANY,
    ) {
        let run = SlopeRun::new(Vector3::zeros(), 0.0, 1.0, vec![SlopePiece::degrees(10.0, 0.5)]).unwrap();
        let terrain = Terrain::Slopes(run);
        let _ = place(&terrain, &Foothold::new(x, y, yaw), &sole(), &FootholdLimits::default());
        let _ = terrain.height_at(x, y);
    }
}

fn slope_set_1() -> SlopeRun {
    run(&SLOPE_SET_1)
}

#[test]
fn a_sole_across_a_crease_is_rejected_naming_the_step() {
    let run = slope_set_1();
    let creases: Vec<f64> = run.profile().iter().map(|p| p[0]).collect();
    let terrain = Terrain::Slopes(run);
    for (k, &x) in creases[1..creases.len() - 1].iter().enumerate() {
        let name = format!("step {} (left foot)", k + 3);
        let e = place_named(
            &terrain,
            &Foothold::new(x, 0.1, 0.0),
            &sole(),
            &FootholdLimits::default(),
            &name,
        )
        .unwrap_err();
        assert!(
            matches!(
                e,
                TerrainError::Straddle { .. } | TerrainError::Overhang { .. }
            ),
            "{e}"
        );
        assert!(e.to_string().starts_with(&name), "{e}");
        // Shifted so only the toe crosses the crease: still rejected.
        let e = place_named(
            &terrain,
            &Foothold::new(x - 0.13, 0.1, 0.0),
            &sole(),
            &FootholdLimits::default(),
            &name,
        )
        .unwrap_err();
        assert!(e.to_string().contains(&name), "{e}");
    }
    // Off the side of the run: nothing under the outer corners.
    let e = place(
        &terrain,
        &Foothold::new(0.3, 0.47, 0.0),
        &sole(),
        &FootholdLimits::default(),
    )
    .unwrap_err();
    assert!(
        matches!(e, TerrainError::Overhang { drop, .. } if drop.is_infinite()),
        "{e}"
    );
}

#[test]
fn a_sole_over_a_cylinder_edge_is_rejected_naming_the_step() {
    let c = SlopedCylinder {
        center: Vector2::new(1.0, 0.0),
        radius: 0.19,
        central_height: 0.2,
        inclination: 10f64.to_radians(),
        facing: 0.5,
    };
    let field = Terrain::Cylinders(CylinderField::new(Some(0.0), vec![c]).unwrap());
    let limits = FootholdLimits::default();
    // Centred: accepted, tilted 10°.
    let p = place(&field, &Foothold::new(1.0, 0.0, 0.3), &sole(), &limits).unwrap();
    assert!((p.slope.to_degrees() - 10.0).abs() < 1e-9);
    assert_eq!(p.body, 0);
    // 6 cm forward: the toe hangs over the rim.
    let refused = |x: f64, step: &str| {
        place_named(&field, &Foothold::new(x, 0.0, 0.0), &sole(), &limits, step).unwrap_err()
    };
    let e = refused(1.06, "step 7 (right foot)");
    assert!(
        matches!(&e, TerrainError::Overhang { foothold, drop, .. } if foothold == "step 7 (right foot)" && *drop > 0.1),
        "{e}"
    );
    // Beside the cylinder on the ground, the heel against its wall: the wall rises into the sole.
    let e = refused(1.3, "step 8 (left foot)");
    assert!(
        matches!(&e, TerrainError::Straddle { foothold, rise, .. } if foothold == "step 8 (left foot)" && *rise > 0.1),
        "{e}"
    );
    // Well clear on the ground: accepted, flat.
    let p = place(&field, &Foothold::new(1.5, 0.0, 0.0), &sole(), &limits).unwrap();
    assert!(p.slope.abs() < 1e-12 && p.body == 1);
}

#[test]
fn a_sole_on_a_70_degree_face_is_rejected_naming_the_step() {
    let run = run(&[(0.0, 0.5), (70.0, 2.0)]);
    let terrain = Terrain::Slopes(run);
    let x = 0.5 + 1.0 * 70f64.to_radians().cos();
    let e = place_named(
        &terrain,
        &Foothold::new(x, 0.0, 0.0),
        &sole(),
        &FootholdLimits::default(),
        "step 2 (right foot)",
    )
    .unwrap_err();
    match &e {
        TerrainError::TooSteep {
            foothold,
            slope_deg,
            limit_deg,
        } => {
            assert_eq!(foothold, "step 2 (right foot)");
            assert!((slope_deg - 70.0).abs() < 1e-9 && (limit_deg - 30.0).abs() < 1e-9);
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("step 2 (right foot)") && e.to_string().contains("70.00°"));
    // With a limit above 70° the same foot is accepted.
    let lax = FootholdLimits {
        max_slope: 75f64.to_radians(),
        ..Default::default()
    };
    assert!(place(&terrain, &Foothold::new(x, 0.0, 0.0), &sole(), &lax).is_ok());
}

#[test]
fn mesh_and_height_field_give_the_built_in_footholds() {
    let run = slope_set_1();
    let profile = run.profile().to_vec();
    let mesh = Terrain::Mesh(MeshTerrain::new(run.top_soup()).unwrap());
    let length = profile.last().unwrap()[0];
    let nx = (length / 0.005).floor() as usize + 1;
    let grid = HeightGrid::sample(
        Vector2::new(0.0, -0.5),
        Vector2::new(0.005, 0.05),
        nx,
        21,
        |x, y| run.height_at(x, y.clamp(-0.4999, 0.4999)),
    )
    .unwrap();
    let grid = Terrain::HeightField(grid);
    let built_in = Terrain::Slopes(run);
    let limits = FootholdLimits::default();
    let mut compared = 0;
    for w in profile.windows(2) {
        let x = 0.5 * (w[0][0] + w[1][0]);
        for y in [-0.1, 0.1] {
            let f = Foothold::new(x, y, 0.02);
            let a = place(&built_in, &f, &sole(), &limits).unwrap();
            for other in [&mesh, &grid] {
                let b = place(other, &f, &sole(), &limits).unwrap();
                for (p, q) in a.corners().iter().zip(b.corners()) {
                    assert!(
                        (p - q).norm() < 1e-6,
                        "{} at x = {x}: {p:?} vs {q:?}",
                        other.kind()
                    );
                }
                assert!((a.normal - b.normal).norm() < 1e-6);
                compared += 1;
            }
        }
    }
    assert_eq!(compared, 2 * 2 * (profile.len() - 1));
}

#[test]
fn bad_limits_and_friction_are_errors() {
    let g = Terrain::Flat(Flat::new(0.0).unwrap());
    let f = Foothold::new(0.0, 0.0, 0.0);
    for limits in [
        FootholdLimits {
            max_slope: 0.0,
            ..Default::default()
        },
        FootholdLimits {
            max_slope: 2.0,
            ..Default::default()
        },
        FootholdLimits {
            height_tolerance: -1.0,
            ..Default::default()
        },
        FootholdLimits {
            sample_spacing: f64::NAN,
            ..Default::default()
        },
    ] {
        assert!(matches!(
            place(&g, &f, &sole(), &limits),
            Err(TerrainError::InvalidParameter { .. })
        ));
    }
    let p = place(&g, &f, &sole(), &FootholdLimits::default()).unwrap();
    assert!(matches!(p.contacts(0.0), Err(TerrainError::Cone { .. })));
    assert!(
        place(
            &g,
            &Foothold::new(f64::NAN, 0.0, 0.0),
            &sole(),
            &FootholdLimits::default()
        )
        .is_err()
    );
    // A tiny spacing is bounded, not unbounded work.
    let fine = FootholdLimits {
        sample_spacing: 1e-300,
        ..Default::default()
    };
    assert!(place(&g, &f, &sole(), &fine).is_ok());
}
