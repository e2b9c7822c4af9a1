//! The feet as the simulator collides them, and where the robot starts so that they touch the
//! terrain.
//!
//! A foot is its sole link's body and every link below it (see [`foot_links`]). When those
//! links carry URDF primitives (box, cylinder, capsule, sphere), the foot collides as them.
//! When their collision is meshes only (real robots: TALOS, Romeo), or nothing at all, the foot
//! falls back to the *sole rectangle* of the pattern's contact model: a box of the scenario's
//! sole length × width and [`SOLE_BOX_THICKNESS`] deep on the sole link, its bottom face the
//! rectangle centred on the sole frame (so it rises from the sole frame into the foot, never
//! below it). [`foot_collisions`] says which for each foot; the replay report and the MJCF
//! export repeat it.
//!
//! [`start_lift`] then places the robot by its lowest foot collision point: the vertical shift
//! of the planned root pose that puts the lowest point of the supporting feet's collision shapes
//! on the terrain. A URDF whose sole box sits 3 mm below its sole frame starts 3 mm higher than
//! planned, on the terrain instead of inside it (a penetrating start is pushed out by the
//! contact solver in one step, a kick that can topple the robot).

use nalgebra::{DVector, Isometry3, Point3, Vector3};
use wrenchwalk_kinematics::{Geometry, JointKind, Robot, Shape, SoleFrame};
use wrenchwalk_terrain::{Surface, Terrain};

use crate::error::{Result, SimError};

/// Depth of the sole box a foot without primitives falls back to, m: thick enough for stable
/// box–terrain contacts, thin enough to stay inside any foot.
pub const SOLE_BOX_THICKNESS: f64 = 0.02;

/// A lift smaller than this is none, m: the fixture robot's sole boxes sit on their sole
/// frames to rounding, and a start shifted by rounding would change every replay's digits.
pub const LIFT_TOLERANCE: f64 = 1e-6;

/// Where a foot's collision shapes come from.
#[derive(Debug, Clone, PartialEq)]
pub enum FootSource {
    /// The URDF's own primitives on the foot's links (their number). Meshes on the foot, if
    /// any, are not used.
    Urdf {
        /// Number of primitive shapes.
        primitives: usize,
        /// Number of mesh shapes left out.
        meshes: usize,
    },
    /// The sole rectangle, because the foot's links have no primitive collision shape.
    SoleRectangle {
        /// Length along the sole frame's x, m.
        length: f64,
        /// Width along the sole frame's y, m.
        width: f64,
        /// Number of mesh collision shapes on the foot it stands in for (0: the foot has no
        /// collision element at all).
        meshes: usize,
    },
}

/// One foot's collision shapes.
#[derive(Debug, Clone, PartialEq)]
pub struct FootCollision {
    /// The sole link's name.
    pub sole_link: String,
    /// Where the shapes come from.
    pub source: FootSource,
    /// The shapes, each with the kinematic index of the link it sits on (its pose in that
    /// link's frame).
    pub shapes: Vec<(usize, Shape)>,
}

impl FootCollision {
    /// True when the foot fell back to the sole rectangle.
    pub fn fell_back(&self) -> bool {
        matches!(self.source, FootSource::SoleRectangle { .. })
    }

    /// One line for a report: `left_sole_link: 2 URDF primitives` or `left_sole_link: the sole
    /// rectangle 0.200 × 0.100 m (its collision is 1 mesh)`.
    pub fn describe(&self) -> String {
        match &self.source {
            FootSource::Urdf { primitives, meshes } => {
                let mut s = format!("{}: {primitives} URDF primitive shape(s)", self.sole_link);
                if *meshes > 0 {
                    s += &format!(", {meshes} mesh(es) left out");
                }
                s
            }
            FootSource::SoleRectangle {
                length,
                width,
                meshes,
            } => {
                let why = if *meshes == 0 {
                    "it has no collision element".to_string()
                } else {
                    format!("its collision is {meshes} mesh(es), no primitive")
                };
                format!(
                    "{}: the sole rectangle {length:.3} × {width:.3} m, a box {:.3} m deep on the \
                     sole frame ({why})",
                    self.sole_link, SOLE_BOX_THICKNESS
                )
            }
        }
    }
}

