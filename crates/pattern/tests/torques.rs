//! Joint torques of pattern samples: the double-support split of the contact wrench (sums to
//! the total, lies in the cones when the total does, minimises the ankle torques when it may),
//! the finite-difference motion of a sampled pattern, and the torques' certificate.

use nalgebra::{DVector, Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use wrenchwalk_cone::{
    Contact, FlatSole, FrictionModel, Wrench, WrenchCone, force_of, moment_of, shift_reference,
};
use wrenchwalk_distance::{AutoProjector, ConeProjector};
use wrenchwalk_kinematics::Robot;
use wrenchwalk_pattern::{
    ContactSplit, SplitRule, StanceSole, SupportFoot, sample_torques, sampled_motion,
    split_contact_wrench, torque_minimising_split,
};

const MU: f64 = 0.5;

/// A 0.2 m × 0.1 m sole at (x, y, z) turned by yaw and tilted by `tilt` about x.
fn sole_pose(x: f64, y: f64, z: f64, yaw: f64, tilt: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(tilt, 0.0, yaw),
    )
}

fn foot(pose: &Isometry3<f64>) -> (SupportFoot, Vec<Contact>) {
    let contacts = FlatSole::new(0.2, 0.1)
        .unwrap()
        .contacts(pose, MU)
        .unwrap()
        .to_vec();
    let ankle = pose * nalgebra::Point3::new(0.0, 0.0, 0.08);
    (
        SupportFoot {
            ankle: ankle.coords,
            cone: WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap(),
        },
        contacts,
    )
}

/// A force inside a contact's friction cone from numbers in [0, 1]: normal up to 400 N,
/// tangential up to μ times it.
fn force_in_cone(c: &Contact, x: &[f64]) -> Vector3<f64> {
    let n = c.normal();
    let (t1, t2) = wrenchwalk_cone::tangent_basis(&n);
    let fn_ = 400.0 * x[0];
    let angle = std::f64::consts::TAU * x[1];
    n * fn_ + (t1 * angle.cos() + t2 * angle.sin()) * (MU * fn_ * x[2])
}

/// The ankle-torque cost of a split: the squared moments about each ankle.
fn ankle_cost(
    left: &Wrench,
    right: &Wrench,
    reference: &Vector3<f64>,
    feet: [&SupportFoot; 2],
) -> f64 {
    moment_of(&shift_reference(left, reference, &feet[0].ankle)).norm_squared()
        + moment_of(&shift_reference(right, reference, &feet[1].ankle)).norm_squared()
}

fn stance_strategy() -> impl Strategy<Value = ([f64; 5], [f64; 5])> {
    (
        (
            -0.1..0.1f64,
            0.12..0.3f64,
            -0.03..0.03f64,
            -0.3..0.3f64,
            -0.2..0.2f64,
        ),
        (
            -0.1..0.1f64,
            -0.3..-0.12f64,
            -0.03..0.03f64,
            -0.3..0.3f64,
            -0.2..0.2f64,
        ),
    )
        .prop_map(|(a, b)| ([a.0, a.1, a.2, a.3, a.4], [b.0, b.1, b.2, b.3, b.4]))
}

fn feet_of(l: [f64; 5], r: [f64; 5]) -> ([SupportFoot; 2], Vec<Contact>) {
    let (fl, cl) = foot(&sole_pose(l[0], l[1], l[2], l[3], l[4]));
    let (fr, cr) = foot(&sole_pose(r[0], r[1], r[2], r[3], r[4]));
    ([fl, fr], cl.into_iter().chain(cr).collect())
}

/// Two level feet side by side, 0.2 m apart about the origin.
fn level_feet() -> ([SupportFoot; 2], Vec<Contact>) {
    feet_of([0.0, 0.1, 0.0, 0.0, 0.0], [0.0, -0.1, 0.0, 0.0, 0.0])
}

/// The wrench of the ground pushing with `force` at `point`, moment about the origin.
fn push_at(force: [f64; 3], point: [f64; 3]) -> Wrench {
    wrenchwalk_cone::point_force_wrench(&force.into(), &point.into(), &Vector3::zeros())
}

