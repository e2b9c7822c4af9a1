//! What `wrenchwalk init` reads off a robot before choosing anything: its root link and how
//! the robot's forward/left/up axes sit in it, its legs and soles, its mass, how high its CoM
//! stands and how far its legs reach. Everything at the URDF's zero posture (legs straight),
//! with the root link at the origin.

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use wrenchwalk_kinematics::{Geometry, Leg, Robot, SoleFrame};

use super::feet::{self, FoundSole};
use crate::error::CliError;

/// Largest angle, degrees, between a detected axis and the root link's own axis for the root
/// frame to count as x-forward, y-left, z-up.
const AXIS_TOLERANCE_DEG: f64 = 5.0;

/// One leg as surveyed.
#[derive(Debug, Clone)]
pub(crate) struct LegSurvey {
    /// `left` or `right`.
    pub(crate) side: &'static str,
    /// The leg as the generator will build it.
    pub(crate) leg: Leg,
    /// The sole frame: its link, and the offset on it when the link is not itself the sole.
    pub(crate) sole: SoleFrame,
    /// Where the sole frame came from, for the printout.
    pub(crate) sole_source: String,
    /// The sole frame in the root frame at the zero posture.
    pub(crate) sole_pose: Isometry3<f64>,
    /// The joints IK solves for, root side first.
    pub(crate) joints: Vec<String>,
    /// Why the closed-form IK does not cover the leg (`None`: it does).
    pub(crate) not_closed_form: Option<String>,
    /// Distance from the first solved joint (the hip) to the sole, m.
    pub(crate) reach: f64,
}

/// The sole rectangle and where it came from.
#[derive(Debug, Clone)]
pub(crate) struct SoleSize {
    /// Along the sole frame's x, m.
    pub(crate) length: f64,
    /// Along the sole frame's y, m.
    pub(crate) width: f64,
    /// Where the numbers came from, for the printout.
    pub(crate) source: String,
}

/// Everything `init` found.
#[derive(Debug, Clone)]
pub(crate) struct Survey {
    /// The root link (the generator moves it as the pelvis).
    pub(crate) root: String,
    /// Forward, left and up of the robot in the root frame (unit vectors).
    pub(crate) axes: [Vector3<f64>; 3],
    /// The two legs, left then right.
    pub(crate) legs: [LegSurvey; 2],
    /// The sole rectangle used for both feet.
    pub(crate) sole: SoleSize,
    /// Total mass, kg.
    pub(crate) mass: f64,
    /// CoM height above the soles at the zero posture (legs straight), m.
    pub(crate) standing_com: f64,
    /// How far the CoM is ahead of the soles' midpoint at the zero posture, m.
    pub(crate) com_ahead: f64,
    /// The shorter leg's reach, m.
    pub(crate) reach: f64,
    /// Distance between the two sole centres across the robot, m.
    pub(crate) foot_spacing: f64,
    /// `feet.svg`: both feet from above with their sole rectangles and frames.
    pub(crate) feet_svg: String,
}

