//! The replay loop: build the world, play the reference's joint angles through the servos at
//! the simulation rate, watch for falls, measure slip and CoM tracking.

use std::time::Instant;

use nalgebra::{DVector, Isometry3, Vector3};
use rapier3d_f64::glamx::DVec3;
use rapier3d_f64::prelude::*;
use wrenchwalk_kinematics::Robot;
use wrenchwalk_terrain::Terrain;

use crate::articulation::{Articulation, start_configuration};
use crate::error::{Result, SimError};
use crate::falls::{body_contact, pelvis_fall};
use crate::feet::{SlipTracker, StrikeWatch, support_at};
use crate::foot_model::{FootCollision, foot_collisions, start_lift};
use crate::ground::add_terrain;
use crate::readout::Readout;
use crate::reference::Reference;
use crate::report::{Deviation, Fall, FallReason, ReplayReport, TrackedSample};
use crate::servos::Servos;
use crate::settings::{MAX_STEPS, SimSettings};
use crate::stabiliser::Control;

/// Plays `reference` on `robot` standing on `terrain` (friction coefficient `friction`,
/// robot–terrain) and reports falls, slip and CoM tracking.
///
/// The robot is a multibody with a free-floating pelvis placed at the reference's first pelvis
/// pose, its joints at the first sample's angles, then shifted vertically so that the lowest
/// point of its supporting feet's collision shapes is on the terrain ([`crate::start_lift`]:
/// zero for soles whose collision bottoms are their sole frames, planned on the terrain). Feet
/// without primitive collision shapes collide as [`SimSettings::sole_rectangle`]
/// ([`crate::foot_collisions`]); the report says which. Each joint is a force-based servo, `τ = k (q* − q) + d (q̇* − q̇)`, with `q*`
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
    let steps = steps(reference, settings)?;
    let mut world = physics_world(settings);
    add_terrain(&mut world, terrain, friction)?;
    let feet = foot_collisions(
        robot,
        [&reference.sole_links[0], &reference.sole_links[1]],
        settings.sole_rectangle,
    )?;
    let q0 = start_configuration(robot, reference)?;
    let lift = start_lift(
        robot,
        terrain,
        &feet,
        &reference.pelvis[0],
        &q0,
        reference.support[0],
    )?;
    let root = Isometry3::translation(0.0, 0.0, lift) * reference.pelvis[0];
    let articulation = Articulation::build(
        &mut world,
        robot,
        reference,
        settings,
        (&feet, friction),
        &root,
    )?;
    let mut run = Run::new(&world, robot, reference, settings, &articulation, friction);
    let clock = Instant::now();
    for step in 1..=steps {
        run.step(&mut world, step)?;
        if run.fell.is_some() {
            break;
        }
    }
    let mut report = run.report(clock.elapsed().as_secs_f64(), feet);
    report.start_lift = lift;
    report.meshes_left_out = articulation.meshes_left_out.clone();
    Ok(report)
}

/// Physics steps from the start of the settle time to the end of the hold time, at most
/// [`MAX_STEPS`].
fn steps(reference: &Reference, settings: &SimSettings) -> Result<usize> {
    let (first, last) = (reference.times[0], reference.times[reference.len() - 1]);
    let span = (last + settings.hold_time) - (first - settings.settle_time);
    let steps = (span / settings.time_step).ceil();
    if steps <= MAX_STEPS as f64 {
        Ok(steps as usize)
    } else {
        Err(SimError::InvalidSetting {
            field: "time_step",
            message: format!(
                "{span:?} s (settle, reference, hold) at {:?} s a step is {steps:.0} physics steps, \
                 more than the {MAX_STEPS} a replay takes; use a coarser step or a shorter \
                 pattern",
                settings.time_step
            ),
        })
    }
}

/// An empty world with gravity, stepping as `settings` ask.
fn physics_world(settings: &SimSettings) -> PhysicsWorld {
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
    world
}

/// Applies [`SimSettings::push`] to the root body for the step starting at `t` (the force
/// `impulse / duration` while `t` is within the push, none after).
fn push(world: &mut PhysicsWorld, articulation: &Articulation, settings: &SimSettings, t: f64) {
    let Some(push) = &settings.push else { return };
    let Some(body) = world.bodies.get_mut(articulation.bodies[0]) else {
        return;
    };
    body.reset_forces(true);
    if t >= push.time && t < push.time + push.duration {
        let f = push.impulse / push.duration;
        body.add_force(DVec3::new(f.x, f.y, f.z), true);
    }
}

/// The reference's joint angles at sample `k`, in the robot's degree-of-freedom order (zero
/// for joints the reference does not name).
fn configuration(robot: &Robot, reference: &Reference, k: usize) -> DVector<f64> {
    let mut q = robot.zero_configuration();
    for (dof, name) in robot.dof_names().enumerate() {
        if let Some(c) = reference.joint_names.iter().position(|n| n == name) {
            q[dof] = reference.q[k][c];
        }
    }
    q
}

/// One replay in progress: what it plays and what it has measured so far.
struct Run<'a> {
    robot: &'a Robot,
    reference: &'a Reference,
    settings: &'a SimSettings,
    readout: Readout<'a>,
    servos: Servos<'a>,
    /// Simulated time before the first physics step (the settle time before the reference).
    start: f64,
    /// The interpolated joint targets and their rates, reference columns.
    q: DVector<f64>,
    rate: DVector<f64>,
    slips: [SlipTracker; 2],
    strikes: StrikeWatch,
    samples: Vec<TrackedSample>,
    /// Per sample reached, the CoM of the commanded joint angles at the planned pelvis pose.
    commanded: Vec<Vector3<f64>>,
    fell: Option<Fall>,
    /// Physics steps taken.
    taken: usize,
    /// The stabiliser, closing the loop (none: open loop).
    control: Option<Control<'a>>,
    /// Every link's pose after the last step (the world as built before the first).
    poses: Vec<Isometry3<f64>>,
    articulation: &'a Articulation,
}

