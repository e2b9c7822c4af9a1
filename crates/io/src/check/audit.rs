//! The audit itself: from a pattern's pelvis poses and joint angles alone, recompute what the
//! robot does and test it, trusting nothing the generator computed.
//!
//! Per sample: forward kinematics gives every link's pose, hence the whole-body CoM and the
//! sole poses; finite differences over time give the CoM's velocity and acceleration and the
//! joints' speeds; the centroidal angular momentum `L` (eq. 6) of those speeds, differenced,
//! gives `L̇`. The soles of the feet the pattern says are in support, with the scenario's sole
//! size and friction, give the contacts; `−w_G + w_L + w_A ∈ W_c` is then decided by Clarabel
//! (an interior-point solver, independent of the native solver the generator uses by default).

use std::collections::BTreeMap;

use rayon::prelude::*;
use std::convert::Infallible;

use crate::{LoadedScenario, PatternRow, PatternTable};
use nalgebra::{DVector, Isometry3, Vector3};
use wrenchwalk_cone::{
    CentroidalState, ConeError, Contact, FlatSole, FrictionModel, Wrench, WrenchCone,
    dynamic_demand,
};
use wrenchwalk_distance::{
    AutoProjector, ClarabelProjector, ConeProjector, ZhengChew, axis_margin_by, ray_interval,
};
use wrenchwalk_kinematics::{Robot, RobotState, Twist, momentum_rates};
use wrenchwalk_terrain::{Surface, Terrain};

use super::jerk::{self, JerkAudit};
use super::landing::{self, LandingAudit};
use super::settings::AuditSettings;
use super::torques::TorqueAudit;
use super::{columns, completeness, footholds, timing, torques};
use crate::error::IoError;

/// What is wrong at a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum FailureKind {
    /// `−w_G + w_L + w_A` lies outside `W_c`: the contacts cannot produce the motion.
    OutsideCone,
    /// A sole corner is below the terrain.
    Penetration,
    /// A sole in support is off the terrain.
    LiftOff,
    /// A sole in support moved.
    SupportSlip,
    /// A joint is beyond its URDF limit.
    JointLimit,
    /// A joint moves faster than its URDF velocity limit.
    JointVelocity,
    /// A swing sole comes down faster than `gait.landing_speed` within `gait.landing_height`
    /// of its foothold.
    LandingSpeed,
    /// A joint's torque (inverse dynamics of the recomputed motion) exceeds its URDF effort
    /// limit.
    JointTorque,
    /// The CoM acceleration columns step faster than the jerk bound between two samples.
    Jerk,
    /// The pattern does not begin with `start` or does not end with `end`: cut short.
    Incomplete,
    /// A phase follows one it cannot follow (the order is start → transfer ⇄ swing → end).
    PhaseOrder,
    /// The first or last sample has a foot in the air.
    NotDoubleSupport,
    /// The first or last sample moves: CoM velocity (or, at the end, acceleration) or a sole.
    NotAtRest,
    /// A time step is longer than the scenario's `gait.time_step` (rows missing), or `t`
    /// does not increase.
    TimeStep,
    /// The CoM columns are not the whole-body CoM of the joint columns.
    ComMismatch,
    /// A sole's columns are not the sole pose of the joint columns.
    SoleMismatch,
    /// The velocity or acceleration columns disagree with the change of the position or
    /// velocity columns.
    DerivativeMismatch,
    /// The footholds disagree with the phase, the footstep plan or where the sole stands.
    FootholdMismatch,
    /// A pose's quaternion columns are not a unit quaternion.
    Quaternion,
    /// The recomputed motion is not finite (huge numbers in the columns).
    NonFinite,
}

