//! The torque pictures of `wrenchwalk check --out`, in the style of the paper's Fig. 6: each
//! joint's torque against time, a group of joints (a leg, the rest of the body) per picture,
//! six joints per panel, the swing phases shaded.
//!
//! Where every joint of a panel has an effort limit the panel draws `τ / limit` (signed), with
//! the limits ±1 as dashed lines, so that joints of different strengths compare; otherwise it
//! draws `τ` in N·m (N for a prismatic joint) with each joint's ±limit dashed in its colour.

use crate::plot::{PALETTE, Plot, stack};

/// One joint's torque against time.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueSeries {
    /// The joint's name.
    pub joint: String,
    /// Its effort limit, N·m (or N), when the URDF gives one.
    pub limit: Option<f64>,
    /// `[t, τ]` per sample, s and N·m (or N).
    pub points: Vec<[f64; 2]>,
}

/// How many joints one panel draws (the palette's size: one colour each).
pub const JOINTS_PER_PANEL: usize = PALETTE.len();

/// Shading of the swing phases.
const SWING_SHADE: &str = "#999999";
/// The ±1 lines of a panel of ratios.
const LIMIT_LINE: &str = "#444444";

/// The picture of one group of joints: `title` names the walk and the group; `swings` are the
/// `[start, end]` times of the swing phases, shaded. One panel per [`JOINTS_PER_PANEL`]
/// joints, stacked.
pub fn torque_plot(title: &str, series: &[TorqueSeries], swings: &[[f64; 2]]) -> String {
    let chunks: Vec<&[TorqueSeries]> = series.chunks(JOINTS_PER_PANEL).collect();
    let panels: Vec<Plot> = chunks
        .iter()
        .enumerate()
        .map(|(i, chunk)| {
            let part = if chunks.len() > 1 {
                format!(" ({} of {})", i + 1, chunks.len())
            } else {
                String::new()
            };
            panel(&format!("{title}{part}"), chunk, swings)
        })
        .collect();
    if panels.is_empty() {
        return Plot::new(format!("{title}: no joints"), 760.0, 120.0).to_svg();
    }
    stack(&panels)
}

/// One panel: up to [`JOINTS_PER_PANEL`] joints.
fn panel(title: &str, series: &[TorqueSeries], swings: &[[f64; 2]]) -> Plot {
    let ratios = series.iter().all(|s| s.limit.is_some_and(|l| l > 0.0));
    let y_label = if ratios {
        "τ / effort limit"
    } else {
        "τ (N·m)"
    };
    let mut p = Plot::new(title, 1000.0, 320.0)
        .labels("t (s)", y_label)
        .legend_outside(230.0);
    let scale = |s: &TorqueSeries| if ratios { s.limit.unwrap_or(1.0) } else { 1.0 };
    // The vertical extent the shading covers: the data and the limit lines.
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in series {
        for p in &s.points {
            let y = p[1] / scale(s);
            if y.is_finite() {
                lo = lo.min(y);
                hi = hi.max(y);
            }
        }
        if let Some(l) = s.limit {
            let l = l / scale(s);
            lo = lo.min(-l);
            hi = hi.max(l);
        }
    }
    if !(lo.is_finite() && hi.is_finite()) {
        (lo, hi) = (-1.0, 1.0);
    }
    for [a, b] in swings {
        p.polygon(
            vec![[*a, lo], [*b, lo], [*b, hi], [*a, hi]],
            SWING_SHADE,
            "none",
            0.15,
        );
    }
    let (t0, t1) = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p[0]))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), t| {
            (a.min(t), b.max(t))
        });
    if ratios {
        for y in [-1.0, 1.0] {
            p.line(vec![[t0, y], [t1, y]], LIMIT_LINE, 1.0, true);
        }
    }
    for (s, color) in series.iter().zip(PALETTE) {
        let scaled: Vec<[f64; 2]> = s.points.iter().map(|q| [q[0], q[1] / scale(s)]).collect();
        let points = envelope(&scaled, [t0, t1]);
        p.line(points, color, 1.3, false);
        if !ratios && let Some(l) = s.limit {
            for y in [-l, l] {
                p.line(vec![[t0, y], [t1, y]], color, 0.8, true);
            }
        }
        let name = match s.limit {
            Some(l) => format!("{} ({l} N·m)", s.joint),
            None => format!("{} (no limit)", s.joint),
        };
        p.legend(name, color, false);
    }
    p.legend(
        if ratios {
            "±effort limit"
        } else {
            "±effort limits"
        },
        LIMIT_LINE,
        true,
    );
    p.legend("swing (shaded)", SWING_SHADE, false);
    p
}

