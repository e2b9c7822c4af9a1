//! The one error type of this crate.

use thiserror::Error;
use wrenchwalk_cone::ConeError;
use wrenchwalk_distance::DistanceError;
use wrenchwalk_kinematics::KinematicsError;
use wrenchwalk_terrain::{FileError, ReadError, TerrainError};

/// Everything that can go wrong while loading a scenario or generating a pattern.
#[derive(Debug, Clone, Error)]
#[non_exhaustive]
pub enum PatternError {
    /// A scenario or footstep-plan file is malformed: names the file (resolved against the
    /// scenario's directory), the field and the line.
    #[error(transparent)]
    File(#[from] FileError),
    /// A file could not be opened or read.
    #[error(transparent)]
    Io(#[from] ReadError),
    /// A step of a footstep plan breaks the plan's rules (step length, alternation, ending).
    #[error("{file}:{line}: {step}: {message}")]
    Footstep {
        /// The footstep-plan file.
        file: String,
        /// 1-based line of the step's table.
        line: usize,
        /// The step (e.g. `step 4 (right foot)`).
        step: String,
        /// What is wrong.
        message: String,
    },
    /// The terrain refused something (a terrain file, or a foothold: its message names the
    /// footstep-plan file, line and step).
    #[error(transparent)]
    Terrain(#[from] TerrainError),
    /// A contact or cone could not be built.
    #[error(transparent)]
    Cone(#[from] ConeError),
    /// A projection or ray interval failed (a solver did not converge, say).
    #[error(transparent)]
    Distance(#[from] DistanceError),
    /// The robot model or its inverse kinematics refused (a foothold out of the leg's reach,
    /// a joint past its limit: the message names the leg and the joint).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// The robot a scenario names cannot walk it: the URDF (or a link the scenario names in
    /// it) is refused. Names the scenario file, its field, the URDF file and why.
    #[error("{scenario}: {field} ({urdf}): {source}{hint}")]
    Robot {
        /// The scenario file.
        scenario: String,
        /// The scenario's field (`robot.urdf`, `robot.left_sole`, ...).
        field: &'static str,
        /// The URDF file.
        urdf: String,
        /// What the kinematics refused (boxed: the variant stays small).
        #[source]
        source: Box<KinematicsError>,
        /// The likely cause, as a sentence after a `: ` (or empty).
        hint: String,
    },
    /// A scenario field that the scenario's own files contradict (a link the URDF does not
    /// have, a CoM height the legs cannot reach): names the file, the field and why.
    #[error("{file}: {field}: {message}")]
    Scenario {
        /// The scenario file.
        file: String,
        /// The field.
        field: &'static str,
        /// What is wrong, and the likely cause.
        message: String,
    },
    /// A leg could not reach at one part of the walk: names the step, keeps the kinematics'
    /// refusal, and says which scenario field likely causes it.
    #[error("{step}: {source}: {hint}")]
    Reach {
        /// The step, as in [`PatternError::AtStep`].
        step: String,
        /// The leg's refusal (boxed: the variant stays small).
        #[source]
        source: Box<KinematicsError>,
        /// The likely cause, and what to change.
        hint: String,
    },
    /// A generator parameter is out of range.
    #[error("{name}: {message}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The motion asked for cannot be made stable.
    #[error("{message}")]
    Infeasible {
        /// Why.
        message: String,
    },
    /// A joint of the robot cannot be kept within its URDF velocity limit, however much the
    /// phase is slowed down (the motion it asks of the joint jumps, or would take longer than
    /// the generator allows): names the joint, the speed and the limit, and what to change.
    #[error(
        "joint `{joint}` would move at {rate:.3}/s, beyond its URDF velocity limit {limit}/s: {message}"
    )]
    JointSpeed {
        /// The joint.
        joint: String,
        /// The speed the motion needs, rad/s (or m/s).
        rate: f64,
        /// The URDF limit.
        limit: f64,
        /// Why slowing down does not help, and what to change.
        message: String,
    },
    /// A joint's torque beyond its URDF effort limit that slowing the motion down does not
    /// bring within it (the posture alone needs too much, or the slowest motion the
    /// generator tries still does): names the joint, the torque needed and the limit, and what
    /// to change.
    #[error(
        "joint `{joint}` would need {torque:.1} N·m, beyond its URDF effort limit {limit} N·m: {message}"
    )]
    JointTorque {
        /// The joint.
        joint: String,
        /// The torque the motion needs, N·m (N for a prismatic joint), signed.
        torque: f64,
        /// The URDF effort limit.
        limit: f64,
        /// Why slowing down does not help, and what to change.
        message: String,
    },
    /// A failure in one phase of the walk (the squat, a transfer, a swing, the end): the
    /// phase and the time of the sample that failed (the phase's start where no sample is
    /// to blame), around the failure.
    #[error("{phase} at t = {t:.3} s: {source}")]
    InPhase {
        /// The phase's name, as in pattern files.
        phase: &'static str,
        /// The time, s.
        t: f64,
        /// What went wrong.
        #[source]
        source: Box<PatternError>,
    },
    /// A failure while generating one part of the walk: names the step (file, line, foot) and
    /// keeps the failure.
    #[error("{step}: {source}")]
    AtStep {
        /// The step, e.g. `plan.toml:12: step 3 (left foot at …)`, or `start (squat)`.
        step: String,
        /// What went wrong.
        #[source]
        source: Box<PatternError>,
    },
}

impl PatternError {
    /// `source` as the failure of `step`; a leg out of reach or past a joint limit also gets
    /// `hint(phase)`, the likely cause and what to change, for the phase it failed in (`None`
    /// when the failure names no phase).
    pub(crate) fn at_step_hinted(
        step: impl Into<String>,
        source: PatternError,
        hint: impl Fn(Option<&str>) -> String,
    ) -> Self {
        let step = step.into();
        let reach = |step: String, source: PatternError, phase: Option<&str>| match source {
            PatternError::Kinematics(
                e @ (KinematicsError::OutOfReach { .. } | KinematicsError::JointLimit { .. }),
            ) => Ok(PatternError::Reach {
                step,
                source: Box::new(e),
                hint: hint(phase),
            }),
            other => Err(other),
        };
        match source {
            PatternError::InPhase { phase, t, source } => {
                match reach(
                    format!("{step}: {phase} at t = {t:.3} s"),
                    *source,
                    Some(phase),
                ) {
                    Ok(e) => e,
                    Err(other) => Self::at_step(
                        step,
                        PatternError::InPhase {
                            phase,
                            t,
                            source: Box::new(other),
                        },
                    ),
                }
            }
            other => match reach(step.clone(), other, None) {
                Ok(e) => e,
                Err(other) => Self::at_step(step, other),
            },
        }
    }