impl Survey {
    /// Surveys `robot` (from the URDF named `file`).
    pub(crate) fn of(robot: &Robot, file: &str) -> Result<Self, CliError> {
        let (specs, found): (_, Option<[FoundSole; 2]>) = match robot.default_leg_specs() {
            Ok(specs) => (specs, None),
            Err(e) => {
                let found = feet::soles_from_collisions(robot).map_err(|why| {
                    refused(
                        file,
                        format!(
                            "{e}; init finds soles by link name (a sole link at the centre of \
                             each foot's bottom face), else on the legs' last links from their \
                             collision shapes, and {why}; name them in a scenario's [robot] \
                             left_sole/right_sole (a link, or {{ link = ..., xyz = [...], rpy = \
                             [...] }})"
                        ),
                    )
                })?;
                (
                    [
                        found[0].frame.leg_spec("left"),
                        found[1].frame.leg_spec("right"),
                    ],
                    Some(found),
                )
            }
        };
        let q = robot.zero_configuration();
        let root = Isometry3::identity();
        let mut legs = Vec::with_capacity(2);
        for (k, (side, spec)) in ["left", "right"].into_iter().zip(specs).enumerate() {
            let leg = robot.leg(&spec)?;
            let sole_pose = leg.sole_pose(robot, &root, &q)?;
            let poses = robot.forward_kinematics(&root, &q)?;
            let hip = leg
                .free_joints()
                .first()
                .map(|&j| {
                    let joint = &robot.joints()[j];
                    (poses[joint.parent] * joint.origin).translation.vector
                })
                .unwrap_or(Vector3::zeros());
            legs.push(LegSurvey {
                side,
                joints: leg
                    .free_joint_names(robot)
                    .into_iter()
                    .map(str::to_owned)
                    .collect(),
                not_closed_form: leg.closed_form_gap().map(|g| g.to_string()),
                reach: (sole_pose.translation.vector - hip).norm(),
                sole: SoleFrame::with_offset(spec.sole_link.clone(), spec.sole_offset),
                sole_source: match &found {
                    Some(f) => f[k].source.clone(),
                    None => "the link named like a sole".to_string(),
                },
                sole_pose,
                leg,
            });
        }
        let [left, right]: [LegSurvey; 2] = legs
            .try_into()
            .map_err(|_| refused(file, "expected two legs".into()))?;
        for leg in [&left, &right].into_iter().filter(|_| found.is_none()) {
            if let Some(f) = box_footprint(robot, leg)
                && f.bottom.abs() > SOLE_PLANE_TOLERANCE
            {
                return Err(refused(
                    file,
                    format!(
                        "the {} sole link `{}` is not at the bottom of its foot: the collision box \
                         of `{}` reaches {:.3} m {} its frame; a sole link's frame sits at the \
                         centre of the foot's bottom face (z up); name that link in a scenario",
                        leg.side,
                        leg.sole.link,
                        f.link,
                        f.bottom.abs(),
                        if f.bottom < 0.0 { "below" } else { "short of" }
                    ),
                ));
            }
        }
        let up = (left.sole_pose.rotation * Vector3::z() + right.sole_pose.rotation * Vector3::z())
            .normalize();
        let across = left.sole_pose.translation.vector - right.sole_pose.translation.vector;
        let across_flat = across - up * across.dot(&up);
        if across_flat.norm() < 1e-3 {
            return Err(refused(
                file,
                format!(
                    "the soles {} and {} are not side by side at the zero posture",
                    left.sole, right.sole
                ),
            ));
        }
        let left_axis = across_flat.normalize();
        let forward = left_axis.cross(&up);
        let axes = [forward, left_axis, up];
        let com = robot.center_of_mass(&root, &q)?;
        let sole_mid =
            0.5 * (left.sole_pose.translation.vector + right.sole_pose.translation.vector);
        let sole = match &found {
            Some([l, r]) => SoleSize {
                length: l.length.min(r.length),
                width: l.width.min(r.width),
                source: format!(
                    "from the footprints of the lowest collision points of `{}` and `{}`",
                    l.frame.link, r.frame.link
                ),
            },
            None => sole_size(robot, &left, &right, across_flat.norm()),
        };
        // The top view: the robot's frame, its origin between the soles.
        let to_robot = {
            let rows = Matrix3::from_rows(&[
                axes[0].transpose(),
                axes[1].transpose(),
                axes[2].transpose(),
            ]);
            let r = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rows));
            Isometry3::from_parts(Translation3::from(-(r * sole_mid)), r)
        };
        let drawings = [&left, &right].map(|leg| {
            feet::draw_foot(
                robot,
                leg.side,
                &leg.sole,
                &leg.sole_pose,
                &to_robot,
                (sole.length, sole.width),
            )
        });
        let feet_svg = feet::feet_svg(
            &format!(
                "{}: the feet from above, sole rectangles and frames",
                robot.name()
            ),
            &drawings,
        );
        Ok(Survey {
            feet_svg,
            root: robot.root().name.clone(),
            axes,
            mass: robot.total_mass(),
            standing_com: (com - sole_mid).dot(&up),
            com_ahead: (com - sole_mid).dot(&forward),
            reach: left.reach.min(right.reach),
            foot_spacing: across_flat.norm(),
            legs: [left, right],
            sole,
        })
    }

    /// The axis the root frame is off by, if the robot's forward/left/up are not the root
    /// link's x/y/z within [`AXIS_TOLERANCE_DEG`]: `(name, angle in degrees)`.
    pub(crate) fn rotated_root(&self) -> Option<(&'static str, f64)> {
        let own = [Vector3::x(), Vector3::y(), Vector3::z()];
        ["forward", "left", "up"]
            .into_iter()
            .zip(self.axes.iter().zip(own))
            .map(|(name, (a, b))| (name, a.angle(&b).to_degrees()))
            .find(|(_, angle)| *angle > AXIS_TOLERANCE_DEG)
    }

    /// `forward +x, left +y, up +z`, or the vectors when the root frame is rotated.
    pub(crate) fn axes_text(&self) -> String {
        let name = |v: &Vector3<f64>| match axis_name(v) {
            Some(n) => n.to_string(),
            None => format!("[{:.3}, {:.3}, {:.3}]", v.x, v.y, v.z),
        };
        format!(
            "forward {}, left {}, up {}",
            name(&self.axes[0]),
            name(&self.axes[1]),
            name(&self.axes[2])
        )
    }

    /// The scenario's `root_forward` and `root_up` when the root frame is not x-forward,
    /// z-up (within [`AXIS_TOLERANCE_DEG`]): each a named axis of the root frame when within
    /// that tolerance of one, else the vector.
    pub(crate) fn root_axes(&self) -> Option<[RootAxis; 2]> {
        self.rotated_root()?;
        Some([self.axes[0], self.axes[2]].map(|v| match axis_name(&v) {
            Some(n) => RootAxis::Named(n),
            None => RootAxis::Vector(v),
        }))
    }
}

