//! Footholds: a foot pose `(x, y, yaw)` fitted to the surface, checked to rest wholly on one
//! planar face no steeper than a limit, and turned into the sole's pose and corner contacts.

use std::fmt;

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use wrenchwalk_cone::{Contact, FlatSole};

use crate::error::{TerrainError, finite, invalid, positive};
use crate::surface::Surface;

/// Where a foot should go: the sole centre's horizontal position and the toe's heading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Foothold {
    /// x of the sole centre, metres.
    pub x: f64,
    /// y of the sole centre, metres.
    pub y: f64,
    /// Heading of the toe (the sole's x axis seen from above), radians from world x.
    pub yaw: f64,
}

impl Foothold {
    /// A foothold.
    pub fn new(x: f64, y: f64, yaw: f64) -> Self {
        Self { x, y, yaw }
    }
}

impl fmt::Display for Foothold {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "x = {:.3} m, y = {:.3} m, yaw = {:.1}°",
            self.x,
            self.y,
            self.yaw.to_degrees()
        )
    }
}

/// How strict a foothold check is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FootholdLimits {
    /// Steepest surface a foot may stand on, radians (default 30°).
    pub max_slope: f64,
    /// How far (vertically) a point of the terrain under the sole may be off the sole plane,
    /// metres (default 0.5 mm).
    pub height_tolerance: f64,
    /// Largest angle between the surface under any point of the sole and the sole plane,
    /// radians (default 0.5°).
    pub angle_tolerance: f64,
    /// Spacing of the points of the sole that are checked, metres (default 1 cm; the corners,
    /// the centre and the edges are always checked).
    pub sample_spacing: f64,
}

impl Default for FootholdLimits {
    fn default() -> Self {
        Self {
            max_slope: 30f64.to_radians(),
            height_tolerance: 5e-4,
            angle_tolerance: 0.5f64.to_radians(),
            sample_spacing: 0.01,
        }
    }
}

impl FootholdLimits {
    /// Checks the limits: a slope in `(0, 90°)`, positive finite tolerances and spacing.
    pub fn validate(&self) -> Result<(), TerrainError> {
        let m = finite(self.max_slope, "foothold max slope")?;
        if !(m > 0.0 && m < 0.5 * std::f64::consts::PI) {
            return Err(invalid(
                "foothold max slope",
                format!("must lie in (0°, 90°), got {:.3}°", m.to_degrees()),
            ));
        }
        positive(self.height_tolerance, "foothold height tolerance")?;
        positive(self.angle_tolerance, "foothold angle tolerance")?;
        positive(self.sample_spacing, "foothold sample spacing")?;
        Ok(())
    }
}

/// An accepted foothold: the sole's pose on the surface and what follows from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// The foothold that was placed.
    pub foothold: Foothold,
    /// Sole frame → world: origin at the sole centre on the surface, z the surface normal,
    /// x the yaw direction projected vertically onto the surface (see [`sole_pose`]).
    pub pose: Isometry3<f64>,
    /// Unit surface normal (the pose's z axis).
    pub normal: Vector3<f64>,
    /// Inclination of the surface, radians.
    pub slope: f64,
    /// Which body of the terrain carries the foot (see each terrain's documentation).
    pub body: usize,
    /// The sole that was placed.
    pub sole: FlatSole,
}

impl Placement {
    /// The sole's corners in the world frame (front-left, rear-left, rear-right, front-right).
    pub fn corners(&self) -> [Vector3<f64>; 4] {
        self.sole.corners(&self.pose)
    }

    /// The sole's four corner contacts, each with the surface normal and friction `friction`.
    pub fn contacts(&self, friction: f64) -> Result<[Contact; 4], TerrainError> {
        Ok(self.sole.contacts(&self.pose, friction)?)
    }
}

/// The sole frame at `point` on a plane of unit normal `normal`, toe toward the horizontal
/// heading `yaw` projected vertically onto the plane (so that, seen from above, the toe points
/// exactly along `yaw`). `None` for a normal within 1e-9 of horizontal or
/// non-finite input.
pub fn sole_pose(point: &Vector3<f64>, normal: &Vector3<f64>, yaw: f64) -> Option<Isometry3<f64>> {
    let n = normal.try_normalize(1e-12)?;
    if n.z <= 1e-9 || !yaw.is_finite() || !point.iter().all(|c| c.is_finite()) {
        return None;
    }
    // Vertical projection of the heading onto the plane: seen from above, the toe points
    // exactly along `yaw`.
    let h = Vector3::new(yaw.cos(), yaw.sin(), 0.0);
    let x = (h - (h.dot(&n) / n.z) * Vector3::z()).try_normalize(1e-12)?;
    let y = n.cross(&x);
    let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, n]));
    Some(Isometry3::from_parts(
        Translation3::from(*point),
        UnitQuaternion::from_rotation_matrix(&r),
    ))
}

/// Places `sole` at `foothold` on `surface`, naming it `foothold at …` in errors.
/// See [`place_named`].
pub fn place<S: Surface + ?Sized>(
    surface: &S,
    foothold: &Foothold,
    sole: &FlatSole,
    limits: &FootholdLimits,
) -> Result<Placement, TerrainError> {
    place_named(
        surface,
        foothold,
        sole,
        limits,
        &format!("foothold at {foothold}"),
    )
}

