//! Where a ray `R = {w0 + λ ū | λ ≥ 0}` enters and leaves a wrench cone (paper §7, eq. 10–11).
//!
//! From a point `w_k` outside the cone with nearest point `v_k`, the supporting hyperplane
//! through `v_k` with normal `w_k − v_k` meets the ray at
//! `λ_{k+1} = λ_k − ‖w_k − v_k‖² / ūᵀ(w_k − v_k)` when `ūᵀ(w_k − v_k) < 0`; the iterates stay
//! outside the cone and converge to the entry point from below. The exit point is reached the
//! same way walking back from a point beyond it. When `ūᵀ(w_k − v_k) ≥ 0` the ray misses the
//! cone, and a separating hyperplane proves it. Works on any [`ConeProjector`].

use wrenchwalk_cone::{Wrench, WrenchCone};

use crate::error::{DistanceError, ensure_finite};
use crate::magnitude::magnitude;
use crate::projection::ConeProjector;
use crate::ray_exit::Exit;
use crate::recentre::Recentred;
use crate::warm::WarmStart;

/// The set `{λ ≥ 0 | w0 + λ ū ∈ W_c}`: an interval, possibly empty, possibly unbounded.
///
/// `min` is approached from outside the cone, so it is a lower bound of the true entry point
/// within the stated tolerance; likewise `max` is an upper bound of the true exit point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RayInterval {
    /// The ray misses the cone. `separator` `d` proves it: `d ∈ W_c°` (so `⟨d, w⟩ ≤ 0` on the
    /// cone) while `⟨d, w0⟩ > 0` and `⟨d, ū⟩ ≥ 0` (so `⟨d, ·⟩ > 0` along the whole ray).
    Empty {
        /// The normal of the separating hyperplane through the origin.
        separator: Wrench,
    },
    /// `[min, max]`.
    Bounded {
        /// Entry point `λmin ≥ 0`.
        min: f64,
        /// Exit point `λmax ≥ λmin`.
        max: f64,
    },
    /// `[min, ∞)`: `ū` itself lies in the cone.
    Unbounded {
        /// Entry point `λmin ≥ 0`.
        min: f64,
    },
}

impl RayInterval {
    /// `λmin`, or `None` when empty.
    pub fn min(&self) -> Option<f64> {
        match *self {
            RayInterval::Empty { .. } => None,
            RayInterval::Bounded { min, .. } | RayInterval::Unbounded { min } => Some(min),
        }
    }

    /// `λmax`: `None` when empty, `Some(f64::INFINITY)` when unbounded.
    pub fn max(&self) -> Option<f64> {
        match *self {
            RayInterval::Empty { .. } => None,
            RayInterval::Bounded { max, .. } => Some(max),
            RayInterval::Unbounded { .. } => Some(f64::INFINITY),
        }
    }

    /// The room the ray leaves from its origin: `λmax`, infinite when unbounded, none (0) when
    /// the ray misses the cone.
    pub fn room(&self) -> f64 {
        self.max().unwrap_or(0.0)
    }

    /// Whether the ray misses the cone.
    pub fn is_empty(&self) -> bool {
        matches!(self, RayInterval::Empty { .. })
    }
}

/// Tolerances of the ray iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RaySettings {
    /// An iterate counts as on the boundary when its distance to the cone is at most this
    /// times its norm (never below the projector's [`ConeProjector::resolution`]).
    pub tolerance: f64,
    /// Cap on the projections per end point.
    pub max_steps: usize,
    /// Finish the walk to each end point by Newton's method on its optimality conditions,
    /// started from the active set of a probe near it or of the previous ray's
    /// ([`RayHint`]), and kept only when its certificate holds (a separator beyond the exit,
    /// forces at it); the exit walk then also starts at the bound the direction's projection
    /// gives. On by default: a ray warm-started along a CoM transfer costs a tenth of the
    /// plain walk's, and the end points are exact where the walk alone may stop up to a few
    /// 1e-6 short, inside the cone. Off, the plain walk of eq. (10)–(11), for comparison.
    pub newton: bool,
}

