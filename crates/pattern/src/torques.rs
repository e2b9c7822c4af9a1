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
    Contact, FrictionModel, GRAVITY, Wrench, WrenchCone, force_of, moment_of, shift_reference,
    wrench,
};
use wrenchwalk_distance::{ConeProjector, WarmStart};
use wrenchwalk_kinematics::{ExternalWrench, JointKind, Robot, RobotMotion};

use crate::contact_split::{ContactSplit, split_between};
use crate::error::PatternError;
use crate::speed::dof_limits;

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
/// [`split_contact_wrench`]: crate::split_contact_wrench
///
/// Errors: more than two stance soles, a sole link out of range, a motion that does not fit
/// the robot, a contact set the cone crate refuses, a projection that fails.
pub fn sample_torques<P: ConeProjector + ?Sized>(
    robot: &Robot,
    projector: &P,
    motion: &RobotMotion,
    stance: &[StanceSole],
) -> Result<SampleTorques, PatternError> {
    if stance.len() > 2 {
        return Err(too_many(stance.len()));
    }
    let soles = stance
        .iter()
        .map(|s| SoleCone::new(robot, s.link, s.contacts))
        .collect::<Result<Vec<_>, _>>()?;
    let soles: Vec<&SoleCone> = soles.iter().collect();
    torques_on(robot, projector, motion, &soles, None, None)
}

fn too_many(n: usize) -> PatternError {
    PatternError::InvalidParameter {
        name: "stance",
        message: format!("{n} soles in support; a biped has at most two"),
    }
}

/// A sole in support with the cone of its contacts built: one stance's cones serve all the
/// samples of a phase.
#[derive(Debug, Clone)]
pub(crate) struct SoleCone {
    /// Index of the sole link in [`Robot::links`].
    pub link: usize,
    /// The cone of the sole's contacts, about their centroid.
    pub cone: WrenchCone,
    /// The movable joints from the root to the sole link, root side first.
    chain: Vec<usize>,
}

impl SoleCone {
    /// The sole `link` of `robot` on `contacts`. Errors: a link out of range, contacts the
    /// cone crate refuses.
    pub(crate) fn new(
        robot: &Robot,
        link: usize,
        contacts: &[Contact],
    ) -> Result<Self, PatternError> {
        if link >= robot.links().len() {
            return Err(PatternError::InvalidParameter {
                name: "stance",
                message: format!(
                    "sole link index {link} is out of range (the robot has {} links)",
                    robot.links().len()
                ),
            });
        }
        let chain = robot
            .chain_to(link)
            .into_iter()
            .filter(|&j| robot.joints()[j].kind.is_movable())
            .collect();
        Ok(Self {
            link,
            cone: WrenchCone::about_centroid(contacts, FrictionModel::Exact)?,
            chain,
        })
    }

    /// The ankle: the origin of the last movable joint on the chain to the sole (the sole
    /// frame's origin when the chain has none).
    fn ankle(&self, robot: &Robot, poses: &[Isometry3<f64>]) -> Vector3<f64> {
        self.chain
            .last()
            .map_or(poses[self.link].translation.vector, |&j| {
                poses[robot.joints()[j].child].translation.vector
            })
    }

    /// Subtracts from `torques` what the wrench `e` on this sole takes off the joints on its
    /// chain (the transpose of the chain's Jacobian applied to it, as recursive Newton–Euler
    /// carries an external wrench up to the root).
    fn relieve(
        &self,
        robot: &Robot,
        poses: &[Isometry3<f64>],
        e: &ExternalWrench,
        torques: &mut DVector<f64>,
    ) {
        let at = poses[self.link].translation.vector;
        for &j in &self.chain {
            let joint = &robot.joints()[j];
            let child = &poses[joint.child];
            let axis = child.rotation * joint.axis.into_inner();
            let tau = match joint.kind {
                JointKind::Prismatic => axis.dot(&e.force),
                _ => axis.dot(&(e.moment + (at - child.translation.vector).cross(&e.force))),
            };
            if let Some(d) = joint.dof {
                torques[d] -= tau;
            } else if let Some(mimic) = joint.mimic
                && let Some(d) = robot.joints()[mimic.master].dof
            {
                torques[d] -= mimic.multiplier * tau;
            }
        }
    }
}

