//! A jerk-bounded stop: from speed `v₀` and acceleration `λ₀` along a line to rest, exactly a
//! given distance further on, in whole time steps.
//!
//! The transfer holds its acceleration constant over each time step `T` (the state updates of
//! eq. (8)–(9)), so a stop in `n` steps is a sequence `λ_0 … λ_{n−1}`. The sequence samples a
//! cubic `a(u) = λ₀(1−u) + α·u(1−u) + β·u²(1−u)` at `u_i = (i+1)/(n+1)`: `a(0) = λ₀` is the
//! acceleration the stop starts from and `a(1) = 0` the rest it ends at, so successive values
//! (and the first and last against `λ₀` and 0) differ by about `max |a'| / (n+1)`, and a longer
//! stop is a smoother one. `α` and `β` are the two unknowns of the two linear conditions of an
//! exact arrival: the speed reaches zero after the `n`-th step, `v₀ + T Σλ_i = 0`, and the
//! distance covered is the distance left, `n v₀ T + T² Σ λ_i (n − i − ½) = d`.
//!
//! A plan is kept only if its speed never turns negative (the CoM never backs up), no two
//! successive accelerations differ by more than the jerk bound allows, and each deceleration
//! is within what the contacts can bear where it is applied. The tail of a plan is itself the
//! plan of one step fewer from the state it reaches (a cubic restricted to `[u_1, 1]` is a cubic
//! through the same end conditions on the same grid), so following a plan and planning anew at
//! every step agree.

/// What a stop starts from and how hard it may brake.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StopRequest {
    /// Distance left to the target, m.
    pub distance: f64,
    /// Speed towards it, m/s (non-negative).
    pub speed: f64,
    /// The acceleration applied over the last step, m/s² (positive towards the target).
    pub acceleration: f64,
    /// Time step `T`, s.
    pub time_step: f64,
    /// The largest change of acceleration from one step to the next, m/s² (`max_jerk · T`).
    pub max_change: f64,
}

/// The relative slack allowed on each bound (round-off of the sums).
const SLACK: f64 = 1e-9;

impl StopRequest {
    /// The stop in exactly `n ≥ 2` steps, if it keeps every bound: its accelerations, one per
    /// step. `capacity(s)` is the largest deceleration the contacts bear at distance `s` from
    /// where the stop starts.
    pub(crate) fn in_steps(&self, n: usize, capacity: &impl Fn(f64) -> f64) -> Option<Vec<f64>> {
        if n < 2 {
            return None;
        }
        let (t, l0) = (self.time_step, self.acceleration);
        let nf = n as f64;
        let (mut f, mut g, mut fw, mut gw, mut p, mut pw) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for i in 0..n {
            let u = (i as f64 + 1.0) / (nf + 1.0);
            let w = nf - i as f64 - 0.5;
            let (fi, gi, pi) = (u * (1.0 - u), u * u * (1.0 - u), l0 * (1.0 - u));
            f += fi;
            g += gi;
            fw += fi * w;
            gw += gi * w;
            p += pi;
            pw += pi * w;
        }
        let b1 = -self.speed / t - p;
        let b2 = (self.distance - nf * self.speed * t) / (t * t) - pw;
        let det = f * gw - g * fw;
        if !(det.abs() > 0.0) {
            return None;
        }
        let alpha = (b1 * gw - g * b2) / det;
        let beta = (f * b2 - fw * b1) / det;
        if !(alpha.is_finite() && beta.is_finite()) {
            return None;
        }
        let change = self.max_change * (1.0 + SLACK) + 1e-12;
        let speed_floor = -SLACK * (self.speed + self.max_change);
        let (mut s, mut v, mut previous) = (0.0, self.speed, l0);
        let mut plan = Vec::with_capacity(n);
        for i in 0..n {
            let u = (i as f64 + 1.0) / (nf + 1.0);
            let lambda = l0 * (1.0 - u) + alpha * u * (1.0 - u) + beta * u * u * (1.0 - u);
            if (lambda - previous).abs() > change || -lambda > capacity(s) * (1.0 + SLACK) {
                return None;
            }
            s += v * t + 0.5 * lambda * t * t;
            v += lambda * t;
            if i + 1 < n && v < speed_floor {
                return None;
            }
            previous = lambda;
            plan.push(lambda);
        }
        // Half a change into the rest: the next transfer may start along another line with up
        // to half a change, so the step across the two stays within one.
        (previous.abs() <= 0.5 * change).then_some(plan)
    }

