//! Flat horizontal ground: a parry half-space.

use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::SharedShape;

use crate::error::{TerrainError, finite};
use crate::surface::{Bodies, OnBodies};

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
}

impl OnBodies for Flat {
    fn bodies(&self) -> &Bodies {
        &self.bodies
    }

    fn z_range(&self) -> (f64, f64) {
        (self.height, self.height)
    }
}
