//! The `README.md` of an MJCF export: what the files are, how to play the pattern in MuJoCo,
//! the servo gains, and what is approximate.

use crate::export::mjcf::{KEYFRAME, Servo};
use crate::export::settings;
use wrenchwalk_io::xml::num;

/// What the README states about one export.
#[derive(Debug, Clone)]
pub(crate) struct ReadmeFacts<'a> {
    /// The model's name.
    pub title: &'a str,
    /// The pattern file.
    pub pattern: &'a str,
    /// The scenario (file or built-in).
    pub scenario: &'a str,
    /// Number of position servos.
    pub actuators: usize,
    /// Number of reference samples.
    pub samples: usize,
    /// Time from the first sample to the last, seconds.
    pub duration: f64,
    /// The servos' gains.
    pub servo: Servo,
    /// Simulation time step, seconds.
    pub timestep: f64,
    /// Friction coefficient.
    pub friction: f64,
    /// The scene's approximations, one sentence each.
    pub notes: &'a [String],
}

/// The playback, in Python: the servo targets of every time step interpolated at once (one
/// `np.interp` per actuator), then one assignment and one step per time step; the pelvis pose
/// after every step is kept in `base` to compare with the pattern's (`planned`).
const PLAY: &str = r#"```python
import csv
import mujoco
import numpy as np

model = mujoco.MjModel.from_xml_path("scene.xml")
data = mujoco.MjData(model)
mujoco.mj_resetDataKeyframe(model, data, model.key("KEYFRAME").id)

with open("reference.csv") as f:
    header = next(csv.reader(f))
rows = np.loadtxt("reference.csv", delimiter=",", skiprows=1, ndmin=2)
names = [model.actuator(i).name for i in range(model.nu)]
assert header[1:1 + model.nu] == names, "reference.csv does not match scene.xml"
t, ref = rows[:, 0], rows[:, 1:1 + model.nu]
pelvis = rows[:, 1 + model.nu:4 + model.nu]  # the pattern's pelvis position

# Every time step's servo targets at once: one linear interpolation per actuator.
steps = np.arange(data.time, t[-1], model.opt.timestep)
targets = np.column_stack([np.interp(steps, t, ref[:, j]) for j in range(model.nu)])
base = np.empty((len(steps), 7))  # the pelvis pose (position, quaternion) after each step
for k, target in enumerate(targets):
    data.ctrl[:] = target
    mujoco.mj_step(model, data)
    base[k] = data.qpos[:7]

after = steps + model.opt.timestep
planned = np.column_stack([np.interp(after, t, pelvis[:, i]) for i in range(3)])
print("pelvis at", data.qpos[:3], "; the pattern ends at", pelvis[-1])
print("pelvis - pattern, largest |x y z| (m):", np.abs(base[:, :3] - planned).max(0, initial=0))
```"#;

/// The README text.
pub(crate) fn readme(f: &ReadmeFacts<'_>) -> String {
    let mut approximate = vec![
        "The playback is open loop: the servos track the joint references, nothing corrects \
         the balance. The pattern is stable for the rigid model it was generated on; MuJoCo's \
         soft contacts, the servos' tracking error and the feet's contact points differ from \
         it, so the pelvis strays from the plan (about a centimetre on the built-in walks at \
         the default settings), and softer servos or a coarser time step can make a walk \
         drift or fall. The snippet prints how far."
            .to_string(),
        "Self-collision is off (robot geoms collide with the terrain only), as in the \
         generator, which does not check it either."
            .to_string(),
        "Servo torques are clamped to the URDF's effort limits (`forcerange`); its velocity \
         limits, joint damping and friction are not modelled; visual geometry is not exported \
         (MuJoCo draws the collision geoms)."
            .to_string(),
    ];
    approximate.extend(f.notes.iter().cloned());
    let mut out = format!(
        "# {title}: a walking pattern to play in MuJoCo\n\n\
         Written by `wrenchwalk export mjcf` from `{pattern}` and the scenario {scenario}.\n\n\
         - `scene.xml`: the MJCF scene, loadable as is: the terrain as geoms (world frame), the \
         robot from its URDF with a free root joint, {n} position servos (one per joint the \
         pattern drives), friction μ = {mu} on the terrain and the robot, gravity −9.81 m/s², \
         time step {dt} s, and the keyframe `{key}` at the pattern's first sample (pelvis pose \
         and joint angles), which stands the robot on its feet.\n\
         - `reference.csv`: `t`, then one column per actuator in the scene's actuator order \
         (the joint references, rad or m), then the pelvis pose (`pelvis_x, y, z` and the \
         quaternion `qw, qx, qy, qz`) to compare with; {samples} samples over {duration:.2} s.\n\n\
         ## Look at it\n\n\
         ```sh\npython -m mujoco.viewer --mjcf=scene.xml\n```\n\n\
         (then pick the keyframe `{key}` in the viewer's Simulation panel).\n\n\
         ## Play the pattern\n\n\
         With the `mujoco` Python package (`pip install mujoco numpy`), from this directory: \
         reset to the keyframe, then step, setting each servo's target to the reference \
         interpolated at the simulation time.\n\n",
        title = f.title,
        pattern = f.pattern,
        scenario = f.scenario,
        n = f.actuators,
        mu = num(f.friction),
        dt = num(f.timestep),
        key = KEYFRAME,
        samples = f.samples,
        duration = f.duration,
    );
    out.push_str(&PLAY.replace("KEYFRAME", KEYFRAME));
    out.push_str(
        "\n\nIt prints where the pelvis ended and how far it strayed from the pattern's. To \
         watch it, step the same loop inside `mujoco.viewer.launch_passive(model, data)` and \
         call `viewer.sync()` after each step.\n\n\
         ## Scene settings\n\n\
         Every actuator is MuJoCo's `position` servo, torque = kp·(reference − q) − kv·q̇, kv \
         set by MuJoCo for the damping ratio at the joint's inertia in the starting pose \
         (`dampratio`); `ctrlrange` is the joint's URDF range. The settings were chosen by \
         playing the built-in walks `flat` and `slope-set-1` exactly as above and measuring \
         why they fell; the reasons:\n\n\
         | setting | value | why |\n|---|---|---|\n",
    );
    let defaults = super::mjcf_scene_settings();
    for (setting, default) in settings::scene_settings(&f.servo, f.timestep, Some(f.friction))
        .into_iter()
        .zip(defaults)
    {
        // The reasons are the defaults': a value changed on the command line says so.
        let changed = if setting.name != "geom friction" && setting.value != default.value {
            format!(
                " (set on the command line; the default, which the reason is for: {})",
                default.value
            )
        } else {
            String::new()
        };
        out.push_str(&format!(
            "| `{}` | {}{changed} | {} |\n",
            setting.name, setting.value, setting.reason
        ));
    }
    out.push_str(
        "\nChange the servos and the time step with `wrenchwalk export mjcf --kp … \
         --damping-ratio … --armature … --timestep …`, anything else by editing `scene.xml`.\n\n\
         ## What is approximate\n\n",
    );
    for a in approximate {
        out.push_str(&format!("- {a}\n"));
    }
    out
}
