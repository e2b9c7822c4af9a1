//! The room a wrench has inside a cone along the twelve axes of wrench space: how much more
//! force along ±x, ±y, ±z and moment about ±x, ±y, ±z the contacts could still absorb. For a
//! demand `w ∈ W_c` and a unit axis `e`, that room is `λmax` of the ray `w + λ e` (paper §7);
//! the walk generator reports it as its stability margin and the auditor checks it.

use wrenchwalk_cone::{Wrench, WrenchCone};

use crate::error::DistanceError;
use crate::projection::ConeProjector;
use crate::ray::ray_interval;

/// The smallest room of a wrench along the axes of wrench space, force and moment apart
/// (mixed units), with the moment taken about the cone's reference point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisMargin {
    /// Smallest extra force along ±x, ±y, ±z the contacts could still absorb, N.
    pub force: f64,
    /// Smallest extra moment about ±x, ±y, ±z (through the reference point), N·m.
    pub moment: f64,
}

impl AxisMargin {
    /// The smaller of the two, for a single figure (mixed units).
    pub fn min(&self) -> f64 {
        self.force.min(self.moment)
    }
}

/// The room of `demand` (already inside `cone`) along the twelve axes: the smallest
/// [`RayInterval::room`] of the rays `demand + λ e` over the six force axes and, apart, over the
/// six moment axes.
///
/// [`RayInterval::room`]: crate::RayInterval::room
///
/// ```
/// use nalgebra::{Isometry3, Vector3};
/// use wrenchwalk_cone::{FlatSole, FrictionModel, WrenchCone, static_demand};
/// use wrenchwalk_distance::{AutoProjector, axis_margin};
///
/// // 75 kg standing over the centre of a 0.31 m x 0.14 m sole, μ = 0.5: the moment room is the
/// // roll room, m g times half the sole's width.
/// let contacts = FlatSole::new(0.31, 0.14)?.contacts(&Isometry3::identity(), 0.5)?;
/// let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact)?;
/// let weight = static_demand(75.0, &Vector3::new(0.0, 0.0, 0.72), &cone.reference())?;
/// let margin = axis_margin(&AutoProjector::default(), &cone, &weight)?;
/// let roll_room = 75.0 * 9.81 * 0.07;
/// assert!((margin.moment - roll_room).abs() < 1e-3 * roll_room);
/// assert!(margin.force > 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn axis_margin<P: ConeProjector + ?Sized>(
    projector: &P,
    cone: &WrenchCone,
    demand: &Wrench,
) -> Result<AxisMargin, DistanceError> {
    axis_margin_by(|axis| ray_interval(projector, cone, demand, axis).map(|ray| ray.room()))
}

/// [`axis_margin`] with the room along each unit axis `e` (in the order +x, −x, +y, … of
/// force, then of moment) answered by `room_along`: for a caller that falls back to another
/// projector, or leaves out a ray no solver answers. The first error stops the walk.
pub fn axis_margin_by<E>(
    mut room_along: impl FnMut(&Wrench) -> Result<f64, E>,
) -> Result<AxisMargin, E> {
    let mut out = [f64::INFINITY; 2];
    for axis in 0..6 {
        for sign in [1.0, -1.0] {
            let mut e = Wrench::zeros();
            e[axis] = sign;
            let room = room_along(&e)?;
            let slot = &mut out[axis / 3];
            *slot = slot.min(room);
        }
    }
    Ok(AxisMargin {
        force: out[0],
        moment: out[1],
    })
}
