//! The closed set of terrains, as one enum (static dispatch over the built-in surfaces).

use nalgebra::Isometry3;

use crate::cylinders::CylinderField;
use crate::flat::Flat;
use crate::heightfield::HeightGrid;
use crate::mesh::MeshTerrain;
use crate::slopes::SlopeRun;
use crate::surface::{Bodies, LocalRay, OnBodies, Surface, SurfaceHit};

/// Any terrain this crate knows: what a terrain file loads into.
///
/// ```
/// use wrenchwalk_terrain::{Flat, Surface, Terrain};
/// let t = Terrain::Flat(Flat::new(0.0)?);
/// assert!(t.height_at(1.0, 2.0).unwrap().abs() < 1e-12);
/// # Ok::<(), wrenchwalk_terrain::TerrainError>(())
/// ```
#[derive(Debug, Clone)]
pub enum Terrain {
    /// Level ground.
    Flat(Flat),
    /// Connected slopes (Table 1).
    Slopes(SlopeRun),
    /// Sloped-top cylinders on the ground (Table 2).
    Cylinders(CylinderField),
    /// A height field.
    HeightField(HeightGrid),
    /// A triangle mesh.
    Mesh(MeshTerrain),
}

impl Terrain {
    /// A short name of the kind of terrain (`"flat"`, `"slopes"`, `"cylinders"`,
    /// `"heightfield"`, `"mesh"`), as in terrain files.
    pub fn kind(&self) -> &'static str {
        match self {
            Terrain::Flat(_) => "flat",
            Terrain::Slopes(_) => "slopes",
            Terrain::Cylinders(_) => "cylinders",
            Terrain::HeightField(_) => "heightfield",
            Terrain::Mesh(_) => "mesh",
        }
    }

    /// The parry bodies for collision queries, in the terrain's own frame, with that frame's
    /// pose.
    pub(crate) fn collision_bodies(&self) -> (Isometry3<f64>, &Bodies) {
        let b = match self {
            Terrain::Flat(t) => t.bodies(),
            Terrain::Slopes(t) => t.bodies(),
            Terrain::Cylinders(t) => t.bodies(),
            Terrain::HeightField(t) => t.collision_bodies(),
            Terrain::Mesh(t) => t.bodies(),
        };
        (self.pose(), b)
    }
}

macro_rules! dispatch {
    ($self:ident, $t:ident => $e:expr) => {
        match $self {
            Terrain::Flat($t) => $e,
            Terrain::Slopes($t) => $e,
            Terrain::Cylinders($t) => $e,
            Terrain::HeightField($t) => $e,
            Terrain::Mesh($t) => $e,
        }
    };
}

impl Surface for Terrain {
    fn pose(&self) -> Isometry3<f64> {
        dispatch!(self, t => t.pose())
    }

    fn cast_local_ray(&self, ray: &LocalRay) -> Option<SurfaceHit> {
        dispatch!(self, t => t.cast_local_ray(ray))
    }

    fn height_range(&self) -> (f64, f64) {
        dispatch!(self, t => t.height_range())
    }
}
