//! The knee of a leg: the free joint that folds the leg, the angle at which the leg is
//! straight, and which side of straight is bent (the other is hyper-extended).
//!
//! A leg's IK has branches that differ by the knee's side of the straight-leg singularity;
//! both solvers keep the side of the previous posture (bent when it was straight), so that a
//! walk never flips a knee through the singularity.
//!
//! The knee is found from the geometry alone: for each interior free joint `k`, the points
//! `h` on the axis before it and `a` on the axis after it are fixed relative to its own axis;
//! turning joint `k` moves `a` on a circle and changes `|a − h|` by `2 |a⊥| |h⊥|` (the
//! components normal to the axis, from a point on it) between folded and straight. The knee is
//! the joint with the largest such amplitude (thigh × shank; a hip or ankle joint, whose
//! axis passes near the hip or ankle point, has next to none). The leg is straight when `a⊥`
//! points opposite `h⊥`.

use nalgebra::Vector3;

use super::subproblems::sp1;
use crate::model::Limits;

/// Folds within this angle of straight count as straight (on neither side) when a previous
/// posture's side is read: a leg that straight is taken as bent.
pub(crate) const STRAIGHT: f64 = 1e-3;

/// A leg's knee, as found by [`Knee::find`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Knee {
    /// The knee's index among the leg's free joints.
    pub index: usize,
    /// A knee angle at which the leg is straight (any representative modulo 2π).
    pub straight: f64,
    /// `+1` when bending the knee increases its angle, `−1` when it decreases it: the side of
    /// straight where its limits leave more room.
    pub bent: f64,
}

/// Which side of straight a knee angle is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Side {
    /// Folded the way the knee's limits allow most.
    Bent,
    /// Folded the other way.
    Hyper,
}

/// The signed angle about `w` (through `p`) that turns `a` to where it is farthest from `h`,
/// and the amplitude `|a⊥| |h⊥|` of that distance's change; `None` when either point is on
/// the axis.
fn stretch(
    w: &Vector3<f64>,
    p: &Vector3<f64>,
    h: &Vector3<f64>,
    a: &Vector3<f64>,
) -> Option<(f64, f64)> {
    let (u, v) = (a - p, p - h);
    let perp = |x: Vector3<f64>| x - w * w.dot(&x);
    let amplitude = perp(u).norm() * perp(v).norm();
    // Farthest when `a − p` points along `p − h`, i.e. opposite `h − p`.
    sp1(w, &u, &v).map(|angle| (angle, amplitude))
}

/// `x` wrapped into (−π, π].
pub(crate) fn wrap(x: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let y = x - (x / tau).round() * tau;
    if y <= -std::f64::consts::PI {
        y + tau
    } else {
        y
    }
}

impl Knee {
    /// The knee of a chain whose free joints have unit axes `w`, points `r` on them (rotational
    /// where `rotational`), values `values` and limits `limits`, all at one configuration.
    /// `None` when no interior rotational joint folds the chain.
    pub(crate) fn find(
        w: &[Vector3<f64>],
        r: &[Vector3<f64>],
        rotational: &[bool],
        values: &[f64],
        limits: &[Option<Limits>],
    ) -> Option<Self> {
        let n = w.len();
        let (index, offset) = (1..n.saturating_sub(1))
            .filter(|&k| rotational[k])
            .filter_map(|k| {
                stretch(&w[k], &r[k], &r[k - 1], &r[k + 1]).map(|(off, amp)| (k, off, amp))
            })
            .filter(|&(_, _, amp)| amp > 1e-8)
            .max_by(|a, b| a.2.total_cmp(&b.2))
            .map(|(k, off, _)| (k, off))?;
        Some(Self::at(index, values[index] + offset, limits[index]))
    }

    /// The knee at free joint `index` (unit axis `w` through `p`, angle `value`) between the
    /// hip point `h` and the ankle point `a`; `None` when either point is on its axis.
    pub(crate) fn between(
        index: usize,
        (w, p): (&Vector3<f64>, &Vector3<f64>),
        (h, a): (&Vector3<f64>, &Vector3<f64>),
        value: f64,
        limits: Option<Limits>,
    ) -> Option<Self> {
        let (offset, _) = stretch(w, p, h, a)?;
        Some(Self::at(index, value + offset, limits))
    }

