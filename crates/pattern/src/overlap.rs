//! Whether two soles' footprints (rectangles seen from above, centred on their footholds and
//! turned by their yaw) intersect: two feet cannot stand on one spot.

use wrenchwalk_cone::FlatSole;
use wrenchwalk_terrain::Foothold;

/// Whether the footprints of `sole` at `a` and at `b` share more than a boundary (by the
/// separating-axis test on the four edge directions).
pub(crate) fn footprints_overlap(sole: &FlatSole, a: &Foothold, b: &Foothold) -> bool {
    let (hl, hw) = (0.5 * sole.length(), 0.5 * sole.width());
    let corners = |f: &Foothold| {
        let (s, c) = f.yaw.sin_cos();
        [(hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw)]
            .map(|(u, v)| (f.x + c * u - s * v, f.y + s * u + c * v))
    };
    let (ca, cb) = (corners(a), corners(b));
    let axes = [a.yaw, b.yaw].into_iter().flat_map(|yaw| {
        let (s, c) = yaw.sin_cos();
        [(c, s), (-s, c)]
    });
    let project = |corners: &[(f64, f64); 4], (ux, uy): (f64, f64)| {
        corners
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (x, y)| {
                let p = x * ux + y * uy;
                (lo.min(p), hi.max(p))
            })
    };
    // A micrometre of slack: soles placed edge to edge touch, they do not overlap.
    const SLACK: f64 = 1e-6;
    axes.into_iter().all(|axis| {
        let (a0, a1) = project(&ca, axis);
        let (b0, b1) = project(&cb, axis);
        a0 < b1 - SLACK && b0 < a1 - SLACK
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn side_by_side_feet_do_not_overlap_and_crossed_ones_do() {
        let sole = FlatSole::new(0.31, 0.14).unwrap();
        let left = Foothold::new(0.0, 0.1, 0.0);
        assert!(!footprints_overlap(
            &sole,
            &left,
            &Foothold::new(0.0, -0.1, 0.0)
        ));
        assert!(!footprints_overlap(
            &sole,
            &left,
            &Foothold::new(0.0, -0.04, 0.0)
        ));
        assert!(footprints_overlap(
            &sole,
            &left,
            &Foothold::new(0.0, 0.0, 0.0)
        ));
        assert!(footprints_overlap(
            &sole,
            &left,
            &Foothold::new(0.3, 0.1, 0.0)
        ));
        // Turned a quarter: the right sole's long side now reaches across.
        assert!(footprints_overlap(
            &sole,
            &left,
            &Foothold::new(0.0, -0.1, std::f64::consts::FRAC_PI_2)
        ));
        assert!(!footprints_overlap(
            &sole,
            &left,
            &Foothold::new(0.0, -0.2, std::f64::consts::FRAC_PI_2)
        ));
    }
}
