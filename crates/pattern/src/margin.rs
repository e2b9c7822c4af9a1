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
