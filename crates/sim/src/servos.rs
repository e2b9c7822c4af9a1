//! The joint servos during a replay: commanding each motor its target, and measuring how well
//! it follows (largest tracking error, peak demanded torque).

use nalgebra::DVector;
use rapier3d_f64::prelude::*;
use wrenchwalk_kinematics::Robot;

use crate::articulation::{Articulation, Motor};
use crate::report::{JointError, JointTorque};
use crate::settings::SimSettings;

/// The motorised joints as reached in the multibody, and what they have measured so far.
pub(crate) struct Servos<'a> {
    motors: &'a [Motor],
    /// Per motor, its link's index in the multibody.
    link_ids: Vec<usize>,
    /// The multibody, reached through any of its joints; none when every joint is welded (the
    /// robot is then one rigid body).
    root: Option<MultibodyJointHandle>,
    stiffness: f64,
    damping: f64,
    /// The largest joint tracking error seen.
    pub max_joint_error: Option<JointError>,
    /// Per motor, the largest torque its servo demanded.
    pub peak_torques: Vec<JointTorque>,
    /// Per motor, the target offset of the feed-forward last commanded, rad (m).
    offsets: Vec<f64>,
}

impl<'a> Servos<'a> {
    /// The servos of `articulation`, built in `world`; peaks start at zero at time `t0`.
    pub(crate) fn new(
        world: &PhysicsWorld,
        robot: &Robot,
        articulation: &'a Articulation,
        settings: &SimSettings,
        t0: f64,
    ) -> Self {
        let motors = &articulation.motors[..];
        Servos {
            motors,
            link_ids: motors
                .iter()
                .map(|m| world.multibody_joints.get(m.handle).map_or(0, |(_, id)| id))
                .collect(),
            root: motors.first().map(|m| m.handle),
            stiffness: settings.stiffness,
            damping: settings.damping,
            max_joint_error: None,
            offsets: vec![0.0; motors.len()],
            peak_torques: motors
                .iter()
                .map(|m| JointTorque {
                    joint: m.name.clone(),
                    torque: 0.0,
                    time: t0,
                    effort_limit: robot.joints()[m.joint].effort_limit,
                })
                .collect(),
        }
    }

    /// Sets every motor's target and target rate from the reference's columns `q`, `rate`,
    /// with `feed_forward` (one torque per motor, or none) added as a target offset `τ/k`.
    pub(crate) fn command(
        &mut self,
        world: &mut PhysicsWorld,
        q: &DVector<f64>,
        rate: &DVector<f64>,
        feed_forward: Option<&[f64]>,
    ) {
        let Some((mb, _)) = self.root.and_then(|h| world.multibody_joints.get_mut(h)) else {
            return;
        };
        for (i, (motor, &id)) in self.motors.iter().zip(&self.link_ids).enumerate() {
            let (mut target, target_rate) = motor.target(q, rate);
            self.offsets[i] = feed_forward.map_or(0.0, |ff| ff[i] / self.stiffness);
            target += self.offsets[i];
            if let Some(link) = mb.link_mut(id) {
                link.joint.data.set_motor(
                    motor.axis,
                    target,
                    target_rate,
                    self.stiffness,
                    self.damping,
                );
            }
        }
    }

    /// Measures each joint against its target after a step at time `t`: keeps the largest
    /// tracking error and each servo's peak demanded torque.
    pub(crate) fn track(
        &mut self,
        world: &PhysicsWorld,
        q: &DVector<f64>,
        rate: &DVector<f64>,
        t: f64,
    ) {
        let Some((mb, _)) = self.root.and_then(|h| world.multibody_joints.get(h)) else {
            return;
        };
        for (((motor, &id), peak), offset) in self
            .motors
            .iter()
            .zip(&self.link_ids)
            .zip(&mut self.peak_torques)
            .zip(&self.offsets)
        {
            let Some(link) = mb.link(id) else { continue };
            let coord = link.joint.coords()[motor.axis as usize];
            let speed = mb
                .joint_velocity(link)
                .iter()
                .next()
                .copied()
                .unwrap_or(0.0);
            let (target, target_rate) = motor.target(q, rate);
            // The servo's demand includes the feed-forward (its target offset).
            let torque = (self.stiffness * (target + offset - coord)
                + self.damping * (target_rate - speed))
                .abs();
            if torque > peak.torque {
                (peak.torque, peak.time) = (torque, t);
            }
            let error = (target - coord).abs();
            if self
                .max_joint_error
                .as_ref()
                .is_none_or(|e| error > e.error)
            {
                self.max_joint_error = Some(JointError {
                    joint: motor.name.clone(),
                    error,
                    time: t,
                });
            }
        }
    }
}
