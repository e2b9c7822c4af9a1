//! Shared helpers for the distance crate's integration tests.
#![allow(dead_code)]

use nalgebra::Vector3;
use proptest::prelude::*;
use wrenchwalk_cone::strategies;
use wrenchwalk_cone::{Contact, FrictionModel, Wrench, WrenchCone};

/// A random cone (1–16 contacts as the issue prescribes) and a query point that is inside,
/// near the boundary or far outside: a conic combination of generators plus noise of a random
/// size.
pub(crate) fn cone_and_point(model: FrictionModel) -> impl Strategy<Value = (WrenchCone, Wrench)> {
    (
        strategies::contacts(1..=16),
        any::<u64>(),
        0.0..=1.0f64,
        -3.0..=1.0f64,
    )
        .prop_map(move |(contacts, seed, inside_weight, log_noise)| {
            let cone = WrenchCone::about_centroid(&contacts, model).expect("valid contacts");
            let mut rng = SplitMix(seed);
            let mut p = Wrench::zeros();
            for fr in cone.frames() {
                let angle = rng.uniform(0.0, std::f64::consts::TAU);
                let f = fr.n
                    + fr.reach
                        * rng.uniform(0.0, 1.0)
                        * (angle.cos() * fr.t1 + angle.sin() * fr.t2);
                p += inside_weight * rng.uniform(0.0, 1.0) * fr.wrench_of(&f);
            }
            let noise = Wrench::from_fn(|_, _| rng.uniform(-1.0, 1.0)) * 10f64.powf(log_noise);
            (cone, p + noise)
        })
}

/// Small deterministic generator so strategies stay reproducible from one seed.
pub(crate) struct SplitMix(pub u64);

impl SplitMix {
    pub(crate) fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Four corners of a `length × width` rectangle at height `z` with normal `+z`.
pub(crate) fn flat_sole(cx: f64, cy: f64, length: f64, width: f64, mu: f64) -> Vec<Contact> {
    [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
        .iter()
        .map(|&(sx, sy)| {
            Contact::new(
                Vector3::new(cx + sx * length / 2.0, cy + sy * width / 2.0, 0.0),
                Vector3::z(),
                mu,
            )
            .unwrap()
        })
        .collect()
}
