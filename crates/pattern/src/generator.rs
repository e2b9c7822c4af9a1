//! Algorithm 1: squat, then per footstep the static CoM target over the support foot (§5),
//! the CoM transfer with both feet down (§6) and the swing with the CoM held; finally both feet
//! side by side and rise.

use std::collections::BTreeMap;

use nalgebra::{DVector, Isometry3, Vector2, Vector3};
use wrenchwalk_cone::{
    Contact, FrictionModel, Wrench, WrenchCone, angular_inertia_wrench, static_demand,
};
use wrenchwalk_distance::{ConeProjector, WarmStart};
use wrenchwalk_kinematics::RobotMotion;

use crate::body::{
    Body, BodyTracker, ComTracking, Posture, TorqueGuard, VELOCITY_PROBE, static_torque_error,
};
use crate::bounds::MAX_TRANSFER_DURATION;
use crate::domain::static_domain;
use crate::error::PatternError;
use crate::frame::LocalFrame;
use crate::margin::{FloorWarm, MarginFloor, margin};
use crate::scenario::{ComHeight, Foot, Gait, PlacedPlan, Scenario};
use crate::speed::{Excess, SPEED_RETRIES, SPEED_TARGET, SpeedLimits};
use crate::stance::{Stance, Step};
use crate::swing::{SwingPath, plan_swing};
use crate::torques::{EffortLimits, SoleCone, TORQUE_TARGET, TorqueExcess, projecting};
use crate::transfer::{
    ComState, LateLanding, TransferSample, TransferSettings, transfer_after_landing,
};
use crate::walk::{
    ComHeightUsed, FootholdRecord, Pattern, Phase, PhaseStats, Sample, Slowdown, SlowdownCause,
};
use wrenchwalk_kinematics::window_motion;

/// How far below full extension the walk starts and ends, m: straight knees are a kinematic
/// singularity, where joint speeds (and so `L̇`) blow up.
pub const KNEE_BEND: f64 = 0.01;

/// Options of the generator beyond the scenario's gait.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Include the angular inertia wrench `w_A` of the legs' motion in the criterion (the
    /// paper's full criterion). Off, the CoM is treated as a point mass.
    pub angular_momentum: bool,
    /// Compute the stability margin of every `margin_stride`-th sample (and each phase's first
    /// and last); margins cost twelve ray intervals each.
    pub margin_stride: usize,
    /// How many times a swing may be slowed down when `w_A` leaves the cone (or the swing's
    /// margin floor): each time by the factor the time scaling of `w_A` asks for, between
    /// 1.05× and 1.5×, and in all to at most 1.5^`swing_retries` times the scenario's swing
    /// duration.
    pub swing_retries: usize,
    /// Track the whole-body CoM: place the pelvis so that the CoM of the whole posture (legs
    /// included) follows the plan, instead of the paper's CoM fixed at the hip (§8.3).
    pub whole_body_com: bool,
    /// The smallest stability margin a swing sample may have, as a fraction of the margin of
    /// the weight alone at the held CoM (force and moment margins each; see
    /// [`crate::margin`]). The paper only asks that `−w_G + w_A` be inside the single-support
    /// cone; a swing that just meets that leaves the supporting foot on the verge of sliding
    /// or twisting, where any difference between the model and the robot (joint compliance,
    /// friction) tips it over. A swing whose samples fall below the floor is slowed down
    /// (see [`Options::swing_retries`]) like one leaving the cone. 0 is the paper's criterion;
    /// 1 would allow no swing at all.
    pub swing_margin: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            angular_momentum: true,
            margin_stride: 20,
            swing_retries: 6,
            whole_body_com: true,
            swing_margin: SWING_MARGIN_FRACTION,
        }
    }
}

/// Default [`Options::swing_margin`]: half the static margin kept in reserve during swings.
pub const SWING_MARGIN_FRACTION: f64 = 0.5;

/// A pattern, its per-phase statistics, and what the generator chose that the scenario did
/// not say.
#[derive(Debug, Clone, PartialEq)]
pub struct Generated {
    /// The pattern.
    pub pattern: Pattern,
    /// Per phase: samples, smallest margin, λ range.
    pub stats: BTreeMap<Phase, PhaseStats>,
    /// The CoM height of the start, of each step and of the end, in order, with why it is
    /// not the gait rule's where it is not.
    pub com_heights: Vec<ComHeightUsed>,
    /// Every phase made slower than planned (for a joint's speed limit, or a swing's margin),
    /// in time order.
    pub slowdowns: Vec<Slowdown>,
}

/// Generates the walking pattern of `scenario` with `projector` deciding stability.
pub fn generate<P: ConeProjector + ?Sized>(
    scenario: &Scenario,
    projector: &P,
    options: &Options,
) -> Result<Generated, PatternError> {
    let body = scenario.body()?;
    generate_with_body(scenario, &body, projector, options)
}

/// As [`generate`], with the robot already loaded.
pub fn generate_with_body<P: ConeProjector + ?Sized>(
    scenario: &Scenario,
    body: &Body,
    projector: &P,
    options: &Options,
) -> Result<Generated, PatternError> {
    let body = &Body {
        whole_body_com: options.whole_body_com,
        ..body.clone()
    };
    let world_plan = scenario.place_footsteps()?;
    // Everything is computed about the start stance, and translated back at the end.
    let frame = LocalFrame::at_start(&world_plan);
    let plan = frame.plan(&world_plan);
    let gait = frame.gait(&scenario.gait);
    let mut b = Builder {
        projector,
        body,
        scenario,
        gait,
        frame,
        options,
        footholds: foothold_records(&plan, gait.friction)?,
        samples: Vec::new(),
        t: 0.0,
        lambda: BTreeMap::new(),
        speeds: SpeedLimits::of(&body.robot),
        efforts: EffortLimits::of(&body.robot, scenario.gait.torque_limits),
        com_heights: Vec::new(),
        slowdowns: Vec::new(),
        landed_beside: None,
    };
    let plan_file = &scenario.footsteps;
    let mut stance = Stance::new([0, 1], &b.footholds, &gait);
    b.within_reach(&stance)
        .map_err(|e| PatternError::at_step(plan_file.start_name(), e))?;
    let (mut posture, mut com) = b.start(&stance).map_err(|e| {
        PatternError::at_step_hinted(format!("{} (squat)", plan_file.start_name()), e, |_| {
            "the squat's CoM height (gait.com_height) is out of the legs' range: raise it \
             nearer the standing CoM (the legs fold to their limits)"
                .into()
        })
    })?;
    // Lines 2–6.
    for (i, (foot, _)) in plan.steps.iter().enumerate() {
        let side = usize::from(*foot == Foot::Right);
        let step = Step {
            number: i + 1,
            side,
            before: &stance,
            after: stance.stepping(side, 2 + i, &b.footholds, &gait),
        };
        let name = || plan_file.step_name(step.number);
        b.within_reach(&step.after)
            .map_err(|e| PatternError::at_step(name(), e))?;
        (posture, com) = b
            .step(&step, &posture, com)
            .map_err(|e| PatternError::at_step_hinted(name(), e, step_hint))?;
        stance = step.after;
    }
    b.end(&stance, &posture, com, plan.steps.len())
        .map_err(|e| {
            PatternError::at_step_hinted(
                format!("{}: end (feet side by side, rise)", plan_file.file),
                e,
                |_| "the last stance is out of the legs' reach at gait.com_height: end with the feet side by side on level footholds".into(),
            )
        })?;
    let world = foothold_records(&world_plan, gait.friction)?;
    b.finish(plan.steps.len(), world)
}

