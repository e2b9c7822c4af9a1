//! The closed-loop stabiliser of a replay: CoM feedback turned into a contact wrench the
//! support can bear, and that wrench into joint torques fed forward to the servos.
//!
//! The scheme is the wrench-distribution chain of Caron et al. 2019 ("Stair climbing
//! stabilization of the HRP-4 humanoid robot using whole-body admittance control", ICRA),
//! with its two known approximations removed: the contact wrench cone is the exact one (not a
//! linearised friction pyramid), and the projection that keeps the command feasible is the
//! native solver's nearest point of that cone about the contacts' centroid (not a QP about the
//! world origin). At every physics step:
//! 1. **Desired wrench.** The contact wrench the reference motion needs (the base residual of
//!    inverse dynamics of the reference's sampled motion, that is the plan's `−w_G + w_L +
//!    w_A` for the whole body), plus a CoM feedback force `m (k_p (c* − c) + k_d (ċ* − ċ))`
//!    acting at the measured CoM `c` (its velocity `ċ` from the bodies' momenta).
//! 2. **Feasible wrench.** The contacts are the feet's contact points with the terrain as the
//!    physics engine found them this step (points, normals, the scenario's friction), so a
//!    foot rocking on an edge or not yet landed bears what it really can. The desired wrench
//!    is projected onto their exact contact wrench cone: the nearest feasible wrench, and with
//!    it one force per contact inside its friction cone (the projection's certificate). The
//!    certificate is one decomposition among many, and an arbitrary one: it may hold a foot
//!    the plan is unloading at its friction limit, and jump by hundreds of newtons between
//!    two steps when a contact point comes or goes. Fed forward, either makes a foot slide
//!    (measured on TALOS: 12 mm; on slope set 2, slips that moved between 1.4 and 7.5 mm with
//!    perturbations of 1e-8 in the pattern). So the forces commanded are instead the ones
//!    nearest an even sharing of the wrench (least squares, each contact asked for friction
//!    in proportion to its load) that make the same wrench with every contact within
//!    [`crate::FRICTION_RESERVE`] of its friction, or within the least share that allows the
//!    wrench (the `spread` module): a strictly convex problem, so they are unique and move
//!    continuously with the wish and the contacts.
//! 3. **Joint torques.** Those forces act on the feet's links in an inverse-dynamics pass of
//!    the reference motion; its joint torques are fed forward to the position servos as an
//!    offset of their targets, `q* + τ/k`, so that each servo's spring exerts `τ` at the
//!    reference angle (the way position-controlled humanoids take torque feed-forward).
//!
//! With no contact (both feet in the air) nothing is fed forward. Mimic joints are servoed
//! without feed-forward (their leader's torque carries their load in the inverse dynamics).

use nalgebra::{DVector, Isometry3, Vector3};
use rapier3d_f64::prelude::*;
use wrenchwalk_cone::{Contact, FrictionModel, GRAVITY, Wrench, WrenchCone, shift_reference};
use wrenchwalk_distance::{AutoProjector, ConeProjector, WarmStart};
use wrenchwalk_kinematics::{ExternalWrench, Robot, RobotMotion, sampled_motion};

use crate::articulation::{Articulation, from_pose};
use crate::error::{Result, SimError};
use crate::readout::TOUCHING;
use crate::reference::Reference;
use crate::spread::{reserved_forces, spread};

/// Default CoM feedback stiffness `k_p`, 1/s²: the CoM error's natural frequency `√k_p` =
/// 4.5 rad/s, a little above the fixture robot's pendulum frequency `ω = √(g/h)` ≈ 3.7 rad/s
/// at h = 0.72 m, so that the feedback outruns the fall it corrects. Caron et al.'s DCM
/// feedback on HRP-4, `c̈ = ω (k ξ_err + ċ_err)` with `ξ = c + ċ/ω` and k = 3, is in these
/// terms `k_p = k ω` ≈ 11 and `k_d = k + ω` ≈ 6.7; ours is about twice as stiff, for servos
/// that give way more than HRP-4's. At 5 cm of error it asks for 0.05 · 20 · 75 kg = 75 N of
/// horizontal force, a ZMP shift of 7 cm at h = 0.72 m: within a sole.
pub const DEFAULT_COM_STIFFNESS: f64 = 20.0;

/// Default CoM feedback damping `k_d`, 1/s: `2 √k_p`, critically damped.
pub const DEFAULT_COM_DAMPING: f64 = 9.0;

