//! Height-field terrains: heights on a regular grid in x and y, on parry's `HeightField`.
//!
//! parry's height field is y-up (rows along its local z, columns along local x, column-major
//! storage); this module rotates it into the z-up world and keeps that detail inside.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector2, Vector3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::{HeightField, SharedShape, TriMesh};
use parry3d_f64::utils::Array2;

use crate::convert::from_glam;
use crate::error::{TerrainError, finite, invalid, positive};
use crate::surface::{Bodies, LocalRay, Surface, SurfaceHit};

/// Heights `z[iy][ix]` at grid nodes `(origin.x + ix·spacing.x, origin.y + iy·spacing.y)`;
/// between nodes the surface is two triangles per cell.
///
/// ```
/// use nalgebra::Vector2;
/// use wrenchwalk_terrain::{HeightGrid, Surface};
/// // A plane z = 0.1 x on [0, 2] x [0, 1], 3 x 2 nodes.
/// let grid = HeightGrid::new(
///     Vector2::new(0.0, 0.0), Vector2::new(1.0, 1.0), 3, 2,
///     vec![0.0, 0.1, 0.2, 0.0, 0.1, 0.2],
/// )?;
/// assert!((grid.height_at(1.5, 0.5).unwrap() - 0.15).abs() < 1e-12);
/// assert_eq!(grid.height_at(2.5, 0.5), None);
/// # Ok::<(), wrenchwalk_terrain::TerrainError>(())
/// ```
#[derive(Debug, Clone)]
pub struct HeightGrid {
    origin: Vector2<f64>,
    spacing: Vector2<f64>,
    nx: usize,
    ny: usize,
    heights: Vec<f64>,
    pose: Isometry3<f64>,
    range: (f64, f64),
    bodies: Bodies,
    /// The same triangles as a `TriMesh`: parry answers distance and shape-cast queries
    /// between a box and a triangle mesh, not a height field.
    collision: Bodies,
}

/// Two grids are equal when their nodes and heights are: the rest (pose, range, shapes) follows
/// from those.
impl PartialEq for HeightGrid {
    fn eq(&self, other: &Self) -> bool {
        (self.origin, self.spacing, self.nx, self.ny)
            == (other.origin, other.spacing, other.nx, other.ny)
            && self.heights == other.heights
    }
}

impl HeightGrid {
    /// A grid of `nx × ny` nodes (both at least 2), `heights` row by row (`iy` major: the first
    /// `nx` values are the row at `y = origin.y`).
    pub fn new(
        origin: Vector2<f64>,
        spacing: Vector2<f64>,
        nx: usize,
        ny: usize,
        heights: Vec<f64>,
    ) -> Result<Self, TerrainError> {
        finite(origin.x, "height field origin x")?;
        finite(origin.y, "height field origin y")?;
        positive(spacing.x, "height field spacing x")?;
        positive(spacing.y, "height field spacing y")?;
        if nx < 2 || ny < 2 {
            return Err(invalid(
                "height field size",
                format!("needs at least 2 x 2 nodes, got {nx} x {ny}"),
            ));
        }
        let expected = nx
            .checked_mul(ny)
            .ok_or_else(|| invalid("height field size", "too large"))?;
        if heights.len() != expected {
            return Err(invalid(
                "height field heights",
                format!(
                    "expected {nx} x {ny} = {expected} values, got {}",
                    heights.len()
                ),
            ));
        }
        if let Some(k) = heights.iter().position(|h| !h.is_finite()) {
            return Err(invalid(
                "height field heights",
                format!("value {k} (ix = {}, iy = {}) is not finite", k % nx, k / nx),
            ));
        }
        let size = Vector2::new(spacing.x * (nx - 1) as f64, spacing.y * (ny - 1) as f64);
        if !(size.x.is_finite() && size.y.is_finite()) {
            return Err(invalid("height field size", "extent is not finite"));
        }
        // parry: row i along local z, column j along local x, column-major. Rotating +90°
        // about x maps local (x, y, z) to world (x, -z, y): local y (height) becomes world z
        // and row i lands at world y = origin.y + (ny - 1 - i)·spacing.y.
        let mut data = Vec::with_capacity(expected);
        for j in 0..nx {
            for i in 0..ny {
                data.push(heights[(ny - 1 - i) * nx + j]);
            }
        }
        let field = HeightField::new(Array2::new(ny, nx, data), Vector::new(size.x, 1.0, size.y));
        let mut vertices = Vec::with_capacity(6 * (nx - 1) * (ny - 1));
        for t in field.triangles() {
            vertices.extend([t.a, t.b, t.c]);
        }
        let triangles = (0..vertices.len() as u32 / 3)
            .map(|k| [3 * k, 3 * k + 1, 3 * k + 2])
            .collect();
        let mesh =
            TriMesh::new(vertices, triangles).map_err(|source| TerrainError::MeshRejected {
                what: "height field".to_string(),
                source,
            })?;
        let pose = Isometry3::from_parts(
            Translation3::new(origin.x + 0.5 * size.x, origin.y + 0.5 * size.y, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.5 * std::f64::consts::PI),
        );
        let lo = heights.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = heights.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Ok(Self {
            origin,
            spacing,
            nx,
            ny,
            heights,
            pose,
            range: (lo, hi),
            bodies: Bodies::new(vec![(Pose::IDENTITY, SharedShape::new(field))]),
            collision: Bodies::new(vec![(Pose::IDENTITY, SharedShape::new(mesh))]),
        })
    }