impl FailureKind {
    /// The kind's name in reports.
    pub fn name(self) -> &'static str {
        match self {
            FailureKind::OutsideCone => "outside_cone",
            FailureKind::Penetration => "penetration",
            FailureKind::LiftOff => "lift_off",
            FailureKind::SupportSlip => "support_slip",
            FailureKind::JointLimit => "joint_limit",
            FailureKind::JointVelocity => "joint_velocity",
            FailureKind::LandingSpeed => "landing_speed",
            FailureKind::JointTorque => "joint_torque",
            FailureKind::Jerk => "jerk",
            FailureKind::Incomplete => "incomplete",
            FailureKind::PhaseOrder => "phase_order",
            FailureKind::NotDoubleSupport => "not_double_support",
            FailureKind::NotAtRest => "not_at_rest",
            FailureKind::TimeStep => "time_step",
            FailureKind::ComMismatch => "com_mismatch",
            FailureKind::SoleMismatch => "sole_mismatch",
            FailureKind::DerivativeMismatch => "derivative_mismatch",
            FailureKind::FootholdMismatch => "foothold_mismatch",
            FailureKind::Quaternion => "quaternion",
            FailureKind::NonFinite => "non_finite",
        }
    }
}

/// One failed test at one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// Row index in the pattern (0 = first sample).
    pub sample: usize,
    /// Its time, s.
    pub t: f64,
    /// Its phase.
    pub phase: String,
    /// What failed.
    pub kind: FailureKind,
    /// How, in words and numbers.
    pub message: String,
}

/// Per-phase figures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseAudit {
    /// Samples in the phase.
    pub samples: usize,
    /// Smallest stability margin (see [`AuditReport::MARGIN_DEFINITION`]); negative when outside `W_c`.
    pub min_margin: f64,
    /// The sample where it occurs.
    pub min_margin_sample: usize,
    /// Largest distance between the planned CoM (the pattern's columns) and the whole-body
    /// CoM of its joint angles, m.
    pub max_com_deviation: f64,
}

/// The audit's findings.
#[derive(Debug, Clone, PartialEq)]
pub struct AuditReport {
    /// Samples audited.
    pub samples: usize,
    /// Robot mass, kg.
    pub mass: f64,
    /// Per phase, by name.
    pub phases: BTreeMap<String, PhaseAudit>,
    /// Every failure, in sample order.
    pub failures: Vec<Failure>,
    /// Largest |planned − whole-body| CoM difference per axis, m.
    pub com_deviation_max: Vector3<f64>,
    /// Root-mean-square of the same, per axis, m.
    pub com_deviation_rms: Vector3<f64>,
    /// Largest distance between the pattern's sole columns and the soles of its joint angles,
    /// m (informational: the audit uses the latter).
    pub sole_column_mismatch: f64,
    /// Samples where Clarabel did not answer and the native solver (certified) decided.
    pub clarabel_fallbacks: usize,
    /// How the swing feet came down.
    pub landing: LandingAudit,
    /// The largest CoM jerk against its bound.
    pub jerk: JerkAudit,
    /// Peak joint torques against the URDF's effort limits (`None` when the settings skip
    /// the torque pass, [`AuditSettings::torques`]).
    pub torques: Option<TorqueAudit>,
}

impl AuditReport {
    /// How the audit measures a margin.
    pub const MARGIN_DEFINITION: &str = "smallest extra force (N, along ±x, ±y, ±z) or moment (N·m, about ±x, ±y, ±z through the support centroid) that the support contacts could still absorb on top of the recomputed demand −w_G + w_L + w_A, by ray intervals; minus the distance to W_c when outside";

    /// Whether every test held at every sample.
    pub fn passed(&self) -> bool {
        self.failures.is_empty()
    }
}

fn invalid(table: &PatternTable, field: impl Into<String>, message: impl Into<String>) -> IoError {
    IoError::Invalid {
        file: table.file.clone(),
        field: field.into(),
        message: message.into(),
    }
}

/// A pattern whose contacts the cone crate refuses, naming the field.
pub(super) fn refused(table: &PatternTable, field: &str, source: ConeError) -> IoError {
    IoError::Cone {
        file: table.file.clone(),
        field: field.into(),
        source,
    }
}

