//! A terrain from a height field, a foothold on it, and the contacts a planner hands to the
//! stability test. `cargo run -p wrenchwalk-terrain --example heightfield_foothold`
use nalgebra::{Vector2, Vector3};
use wrenchwalk_cone::FlatSole;
use wrenchwalk_terrain::{
    Foothold, FootholdLimits, HeightGrid, Surface, Terrain, TerrainError, place,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // Your height map: 3 m x 1 m at 5 cm; flat, then an 8° ramp from x = 1 m to x = 2 m, then a
    // plateau. (Heights from a sensor map go through `HeightGrid::new` the same way.)
    let rise = 8f64.to_radians().tan();
    let height = |x: f64, _y: f64| Some(rise * (x - 1.0).clamp(0.0, 1.0));
    let grid = HeightGrid::sample(
        Vector2::new(0.0, -0.5),
        Vector2::new(0.05, 0.05),
        61,
        21,
        height,
    )?;
    let terrain = Terrain::HeightField(grid);

    // A 0.31 m x 0.14 m sole placed halfway up the ramp, toes along +x, turned 10° to the left.
    let sole = FlatSole::new(0.31, 0.14)?;
    let limits = FootholdLimits::default(); // at most 30° steep, flat under the whole sole
    let placement = place(
        &terrain,
        &Foothold::new(1.5, 0.1, 10f64.to_radians()),
        &sole,
        &limits,
    )?;
    println!(
        "sole at {:.3?}, on a {:.1}° slope",
        placement.pose.translation.vector.as_slice(),
        placement.slope.to_degrees()
    );
    assert!((placement.slope.to_degrees() - 8.0).abs() < 1e-9);

    // Its four corner contacts, each with the surface normal and μ = 0.5: the input of
    // `wrenchwalk_cone::WrenchCone::about_centroid`.
    let ramp_normal = Vector3::new(-rise, 0.0, 1.0).normalize();
    for c in placement.contacts(0.5)? {
        let p = c.position();
        println!(
            "contact at ({:.3}, {:.3}, {:.4}), normal {:.4?}",
            p.x,
            p.y,
            p.z,
            c.normal().as_slice()
        );
        assert!((p.z - terrain.height_at(p.x, p.y).unwrap()).abs() < 1e-9);
        assert!((c.normal() - ramp_normal).norm() < 1e-9);
    }

    // A sole across the foot of the ramp is refused, naming the foothold and what is wrong.
    match place(&terrain, &Foothold::new(1.0, 0.1, 0.0), &sole, &limits) {
        Err(e @ (TerrainError::Straddle { .. } | TerrainError::Overhang { .. })) => {
            println!("refused: {e}")
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
    Ok(())
}
