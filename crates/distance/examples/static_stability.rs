//! Is my robot statically stable on these contacts, and by how much?
//! `cargo run -p wrenchwalk-distance --example static_stability`
use nalgebra::Vector3;
use wrenchwalk_cone::{Contact, FrictionModel, WrenchCone, point_force_wrench, static_demand};
use wrenchwalk_distance::{AutoProjector, ConeProjector, ray_interval};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The corners of a left sole on a 10° ramp and of a right sole on flat ground, μ = 0.5.
    let (s, c) = 10f64.to_radians().sin_cos();
    let mut contacts = Vec::new();
    for (x, y) in [
        (0.155, 0.07),
        (-0.155, 0.07),
        (-0.155, -0.07),
        (0.155, -0.07),
    ] {
        let on_ramp = Vector3::new(0.2 + c * x, 0.1 + y, 0.03 + s * x);
        contacts.push(Contact::new(on_ramp, Vector3::new(-s, 0.0, c), 0.5)?);
        contacts.push(Contact::new(
            Vector3::new(x, y - 0.1, 0.0),
            Vector3::z(),
            0.5,
        )?);
    }
    let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact)?;
    let (mass, com, at) = (75.0, Vector3::new(0.1, 0.0, 0.8), cone.reference());
    let demand = static_demand(mass, &com, &at)?; // −w_G: what the contacts must supply
    let solver = AutoProjector::default();
    let answer = solver.project(&cone, &demand)?;
    assert!(answer.certify(&cone, &demand).holds(answer.tolerance)); // re-checked from the forces
    if !answer.is_inside(&demand) {
        println!(
            "not statically stable: −w_G lies {:.2} outside W_c",
            answer.distance
        );
        return Ok(());
    }
    // By how much: the largest horizontal push at the CoM that the contacts could still resist.
    println!("statically stable; the largest horizontal push at the CoM it withstands:");
    for deg in (0..360).step_by(45) {
        let (sin, cos) = (deg as f64).to_radians().sin_cos();
        let push = point_force_wrench(&Vector3::new(cos, sin, 0.0), &com, &at);
        let newtons = ray_interval(&solver, &cone, &demand, &push)?
            .max()
            .unwrap_or(0.0);
        println!("  toward {deg:>3}°: {newtons:6.1} N");
    }
    Ok(())
}