/// A joint that slowing `phase` does not bring within its speed limit (`first` at the planned
/// pace, `now` after slowing): its motion jumps.
fn jump_error(phase: Phase, first: &Excess, now: &Excess) -> PatternError {
    PatternError::JointSpeed {
        joint: first.joint.clone(),
        rate: first.rate,
        limit: first.limit,
        message: format!(
            "slowing the {} down does not help (still {:.3}/s for `{}` after {SPEED_RETRIES} \
             slower tries at most: its motion jumps, a leg through a singularity or between \
             inverse-kinematics solutions?): change gait.com_height or the footholds",
            phase.name(),
            now.rate,
            now.joint
        ),
    }
}

/// What to change when a leg cannot reach during a step, by the phase it failed in.
fn step_hint(phase: Option<&str>) -> String {
    if phase == Some(Phase::Swing.name()) {
        "the swing foot's path leaves the leg's reach from the CoM over the other foot: lower \
         gait.swing_height, or shorten the step (the step is longer or higher than the leg \
         reaches at gait.com_height)"
            .into()
    } else {
        "the foothold is out of the leg's reach from the CoM over the other foot: the step is \
         longer (or higher) than the leg reaches at gait.com_height: shorten the step, or \
         lower gait.com_height"
            .into()
    }
}

/// The footholds of `plan` (the two starting ones, then one per step) with their contacts at
/// friction `mu`; no domains yet.
fn foothold_records(plan: &PlacedPlan, mu: f64) -> Result<Vec<FootholdRecord>, PatternError> {
    let starts = [
        (Foot::Left, &plan.start_left),
        (Foot::Right, &plan.start_right),
    ];
    let steps = plan
        .steps
        .iter()
        .map(|(foot, placement)| (*foot, placement));
    starts
        .into_iter()
        .chain(steps)
        .map(|(foot, placement)| {
            Ok(FootholdRecord {
                foot,
                placement: *placement,
                contacts: placement.contacts(mu)?.to_vec(),
                domain: None,
            })
        })
        .collect()
}

/// A pattern being built, one line of Algorithm 1 after another.
struct Builder<'a, P: ConeProjector + ?Sized> {
    projector: &'a P,
    body: &'a Body,
    scenario: &'a Scenario,
    /// The scenario's gait in the local frame.
    gait: Gait,
    /// The frame everything is computed in (see [`LocalFrame`]).
    frame: LocalFrame,
    options: &'a Options,
    /// The plan's footholds (local frame); the support footholds gain their domains as the walk reaches them.
    footholds: Vec<FootholdRecord>,
    samples: Vec<Sample>,
    /// The time of the last sample.
    t: f64,
    /// Per phase, the range of λ the transfers chose from.
    lambda: BTreeMap<Phase, (f64, f64)>,
    /// The robot's joint speed limits.
    speeds: SpeedLimits,
    /// The robot's joint effort limits (none with `gait.torque_limits = false`).
    efforts: EffortLimits,
    /// The CoM heights used so far (see [`Generated::com_heights`]).
    com_heights: Vec<ComHeightUsed>,
    /// The phases slowed so far (see [`Generated::slowdowns`]).
    slowdowns: Vec<Slowdown>,
    /// The foothold of the foot that stood through the last swing, until the transfer after
    /// it: that transfer's first steps hold on it alone too, lest the landing come late.
    landed_beside: Option<usize>,
}

