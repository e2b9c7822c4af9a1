//! Soles for robots without a sole link, and the picture of both feet.
//!
//! When no link is named like a sole ([`wrenchwalk_kinematics::LEFT_SOLE_NAMES`]), the feet
//! are the two links farthest from the root at the zero posture, at the ends of two different
//! limbs of five or more moving joints: the legs' last links. Each sole frame is then placed
//! from the foot's own collision primitives: on the plane of their lowest points (the bottom
//! face of a box, the bottoms of spheres, the rim of a cylinder), at the centre of those
//! points, its z the foot link's axis nearest the robot's up and its x the link's axis along
//! the footprint's length, toward the toe (away from the ankle). The sole rectangle is the
//! footprint of those lowest points, as wide as its narrower end.
//!
//! [`feet_svg`] draws both feet from above (their collision outlines, sole rectangles and
//! frames) so that a wrong guess is seen.

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use wrenchwalk_io::plot::{Color, PALETTE, Plot, convex_hull};
use wrenchwalk_kinematics::{Geometry, JointKind, Robot, Shape, SoleFrame};

/// Fewest moving joints from the root to a foot.
const MIN_LEG_JOINTS: usize = 5;
/// Points this close (m) above a foot's lowest collision point are on its sole plane.
const SOLE_PLANE_BAND: f64 = 0.002;

/// A sole found from a foot's collision shapes.
#[derive(Debug, Clone)]
pub(crate) struct FoundSole {
    /// The sole frame: the foot link and the offset.
    pub(crate) frame: SoleFrame,
    /// Footprint length along the sole frame's x, m.
    pub(crate) length: f64,
    /// Footprint width along the sole frame's y, m.
    pub(crate) width: f64,
    /// Where the sole frame came from, for the printout.
    pub(crate) source: String,
}

/// The number of moving joints from the root to link `l`, and the first joint out of the
/// root on the way (the limb).
fn depth_and_limb(robot: &Robot, l: usize) -> (usize, Option<usize>) {
    let (mut depth, mut limb, mut link) = (0, None, l);
    while let Some(j) = robot.links()[link].parent_joint {
        let joint = &robot.joints()[j];
        if joint.kind.is_movable() {
            depth += 1;
        }
        limb = Some(j);
        link = joint.parent;
    }
    (depth, limb)
}

/// The links of the foot whose last link is `foot`: it and the links hung from it by fixed
/// joints.
fn foot_parts(robot: &Robot, foot: usize) -> Vec<usize> {
    let mut parts = vec![foot];
    let mut k = 0;
    while k < parts.len() {
        for &j in &robot.links()[parts[k]].child_joints {
            let joint = &robot.joints()[j];
            if joint.kind == JointKind::Fixed {
                parts.push(joint.child);
            }
        }
        k += 1;
    }
    parts
}

/// The foot's primitive collision shapes, posed in the foot link's frame.
fn foot_shapes(robot: &Robot, foot: usize, poses: &[Isometry3<f64>]) -> Vec<Shape> {
    let inv = poses[foot].inverse();
    foot_parts(robot, foot)
        .into_iter()
        .flat_map(|l| robot.links()[l].collisions.iter().map(move |s| (l, s)))
        .filter(|(_, s)| !matches!(s.geometry, Geometry::Mesh { .. }))
        .map(|(l, s)| Shape {
            origin: inv * poses[l] * s.origin,
            geometry: s.geometry.clone(),
        })
        .collect()
}

