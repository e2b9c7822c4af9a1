//! Connected slopes (paper §8.1, Table 1): a run of planar pieces, each with an inclination and
//! a length, extruded sideways.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use parry3d_f64::math::Pose;

use crate::error::{TerrainError, finite, invalid, positive};
use crate::mesh::TriangleSoup;
use crate::surface::{Bodies, OnBodies};

/// Depth of each piece's solid below the run's lowest point, metres (only matters for
/// clearance queries and drawings).
const BASE_DEPTH: f64 = 0.05;

/// One planar piece of a slope run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlopePiece {
    /// Inclination in radians, positive uphill along the walking direction; `|θ| < 90°`.
    pub inclination: f64,
    /// Length of the piece measured along its surface in the walking direction (the paper's
    /// "slope length"), metres; its horizontal run is `length · cos θ`.
    pub length: f64,
}

impl SlopePiece {
    /// A piece from an inclination in degrees and a length in metres (not yet checked: the
    /// run checks its pieces).
    pub fn degrees(inclination_deg: f64, length: f64) -> Self {
        Self {
            inclination: inclination_deg.to_radians(),
            length,
        }
    }
}

/// A run of connected slopes: pieces laid one after another along the walking direction,
/// starting at `start` and heading `heading` (radians from world x), each extruded `width`
/// metres sideways (centred on the walking line).
///
/// The run's own frame has its origin at `start`, x along the walking direction, z up. Body
/// `i` of a [`SurfaceHit`](crate::SurfaceHit) is piece `i`.
///
/// ```
/// use nalgebra::Vector3;
/// use wrenchwalk_terrain::{SlopePiece, SlopeRun, Surface};
/// let run = SlopeRun::new(
///     Vector3::zeros(), 0.0, 1.0,
///     vec![SlopePiece::degrees(0.0, 0.5), SlopePiece::degrees(20.0, 0.35)],
/// )?;
/// let z = run.height_at(0.6, 0.0).unwrap();
/// assert!((z - 0.1 * 20f64.to_radians().tan()).abs() < 1e-12);
/// # Ok::<(), wrenchwalk_terrain::TerrainError>(())
/// ```
#[derive(Debug, Clone)]
pub struct SlopeRun {
    start: Vector3<f64>,
    heading: f64,
    width: f64,
    pieces: Vec<SlopePiece>,
    profile: Vec<[f64; 2]>,
    pose: Isometry3<f64>,
    range: (f64, f64),
    bodies: Bodies,
}

