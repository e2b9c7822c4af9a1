//! The stability margin reported per phase.
//!
//! For a demand `w ∈ W_c` (moments about the support's centroid), the margin along an axis
//! `e` is how much more wrench along `e` the contacts could still absorb: `λmax` of the ray
//! `w + λ e`. The margin of a sample is the smallest over the six force axes (in N) and,
//! separately, over the six moment axes (in N·m); negative when `w` is outside `W_c` (then it
//! is minus the distance needed along the best axis... reported as `−distance`).

use wrenchwalk_cone::{Wrench, WrenchCone};
use wrenchwalk_distance::{ConeProjector, WarmStart, axis_margin};

use crate::error::PatternError;

/// The margins of one demand: (force axes, N; moment axes, N·m), the smaller by
/// [`Margin::min`].
pub use wrenchwalk_distance::AxisMargin as Margin;

/// Whether `demand` has at least `floor` of margin along every axis (`floor > 0`): each of
/// the twelve `demand ± floor·e` lies in `cone` (and so `demand`, their midpoint). Equivalent to
/// `margin(..).min() ≥ floor` up to the projector's tolerance (on a convex cone the ray from
/// a point inside stays inside up to its exit), at twelve membership tests instead of twelve
/// ray walks: the cheap way to ask whether a sample lowers a running minimum.
pub fn has_margin<P: ConeProjector + ?Sized>(
    projector: &P,
    cone: &WrenchCone,
    demand: &Wrench,
    floor: f64,
) -> Result<bool, PatternError> {
    MarginFloor::uniform(floor).holds(projector, cone, demand)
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
    Ok(axis_margin(projector, cone, demand)?)
}

/// A floor under the margin: a demand holds when it is in the cone with at least `force` N of
/// room along each force axis and `moment` N·m about each moment axis, tested as the
/// demand pushed by that much along each of the twelve axes staying in the (convex) cone,
/// which is exactly `λmax ≥ floor` on every ray [`margin`] measures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarginFloor {
    /// Room required along ±x, ±y, ±z force, N.
    pub force: f64,
    /// Room required about ±x, ±y, ±z moment, N·m.
    pub moment: f64,
}

impl MarginFloor {
    /// The same `room` on every axis, force (N) and moment (N·m) alike: the floor under a
    /// running minimum of [`Margin::min`].
    pub fn uniform(room: f64) -> Self {
        Self {
            force: room,
            moment: room,
        }
    }

    /// `fraction` of the margin of `reference` (the weight alone, say) in `cone`; a zero floor
    /// when `fraction` is 0 or `reference` is outside.
    pub fn new<P: ConeProjector + ?Sized>(
        projector: &P,
        cone: &WrenchCone,
        reference: &Wrench,
        fraction: f64,
    ) -> Result<Self, PatternError> {
        if !(fraction > 0.0) {
            return Ok(Self {
                force: 0.0,
                moment: 0.0,
            });
        }
        let m = margin(projector, cone, reference)?;
        let part = |room: f64| {
            if room.is_finite() {
                (fraction * room).max(0.0)
            } else {
                0.0
            }
        };
        Ok(Self {
            force: part(m.force),
            moment: part(m.moment),
        })
    }

    /// True when `demand` is in `cone` with at least this much room on every axis.
    pub fn holds<P: ConeProjector + ?Sized>(
        &self,
        projector: &P,
        cone: &WrenchCone,
        demand: &Wrench,
    ) -> Result<bool, PatternError> {
        self.holds_warm(projector, cone, demand, &mut FloorWarm::default())
    }

    /// The same, for a sequence of nearby demands (the samples of a swing): each test starts
    /// from its own previous answer.
    pub fn holds_warm<P: ConeProjector + ?Sized>(
        &self,
        projector: &P,
        cone: &WrenchCone,
        demand: &Wrench,
        warm: &mut FloorWarm,
    ) -> Result<bool, PatternError> {
        let [centre, pushes @ ..] = &mut warm.starts;
        // With room asked along some axis, the demand is the midpoint of its two pushes, inside
        // when they are (the cone is convex): only a zero floor tests the demand itself.
        let pushed_somewhere = self.force > 0.0 || self.moment > 0.0;
        if !pushed_somewhere && !projector.contains_warm(cone, demand, centre)? {
            return Ok(false);
        }
        for axis in 0..6 {
            let room = if axis < 3 { self.force } else { self.moment };
            if room <= 0.0 {
                continue;
            }
            for (sign, start) in [1.0, -1.0].into_iter().zip(&mut pushes[2 * axis..]) {
                let mut pushed = *demand;
                pushed[axis] += sign * room;
                if !projector.contains_warm(cone, &pushed, start)? {
                    return Ok(false);
                }
            }
        }
        Ok(true)
    }
}

/// Warm starts for [`MarginFloor::holds_warm`]: one for the demand and one for each of its
/// twelve pushes.
#[derive(Debug, Clone, Default)]
pub struct FloorWarm {
    starts: [WarmStart; 13],
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Vector3};
    use proptest::prelude::*;
    use wrenchwalk_cone::{FlatSole, FrictionModel, static_demand};
    use wrenchwalk_distance::{AutoProjector, ZhengChew};

    /// One flat 0.31 m x 0.14 m sole at the origin, μ = 0.5, 75 kg standing over its centre:
    /// the weight's moment margin is the roll room, m g times half the width.
    #[test]
    fn floor_is_a_fraction_of_the_reference_margin_on_every_axis()
    -> Result<(), Box<dyn std::error::Error>> {
        let contacts = FlatSole::new(0.31, 0.14)?.contacts(&Isometry3::identity(), 0.5)?;
        let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact)?;
        let weight = static_demand(75.0, &Vector3::new(0.0, 0.0, 0.72), &cone.reference())?;
        let projector = AutoProjector::default();
        let roll_room = 75.0 * 9.81 * 0.07;
        let floor = MarginFloor::new(&projector, &cone, &weight, 0.5)?;
        assert!(
            (floor.moment - 0.5 * roll_room).abs() < 1e-3 * roll_room,
            "{floor:?}"
        );
        assert!(floor.holds(&projector, &cone, &weight)?);
        // A roll moment using 40% of the room leaves 60%: above the floor; 60% leaves 40%.
        let roll = |share: f64| {
            let mut w = weight;
            w[3] += share * roll_room;
            w
        };
        assert!(floor.holds(&projector, &cone, &roll(0.4)).unwrap());
        assert!(!floor.holds(&projector, &cone, &roll(0.6)).unwrap());
        // No floor: only inside the cone.
        let none = MarginFloor::new(&projector, &cone, &weight, 0.0)?;
        assert!(none.holds(&projector, &cone, &roll(0.99))?);
        assert!(!none.holds(&projector, &cone, &roll(1.01))?);
        Ok(())
    }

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