/// Points of a primitive at `pose` among which its lowest along `-up` lie.
fn low_points(geometry: &Geometry, pose: &Isometry3<f64>, up: &Vector3<f64>) -> Vec<Vector3<f64>> {
    let at = |p: Vector3<f64>| pose.transform_point(&Point3::from(p)).coords;
    match geometry {
        Geometry::Box { size } => (0..8)
            .map(|k| {
                let s = |bit: usize| if k & bit == 0 { -0.5 } else { 0.5 };
                at(Vector3::new(s(1) * size.x, s(2) * size.y, s(4) * size.z))
            })
            .collect(),
        Geometry::Sphere { radius } => vec![at(Vector3::zeros()) - up * *radius],
        Geometry::Capsule { radius, length } => [-0.5, 0.5]
            .iter()
            .map(|s| at(Vector3::new(0.0, 0.0, s * length)) - up * *radius)
            .collect(),
        Geometry::Cylinder { radius, length } => (0..64)
            .map(|k| {
                let a = (k % 32) as f64 * std::f64::consts::TAU / 32.0;
                let z = if k < 32 { -0.5 } else { 0.5 } * length;
                at(Vector3::new(radius * a.cos(), radius * a.sin(), z))
            })
            .collect(),
        Geometry::Mesh { .. } => Vec::new(),
    }
}

fn shape_word(g: &Geometry) -> &'static str {
    match g {
        Geometry::Box { .. } => "box",
        Geometry::Sphere { .. } => "sphere",
        Geometry::Capsule { .. } => "capsule",
        Geometry::Cylinder { .. } => "cylinder",
        Geometry::Mesh { .. } => "mesh",
    }
}

