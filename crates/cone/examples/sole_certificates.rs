//! Does one flat sole hold a standing robot? Build the sole's contacts and its wrench cone, then
//! prove the answer both ways without any solver: contact forces that add up to the demand
//! (inside `W_c`), or a hyperplane that separates the demand from the cone (outside).
//! `cargo run -p wrenchwalk-cone --example sole_certificates`
use nalgebra::{Isometry3, Vector3};
use wrenchwalk_cone::{FlatSole, FrictionModel, GRAVITY, Wrench, WrenchCone, static_demand};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // A 0.31 m x 0.14 m sole flat on the ground: its four corners, μ = 0.5.
    let contacts = FlatSole::new(0.31, 0.14)?.contacts(&Isometry3::identity(), 0.5)?;
    let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact)?;
    let mass = 75.0;

    // CoM 0.8 m above the sole's centre: each corner carrying a quarter of the weight
    // produces the demand, so the demand is in W_c.
    let over_centre = static_demand(mass, &Vector3::new(0.0, 0.0, 0.8), &cone.reference())?;
    let quarter = -mass * GRAVITY / 4.0;
    let forces = vec![quarter; contacts.len()];
    assert!(cone.certifies_membership(&over_centre, &forces, 1e-12)?);
    println!(
        "CoM over the centre: held, each corner pushing {:.1} N",
        quarter.z
    );

    // CoM 0.3 m ahead of the centre, beyond the toe at 0.155 m: the robot tips. The direction
    // d = [−0.155 e_z; −e_y] scores f_z (x_i − 0.155) ≤ 0 on every corner force (it is in the
    // polar cone) but is positive on the demand: the hyperplane ⟨d, ·⟩ = 0 separates them.
    let ahead = static_demand(mass, &Vector3::new(0.3, 0.0, 0.8), &cone.reference())?;
    let d = Wrench::new(0.0, 0.0, -0.155, 0.0, -1.0, 0.0);
    assert!(cone.is_in_polar(&d, 1e-12));
    assert!(cone.certifies_exclusion(&ahead, &d, 1e-12));
    println!(
        "CoM beyond the toe: not held, ⟨d, demand⟩ = {:.1} > 0",
        d.dot(&ahead)
    );
    Ok(())
}