    /// Samples `height(x, y)` on a grid: a convenient way to turn any terrain (or formula)
    /// into a height field. Errors where `height` returns `None` or a non-finite value.
    pub fn sample(
        origin: Vector2<f64>,
        spacing: Vector2<f64>,
        nx: usize,
        ny: usize,
        mut height: impl FnMut(f64, f64) -> Option<f64>,
    ) -> Result<Self, TerrainError> {
        let mut heights = Vec::with_capacity(nx.saturating_mul(ny).min(1 << 24));
        for iy in 0..ny {
            for ix in 0..nx {
                let (x, y) = (
                    origin.x + ix as f64 * spacing.x,
                    origin.y + iy as f64 * spacing.y,
                );
                let h = height(x, y).ok_or_else(|| {
                    invalid(
                        "height field sample",
                        format!("no height at ({x:.4}, {y:.4})"),
                    )
                })?;
                heights.push(h);
            }
        }
        Self::new(origin, spacing, nx, ny, heights)
    }

    /// The first node's position.
    pub fn origin(&self) -> Vector2<f64> {
        self.origin
    }

    /// Node spacing in x and y.
    pub fn spacing(&self) -> Vector2<f64> {
        self.spacing
    }

    /// Nodes along x and y.
    pub fn size(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// Heights, row by row (`iy` major).
    pub fn heights(&self) -> &[f64] {
        &self.heights
    }

    pub(crate) fn collision_bodies(&self) -> &Bodies {
        &self.collision
    }
}

impl Surface for HeightGrid {
    fn pose(&self) -> Isometry3<f64> {
        self.pose
    }

    fn cast_local_ray(&self, ray: &LocalRay) -> Option<SurfaceHit> {
        // parry's height-field ray cast misses rays that run exactly along a grid line (about
        // 1 % of vertical rays on a sampled grid hit a column), and its triangle-mesh ray cast
        // misses a few exactly on a triangle's edge; the two miss on different sets, so take
        // the nearer of both answers.
        match (self.bodies.cast(ray), self.collision.cast(ray)) {
            (Some(a), Some(b)) => Some(if b.distance < a.distance { b } else { a }),
            (a, b) => a.or(b),
        }
    }

    fn height_range(&self) -> (f64, f64) {
        self.range
    }

    /// The grid's own triangle under `(x, y)`, found by its cell and interpolated: exact on
    /// grid lines and diagonals, where ray casts can slip between two triangles.
    fn surface_at(&self, x: f64, y: f64) -> Option<SurfaceHit> {
        if !(x.is_finite() && y.is_finite()) {
            return None;
        }
        let field = self.bodies.parts.first()?.1.as_heightfield()?;
        // Local frame: the grid in x–z, heights along y.
        let local = self.pose.inverse_transform_point(&Point3::new(x, y, 0.0));
        let (i, j) = field.cell_at_point(Vector::new(local.x, 0.0, local.z))?;
        let (first, second) = field.triangles_at(i, j);
        for t in [first, second].into_iter().flatten() {
            let (a, b, c) = (from_glam(t.a), from_glam(t.b), from_glam(t.c));
            // Barycentric coordinates of (x, z) in the triangle's projection on the grid.
            let det = (b.x - a.x) * (c.z - a.z) - (c.x - a.x) * (b.z - a.z);
            if det.abs() < f64::EPSILON {
                continue;
            }
            let u = ((local.x - a.x) * (c.z - a.z) - (c.x - a.x) * (local.z - a.z)) / det;
            let v = ((b.x - a.x) * (local.z - a.z) - (local.x - a.x) * (b.z - a.z)) / det;
            const ON_EDGE: f64 = -1e-9;
            if u < ON_EDGE || v < ON_EDGE || 1.0 - u - v < ON_EDGE {
                continue;
            }
            let height = a.y + u * (b.y - a.y) + v * (c.y - a.y);
            let mut normal = (b - a).cross(&(c - a)).normalize();
            if normal.y < 0.0 {
                normal = -normal;
            }
            let point = self
                .pose
                .transform_point(&Point3::new(local.x, height, local.z))
                .coords;
            // As for the default: a ray cast down from above the highest point.
            let top = self.range.1 + 1.0;
            return Some(SurfaceHit {
                point,
                normal: self.pose.transform_vector(&normal),
                distance: top - point.z,
                body: 0,
            });
        }
        None
    }
}
