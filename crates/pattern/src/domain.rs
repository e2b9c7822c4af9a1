//! The statically stable CoM domain over a set of contacts (paper §5).
//!
//! With the CoM at `p0 = p̄0 + ρ (cos θ e_x + sin θ e_y)` (eq. 7) the demand `−w_G(p0)` moves
//! along the ray `−w̄_G − ρ w_k` with `w_k = [0; (cos θ e_x + sin θ e_y) × M g]`. Its interval
//! `[ρL, ρU]` in `W_c` gives the domain's boundary along direction `θ`; over `K` directions the
//! boundary points span the domain, their convex hull. A vertical force's moment depends only
//! on its line of action, so the domain does not depend on the CoM height: it is computed once
//! per set of contacts.

use nalgebra::{Vector2, Vector3};
use wrenchwalk_cone::{Contact, FrictionModel, GRAVITY, Wrench, WrenchCone, static_demand, wrench};
use wrenchwalk_distance::{ConeProjector, RayHint, RayInterval, RaySettings, ray_interval_warm};

use crate::error::PatternError;

/// Beyond this radius (m) an unbounded direction is clipped: contacts that can hold the CoM
/// anywhere along a direction (walls, say) give a domain wider than any robot.
pub const UNBOUNDED_RADIUS: f64 = 10.0;

/// The statically stable CoM region in the horizontal plane (world x, y).
#[derive(Debug, Clone, PartialEq)]
pub struct StaticDomain {
    /// The point the rays start from (xy of `p̄0`): the contacts' centroid.
    pub interior: Vector2<f64>,
    /// The boundary, counter-clockwise, without repetition (the convex hull of the rays'
    /// boundary points).
    pub polygon: Vec<Vector2<f64>>,
    /// The target CoM of Algorithm 1, line 3: the polygon's area centroid (paper §5: "the
    /// center of the stable domain"), deep inside for a convex polygon.
    pub center: Vector2<f64>,
    /// Whether some direction was unbounded and clipped at [`UNBOUNDED_RADIUS`].
    pub clipped: bool,
}

impl StaticDomain {
    /// Whether `p` lies in the polygon (boundary included, to `tol` metres).
    pub fn contains(&self, p: &Vector2<f64>, tol: f64) -> bool {
        let n = self.polygon.len();
        if n < 3 {
            return false;
        }
        (0..n).all(|i| {
            let a = self.polygon[i];
            let b = self.polygon[(i + 1) % n];
            let edge = b - a;
            let len = edge.norm();
            len == 0.0 || (edge.x * (p.y - a.y) - edge.y * (p.x - a.x)) / len >= -tol
        })
    }

    /// The polygon's area, m².
    pub fn area(&self) -> f64 {
        shoelace(&self.polygon).0
    }
}

/// The static domain of `contacts` for a robot of `mass`, sampled along `directions` rays.
/// `Ok(None)` when no CoM position is statically stable (a slope steeper than the friction
/// angle, say).
pub fn static_domain<P: ConeProjector + ?Sized>(
    projector: &P,
    contacts: &[Contact],
    mass: f64,
    directions: usize,
) -> Result<Option<StaticDomain>, PatternError> {
    if directions < 3 {
        return Err(PatternError::InvalidParameter {
            name: "directions",
            message: format!("needs at least 3 ray directions, got {directions}"),
        });
    }
    let cone = WrenchCone::about_centroid(contacts, FrictionModel::Exact)?;
    let c = cone.reference();
    // Any height works; one metre above the contacts keeps the numbers round.
    let start = Vector3::new(c.x, c.y, c.z + 1.0);
    let origin = static_demand(mass, &start, &c)?;
    let weight = mass * GRAVITY;
    let mut points = Vec::with_capacity(2 * directions);
    let mut clipped = false;
    // Neighbouring directions' rays are close: each hands the next its exit (see `RayHint`).
    let mut hint = RayHint::default();
    for k in 0..directions {
        let theta = std::f64::consts::TAU * k as f64 / directions as f64;
        let e = Vector3::new(theta.cos(), theta.sin(), 0.0);
        let w_k: Wrench = wrench(Vector3::zeros(), e.cross(&weight));
        let settings = RaySettings::default();
        let (lo, hi) =
            match ray_interval_warm(projector, &cone, &origin, &(-w_k), &settings, &mut hint)? {
                RayInterval::Empty { .. } => continue,
                RayInterval::Bounded { min, max } => (min, max),
                RayInterval::Unbounded { min } => {
                    clipped = true;
                    (min, UNBOUNDED_RADIUS)
                }
            };
        let dir = Vector2::new(e.x, e.y);
        let base = Vector2::new(c.x, c.y);
        points.push(base + hi.min(UNBOUNDED_RADIUS) * dir);
        if lo > 0.0 {
            points.push(base + lo.min(UNBOUNDED_RADIUS) * dir);
        }
    }
    let polygon = convex_hull(points);
    if polygon.len() < 3 {
        return Ok(None);
    }
    let (area, centroid) = shoelace(&polygon);
    if !(area > 0.0) {
        return Ok(None);
    }
    Ok(Some(StaticDomain {
        interior: Vector2::new(c.x, c.y),
        polygon,
        center: centroid,
        clipped,
    }))
}

