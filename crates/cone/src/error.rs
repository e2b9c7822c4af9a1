//! The one error type of this crate.

use thiserror::Error;

/// Everything that can be wrong with the input to a cone computation.
///
/// Library code returns these instead of panicking on anything a user can supply.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ConeError {
    /// A value that must be finite was NaN or infinite.
    #[error("{what} must be finite (got NaN or infinity)")]
    NonFinite {
        /// Which quantity was not finite.
        what: &'static str,
    },
    /// A contact normal of zero length (or too short to normalise).
    #[error("contact normal has zero length")]
    ZeroNormal,
    /// A friction coefficient that is not strictly positive and finite.
    #[error("friction coefficient must be positive and finite, got {value}")]
    InvalidFriction {
        /// The offending coefficient.
        value: f64,
    },
    /// A friction coefficient above [`MAX_FRICTION`](crate::MAX_FRICTION).
    #[error(
        "friction coefficient {value:e} is above the bound {max:e}: a cone that wide is a \
         half-space to round-off (its generators cancel), so answers about it would be wrong"
    )]
    FrictionAboveBound {
        /// The offending coefficient.
        value: f64,
        /// The bound.
        max: f64,
    },
    /// A wrench cone needs at least one contact.
    #[error("a wrench cone needs at least one contact")]
    NoContacts,
    /// A linearised friction pyramid needs at least three edges.
    #[error("a friction pyramid needs at least 3 edges, got {edges}")]
    InvalidPyramid {
        /// The requested edge count.
        edges: usize,
    },
    /// A mass that is not strictly positive and finite.
    #[error("mass must be positive and finite, got {value}")]
    InvalidMass {
        /// The offending mass.
        value: f64,
    },
    /// A sole with a non-positive or non-finite side.
    #[error("sole sides must be positive and finite, got {length} x {width}")]
    InvalidSole {
        /// Length along the sole's x axis.
        length: f64,
        /// Width along the sole's y axis.
        width: f64,
    },
    /// A list of per-contact forces whose length does not match the contacts.
    #[error("expected {expected} contact forces, got {got}")]
    ForceCount {
        /// Number of contacts in the cone.
        expected: usize,
        /// Number of forces supplied.
        got: usize,
    },
    /// A tolerance that is negative or not finite.
    #[error("tolerance must be non-negative and finite, got {value}")]
    InvalidTolerance {
        /// The offending tolerance.
        value: f64,
    },
}

/// Checks that every component of a vector is finite.
pub(crate) fn ensure_finite<const N: usize>(
    v: &nalgebra::SVector<f64, N>,
    what: &'static str,
) -> Result<(), ConeError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(ConeError::NonFinite { what })
    }
}
