//! Algorithm 1: squat, then per footstep the static CoM target over the support foot (§5),
//! the CoM transfer with both feet down (§6) and the swing with the CoM held; finally both feet
//! side by side and rise.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Vector3};
use wrenchwalk_cone::{
    Contact, FrictionModel, Wrench, WrenchCone, angular_inertia_wrench, static_demand,
};
use wrenchwalk_distance::ConeProjector;

use crate::body::{Body, BodyTracker, ComTracking, Posture, VELOCITY_PROBE, angle_diff};
use crate::domain::static_domain;
use crate::error::PatternError;
use crate::margin::{FloorWarm, MarginFloor, margin};
use crate::scenario::{Foot, Scenario};
use crate::swing::plan_swing;
use crate::transfer::{ComState, TransferSettings, transfer};
use crate::walk::{FootholdRecord, Pattern, Phase, PhaseStats, Sample};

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

/// A pattern and its per-phase statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct Generated {
    /// The pattern.
    pub pattern: Pattern,
    /// Per phase: samples, smallest margin, λ range.
    pub stats: BTreeMap<Phase, PhaseStats>,
}

struct Builder<'a, P: ConeProjector + ?Sized> {
    projector: &'a P,
    body: &'a Body,
    scenario: &'a Scenario,
    options: &'a Options,
    samples: Vec<Sample>,
    t: f64,
    lambda: BTreeMap<Phase, (f64, f64)>,
}

fn mean_yaw(a: f64, b: f64) -> f64 {
    a + 0.5 * angle_diff(b, a)
}

fn sole_yaw(pose: &Isometry3<f64>) -> f64 {
    let x = pose.rotation * Vector3::x();
    x.y.atan2(x.x)
}

