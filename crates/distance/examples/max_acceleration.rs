//! The largest feasible CoM acceleration in a direction: the ray interval of paper §6.
//! `cargo run -p wrenchwalk-distance --example max_acceleration`
//!
//! With the CoM at `p0`, accelerating at `λ a` adds `λ w̄_L` to the demand `−w_G` (eq. 4), so
//! the feasible magnitudes are the `λ` for which `−w_G + λ w̄_L` lies in `W_c`: an interval
//! `[λmin, λmax]` found by the iteration of eq. (10)–(11).
use nalgebra::{Isometry3, Vector3};
use wrenchwalk_cone::{FlatSole, FrictionModel, WrenchCone, linear_inertia_wrench, static_demand};
use wrenchwalk_distance::{AutoProjector, RayInterval, ray_interval};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // Both feet flat on the ground side by side, μ = 0.5; 75 kg, CoM 0.8 m above their centre.
    let sole = FlatSole::new(0.31, 0.14)?;
    let feet = [0.1, -0.1].map(|y| Isometry3::translation(0.0, y, 0.0));
    let contacts = sole.contacts_at(&feet, 0.5)?;
    let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact)?;
    let (mass, h, at) = (75.0, 0.8, cone.reference());
    let com = Vector3::new(0.0, 0.0, h);
    let solver = AutoProjector::default();
    for deg in [0.0_f64, 45.0, 90.0, 180.0] {
        let (s, c) = deg.to_radians().sin_cos();
        let a = Vector3::new(c, s, 0.0); // unit direction of the acceleration
        let origin = static_demand(mass, &com, &at)?;
        let direction = linear_inertia_wrench(mass, &com, &a, &at)?; // w̄_L
        match ray_interval(&solver, &cone, &origin, &direction)? {
            RayInterval::Bounded { min, max } => {
                println!("toward {deg:>5.1}°: |p̈0| in [{min:.3}, {max:.3}] m/s²");
                // On flat ground the criterion is the ZMP condition: the ZMP p0 − (h/g) p̈0
                // stays on the support rectangle (0.155 m ahead or behind, 0.17 m aside), and
                // friction allows up to μ g = 4.9 m/s².
                let zmp = f64::min(0.155 / c.abs(), 0.17 / s.abs()) * 9.81 / h;
                assert!(
                    (max - zmp.min(0.5 * 9.81)).abs() < 1e-6 * zmp,
                    "{max} vs {zmp}"
                );
            }
            other => println!("toward {deg:>5.1}°: {other:?}"),
        }
    }
    Ok(())
}
