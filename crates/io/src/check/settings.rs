//! The audit's tolerances, their defaults and bounds, and the one place that refuses a
//! tolerance that is not a finite number in `[0, bound]`: a NaN compares false with every
//! error and so would pass everything, an infinite or negative one disables or breaks a test.

use crate::error::IoError;

/// Tolerances of the audit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AuditSettings {
    /// How far a sole point may be below the terrain, or a corner above it while in support, m.
    pub contact_tolerance: f64,
    /// How far a support sole's corners may move while in support, or between the last two
    /// samples at either end of the pattern, m.
    pub slip_tolerance: f64,
    /// How far a joint may pass its URDF limit, rad (or m).
    pub joint_limit_tolerance: f64,
    /// How far outside `W_c` (relative to the demand's norm) still counts as inside: the
    /// solver's accuracy.
    pub cone_tolerance: f64,
    /// How far the CoM and sole columns may be from the forward kinematics of the joint
    /// columns, and a support sole from its foothold, m.
    pub column_tolerance: f64,
    /// How far a time step may differ from the scenario's `gait.time_step`, relative to it.
    pub time_step_tolerance: f64,
    /// How far the velocity and acceleration columns may be from the trapezoidal rule over
    /// the position and velocity columns, relative to the largest step of the quantity (plus
    /// `column_tolerance` for positions).
    pub derivative_tolerance: f64,
    /// How fast the CoM may move at the first and last samples (m/s), and accelerate at the
    /// last (m/s²): a complete pattern starts and ends standing still.
    pub rest_tolerance: f64,
    /// How far a joint's `|τ|` may exceed its URDF effort limit, relative to the limit: the
    /// accuracy of inverse dynamics on differenced motion, far below any servo's margin.
    pub torque_tolerance: f64,
    /// How far the CoM jerk `|Δp̈|/Δt` may exceed its bound, relative to the bound (besides
    /// the acceleration columns' printed precision, see [`AuditSettings::documentation`]).
    pub jerk_tolerance: f64,
    /// The bound on the CoM jerk, m/s³, instead of the scenario's `gait.max_jerk`
    /// (`None`: the scenario's; `f64::INFINITY`: unbounded, only reported).
    pub max_jerk: Option<f64>,
    /// Whether to compute joint torques (inverse dynamics per sample, and the
    /// `joint_torque` failures): the costliest pass after the cone test. Off, the report has
    /// no torques and nothing fails for them.
    pub torques: bool,
}

impl Default for AuditSettings {
    fn default() -> Self {
        Self {
            contact_tolerance: 1e-4,
            slip_tolerance: 1e-4,
            joint_limit_tolerance: 1e-9,
            cone_tolerance: 1e-6,
            column_tolerance: 1e-6,
            time_step_tolerance: 1e-6,
            derivative_tolerance: 1e-6,
            rest_tolerance: 1e-6,
            torque_tolerance: 1e-6,
            jerk_tolerance: 1e-6,
            max_jerk: None,
            torques: true,
        }
    }
}

impl AuditSettings {
    /// The largest distance tolerance (contact, slip, columns), m: beyond a centimetre a sunken,
    /// hovering or sliding foot, or a CoM column off by a centimetre, would pass.
    pub const MAX_DISTANCE_TOLERANCE: f64 = 0.01;

    /// The largest joint-limit tolerance, rad (or m): a hundredth of a radian is half a degree.
    pub const MAX_JOINT_LIMIT_TOLERANCE: f64 = 0.01;

    /// The largest relative tolerance (cone membership, time step, derivative columns): a
    /// percent, far above any solver's or the CSV's error; beyond it the test means little.
    pub const MAX_RELATIVE_TOLERANCE: f64 = 0.01;

    /// The largest rest tolerance, m/s (m/s²): a centimetre per second is walking, not standing.
    pub const MAX_REST_TOLERANCE: f64 = 0.01;