impl<P: ConeProjector + ?Sized> Builder<'_, P> {
    fn settings(&self, k: f64) -> TransferSettings {
        TransferSettings {
            k,
            time_step: self.scenario.gait.time_step,
            max_samples: 200_000,
        }
    }

    /// A transfer of the CoM from the last posture to `target` with the soles fixed, facing
    /// `yaw` at the end; appends its samples.
    #[allow(clippy::too_many_arguments)]
    fn transfer(
        &mut self,
        phase: Phase,
        step: usize,
        footholds: (Option<usize>, Option<usize>),
        contacts: &[Contact],
        start: &Posture,
        from: Vector3<f64>,
        target: Vector3<f64>,
        yaw: f64,
    ) -> Result<Posture, PatternError> {
        let cone = WrenchCone::about_centroid(contacts, FrictionModel::Exact)?;
        let yaw0 = sole_yaw(&start.pelvis);
        // The paper reduces k when w_A breaks the criterion; when even braking cannot absorb the
        // legs' momentum (near a stretched leg, say), the whole transfer is redone slower.
        let mut k = self.scenario.gait.k;
        let (samples, postures) = loop {
            let mut tracker = BodyTracker::new(
                self.body,
                start.clone(),
                (from, target),
                (yaw0, yaw),
                self.options.angular_momentum,
            );
            let attempt = transfer(
                self.projector,
                &cone,
                self.body.mass,
                from,
                target,
                &self.settings(k),
                &mut tracker,
            );
            match attempt {
                Ok(samples) => break (samples, std::mem::take(&mut tracker.postures)),
                Err(PatternError::Infeasible { .. }) if k > MIN_TRANSFER_K => k *= 0.5,
                Err(e) => return Err(e),
            }
        };
        let mut previous = start.clone();
        for (i, ts) in samples.iter().enumerate() {
            let posture = if i == 0 {
                start.clone()
            } else {
                postures[i - 1].clone()
            };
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
                    left_foothold: footholds.0,
                    right_foothold: footholds.1,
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
        Ok(previous)
    }

    /// The swing of `foot` from its sole pose in `start` to `to`, the CoM held; appends samples.
    #[allow(clippy::too_many_arguments)]
    fn swing(
        &mut self,
        step: usize,
        foot: Foot,
        support: (Option<usize>, Option<usize>),
        support_contacts: &[Contact],
        start: &Posture,
        com: Vector3<f64>,
        to: &Isometry3<f64>,
    ) -> Result<Posture, PatternError> {
        let gait = &self.scenario.gait;
        let side = usize::from(foot == Foot::Right);
        let sole = self.scenario.robot.sole_length;
        let half = Vector3::new(
            0.5 * sole,
            0.5 * self.scenario.robot.sole_width,
            0.5 * FOOT_HEIGHT,
        );
        let path = plan_swing(
            &self.scenario.terrain,
            &start.soles[side],
            to,
            gait.swing_height,
            &half,
            SWING_MARGIN,
        )?;
        let cone = WrenchCone::about_centroid(support_contacts, FrictionModel::Exact)?;
        let c = cone.reference();
        let weight = static_demand(self.body.mass, &com, &c)?;
        let floor = MarginFloor::new(self.projector, &cone, &weight, self.options.swing_margin)?;
        let dt = gait.time_step;
        let longest = gait.swing_duration * SWING_SLOWDOWN.powi(self.options.swing_retries as i32);
        let mut duration = gait.swing_duration;
        for _ in 0..=self.options.swing_retries {
            let n = (duration / dt).ceil().max(2.0) as usize;
            let mut postures = Vec::with_capacity(n);
            let mut last = start.clone();
            // The legs' momentum of every sample that breaks the floor; the whole swing is
            // walked through even after one does, to learn how much slower it must be.
            let mut failing = Vec::new();
            let mut tracker = BodyTracker::new(
                self.body,
                start.clone(),
                (com, com),
                (sole_yaw(&start.pelvis), sole_yaw(&start.pelvis)),
                self.options.angular_momentum,
            );
            let swing_time = n as f64 * dt;
            let mut warm = FloorWarm::default();
            for i in 1..=n {
                let tau = i as f64 / n as f64;
                let mut soles = start.soles;
                soles[side] = path.at(tau);
                let mut next = soles;
                next[side] = path.at((tau + VELOCITY_PROBE / swing_time).min(1.0));
                let posture = tracker.posture(&com, &Vector3::zeros(), soles, next)?;
                let rate = (posture.angular_momentum - last.angular_momentum) / dt;
                let w_a = angular_inertia_wrench(&rate)?;
                if !floor.holds_warm(self.projector, &cone, &(weight + w_a), &mut warm)? {
                    failing.push(w_a);
                }
                tracker.commit_posture(posture.clone());
                postures.push((posture.clone(), rate));
                last = posture;
            }
            if failing.is_empty() {
                for (posture, rate) in postures {
                    self.t += dt;
                    self.samples.push(Sample {
                        t: self.t,
                        phase: Phase::Swing,
                        step,
                        left_foothold: support.0,
                        right_foothold: support.1,
                        com: ComState::at_rest(com),
                        pelvis: posture.pelvis,
                        soles: posture.soles,
                        angular_momentum: posture.angular_momentum,
                        q: posture.q,
                        angular_momentum_rate: rate,
                    });
                }
                return Ok(last);
            }
            if duration >= longest {
                break;
            }
            // Played `s` times slower along the same path, the legs' momentum is `1/s` and its
            // rate `1/s²` as large: the largest share `λ = 1/s²` of every failing `w_A` the floor
            // admits (an interval from 0, the cone being convex) gives the duration to try.
            let mut warm = vec![FloorWarm::default(); SWING_SCALING_SAMPLES];
            let share = largest_share(&failing, |i, w| {
                floor.holds_warm(self.projector, &cone, &(weight + w), &mut warm[i])
            })?;
            let slower = if share > 0.0 {
                (SWING_SCALING_SAFETY / share.sqrt()).max(SWING_MIN_SLOWDOWN)
            } else {
                SWING_SLOWDOWN
            };
            duration = (duration * slower.min(SWING_SLOWDOWN)).min(longest);
        }
        Err(PatternError::Infeasible {
            message: format!(
                "the swing leg's angular momentum leaves the single-support cone (or its margin \
                 falls below {:.0}% of the static margin) even slowed to {duration:.2} s",
                100.0 * self.options.swing_margin
            ),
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

/// Generates the walking pattern of `scenario` with `projector` deciding stability.
pub fn generate<P: ConeProjector + ?Sized>(
    scenario: &Scenario,
    projector: &P,
    options: &Options,
) -> Result<Generated, PatternError> {
    let robot = scenario.robot.model()?;
    let body = Body::new(robot, &scenario.robot)?;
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
    let gait = &scenario.gait;
    let plan = scenario.place_footsteps()?;
    let mu = gait.friction;
    let record = |foot: Foot,
                  placement: &wrenchwalk_terrain::Placement|
     -> Result<FootholdRecord, PatternError> {
        Ok(FootholdRecord {
            foot,
            placement: *placement,
            contacts: placement.contacts(mu)?.to_vec(),
            domain: None,
        })
    };
    let mut footholds = vec![
        record(Foot::Left, &plan.start_left)?,
        record(Foot::Right, &plan.start_right)?,
    ];
    for (foot, placement) in &plan.steps {
        footholds.push(record(*foot, placement)?);
    }
    let mut b = Builder {
        projector,
        body,
        scenario,
        options,
        samples: Vec::new(),
        t: 0.0,
        lambda: BTreeMap::new(),
    };
    // Which foothold each foot stands on.
    let mut on = [0usize, 1usize];
    let soles_of = |on: &[usize; 2], footholds: &[FootholdRecord]| {
        [
            footholds[on[0]].placement.pose,
            footholds[on[1]].placement.pose,
        ]
    };
    let contacts_of = |on: &[usize; 2], footholds: &[FootholdRecord]| -> Vec<Contact> {
        on.iter()
            .flat_map(|&i| footholds[i].contacts.iter().copied())
            .collect()
    };
    let height_of = |on: &[usize; 2], footholds: &[FootholdRecord]| {
        gait.com_height.for_stance(
            footholds[on[0]].placement.pose.translation.vector.z,
            footholds[on[1]].placement.pose.translation.vector.z,
        )
    };

    // Line 1: upright (knees just unlocked) over the middle of the feet, then squat.
    let soles = soles_of(&on, &footholds);
    let mid = 0.5 * (soles[0].translation.vector + soles[1].translation.vector);
    let yaw = mean_yaw(sole_yaw(&soles[0]), sole_yaw(&soles[1]));
    let stand = Vector3::new(mid.x, mid.y, mid.z + body.standing_height - KNEE_BEND);
    let mut q = body.robot.zero_configuration();
    let pelvis = body
        .place(&stand, yaw, &soles, &mut q, &mut ComTracking::default())
        .map_err(at_start)?;
    let mut posture = Posture {
        pelvis,
        soles,
        q,
        angular_momentum: Vector3::zeros(),
    };
    let mut com = stand;
    let squat = Vector3::new(mid.x, mid.y, height_of(&on, &footholds));
    posture = b
        .transfer(
            Phase::Start,
            0,
            (Some(on[0]), Some(on[1])),
            &contacts_of(&on, &footholds),
            &posture,
            com,
            squat,
            yaw,
        )
        .map_err(at_start)?;
    com = squat;

    // Lines 2–6.
    for (i, (foot, _)) in plan.steps.iter().enumerate() {
        let step = i + 1;
        let name = scenario.footsteps.step_name(step);
        let wrap = |e: PatternError| PatternError::at_step(name.clone(), e);
        let swing_side = usize::from(*foot == Foot::Right);
        let support_side = 1 - swing_side;
        let support = on[support_side];
        // Line 3: the CoM over the support foot alone.
        let domain = static_domain(projector, &footholds[support].contacts, body.mass, gait.directions)
            .map_err(wrap)?
            .ok_or_else(|| wrap(PatternError::Infeasible {
                message: "no CoM position is statically stable over the support foot alone (steeper than the friction angle?)".into(),
            }))?;
        // The CoM height suits both the stance now and the one after the step: a foot about
        // to land lower (a lower cylinder) must still reach, so take the lower of the two.
        let mut after = on;
        after[swing_side] = 2 + i;
        let rule_height = height_of(&on, &footholds).min(height_of(&after, &footholds));
        footholds[support].domain = Some(domain.clone());
        let soles = soles_of(&on, &footholds);
        let yaw = mean_yaw(sole_yaw(&soles[0]), sole_yaw(&soles[1]));
        let new = 2 + i;
        let mut support_ids = (Some(on[0]), Some(on[1]));
        if swing_side == 0 {
            support_ids.0 = None;
        } else {
            support_ids.1 = None;
        }
        let to = footholds[new].placement.pose;
        let contacts = contacts_of(&on, &footholds);
        // The height rule gives the highest CoM; where the swing leg would pass near full
        // stretch (its momentum then leaves the cone however slowly it moves), the step is
        // redone with the CoM lower, and where a leg folds to its limits, higher (HEIGHT_TRIES).
        let (mark, t_mark) = (b.samples.len(), b.t);
        let mut outcome = Err(PatternError::Infeasible {
            message: "no CoM height was tried".into(),
        });
        let mut first_error: Option<PatternError> = None;
        for dz in HEIGHT_TRIES {
            b.samples.truncate(mark);
            b.t = t_mark;
            let target = Vector3::new(domain.center.x, domain.center.y, rule_height + dz);
            // Line 4: move the CoM there, both feet down; line 5: swing.
            outcome = b
                .transfer(
                    Phase::Transfer,
                    step,
                    (Some(on[0]), Some(on[1])),
                    &contacts,
                    &posture,
                    com,
                    target,
                    yaw,
                )
                .and_then(|p| {
                    b.swing(
                        step,
                        *foot,
                        support_ids,
                        &footholds[support].contacts,
                        &p,
                        target,
                        &to,
                    )
                    .map(|q| (q, target))
                });
            match &outcome {
                Ok(_) => break,
                // Report why the plain rule failed, not why the last, most distorted, try did.
                Err(_) if first_error.is_none() => first_error = outcome.as_ref().err().cloned(),
                Err(_) => {}
            }
        }
        let (landed, target) = match (outcome, first_error) {
            (Ok(done), _) => done,
            (Err(_), Some(first)) | (Err(first), None) => return Err(wrap(first)),
        };
        posture = landed;
        com = target;
        on[swing_side] = new;
        if let Some(last) = b.samples.last_mut() {
            // Landed: the foot is on its new foothold.
            if swing_side == 0 {
                last.left_foothold = Some(new);
            } else {
                last.right_foothold = Some(new);
            }
        }
    }

    // Line 7: the CoM between the feet, then rise.
    let soles = soles_of(&on, &footholds);
    let mid = 0.5 * (soles[0].translation.vector + soles[1].translation.vector);
    let yaw = mean_yaw(sole_yaw(&soles[0]), sole_yaw(&soles[1]));
    let steps = plan.steps.len();
    let centre = Vector3::new(mid.x, mid.y, height_of(&on, &footholds));
    let both = (Some(on[0]), Some(on[1]));
    let contacts = contacts_of(&on, &footholds);
    posture = b
        .transfer(
            Phase::End,
            steps,
            both,
            &contacts,
            &posture,
            com,
            centre,
            yaw,
        )
        .map_err(at_end)?;
    let rise = Vector3::new(mid.x, mid.y, mid.z + body.standing_height - KNEE_BEND);
    let _ = b
        .transfer(
            Phase::End,
            steps,
            both,
            &contacts,
            &posture,
            centre,
            rise,
            yaw,
        )
        .map_err(at_end)?;

    // L̇ as the forward difference the criterion was checked with (see `Sample`).
    for k in 0..b.samples.len() {
        b.samples[k].angular_momentum_rate = match b.samples.get(k + 1) {
            Some(next) if next.t > b.samples[k].t => {
                (next.angular_momentum - b.samples[k].angular_momentum) / (next.t - b.samples[k].t)
            }
            _ => Vector3::zeros(),
        };
    }
    let pattern = Pattern {
        joint_names: body.robot.dof_names().map(str::to_string).collect(),
        footholds,
        samples: b.samples,
        mass: body.mass,
        steps,
    };
    let stats = phase_stats(&pattern, projector, options, &b.lambda)?;
    Ok(Generated { pattern, stats })
}

fn at_start(e: PatternError) -> PatternError {
    PatternError::at_step("start (squat)", e)
}

fn at_end(e: PatternError) -> PatternError {
    PatternError::at_step("end (feet side by side, rise)", e)
}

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
