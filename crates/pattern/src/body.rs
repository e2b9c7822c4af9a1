//! The robot as the generator moves it: the pelvis placed so that the planned CoM is the
//! whole-body CoM (or, in the paper's model, §8.3, a point carried fixed at the hip), the legs
//! solved by inverse kinematics, and the angular momentum their motion makes.

use nalgebra::{DVector, Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use wrenchwalk_distance::WarmStart;
use wrenchwalk_kinematics::{Leg, MovingCom, Robot, RobotState, Twist};

use crate::error::PatternError;
use crate::scenario::{HeldJoint, RobotSpec};
use crate::torques::{EffortLimits, SoleCone, TorqueExcess, TorqueModel};
use crate::transfer::{AngularMomentum, ComState};
use wrenchwalk_kinematics::window_motion;

/// A robot with two legs, its pelvis carried so that the CoM sits at a fixed point of the
/// pelvis frame (where it is when standing upright).
#[derive(Debug, Clone)]
pub struct Body {
    /// The kinematic model.
    pub robot: Robot,
    /// Left and right legs.
    pub legs: [Leg; 2],
    /// Total mass, kg.
    pub mass: f64,
    /// The whole-body CoM standing upright, in the pelvis frame.
    pub com_in_pelvis: Vector3<f64>,
    /// The pelvis (root link) orientation of the robot upright facing world +x: the
    /// generator turns it by the walk's yaw ([`RobotSpec::root_orientation`]).
    pub root_orientation: UnitQuaternion<f64>,
    /// CoM height above the soles standing upright (legs straight), m.
    pub standing_height: f64,
    /// Place the pelvis so that the whole-body CoM, not the point fixed in the pelvis frame,
    /// is at the planned CoM (see [`Body::place`]).
    pub whole_body_com: bool,
    /// The CoM with only the legs' joints moving (the generator leaves the others as they
    /// are), for the many evaluations of [`Body::place`].
    pub moving_com: MovingCom,
    /// The configuration the walk starts from: every joint off the legs (arms, waist, head,
    /// toes) stays at its value here all walk long; the legs' values are the first guess of
    /// their inverse kinematics. Each joint is at the scenario's `[robot.posture]` value, or
    /// else at the URDF's zero clamped into the joint's limits (the nearest posture within
    /// limits to the one the URDF draws) (see `rest_configuration`).
    pub rest: DVector<f64>,
}

/// Why a `[robot.posture]` entry cannot be held: the index of the entry, and what is wrong.
pub(crate) type PostureFault = (usize, String);

/// The configuration the generator holds the joints off the legs at (see [`Body::rest`]):
/// the URDF's zero clamped into each joint's limits, then `posture`'s values. An entry naming
/// no joint of the robot, a leg joint (the generator moves those) or a value outside the
/// joint's limits is refused, by its index in `posture`.
pub(crate) fn rest_configuration(
    robot: &Robot,
    legs: &[Leg],
    posture: &[HeldJoint],
) -> Result<DVector<f64>, PostureFault> {
    let mut q = robot.zero_configuration();
    for dof in 0..robot.dof_count() {
        if let Some(l) = robot.dof_joint(dof).and_then(|j| j.limits) {
            q[dof] = q[dof].clamp(l.lower, l.upper);
        }
    }
    let leg_dofs: Vec<usize> = legs.iter().flat_map(|l| l.free_dofs(robot)).collect();
    for (i, held) in posture.iter().enumerate() {
        let Ok(dof) = robot.dof_index(&held.joint) else {
            let what = if robot.joint_index(&held.joint).is_some() {
                "is not a joint that moves on its own (fixed, or mimicking another)"
            } else {
                "names no joint of the URDF"
            };
            return Err((
                i,
                format!("`{}` {what}: name a joint off the legs", held.joint),
            ));
        };
        if leg_dofs.contains(&dof) {
            let leg = legs
                .iter()
                .find(|l| l.free_dofs(robot).contains(&dof))
                .map_or("a", |l| l.name());
            return Err((
                i,
                format!(
                    "`{}` is a joint of the {leg} leg, which the generator moves: leave it out of robot.posture",
                    held.joint
                ),
            ));
        }
        if let Some(l) = robot.dof_joint(dof).and_then(|j| j.limits)
            && !l.contains(held.value, 0.0)
        {
            return Err((
                i,
                format!(
                    "{} is outside the joint's URDF limits [{}, {}]: give a value within them",
                    held.value, l.lower, l.upper
                ),
            ));
        }
        q[dof] = held.value;
    }
    Ok(q)
}

/// How close the whole-body CoM is brought to the planned CoM, m. Tight, so that finite
/// differences of the CoM (an auditor's accelerations over 5 ms steps) stay exact to
/// ~1e-6 m/s².
pub(crate) const COM_TRACKING_TOLERANCE: f64 = 1e-11;

/// Most corrections of the pelvis per placement before tracking is declared failed.
const COM_TRACKING_ITERATIONS: usize = 40;

/// Placements a measured Jacobian serves (Broyden-updated) before it is measured again.
const JACOBIAN_LIFETIME: usize = 25;

/// Pelvis displacement of the forward differences that measure the Jacobian, m: truncation
/// (~1e-6 relative, the legs' curvature times this) and round-off (~1e-10) both far below the
/// 1 % a Broyden estimate drifts to.
const JACOBIAN_STEP: f64 = 1e-6;

/// What whole-body CoM tracking carries from one placement to the next: the pelvis's offset
/// from where the paper's model puts it, and a Broyden estimate of how the whole-body CoM moves
/// with the pelvis (legs re-solved, soles fixed), so that a warm start converges in one or two
/// corrections.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComTracking {
    /// Pelvis translation minus the paper model's, world frame, m.
    pub offset: Vector3<f64>,
    /// Estimated `∂ CoM / ∂ pelvis translation`.
    pub jacobian: Matrix3<f64>,
    /// The planned CoM `offset` was found for, from which the next placement predicts its
    /// first guess (`None`: no prediction).
    pub com: Option<Vector3<f64>>,
    /// Placements left before the Jacobian is measured again by finite differences (0: at
    /// the next correction). A Broyden estimate alone drifts to ~1 % error, and each
    /// correction then gains only two digits; a measured one gains five or more.
    pub fresh: usize,
}

