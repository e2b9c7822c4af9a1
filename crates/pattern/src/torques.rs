//! Joint torques of a pattern sample: inverse dynamics of the sampled motion with the contact
//! wrenches the motion needs.
//!
//! Recursive Newton–Euler with no external wrench gives the total contact wrench the motion
//! needs (the base residual, [`wrenchwalk_kinematics::InverseDynamics::base_residual`]). In
//! single support the stance sole takes all of it; in double support it is shared by the rule
//! of [`crate::split_contact_wrench`] (the ankles' torque-minimising split, kept within the
//! friction cones when the total allows). A second pass with those sole wrenches gives the
//! joint torques, and its base residual, round-off for a consistent split, certifies them.

use nalgebra::{DVector, Isometry3, Vector3};
use wrenchwalk_cone::{
    Contact, FrictionModel, GRAVITY, Wrench, WrenchCone, centroid, force_of, moment_of,
    shift_reference, wrench,
};
use wrenchwalk_distance::ConeProjector;
use wrenchwalk_kinematics::{ExternalWrench, Robot, RobotMotion};

use crate::contact_split::{ContactSplit, SupportFoot, split_contact_wrench};
use crate::error::PatternError;

/// A foot in support at a sample: its sole link and the contacts of its sole.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StanceSole<'a> {
    /// Index of the sole link in [`Robot::links`].
    pub link: usize,
    /// The sole's contacts (its corners, with the terrain's normal and friction).
    pub contacts: &'a [Contact],
}

/// The joint torques of one sample and the contact wrenches they were computed with.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleTorques {
    /// One torque (N·m) or force (N) per degree of freedom, [`Robot::dof_names`] order.
    pub torques: DVector<f64>,
    /// The wrench on each stance sole, in the order given (moment about the sole link's
    /// origin, world axes).
    pub sole_wrenches: Vec<ExternalWrench>,
    /// The total contact wrench the motion needs, moment about the support's centroid
    /// `reference`.
    pub contact_wrench: Wrench,
    /// The centroid of the stance contacts (the world origin when none is in support).
    pub reference: Vector3<f64>,
    /// How two feet shared the total (double support only).
    pub split: Option<ContactSplit>,
    /// The distance of the sole wrenches from their cones (N, N·m about the cones' centroids):
    /// zero to solver accuracy when the sample is stable.
    pub cone_excess: f64,
    /// The norm of the base residual with the sole wrenches applied: what the contacts leave
    /// unexplained (round-off when there is a support; the whole need in flight).
    pub residual: f64,
}

/// The ankle of a sole: the origin of the last movable joint on the chain to it (the sole
/// frame's origin when the chain has none).
fn ankle(robot: &Robot, poses: &[Isometry3<f64>], sole: usize) -> Vector3<f64> {
    robot
        .chain_to(sole)
        .into_iter()
        .rev()
        .find(|&j| robot.joints()[j].kind.is_movable())
        .map_or(poses[sole].translation.vector, |j| {
            poses[robot.joints()[j].child].translation.vector
        })
}

/// A wrench about `reference` as an external wrench on `link` (moment about its origin).
fn on_link(
    link: usize,
    w: &Wrench,
    reference: &Vector3<f64>,
    origin: &Vector3<f64>,
) -> ExternalWrench {
    let at = shift_reference(w, reference, origin);
    ExternalWrench {
        link,
        force: force_of(&at),
        moment: moment_of(&at),
    }
}

/// The joint torques of `motion` with `stance` (none, one or two soles) in support, under
/// standard gravity: the contact wrench the motion needs, taken by the one stance sole or
/// shared between two by [`split_contact_wrench`] (with `projector` deciding the cones), then
/// recursive Newton–Euler with those sole wrenches (see the module's documentation).
///
/// Errors: more than two stance soles, a sole link out of range, a motion that does not fit
/// the robot, a contact set the cone crate refuses, a projection that fails.
pub fn sample_torques<P: ConeProjector + ?Sized>(
    robot: &Robot,
    projector: &P,
    motion: &RobotMotion,
    stance: &[StanceSole],
) -> Result<SampleTorques, PatternError> {
    let free = robot.inverse_dynamics(motion, &GRAVITY, &[])?;
    let all: Vec<Contact> = stance
        .iter()
        .flat_map(|s| s.contacts.iter().copied())
        .collect();
    let reference = if all.is_empty() {
        Vector3::zeros()
    } else {
        centroid(&all)
    };
    let total = wrench(
        free.residual_force(),
        free.residual_moment_about(&reference),
    );
    let poses = robot.forward_kinematics(&motion.root, &motion.q)?;
    let origin = |s: &StanceSole| -> Result<Vector3<f64>, PatternError> {
        poses
            .get(s.link)
            .map(|p| p.translation.vector)
            .ok_or_else(|| PatternError::InvalidParameter {
                name: "stance",
                message: format!(
                    "sole link index {} is out of range (the robot has {} links)",
                    s.link,
                    poses.len()
                ),
            })
    };
    let cone_of = |s: &StanceSole| WrenchCone::about_centroid(s.contacts, FrictionModel::Exact);
    let (sole_wrenches, split, cone_excess) = match stance {
        [] => (Vec::new(), None, 0.0),
        [sole] => {
            let cone = cone_of(sole)?;
            let local = shift_reference(&total, &reference, &cone.reference());
            let excess = projector.project(&cone, &local)?.distance;
            (
                vec![on_link(sole.link, &total, &reference, &origin(sole)?)],
                None,
                excess,
            )
        }
        [left, right] => {
            let feet = [left, right].map(|s| {
                Ok::<_, PatternError>(SupportFoot {
                    ankle: ankle(robot, &poses, s.link),
                    cone: cone_of(s)?,
                })
            });
            let [l, r] = feet;
            let (l, r) = (l?, r?);
            let split = split_contact_wrench(projector, &total, &reference, [&l, &r])?;
            let wrenches = vec![
                on_link(left.link, &split.wrenches[0], &reference, &origin(left)?),
                on_link(right.link, &split.wrenches[1], &reference, &origin(right)?),
            ];
            let excess = split.cone_excess;
            (wrenches, Some(split), excess)
        }
        more => {
            return Err(PatternError::InvalidParameter {
                name: "stance",
                message: format!("{} soles in support; a biped has at most two", more.len()),
            });
        }
    };
    let held = robot.inverse_dynamics(motion, &GRAVITY, &sole_wrenches)?;
    Ok(SampleTorques {
        torques: held.torques,
        sole_wrenches,
        contact_wrench: total,
        reference,
        split,
        cone_excess,
        residual: held.base_residual.norm(),
    })
}
