//! Joint torques of the pattern, for the report: per sample, inverse dynamics of the motion
//! recomputed from the pelvis poses and joint angles (differenced as the rest of the audit
//! differences them) with the contact wrench the motion needs on the soles in support, shared
//! in double support by [`wrenchwalk_pattern::split_contact_wrench`]; per joint, the peak
//! `|τ|` and the sample where it occurs, against the URDF's effort limit.
//!
//! A sample where a joint's `|τ|` exceeds its effort limit by more than
//! [`AuditSettings::torque_tolerance`] (relative) fails as `joint_torque`, naming the joint,
//! the torque and the limit. A joint whose URDF gives no effort is reported, never failed.

use crate::PatternTable;
use nalgebra::{DVector, Isometry3};
use rayon::prelude::*;
use wrenchwalk_cone::FlatSole;
use wrenchwalk_distance::AutoProjector;
use wrenchwalk_kinematics::{JointKind, Robot};
use wrenchwalk_pattern::{StanceSole, sample_torques, sampled_motion};

use super::audit::{FailureKind, Findings};
use super::settings::AuditSettings;
use crate::error::IoError;

/// One joint's peak torque over the pattern.
#[derive(Debug, Clone, PartialEq)]
pub struct JointTorque {
    /// The joint's URDF name.
    pub joint: String,
    /// The largest `|τ|` over the samples, N·m (N for a prismatic joint).
    pub peak: f64,
    /// The sample where it occurs.
    pub sample: usize,
    /// Its time, s.
    pub t: f64,
    /// The URDF's effort limit, when it gives one.
    pub limit: Option<f64>,
}

impl JointTorque {
    /// Peak over limit (`None` without a limit).
    pub fn ratio(&self) -> Option<f64> {
        self.limit.map(|l| self.peak / l)
    }
}

/// The torques of one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueSample {
    /// Row index in the pattern.
    pub sample: usize,
    /// Its time, s.
    pub t: f64,
    /// One torque (N·m) or force (N) per degree of freedom, in the robot's order (signed).
    pub torques: Vec<f64>,
}

/// What the torque pass found.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueAudit {
    /// Per degree of freedom, in the robot's order.
    pub joints: Vec<JointTorque>,
    /// Every sample's torques, in sample order (the samples left out are missing): for the
    /// pictures of `check --out`.
    pub samples: Vec<TorqueSample>,
    /// How far `|τ|` may exceed an effort limit, relative to it
    /// ([`AuditSettings::torque_tolerance`]).
    pub tolerance: f64,
    /// The largest distance of the sole wrenches from their cones over the samples, N or N·m:
    /// zero to solver accuracy for a stable pattern.
    pub max_cone_excess: f64,
    /// The largest base residual with the sole wrenches applied (round-off for a consistent
    /// split; the whole need where no foot is in support), N or N·m.
    pub max_residual: f64,
    /// Samples whose torques could not be computed (times that do not increase, a motion that
    /// overflows, a projection that failed): left out of the peaks, and said so.
    pub skipped: usize,
}

impl TorqueAudit {
    /// What the report says about the torque figures.
    pub const NOTE: &str = "peak |torque| per joint by inverse dynamics (recursive Newton–Euler) of the recomputed motion with the contact wrench on the soles in support (double support: the ankles' torque-minimising split, kept within the friction cones); a sample where |torque| exceeds the joint's URDF effort limit (times 1 + tolerance) fails as joint_torque; joints without an effort limit are reported, never failed";

    /// The joints whose peak exceeds their effort limit (beyond the tolerance).
    pub fn over_limit(&self) -> impl Iterator<Item = &JointTorque> {
        self.joints
            .iter()
            .filter(|j| j.ratio().is_some_and(|r| r > 1.0 + self.tolerance))
    }
}

/// The torques of `table` for `robot`, the soles of `sole_links` with the given sole and
/// friction, from the poses and configurations the audit recomputed; every sample where a
/// joint exceeds its effort limit fails as [`FailureKind::JointTorque`].
pub(super) fn torques(
    (table, robot, settings): (&PatternTable, &Robot, &AuditSettings),
    (sole, friction): (&FlatSole, f64),
    (times, pelvis, qs): (&[f64], &[Isometry3<f64>], &[DVector<f64>]),
    (sole_links, soles): ([usize; 2], &[[Isometry3<f64>; 2]]),
    findings: &mut Findings,
) -> Result<TorqueAudit, IoError> {
    let mut joints: Vec<JointTorque> = robot
        .dof_names()
        .enumerate()
        .map(|(d, name)| JointTorque {
            joint: name.to_owned(),
            peak: 0.0,
            sample: 0,
            t: table.rows.first().map_or(0.0, |r| r.t),
            limit: robot.dof_joint(d).and_then(|j| j.effort_limit),
        })
        .collect();
    let units: Vec<&str> = (0..joints.len())
        .map(|d| match robot.dof_joint(d).map(|j| j.kind) {
            Some(JointKind::Prismatic) => "N",
            _ => "N·m",
        })
        .collect();
    let mut audit = TorqueAudit {
        joints: Vec::new(),
        samples: Vec::with_capacity(table.len()),
        tolerance: settings.torque_tolerance,
        max_cone_excess: 0.0,
        max_residual: 0.0,
        skipped: 0,
    };
    if table.len() < 3 {
        audit.joints = joints;
        return Ok(audit);
    }
    let projector = AutoProjector::default();
    // Each sample's inverse dynamics is its own: computed in parallel, reported in order.
    let outcomes: Vec<Result<Option<_>, IoError>> = (0..table.len())
        .into_par_iter()
        .map(|k| {
            // Times that do not increase: the audit reports them (`time_step`); no motion here.
            let Ok(motion) = sampled_motion(times, pelvis, qs, k) else {
                return Ok(None);
            };
            let mut contacts = Vec::new();
            for side in 0..2 {
                if table.rows[k].footholds[side].is_some() {
                    let c = sole
                        .contacts(&soles[k][side], friction)
                        .map_err(|source| super::audit::refused(table, "friction", source))?;
                    contacts.push((sole_links[side], c));
                }
            }
            let stance: Vec<StanceSole> = contacts
                .iter()
                .map(|(link, c)| StanceSole {
                    link: *link,
                    contacts: c,
                })
                .collect();
            // A motion that overflows: the audit's own checks report it as a failure.
            Ok(sample_torques(robot, &projector, &motion, &stance).ok())
        })
        .collect();
    for ((k, row), outcome) in table.rows.iter().enumerate().zip(outcomes) {
        let Some(sample) = outcome? else {
            audit.skipped += 1;
            continue;
        };
        audit.max_cone_excess = audit.max_cone_excess.max(sample.cone_excess);
        audit.max_residual = audit.max_residual.max(sample.residual);
        for ((j, tau), unit) in joints.iter_mut().zip(sample.torques.iter()).zip(&units) {
            if tau.abs() > j.peak {
                j.peak = tau.abs();
                j.sample = k;
                j.t = row.t;
            }
            if let Some(limit) = j.limit
                && tau.abs() > limit * (1.0 + settings.torque_tolerance)
            {
                findings.fail(
                    k,
                    FailureKind::JointTorque,
                    format!(
                        "joint {} needs {:.1} {unit}, above its URDF effort limit {limit} {unit} \
                         ({:.0} %)",
                        j.joint,
                        tau.abs(),
                        100.0 * tau.abs() / limit
                    ),
                );
            }
        }
        audit.samples.push(TorqueSample {
            sample: k,
            t: row.t,
            torques: sample.torques.iter().copied().collect(),
        });
    }
    audit.joints = joints;
    Ok(audit)
}
