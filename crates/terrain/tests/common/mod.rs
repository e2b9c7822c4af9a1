//! Slope runs the terrain tests share: the paper's first slope set and short runs written as
//! `(inclination in degrees, length in m)` pieces.
#![allow(dead_code)] // each test file uses its own part

use nalgebra::Vector3;
use wrenchwalk_terrain::{SlopePiece, SlopeRun, TerrainError};

/// Table 1's first slope set.
pub(crate) const SLOPE_SET_1: [(f64, f64); 7] = [
    (0.0, 0.6),
    (20.0, 0.35),
    (-10.0, 0.4),
    (10.0, 0.4),
    (-15.0, 0.35),
    (-5.0, 0.334),
    (0.0, 0.8),
];

/// A run from `start` along `heading` (rad), `width` wide.
pub(crate) fn run_at(
    start: Vector3<f64>,
    heading: f64,
    width: f64,
    pieces: &[(f64, f64)],
) -> Result<SlopeRun, TerrainError> {
    let pieces = pieces
        .iter()
        .map(|&(d, l)| SlopePiece::degrees(d, l))
        .collect();
    SlopeRun::new(start, heading, width, pieces)
}

/// A 1 m wide run from the origin along +x.
pub(crate) fn run(pieces: &[(f64, f64)]) -> SlopeRun {
    run_at(Vector3::zeros(), 0.0, 1.0, pieces).unwrap()
}
