//! The MJCF scene: options, defaults, assets, the terrain and the robot, position servos and
//! the starting keyframe, in one file MuJoCo loads as is.

mod robot;
mod terrain;
#[cfg(test)]
mod tests;

use nalgebra::{DVector, Isometry3};
use wrenchwalk_kinematics::{Robot, SoleFrame};
use wrenchwalk_terrain::Solid;

use super::settings;
pub(crate) use robot::{CollisionPlan, ROBOT_CLASS, Servo, collision_plan};
pub(super) use terrain::{TERRAIN_CLASS, terrain_mjcf};
use wrenchwalk_io::xml::{Element, XmlWriter, num, nums};

/// The keyframe that starts the simulation: the pattern's first sample.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Start {
    /// Its time, seconds.
    pub t: f64,
    /// The root link's world pose.
    pub pelvis: Isometry3<f64>,
    /// Joint values, in the robot's degree-of-freedom order.
    pub q: DVector<f64>,
}

/// Everything a scene is made of.
#[derive(Debug, Clone)]
pub(super) struct SceneInput<'a> {
    /// The model's name.
    pub title: String,
    /// A comment for the top of the file (where it came from).
    pub provenance: String,
    /// The robot.
    pub robot: &'a Robot,
    /// The robot's collision geoms and mesh assets (from [`robot::collision_plan`]).
    pub collisions: CollisionPlan,
    /// The sole frames (written as sites: named after the link when the link's frame is the
    /// sole, `<link>_sole` at the offset otherwise).
    pub soles: [&'a SoleFrame; 2],
    /// The terrain, world frame.
    pub solids: &'a [Solid],
    /// Friction coefficient between the robot and the terrain.
    pub friction: f64,
    /// The servos' gains.
    pub servo: Servo,
    /// Simulation time step, seconds.
    pub timestep: f64,
    /// The starting keyframe.
    pub start: Start,
}

/// A written scene: the MJCF text and what its reader should know about it.
#[derive(Debug, Clone)]
pub(super) struct Scene {
    /// The MJCF document.
    pub xml: String,
    /// Approximations, one sentence each (for the README).
    pub notes: Vec<String>,
}

/// The name of the keyframe the scene starts from.
pub(super) const KEYFRAME: &str = "start";

/// MuJoCo's torsional and rolling friction defaults, kept (they act only with `condim` > 3).
const SPIN_AND_ROLL: [f64; 2] = [0.005, 0.0001];

/// A geom default: contact flags (`contype`, `conaffinity`), friction, the contact model
/// ([`settings::CONDIM`], [`settings::SOLREF`], [`settings::SOLIMP`]) and colour.
fn geom_default(contact: (&str, &str), friction: &str, rgba: &str) -> Element {
    Element::new("geom")
        .attr("contype", contact.0)
        .attr("conaffinity", contact.1)
        .attr("condim", settings::CONDIM.to_string())
        .attr("friction", friction)
        .attr("solref", nums(settings::SOLREF))
        .attr("solimp", nums(settings::SOLIMP))
        .attr("rgba", rgba)
}

fn defaults(w: &mut XmlWriter, friction: f64, servo: &Servo) {
    let friction = nums([friction, SPIN_AND_ROLL[0], SPIN_AND_ROLL[1]]);
    w.open(Element::new("default"));
    w.comment(
        "Robot geoms touch the terrain only (contype 1 meets conaffinity 1), never each other. \
         Contacts: sliding friction in an elliptic cone (condim 3), a contact time constant \
         half MuJoCo's default (solref), its default impedance (solimp); README.md gives the \
         reason for every setting.",
    );
    w.open(Element::new("default").attr("class", ROBOT_CLASS));
    w.leaf(geom_default(("1", "0"), &friction, "0.7 0.72 0.78 1"));
    w.leaf(Element::new("joint").attr("armature", num(servo.armature)));
    w.leaf(
        Element::new("site")
            .attr("size", "0.01")
            .attr("rgba", "0.9 0.2 0.2 1"),
    );
    w.close();
    w.open(Element::new("default").attr("class", TERRAIN_CLASS));
    w.leaf(geom_default(("0", "1"), &friction, "0.62 0.55 0.45 1"));
    w.close();
    w.close();
}

