//! Minimal, deterministic SVG plots: line charts and 2-D drawings with axes.
//!
//! Written by hand rather than with a plotting crate so that output is byte-identical across
//! runs (figures are committed and checked by `cargo xtask docs --check`) and the build stays
//! light. Coordinates are data units; the plot maps them to pixels.

use std::fmt::Write as _;

/// A colour as an SVG colour string, e.g. `"#1f77b4"`.
pub type Color = &'static str;

/// A qualitative palette for series.
pub const PALETTE: [Color; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
];

#[derive(Debug, Clone)]
enum Item {
    Line {
        points: Vec<[f64; 2]>,
        color: Color,
        width: f64,
        dashed: bool,
    },
    Polygon {
        points: Vec<[f64; 2]>,
        fill: Color,
        stroke: Color,
        opacity: f64,
    },
    Marker {
        at: [f64; 2],
        radius_px: f64,
        color: Color,
    },
    Label {
        at: [f64; 2],
        text: String,
        color: Color,
    },
}

/// One panel: a title, axis labels, items drawn in data coordinates, and a legend.
#[derive(Debug, Clone)]
pub struct Plot {
    title: String,
    x_label: String,
    y_label: String,
    equal_aspect: bool,
    width: f64,
    height: f64,
    items: Vec<Item>,
    legend: Vec<(String, Color, bool)>,
    /// Pixels right of the plot area kept for the legend (0: the legend is drawn inside).
    legend_margin: f64,
}

impl Plot {
    /// An empty plot of `width × height` pixels.
    pub fn new(title: impl Into<String>, width: f64, height: f64) -> Self {
        Self {
            title: title.into(),
            x_label: String::new(),
            y_label: String::new(),
            equal_aspect: false,
            width,
            height,
            items: Vec::new(),
            legend: Vec::new(),
            legend_margin: 0.0,
        }
    }

    /// Draws the legend in a column `width` pixels wide right of the plot area (which
    /// narrows by as much) instead of inside it, over the data.
    pub fn legend_outside(mut self, width: f64) -> Self {
        self.legend_margin = width.max(0.0);
        self
    }

    /// Sets the axis labels.
    pub fn labels(mut self, x: impl Into<String>, y: impl Into<String>) -> Self {
        self.x_label = x.into();
        self.y_label = y.into();
        self
    }

    /// Uses the same scale on both axes (for drawings, top and side views).
    pub fn equal_aspect(mut self) -> Self {
        self.equal_aspect = true;
        self
    }

    /// A polyline.
    pub fn line(
        &mut self,
        points: Vec<[f64; 2]>,
        color: Color,
        width: f64,
        dashed: bool,
    ) -> &mut Self {
        self.items.push(Item::Line {
            points,
            color,
            width,
            dashed,
        });
        self
    }

    /// A closed polygon.
    pub fn polygon(
        &mut self,
        points: Vec<[f64; 2]>,
        fill: Color,
        stroke: Color,
        opacity: f64,
    ) -> &mut Self {
        self.items.push(Item::Polygon {
            points,
            fill,
            stroke,
            opacity,
        });
        self
    }

    /// A dot of a fixed pixel radius.
    pub fn marker(&mut self, at: [f64; 2], radius_px: f64, color: Color) -> &mut Self {
        self.items.push(Item::Marker {
            at,
            radius_px,
            color,
        });
        self
    }

    /// A text label anchored at a data point.
    pub fn label(&mut self, at: [f64; 2], text: impl Into<String>, color: Color) -> &mut Self {
        self.items.push(Item::Label {
            at,
            text: text.into(),
            color,
        });
        self
    }

    /// A legend entry.
    pub fn legend(&mut self, text: impl Into<String>, color: Color, dashed: bool) -> &mut Self {
        self.legend.push((text.into(), color, dashed));
        self
    }

    fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        let mut take = |p: &[f64; 2]| {
            for k in 0..2 {
                if p[k].is_finite() {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
        };
        for item in &self.items {
            match item {
                Item::Line { points, .. } | Item::Polygon { points, .. } => {
                    points.iter().for_each(&mut take)
                }
                Item::Marker { at, .. } | Item::Label { at, .. } => take(at),
            }
        }
        for k in 0..2 {
            if !lo[k].is_finite() {
                lo[k] = 0.0;
                hi[k] = 1.0;
            }
            let span = (hi[k] - lo[k]).max(1e-9);
            lo[k] -= 0.05 * span;
            hi[k] += 0.05 * span;
        }
        (lo, hi)
    }

    /// Renders the plot as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#,
            w = self.width,
            h = self.height
        );
        s.push_str(&self.panel_body(0.0, 0.0));
        s.push_str("</svg>\n");
        s
    }

    /// The panel's SVG elements, offset by `(dx, dy)` pixels (for stacking panels).
    fn panel_body(&self, dx: f64, dy: f64) -> String {
        let mut s = String::new();
        let (ml, mr, mt, mb) = (62.0, 16.0 + self.legend_margin, 28.0, 42.0);
        let (pw, ph) = (self.width - ml - mr, self.height - mt - mb);
        let (mut lo, mut hi) = self.bounds();
        if self.equal_aspect {
            let sx = (hi[0] - lo[0]) / pw;
            let sy = (hi[1] - lo[1]) / ph;
            let scale = sx.max(sy);
            for (k, extent) in [(0, pw), (1, ph)] {
                let mid = 0.5 * (lo[k] + hi[k]);
                lo[k] = mid - 0.5 * scale * extent;
                hi[k] = mid + 0.5 * scale * extent;
            }
        }
        let px = |x: f64| dx + ml + (x - lo[0]) / (hi[0] - lo[0]) * pw;
        let py = |y: f64| dy + mt + (hi[1] - y) / (hi[1] - lo[1]) * ph;
        let pts = |points: &[[f64; 2]]| {
            points
                .iter()
                .filter(|p| p[0].is_finite() && p[1].is_finite())
                .map(|p| format!("{:.2},{:.2}", px(p[0]), py(p[1])))
                .collect::<Vec<_>>()
                .join(" ")
        };
        let _ = writeln!(
            s,
            r##"<rect x="{:.2}" y="{:.2}" width="{pw:.2}" height="{ph:.2}" fill="#ffffff" stroke="#444444"/>"##,
            dx + ml,
            dy + mt
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="middle" font-size="14">{}</text>"#,
            dx + ml + pw / 2.0,
            dy + 18.0,
            escape(&self.title)
        );
        for (k, (a, b)) in [(0, (lo[0], hi[0])), (1, (lo[1], hi[1]))] {
            for t in ticks(a, b) {
                if k == 0 {
                    let x = px(t);
                    let _ = writeln!(
                        s,
                        r##"<line x1="{x:.2}" y1="{:.2}" x2="{x:.2}" y2="{:.2}" stroke="#dddddd"/><text x="{x:.2}" y="{:.2}" text-anchor="middle">{}</text>"##,
                        dy + mt,
                        dy + mt + ph,
                        dy + mt + ph + 14.0,
                        fmt_tick(t)
                    );
                } else {
                    let y = py(t);
                    let _ = writeln!(
                        s,
                        r##"<line x1="{:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#dddddd"/><text x="{:.2}" y="{:.2}" text-anchor="end">{}</text>"##,
                        dx + ml,
                        dx + ml + pw,
                        dx + ml - 4.0,
                        y + 4.0,
                        fmt_tick(t)
                    );
                }
            }
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
            dx + ml + pw / 2.0,
            dy + self.height - 8.0,
            escape(&self.x_label)
        );
        let _ = writeln!(
            s,
            r#"<text transform="translate({:.2},{:.2}) rotate(-90)" text-anchor="middle">{}</text>"#,
            dx + 14.0,
            dy + mt + ph / 2.0,
            escape(&self.y_label)
        );
        for item in &self.items {
            match item {
                Item::Polygon {
                    points,
                    fill,
                    stroke,
                    opacity,
                } => {
                    let _ = writeln!(
                        s,
                        r#"<polygon points="{}" fill="{fill}" fill-opacity="{opacity:.2}" stroke="{stroke}"/>"#,
                        pts(points)
                    );
                }
                Item::Line {
                    points,
                    color,
                    width,
                    dashed,
                } => {
                    let dash = if *dashed {
                        r#" stroke-dasharray="6,4""#
                    } else {
                        ""
                    };
                    let _ = writeln!(
                        s,
                        r#"<polyline points="{}" fill="none" stroke="{color}" stroke-width="{width:.2}"{dash}/>"#,
                        pts(points)
                    );
                }
                Item::Marker {
                    at,
                    radius_px,
                    color,
                } => {
                    let _ = writeln!(
                        s,
                        r#"<circle cx="{:.2}" cy="{:.2}" r="{radius_px:.2}" fill="{color}"/>"#,
                        px(at[0]),
                        py(at[1])
                    );
                }
                Item::Label { at, text, color } => {
                    let _ = writeln!(
                        s,
                        r#"<text x="{:.2}" y="{:.2}" fill="{color}" font-size="10">{}</text>"#,
                        px(at[0]) + 3.0,
                        py(at[1]) - 3.0,
                        escape(text)
                    );
                }
            }
        }
        for (i, (text, color, dashed)) in self.legend.iter().enumerate() {
            let y = dy + mt + 14.0 + 16.0 * i as f64;
            let x = if self.legend_margin > 0.0 {
                dx + ml + pw + 12.0
            } else {
                dx + ml + pw - 150.0
            };
            let dash = if *dashed {
                r#" stroke-dasharray="6,4""#
            } else {
                ""
            };
            let _ = writeln!(
                s,
                r#"<line x1="{x:.2}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="{color}" stroke-width="2"{dash}/><text x="{:.2}" y="{:.2}">{}</text>"#,
                x + 24.0,
                x + 30.0,
                y + 4.0,
                escape(text)
            );
        }
        s
    }
}

