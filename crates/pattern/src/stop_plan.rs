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

/// How far past a bound, relative to it and to the plan's scale, the pre-filter must find a
/// plan before it rejects it without the exact computation: far above the closed forms'
/// round-off (about 1e-13 relative, bounded by the tests), far below anything a bound tells
/// apart.
const CLEAR: f64 = 1e-7;

/// The sums over a stop's `n` steps of its weights, which the exact plan accumulates in a loop
/// (`f = Σ u(1−u)`, `g = Σ u²(1−u)`, `fw` and `gw` the same weighted by `w = n − i − ½`,
/// `p = λ₀ Σ (1−u)`, `pw`), from the sums of powers of `j = i + 1 = 1..=n`, with `u = j/(n+1)`
/// and so `w = (n + ½) − (n+1) u`.
fn weight_sums(n: usize, l0: f64) -> (f64, f64, f64, f64, f64, f64) {
    let nf = n as f64;
    let m = nf + 1.0;
    let s1 = nf * m / 2.0;
    let s2 = nf * m * (2.0 * nf + 1.0) / 6.0;
    let s3 = s1 * s1;
    let s4 = nf * m * (2.0 * nf + 1.0) * (3.0 * nf * nf + 3.0 * nf - 1.0) / 30.0;
    let (u1, u2, u3, u4) = (s1 / m, s2 / (m * m), s3 / (m * m * m), s4 / (m * m * m * m));
    let c = nf + 0.5;
    let f = u1 - u2;
    let g = u2 - u3;
    let fw = c * f - m * g;
    let gw = c * g - m * (u3 - u4);
    let p = l0 * (nf - u1);
    let pw = l0 * (c * (nf - u1) - m * f);
    (f, g, fw, gw, p, pw)
}

/// The same sums accumulated over the steps, as the exact plan computes them.
fn summed_weights(n: usize, l0: f64) -> (f64, f64, f64, f64, f64, f64) {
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
    (f, g, fw, gw, p, pw)
}

/// A stop followed forwards from its start, one step at a time: the distance covered, the
/// speed and the last acceleration applied. The exact plan and its pre-filter step it alike,
/// each with its own tolerances.
struct Forward {
    s: f64,
    v: f64,
    previous: f64,
}

impl Forward {
    fn new(request: &StopRequest) -> Self {
        Self {
            s: 0.0,
            v: request.speed,
            previous: request.acceleration,
        }
    }

    /// Applies `lambda` over one step; false when it breaks a bound: a change beyond
    /// `change`, a deceleration `beyond` the capacity at the position (`beyond(λ, s)`), or,
    /// when `more` steps follow, the speed below `speed_floor`.
    fn step(
        &mut self,
        request: &StopRequest,
        lambda: f64,
        more: bool,
        (change, speed_floor): (f64, f64),
        beyond: impl Fn(f64, f64) -> bool,
    ) -> bool {
        let t = request.time_step;
        if (lambda - self.previous).abs() > change || beyond(lambda, self.s) {
            return false;
        }
        self.s += self.v * t + 0.5 * lambda * t * t;
        self.v += lambda * t;
        if more && self.v < speed_floor {
            return false;
        }
        self.previous = lambda;
        true
    }
}

impl StopRequest {
    /// The stop in exactly `n ≥ 2` steps, if it keeps every bound: its accelerations, one per
    /// step. `capacity(s)` is the largest deceleration the contacts bear at distance `s` from
    /// where the stop starts.
    pub(crate) fn in_steps(&self, n: usize, capacity: &impl Fn(f64) -> f64) -> Option<Vec<f64>> {
        if n < 2 || self.clearly_breaks_a_bound(n, capacity) {
            return None;
        }
        self.exactly_in_steps(n, capacity)
    }

