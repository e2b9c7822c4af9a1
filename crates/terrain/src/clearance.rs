//! Clearance of a swing-foot path: a box moved through a sequence of poses, against the
//! terrain's parry bodies.

use nalgebra::{Isometry3, Vector3};
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::{self, ShapeCastOptions};
use parry3d_f64::shape::{Cuboid, Shape};

use crate::convert::{pose_to_glam, to_glam};
use crate::error::{TerrainError, invalid};
use crate::terrain::Terrain;

/// How close a moving box comes to the terrain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    /// Smallest distance between the box and the terrain over the sampled poses, metres
    /// (0 when touching or penetrating).
    pub distance: f64,
    /// Index of the pose where that distance occurs (the first such pose).
    pub at: usize,
    /// Where the box first touches the terrain along the path, as a path parameter `i + t`
    /// (between pose `i` and `i + 1`, fraction `t`), sweeping each segment by its translation
    /// with the orientation of its first pose; `None` when the path is clear.
    pub first_contact: Option<f64>,
}

impl Clearance {
    /// Whether the box never touches the terrain and stays at least `margin` away at every
    /// sampled pose.
    pub fn is_clear(&self, margin: f64) -> bool {
        self.first_contact.is_none() && self.distance >= margin
    }
}

impl Terrain {
    /// The clearance of a box of `half_extents` (in its own frame) whose centre follows `path`
    /// (box frame → world at each sample).
    ///
    /// ```
    /// use nalgebra::{Isometry3, Vector3};
    /// use wrenchwalk_terrain::{Flat, Terrain};
    /// let ground = Terrain::Flat(Flat::new(0.0)?);
    /// let path: Vec<_> = (0..=10)
    ///     .map(|i| Isometry3::translation(0.05 * i as f64, 0.0, 0.2 + 0.01 * i as f64))
    ///     .collect();
    /// let c = ground.clearance(&path, &Vector3::new(0.15, 0.07, 0.05))?;
    /// assert!((c.distance - 0.15).abs() < 1e-9 && c.at == 0 && c.first_contact.is_none());
    /// # Ok::<(), wrenchwalk_terrain::TerrainError>(())
    /// ```
    pub fn clearance(
        &self,
        path: &[Isometry3<f64>],
        half_extents: &Vector3<f64>,
    ) -> Result<Clearance, TerrainError> {
        if path.is_empty() {
            return Err(invalid("swing path", "has no poses"));
        }
        if !half_extents.iter().all(|h| h.is_finite() && *h > 0.0) {
            return Err(invalid(
                "swing box half extents",
                "must be positive and finite",
            ));
        }
        if let Some(k) = path.iter().position(|p| {
            !(p.translation.vector.iter().all(|c| c.is_finite())
                && p.rotation.coords.iter().all(|c| c.is_finite()))
        }) {
            return Err(invalid("swing path", format!("pose {k} is not finite")));
        }
        let cuboid = Cuboid::new(to_glam(half_extents));
        let (frame, bodies) = self.collision_bodies();
        let frame = pose_to_glam(&frame);
        let unsupported = |e: query::Unsupported| TerrainError::Unsupported {
            what: format!("box against terrain: {e:?}"),
        };
        // Each part's world pose and bounding box: a part whose box is farther from the foot's
        // box than the best distance so far cannot be nearer, nor can a segment hit a part its
        // swept box misses, so the exact queries run only where they can change the answer.
        let parts: Vec<_> = bodies
            .parts
            .iter()
            .map(|(part, shape)| {
                let wp = frame * *part;
                (wp, shape, shape.compute_aabb(&wp))
            })
            .collect();
        let gap = |a: &Aabb, b: &Aabb| {
            Aabb {
                mins: a.mins - b.maxs,
                maxs: a.maxs - b.mins,
            }
            .distance_to_origin()
        };
        let mut best = (f64::INFINITY, 0);
        let poses: Vec<_> = path.iter().map(pose_to_glam).collect();
        for (k, bp) in poses.iter().enumerate() {
            let foot = cuboid.compute_aabb(bp);
            for (wp, shape, bounds) in &parts {
                if gap(bounds, &foot) >= best.0 {
                    continue;
                }
                let d = query::distance(wp, shape.as_ref(), bp, &cuboid)
                    .map_err(unsupported)?
                    .distance;
                if d < best.0 {
                    best = (d, k);
                }
            }
        }
        let mut first_contact = None;
        for (k, w) in poses.windows(2).enumerate() {
            let vel = w[1].translation - w[0].translation;
            let mut earliest: Option<f64> = None;
            let foot = cuboid.compute_aabb(&w[0]);
            for (wp, shape, bounds) in &parts {
                if !bounds.intersects_moving_aabb(&foot, vel) {
                    continue;
                }
                if let Some(t) =
                    sweep(wp, shape.as_ref(), &w[0], vel, &cuboid).map_err(unsupported)?
                {
                    earliest = Some(earliest.map_or(t, |e: f64| e.min(t)));
                }
            }
            if let Some(t) = earliest {
                first_contact = Some(k as f64 + t);
                break;
            }
        }
        if first_contact.is_none() && best.0 <= 0.0 {
            first_contact = Some(best.1 as f64);
        }
        Ok(Clearance {
            distance: best.0.max(0.0),
            at: best.1,
            first_contact,
        })
    }
}