/// The pattern's joint columns mapped onto the robot's configuration.
fn configurations(table: &PatternTable, robot: &Robot) -> Result<Vec<DVector<f64>>, IoError> {
    let mut dof_of = Vec::new();
    for name in &table.joint_names {
        let dof = robot.dof_index(name).map_err(|_| {
            invalid(
                table,
                name.clone(),
                format!("is not a joint of the robot `{}`", robot.name()),
            )
        })?;
        dof_of.push(dof);
    }
    if let Some(missing) = robot
        .dof_names()
        .find(|n| !table.joint_names.iter().any(|c| c == n))
    {
        return Err(invalid(
            table,
            "header",
            format!("has no column for the robot's joint `{missing}`"),
        ));
    }
    Ok(table
        .rows
        .iter()
        .map(|row| {
            let mut q = robot.zero_configuration();
            for (&dof, &v) in dof_of.iter().zip(&row.joints) {
                q[dof] = v;
            }
            q
        })
        .collect())
}

/// Second derivative on a non-uniform grid (three-point), one-sided at the ends.
fn second_differences(t: &[f64], x: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let n = x.len();
    let at = |k: usize| {
        let (h0, h1) = (t[k] - t[k - 1], t[k + 1] - t[k]);
        2.0 * ((x[k + 1] - x[k]) / h1 - (x[k] - x[k - 1]) / h0) / (h0 + h1)
    };
    if n < 3 {
        return vec![Vector3::zeros(); n];
    }
    (0..n).map(|k| at(k.clamp(1, n - 2))).collect()
}

/// Weights of the derivative at `t[k]` of the parabola through three neighbouring samples
/// (second order on a non-uniform grid; one-sided at the ends): the indices and their weights.
fn derivative_stencil(t: &[f64], k: usize) -> [(usize, f64); 3] {
    let n = t.len();
    let c = k.clamp(1, n - 2);
    let (a, b) = (c - 1, c + 1);
    let (h0, h1) = (t[c] - t[a], t[b] - t[c]);
    if k == a {
        [
            (a, -(2.0 * h0 + h1) / (h0 * (h0 + h1))),
            (c, (h0 + h1) / (h0 * h1)),
            (b, -h0 / (h1 * (h0 + h1))),
        ]
    } else if k == b {
        [
            (a, h1 / (h0 * (h0 + h1))),
            (c, -(h0 + h1) / (h0 * h1)),
            (b, (2.0 * h1 + h0) / (h1 * (h0 + h1))),
        ]
    } else {
        [
            (a, -h1 / (h0 * (h0 + h1))),
            (c, (h1 - h0) / (h0 * h1)),
            (b, h0 / (h1 * (h0 + h1))),
        ]
    }
}

/// The root's twist and the joint rates at sample `k`, by [`derivative_stencil`].
fn rates_at(
    t: &[f64],
    pelvis: &[Isometry3<f64>],
    qs: &[DVector<f64>],
    k: usize,
) -> (Twist, DVector<f64>) {
    let mut linear = Vector3::zeros();
    let mut angular = Vector3::zeros();
    let mut qd = DVector::zeros(qs[k].len());
    for (i, w) in derivative_stencil(t, k) {
        linear += w * pelvis[i].translation.vector;
        // Rotations as small rotation vectors relative to sample k's.
        angular += w * (pelvis[i].rotation * pelvis[k].rotation.inverse()).scaled_axis();
        qd += w * &qs[i];
    }
    (Twist { linear, angular }, qd)
}

/// Margin of a demand already known to be inside: the smallest `λmax` over the twelve axis rays.
/// A ray on which neither solver answers is left out (the margin is a report, the membership
/// test above is the verdict).
fn margin(cone: &WrenchCone, demand: &Wrench) -> f64 {
    let auto = AutoProjector::default();
    let native = ZhengChew::default();
    // A ray neither solver answers leaves that axis out (infinite room), as it always has.
    let Ok(margin) = axis_margin_by(|axis| {
        let ray = ray_interval(&auto, cone, demand, axis)
            .or_else(|_| ray_interval(&native, cone, demand, axis));
        Ok::<f64, Infallible>(ray.map_or(f64::INFINITY, |r| r.room()))
    });
    margin.min()
}

