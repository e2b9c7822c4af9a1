//! The CoM transfer with both feet down (paper §6): from rest at `p¹` to rest at `p²` along
//! the straight line, one time step at a time, at an acceleration the contacts can bear.
//!
//! Per step, with `a` the unit direction of motion, the demand `−w_G + λ w̄_L` (angular term
//! omitted) moves along a ray whose interval `[λmin, λmax]` in `W_c` bounds the feasible
//! acceleration; the step takes `λ = (1−k) λmin + k λmax` and updates the state by eq. (8)–(9).
//! The legs' motion then gives `w_A`, and the step is kept only if `−w_G + w_L + w_A ∈ W_c`;
//! otherwise `k` is halved. Before accelerating further the transfer checks that it could still
//! stop before `p²` with the deceleration available on the rest of the way; from the first step
//! where it could not, it decelerates along `−a`, at the rate that stops it exactly at `p²`.
//!
//! The deceleration available is found once per transfer, on a grid along the path (every
//! [`BRAKE_GRID_SPACING`]): a stop from `s` happens on `[s, p²]`, so the transfer plans on the
//! smallest capacity from the grid cell holding `s` to the target. The braking steps themselves
//! need no ray: their rate is fixed by the distance left, and the full criterion checks it.

use nalgebra::Vector3;
use wrenchwalk_cone::{
    CentroidalState, WrenchCone, dynamic_demand, linear_inertia_wrench, static_demand,
};

use wrenchwalk_distance::{
    ConeProjector, RayHint, RayInterval, RaySettings, WarmStart, ray_interval_warm,
};

use crate::error::PatternError;
use crate::stop_plan::StopRequest;

/// Position, velocity and acceleration of the CoM at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComState {
    /// Position, world frame, m.
    pub position: Vector3<f64>,
    /// Velocity, m/s.
    pub velocity: Vector3<f64>,
    /// Acceleration applied from this sample to the next, m/s².
    pub acceleration: Vector3<f64>,
}

impl ComState {
    /// At rest at `position`.
    pub fn at_rest(position: Vector3<f64>) -> Self {
        Self {
            position,
            velocity: Vector3::zeros(),
            acceleration: Vector3::zeros(),
        }
    }
}

/// The angular-momentum side of the criterion: what `L̇` a candidate CoM state implies for the
/// body (by inverse kinematics of the legs), and committing the accepted one.
pub trait AngularMomentum {
    /// `L̇` if the CoM moved from the last committed state to `candidate` in `dt`; an error when
    /// the legs cannot reach (the generator reports it, naming the step).
    fn rate(&mut self, candidate: &ComState, dt: f64) -> Result<Vector3<f64>, PatternError>;
    /// Accepts `state` as the new last state.
    fn commit(&mut self, state: &ComState, dt: f64) -> Result<(), PatternError>;
    /// Whether `candidate`, reached at `acceleration` over `dt` (the state [`Self::rate`] was
    /// last asked about), is admissible beyond the cone test (the joints' torques within their
    /// limits); an error when no slower motion can make it so. Every candidate by default.
    fn admissible(
        &mut self,
        _candidate: &ComState,
        _acceleration: &Vector3<f64>,
        _dt: f64,
    ) -> Result<bool, PatternError> {
        Ok(true)
    }
}

/// The criterion without `w_A` (a point-mass robot): for analytic tests and comparisons.
#[derive(Debug, Clone, Copy, Default)]
pub struct PointMass;

impl AngularMomentum for PointMass {
    fn rate(&mut self, _: &ComState, _: f64) -> Result<Vector3<f64>, PatternError> {
        Ok(Vector3::zeros())
    }
    fn commit(&mut self, _: &ComState, _: f64) -> Result<(), PatternError> {
        Ok(())
    }
}

