//! The bounds on the counts and grid sizes a terrain file gives: every one multiplies the
//! work of building the terrain and of each foothold and swing query on it. Beyond them a
//! terrain file is refused with an error naming the file, the field and its line (the table in
//! `docs/scenarios.md` lists them).

/// Most pieces of a `[slopes]` run: Table 1 has six; each is a solid that every query visits.
pub const MAX_SLOPE_PIECES: usize = 1000;
/// Most cylinders of a `[cylinders]` field: Table 2 has twelve; each is a solid of
/// [`crate::RIM_SIDES`] sides.
pub const MAX_CYLINDERS: usize = 1000;
/// Most nodes of a `[heightfield]` grid (`nx · ny`): two triangles each, ~100 MB of mesh at
/// the bound.
pub const MAX_HEIGHTFIELD_NODES: usize = 1_000_000;
/// Finest `[heightfield]` spacing, m: footholds are checked on a 1 cm grid of the sole, so a
/// finer grid only multiplies triangles.
pub const MIN_HEIGHTFIELD_SPACING: f64 = 1e-3;
/// Most triangles of a `[mesh]` file: the collision structure holds them all.
pub const MAX_MESH_TRIANGLES: usize = 2_000_000;
