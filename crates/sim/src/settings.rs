//! How a replay is simulated: time step, joint servo gains, fall thresholds. Built, then
//! [`SimSettings::validate`]d by [`crate::replay`].

use wrenchwalk_kinematics::PackagePaths;

use crate::error::{Result, SimError};

/// Default physics time step, s: 1 kHz, the rate of a typical humanoid's joint servo loop.
pub const DEFAULT_TIME_STEP: f64 = 1e-3;

/// Default solver substeps per time step (rapier's `num_solver_iterations`: each substep
/// re-solves contacts and joints over an eighth of the step). The cost is linear in substeps.
///
/// Measured on the flat walk (whole-body CoM tracking patterns): 2, 4 and 8 substeps agree
/// within 0.5 mm of slip and 1 mm of CoM; halving the time step instead changes nothing that
/// matters either. 8 is kept for the harder terrains, where contacts switch on slopes.
pub const DEFAULT_SUBSTEPS: usize = 8;

/// Default joint servo stiffness, N·m/rad: a real humanoid's position servo.
///
/// The order of the position servos of humanoids simulated in MuJoCo with mc_rtc (JVRC-1:
/// hip 5000, knee 6000, ankle 3000 N·m/rad, damping 20–50 N·m·s/rad). At these gains a
/// 150 N·m load bends a supporting ankle, knee or hip by 0.03 rad, which moves the whole-body
/// CoM of the 75 kg fixture robot by about 2 cm: the pattern is executed only because the
/// stabiliser feeds the load forward ([`SimSettings::stabiliser`]). Open loop, the flat walk
/// falls at the first single support (5.2 s). The stiff, ideal servo of [`SimSettings::ideal`]
/// is [`IDEAL_STIFFNESS`].
pub const DEFAULT_STIFFNESS: f64 = 5.0e3;

/// Default joint servo damping, N·m·s/rad: the upper end of the same servos' (20–50): a
/// swinging leg (about 3 kg·m² about the hip) is then damped at a time constant `I/d` of
/// 60 ms, the body pivoting about an ankle (about 45 kg·m²) is left to the stabiliser's CoM
/// damping.
pub const DEFAULT_DAMPING: f64 = 50.0;

/// Joint servo stiffness of the ideal, stiff robot ([`SimSettings::ideal`]), N·m/rad.
///
/// A supporting ankle, knee or hip of the 75 kg fixture robot carries up to about 150 N·m; at
/// 10⁵ N·m/rad that bends it by 0.0015 rad, which moves the whole-body CoM (0.7–0.8 m above
/// the ankle) by about 1 mm: a stiff position-controlled humanoid. The motors are implicit
/// (rapier's force-based joint motors are solved as a spring–damper constraint), so stiffness
/// does not limit the stable time step. Measured open loop (max CoM deviation from the plan,
/// worst axis; foot slip, worse foot): flat 2.2 cm / 6.3 mm at 2·10⁴, 1.3 cm / 2.8 mm at
/// 5·10⁴, 1.0 cm / 1.7 mm at 10⁵; slope set 2 3.4 cm / 10.6 mm at 2·10⁴ (d 500), 1.9 cm /
/// 4.1 mm at 5·10⁴, 1.5 cm / 3.0 mm at 10⁵.
pub const IDEAL_STIFFNESS: f64 = 1.0e5;

/// Joint servo damping of the ideal robot, N·m·s/rad.
///
/// The heaviest load a servo moves is the whole body pivoting about a supporting ankle (about
/// 45 kg·m²), critically damped at `2·√(k·I) ≈ 4200`; a swinging leg (about 3 kg·m² about the
/// hip) at 1100. 2000 sits between: the body modes somewhat underdamped, the leg somewhat
/// overdamped (its lag removed by the velocity feed-forward).
pub const IDEAL_DAMPING: f64 = 2.0e3;

/// Smallest physics time step, s (100 kHz): ten times the rate of any humanoid's servo loop.
/// Finer steps change nothing a replay measures and only multiply its cost (see
/// [`MAX_STEPS`]).
pub const MIN_TIME_STEP: f64 = 1e-5;