/// What the audit recomputes of every sample from the pelvis poses and joint angles alone.
pub(super) struct Motion {
    times: Vec<f64>,
    /// The pelvis poses of the rows.
    pelvis: Vec<Isometry3<f64>>,
    qs: Vec<DVector<f64>>,
    /// Whole-body CoM by forward kinematics.
    pub(super) com: Vec<Vector3<f64>>,
    /// Its second differences.
    acceleration: Vec<Vector3<f64>>,
    /// The soles' poses by forward kinematics, left and right.
    pub(super) soles: Vec<[Isometry3<f64>; 2]>,
    /// `L̇`, differenced from `L` of the differenced joint speeds.
    rates: Vec<Vector3<f64>>,
}

/// `f` of every sample `0..n`, computed in parallel (each sample's work is its own), in
/// sample order; the error of the first sample that fails, as a loop would give.
fn in_order<T: Send, E: Send>(
    n: usize,
    f: impl Fn(usize) -> Result<T, E> + Sync + Send,
) -> Result<Vec<T>, E> {
    let results: Vec<Result<T, E>> = (0..n).into_par_iter().map(f).collect();
    results.into_iter().collect()
}

impl Motion {
    fn of(
        table: &PatternTable,
        robot: &Robot,
        soles: [(usize, Isometry3<f64>); 2],
    ) -> Result<Self, IoError> {
        let qs = configurations(table, robot)?;
        let n = table.len();
        let times = table.times();
        if let Some(k) = table
            .rows
            .iter()
            .position(|r| !(r.pelvis.quaternion.norm() > ZERO_QUATERNION))
        {
            return Err(invalid(
                table,
                format!(
                    "sample {k} (t = {} s): pelvis_qw..pelvis_qz",
                    table.rows[k].t
                ),
                "is no rotation (a zero quaternion): the pelvis pose cannot be audited",
            ));
        }
        let pelvis: Vec<Isometry3<f64>> = table.rows.iter().map(|r| r.pelvis.isometry()).collect();
        let placed = in_order(n, |k| {
            let poses = robot.forward_kinematics(&pelvis[k], &qs[k])?;
            let com = robot.com_from_poses(&poses)?;
            Ok::<_, IoError>((com, soles.map(|(link, offset)| poses[link] * offset)))
        })?;
        let (com, soles): (Vec<_>, Vec<_>) = placed.into_iter().unzip();
        let acceleration = second_differences(&times, &com);
        let momenta = in_order(n, |k| {
            if n < 3 {
                return Ok::<_, IoError>(Vector3::zeros());
            }
            let (twist, qd) = rates_at(&times, &pelvis, &qs, k);
            Ok(robot
                .centroidal_angular_momentum(RobotState::new(&pelvis[k], &twist, &qs[k], &qd))?)
        })?;
        let rates = if n >= 2 {
            momentum_rates(&times, &momenta)?
        } else {
            vec![Vector3::zeros(); n]
        };
        Ok(Self {
            times,
            pelvis,
            qs,
            com,
            acceleration,
            soles,
            rates,
        })
    }
}

/// The failures found so far, in sample order.
pub(super) struct Findings<'a> {
    rows: &'a [PatternRow],
    failures: Vec<Failure>,
}

impl Findings<'_> {
    /// Records a failure of `kind` at sample `k`.
    pub(super) fn fail(&mut self, k: usize, kind: FailureKind, message: String) {
        self.failures.push(Failure {
            sample: k,
            t: self.rows[k].t,
            phase: self.rows[k].phase.name().to_string(),
            kind,
            message,
        });
    }
}

/// What the audit needs of the scenario, besides the robot.
struct Ground<'a> {
    terrain: &'a Terrain,
    sole: FlatSole,
    friction: f64,
}