impl Default for RaySettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-10,
            max_steps: 200,
            newton: true,
        }
    }
}

/// The ray interval with default settings. See [`ray_interval_with`].
pub fn ray_interval<P: ConeProjector + ?Sized>(
    projector: &P,
    cone: &WrenchCone,
    origin: &Wrench,
    direction: &Wrench,
) -> Result<RayInterval, DistanceError> {
    ray_interval_with(projector, cone, origin, direction, &RaySettings::default())
}

/// `{λ ≥ 0 | origin + λ direction ∈ cone}` by the iteration of eq. (10)–(11). `λ` is in units
/// of `direction` as given (not normalised). Wrenches have moments about `cone.reference()`.
pub fn ray_interval_with<P: ConeProjector + ?Sized>(
    projector: &P,
    cone: &WrenchCone,
    origin: &Wrench,
    direction: &Wrench,
    settings: &RaySettings,
) -> Result<RayInterval, DistanceError> {
    ray_interval_hinted(projector, cone, origin, direction, settings, None)
}

/// As [`ray_interval_with`], with a guess of `λmax` (the previous time step's, say). When the
/// point just beyond the guess is outside the cone, the exit walk starts there, which takes one
/// or two projections instead of about ten, and the interval is known to be bounded. A wrong
/// guess costs one projection and changes no answer.
pub fn ray_interval_hinted<P: ConeProjector + ?Sized>(
    projector: &P,
    cone: &WrenchCone,
    origin: &Wrench,
    direction: &Wrench,
    settings: &RaySettings,
    max_hint: Option<f64>,
) -> Result<RayInterval, DistanceError> {
    let mut hint = RayHint {
        max: max_hint,
        ..RayHint::default()
    };
    ray_interval_warm(projector, cone, origin, direction, settings, &mut hint)
}

/// What one ray interval hands the next along a sequence of nearby rays on one cone (one per
/// time step of a CoM transfer): a guess of `λmax`, the active sets of its entry and exit
/// projections, which warm-start the next ones, and the exit's certificate (its separator,
/// `λmax` and each contact's force), which Newton's method continues to the next ray's exit
/// without a projection when the contacts' roles hold (see [`RaySettings::newton`]). A wrong
/// hint costs a projection or two and changes no answer.
///
/// ```
/// use nalgebra::{Isometry3, Vector3};
/// use wrenchwalk_cone::{FlatSole, FrictionModel, WrenchCone, linear_inertia_wrench, static_demand};
/// use wrenchwalk_distance::{RayHint, RaySettings, ZhengChew, ray_interval, ray_interval_warm};
///
/// let contacts = FlatSole::new(0.31, 0.14)?.contacts(&Isometry3::identity(), 0.5)?;
/// let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact)?;
/// let mut hint = RayHint::default();
/// for i in 0..5 {
///     // The CoM moving forward over the sole: how hard can it accelerate forward?
///     let com = Vector3::new(-0.05 + 0.01 * f64::from(i), 0.0, 0.8);
///     let origin = static_demand(75.0, &com, &cone.reference())?;
///     let push = linear_inertia_wrench(75.0, &com, &Vector3::x(), &cone.reference())?;
///     let warm = ray_interval_warm(&ZhengChew::default(), &cone, &origin, &push,
///                                  &RaySettings::default(), &mut hint)?;
///     let cold = ray_interval(&ZhengChew::default(), &cone, &origin, &push)?;
///     assert!((warm.max().unwrap() - cold.max().unwrap()).abs() < 1e-6);
/// }
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RayHint {
    /// A guess of the next `λmax`, in units of the direction as given (see
    /// [`ray_interval_hinted`]); after a call, that call's `λmax` when bounded, else `None`.
    pub max: Option<f64>,
    entry: WarmStart,
    exit: WarmStart,
    /// How far off the last guess was, relative: the next walk starts a few times that beyond
    /// its guess (at most [`HINT_SLACK`]), close enough to the exit to save a projection.
    miss: Option<f64>,
    /// The last exit's certificate, which Newton continues to the next ray's exit (see the
    /// `ray_exit` module).
    pub(crate) newton: Exit,
    /// The last entry's certificate, likewise (an entry is the exit of the reversed ray).
    newton_entry: Exit,
}

