//! The replay loop: build the world, play the reference's joint angles through the servos at
//! the simulation rate, watch for falls, measure slip and CoM tracking.

use std::time::Instant;

use nalgebra::{DVector, Isometry3, Vector3};
use rapier3d_f64::glamx::DVec3;
use rapier3d_f64::prelude::*;
use wrenchwalk_kinematics::Robot;
use wrenchwalk_terrain::Terrain;

use crate::articulation::{Articulation, from_pose};
use crate::error::{Result, SimError};
use crate::ground::add_terrain;
use crate::reference::Reference;
use crate::report::{
    Deviation, Fall, FallReason, FootSlip, JointError, JointTorque, ReplayReport, SwingStrike,
    TrackedSample,
};
use crate::settings::SimSettings;

/// A contact point this close (or closer) counts as touching, m.
const TOUCHING: f64 = 1e-3;

/// Foot slip bookkeeping for one foot.
#[derive(Debug, Default)]
struct SlipTracker {
    anchor: Option<Isometry3<f64>>,
    slip: FootSlip,
}

impl SlipTracker {
    fn update(&mut self, in_support: bool, sole: &Isometry3<f64>) {
        if !in_support {
            self.anchor = None;
            return;
        }
        let anchor = *self.anchor.get_or_insert_with(|| {
            self.slip.supports += 1;
            *sole
        });
        let d = sole.translation.vector - anchor.translation.vector;
        self.slip.max = self.slip.max.max((d.x * d.x + d.y * d.y).sqrt());
        let rel = anchor.rotation.inverse() * sole.rotation;
        let x = rel * Vector3::x();
        self.slip.max_yaw = self.slip.max_yaw.max(x.y.atan2(x.x).abs());
    }
}

/// The robot's state read back from the world.
struct Readout<'a> {
    robot: &'a Robot,
    articulation: &'a Articulation,
}

impl Readout<'_> {
    fn link_poses(&self, world: &PhysicsWorld) -> Vec<Isometry3<f64>> {
        let bodies: Vec<Isometry3<f64>> = self
            .articulation
            .bodies
            .iter()
            .map(|&h| from_pose(world.bodies[h].position()))
            .collect();
        self.articulation
            .link_frames
            .iter()
            .map(|(b, at)| bodies[*b] * at)
            .collect()
    }

    fn com(&self, poses: &[Isometry3<f64>]) -> Result<Vector3<f64>> {
        Ok(self.robot.com_from_poses(poses)?)
    }

    /// The robot's links touching the terrain now, with the foot each belongs to (if any).
    fn touching(&self, world: &PhysicsWorld) -> Vec<(usize, Option<usize>)> {
        let mut found = Vec::new();
        for pair in world.narrow_phase.contact_pairs() {
            let touching = pair
                .manifolds()
                .iter()
                .any(|m| m.points.iter().any(|p| p.dist <= TOUCHING));
            if !touching {
                continue;
            }
            for c in [pair.collider1, pair.collider2] {
                if let Some(&(_, link, foot)) =
                    self.articulation.colliders.iter().find(|(h, _, _)| *h == c)
                {
                    found.push((link, foot));
                }
            }
        }
        found
    }
}

/// Per foot and sample: the time of the next sample (this one included) with the foot in
/// support, infinite when it never lands again.
fn next_touchdowns(reference: &Reference) -> Vec<[f64; 2]> {
    let mut next = vec![[f64::INFINITY; 2]; reference.len()];
    let mut ahead = [f64::INFINITY; 2];
    for k in (0..reference.len()).rev() {
        for side in 0..2 {
            if reference.support[k][side] {
                ahead[side] = reference.times[k];
            }
        }
        next[k] = ahead;
    }
    next
}

/// The reference's planned pelvis pose at time `t` (interpolated, clamped to its span).
fn planned_pelvis(reference: &Reference, t: f64) -> Isometry3<f64> {
    let (i, s) = reference.segment(t);
    let (a, b) = (&reference.pelvis[i], &reference.pelvis[i + 1]);
    a.lerp_slerp(b, s)
}

/// Which feet are in support at time `t`: those of the sample starting the segment.
fn support_at(reference: &Reference, t: f64) -> [bool; 2] {
    let (i, s) = reference.segment(t);
    if s >= 1.0 {
        reference.support[i + 1]
    } else {
        reference.support[i]
    }
}