/// Default [`Stabiliser::moment_length`], m: about half a sole's length (the fixture's soles
/// are 0.31 m long; TALOS's 0.2 m), the weighting Caron et al. suggest.
pub const DEFAULT_MOMENT_LENGTH: f64 = 0.1;

/// Largest CoM feedback gains accepted, `k_p` 1/s² and `k_d` 1/s: at `k_p` = 10⁴ a 1 mm error
/// already asks for an acceleration of g.
pub const MAX_COM_GAIN: f64 = 1e4;

/// The stabiliser's gains (see the module's documentation for what it does).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stabiliser {
    /// CoM feedback stiffness `k_p`, 1/s² ([`DEFAULT_COM_STIFFNESS`]).
    pub com_stiffness: f64,
    /// CoM feedback damping `k_d`, 1/s ([`DEFAULT_COM_DAMPING`]).
    pub com_damping: f64,
    /// The length `ℓ`, m, that weighs moments against forces when a wish is infeasible
    /// ([`command_wrench`]; [`DEFAULT_MOMENT_LENGTH`]).
    pub moment_length: f64,
}

impl Default for Stabiliser {
    fn default() -> Self {
        Self {
            com_stiffness: DEFAULT_COM_STIFFNESS,
            com_damping: DEFAULT_COM_DAMPING,
            moment_length: DEFAULT_MOMENT_LENGTH,
        }
    }
}

impl Stabiliser {
    /// Checks the gains' ranges; the error names the field.
    pub fn validate(&self) -> Result<()> {
        for (field, value) in [
            ("stabiliser.com_stiffness", self.com_stiffness),
            ("stabiliser.com_damping", self.com_damping),
        ] {
            if !(value.is_finite() && (0.0..=MAX_COM_GAIN).contains(&value)) {
                return Err(SimError::InvalidSetting {
                    field,
                    message: format!("must be from 0 to {MAX_COM_GAIN:?}, got {value:?}"),
                });
            }
        }
        if !(self.moment_length.is_finite() && self.moment_length > 0.0) {
            return Err(SimError::InvalidSetting {
                field: "stabiliser.moment_length",
                message: format!("must be finite and positive, got {:?}", self.moment_length),
            });
        }
        Ok(())
    }
}

/// The wrench a support was commanded: the nearest point of its contacts' cone to the desired
/// wrench, with one force per contact.
#[derive(Debug, Clone, PartialEq)]
pub struct CommandedWrench {
    /// The contacts.
    pub contacts: Vec<Contact>,
    /// One force per contact, N (world), inside its friction cone.
    pub forces: Vec<Vector3<f64>>,
    /// The feasible wrench `Σ G_i f_i`, moment about the world origin.
    pub wrench: Wrench,
    /// How far the desired wrench was from the cone (0 when it was feasible), in the metric
    /// of the projection (N, and N·m / `moment_length`, about the contacts' centroid).
    pub correction: f64,
    /// The share of each contact's friction the forces keep within: [`crate::FRICTION_RESERVE`]
    /// when the wrench allows it, up to 1 when it needs more.
    pub friction_share: f64,
    /// Whether the forces are the ones nearest the even sharing of the wrench (found by
    /// Newton's method); when not, the projection's certificate moved toward them as far as
    /// the friction cones allow.
    pub evenly_spread: bool,
}