/// The two soles of a robot without sole links, from its feet's collision shapes; an error
/// says why not.
pub(crate) fn soles_from_collisions(robot: &Robot) -> Result<[FoundSole; 2], String> {
    let q = robot.zero_configuration();
    let poses = robot
        .forward_kinematics(&Isometry3::identity(), &q)
        .map_err(|e| e.to_string())?;
    let reach = |l: usize| poses[l].translation.vector.norm();
    let candidates: Vec<(usize, Option<usize>)> = (1..robot.links().len())
        .map(|l| (l, depth_and_limb(robot, l)))
        .filter(|(_, (depth, _))| *depth >= MIN_LEG_JOINTS)
        .map(|(l, (_, limb))| (l, limb))
        .collect();
    let farthest = |skip: Option<Option<usize>>| {
        candidates
            .iter()
            .filter(|(_, limb)| Some(*limb) != skip)
            .max_by(|a, b| reach(a.0).total_cmp(&reach(b.0)))
            .copied()
    };
    let Some((first, limb)) = farthest(None) else {
        return Err(format!(
            "no link is {MIN_LEG_JOINTS} or more moving joints from the root: no legs found"
        ));
    };
    let Some((second, _)) = farthest(Some(limb)).filter(|(l, _)| reach(*l) > 0.8 * reach(first))
    else {
        return Err(format!(
            "only one limb reaches as far as `{}`: no second leg found",
            robot.links()[first].name
        ));
    };
    // Left by name, else by the root frame's y.
    let named_left = |l: usize| {
        let n = robot.links()[l].name.to_lowercase();
        n.contains("left") || n.starts_with("l_") || robot.links()[l].name.starts_with('L')
    };
    let (left, right, by) = if named_left(first) != named_left(second) {
        let (l, r) = if named_left(first) {
            (first, second)
        } else {
            (second, first)
        };
        (l, r, "by name")
    } else {
        let (l, r) = if poses[first].translation.y >= poses[second].translation.y {
            (first, second)
        } else {
            (second, first)
        };
        (l, r, "by the root frame's +y")
    };
    let mid = 0.5 * (poses[left].translation.vector + poses[right].translation.vector);
    let up_root = -mid.normalize();
    // A toe is farther than the foot it hangs from: the foot is the link nearest the root
    // whose collision still reaches the sole's level.
    let (left, right) = (
        foot_of(robot, left, &poses, &up_root),
        foot_of(robot, right, &poses, &up_root),
    );
    let one = |side: &'static str, foot: usize| -> Result<FoundSole, String> {
        let name = &robot.links()[foot].name;
        let shapes = foot_shapes(robot, foot, &poses);
        if shapes.is_empty() {
            return Err(format!(
                "the {side} foot `{name}` has no primitive collision shape (box, sphere, \
                 cylinder, capsule) to place its sole on"
            ));
        }
        // The link axis nearest the robot's up (the feet below the root).
        let up_link = poses[foot].rotation.inverse() * up_root;
        let axes = [Vector3::x(), Vector3::y(), Vector3::z()];
        let up = axes
            .iter()
            .flat_map(|a| [*a, -*a])
            .max_by(|a, b| a.dot(&up_link).total_cmp(&b.dot(&up_link)))
            .unwrap_or(Vector3::z());
        let points: Vec<Vector3<f64>> = shapes
            .iter()
            .flat_map(|s| low_points(&s.geometry, &s.origin, &up))
            .collect();
        let low = points
            .iter()
            .map(|p| p.dot(&up))
            .fold(f64::INFINITY, f64::min);
        let bottom: Vec<&Vector3<f64>> = points
            .iter()
            .filter(|p| p.dot(&up) <= low + SOLE_PLANE_BAND)
            .collect();
        let plane: Vec<Vector3<f64>> = axes
            .iter()
            .copied()
            .filter(|a| a.dot(&up).abs() < 0.5)
            .collect();
        let extent = |a: &Vector3<f64>| {
            bottom
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(p.dot(a)), hi.max(p.dot(a)))
                })
        };
        let forward = match knee_forward(robot, foot, &poses) {
            // The in-plane link axis nearest the way the knee's flexion does not move the foot.
            Some(ahead) => {
                let ahead = poses[foot].rotation.inverse() * ahead;
                plane
                    .iter()
                    .flat_map(|a| [*a, -*a])
                    .max_by(|a, b| a.dot(&ahead).total_cmp(&b.dot(&ahead)))
                    .unwrap_or(plane[0])
            }
            // No knee to tell: along the footprint's length, toward the side it reaches
            // farther from the ankle.
            None => {
                let (e0, e1) = (extent(&plane[0]), extent(&plane[1]));
                let long = if e0.1 - e0.0 >= e1.1 - e1.0 {
                    plane[0]
                } else {
                    plane[1]
                };
                let (lo, hi) = extent(&long);
                if lo + hi < 0.0 { -long } else { long }
            }
        };
        let lateral = up.cross(&forward);
        let (f_lo, f_hi) = extent(&forward);
        let (s_lo, s_hi) = extent(&lateral);
        let (centre_f, centre_s) = (0.5 * (f_lo + f_hi), 0.5 * (s_lo + s_hi));
        let length = f_hi - f_lo;
        // As wide as the narrower end: the rectangle stays inside the footprint.
        let end_width = |front: bool| {
            let (lo, hi) = bottom
                .iter()
                .filter(|p| (p.dot(&forward) > centre_f) == front)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(p.dot(&lateral)), hi.max(p.dot(&lateral)))
                });
            (hi - lo).max(0.0)
        };
        let narrow = end_width(true).min(end_width(false));
        let width = if narrow > 0.01 { narrow } else { s_hi - s_lo };
        let centre = centre_f * forward + centre_s * lateral + low * up;
        let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
            Matrix3::from_columns(&[forward, lateral, up]),
        ));
        let offset = Isometry3::from_parts(Translation3::from(round_mm(centre)), rotation);
        let mut counts: Vec<(&str, usize)> = Vec::new();
        for s in &shapes {
            let w = shape_word(&s.geometry);
            match counts.iter_mut().find(|(k, _)| *k == w) {
                Some((_, n)) => *n += 1,
                None => counts.push((w, 1)),
            }
        }
        let shapes_text = counts
            .iter()
            .map(|(w, n)| format!("{n} {w}{}", if *n == 1 { "" } else { "s" }))
            .collect::<Vec<_>>()
            .join(", ");
        Ok(FoundSole {
            frame: SoleFrame::with_offset(name.clone(), offset),
            length,
            width,
            source: format!(
                "no sole link: the {side} leg's last link (farthest from the root; left/right \
                 {by}), the sole on the lowest points of its collision ({shapes_text})"
            ),
        })
    };
    Ok([one("left", left)?, one("right", right)?])
}

