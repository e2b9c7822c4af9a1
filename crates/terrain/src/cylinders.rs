//! Cylinders with sloped tops (paper §8.1, Table 2), standing on the ground, optionally placed
//! along a circular arc.

use nalgebra::{Vector2, Vector3};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::shape::SharedShape;

use crate::error::{TerrainError, finite, invalid, positive};
use crate::mesh::TriangleSoup;
use crate::surface::{Bodies, OnBodies};

/// Sides of the polygon that stands for each cylinder's circle. The polygon is inscribed: every
/// point within `radius · cos(π / RIM_SIDES)` of the axis is on the top.
pub const RIM_SIDES: usize = 64;

/// Depth below the lowest rim point of a cylinder's solid when there is no ground, metres.
const BASE_DEPTH: f64 = 0.05;

/// A vertical cylinder whose top is a plane through `(center, central_height)`, inclined by
/// `inclination` and facing the horizontal direction `facing` (radians from world x): the top's
/// normal leans toward that direction, so the top descends that way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlopedCylinder {
    /// Axis position `(x, y)`, metres.
    pub center: Vector2<f64>,
    /// Radius, metres.
    pub radius: f64,
    /// Height of the top where the axis meets it, metres.
    pub central_height: f64,
    /// Inclination of the top, radians, in `[0, 90°)`.
    pub inclination: f64,
    /// Direction the top faces, radians from world x.
    pub facing: f64,
}

impl SlopedCylinder {
    /// Unit normal of the top plane.
    pub fn top_normal(&self) -> Vector3<f64> {
        let (s, c) = self.inclination.sin_cos();
        Vector3::new(s * self.facing.cos(), s * self.facing.sin(), c)
    }

    /// Height of the top plane above `(x, y)` (whether or not the point is over the cylinder).
    pub fn top_height(&self, x: f64, y: f64) -> f64 {
        let f = Vector2::new(self.facing.cos(), self.facing.sin());
        self.central_height - self.inclination.tan() * f.dot(&(Vector2::new(x, y) - self.center))
    }

    /// The lowest point of the top's rim, metres.
    pub fn lowest_rim(&self) -> f64 {
        self.central_height - self.inclination.tan() * self.radius
    }

    fn check(&self, i: usize) -> Result<(), TerrainError> {
        finite(self.center.x, format!("cylinder {i} centre x"))?;
        finite(self.center.y, format!("cylinder {i} centre y"))?;
        positive(self.radius, format!("cylinder {i} radius"))?;
        finite(self.central_height, format!("cylinder {i} central height"))?;
        finite(self.facing, format!("cylinder {i} facing"))?;
        let a = finite(self.inclination, format!("cylinder {i} inclination"))?;
        if !(0.0..0.5 * std::f64::consts::PI - 1e-9).contains(&a) {
            return Err(invalid(
                format!("cylinder {i} inclination"),
                format!("must lie in [0°, 90°), got {:.3}°", a.to_degrees()),
            ));
        }
        Ok(())
    }

    /// The closed solid from `base` up to the sloped top, as triangles (world frame).
    fn soup(&self, base: f64) -> TriangleSoup {
        let n = RIM_SIDES as u32;
        let mut vertices = Vec::with_capacity(2 * RIM_SIDES + 2);
        for k in 0..RIM_SIDES {
            let t = std::f64::consts::TAU * k as f64 / RIM_SIDES as f64;
            let p = self.center + self.radius * Vector2::new(t.cos(), t.sin());
            vertices.push(Vector3::new(p.x, p.y, self.top_height(p.x, p.y)));
        }
        for k in 0..RIM_SIDES {
            let top = vertices[k];
            vertices.push(Vector3::new(top.x, top.y, base));
        }
        let top_c = vertices.len() as u32;
        vertices.push(Vector3::new(
            self.center.x,
            self.center.y,
            self.central_height,
        ));
        let bottom_c = vertices.len() as u32;
        vertices.push(Vector3::new(self.center.x, self.center.y, base));
        let mut triangles = Vec::with_capacity(4 * RIM_SIDES);
        for k in 0..n {
            let k1 = (k + 1) % n;
            triangles.push([top_c, k, k1]);
            triangles.push([bottom_c, n + k1, n + k]);
            triangles.push([k, n + k, n + k1]);
            triangles.push([k, n + k1, k1]);
        }
        TriangleSoup {
            vertices,
            triangles,
        }
    }
}

/// Which side of the walking line a cylinder stands on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// Left of the walking direction.
    Left,
    /// Right of the walking direction.
    Right,
}