/// Places `sole` at `foothold` on `surface`; errors name the foothold `name`.
///
/// The surface under the sole centre gives the plane; the sole must lie wholly on it: the
/// centre, the four corners, points along the edges and a grid inside (every
/// `limits.sample_spacing`) must each have terrain right under them within
/// `limits.height_tolerance` of the plane and inclined at most `limits.angle_tolerance` to it.
/// Errors: [`TerrainError::TooSteep`] when the plane is steeper than `limits.max_slope`;
/// [`TerrainError::Overhang`] when part of the sole has terrain lower than the plane (or none)
/// under it; [`TerrainError::Straddle`] when part of it meets a surface that rises above the
/// plane or is inclined to it (a crease or an edge).
///
/// ```
/// use wrenchwalk_cone::FlatSole;
/// use wrenchwalk_terrain::{Flat, Foothold, FootholdLimits, place};
/// let ground = Flat::new(0.0)?;
/// let sole = FlatSole::new(0.31, 0.14)?;
/// let p = place(&ground, &Foothold::new(1.0, 0.1, 0.0), &sole, &FootholdLimits::default())?;
/// assert!((p.pose.translation.vector - nalgebra::Vector3::new(1.0, 0.1, 0.0)).norm() < 1e-12);
/// assert_eq!(p.contacts(0.5)?.len(), 4);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn place_named<S: Surface + ?Sized>(
    surface: &S,
    foothold: &Foothold,
    sole: &FlatSole,
    limits: &FootholdLimits,
    name: &str,
) -> Result<Placement, TerrainError> {
    limits.validate()?;
    finite(foothold.x, format!("{name}: x"))?;
    finite(foothold.y, format!("{name}: y"))?;
    finite(foothold.yaw, format!("{name}: yaw"))?;
    let overhang = |point: String, drop: f64| TerrainError::Overhang {
        foothold: name.to_string(),
        point,
        drop,
    };
    let centre = surface
        .surface_at(foothold.x, foothold.y)
        .ok_or_else(|| overhang("centre".into(), f64::INFINITY))?;
    let n = centre.normal;
    let slope = n.z.clamp(-1.0, 1.0).acos();
    if slope > limits.max_slope {
        return Err(TerrainError::TooSteep {
            foothold: name.to_string(),
            slope_deg: slope.to_degrees(),
            limit_deg: limits.max_slope.to_degrees(),
        });
    }
    let pose =
        sole_pose(&centre.point, &n, foothold.yaw).ok_or_else(|| TerrainError::TooSteep {
            foothold: name.to_string(),
            slope_deg: slope.to_degrees(),
            limit_deg: limits.max_slope.to_degrees(),
        })?;
    for (label, local) in sample_points(sole, limits.sample_spacing) {
        let s = pose.transform_point(&local.into()).coords;
        let Some(hit) = surface.surface_at(s.x, s.y) else {
            return Err(overhang(label, f64::INFINITY));
        };
        let rise = hit.point.z - s.z;
        let angle = hit.normal.dot(&n).clamp(-1.0, 1.0).acos();
        if rise < -limits.height_tolerance {
            return Err(overhang(label, -rise));
        }
        if rise > limits.height_tolerance || angle > limits.angle_tolerance {
            return Err(TerrainError::Straddle {
                foothold: name.to_string(),
                point: label,
                rise,
                angle_deg: angle.to_degrees(),
            });
        }
    }
    Ok(Placement {
        foothold: *foothold,
        pose,
        normal: n,
        slope,
        body: centre.body,
        sole: *sole,
    })
}

/// The points of the sole that are checked, in the sole frame, with their names: the four
/// corners first, then a grid (edges included) at most `spacing` apart.
fn sample_points(sole: &FlatSole, spacing: f64) -> Vec<(String, Vector3<f64>)> {
    const NAMES: [&str; 4] = [
        "front-left corner",
        "rear-left corner",
        "rear-right corner",
        "front-right corner",
    ];
    let mut points: Vec<(String, Vector3<f64>)> = NAMES
        .iter()
        .zip(sole.local_corners())
        .map(|(n, c)| (n.to_string(), c))
        .collect();
    let (a, b) = (0.5 * sole.length(), 0.5 * sole.width());
    // At most 400 points per side: a tiny spacing must not make the check unbounded.
    let nl = ((sole.length() / spacing).ceil() as usize).clamp(2, 400);
    let nw = ((sole.width() / spacing).ceil() as usize).clamp(2, 400);
    for i in 0..=nl {
        for j in 0..=nw {
            let on_corner = (i == 0 || i == nl) && (j == 0 || j == nw);
            if on_corner {
                continue;
            }
            let u = -a + 2.0 * a * i as f64 / nl as f64;
            let v = -b + 2.0 * b * j as f64 / nw as f64;
            points.push((
                format!("point ({u:+.3} m, {v:+.3} m)"),
                Vector3::new(u, v, 0.0),
            ));
        }
    }
    points
}