/// The lowest point along `up` (root frame) of the primitives of the foot whose last link is
/// `l`, if it has any.
fn lowest(robot: &Robot, l: usize, poses: &[Isometry3<f64>], up: &Vector3<f64>) -> Option<f64> {
    let up_link = poses[l].rotation.inverse() * up;
    foot_shapes(robot, l, poses)
        .iter()
        .flat_map(|s| low_points(&s.geometry, &s.origin, &up_link))
        .map(|p| (poses[l] * Point3::from(p)).coords.dot(up))
        .reduce(f64::min)
}

/// The link at or above `end` (a limb's farthest link), at most one moving joint above it and
/// at least [`MIN_LEG_JOINTS`] moving joints from the root, nearest the root whose collision reaches within 1 cm of the lowest
/// point of `end`'s: the foot, not a toe hung from it.
fn foot_of(robot: &Robot, end: usize, poses: &[Isometry3<f64>], up: &Vector3<f64>) -> usize {
    let Some(target) = lowest(robot, end, poses, up) else {
        return end;
    };
    let (mut best, mut link, mut moving) = (end, end, 0);
    while let Some(j) = robot.links()[link].parent_joint {
        // A toe hangs from its foot by one joint: climb no further.
        if robot.joints()[j].kind.is_movable() {
            moving += 1;
        }
        link = robot.joints()[j].parent;
        if moving > 1 || depth_and_limb(robot, link).0 < MIN_LEG_JOINTS {
            break;
        }
        if lowest(robot, link, poses, up).is_some_and(|h| h <= target + 0.01) {
            best = link;
        }
    }
    best
}

/// The robot's forward at the foot `foot` (root frame, zero posture), from the knee: the
/// leg's joint whose range is the most one-sided (flexion one way, barely any the other),
/// flexed a little into its range, moves the foot backward. `None` without such a joint.
fn knee_forward(robot: &Robot, foot: usize, poses: &[Isometry3<f64>]) -> Option<Vector3<f64>> {
    let mut knee: Option<(usize, f64)> = None;
    let mut link = foot;
    while let Some(j) = robot.links()[link].parent_joint {
        let joint = &robot.joints()[j];
        if let (Some(dof), Some(l)) = (joint.dof, joint.limits)
            && joint.kind == JointKind::Revolute
            && l.upper - l.lower > 1.0
        {
            let lean = l.upper + l.lower;
            if knee.is_none_or(|(_, best)| lean.abs() > best.abs()) && lean.abs() > 1.0 {
                knee = Some((dof, lean));
            }
        }
        link = joint.parent;
    }
    let (dof, lean) = knee?;
    let mut q = robot.zero_configuration();
    q[dof] = 0.1 * lean.signum();
    let bent = robot.forward_kinematics(&Isometry3::identity(), &q).ok()?;
    let back = bent[foot].translation.vector - poses[foot].translation.vector;
    (back.norm() > 1e-6).then(|| -back.normalize())
}

/// Rounded to 0.1 mm, so that the scenario's numbers read as measured.
fn round_mm(v: Vector3<f64>) -> Vector3<f64> {
    v.map(|c| (c * 1e4).round() / 1e4)
}

/// One foot to draw: its sole frame in the robot's top view and its outlines.
pub(crate) struct FootDrawing {
    /// `left` or `right`.
    pub(crate) side: &'static str,
    /// The foot's collision outlines from above (closed polygons, robot frame).
    pub(crate) outlines: Vec<Vec<[f64; 2]>>,
    /// The sole rectangle's corners (robot frame).
    pub(crate) rectangle: Vec<[f64; 2]>,
    /// Sole frame origin, tip of its x axis, tip of its y axis.
    pub(crate) frame: [[f64; 2]; 3],
    /// Mesh collision shapes not drawn.
    pub(crate) meshes: usize,
}

