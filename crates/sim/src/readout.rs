//! The robot's state read back from the physics world: link poses, the whole-body CoM, the
//! links touching the terrain.

use nalgebra::{Isometry3, Vector3};
use rapier3d_f64::prelude::*;
use wrenchwalk_kinematics::Robot;

use crate::articulation::{Articulation, from_pose};
use crate::error::Result;

/// A contact point this close (or closer) counts as touching, m.
pub(crate) const TOUCHING: f64 = 1e-3;

/// Reads the robot's state from the world.
pub(crate) struct Readout<'a> {
    pub robot: &'a Robot,
    pub articulation: &'a Articulation,
}

impl Readout<'_> {
    /// Every kinematic link's pose, world.
    pub(crate) fn link_poses(&self, world: &PhysicsWorld) -> Vec<Isometry3<f64>> {
        let bodies: Vec<Isometry3<f64>> = self
            .articulation
            .bodies
            .iter()
            .map(|&h| from_pose(world.bodies[h].position()))
            .collect();
        self.articulation
            .link_frames
            .iter()
            .map(|(b, at)| bodies[*b] * at)
            .collect()
    }

    /// The whole-body CoM of the link poses `poses`.
    pub(crate) fn com(&self, poses: &[Isometry3<f64>]) -> Result<Vector3<f64>> {
        Ok(self.robot.com_from_poses(poses)?)
    }

    /// The left and right sole poses among `poses`.
    pub(crate) fn soles(&self, poses: &[Isometry3<f64>]) -> [Isometry3<f64>; 2] {
        let a = &self.articulation;
        [0, 1].map(|side| poses[a.sole_links[side]] * a.sole_offsets[side])
    }

    /// The robot's links touching the terrain now, with the foot each belongs to (if any).
    pub(crate) fn touching(&self, world: &PhysicsWorld) -> Vec<(usize, Option<usize>)> {
        let mut found = Vec::new();
        for pair in world.narrow_phase.contact_pairs() {
            let touching = pair
                .manifolds()
                .iter()
                .any(|m| m.points.iter().any(|p| p.dist <= TOUCHING));
            if !touching {
                continue;
            }
            for c in [pair.collider1, pair.collider2] {
                if let Some(&(_, link, foot)) =
                    self.articulation.colliders.iter().find(|(h, _, _)| *h == c)
                {
                    found.push((link, foot));
                }
            }
        }
        found
    }
}