/// As [`ray_interval_hinted`], carrying warm starts from the previous ray in `hint`, which it
/// updates for the next.
pub fn ray_interval_warm<P: ConeProjector + ?Sized>(
    projector: &P,
    cone: &WrenchCone,
    origin: &Wrench,
    direction: &Wrench,
    settings: &RaySettings,
    hint: &mut RayHint,
) -> Result<RayInterval, DistanceError> {
    let guess = hint.max;
    checked_ray(origin, direction)?;
    // About the contacts' centroid (see the `recentre` module): λ is the same for the ray's
    // image, a separator maps back. Both ends are divided by one factor, which changes no λ
    // and keeps every square the walk forms far from overflow.
    let local = Recentred::new(cone, false)?;
    let (origin, direction) = unit_ray(&local.wrench(origin), &local.wrench(direction))?;
    let length = magnitude(&direction);
    let u = direction / length;
    let walker = Walker {
        projector,
        cone: local.cone(),
        origin: &origin,
        u: &u,
        tol: settings.tolerance.max(projector.resolution()),
        max_steps: settings.max_steps,
        scale: magnitude(&origin),
        newton: settings.newton,
    };
    let answer = match walker.walk(length, hint)? {
        RayInterval::Empty { separator } => RayInterval::Empty {
            separator: local.dual_back(&separator),
        },
        other => other,
    };
    finite_interval(&answer)?;
    hint.max = match answer {
        RayInterval::Bounded { max, .. } => Some(max),
        _ => None,
    };
    hint.miss = match (guess, hint.max) {
        (Some(g), Some(m)) if m > 0.0 => Some(((g - m) / m).abs()),
        _ => None,
    };
    Ok(answer)
}

impl<P: ConeProjector + ?Sized> Walker<'_, P> {
    /// The walk along the ray (direction of length `length`), entry then exit, with the warm
    /// starts and guess in `hint`.
    fn walk(&self, length: f64, hint: &mut RayHint) -> Result<RayInterval, DistanceError> {
        let mut warm = std::mem::take(&mut hint.entry);
        let entry = self.entry(&mut warm, &mut hint.newton_entry);
        hint.entry = warm.clone();
        let min = match entry? {
            Entry::Found(min) => min,
            Entry::Missed(separator) => return Ok(RayInterval::Empty { separator }),
        };
        // The last exit continued to this ray's: no exit probe at all when it is certified.
        if self.newton
            && let Some(max) = hint
                .newton
                .solve(self.cone, self.origin, self.u, min, self.tol)
        {
            return Ok(RayInterval::Bounded {
                min: min / length,
                max: max / length,
            });
        }
        // The exit probes start from the last exit's generators when there are any.
        if !hint.exit.is_empty() {
            warm = std::mem::take(&mut hint.exit);
        }
        let slack = hint
            .miss
            .map_or(HINT_SLACK, |m| (4.0 * m).clamp(MIN_HINT_SLACK, HINT_SLACK));
        let answer = exit_from(
            self,
            length,
            min,
            hint.max,
            slack,
            &mut warm,
            &mut hint.newton,
        );
        hint.exit = warm;
        answer
    }
}