impl<'a> Run<'a> {
    fn new(
        world: &PhysicsWorld,
        robot: &'a Robot,
        reference: &'a Reference,
        settings: &'a SimSettings,
        articulation: &'a Articulation,
        friction: f64,
    ) -> Self {
        let n = reference.len();
        let m = reference.joint_names.len();
        let control = settings.stabiliser.map(|gains| {
            let qs = (0..n).map(|k| configuration(robot, reference, k)).collect();
            Control::new(robot, reference, articulation, gains, friction, qs)
        });
        let readout = Readout {
            robot,
            articulation,
        };
        Run {
            control,
            articulation,
            poses: readout.link_poses(world),
            robot,
            reference,
            settings,
            readout,
            servos: Servos::new(world, robot, articulation, settings, reference.times[0]),
            start: reference.times[0] - settings.settle_time,
            q: DVector::zeros(m),
            rate: DVector::zeros(m),
            slips: [SlipTracker::default(), SlipTracker::default()],
            strikes: StrikeWatch::new(reference),
            samples: Vec::with_capacity(n),
            commanded: Vec::with_capacity(n),
            fell: None,
            taken: 0,
        }
    }

    /// Takes physics step `step` (from 1): commands the servos, steps the world, then measures
    /// the joints, the feet and the samples reached, and looks for a fall.
    fn step(&mut self, world: &mut PhysicsWorld, step: usize) -> Result<()> {
        let t = self.start + step as f64 * self.settings.time_step;
        self.reference.target_at(t, &mut self.q, &mut self.rate);
        if let Some(control) = &mut self.control {
            let com = self.readout.com(&self.poses)?;
            control.update(world, self.articulation, &self.poses, &com, t)?;
        }
        let ff = self.control.as_ref().map(|c| &c.feed_forward[..]);
        self.servos.command(world, &self.q, &self.rate, ff);
        push(world, self.articulation, self.settings, t);
        world.step();
        self.taken = step;
        // Joint tracking, after the settle time.
        if t >= self.reference.times[0] {
            self.servos.track(world, &self.q, &self.rate, t);
        }
        let poses = self.readout.link_poses(world);
        let support = support_at(self.reference, t);
        let soles = self.readout.soles(&poses);
        for side in 0..2 {
            self.slips[side].update(support[side], &soles[side], t);
        }
        self.record_samples(&poses, t)?;
        self.fell = self
            .fall(world, &poses[0], t, support)
            .map(|reason| Fall { time: t, reason });
        self.poses = poses;
        Ok(())
    }

    /// Records every reference sample due by time `t` (within half a step).
    fn record_samples(&mut self, poses: &[Isometry3<f64>], t: f64) -> Result<()> {
        let (reference, n) = (self.reference, self.reference.len());
        while self.samples.len() < n
            && reference.times[self.samples.len()] <= t + 0.5 * self.settings.time_step
        {
            let k = self.samples.len();
            let qk = configuration(self.robot, reference, k);
            self.commanded
                .push(self.robot.center_of_mass(&reference.pelvis[k], &qk)?);
            self.samples.push(TrackedSample {
                t: reference.times[k],
                planned_com: reference.com[k],
                commanded_com: self.commanded[k],
                simulated_com: self.readout.com(poses)?,
                simulated_pelvis: poses[0],
                simulated_soles: self.readout.soles(poses),
            });
        }
        Ok(())
    }

    /// Why the robot fell at time `t`, if it did; with the pelvis up, the swinging feet's
    /// strikes are watched on the way.
    fn fall(
        &mut self,
        world: &PhysicsWorld,
        pelvis: &Isometry3<f64>,
        t: f64,
        support: [bool; 2],
    ) -> Option<FallReason> {
        if let Some(reason) = pelvis_fall(self.reference, t, pelvis, self.settings) {
            return Some(reason);
        }
        let touching = self.readout.touching(world);
        self.strikes.update(self.reference, t, support, &touching);
        body_contact(self.robot, &touching, self.settings)
    }

    /// The report of the run so far, `wall_time` seconds of wall clock having passed.
    fn report(self, wall_time: f64, feet: [FootCollision; 2]) -> ReplayReport {
        let sim_coms: Vec<Vector3<f64>> = self.samples.iter().map(|s| s.simulated_com).collect();
        let planned: Vec<Vector3<f64>> = self.samples.iter().map(|s| s.planned_com).collect();
        ReplayReport {
            fell: self.fell,
            com_vs_plan: Deviation::between(sim_coms.iter().zip(&planned)),
            com_vs_commanded: Deviation::between(sim_coms.iter().zip(&self.commanded)),
            plan_vs_commanded: Deviation::between(planned.iter().zip(&self.commanded)),
            samples: self.samples,
            slip: [self.slips[0].slip, self.slips[1].slip],
            swing_strikes: self.strikes.strikes,
            max_joint_error: self.servos.max_joint_error,
            peak_torques: self.servos.peak_torques,
            stabiliser: self.control.map(|c| c.summary),
            simulated_time: self.taken as f64 * self.settings.time_step,
            steps: self.taken,
            wall_time,
            feet,
            start_lift: 0.0,
            meshes_left_out: Vec::new(),
        }
    }
}
