//! Flat horizontal ground: a parry half-space.

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::SharedShape;

use crate::error::{TerrainError, finite};
use crate::surface::{Bodies, Surface, SurfaceHit};

/// Level ground at height `z = height`, infinite in x and y.
///
/// ```
/// use wrenchwalk_terrain::{Flat, Surface};
/// let ground = Flat::new(0.1)?;
/// assert!((ground.height_at(3.0, -2.0).unwrap() - 0.1).abs() < 1e-12);
/// assert_eq!(ground.normal_at(0.0, 0.0), Some(nalgebra::Vector3::z()));
/// # Ok::<(), wrenchwalk_terrain::TerrainError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Flat {
    height: f64,
    bodies: Bodies,
}

impl Flat {
    /// Ground at `height` metres; the height must be finite.
    pub fn new(height: f64) -> Result<Self, TerrainError> {
        finite(height, "flat ground height")?;
        let bodies = Bodies::new(vec![(
            Pose::translation(0.0, 0.0, height),
            SharedShape::halfspace(Vector::Z),
        )]);
        Ok(Self { height, bodies })
    }

    /// The ground's height, metres.
    pub fn height(&self) -> f64 {
        self.height
    }

    pub(crate) fn bodies(&self) -> &Bodies {
        &self.bodies
    }
}

impl Surface for Flat {
    fn pose(&self) -> Isometry3<f64> {
        Isometry3::identity()
    }

    fn cast_local_ray(
        &self,
        origin: &Point3<f64>,
        dir: &Vector3<f64>,
        max_distance: f64,
    ) -> Option<SurfaceHit> {
        self.bodies.cast(origin, dir, max_distance)
    }

    fn height_range(&self) -> (f64, f64) {
        (self.height, self.height)
    }
}