impl Default for ComTracking {
    fn default() -> Self {
        Self {
            offset: Vector3::zeros(),
            // The legs' CoM moves about half as far as the pelvis when the feet stay put.
            jacobian: Matrix3::identity() * 0.85,
            com: None,
            fresh: 0,
        }
    }
}

impl ComTracking {
    /// The tracking state that reproduces `posture` for the planned CoM `com`.
    pub fn from_posture(body: &Body, posture: &Posture, com: &Vector3<f64>) -> Self {
        let model = com - posture.pelvis.rotation * body.com_in_pelvis;
        Self {
            offset: posture.pelvis.translation.vector - model,
            com: Some(*com),
            ..Self::default()
        }
    }
}

impl Body {
    /// Builds the body from a loaded robot and the scenario's robot section.
    pub fn new(robot: Robot, spec: &RobotSpec) -> Result<Self, PatternError> {
        let [left, right] = spec.leg_specs();
        let legs = [robot.leg(&left)?, robot.leg(&right)?];
        let q = rest_configuration(&robot, &legs, &spec.posture).map_err(|(i, message)| {
            PatternError::InvalidParameter {
                name: "robot.posture",
                message: format!("{}: {message}", spec.posture[i].joint),
            }
        })?;
        // Upright: the root link turned so that the robot's up is the world's.
        let root_orientation = spec.root_orientation;
        let pelvis = Isometry3::from_parts(Translation3::identity(), root_orientation);
        let com = robot.center_of_mass(&pelvis, &q)?;
        let left = legs[0].sole_pose(&robot, &pelvis, &q)?;
        let right = legs[1].sole_pose(&robot, &pelvis, &q)?;
        let sole_z = 0.5 * (left.translation.vector.z + right.translation.vector.z);
        let leg_joints: Vec<usize> = legs
            .iter()
            .flat_map(|l| l.free_joints().iter().copied())
            .collect();
        let moving_com = robot.moving_com(&leg_joints, &q)?;
        Ok(Self {
            moving_com,
            rest: q,
            mass: robot.total_mass(),
            robot,
            legs,
            com_in_pelvis: root_orientation.inverse_transform_vector(&com),
            root_orientation,
            standing_height: com.z - sole_z,
            whole_body_com: true,
        })
    }