/// An axis of the robot written into a scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum RootAxis {
    /// `"+x"`, `"-z"`, ...
    Named(&'static str),
    /// A unit vector in the root frame.
    Vector(Vector3<f64>),
}

/// `+x`, `-y`, ... when `v` is within [`AXIS_TOLERANCE_DEG`] of that axis of the root frame.
fn axis_name(v: &Vector3<f64>) -> Option<&'static str> {
    const NAMES: [[&str; 2]; 3] = [["+x", "-x"], ["+y", "-y"], ["+z", "-z"]];
    let (i, c) = v
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
    (c.abs() > AXIS_TOLERANCE_DEG.to_radians().cos()).then(|| NAMES[i][usize::from(*c < 0.0)])
}

/// The sole rectangle: from a box among the collision shapes of the sole link or the links it
/// hangs from by fixed joints (the part of the box's footprint centred on the sole frame),
/// else a guess scaled to the leg (a quarter of its reach long, half that wide, at most 80 %
/// of the feet's spacing wide), said as such.
fn sole_size(robot: &Robot, left: &LegSurvey, right: &LegSurvey, spacing: f64) -> SoleSize {
    let found = [left, right]
        .into_iter()
        .map(|leg| box_footprint(robot, leg))
        .collect::<Option<Vec<_>>>();
    if let Some(found) = found {
        let length = found.iter().map(|f| f.length).fold(f64::INFINITY, f64::min);
        let width = found.iter().map(|f| f.width).fold(f64::INFINITY, f64::min);
        if length > 0.02 && width > 0.01 {
            return SoleSize {
                length,
                width,
                source: format!(
                    "from the collision boxes of `{}` and `{}`, centred on the sole frames",
                    found[0].link, found[1].link
                ),
            };
        }
    }
    let reach = left.reach.min(right.reach);
    let width = (0.125 * reach).min(0.8 * spacing);
    SoleSize {
        length: 2.0 * width,
        width,
        source: "guessed from the leg's reach (the feet have no box collision): measure the \
                 foot and set robot.sole_length and robot.sole_width"
            .into(),
    }
}

/// The footprint of a collision box on the sole link or a link above it through fixed joints,
/// in the sole frame: its length and width symmetric about the sole origin, the link, and the
/// height of the box's lowest point above the sole plane.
pub(crate) struct Footprint {
    length: f64,
    width: f64,
    link: String,
    pub(crate) bottom: f64,
}

/// How far, m, a foot's collision box may reach below or stay above the sole plane for the
/// sole link's frame to count as the sole (centre of the foot's bottom face).
pub(crate) const SOLE_PLANE_TOLERANCE: f64 = 0.005;

pub(crate) fn box_footprint(robot: &Robot, leg: &LegSurvey) -> Option<Footprint> {
    let q = robot.zero_configuration();
    let poses = robot.forward_kinematics(&Isometry3::identity(), &q).ok()?;
    let sole_inv = leg.sole_pose.inverse();
    let mut link = leg.leg.sole_link();
    loop {
        let l = &robot.links()[link];
        for shape in &l.collisions {
            if let Geometry::Box { size } = shape.geometry {
                let frame = sole_inv * poses[link] * shape.origin;
                let mut x = [f64::INFINITY, f64::NEG_INFINITY];
                let mut y = x;
                let mut bottom = f64::INFINITY;
                for corner in 0..8 {
                    let c = Point3::new(
                        if corner & 1 == 0 { -0.5 } else { 0.5 } * size.x,
                        if corner & 2 == 0 { -0.5 } else { 0.5 } * size.y,
                        if corner & 4 == 0 { -0.5 } else { 0.5 } * size.z,
                    );
                    let p = frame * c;
                    x = [x[0].min(p.x), x[1].max(p.x)];
                    y = [y[0].min(p.y), y[1].max(p.y)];
                    bottom = bottom.min(p.z);
                }
                return Some(Footprint {
                    length: 2.0 * (-x[0]).min(x[1]),
                    width: 2.0 * (-y[0]).min(y[1]),
                    link: l.name.clone(),
                    bottom,
                });
            }
        }
        let joint = &robot.joints()[l.parent_joint?];
        if joint.kind.is_movable() {
            return None;
        }
        link = joint.parent;
    }
}

fn refused(file: &str, message: String) -> CliError {
    CliError::Init {
        file: file.to_owned(),
        message,
    }
}