/// The MJCF scene of `input`.
pub(super) fn scene(input: &SceneInput<'_>) -> Scene {
    let robot = input.robot;
    let terrain = terrain_mjcf(input.solids);
    let mut w = XmlWriter::new();
    w.open(Element::new("mujoco").attr("model", &input.title));
    w.comment(&input.provenance);
    w.leaf(
        Element::new("compiler")
            .attr("angle", "radian")
            .attr("autolimits", "true")
            .attr("inertiafromgeom", "false")
            .attr("boundmass", num(robot::MASS_BOUND.0))
            .attr("boundinertia", num(robot::MASS_BOUND.1)),
    );
    w.comment(
        "Elliptic friction cones, as in the contact-wrench-cone criterion the pattern was \
         generated with, ten times stiffer than the normal constraints (impratio) so that \
         loaded feet do not creep; several contacts per pair of convex geoms, so a flat sole \
         rests on its face. A time step short enough for the stiff servos.",
    );
    w.open(
        Element::new("option")
            .attr("timestep", num(input.timestep))
            .attr("gravity", "0 0 -9.81")
            .attr("integrator", settings::INTEGRATOR)
            .attr("cone", settings::CONE)
            .attr("impratio", num(settings::IMPRATIO)),
    );
    w.leaf(Element::new("flag").attr("multiccd", "enable"));
    w.close();
    defaults(&mut w, input.friction, &input.servo);

    w.open(Element::new("asset"));
    w.leaf(
        Element::new("texture")
            .attr("name", "grid")
            .attr("type", "2d")
            .attr("builtin", "checker")
            .attr("rgb1", "0.32 0.36 0.4")
            .attr("rgb2", "0.24 0.28 0.32")
            .attr("width", "512")
            .attr("height", "512"),
    );
    w.leaf(
        Element::new("material")
            .attr("name", "grid")
            .attr("texture", "grid")
            .attr("texrepeat", "2 2")
            .attr("texuniform", "true"),
    );
    for e in terrain.assets.iter().chain(&input.collisions.assets) {
        w.leaf(e.clone());
    }
    w.close();

    w.open(Element::new("worldbody"));
    w.leaf(
        Element::new("light")
            .attr("name", "sun")
            .attr("pos", "0 0 6")
            .attr("dir", "0 0 -1")
            .attr("mode", "trackcom"),
    );
    w.comment("The terrain, world frame: mesh vertices are world coordinates.");
    for g in &terrain.geoms {
        w.leaf(g.clone());
    }
    w.comment(&format!(
        "The robot `{}`, from its URDF; placed at the pattern's first pelvis pose (reset to \
         keyframe `{KEYFRAME}` for the joint angles too).",
        robot.name()
    ));
    robot::write_bodies(
        &mut w,
        robot,
        &input.start.pelvis,
        &input.soles,
        &input.collisions.per_link,
    );
    w.close();

    let mimics = robot::mimic_constraints(robot);
    if !mimics.is_empty() {
        w.open(Element::new("equality"));
        for e in mimics {
            w.leaf(e);
        }
        w.close();
    }

    w.comment(&format!(
        "Position servos on every joint with a reference in the pattern: kp = {} per radian \
         (per metre for slides), velocity gain for a damping ratio of {}; ctrlrange = joint \
         range, forcerange = the URDF's effort limit.",
        num(input.servo.kp),
        num(input.servo.damping_ratio)
    ));
    w.open(Element::new("actuator"));
    for e in robot::actuators(robot, &input.servo) {
        w.leaf(e);
    }
    w.close();

    let start = &input.start;
    w.open(Element::new("keyframe"));
    w.leaf(
        Element::new("key")
            .attr("name", KEYFRAME)
            .attr("time", num(start.t))
            .attr("qpos", nums(robot::qpos(robot, &start.pelvis, &start.q)))
            .attr("ctrl", nums(start.q.iter().copied())),
    );
    w.close();

    let mut notes = terrain.notes;
    let unlimited = robot::unlimited_servos(robot);
    if !unlimited.is_empty() {
        notes.push(format!(
            "The URDF gives no effort limit for {}: those servos' torques are unlimited.",
            unlimited.join(", ")
        ));
    }
    let massless = robot::massless_moving_links(robot);
    if !massless.is_empty() {
        notes.push(format!(
            "MuJoCo refuses moving bodies without mass: the {} massless links between joints \
             ({}) get its lower bound of {} kg and {} kg·m² (`boundmass`, `boundinertia`), \
             {} kg in all.",
            massless.len(),
            massless.join(", "),
            num(robot::MASS_BOUND.0),
            num(robot::MASS_BOUND.1),
            num(robot::MASS_BOUND.0 * massless.len() as f64)
        ));
    }
    if !input.collisions.assets.is_empty() {
        notes.push(format!(
            "The robot's {} collision meshes are copied into meshes/; MuJoCo collides each as \
             its convex hull.",
            input.collisions.assets.len()
        ));
    }
    notes.extend(input.collisions.notes.iter().cloned());
    Scene {
        xml: w.finish(),
        notes,
    }
}