    /// The pelvis pose and joint angles that put the CoM at `com` with the trunk upright,
    /// facing `yaw`, and the soles at `soles`; `q` is the starting guess and receives the
    /// answer. With [`Body::whole_body_com`] the pelvis is moved (by `tracking.offset`, refined
    /// here by quasi-Newton steps) until the whole-body CoM of the solved posture is within
    /// `COM_TRACKING_TOLERANCE` (1e-11 m) of `com`: the swinging leg and the bending knees no
    /// longer drag the true CoM off the plan. Without it, the paper's model: the CoM fixed at
    /// the hip.
    pub fn place(
        &self,
        com: &Vector3<f64>,
        yaw: f64,
        soles: &[Isometry3<f64>; 2],
        q: &mut DVector<f64>,
        tracking: &mut ComTracking,
    ) -> Result<Isometry3<f64>, PatternError> {
        let model = self.pelvis_for(com, yaw);
        if !self.whole_body_com {
            self.solve(&model, soles, q)?;
            return Ok(model);
        }
        let at = |offset: &Vector3<f64>| {
            let mut p = model;
            p.translation.vector += offset;
            p
        };
        // First guess: the model's pelvis moves with the planned CoM by `Δ`, which moves the
        // whole-body CoM by about `J Δ`; the offset makes up the rest, `J⁻¹ Δ − Δ`.
        if let Some(previous) = tracking.com {
            let delta = com - previous;
            if let Some(step) = tracking.jacobian.lu().solve(&delta)
                && (step - delta).norm() <= 3.0 * delta.norm()
            {
                tracking.offset += step - delta;
            }
        }
        tracking.com = Some(*com);
        tracking.fresh = tracking.fresh.saturating_sub(1);
        let mut pelvis = at(&tracking.offset);
        self.solve(&pelvis, soles, q)?;
        let mut error = com - self.moving_com.center_of_mass(&self.robot, &pelvis, q)?;
        for _ in 0..COM_TRACKING_ITERATIONS {
            if error.norm() <= COM_TRACKING_TOLERANCE {
                return Ok(pelvis);
            }
            if tracking.fresh == 0 {
                tracking.jacobian = self.measure_jacobian(&pelvis, soles, q)?;
                tracking.fresh = JACOBIAN_LIFETIME;
            }
            // The true Jacobian's singular values lie near 0.5–1: a quasi-Newton step much
            // longer than the error means the estimate has degenerated; fall back to it.
            let step = match tracking.jacobian.lu().solve(&error) {
                Some(step) if step.norm() <= 3.0 * error.norm() => step,
                _ => {
                    tracking.jacobian = ComTracking::default().jacobian;
                    error / 0.85
                }
            };
            tracking.offset += step;
            pelvis = at(&tracking.offset);
            self.solve(&pelvis, soles, q)?;
            let next = com - self.moving_com.center_of_mass(&self.robot, &pelvis, q)?;
            // Broyden's update: the CoM moved by `error − next` for a pelvis step `step`.
            let moved = error - next;
            let s2 = step.norm_squared();
            if next.norm() >= error.norm() {
                tracking.jacobian = ComTracking::default().jacobian;
                tracking.fresh = 0;
            } else if s2 > 0.0 {
                tracking.jacobian += (moved - tracking.jacobian * step) * step.transpose() / s2;
            }
            // A correction that gained fewer than three digits where the map is linear (the
            // error small, ~1e-5 m or less) and far from round-off: the estimate has drifted;
            // measure it at the next correction.
            if next.norm() > 1e-3 * error.norm()
                && error.norm() < 1e-5
                && next.norm() > 1e3 * COM_TRACKING_TOLERANCE
            {
                tracking.fresh = 0;
            }
            error = next;
        }
        if error.norm() <= COM_TRACKING_TOLERANCE {
            return Ok(pelvis);
        }
        Err(PatternError::Infeasible {
            message: format!(
                "the whole-body CoM could not be brought to the planned CoM ({:.2e} m off after {COM_TRACKING_ITERATIONS} corrections of the pelvis)",
                error.norm()
            ),
        })
    }

