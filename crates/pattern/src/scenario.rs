//! Scenario files: the robot, the terrain, the footstep plan and the gait parameters of one
//! walk, in TOML. Paths resolve relative to the file that names them; unknown or missing fields
//! are errors naming the file, the field and the line. Every field is documented, with
//! examples, in `docs/scenarios.md`.

use std::fmt;
use std::ops::{Range, RangeInclusive};
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;
use toml::Spanned;
use wrenchwalk_cone::FlatSole;
use wrenchwalk_kinematics::{KinematicsError, LegSpec, Robot, SoleFrame};
use wrenchwalk_terrain::{
    FileSource, FileSystem, Foothold, FootholdLimits, Placement, Terrain, TomlText, place_named,
    read_text, resolve,
};

use crate::bounds::{
    MAX_COM_HEIGHT, MAX_COORDINATE, MAX_DIRECTIONS, MAX_FRICTION, MAX_LANDING_HEIGHT,
    MAX_LANDING_SPEED, MAX_MAX_JERK, MAX_SLOPE_DEG, MAX_SOLE_OFFSET, MAX_SOLE_RPY, MAX_SOLE_SIZE,
    MAX_STEP_LENGTH, MAX_STEPS, MAX_SWING_DURATION, MAX_SWING_HEIGHT, MAX_TIME_STEP, MAX_YAW_DEG,
    MIN_DIRECTIONS, MIN_FRICTION, MIN_K, MIN_LANDING_SPEED, MIN_MAX_JERK, MIN_SOLE_SIZE,
    MIN_SWING_SAMPLES, MIN_TIME_STEP, ROOT_AXES_TOLERANCE_DEG,
};
use crate::error::PatternError;
use crate::overlap::footprints_overlap;

/// Default time step `T` of the CoM transfer, seconds.
pub const DEFAULT_TIME_STEP: f64 = 0.005;
/// Default number `K` of directions of the static-domain rays.
pub const DEFAULT_DIRECTIONS: usize = 64;
/// Default acceleration blend `k` (`λ = (1 − k) λmin + k λmax`).
pub const DEFAULT_K: f64 = 0.3;
/// Default friction coefficient (the paper's μ).
pub const DEFAULT_FRICTION: f64 = 0.5;
/// Default swing apex above the higher of the two footholds, metres.
pub const DEFAULT_SWING_HEIGHT: f64 = 0.06;
/// Default duration of one swing, seconds (the set-down from [`DEFAULT_LANDING_HEIGHT`] comes
/// on top).
pub const DEFAULT_SWING_DURATION: f64 = 0.8;
/// Default height above the foothold from which a swing foot sets down slowly, metres: the
/// last centimetre, a few times the stance creep and servo lag that make a foot land early.
pub const DEFAULT_LANDING_HEIGHT: f64 = 0.01;
/// Default largest speed of that set-down, m/s: a foot meeting its foothold early strikes at
/// most this fast (the descent above it peaks near 0.5 m/s at the defaults). The set-down then
/// takes `1.875 · 0.01 / 0.1` ≈ 0.19 s.
pub const DEFAULT_LANDING_SPEED: f64 = 0.1;
/// Default bound on the CoM's jerk, m/s³: the acceleration changes by at most this much per
/// second, so at the default time step by 0.1 m/s² from one sample to the next. A robot's
/// servos track a pattern whose acceleration ramps; a step of several m/s² from one sample to
/// the next (the paper's transfer switching λ at once) makes stiff servos jolt the feet. At
/// 20 m/s³ a ramp to the 2–4 m/s² of a brisk transfer takes 0.1–0.2 s.
pub const DEFAULT_MAX_JERK: f64 = 20.0;
/// Default steepest surface a foot may stand on, degrees.
pub const DEFAULT_MAX_SLOPE_DEG: f64 = 30.0;
/// Default sole length (the paper's foot: 310 mm), metres.
pub const DEFAULT_SOLE_LENGTH: f64 = 0.31;
/// Default sole width, metres (the paper does not give it; 0.14 m suits a 0.31 m foot).
pub const DEFAULT_SOLE_WIDTH: f64 = 0.14;

/// Which foot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Foot {
    /// The left foot.
    Left,
    /// The right foot.
    Right,
}

impl Foot {
    /// The other foot.
    pub fn other(self) -> Foot {
        match self {
            Foot::Left => Foot::Right,
            Foot::Right => Foot::Left,
        }
    }
}

impl fmt::Display for Foot {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Foot::Left => "left",
            Foot::Right => "right",
        })
    }
}

/// One step of a plan: which foot moves and where it lands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footstep {
    /// The foot that swings.
    pub foot: Foot,
    /// Where it lands.
    pub foothold: Foothold,
    /// 1-based line of the step in its file (0 when built in code).
    pub line: usize,
}

/// A footstep plan: both feet's starting footholds, then steps that alternate feet.
#[derive(Debug, Clone, PartialEq)]
pub struct FootstepPlan {
    /// The file it was read from ([`PLAN_BUILT_IN_CODE`] when built in code).
    pub file: String,
    /// Where the left foot stands at the start.
    pub start_left: Foothold,
    /// Where the right foot stands at the start.
    pub start_right: Foothold,
    /// The steps, in order.
    pub steps: Vec<Footstep>,
    /// The largest allowed horizontal distance between consecutive footholds (the landing
    /// foot's and the stance foot's sole centres), metres.
    pub max_step_length: f64,
    start_line: usize,
}