/// The nearest wrench to `desired` (moment about the world origin) that `contacts` can bear,
/// and forces that bear it: the projection onto their exact contact wrench cone about the
/// contacts' centroid, in the metric `‖Δf‖² + ‖Δm‖²/ℓ²` (`ℓ` = `moment_length`, m).
///
/// The metric is what decides which part of an infeasible wish is given up. With `ℓ` about a
/// sole's half-length, a newton-metre of moment weighs like ten newtons of force: the command
/// keeps the moment about the CoM it was asked for (no spin of the whole body) and gives up
/// horizontal force the support cannot back. The weighting is exact: scaling the contacts'
/// positions about their centroid by `1/ℓ` scales every moment by `1/ℓ` and leaves the
/// forces as they are, so the projection runs on that scaled cone and its forces are the
/// command's.
///
/// The forces returned make the same wrench as the projection's certificate but are the
/// ones nearest the least-squares forces of that wrench, each contact asked for friction in
/// proportion to its load, with every force within [`crate::FRICTION_RESERVE`] of its
/// friction cone when the wrench allows it (else within the least share that does): unique,
/// and continuous in `desired` and the contacts, where a certificate is neither.
///
/// Errors: no contacts, contacts the cone refuses (a zero normal), `moment_length` not
/// positive.
pub fn command_wrench(
    projector: &AutoProjector,
    contacts: Vec<Contact>,
    desired: &Wrench,
    moment_length: f64,
    warm: &mut WarmStart,
) -> Result<CommandedWrench> {
    if !(moment_length.is_finite() && moment_length > 0.0) {
        return Err(SimError::InvalidSetting {
            field: "stabiliser.moment_length",
            message: format!("must be finite and positive, got {moment_length:?}"),
        });
    }
    let centre = wrenchwalk_cone::centroid(&contacts);
    let scaled: Vec<Contact> = contacts
        .iter()
        .map(|c| {
            Contact::new(
                centre + (c.position() - centre) / moment_length,
                c.normal(),
                c.friction(),
            )
        })
        .collect::<std::result::Result<_, _>>()?;
    let cone = WrenchCone::new(&scaled, centre, FrictionModel::Exact)?;
    let origin = Vector3::zeros();
    let mut local = shift_reference(desired, &origin, &centre);
    local.fixed_rows_mut::<3>(3).unscale_mut(moment_length);
    let projection = projector.project_warm(&cone, &local, warm)?;
    let (start, share) = reserved_forces(projector, &cone, &projection.nearest, projection.forces)?;
    let (forces, nearest) = spread(&contacts, &centre, start, share);
    let mut wrench = Wrench::zeros();
    for (c, f) in contacts.iter().zip(&forces) {
        wrench += wrenchwalk_cone::wrench(*f, c.position().cross(f));
    }
    Ok(CommandedWrench {
        wrench,
        correction: projection.distance,
        forces,
        contacts,
        friction_share: share,
        evenly_spread: nearest,
    })
}

/// How well the stabiliser's commands held, over a replay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StabiliserSummary {
    /// Physics steps at which a wrench was commanded (some foot touching).
    pub commands: usize,
    /// Of those, the steps whose desired wrench was outside the cone (projected: farther than
    /// 10⁻⁶ of its size).
    pub projected: usize,
    /// The largest `‖f_t‖ − μ f_n` over every commanded contact force, N, recomputed from the
    /// forces: at most round-off (every force inside its friction cone).
    pub max_friction_excess: f64,
    /// The smallest normal component of a commanded force, N (not negative; infinite when
    /// nothing was commanded).
    pub min_normal_force: f64,
    /// The largest `‖Σ G_i f_i − commanded‖ / ‖desired‖`: the forces make the commanded wrench.
    pub max_resultant_error: f64,
    /// The largest [`CommandedWrench::friction_share`]: at most [`crate::FRICTION_RESERVE`]
    /// when every commanded wrench kept the reserve (0 when nothing was commanded).
    pub max_friction_share: f64,
    /// The steps whose forces were not [`CommandedWrench::evenly_spread`].
    pub uneven: usize,
}

impl Default for StabiliserSummary {
    fn default() -> Self {
        Self {
            commands: 0,
            projected: 0,
            max_friction_excess: f64::NEG_INFINITY,
            min_normal_force: f64::INFINITY,
            max_resultant_error: 0.0,
            max_friction_share: 0.0,
            uneven: 0,
        }
    }
}

impl StabiliserSummary {
    fn record(&mut self, command: &CommandedWrench, desired: &Wrench) {
        self.commands += 1;
        self.max_friction_share = self.max_friction_share.max(command.friction_share);
        self.uneven += usize::from(!command.evenly_spread);
        // Outside the cone by more than the solver resolves (relative to the wish's size).
        if command.correction > 1e-6 * desired.norm() {
            self.projected += 1;
        }
        let mut resultant = Wrench::zeros();
        for (c, f) in command.contacts.iter().zip(&command.forces) {
            let n = c.normal();
            let normal = f.dot(&n);
            let tangential = (f - normal * n).norm();
            self.max_friction_excess = self
                .max_friction_excess
                .max(tangential - c.friction() * normal);
            self.min_normal_force = self.min_normal_force.min(normal);
            let p = c.position();
            resultant += wrenchwalk_cone::wrench(*f, p.cross(f));
        }
        let scale = desired.norm().max(f64::MIN_POSITIVE);
        self.max_resultant_error = self
            .max_resultant_error
            .max((resultant - command.wrench).norm() / scale);
    }
}