    /// `∂ CoM / ∂ pelvis translation` at `pelvis` with the legs re-solved for `soles`, by
    /// forward differences; `q` is the solved posture there (left unchanged).
    fn measure_jacobian(
        &self,
        pelvis: &Isometry3<f64>,
        soles: &[Isometry3<f64>; 2],
        q: &DVector<f64>,
    ) -> Result<Matrix3<f64>, PatternError> {
        let base = self.moving_com.center_of_mass(&self.robot, pelvis, q)?;
        let mut jacobian = Matrix3::zeros();
        for axis in 0..3 {
            let mut moved = *pelvis;
            moved.translation.vector[axis] += JACOBIAN_STEP;
            let mut probe = q.clone();
            self.solve(&moved, soles, &mut probe)?;
            let com = self
                .moving_com
                .center_of_mass(&self.robot, &moved, &probe)?;
            jacobian.set_column(axis, &((com - base) / JACOBIAN_STEP));
        }
        Ok(jacobian)
    }

    /// The pelvis pose that puts the CoM at `com` with the trunk upright, facing `yaw`.
    pub fn pelvis_for(&self, com: &Vector3<f64>, yaw: f64) -> Isometry3<f64> {
        let rotation = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw) * self.root_orientation;
        Isometry3::from_parts(
            Translation3::from(com - rotation * self.com_in_pelvis),
            rotation,
        )
    }

    /// The heading of the robot whose pelvis (root link) is at `pelvis`: the yaw of its
    /// forward axis seen from above.
    pub fn pelvis_yaw(&self, pelvis: &Isometry3<f64>) -> f64 {
        let forward = if self.root_orientation == UnitQuaternion::identity() {
            pelvis.rotation * Vector3::x()
        } else {
            pelvis.rotation * (self.root_orientation.inverse() * Vector3::x())
        };
        forward.y.atan2(forward.x)
    }

    /// Joint angles putting the soles at `soles` (left, right) with the pelvis at `pelvis`;
    /// `q` is the starting guess and receives the answer.
    pub fn solve(
        &self,
        pelvis: &Isometry3<f64>,
        soles: &[Isometry3<f64>; 2],
        q: &mut DVector<f64>,
    ) -> Result<(), PatternError> {
        for (leg, sole) in self.legs.iter().zip(soles) {
            leg.solve(&self.robot, pelvis, sole, q)?;
        }
        Ok(())
    }
}

/// The pose the generator commands at one instant: pelvis, soles, joints.
#[derive(Debug, Clone, PartialEq)]
pub struct Posture {
    /// Pelvis (root link) pose, world.
    pub pelvis: Isometry3<f64>,
    /// Left and right sole poses, world.
    pub soles: [Isometry3<f64>; 2],
    /// Joint configuration, in the robot's degree-of-freedom order.
    pub q: DVector<f64>,
    /// Centroidal angular momentum `L` at this instant (from the finite-difference velocities
    /// of the step that arrived here).
    pub angular_momentum: Vector3<f64>,
}

/// A committed posture's pelvis offset (see [`ComTracking`]), and where it stood on the
/// phase's path.
#[derive(Debug, Clone, Copy)]
struct Committed {
    offset: Vector3<f64>,
    com: Vector3<f64>,
    soles: [Isometry3<f64>; 2],
    /// Length of the phase's path up to here, in the space of (CoM, left sole, right sole)
    /// positions: the parameter the offset is extrapolated in.
    arc: f64,
}