impl<P: ConeProjector + ?Sized> Builder<'_, P> {
    /// The CoM height of `stance` must be one the legs reach: at most as high above the soles
    /// as the CoM stands upright with the knees just unlocked.
    fn within_reach(&self, stance: &Stance) -> Result<(), PatternError> {
        let above = stance.height - stance.mid().z;
        let reach = self.body.standing_height - KNEE_BEND;
        if above <= reach {
            return Ok(());
        }
        let (field, value) = match self.scenario.gait.com_height {
            ComHeight::Constant(h) => ("gait.com_height", h),
            ComHeight::AboveFeet(h) => ("gait.com_height_above_feet", h),
        };
        Err(PatternError::Scenario {
            file: self.scenario.file.display().to_string(),
            field,
            message: format!(
                "{value} m puts the CoM {above:.3} m above the feet, above the robot's standing \
                 CoM {:.3} m, beyond the legs' reach (at most {reach:.3} m with the knees \
                 unlocked): lower {field} to at most {:.3} m",
                self.body.standing_height,
                value - (above - reach)
            ),
        })
    }

    /// Upright over `mid` (knees just unlocked): where the walk starts and ends.
    fn upright(&self, mid: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(mid.x, mid.y, mid.z + self.body.standing_height - KNEE_BEND)
    }

    /// Line 1: upright over the middle of the feet, then squat to the stance's CoM height.
    /// Returns the posture and the CoM reached.
    fn start(&mut self, stance: &Stance) -> Result<(Posture, Vector3<f64>), PatternError> {
        let mid = stance.mid();
        let stand = self.upright(&mid);
        let mut q = self.body.rest.clone();
        let pelvis = self
            .body
            .place(
                &stand,
                stance.yaw(),
                &stance.soles,
                &mut q,
                &mut ComTracking::default(),
            )
            .map_err(|e| e.in_phase(Phase::Start.name(), 0.0))?;
        let posture = Posture {
            pelvis,
            soles: stance.soles,
            q,
            angular_momentum: Vector3::zeros(),
        };
        let squat = Vector3::new(mid.x, mid.y, stance.height);
        let posture = self.transfer((Phase::Start, 0), stance, &posture, stand, squat)?;
        self.com_heights
            .push(self.height_used((Phase::Start, 0), stance, stance.height, None));
        Ok((posture, squat))
    }

    /// Lines 3–5 of one step: the CoM over the support foot alone (line 3), moved there with
    /// both feet down (line 4), then the swing (line 5). Returns the posture and CoM landed.
    fn step(
        &mut self,
        step: &Step,
        posture: &Posture,
        com: Vector3<f64>,
    ) -> Result<(Posture, Vector3<f64>), PatternError> {
        let support = step.support();
        let domain = static_domain(
            self.projector,
            &self.footholds[support].contacts,
            self.body.mass,
            self.gait.directions,
        )?
        .ok_or_else(|| {
            PatternError::Infeasible {
                message: "no CoM position is statically stable over the support foot alone \
                          (a foothold steeper than the friction angle?): raise gait.friction if \
                          the ground allows it, or choose a flatter foothold"
                    .into(),
            }
            .in_phase(Phase::Transfer.name(), self.t)
        })?;
        let center = domain.center;
        self.footholds[support].domain = Some(domain);
        let landed = self.transfer_and_swing(step, posture, com, &center)?;
        self.landed_beside = Some(support);
        if let Some(last) = self.samples.last_mut() {
            // Landed: the foot is on its new foothold.
            if step.side == 0 {
                last.left_foothold = Some(step.landing());
            } else {
                last.right_foothold = Some(step.landing());
            }
        }
        Ok(landed)
    }

    /// Lines 4–5 with the CoM held over `center`. Its height suits both the stance now and the
    /// one after the step: a foot about to land lower (a lower cylinder) must still reach, so
    /// the lower of the two rules. That is the highest CoM; where the swing leg would pass near
    /// full stretch (its momentum then leaves the cone however slowly it moves), the step is
    /// redone with the CoM lower, and where a leg folds to its limits, higher
    /// ([`HEIGHT_TRIES`]). Returns the posture and CoM landed, or why the plain rule failed
    /// (not why the last, most distorted, try did).
    fn transfer_and_swing(
        &mut self,
        step: &Step,
        posture: &Posture,
        com: Vector3<f64>,
        center: &Vector2<f64>,
    ) -> Result<(Posture, Vector3<f64>), PatternError> {
        let rule_height = step.before.height.min(step.after.height);
        let (mark, t_mark, slowed_mark) = (self.samples.len(), self.t, self.slowdowns.len());
        let mut first_error: Option<PatternError> = None;
        for dz in HEIGHT_TRIES {
            self.samples.truncate(mark);
            self.slowdowns.truncate(slowed_mark);
            self.t = t_mark;
            let target = Vector3::new(center.x, center.y, rule_height + dz);
            let outcome = self
                .transfer(
                    (Phase::Transfer, step.number),
                    step.before,
                    posture,
                    com,
                    target,
                )
                .and_then(|p| self.swing(step, &p, target));
            match outcome {
                Ok(landed) => {
                    let mut reasons = Vec::new();
                    if step.after.height < step.before.height {
                        reasons.push(format!(
                            "the feet after the step are lower, and the rule gives {:.3} m there \
                             (the landing leg must reach)",
                            self.frame.world_z(step.after.height)
                        ));
                    }
                    if let Some(e) = first_error.as_ref().filter(|_| dz != 0.0) {
                        reasons.push(format!(
                            "at {:.3} m the step failed ({e}); redone {:.0} cm {}",
                            self.frame.world_z(rule_height),
                            100.0 * dz.abs(),
                            if dz < 0.0 { "lower" } else { "higher" }
                        ));
                    }
                    let reason = (!reasons.is_empty()).then(|| reasons.join("; "));
                    let used = self.height_used(
                        (Phase::Transfer, step.number),
                        step.before,
                        target.z,
                        reason,
                    );
                    self.com_heights.push(used);
                    return Ok((landed, target));
                }
                Err(e) => {
                    first_error.get_or_insert(e);
                }
            }
        }
        Err(first_error.unwrap_or_else(|| PatternError::Infeasible {
            message: "no CoM height was tried".into(),
        }))
    }

    /// Line 7: the CoM between the feet, then rise.
    fn end(
        &mut self,
        stance: &Stance,
        posture: &Posture,
        com: Vector3<f64>,
        steps: usize,
    ) -> Result<(), PatternError> {
        let mid = stance.mid();
        let centre = Vector3::new(mid.x, mid.y, stance.height);
        let posture = self.transfer((Phase::End, steps), stance, posture, com, centre)?;
        self.landed_beside = None;
        self.com_heights
            .push(self.height_used((Phase::End, steps), stance, stance.height, None));
        let rise = self.upright(&mid);
        self.transfer((Phase::End, steps), stance, &posture, centre, rise)?;
        Ok(())
    }

    /// The pattern of the samples appended, with `L̇` as the forward difference the criterion
    /// was checked with (see `Sample`), and its per-phase statistics.
    fn finish(
        mut self,
        steps: usize,
        world: Vec<FootholdRecord>,
    ) -> Result<Generated, PatternError> {
        for k in 0..self.samples.len() {
            self.samples[k].angular_momentum_rate = match self.samples.get(k + 1) {
                Some(next) if next.t > self.samples[k].t => {
                    (next.angular_momentum - self.samples[k].angular_momentum)
                        / (next.t - self.samples[k].t)
                }
                _ => Vector3::zeros(),
            };
        }
        let pattern = Pattern {
            joint_names: self.body.robot.dof_names().map(str::to_string).collect(),
            footholds: self.footholds,
            samples: self.samples,
            mass: self.body.mass,
            steps,
        };
        let stats = phase_stats(&pattern, self.projector, self.options, &self.lambda)?;
        let mut pattern = pattern;
        for s in &mut pattern.samples {
            self.frame.sample_to_world(s);
        }
        for (local, world) in pattern.footholds.iter_mut().zip(world) {
            let mut domain = local.domain.take();
            if let Some(d) = &mut domain {
                self.frame.domain_to_world(d);
            }
            *local = FootholdRecord { domain, ..world };
        }
        Ok(Generated {
            pattern,
            stats,
            com_heights: self.com_heights,
            slowdowns: self.slowdowns,
        })
    }

    /// The record of CoM height `z` (local) used by `part` over the feet of `stance`.
    fn height_used(
        &self,
        (phase, step): (Phase, usize),
        stance: &Stance,
        z: f64,
        reason: Option<String>,
    ) -> ComHeightUsed {
        ComHeightUsed {
            phase,
            step,
            height: self.frame.world_z(z),
            above_feet: z - stance.mid().z,
            rule: self.frame.world_z(stance.height),
            reason,
        }
    }

    /// A transfer of the CoM (line 4, and the squat and rise of lines 1 and 7) from the
    /// posture `start` and CoM `from` to `target`, the soles of `stance` fixed, facing between
    /// them at the end; appends its samples as `(phase, step)`.
    fn transfer(
        &mut self,
        part: (Phase, usize),
        stance: &Stance,
        start: &Posture,
        from: Vector3<f64>,
        target: Vector3<f64>,
    ) -> Result<Posture, PatternError> {
        let (samples, postures, slowed) =
            self.transfer_samples(part.0, stance, start, from, target)?;
        if let Some(slowed) = slowed {
            self.slowdowns.push(Slowdown {
                step: part.1,
                ..slowed
            });
        }
        Ok(self.append_transfer(part, stance, start, &samples, postures))
    }

    /// The transfer's samples and the posture at each after the first, no joint faster than
    /// its speed limit, and how it was slowed for them (`None`: not at all). A transfer whose
    /// joints would pass their limits is redone with the CoM's speed capped (see
    /// [`TransferSettings::max_speed`]): along the fixed line the joints' speeds are the
    /// CoM's speed times how fast they change along it, so the cap is the speed at the worst
    /// step scaled to [`SPEED_TARGET`] of the limit there.
    fn transfer_samples(
        &self,
        phase: Phase,
        stance: &Stance,
        start: &Posture,
        from: Vector3<f64>,
        target: Vector3<f64>,
    ) -> Result<TransferRun, PatternError> {
        let t0 = self.t;
        let length = (target - from).norm();
        let mut max_speed = f64::INFINITY;
        let mut first: Option<(f64, Excess)> = None;
        let mut last: Option<(Excess, f64)> = None;
        let mut torque: Option<TorqueExcess> = None;
        for attempt in 0..=SPEED_RETRIES {
            let (samples, postures, refused) = self
                .transfer_at(stance, start, from, target, max_speed, true)
                .map_err(|(e, committed)| {
                    // A joint's torque is that of the last sample committed; anything else
                    // failed at the candidate after it.
                    let at = if matches!(e, PatternError::JointTorque { .. }) {
                        committed
                    } else {
                        committed + 1
                    };
                    e.in_phase(phase.name(), t0 + at as f64 * self.gait.time_step)
                })?;
            if torque.is_none() {
                torque = refused;
            }
            let qs = std::iter::once(&start.q).chain(postures.iter().map(|p| &p.q));
            let steps = self.speeds.steps(qs.zip(samples.iter().map(|s| s.dt)));
            let duration: f64 = samples.iter().map(|s| s.dt).sum();
            let Some(worst) = SpeedLimits::over(&steps).cloned() else {
                let mut causes = Vec::new();
                // How long the transfer would have lasted without the torque limits: the
                // same transfer with them off (only when they refused a sample).
                let mut planned = first.as_ref().map(|(planned, _)| *planned);
                if let Some(e) = torque {
                    if planned.is_none() {
                        planned = self
                            .transfer_at(stance, start, from, target, f64::INFINITY, false)
                            .ok()
                            .map(|(s, _, _)| s.iter().map(|s| s.dt).sum());
                    }
                    causes.push(SlowdownCause::Torque {
                        joint: e.joint,
                        torque: e.torque,
                        limit: e.limit,
                    });
                }
                if let Some((_, e)) = first {
                    causes.push(SlowdownCause::JointSpeed {
                        joint: e.joint,
                        rate: e.rate,
                        limit: e.limit,
                    });
                }
                let slowed = (!causes.is_empty()).then(|| Slowdown {
                    phase,
                    step: 0,
                    t: t0,
                    planned: planned.unwrap_or(duration),
                    duration,
                    causes,
                });
                return Ok((samples, postures, slowed));
            };
            let at = t0 + samples[..=worst.sample].iter().map(|s| s.dt).sum::<f64>();
            let (planned, excess) = first.get_or_insert((duration, worst.clone())).clone();
            for e in steps.iter().filter(|e| e.ratio() > SPEED_TARGET) {
                let (a, b) = (&samples[e.sample - 1], &samples[e.sample]);
                let speed = (b.state.position - a.state.position).norm() / b.dt;
                max_speed = max_speed.min(speed * SPEED_TARGET / e.ratio());
            }
            let slowing_helps = attempt == 0 || worst.ratio() < 0.9 * excess.ratio();
            if !slowing_helps {
                return Err(jump_error(phase, &excess, &worst).in_phase(phase.name(), at));
            }
            if !(max_speed * 0.5 * MAX_TRANSFER_DURATION > length) {
                return Err(PatternError::JointSpeed {
                    joint: excess.joint,
                    rate: excess.rate,
                    limit: excess.limit,
                    message: format!(
                        "within the limit the CoM could move at only {max_speed:.2e} m/s, and the \
                         {length:.3} m {} (planned {planned:.2} s) would last longer than {:.0} s: \
                         ask less of the joint (gait.com_height farther from the legs' full \
                         stretch, shorter steps), or raise its limit in the URDF if the robot \
                         allows it",
                        phase.name(),
                        0.5 * MAX_TRANSFER_DURATION
                    ),
                }
                .in_phase(phase.name(), at));
            }
            last = Some((worst, at));
        }
        let (worst, at) = last.expect("the loop ran");
        let excess = first.map_or_else(|| worst.clone(), |(_, e)| e);
        Err(jump_error(phase, &excess, &worst).in_phase(phase.name(), at))
    }

    /// One transfer with the CoM no faster than `max_speed`, `k` halved while even braking
    /// cannot absorb the legs' momentum (near a stretched leg, say), and, with `torques`, no
    /// joint beyond its effort limit (a sample beyond one is refused like an unstable one):
    /// the samples, the posture at each after the first and the first sample refused for a
    /// joint's torque, or the failure and how many samples were committed before it.
    fn transfer_at(
        &self,
        stance: &Stance,
        start: &Posture,
        from: Vector3<f64>,
        target: Vector3<f64>,
        max_speed: f64,
        torques: bool,
    ) -> Result<TransferAttempt, (PatternError, usize)> {
        let cone = WrenchCone::about_centroid(&stance.contacts, FrictionModel::Exact)
            .map_err(|e| (e.into(), 0))?;
        let late_cone = match self.landed_beside {
            Some(i) if self.gait.landing_time() > 0.0 => Some(
                WrenchCone::about_centroid(&self.footholds[i].contacts, FrictionModel::Exact)
                    .map_err(|e| (e.into(), 0))?,
            ),
            _ => None,
        };
        let late = late_cone.as_ref().map(|cone| LateLanding {
            cone,
            duration: self.gait.landing_time(),
        });
        let yaw0 = self.body.pelvis_yaw(&start.pelvis);
        let mut k = self.gait.k;
        let model = projecting(self.projector);
        let soles = if torques && !self.efforts.is_empty() {
            let sole = |side: usize| {
                SoleCone::new(
                    &self.body.robot,
                    self.body.legs[side].sole_link(),
                    &self.footholds[stance.on[side]].contacts,
                )
            };
            Some([sole(0).map_err(|e| (e, 0))?, sole(1).map_err(|e| (e, 0))?])
        } else {
            None
        };
        // The sample before the start (the start is the last one appended), for the start's
        // finite differences.
        let before = match self.samples.as_slice() {
            [.., a, b] => Some((a.pelvis, a.q.clone(), b.t - a.t)),
            _ => None,
        };
        if let Some(stance_soles) = &soles {
            self.target_torques(stance, start, target, stance_soles)
                .map_err(|e| (e, 0))?;
        }
        let mut refused: Option<TorqueExcess> = None;
        loop {
            let mut tracker = BodyTracker::new(
                self.body,
                start.clone(),
                (from, target),
                (yaw0, stance.yaw()),
                self.options.angular_momentum,
            );
            if let Some(stance) = &soles {
                tracker = tracker.with_torque_guard(
                    TorqueGuard {
                        model: &model,
                        limits: &self.efforts,
                        stance: stance.clone(),
                        first_refused: None,
                        last_refused: None,
                        warm: Default::default(),
                        to_world: self.world_point(&Vector3::zeros()),
                    },
                    before.clone(),
                );
            }
            let time_step = self.gait.time_step;
            let settings = TransferSettings {
                k,
                time_step,
                max_samples: (MAX_TRANSFER_DURATION / time_step).ceil() as usize,
                max_speed,
                max_jerk: self.gait.max_jerk,
            };
            let attempt = transfer_after_landing(
                self.projector,
                (&cone, late),
                self.body.mass,
                (from, target),
                &settings,
                &mut tracker,
            );
            let guard = tracker.torque_guard();
            if refused.is_none() {
                refused = guard.and_then(|g| g.first_refused.clone());
            }
            let last_refused = guard.and_then(|g| g.last_refused.clone());
            match attempt {
                Ok(samples) => {
                    return Ok((samples, std::mem::take(&mut tracker.postures), refused));
                }
                Err(PatternError::Infeasible { .. }) if k > MIN_TRANSFER_K => k *= 0.5,
                // Refused for a joint's torque even at the smallest k.
                Err(PatternError::Infeasible { message }) if last_refused.is_some() => {
                    let e = last_refused.expect("matched");
                    return Err((
                        PatternError::JointTorque {
                            joint: e.joint,
                            torque: e.torque,
                            limit: e.limit,
                            message: format!(
                                "the transfer's samples stay beyond it even with k lowered to \
                                 {k} (then: {message}): raise gait.com_height (bend the knees \
                                 less), shorten the step, or raise the joint's effort in the \
                                 URDF if the robot allows it (gait.torque_limits = false turns \
                                 the test off)"
                            ),
                        },
                        tracker.postures.len(),
                    ));
                }
                Err(e) => return Err((e, tracker.postures.len())),
            }
        }
    }

    /// A point of the local frame in the world.
    fn world_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.frame
            .world_pose(&Isometry3::translation(p.x, p.y, p.z))
            .translation
            .vector
    }

    /// The transfer's target at rest must not need more of a joint than its effort limit: no
    /// timing of the transfer changes the posture it ends in (a squat too deep for the knees,
    /// a CoM over one foot that its knee cannot hold). A target the legs cannot reach is left
    /// to the transfer to report.
    fn target_torques(
        &self,
        stance: &Stance,
        start: &Posture,
        target: Vector3<f64>,
        soles: &[SoleCone; 2],
    ) -> Result<(), PatternError> {
        let mut q = start.q.clone();
        let Ok(pelvis) = self.body.place(
            &target,
            stance.yaw(),
            &stance.soles,
            &mut q,
            &mut ComTracking::default(),
        ) else {
            return Ok(());
        };
        let model = projecting(self.projector);
        let torques = model(
            &self.body.robot,
            &RobotMotion::at_rest(pelvis, q),
            &[&soles[0], &soles[1]],
            &mut Default::default(),
            Some(&self.efforts),
        )?;
        match self.efforts.over(&torques.torques) {
            Some(e) => Err(static_torque_error(
                &e,
                &self.world_point(&target),
                "where this phase brings it to rest",
            )),
            None => Ok(()),
        }
    }

    /// Appends a transfer's samples (its first is the last one appended, unless there is none
    /// yet) with the feet of `stance`; returns the last posture.
    fn append_transfer(
        &mut self,
        (phase, step): (Phase, usize),
        stance: &Stance,
        start: &Posture,
        samples: &[TransferSample],
        postures: Vec<Posture>,
    ) -> Posture {
        let mut previous = start.clone();
        let postures = std::iter::once(start.clone()).chain(postures);
        for (i, (ts, posture)) in samples.iter().zip(postures).enumerate() {
            self.t += ts.dt;
            let rate = if ts.dt > 0.0 {
                (posture.angular_momentum - previous.angular_momentum) / ts.dt
            } else {
                Vector3::zeros()
            };
            if i > 0 || self.samples.is_empty() {
                self.samples.push(Sample {
                    t: self.t,
                    phase,
                    step,
                    left_foothold: Some(stance.on[0]),
                    right_foothold: Some(stance.on[1]),
                    com: ts.state,
                    pelvis: posture.pelvis,
                    soles: posture.soles,
                    q: posture.q.clone(),
                    angular_momentum: posture.angular_momentum,
                    angular_momentum_rate: rate,
                });
            } else if let Some(last) = self.samples.last_mut() {
                // The phase's first sample is the previous phase's last: it now carries the
                // acceleration this phase applies from it.
                last.com.acceleration = ts.state.acceleration;
            }
            if let (true, Some(lambda)) = (i > 0, ts.lambda) {
                let range = self
                    .lambda
                    .entry(phase)
                    .or_insert((f64::INFINITY, f64::NEG_INFINITY));
                range.0 = range.0.min(lambda.0);
                range.1 = range.1.max(lambda.1);
            }
            previous = posture;
        }
        previous
    }

    /// Line 5: the swing of the step's foot to its new foothold from the posture `start`, the
    /// CoM held at `com`, lengthened until no joint passes its speed limit, and slowed down
    /// while its samples break the margin floor; appends its samples and returns the landed
    /// posture.
    fn swing(
        &mut self,
        step: &Step,
        start: &Posture,
        com: Vector3<f64>,
    ) -> Result<Posture, PatternError> {
        let t0 = self.t;
        let swing = Phase::Swing.name();
        let gait = &self.gait;
        let robot = &self.scenario.robot;
        let half = Vector3::new(
            0.5 * robot.sole_length,
            0.5 * robot.sole_width,
            0.5 * FOOT_HEIGHT,
        );
        // The terrain is in the world: plan there, and keep the path about the local soles.
        let (from, to) = (start.soles[step.side], step.after.soles[step.side]);
        // The air time, then the slow set-down; a slowed swing plays both slower.
        let scheduled = gait.swing_duration + gait.landing_time();
        let path = SwingPath {
            from,
            to,
            landing_height: gait.landing_height,
            landing_fraction: gait.landing_time() / scheduled,
            ..plan_swing(
                &self.scenario.terrain,
                &self.frame.world_pose(&from),
                &self.frame.world_pose(&to),
                gait.swing_height,
                &half,
                SWING_MARGIN,
            )
            .map_err(|e| e.in_phase(swing, t0))?
        };
        let floor = SwingFloor::new(
            self.projector,
            &self.footholds[step.support()].contacts,
            self.body.mass,
            &com,
            self.options.swing_margin,
        )
        .map_err(|e| e.in_phase(swing, t0))?;
        let dt = gait.time_step;
        let retries = self.options.swing_retries;
        // The duration the margin's slowdowns start from: the scenario's (air time and
        // set-down), or longer where a joint's speed limit asks for it.
        let mut base = scheduled;
        let mut duration = base;
        let mut speed: Option<Excess> = None;
        let mut torque: Option<TorqueExcess> = None;
        let (mut speed_tries, mut margin_tries, mut torque_tries) = (0, 0, 0);
        let mut first_failing: usize;
        loop {
            let n = (duration / dt).ceil().max(2.0) as usize;
            let (postures, failing) = self
                .swing_postures(step, start, com, &path, n, &floor)
                .map_err(|(e, i)| e.in_phase(swing, t0 + i as f64 * dt))?;
            if let Some(&(i, _)) = failing.first() {
                first_failing = i;
            } else {
                // The margin holds: now the joints' speeds (checked after the margin, so that a
                // swing the margin slows anyway is slowed as before).
                let qs = std::iter::once(&start.q).chain(postures.iter().map(|(p, _)| &p.q));
                let steps = self.speeds.steps(qs.map(|q| (q, dt)));
                if let Some(worst) = SpeedLimits::over(&steps).cloned() {
                    // Played `s` times slower along the same path, every joint is `s` times
                    // slower.
                    let longer = duration * worst.ratio() / SPEED_TARGET;
                    let at = t0 + worst.sample as f64 * dt;
                    speed_tries += 1;
                    let planned = speed.get_or_insert(worst.clone()).clone();
                    if speed_tries > SPEED_RETRIES {
                        return Err(jump_error(Phase::Swing, &planned, &worst).in_phase(swing, at));
                    }
                    if longer > MAX_TRANSFER_DURATION {
                        return Err(PatternError::JointSpeed {
                            joint: planned.joint,
                            rate: planned.rate,
                            limit: planned.limit,
                            message: format!(
                                "within the limit the swing would last {longer:.1} s (planned \
                                 {:.2} s), longer than the {MAX_TRANSFER_DURATION:.0} s allowed: \
                                 lower gait.swing_height, shorten the step, or raise the joint's \
                                 limit in the URDF if the robot allows it",
                                scheduled
                            ),
                        }
                        .in_phase(swing, at));
                    }
                    duration = longer;
                    base = base.max(longer);
                    continue;
                }
                // Then the joints' torques: played `s` times slower along the same path, the
                // part of a torque the motion makes is `1/s²` as large.
                if let Some((worst, slower, i)) = self
                    .swing_torques(step, start, &postures)
                    .map_err(|(e, i)| e.in_phase(swing, t0 + i as f64 * dt))?
                {
                    let at = t0 + i as f64 * dt;
                    torque_tries += 1;
                    let planned = torque.get_or_insert(worst.clone()).clone();
                    let longer = duration * slower.clamp(SWING_MIN_SLOWDOWN, SWING_SLOWDOWN);
                    if torque_tries > SPEED_RETRIES || longer > MAX_TRANSFER_DURATION {
                        return Err(PatternError::JointTorque {
                            joint: worst.joint,
                            torque: worst.torque,
                            limit: worst.limit,
                            message: format!(
                                "the swing slowed from {scheduled:.2} s to {duration:.2} s still \
                                 needs that much ({:.1} N·m for `{}` as planned): lower \
                                 gait.swing_height, shorten the step, raise gait.com_height, or \
                                 raise the joint's effort in the URDF if the robot allows it \
                                 (gait.torque_limits = false turns the test off)",
                                planned.torque, planned.joint
                            ),
                        }
                        .in_phase(swing, at));
                    }
                    duration = longer;
                    base = base.max(longer);
                    continue;
                }
                let mut causes: Vec<SlowdownCause> = speed
                    .into_iter()
                    .map(|e| SlowdownCause::JointSpeed {
                        joint: e.joint,
                        rate: e.rate,
                        limit: e.limit,
                    })
                    .collect();
                if margin_tries > 0 {
                    causes.push(SlowdownCause::SwingMargin);
                }
                causes.extend(torque.map(|e| SlowdownCause::Torque {
                    joint: e.joint,
                    torque: e.torque,
                    limit: e.limit,
                }));
                if !causes.is_empty() {
                    self.slowdowns.push(Slowdown {
                        phase: Phase::Swing,
                        step: step.number,
                        t: t0,
                        planned: scheduled,
                        duration: n as f64 * dt,
                        causes,
                    });
                }
                return Ok(self.append_swing(step, start, com, postures));
            }
            let longest = base * SWING_SLOWDOWN.powi(retries as i32);
            if duration >= longest || margin_tries >= retries {
                break;
            }
            margin_tries += 1;
            let failing: Vec<Wrench> = failing.into_iter().map(|(_, w)| w).collect();
            let slower = floor
                .slowdown(self.projector, &failing)
                .map_err(|e| e.in_phase(swing, t0))?;
            duration = (duration * slower.min(SWING_SLOWDOWN)).min(longest);
        }
        Err(PatternError::Infeasible {
            message: format!(
                "the swing leg's angular momentum leaves the single-support cone (or its margin \
                 falls below {:.0}% of the static margin) even slowed to {duration:.2} s: lower \
                 gait.swing_height, shorten the step, or lower --swing-margin",
                100.0 * self.options.swing_margin
            ),
        }
        .in_phase(swing, t0 + first_failing as f64 * dt))
    }

    /// The `n` postures of a swing along `path`, each with its `L̇`, and the `w_A` of every
    /// sample that breaks the floor (with its index, from 1): the whole swing is walked
    /// through even after one does, to learn how much slower it must be. A failure comes with
    /// the index of the sample it happened at.
    fn swing_postures(
        &self,
        step: &Step,
        start: &Posture,
        com: Vector3<f64>,
        path: &SwingPath,
        n: usize,
        floor: &SwingFloor,
    ) -> Result<SwingRun, (PatternError, usize)> {
        let (dt, side) = (self.gait.time_step, step.side);
        let mut postures = Vec::with_capacity(n);
        let mut last = start.clone();
        let mut failing = Vec::new();
        let mut tracker = BodyTracker::new(
            self.body,
            start.clone(),
            (com, com),
            (
                self.body.pelvis_yaw(&start.pelvis),
                self.body.pelvis_yaw(&start.pelvis),
            ),
            self.options.angular_momentum,
        );
        let swing_time = n as f64 * dt;
        let mut warm = FloorWarm::default();
        for i in 1..=n {
            let at = |e: PatternError| (e, i);
            let tau = i as f64 / n as f64;
            let mut soles = start.soles;
            soles[side] = path.at(tau);
            let mut next = soles;
            next[side] = path.at((tau + VELOCITY_PROBE / swing_time).min(1.0));
            let posture = tracker
                .posture(&com, &Vector3::zeros(), soles, next)
                .map_err(at)?;
            let rate = (posture.angular_momentum - last.angular_momentum) / dt;
            let w_a = angular_inertia_wrench(&rate).map_err(|e| at(e.into()))?;
            if !floor.holds(self.projector, &w_a, &mut warm).map_err(at)? {
                failing.push((i, w_a));
            }
            tracker.commit_posture(posture.clone());
            postures.push((posture.clone(), rate));
            last = posture;
        }
        Ok((postures, failing))
    }

    /// The joints' torques over a swing's `postures` from `start` (the last sample appended),
    /// differenced as `check` differences the pattern: at the start (both feet down; the
    /// sample before it is the one appended before), at every sample in the air (the support
    /// foot alone) and at the landing (both feet down, taken at rest after it, as the next
    /// transfer starts). `None` when every joint is within its limit; else the first joint
    /// beyond its limit, how many times slower the swing must be played for every sample's
    /// worst joint (a torque `τ₀ + Δτ` with `τ₀` the posture's at rest becomes `τ₀ + Δτ/s²`),
    /// and the sample's index (0: the start). An error, with the sample's index, where the
    /// posture at rest already needs too much.
    fn swing_torques(
        &self,
        step: &Step,
        start: &Posture,
        postures: &[SwingSample],
    ) -> Result<Option<SwingTorque>, (PatternError, usize)> {
        if self.efforts.is_empty() || postures.is_empty() {
            return Ok(None);
        }
        let dt = self.gait.time_step;
        let side = step.side;
        let sole = |s: usize, foothold: usize| {
            SoleCone::new(
                &self.body.robot,
                self.body.legs[s].sole_link(),
                &self.footholds[foothold].contacts,
            )
            .map_err(|e| (e, 0))
        };
        let support = sole(1 - side, step.support())?;
        let lifting = sole(side, step.before.on[side])?;
        let landed = sole(side, step.landing())?;
        let pair = |swinging| {
            if side == 0 {
                [swinging, &support]
            } else {
                [&support, swinging]
            }
        };
        let (start_stance, landed_stance) = (pair(&lifting), pair(&landed));
        let alone = [&support];
        let model = projecting(self.projector);
        let robot = &self.body.robot;
        // The samples around: the one before the start, the start, the swing's, and the
        // landing again (at rest after it).
        let before = match self.samples.as_slice() {
            [.., a, b] if b.t > a.t => Some((-(b.t - a.t), &a.pelvis, &a.q)),
            _ => None,
        };
        let n = postures.len();
        let at = |i: isize| -> (f64, &Isometry3<f64>, &DVector<f64>) {
            if i < 0 {
                before.unwrap_or((-dt, &start.pelvis, &start.q))
            } else if i == 0 {
                (0.0, &start.pelvis, &start.q)
            } else {
                let p = &postures[(i as usize).min(n) - 1].0;
                (i as f64 * dt, &p.pelvis, &p.q)
            }
        };
        let mut first: Option<(TorqueExcess, usize)> = None;
        let mut slower: f64 = 1.0;
        let mut warm: [WarmStart; 2] = Default::default();
        for i in 0..=n {
            let stance: &[&SoleCone] = if i == 0 {
                &start_stance
            } else if i == n {
                &landed_stance
            } else {
                &alone
            };
            let k = i as isize;
            let window = [at(k - 1), at(k), at(k + 1)];
            // The landing is taken at rest after it: its next sample is itself, a step later.
            let window = if i == n {
                [
                    window[0],
                    window[1],
                    (window[1].0 + dt, window[1].1, window[1].2),
                ]
            } else {
                window
            };
            let motion = window_motion(window);
            let torques = model(robot, &motion, stance, &mut warm, Some(&self.efforts));
            let Some(excess) = self.efforts.over(&torques.map_err(|e| (e, i))?.torques) else {
                continue;
            };
            let rest = RobotMotion::at_rest(motion.root, motion.q.clone());
            let still = model(robot, &rest, stance, &mut warm, None).map_err(|e| (e, i))?;
            if let Some(e) = self.efforts.over(&still.torques) {
                let com = robot
                    .center_of_mass(&motion.root, &motion.q)
                    .map_err(|e| (e.into(), i))?;
                return Err((
                    static_torque_error(&e, &self.world_point(&com), "in this posture"),
                    i,
                ));
            }
            // |τ₀ + Δτ/s²| ≤ target · limit, on the side the torque passes the limit.
            let sign = excess.torque.signum();
            let (static_part, moving) = (
                sign * still.torques[excess.dof],
                sign * (excess.torque - still.torques[excess.dof]),
            );
            let room = TORQUE_TARGET * excess.limit - static_part;
            let s = if room > 0.0 && moving > 0.0 {
                (moving / room).sqrt()
            } else {
                SWING_SLOWDOWN
            };
            slower = slower.max(s * SWING_SCALING_SAFETY);
            first.get_or_insert((excess, i));
        }
        Ok(first.map(|(e, i)| (e, slower, i)))
    }

    /// Appends a swing's samples, the CoM at rest at `com`; returns the landed posture.
    fn append_swing(
        &mut self,
        step: &Step,
        start: &Posture,
        com: Vector3<f64>,
        postures: Vec<SwingSample>,
    ) -> Posture {
        let (left_foothold, right_foothold) = step.before.lifting(step.side);
        let mut last = start.clone();
        for (posture, rate) in postures {
            self.t += self.gait.time_step;
            self.samples.push(Sample {
                t: self.t,
                phase: Phase::Swing,
                step: step.number,
                left_foothold,
                right_foothold,
                com: ComState::at_rest(com),
                pelvis: posture.pelvis,
                soles: posture.soles,
                angular_momentum: posture.angular_momentum,
                q: posture.q.clone(),
                angular_momentum_rate: rate,
            });
            last = posture;
        }
        last
    }
}