/// [`Control::planned`]'s key for the time before the reference (at rest at its first sample).
const BEFORE: usize = usize::MAX - 1;
/// Its key for the time after the reference (at rest at its last sample).
const AFTER: usize = usize::MAX;

/// The stabiliser during one replay.
pub(crate) struct Control<'a> {
    robot: &'a Robot,
    reference: &'a Reference,
    gains: Stabiliser,
    friction: f64,
    projector: AutoProjector,
    warm: WarmStart,
    /// The reference's configurations in the robot's degree-of-freedom order.
    qs: Vec<DVector<f64>>,
    /// The sample whose motion and needed wrench are cached.
    cached: Option<(usize, RobotMotion, Wrench)>,
    mass: f64,
    /// Per motor, its degree of freedom (`None`: a mimic joint, no feed-forward).
    motor_dofs: Vec<Option<usize>>,
    /// Per motor, the torque fed forward at the last step.
    pub feed_forward: Vec<f64>,
    pub summary: StabiliserSummary,
}

impl<'a> Control<'a> {
    pub(crate) fn new(
        robot: &'a Robot,
        reference: &'a Reference,
        articulation: &Articulation,
        gains: Stabiliser,
        friction: f64,
        qs: Vec<DVector<f64>>,
    ) -> Self {
        let motor_dofs: Vec<Option<usize>> = articulation
            .motors
            .iter()
            .map(|m| match m.source {
                crate::articulation::Source::Column(_) => robot.joints()[m.joint].dof,
                crate::articulation::Source::Mimic { .. } => None,
            })
            .collect();
        Control {
            robot,
            reference,
            gains,
            friction,
            projector: AutoProjector::default(),
            warm: WarmStart::default(),
            qs,
            cached: None,
            mass: robot.total_mass(),
            feed_forward: vec![0.0; motor_dofs.len()],
            motor_dofs,
            summary: StabiliserSummary::default(),
        }
    }

    /// The reference motion at the sample nearest `t` (at rest outside the reference) and
    /// the contact wrench it needs (moment about the world origin).
    fn planned(&mut self, t: f64) -> Result<&(usize, RobotMotion, Wrench)> {
        let times = &self.reference.times;
        let k = if t < times[0] {
            BEFORE
        } else if t > times[times.len() - 1] {
            AFTER
        } else {
            let (i, s) = self.reference.segment(t);
            if s >= 0.5 { i + 1 } else { i }
        };
        let plan = match self.cached.take() {
            Some(cached) if cached.0 == k => cached,
            _ => self.plan_at(k)?,
        };
        Ok(self.cached.insert(plan))
    }

    /// [`Self::planned`] for sample `k` (or [`BEFORE`] or [`AFTER`]), computed.
    fn plan_at(&self, k: usize) -> Result<(usize, RobotMotion, Wrench)> {
        let reference = self.reference;
        let n = reference.len();
        let rest = |end: usize| RobotMotion::at_rest(reference.pelvis[end], self.qs[end].clone());
        let motion = match k {
            BEFORE => rest(0),
            AFTER => rest(n - 1),
            // Differences need three samples; a two-sample reference is taken at rest.
            _ if n < 3 => rest(n - 1),
            _ => sampled_motion(&reference.times, &reference.pelvis, &self.qs, k)?,
        };
        let id = self.robot.inverse_dynamics(&motion, &GRAVITY, &[])?;
        let force = id.residual_force();
        let w = wrenchwalk_cone::wrench(force, id.residual_moment_about(&Vector3::zeros()));
        Ok((k, motion, w))
    }

    /// The planned CoM and its velocity at `t` (linear between samples; at rest outside).
    fn planned_com(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let r = self.reference;
        let n = r.len();
        if t <= r.times[0] {
            return (r.com[0], Vector3::zeros());
        }
        if t >= r.times[n - 1] {
            return (r.com[n - 1], Vector3::zeros());
        }
        let (i, s) = r.segment(t);
        let j = (i + 1).min(n - 1);
        let rate = (r.com[j] - r.com[i]) / (r.times[j] - r.times[i]);
        (r.com[i] + s * (r.com[j] - r.com[i]), rate)
    }

