//! Proptest strategies shared by the property tests of this crate and those downstream
//! (feature `proptest-support`).

use std::ops::RangeInclusive;

use nalgebra::Vector3;
use proptest::prelude::*;

use crate::contact::Contact;
use crate::wrench::Wrench;

/// A unit vector within `max_tilt` radians of `+z`.
pub fn normal_within(max_tilt: f64) -> impl Strategy<Value = Vector3<f64>> {
    (0.0..=max_tilt, 0.0..std::f64::consts::TAU).prop_map(|(tilt, az): (f64, f64)| {
        Vector3::new(tilt.sin() * az.cos(), tilt.sin() * az.sin(), tilt.cos())
    })
}

/// A contact with position in the cube `[-1, 1]³` m, normal within 60° of vertical and
/// `μ ∈ [0.1, 1.5]`.
pub fn contact() -> impl Strategy<Value = Contact> {
    (
        prop::array::uniform3(-1.0..=1.0f64),
        normal_within(60f64.to_radians()),
        0.1..=1.5f64,
    )
        .prop_map(|(p, n, mu)| {
            Contact::new(Vector3::from(p), n, mu).expect("valid by construction")
        })
}

/// Between `count.start()` and `count.end()` random contacts.
pub fn contacts(count: RangeInclusive<usize>) -> impl Strategy<Value = Vec<Contact>> {
    prop::collection::vec(contact(), count)
}

/// A wrench with components in `[-scale, scale]`.
pub fn wrench(scale: f64) -> impl Strategy<Value = Wrench> {
    prop::array::uniform6(-scale..=scale).prop_map(Wrench::from)
}
