//! The terrain as fixed colliders.

use rapier3d_f64::glamx::DVec3;
use rapier3d_f64::na::Unit;
use rapier3d_f64::prelude::*;
use wrenchwalk_terrain::Terrain;

use crate::articulation::{ROBOT_GROUP, TERRAIN_GROUP};
use crate::error::{Result, SimError};

/// Adds the terrain to `world` as fixed colliders with friction `friction`.
pub(crate) fn add_terrain(
    world: &mut PhysicsWorld,
    terrain: &Terrain,
    friction: f64,
) -> Result<()> {
    let groups = InteractionGroups::new(TERRAIN_GROUP, ROBOT_GROUP, InteractionTestMode::And);
    let ground = world.bodies.insert(RigidBodyBuilder::fixed().build());
    let builders = match terrain {
        Terrain::Flat(f) => vec![
            ColliderBuilder::halfspace(Unit::new_unchecked(DVec3::Z)).translation(DVec3::new(
                0.0,
                0.0,
                f.height(),
            )),
        ],
        other => {
            return Err(SimError::Terrain {
                solid: other.kind().into(),
                message: "not supported yet".into(),
            });
        }
    };
    for b in builders {
        let c = b
            .friction(friction)
            .restitution(0.0)
            .collision_groups(groups)
            .build();
        world
            .colliders
            .insert_with_parent(c, ground, &mut world.bodies);
    }
    Ok(())
}