/// Three panels stacked in one SVG, one per axis (x, y, z) of a quantity against time, as the
/// paper's Fig. 6; `draw(axis, panel)` adds each panel's lines and legend.
pub fn xyz_against_time(title: &str, what: &str, mut draw: impl FnMut(usize, &mut Plot)) -> String {
    let panels: Vec<Plot> = ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(axis, name)| {
            let mut p = Plot::new(format!("{title}: {what} {name}"), 760.0, 220.0)
                .labels("t (s)", format!("{name} (m)"));
            draw(axis, &mut p);
            p
        })
        .collect();
    stack(&panels)
}

/// Several plots stacked vertically in one SVG (e.g. CoM x, y, z against time).
pub fn stack(plots: &[Plot]) -> String {
    let width = plots.iter().map(|p| p.width).fold(0.0, f64::max);
    let height: f64 = plots.iter().map(|p| p.height).sum();
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="12">"#
    );
    let mut y = 0.0;
    for p in plots {
        s.push_str(&p.panel_body(0.0, y));
        y += p.height;
    }
    s.push_str("</svg>\n");
    s
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Round tick positions covering `[a, b]`: steps of 1, 2 or 5 times a power of ten.
fn ticks(a: f64, b: f64) -> Vec<f64> {
    let span = b - a;
    if !(span > 0.0 && span.is_finite()) {
        return Vec::new();
    }
    let raw = span / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (a / step).ceil() as i64;
    let last = (b / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

fn fmt_tick(t: f64) -> String {
    let s = format!("{t:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svg_is_deterministic_and_contains_items() {
        let mut p = Plot::new("t", 400.0, 300.0).labels("x", "y");
        p.line(vec![[0.0, 0.0], [1.0, 1.0]], PALETTE[0], 1.5, true)
            .polygon(
                vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]],
                PALETTE[1],
                "#000000",
                0.3,
            )
            .marker([0.5, 0.5], 2.0, PALETTE[2])
            .legend("a & b", PALETTE[0], true);
        let a = p.to_svg();
        assert_eq!(a, p.to_svg());
        assert!(a.starts_with("<svg") && a.trim_end().ends_with("</svg>"));
        assert!(a.contains("<polyline") && a.contains("<polygon") && a.contains("<circle"));
        assert!(a.contains("a &amp; b"));
    }

    #[test]
    fn ticks_are_round() {
        let t = ticks(0.0, 1.0);
        assert_eq!(t.len(), 6);
        assert!(
            t.iter()
                .enumerate()
                .all(|(k, v)| (v - 0.2 * k as f64).abs() < 1e-12)
        );
        assert!(ticks(1.0, 1.0).is_empty());
    }
}

/// The convex hull of points in the plane, counter-clockwise from the lowest-leftmost point
/// (Andrew's monotone chain; duplicates and collinear boundary points dropped): the outline of a
/// shape's projection, for drawing it from above or from the side.
pub fn convex_hull(mut points: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    points.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    points.dedup();
    if points.len() < 3 {
        return points;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    // The lower chain left to right, then the upper chain right to left, each without its
    // last point (the next chain's first).
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * points.len());
    for chain in [points.clone(), points.into_iter().rev().collect()] {
        let start = hull.len();
        for p in chain {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod hull_tests {
    use super::convex_hull;

    #[test]
    fn the_hull_of_a_square_with_inner_and_edge_points_is_its_corners_counter_clockwise() {
        let points = vec![
            [1.0, 1.0],
            [0.0, 0.0],
            [0.5, 0.5],
            [1.0, 0.0],
            [0.5, 0.0],
            [0.0, 1.0],
            [0.0, 0.0],
        ];
        assert_eq!(
            convex_hull(points),
            vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
        );
        assert_eq!(convex_hull(vec![[2.0, 1.0], [2.0, 1.0]]), vec![[2.0, 1.0]]);
    }
}