/// Largest physics time step, s (100 Hz): coarser, a landing foot sinks centimetres into the
/// terrain before its contact is resolved.
pub const MAX_TIME_STEP: f64 = 0.01;

/// Most solver substeps per time step: 8 already agree with 2 to 0.5 mm (see
/// [`DEFAULT_SUBSTEPS`]); 64 is eight times the default, and the cost is linear in substeps.
pub const MAX_SUBSTEPS: usize = 64;

/// Largest joint servo stiffness, N·m/rad: a thousand times [`IDEAL_STIFFNESS`], where a
/// 150 N·m load bends a joint by 1.5 µrad, already a rigid joint; stiffer only makes the
/// implicit spring–damper ill-conditioned.
pub const MAX_STIFFNESS: f64 = 1e8;

/// Largest joint servo damping, N·m·s/rad: a thousand times [`IDEAL_DAMPING`], where the
/// servo's time constant `I/d` for the whole body about an ankle (45 kg·m²) is 20 µs, two steps
/// at [`MIN_TIME_STEP`]; more damps nothing further.
pub const MAX_DAMPING: f64 = 2e6;

/// Longest [`SimSettings::settle_time`] and [`SimSettings::hold_time`], s: contacts settle in a
/// fraction of a second; a minute of standing is plenty to see that the robot stays up.
pub const MAX_HOLD_TIME: f64 = 60.0;

/// Most physics steps one replay takes, settle and hold included: a cap on every replay's
/// cost (about an hour of computing at the fixture robot's ~1 ms a step), reached by an
/// 2000 s pattern at the default 1 ms step, or a 20 s pattern at [`MIN_TIME_STEP`].
pub const MAX_STEPS: usize = 2_000_000;

/// Simulation parameters for [`crate::replay`].
#[derive(Debug, Clone, PartialEq)]
pub struct SimSettings {
    /// Physics time step, s (the rate at which joint targets are updated, interpolated
    /// linearly between reference samples).
    pub time_step: f64,
    /// Joint servo stiffness `k`, N·m/rad (N/m for prismatic joints): torque
    /// `τ = k (q* − q) + d (q̇* − q̇)`, with `q̇*` the reference's joint rate.
    pub stiffness: f64,
    /// Joint servo damping `d`, N·m·s/rad (N·s/m).
    pub damping: f64,
    /// Largest servo torque, N·m (N), or `None` for unlimited (on top of
    /// [`SimSettings::effort_limits`]).
    pub max_torque: Option<f64>,
    /// Cap each servo at its joint's URDF effort limit (joints without one are capped by
    /// [`SimSettings::max_torque`] only). On by default, as the robot is built; off in
    /// [`SimSettings::ideal`], so that a replay judges the pattern's balance, not the robot's
    /// motors.
    pub effort_limits: bool,
    /// Time the first sample is held before playing starts, s, so that the contacts settle.
    pub settle_time: f64,
    /// Time the last sample is held after the reference ends, s, to see that the robot stays up.
    pub hold_time: f64,
    /// A fall: the pelvis tilted from its planned orientation by more than this, rad.
    pub max_tilt: f64,
    /// A fall: the pelvis this far below its planned height, m.
    pub max_height_drop: f64,
    /// A fall: a link other than a foot touches the terrain (knee, hand, trunk).
    pub body_contact_is_fall: bool,
    /// Solver substeps per time step (rapier's `num_solver_iterations`).
    pub substeps: usize,
    /// Weld the joints the reference never moves (the generated patterns hold the arms, waist,
    /// neck and toes still) rigidly at their value instead of servoing them. Off by default
    /// (every motor servoed, as the robot is built); on in [`SimSettings::ideal`]. On the
    /// fixture robot welding halves the multibody (36 to 18 degrees of freedom, about 7×
    /// faster), and it keeps the light toe link (0.4 kg) from sitting between a soft servo
    /// and the ground contacts.
    pub weld_constant_joints: bool,
    /// The sole rectangle, `[length, width]` m along the sole frame's x and y, that a foot
    /// whose collision is meshes only (or nothing) falls back to: a box of
    /// [`crate::SOLE_BOX_THICKNESS`] whose bottom face is that rectangle centred on the sole
    /// frame ([`crate::foot_collisions`]). `None`: such a foot is an error.
    pub sole_rectangle: Option<[f64; 2]>,
    /// The stabiliser closing the loop ([`crate::Stabiliser`], on by default); `None`: open
    /// loop, the joint angles played through the servos as they are ([`SimSettings::ideal`]).
    pub stabiliser: Option<crate::Stabiliser>,
    /// A push on the pelvis (root body) during the replay, for testing balance.
    pub push: Option<Push>,
    /// Where the URDF's collision meshes are, to collide the links other than the feet as the
    /// convex hulls of their STL or OBJ meshes; `None` (the default): primitives only, meshes
    /// left out (listed in [`crate::ReplayReport::meshes_left_out`]).
    pub meshes: Option<RobotMeshes>,
}

