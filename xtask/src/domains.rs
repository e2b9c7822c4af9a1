//! Static CoM domains (paper §5) of simple contact sets, against their closed forms:
//! `docs/figures/static-domains.svg` and the table of `docs/algorithm.md`.
//!
//! One flat sole's domain is its rectangle. On a plane inclined `α` (toes up), with `μ ≥ tan α`,
//! the weight is held only by a vertical resultant through the CoM, which must pierce the sole:
//! the domain is the sole's vertical projection, `0.31 cos α × 0.14` m; past the friction angle
//! it is empty. Two flat soles give the convex hull of both. Two soles on 30° planes facing each
//! other (a V) are each steeper than the friction angle, so each alone holds nothing, yet
//! together their forces can cancel sideways: a domain that no per-foot (or ZMP) test finds.

use std::fmt::Write as _;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector2};
use wrenchwalk_cone::{Contact, FlatSole};
use wrenchwalk_distance::AutoProjector;
use wrenchwalk_io::plot::{PALETTE, Plot, stack};
use wrenchwalk_pattern::{StaticDomain, static_domain};

use crate::generated::GeneratedFile;

/// This generator, as generated files name it.
const SOURCE: &str = "xtask/src/domains.rs";
const MASS: f64 = 75.0;
const MU: f64 = 0.5;
/// The number `K` of ray directions: the scenarios' default.
const DIRECTIONS: usize = 64;
const SOLE: (f64, f64) = (0.31, 0.14);

/// A sole centred at `(0, y, 0)`, rolled `roll` about x and pitched `pitch` about y (negative:
/// toes up).
fn sole_pose(y: f64, roll_deg: f64, pitch_deg: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(0.0, y, 0.0),
        UnitQuaternion::from_euler_angles(roll_deg.to_radians(), pitch_deg.to_radians(), 0.0),
    )
}

/// One case: a contact set, how it is described, and its closed-form extents if known.
struct Case {
    label: String,
    soles: Vec<Isometry3<f64>>,
    /// `(half length along x, y range)` of the closed form, `None` when empty, absent when
    /// there is no closed form.
    analytic: Option<Option<(f64, [f64; 2])>>,
}

impl Case {
    fn contacts(&self) -> Result<Vec<Contact>, String> {
        let sole = FlatSole::new(SOLE.0, SOLE.1).map_err(|e| e.to_string())?;
        sole.contacts_at(&self.soles, MU).map_err(|e| e.to_string())
    }

    fn domain(&self) -> Result<Option<StaticDomain>, String> {
        static_domain(
            &AutoProjector::default(),
            &self.contacts()?,
            MASS,
            DIRECTIONS,
        )
        .map_err(|e| format!("{}: {e}", self.label))
    }
}

/// The slopes of the single-sole cases, degrees; 27° is past the friction angle (26.57°).
const SLOPES: [f64; 5] = [0.0, 10.0, 20.0, 26.0, 27.0];

fn cases() -> Vec<Case> {
    let half = 0.5 * SOLE.0;
    let mut cases: Vec<Case> = SLOPES
        .iter()
        .map(|&deg| Case {
            label: format!("one sole on a {deg:.0}° slope (toes up)"),
            soles: vec![sole_pose(0.0, 0.0, -deg)],
            analytic: Some(
                (deg.to_radians().tan() <= MU)
                    .then(|| (half * deg.to_radians().cos(), [-0.07, 0.07])),
            ),
        })
        .collect();
    cases.push(Case {
        label: "two flat soles, 0.2 m apart".into(),
        soles: vec![sole_pose(0.1, 0.0, 0.0), sole_pose(-0.1, 0.0, 0.0)],
        analytic: Some(Some((half, [-0.17, 0.17]))),
    });
    cases.push(Case {
        label: "two soles on 30° slopes facing each other".into(),
        soles: vec![sole_pose(0.15, 30.0, 0.0), sole_pose(-0.15, -30.0, 0.0)],
        analytic: None,
    });
    cases
}

fn extents(d: &StaticDomain) -> ([f64; 2], [f64; 2]) {
    let fold = |k: usize| {
        d.polygon
            .iter()
            .fold([f64::INFINITY, f64::NEG_INFINITY], |r, v| {
                [r[0].min(v[k]), r[1].max(v[k])]
            })
    };
    (fold(0), fold(1))
}

/// The table: each case's computed domain beside its closed form.
fn table(cases: &[Case], domains: &[Option<StaticDomain>]) -> String {
    let mut s = format!(
        "| contacts (μ = {MU}, {MASS} kg) | computed: x range (m) | y range (m) | area (m²) | closed form: x range | y range | area |\n\
         |---|---|---|---:|---|---|---:|\n"
    );
    let range = |r: [f64; 2]| format!("[{:+.4}, {:+.4}]", r[0], r[1]);
    for (c, d) in cases.iter().zip(domains) {
        let computed = match d {
            Some(d) => {
                let (x, y) = extents(d);
                format!("{} | {} | {:.4}", range(x), range(y), d.area())
            }
            None => "empty | | ".into(),
        };
        let analytic = match c.analytic {
            Some(Some((hx, y))) => format!(
                "{} | {} | {:.4}",
                range([-hx, hx]),
                range(y),
                2.0 * hx * (y[1] - y[0])
            ),
            Some(None) => "empty | | ".into(),
            None => "no closed form | | ".into(),
        };
        let _ = writeln!(s, "| {} | {computed} | {analytic} |", c.label);
    }
    let _ = write!(
        s,
        "\nThe computed polygon is the hull of the boundary points of K = {DIRECTIONS} rays, so \
         it is inscribed in the true domain: the extents along the rays at 0°, 90°, 180° and \
         270° are exact, the area a little short. The last row's soles, each alone: {}.",
        alone_summary()
    );
    s
}