    /// How far from 1 a quaternion's norm may be: written with Rust's `{}` of f64 a unit
    /// quaternion reads back to 1 ± 1e-15; 1e-6 still admits tools that print seven digits.
    pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

    /// Every tolerance by its field name, with its bound.
    fn fields(&self) -> [(&'static str, f64, f64); 10] {
        [
            (
                "contact_tolerance",
                self.contact_tolerance,
                Self::MAX_DISTANCE_TOLERANCE,
            ),
            (
                "slip_tolerance",
                self.slip_tolerance,
                Self::MAX_DISTANCE_TOLERANCE,
            ),
            (
                "joint_limit_tolerance",
                self.joint_limit_tolerance,
                Self::MAX_JOINT_LIMIT_TOLERANCE,
            ),
            (
                "cone_tolerance",
                self.cone_tolerance,
                Self::MAX_RELATIVE_TOLERANCE,
            ),
            (
                "column_tolerance",
                self.column_tolerance,
                Self::MAX_DISTANCE_TOLERANCE,
            ),
            (
                "time_step_tolerance",
                self.time_step_tolerance,
                Self::MAX_RELATIVE_TOLERANCE,
            ),
            (
                "derivative_tolerance",
                self.derivative_tolerance,
                Self::MAX_RELATIVE_TOLERANCE,
            ),
            (
                "rest_tolerance",
                self.rest_tolerance,
                Self::MAX_REST_TOLERANCE,
            ),
            (
                "torque_tolerance",
                self.torque_tolerance,
                Self::MAX_RELATIVE_TOLERANCE,
            ),
            (
                "jerk_tolerance",
                self.jerk_tolerance,
                Self::MAX_RELATIVE_TOLERANCE,
            ),
        ]
    }

    /// Refuses a tolerance that is not finite, negative or beyond its bound, naming it.
    pub fn validate(&self) -> Result<(), IoError> {
        for (name, value, bound) in self.fields() {
            in_bounds(value, bound).map_err(|message| IoError::Invalid {
                file: "audit settings".into(),
                field: name.into(),
                message,
            })?;
        }
        if let Some(bound) = self.max_jerk {
            jerk_bound(bound).map_err(|message| IoError::Invalid {
                file: "audit settings".into(),
                field: "max_jerk".into(),
                message,
            })?;
        }
        Ok(())
    }
}

/// `value` is a jerk bound: a positive number, m/s³, or infinity (unbounded); or why not.
fn jerk_bound(value: f64) -> Result<f64, String> {
    if value > 0.0 {
        Ok(value)
    } else {
        Err(format!(
            "{value} is not a positive number of m/s³ (inf: unbounded)"
        ))
    }
}

/// The `--max-jerk` option as typed: a positive number of m/s³ or `inf`, or an error naming
/// the option.
pub fn jerk_option(text: &str) -> Result<f64, IoError> {
    let invalid = |message: String| IoError::Invalid {
        file: "command line".into(),
        field: "--max-jerk".into(),
        message,
    };
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| invalid(format!("`{text}` is not a number")))?;
    jerk_bound(value).map_err(invalid)
}

/// `value` is a finite number in `[0, bound]`, or why not.
fn in_bounds(value: f64, bound: f64) -> Result<f64, String> {
    if !value.is_finite() {
        Err(format!("{value} is not a finite number"))
    } else if !(0.0..=bound).contains(&value) {
        Err(format!("{value} is not in [0, {bound}]"))
    } else {
        Ok(value)
    }
}

/// A tolerance option of `wrenchwalk check` as typed: a finite number in `[0, bound]`, or an
/// error naming the option.
pub fn tolerance_option(option: &str, text: &str, bound: f64) -> Result<f64, IoError> {
    let invalid = |message: String| IoError::Invalid {
        file: "command line".into(),
        field: option.into(),
        message,
    };
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| invalid(format!("`{text}` is not a number")))?;
    in_bounds(value, bound).map_err(invalid)
}
