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
        reference: cone.reference(),
        settings,
        body,
        hints: Default::default(),
        brake: (Vec::new(), Vec::new()),
        warm: WarmStart::new(),
        samples: vec![first],
        s: 0.0,
        v: 0.0,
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
    /// The cone's reference point, about which the demands are taken.
    reference: Vector3<f64>,
    settings: &'a TransferSettings,
    body: &'a mut A,
    /// Per direction (+a, −a): the rays of successive steps are close, so each hands the next
    /// its warm starts (`RayHint`), and a guess of `λmax` extrapolated linearly from the last
    /// two (λmax varies smoothly with the CoM's position).
    hints: [(RayHint, Option<f64>); 2],
    /// The deceleration interval that holds from each grid cell of the path to the target.
    brake: (Vec<f64>, Vec<f64>),
    /// Successive steps' demands are close: each membership test starts from the last answer.
    warm: WarmStart,
    samples: Vec<TransferSample>,
    /// Distance travelled along `a`.
    s: f64,
    /// Speed along `a`.
    v: f64,
}

impl<P: ConeProjector + ?Sized, A: AngularMomentum> Transfer<'_, P, A> {
    /// The feasible λ along `dir` at CoM position `p` (angular term omitted).
    fn interval(
        &mut self,
        p: &Vector3<f64>,
        dir: &Vector3<f64>,
    ) -> Result<(f64, f64), PatternError> {
        let c = self.reference;
        let origin = static_demand(self.mass, p, &c)?;
        let push = linear_inertia_wrench(self.mass, p, dir, &c)?;
        let (hint, before) = &mut self.hints[usize::from(dir.dot(&self.a) < 0.0)];
        let last = hint.max;
        hint.max = match (*before, last) {
            (Some(b), Some(l)) if 2.0 * l - b > 0.0 => Some(2.0 * l - b),
            (_, l) => l,
        };
        let answer = ray_interval_warm(
            self.projector,
            self.cone,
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
                    "no feasible CoM acceleration at {} towards {}",
                    at(p),
                    at(&self.to)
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
            let (lo, hi) = self.interval(&(from + (length * j as f64 / n as f64) * a), &(-a))?;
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

    /// One accelerating step from CoM `p`: `λ = (1−k) λmin + k λmax` with `k` halved until the
    /// full criterion holds. True (and no step taken) from where a stop before the target
    /// would no longer be possible: braking starts there.
    fn accelerate(&mut self, p: &Vector3<f64>) -> Result<bool, PatternError> {
        let (t, a) = (self.settings.time_step, self.a);
        let (s, v) = (self.s, self.v);
        let (lo, hi) = self.interval(p, &a)?;
        let mut k = self.settings.k;
        while k >= 1e-3 {
            // No faster than `max_speed` at the next sample (coasting, λ = 0, once there).
            let mut lambda =
                ((1.0 - k) * lo + k * hi).min(((self.settings.max_speed - v) / t).max(lo));
            // Keep accelerating only while a stop before the target stays possible. From rest
            // a whole step at `λ` may already be too much (a short transfer, a long time
            // step): braking from rest would then "arrive" in no time. Accelerate less
            // instead, halving `λ` until one step still leaves room to stop.
            let mut halvings = 0;
            let (s1, v1) = loop {
                let (s1, v1) = (s + v * t + 0.5 * lambda * t * t, v + lambda * t);
                if s1 + v1 * v1 / (2.0 * self.brake_from(s1)) <= self.length {
                    break (s1, v1);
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
                self.push(candidate, t, lambda * a, Some((lo, hi)), Some(k))?;
                (self.s, self.v) = (s1, v1);
                return Ok(false);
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

    /// One braking step from CoM `p`: the deceleration that stops exactly at the target. With
    /// it held constant over a step, the same rate stops exactly at the target from the next
    /// state too. True once the CoM is there, at rest.
    fn brake(&mut self, p: &Vector3<f64>) -> Result<bool, PatternError> {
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
        self.push(candidate, dt, -lambda * a, None, None)?;
        (self.s, self.v) = (s1, v1);
        Ok(v1 == 0.0)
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
    /// CoM `p` to `candidate` over `dt`.
    fn step_is_stable(
        &mut self,
        p: &Vector3<f64>,
        acceleration: Vector3<f64>,
        candidate: &ComState,
        dt: f64,
    ) -> Result<bool, PatternError> {
        let l_dot = self.body.rate(candidate, dt)?;
        let demand = dynamic_demand(
            &CentroidalState {
                mass: self.mass,
                com: *p,
                acceleration,
                angular_momentum_rate: l_dot,
            },
            &self.cone.reference(),
        )?;
        Ok(self
            .projector
            .contains_warm(self.cone, &demand, &mut self.warm)?
            && self.body.admissible(candidate, &acceleration, dt)?)
    }

    /// Accepts `state`, reached over `dt` at `acceleration` (chosen from `lambda` with `k`).
    fn push(
        &mut self,
        state: ComState,
        dt: f64,
        acceleration: Vector3<f64>,
        lambda: Option<(f64, f64)>,
        k: Option<f64>,
    ) -> Result<(), PatternError> {
        self.body.commit(&state, dt)?;
        if let Some(last) = self.samples.last_mut() {
            last.state.acceleration = acceleration;
        }
        self.samples.push(TransferSample {
            dt,
            state,
            lambda,
            k,
        });
        Ok(())
    }
}
