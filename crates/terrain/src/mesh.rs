//! Triangle-mesh terrains: a user's surface as a parry `TriMesh` (from OBJ or STL, see
//! [`crate::io`]), and the validated triangle soups the built-in terrains are made of.

use nalgebra::Vector3;
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::{SharedShape, TriMesh};

use crate::convert::to_glam;
use crate::error::{TerrainError, invalid};
use crate::surface::{Bodies, OnBodies};

/// Vertices and triangles (indices into the vertices), world frame, z up.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleSoup {
    /// Vertex positions, metres.
    pub vertices: Vec<Vector3<f64>>,
    /// Triangles as three vertex indices, counter-clockwise seen from outside.
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleSoup {
    /// Appends another soup, re-indexing its triangles.
    pub fn append(&mut self, other: &TriangleSoup) {
        let base = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + base)));
    }

    /// The soups one after another, as [`TriangleSoup::append`] joins two.
    pub fn concat(soups: impl IntoIterator<Item = TriangleSoup>) -> Self {
        let mut all = TriangleSoup::default();
        for piece in soups {
            all.append(&piece);
        }
        all
    }

    /// Lowest and highest vertex z; `None` when empty.
    pub fn height_range(&self) -> Option<(f64, f64)> {
        let mut it = self.vertices.iter().map(|v| v.z);
        let first = it.next()?;
        Some(it.fold((first, first), |(lo, hi), z| (lo.min(z), hi.max(z))))
    }

    /// Checks the soup: at least one triangle, finite vertices, indices in range, no triangle
    /// repeating a vertex, and at least one triangle of non-zero area.
    pub fn validate(&self, what: &str) -> Result<(), TerrainError> {
        if self.triangles.is_empty() {
            return Err(invalid(what, "has no triangles"));
        }
        if let Some(i) = self
            .vertices
            .iter()
            .position(|v| !v.iter().all(|c| c.is_finite()))
        {
            return Err(invalid(what, format!("vertex {i} is not finite")));
        }
        let n = self.vertices.len();
        let mut any_area = false;
        for (k, t) in self.triangles.iter().enumerate() {
            if t.iter().any(|&i| i as usize >= n) {
                return Err(invalid(
                    what,
                    format!("triangle {k} refers to a vertex beyond the {n} given"),
                ));
            }
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                return Err(invalid(what, format!("triangle {k} repeats a vertex")));
            }
            let [a, b, c] = t.map(|i| self.vertices[i as usize]);
            if (b - a).cross(&(c - a)).norm() > 0.0 {
                any_area = true;
            }
        }
        if !any_area {
            return Err(invalid(what, "every triangle has zero area"));
        }
        Ok(())
    }

    /// The soup as a parry triangle mesh (validated first).
    pub(crate) fn to_shape(&self, what: &str) -> Result<SharedShape, TerrainError> {
        self.validate(what)?;
        let vertices: Vec<Vector> = self.vertices.iter().map(to_glam).collect();
        TriMesh::new(vertices, self.triangles.clone())
            .map(SharedShape::new)
            .map_err(|source| TerrainError::MeshRejected {
                what: what.to_string(),
                source,
            })
    }
}

/// A terrain given as a triangle mesh in the world frame (z up).
///
/// ```
/// use nalgebra::Vector3;
/// use wrenchwalk_terrain::{MeshTerrain, Surface, TriangleSoup};
/// // A 2 m square at z = 0.3, as two triangles.
/// let soup = TriangleSoup {
///     vertices: vec![
///         Vector3::new(-1.0, -1.0, 0.3), Vector3::new(1.0, -1.0, 0.3),
///         Vector3::new(1.0, 1.0, 0.3), Vector3::new(-1.0, 1.0, 0.3),
///     ],
///     triangles: vec![[0, 1, 2], [0, 2, 3]],
/// };
/// let mesh = MeshTerrain::new(soup)?;
/// assert!((mesh.height_at(0.2, 0.4).unwrap() - 0.3).abs() < 1e-12);
/// assert_eq!(mesh.height_at(2.0, 0.0), None);
/// # Ok::<(), wrenchwalk_terrain::TerrainError>(())
/// ```
#[derive(Debug, Clone)]
pub struct MeshTerrain {
    soup: TriangleSoup,
    range: (f64, f64),
    bodies: Bodies,
}

impl MeshTerrain {
    /// A terrain from a triangle soup; errors on an invalid soup (see
    /// [`TriangleSoup::validate`]).
    pub fn new(soup: TriangleSoup) -> Result<Self, TerrainError> {
        let shape = soup.to_shape("mesh")?;
        let range = soup.height_range().unwrap_or((0.0, 0.0));
        Ok(Self {
            soup,
            range,
            bodies: Bodies::new(vec![(Pose::IDENTITY, shape)]),
        })
    }

    /// The triangles.
    pub fn soup(&self) -> &TriangleSoup {
        &self.soup
    }
}

impl OnBodies for MeshTerrain {
    fn bodies(&self) -> &Bodies {
        &self.bodies
    }

    fn z_range(&self) -> (f64, f64) {
        self.range
    }
}