/// What each of the V's soles holds alone (the point of that row).
fn alone_summary() -> String {
    let v = cases().pop().map(|c| c.soles).unwrap_or_default();
    let verdicts: Vec<String> = v
        .iter()
        .map(|pose| {
            let case = Case {
                label: String::new(),
                soles: vec![*pose],
                analytic: None,
            };
            match case.domain() {
                Ok(None) => "empty".to_string(),
                Ok(Some(d)) => format!("area {:.4} m²", d.area()),
                Err(e) => e,
            }
        })
        .collect();
    verdicts.join(" and ")
}

fn outline(pose: &Isometry3<f64>) -> Vec<[f64; 2]> {
    FlatSole::new(SOLE.0, SOLE.1)
        .map(|s| s.corners(pose).iter().map(|c| [c.x, c.y]).collect())
        .unwrap_or_default()
}

fn polygon(d: &StaticDomain) -> Vec<[f64; 2]> {
    d.polygon
        .iter()
        .map(|v: &Vector2<f64>| [v.x, v.y])
        .collect()
}

/// The figure: one sole on slopes, and two soles flat or in a V.
fn figure(cases: &[Case], domains: &[Option<StaticDomain>]) -> String {
    let mut one = Plot::new(
        "one sole, μ = 0.5: static CoM domain (top view) as the slope under it steepens",
        760.0,
        260.0,
    )
    .labels("x (m)", "y (m)")
    .equal_aspect();
    one.polygon(
        outline(&sole_pose(0.0, 0.0, 0.0)),
        "#eeeeee",
        "#888888",
        0.5,
    );
    for (k, (&deg, d)) in SLOPES.iter().zip(domains).enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        match d {
            Some(d) => one.polygon(polygon(d), color, color, 0.0).legend(
                format!("{deg:.0}°"),
                color,
                false,
            ),
            None => one.legend(format!("{deg:.0}°: empty"), color, true),
        };
    }
    one.legend("the sole", "#888888", false);
    // Room on the right for the legend.
    one.marker([0.3, 0.0], 0.0, "#ffffff");
    let mut two = Plot::new(
        "two soles (grey): flat side by side (left), on 30° slopes facing each other (right)",
        760.0,
        360.0,
    )
    .labels("x (m)", "y (m)")
    .equal_aspect();
    let pairs = cases[SLOPES.len()..].iter().zip(&domains[SLOPES.len()..]);
    for (k, (c, d)) in pairs.enumerate() {
        let color = PALETTE[(k + 2) % PALETTE.len()];
        // Side by side: the flat pair shifted left, the V right.
        let dx = if k == 0 { -0.2 } else { 0.2 };
        let shift = |pts: Vec<[f64; 2]>| pts.into_iter().map(|p| [p[0] + dx, p[1]]).collect();
        for pose in &c.soles {
            two.polygon(shift(outline(pose)), "#dddddd", "#888888", 0.5);
        }
        if let Some(d) = d {
            two.polygon(shift(polygon(d)), color, color, 0.3);
        }
        two.legend(if k == 0 { "flat pair" } else { "30° V" }, color, false);
    }
    two.marker([0.65, 0.0], 0.0, "#ffffff");
    stack(&[one, two])
}

/// The figure and the table spliced into `docs/algorithm.md`.
pub(crate) fn docs(root: &std::path::Path) -> Result<Vec<GeneratedFile>, String> {
    let cases = cases();
    let domains = cases
        .iter()
        .map(Case::domain)
        .collect::<Result<Vec<_>, _>>()?;
    Ok(vec![
        GeneratedFile::svg(
            "docs/figures/static-domains.svg",
            &figure(&cases, &domains),
            "docs",
            SOURCE,
        ),
        crate::generated::splice(
            root,
            "docs/algorithm.md",
            "static-domains",
            SOURCE,
            &table(&cases, &domains),
        )?,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn computed_domains_match_their_closed_forms() {
        for c in cases() {
            let d = c.domain().unwrap();
            match (c.analytic, &d) {
                (Some(None), None) | (None, Some(_)) => {}
                (Some(Some((hx, y))), Some(d)) => {
                    // Rays along ±x and ±y are among the K directions: the extents are exact.
                    let (dx, dy) = extents(d);
                    for (got, want) in [(dx, [-hx, hx]), (dy, y)] {
                        assert!((got[0] - want[0]).abs() < 1e-6, "{}: {got:?}", c.label);
                        assert!((got[1] - want[1]).abs() < 1e-6, "{}: {got:?}", c.label);
                    }
                }
                (want, got) => panic!("{}: expected {want:?}, got {got:?}", c.label),
            }
        }
        // The V: each sole alone holds nothing, both together a domain between them.
        assert_eq!(alone_summary(), "empty and empty");
        let v = cases().pop().unwrap().domain().unwrap().unwrap();
        assert!(v.contains(&Vector2::zeros(), 0.0) && v.area() > 0.0);
    }
}
