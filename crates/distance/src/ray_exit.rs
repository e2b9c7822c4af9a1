//! A ray's exit point `λmax` from a guessed active set, by Newton's method on the optimality
//! conditions of `max λ s.t. w0 + λ ū ∈ W_c`, checked by its own certificate.
//!
//! At the exit, forces `f_i ∈ F_i` make `w0 + λ ū = Σ G_i f_i` (so `λmax ≥ λ`), and a
//! separator `d ∈ W_c°` with `⟨d, ū⟩ = 1` and `⟨d, w0 + λ ū⟩ = 0` proves that every point
//! beyond is outside (`⟨d, w0 + λ' ū⟩ = λ' − λ > 0`, so `λmax ≤ λ`). `d` is polar exactly
//! when every contact's `p_i = G_iᵀ d` lies in the polar of its friction cone, and the two
//! are complementary when each force is orthogonal to its `p_i`. So each contact plays one
//! of three roles, and the role fixes its unknowns and equations:
//! - off: no force, `p_i` strictly inside the polar cone (no equation);
//! - sliding: the force `s g(θ)` on the friction cone's surface, `g(θ) = n + μ e(θ)` with
//!   `e(θ) = cos θ t1 + sin θ t2`, and `p_i = τ ν(θ)` along that generator's outward normal
//!   `ν(θ) = e(θ) − μ n`, `τ ≥ 0`: unknowns `(s, θ, τ)`, three equations;
//! - sticking: any force `f` inside its cone, and `p_i = 0`: three and three.
//!
//! With the roles known, the conditions are a square smooth system in `(d, λ, s, θ, τ, f)`,
//! smooth also where a contact passes from sticking to sliding (`τ = 0`, the force on the
//! surface). Newton converges in two or three steps from the previous time step's answer,
//! which is what a CoM transfer asks ray after ray. The answer is returned only when the
//! certificate holds (every `s > 0` and `τ ≥ 0`, every sticking force in its cone, the
//! resultant met, `d` polar by the closed-form test), so a wrong guess costs a few
//! microseconds and changes no answer: the caller walks instead.

use nalgebra::Vector3;
use wrenchwalk_cone::{ContactFrame, FrictionModel, Wrench, WrenchCone};

/// Unknowns at most: `d` (6), `λ`, and three for each of six active contacts. Beyond six the
/// contacts' equations on `d` are dependent (see [`System`]).
const MAX_UNKNOWNS: usize = 25;
/// Newton steps per role guess: two or three from a good guess.
const NEWTON_STEPS: usize = 8;
/// Role changes tried before giving up (a contact leaving or joining the set).
const ROLE_CHANGES: usize = 3;
/// The conditions count as met when every residual is this small relative to its scale.
const SOLVED: f64 = 1e-13;
/// How far `d` may be from polar (relative, as [`WrenchCone::polar_violation`]) in the
/// certificate: that of the native solver's stopping test, well inside the ray's tolerance.
const POLAR: f64 = 1e-11;
/// A sliding contact whose `τ` is below this (relative to `‖d‖`) when the certificate fails
/// is tried as sticking.
const STICKS: f64 = 1e-9;
/// Each Newton step but one must shrink the worst residual at least this much.
const CONTRACTION: f64 = 0.5;
/// A force within this fraction of its cone's surface starts as sliding.
const SLIDING: f64 = 1e-2;

/// What one contact does at the exit.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    /// No force.
    Off,
    /// Force `s g(θ)` on the cone's surface, `p = τ ν(θ)`.
    Sliding { s: f64, theta: f64, tau: f64 },
    /// Any force inside the cone, `p = 0`.
    Sticking(Vector3<f64>),
}

impl Role {
    /// The components of the contact's force the role leaves free (two on the surface).
    fn forces(&self) -> usize {
        match self {
            Role::Off => 0,
            Role::Sliding { .. } => 2,
            Role::Sticking(_) => 3,
        }
    }

    /// Unknowns (and equations) the role adds.
    fn unknowns(&self) -> usize {
        match self {
            Role::Off => 0,
            Role::Sliding { .. } | Role::Sticking(_) => 3,
        }
    }
}

