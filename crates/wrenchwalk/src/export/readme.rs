//! The `README.md` of an MJCF export: what the files are, how to play the pattern in MuJoCo,
//! the servo gains, and what is approximate.

use crate::export::mjcf::{KEYFRAME, Servo};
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

const PLAY: &str = r#"```python
import csv
import mujoco
import numpy as np

model = mujoco.MjModel.from_xml_path("scene.xml")
data = mujoco.MjData(model)
mujoco.mj_resetDataKeyframe(model, data, model.key("KEYFRAME").id)

with open("reference.csv") as f:
    header, *rows = list(csv.reader(f))
rows = np.array(rows, dtype=float)
names = [model.actuator(i).name for i in range(model.nu)]
assert header[1:1 + model.nu] == names, "reference.csv does not match scene.xml"
t, ref = rows[:, 0], rows[:, 1:1 + model.nu]

while data.time < t[-1]:
    data.ctrl[:] = [np.interp(data.time, t, ref[:, j]) for j in range(model.nu)]
    mujoco.mj_step(model, data)
print("pelvis at", data.qpos[:3], "; the pattern ends at", rows[-1, 1 + model.nu:4 + model.nu])
```"#;

/// The README text.
pub(crate) fn readme(f: &ReadmeFacts<'_>) -> String {
    let mut approximate = vec![
        "The playback is open loop: the servos track the joint references, nothing corrects \
         the balance. The pattern is stable for the rigid model it was generated on; MuJoCo's \
         soft contacts, the servos' tracking error and the feet's contact points differ from \
         it, so a long walk can drift or fall. Compare the pelvis with the `pelvis_*` columns \
         of reference.csv to see how far."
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
    out.push_str(&format!(
        "\n\nTo watch it, step the same loop inside `mujoco.viewer.launch_passive(model, data)` \
         and call `viewer.sync()` after each step.\n\n\
         ## Servo gains\n\n\
         Every actuator is MuJoCo's `position` servo, torque = kp·(reference − q) − kv·q̇, with \
         kp = {kp} N·m/rad (N/m for a prismatic joint) and kv set by MuJoCo for a damping ratio \
         of {zeta} at the joint's inertia in the starting pose (`dampratio`). `ctrlrange` is \
         the joint's URDF range, `forcerange` its URDF effort limit. Every joint also has an armature of {arm} kg·m², a geared \
         motor's reflected rotor inertia, which the URDF does not give: without it a stiff \
         servo on a light link (a toe, a wrist) is unstable at {dt} s. The integrator is \
         `implicitfast`. Change these with `wrenchwalk export mjcf --kp … --damping-ratio … \
         --armature … --timestep …`, or edit `scene.xml`.\n\n\
         ## What is approximate\n\n",
        kp = num(f.servo.kp),
        zeta = num(f.servo.damping_ratio),
        arm = num(f.servo.armature),
        dt = num(f.timestep),
    ));
    for a in approximate {
        out.push_str(&format!("- {a}\n"));
    }
    out
}