/// The top view of a foot whose sole frame `sole` is at `sole_pose` (root frame, zero posture),
/// seen in the robot's frame `to_robot` (root frame to forward/left/up, origin between the
/// soles); the sole rectangle `length` × `width`.
pub(crate) fn draw_foot(
    robot: &Robot,
    side: &'static str,
    sole: &SoleFrame,
    sole_pose: &Isometry3<f64>,
    to_robot: &Isometry3<f64>,
    (length, width): (f64, f64),
) -> FootDrawing {
    let q = robot.zero_configuration();
    let mut outlines = Vec::new();
    let mut meshes = 0;
    let flat = |p: Vector3<f64>| {
        let r = to_robot.transform_point(&Point3::from(p));
        [r.x, r.y]
    };
    if let (Ok(poses), Ok(link)) = (
        robot.forward_kinematics(&Isometry3::identity(), &q),
        robot.link_index(&sole.link),
    ) {
        let inside = wrenchwalk_sim::foot_links(robot, link);
        for (l, part) in robot.links().iter().enumerate() {
            if !inside[l] {
                continue;
            }
            for shape in &part.collisions {
                let pose = poses[l] * shape.origin;
                let pts: Vec<[f64; 2]> = match &shape.geometry {
                    Geometry::Mesh { .. } => {
                        meshes += 1;
                        continue;
                    }
                    Geometry::Sphere { radius } => (0..32)
                        .map(|k| {
                            let a = k as f64 * std::f64::consts::TAU / 32.0;
                            let centre = flat(pose.translation.vector);
                            [centre[0] + radius * a.cos(), centre[1] + radius * a.sin()]
                        })
                        .collect(),
                    Geometry::Capsule { radius, length } => {
                        let mut p = Vec::new();
                        for s in [-0.5, 0.5] {
                            let c = flat(
                                pose.transform_point(&Point3::new(0.0, 0.0, s * length))
                                    .coords,
                            );
                            for k in 0..32 {
                                let a = k as f64 * std::f64::consts::TAU / 32.0;
                                p.push([c[0] + radius * a.cos(), c[1] + radius * a.sin()]);
                            }
                        }
                        convex_hull(p)
                    }
                    g => convex_hull(
                        low_points(g, &pose, &Vector3::z())
                            .into_iter()
                            .map(flat)
                            .collect(),
                    ),
                };
                outlines.push(pts);
            }
        }
    }
    let corner = |x: f64, y: f64| flat(sole_pose.transform_point(&Point3::new(x, y, 0.0)).coords);
    let (hl, hw) = (0.5 * length, 0.5 * width);
    let axis = 0.4 * length;
    FootDrawing {
        side,
        outlines,
        rectangle: vec![
            corner(-hl, -hw),
            corner(hl, -hw),
            corner(hl, hw),
            corner(-hl, hw),
        ],
        frame: [corner(0.0, 0.0), corner(axis, 0.0), corner(0.0, 0.5 * axis)],
        meshes,
    }
}