/// An exit point with its certificate's unknowns: the state Newton starts from on the next
/// ray, and what it proves on this one.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Exit {
    /// The separator, `⟨d, ū⟩ = 1`.
    d: Wrench,
    /// `λmax` in units of the unit direction.
    lambda: f64,
    /// One role per contact of the cone it was found on.
    roles: Vec<Role>,
}

/// `e(θ)`, `g(θ) = n + μ e(θ)`, `ν(θ) = e(θ) − μ n` and `e'(θ)` of a contact.
fn surface(fr: &ContactFrame, theta: f64) -> [Vector3<f64>; 4] {
    let (sin, cos) = theta.sin_cos();
    let e = cos * fr.t1 + sin * fr.t2;
    [
        e,
        fr.n + fr.reach * e,
        e - fr.reach * fr.n,
        -sin * fr.t1 + cos * fr.t2,
    ]
}

/// The sliding role of a force on (or near) the surface, its `p` being `p`.
fn sliding(fr: &ContactFrame, f: &Vector3<f64>, p: &Vector3<f64>) -> Role {
    let theta = f.dot(&fr.t2).atan2(f.dot(&fr.t1));
    let [_, _, nu, _] = surface(fr, theta);
    Role::Sliding {
        s: fr.n.dot(f),
        theta,
        tau: p.dot(&nu) / nu.norm_squared(),
    }
}

impl Exit {
    /// Whether this holds a certified exit (the last [`Exit::solve`] succeeded).
    #[cfg(all(test, feature = "clarabel"))]
    pub(crate) fn holds(&self) -> bool {
        !self.roles.is_empty()
    }

    /// A guess from a projection of a point beyond the exit: `residual` its `w − v`, `forces`
    /// those of `v` (which lies on the cone's boundary near the exit), `lambda` where `v` is
    /// along the ray. `None` when the residual does not face along the ray.
    pub(crate) fn guess(
        cone: &WrenchCone,
        u: &Wrench,
        residual: &Wrench,
        forces: &[Vector3<f64>],
        lambda: f64,
    ) -> Option<Self> {
        let slope = residual.dot(u);
        if !(slope > 0.0) || forces.len() != cone.len() {
            return None;
        }
        let d = residual / slope;
        let total: f64 = forces.iter().map(|f| f.norm()).sum();
        let roles = forces
            .iter()
            .zip(cone.frames())
            .map(|(f, fr)| {
                let normal = fr.n.dot(f);
                let tangential = (f - normal * fr.n).norm();
                if !(normal > 1e-9 * total) {
                    Role::Off
                } else if tangential >= fr.reach * normal * (1.0 - SLIDING) {
                    sliding(fr, f, &fr.pull_back(&d))
                } else {
                    Role::Sticking(*f)
                }
            })
            .collect();
        Some(Self { d, lambda, roles })
    }

    /// `λmax` of the ray `origin + λ u` (`u` of unit length) on `cone`, starting from this
    /// state (the previous ray's exit, or a [`Exit::guess`]); the state becomes this ray's
    /// exit. `None`, and the state emptied, unless the certificate holds with `λ ≥ floor`, the
    /// point at `λ` within `tolerance` (relative) of the cone.
    pub(crate) fn solve(
        &mut self,
        cone: &WrenchCone,
        origin: &Wrench,
        u: &Wrench,
        floor: f64,
        tolerance: f64,
    ) -> Option<f64> {
        let mut attempt = || {
            let slope = self.d.dot(u);
            if cone.model() != FrictionModel::Exact
                || self.roles.len() != cone.len()
                || !(slope > 0.0)
            {
                return None;
            }
            self.d /= slope;
            for _ in 0..=ROLE_CHANGES {
                self.enough_forces(cone);
                let solved = self.newton(cone, origin, u);
                if solved {
                    self.share_along_the_edge(cone);
                }
                if solved && self.certified(cone, origin, u, tolerance) {
                    return (self.lambda >= floor && self.lambda.is_finite())
                        .then_some(self.lambda);
                }
                if !self.change_roles(cone) {
                    return None;
                }
            }
            None
        };
        let answer = attempt();
        if answer.is_none() {
            *self = Self::default();
        }
        answer
    }