/// How long a push of `wrenchwalk replay --push` (and the Python package's `replay(push=…)`)
/// lasts, s: a short shove, as in the push tests of the literature.
pub const PUSH_DURATION: f64 = 0.1;

/// A push: a constant force on the root body for `duration` seconds from reference time
/// `time`, of total impulse `impulse` (N·s, world).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Push {
    /// Reference time of the push's start, s.
    pub time: f64,
    /// How long it lasts, s (the force is `impulse / duration`).
    pub duration: f64,
    /// The impulse, N·s (world).
    pub impulse: nalgebra::Vector3<f64>,
}

/// The URDF a robot was read from and the directories its mesh references resolve through.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RobotMeshes {
    /// The URDF file (relative mesh paths and the ancestors search start from its folder).
    pub urdf: std::path::PathBuf,
    /// The search directories ([`PackagePaths`]).
    pub paths: PackagePaths,
}

/// The defaults are the robot as built, executing the pattern as a real humanoid would: servos
/// as stiff as a real robot's position controllers ([`DEFAULT_STIFFNESS`]), capped at the
/// URDF's effort limits, every joint servoed, the loop closed by the [`crate::Stabiliser`],
/// rapier's default (soft) contact.
impl Default for SimSettings {
    fn default() -> Self {
        Self {
            time_step: DEFAULT_TIME_STEP,
            stiffness: DEFAULT_STIFFNESS,
            damping: DEFAULT_DAMPING,
            max_torque: None,
            effort_limits: true,
            settle_time: 0.25,
            hold_time: 0.5,
            max_tilt: 30f64.to_radians(),
            max_height_drop: 0.2,
            body_contact_is_fall: true,
            substeps: DEFAULT_SUBSTEPS,
            weld_constant_joints: false,
            sole_rectangle: None,
            stabiliser: Some(crate::Stabiliser::default()),
            push: None,
            meshes: None,
        }
    }
}

impl SimSettings {
    /// The ideal robot, open loop: stiff servos ([`IDEAL_STIFFNESS`], [`IDEAL_DAMPING`]) with no
    /// torque limit, the joints the pattern holds still welded, no stabiliser. It judges the
    /// pattern's balance alone, and it is about 7× faster than the defaults (half the
    /// multibody, no stabiliser).
    pub fn ideal() -> Self {
        Self {
            stiffness: IDEAL_STIFFNESS,
            damping: IDEAL_DAMPING,
            effort_limits: false,
            weld_constant_joints: true,
            stabiliser: None,
            ..Self::default()
        }
    }
}

fn positive(field: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SimError::InvalidSetting {
            field,
            message: format!("must be finite and positive, got {value:?}"),
        })
    }
}

fn non_negative(field: &'static str, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(SimError::InvalidSetting {
            field,
            message: format!("must be finite and not negative, got {value:?}"),
        })
    }
}

