//! The terrain as fixed colliders, one per [`Solid`]: the ground plane as a half-space, slope
//! pieces and sloped-top cylinders as convex hulls, height fields and user meshes as triangle
//! meshes (a height field's solid base is not needed: feet only meet it from above).

use nalgebra::Vector3;
use rapier3d_f64::glamx::DVec3;
use rapier3d_f64::na::Unit;
use rapier3d_f64::prelude::*;
use wrenchwalk_terrain::{Solid, Terrain};

use crate::articulation::{ROBOT_GROUP, TERRAIN_GROUP};
use crate::error::{Result, SimError};

fn to_vec(v: &Vector3<f64>) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

/// Two triangles per cell of a height-field grid, world frame.
fn grid_mesh(
    origin: (f64, f64),
    spacing: (f64, f64),
    (nx, ny): (usize, usize),
    heights: &[f64],
) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let vertices = (0..nx * ny)
        .map(|k| {
            let (ix, iy) = (k % nx, k / nx);
            DVec3::new(
                origin.0 + ix as f64 * spacing.0,
                origin.1 + iy as f64 * spacing.1,
                heights[k],
            )
        })
        .collect();
    let mut triangles = Vec::with_capacity(2 * nx.saturating_sub(1) * ny.saturating_sub(1));
    for iy in 0..ny.saturating_sub(1) {
        for ix in 0..nx - 1 {
            let a = (iy * nx + ix) as u32;
            let (b, c, d) = (a + 1, a + nx as u32, a + nx as u32 + 1);
            // Counter-clockwise seen from above.
            triangles.push([a, b, d]);
            triangles.push([a, d, c]);
        }
    }
    (vertices, triangles)
}

fn collider(solid: &Solid) -> Result<ColliderBuilder> {
    let mesh = |what: &str, vertices: Vec<DVec3>, triangles: Vec<[u32; 3]>| {
        ColliderBuilder::trimesh(vertices, triangles).map_err(|e| SimError::Terrain {
            solid: what.into(),
            message: format!("rapier rejected its triangles: {e:?}"),
        })
    };
    match solid {
        Solid::Ground { height } => Ok(ColliderBuilder::halfspace(Unit::new_unchecked(DVec3::Z))
            .translation(DVec3::new(0.0, 0.0, *height))),
        Solid::Convex { name, vertices } => {
            let points: Vec<DVec3> = vertices.iter().map(to_vec).collect();
            ColliderBuilder::convex_hull(&points)
                // A flat or empty hull has no volume; a foot would fall through it.
                .filter(|b| b.shape.mass_properties(1.0).mass() > 1e-12)
                .ok_or_else(|| SimError::Terrain {
                    solid: name.clone(),
                    message: format!("the hull of its {} vertices has no volume", points.len()),
                })
        }
        Solid::HeightField {
            origin,
            spacing,
            nx,
            ny,
            heights,
            ..
        } => {
            if *nx < 2 || *ny < 2 || heights.len() != nx * ny {
                return Err(SimError::Terrain {
                    solid: "height field".into(),
                    message: format!("{nx} x {ny} nodes with {} heights", heights.len()),
                });
            }
            let (v, t) = grid_mesh(
                (origin.x, origin.y),
                (spacing.x, spacing.y),
                (*nx, *ny),
                heights,
            );
            mesh("height field", v, t)
        }
        Solid::Surface { soup } => mesh(
            "mesh surface",
            soup.vertices.iter().map(to_vec).collect(),
            soup.triangles.clone(),
        ),
    }
}

/// Adds the terrain to `world` as fixed colliders with friction `friction`, colliding with
/// the robot only; returns how many.
pub(crate) fn add_terrain(
    world: &mut PhysicsWorld,
    terrain: &Terrain,
    friction: f64,
) -> Result<usize> {
    let groups = InteractionGroups::new(TERRAIN_GROUP, ROBOT_GROUP, InteractionTestMode::And);
    let ground = world.bodies.insert(RigidBodyBuilder::fixed().build());
    let solids = terrain.solids();
    for solid in &solids {
        let c = collider(solid)?
            .friction(friction)
            .restitution(0.0)
            .collision_groups(groups)
            .build();
        world
            .colliders
            .insert_with_parent(c, ground, &mut world.bodies);
    }
    Ok(solids.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_triangles_face_up_and_cover_the_grid() {
        let heights = [0.0, 0.1, 0.2, 0.0, 0.1, 0.2];
        let (v, t) = grid_mesh((1.0, 2.0), (0.5, 0.25), (3, 2), &heights);
        assert_eq!(t.len(), 4);
        assert_eq!(v[5], DVec3::new(2.0, 2.25, 0.2));
        for tri in &t {
            let [a, b, c] = tri.map(|i| v[i as usize]);
            assert!((b - a).cross(c - a).z > 0.0);
        }
        // Twice the area of the grid, summed over triangles: 1.0 x 0.25 in plan.
        let area: f64 = t
            .iter()
            .map(|tri| {
                let [a, b, c] = tri.map(|i| v[i as usize]);
                (b - a).cross(c - a).z / 2.0
            })
            .sum();
        assert!((area - 0.25).abs() < 1e-12);
    }

    #[test]
    fn degenerate_hulls_are_named() {
        let flat = Solid::Convex {
            name: "piece 3".into(),
            vertices: vec![Vector3::zeros(), Vector3::x(), Vector3::y()],
        };
        let err = collider(&flat).unwrap_err().to_string();
        assert!(err.contains("piece 3"), "{err}");
    }
}
