//! Leg IK that any leg can use (issue #13, item 6): legs the closed form does not cover go to
//! damped least squares, which must return the solution within limits nearest the previous
//! posture and keep its knee's side of straight, from any sole offset; the closed form must
//! pick, among its branches, the one within limits nearest the previous posture.
//!
//! The legs are the fixture robot's, string-edited: a hip pitch joint 2 cm below the other hip
//! axes (they no longer meet), an ankle roll joint 2 cm below the ankle pitch, a knee axis
//! tilted 0.1 rad (the closed form still covers it), a 7-joint leg ending at the toe, each with
//! or without a 5 cm sole offset. Every edited knee may hyper-extend to −0.8 rad, so that both
//! knee branches are within limits. Nearest is checked against independent searches: Newton
//! steps on a finite-difference Jacobian from many starts (six joints), and the closed form on
//! slices of fixed toe angle (seven joints).

use crate::common;

use std::sync::LazyLock;

use nalgebra::{DVector, Isometry3, Vector6};
use proptest::prelude::*;
use wrenchwalk_kinematics::{
    AutoIk, ClosedForm, DampedLeastSquares, IkMethod, KinematicsError, Leg, LegIk, LegSpec,
    NotClosedForm, Robot,
};

/// `urdf` with the tag `tag` (`<origin`, `<axis`, `<limit`) of joint `joint` replaced by `new`.
fn set_tag(urdf: &str, joint: &str, tag: &str, new: &str) -> String {
    let start = urdf
        .find(&format!("<joint name=\"{joint}\""))
        .unwrap_or_else(|| panic!("no joint {joint}"));
    let end = start + urdf[start..].find("</joint>").unwrap();
    let block = &urdf[start..end];
    let t0 = block
        .find(tag)
        .unwrap_or_else(|| panic!("{joint} has no {tag}"));
    let t1 = t0 + block[t0..].find("/>").unwrap() + 2;
    format!("{}{new}{}", &urdf[..start + t0], &urdf[start + t1..])
}

/// The legs tried.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Variant {
    /// The fixture's leg (closed form).
    Fixture,
    /// The knee axis tilted 0.1 rad about x (closed form: its conditions still hold).
    TiltedKnee,
    /// The hip pitch joint 2 cm below the hip yaw and roll axes (the knee 2 cm higher).
    HipOffset,
    /// The ankle roll joint 2 cm below the ankle pitch (the sole 2 cm higher on the foot).
    AnkleOffset,
    /// Seven joints: the sole frame on the toe link, the toe pitch solved for too.
    Toe,
}

const VARIANTS: [Variant; 5] = [
    Variant::Fixture,
    Variant::TiltedKnee,
    Variant::HipOffset,
    Variant::AnkleOffset,
    Variant::Toe,
];

