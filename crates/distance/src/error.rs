//! The one error type of this crate.

use std::sync::Arc;

use thiserror::Error;
use wrenchwalk_cone::ConeError;

/// What can go wrong computing a projection or a ray interval.
#[derive(Debug, Clone, Error)]
#[non_exhaustive]
pub enum DistanceError {
    /// The cone or a wrench built from user input was invalid.
    #[error(transparent)]
    Cone(#[from] ConeError),
    /// A query point or direction had a NaN or infinite component.
    #[error("{what} must be finite (got NaN or infinity)")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// A query so large (or a ray's direction so short next to its origin) that its answer
    /// does not fit in an `f64`.
    #[error("{what} overflows f64: the input is beyond the range this query can answer")]
    Overflow {
        /// Which input or answer.
        what: &'static str,
    },
    /// A ray direction of zero length.
    #[error("ray direction must be non-zero")]
    ZeroDirection,
    /// The native solver hit its iteration cap before its certificate held.
    #[error(
        "native solver did not converge in {iterations} iterations (polar violation {violation:.3e})"
    )]
    NotConverged {
        /// Iterations performed.
        iterations: usize,
        /// The remaining violation of the polar test, scale-free.
        violation: f64,
    },
    /// Clarabel finished with a status other than `Solved`.
    #[error("Clarabel did not solve the problem: status {status}")]
    ClarabelStatus {
        /// Clarabel's status, as text.
        status: String,
    },
    /// Clarabel rejected the problem data.
    #[error("Clarabel rejected the problem: {source}")]
    ClarabelSetup {
        /// Clarabel's error (its type stays inside this crate).
        #[source]
        source: Arc<dyn std::error::Error + Send + Sync>,
    },
    /// The Clarabel backend was requested but the crate was built without the `clarabel`
    /// feature.
    #[error("the Clarabel backend is not compiled in (enable feature `clarabel`)")]
    ClarabelUnavailable,
    /// The ray-interval iteration of eq. (10)–(11) did not reach the boundary.
    #[error("ray interval iteration did not converge in {iterations} steps")]
    RayNotConverged {
        /// Steps performed.
        iterations: usize,
    },
}

pub(crate) fn ensure_finite(
    w: &wrenchwalk_cone::Wrench,
    what: &'static str,
) -> Result<(), DistanceError> {
    if w.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(DistanceError::NonFinite { what })
    }
}

#[cfg(test)]
mod tests {
    use std::error::Error as _;

    use super::*;

    #[test]
    fn a_setup_error_keeps_the_solvers_error_and_reads_as_before() {
        let cause = std::io::Error::other("bad data");
        let text = cause.to_string();
        let e = DistanceError::ClarabelSetup {
            source: Arc::new(cause),
        };
        // What `ClarabelSetup { message: e.to_string() }` printed.
        assert_eq!(
            e.to_string(),
            format!("Clarabel rejected the problem: {text}")
        );
        assert_eq!(e.source().map(|s| s.to_string()), Some(text));
    }
}