/// The rest of the walk once the entry `min` is known: from just beyond the hint when that
/// point is outside, else from far enough out, after testing for an unbounded interval.
fn exit_from<P: ConeProjector + ?Sized>(
    walker: &Walker<'_, P>,
    length: f64,
    min: f64,
    max_hint: Option<f64>,
    slack: f64,
    warm: &mut WarmStart,
    newton: &mut Exit,
) -> Result<RayInterval, DistanceError> {
    if let Some(hint) = max_hint.filter(|h| h.is_finite() && *h >= 0.0) {
        let start = (hint * length * (1.0 + slack)).max(min + slack * (min + walker.scale));
        let first = walker.probe(start, warm)?;
        if !first.on_boundary {
            // A point beyond the entry is outside: the interval is bounded, its exit below.
            let max = walker.exit_probed(start, first, min, warm, newton)?;
            return Ok(RayInterval::Bounded {
                min: min / length,
                max: max / length,
            });
        }
    }
    // Unbounded exactly when ū is in the cone.
    let u = walker.u;
    let pu = walker.projector.project(walker.cone, u)?;
    if pu.is_inside(u) {
        return Ok(RayInterval::Unbounded { min: min / length });
    }
    let w_min = walker.origin + min * u;
    if magnitude(&w_min) == 0.0 {
        // The ray enters at the apex and ū points outside: the interval is one point.
        return Ok(RayInterval::Bounded {
            min: min / length,
            max: min / length,
        });
    }
    // dist(w_min + t ū) ≥ t·dist(ū) − ‖w_min‖, so this far out the ray is outside the cone.
    let mut far = min + 2.0 * magnitude(&w_min) / pu.distance;
    // Nearer: the residual of ū's projection is polar, so no point of the ray beyond its
    // hyperplane through the origin is in the cone (the bound a first hyperplane step from
    // `far` would reach; a hair further, to start outside).
    let d_u = u - pu.nearest;
    let bound = -d_u.dot(walker.origin) / d_u.dot(u);
    if walker.newton && bound.is_finite() && bound > min {
        far = far.min(bound * (1.0 + 1e-9) + 1e-12 * walker.scale);
    }
    let first = walker.probe(far, warm)?;
    let max = walker.exit_probed(far, first, min, warm, newton)?;
    Ok(RayInterval::Bounded {
        min: min / length,
        max: max / length,
    })
}

/// Steps shorter than this (relative to `λ` plus the ray's natural scale `‖w0‖/‖ū‖`) mean
/// the walk has reached the boundary to the projector's resolution.
const STALL: f64 = 1e-13;

/// Checks a ray's origin and direction: finite, the direction non-zero.
pub(crate) fn checked_ray(origin: &Wrench, direction: &Wrench) -> Result<(), DistanceError> {
    ensure_finite(origin, "ray origin")?;
    ensure_finite(direction, "ray direction")?;
    if direction.amax() > 0.0 {
        Ok(())
    } else {
        Err(DistanceError::ZeroDirection)
    }
}

/// The ray's two ends divided by the larger of their norms (which changes no `λ`), so that
/// the squares the walk forms neither overflow nor underflow whatever their size.
pub(crate) fn unit_ray(
    origin: &Wrench,
    direction: &Wrench,
) -> Result<(Wrench, Wrench), DistanceError> {
    let size = magnitude(origin).max(magnitude(direction));
    if !size.is_finite() {
        return Err(DistanceError::Overflow { what: "ray" });
    }
    // Ordinary sizes are left alone, so that ordinary answers keep their bits.
    let size = if (1e-100..=1e100).contains(&size) {
        1.0
    } else {
        size
    };
    let (w0, u) = (origin / size, direction / size);
    if u.amax() > 0.0 {
        Ok((w0, u))
    } else {
        // The direction is below f64's range next to the origin: λ would overflow.
        Err(DistanceError::Overflow {
            what: "ray interval (the direction is too short next to the origin)",
        })
    }
}

/// A bounded interval whose ends overflowed is no answer.
pub(crate) fn finite_interval(answer: &RayInterval) -> Result<(), DistanceError> {
    let ends_finite = match *answer {
        RayInterval::Empty { separator } => separator.iter().all(|x| x.is_finite()),
        RayInterval::Bounded { min, max } => min.is_finite() && max.is_finite(),
        RayInterval::Unbounded { min } => min.is_finite(),
    };
    if ends_finite {
        Ok(())
    } else {
        Err(DistanceError::Overflow {
            what: "ray interval (the direction is too short next to the origin)",
        })
    }
}

/// How far beyond a hint of `λmax` the exit walk starts (relative).
const HINT_SLACK: f64 = 1e-3;

/// The least of that, for a hint whose predecessor was nearly exact.
const MIN_HINT_SLACK: f64 = 1e-6;