/// The edits making `v` from the fixture, per leg: (joint without its side prefix, the tag
/// to replace, its replacement). Knees are allowed to −0.8 rad in every variant.
fn edits(v: Variant) -> Vec<(&'static str, &'static str, String)> {
    let mut e = vec![(
        "knee_pitch",
        "<limit",
        r#"<limit lower="-0.8" upper="2.6" effort="200" velocity="10"/>"#.to_owned(),
    )];
    let origin = |z: f64| format!(r#"<origin xyz="0 0 {z:.2}"/>"#);
    match v {
        Variant::HipOffset => {
            e.push(("hip_pitch", "<origin", origin(-0.02)));
            e.push(("knee_pitch", "<origin", origin(-0.40)));
        }
        Variant::AnkleOffset => {
            e.push(("ankle_roll", "<origin", origin(-0.02)));
            e.push(("sole_joint", "<origin", origin(-0.09)));
        }
        Variant::TiltedKnee => {
            let (c, sn) = (0.1f64.cos(), 0.1f64.sin());
            e.push((
                "knee_pitch",
                "<axis",
                format!(r#"<axis xyz="0 {c} {sn}"/>"#),
            ));
        }
        Variant::Fixture | Variant::Toe => {}
    }
    e
}

/// The fixture robot edited for `v` (both legs).
fn edited_urdf(v: Variant) -> String {
    let mut u = std::fs::read_to_string(common::fixture_path()).unwrap();
    for s in ["l", "r"] {
        for (joint, tag, replacement) in edits(v) {
            u = set_tag(&u, &format!("{s}_{joint}"), tag, &replacement);
        }
    }
    u
}

/// The robots, parsed once.
static ROBOTS: LazyLock<Vec<Robot>> = LazyLock::new(|| {
    VARIANTS
        .iter()
        .map(|&v| Robot::from_urdf_str(&edited_urdf(v)).expect("edited fixture parses"))
        .collect()
});

fn robot(v: Variant) -> &'static Robot {
    &ROBOTS[VARIANTS.iter().position(|&x| x == v).unwrap()]
}

/// The 5 cm sole offset: 4 cm forward, 3 cm left, turned 0.1 rad, tilted 0.05 rad.
fn sole_offset() -> Isometry3<f64> {
    common::pose(0.04, 0.03, 0.0, 0.05, 0.0, 0.1)
}

/// The toe link's pose of the fixture's sole frame.
fn toe_to_sole() -> Isometry3<f64> {
    Isometry3::translation(-0.095, 0.0, -0.025)
}

/// The left leg of `v`, its sole frame moved by `offset` when given.
fn left_spec(v: Variant, offset: bool) -> LegSpec {
    let spec = match v {
        Variant::Toe => LegSpec::new("left", "l_toe").with_sole_offset(toe_to_sole()),
        _ => LegSpec::new("left", "l_sole"),
    };
    if offset {
        let o = spec.sole_offset * sole_offset();
        spec.with_sole_offset(o)
    } else {
        spec
    }
}

fn left_leg(v: Variant, offset: bool) -> Leg {
    robot(v).leg(&left_spec(v, offset)).unwrap()
}

fn knee_dof(r: &Robot) -> usize {
    r.dof_index("l_knee_pitch").unwrap()
}

/// Euclidean distance of two configurations over `leg`'s joints.
fn distance(r: &Robot, leg: &Leg, a: &DVector<f64>, b: &DVector<f64>) -> f64 {
    leg.free_dofs(r)
        .iter()
        .map(|&d| (a[d] - b[d]).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// `[Δp; rotation vector]` from the sole at `q` to `target` (root frame).
fn pose_error(r: &Robot, leg: &Leg, q: &DVector<f64>, target: &Isometry3<f64>) -> Vector6<f64> {
    let at = leg.sole_pose(r, &Isometry3::identity(), q).unwrap();
    let dp = target.translation.vector - at.translation.vector;
    let dr = (target.rotation * at.rotation.inverse()).scaled_axis();
    Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
}

/// `q` with every joint of `leg` taken modulo 2π into its limits (nearest `near`), or `None`
/// when some joint has no value within them.
fn into_limits(
    r: &Robot,
    leg: &Leg,
    q: &DVector<f64>,
    near: &DVector<f64>,
) -> Option<DVector<f64>> {
    let tau = std::f64::consts::TAU;
    let mut out = q.clone();
    for &j in leg.free_joints() {
        let joint = &r.joints()[j];
        let d = joint.dof.unwrap();
        let l = joint.limits.unwrap();
        let base = q[d] + ((near[d] - q[d]) / tau).round() * tau;
        out[d] = [base - tau, base, base + tau]
            .into_iter()
            .filter(|x| l.contains(*x, 1e-12))
            .min_by(|a, b| (a - near[d]).abs().total_cmp(&(b - near[d]).abs()))?;
    }
    Some(out)
}

/// An independent search for the solutions of a six-joint leg: damped Newton steps on a
/// forward-difference Jacobian (not the library's), from `starts`. Returns those within
/// limits that reach the target to 1e-10.
fn newton_solutions(
    r: &Robot,
    leg: &Leg,
    target: &Isometry3<f64>,
    starts: &[DVector<f64>],
    near: &DVector<f64>,
) -> Vec<DVector<f64>> {
    let dofs = leg.free_dofs(r);
    let mut found = Vec::new();
    for start in starts {
        let mut q = start.clone();
        let mut e = pose_error(r, leg, &q, target);
        let mut mu = 1e-3;
        for _ in 0..80 {
            if e.norm() < 1e-11 {
                break;
            }
            let mut jac = nalgebra::Matrix6::zeros();
            for (k, &d) in dofs.iter().enumerate() {
                let mut qh = q.clone();
                qh[d] += 1e-7;
                // The error falls as the sole moves toward the target: J = −∂e/∂q.
                jac.set_column(k, &((e - pose_error(r, leg, &qh, target)) / 1e-7));
            }
            let a = jac.transpose() * jac + nalgebra::Matrix6::identity() * mu;
            let Some(step) = a.lu().solve(&(jac.transpose() * e)) else {
                break;
            };
            let mut trial = q.clone();
            for (k, &d) in dofs.iter().enumerate() {
                trial[d] += step[k];
            }
            let te = pose_error(r, leg, &trial, target);
            if te.norm() < e.norm() {
                q = trial;
                e = te;
                mu = (mu * 0.1).max(1e-12);
            } else {
                mu *= 10.0;
                if mu > 1e6 {
                    break;
                }
            }
        }
        if e.norm() < 1e-10
            && let Some(inside) = into_limits(r, leg, &q, near)
        {
            found.push(inside);
        }
    }
    found
}

/// The nearest distance from `prev` among the solutions of the seven-joint toe leg, by the
/// closed form of the six-joint leg with the toe held, over a grid of toe angles refined
/// around the best.
fn nearest_on_toe_slices(
    r: &Robot,
    leg: &Leg,
    offset: bool,
    target: &Isometry3<f64>,
    prev: &DVector<f64>,
) -> f64 {
    let held = r
        .leg(&left_spec(Variant::Toe, offset).holding("l_toe_pitch"))
        .unwrap();
    let toe = r.dof_index("l_toe_pitch").unwrap();
    let at = |t: f64| -> f64 {
        let mut q = prev.clone();
        q[toe] = t;
        match ClosedForm.solve_local(r, &held, target, &mut q) {
            Ok(_) => distance(r, leg, &q, prev),
            Err(_) => f64::INFINITY,
        }
    };
    let (lo, hi) = (-0.8, 0.8);
    let n = 160;
    let h = (hi - lo) / n as f64;
    let (mut best_t, mut best) = (lo, f64::INFINITY);
    for i in 0..=n {
        let t = lo + h * i as f64;
        let d = at(t);
        if d < best {
            (best_t, best) = (t, d);
        }
    }
    // Golden-section refinement on the bracket around the best grid point.
    let (mut a, mut b) = ((best_t - h).max(lo), (best_t + h).min(hi));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if at(c) < at(d) {
            b = d;
        } else {
            a = c;
        }
    }
    best.min(at(0.5 * (a + b)))
}

/// Deterministic pseudo-random configurations within limits (a 64-bit LCG), from `seed`.
fn random_starts(r: &Robot, seed: u64, count: usize) -> Vec<DVector<f64>> {
    let mut s = seed | 1;
    let mut next = || {
        s = s
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..count)
        .map(|_| {
            let f: Vec<f64> = (0..r.dof_count()).map(|_| next()).collect();
            common::config_from_fractions(r, &f)
        })
        .collect()
}

/// A previous posture within limits with the left knee at `knee`, and a configuration near it
/// (every leg joint moved by `delta`, kept 0.01 inside its limits) whose sole is the target.
fn posture_and_target(
    r: &Robot,
    leg: &Leg,
    fractions: &[f64],
    knee: f64,
    delta: &[f64],
) -> (DVector<f64>, DVector<f64>, Isometry3<f64>) {
    let mut prev = common::config_from_fractions(r, fractions);
    prev[knee_dof(r)] = knee;
    let mut near = prev.clone();
    for (k, &j) in leg.free_joints().iter().enumerate() {
        let joint = &r.joints()[j];
        let l = joint.limits.unwrap();
        let d = joint.dof.unwrap();
        near[d] = (prev[d] + delta[k]).clamp(l.lower + 0.01, l.upper - 0.01);
    }
    let target = leg.sole_pose(r, &Isometry3::identity(), &near).unwrap();
    (prev, near, target)
}

/// What every answer must be: reaching the target to 1e-9, within limits, on the previous
/// posture's side of the straight knee, other joints untouched, and no solution found by the
/// independent search nearer the previous posture by more than 1e-6.
fn check_answer(
    v: Variant,
    offset: bool,
    prev: &DVector<f64>,
    near: &DVector<f64>,
    target: &Isometry3<f64>,
    q: &DVector<f64>,
    seed: u64,
) -> std::result::Result<(), TestCaseError> {
    let r = robot(v);
    let leg = left_leg(v, offset);
    let e = pose_error(r, &leg, q, target);
    prop_assert!(
        e.fixed_rows::<3>(0).norm() < 1e-9 && e.fixed_rows::<3>(3).norm() < 1e-9,
        "{v:?}: residual {e}"
    );
    let outside = common::joint_outside_limits(r, &leg, q, 1e-12);
    prop_assert!(outside.is_none(), "{v:?}: {outside:?}");
    let k = knee_dof(r);
    prop_assert!(
        q[k] * prev[k] > 0.0,
        "{v:?}: knee {} from {}",
        q[k],
        prev[k]
    );
    let free = leg.free_dofs(r);
    for d in 0..r.dof_count() {
        if !free.contains(&d) {
            prop_assert_eq!(q[d], prev[d]);
        }
    }
    let answer = distance(r, &leg, q, prev);
    let nearest = if v == Variant::Toe {
        nearest_on_toe_slices(r, &leg, offset, target, prev)
    } else {
        let mut starts = random_starts(r, seed, 24);
        starts.push(prev.clone());
        newton_solutions(r, &leg, target, &starts, prev)
            .iter()
            .map(|s| distance(r, &leg, s, prev))
            .fold(f64::INFINITY, f64::min)
    };
    let nearest = nearest.min(distance(r, &leg, near, prev));
    prop_assert!(
        answer <= nearest + 1e-6,
        "{v:?}: the answer is {answer} from the previous posture, a solution {nearest}"
    );
    Ok(())
}

/// One drawn case of the nearest-solution properties: leg variant, sole offset, posture
/// (`posture_and_target`'s inputs) and the seed of the independent search.
struct Case {
    v: Variant,
    offset: bool,
    fractions: Vec<f64>,
    knee: f64,
    delta: Vec<f64>,
    seed: u64,
}

impl Case {
    /// Solves with `AutoIk` from the previous posture, checks that `method` was used and that
    /// the answer is right (`check_answer`).
    fn solve_and_check(&self, method: IkMethod) -> std::result::Result<Solved, TestCaseError> {
        let (v, offset) = (self.v, self.offset);
        let (r, leg) = (robot(v), left_leg(v, offset));
        let (prev, near, target) =
            posture_and_target(r, &leg, &self.fractions, self.knee, &self.delta);
        let mut q = prev.clone();
        let report = AutoIk::default().solve_local(r, &leg, &target, &mut q);
        let report = report.map_err(|e| TestCaseError::fail(format!("{v:?}: {e}")))?;
        prop_assert_eq!(report.method, method);
        check_answer(v, offset, &prev, &near, &target, &q, self.seed)?;
        Ok(Solved { prev, target, q })
    }
}

/// A solved [`Case`]: the previous posture, the target and the answer.
struct Solved {
    prev: DVector<f64>,
    target: Isometry3<f64>,
    q: DVector<f64>,
}

/// A knee angle on either side of straight, well away from it.
fn knee_angle() -> impl Strategy<Value = f64> {
    prop_oneof![0.45..2.3f64, -0.75..-0.45f64]
}

#[test]
fn the_edited_legs_are_covered_or_not_as_meant() {
    for v in VARIANTS {
        for offset in [false, true] {
            let leg = left_leg(v, offset);
            let gap = leg.closed_form_gap();
            match v {
                Variant::Fixture | Variant::TiltedKnee => assert!(gap.is_none(), "{v:?}: {gap:?}"),
                Variant::HipOffset => {
                    assert!(
                        matches!(gap, Some(NotClosedForm::HipAxisMisses { .. })),
                        "{gap:?}"
                    )
                }
                Variant::AnkleOffset => {
                    assert!(
                        matches!(gap, Some(NotClosedForm::AxesApart { .. })),
                        "{gap:?}"
                    )
                }
                Variant::Toe => {
                    assert!(
                        matches!(gap, Some(NotClosedForm::JointCount { count: 7 })),
                        "{gap:?}"
                    )
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Legs the closed form does not cover: damped least squares (chosen by `AutoIk`) from a
    /// previous posture, for a target near it, gives the nearest solution within limits on the
    /// previous knee's side.
    #[test]
    fn numeric_ik_returns_the_nearest_solution_on_the_previous_knee_side(
        which in 0..3usize,
        offset in any::<bool>(),
        fractions in prop::collection::vec(0.15..0.85f64, 30),
        knee in knee_angle(),
        delta in prop::collection::vec(-0.1..0.1f64, 7),
        seed in any::<u64>(),
    ) {
        let v = [Variant::HipOffset, Variant::AnkleOffset, Variant::Toe][which];
        let case = Case { v, offset, fractions, knee, delta, seed };
        case.solve_and_check(IkMethod::DampedLeastSquares)?;
    }

    /// Legs both solvers cover: the closed form picks the nearest branch within limits on the
    /// previous knee's side, and damped least squares finds the same angles.
    #[test]
    fn closed_form_is_the_nearest_and_agrees_with_the_numeric_solver(
        tilted in any::<bool>(),
        offset in any::<bool>(),
        fractions in prop::collection::vec(0.15..0.85f64, 30),
        knee in knee_angle(),
        delta in prop::collection::vec(-0.1..0.1f64, 6),
        seed in any::<u64>(),
    ) {
        let v = if tilted { Variant::TiltedKnee } else { Variant::Fixture };
        let case = Case { v, offset, fractions, knee, delta, seed };
        let Solved { prev, target, q } = case.solve_and_check(IkMethod::ClosedForm)?;
        let (r, leg) = (robot(v), left_leg(v, offset));
        let mut q_dls = prev.clone();
        DampedLeastSquares::default()
            .solve_local(r, &leg, &target, &mut q_dls)
            .map_err(|e| TestCaseError::fail(format!("{v:?} numeric: {e}")))?;
        for d in leg.free_dofs(r) {
            prop_assert!((q[d] - q_dls[d]).abs() < 1e-8, "joint {}: {} vs {}", d, q[d], q_dls[d]);
        }
    }
}

/// A squat from the zero configuration (knees straight): the bent and the hyper-extended
/// branch are equally near, both within limits; both solvers bend the knee.
#[test]
fn a_straight_previous_posture_bends_the_knee() {
    for v in [
        Variant::Fixture,
        Variant::HipOffset,
        Variant::AnkleOffset,
        Variant::Toe,
    ] {
        for offset in [false, true] {
            let r = robot(v);
            let leg = left_leg(v, offset);
            let zero = r.zero_configuration();
            let standing = leg.sole_pose(r, &Isometry3::identity(), &zero).unwrap();
            // The sole 12 cm nearer the hip, 3 cm forward.
            let target = Isometry3::translation(0.03, 0.0, 0.12) * standing;
            let mut q = zero.clone();
            let report = AutoIk::default()
                .solve_local(r, &leg, &target, &mut q)
                .unwrap_or_else(|e| panic!("{v:?}: {e}"));
            let knee = q[knee_dof(r)];
            assert!(knee > 0.3, "{v:?} ({:?}): knee {knee}", report.method);
            let e = pose_error(r, &leg, &q, &target);
            assert!(e.norm() < 1e-9, "{v:?}: {e}");
        }
    }
}

/// With the hip pitch unable to flex (limits [−0.05, 0.9]) a squat has no bent-knee solution
/// within limits: the numeric solver then returns the hyper-extended one, within limits,
/// rather than failing or stopping on the limit; with the knee limited to bending, it names
/// the hip pitch as the limit in the way.
#[test]
fn a_hyper_extended_knee_only_when_no_bent_one_is_within_limits() {
    let mut urdf = edited_urdf(Variant::HipOffset);
    urdf = set_tag(
        &urdf,
        "l_hip_pitch",
        "<limit",
        r#"<limit lower="-0.05" upper="0.9" effort="200" velocity="10"/>"#,
    );
    let r = Robot::from_urdf_str(&urdf).unwrap();
    let leg = r.leg(&LegSpec::new("left", "l_sole")).unwrap();
    assert!(leg.closed_form_gap().is_some());
    let zero = r.zero_configuration();
    let standing = leg.sole_pose(&r, &Isometry3::identity(), &zero).unwrap();
    let target = Isometry3::translation(0.0, 0.0, 0.04) * standing;
    let mut q = zero.clone();
    q[knee_dof(&r)] = 0.5;
    leg.solve(&r, &Isometry3::identity(), &target, &mut q)
        .unwrap();
    assert!(q[knee_dof(&r)] < -0.2, "knee {}", q[knee_dof(&r)]);
    let e = pose_error(&r, &leg, &q, &target);
    assert!(e.norm() < 1e-9, "{e}");
    let outside = common::joint_outside_limits(&r, &leg, &q, 1e-12);
    assert!(outside.is_none(), "{outside:?}");
    // Knees that cannot hyper-extend: no solution within limits, and the hip pitch is why.
    let urdf = set_tag(
        &urdf,
        "l_knee_pitch",
        "<limit",
        r#"<limit lower="0" upper="2.6" effort="200" velocity="10"/>"#,
    );
    let r = Robot::from_urdf_str(&urdf).unwrap();
    let leg = r.leg(&LegSpec::new("left", "l_sole")).unwrap();
    let mut q = r.zero_configuration();
    let before = q.clone();
    match leg.solve(&r, &Isometry3::identity(), &target, &mut q) {
        Err(KinematicsError::JointLimit { joint, value, .. }) => {
            assert_eq!(joint, "l_hip_pitch");
            assert!(value < -0.05, "{value}");
        }
        other => panic!("expected the hip pitch limit, got {other:?}"),
    }
    assert_eq!(q, before);
}

/// A hip yaw with limits of more than a turn: the answer is the value nearest the previous
/// posture, not one a turn away.
#[test]
fn a_wide_hip_yaw_comes_back_nearest_the_previous_posture() {
    let tau = std::f64::consts::TAU;
    let urdf = set_tag(
        &edited_urdf(Variant::HipOffset),
        "l_hip_yaw",
        "<limit",
        r#"<limit lower="-8" upper="8" effort="200" velocity="10"/>"#,
    );
    let r = Robot::from_urdf_str(&urdf).unwrap();
    let leg = r.leg(&LegSpec::new("left", "l_sole")).unwrap();
    let yaw = r.dof_index("l_hip_yaw").unwrap();
    for prev_yaw in [0.3, 0.3 + tau, 0.3 - tau] {
        let mut prev = r.zero_configuration();
        prev[knee_dof(&r)] = 0.9;
        prev[yaw] = prev_yaw;
        let mut near = prev.clone();
        near[yaw] += 0.2;
        near[knee_dof(&r)] += 0.1;
        let target = leg.sole_pose(&r, &Isometry3::identity(), &near).unwrap();
        let mut q = prev.clone();
        leg.solve(&r, &Isometry3::identity(), &target, &mut q)
            .unwrap();
        assert!(
            (q[yaw] - (prev_yaw + 0.2)).abs() < 1e-8,
            "{} from {prev_yaw}",
            q[yaw]
        );
    }
}

/// A whole squat-and-step sequence solved posture after posture (each from the last), as the
/// generator does: the knee never changes side and every answer is within limits.
#[test]
fn a_sequence_of_postures_keeps_the_knee_bent() {
    for v in [Variant::HipOffset, Variant::AnkleOffset, Variant::Toe] {
        let r = robot(v);
        let leg = left_leg(v, true);
        let zero = r.zero_configuration();
        let standing = leg.sole_pose(r, &Isometry3::identity(), &zero).unwrap();
        let mut q = zero.clone();
        for i in 0..=60 {
            let s = i as f64 / 60.0;
            // Down 15 cm, then forward and back 12 cm, lifted up to 6 cm, turned 0.2 rad.
            let phase = std::f64::consts::TAU * s;
            let target = common::pose(
                0.12 * phase.sin(),
                0.0,
                0.15 * s.min(0.2) / 0.2 + 0.06 * (0.5 * phase).sin().max(0.0),
                0.0,
                0.0,
                0.2 * phase.sin(),
            ) * standing;
            let report = AutoIk::default()
                .solve_local(r, &leg, &target, &mut q)
                .unwrap_or_else(|e| panic!("{v:?} at {i}: {e}"));
            assert_eq!(report.method, IkMethod::DampedLeastSquares);
            // Never hyper-extended; well bent once the squat is down (a leg with a toe may
            // take the first centimetres with the toe and ankle, the knee straight).
            let knee = q[knee_dof(r)];
            assert!(knee >= 0.0, "{v:?} at {i}: knee {knee}");
            if i >= 12 {
                assert!(knee > 0.3, "{v:?} at {i}: knee {knee}");
            }
        }
    }
}

/// The robots/ directory of example-robot-data 6.0.0, from WRENCHWALK_EXAMPLE_ROBOT_DATA.
fn example_robot_data() -> std::path::PathBuf {
    let dir = std::env::var_os("WRENCHWALK_EXAMPLE_ROBOT_DATA").unwrap_or_else(|| {
        panic!(
            "WRENCHWALK_EXAMPLE_ROBOT_DATA is not set: point it at the robots/ directory of \
             example-robot-data 6.0.0 (pip download example-robot-data==6.0.0, unzip, \
             cmeel.prefix/share/example-robot-data/robots)"
        )
    });
    let dir = std::path::PathBuf::from(dir);
    assert!(dir.is_dir(), "{} is not a directory", dir.display());
    dir
}

/// Unitree G1: hip axes that do not meet and ankle axes 1.8 cm apart (no closed form), a knee
/// that may hyper-extend by 5°. From postures with the knee bent, targets near them are solved
/// within limits, bent, and no farther from the previous posture than the configuration that
/// made the target.
#[test]
#[ignore = "needs example-robot-data: CI-only stage (cargo test --workspace --release -- --ignored)"]
fn g1_legs_are_solved_numerically_on_the_bent_branch() {
    let path = example_robot_data().join("g1_description/urdf/g1_29dof_rev_1_0.urdf");
    let r = Robot::from_urdf_file(&path).unwrap();
    for (side, sign) in [("left", 1.0), ("right", -1.0)] {
        // The sole 3.5 cm below the ankle roll joint, 3.5 cm forward of it.
        let spec = LegSpec::new(side, format!("{side}_ankle_roll_link"))
            .with_sole_offset(Isometry3::translation(0.035, 0.0, -0.035));
        let leg = r.leg(&spec).unwrap();
        assert!(
            leg.closed_form_gap().is_some(),
            "{side}: {:?}",
            leg.closed_form_gap()
        );
        let knee = r.dof_index(&format!("{side}_knee_joint")).unwrap();
        let starts = random_starts(&r, 7, 40);
        let mut solved = 0;
        for (i, start) in starts.iter().enumerate() {
            let mut prev = r.zero_configuration();
            for &d in &leg.free_dofs(&r) {
                prev[d] = 0.5 * start[d];
            }
            prev[knee] = 0.4 + 0.05 * i as f64;
            let mut near = prev.clone();
            for (k, &d) in leg.free_dofs(&r).iter().enumerate() {
                let l = r.dof_joint(d).unwrap().limits.unwrap();
                near[d] = (prev[d] + 0.08 * sign * ((k + i) as f64).sin()).clamp(l.lower, l.upper);
            }
            let target = leg.sole_pose(&r, &Isometry3::identity(), &near).unwrap();
            let mut q = prev.clone();
            let report = leg
                .solve(&r, &Isometry3::identity(), &target, &mut q)
                .unwrap_or_else(|e| panic!("{side} {i}: {e}"));
            assert_eq!(report.method, IkMethod::DampedLeastSquares);
            let e = pose_error(&r, &leg, &q, &target);
            assert!(e.norm() < 1e-9, "{side} {i}: {e}");
            assert!(q[knee] > 0.0, "{side} {i}: knee {}", q[knee]);
            for &d in &leg.free_dofs(&r) {
                let l = r.dof_joint(d).unwrap().limits.unwrap();
                assert!(l.contains(q[d], 1e-12), "{side} {i}: dof {d} = {}", q[d]);
            }
            assert!(
                distance(&r, &leg, &q, &prev) <= distance(&r, &leg, &near, &prev) + 1e-9,
                "{side} {i}"
            );
            solved += 1;
        }
        assert_eq!(solved, starts.len());
    }
}