/// The feet's names, in the pattern's order (left, right).
pub(super) const SIDES: [&str; 2] = ["left", "right"];

/// A pelvis quaternion no longer than this is no rotation: it cannot be normalised.
const ZERO_QUATERNION: f64 = 1e-9;

/// How far the sole at `b` is from the sole at `a`: the largest distance between their
/// corners (so that a turn in place counts as much as a slide).
pub(super) fn corner_distance(sole: &FlatSole, a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    sole.corners(a)
        .iter()
        .zip(sole.corners(b).iter())
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max)
}

/// A sole's corners against the terrain: none below it, none above it while in support.
fn check_corners(
    ground: &Ground,
    settings: &AuditSettings,
    (k, side, in_support): (usize, usize, bool),
    pose: &Isometry3<f64>,
    findings: &mut Findings,
) {
    for corner in ground.sole.corners(pose) {
        let Some(height) = ground.terrain.height_at(corner.x, corner.y) else {
            if in_support {
                findings.fail(
                    k,
                    FailureKind::LiftOff,
                    format!(
                        "{} sole corner at ({:.3}, {:.3}) is off the terrain while in support",
                        SIDES[side], corner.x, corner.y
                    ),
                );
            }
            continue;
        };
        let gap = corner.z - height;
        if gap < -settings.contact_tolerance {
            findings.fail(
                k,
                FailureKind::Penetration,
                format!(
                    "{} sole corner {:.2} mm below the terrain",
                    SIDES[side],
                    -gap * 1e3
                ),
            );
        } else if in_support && gap > settings.contact_tolerance {
            findings.fail(
                k,
                FailureKind::LiftOff,
                format!(
                    "{} sole corner {:.2} mm above the terrain while in support",
                    SIDES[side],
                    gap * 1e3
                ),
            );
        }
    }
}

/// A support sole stays where it touched down (`start`, remembered per side while in
/// support): no corner moves, so neither a slide nor a turn in place passes.
fn check_slip(
    (ground, settings): (&Ground, &AuditSettings),
    (k, side): (usize, usize),
    pose: &Isometry3<f64>,
    start: &mut Option<Isometry3<f64>>,
    findings: &mut Findings,
) {
    let start = *start.get_or_insert(*pose);
    let moved = corner_distance(&ground.sole, &start, pose);
    if !(moved <= settings.slip_tolerance) {
        findings.fail(
            k,
            FailureKind::SupportSlip,
            format!(
                "{} sole moved {:.2} mm while in support",
                SIDES[side],
                moved * 1e3
            ),
        );
    }
}

/// Every joint within its URDF limits and speed (to the next sample).
fn check_joints(
    robot: &Robot,
    settings: &AuditSettings,
    motion: &Motion,
    k: usize,
    findings: &mut Findings,
) {
    let (qs, times) = (&motion.qs, &motion.times);
    for (dof, name) in robot.dof_names().enumerate() {
        let Some(joint) = robot.dof_joint(dof) else {
            continue;
        };
        let v = qs[k][dof];
        if let Some(l) = joint.limits
            && !l.contains(v, settings.joint_limit_tolerance)
        {
            findings.fail(
                k,
                FailureKind::JointLimit,
                format!(
                    "joint {name} at {v:.4} outside [{:.4}, {:.4}]",
                    l.lower, l.upper
                ),
            );
        }
        if let (Some(limit), true) = (joint.velocity_limit, k + 1 < qs.len()) {
            let speed = (qs[k + 1][dof] - v).abs() / (times[k + 1] - times[k]);
            if speed > limit {
                findings.fail(
                    k,
                    FailureKind::JointVelocity,
                    format!("joint {name} moves at {speed:.2}/s, its limit is {limit}/s"),
                );
            }
        }
    }
}