impl Committed {
    /// The distance from this posture's (CoM, soles) to `com`, `soles`.
    fn distance_to(&self, com: &Vector3<f64>, soles: &[Isometry3<f64>; 2]) -> f64 {
        let step = |a: &Isometry3<f64>, b: &Isometry3<f64>| {
            (a.translation.vector - b.translation.vector).norm_squared()
        };
        ((com - self.com).norm_squared()
            + step(&soles[0], &self.soles[0])
            + step(&soles[1], &self.soles[1]))
        .sqrt()
    }
}

/// Tracks the body through a phase: solves IK for each candidate CoM state and gives the
/// angular-momentum rate of eq. (6) by finite differences. With `enabled = false`, `L̇ = 0`
/// (the criterion without `w_A`).
pub struct BodyTracker<'a> {
    body: &'a Body,
    /// Sole poses as a function of the phase's progress in `[0, 1]` (fixed in a transfer).
    pub soles: [Isometry3<f64>; 2],
    /// Pelvis yaw at the phase's start and end; interpolated by progress.
    pub yaw: (f64, f64),
    /// The phase's path: start and end CoM, for the progress of a state.
    pub path: (Vector3<f64>, Vector3<f64>),
    enabled: bool,
    tracking: std::cell::Cell<ComTracking>,
    /// The last three committed postures (older first), to extrapolate the pelvis offset.
    history: [Option<Committed>; 3],
    last: Posture,
    candidate: Option<Posture>,
    /// Committed postures, one per committed state.
    pub postures: Vec<Posture>,
    /// The joint-torque test of [`AngularMomentum::admissible`] (`None`: every candidate).
    torque: Option<TorqueGuard<'a>>,
    /// The sample before [`Self::last`] (pelvis, joints) and the time from it to `last`.
    before: Option<(Isometry3<f64>, DVector<f64>, f64)>,
}

/// What a transfer's joint torques are kept within: the torque model, the joints' effort
/// limits and the stance's soles (both feet, fixed through a transfer), and the candidates
/// refused so far.
pub(crate) struct TorqueGuard<'a> {
    /// The joint torques of a sample.
    pub model: &'a TorqueModel<'a>,
    /// The limits kept.
    pub limits: &'a EffortLimits,
    /// The left and right soles in support.
    pub stance: [SoleCone; 2],
    /// The first candidate refused for a joint's torque (the joint at the sample before it).
    pub first_refused: Option<TorqueExcess>,
    /// The last one.
    pub last_refused: Option<TorqueExcess>,
    /// Warm starts of the two feet's cone tests, from one candidate to the next.
    pub warm: [WarmStart; 2],
    /// Where the phase's frame origin is in the world (for the messages).
    pub to_world: Vector3<f64>,
}

/// Why no slower motion brings a posture's torque within its limit (the robot at rest there,
/// `posture` (e.g. "in this posture"), with the CoM at `com` (world), already needs `excess`).
pub(crate) fn static_torque_error(
    excess: &TorqueExcess,
    com: &Vector3<f64>,
    posture: &str,
) -> PatternError {
    PatternError::JointTorque {
        joint: excess.joint.clone(),
        torque: excess.torque,
        limit: excess.limit,
        message: format!(
            "that much with the robot at rest {posture} (CoM at ({:.3}, {:.3}, {:.3})), \
             so no slower motion helps: raise gait.com_height (bend the knees less), bring the \
             footholds closer, or raise the joint's effort in the URDF if the robot allows it \
             (gait.torque_limits = false turns the test off)",
            com.x, com.y, com.z
        ),
    }
}

impl<'a> BodyTracker<'a> {
    /// Starts at `start` (already solved); `enabled` turns the angular term on.
    pub fn new(
        body: &'a Body,
        start: Posture,
        path: (Vector3<f64>, Vector3<f64>),
        yaw: (f64, f64),
        enabled: bool,
    ) -> Self {
        Self {
            body,
            soles: start.soles,
            yaw,
            path,
            enabled,
            tracking: std::cell::Cell::new(ComTracking::from_posture(body, &start, &path.0)),
            history: [None; 3],
            last: start,
            candidate: None,
            postures: Vec::new(),
            torque: None,
            before: None,
        }
    }