    /// One control step at time `t`, after the world's last step: the feed-forward torque of
    /// every motor, in [`Self::feed_forward`].
    pub(crate) fn update(
        &mut self,
        world: &PhysicsWorld,
        articulation: &Articulation,
        poses: &[Isometry3<f64>],
        com: &Vector3<f64>,
        t: f64,
    ) -> Result<()> {
        self.feed_forward.iter_mut().for_each(|f| *f = 0.0);
        let touching = foot_contacts(world, articulation, self.friction)?;
        if touching.is_empty() {
            return Ok(());
        }
        let needed = self.planned(t)?.2;
        let (com_ref, rate_ref) = self.planned_com(t);
        let rate = com_velocity(world, articulation, self.mass);
        let feedback = self.mass
            * (self.gains.com_stiffness * (com_ref - com)
                + self.gains.com_damping * (rate_ref - rate));
        let desired = needed + wrenchwalk_cone::wrench(feedback, com.cross(&feedback));
        let links: Vec<usize> = touching.iter().map(|(link, _)| *link).collect();
        let contacts: Vec<Contact> = touching.into_iter().map(|(_, c)| c).collect();
        let command = command_wrench(
            &self.projector,
            contacts,
            &desired,
            self.gains.moment_length,
            &mut self.warm,
        )?;
        self.summary.record(&command, &desired);
        let Some((_, motion, _)) = &self.cached else {
            return Ok(());
        };
        // The forces on their links, moments about the links' measured origins.
        let mut external: Vec<ExternalWrench> = Vec::new();
        for ((link, c), f) in links.iter().zip(&command.contacts).zip(&command.forces) {
            let origin = poses[*link].translation.vector;
            let moment = (c.position() - origin).cross(f);
            match external.iter_mut().find(|e| e.link == *link) {
                Some(e) => {
                    e.force += f;
                    e.moment += moment;
                }
                None => external.push(ExternalWrench {
                    link: *link,
                    force: *f,
                    moment,
                }),
            }
        }
        let id = self.robot.inverse_dynamics(motion, &GRAVITY, &external)?;
        for (ff, dof) in self.feed_forward.iter_mut().zip(&self.motor_dofs) {
            if let Some(d) = dof {
                *ff = id.torques[*d];
            }
        }
        Ok(())
    }
}

/// The whole-body CoM velocity from the bodies' momenta.
fn com_velocity(world: &PhysicsWorld, articulation: &Articulation, mass: f64) -> Vector3<f64> {
    let mut momentum = Vector3::zeros();
    for &h in &articulation.bodies {
        let rb = &world.bodies[h];
        let v = rb.linvel();
        momentum += rb.mass() * Vector3::new(v.x, v.y, v.z);
    }
    momentum / mass
}

/// The feet's contact points with the terrain found by the last step: per point, the foot
/// link it is on and the contact (world position, normal into the foot, `friction`).
fn foot_contacts(
    world: &PhysicsWorld,
    articulation: &Articulation,
    friction: f64,
) -> Result<Vec<(usize, Contact)>> {
    let mut found = Vec::new();
    for pair in world.narrow_phase.contact_pairs() {
        let foot = |c: ColliderHandle| {
            articulation
                .colliders
                .iter()
                .find(|(h, _, foot)| *h == c && foot.is_some())
                .map(|(_, link, _)| *link)
        };
        let (link, foot_is_first) = match (foot(pair.collider1), foot(pair.collider2)) {
            (Some(l), _) => (l, true),
            (None, Some(l)) => (l, false),
            (None, None) => continue,
        };
        let collider = if foot_is_first {
            pair.collider1
        } else {
            pair.collider2
        };
        let Some(shape) = world.colliders.get(collider) else {
            continue;
        };
        let pose = from_pose(shape.position());
        for m in pair.manifolds() {
            let n = m.data.normal;
            // The manifold's normal points from the first collider to the second; the force
            // on the foot pushes it away from the terrain.
            let sign = if foot_is_first { -1.0 } else { 1.0 };
            let normal = sign * Vector3::new(n.x, n.y, n.z);
            for p in m.points.iter().filter(|p| p.dist <= TOUCHING) {
                let local = if foot_is_first {
                    p.local_p1
                } else {
                    p.local_p2
                };
                // The point on the foot's surface, from the foot collider's frame to the world.
                let at = pose * nalgebra::Point3::new(local.x, local.y, local.z);
                let contact = Contact::new(at.coords, normal, friction)?;
                found.push((link, contact));
            }
        }
    }
    Ok(found)
}