/// The direction a cylinder's sloped top faces, relative to the arc at the cylinder
/// (paper §8.1: "the (inward or outward) normal or the (forward or backward) tangent").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Facing {
    /// Toward the arc's centre.
    Inward,
    /// Away from the arc's centre.
    Outward,
    /// Along the walking direction.
    Forward,
    /// Against the walking direction.
    Backward,
}

/// A circular arc: the walking line the cylinders are placed along.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Arc {
    /// The circle's centre `(x, y)`, metres.
    pub center: Vector2<f64>,
    /// The circle's radius, metres.
    pub radius: f64,
    /// Polar angle about the centre of the arc's first point, radians.
    pub start_angle: f64,
    /// Signed sweep, radians: positive counter-clockwise (a left turn).
    pub sweep: f64,
}

impl Arc {
    /// The arc that starts at `start` heading `heading` (radians from x) and turns by `sweep`
    /// (positive: left) on a circle of `radius`.
    pub fn from_start(start: Vector2<f64>, heading: f64, radius: f64, sweep: f64) -> Self {
        let sign = if sweep >= 0.0 { 1.0 } else { -1.0 };
        // The centre lies to the left of the heading for a left turn.
        let left = Vector2::new(-heading.sin(), heading.cos());
        let center = start + sign * radius * left;
        let d = start - center;
        Self {
            center,
            radius,
            start_angle: d.y.atan2(d.x),
            sweep,
        }
    }

    fn sign(&self) -> f64 {
        if self.sweep >= 0.0 { 1.0 } else { -1.0 }
    }

    /// The unit outward normal at arc angle `a` (radians swept from the start).
    pub fn outward(&self, a: f64) -> Vector2<f64> {
        let phi = self.start_angle + self.sign() * a;
        Vector2::new(phi.cos(), phi.sin())
    }

    /// The point at arc angle `a`, shifted `lateral` metres to the left of the walking
    /// direction.
    pub fn point(&self, a: f64, lateral: f64) -> Vector2<f64> {
        let u = self.outward(a);
        self.center + (self.radius - self.sign() * lateral) * u
    }

    /// The walking direction at arc angle `a`, radians from world x.
    pub fn heading(&self, a: f64) -> f64 {
        let u = self.outward(a);
        let t = self.sign() * Vector2::new(-u.y, u.x);
        t.y.atan2(t.x)
    }

    /// The horizontal direction (radians from x) that `facing` names at arc angle `a`.
    pub fn facing_angle(&self, a: f64, facing: Facing) -> f64 {
        let u = self.outward(a);
        let h = self.heading(a);
        match facing {
            Facing::Outward => u.y.atan2(u.x),
            Facing::Inward => (-u.y).atan2(-u.x),
            Facing::Forward => h,
            Facing::Backward => h + std::f64::consts::PI,
        }
    }
}

/// A cylinder described relative to an arc, as in the paper's Table 2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcCylinder {
    /// Which side of the arc (the walking line) it stands on.
    pub side: Side,
    /// Where along the arc, radians swept from the arc's start.
    pub arc_angle: f64,
    /// Height of the top at the axis, metres.
    pub central_height: f64,
    /// Inclination of the top, radians.
    pub inclination: f64,
    /// The direction the top faces.
    pub facing: Facing,
    /// Radius, metres.
    pub radius: f64,
}

/// Sloped-top cylinders standing on optional flat ground. Bodies of a [`SurfaceHit`](crate::SurfaceHit):
/// cylinder `i` is body `i`; the ground is body `cylinders().len()`.
///
/// ```
/// use nalgebra::Vector2;
/// use wrenchwalk_terrain::{CylinderField, SlopedCylinder, Surface};
/// let c = SlopedCylinder {
///     center: Vector2::new(1.0, 0.0), radius: 0.2, central_height: 0.25,
///     inclination: 10f64.to_radians(), facing: 0.0,
/// };
/// let field = CylinderField::new(Some(0.0), vec![c])?;
/// assert!((field.height_at(1.0, 0.0).unwrap() - 0.25).abs() < 1e-12);
/// assert!((field.height_at(1.1, 0.0).unwrap() - (0.25 - 0.1 * 10f64.to_radians().tan())).abs() < 1e-12);
/// assert!(field.height_at(3.0, 0.0).unwrap().abs() < 1e-12); // the ground
/// # Ok::<(), wrenchwalk_terrain::TerrainError>(())
/// ```
#[derive(Debug, Clone)]
pub struct CylinderField {
    ground: Option<f64>,
    cylinders: Vec<SlopedCylinder>,
    arc: Option<Arc>,
    range: (f64, f64),
    bodies: Bodies,
}

