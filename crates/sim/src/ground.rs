//! The terrain as fixed colliders, one per [`Solid`]: the ground plane as a half-space, convex
//! pieces as convex hulls when every face has at most four vertices (slope pieces) and as
//! triangle meshes of their boundary otherwise (sloped-top cylinders), height fields and user
//! meshes as triangle meshes (a solid's inside is not needed: feet only meet it from above).

use nalgebra::Vector3;
#[cfg(test)]
use rapier3d_f64::glamx::DPose3;
use rapier3d_f64::glamx::DVec3;
use rapier3d_f64::na::Unit;
use rapier3d_f64::parry::shape::{ConvexPolyhedron, Shape, TriMeshFlags};
use rapier3d_f64::prelude::*;
use wrenchwalk_terrain::{HeightGrid, Solid, Terrain};

use crate::articulation::{ROBOT_GROUP, TERRAIN_GROUP};
use crate::error::{Result, SimError};

fn to_vec(v: &Vector3<f64>) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

/// Two triangles per cell of a height-field grid, world frame.
fn grid_mesh(grid: &HeightGrid) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let ((nx, ny), origin, spacing, heights) =
        (grid.size(), grid.origin(), grid.spacing(), grid.heights());
    let vertices = (0..nx * ny)
        .map(|k| {
            let (ix, iy) = (k % nx, k / nx);
            DVec3::new(
                origin.x + ix as f64 * spacing.x,
                origin.y + iy as f64 * spacing.y,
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

/// The most vertices a face of a convex polyhedron may have for parry to clip contacts against
/// all of it: its polygonal features hold four, and a larger face (a cylinder's 64-sided top)
/// is cut to its first four vertices, a sliver at the rim, so a sole standing on it gets one
/// contact point per collider and pivots about it.
const MAX_FEATURE_VERTICES: usize = 4;

/// The boundary of a convex hull as outward-facing triangles, each face split by
/// [`split_face`] so that a sole on a big face overlaps a few large triangles, not a fan of
/// slivers.
fn hull_triangles(hull: &ConvexPolyhedron) -> Vec<[u32; 3]> {
    let adjacent = hull.vertices_adj_to_face();
    let points = hull.points();
    let mut triangles = Vec::new();
    for face in hull.faces() {
        let first = face.first_vertex_or_edge as usize;
        let ring = &adjacent[first..first + face.num_vertices_or_edges as usize];
        let start = triangles.len();
        split_face(ring, &mut triangles);
        for t in &mut triangles[start..] {
            let [a, b, c] = t.map(|i| points[i as usize]);
            if (b - a).cross(c - a).dot(face.normal) < 0.0 {
                t.swap(1, 2);
            }
        }
    }
    triangles
}

/// Triangulates the convex polygon `ring` (vertex ids in order): the triangle on three
/// vertices a third of the way round each other, then each of the three caps it leaves, the
/// same way. The largest triangles sit in the middle.
fn split_face(ring: &[u32], out: &mut Vec<[u32; 3]>) {
    let n = ring.len();
    if n < 3 {
        return;
    }
    let (a, b) = (n / 3, (2 * n) / 3);
    out.push([ring[0], ring[a], ring[b]]);
    split_face(&ring[..=a], out);
    split_face(&ring[a..=b], out);
    let mut last: Vec<u32> = ring[b..].to_vec();
    last.push(ring[0]);
    split_face(&last, out);
}

fn collider(solid: &Solid) -> Result<ColliderBuilder> {
    let mesh = |what: &str, vertices: Vec<DVec3>, triangles: Vec<[u32; 3]>| {
        ColliderBuilder::trimesh(vertices, triangles).map_err(|source| SimError::TerrainMesh {
            solid: what.into(),
            what: "its triangles",
            source,
        })
    };
    match solid {
        Solid::Ground { height } => Ok(ColliderBuilder::halfspace(Unit::new_unchecked(DVec3::Z))
            .translation(DVec3::new(0.0, 0.0, *height))),
        Solid::Convex { name, vertices } => {
            let points: Vec<DVec3> = vertices.iter().map(to_vec).collect();
            let no_volume = || SimError::Terrain {
                solid: name.clone(),
                message: format!("the hull of its {} vertices has no volume", points.len()),
            };
            let hull = ConvexPolyhedron::from_convex_hull(&points).ok_or_else(no_volume)?;
            // A flat or empty hull has no volume; a foot would fall through it.
            if !(hull.mass_properties(1.0).mass() > 1e-12) {
                return Err(no_volume());
            }
            let faces = hull.faces();
            if faces
                .iter()
                .all(|f| f.num_vertices_or_edges as usize <= MAX_FEATURE_VERTICES)
            {
                return Ok(ColliderBuilder::new(SharedShape::new(hull)));
            }
            let triangles = hull_triangles(&hull);
            ColliderBuilder::trimesh_with_flags(
                hull.points().to_vec(),
                triangles,
                TriMeshFlags::FIX_INTERNAL_EDGES,
            )
            .map_err(|source| SimError::TerrainMesh {
                solid: name.clone(),
                what: "the triangles of its hull",
                source,
            })
        }
        Solid::HeightField { grid, .. } => {
            let (v, t) = grid_mesh(grid);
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
        let grid = HeightGrid::new(
            nalgebra::Vector2::new(1.0, 2.0),
            nalgebra::Vector2::new(0.5, 0.25),
            3,
            2,
            vec![0.0, 0.1, 0.2, 0.0, 0.1, 0.2],
        )
        .unwrap();
        let (v, t) = grid_mesh(&grid);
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
    fn faces_split_into_triangles_that_tile_them() {
        for n in 3..70 {
            let ring: Vec<u32> = (0..n).collect();
            let mut t = Vec::new();
            split_face(&ring, &mut t);
            assert_eq!(t.len(), n as usize - 2, "{n}-gon");
            // On the unit circle, the triangles' areas add up to the polygon's.
            let at = |i: u32| {
                let a = std::f64::consts::TAU * f64::from(i) / f64::from(n);
                DVec3::new(a.cos(), a.sin(), 0.0)
            };
            let area: f64 = t
                .iter()
                .map(|tri| {
                    let [a, b, c] = tri.map(at);
                    let z = (b - a).cross(c - a).z / 2.0;
                    assert!(z > 1e-6, "{n}-gon: {tri:?} is flat or turned over");
                    z
                })
                .sum();
            let polygon = f64::from(n) / 2.0 * (std::f64::consts::TAU / f64::from(n)).sin();
            assert!(
                (area - polygon).abs() < 1e-12,
                "{n}-gon: {area} vs {polygon}"
            );
        }
    }

    /// A box the size of the fixture's foot, set on the sloped top of a cylinder whose rim
    /// has 64 sides, rests there level on its face: several contact points, no rocking.
    #[test]
    fn a_foot_rests_flat_on_a_many_sided_cylinder_top() {
        let slope = 10f64.to_radians();
        let (radius, sides) = (0.19, 64);
        let mut vertices = Vec::new();
        for i in 0..sides {
            let a = std::f64::consts::TAU * f64::from(i) / f64::from(sides);
            let (x, y) = (radius * a.cos(), radius * a.sin());
            vertices.push(Vector3::new(x, y, 0.0));
            vertices.push(Vector3::new(x, y, 0.3 + x * slope.tan()));
        }
        let solid = Solid::Convex {
            name: "cylinder".into(),
            vertices,
        };
        let mut world = PhysicsWorld {
            gravity: DVec3::new(0.0, 0.0, -9.81),
            ..PhysicsWorld::default()
        };
        let ground = world.bodies.insert(RigidBodyBuilder::fixed().build());
        world.colliders.insert_with_parent(
            collider(&solid).unwrap().friction(1.0).build(),
            ground,
            &mut world.bodies,
        );
        let tilt = rapier3d_f64::glamx::DQuat::from_rotation_y(-slope);
        let half = DVec3::new(0.125, 0.07, 0.055);
        let start = DPose3::from_parts(DVec3::new(0.0, 0.0, 0.3 + half.z / slope.cos()), tilt);
        let foot = world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .pose(start)
                .can_sleep(false)
                .build(),
        );
        world.colliders.insert_with_parent(
            ColliderBuilder::cuboid(half.x, half.y, half.z)
                .density(1000.0)
                .friction(1.0)
                .build(),
            foot,
            &mut world.bodies,
        );
        for _ in 0..500 {
            world.step();
        }
        let pose = *world.bodies[foot].position();
        let turned = (pose.rotation * tilt.inverse()).to_axis_angle().1;
        let points: usize = world
            .narrow_phase
            .contact_pairs()
            .flat_map(|p| p.manifolds())
            .map(|m| m.points.iter().filter(|p| p.dist <= 1e-3).count())
            .sum();
        assert!(
            turned.to_degrees() < 0.1,
            "rocked by {}°",
            turned.to_degrees()
        );
        assert!(points >= 4, "{points} contact points");
        assert!((pose.translation - start.translation).length() < 1e-3);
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
