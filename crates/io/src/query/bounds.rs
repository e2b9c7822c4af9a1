//! The bounds on every number and count a query accepts, each with its reason. Beyond a bound
//! the query is refused with an error naming the field, before any computation: the answers
//! are then finite and as accurate as the solvers promise for everything accepted.

use super::cone::{ConeQuery, ContactIn};
use super::domain::DomainQuery;
use crate::error::IoError;

impl ContactIn {
    /// Most contacts in one query. Every native iteration scores every contact and Clarabel's
    /// program has three columns per contact; a thousand (more than any robot touches at once)
    /// keep a query well under a second.
    pub const MAX_COUNT: usize = 1024;

    /// Largest coordinate of a contact position or of the `reference`, metres: ten thousand
    /// kilometres. Moments about the reference are up to this times the forces, and moving
    /// them to the contacts' centroid cancels all but the force's size: at 1e7 m that costs
    /// `1e7 · 2.2e-16 = 2.2e-9` relative, the order of the native solver's 1e-9 certificate;
    /// farther out, membership near the boundary would be decided by round-off.
    pub const MAX_COORDINATE: f64 = 1e7;
}

impl ConeQuery {
    /// Largest magnitude of a wrench component (`point`, `origin`, `direction`), N or N·m: a
    /// billion times any legged robot's weight, at a lever of [`ContactIn::MAX_COORDINATE`].
    /// It keeps every product the solvers form (forces of ill-conditioned contact sets,
    /// `λ` of a short direction) far from `f64`'s range, so that no answer overflows.
    pub const MAX_COMPONENT: f64 = 1e15;

    /// Smallest largest-component of a ray `direction`, N or N·m: `λ` is in units of the
    /// direction, so a shorter one with an origin of [`ConeQuery::MAX_COMPONENT`] would put
    /// `λ` beyond 1e30, past anything meaningful.
    pub const MIN_DIRECTION: f64 = 1e-15;

    /// Farthest a contact of `cone nearest` may be from the `reference`, metres. The distance
    /// is measured about the reference, so moments there are up to this times the forces and
    /// the nearest point's conditioning grows with it: at 1e5 m and μ of some hundreds the
    /// native iteration stalls. Membership and rays do not depend on the reference and have
    /// no such bound.
    pub const MAX_LEVER: f64 = 1e4;
}

impl DomainQuery {
    /// Most ray directions of `domain`. Each is one ray interval (some tens of projections);
    /// 4096 rays answer in about a second and resolve a sole's boundary to well below a
    /// micrometre, beyond which more rays only cost time.
    pub const MAX_DIRECTIONS: usize = 4096;

    /// Fewest ray directions: three rays span the smallest polygon.
    pub const MIN_DIRECTIONS: usize = 3;

    /// Largest `mass`, kg. The domain does not depend on the mass; the bound keeps the weight's
    /// moments at [`ContactIn::MAX_COORDINATE`] far from `f64`'s range.
    pub const MAX_MASS: f64 = 1e6;
}

/// Checks that every value is finite and at most `max` in magnitude; `what` says why there is
/// a bound (the constant's name).
pub(crate) fn within(
    values: &[f64],
    max: f64,
    source: &str,
    field: &str,
    bound: &str,
) -> Result<(), IoError> {
    if values.iter().all(|v| v.is_finite()) {
        if values.iter().all(|v| v.abs() <= max) {
            return Ok(());
        }
        return Err(IoError::Invalid {
            file: source.into(),
            field: field.into(),
            message: format!("must be at most {max:e} in magnitude ({bound}, see docs/cones.md)"),
        });
    }
    Err(IoError::Invalid {
        file: source.into(),
        field: field.into(),
        message: "must be finite numbers".into(),
    })
}