/// A swing's first joint beyond its effort limit, how many times slower the swing must be
/// played, and the index of the sample (see `Builder::swing_torques`).
type SwingTorque = (TorqueExcess, f64, usize);

/// A swing's posture at one sample, with its `L̇`.
type SwingSample = (Posture, Vector3<f64>);

/// A swing's samples, and the `w_A` of those that break the margin floor, by index from 1.
type SwingRun = (Vec<SwingSample>, Vec<(usize, Wrench)>);

/// A transfer's samples, the posture at each after the first, and how it was slowed.
type TransferRun = (Vec<TransferSample>, Vec<Posture>, Option<Slowdown>);

/// One transfer's samples, the posture at each after the first, and the first sample refused
/// for a joint's torque.
type TransferAttempt = (Vec<TransferSample>, Vec<Posture>, Option<TorqueExcess>);

/// What a swing must keep: the support foot's cone, the weight's demand at the held CoM, and
/// the margin floor of [`Options::swing_margin`] under them.
struct SwingFloor {
    cone: WrenchCone,
    weight: Wrench,
    floor: MarginFloor,
}

impl SwingFloor {
    /// The floor over the `support` contacts for the weight of `mass` at `com`, `fraction` of
    /// its static margin.
    fn new<P: ConeProjector + ?Sized>(
        projector: &P,
        support: &[Contact],
        mass: f64,
        com: &Vector3<f64>,
        fraction: f64,
    ) -> Result<Self, PatternError> {
        let cone = WrenchCone::about_centroid(support, FrictionModel::Exact)?;
        let c = cone.reference();
        let weight = static_demand(mass, com, &c)?;
        let floor = MarginFloor::new(projector, &cone, &weight, fraction)?;
        Ok(SwingFloor {
            cone,
            weight,
            floor,
        })
    }