/// Andrew's monotone chain: the convex hull, counter-clockwise, collinear points dropped.
fn convex_hull(mut points: Vec<Vector2<f64>>) -> Vec<Vector2<f64>> {
    // Sort on coordinates rounded to a nanometre: points on one vertical edge that differ in x
    // by round-off must sort by y, or the chain zigzags and drops corners.
    let key = |p: &Vector2<f64>| ((p.x * 1e9).round() as i64, (p.y * 1e9).round() as i64);
    points.sort_by_key(key);
    points.dedup_by(|a, b| key(a) == key(b));
    if points.len() < 3 {
        return points;
    }
    let cross = |o: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>| {
        (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
    };
    let mut hull: Vec<Vector2<f64>> = Vec::with_capacity(2 * points.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Vector2<f64>>> = if pass == 0 {
            Box::new(points.iter())
        } else {
            Box::new(points.iter().rev())
        };
        for p in iter {
            while hull.len() >= start + 2
                && cross(&hull[hull.len() - 2], &hull[hull.len() - 1], p) <= 1e-15
            {
                hull.pop();
            }
            hull.push(*p);
        }
        hull.pop();
    }
    hull
}

/// Signed area and area centroid of a simple polygon.
fn shoelace(polygon: &[Vector2<f64>]) -> (f64, Vector2<f64>) {
    let n = polygon.len();
    let (mut area2, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (a, b) = (polygon[i], polygon[(i + 1) % n]);
        let cross = a.x * b.y - b.x * a.y;
        area2 += cross;
        cx += (a.x + b.x) * cross;
        cy += (a.y + b.y) * cross;
    }
    if area2 == 0.0 {
        return (0.0, Vector2::zeros());
    }
    (
        0.5 * area2,
        Vector2::new(cx / (3.0 * area2), cy / (3.0 * area2)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Isometry3, Translation3, UnitQuaternion};
    use wrenchwalk_cone::FlatSole;
    use wrenchwalk_distance::AutoProjector;

    fn sole(pose: Isometry3<f64>, mu: f64) -> Vec<Contact> {
        FlatSole::new(0.31, 0.14)
            .unwrap()
            .contacts(&pose, mu)
            .unwrap()
            .to_vec()
    }

    #[test]
    fn flat_sole_domain_is_the_sole_rectangle() {
        let pose = Isometry3::from_parts(
            Translation3::new(1.0, 0.5, 0.2),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 0.4),
        );
        let contacts = sole(pose, 0.5);
        let d = static_domain(&AutoProjector::default(), &contacts, 75.0, 64)
            .unwrap()
            .unwrap();
        // Every sole corner is a boundary point (rays through corners are among the 64 only
        // approximately, so compare the hull with the rectangle by area and containment).
        let rect = 0.31 * 0.14;
        assert!(
            d.area() <= rect + 1e-9 && d.area() > 0.95 * rect,
            "area {}",
            d.area()
        );
        for p in &d.polygon {
            let local = pose.inverse_transform_point(&nalgebra::Point3::new(p.x, p.y, 0.2));
            assert!(
                local.x.abs() <= 0.155 + 1e-7 && local.y.abs() <= 0.07 + 1e-7,
                "{local:?}"
            );
        }
        assert!((d.center - Vector2::new(1.0, 0.5)).norm() < 1e-3);
    }

    #[test]
    fn steep_slope_has_no_domain() {
        let steep = Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_euler_angles(0.0, 0.5, 0.0),
        );
        assert!(
            static_domain(&AutoProjector::default(), &sole(steep, 0.5), 75.0, 32)
                .unwrap()
                .is_none()
        );
    }

    #[test]
    fn domain_does_not_depend_on_mass() {
        let contacts = sole(Isometry3::identity(), 0.5);
        let a = static_domain(&AutoProjector::default(), &contacts, 75.0, 32)
            .unwrap()
            .unwrap();
        let b = static_domain(&AutoProjector::default(), &contacts, 3.0, 32)
            .unwrap()
            .unwrap();
        // Boundary points are located to the ray walk's accuracy: a micrometre is plenty.
        assert!((a.area() - b.area()).abs() < 1e-6 * a.area());
        for p in &a.polygon {
            assert!(b.contains(p, 1e-6), "{p:?}");
        }
    }
}