impl SlopeRun {
    /// Builds a run. Errors on no pieces, a non-positive length or width, an inclination not
    /// strictly between −90° and 90°, or non-finite values.
    pub fn new(
        start: Vector3<f64>,
        heading: f64,
        width: f64,
        pieces: Vec<SlopePiece>,
    ) -> Result<Self, TerrainError> {
        for (k, c) in start.iter().enumerate() {
            finite(*c, format!("slope run start[{k}]"))?;
        }
        finite(heading, "slope run heading")?;
        positive(width, "slope run width")?;
        if pieces.is_empty() {
            return Err(invalid("slope run", "has no pieces"));
        }
        let mut profile = vec![[0.0, 0.0]];
        for (i, p) in pieces.iter().enumerate() {
            positive(p.length, format!("slope piece {i} length"))?;
            let t = finite(p.inclination, format!("slope piece {i} inclination"))?;
            if t.abs() >= 0.5 * std::f64::consts::PI - 1e-9 {
                return Err(invalid(
                    format!("slope piece {i} inclination"),
                    format!(
                        "must lie strictly between -90° and 90°, got {:.3}°",
                        t.to_degrees()
                    ),
                ));
            }
            let [x, z] = profile[profile.len() - 1];
            profile.push([x + p.length * t.cos(), z + p.length * t.sin()]);
        }
        let pose = Isometry3::from_parts(
            Translation3::from(start),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), heading),
        );
        let lo = profile.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
        let hi = profile
            .iter()
            .map(|p| p[1])
            .fold(f64::NEG_INFINITY, f64::max);
        let base = lo - BASE_DEPTH;
        let mut parts = Vec::with_capacity(pieces.len());
        for i in 0..pieces.len() {
            let soup = prism(profile[i], profile[i + 1], width, base);
            parts.push((Pose::IDENTITY, soup.to_shape(&format!("slope piece {i}"))?));
        }
        Ok(Self {
            start,
            heading,
            width,
            pieces,
            profile,
            pose,
            range: (start.z + base, start.z + hi),
            bodies: Bodies::new(parts),
        })
    }

    /// Where the run begins (the walking line's first point, on the surface).
    pub fn start(&self) -> Vector3<f64> {
        self.start
    }

    /// Walking direction, radians from world x.
    pub fn heading(&self) -> f64 {
        self.heading
    }

    /// Sideways extent, metres (the run spans `±width/2` about the walking line).
    pub fn width(&self) -> f64 {
        self.width
    }

    /// The pieces, in walking order.
    pub fn pieces(&self) -> &[SlopePiece] {
        &self.pieces
    }

    /// The crease line's profile in the run's frame: `[distance along the walking direction,
    /// height above start]` at the start, after each piece, and at the end (`pieces + 1`
    /// points).
    pub fn profile(&self) -> &[[f64; 2]] {
        &self.profile
    }

    /// The run's surface and sides as triangles in the world frame.
    pub fn soup(&self) -> TriangleSoup {
        TriangleSoup::concat(self.piece_soups())
    }

    /// Each piece's closed prism (top along the surface, sides down to the run's base), world
    /// frame.
    pub(crate) fn piece_soups(&self) -> impl Iterator<Item = TriangleSoup> + '_ {
        let base = self.range.0 - self.start.z;
        (0..self.pieces.len()).map(move |i| {
            let mut soup = prism(self.profile[i], self.profile[i + 1], self.width, base);
            for v in &mut soup.vertices {
                *v = self.pose.transform_point(&Point3::from(*v)).coords;
            }
            soup
        })
    }

    /// Only the top surface (two triangles per piece) in the world frame: what a user's mesh
    /// of the same terrain would contain.
    pub fn top_soup(&self) -> TriangleSoup {
        let h = 0.5 * self.width;
        let mut soup = TriangleSoup::default();
        for [x, z] in &self.profile {
            soup.vertices.push(Vector3::new(*x, h, *z));
            soup.vertices.push(Vector3::new(*x, -h, *z));
        }
        for i in 0..self.pieces.len() as u32 {
            let (l0, r0, l1, r1) = (2 * i, 2 * i + 1, 2 * i + 2, 2 * i + 3);
            soup.triangles.push([l0, r0, r1]);
            soup.triangles.push([l0, r1, l1]);
        }
        for v in &mut soup.vertices {
            *v = self.pose.transform_point(&Point3::from(*v)).coords;
        }
        soup
    }
}

/// A closed prism in the run's frame: the top quad from `a` to `b` (profile points), vertical
/// sides down to z = `base`, spanning `±width/2` in y.
fn prism(a: [f64; 2], b: [f64; 2], width: f64, base: f64) -> TriangleSoup {
    let h = 0.5 * width;
    let vertices = vec![
        Vector3::new(a[0], h, a[1]),  // 0 top left start
        Vector3::new(a[0], -h, a[1]), // 1 top right start
        Vector3::new(b[0], -h, b[1]), // 2 top right end
        Vector3::new(b[0], h, b[1]),  // 3 top left end
        Vector3::new(a[0], h, base),  // 4 bottom left start
        Vector3::new(a[0], -h, base), // 5 bottom right start
        Vector3::new(b[0], -h, base), // 6 bottom right end
        Vector3::new(b[0], h, base),  // 7 bottom left end
    ];
    let triangles = vec![
        [0, 1, 2],
        [0, 2, 3], // top (normal up)
        [4, 6, 5],
        [4, 7, 6], // bottom
        [1, 5, 6],
        [1, 6, 2], // right side (y = -h)
        [0, 3, 7],
        [0, 7, 4], // left side (y = +h)
        [0, 4, 5],
        [0, 5, 1], // start end
        [3, 2, 6],
        [3, 6, 7], // finish end
    ];
    TriangleSoup {
        vertices,
        triangles,
    }
}

impl OnBodies for SlopeRun {
    fn bodies(&self) -> &Bodies {
        &self.bodies
    }

    fn frame(&self) -> Isometry3<f64> {
        self.pose
    }

    fn z_range(&self) -> (f64, f64) {
        self.range
    }
}