/// `feet.svg`: both feet from above in the robot's frame (x forward, y left, metres, origin
/// between the soles): collision outlines, sole rectangles, sole frames (x long, y short).
pub(crate) fn feet_svg(title: &str, feet: &[FootDrawing; 2]) -> String {
    let mut plot = Plot::new(title, 640.0, 480.0)
        .labels("forward (m)", "left (m)")
        .equal_aspect();
    let outline: Color = "#7f7f7f";
    let (sole, x_axis, y_axis): (Color, Color, Color) = (PALETTE[0], "#d62728", "#2ca02c");
    for foot in feet {
        for o in &foot.outlines {
            plot.polygon(o.clone(), outline, outline, 0.15);
        }
        plot.polygon(foot.rectangle.clone(), sole, sole, 0.25);
        let [o, x, y] = foot.frame;
        plot.line(vec![o, x], x_axis, 2.0, false);
        plot.line(vec![o, y], y_axis, 2.0, false);
        plot.marker(o, 3.0, sole);
        let label = if foot.meshes > 0 {
            format!("{} sole ({} mesh shapes not drawn)", foot.side, foot.meshes)
        } else {
            format!("{} sole", foot.side)
        };
        plot.label(foot.rectangle[2], label, sole);
    }
    plot.legend("collision shapes (from above)", outline, false)
        .legend("sole rectangle", sole, false)
        .legend("sole frame x (toe)", x_axis, false)
        .legend("sole frame y", y_axis, false);
    plot.to_svg()
}

/// The tests' fixture URDF edits (one home: the integration tests' `urdf`).
#[cfg(test)]
#[path = "../../tests/common/urdf.rs"]
mod urdf;

#[cfg(test)]
mod tests {
    use super::*;

    /// The fixture robot without its sole links, its feet renamed so that no link is named
    /// like a sole.
    fn soleless_fixture() -> Robot {
        let text = super::urdf::soleless(include_str!(
            "../../../../fixtures/robots/paper_humanoid.urdf"
        ));
        Robot::from_urdf_str(&text).unwrap()
    }

    #[test]
    fn the_fixture_without_sole_links_gets_its_soles_on_the_foot_boxes_bottoms() {
        let robot = soleless_fixture();
        let [left, right] = soles_from_collisions(&robot).unwrap();
        assert_eq!(left.frame.link, "l_foot_roll");
        assert_eq!(right.frame.link, "r_foot_roll");
        for s in [&left, &right] {
            // The foot box: 0.25 × 0.14 × 0.11 m centred 0.03 m behind and 0.055 m below the
            // ankle; the sole on its bottom face's centre, x forward (the knee bends it back).
            let t = s.frame.offset.translation.vector;
            assert!((t - Vector3::new(-0.03, 0.0, -0.11)).norm() < 1e-9, "{t}");
            assert!(s.frame.offset.rotation.angle() < 1e-12);
            assert!((s.length - 0.25).abs() < 1e-9 && (s.width - 0.14).abs() < 1e-9);
            assert!(s.source.contains("1 box"), "{}", s.source);
        }
    }

    #[test]
    fn the_picture_draws_both_feet_outlines_and_soles() {
        let robot = soleless_fixture();
        let found = soles_from_collisions(&robot).unwrap();
        let q = robot.zero_configuration();
        let poses = robot
            .forward_kinematics(&Isometry3::identity(), &q)
            .unwrap();
        let drawings = [0, 1].map(|k| {
            let (link, offset) = found[k].frame.resolve(&robot).unwrap();
            draw_foot(
                &robot,
                ["left", "right"][k],
                &found[k].frame,
                &(poses[link] * offset),
                &Isometry3::identity(),
                (found[k].length, found[k].width),
            )
        });
        // The foot box seen from above is the sole rectangle: 0.25 × 0.14 m; the toe's box
        // (on the foot, below the toe joint) is drawn too.
        for d in &drawings {
            assert_eq!(d.outlines.len(), 2);
            let xs: Vec<f64> = d.outlines[0].iter().map(|p| p[0]).collect();
            let span = xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                - xs.iter().cloned().fold(f64::INFINITY, f64::min);
            assert!((span - 0.25).abs() < 1e-9, "{span}");
            assert_eq!(d.rectangle.len(), 4);
        }
        let svg = feet_svg("fixture", &drawings);
        assert!(svg.starts_with("<svg") || svg.contains("<svg"));
        assert!(svg.contains("left sole") && svg.contains("right sole"));
    }
}