    /// The knee at free joint `index`, straight at angle `straight`, with limits `limits`.
    pub(crate) fn at(index: usize, straight: f64, limits: Option<Limits>) -> Self {
        let bent = match limits {
            Some(l) => {
                // The representative of straight nearest the middle of the range.
                let mid = 0.5 * (l.lower + l.upper);
                let s = mid + wrap(straight - mid);
                if l.upper - s >= s - l.lower {
                    1.0
                } else {
                    -1.0
                }
            }
            None => 1.0,
        };
        Self {
            index,
            straight,
            bent,
        }
    }

    /// The knee's fold at angle `value`: how far from straight, positive toward bent, in
    /// (−π, π].
    pub(crate) fn fold(&self, value: f64) -> f64 {
        self.bent * wrap(value - self.straight)
    }

    /// The side the knee is on at `value`, or `None` within `straight` of straight.
    pub(crate) fn side(&self, value: f64, straight: f64) -> Option<Side> {
        let f = self.fold(value);
        if f.abs() <= straight {
            None
        } else if f > 0.0 {
            Some(Side::Bent)
        } else {
            Some(Side::Hyper)
        }
    }

    /// The side to keep from a previous posture's knee angle: its own, or bent when it was
    /// straight.
    pub(crate) fn preferred(&self, previous: f64) -> Side {
        self.side(previous, STRAIGHT).unwrap_or(Side::Bent)
    }

    /// True when a solution's knee angle `value` is on the other side than `side` (a straight
    /// knee is on both).
    pub(crate) fn crosses(&self, value: f64, side: Side) -> bool {
        self.side(value, 1e-9).is_some_and(|s| s != side)
    }

    /// The knee angles on `side` of straight, within half a turn, as an interval near
    /// `near`: `(lower, upper)`.
    pub(crate) fn half(&self, side: Side, near: f64) -> (f64, f64) {
        let s = near + wrap(self.straight - near);
        let toward = match side {
            Side::Bent => self.bent,
            Side::Hyper => -self.bent,
        };
        if toward > 0.0 {
            (s, s + std::f64::consts::PI)
        } else {
            (s - std::f64::consts::PI, s)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_planar_leg_is_straight_at_zero_and_bends_the_way_its_limits_allow() {
        // Hip at the origin, knee 0.4 below, ankle 0.4 below the knee; all axes along y.
        let w = [Vector3::y(); 3];
        let r = [
            Vector3::zeros(),
            Vector3::new(0.0, 0.0, -0.4),
            Vector3::new(0.0, 0.0, -0.8),
        ];
        let lim = |lower, upper| Some(Limits { lower, upper });
        let limits = [None, lim(-0.1, 2.5), None];
        let knee = Knee::find(&w, &r, &[true; 3], &[0.0; 3], &limits).unwrap();
        assert_eq!(knee.index, 1);
        assert!(knee.straight.abs() < 1e-15);
        assert_eq!(knee.bent, 1.0);
        assert_eq!(knee.preferred(0.5), Side::Bent);
        assert_eq!(knee.preferred(-0.05), Side::Hyper);
        assert_eq!(knee.preferred(1e-4), Side::Bent);
        assert!(knee.crosses(-0.05, Side::Bent) && !knee.crosses(0.0, Side::Bent));
        // Read at a bent configuration: the same straight angle.
        let bent_r = [
            r[0],
            r[1],
            r[1] + nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), 0.7) * (r[2] - r[1]),
        ];
        let again = Knee::find(&w, &bent_r, &[true; 3], &[0.0, 0.7, 0.0], &limits).unwrap();
        assert!(again.straight.abs() < 1e-12, "{}", again.straight);
        // A knee whose limits lie below zero bends negatively.
        let mirrored = Knee::at(1, 0.0, lim(-2.5, 0.1));
        assert_eq!(mirrored.bent, -1.0);
        assert_eq!(
            mirrored.half(Side::Bent, -1.0),
            (-std::f64::consts::PI, 0.0)
        );
    }

    #[test]
    fn wrap_is_into_the_half_open_interval() {
        let pi = std::f64::consts::PI;
        assert!((wrap(3.0 * pi) - pi).abs() < 1e-12);
        assert!((wrap(-pi) - pi).abs() < 1e-12);
        assert!((wrap(0.5 + 4.0 * pi) - 0.5).abs() < 1e-12);
    }
}
