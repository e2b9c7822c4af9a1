//! The default projector: native first, Clarabel when the native answer cannot be trusted.

use wrenchwalk_cone::{Wrench, WrenchCone};

#[cfg(feature = "clarabel")]
use crate::clarabel_projector::ClarabelProjector;
use crate::error::DistanceError;
use crate::projection::{ConeProjector, Projected, membership_via_projection};
use crate::warm::WarmStart;
use crate::zheng_chew::ZhengChew;

/// Answers with [`ZhengChew`]; hands the query to Clarabel when the native iteration does not
/// converge within its cap or its Moreau certificate does not check (a warm-started query is
/// first retried cold). [`Projection::solver`](crate::Projection::solver)
/// says which one answered. Without the `clarabel` feature it is the native solver alone.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AutoProjector {
    /// The first solver asked.
    pub native: ZhengChew,
    /// The fallback.
    #[cfg(feature = "clarabel")]
    pub clarabel: ClarabelProjector,
}

impl AutoProjector {
    fn fallback(&self, cone: &WrenchCone, point: &Wrench, native: Projected) -> Projected {
        match native {
            Ok(p) if p.certify(cone, point).holds(self.native.tolerance()) => Ok(p),
            // Input errors are not the solver's fault: Clarabel would reject them too.
            Err(e @ (DistanceError::Cone(_) | DistanceError::NonFinite { .. })) => Err(e),
            #[cfg(feature = "clarabel")]
            _ => self.clarabel.project(cone, point),
            #[cfg(not(feature = "clarabel"))]
            other => other,
        }
    }
}

impl ConeProjector for AutoProjector {
    fn project(&self, cone: &WrenchCone, point: &Wrench) -> Projected {
        self.fallback(cone, point, self.native.project(cone, point))
    }

    /// A warm start that misleads the native iteration (a rare stale active set: 2 of the
    /// ~110 000 queries of a torque-limited slope walk) is dropped and the query retried cold
    /// before Clarabel is asked.
    fn project_warm(&self, cone: &WrenchCone, point: &Wrench, warm: &mut WarmStart) -> Projected {
        match self.native.project_warm(cone, point, warm) {
            Ok(p) if p.certify(cone, point).holds(self.native.tolerance()) => Ok(p),
            Err(e @ (DistanceError::Cone(_) | DistanceError::NonFinite { .. })) => Err(e),
            _ => {
                warm.clear();
                self.fallback(cone, point, self.native.project(cone, point))
            }
        }
    }

    /// The native solver's resolution: a Clarabel answer is rare, and is checked against its
    /// own tolerance by whoever reads [`Projection::tolerance`](crate::Projection::tolerance).
    fn resolution(&self) -> f64 {
        self.native.resolution()
    }

    /// The weaker of the two guarantees; each [`Projection`](crate::Projection) states its own.
    fn tolerance(&self) -> f64 {
        #[cfg(feature = "clarabel")]
        return self.clarabel.tolerance();
        #[cfg(not(feature = "clarabel"))]
        self.native.tolerance()
    }
}

membership_via_projection!(AutoProjector);
