//! How two feet in support share one total contact wrench.
//!
//! The rule, in two steps:
//!
//! 1. **The ankles' torque-minimising split.** Among all pairs `w_L + w_R = W` it minimises
//!    the sum of the squared moments of each foot's wrench about its own ankle point,
//!    `|m_L|² + |m_R|²`, and among those the sum of the squared forces. With `d = a_R − a_L`
//!    and `M` the total moment about the left ankle, split `M = M∥ + M⊥` along and across `d`:
//!    the forces make `M⊥` (`d × f_R = M⊥`), the ankles share `M∥` equally
//!    (`m_L = m_R = M∥ / 2`), and the force along `d`, which makes no moment, is shared
//!    equally. Closed form; it exists for any total.
//! 2. **Within the friction cones.** When that split puts each foot's wrench in its own cone
//!    `W_L`, `W_R` (contact forces at the sole corners within their friction cones), it is the
//!    answer. Otherwise, when the total lies in `W_c = W_L ⊕ W_R`, the projection of the
//!    total onto `W_c` gives contact forces for every corner (its certificate), hence a split
//!    that lies in both cones; the answer is the point nearest the torque-minimising split on
//!    the segment between them that still lies in both cones (two ray intervals, eq. 10–11).
//!    When the total is outside `W_c` no split lies in the cones: the torque-minimising split
//!    is kept and its distance from the cones reported.
//!
//! Either way the two wrenches sum to the total exactly (the right foot's is the total less the
//! left's).

use nalgebra::Vector3;
use wrenchwalk_cone::{Wrench, WrenchCone, force_of, moment_of, shift_reference, wrench};
use wrenchwalk_distance::{ConeProjector, Projection, RayInterval, WarmStart, ray_interval};

use crate::error::PatternError;

/// A foot in support, for sharing: the point its torque is measured about and its contacts'
/// cone.
#[derive(Debug, Clone, PartialEq)]
pub struct SupportFoot {
    /// The ankle point (world): the moment about it is the foot's "ankle torque".
    pub ankle: Vector3<f64>,
    /// The cone of the sole's contacts (any reference point).
    pub cone: WrenchCone,
}

/// Which step of the rule gave the split.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SplitRule {
    /// The ankles' torque-minimising split lies in both cones.
    TorqueMinimising,
    /// The point at fraction `t` (in `[0, 1)`) of the segment from the projection's split to
    /// the torque-minimising one.
    TowardCertificate {
        /// How far toward the torque-minimising split (0: the projection's split).
        t: f64,
    },
    /// The total lies outside `W_c`: the torque-minimising split, outside the cones.
    OutsideCone,
}

/// Two feet's shares of a total contact wrench.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactSplit {
    /// The left and right foot's wrenches, moments about the caller's reference point.
    pub wrenches: [Wrench; 2],
    /// Which step of the rule answered.
    pub rule: SplitRule,
    /// The larger of the two wrenches' distances from their feet's cones (moments about the
    /// cones' reference points): zero to solver accuracy unless the total is outside `W_c`.
    pub cone_excess: f64,
}

/// The ankles' torque-minimising split's left share (step 1 of the module's rule), moment
/// about `reference`; the right share is `total` less it.
pub fn torque_minimising_split(
    total: &Wrench,
    reference: &Vector3<f64>,
    ankles: [Vector3<f64>; 2],
) -> Wrench {
    let [left, right] = ankles;
    let f = force_of(total);
    let m = moment_of(&shift_reference(total, reference, &left));
    let d = right - left;
    let length2 = d.norm_squared();
    let (f_left, m_each) = if length2 > 1e-18 {
        let along = d / length2.sqrt();
        let m_along = along * along.dot(&m);
        let f_right = (m - m_along).cross(&d) / length2 + along * (0.5 * along.dot(&f));
        (f - f_right, 0.5 * m_along)
    } else {
        (0.5 * f, 0.5 * m)
    };
    shift_reference(&wrench(f_left, m_each), &left, reference)
}

/// The projection onto `cone` of `w` (moment about `reference`), with `w` about the cone's
/// reference point, the point projected.
fn project_about<P: ConeProjector + ?Sized>(
    projector: &P,
    cone: &WrenchCone,
    w: &Wrench,
    reference: &Vector3<f64>,
) -> Result<(Projection, Wrench), PatternError> {
    let local = shift_reference(w, reference, &cone.reference());
    Ok((projector.project(cone, &local)?, local))
}

