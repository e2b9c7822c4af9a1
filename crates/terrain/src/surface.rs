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

/// A ray in a surface's own frame, as [`Surface::cast_local_ray`] takes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalRay {
    /// Where the ray starts.
    pub origin: Point3<f64>,
    /// Its unit direction.
    pub dir: Vector3<f64>,
    /// How far along `dir` a hit may be.
    pub max_distance: f64,
}

/// A terrain surface: a local-frame ray query, from which the world-frame queries are derived.
///
/// Implementors give the pose of their own frame, the local ray cast and the world height range;
/// [`Surface::cast_ray`], [`Surface::surface_at`], [`Surface::height_at`] and
/// [`Surface::normal_at`] come for free.
pub trait Surface {
    /// The pose of the surface's own frame in the world frame.
    fn pose(&self) -> Isometry3<f64>;

    /// The first hit of `ray` (in the surface's own frame).
    fn cast_local_ray(&self, ray: &LocalRay) -> Option<SurfaceHit>;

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
        let ray = LocalRay {
            origin: pose.inverse_transform_point(origin),
            dir: pose.inverse_transform_vector(&(dir / n)),
            max_distance,
        };
        self.cast_local_ray(&ray).map(|h| SurfaceHit {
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

    /// The nearest hit over all parts, in the local frame.
    pub(crate) fn cast(&self, local: &LocalRay) -> Option<SurfaceHit> {
        let (origin, dir, max_distance) = (&local.origin, &local.dir, local.max_distance);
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

/// A terrain made of [`Bodies`] in its own frame. Saying which bodies, where the frame is
/// (the world frame unless told) and the world height range makes it a [`Surface`]: the ray
/// cast is the bodies'.
pub(crate) trait OnBodies {
    /// The parry bodies, in the terrain's own frame.
    fn bodies(&self) -> &Bodies;

    /// The pose of the terrain's own frame in the world frame.
    fn frame(&self) -> Isometry3<f64> {
        Isometry3::identity()
    }

    /// The lowest and highest world z the terrain reaches, metres.
    fn z_range(&self) -> (f64, f64);
}

impl<T: OnBodies> Surface for T {
    fn pose(&self) -> Isometry3<f64> {
        self.frame()
    }

    fn cast_local_ray(&self, ray: &LocalRay) -> Option<SurfaceHit> {
        self.bodies().cast(ray)
    }

    fn height_range(&self) -> (f64, f64) {
        self.z_range()
    }
}