/// Hyperplane steps towards the exit point before switching to bisection.
const BISECT_AFTER: usize = 40;

/// Exit probes whose projections seed Newton on the exit's certificate (see `ray_exit`): the
/// first is often far from the exit, the second near it.
const NEWTON_TRIES: usize = 2;

/// A probe whose next hyperplane step is shorter than this, relative to `λ` plus the ray's
/// natural scale, is near enough to the exit for Newton.
const NEWTON_NEAR: f64 = 0.2;

/// A point of the ray and its projection.
struct Probe {
    /// The residual `w − v`.
    d: Wrench,
    /// Whether `w` is on the boundary (to the walk's tolerance).
    on_boundary: bool,
    /// The forces of `v`.
    forces: Vec<nalgebra::Vector3<f64>>,
}

enum Entry {
    Found(f64),
    Missed(Wrench),
}

struct Walker<'a, P: ConeProjector + ?Sized> {
    projector: &'a P,
    cone: &'a WrenchCone,
    origin: &'a Wrench,
    u: &'a Wrench,
    tol: f64,
    max_steps: usize,
    /// `‖w0‖` in units of the unit direction.
    scale: f64,
    /// Whether Newton may finish the end points (see [`RaySettings::newton`]).
    newton: bool,
}

impl<P: ConeProjector + ?Sized> Walker<'_, P> {
    /// The point at `lambda`, its residual `w − v` and whether it is on the boundary.
    fn probe(&self, lambda: f64, warm: &mut WarmStart) -> Result<Probe, DistanceError> {
        let w = self.origin + lambda * self.u;
        let p = self.projector.project_warm(self.cone, &w, warm)?;
        Ok(Probe {
            d: w - p.nearest,
            on_boundary: p.distance <= self.tol * magnitude(&w),
            forces: p.forces,
        })
    }

    /// `λmax` by Newton from the exit guess of `probe`, a point beyond the exit at `lambda`,
    /// when its certificate holds (`newton` then holds it for the next ray).
    fn newton_from(
        &self,
        lambda: f64,
        probe: &Probe,
        floor: f64,
        newton: &mut Exit,
    ) -> Option<f64> {
        // Where the probe's nearest point lies along the ray.
        let along = lambda - probe.d.dot(self.u);
        *newton = Exit::guess(self.cone, self.u, &probe.d, &probe.forces, along)?;
        newton.solve(self.cone, self.origin, self.u, floor, self.tol)
    }

    /// The entry point, walking from the origin, or continued from the last entry by Newton
    /// (`newton`: an entry is the exit of the reversed ray, with its own certificate).
    fn entry(&self, warm: &mut WarmStart, newton: &mut Exit) -> Result<Entry, DistanceError> {
        let back = -self.u;
        let reversed = |newton: &mut Exit| {
            let along = newton.solve(self.cone, self.origin, &back, f64::NEG_INFINITY, self.tol);
            // At or beyond the origin: the origin is inside, which the walk shows.
            along.map(|mu| -mu).filter(|&lambda| lambda > 0.0)
        };
        if self.newton
            && let Some(lambda) = reversed(newton)
        {
            return Ok(Entry::Found(lambda));
        }
        *newton = Exit::default();
        let mut lambda = 0.0;
        let mut previous = 0.0;
        let mut tries = 0;
        for _ in 0..=self.max_steps {
            let probe = self.probe(lambda, warm)?;
            if probe.on_boundary {
                return Ok(Entry::Found(lambda));
            }
            let d = probe.d;
            let slope = self.u.dot(&d);
            if slope >= 0.0 {
                return self.separator(previous, lambda, d, warm).map(Entry::Missed);
            }
            previous = lambda;
            let step = -d.norm_squared() / slope;
            // Near the entry, Newton on the reversed ray's exit finishes the walk.
            if self.newton && tries < NEWTON_TRIES && step <= NEWTON_NEAR * (lambda + self.scale) {
                tries += 1;
                // Where the probe's nearest point lies along the reversed ray.
                let along = slope - lambda;
                if let Some(guess) = Exit::guess(self.cone, &back, &d, &probe.forces, along) {
                    *newton = guess;
                    if let Some(lambda) = reversed(newton) {
                        return Ok(Entry::Found(lambda));
                    }
                }
            }
            lambda += step;
            if !lambda.is_finite() {
                break;
            }
            if step <= STALL * (lambda + self.scale) {
                return Ok(Entry::Found(lambda));
            }
        }
        Err(DistanceError::RayNotConverged {
            iterations: self.max_steps,
        })
    }

    /// The exit point below `far`, a point outside the cone whose probe `first` is made, by
    /// hyperplane steps back towards `floor` (inside), finished by Newton on the exit's
    /// certificate as soon as a probe's active set gives one.
    fn exit_probed(
        &self,
        far: f64,
        first: Probe,
        floor: f64,
        warm: &mut WarmStart,
        newton: &mut Exit,
    ) -> Result<f64, DistanceError> {
        let mut lambda = far;
        let mut probed = Some(first);
        let mut tries = 0;
        for step_count in 0..=self.max_steps {
            if step_count == BISECT_AFTER {
                // The ray grazes the boundary: the hyperplane steps shrink only linearly.
                // `floor` is inside and `lambda` outside; bisect between them.
                return self.bisect_exit(floor, lambda, warm);
            }
            let probe = match probed.take() {
                Some(p) => p,
                None => self.probe(lambda, warm)?,
            };
            if probe.on_boundary {
                return Ok(lambda);
            }
            let d = probe.d;
            let slope = self.u.dot(&d);
            // Near the exit (the next step short against λ) the probe's active set is the
            // exit's, or one change away: Newton on the certificate finishes the walk.
            if self.newton
                && tries < NEWTON_TRIES
                && slope > 0.0
                && d.norm_squared() / slope <= NEWTON_NEAR * (lambda + self.scale)
            {
                tries += 1;
                if let Some(max) = self.newton_from(lambda, &probe, floor, newton) {
                    return Ok(max);
                }
            }
            if slope <= 0.0 {
                // Walking back can only meet the cone at the entry point's side.
                return Ok(floor);
            }
            let step = d.norm_squared() / slope;
            lambda -= step;
            if lambda <= floor {
                return Ok(floor);
            }
            if step <= STALL * (lambda + self.scale) {
                return Ok(lambda);
            }
        }
        Err(DistanceError::RayNotConverged {
            iterations: self.max_steps,
        })
    }

    /// The exit point by bisection between `inside` (in the cone) and `outside` (not): returns
    /// the outside end once the bracket is below the resolution, an upper bound like the walk.
    fn bisect_exit(
        &self,
        mut inside: f64,
        mut outside: f64,
        warm: &mut WarmStart,
    ) -> Result<f64, DistanceError> {
        for _ in 0..200 {
            if outside - inside <= STALL * (outside + self.scale) {
                return Ok(outside);
            }
            let mid = 0.5 * (inside + outside);
            if self.probe(mid, warm)?.on_boundary {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        Ok(outside)
    }

    /// A single hyperplane separating the whole ray from the cone, given that the ray's distance
    /// to the cone decreases at `lo` (or `lo = hi = 0`) and no longer decreases at `hi`, with
    /// residual `d_hi` there. The residual at the ray's closest approach is such a hyperplane;
    /// bisect towards it until the residual also separates the origin.
    fn separator(
        &self,
        mut lo: f64,
        mut hi: f64,
        d_hi: Wrench,
        warm: &mut WarmStart,
    ) -> Result<Wrench, DistanceError> {
        let separates = |d: &Wrench| self.u.dot(d) >= 0.0 && d.dot(self.origin) > 0.0;
        if separates(&d_hi) {
            return Ok(d_hi);
        }
        for _ in 0..self.max_steps {
            let mid = 0.5 * (lo + hi);
            let d = self.probe(mid, warm)?.d;
            if separates(&d) {
                return Ok(d);
            }
            if self.u.dot(&d) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Err(DistanceError::RayNotConverged {
            iterations: self.max_steps,
        })
    }
}
