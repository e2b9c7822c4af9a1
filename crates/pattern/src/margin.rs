//! The stability margin reported per phase.
//!
//! For a demand `w ∈ W_c` (moments about the support's centroid), the margin along an axis
//! `e` is how much more wrench along `e` the contacts could still absorb: `λmax` of the ray
//! `w + λ e`. The margin of a sample is the smallest over the six force axes (in N) and,
//! separately, over the six moment axes (in N·m); negative when `w` is outside `W_c` (then it
//! is minus the distance needed along the best axis... reported as `−distance`).

use wrenchwalk_cone::{Wrench, WrenchCone};
use wrenchwalk_distance::{ConeProjector, RayInterval, ray_interval};

use crate::error::PatternError;

/// The margins of one demand: (force axes, N; moment axes, N·m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Margin {
    /// Smallest extra force along ±x, ±y, ±z the contacts could still absorb, N.
    pub force: f64,
    /// Smallest extra moment about ±x, ±y, ±z (through the reference point), N·m.
    pub moment: f64,
}

impl Margin {
    /// The smaller of the two, for a single figure (mixed units).
    pub fn min(&self) -> f64 {
        self.force.min(self.moment)
    }
}

/// Whether `demand` has at least `floor` of margin along every axis (`floor > 0`): `demand`
/// and each of the twelve `demand ± floor·e` lie in `cone`. Equivalent to
/// `margin(..).min() ≥ floor` up to the projector's tolerance (on a convex cone the ray from
/// a point inside stays inside up to its exit), at thirteen membership tests instead of twelve
/// ray walks: the cheap way to ask whether a sample lowers a running minimum.
pub fn has_margin<P: ConeProjector + ?Sized>(
    projector: &P,
    cone: &WrenchCone,
    demand: &Wrench,
    floor: f64,
) -> Result<bool, PatternError> {
    if !projector.contains(cone, demand)? {
        return Ok(false);
    }
    for axis in 0..6 {
        for sign in [1.0, -1.0] {
            let mut probe = *demand;
            probe[axis] += sign * floor;
            if !projector.contains(cone, &probe)? {
                return Ok(false);
            }
        }
    }
    Ok(true)
}

/// The margin of `demand` (moment about `cone.reference()`) in `cone`.
pub fn margin<P: ConeProjector + ?Sized>(
    projector: &P,
    cone: &WrenchCone,
    demand: &Wrench,
) -> Result<Margin, PatternError> {
    let p = projector.project(cone, demand)?;
    if !p.is_inside(demand) {
        return Ok(Margin {
            force: -p.distance,
            moment: -p.distance,
        });
    }
    let mut out = [f64::INFINITY; 2];
    for axis in 0..6 {
        for sign in [1.0, -1.0] {
            let mut e = Wrench::zeros();
            e[axis] = sign;
            let room = match ray_interval(projector, cone, demand, &e)? {
                RayInterval::Bounded { max, .. } => max,
                RayInterval::Unbounded { .. } => f64::INFINITY,
                RayInterval::Empty { .. } => 0.0,
            };
            let slot = &mut out[axis / 3];
            *slot = slot.min(room);
        }
    }
    Ok(Margin {
        force: out[0],
        moment: out[1],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Vector3};
    use proptest::prelude::*;
    use wrenchwalk_cone::{FlatSole, FrictionModel, static_demand};
    use wrenchwalk_distance::ZhengChew;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// `has_margin` answers `margin ≥ floor` without walking the rays: true just below the
        /// walked margin, false just above it.
        #[test]
        fn has_margin_brackets_the_walked_margin(
            x in -0.12f64..0.12,
            y in -0.05f64..0.05,
            tilt in -0.3f64..0.3,
        ) {
            let pose = Isometry3::new(Vector3::zeros(), Vector3::new(tilt, 0.0, 0.0));
            let contacts = FlatSole::new(0.31, 0.14).unwrap().contacts(&pose, 0.5).unwrap();
            let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap();
            let demand = static_demand(75.0, &Vector3::new(x, y, 0.8), &cone.reference()).unwrap();
            let p = ZhengChew::default();
            let m = margin(&p, &cone, &demand).unwrap().min();
            prop_assume!(m > 1e-3);
            prop_assert!(has_margin(&p, &cone, &demand, m * (1.0 - 1e-4)).unwrap());
            prop_assert!(!has_margin(&p, &cone, &demand, m * (1.0 + 1e-4)).unwrap());
        }
    }
}