/// Per link: true when it belongs to the foot of sole link `sole`: the first link at or above
/// the sole (through fixed joints) that has a collision element or a movable parent joint, and
/// every link below it.
pub fn foot_links(robot: &Robot, sole: usize) -> Vec<bool> {
    let mut foot = sole;
    // At most one climb per link: the chain ends at the root.
    for _ in 0..robot.links().len() {
        if !robot.links()[foot].collisions.is_empty() {
            break;
        }
        match robot.links()[foot].parent_joint {
            Some(j) if robot.joints()[j].kind == JointKind::Fixed => {
                foot = robot.joints()[j].parent;
            }
            _ => break,
        }
    }
    let mut inside = vec![false; robot.links().len()];
    inside[foot] = true;
    for (i, j) in robot.joints().iter().enumerate() {
        if inside[j.parent] {
            inside[i + 1] = true;
        }
    }
    inside
}

/// The collision shapes of both feet (left, right) of `robot`, whose sole frames are
/// `soles`: the URDF's primitives on each foot, or the sole rectangle `[length, width]`
/// (a box on the sole frame) where a foot has none. Without a sole rectangle, such a foot is an error naming it.
pub fn foot_collisions(
    robot: &Robot,
    soles: [&SoleFrame; 2],
    sole_rectangle: Option<[f64; 2]>,
) -> Result<[FootCollision; 2]> {
    if let Some([length, width]) = sole_rectangle
        && !(length.is_finite() && length > 0.0 && width.is_finite() && width > 0.0)
    {
        return Err(SimError::InvalidSetting {
            field: "sole_rectangle",
            message: format!(
                "length and width must be finite and positive, got {length:?} × {width:?}"
            ),
        });
    }
    let one = |frame: &SoleFrame| -> Result<FootCollision> {
        let name = frame.link.as_str();
        let (sole, offset) = frame.resolve(robot)?;
        let inside = foot_links(robot, sole);
        let mut shapes = Vec::new();
        let mut meshes = 0;
        for (l, link) in robot.links().iter().enumerate() {
            if !inside[l] {
                continue;
            }
            for shape in &link.collisions {
                if matches!(shape.geometry, Geometry::Mesh { .. }) {
                    meshes += 1;
                } else {
                    shapes.push((l, shape.clone()));
                }
            }
        }
        if !shapes.is_empty() {
            return Ok(FootCollision {
                sole_link: name.to_owned(),
                source: FootSource::Urdf {
                    primitives: shapes.len(),
                    meshes,
                },
                shapes,
            });
        }
        let Some([length, width]) = sole_rectangle else {
            return Err(SimError::Foot {
                link: name.to_owned(),
                message: "has no primitive collision shape (box, cylinder, capsule, sphere) \
                          on its foot, and no sole rectangle to fall back to"
                    .into(),
            });
        };
        let box_shape = Shape {
            origin: offset * Isometry3::translation(0.0, 0.0, 0.5 * SOLE_BOX_THICKNESS),
            geometry: Geometry::Box {
                size: Vector3::new(length, width, SOLE_BOX_THICKNESS),
            },
        };
        Ok(FootCollision {
            sole_link: name.to_owned(),
            source: FootSource::SoleRectangle {
                length,
                width,
                meshes,
            },
            shapes: vec![(sole, box_shape)],
        })
    };
    Ok([one(soles[0])?, one(soles[1])?])
}

