//! Terrain surfaces for walking robots, built on parry, and footholds on them.
//!
//! A [`Terrain`] is flat ground, a run of connected slopes (the paper's Table 1), sloped-top
//! cylinders placed along an arc (Table 2), a height field, or a triangle mesh loaded from an
//! OBJ or STL file. Every terrain answers one local-frame ray query ([`Surface`]), from which
//! heights and normals under a point follow. A [`Foothold`] `(x, y, yaw)` and a sole size give
//! the sole's pose on the surface and its four corner contacts ([`place`]); a foot that would
//! straddle an edge, overhang, or stand on a surface steeper than a limit is an error naming the
//! foothold, never a silent tilt. [`Terrain::clearance`] tests a swing-foot box along a path.
//!
//! Public types are nalgebra's (`f64`, SI units, world z up); parry's glam types stay inside.
//! Terrain files are TOML ([`Terrain::from_file`]), read from disk or from any other
//! [`FileSource`] ([`Terrain::from_source`]); errors name the file, line and field
//! ([`FileError`]).
//!
//! ```
//! use nalgebra::Vector3;
//! use wrenchwalk_cone::FlatSole;
//! use wrenchwalk_terrain::{Foothold, FootholdLimits, SlopePiece, SlopeRun, Surface, Terrain, place};
//!
//! // Flat approach, then a 20° slope 0.35 m long (the first piece of the paper's slope set 1).
//! let run = SlopeRun::new(Vector3::zeros(), 0.0, 1.0, vec![
//!     SlopePiece::degrees(0.0, 0.6),
//!     SlopePiece::degrees(20.0, 0.35),
//! ])?;
//! let terrain = Terrain::Slopes(run);
//! let sole = FlatSole::new(0.31, 0.14)?;
//! let limits = FootholdLimits::default();
//!
//! // A foot in the middle of the slope rests on it, tilted 20°.
//! let mid = 0.6 + 0.175 * 20f64.to_radians().cos();
//! let on_slope = place(&terrain, &Foothold::new(mid, 0.1, 0.0), &sole, &limits)?;
//! assert!((on_slope.slope.to_degrees() - 20.0).abs() < 1e-9);
//! for c in on_slope.contacts(0.5)? {
//!     assert!((c.position().z - terrain.height_at(c.position().x, c.position().y).unwrap()).abs() < 1e-9);
//! }
//!
//! // A foot across the crease at x = 0.6 is refused, and the error says which foothold.
//! let err = place(&terrain, &Foothold::new(0.6, 0.1, 0.0), &sole, &limits).unwrap_err();
//! assert!(err.to_string().contains("x = 0.600 m"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod bounds;
mod clearance;
mod convert;
mod cylinders;
mod error;
mod flat;
mod foothold;
mod heightfield;
mod io;
mod mesh;
mod meshfile;
mod slopes;
mod solids;
mod source;
mod surface;
mod terrain;
mod toml_location;

pub use clearance::Clearance;
pub use cylinders::{Arc, ArcCylinder, CylinderField, Facing, RIM_SIDES, Side, SlopedCylinder};
pub use error::TerrainError;
pub use flat::Flat;
pub use foothold::{Foothold, FootholdLimits, Placement, place, place_named, sole_pose};
pub use heightfield::HeightGrid;
pub use io::{load_mesh, load_mesh_from};
pub use mesh::{MeshTerrain, TriangleSoup};
pub use meshfile::{read_obj, read_stl, write_obj};
pub use slopes::{SlopePiece, SlopeRun};
pub use solids::{HEIGHT_FIELD_BASE_DEPTH, Solid};
pub use source::{
    FileError, FileSource, FileSystem, InMemory, ReadError, TomlText, read_text, resolve,
};
pub use surface::{LocalRay, Surface, SurfaceHit};
pub use terrain::Terrain;
