//! The physics settings of an exported MuJoCo scene, each with the reason for its value: one
//! list that the scene is written from, that the export's README tabulates and that
//! `docs/validation.md` states ([`crate::mjcf_scene_settings`]).
//!
//! The values were chosen by playing the built-in walks `flat` and `slope-set-1` open loop,
//! exactly as the README says, and measuring why they fell (see `docs/validation.md`): the
//! servos' compliance let the whole robot rock on its stance foot (heel to toe during every
//! swing), and MuJoCo's soft friction let the stance feet creep down the slopes.

use super::mjcf::Servo;
use wrenchwalk_io::xml::{num, nums};

/// MuJoCo's `impratio`: the ratio of the friction constraints' impedance to the normal ones'.
/// At MuJoCo's default of 1 a loaded foot creeps within its friction cone.
pub(crate) const IMPRATIO: f64 = 10.0;
/// The contacts' `solref` (time constant in seconds, damping ratio): half MuJoCo's default
/// time constant, critically damped.
pub(crate) const SOLREF: [f64; 2] = [0.01, 1.0];
/// The contacts' `solimp` (impedance from 0.9 at the surface to 0.95 at 1 mm of penetration):
/// MuJoCo's default.
pub(crate) const SOLIMP: [f64; 5] = [0.9, 0.95, 0.001, 0.5, 2.0];
/// The contacts' `condim`: sliding friction in an elliptic cone, no torsional or rolling
/// friction.
pub(crate) const CONDIM: u32 = 3;
/// The integrator.
pub(crate) const INTEGRATOR: &str = "implicitfast";
/// The friction cone's shape.
pub(crate) const CONE: &str = "elliptic";

/// One setting of an exported scene: what it is (as scene.xml names it), its value, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSetting {
    /// The setting, as scene.xml names it (`option timestep`, `position kp`, …).
    pub name: &'static str,
    /// Its value, as written in scene.xml.
    pub value: String,
    /// Why it has that value (measured on the built-in walks where a measurement decided it).
    pub reason: &'static str,
}

/// The settings of a scene written with `servo` and `timestep`, in the order the README
/// lists them; `friction` is the scenario's μ, or `None` to say "the scenario's".
pub(crate) fn scene_settings(
    servo: &Servo,
    timestep: f64,
    friction: Option<f64>,
) -> Vec<SceneSetting> {
    vec![
        SceneSetting {
            name: "option timestep",
            value: format!("{} s", num(timestep)),
            reason: "The servos are stiff (below): the lightest servoed joint, a toe or a wrist \
                     (about 0.01 kg·m² with its armature), oscillates with a period of about \
                     2 ms at kp 1e5, ten of these steps. At 0.5 ms slope set 1 strays 11 mm \
                     from the plan instead of 7; 1 ms is too coarse for kp above about 3e4.",
        },
        SceneSetting {
            name: "option integrator",
            value: INTEGRATOR.into(),
            reason: "Implicit in the velocities: the servos' damping and the joints' armature \
                     are integrated stably at any gain; the cheaper variant of `implicit` \
                     (no Coriolis derivatives), which a walk does not need.",
        },
        SceneSetting {
            name: "option cone",
            value: CONE.into(),
            reason: "The exact circular friction cone, as in the contact-wrench-cone \
                     criterion the pattern was generated with (a pyramid would admit other \
                     forces).",
        },
        SceneSetting {
            name: "option impratio",
            value: num(IMPRATIO),
            reason: "MuJoCo's friction is soft: at its default of 1 the loaded stance feet \
                     creep down slope set 1's 20° slopes (38 mm) and the walk falls at 12.6 s; \
                     at 10 the friction constraints are ten times stiffer than the normal \
                     ones and the stance feet stay within about 4 mm of their footholds.",
        },
        SceneSetting {
            name: "geom condim",
            value: CONDIM.to_string(),
            reason: "Point contacts with sliding friction, the contact model of the criterion \
                     (each sole corner a point in a friction cone; no torsional or rolling \
                     friction).",
        },
        SceneSetting {
            name: "geom friction",
            value: match friction {
                Some(mu) => format!("{} (sliding)", num(mu)),
                None => "the scenario's μ (sliding)".into(),
            },
            reason: "The scenario's friction coefficient, the one the pattern was generated \
                     with, on the robot and the terrain alike (MuJoCo takes the larger).",
        },
        SceneSetting {
            name: "geom solref",
            value: nums(SOLREF),
            reason: "A contact time constant of 10 ms (50 time steps; MuJoCo asks for at least \
                     two), critically damped. At MuJoCo's default of 20 ms a loaded sole sinks \
                     about 0.8 mm and a lightly loaded one 0.3 mm, which tilts the rigid robot towards \
                     its loaded foot in double support and rolls the other onto its edge; at \
                     10 ms they sink about half as much and slope set 1 strays 7 mm from the \
                     plan instead of 11. Stiffer still (2 ms), every touch-down is an impact and \
                     slope set 1 falls.",
        },
        SceneSetting {
            name: "geom solimp",
            value: nums(SOLIMP),
            reason: "MuJoCo's default impedance.",
        },
        SceneSetting {
            name: "position kp",
            value: format!("{} N·m/rad", num(servo.kp)),
            reason: "The playback is open loop: only the joints' stiffness keeps the planned \
                     posture under load. At 2e4 the stance leg gives enough for the whole \
                     robot to rock heel to toe on its foot during every swing (a weakly damped \
                     mode of about 1.6 Hz, 15 mm at the pelvis), the swing feet land on their \
                     heels and the walks drift 5 to 9 cm off the plan; at 1e5 the joints track \
                     their references twice as closely (largest error 0.013 rad against \
                     0.028), the rocking is 4 mm and the pelvis stays within about 1 cm of the \
                     plan. 5e4 walks too (16 mm); 2e5 strays less still (8 mm on slope set 1) \
                     but is stiffer than a geared joint's position loop can be.",
        },
        SceneSetting {
            name: "position dampratio",
            value: num(servo.damping_ratio),
            reason: "Critical damping at the joint's own inertia in the starting pose (MuJoCo \
                     derives the velocity gain from it); 0.5 walks as well, 2 lags the \
                     references and slope set 1 strays 10 mm instead of 7.",
        },
        SceneSetting {
            name: "joint armature",
            value: format!("{} kg·m²", num(servo.armature)),
            reason: "A geared motor's reflected rotor inertia, which the URDF does not give: \
                     without it a stiff servo on a light link (a toe, a wrist) has no stable \
                     time step; ten times more changes the walks by under a millimetre.",
        },
        SceneSetting {
            name: "position forcerange",
            value: "± the URDF's effort limit".into(),
            reason: "The robot's real torque limits stay on; a joint without an effort limit \
                     in its URDF is unlimited (the export's README names them).",
        },
        SceneSetting {
            name: "foot geoms",
            value: "the URDF's primitives".into(),
            reason: "As `wrenchwalk replay` collides them: the URDF's collision shapes, and \
                     for a foot without a primitive shape the sole rectangle as a box under \
                     the sole frame; MuJoCo puts up to four contacts on a box's face, the \
                     sole's corners.",
        },
    ]
}