/// Parameters of a transfer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransferSettings {
    /// Where in `[λmin, λmax]` to accelerate, `0 ≤ k ≤ 1` (paper §6; small keeps margin).
    pub k: f64,
    /// Time step `T`, s.
    pub time_step: f64,
    /// Give up after this many samples.
    pub max_samples: usize,
    /// The fastest the CoM may move along the line, m/s (`f64::INFINITY`: no limit, the
    /// paper's transfer). The generator lowers it when the legs' joints would pass their
    /// speed limits: the transfer then accelerates up to it and coasts at it (λ = 0 is
    /// feasible all along a transfer between two statically stable points) until braking.
    pub max_speed: f64,
    /// The largest jerk, m/s³ (`f64::INFINITY`: none, the paper's transfer). The acceleration
    /// then moves towards `λ = (1−k) λmin + k λmax` by at most `max_jerk · T` per step, and
    /// braking follows a jerk-bounded stop (a cubic in acceleration, in whole steps) instead of a constant
    /// deceleration.
    pub max_jerk: f64,
}

/// The support a transfer starts on while a foot may still be landing: the criterion must
/// also hold on `cone` (the stance foot's alone) for the steps that start within `duration` of
/// the transfer's start, so a swing foot that touches down late (up to `duration`) leaves
/// every sample stable.
#[derive(Debug, Clone, Copy)]
pub struct LateLanding<'a> {
    /// The single-support cone of the foot that stood through the swing.
    pub cone: &'a WrenchCone,
    /// How late the landing may be, s.
    pub duration: f64,
}

/// One accepted sample of a transfer, with the λ interval it was chosen from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransferSample {
    /// Time since the previous sample, s (`T`, shorter for the last one, which lands exactly
    /// on the target; zero for the first).
    pub dt: f64,
    /// The CoM state at the sample's time.
    pub state: ComState,
    /// `λmin, λmax` along the direction of the acceleration applied up to this sample, m/s²;
    /// `None` while braking onto the target, where the rate is set by the distance left (and
    /// checked by the full criterion) rather than chosen from an interval.
    pub lambda: Option<(f64, f64)>,
    /// The `k` finally used for that acceleration (`None` while braking onto the target).
    pub k: Option<f64>,
}

/// Accelerations are capped here when the cone bounds none (contacts that can push along the
/// motion without limit): twice gravity.
pub const MAX_ACCELERATION: f64 = 2.0 * 9.81;

/// Spacing of the grid along a transfer's path on which the deceleration available is found, m.
/// The capacity varies smoothly with the CoM's position (the moment arm of gravity about the
/// support); 1 cm resolves it on the paper's 0.1–0.4 m transfers with a few dozen rays.
pub(crate) const BRAKE_GRID_SPACING: f64 = 0.01;

/// How many times an acceleration from rest is halved so that one time step still leaves room
/// to stop before the target (`λ` from 2 m/s² down to ~2e-18 m/s²).
const FROM_REST_HALVINGS: usize = 60;

/// A braking step whose stop is at most this fraction of a time step beyond it lands there.
const LAST_STEP_SLACK: f64 = 1e-3;

/// How many longer, gentler stops a jerk-bounded braking step tries when the full criterion
/// (the legs' angular momentum) refuses the next step of the stop it is making.
const MAX_GENTLER_STOPS: usize = 8;

/// The transfer from rest at `from` to rest at `to` on `cone` (both feet's contacts).
///
/// Returns the samples, the first at `from` at rest and the last at `to` at rest.
pub fn transfer<P: ConeProjector + ?Sized, A: AngularMomentum>(
    projector: &P,
    cone: &WrenchCone,
    mass: f64,
    from: Vector3<f64>,
    to: Vector3<f64>,
    settings: &TransferSettings,
    body: &mut A,
) -> Result<Vec<TransferSample>, PatternError> {
    transfer_after_landing(projector, (cone, None), mass, (from, to), settings, body)
}

