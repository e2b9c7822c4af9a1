//! The query every terrain answers: the first hit of a ray, asked in the surface's own frame
//! and derived in the world frame; heights and normals under a point follow from it.

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::math::Pose;
use parry3d_f64::query::Ray;
use parry3d_f64::shape::SharedShape;

use crate::convert::{from_glam, point_to_glam, to_glam};

/// Where a ray meets a terrain surface (world frame unless a `local` query said otherwise).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceHit {
    /// The point hit, metres.
    pub point: Vector3<f64>,
    /// Unit normal of the surface at that point, turned toward the ray's origin (for a ray cast
    /// down from above: the outward, upward normal).
    pub normal: Vector3<f64>,
    /// Distance along the (unit) ray direction from its origin to the point.
    pub distance: f64,
    /// Which body of the terrain was hit (e.g. the cylinder's index, or the slope run); see each
    /// terrain's documentation.
    pub body: usize,
}

/// A terrain surface: a local-frame ray query, from which the world-frame queries are derived.
///
/// Implementors give the pose of their own frame, the local ray cast and the world height range;
/// [`Surface::cast_ray`], [`Surface::surface_at`], [`Surface::height_at`] and
/// [`Surface::normal_at`] come for free.
pub trait Surface {
    /// The pose of the surface's own frame in the world frame.
    fn pose(&self) -> Isometry3<f64>;

    /// The first hit of a ray from `origin` along `dir` (both in the surface's own frame),
    /// no farther than `max_distance` along the normalised direction.
    fn cast_local_ray(
        &self,
        origin: &Point3<f64>,
        dir: &Vector3<f64>,
        max_distance: f64,
    ) -> Option<SurfaceHit>;

    /// The lowest and highest world z any point of the surface reaches, metres.
    fn height_range(&self) -> (f64, f64);

    /// The first hit of a world-frame ray; `None` for a zero or non-finite direction.
    fn cast_ray(
        &self,
        origin: &Point3<f64>,
        dir: &Vector3<f64>,
        max_distance: f64,
    ) -> Option<SurfaceHit> {
        let n = dir.norm();
        if !(n.is_finite() && n > 0.0 && origin.coords.iter().all(|c| c.is_finite())) {
            return None;
        }
        let pose = self.pose();
        let lo = pose.inverse_transform_point(origin);
        let ld = pose.inverse_transform_vector(&(dir / n));
        self.cast_local_ray(&lo, &ld, max_distance)
            .map(|h| SurfaceHit {
                point: pose.transform_point(&Point3::from(h.point)).coords,
                normal: pose.transform_vector(&h.normal),
                ..h
            })
    }

    /// The topmost surface point above or below `(x, y)` (a vertical ray cast from above the
    /// terrain), with its normal; `None` where there is no terrain or for non-finite input.
    fn surface_at(&self, x: f64, y: f64) -> Option<SurfaceHit> {
        if !(x.is_finite() && y.is_finite()) {
            return None;
        }
        let (lo, hi) = self.height_range();
        let top = hi + 1.0;
        let origin = Point3::new(x, y, top);
        self.cast_ray(&origin, &-Vector3::z(), top - lo + 1.0)
    }

    /// Height of the terrain's top surface at `(x, y)`.
    fn height_at(&self, x: f64, y: f64) -> Option<f64> {
        self.surface_at(x, y).map(|h| h.point.z)
    }

    /// Unit upward normal of the terrain's top surface at `(x, y)`.
    fn normal_at(&self, x: f64, y: f64) -> Option<Vector3<f64>> {
        self.surface_at(x, y).map(|h| h.normal)
    }
}

/// parry shapes placed in a surface's own frame: what every built-in terrain is made of.
#[derive(Clone)]
pub(crate) struct Bodies {
    pub(crate) parts: Vec<(Pose, SharedShape)>,
}

impl std::fmt::Debug for Bodies {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Bodies")
            .field("parts", &self.parts.len())
            .finish()
    }
}

impl Bodies {
    pub(crate) fn new(parts: Vec<(Pose, SharedShape)>) -> Self {
        Self { parts }
    }

    /// The nearest hit over all parts, in the local frame. `dir` must be unit length.
    pub(crate) fn cast(
        &self,
        origin: &Point3<f64>,
        dir: &Vector3<f64>,
        max_distance: f64,
    ) -> Option<SurfaceHit> {
        let ray = Ray::new(point_to_glam(origin), to_glam(dir));
        let mut best: Option<SurfaceHit> = None;
        for (body, (pose, shape)) in self.parts.iter().enumerate() {
            let Some(hit) = shape.cast_ray_and_get_normal(pose, &ray, max_distance, false) else {
                continue;
            };
            let normal = from_glam(hit.normal);
            let len = normal.norm();
            if !(hit.time_of_impact.is_finite() && len > 0.5) {
                continue;
            }
            // Ties (a ray down a shared edge) go to the lower body index: deterministic.
            if best.is_none_or(|b| hit.time_of_impact < b.distance) {
                let point = origin.coords + dir * hit.time_of_impact;
                let mut normal = normal / len;
                if normal.dot(dir) > 0.0 {
                    normal = -normal;
                }
                best = Some(SurfaceHit {
                    point,
                    normal,
                    distance: hit.time_of_impact,
                    body,
                });
            }
        }
        best
    }
}