/// The largest `λ ≤ 1` with `origin + λ direction` in `cone` (both about `reference`; the
/// origin in the cone); 0 when the ray walk does not converge.
fn reach<P: ConeProjector + ?Sized>(
    projector: &P,
    cone: &WrenchCone,
    origin: &Wrench,
    direction: &Wrench,
    reference: &Vector3<f64>,
) -> Result<f64, PatternError> {
    let to = cone.reference();
    let o = shift_reference(origin, reference, &to);
    // The shift is linear: a direction moves like a wrench.
    let u = shift_reference(direction, reference, &to);
    // A walk that does not converge (an origin on the boundary, where the iteration crawls)
    // moves nothing: the certificate's split stays, which lies in the cone.
    Ok(match ray_interval(projector, cone, &o, &u) {
        Ok(RayInterval::Empty { .. }) | Err(_) => 0.0,
        Ok(interval) => interval.max().unwrap_or(0.0).min(1.0),
    })
}

/// Shares `total` (moment about `reference`, world) between two feet by the module's rule.
pub fn split_contact_wrench<P: ConeProjector + ?Sized>(
    projector: &P,
    total: &Wrench,
    reference: &Vector3<f64>,
    feet: [&SupportFoot; 2],
) -> Result<ContactSplit, PatternError> {
    split_between(
        projector,
        total,
        reference,
        [&feet[0].cone, &feet[1].cone],
        [feet[0].ankle, feet[1].ankle],
        None,
        None,
    )
}

/// [`split_contact_wrench`] with the feet's cones borrowed (built once for many samples of one
/// stance) and their ankle points given apart. With `fast` (warm starts for the two cones,
/// carried between nearby calls), the generator's use: the cone tests warm-started, and
/// [`ContactSplit::cone_excess`] not measured (0); with `suffices` too, a test of a left share
/// (whether the joints' torques with it are within their limits): where it passes at both
/// ends of step 2's segment, the certificate's split is returned (`t = 0`) without the two ray
/// intervals that find the nearest point, since the torques, affine in the split, are then
/// within their limits all along the segment.
pub(crate) fn split_between<P: ConeProjector + ?Sized>(
    projector: &P,
    total: &Wrench,
    reference: &Vector3<f64>,
    cones: [&WrenchCone; 2],
    ankles: [Vector3<f64>; 2],
    fast: Option<&mut [WarmStart; 2]>,
    suffices: Option<&dyn Fn(&Wrench) -> bool>,
) -> Result<ContactSplit, PatternError> {
    let measure = fast.is_none();
    let preferred = torque_minimising_split(total, reference, ankles);
    // The distance of a wrench (moment about `reference`) from a cone, and whether it lies in
    // the cone to the projector's accuracy.
    let distance = |cone: &WrenchCone, w: &Wrench| {
        project_about(projector, cone, w, reference).map(|(p, _)| p.distance)
    };
    let finish = |left: Wrench, rule: SplitRule| -> Result<ContactSplit, PatternError> {
        let right = total - left;
        let cone_excess = if measure {
            distance(cones[0], &left)?.max(distance(cones[1], &right)?)
        } else {
            0.0
        };
        Ok(ContactSplit {
            wrenches: [left, right],
            rule,
            cone_excess,
        })
    };
    if let Some(warm) = fast {
        let inside = |i: usize, w: &Wrench, warm: &mut WarmStart| {
            let local = shift_reference(w, reference, &cones[i].reference());
            projector.contains_warm(cones[i], &local, warm)
        };
        if inside(0, &preferred, &mut warm[0])? && inside(1, &(total - preferred), &mut warm[1])? {
            return finish(preferred, SplitRule::TorqueMinimising);
        }
    } else {
        // The torque-minimising split when both shares lie in their cones: the two projections
        // that decide it also measure it.
        let (left, local) = project_about(projector, cones[0], &preferred, reference)?;
        if left.is_inside(&local) {
            let (right, local) =
                project_about(projector, cones[1], &(total - preferred), reference)?;
            if right.is_inside(&local) {
                return Ok(ContactSplit {
                    wrenches: [preferred, total - preferred],
                    rule: SplitRule::TorqueMinimising,
                    cone_excess: left.distance.max(right.distance),
                });
            }
        }
    }
    let contacts: Vec<_> = cones[0]
        .contacts()
        .iter()
        .chain(cones[1].contacts())
        .copied()
        .collect();
    let both = WrenchCone::about_centroid(&contacts, cones[0].model())?;
    let local = shift_reference(total, reference, &both.reference());
    let projection = projector.project(&both, &local)?;
    if !projection.is_inside(&local) {
        return finish(preferred, SplitRule::OutsideCone);
    }
    let left_contacts = cones[0].len();
    let certified = shift_reference(
        &cones[0].resultant(&projection.forces[..left_contacts])?,
        &cones[0].reference(),
        reference,
    );
    if suffices.is_some_and(|within| within(&certified) && within(&preferred)) {
        return finish(certified, SplitRule::TowardCertificate { t: 0.0 });
    }
    let direction = preferred - certified;
    let t = reach(projector, cones[0], &certified, &direction, reference)?.min(reach(
        projector,
        cones[1],
        &(total - certified),
        &(-direction),
        reference,
    )?);
    finish(
        certified + direction * t,
        SplitRule::TowardCertificate { t },
    )
}