/// Every foothold of a plan placed on a terrain.
#[derive(Debug, Clone, PartialEq)]
pub struct PlacedPlan {
    /// The left foot's starting placement.
    pub start_left: Placement,
    /// The right foot's starting placement.
    pub start_right: Placement,
    /// Each step's foot and placement.
    pub steps: Vec<(Foot, Placement)>,
}

impl PlacedPlan {
    /// Where both feet are after `n` steps (`n = 0`: the start), as `(left, right)`.
    pub fn stance_after(&self, n: usize) -> (Placement, Placement) {
        let (mut l, mut r) = (self.start_left, self.start_right);
        for (foot, p) in self.steps.iter().take(n) {
            match foot {
                Foot::Left => l = *p,
                Foot::Right => r = *p,
            }
        }
        (l, r)
    }
}

/// How the CoM height is chosen for each double-support target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ComHeight {
    /// The same world height all along (the paper's slope sets: 0.72 m and 0.75 m).
    Constant(f64),
    /// This far above the mean height of the two soles' centres at each target (the paper's
    /// cylinders: "the height of the CoM varies according to the heights of cylinders").
    AboveFeet(f64),
}

impl ComHeight {
    /// The CoM height for a stance whose sole centres are at heights `left_z` and `right_z`.
    pub fn for_stance(&self, left_z: f64, right_z: f64) -> f64 {
        match *self {
            ComHeight::Constant(h) => h,
            ComHeight::AboveFeet(h) => 0.5 * (left_z + right_z) + h,
        }
    }
}

/// Gait parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gait {
    /// CoM height rule.
    pub com_height: ComHeight,
    /// Acceleration blend `k ∈ [0, 1]`: `λ = (1 − k) λmin + k λmax` (paper §6).
    pub k: f64,
    /// Time step `T`, seconds.
    pub time_step: f64,
    /// Number `K` of ray directions for the static CoM domain (paper §5), at least 3.
    pub directions: usize,
    /// Friction coefficient μ between soles and terrain.
    pub friction: f64,
    /// Swing apex above the higher of the lift-off and landing footholds, metres.
    pub swing_height: f64,
    /// Duration of one swing through the air, seconds (the set-down adds
    /// [`Gait::landing_time`]).
    pub swing_duration: f64,
    /// Height above the foothold, along its normal, from which the swing foot sets down on its
    /// own at no more than `landing_speed`, metres (0: no separate set-down).
    pub landing_height: f64,
    /// Largest speed of the set-down, m/s.
    pub landing_speed: f64,
    /// Largest jerk of the CoM, m/s³: no two successive samples' accelerations differ by
    /// more than `max_jerk` times the time between them. `f64::INFINITY` is the paper's
    /// transfer, whose acceleration jumps to `λ` at once and brakes at a constant rate.
    pub max_jerk: f64,
    /// Steepest surface a foot may stand on, radians.
    pub max_slope: f64,
    /// Keep every joint's torque within its URDF effort limit (where the URDF gives one): a
    /// transfer sample beyond one is refused like an unstable one, a swing beyond one is
    /// slowed down (`gait.torque_limits`, default true).
    pub torque_limits: bool,
}

impl Gait {
    /// How long the set-down from `landing_height` takes, s: its speed peaks at
    /// `landing_speed` (a quintic from rest to rest peaks at 15/8 of its mean speed). The
    /// set-down starts no higher than the swing's lift, `swing_height`.
    pub fn landing_time(&self) -> f64 {
        let height = self.landing_height.min(self.swing_height).max(0.0);
        if height > 0.0 {
            crate::swing::SMOOTHSTEP_PEAK_SPEED * height / self.landing_speed
        } else {
            0.0
        }
    }
}

/// The robot a scenario walks.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotSpec {
    /// The URDF file (resolved; errors about the model name it).
    pub urdf: PathBuf,
    /// The URDF's text, read with the scenario from the same [`FileSource`] (not parsed
    /// there): [`RobotSpec::model`] builds the robot from it without going back to the files.
    pub urdf_text: String,
    /// The root link (e.g. the pelvis), if named.
    pub root_link: Option<String>,
    /// The left sole frame (centre of its bottom face, x to the toe, z up): a link, and the
    /// sole's pose in it when the link's own frame is not the sole.
    pub left_sole: SoleFrame,
    /// The right sole frame.
    pub right_sole: SoleFrame,
    /// The root link's orientation when the robot stands upright facing world +x (identity:
    /// the root frame is x-forward, y-left, z-up). From `root_forward` and `root_up`, the
    /// robot's forward and up axes in the root link's frame; the generator turns the root
    /// link by `yaw · root_orientation`.
    pub root_orientation: UnitQuaternion<f64>,
    /// Sole length along the sole frame's x, metres.
    pub sole_length: f64,
    /// Sole width along the sole frame's y, metres.
    pub sole_width: f64,
    /// `[robot.posture]`: the values at which joints the generator does not move (arms,
    /// waist, head, toes: every joint but the legs') are held, overriding the default (the
    /// URDF's zero, clamped into the joint's limits: see [`crate::Body::rest`]).
    pub posture: Vec<HeldJoint>,
}

/// One `joint = value` of `[robot.posture]`, with where it is written.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldJoint {
    /// The URDF joint.
    pub joint: String,
    /// Its value, rad (or m).
    pub value: f64,
    /// 1-based line and column of the value in the scenario file (0 when built in code).
    pub line: usize,
    /// See `line`.
    pub column: usize,
}

impl RobotSpec {
    /// The two legs' specifications, `[left, right]`, ending at the sole frames.
    pub fn leg_specs(&self) -> [LegSpec; 2] {
        [
            self.left_sole.leg_spec("left"),
            self.right_sole.leg_spec("right"),
        ]
    }