/// How many time buckets a panel's line keeps (two points each): about one per pixel.
const BUCKETS: usize = 700;

/// The points of a line thinned for drawing: per time bucket of `span`, its lowest and its
/// highest point in time order, so that no peak is lost (every sample when there are fewer
/// than two per bucket).
fn envelope(points: &[[f64; 2]], [t0, t1]: [f64; 2]) -> Vec<[f64; 2]> {
    if points.len() <= 2 * BUCKETS || !(t1 > t0) {
        return points.to_vec();
    }
    let bucket = |t: f64| (((t - t0) / (t1 - t0) * BUCKETS as f64) as usize).min(BUCKETS - 1);
    let mut out = Vec::with_capacity(2 * BUCKETS);
    let mut k = 0;
    while k < points.len() {
        let b = bucket(points[k][0]);
        let start = k;
        while k < points.len() && bucket(points[k][0]) == b {
            k += 1;
        }
        let chunk = &points[start..k];
        let low = chunk
            .iter()
            .enumerate()
            .min_by(|x, y| x.1[1].total_cmp(&y.1[1]))
            .map_or(0, |(i, _)| i);
        let high = chunk
            .iter()
            .enumerate()
            .max_by(|x, y| x.1[1].total_cmp(&y.1[1]))
            .map_or(0, |(i, _)| i);
        let (a, b) = (low.min(high), low.max(high));
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(joint: &str, limit: Option<f64>, amplitude: f64) -> TorqueSeries {
        TorqueSeries {
            joint: joint.into(),
            limit,
            points: (0..50)
                .map(|k| {
                    let t = 0.1 * f64::from(k);
                    [t, amplitude * t.sin()]
                })
                .collect(),
        }
    }

    #[test]
    fn ratios_where_every_joint_has_a_limit_newton_metres_otherwise() {
        let both = [
            series("knee", Some(200.0), 150.0),
            series("hip", Some(100.0), 50.0),
        ];
        let svg = torque_plot("walk: left leg", &both, &[[1.0, 2.0]]);
        assert!(svg.contains("τ / effort limit"), "{svg}");
        assert!(svg.contains("knee (200 N·m)") && svg.contains("swing (shaded)"));
        assert_eq!(svg, torque_plot("walk: left leg", &both, &[[1.0, 2.0]]));
        let mixed = [
            series("knee", Some(200.0), 150.0),
            series("wrist", None, 1.0),
        ];
        let svg = torque_plot("walk: rest", &mixed, &[]);
        assert!(
            svg.contains("τ (N·m)") && svg.contains("wrist (no limit)"),
            "{svg}"
        );
        // One swing shaded, two limit lines, two joints.
        let svg = torque_plot("walk: left leg", &both, &[[1.0, 2.0]]);
        assert_eq!(svg.matches("<polygon").count(), 1);
        assert_eq!(svg.matches("<polyline").count(), 4);
    }

    #[test]
    fn the_envelope_keeps_every_peak_and_the_time_order() {
        let points: Vec<[f64; 2]> = (0..20_000)
            .map(|k| {
                let t = 1e-3 * f64::from(k);
                [t, (37.0 * t).sin() + if k == 12_345 { 5.0 } else { 0.0 }]
            })
            .collect();
        let thin = envelope(&points, [0.0, 20.0]);
        assert!(thin.len() <= 2 * BUCKETS, "{}", thin.len());
        assert!(thin.windows(2).all(|w| w[0][0] < w[1][0]));
        let max = |p: &[[f64; 2]]| p.iter().map(|q| q[1]).fold(f64::NEG_INFINITY, f64::max);
        let min = |p: &[[f64; 2]]| p.iter().map(|q| q[1]).fold(f64::INFINITY, f64::min);
        assert_eq!(max(&thin), max(&points));
        assert_eq!(min(&thin), min(&points));
        assert!(thin.contains(&points[12_345]));
        // Few points: all of them.
        assert_eq!(envelope(&points[..100], [0.0, 0.1]), points[..100].to_vec());
    }

    #[test]
    fn more_joints_than_colours_go_to_further_panels() {
        let many: Vec<TorqueSeries> = (0..JOINTS_PER_PANEL + 2)
            .map(|k| series(&format!("j{k}"), Some(10.0), 1.0))
            .collect();
        let svg = torque_plot("walk: rest", &many, &[]);
        assert!(
            svg.contains("(1 of 2)") && svg.contains("(2 of 2)"),
            "{svg}"
        );
        assert!(svg.contains(&format!("j{}", JOINTS_PER_PANEL + 1)));
    }
}