    /// The forces must be able to make any wrench along with `λ`: two unknowns per sliding
    /// contact and three per sticking one, six in all with `λ`. Where the roles have fewer, a
    /// sliding contact whose `p` vanishes sticks instead (a projection's guess cannot tell a
    /// force on the surface from one just inside), else the off contact whose generators come
    /// nearest to facing `d` joins.
    fn enough_forces(&mut self, cone: &WrenchCone) {
        let dn = self.d.norm();
        loop {
            let freedom = 1 + self.roles.iter().map(Role::forces).sum::<usize>();
            if freedom >= 6 {
                return;
            }
            let still = self
                .roles
                .iter()
                .position(|r| matches!(*r, Role::Sliding { tau, .. } if tau.abs() < STICKS * dn));
            if let Some(i) = still
                && let Role::Sliding { s, theta, .. } = self.roles[i]
            {
                self.roles[i] = Role::Sticking(s * surface(&cone.frames()[i], theta)[1]);
            } else if !self.join(cone, f64::NEG_INFINITY) {
                return;
            }
        }
    }

    /// The off contact whose generators face `d` the most, if its score (relative, as
    /// [`WrenchCone::polar_violation`]) is above `least`, joins sliding with no force yet;
    /// whether one did.
    fn join(&mut self, cone: &WrenchCone, least: f64) -> bool {
        let dn = self.d.norm();
        let best = (0..self.roles.len())
            .filter(|&i| self.roles[i] == Role::Off)
            .map(|i| {
                (
                    i,
                    cone.contact_score(i, &self.d) / (cone.frames()[i].scale * dn),
                )
            })
            .filter(|&(_, score)| score > least)
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let Some((i, _)) = best else {
            return false;
        };
        let fr = &cone.frames()[i];
        let facing = cone.contact_support(i, &self.d).force;
        match sliding(fr, &facing, &fr.pull_back(&self.d)) {
            Role::Sliding { theta, tau, .. } => {
                self.roles[i] = Role::Sliding { s: 0.0, theta, tau };
                true
            }
            _ => false,
        }
    }

    /// Two sticking contacts leave free a force along the line through them (it changes no
    /// wrench), and Newton's proximal term keeps it where the guess had it. The contacts'
    /// cones hold it in an interval; this moves it to the middle of the interval of the
    /// pair's smallest friction slack, the most central split, when one of the two forces is
    /// outside its cone.
    fn share_along_the_edge(&mut self, cone: &WrenchCone) {
        let mut sticking = self.roles.iter().enumerate().filter_map(|(i, r)| match *r {
            Role::Sticking(f) => Some((i, f)),
            _ => None,
        });
        let (Some((i, fi)), Some((j, fj)), None) =
            (sticking.next(), sticking.next(), sticking.next())
        else {
            return;
        };
        if cone.force_in_cone(i, &fi, 0.0) && cone.force_in_cone(j, &fj, 0.0) {
            return;
        }
        let (fri, frj) = (&cone.frames()[i], &cone.frames()[j]);
        let line = fri.r - frj.r;
        if !(line.norm() > 0.0) {
            return;
        }
        let e = line / line.norm();
        let slack = |fr: &ContactFrame, f: &Vector3<f64>| {
            let normal = fr.n.dot(f);
            fr.reach * normal - (f - normal * fr.n).norm()
        };
        // The smallest slack of the pair is concave in the shift: golden-section search.
        let least = |a: f64| slack(fri, &(fi + a * e)).min(slack(frj, &(fj - a * e)));
        let reach = 2.0 * (fi.norm() + fj.norm());
        let mut bracket = [-reach, reach];
        for _ in 0..90 {
            // The two inner points; the end beside the worse one moves to it.
            let width = 0.618_033_988_749_894_8 * (bracket[1] - bracket[0]);
            let inner = [bracket[1] - width, bracket[0] + width];
            let worse = usize::from(least(inner[0]) >= least(inner[1]));
            bracket[worse] = inner[worse];
        }
        let shift = 0.5 * (bracket[0] + bracket[1]);
        self.roles[i] = Role::Sticking(fi + shift * e);
        self.roles[j] = Role::Sticking(fj - shift * e);
    }