/// `total` (moment about `reference`) shared between `feet` by the default projector.
fn split_of(feet: &[SupportFoot; 2], total: &Wrench, reference: &Vector3<f64>) -> ContactSplit {
    split_contact_wrench(
        &AutoProjector::default(),
        total,
        reference,
        [&feet[0], &feet[1]],
    )
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A total made of forces inside the corners' friction cones lies in `W_c`: the split
    /// sums to it exactly and each share lies in its foot's cone.
    #[test]
    fn split_sums_to_the_total_and_lies_in_the_cones(
        (l, r) in stance_strategy(),
        x in prop::collection::vec(0.0..1.0f64, 24),
        reference in prop::array::uniform3(-1.0..1.0f64),
    ) {
        let (feet, contacts) = feet_of(l, r);
        let reference = Vector3::from(reference);
        let total: Wrench = contacts
            .iter()
            .enumerate()
            .map(|(i, c)| wrenchwalk_cone::point_force_wrench(&force_in_cone(c, &x[3 * i..3 * i + 3]), &c.position(), &reference))
            .sum();
        let split = split_of(&feet, &total, &reference);
        let sum = split.wrenches[0] + split.wrenches[1];
        prop_assert!((sum - total).norm() <= 1e-12 * total.norm().max(1.0));
        prop_assert!(!matches!(split.rule, SplitRule::OutsideCone), "{:?}", split.rule);
        prop_assert!(split.cone_excess <= 1e-6 * total.norm().max(1.0), "excess {} for {:?}", split.cone_excess, split.rule);
    }

    /// The torque-minimising split has the smallest ankle torques of all splits, and is the
    /// answer whenever it lies in both cones.
    #[test]
    fn torque_minimising_split_minimises_the_ankle_torques(
        (l, r) in stance_strategy(),
        w in prop::array::uniform6(-1.0..1.0f64),
        delta in prop::array::uniform6(-1.0..1.0f64),
    ) {
        let (feet, _) = feet_of(l, r);
        let reference = Vector3::new(0.0, 0.0, 0.0);
        let total = Wrench::new(100.0 * w[0], 100.0 * w[1], 700.0 + 100.0 * w[2], 30.0 * w[3], 30.0 * w[4], 10.0 * w[5]);
        let best = torque_minimising_split(&total, &reference, [feet[0].ankle, feet[1].ankle]);
        let cost = ankle_cost(&best, &(total - best), &reference, [&feet[0], &feet[1]]);
        let d = Wrench::from_column_slice(&delta) * 20.0;
        let other = ankle_cost(&(best + d), &(total - best - d), &reference, [&feet[0], &feet[1]]);
        prop_assert!(other >= cost - 1e-9 * (1.0 + cost), "{other} < {cost}");
        let split = split_of(&feet, &total, &reference);
        if split.rule == SplitRule::TorqueMinimising {
            prop_assert!((split.wrenches[0] - best).norm() < 1e-12 * total.norm());
        }
    }
}

/// Standing still with the weight between two level feet: each ankle carries no torque about
/// the line between the ankles and half of the pitch moment; the weight splits by the lever rule.
#[test]
fn standing_split_follows_the_lever_rule() {
    let (feet, _) = level_feet();
    let reference = Vector3::zeros();
    // 700 N down through (0.02, 0.05): the ground pushes up 700 N there.
    let total = push_at([0.0, 0.0, 700.0], [0.02, 0.05, 0.9]);
    let split = split_of(&feet, &total, &reference);
    assert_eq!(split.rule, SplitRule::TorqueMinimising);
    let (left, right) = (force_of(&split.wrenches[0]), force_of(&split.wrenches[1]));
    assert!(
        (left.z - 525.0).abs() < 1e-9 && (right.z - 175.0).abs() < 1e-9,
        "{left} {right}"
    );
    for (w, f) in split.wrenches.iter().zip(&feet) {
        let m = moment_of(&shift_reference(w, &reference, &f.ankle));
        assert!(m.x.abs() < 1e-9 && m.z.abs() < 1e-9, "{m}");
        assert!((m.y + 0.5 * 700.0 * 0.02).abs() < 1e-9, "{m}");
    }
}

/// A total the feet cannot produce (a pull off the ground): the torque-minimising split is
/// kept, the excess reported.
#[test]
fn a_total_outside_the_cones_is_reported() {
    let (feet, _) = level_feet();
    let total = Wrench::new(0.0, 0.0, -100.0, 0.0, 0.0, 0.0);
    let split = split_of(&feet, &total, &Vector3::zeros());
    assert_eq!(split.rule, SplitRule::OutsideCone);
    assert!(split.cone_excess > 10.0);
    assert!((split.wrenches[0] + split.wrenches[1] - total).norm() < 1e-12);
}

/// A total the torque-minimising split cannot carry (most weight over one foot, pushed
/// sideways hard): the answer moves toward the certificate and stays in the cones.
#[test]
fn an_infeasible_preferred_split_moves_into_the_cones() {
    let (feet, contacts) = level_feet();
    let reference = Vector3::zeros();
    // Weight over the left foot, a sideways push the left foot alone can hold: the equal split
    // of the sideways force overloads the nearly unloaded right foot's friction.
    let total = push_at([0.0, 150.0, 700.0], [0.0, 0.095, 0.9]);
    let both = WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap();
    let local = shift_reference(&total, &reference, &both.reference());
    assert!(
        AutoProjector::default()
            .project(&both, &local)
            .unwrap()
            .is_inside(&local),
        "the total must be feasible"
    );
    let split = split_of(&feet, &total, &reference);
    assert!(
        matches!(split.rule, SplitRule::TowardCertificate { .. }),
        "{:?}",
        split.rule
    );
    assert!(
        split.cone_excess < 1e-6 * total.norm(),
        "{}",
        split.cone_excess
    );
}