/// [`sample_torques`] with the stance's cones built. With `fast` (warm starts for the two
/// feet's cones, carried from one sample to the next), what the generator needs and no more:
/// the split's cone tests warm-started and nothing measured (`cone_excess` and `residual` are
/// 0), and the sole wrenches taken off the free torques along the legs' chains instead of a
/// second Newton–Euler pass (the same sums in another order: equal to round-off). With
/// `limits` too, only whether the torques are within them is exact: where the split would
/// need its two ray intervals and both ends of their segment keep every joint within its
/// limit, the torques returned are those of the segment's certificate end (see
/// [`split_between`]'s `suffices`), equally within.
pub(crate) fn torques_on<P: ConeProjector + ?Sized>(
    robot: &Robot,
    projector: &P,
    motion: &RobotMotion,
    stance: &[&SoleCone],
    fast: Option<&mut [WarmStart; 2]>,
    limits: Option<&EffortLimits>,
) -> Result<SampleTorques, PatternError> {
    let free = robot.inverse_dynamics(motion, &GRAVITY, &[])?;
    // The centroid of all the stance's contacts (each cone's reference is its own centroid).
    let count: usize = stance.iter().map(|s| s.cone.len()).sum();
    let reference = if count == 0 {
        Vector3::zeros()
    } else {
        stance
            .iter()
            .map(|s| s.cone.reference() * s.cone.len() as f64)
            .sum::<Vector3<f64>>()
            / count as f64
    };
    let total = wrench(
        free.residual_force(),
        free.residual_moment_about(&reference),
    );
    let poses = robot.forward_kinematics(&motion.root, &motion.q)?;
    let origin = |s: &SoleCone| -> Result<Vector3<f64>, PatternError> {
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
    let measure = fast.is_none();
    let (sole_wrenches, split, cone_excess) = match stance {
        [] => (Vec::new(), None, 0.0),
        [sole] => {
            let excess = if measure {
                let local = shift_reference(&total, &reference, &sole.cone.reference());
                projector.project(&sole.cone, &local)?.distance
            } else {
                0.0
            };
            (
                vec![on_link(sole.link, &total, &reference, &origin(sole)?)],
                None,
                excess,
            )
        }
        [left, right] => {
            let (lo, ro) = (origin(left)?, origin(right)?);
            let ankles = [left.ankle(robot, &poses), right.ankle(robot, &poses)];
            // Whether the torques with `w` on the left sole (the rest on the right) are within
            // `limits`.
            let within = |w: &Wrench| {
                let mut torques = free.torques.clone();
                left.relieve(
                    robot,
                    &poses,
                    &on_link(left.link, w, &reference, &lo),
                    &mut torques,
                );
                let rest = total - w;
                right.relieve(
                    robot,
                    &poses,
                    &on_link(right.link, &rest, &reference, &ro),
                    &mut torques,
                );
                limits.is_some_and(|l| l.over(&torques).is_none())
            };
            let split = split_between(
                projector,
                &total,
                &reference,
                [&left.cone, &right.cone],
                ankles,
                fast,
                limits.map(|_| &within as &dyn Fn(&Wrench) -> bool),
            )?;
            let wrenches = vec![
                on_link(left.link, &split.wrenches[0], &reference, &lo),
                on_link(right.link, &split.wrenches[1], &reference, &ro),
            ];
            let excess = split.cone_excess;
            (wrenches, Some(split), excess)
        }
        more => return Err(too_many(more.len())),
    };
    let (torques, residual) = if measure {
        let held = robot.inverse_dynamics(motion, &GRAVITY, &sole_wrenches)?;
        (held.torques, held.base_residual.norm())
    } else {
        let mut torques = free.torques;
        for (sole, e) in stance.iter().zip(&sole_wrenches) {
            sole.relieve(robot, &poses, e, &mut torques);
        }
        (torques, 0.0)
    };
    Ok(SampleTorques {
        torques,
        sole_wrenches,
        contact_wrench: total,
        reference,
        split,
        cone_excess,
        residual,
    })
}

/// A sample's joint torque is accepted up to this fraction of its effort limit: `check`, which
/// allows nothing beyond the limit, recomputes the torques from the written samples, whose
/// finite differences agree with the generator's to round-off.
pub(crate) const TORQUE_ACCEPT: f64 = 1.0 - 1e-6;

/// A swing slowed for a joint's torque is replanned so that the torque is at most this
/// fraction of the limit (the time-scaling estimate is approximate on a new grid).
pub(crate) const TORQUE_TARGET: f64 = 0.98;

/// The robot's joint effort limits, by degree of freedom.
#[derive(Debug, Clone, Default)]
pub(crate) struct EffortLimits {
    /// `(dof, joint name, limit)` of every degree of freedom with a URDF effort limit.
    limits: Vec<(usize, String, f64)>,
}

/// The joint whose torque is largest against its limit at one sample.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TorqueExcess {
    /// The joint's degree of freedom.
    pub dof: usize,
    /// The joint's URDF name.
    pub joint: String,
    /// Its torque, N·m (N for a prismatic joint), signed.
    pub torque: f64,
    /// Its URDF effort limit.
    pub limit: f64,
}

impl EffortLimits {
    /// The effort limits of `robot`'s joints (none when `enabled` is false).
    pub(crate) fn of(robot: &Robot, enabled: bool) -> Self {
        if !enabled {
            return Self::default();
        }
        Self {
            limits: dof_limits(robot, |j| j.effort_limit),
        }
    }

    /// Whether no joint has a limit to keep.
    pub(crate) fn is_empty(&self) -> bool {
        self.limits.is_empty()
    }