    /// The kinematic model of the URDF text, errors naming the URDF file.
    pub fn model(&self) -> Result<Robot, KinematicsError> {
        Robot::from_urdf_str_named(&self.urdf_text, &self.urdf.display().to_string())
    }
}

/// A loaded scenario: everything one walk needs.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The scenario file.
    pub file: PathBuf,
    /// Its name, if given.
    pub name: Option<String>,
    /// The robot.
    pub robot: RobotSpec,
    /// The terrain file (resolved).
    pub terrain_file: PathBuf,
    /// The terrain.
    pub terrain: Terrain,
    /// The footstep-plan file (resolved).
    pub footsteps_file: PathBuf,
    /// The footstep plan.
    pub footsteps: FootstepPlan,
    /// Gait parameters.
    pub gait: Gait,
}

// ---------------------------------------------------------------------------------------------
// Raw file shapes.

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    name: Option<String>,
    #[allow(dead_code)]
    notes: Option<String>,
    terrain: Spanned<String>,
    footsteps: Spanned<String>,
    robot: Spanned<RawRobot>,
    gait: Spanned<RawGait>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    urdf: Spanned<String>,
    root_link: Option<String>,
    root_forward: Option<Spanned<toml::Value>>,
    root_up: Option<Spanned<toml::Value>>,
    left_sole: Spanned<toml::Value>,
    right_sole: Spanned<toml::Value>,
    sole_length: Option<Spanned<f64>>,
    sole_width: Option<Spanned<f64>>,
    #[serde(default)]
    posture: std::collections::BTreeMap<String, Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGait {
    com_height: Option<Spanned<f64>>,
    com_height_above_feet: Option<Spanned<f64>>,
    k: Option<Spanned<f64>>,
    time_step: Option<Spanned<f64>>,
    directions: Option<Spanned<i64>>,
    friction: Option<Spanned<f64>>,
    swing_height: Option<Spanned<f64>>,
    swing_duration: Option<Spanned<f64>>,
    landing_height: Option<Spanned<f64>>,
    landing_speed: Option<Spanned<f64>>,
    max_jerk: Option<Spanned<f64>>,
    max_slope_deg: Option<Spanned<f64>>,
    torque_limits: Option<bool>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPlan {
    #[allow(dead_code)]
    name: Option<String>,
    #[allow(dead_code)]
    notes: Option<String>,
    max_step_length: Spanned<f64>,
    start: Spanned<RawStart>,
    #[serde(default)]
    step: Vec<Spanned<RawStep>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStart {
    left: RawFoothold,
    right: RawFoothold,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFoothold {
    x: f64,
    y: f64,
    yaw_deg: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStep {
    foot: Foot,
    x: f64,
    y: f64,
    yaw_deg: f64,
}

// ---------------------------------------------------------------------------------------------
// Error locations.

/// Scenario or plan text, for errors that name a line and field of it.
struct Src<'a> {
    toml: TomlText<'a>,
}

impl Src<'_> {
    fn err(
        &self,
        span: &Range<usize>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> PatternError {
        self.toml.error(span, field, message).into()
    }

    /// `v` when it is finite and in `(lo, hi]` (`[lo, hi]` when `lo > 0`), else an error naming
    /// `field` at its line with the bounds and what the value is (`what`).
    fn bounded(
        &self,
        v: &Spanned<f64>,
        field: &str,
        lo: f64,
        hi: f64,
        what: &str,
    ) -> Result<f64, PatternError> {
        let x = *v.get_ref();
        let above = if lo > 0.0 { x >= lo } else { x > lo };
        if x.is_finite() && above && x <= hi {
            Ok(x)
        } else {
            let open = if lo > 0.0 { '[' } else { '(' };
            Err(self.err(
                &v.span(),
                field,
                format!("must lie in {open}{lo}, {hi}] ({what}), got {}", shown(x)),
            ))
        }
    }

    /// `v` when it lies in `range`, `default` when absent, else an error naming `field` at its
    /// line that says `rule` and the value given.
    fn within<T: PartialOrd + Copy + fmt::Display>(
        &self,
        v: &Option<Spanned<T>>,
        range: RangeInclusive<T>,
        field: &str,
        rule: &str,
        default: T,
    ) -> Result<T, PatternError> {
        match v {
            None => Ok(default),
            Some(v) if range.contains(v.get_ref()) => Ok(*v.get_ref()),
            Some(v) => Err(self.err(&v.span(), field, format!("{rule}, got {}", v.get_ref()))),
        }
    }

    /// The file `rel` names, beside `file` unless absolute, when `source` has it; else an
    /// error at `span` of `field` saying there is no such file.
    fn existing(
        &self,
        source: &dyn FileSource,
        file: &Path,
        rel: &Spanned<String>,
        field: &str,
    ) -> Result<PathBuf, PatternError> {
        let path = resolve(file.parent().unwrap_or(Path::new("")), rel.get_ref());
        if source.is_file(&path) {
            Ok(path)
        } else {
            Err(self.err(
                &rel.span(),
                field,
                format!("no such file: {}", path.display()),
            ))
        }
    }
}

/// A number as errors print it: in exponent form when very large or small (`1e300`, not three
/// hundred digits).
fn shown(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

// ---------------------------------------------------------------------------------------------
// Footstep plans.

/// The name a plan built in code goes by in error messages, in place of a file.
pub const PLAN_BUILT_IN_CODE: &str = "<plan built in code>";

impl FootstepPlan {
    /// A plan built in code (from a footstep planner, say): where each foot starts, the steps in
    /// order, and the longest step allowed (the horizontal distance between the landing foot's
    /// and the stance foot's sole centres, m). Its rules (alternating feet, step lengths, the
    /// feet side by side at the end) are checked by [`FootstepPlan::place`], as for a file;
    /// errors name it [`PLAN_BUILT_IN_CODE`] and the step.
    ///
    /// ```
    /// use wrenchwalk_pattern::{Foot, FootstepPlan};
    /// use wrenchwalk_terrain::Foothold;
    ///
    /// let plan = FootstepPlan::new(
    ///     Foothold::new(0.0, 0.1, 0.0),
    ///     Foothold::new(0.0, -0.1, 0.0),
    ///     [
    ///         (Foot::Left, Foothold::new(0.25, 0.1, 0.0)),
    ///         (Foot::Right, Foothold::new(0.25, -0.1, 0.0)),
    ///     ],
    ///     0.4,
    /// )?;
    /// assert_eq!(plan.steps.len(), 2);
    /// assert!(FootstepPlan::new(plan.start_left, plan.start_right, [], -1.0).is_err());
    /// # Ok::<(), wrenchwalk_pattern::PatternError>(())
    /// ```
    pub fn new(
        start_left: Foothold,
        start_right: Foothold,
        steps: impl IntoIterator<Item = (Foot, Foothold)>,
        max_step_length: f64,
    ) -> Result<Self, PatternError> {
        if !(max_step_length > 0.0 && max_step_length.is_finite()) {
            return Err(PatternError::InvalidParameter {
                name: "max_step_length",
                message: format!("must be positive and finite, got {max_step_length}"),
            });
        }
        Ok(Self {
            file: PLAN_BUILT_IN_CODE.to_string(),
            start_left,
            start_right,
            steps: steps
                .into_iter()
                .map(|(foot, foothold)| Footstep {
                    foot,
                    foothold,
                    line: 0,
                })
                .collect(),
            max_step_length,
            start_line: 0,
        })
    }

    /// Reads a footstep-plan file from disk.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, PatternError> {
        Self::from_source(&FileSystem, path)
    }

    /// Reads a footstep-plan file from `source`.
    pub fn from_source(
        source: &dyn FileSource,
        path: impl AsRef<Path>,
    ) -> Result<Self, PatternError> {
        let path = path.as_ref();
        Self::from_toml_str(&read_text(source, path)?, &path.display().to_string())
    }

    /// Parses footstep-plan text; `file` names it in errors.
    ///
    /// ```
    /// use wrenchwalk_pattern::{Foot, FootstepPlan};
    /// let plan = FootstepPlan::from_toml_str(r#"
    /// max_step_length = 0.45
    /// [start]
    /// left = { x = 0.0, y = 0.1, yaw_deg = 0.0 }
    /// right = { x = 0.0, y = -0.1, yaw_deg = 0.0 }
    /// [[step]]
    /// foot = "left"
    /// x = 0.25
    /// y = 0.1
    /// yaw_deg = 0.0
    /// "#, "plan.toml")?;
    /// assert_eq!(plan.steps[0].foot, Foot::Left);
    /// assert_eq!(plan.steps[0].line, 6);
    /// # Ok::<(), wrenchwalk_pattern::PatternError>(())
    /// ```
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self, PatternError> {
        let src = Src {
            toml: TomlText::new(file, text),
        };
        let raw: RawPlan = toml::from_str(text).map_err(|e| src.toml.toml_error(&e))?;
        let max_step_length = src.bounded(
            &raw.max_step_length,
            "max_step_length",
            0.0,
            MAX_STEP_LENGTH,
            "metres",
        )?;
        if raw.step.len() > MAX_STEPS {
            return Err(src.err(
                &raw.step[MAX_STEPS].span(),
                format!("step[{MAX_STEPS}]"),
                format!(
                    "a plan has at most {MAX_STEPS} steps, this one {}: split the walk",
                    raw.step.len()
                ),
            ));
        }
        // Each foothold finite and within the bounds, named by its field at its line.
        let foothold = |span: &Range<usize>, field: &str, x: f64, y: f64, yaw_deg: f64| {
            for (name, v, bound) in [
                ("x", x, MAX_COORDINATE),
                ("y", y, MAX_COORDINATE),
                ("yaw_deg", yaw_deg, MAX_YAW_DEG),
            ] {
                if !(v.is_finite() && v.abs() <= bound) {
                    return Err(src.err(
                        span,
                        format!("{field}.{name}"),
                        format!("must be finite and within ±{bound:e}, got {}", shown(v)),
                    ));
                }
            }
            Ok(Foothold::new(x, y, yaw_deg.to_radians()))
        };
        let start_span = raw.start.span();
        let start_line = src.toml.line(&start_span);
        let start = raw.start.get_ref();
        let start_left = foothold(
            &start_span,
            "start.left",
            start.left.x,
            start.left.y,
            start.left.yaw_deg,
        )?;
        let start_right = foothold(
            &start_span,
            "start.right",
            start.right.x,
            start.right.y,
            start.right.yaw_deg,
        )?;
        let mut steps = Vec::with_capacity(raw.step.len());
        for (i, s) in raw.step.iter().enumerate() {
            let r = s.get_ref();
            steps.push(Footstep {
                foot: r.foot,
                foothold: foothold(&s.span(), &format!("step[{i}]"), r.x, r.y, r.yaw_deg)?,
                line: src.toml.line(&s.span()),
            });
        }
        Ok(Self {
            file: file.to_string(),
            start_left,
            start_right,
            steps,
            max_step_length,
            start_line,
        })
    }

    /// The name errors use for the start stance of this plan (file and line).
    pub fn start_name(&self) -> String {
        format!("{}:{}: start", self.file, self.start_line)
    }

    /// The name errors use for step `i` (1-based) of this plan.
    pub fn step_name(&self, i: usize) -> String {
        match self.steps.get(i.wrapping_sub(1)) {
            Some(s) => format!(
                "{}:{}: step {i} ({} foot at {})",
                self.file, s.line, s.foot, s.foothold
            ),
            None => format!("{}: step {i}", self.file),
        }
    }

    /// Places every foothold of the plan on `terrain` and checks the plan's rules: each
    /// foothold accepted by the terrain (wholly on one surface, not too steep), steps that
    /// alternate feet, consecutive footholds no farther apart than `max_step_length`
    /// (horizontally), and a plan that ends with the feet side by side (the last two
    /// footholds' centres differ by at most 5 cm along the final heading and by at most 5°).
    pub fn place(
        &self,
        terrain: &Terrain,
        sole: &FlatSole,
        limits: &FootholdLimits,
    ) -> Result<PlacedPlan, PatternError> {
        let start_name = |foot: Foot, f: &Foothold| {
            format!(
                "{}:{}: start ({foot} foot at {f})",
                self.file, self.start_line
            )
        };
        let start_left = place_named(
            terrain,
            &self.start_left,
            sole,
            limits,
            &start_name(Foot::Left, &self.start_left),
        )?;
        let start_right = place_named(
            terrain,
            &self.start_right,
            sole,
            limits,
            &start_name(Foot::Right, &self.start_right),
        )?;
        if footprints_overlap(sole, &self.start_left, &self.start_right) {
            return Err(PatternError::Footstep {
                file: self.file.clone(),
                line: self.start_line,
                step: "start".into(),
                message: format!(
                    "the left foot at {} and the right foot at {} overlap: two {:.2} × {:.2} m soles cannot stand on one spot",
                    self.start_left,
                    self.start_right,
                    sole.length(),
                    sole.width()
                ),
            });
        }
        let step_err = |i: usize, message: String| PatternError::Footstep {
            file: self.file.clone(),
            line: self.steps[i - 1].line,
            step: format!("step {i} ({} foot)", self.steps[i - 1].foot),
            message,
        };
        let mut placed = Vec::with_capacity(self.steps.len());
        let (mut left, mut right) = (self.start_left, self.start_right);
        let mut previous: Option<Foot> = None;
        for (k, s) in self.steps.iter().enumerate() {
            let i = k + 1;
            if previous == Some(s.foot) {
                return Err(step_err(
                    i,
                    format!(
                        "moves the {} foot twice in a row: steps must alternate feet",
                        s.foot
                    ),
                ));
            }
            let stance = match s.foot {
                Foot::Left => right,
                Foot::Right => left,
            };
            let d = ((s.foothold.x - stance.x).powi(2) + (s.foothold.y - stance.y).powi(2)).sqrt();
            if !(d <= self.max_step_length) {
                return Err(step_err(
                    i,
                    format!(
                        "lands {d:.3} m from the {} foot, more than max_step_length = {:.3} m",
                        s.foot.other(),
                        self.max_step_length
                    ),
                ));
            }
            if footprints_overlap(sole, &s.foothold, &stance) {
                return Err(step_err(
                    i,
                    format!(
                        "lands on the {} foot (at {stance}): the two soles would overlap",
                        s.foot.other()
                    ),
                ));
            }
            let p = place_named(terrain, &s.foothold, sole, limits, &self.step_name(i))?;
            placed.push((s.foot, p));
            match s.foot {
                Foot::Left => left = s.foothold,
                Foot::Right => right = s.foothold,
            }
            previous = Some(s.foot);
        }
        if !self.steps.is_empty() {
            let last = self.steps.len();
            let (h, d) = (
                left.yaw,
                Foothold::new(right.x - left.x, right.y - left.y, 0.0),
            );
            let along = d.x * h.cos() + d.y * h.sin();
            let dyaw = (left.yaw - right.yaw).sin().asin().abs();
            if along.abs() > 0.05 || dyaw > 5f64.to_radians() {
                return Err(step_err(
                    last,
                    format!(
                        "the plan must end with the feet side by side; they end {along:+.3} m apart along the heading and {:.1}° apart in yaw",
                        dyaw.to_degrees()
                    ),
                ));
            }
        }
        Ok(PlacedPlan {
            start_left,
            start_right,
            steps: placed,
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Scenarios.

impl Scenario {
    /// Reads a scenario file, its terrain file, its footstep-plan file and its robot's URDF
    /// text (not parsed here: [`RobotSpec::model`]) from disk.
    ///
    /// ```no_run
    /// let s = wrenchwalk_pattern::Scenario::from_file("fixtures/scenarios/slope-set-1.toml")?;
    /// let placed = s.place_footsteps()?;
    /// println!("{} steps on {}", placed.steps.len(), s.terrain.kind());
    /// # Ok::<(), wrenchwalk_pattern::PatternError>(())
    /// ```
    pub fn from_file(path: impl AsRef<Path>) -> Result<Scenario, PatternError> {
        Self::from_source(&FileSystem, path)
    }

    /// As [`Scenario::from_file`], with every file read from `source`: the paths a scenario
    /// names resolve against its directory as on disk, and errors name them the same way.
    ///
    /// ```
    /// use wrenchwalk_pattern::Scenario;
    /// use wrenchwalk_terrain::InMemory;
    ///
    /// let files = InMemory::new()
    ///     .with("walk/scenario.toml", "terrain = \"ground.toml\"\nfootsteps = \"plan.toml\"\n\
    ///         [robot]\nurdf = \"../robots/r.urdf\"\nleft_sole = \"l_sole\"\nright_sole = \"r_sole\"\n\
    ///         [gait]\ncom_height = 0.7\n")
    ///     .with("walk/ground.toml", "[flat]\n")
    ///     .with("walk/plan.toml", "max_step_length = 0.4\n[start]\n\
    ///         left = { x = 0.0, y = 0.1, yaw_deg = 0.0 }\nright = { x = 0.0, y = -0.1, yaw_deg = 0.0 }\n")
    ///     .with("robots/r.urdf", "<robot name=\"r\"/>");
    /// let s = Scenario::from_source(&files, "walk/scenario.toml")?;
    /// assert_eq!(s.robot.urdf, std::path::Path::new("walk/../robots/r.urdf"));
    /// assert_eq!(s.robot.urdf_text, "<robot name=\"r\"/>");
    /// # Ok::<(), wrenchwalk_pattern::PatternError>(())
    /// ```
    pub fn from_source(
        source: &dyn FileSource,
        path: impl AsRef<Path>,
    ) -> Result<Scenario, PatternError> {
        let path = path.as_ref();
        let text = read_text(source, path)?;
        let name = path.display().to_string();
        let src = Src {
            toml: TomlText::new(&name, &text),
        };
        let raw: RawScenario = toml::from_str(&text).map_err(|e| src.toml.toml_error(&e))?;

        let r = raw.robot.into_inner();
        let urdf = src.existing(source, path, &r.urdf, "robot.urdf")?;
        let urdf_text = read_text(source, &urdf)?;
        let sole = |v: &Option<Spanned<f64>>, field: &str, default: f64| match v {
            Some(v) => src.bounded(v, field, MIN_SOLE_SIZE, MAX_SOLE_SIZE, "metres"),
            None => Ok(default),
        };
        let sole_length = sole(&r.sole_length, "robot.sole_length", DEFAULT_SOLE_LENGTH)?;
        let sole_width = sole(&r.sole_width, "robot.sole_width", DEFAULT_SOLE_WIDTH)?;
        let left_sole = sole_frame(&src, &r.left_sole, "robot.left_sole")?;
        let right_sole = sole_frame(&src, &r.right_sole, "robot.right_sole")?;
        if left_sole.link == right_sole.link {
            return Err(src.err(
                &r.right_sole.span(),
                "robot.right_sole",
                "must name another link than robot.left_sole",
            ));
        }
        let mut posture = Vec::with_capacity(r.posture.len());
        for (joint, value) in &r.posture {
            let field = format!("robot.posture.{joint}");
            let v = *value.get_ref();
            if !v.is_finite() {
                return Err(src.err(
                    &value.span(),
                    field,
                    format!("must be a finite joint value (rad or m), got {}", shown(v)),
                ));
            }
            let at = src.toml.error(&value.span(), "", "");
            posture.push(HeldJoint {
                joint: joint.clone(),
                value: v,
                line: at.line,
                column: at.column,
            });
        }
        let root_orientation = root_orientation(&src, &r.root_forward, &r.root_up)?;
        let robot = RobotSpec {
            urdf,
            urdf_text,
            root_link: r.root_link,
            left_sole,
            right_sole,
            root_orientation,
            sole_length,
            sole_width,
            posture,
        };

        let gait = gait(&src, raw.gait)?;

        let terrain_file = src.existing(source, path, &raw.terrain, "terrain")?;
        let terrain = Terrain::from_source(source, &terrain_file)?;
        let footsteps_file = src.existing(source, path, &raw.footsteps, "footsteps")?;
        let footsteps = FootstepPlan::from_source(source, &footsteps_file)?;
        Ok(Scenario {
            file: path.to_path_buf(),
            name: raw.name,
            robot,
            terrain_file,
            terrain,
            footsteps_file,
            footsteps,
            gait,
        })
    }

    /// The robot's sole as a contact rectangle.
    pub fn sole(&self) -> Result<FlatSole, PatternError> {
        Ok(FlatSole::new(
            self.robot.sole_length,
            self.robot.sole_width,
        )?)
    }

    /// The foothold checks this scenario asks for (its `max_slope`, the terrain crate's
    /// default tolerances).
    pub fn foothold_limits(&self) -> FootholdLimits {
        FootholdLimits {
            max_slope: self.gait.max_slope,
            ..FootholdLimits::default()
        }
    }

    /// Every foothold of the plan placed on the terrain (see [`FootstepPlan::place`]).
    pub fn place_footsteps(&self) -> Result<PlacedPlan, PatternError> {
        self.footsteps
            .place(&self.terrain, &self.sole()?, &self.foothold_limits())
    }
}

const SOLE_SHAPE: &str = "must be a link name (\"l_sole\") or a table { link = \"l_ankle\", \
     xyz = [x, y, z], rpy = [roll, pitch, yaw] } (xyz in metres, rpy in radians, both in the \
     link's frame and optional)";

/// A sole field: a link name, or a link with the sole frame's pose in it.
fn sole_frame(
    src: &Src<'_>,
    v: &Spanned<toml::Value>,
    field: &str,
) -> Result<SoleFrame, PatternError> {
    let span = v.span();
    let err = |sub: &str, message: String| src.err(&span, format!("{field}{sub}"), message);
    let link_name = |name: &str, sub: &str| {
        if name.trim().is_empty() {
            Err(err(sub, "must name a link".into()))
        } else {
            Ok(name.to_owned())
        }
    };
    match v.get_ref() {
        toml::Value::String(name) => Ok(SoleFrame::link(link_name(name, "")?)),
        toml::Value::Table(t) => {
            if let Some(k) = t
                .keys()
                .find(|k| !["link", "xyz", "rpy"].contains(&k.as_str()))
            {
                return Err(err(
                    &format!(".{k}"),
                    format!("unknown field `{k}`, expected one of `link`, `xyz`, `rpy`"),
                ));
            }
            let link = match t.get("link") {
                Some(toml::Value::String(name)) => link_name(name, ".link")?,
                Some(other) => {
                    return Err(err(
                        ".link",
                        format!("must be a link name (a string), got {other}"),
                    ));
                }
                None => return Err(err(".link", "missing: name the link the sole is on".into())),
            };
            let triple = |key: &str, bound: f64, unit: &str| -> Result<[f64; 3], PatternError> {
                let Some(value) = t.get(key) else {
                    return Ok([0.0; 3]);
                };
                let sub = format!(".{key}");
                let numbers = value.as_array().and_then(|a| {
                    a.iter()
                        .map(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)))
                        .collect::<Option<Vec<f64>>>()
                });
                match numbers.as_deref() {
                    Some(&[a, b, c])
                        if [a, b, c].iter().all(|x| x.is_finite() && x.abs() <= bound) =>
                    {
                        Ok([a, b, c])
                    }
                    _ => Err(err(
                        &sub,
                        format!(
                            "must be three numbers ({unit}), each within ±{bound:.4}, got {value}"
                        ),
                    )),
                }
            };
            let xyz = triple("xyz", MAX_SOLE_OFFSET, "metres")?;
            let rpy = triple("rpy", MAX_SOLE_RPY, "radians, URDF roll-pitch-yaw")?;
            Ok(SoleFrame::with_offset(
                link,
                Isometry3::from_parts(
                    Translation3::new(xyz[0], xyz[1], xyz[2]),
                    UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
                ),
            ))
        }
        other => Err(err("", format!("{SOLE_SHAPE}, got {other}"))),
    }
}

/// One of `root_forward`, `root_up`: a named axis (`"+x"`, `"-y"`, `"z"`, ...) or three
/// numbers, in the root link's frame; returned as a unit vector.
fn root_axis(
    src: &Src<'_>,
    v: &Spanned<toml::Value>,
    field: &str,
) -> Result<Vector3<f64>, PatternError> {
    let bad = |got: &toml::Value| {
        src.err(
            &v.span(),
            field,
            format!(
                "must be an axis of the root link's frame, \"+x\", \"-x\", \"+y\", \"-y\", \
                 \"+z\" or \"-z\", or three numbers [x, y, z] (not all zero), got {got}"
            ),
        )
    };
    match v.get_ref() {
        toml::Value::String(s) => {
            let s = s.trim();
            let (sign, axis) = match s.strip_prefix('-') {
                Some(rest) => (-1.0, rest),
                None => (1.0, s.strip_prefix('+').unwrap_or(s)),
            };
            let unit = match axis {
                "x" | "X" => Vector3::x(),
                "y" | "Y" => Vector3::y(),
                "z" | "Z" => Vector3::z(),
                _ => return Err(bad(v.get_ref())),
            };
            Ok(sign * unit)
        }
        toml::Value::Array(a) => {
            let n: Option<Vec<f64>> = a
                .iter()
                .map(|x| x.as_float().or_else(|| x.as_integer().map(|i| i as f64)))
                .collect();
            match n.as_deref() {
                Some(&[x, y, z]) if [x, y, z].iter().all(|c| c.is_finite() && c.abs() <= 1e6) => {
                    let u = Vector3::new(x, y, z);
                    if u.norm() > 1e-9 {
                        Ok(u.normalize())
                    } else {
                        Err(bad(v.get_ref()))
                    }
                }
                _ => Err(bad(v.get_ref())),
            }
        }
        other => Err(bad(other)),
    }
}

/// The root link's orientation in the upright robot's frame (forward x, left y, up z) from
/// `root_forward` (default `+x`) and `root_up` (default `+z`).
fn root_orientation(
    src: &Src<'_>,
    forward: &Option<Spanned<toml::Value>>,
    up: &Option<Spanned<toml::Value>>,
) -> Result<UnitQuaternion<f64>, PatternError> {
    if forward.is_none() && up.is_none() {
        return Ok(UnitQuaternion::identity());
    }
    let f = match forward {
        Some(v) => root_axis(src, v, "robot.root_forward")?,
        None => Vector3::x(),
    };
    let u = match up {
        Some(v) => root_axis(src, v, "robot.root_up")?,
        None => Vector3::z(),
    };
    let off = (90.0 - f.angle(&u).to_degrees()).abs();
    if off > ROOT_AXES_TOLERANCE_DEG {
        let (field, span) = match (forward, up) {
            (Some(v), _) => ("robot.root_forward", v.span()),
            (None, Some(v)) => ("robot.root_up", v.span()),
            (None, None) => unreachable!("one of the two is given"),
        };
        return Err(src.err(
            &span,
            field,
            format!(
                "root_forward [{:.3}, {:.3}, {:.3}] and root_up [{:.3}, {:.3}, {:.3}] are {:.1}° \
                 apart: the robot's forward and up axes must be perpendicular (within {}°)",
                f.x,
                f.y,
                f.z,
                u.x,
                u.y,
                u.z,
                f.angle(&u).to_degrees(),
                ROOT_AXES_TOLERANCE_DEG
            ),
        ));
    }
    let f = (f - u * f.dot(&u)).normalize();
    let l = u.cross(&f);
    let rows = Matrix3::from_rows(&[f.transpose(), l.transpose(), u.transpose()]);
    Ok(UnitQuaternion::from_rotation_matrix(
        &Rotation3::from_matrix_unchecked(rows),
    ))
}

fn gait(src: &Src<'_>, g: Spanned<RawGait>) -> Result<Gait, PatternError> {
    let span = g.span();
    let g = g.into_inner();
    let height = |h: &Spanned<f64>, field: &str| {
        src.bounded(h, field, 0.0, MAX_COM_HEIGHT, "a CoM height in metres")
    };
    let com_height = match (&g.com_height, &g.com_height_above_feet) {
        (Some(h), None) => ComHeight::Constant(height(h, "gait.com_height")?),
        (None, Some(h)) => ComHeight::AboveFeet(height(h, "gait.com_height_above_feet")?),
        (Some(_), Some(b)) => {
            return Err(src.err(
                &b.span(),
                "gait.com_height_above_feet",
                "give either com_height or com_height_above_feet, not both",
            ));
        }
        (None, None) => {
            return Err(src.err(
                &span,
                "gait.com_height",
                "missing: give com_height (constant) or com_height_above_feet",
            ));
        }
    };
    let or = |v: &Option<Spanned<f64>>,
              field: &str,
              (lo, hi): (f64, f64),
              what: &str,
              default: f64|
     -> Result<f64, PatternError> {
        v.as_ref()
            .map_or(Ok(default), |v| src.bounded(v, field, lo, hi, what))
    };
    let k = match &g.k {
        Some(v) if *v.get_ref() < MIN_K && *v.get_ref() >= 0.0 => {
            return Err(src.err(
                &v.span(),
                "gait.k",
                format!(
                    "must lie in [{MIN_K}, 1], got {}: k = 0 takes the least acceleration λmin, so the CoM never moves",
                    v.get_ref()
                ),
            ));
        }
        _ => src.within(
            &g.k,
            MIN_K..=1.0,
            "gait.k",
            &format!("must lie in [{MIN_K}, 1]"),
            DEFAULT_K,
        )?,
    };
    let directions = src.within(
        &g.directions,
        MIN_DIRECTIONS..=MAX_DIRECTIONS,
        "gait.directions",
        &format!("must be an integer from {MIN_DIRECTIONS} to {MAX_DIRECTIONS}"),
        DEFAULT_DIRECTIONS as i64,
    )? as usize;
    let max_slope_deg = or(
        &g.max_slope_deg,
        "gait.max_slope_deg",
        (0.0, MAX_SLOPE_DEG),
        "degrees",
        DEFAULT_MAX_SLOPE_DEG,
    )?;
    let time_step = or(
        &g.time_step,
        "gait.time_step",
        (MIN_TIME_STEP, MAX_TIME_STEP),
        "seconds per sample",
        DEFAULT_TIME_STEP,
    )?;
    let swing_duration = or(
        &g.swing_duration,
        "gait.swing_duration",
        (MIN_SWING_SAMPLES * MIN_TIME_STEP, MAX_SWING_DURATION),
        "seconds per swing",
        DEFAULT_SWING_DURATION,
    )?;
    if swing_duration < MIN_SWING_SAMPLES * time_step {
        let (at, field) = match (&g.time_step, &g.swing_duration) {
            (Some(t), _) => (t.span(), "gait.time_step"),
            (None, Some(d)) => (d.span(), "gait.swing_duration"),
            (None, None) => (span.clone(), "gait.time_step"),
        };
        return Err(src.err(
            &at,
            field,
            format!(
                "time_step = {time_step} s leaves a swing of {swing_duration} s fewer than {MIN_SWING_SAMPLES} samples: \
                 make time_step at most swing_duration / {MIN_SWING_SAMPLES}"
            ),
        ));
    }
    Ok(Gait {
        com_height,
        k,
        time_step,
        directions,
        friction: or(
            &g.friction,
            "gait.friction",
            (MIN_FRICTION, MAX_FRICTION),
            "a friction coefficient; below it the feet bear almost no horizontal force",
            DEFAULT_FRICTION,
        )?,
        swing_height: or(
            &g.swing_height,
            "gait.swing_height",
            (0.0, MAX_SWING_HEIGHT),
            "metres above the footholds",
            DEFAULT_SWING_HEIGHT,
        )?,
        swing_duration,
        landing_height: or(
            &g.landing_height,
            "gait.landing_height",
            (0.0, MAX_LANDING_HEIGHT),
            "metres above the foothold where the slow set-down starts",
            DEFAULT_LANDING_HEIGHT,
        )?,
        landing_speed: or(
            &g.landing_speed,
            "gait.landing_speed",
            (MIN_LANDING_SPEED, MAX_LANDING_SPEED),
            "metres per second at most while setting down",
            DEFAULT_LANDING_SPEED,
        )?,
        max_jerk: match &g.max_jerk {
            Some(v) if *v.get_ref() == f64::INFINITY => f64::INFINITY,
            v => or(
                v,
                "gait.max_jerk",
                (MIN_MAX_JERK, MAX_MAX_JERK),
                "m/s³, the CoM acceleration's largest change per second; `inf` for none",
                DEFAULT_MAX_JERK,
            )?,
        },
        max_slope: max_slope_deg.to_radians(),
        torque_limits: g.torque_limits.unwrap_or(true),
    })
}