/// Points of a primitive, world frame, among which its lowest point toward the terrain lies:
/// a box's corners, a sphere's (and a capsule's end spheres') points along `-up`, 32 points on
/// each rim of a cylinder. `None` for a mesh.
fn low_points(geometry: &Geometry, pose: &Isometry3<f64>, up: &Vector3<f64>) -> Vec<Vector3<f64>> {
    let at = |p: Vector3<f64>| pose.transform_point(&Point3::from(p)).coords;
    match geometry {
        Geometry::Box { size } => {
            let h = size * 0.5;
            (0..8)
                .map(|k| {
                    let s = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
                    at(Vector3::new(s(1) * h.x, s(2) * h.y, s(4) * h.z))
                })
                .collect()
        }
        Geometry::Sphere { radius } => vec![at(Vector3::zeros()) - up * *radius],
        Geometry::Capsule { radius, length } => [-0.5, 0.5]
            .iter()
            .map(|s| at(Vector3::new(0.0, 0.0, s * length)) - up * *radius)
            .collect(),
        Geometry::Cylinder { radius, length } => {
            let n = 32;
            (0..2 * n)
                .map(|k| {
                    let a = (k % n) as f64 * std::f64::consts::TAU / n as f64;
                    let z = if k < n { -0.5 } else { 0.5 } * length;
                    at(Vector3::new(radius * a.cos(), radius * a.sin(), z))
                })
                .collect()
        }
        Geometry::Mesh { .. } => Vec::new(),
    }
}

/// The vertical shift of the root (m, up positive) that puts the lowest point of the feet's
/// collision shapes on `terrain`, with the root at `root` and the joints at `q`; only the feet
/// in `support` count (both when neither is). Zero when the shift is under
/// [`LIFT_TOLERANCE`] or no shape point is over the terrain.
///
/// Each shape point's gap is its height over the terrain's top surface straight below it; a
/// sphere's and a capsule's points are taken along the terrain normal under the shape.
pub fn start_lift(
    robot: &Robot,
    terrain: &Terrain,
    feet: &[FootCollision; 2],
    root: &Isometry3<f64>,
    q: &DVector<f64>,
    support: [bool; 2],
) -> Result<f64> {
    let poses = robot.forward_kinematics(root, q)?;
    let sides: Vec<usize> = if support.iter().any(|&s| s) {
        (0..2).filter(|&s| support[s]).collect()
    } else {
        vec![0, 1]
    };
    let mut lowest_gap: Option<f64> = None;
    for side in sides {
        for (l, shape) in &feet[side].shapes {
            let pose = poses[*l] * shape.origin;
            let c = pose.translation.vector;
            let up = terrain.normal_at(c.x, c.y).unwrap_or_else(Vector3::z);
            for p in low_points(&shape.geometry, &pose, &up) {
                if let Some(h) = terrain.height_at(p.x, p.y) {
                    let gap = p.z - h;
                    lowest_gap = Some(lowest_gap.map_or(gap, |g: f64| g.min(gap)));
                }
            }
        }
    }
    let lift = lowest_gap.map_or(0.0, |g| -g);
    if !lift.is_finite() {
        return Err(SimError::Robot(format!(
            "the feet's lowest collision point is not finite (lift {lift:?})"
        )));
    }
    Ok(if lift.abs() < LIFT_TOLERANCE {
        0.0
    } else {
        lift
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_corner_and_a_cylinder_rim_are_their_lowest_points() {
        let up = Vector3::z();
        let pose = Isometry3::translation(0.0, 0.0, 1.0);
        let b = low_points(
            &Geometry::Box {
                size: Vector3::new(0.2, 0.1, 0.04),
            },
            &pose,
            &up,
        );
        let min = b.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
        assert!((min - 0.98).abs() < 1e-15);
        let tilted = Isometry3::new(Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.3, 0.0, 0.0));
        let c = low_points(
            &Geometry::Cylinder {
                radius: 0.1,
                length: 0.2,
            },
            &tilted,
            &up,
        );
        let min = c.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
        // Tilted by 0.3 rad about x: the lowest rim point is 0.1·cos 0.3 + 0.1·sin 0.3 below.
        let exact = 1.0 - 0.1 * 0.3f64.cos() - 0.1 * 0.3f64.sin();
        assert!(
            min >= exact - 1e-12 && min < exact + 1e-3,
            "{min} vs {exact}"
        );
    }
}