    /// [`StopRequest::in_steps`] without its pre-filter: the plan, computed as it always was.
    fn exactly_in_steps(&self, n: usize, capacity: &impl Fn(f64) -> f64) -> Option<Vec<f64>> {
        let (alpha, beta) = self.coefficients(n, summed_weights(n, self.acceleration))?;
        let change = self.max_change * (1.0 + SLACK) + 1e-12;
        let speed_floor = -SLACK * (self.speed + self.max_change);
        let mut ahead = Forward::new(self);
        let mut plan = Vec::with_capacity(n);
        for i in 0..n {
            let lambda = self.cubic(alpha, beta, n, i);
            let beyond = |lambda: f64, s: f64| -lambda > capacity(s) * (1.0 + SLACK);
            if !ahead.step(self, lambda, i + 1 < n, (change, speed_floor), beyond) {
                return None;
            }
            plan.push(lambda);
        }
        let previous = ahead.previous;
        // Half a change into the rest: the next transfer may start along another line with up
        // to half a change, so the step across the two stays within one.
        (previous.abs() <= 0.5 * change).then_some(plan)
    }

    /// Whether the stop in `n` steps breaks a bound by far more than round-off, so that
    /// [`StopRequest::exactly_in_steps`] would reject it too and need not run.
    ///
    /// The exact plan sums its `n` weights in a loop before it tests its first step, and a
    /// length is mostly rejected near its end (the deceleration at arrival beyond what the
    /// contacts bear there), so a search that rejects every length up to the sample budget
    /// costs the square of the budget: 90 % of `wrenchwalk init` on a robot with short
    /// transfers. Here the sums are closed forms (sums of powers of `1..=n`), and the plan is
    /// followed from both ends at once: forwards from the start's state, backwards from the
    /// arrival's (at the distance, at rest, which the two conditions on `α` and `β` make exact),
    /// until one end clearly breaks a bound. "Clearly" is by a relative [`CLEAR`] of the bound
    /// and of the plan's scale, with the capacity the largest within a band as wide around the
    /// position: far above the closed forms' round-off, so that every plan the exact
    /// computation keeps is left to it, and the plans found are the exact ones, bit for bit.
    fn clearly_breaks_a_bound(&self, n: usize, capacity: &impl Fn(f64) -> f64) -> bool {
        let Some((alpha, beta)) = self.closed_form_coefficients(n) else {
            return false;
        };
        let (t, l0) = (self.time_step, self.acceleration);
        let nf = n as f64;
        let lambda = |i: usize| self.cubic(alpha, beta, n, i);
        let scale = l0.abs() + alpha.abs() + beta.abs() + self.max_change;
        let duration = nf * t;
        let band =
            CLEAR * (self.distance.abs() + self.speed * duration + scale * duration * duration);
        let change = self.max_change * (1.0 + CLEAR) + CLEAR * scale + 1e-12;
        let speed_floor =
            -SLACK * (self.speed + self.max_change) - CLEAR * (self.speed + scale * duration);
        let beyond_capacity = |lambda: f64, s: f64| {
            let most = capacity(s).max(capacity(s - band)).max(capacity(s + band));
            -lambda > most * (1.0 + CLEAR) + CLEAR * scale
        };
        if lambda(n - 1).abs() > 0.5 * change {
            return true;
        }
        // Forwards: the state before step `i`; backwards: the state before step `j`.
        let (mut i, mut ahead) = (0, Forward::new(self));
        let (mut j, mut s_back, mut v_back) = (n, self.distance, 0.0);
        while i < j {
            if !ahead.step(
                self,
                lambda(i),
                i + 1 < n,
                (change, speed_floor),
                beyond_capacity,
            ) {
                return true;
            }
            i += 1;
            if i >= j {
                break;
            }
            j -= 1;
            let lj = lambda(j);
            let before = if j == 0 { l0 } else { lambda(j - 1) };
            v_back -= lj * t;
            s_back -= v_back * t + 0.5 * lj * t * t;
            if (lj - before).abs() > change
                || beyond_capacity(lj, s_back)
                || (j > 0 && v_back < speed_floor)
            {
                return true;
            }
        }
        false
    }

    /// The cubic's `α` and `β` for a stop in `n` steps from the closed forms of the weights'
    /// sums, or `None` where the system is singular or the numbers are not finite.
    fn closed_form_coefficients(&self, n: usize) -> Option<(f64, f64)> {
        self.coefficients(n, weight_sums(n, self.acceleration))
    }