/// [`transfer`] right after a swing: its first steps also stable on the stance foot alone,
/// as `late` says, so that the landing may come late.
pub fn transfer_after_landing<P: ConeProjector + ?Sized, A: AngularMomentum>(
    projector: &P,
    (cone, late): (&WrenchCone, Option<LateLanding<'_>>),
    mass: f64,
    (from, to): (Vector3<f64>, Vector3<f64>),
    settings: &TransferSettings,
    body: &mut A,
) -> Result<Vec<TransferSample>, PatternError> {
    check(settings)?;
    let length = (to - from).norm();
    let first = TransferSample {
        dt: 0.0,
        state: ComState::at_rest(from),
        lambda: None,
        k: None,
    };
    if length < 1e-9 {
        return Ok(vec![first]);
    }
    let mut run = Transfer {
        projector,
        cone,
        mass,
        from,
        to,
        length,
        a: (to - from) / length,
        late,
        settings,
        body,
        hints: Default::default(),
        brake: (Vec::new(), Vec::new()),
        warm: Default::default(),
        samples: vec![first],
        s: 0.0,
        v: 0.0,
        lambda: 0.0,
        elapsed: 0.0,
        stop: None,
    };
    run.plan_braking()?;
    let mut braking = false;
    while run.samples.len() < settings.max_samples {
        let p = from + run.s * run.a;
        if !braking {
            braking = run.accelerate(&p)?;
        } else if run.brake(&p)? {
            return Ok(run.samples);
        }
    }
    Err(PatternError::Infeasible {
        message: format!(
            "the transfer to CoM {} did not arrive within {} samples ({:.1} s): the contacts \
             bear almost no acceleration towards it (friction too low for any acceleration?)",
            at(&to),
            settings.max_samples,
            settings.max_samples as f64 * settings.time_step
        ),
    })
}

/// A transfer's settings must give a positive time step and `k` in `[0, 1]`.
fn check(settings: &TransferSettings) -> Result<(), PatternError> {
    let t = settings.time_step;
    if !(t > 0.0 && t.is_finite()) {
        return Err(PatternError::InvalidParameter {
            name: "time_step",
            message: format!("must be positive, got {t}"),
        });
    }
    if !(0.0..=1.0).contains(&settings.k) {
        return Err(PatternError::InvalidParameter {
            name: "k",
            message: format!("must lie in [0, 1], got {}", settings.k),
        });
    }
    if !(settings.max_jerk > 0.0) {
        return Err(PatternError::InvalidParameter {
            name: "max_jerk",
            message: format!("must be positive, got {}", settings.max_jerk),
        });
    }
    if !(settings.max_speed > 0.0) {
        return Err(PatternError::InvalidParameter {
            name: "max_speed",
            message: format!("must be positive, got {}", settings.max_speed),
        });
    }
    Ok(())
}

/// A CoM position as the messages print it.
fn at(p: &Vector3<f64>) -> String {
    format!("({:.3}, {:.3}, {:.3})", p.x, p.y, p.z)
}

/// One transfer in progress along the line from `from` to `to`.
struct Transfer<'a, P: ?Sized, A> {
    projector: &'a P,
    cone: &'a WrenchCone,
    mass: f64,
    from: Vector3<f64>,
    to: Vector3<f64>,
    length: f64,
    /// The unit direction of motion.
    a: Vector3<f64>,
    /// The single-support cone the first steps must also hold on, if a foot is landing.
    late: Option<LateLanding<'a>>,
    settings: &'a TransferSettings,
    body: &'a mut A,
    /// Per cone (the transfer's, the late landing's) and direction (+a, −a): the rays of
    /// successive steps are close, so each hands the next its warm starts (`RayHint`), and a
    /// guess of `λmax` extrapolated linearly from the last two (λmax varies smoothly with the
    /// CoM's position).
    hints: [[(RayHint, Option<f64>); 2]; 2],
    /// The deceleration interval that holds from each grid cell of the path to the target.
    brake: (Vec<f64>, Vec<f64>),
    /// Per cone: successive steps' demands are close, so each membership test starts from
    /// the last answer.
    warm: [WarmStart; 2],
    samples: Vec<TransferSample>,
    /// Distance travelled along `a`.
    s: f64,
    /// Speed along `a`.
    v: f64,
    /// The acceleration along `a` applied over the last step (0 from rest).
    lambda: f64,
    /// Time since the transfer's start, s.
    elapsed: f64,
    /// With a jerk bound: the stop the transfer can make from where it is (checked before each
    /// accelerating step is taken), then the stop it is making; the accelerations left.
    stop: Option<std::collections::VecDeque<f64>>,
}