fn configuration(robot: &Robot, reference: &Reference, k: usize) -> DVector<f64> {
    let mut q = robot.zero_configuration();
    for (dof, name) in robot.dof_names().enumerate() {
        if let Some(c) = reference.joint_names.iter().position(|n| n == name) {
            q[dof] = reference.q[k][c];
        }
    }
    q
}

/// Plays `reference` on `robot` standing on `terrain` (friction coefficient `friction`,
/// robot–terrain) and reports falls, slip and CoM tracking.
///
/// The robot is a multibody with a free-floating pelvis placed at the reference's first pelvis
/// pose, its joints at the first sample's angles, so that soles planned on the terrain start on
/// it. Each joint is a force-based servo, `τ = k (q* − q) + d (q̇* − q̇)`, with `q*`
/// interpolated linearly between samples and `q̇*` the segment's rate. The first sample is
/// held for [`SimSettings::settle_time`] before playing, the last for
/// [`SimSettings::hold_time`] after. The run stops at the first fall.
pub fn replay(
    robot: &Robot,
    terrain: &Terrain,
    friction: f64,
    reference: &Reference,
    settings: &SimSettings,
) -> Result<ReplayReport> {
    settings.validate()?;
    reference.validate()?;
    if !(friction.is_finite() && friction > 0.0) {
        return Err(SimError::InvalidSetting {
            field: "friction",
            message: format!("must be finite and positive, got {friction}"),
        });
    }

    let mut world = PhysicsWorld {
        gravity: DVec3::new(0.0, 0.0, -9.81),
        ..PhysicsWorld::default()
    };
    world.integration_parameters.dt = settings.time_step;
    world.integration_parameters.num_solver_iterations = settings.substeps;
    // Contacts are re-detected every step: a recycled contact may lag a landing foot by
    // several millimetres, which is the size of what the replay measures.
    world.integration_parameters.contact_recycling = false;
    // Friction in the position-correction pass too: without it, the correction of the feet's
    // penetration slides them freely, a creep of about 1 mm per second of double support
    // (measured on a quasi-static lean); with it, 0.02 mm.
    world.integration_parameters.friction_in_bias_pass = true;
    add_terrain(&mut world, terrain, friction)?;
    let articulation = Articulation::build(&mut world, robot, reference, settings, friction)?;
    let readout = Readout {
        robot,
        articulation: &articulation,
    };
    let link_ids: Vec<usize> = articulation
        .motors
        .iter()
        .map(|m| world.multibody_joints.get(m.handle).map_or(0, |(_, id)| id))
        .collect();
    // The multibody, reached through any of its joints; none when every joint is welded (the
    // robot is then one rigid body).
    let root_handle = articulation.motors.first().map(|m| m.handle);

    let n = reference.len();
    let dt = settings.time_step;
    let start = reference.times[0] - settings.settle_time;
    let end = reference.times[n - 1] + settings.hold_time;
    let steps = ((end - start) / dt).ceil() as usize;
    let m = reference.joint_names.len();
    let (mut q, mut rate) = (DVector::zeros(m), DVector::zeros(m));
    let mut slips = [SlipTracker::default(), SlipTracker::default()];
    let mut samples = Vec::with_capacity(n);
    let mut commanded = Vec::with_capacity(n);
    let mut max_joint_error: Option<JointError> = None;
    let mut peak_torques: Vec<JointTorque> = articulation
        .motors
        .iter()
        .map(|m| JointTorque {
            joint: m.name.clone(),
            torque: 0.0,
            time: reference.times[0],
            effort_limit: robot.joints()[m.joint].effort_limit,
        })
        .collect();
    let mut fell = None;
    let mut taken = 0;
    let touchdowns = next_touchdowns(reference);
    let mut strikes: [Option<SwingStrike>; 2] = [None, None];
    let mut airborne = [false; 2];
    let clock = Instant::now();

    for step in 1..=steps {
        let t = start + step as f64 * dt;
        reference.target_at(t, &mut q, &mut rate);
        if let Some((mb, _)) = root_handle.and_then(|h| world.multibody_joints.get_mut(h)) {
            for (motor, &id) in articulation.motors.iter().zip(&link_ids) {
                let (target, target_rate) = motor.target(&q, &rate);
                if let Some(link) = mb.link_mut(id) {
                    link.joint.data.set_motor(
                        motor.axis,
                        target,
                        target_rate,
                        settings.stiffness,
                        settings.damping,
                    );
                }
            }
        }
        world.step();
        taken = step;

        // Joint tracking, after the settle time.
        if t >= reference.times[0] {
            if let Some((mb, _)) = root_handle.and_then(|h| world.multibody_joints.get(h)) {
                for ((motor, &id), peak) in articulation
                    .motors
                    .iter()
                    .zip(&link_ids)
                    .zip(&mut peak_torques)
                {
                    let Some(link) = mb.link(id) else { continue };
                    let coord = link.joint.coords()[motor.axis as usize];
                    let speed = mb
                        .joint_velocity(link)
                        .iter()
                        .next()
                        .copied()
                        .unwrap_or(0.0);
                    let (target, target_rate) = motor.target(&q, &rate);
                    let torque = (settings.stiffness * (target - coord)
                        + settings.damping * (target_rate - speed))
                        .abs();
                    if torque > peak.torque {
                        (peak.torque, peak.time) = (torque, t);
                    }
                    let error = (target - coord).abs();
                    if max_joint_error.as_ref().is_none_or(|e| error > e.error) {
                        max_joint_error = Some(JointError {
                            joint: motor.name.clone(),
                            error,
                            time: t,
                        });
                    }
                }
            }
        }

        let poses = readout.link_poses(&world);
        let support = support_at(reference, t);
        for side in 0..2 {
            slips[side].update(support[side], &poses[articulation.sole_links[side]]);
        }
        while samples.len() < n && reference.times[samples.len()] <= t + 0.5 * dt {
            let k = samples.len();
            let qk = configuration(robot, reference, k);
            commanded.push(robot.center_of_mass(&reference.pelvis[k], &qk)?);
            samples.push(TrackedSample {
                t: reference.times[k],
                planned_com: reference.com[k],
                commanded_com: commanded[k],
                simulated_com: readout.com(&poses)?,
                simulated_pelvis: poses[0],
                simulated_soles: [
                    poses[articulation.sole_links[0]],
                    poses[articulation.sole_links[1]],
                ],
            });
        }

        // Falls.
        let plan = planned_pelvis(reference, t);
        let tilt = (plan.rotation * Vector3::z())
            .dot(&(poses[0].rotation * Vector3::z()))
            .clamp(-1.0, 1.0)
            .acos();
        let drop = plan.translation.vector.z - poses[0].translation.vector.z;
        let reason = if tilt > settings.max_tilt {
            Some(FallReason::Tilt { angle: tilt })
        } else if drop > settings.max_height_drop {
            Some(FallReason::PelvisLow { drop })
        } else {
            let touching = readout.touching(&world);
            // A swinging foot back on the terrain after it left it: keep, per foot, the strike
            // longest before its planned landing.
            let (i, _) = reference.segment(t);
            for side in 0..2 {
                let down = touching.iter().any(|&(_, foot)| foot == Some(side));
                if support[side] {
                    airborne[side] = false;
                } else if !down {
                    airborne[side] = true;
                } else if airborne[side] {
                    let lead = touchdowns[i][side] - t;
                    if strikes[side].is_none_or(|s: SwingStrike| lead > s.lead) {
                        strikes[side] = Some(SwingStrike { time: t, lead });
                    }
                }
            }
            touching
                .iter()
                .find(|(_, foot)| foot.is_none() && settings.body_contact_is_fall)
                .map(|&(link, _)| FallReason::BodyContact {
                    link: robot.links()[link].name.clone(),
                })
        };
        if let Some(reason) = reason {
            fell = Some(Fall { time: t, reason });
            break;
        }
    }
    let wall_time = clock.elapsed().as_secs_f64();

    let sim = |s: &TrackedSample| s.simulated_com;
    let sim_coms: Vec<Vector3<f64>> = samples.iter().map(sim).collect();
    let planned: Vec<Vector3<f64>> = samples.iter().map(|s| s.planned_com).collect();
    Ok(ReplayReport {
        fell,
        com_vs_plan: Deviation::between(sim_coms.iter().zip(&planned)),
        com_vs_commanded: Deviation::between(sim_coms.iter().zip(&commanded)),
        plan_vs_commanded: Deviation::between(planned.iter().zip(&commanded)),
        samples,
        slip: [slips[0].slip, slips[1].slip],
        swing_strikes: strikes,
        max_joint_error,
        peak_torques,
        simulated_time: taken as f64 * dt,
        steps: taken,
        wall_time,
    })
}