    /// The cubic's `α` and `β` for a stop in `n` steps from the weights' sums: the two
    /// conditions of an exact arrival (at rest, at the distance), or `None` where the system is
    /// singular or the numbers are not finite.
    fn coefficients(
        &self,
        n: usize,
        (f, g, fw, gw, p, pw): (f64, f64, f64, f64, f64, f64),
    ) -> Option<(f64, f64)> {
        let t = self.time_step;
        let b1 = -self.speed / t - p;
        let b2 = (self.distance - n as f64 * self.speed * t) / (t * t) - pw;
        let det = f * gw - g * fw;
        if !(det.abs() > 0.0) {
            return None;
        }
        let alpha = (b1 * gw - g * b2) / det;
        let beta = (f * b2 - fw * b1) / det;
        (alpha.is_finite() && beta.is_finite()).then_some((alpha, beta))
    }

    /// The acceleration of step `i` of the stop in `n` steps whose cubic has `α`, `β`.
    fn cubic(&self, alpha: f64, beta: f64, n: usize, i: usize) -> f64 {
        let u = (i as f64 + 1.0) / (n as f64 + 1.0);
        self.acceleration * (1.0 - u) + alpha * u * (1.0 - u) + beta * u * u * (1.0 - u)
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
    fn the_closed_form_weight_sums_are_the_summed_ones() {
        for n in [2, 3, 7, 100, 1001, 12_345, 100_000] {
            for l0 in [0.0, 0.7, -2.5] {
                let (f, g, fw, gw, p, pw) = weight_sums(n, l0);
                let closed = [f, g, fw, gw, p, pw];
                let (f, g, fw, gw, p, pw) = summed_weights(n, l0);
                for (k, (a, b)) in closed.iter().zip([f, g, fw, gw, p, pw]).enumerate() {
                    let size = b.abs().max(f64::MIN_POSITIVE) + l0.abs() * n as f64 * n as f64;
                    assert!((a - b).abs() <= 1e-12 * size, "n {n}, sum {k}: {a} vs {b}");
                }
            }
        }
    }

    /// 1 m/s to stop within 1 cm, from no acceleration: 50 m/s² on average, at least.
    fn one_metre_per_second_within_a_centimetre() -> StopRequest {
        StopRequest {
            distance: 0.01,
            speed: 1.0,
            acceleration: 0.0,
            time_step: 0.005,
            max_change: 0.1,
        }
    }

    #[test]
    fn the_pre_filter_rejects_a_stop_that_cannot_keep_its_bounds() {
        // 1 m/s stopped within 1 cm in 20 steps needs 100 m/s² on average; 5 are allowed.
        let request = one_metre_per_second_within_a_centimetre();
        assert!(request.clearly_breaks_a_bound(20, &|_| 5.0));
        assert!(request.exactly_in_steps(20, &|_| 5.0).is_none());
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

        /// The pre-filter never rejects a length the exact computation keeps: with it, every
        /// length gives the exact answer, bit for bit, and so does the search.
        #[test]
        fn the_pre_filter_changes_no_answer(
            distance in 0.0..0.4f64,
            speed in 0.0..0.8f64,
            acceleration in -3.0..3.0f64,
            time_step in 0.001..0.01f64,
            max_change in 0.0005..0.5f64,
            table in proptest::collection::vec(1e-9..6.0f64, 1..24),
            lengths in proptest::collection::vec(2usize..2500, 1..12),
        ) {
            let request = StopRequest { distance, speed, acceleration, time_step, max_change };
            let cells = table.len();
            let capacity = |s: f64| {
                let k = ((s / distance.max(1e-9) * cells as f64).floor().max(0.0) as usize)
                    .min(cells - 1);
                table[k]
            };
            for &n in &lengths {
                proptest::prop_assert_eq!(
                    request.in_steps(n, &capacity),
                    request.exactly_in_steps(n, &capacity),
                    "n = {}", n
                );
            }
            let exact = (2..=400).find_map(|n| request.exactly_in_steps(n, &capacity));
            proptest::prop_assert_eq!(request.quickest((2, 400), &capacity), exact);
        }
    }

    #[test]
    fn no_stop_within_a_distance_too_short_for_the_speed() {
        // 1 m/s stopped within 1 cm needs 50 m/s² on average.
        let request = one_metre_per_second_within_a_centimetre();
        assert!(
            request
                .quickest((2, request.most_steps(100_000)), &|_| 5.0)
                .is_none()
        );
    }
}