    /// Keeps the joints' torques within `guard`'s limits: a candidate whose torques at the
    /// sample before it (the last committed one, differenced over it, the one before and the
    /// candidate, as `check` differences the pattern) pass a limit is refused (see
    /// [`AngularMomentum::admissible`]). `before` is the sample before the start posture and
    /// the time from it to the start (`None`: the start is taken at rest).
    pub(crate) fn with_torque_guard(
        mut self,
        guard: TorqueGuard<'a>,
        before: Option<(Isometry3<f64>, DVector<f64>, f64)>,
    ) -> Self {
        self.torque = Some(guard);
        self.before = before;
        self
    }

    /// The torque guard, with what it refused.
    pub(crate) fn torque_guard(&self) -> Option<&TorqueGuard<'a>> {
        self.torque.as_ref()
    }

    /// The last committed posture.
    pub fn last(&self) -> &Posture {
        &self.last
    }

    fn progress(&self, com: &Vector3<f64>) -> f64 {
        let (a, b) = self.path;
        let len2 = (b - a).norm_squared();
        if len2 == 0.0 {
            1.0
        } else {
            ((com - a).dot(&(b - a)) / len2).clamp(0.0, 1.0)
        }
    }

    fn yaw_at(&self, com: &Vector3<f64>) -> f64 {
        let s = self.progress(com);
        self.yaw.0 + s * angle_diff(self.yaw.1, self.yaw.0)
    }

    /// Adds to the tracking offset what moving the soles from `from` to `to` will ask of it:
    /// along a swing the feet move on a smooth path, so the offset changes by about the last
    /// committed change scaled by how far the feet move now along the feet's last displacement
    /// (a secant along the path). Nothing when the feet did not move (transfers), where the
    /// CoM's own motion is predicted by [`Body::place`].
    fn predict_for_feet(
        &self,
        tracking: &mut ComTracking,
        from: &[Isometry3<f64>; 2],
        to: &[Isometry3<f64>; 2],
    ) {
        let [_, Some(c0), Some(c1)] = self.history else {
            return;
        };
        let (o0, s0, o1, s1) = (c0.offset, c0.soles, c1.offset, c1.soles);
        let moved = |a: &[Isometry3<f64>; 2], b: &[Isometry3<f64>; 2]| {
            [0, 1].map(|i| b[i].translation.vector - a[i].translation.vector)
        };
        let last = moved(&s0, &s1);
        let now = moved(from, to);
        let norm2 = last[0].norm_squared() + last[1].norm_squared();
        if norm2 > 0.0 {
            let ratio = (now[0].dot(&last[0]) + now[1].dot(&last[1])) / norm2;
            tracking.offset += ratio * (o1 - o0);
        }
    }

    /// Sets the tracking offset for a posture at `com`, `soles` by quadratic extrapolation
    /// along the phase's path from the last three committed offsets (their error is third
    /// order in the step, ~1e-9 m against ~1e-7 m for the first-order predictions, so that a
    /// placement usually needs a single correction). False, leaving `tracking` alone, before
    /// three postures are committed or when they do not advance along the path.
    fn predict_along_path(
        &self,
        tracking: &mut ComTracking,
        com: &Vector3<f64>,
        soles: &[Isometry3<f64>; 2],
    ) -> bool {
        let [Some(c0), Some(c1), Some(c2)] = self.history else {
            return false;
        };
        let (a0, a1, a2) = (c0.arc, c1.arc, c2.arc);
        if !(a1 - a0 > PATH_EPSILON && a2 - a1 > PATH_EPSILON) {
            return false;
        }
        let a = a2 + c2.distance_to(com, soles);
        let l0 = (a - a1) * (a - a2) / ((a0 - a1) * (a0 - a2));
        let l1 = (a - a0) * (a - a2) / ((a1 - a0) * (a1 - a2));
        let l2 = (a - a0) * (a - a1) / ((a2 - a0) * (a2 - a1));
        tracking.offset = l0 * c0.offset + l1 * c1.offset + l2 * c2.offset;
        // The offset is predicted: no first-order prediction on top.
        tracking.com = None;
        true
    }

    /// Solves the posture for a CoM at `com` with the soles at `soles`, and its centroidal
    /// angular momentum when the CoM moves at `com_velocity` and the soles follow `next_soles`
    /// an instant later (`VELOCITY_PROBE`, 0.1 ms). Joint velocities are those of that
    /// instantaneous motion, from the legs' Jacobians ([`Robot::com_following_rates`]; by a
    /// placement an instant ahead where the legs are stretched), not from the previous sample:
    /// a backward difference lags the motion by half a step and makes `L̇` spike when steps
    /// change length.
    ///
    /// [`Robot::com_following_rates`]: wrenchwalk_kinematics::Robot::com_following_rates
    pub fn posture(
        &self,
        com: &Vector3<f64>,
        com_velocity: &Vector3<f64>,
        soles: [Isometry3<f64>; 2],
        next_soles: [Isometry3<f64>; 2],
    ) -> Result<Posture, PatternError> {
        let mut q = self.last.q.clone();
        let mut tracking = self.tracking.get();
        if !self.predict_along_path(&mut tracking, com, &soles) {
            self.predict_for_feet(&mut tracking, &self.last.soles, &soles);
        }
        let pelvis = self
            .body
            .place(com, self.yaw_at(com), &soles, &mut q, &mut tracking)?;
        self.tracking.set(tracking);
        let moving = com_velocity.norm() > 0.0 || soles != next_soles;
        let angular_momentum = if self.enabled && moving {
            let h = VELOCITY_PROBE;
            let ahead = com + h * com_velocity;
            let turn = angle_diff(self.yaw_at(&ahead), self.yaw_at(com)) / h;
            let sole_twists = [0, 1].map(|i| Twist {
                linear: (next_soles[i].translation.vector - soles[i].translation.vector) / h,
                angular: (next_soles[i].rotation * soles[i].rotation.inverse()).scaled_axis() / h,
            });
            let momentum = if self.body.whole_body_com {
                self.body
                    .robot
                    .com_following_rates(
                        &self.body.legs,
                        &pelvis,
                        &q,
                        &Vector3::new(0.0, 0.0, turn),
                        com_velocity,
                        &sole_twists,
                    )
                    .map(|rates| {
                        // The exact `∂ CoM / ∂ pelvis` comes with the rates: the next
                        // placement's Newton steps use it instead of an estimate.
                        let mut exact = self.tracking.get();
                        exact.jacobian = rates.com_jacobian;
                        exact.fresh = JACOBIAN_LIFETIME;
                        self.tracking.set(exact);
                        rates.angular_momentum
                    })
            } else {
                // The paper's model: the pelvis carries the CoM point rigidly.
                let angular = Vector3::new(0.0, 0.0, turn);
                let root = Twist {
                    linear: com_velocity + angular.cross(&(pelvis.translation.vector - com)),
                    angular,
                };
                let robot = &self.body.robot;
                robot
                    .leg_joint_rates(&self.body.legs, &pelvis, &q, &root, &sole_twists)
                    .and_then(|qd| {
                        robot.centroidal_angular_momentum(RobotState::new(&pelvis, &root, &q, &qd))
                    })
            };
            match momentum {
                Ok(l) => l,
                // Stretched legs (standing upright): the rates are not determined by the
                // Jacobians; difference a placement an instant ahead instead.
                Err(_) => {
                    let mut q_ahead = q.clone();
                    self.predict_for_feet(&mut tracking, &soles, &next_soles);
                    let pelvis_ahead = self.body.place(
                        &ahead,
                        self.yaw_at(&ahead),
                        &next_soles,
                        &mut q_ahead,
                        &mut tracking,
                    )?;
                    let twist = Twist {
                        linear: (pelvis_ahead.translation.vector - pelvis.translation.vector) / h,
                        angular: (pelvis_ahead.rotation * pelvis.rotation.inverse()).scaled_axis()
                            / h,
                    };
                    let qd = (&q_ahead - &q) / h;
                    self.body
                        .robot
                        .centroidal_angular_momentum(RobotState::new(&pelvis, &twist, &q, &qd))?
                }
            }
        } else {
            Vector3::zeros()
        };
        Ok(Posture {
            pelvis,
            soles,
            q,
            angular_momentum,
        })
    }

    /// Commits a posture computed by [`Self::posture`].
    pub fn commit_posture(&mut self, posture: Posture) {
        // The last placement was this posture's (a candidate is committed right after it is
        // placed), so the tracking state holds its offset.
        // Without whole-body tracking there is no offset to extrapolate.
        let tracking = self.tracking.get();
        let committed = tracking.com.map(|com| Committed {
            offset: tracking.offset,
            com,
            soles: posture.soles,
            arc: self.history[2].map_or(0.0, |last| {
                last.arc + last.distance_to(&com, &posture.soles)
            }),
        });
        self.history = [self.history[1], self.history[2], committed];
        self.last = posture.clone();
        self.postures.push(posture);
    }
}

