//! Joint torques of a pattern sample: what `wrenchwalk check` computes per sample (the motion
//! by finite differences, inverse dynamics for the contact wrench, the double-support split,
//! inverse dynamics with the sole wrenches), on the samples of the built-in walk (slope set 1,
//! the fixture robot), single and double support apart; and one recursive Newton–Euler pass
//! alone. `cargo xtask bench` reads criterion's means into `docs/benchmarks.md`.

use std::hint::black_box;

use nalgebra::{DVector, Isometry3};
use wrenchwalk_cone::{Contact, GRAVITY};
use wrenchwalk_distance::AutoProjector;
use wrenchwalk_kinematics::{Robot, RobotMotion};
use wrenchwalk_pattern::{Options, StanceSole, generate_with_body, sample_torques, sampled_motion};

mod common;

/// One sample, ready: its motion and its stance (sole link, contacts).
struct Prepared {
    motion: RobotMotion,
    stance: Vec<(usize, Vec<Contact>)>,
}

fn prepare() -> (Robot, Vec<Prepared>) {
    let (s, robot, body) = common::load("slope-set-1");
    let pattern = generate_with_body(&s, &body, &AutoProjector::default(), &Options::default())
        .unwrap()
        .pattern;
    let soles = [
        s.robot.left_sole.resolve(&robot).unwrap().0,
        s.robot.right_sole.resolve(&robot).unwrap().0,
    ];
    let times: Vec<f64> = pattern.samples.iter().map(|x| x.t).collect();
    let pelvis: Vec<Isometry3<f64>> = pattern.samples.iter().map(|x| x.pelvis).collect();
    let qs: Vec<DVector<f64>> = pattern.samples.iter().map(|x| x.q.clone()).collect();
    let prepared = (0..times.len())
        .map(|k| {
            let sample = &pattern.samples[k];
            let stance = [sample.left_foothold, sample.right_foothold]
                .iter()
                .zip(soles)
                .filter_map(|(f, link)| f.map(|i| (link, pattern.footholds[i].contacts.clone())))
                .collect();
            Prepared {
                motion: sampled_motion(&times, &pelvis, &qs, k).unwrap(),
                stance,
            }
        })
        .collect();
    (robot, prepared)
}

fn main() {
    let mut c = common::criterion(20, 500, 3);
    let (robot, samples) = prepare();
    let projector = AutoProjector::default();
    let mut group = c.benchmark_group("torques");
    for (name, feet) in [("single", 1), ("double", 2)] {
        let chosen: Vec<&Prepared> = samples.iter().filter(|p| p.stance.len() == feet).collect();
        let mut k = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                k = (k + 1) % chosen.len();
                let p = chosen[k];
                let stance: Vec<StanceSole> = p
                    .stance
                    .iter()
                    .map(|(link, contacts)| StanceSole {
                        link: *link,
                        contacts,
                    })
                    .collect();
                black_box(sample_torques(&robot, &projector, &p.motion, &stance).unwrap())
            })
        });
    }
    let mut k = 0;
    group.bench_function("rnea", |b| {
        b.iter(|| {
            k = (k + 1) % samples.len();
            black_box(
                robot
                    .inverse_dynamics(&samples[k].motion, &GRAVITY, &[])
                    .unwrap(),
            )
        })
    });
    group.finish();
    c.final_summary();
}
