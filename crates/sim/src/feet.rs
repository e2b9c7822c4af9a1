//! What the feet do during a replay: how far a foot in support slides from where it landed,
//! and whether a swinging foot strikes the terrain before its planned landing.

use nalgebra::{Isometry3, Vector3};

use crate::reference::Reference;
use crate::report::{FootSlip, SwingStrike};

/// Which feet are in support at time `t`: those of the sample starting the segment.
pub(crate) fn support_at(reference: &Reference, t: f64) -> [bool; 2] {
    let (i, s) = reference.segment(t);
    if s >= 1.0 {
        reference.support[i + 1]
    } else {
        reference.support[i]
    }
}

/// Foot slip bookkeeping for one foot.
#[derive(Debug, Default)]
pub(crate) struct SlipTracker {
    /// The sole's pose at touch-down, while the foot is in support.
    anchor: Option<Isometry3<f64>>,
    /// The slip measured so far.
    pub slip: FootSlip,
}

impl SlipTracker {
    /// Measures the sole at `sole` against where it landed, if the foot is in support, at
    /// reference time `t`.
    pub(crate) fn update(&mut self, in_support: bool, sole: &Isometry3<f64>, t: f64) {
        if !in_support {
            self.anchor = None;
            return;
        }
        let anchor = *self.anchor.get_or_insert_with(|| {
            self.slip.supports += 1;
            *sole
        });
        let d = sole.translation.vector - anchor.translation.vector;
        let slid = (d.x * d.x + d.y * d.y).sqrt();
        if slid > self.slip.max {
            self.slip.max = slid;
            self.slip.worst_support = self.slip.supports;
            self.slip.time = t;
        }
        let rel = anchor.rotation.inverse() * sole.rotation;
        let x = rel * Vector3::x();
        self.slip.max_yaw = self.slip.max_yaw.max(x.y.atan2(x.x).abs());
    }
}

/// Per foot and sample: the time of the next sample (this one included) with the foot in
/// support, infinite when it never lands again.
fn next_touchdowns(reference: &Reference) -> Vec<[f64; 2]> {
    let mut next = vec![[f64::INFINITY; 2]; reference.len()];
    let mut ahead = [f64::INFINITY; 2];
    for k in (0..reference.len()).rev() {
        for side in 0..2 {
            if reference.support[k][side] {
                ahead[side] = reference.times[k];
            }
        }
        next[k] = ahead;
    }
    next
}

/// Swing strikes: a swinging foot back on the terrain after it left it. Keeps, per foot, the
/// strike longest before its planned landing.
pub(crate) struct StrikeWatch {
    touchdowns: Vec<[f64; 2]>,
    /// Per foot: it has left the terrain since its last support.
    airborne: [bool; 2],
    /// Per foot, the strike longest before its planned landing so far.
    pub strikes: [Option<SwingStrike>; 2],
}

impl StrikeWatch {
    /// A watch over the reference's swings, nothing struck yet.
    pub(crate) fn new(reference: &Reference) -> Self {
        StrikeWatch {
            touchdowns: next_touchdowns(reference),
            airborne: [false; 2],
            strikes: [None, None],
        }
    }

    /// Updates the feet at time `t`, in support as `support`, with the links `touching` the
    /// terrain (link, foot).
    pub(crate) fn update(
        &mut self,
        reference: &Reference,
        t: f64,
        support: [bool; 2],
        touching: &[(usize, Option<usize>)],
    ) {
        let (i, _) = reference.segment(t);
        for side in 0..2 {
            let down = touching.iter().any(|&(_, foot)| foot == Some(side));
            if support[side] {
                self.airborne[side] = false;
            } else if !down {
                self.airborne[side] = true;
            } else if self.airborne[side] {
                let lead = self.touchdowns[i][side] - t;
                if self.strikes[side].is_none_or(|s: SwingStrike| lead > s.lead) {
                    self.strikes[side] = Some(SwingStrike { time: t, lead });
                }
            }
        }
    }
}