impl AngularMomentum for BodyTracker<'_> {
    fn rate(&mut self, candidate: &ComState, dt: f64) -> Result<Vector3<f64>, PatternError> {
        let posture = self.posture(
            &candidate.position,
            &candidate.velocity,
            self.soles,
            self.soles,
        )?;
        let rate = if dt > 0.0 {
            (posture.angular_momentum - self.last.angular_momentum) / dt
        } else {
            Vector3::zeros()
        };
        self.candidate = Some(posture);
        Ok(rate)
    }

    fn commit(&mut self, state: &ComState, dt: f64) -> Result<(), PatternError> {
        // `rate` was asked about this very state just before (the transfer commits only the
        // candidate it checked); recompute if not.
        let posture = match self.candidate.take() {
            Some(p) => p,
            None => self.posture(&state.position, &state.velocity, self.soles, self.soles)?,
        };
        if self.torque.is_some() {
            self.before = Some((self.last.pelvis, self.last.q.clone(), dt));
        }
        self.commit_posture(posture);
        Ok(())
    }

    fn admissible(
        &mut self,
        _candidate: &ComState,
        _acceleration: &Vector3<f64>,
        dt: f64,
    ) -> Result<bool, PatternError> {
        let (Some(guard), Some(next)) = (self.torque.as_mut(), self.candidate.as_ref()) else {
            return Ok(true);
        };
        if !(dt > 0.0) {
            return Ok(true);
        }
        let last = &self.last;
        // Without a sample before the start, the start is at rest: the one before it the same.
        let (pelvis0, q0, dt0) = match &self.before {
            Some((p, q, d)) if *d > 0.0 => (p, q, *d),
            _ => (&last.pelvis, &last.q, dt),
        };
        let motion = window_motion([
            (-dt0, pelvis0, q0),
            (0.0, &last.pelvis, &last.q),
            (dt, &next.pelvis, &next.q),
        ]);
        let [left, right] = &guard.stance;
        let robot = &self.body.robot;
        let stance = [left, right];
        let torques = (guard.model)(robot, &motion, &stance, &mut guard.warm, Some(guard.limits))?;
        let Some(excess) = guard.limits.over(&torques.torques) else {
            return Ok(true);
        };
        // Refused: unless the posture alone needs too much, a gentler acceleration may do.
        let at_rest = wrenchwalk_kinematics::RobotMotion::at_rest(last.pelvis, last.q.clone());
        let still = (guard.model)(
            robot,
            &at_rest,
            &stance,
            &mut guard.warm,
            Some(guard.limits),
        )?;
        if let Some(still) = guard.limits.over(&still.torques) {
            let com = self.body.robot.center_of_mass(&last.pelvis, &last.q)? + guard.to_world;
            return Err(static_torque_error(&still, &com, "in this posture"));
        }
        guard.first_refused.get_or_insert_with(|| excess.clone());
        guard.last_refused = Some(excess);
        Ok(false)
    }
}

/// Committed postures closer than this along the path (m) do not define an extrapolation.
const PATH_EPSILON: f64 = 1e-9;

/// The instant, s, over which joint velocities are differenced in space along the motion.
pub(crate) const VELOCITY_PROBE: f64 = 1e-4;

/// `a − b` wrapped to `(−π, π]`.
pub(crate) fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}