    /// Newton's method on the conditions of the present roles; whether they are met.
    fn newton(&mut self, cone: &WrenchCone, origin: &Wrench, u: &Wrench) -> bool {
        let frames = cone.frames();
        let n = 7 + self.roles.iter().map(Role::unknowns).sum::<usize>();
        if n > MAX_UNKNOWNS {
            return false;
        }
        let force_scale = origin.norm().max(self.lambda.abs()).max(1e-300);
        let (mut first, mut last, mut stalls) = (f64::INFINITY, f64::INFINITY, 0);
        let mut system = System {
            n,
            a: [[0.0; MAX_UNKNOWNS]; MAX_UNKNOWNS],
            b: [0.0; MAX_UNKNOWNS],
        };
        for _ in 0..NEWTON_STEPS {
            // Unknowns and equations: 0..6 d (and the resultant), 6 λ (and ⟨d, ū⟩ = 1), then
            // three per active contact (and its p).
            system.clear();
            let mut resultant = -(origin + self.lambda * u);
            system.column(6, &(-u));
            system.row(6, &(-u));
            system.b[6] = self.d.dot(u) - 1.0;
            let mut worst = system.b[6].abs();
            let dn = self.d.norm();
            let mut k = 7;
            for (i, role) in self.roles.iter().enumerate() {
                if *role == Role::Off {
                    continue;
                }
                let fr = &frames[i];
                let p = fr.pull_back(&self.d);
                let gap = match *role {
                    Role::Off => continue,
                    Role::Sliding { s, theta, tau } => {
                        let [_, g, nu, de] = surface(fr, theta);
                        resultant += s * fr.wrench_of(&g);
                        system.column(k, &fr.wrench_of(&g));
                        system.column(k + 1, &fr.wrench_of(&(s * fr.reach * de)));
                        for axis in 0..3 {
                            // ∂(p − τ ν)/∂θ = −τ e', ∂/∂τ = −ν.
                            system.a[k + axis][k + 1] = -tau * de[axis];
                            system.a[k + axis][k + 2] = -nu[axis];
                        }
                        p - tau * nu
                    }
                    Role::Sticking(f) => {
                        resultant += fr.wrench_of(&f);
                        for axis in 0..3 {
                            system.column(k + axis, &fr.wrench_of(&Vector3::ith(axis, 1.0)));
                        }
                        p
                    }
                };
                for axis in 0..3 {
                    system.row(k + axis, &fr.wrench_of(&Vector3::ith(axis, 1.0)));
                    system.b[k + axis] = -gap[axis];
                }
                worst = worst.max(gap.norm() / (fr.scale * dn));
                k += 3;
            }
            for r in 0..6 {
                system.b[r] = -resultant[r];
            }
            worst = worst.max(resultant.norm() / force_scale);
            if worst <= SOLVED {
                return true;
            }
            // Newton from a good guess gains digits at every step but perhaps the first; a
            // guess it does not gain on is given up (the walk is cheaper than a wandering
            // Newton).
            if !(worst <= CONTRACTION * last) {
                stalls += 1;
                if stalls > 1 || !(worst <= 1e3 * first) {
                    return false;
                }
            }
            first = first.min(worst);
            last = worst;
            let Some(step) = system.solve() else {
                return false;
            };
            self.apply(&step);
        }
        false
    }

    /// Adds a Newton step to the unknowns.
    fn apply(&mut self, step: &[f64; MAX_UNKNOWNS]) {
        for r in 0..6 {
            self.d[r] += step[r];
        }
        self.lambda += step[6];
        let mut k = 7;
        for role in &mut self.roles {
            match role {
                Role::Off => continue,
                Role::Sliding { s, theta, tau } => {
                    *s += step[k];
                    *theta += step[k + 1];
                    *tau += step[k + 2];
                }
                Role::Sticking(f) => *f += Vector3::new(step[k], step[k + 1], step[k + 2]),
            }
            k += 3;
        }
    }

    /// Each contact's force at this exit.
    fn forces<'a>(&'a self, cone: &'a WrenchCone) -> impl Iterator<Item = Vector3<f64>> + 'a {
        self.roles
            .iter()
            .zip(cone.frames())
            .map(|(role, fr)| match *role {
                Role::Off => Vector3::zeros(),
                Role::Sliding { s, theta, .. } => s * surface(fr, theta)[1],
                Role::Sticking(f) => f,
            })
    }