/// When, as a fraction of the segment in `[0, 1]`, the box at `start` moving by `vel` first
/// touches the still `shape` at `at`; `None` when it does not.
fn sweep(
    at: &Pose,
    shape: &dyn Shape,
    start: &Pose,
    vel: Vector,
    cuboid: &Cuboid,
) -> Result<Option<f64>, query::Unsupported> {
    let hit = query::cast_shapes(
        at,
        Vector::ZERO,
        shape,
        start,
        vel,
        cuboid,
        ShapeCastOptions::with_max_time_of_impact(1.0),
    )?;
    Ok(hit.map(|h| h.time_of_impact.clamp(0.0, 1.0)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The clearance without pruning: every part queried at every pose and segment.
    fn brute_force(terrain: &Terrain, path: &[Isometry3<f64>], half: &Vector3<f64>) -> Clearance {
        let cuboid = Cuboid::new(to_glam(half));
        let (frame, bodies) = terrain.collision_bodies();
        let frame = pose_to_glam(&frame);
        let poses: Vec<_> = path.iter().map(pose_to_glam).collect();
        let mut best = (f64::INFINITY, 0);
        for (k, bp) in poses.iter().enumerate() {
            for (part, shape) in &bodies.parts {
                let d = query::distance(&(frame * *part), shape.as_ref(), bp, &cuboid)
                    .unwrap()
                    .distance;
                if d < best.0 {
                    best = (d, k);
                }
            }
        }
        let mut first_contact = None;
        'segments: for (k, w) in poses.windows(2).enumerate() {
            let vel = w[1].translation - w[0].translation;
            let mut earliest: Option<f64> = None;
            for (part, shape) in &bodies.parts {
                let hit = sweep(&(frame * *part), shape.as_ref(), &w[0], vel, &cuboid).unwrap();
                if let Some(t) = hit {
                    earliest = Some(earliest.map_or(t, |e: f64| e.min(t)));
                }
            }
            if let Some(t) = earliest {
                first_contact = Some(k as f64 + t);
                break 'segments;
            }
        }
        if first_contact.is_none() && best.0 <= 0.0 {
            first_contact = Some(best.1 as f64);
        }
        Clearance {
            distance: best.0.max(0.0),
            at: best.1,
            first_contact,
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        /// The bounding-box pruning changes no answer: the distance, where it occurs and the
        /// first contact agree with querying every part.
        #[test]
        fn pruning_agrees_with_querying_every_part(
            x0 in -0.5f64..3.0, y0 in -0.5f64..0.5, z0 in 0.0f64..0.4,
            dx in -0.6f64..0.6, dy in -0.3f64..0.3, dz in -0.3f64..0.3,
        ) {
            let terrain = Terrain::from_file(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../fixtures/terrains/cylinders-60deg.toml"
            ))
            .unwrap();
            let half = Vector3::new(0.15, 0.07, 0.05);
            let path: Vec<Isometry3<f64>> = (0..=12)
                .map(|i| {
                    let s = f64::from(i) / 12.0;
                    Isometry3::new(
                        Vector3::new(x0 + s * dx, y0 + s * dy, z0 + s * dz),
                        Vector3::new(0.0, 0.0, s),
                    )
                })
                .collect();
            prop_assert_eq!(
                terrain.clearance(&path, &half).unwrap(),
                brute_force(&terrain, &path, &half)
            );
        }
    }
}