/// Differences of a quadratic motion are exact: joint rates and accelerations, the pelvis'
/// velocity and acceleration, and its angular rates about a fixed axis.
#[test]
fn sampled_motion_of_a_quadratic_is_exact() {
    let times = [0.0, 0.005, 0.012, 0.017, 0.025];
    let axis = nalgebra::Unit::new_normalize(Vector3::new(0.2, -0.5, 1.0));
    let angle = |t: f64| 0.3 + 2.0 * t - 4.0 * t * t;
    let p = |t: f64| Vector3::new(1.0 + t, -0.5 * t * t, 0.8 + 3.0 * t * t);
    let q = |t: f64| DVector::from_vec(vec![t * t, 1.0 - 2.0 * t]);
    let pelvis: Vec<_> = times
        .iter()
        .map(|&t| {
            Isometry3::from_parts(
                Translation3::from(p(t)),
                UnitQuaternion::from_axis_angle(&axis, angle(t)),
            )
        })
        .collect();
    let qs: Vec<_> = times.iter().map(|&t| q(t)).collect();
    for (k, &t) in times.iter().enumerate() {
        let m = sampled_motion(&times, &pelvis, &qs, k).unwrap();
        assert!(
            (m.root_twist.linear - Vector3::new(1.0, -t, 6.0 * t)).norm() < 1e-9,
            "{k}"
        );
        assert!(
            (m.root_acceleration.linear - Vector3::new(0.0, -1.0, 6.0)).norm() < 1e-7,
            "{k}"
        );
        assert!(
            (m.root_twist.angular - axis.into_inner() * (2.0 - 8.0 * t)).norm() < 1e-9,
            "{k}"
        );
        assert!(
            (m.root_acceleration.angular + axis.into_inner() * 8.0).norm() < 1e-7,
            "{k}"
        );
        assert!((m.qd[0] - 2.0 * t).abs() < 1e-9 && (m.qd[1] + 2.0).abs() < 1e-9);
        assert!((m.qdd[0] - 2.0).abs() < 1e-7 && m.qdd[1].abs() < 1e-7);
    }
    assert!(sampled_motion(&times[..2], &pelvis[..2], &qs[..2], 0).is_err());
    assert!(sampled_motion(&times, &pelvis, &qs, 5).is_err());
    assert!(sampled_motion(&[0.0, 0.0, 1.0], &pelvis[..3], &qs[..3], 1).is_err());
}

fn paper_robot() -> Robot {
    Robot::from_urdf_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/robots/paper_humanoid.urdf"
    ))
    .unwrap()
}

/// The fixture robot standing, then on one foot: the sole wrenches explain the motion (base
/// residual round-off), sum to the total, and a static stance's torques match inverse dynamics
/// with the same wrenches.
#[test]
fn sample_torques_are_certified_by_the_base_residual() {
    let robot = paper_robot();
    let q = {
        let mut q = robot.zero_configuration();
        for (d, name) in robot.dof_names().enumerate() {
            if name.contains("knee") {
                q[d] = 0.3;
            } else if name.contains("hip_pitch") || name.contains("ankle_pitch") {
                q[d] = -0.15;
            }
        }
        q
    };
    let root = Isometry3::translation(0.0, 0.0, 0.93);
    let poses = robot.forward_kinematics(&root, &q).unwrap();
    let soles = [
        robot.link_index("l_sole").unwrap(),
        robot.link_index("r_sole").unwrap(),
    ];
    let contacts: Vec<Vec<Contact>> = soles
        .iter()
        .map(|&s| {
            FlatSole::new(0.2, 0.1)
                .unwrap()
                .contacts(&poses[s], MU)
                .unwrap()
                .to_vec()
        })
        .collect();
    let mut motion = wrenchwalk_kinematics::RobotMotion::at_rest(root, q);
    motion.root_acceleration.linear = Vector3::new(0.3, -0.2, 0.1);
    motion.qdd = DVector::from_fn(robot.dof_count(), |i, _| 0.5 * ((i % 5) as f64 - 2.0));
    motion.qd = DVector::from_fn(robot.dof_count(), |i, _| 0.2 * ((i % 3) as f64 - 1.0));
    let projector = AutoProjector::default();
    for stance in [
        vec![
            StanceSole {
                link: soles[0],
                contacts: &contacts[0],
            },
            StanceSole {
                link: soles[1],
                contacts: &contacts[1],
            },
        ],
        vec![StanceSole {
            link: soles[0],
            contacts: &contacts[0],
        }],
    ] {
        let s = sample_torques(&robot, &projector, &motion, &stance).unwrap();
        let weight = robot.total_mass() * 9.81;
        assert!(s.residual < 1e-9 * weight, "residual {}", s.residual);
        assert_eq!(s.sole_wrenches.len(), stance.len());
        assert_eq!(s.split.is_some(), stance.len() == 2);
        let again = robot
            .inverse_dynamics(&motion, &wrenchwalk_cone::GRAVITY, &s.sole_wrenches)
            .unwrap();
        assert!((again.torques - &s.torques).norm() < 1e-12 * s.torques.norm());
        let force: Vector3<f64> = s.sole_wrenches.iter().map(|w| w.force).sum();
        assert!((force - force_of(&s.contact_wrench)).norm() < 1e-9 * weight);
    }
    let three = [StanceSole {
        link: soles[0],
        contacts: &contacts[0],
    }; 3];
    assert!(sample_torques(&robot, &projector, &motion, &three).is_err());
}