    /// The certificate: `d` is polar (so no point beyond `λ` is in the cone), and forces in
    /// their cones make `origin + λ u` to `tolerance` relative (so it is on the boundary to the
    /// walk's own test). The sliding forces are on their cones' surfaces by construction; a
    /// sticking force is taken into its cone first: it is outside only by round-off where the
    /// contact passes from sticking to sliding, or where two sticking contacts leave a force
    /// along the line through them free.
    fn certified(&self, cone: &WrenchCone, origin: &Wrench, u: &Wrench, tolerance: f64) -> bool {
        let pushing = self.roles.iter().all(|role| match *role {
            Role::Sliding { s, .. } => s > 0.0,
            _ => true,
        });
        pushing && cone.polar_violation(&self.d) <= POLAR && {
            let sum: Wrench = self
                .forces(cone)
                .zip(cone.frames())
                .map(|(f, fr)| fr.wrench_of(&into_cone(fr, &f)))
                .sum();
            let target = origin + self.lambda * u;
            (sum - target).norm() <= tolerance * target.norm()
        }
    }

    /// One round of role changes where the certificate failed; whether anything changed.
    /// Sliding contacts change first (a force that pulls is let go, one whose `p` turned
    /// inward or vanished sticks); only when none does, a sticking force outside its cone
    /// slides and the off contact facing `d` the most joins, its force starting at zero.
    fn change_roles(&mut self, cone: &WrenchCone) -> bool {
        let dn = self.d.norm();
        let mut changed = false;
        for (i, role) in self.roles.iter_mut().enumerate() {
            let fr = &cone.frames()[i];
            if let Role::Sliding { s, theta, tau } = *role {
                if !(s > 0.0) {
                    *role = Role::Off;
                    changed = true;
                } else if !(tau >= STICKS * dn) {
                    *role = Role::Sticking(s * surface(fr, theta)[1]);
                    changed = true;
                }
            }
        }
        if changed {
            return true;
        }
        for (i, role) in self.roles.iter_mut().enumerate() {
            let fr = &cone.frames()[i];
            if let Role::Sticking(f) = *role
                && !cone.force_in_cone(i, &f, 1e-9)
            {
                *role = if fr.n.dot(&f) > 0.0 {
                    sliding(fr, &f, &fr.pull_back(&self.d))
                } else {
                    Role::Off
                };
                changed = true;
            }
        }
        self.join(cone, POLAR) || changed
    }
}

/// `f` if it is in the contact's friction cone, else a force of the cone near it: the
/// nearest of the cone scaled to a right circular one (`μ f_n` against `‖f_t‖`).
fn into_cone(fr: &ContactFrame, f: &Vector3<f64>) -> Vector3<f64> {
    let normal = fr.n.dot(f);
    let tangent = f - normal * fr.n;
    let (t, x) = (fr.reach * normal, tangent.norm());
    if x <= t {
        *f
    } else if x <= -t {
        Vector3::zeros()
    } else {
        let h = 0.5 * (x + t);
        (h / fr.reach) * fr.n + (h / x) * tangent
    }
}

/// The Newton system `A x = b` of the first `n` unknowns, `A` of the block form
/// `[[0, C], [R, D]]` (the resultant's and the contacts' equations). A `−εI` on the contacts'
/// and λ's diagonal keeps it solvable where the equations on `d` are dependent (two sticking
/// contacts share the moment about the line through them, and their forces along it are
/// free): a tiny proximal term that the converged answer does not feel.
struct System {
    n: usize,
    a: [[f64; MAX_UNKNOWNS]; MAX_UNKNOWNS],
    b: [f64; MAX_UNKNOWNS],
}

/// The proximal term of [`System`], against entries of order one (`⟨d, ū⟩ = 1`, `ū` a unit
/// wrench).
const PROXIMAL: f64 = 1e-10;

impl System {
    /// Zeroes the first `n` rows and columns, and puts the proximal term on the diagonal.
    fn clear(&mut self) {
        let n = self.n;
        for (k, row) in self.a.iter_mut().enumerate().take(n) {
            row[..n].fill(0.0);
            if k >= 6 {
                row[k] = -PROXIMAL;
            }
        }
        self.b[..n].fill(0.0);
    }

    /// Sets column `k` of the resultant's rows (0..6).
    fn column(&mut self, k: usize, column: &Wrench) {
        for r in 0..6 {
            self.a[r][k] = column[r];
        }
    }