    /// The joint with the largest `|τ| / limit` among `torques`, when it is beyond
    /// [`TORQUE_ACCEPT`] of its limit.
    pub(crate) fn over(&self, torques: &DVector<f64>) -> Option<TorqueExcess> {
        let (dof, name, limit) = self
            .limits
            .iter()
            .max_by(|a, b| (torques[a.0].abs() / a.2).total_cmp(&(torques[b.0].abs() / b.2)))?;
        (torques[*dof].abs() > TORQUE_ACCEPT * limit).then(|| TorqueExcess {
            dof: *dof,
            joint: name.clone(),
            torque: torques[*dof],
            limit: *limit,
        })
    }
}

/// Joint torques of a sample on a stance ([`torques_on`], fast, with its warm starts; with
/// limits, the split kept within them where it can be), with the projector behind an
/// object-safe face: the body tracker holds it without the generator's projector type.
pub(crate) type TorqueModel<'a> = dyn Fn(
        &Robot,
        &RobotMotion,
        &[&SoleCone],
        &mut [WarmStart; 2],
        Option<&EffortLimits>,
    ) -> Result<SampleTorques, PatternError>
    + 'a;

/// The [`TorqueModel`] with `projector` deciding the cones.
pub(crate) fn projecting<P: ConeProjector + ?Sized>(projector: &P) -> Box<TorqueModel<'_>> {
    Box::new(move |robot, motion, stance, warm, limits| {
        torques_on(robot, projector, motion, stance, Some(warm), limits)
    })
}

#[cfg(test)]
mod tests {
    use nalgebra::{Translation3, UnitQuaternion};
    use wrenchwalk_cone::FlatSole;
    use wrenchwalk_distance::AutoProjector;
    use wrenchwalk_kinematics::Twist;

    use super::*;

    /// A deterministic stream in [-1, 1).
    fn stream(seed: u64) -> impl FnMut() -> f64 {
        let mut x = seed;
        move || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    /// The generator's fast torques (warm-started cone tests, the sole wrenches taken off along
    /// the legs' chains) against `sample_torques` (a second Newton–Euler pass with them), on
    /// the fixture robot in random postures and motions, feet flat where they are, in single
    /// and double support: the same torques to 1e-9 relative wherever the two chose the same
    /// split.
    #[test]
    fn the_fast_torques_are_the_second_pass_torques() {
        let urdf = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/robots/paper_humanoid.urdf"
        );
        let robot = Robot::from_urdf_file(urdf).unwrap();
        let soles = [
            robot.link_index("l_sole").unwrap(),
            robot.link_index("r_sole").unwrap(),
        ];
        let projector = AutoProjector::default();
        let mut r = stream(14);
        let mut compared = 0;
        for case in 0..40 {
            let n = robot.dof_count();
            let q = DVector::from_fn(n, |_, _| 0.3 * r());
            let root = Isometry3::from_parts(
                Translation3::new(0.1 * r(), 0.1 * r(), 0.9 + 0.05 * r()),
                UnitQuaternion::from_euler_angles(0.1 * r(), 0.1 * r(), r()),
            );
            let motion = RobotMotion {
                root,
                root_twist: Twist {
                    linear: Vector3::new(r(), r(), r()) * 0.3,
                    angular: Vector3::new(r(), r(), r()) * 0.3,
                },
                root_acceleration: Twist {
                    linear: Vector3::new(r(), r(), r()) * 2.0,
                    angular: Vector3::new(r(), r(), r()) * 2.0,
                },
                qd: DVector::from_fn(n, |_, _| r()),
                qdd: DVector::from_fn(n, |_, _| 5.0 * r()),
                q,
            };
            let poses = robot.forward_kinematics(&motion.root, &motion.q).unwrap();
            let contacts: Vec<Vec<Contact>> = soles
                .iter()
                .map(|&s| {
                    FlatSole::new(0.31, 0.14)
                        .unwrap()
                        .contacts(&poses[s], 0.5)
                        .unwrap()
                        .to_vec()
                })
                .collect();
            let stance: Vec<StanceSole> = soles
                .iter()
                .zip(&contacts)
                .map(|(&link, c)| StanceSole { link, contacts: c })
                .take(1 + case % 2)
                .collect();
            let slow = sample_torques(&robot, &projector, &motion, &stance).unwrap();
            let cones: Vec<SoleCone> = stance
                .iter()
                .map(|s| SoleCone::new(&robot, s.link, s.contacts).unwrap())
                .collect();
            let cones: Vec<&SoleCone> = cones.iter().collect();
            let mut warm = Default::default();
            let fast =
                torques_on(&robot, &projector, &motion, &cones, Some(&mut warm), None).unwrap();
            if slow.split.as_ref().map(|s| s.rule) != fast.split.as_ref().map(|s| s.rule) {
                continue;
            }
            compared += 1;
            let scale = slow.torques.amax().max(1.0);
            let gap = (&slow.torques - &fast.torques).amax();
            assert!(gap <= 1e-9 * scale, "case {case}: {gap:e} of {scale}");
            assert!(slow.residual <= 1e-9 * scale, "case {case}: certificate");
        }
        assert!(compared >= 30, "{compared} of 40 compared");
    }
}
