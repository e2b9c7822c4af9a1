//! Falls: the pelvis tilted or sunk away from its plan, or a link other than a foot on the
//! terrain.

use nalgebra::{Isometry3, Vector3};
use wrenchwalk_kinematics::Robot;

use crate::reference::Reference;
use crate::report::FallReason;
use crate::settings::SimSettings;

/// The reference's planned pelvis pose at time `t` (interpolated, clamped to its span).
fn planned_pelvis(reference: &Reference, t: f64) -> Isometry3<f64> {
    let (i, s) = reference.segment(t);
    let (a, b) = (&reference.pelvis[i], &reference.pelvis[i + 1]);
    a.lerp_slerp(b, s)
}

/// A fall of the pelvis at time `t`: tilted from its planned orientation (the world's up in
/// the pelvis frame) past
/// [`SimSettings::max_tilt`], or sunk below its planned height past
/// [`SimSettings::max_height_drop`].
pub(crate) fn pelvis_fall(
    reference: &Reference,
    t: f64,
    pelvis: &Isometry3<f64>,
    settings: &SimSettings,
) -> Option<FallReason> {
    let plan = planned_pelvis(reference, t);
    // The world's up seen from the pelvis, planned against simulated: a tilt of the robot
    // whatever axis of the root link points up (a turn about the vertical is none).
    let tilt = (plan.rotation.inverse() * Vector3::z())
        .dot(&(pelvis.rotation.inverse() * Vector3::z()))
        .clamp(-1.0, 1.0)
        .acos();
    let drop = plan.translation.vector.z - pelvis.translation.vector.z;
    if tilt > settings.max_tilt {
        Some(FallReason::Tilt { angle: tilt })
    } else if drop > settings.max_height_drop {
        Some(FallReason::PelvisLow { drop })
    } else {
        None
    }
}

/// A fall by a link that is no foot's touching the terrain (among `touching`: link, foot),
/// when [`SimSettings::body_contact_is_fall`].
pub(crate) fn body_contact(
    robot: &Robot,
    touching: &[(usize, Option<usize>)],
    settings: &SimSettings,
) -> Option<FallReason> {
    touching
        .iter()
        .find(|(_, foot)| foot.is_none() && settings.body_contact_is_fall)
        .map(|&(link, _)| FallReason::BodyContact {
            link: robot.links()[link].name.clone(),
        })
}