    /// Whether the weight with the legs' `w_a` on top keeps the floor.
    fn holds<P: ConeProjector + ?Sized>(
        &self,
        projector: &P,
        w_a: &Wrench,
        warm: &mut FloorWarm,
    ) -> Result<bool, PatternError> {
        self.floor
            .holds_warm(projector, &self.cone, &(self.weight + w_a), warm)
    }

    /// How much slower to play a swing whose samples' `failing` `w_A` broke the floor. Played
    /// `s` times slower along the same path, the legs' momentum is `1/s` and its rate `1/s²`
    /// as large: the largest share `λ = 1/s²` of every failing `w_A` the floor admits (an
    /// interval from 0, the cone being convex) gives the duration to try.
    fn slowdown<P: ConeProjector + ?Sized>(
        &self,
        projector: &P,
        failing: &[Wrench],
    ) -> Result<f64, PatternError> {
        let mut warm = vec![FloorWarm::default(); SWING_SCALING_SAMPLES];
        let share = largest_share(failing, |i, w| self.holds(projector, &w, &mut warm[i]))?;
        Ok(if share > 0.0 {
            (SWING_SCALING_SAFETY / share.sqrt()).max(SWING_MIN_SLOWDOWN)
        } else {
            SWING_SLOWDOWN
        })
    }
}