/// The contacts of the soles in support at a sample (none when both feet are in the air).
fn support_contacts(
    table: &PatternTable,
    ground: &Ground,
    row: &PatternRow,
    soles: &[Isometry3<f64>; 2],
) -> Result<Vec<Contact>, IoError> {
    let mut contacts = Vec::new();
    for side in 0..2 {
        if row.footholds[side].is_some() {
            contacts.extend(
                ground
                    .sole
                    .contacts(&soles[side], ground.friction)
                    .map_err(|e| refused(table, "friction", e))?,
            );
        }
    }
    Ok(contacts)
}

/// Whether the recomputed state and the contacts are finite (the criterion needs them so).
fn finite(state: &CentroidalState, contacts: &[Contact]) -> bool {
    state.com.iter().all(|x| x.is_finite())
        && state.acceleration.iter().all(|x| x.is_finite())
        && state.angular_momentum_rate.iter().all(|x| x.is_finite())
        && contacts
            .iter()
            .all(|c| c.position().iter().all(|x| x.is_finite()))
}

/// The criterion by Clarabel (the native solver, certified, where Clarabel does not answer):
/// the margin, or minus the distance to `W_c` when outside.
struct Stability {
    clarabel: ClarabelProjector,
    native: AutoProjector,
}

/// One sample's stability, decided apart from the others (the samples are decided in
/// parallel, then reported in order).
struct Verdict {
    /// The margin, or minus the distance to `W_c` when outside.
    margin: f64,
    /// Why the sample is outside `W_c`, when it is.
    outside: Option<String>,
    /// Whether Clarabel did not answer and the native solver decided.
    fallback: bool,
}

impl Stability {
    fn verdict(
        &self,
        (table, settings): (&PatternTable, &AuditSettings),
        state: &CentroidalState,
        contacts: &[Contact],
    ) -> Result<Verdict, IoError> {
        let cone = WrenchCone::about_centroid(contacts, FrictionModel::Exact)
            .map_err(|e| refused(table, "contacts", e))?;
        let demand =
            dynamic_demand(state, &cone.reference()).map_err(|e| refused(table, "state", e))?;
        let (projection, fallback) = match self.clarabel.project(&cone, &demand) {
            Ok(p) => (p, false),
            Err(_) => (self.native.project(&cone, &demand)?, true),
        };
        let tolerance = settings.cone_tolerance * demand.norm().max(1.0);
        if projection.distance > tolerance {
            let (a, r) = (state.acceleration, state.angular_momentum_rate);
            Ok(Verdict {
                margin: -projection.distance,
                outside: Some(format!(
                    "−w_G + w_L + w_A is {:.3} outside W_c (CoM acceleration [{:.3}, {:.3}, {:.3}] m/s², L̇ [{:.2}, {:.2}, {:.2}] N·m)",
                    projection.distance, a.x, a.y, a.z, r.x, r.y, r.z
                )),
                fallback,
            })
        } else {
            Ok(Verdict {
                margin: margin(&cone, &demand),
                outside: None,
                fallback,
            })
        }
    }
}

/// The planned CoM (the pattern's columns) against the whole-body CoM, and the sole columns
/// against the soles of the joint angles.
#[derive(Default)]
struct Deviations {
    com_max: Vector3<f64>,
    com_squares: Vector3<f64>,
    sole_columns: f64,
}

impl Deviations {
    fn add(&mut self, row: &PatternRow, com: &Vector3<f64>, soles: &[Isometry3<f64>; 2]) {
        let deviation = (row.com - com).abs();
        self.com_max = self.com_max.sup(&deviation);
        self.com_squares += deviation.component_mul(&deviation);
        for side in 0..2 {
            let column = row.soles[side].isometry();
            self.sole_columns = self
                .sole_columns
                .max((column.translation.vector - soles[side].translation.vector).norm());
        }
    }
}

/// Counts sample `k` into its phase's figures.
fn add_to_phase(
    phases: &mut BTreeMap<String, PhaseAudit>,
    row: &PatternRow,
    k: usize,
    margin: f64,
    com: &Vector3<f64>,
) {
    let entry = phases
        .entry(row.phase.name().to_string())
        .or_insert(PhaseAudit {
            samples: 0,
            min_margin: f64::INFINITY,
            min_margin_sample: k,
            max_com_deviation: 0.0,
        });
    entry.samples += 1;
    if margin < entry.min_margin {
        entry.min_margin = margin;
        entry.min_margin_sample = k;
    }
    entry.max_com_deviation = entry.max_com_deviation.max((row.com - com).norm());
}

