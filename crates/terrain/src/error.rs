//! The one error type of this crate.

use thiserror::Error;
use wrenchwalk_cone::ConeError;

use crate::source::{FileError, ReadError};

/// Everything that can go wrong when building a terrain, reading a terrain file, or placing a
/// foot on a terrain.
///
/// Foothold errors name the foothold (`foothold`, e.g. `step 3 (left foot at x = 1.200 m,
/// y = 0.100 m, yaw = 0.0°)`) and the point of the sole that failed, so that a user can find the
/// offending line of a footstep plan.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum TerrainError {
    /// A parameter of a terrain or query is out of range or not finite.
    #[error("invalid {what}: {reason}")]
    InvalidParameter {
        /// Which parameter (e.g. `slope piece 2 length`).
        what: String,
        /// Why it is invalid.
        reason: String,
    },
    /// parry refused to build a triangle mesh that passed our own checks (its topology tests
    /// are stricter): keeps parry's error as the cause.
    #[error("invalid {what}: parry rejected its triangles ({source})")]
    MeshRejected {
        /// Which terrain (e.g. `mesh`, `height field`).
        what: String,
        /// parry's reason.
        #[source]
        source: parry3d_f64::shape::TriMeshBuilderError,
    },
    /// A terrain, mesh or height-field file is malformed: names the file, the field and the
    /// line.
    #[error(transparent)]
    File(#[from] FileError),
    /// A file could not be opened or read at all.
    #[error(transparent)]
    Io(#[from] ReadError),
    /// Part of the sole has no support under it: the terrain there is lower than the sole
    /// plane (or absent), so the foot would overhang an edge.
    #[error(
        "{foothold}: overhangs at the sole's {point}: {}",
        if drop.is_finite() { format!("the terrain there is {drop:.4} m below the sole") } else { "there is no terrain under it".to_string() }
    )]
    Overhang {
        /// The foothold that was rejected.
        foothold: String,
        /// Which point of the sole (e.g. `front-left corner`).
        point: String,
        /// How far below the sole plane the terrain is at that point, metres (infinite if no
        /// terrain at all).
        drop: f64,
    },
    /// The sole would rest on more than one surface: part of it meets a surface that is not the
    /// plane under the sole's centre (across a crease, or against a rising edge).
    #[error(
        "{foothold}: straddles an edge at the sole's {point}: the surface there is {rise:+.4} m off the sole plane and inclined {angle_deg:.2}° to it"
    )]
    Straddle {
        /// The foothold that was rejected.
        foothold: String,
        /// Which point of the sole.
        point: String,
        /// Height of the terrain above (+) or below (−) the sole plane at that point, metres.
        rise: f64,
        /// Angle between the surface there and the sole plane, degrees.
        angle_deg: f64,
    },
    /// The surface under the foothold is steeper than the stated limit.
    #[error(
        "{foothold}: the surface is inclined {slope_deg:.2}°, steeper than the limit {limit_deg:.2}°"
    )]
    TooSteep {
        /// The foothold that was rejected.
        foothold: String,
        /// Inclination of the surface, degrees.
        slope_deg: f64,
        /// The limit, degrees.
        limit_deg: f64,
    },
    /// A geometric query parry does not support for these shapes.
    #[error("unsupported query: {what}")]
    Unsupported {
        /// The query and shapes.
        what: String,
    },
    /// Building the contacts failed (e.g. a friction coefficient that is not positive).
    #[error("contact: {source}")]
    Cone {
        /// The cone crate's error.
        #[from]
        source: ConeError,
    },
}

/// Shorthand for an [`TerrainError::InvalidParameter`].
pub(crate) fn invalid(what: impl Into<String>, reason: impl Into<String>) -> TerrainError {
    TerrainError::InvalidParameter {
        what: what.into(),
        reason: reason.into(),
    }
}

/// Checks that a value is finite, naming it otherwise.
pub(crate) fn finite(value: f64, what: impl Into<String>) -> Result<f64, TerrainError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(invalid(what, format!("must be finite, got {value}")))
    }
}

/// Checks that a value is finite and strictly positive.
pub(crate) fn positive(value: f64, what: impl Into<String>) -> Result<f64, TerrainError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(invalid(
            what,
            format!("must be positive and finite, got {value}"),
        ))
    }
}
