//! A terrain as simple solids, world frame: what a physics engine or a scene format needs.
//!
//! Simulators and scene formats (rapier, MuJoCo) collide best with planes, convex pieces and
//! height fields, and MuJoCo takes a mesh geom's convex hull; so every built-in terrain is
//! described by the convex pieces it is made of, not by its surface triangles. Only a user's
//! mesh, which has no known decomposition, stays a surface.

use nalgebra::Vector3;

use crate::heightfield::HeightGrid;

use crate::mesh::TriangleSoup;
use crate::surface::Surface;
use crate::terrain::Terrain;

/// How far below its lowest node a height field's solid is taken to reach, metres.
pub const HEIGHT_FIELD_BASE_DEPTH: f64 = 0.05;

/// One solid piece of a terrain, world frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Solid {
    /// Everything below the plane `z = height`.
    Ground {
        /// Height of the plane, metres.
        height: f64,
    },
    /// A convex polyhedron: the convex hull of its vertices (a slope piece, a sloped-top
    /// cylinder with its rim as a polygon of [`crate::RIM_SIDES`] sides).
    Convex {
        /// What the piece is (`"slope piece 2"`, `"cylinder 5"`), for names in scene files.
        name: String,
        /// The vertices, metres; every one is a vertex of the hull.
        vertices: Vec<Vector3<f64>>,
    },
    /// A height field over a regular grid, solid from its surface down to `base`.
    HeightField {
        /// The grid (its nodes, spacing and heights).
        grid: HeightGrid,
        /// Bottom of the solid, metres.
        base: f64,
    },
    /// A triangle surface with no known convex decomposition (a user's mesh).
    Surface {
        /// The triangles.
        soup: TriangleSoup,
    },
}

impl Terrain {
    /// The terrain as solids, world frame, in a fixed order (pieces in the order the terrain
    /// lists them, the ground last).
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use wrenchwalk_terrain::{Solid, SlopePiece, SlopeRun, Terrain};
    /// let run = SlopeRun::new(Vector3::zeros(), 0.0, 1.0, vec![
    ///     SlopePiece::degrees(0.0, 0.6),
    ///     SlopePiece::degrees(20.0, 0.35),
    /// ])?;
    /// let solids = Terrain::Slopes(run).solids();
    /// assert_eq!(solids.len(), 2);
    /// assert!(matches!(&solids[1], Solid::Convex { vertices, .. } if vertices.len() == 8));
    /// # Ok::<(), wrenchwalk_terrain::TerrainError>(())
    /// ```
    pub fn solids(&self) -> Vec<Solid> {
        let convex = |kind: &str| {
            let kind = kind.to_string();
            move |(i, soup): (usize, TriangleSoup)| Solid::Convex {
                name: format!("{kind} {i}"),
                vertices: soup.vertices,
            }
        };
        match self {
            Terrain::Flat(f) => vec![Solid::Ground { height: f.height() }],
            Terrain::Slopes(run) => run
                .piece_soups()
                .enumerate()
                .map(convex("slope piece"))
                .collect(),
            Terrain::Cylinders(field) => {
                let mut solids: Vec<Solid> = field
                    .piece_soups()
                    .map(|soup| {
                        // A cylinder's soup ends with its top and bottom centres, which are
                        // inside the hull (on its faces): keep only the rim vertices.
                        let rim = soup.vertices.len() - 2;
                        TriangleSoup {
                            vertices: soup.vertices[..rim].to_vec(),
                            triangles: Vec::new(),
                        }
                    })
                    .enumerate()
                    .map(convex("cylinder"))
                    .collect();
                if let Some(height) = field.ground() {
                    solids.push(Solid::Ground { height });
                }
                solids
            }
            Terrain::HeightField(grid) => vec![Solid::HeightField {
                grid: grid.clone(),
                base: grid.height_range().0 - HEIGHT_FIELD_BASE_DEPTH,
            }],
            Terrain::Mesh(mesh) => vec![Solid::Surface {
                soup: mesh.soup().clone(),
            }],
        }
    }
}