/// The sole frames of both feet: link index and offset, left and right.
type SoleFrames = [(usize, Isometry3<f64>); 2];

/// The scenario's ground, its sole frames and the recomputed motion of `table`.
fn recompute<'a>(
    table: &PatternTable,
    loaded: &'a LoadedScenario,
) -> Result<(Ground<'a>, SoleFrames, Motion), IoError> {
    let robot = &loaded.robot;
    let spec = &loaded.scenario.robot;
    let ground = Ground {
        terrain: &loaded.scenario.terrain,
        sole: FlatSole::new(spec.sole_length, spec.sole_width)
            .map_err(|e| refused(table, "robot.sole", e))?,
        friction: loaded.scenario.gait.friction,
    };
    let soles = [
        spec.left_sole.resolve(robot)?,
        spec.right_sole.resolve(robot)?,
    ];
    let motion = Motion::of(table, robot, soles)?;
    Ok((ground, soles, motion))
}

/// The torque pass over the recomputed motion.
fn torque_pass(
    (table, robot, settings): (&PatternTable, &Robot, &AuditSettings),
    ground: &Ground,
    soles: &SoleFrames,
    motion: &Motion,
    findings: &mut Findings,
) -> Result<TorqueAudit, IoError> {
    torques::torques(
        (table, robot, settings),
        (&ground.sole, ground.friction),
        (&motion.times, &motion.pelvis, &motion.qs),
        ([soles[0].0, soles[1].0], &motion.soles),
        findings,
    )
}

/// The torque pass alone, as [`audit`] runs it: the torques and the `joint_torque` failures
/// (for `wrenchwalk init`, which audits its candidate gaits without it and pays for it only on
/// the gait that passes everything else).
pub fn audit_torques(
    table: &PatternTable,
    loaded: &LoadedScenario,
    settings: &AuditSettings,
) -> Result<(TorqueAudit, Vec<Failure>), IoError> {
    settings.validate()?;
    let (ground, soles, motion) = recompute(table, loaded)?;
    let mut findings = Findings {
        rows: &table.rows,
        failures: Vec::new(),
    };
    let torques = torque_pass(
        (table, &loaded.robot, settings),
        &ground,
        &soles,
        &motion,
        &mut findings,
    )?;
    Ok((torques, findings.failures))
}