    /// Sets row `k`'s coefficients of `d` (columns 0..6).
    fn row(&mut self, k: usize, row: &Wrench) {
        for q in 0..6 {
            self.a[k][q] = row[q];
        }
    }

    /// Gaussian elimination with partial pivoting; `None` when singular or not finite.
    fn solve(&mut self) -> Option<[f64; MAX_UNKNOWNS]> {
        let n = self.n;
        for col in 0..n {
            let pivot =
                (col..n).max_by(|&i, &j| self.a[i][col].abs().total_cmp(&self.a[j][col].abs()))?;
            if !(self.a[pivot][col].abs() > 0.0) {
                return None;
            }
            if pivot != col {
                for q in col..n {
                    let t = self.a[col][q];
                    self.a[col][q] = self.a[pivot][q];
                    self.a[pivot][q] = t;
                }
                self.b.swap(col, pivot);
            }
            let inverse = 1.0 / self.a[col][col];
            let (upper, lower) = self.a.split_at_mut(col + 1);
            let pivot_row = &upper[col][col..n];
            for (row, target) in lower[..n - col - 1].iter_mut().enumerate() {
                let factor = target[col] * inverse;
                if factor != 0.0 {
                    for (t, p) in target[col..n].iter_mut().zip(pivot_row) {
                        *t -= factor * p;
                    }
                    self.b[col + 1 + row] -= factor * self.b[col];
                }
            }
        }
        let mut x = [0.0; MAX_UNKNOWNS];
        for row in (0..n).rev() {
            let mut sum = self.b[row];
            for q in row + 1..n {
                sum -= self.a[row][q] * x[q];
            }
            x[row] = sum / self.a[row][row];
        }
        x[..n].iter().all(|v| v.is_finite()).then_some(x)
    }
}

#[cfg(all(test, feature = "clarabel"))]
mod tests {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
    use wrenchwalk_cone::{
        FlatSole, FrictionModel, WrenchCone, linear_inertia_wrench, static_demand,
    };

    use crate::{RayHint, RayInterval, RaySettings, ZhengChew, ray_interval_warm};

    /// Along a CoM transfer over a tilted, yawed double support (one ray per time step, the
    /// CoM 1 mm further each time), Newton certifies nearly every exit from the one before
    /// (the contacts passing from sticking to sliding and a third one joining on the way),
    /// and each is the one the two conic programs solved by Clarabel find.
    #[test]
    fn newton_continues_the_exits_of_a_transfer() {
        let sole = FlatSole::new(0.31, 0.14).unwrap();
        let feet = [
            Isometry3::from_parts(
                Translation3::new(0.0, 0.1, 0.034),
                UnitQuaternion::from_euler_angles(0.21, -0.17, 0.05),
            ),
            Isometry3::from_parts(
                Translation3::new(0.0, -0.1, 0.071),
                UnitQuaternion::from_euler_angles(-0.08, 0.24, -0.27),
            ),
        ];
        let contacts = sole.contacts_at(&feet, 0.5).unwrap();
        let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap();
        let (c, line) = (cone.reference(), Vector3::new(1.0, 0.4, 0.0).normalize());
        let (mut hint, mut certified) = (RayHint::default(), 0);
        for k in 0..128 {
            let com = c + Vector3::new(-0.064, -0.0256, 0.8) + line * (f64::from(k) * 1e-3);
            let origin = static_demand(75.0, &com, &c).unwrap();
            let push = linear_inertia_wrench(75.0, &com, &line, &c).unwrap();
            let settings = RaySettings {
                newton: true,
                ..RaySettings::default()
            };
            let solver = ZhengChew::default();
            let newton =
                ray_interval_warm(&solver, &cone, &origin, &push, &settings, &mut hint).unwrap();
            certified += usize::from(hint.newton.holds());
            let direct = crate::ray_interval_direct(&cone, &origin, &push).unwrap();
            let (RayInterval::Bounded { max: a, .. }, RayInterval::Bounded { max: b, .. }) =
                (newton, direct)
            else {
                panic!("{newton:?} vs {direct:?}");
            };
            assert!(
                (a - b).abs() <= 1e-7 * b,
                "ray {k}: {a} vs the direct programs' {b}"
            );
        }
        assert!(
            certified >= 120,
            "{certified} of 128 exits certified by Newton"
        );
    }
}