/// The most a failed swing is slowed down per attempt (and the factor of the longest swing
/// allowed per [`Options::swing_retries`]).
const SWING_SLOWDOWN: f64 = 1.5;

/// The least it is slowed, so that attempts make progress where the time-scaling estimate is
/// off (finite differences on a new grid).
const SWING_MIN_SLOWDOWN: f64 = 1.05;

/// Extra slowdown over the time-scaling estimate, for the same reason.
const SWING_SCALING_SAFETY: f64 = 1.02;

/// How many of a failed swing's samples, those with the largest `w_A`, set its next duration;
/// the next attempt checks every sample anyway.
const SWING_SCALING_SAMPLES: usize = 3;

/// The largest `λ ∈ [0, 1]` with `holds(λ w)` for the largest few `w` of `failing` (each of
/// which fails at `λ = 1`), by bisection to 1e-4; 0 when even `λ = 0` fails.
///
/// `holds(i, w)` tests `w` for the `i`-th of those samples (successive tests of one sample are
/// close: the caller may warm-start them).
fn largest_share(
    failing: &[Wrench],
    mut holds: impl FnMut(usize, Wrench) -> Result<bool, PatternError>,
) -> Result<f64, PatternError> {
    let mut worst = failing.to_vec();
    worst.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    worst.truncate(SWING_SCALING_SAMPLES);
    let failing = &worst;
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    if !holds(0, Wrench::zeros())? {
        return Ok(0.0);
    }
    while hi - lo > 1e-4 {
        let mid = 0.5 * (lo + hi);
        let mut all = true;
        for (i, w) in failing.iter().enumerate() {
            if !holds(i, *w * mid)? {
                all = false;
                break;
            }
        }
        if all {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(lo)
}

/// The CoM heights (m, relative to the height rule) a step is tried at, in order: lower first
/// (a swing leg near full stretch), then higher (a leg folded to its joint limits, which
/// whole-body CoM tracking makes likelier: a lifted leg raises the CoM, so the pelvis sinks).
const HEIGHT_TRIES: [f64; 6] = [0.0, -0.03, -0.06, -0.09, 0.03, 0.06];

/// The smallest `k` a transfer is retried with before the generator gives up.
const MIN_TRANSFER_K: f64 = 0.01;

/// Height of the sole's box for swing clearance, m (the paper's foot: 0.11 m).
const FOOT_HEIGHT: f64 = 0.11;
/// Smallest clearance between the swinging sole's box and the terrain, m.
const SWING_MARGIN: f64 = 0.005;

/// The demand `−w_G + w_L + w_A` of a sample, about the centroid of its support contacts.
pub fn sample_demand(
    pattern: &Pattern,
    sample: &Sample,
) -> Result<(WrenchCone, wrenchwalk_cone::Wrench), PatternError> {
    let cone = WrenchCone::about_centroid(&pattern.support_contacts(sample), FrictionModel::Exact)?;
    let demand = wrenchwalk_cone::dynamic_demand(
        &wrenchwalk_cone::CentroidalState {
            mass: pattern.mass,
            com: sample.com.position,
            acceleration: sample.com.acceleration,
            angular_momentum_rate: sample.angular_momentum_rate,
        },
        &cone.reference(),
    )?;
    Ok((cone, demand))
}

fn phase_stats<P: ConeProjector + ?Sized>(
    pattern: &Pattern,
    projector: &P,
    options: &Options,
    lambda: &BTreeMap<Phase, (f64, f64)>,
) -> Result<BTreeMap<Phase, PhaseStats>, PatternError> {
    let mut stats: BTreeMap<Phase, PhaseStats> = BTreeMap::new();
    let n = pattern.samples.len();
    let stride = options.margin_stride.max(1);
    // Per stance (the footholds under the feet, hence the cone), warm starts for the floor
    // tests of successive samples.
    let mut warm: BTreeMap<(Option<usize>, Option<usize>), FloorWarm> = BTreeMap::new();
    for (i, s) in pattern.samples.iter().enumerate() {
        let entry = stats.entry(s.phase).or_insert(PhaseStats {
            samples: 0,
            min_margin: f64::INFINITY,
            lambda_range: lambda.get(&s.phase).copied().unwrap_or((0.0, 0.0)),
        });
        entry.samples += 1;
        let boundary = i == 0
            || i + 1 == n
            || pattern.samples[i - 1].phase != s.phase
            || pattern.samples[i + 1].phase != s.phase;
        if i % stride == 0 || boundary {
            let (cone, demand) = sample_demand(pattern, s)?;
            // Only a sample that lowers the phase's minimum needs its margin walked out.
            let floor = MarginFloor::uniform(entry.min_margin);
            let stance = warm.entry((s.left_foothold, s.right_foothold)).or_default();
            let lowers = !(entry.min_margin.is_finite()
                && entry.min_margin > 0.0
                && floor.holds_warm(projector, &cone, &demand, stance)?);
            if lowers {
                entry.min_margin = entry
                    .min_margin
                    .min(margin(projector, &cone, &demand)?.min());
            }
        }
    }
    Ok(stats)
}