    /// `self`, as a failure of `phase` at time `t`; an error that already names its phase
    /// is left as it is.
    pub(crate) fn in_phase(self, phase: &'static str, t: f64) -> Self {
        match self {
            e @ PatternError::InPhase { .. } => e,
            other => PatternError::InPhase {
                phase,
                t,
                source: Box::new(other),
            },
        }
    }

    /// `source`, as the failure of `step` (see [`PatternError::AtStep`]).
    pub fn at_step(step: impl Into<String>, source: PatternError) -> Self {
        PatternError::AtStep {
            step: step.into(),
            source: Box::new(source),
        }
    }
}

#[cfg(test)]
mod tests {
    use std::error::Error as _;

    use super::*;

    #[test]
    fn a_step_error_keeps_its_cause_and_reads_as_before() {
        let cause = PatternError::Infeasible {
            message: "no stable CoM".into(),
        };
        let e = PatternError::at_step("plan.toml:12: step 3 (left foot)", cause.clone());
        // What `AtStep { step, message: cause.to_string() }` printed.
        assert_eq!(
            e.to_string(),
            format!("plan.toml:12: step 3 (left foot): {cause}")
        );
        assert_eq!(e.source().map(|s| s.to_string()), Some(cause.to_string()));
    }

    #[test]
    fn a_read_error_keeps_the_io_error() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "gone");
        let e = PatternError::from(ReadError::new("s.toml".as_ref(), io));
        assert_eq!(e.to_string(), "s.toml: gone");
        assert_eq!(e.source().map(|s| s.to_string()), Some("gone".into()));
    }
}