/// Audits `table` against `loaded` (robot, terrain, sole size, friction).
pub fn audit(
    table: &PatternTable,
    loaded: &LoadedScenario,
    settings: &AuditSettings,
) -> Result<AuditReport, IoError> {
    settings.validate()?;
    let robot = &loaded.robot;
    let (ground, soles, motion) = recompute(table, loaded)?;
    let n = table.len();
    let mut findings = Findings {
        rows: &table.rows,
        failures: Vec::new(),
    };
    let stability = Stability {
        clarabel: ClarabelProjector::default(),
        native: AutoProjector::default(),
    };
    let mut clarabel_fallbacks = 0;
    let mut phases: BTreeMap<String, PhaseAudit> = BTreeMap::new();
    let mut deviations = Deviations::default();
    let mut support_start: [Option<Isometry3<f64>>; 2] = [None, None];
    // The expensive part, the criterion of every sample, is decided in parallel first; the
    // loop below reports each sample's findings in order, as they always were.
    let mass = robot.total_mass();
    let states: Vec<CentroidalState> = (0..n)
        .map(|k| CentroidalState {
            mass,
            com: motion.com[k],
            acceleration: motion.acceleration[k],
            angular_momentum_rate: motion.rates[k],
        })
        .collect();
    let supports: Vec<Result<Vec<Contact>, IoError>> = table
        .rows
        .iter()
        .enumerate()
        .map(|(k, row)| support_contacts(table, &ground, row, &motion.soles[k]))
        .collect();
    let verdicts: Vec<Option<Result<Verdict, IoError>>> = (0..n)
        .into_par_iter()
        .map(|k| match &supports[k] {
            Ok(contacts) if !contacts.is_empty() && finite(&states[k], contacts) => {
                Some(stability.verdict((table, settings), &states[k], contacts))
            }
            _ => None,
        })
        .collect();

    for ((k, row), (support, verdict)) in table
        .rows
        .iter()
        .enumerate()
        .zip(supports.into_iter().zip(verdicts))
    {
        deviations.add(row, &motion.com[k], &motion.soles[k]);
        for side in 0..2 {
            let pose = &motion.soles[k][side];
            let in_support = row.footholds[side].is_some();
            check_corners(
                &ground,
                settings,
                (k, side, in_support),
                pose,
                &mut findings,
            );
            if in_support {
                check_slip(
                    (&ground, settings),
                    (k, side),
                    pose,
                    &mut support_start[side],
                    &mut findings,
                );
            } else {
                support_start[side] = None;
            }
        }
        let contacts = support?;
        check_joints(robot, settings, &motion, k, &mut findings);
        let margin = if !finite(&states[k], &contacts) {
            findings.fail(
                k,
                FailureKind::NonFinite,
                "the recomputed CoM, its acceleration, L̇ or a contact is not finite (huge numbers in the columns?)".into(),
            );
            f64::NEG_INFINITY
        } else if contacts.is_empty() {
            findings.fail(
                k,
                FailureKind::OutsideCone,
                "no foot is in support".to_string(),
            );
            f64::NEG_INFINITY
        } else {
            let verdict = verdict.expect("decided for finite samples in support")?;
            clarabel_fallbacks += usize::from(verdict.fallback);
            if let Some(why) = verdict.outside {
                findings.fail(k, FailureKind::OutsideCone, why);
            }
            verdict.margin
        };
        add_to_phase(&mut phases, row, k, margin, &motion.com[k]);
    }
    let rows = &table.rows;
    completeness::check_phase_order(rows, &mut findings);
    completeness::check_ends_in_double_support(rows, &mut findings);
    completeness::check_ends_at_rest(rows, (&motion, &ground.sole), settings, &mut findings);
    timing::check_time_step(
        rows,
        loaded.scenario.gait.time_step,
        settings,
        &mut findings,
    );
    columns::check_com_columns(rows, &motion, settings, &mut findings);
    columns::check_sole_columns(rows, (&motion, &ground.sole), settings, &mut findings);
    columns::check_derivatives(rows, settings, &mut findings);
    columns::check_quaternions(rows, &mut findings);
    let landing = landing::check_landings(
        rows,
        &motion,
        &loaded.scenario.gait,
        settings,
        &mut findings,
    );
    let placed = loaded.scenario.place_footsteps()?;
    footholds::check_phase_footholds(rows, &placed, &mut findings);
    footholds::check_foothold_placement(
        rows,
        (&motion, &ground.sole),
        &placed,
        settings,
        &mut findings,
    );
    let jerk = jerk::check_jerk(rows, &loaded.scenario.gait, settings, &mut findings);
    let torques = if settings.torques {
        Some(torque_pass(
            (table, robot, settings),
            &ground,
            &soles,
            &motion,
            &mut findings,
        )?)
    } else {
        None
    };
    // Pattern-wide checks report after the per-sample ones: back into sample order.
    findings.failures.sort_by_key(|f| f.sample);
    Ok(AuditReport {
        samples: n,
        mass: robot.total_mass(),
        phases,
        failures: findings.failures,
        com_deviation_max: deviations.com_max,
        com_deviation_rms: (deviations.com_squares / n as f64).map(f64::sqrt),
        sole_column_mismatch: deviations.sole_columns,
        clarabel_fallbacks,
        landing,
        jerk,
        torques,
    })
}