fn at_most(field: &'static str, value: f64, most: f64, unit: &str) -> Result<()> {
    if value <= most {
        Ok(())
    } else {
        Err(SimError::InvalidSetting {
            field,
            message: format!("{value:?} is over the bound {most:?} {unit}"),
        })
    }
}

impl SimSettings {
    /// Checks every field's range; the error names the field.
    pub fn validate(&self) -> Result<()> {
        positive("time_step", self.time_step)?;
        at_most(
            "time_step",
            self.time_step,
            MAX_TIME_STEP,
            "s: coarser is too coarse for foot contacts",
        )?;
        if self.time_step < MIN_TIME_STEP {
            return Err(SimError::InvalidSetting {
                field: "time_step",
                message: format!(
                    "{:?} s is finer than {MIN_TIME_STEP:?} s, which changes nothing a replay \
                     measures and multiplies its cost",
                    self.time_step
                ),
            });
        }
        positive("stiffness", self.stiffness)?;
        at_most(
            "stiffness",
            self.stiffness,
            MAX_STIFFNESS,
            "N·m/rad: already rigid",
        )?;
        non_negative("damping", self.damping)?;
        at_most("damping", self.damping, MAX_DAMPING, "N·m·s/rad")?;
        if let Some(t) = self.max_torque {
            positive("max_torque", t)?;
        }
        non_negative("settle_time", self.settle_time)?;
        at_most("settle_time", self.settle_time, MAX_HOLD_TIME, "s")?;
        non_negative("hold_time", self.hold_time)?;
        at_most("hold_time", self.hold_time, MAX_HOLD_TIME, "s")?;
        positive("max_tilt", self.max_tilt)?;
        positive("max_height_drop", self.max_height_drop)?;
        if let Some([length, width]) = self.sole_rectangle {
            positive("sole_rectangle", length)?;
            positive("sole_rectangle", width)?;
        }
        if let Some(s) = &self.stabiliser {
            s.validate()?;
        }
        if let Some(p) = &self.push {
            positive("push.duration", p.duration)?;
            if !(p.time.is_finite() && p.impulse.iter().all(|v| v.is_finite())) {
                return Err(SimError::InvalidSetting {
                    field: "push",
                    message: format!("time and impulse must be finite, got {p:?}"),
                });
            }
        }
        if !(1..=MAX_SUBSTEPS).contains(&self.substeps) {
            return Err(SimError::InvalidSetting {
                field: "substeps",
                message: format!("must be from 1 to {MAX_SUBSTEPS}, got {}", self.substeps),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        SimSettings::default().validate().unwrap();
        SimSettings::ideal().validate().unwrap();
    }

    #[test]
    fn each_bad_field_is_named() {
        let with = |change: fn(&mut SimSettings)| {
            let mut s = SimSettings::default();
            change(&mut s);
            s
        };
        let cases: [(&str, SimSettings); 14] = [
            ("time_step", with(|s| s.time_step = 0.0)),
            ("time_step", with(|s| s.time_step = 0.05)),
            ("time_step", with(|s| s.time_step = 1e-9)),
            ("stiffness", with(|s| s.stiffness = 1e9)),
            ("damping", with(|s| s.damping = f64::INFINITY)),
            ("hold_time", with(|s| s.hold_time = 1e300)),
            ("substeps", with(|s| s.substeps = usize::MAX)),
            ("time_step", with(|s| s.time_step = -1e-3)),
            ("stiffness", with(|s| s.stiffness = f64::NAN)),
            ("damping", with(|s| s.damping = -1.0)),
            ("max_torque", with(|s| s.max_torque = Some(0.0))),
            ("settle_time", with(|s| s.settle_time = f64::INFINITY)),
            ("max_tilt", with(|s| s.max_tilt = 0.0)),
            ("substeps", with(|s| s.substeps = 0)),
        ];
        for (field, s) in cases {
            match s.validate() {
                Err(SimError::InvalidSetting { field: f, .. }) => assert_eq!(f, field),
                other => panic!("{field}: {other:?}"),
            }
        }
    }
}