impl CylinderField {
    /// Cylinders on ground at height `ground` (or floating solids when `None`). Errors on
    /// invalid cylinders or a top whose rim reaches down to the ground.
    pub fn new(ground: Option<f64>, cylinders: Vec<SlopedCylinder>) -> Result<Self, TerrainError> {
        if let Some(g) = ground {
            finite(g, "ground height")?;
        }
        if cylinders.is_empty() && ground.is_none() {
            return Err(invalid(
                "cylinder field",
                "has neither cylinders nor ground",
            ));
        }
        let mut parts = Vec::with_capacity(cylinders.len() + 1);
        let mut lo = ground.unwrap_or(f64::INFINITY);
        let mut hi = ground.unwrap_or(f64::NEG_INFINITY);
        for (i, c) in cylinders.iter().enumerate() {
            c.check(i)?;
            let rim = c.lowest_rim();
            let base = match ground {
                Some(g) if rim <= g + 1e-6 => {
                    return Err(invalid(
                        format!("cylinder {i}"),
                        format!(
                            "its top's rim reaches {rim:.4} m, not above the ground at {g:.4} m"
                        ),
                    ));
                }
                Some(g) => g,
                None => rim - BASE_DEPTH,
            };
            let soup = c.soup(base);
            if let Some((a, b)) = soup.height_range() {
                lo = lo.min(a);
                hi = hi.max(b);
            }
            parts.push((Pose::IDENTITY, soup.to_shape(&format!("cylinder {i}"))?));
        }
        if let Some(g) = ground {
            parts.push((
                Pose::translation(0.0, 0.0, g),
                SharedShape::halfspace(Vector::Z),
            ));
        }
        Ok(Self {
            ground,
            cylinders,
            arc: None,
            range: (lo, hi),
            bodies: Bodies::new(parts),
        })
    }

    /// Cylinders placed along `arc` as in the paper's Table 2: each at its arc angle, shifted
    /// `lateral_offset` metres to its side of the arc, its top facing the named direction.
    pub fn on_arc(
        arc: Arc,
        lateral_offset: f64,
        ground: Option<f64>,
        cylinders: &[ArcCylinder],
    ) -> Result<Self, TerrainError> {
        finite(arc.center.x, "arc centre x")?;
        finite(arc.center.y, "arc centre y")?;
        positive(arc.radius, "arc radius")?;
        finite(arc.start_angle, "arc start angle")?;
        finite(arc.sweep, "arc sweep")?;
        finite(lateral_offset, "cylinder lateral offset")?;
        if lateral_offset.abs() >= arc.radius {
            return Err(invalid(
                "cylinder lateral offset",
                "must be smaller than the arc radius",
            ));
        }
        let mut placed = Vec::with_capacity(cylinders.len());
        for (i, c) in cylinders.iter().enumerate() {
            finite(c.arc_angle, format!("cylinder {i} arc angle"))?;
            let lateral = match c.side {
                Side::Left => lateral_offset,
                Side::Right => -lateral_offset,
            };
            placed.push(SlopedCylinder {
                center: arc.point(c.arc_angle, lateral),
                radius: c.radius,
                central_height: c.central_height,
                inclination: c.inclination,
                facing: arc.facing_angle(c.arc_angle, c.facing),
            });
        }
        let mut field = Self::new(ground, placed)?;
        field.arc = Some(arc);
        Ok(field)
    }

    /// The ground height, if there is ground.
    pub fn ground(&self) -> Option<f64> {
        self.ground
    }

    /// The cylinders, in the order given.
    pub fn cylinders(&self) -> &[SlopedCylinder] {
        &self.cylinders
    }

    /// The arc the cylinders were placed along, if built with [`CylinderField::on_arc`].
    pub fn arc(&self) -> Option<&Arc> {
        self.arc.as_ref()
    }

    /// The cylinders' solids as triangles (world frame; the ground is not included).
    pub fn soup(&self) -> TriangleSoup {
        TriangleSoup::concat(self.piece_soups())
    }

    /// Each cylinder's closed solid, from the ground (or a little below its rim) to its top.
    pub(crate) fn piece_soups(&self) -> impl Iterator<Item = TriangleSoup> + '_ {
        self.cylinders.iter().map(|c| {
            let base = self.ground.unwrap_or(c.lowest_rim() - BASE_DEPTH);
            c.soup(base)
        })
    }
}

impl OnBodies for CylinderField {
    fn bodies(&self) -> &Bodies {
        &self.bodies
    }

    fn z_range(&self) -> (f64, f64) {
        self.range
    }
}