impl<P: ConeProjector + ?Sized, A: AngularMomentum> Transfer<'_, P, A> {
    /// Whether the step starting now must also hold on the late landing's cone.
    fn in_landing_window(&self) -> bool {
        self.late.is_some_and(|l| self.elapsed < l.duration)
    }

    /// The feasible λ along `dir` at CoM position `p` (angular term omitted): on the
    /// transfer's cone, and within the landing window on the stance foot's alone as well.
    fn interval(
        &mut self,
        p: &Vector3<f64>,
        dir: &Vector3<f64>,
    ) -> Result<(f64, f64), PatternError> {
        let (lo, hi) = self.interval_on(0, p, dir)?;
        if !self.in_landing_window() {
            return Ok((lo, hi));
        }
        let (lo1, hi1) = self.interval_on(1, p, dir)?;
        let (lo, hi) = (lo.max(lo1), hi.min(hi1));
        if lo > hi {
            return Err(PatternError::Infeasible {
                message: format!(
                    "no CoM acceleration at {} towards {} is stable both with the landed foot \
                     and, should it land late, without it",
                    at(p),
                    at(&self.to)
                ),
            });
        }
        Ok((lo, hi))
    }

    /// The feasible λ on cone `which` (0: the transfer's, 1: the late landing's).
    fn interval_on(
        &mut self,
        which: usize,
        p: &Vector3<f64>,
        dir: &Vector3<f64>,
    ) -> Result<(f64, f64), PatternError> {
        let cone = match (which, self.late) {
            (1, Some(late)) => late.cone,
            _ => self.cone,
        };
        let c = cone.reference();
        let origin = static_demand(self.mass, p, &c)?;
        let push = linear_inertia_wrench(self.mass, p, dir, &c)?;
        let (hint, before) = &mut self.hints[which][usize::from(dir.dot(&self.a) < 0.0)];
        let last = hint.max;
        hint.max = match (*before, last) {
            (Some(b), Some(l)) if 2.0 * l - b > 0.0 => Some(2.0 * l - b),
            (_, l) => l,
        };
        let answer = ray_interval_warm(
            self.projector,
            cone,
            &origin,
            &push,
            &RaySettings::default(),
            hint,
        )?;
        *before = last;
        if !matches!(answer, RayInterval::Bounded { max, .. } if max < MAX_ACCELERATION) {
            hint.max = None;
            *before = None;
        }
        match answer {
            RayInterval::Empty { .. } => Err(PatternError::Infeasible {
                message: format!(
                    "no feasible CoM acceleration at {} towards {}{}",
                    at(p),
                    at(&self.to),
                    if which == 1 {
                        " on the stance foot alone (should the landing be late)"
                    } else {
                        ""
                    }
                ),
            }),
            RayInterval::Bounded { min, max } => Ok((min, max.min(MAX_ACCELERATION))),
            RayInterval::Unbounded { min } => Ok((min, MAX_ACCELERATION)),
        }
    }

    /// The deceleration available (−a) at grid points s_j = j·length/n, from the target back
    /// (each ray hints the next), then reduced to what holds from each cell to the target.
    fn plan_braking(&mut self) -> Result<(), PatternError> {
        let (from, length, a) = (self.from, self.length, self.a);
        let n = ((length / BRAKE_GRID_SPACING).ceil() as usize).max(1);
        let mut brake_lo = vec![0.0; n + 1];
        let mut brake_hi = vec![0.0; n + 1];
        for j in (0..=n).rev() {
            let p = from + (length * j as f64 / n as f64) * a;
            let (lo, hi) = self.interval_on(0, &p, &(-a))?;
            brake_lo[j] = if j == n { lo } else { lo.max(brake_lo[j + 1]) };
            brake_hi[j] = if j == n { hi } else { hi.min(brake_hi[j + 1]) };
        }
        self.brake = (brake_lo, brake_hi);
        Ok(())
    }

    /// The deceleration to plan a stop from distance `s` on.
    fn brake_from(&self, s: f64) -> f64 {
        let (brake_lo, brake_hi) = &self.brake;
        let n = brake_lo.len() - 1;
        let j = ((s / self.length * n as f64).floor().max(0.0) as usize).min(n);
        ((1.0 - self.settings.k) * brake_lo[j] + self.settings.k * brake_hi[j]).max(1e-9)
    }

    /// Whether the acceleration's changes are bounded.
    fn jerk_bounded(&self) -> bool {
        self.settings.max_jerk.is_finite()
    }

    /// The quickest jerk-bounded stop from distance `s`, speed `v` and last acceleration
    /// `lambda` of `from` steps or more (and at most `to`, when given).
    fn stop_from(
        &self,
        (s, v, lambda): (f64, f64, f64),
        (from, to): (usize, Option<usize>),
    ) -> Option<Vec<f64>> {
        let t = self.settings.time_step;
        let request = StopRequest {
            distance: self.length - s,
            speed: v,
            acceleration: lambda,
            time_step: t,
            max_change: self.settings.max_jerk * t,
        };
        let left = self.settings.max_samples.saturating_sub(self.samples.len());
        let most = request.most_steps(left);
        let capacity = |ds: f64| self.brake_from(s + ds);
        request.quickest((from, to.map_or(most, |to| to.min(most))), &capacity)
    }

    /// Some jerk-bounded stop from `state`: successive states' stops are a step shorter than
    /// the last, so the search starts near there, and looks at the shorter ones only when
    /// none is found (at the switch to braking).
    fn some_stop(&self, state: (f64, f64, f64)) -> Option<Vec<f64>> {
        let near = self
            .stop
            .as_ref()
            .map_or(2, |plan| plan.len().saturating_sub(2).max(2));
        self.stop_from(state, (near, None))
            .or_else(|| (near > 2).then(|| self.stop_from(state, (2, Some(near - 1))))?)
    }

    /// The largest acceleration from speed `v` that does not carry the CoM past `max_speed`:
    /// with a jerk bound, the ramp back down to zero adds up to `λ²/(2 max_jerk)`.
    fn speed_cap(&self, v: f64) -> f64 {
        let (t, j) = (self.settings.time_step, self.settings.max_jerk);
        let room = (self.settings.max_speed - v).max(0.0);
        if j.is_finite() {
            j * (-t + (t * t + 2.0 * room / j).sqrt())
        } else {
            room / t
        }
    }

    /// One accelerating step from CoM `p`: `λ = (1−k) λmin + k λmax` (approached at the jerk
    /// bound) with `k` halved until the full criterion holds. True (and no step taken) from
    /// where a stop before the target would no longer be possible: braking starts there.
    fn accelerate(&mut self, p: &Vector3<f64>) -> Result<bool, PatternError> {
        let (t, a) = (self.settings.time_step, self.a);
        let (s, v) = (self.s, self.v);
        let (lo, hi) = self.interval(p, &a)?;
        let change = self.settings.max_jerk * t;
        // From rest, half a change: the phase before may have ended with half a change
        // along another line (see `crate::stop_plan`).
        let rise = if self.samples.len() == 1 { 0.5 } else { 1.0 } * change;
        let (lowest, highest) = (self.lambda - change, self.lambda + rise);
        let mut k = self.settings.k;
        while k >= 1e-3 {
            // No faster than `max_speed` (coasting, λ = 0, once there); no faster change than
            // the jerk bound.
            let target = ((1.0 - k) * lo + k * hi).min(self.speed_cap(v).max(lo));
            let mut lambda = target.clamp(lowest, highest);
            // Keep accelerating only while a stop before the target stays possible. From rest
            // a whole step at `λ` may already be too much (a short transfer, a long time
            // step): braking from rest would then "arrive" in no time. Accelerate less
            // instead, halving `λ` until one step still leaves room to stop.
            let mut halvings = 0;
            let (s1, v1, stop) = loop {
                let (s1, v1) = (s + v * t + 0.5 * lambda * t * t, v + lambda * t);
                let stop = if self.jerk_bounded() {
                    self.some_stop((s1, v1, lambda))
                } else {
                    (s1 + v1 * v1 / (2.0 * self.brake_from(s1)) <= self.length).then(Vec::new)
                };
                if let Some(stop) = stop {
                    break (s1, v1, stop);
                }
                if v > 0.0 {
                    return Ok(true);
                }
                if halvings == FROM_REST_HALVINGS || 0.5 * lambda < lo || !(lambda > 0.0) {
                    return Err(PatternError::Infeasible {
                        message: format!(
                            "the CoM cannot start from rest at {} towards {}: no acceleration \
                             within [{lo:.3}, {hi:.3}] m/s² leaves room to stop within one time \
                             step (time_step too long for a {:.3} m transfer?)",
                            at(p),
                            at(&self.to),
                            self.length
                        ),
                    });
                }
                lambda *= 0.5;
                halvings += 1;
            };
            let candidate = self.state(s1, v1);
            if self.step_is_stable(p, lambda * a, &candidate, t)? {
                self.push(candidate, t, lambda, Some((lo, hi)), Some(k))?;
                (self.s, self.v) = (s1, v1);
                self.stop = self.jerk_bounded().then(|| stop.into());
                return Ok(false);
            }
            if lambda <= lowest && v > 0.0 {
                // The jerk bound allows no gentler step: brake (along the stop found from
                // here) instead.
                return Ok(true);
            }
            k *= 0.5;
        }
        Err(PatternError::Infeasible {
            message: format!(
                "the legs' angular momentum leaves no feasible acceleration at CoM {}",
                at(p)
            ),
        })
    }

    /// One braking step from CoM `p`. True once the CoM is at the target, at rest.
    fn brake(&mut self, p: &Vector3<f64>) -> Result<bool, PatternError> {
        if self.jerk_bounded() {
            self.brake_smoothly(p)
        } else {
            self.brake_constant(p)
        }
    }

    /// The paper's braking step: the deceleration that stops exactly at the target. With it
    /// held constant over a step, the same rate stops exactly at the target from the next
    /// state too.
    fn brake_constant(&mut self, p: &Vector3<f64>) -> Result<bool, PatternError> {
        let (t, a) = (self.settings.time_step, self.a);
        let (s, v) = (self.s, self.v);
        let remaining = self.length - s;
        let needed = v * v / (2.0 * remaining.max(1e-15));
        let lambda = needed;
        // The stop `v / λ` away lands in this step when it is at most a little more than a
        // step away: the last step then lasts between `LAST_STEP_SLACK · T` and
        // `(1 + LAST_STEP_SLACK) · T`, never a sliver that would repeat a timestamp.
        let (dt, s1, v1) = if v <= lambda * t * (1.0 + LAST_STEP_SLACK) {
            (v / lambda.max(1e-300), self.length, 0.0)
        } else {
            (t, s + v * t - 0.5 * lambda * t * t, v - lambda * t)
        };
        let candidate = self.state(s1, v1);
        if !self.step_is_stable(p, -lambda * a, &candidate, dt)? {
            return Err(self.braking_failure(p, needed)?);
        }
        self.push(candidate, dt, -lambda, None, None)?;
        (self.s, self.v) = (s1, v1);
        Ok(v1 == 0.0)
    }

    /// A jerk-bounded braking step: the next acceleration of the stop being made; where the
    /// full criterion refuses it, the first step of a longer (gentler) stop from here.
    fn brake_smoothly(&mut self, p: &Vector3<f64>) -> Result<bool, PatternError> {
        let (t, a) = (self.settings.time_step, self.a);
        let (s, v) = (self.s, self.v);
        let mut plan = match self.stop.take() {
            Some(plan) if !plan.is_empty() => plan,
            _ => self
                .some_stop((s, v, self.lambda))
                .ok_or_else(|| self.no_stop(p))?
                .into(),
        };
        let mut tries = 0;
        loop {
            let lambda = plan[0];
            let last = plan.len() == 1;
            let (s1, v1) = if last {
                (self.length, 0.0)
            } else {
                (s + v * t + 0.5 * lambda * t * t, v + lambda * t)
            };
            let candidate = self.state(s1, v1);
            if self.step_is_stable(p, lambda * a, &candidate, t)? {
                self.push(candidate, t, lambda, None, None)?;
                (self.s, self.v) = (s1, v1);
                plan.pop_front();
                self.stop = Some(plan);
                return Ok(last);
            }
            tries += 1;
            let longer = (tries <= MAX_GENTLER_STOPS)
                .then(|| self.stop_from((s, v, self.lambda), (plan.len() + 1, None)))
                .flatten();
            match longer {
                Some(longer) => plan = longer.into(),
                None => return Err(self.braking_failure(p, -lambda)?),
            }
        }
    }

    /// Why no jerk-bounded stop is left from CoM `p` (the invariant of `accelerate` keeps one;
    /// reaching here means round-off or a cone too weak to brake on at all).
    fn no_stop(&self, p: &Vector3<f64>) -> PatternError {
        PatternError::Infeasible {
            message: format!(
                "cannot stop at the target CoM {} from {} at {:.3} m/s within the jerk bound \
                 (gait.max_jerk {} m/s³): raise it or lower k",
                at(&self.to),
                at(p),
                self.v,
                self.settings.max_jerk
            ),
        }
    }

    /// Why braking at `needed` from CoM `p` failed: the contacts cannot decelerate that hard
    /// (or hold the CoM at all) here, or they could but not with the legs' angular momentum
    /// on top.
    fn braking_failure(
        &mut self,
        p: &Vector3<f64>,
        needed: f64,
    ) -> Result<PatternError, PatternError> {
        let (lo, hi) = self.interval(p, &(-self.a))?;
        let to = self.to;
        let message = if needed > hi * (1.0 + 1e-9) {
            format!(
                "cannot stop at the target CoM {}: needs {needed:.3} m/s² of deceleration at CoM {}, {hi:.3} feasible",
                at(&to),
                at(p)
            )
        } else if lo > needed * (1.0 + 1e-9) + 1e-12 {
            format!(
                "the CoM at {} cannot be held: braking onto {} would stop short",
                at(p),
                at(&to)
            )
        } else {
            format!(
                "the legs' angular momentum makes braking onto CoM {} unstable",
                at(&to)
            )
        };
        Ok(PatternError::Infeasible { message })
    }

    /// The CoM state at distance `s` along the line, moving at speed `v`.
    fn state(&self, s: f64, v: f64) -> ComState {
        ComState {
            position: self.from + s * self.a,
            velocity: v * self.a,
            acceleration: Vector3::zeros(),
        }
    }

    /// The full criterion `−w_G + w_L + w_A ∈ W_c` for accelerating at `acceleration` from
    /// CoM `p` to `candidate` over `dt` (within the landing window on the stance foot's cone
    /// as well).
    fn step_is_stable(
        &mut self,
        p: &Vector3<f64>,
        acceleration: Vector3<f64>,
        candidate: &ComState,
        dt: f64,
    ) -> Result<bool, PatternError> {
        let l_dot = self.body.rate(candidate, dt)?;
        let state = CentroidalState {
            mass: self.mass,
            com: *p,
            acceleration,
            angular_momentum_rate: l_dot,
        };
        let demand = dynamic_demand(&state, &self.cone.reference())?;
        if !self
            .projector
            .contains_warm(self.cone, &demand, &mut self.warm[0])?
        {
            return Ok(false);
        }
        if let Some(late) = self.late.filter(|_| self.in_landing_window()) {
            let demand = dynamic_demand(&state, &late.cone.reference())?;
            if !self
                .projector
                .contains_warm(late.cone, &demand, &mut self.warm[1])?
            {
                return Ok(false);
            }
        }
        self.body.admissible(candidate, &acceleration, dt)
    }

    /// Accepts `state`, reached over `dt` at `lambda` along the line (chosen from the interval
    /// `range` with `k`).
    fn push(
        &mut self,
        state: ComState,
        dt: f64,
        lambda: f64,
        range: Option<(f64, f64)>,
        k: Option<f64>,
    ) -> Result<(), PatternError> {
        self.body.commit(&state, dt)?;
        if let Some(last) = self.samples.last_mut() {
            last.state.acceleration = lambda * self.a;
        }
        self.samples.push(TransferSample {
            dt,
            state,
            lambda: range,
            k,
        });
        self.lambda = lambda;
        self.elapsed += dt;
        Ok(())
    }
}
