//! Leg IK: the numeric solver (damped least squares) against the closed form, on the fixture
//! robot's left leg (which both cover) for targets near a previous posture as a walk poses
//! them (every joint moved up to 0.01 rad from it) and farther (0.1 rad), and the numeric
//! solver on a leg the closed form does not cover (the fixture with its hip pitch joint 2 cm
//! below the other hip axes). One solve per iteration, cycling through 64 (posture, target)
//! pairs; criterion's means are read by `cargo xtask bench` for `docs/benchmarks.md`.

use std::hint::black_box;

use nalgebra::{DVector, Isometry3};
use wrenchwalk_kinematics::{AutoIk, ClosedForm, DampedLeastSquares, Leg, LegIk, LegSpec, Robot};

mod common;

const PAIRS: usize = 64;

/// The fixture robot's URDF, with its left hip pitch joint 2 cm lower when `offset`.
fn urdf(offset: bool) -> String {
    let text = std::fs::read_to_string(format!(
        "{}/../fixtures/robots/paper_humanoid.urdf",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    if !offset {
        return text;
    }
    let start = text.find("<joint name=\"l_hip_pitch\"").unwrap();
    let t0 = start + text[start..].find("<origin").unwrap();
    let t1 = t0 + text[t0..].find("/>").unwrap() + 2;
    format!(
        "{}<origin xyz=\"0 0 -0.02\" rpy=\"0 0 0\"/>{}",
        &text[..t0],
        &text[t1..]
    )
}

/// `PAIRS` previous postures (knee bent, other leg joints spread over their ranges) and the
/// sole targets of configurations `step` rad away in every leg joint.
fn pairs(robot: &Robot, leg: &Leg, step: f64) -> Vec<(DVector<f64>, Isometry3<f64>)> {
    let dofs = leg.free_dofs(robot);
    (0..PAIRS)
        .map(|i| {
            let mut prev = robot.zero_configuration();
            for (k, &d) in dofs.iter().enumerate() {
                let l = robot.dof_joint(d).unwrap().limits.unwrap();
                let f = 0.35 + 0.3 * (((i * 7 + k * 3) % 11) as f64 / 10.0);
                prev[d] = l.lower + f * (l.upper - l.lower);
            }
            let mut near = prev.clone();
            for (k, &d) in dofs.iter().enumerate() {
                near[d] += step * ((i + 2 * k) as f64).sin();
            }
            let target = leg.sole_pose(robot, &Isometry3::identity(), &near).unwrap();
            (prev, target)
        })
        .collect()
}

fn main() {
    let mut c = common::criterion(20, 300, 2);
    let mut group = c.benchmark_group("ik");
    let fixture = Robot::from_urdf_str(&urdf(false)).unwrap();
    let offset = Robot::from_urdf_str(&urdf(true)).unwrap();
    let spec = LegSpec::new("left", "l_sole");
    let leg = fixture.leg(&spec).unwrap();
    let offset_leg = offset.leg(&spec).unwrap();
    assert!(leg.closed_form_gap().is_none() && offset_leg.closed_form_gap().is_some());
    let (closed_form, numeric, auto) =
        (ClosedForm, DampedLeastSquares::default(), AutoIk::default());
    let mut cases: Vec<(String, &Robot, &Leg, f64, &dyn LegIk)> = Vec::new();
    for (distance, step) in [("near", 0.01), ("far", 0.1)] {
        let solvers: [(&str, &dyn LegIk); 2] =
            [("closed_form", &closed_form), ("numeric", &numeric)];
        for (solver_name, solver) in solvers {
            cases.push((
                format!("{solver_name}/{distance}"),
                &fixture,
                &leg,
                step,
                solver,
            ));
        }
    }
    cases.push((
        "numeric_hip_offset/near".into(),
        &offset,
        &offset_leg,
        0.01,
        &auto,
    ));
    for (name, robot, leg, step, solver) in cases {
        let pairs = pairs(robot, leg, step);
        // Every pair is solvable: a failing solve would time an error path.
        for (prev, target) in &pairs {
            solver
                .solve_local(robot, leg, target, &mut prev.clone())
                .unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        let mut i = 0;
        group.bench_function(&name, |b| {
            b.iter(|| {
                let (prev, target) = &pairs[i % PAIRS];
                i += 1;
                let mut q = prev.clone();
                black_box(solver.solve_local(robot, leg, target, &mut q).unwrap());
                q
            })
        });
    }
    group.finish();
    c.final_summary();
}