    /// The quickest stop of `from` to `to` steps (inclusive) that keeps every bound.
    pub(crate) fn quickest(
        &self,
        (from, to): (usize, usize),
        capacity: &impl Fn(f64) -> f64,
    ) -> Option<Vec<f64>> {
        (from.max(2)..=to).find_map(|n| self.in_steps(n, capacity))
    }

    /// The most steps worth trying: past about ten times the time the distance takes at the
    /// current speed, a stop would have to shed its speed at once and then creep, which a
    /// cubic cannot do while its speed stays positive. From rest every length is possible and
    /// the search stops at the first that keeps the bounds, so `cap` bounds it.
    pub(crate) fn most_steps(&self, cap: usize) -> usize {
        let t = self.time_step;
        let creep = if self.speed > 0.0 {
            10.0 * self.distance / (self.speed * t)
        } else {
            f64::INFINITY
        };
        let ramp = if self.max_change > 0.0 {
            4.0 * self.acceleration.abs() / self.max_change
        } else {
            0.0
        };
        let most = creep + ramp + 16.0;
        if most.is_finite() {
            (most.ceil() as usize).min(cap)
        } else {
            cap
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs `plan` from `request`'s state: where it ends and how fast it goes there.
    fn run(request: &StopRequest, plan: &[f64]) -> (f64, f64, f64) {
        let (t, mut s, mut v, mut min_v) = (request.time_step, 0.0, request.speed, f64::MAX);
        for lambda in plan {
            s += v * t + 0.5 * lambda * t * t;
            v += lambda * t;
            min_v = min_v.min(v);
        }
        (s, v, min_v)
    }

    #[test]
    fn a_stop_arrives_at_rest_at_the_distance_within_its_bounds() {
        let request = StopRequest {
            distance: 0.15,
            speed: 0.3,
            acceleration: 0.5,
            time_step: 0.005,
            max_change: 0.1,
        };
        let plan = request
            .quickest((2, request.most_steps(10_000)), &|_| 3.0)
            .expect("a stop exists");
        let (s, v, min_v) = run(&request, &plan);
        assert!((s - 0.15).abs() < 1e-12, "ends at {s}");
        assert!(v.abs() < 1e-12, "ends at {v} m/s");
        assert!(min_v >= -1e-12);
        let mut previous = request.acceleration;
        for &lambda in &plan {
            assert!((lambda - previous).abs() <= 0.1 * (1.0 + 1e-9) + 1e-12);
            assert!(lambda >= -3.0 * (1.0 + 1e-9));
            previous = lambda;
        }
        assert!(previous.abs() <= 0.05 * (1.0 + 1e-9) + 1e-12);
        // The quickest: one step fewer breaks a bound.
        assert!(request.in_steps(plan.len() - 1, &|_| 3.0).is_none());
    }

    #[test]
    fn the_tail_of_a_plan_is_the_plan_from_where_it_leads() {
        let request = StopRequest {
            distance: 0.04,
            speed: 0.25,
            acceleration: 0.4,
            time_step: 0.005,
            max_change: 1.0,
        };
        let plan = request.in_steps(60, &|_| 10.0).expect("a 0.3 s stop");
        let (s, v, _) = run(&request, &plan[..1]);
        let rest = StopRequest {
            distance: 0.04 - s,
            speed: v,
            acceleration: plan[0],
            ..request
        };
        let tail = rest.in_steps(59, &|_| 10.0).expect("its tail");
        for (a, b) in plan[1..].iter().zip(&tail) {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
    }

    #[test]
    fn no_stop_within_a_distance_too_short_for_the_speed() {
        // 1 m/s stopped within 1 cm needs 50 m/s² on average.
        let request = StopRequest {
            distance: 0.01,
            speed: 1.0,
            acceleration: 0.0,
            time_step: 0.005,
            max_change: 0.1,
        };
        assert!(
            request
                .quickest((2, request.most_steps(100_000)), &|_| 5.0)
                .is_none()
        );
    }
}
