//! The generator on the bundled scenarios (issue: the walking pattern generator).
//!
//! Every emitted sample is re-checked independently of the generator: the full criterion
//! `−w_G + w_L + w_A ∈ W_c` with the Clarabel backend, the CoM integrated exactly by eq. (8)–(9),
//! rest at each transfer's ends, joints within limits, feet on (never below) the terrain and a
//! swinging sole clear of it.

use nalgebra::{Isometry3, Vector3};
use std::cell::Cell;
use wrenchwalk_cone::{
    CentroidalState, FrictionModel, WrenchCone, dynamic_demand, linear_inertia_wrench,
    static_demand,
};

use wrenchwalk_cone::Wrench;
use wrenchwalk_distance::{
    AutoProjector, ClarabelProjector, ConeProjector, Projected, Projection, RayInterval,
    SolverKind, WarmStart, ZhengChew, ray_interval,
};
use wrenchwalk_kinematics::Robot;
use wrenchwalk_pattern::margin::margin;
use wrenchwalk_pattern::{
    ComState, Generated, Options, Pattern, Phase, PointMass, Scenario, TransferSettings, generate,
    sample_demand, transfer,
};
use wrenchwalk_terrain::Surface;

fn scenario(name: &str) -> Scenario {
    Scenario::from_file(format!(
        "{}/../../fixtures/scenarios/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn check_pattern(name: &str, s: &Scenario, g: &Generated) {
    let p: &Pattern = &g.pattern;
    assert!(p.samples.len() > 100, "{name}");
    let robot = Robot::from_urdf_file(&s.robot.urdf).unwrap();
    let clarabel = ClarabelProjector::default();
    for (phase, stats) in &g.stats {
        assert!(
            stats.min_margin > 0.0,
            "{name} {phase:?}: margin {}",
            stats.min_margin
        );
    }
    let (first, last) = (p.samples.first().unwrap(), p.samples.last().unwrap());
    assert_eq!(first.com.velocity.norm(), 0.0, "{name}: starts at rest");
    assert_eq!(last.com.velocity.norm(), 0.0, "{name}: ends at rest");
    assert_eq!(last.phase, Phase::End);
    for (k, sample) in p.samples.iter().enumerate() {
        // The full criterion, by an independent solver.
        let (cone, demand) = sample_demand(p, sample).unwrap();
        let answer = clarabel.project(&cone, &demand).unwrap();
        assert!(
            answer.is_inside(&demand),
            "{name} sample {k} ({:?}, step {}): outside by {:e}",
            sample.phase,
            sample.step,
            answer.distance
        );
        // Whole-body CoM tracking (the default): the CoM of the posture is the planned CoM.
        let whole_body = robot.center_of_mass(&sample.pelvis, &sample.q).unwrap();
        assert!(
            (whole_body - sample.com.position).norm() < 1e-9,
            "{name} sample {k}: whole-body CoM {:.2e} m off the plan",
            (whole_body - sample.com.position).norm()
        );
        // Joints within limits.
        for (dof, value) in sample.q.iter().enumerate() {
            let joint = robot.dof_joint(dof).unwrap();
            if let Some(l) = joint.limits {
                assert!(
                    value >= &(l.lower - 1e-9) && value <= &(l.upper + 1e-9),
                    "{name} sample {k}: {} = {value}",
                    joint.name
                );
            }
        }
        // Feet: on their footholds when in support, above the terrain when swinging.
        for (side, foothold) in [sample.left_foothold, sample.right_foothold]
            .iter()
            .enumerate()
        {
            let sole = s.sole().unwrap();
            let corners = sole.corners(&sample.soles[side]);
            match foothold {
                Some(i) => {
                    let expected = p.footholds[*i].placement.pose;
                    let off = (sample.soles[side].translation.vector - expected.translation.vector)
                        .norm();
                    assert!(
                        off < 1e-9,
                        "{name} sample {k}: support sole {side} moved by {off}"
                    );
                }
                None => {
                    for c in corners {
                        if let Some(h) = s.terrain.height_at(c.x, c.y) {
                            assert!(
                                c.z >= h - 1e-9,
                                "{name} sample {k}: swing corner below the terrain"
                            );
                        }
                    }
                }
            }
        }
        // Eq. (8)–(9): exact integration within transfers.
        if let Some(next) = p.samples.get(k + 1) {
            let dt = next.t - sample.t;
            assert!(dt > 0.0);
            let (c0, c1) = (&sample.com, &next.com);
            let dp = c1.position - c0.position - c0.velocity * dt - 0.5 * c0.acceleration * dt * dt;
            let dv = c1.velocity - c0.velocity - c0.acceleration * dt;
            assert!(
                dp.norm() < 1e-9 && dv.norm() < 1e-9,
                "{name} sample {k}: CoM jumps (dp {dp:?}, dv {dv:?})"
            );
            // At rest at every change between transfers and swings.
            if next.phase != sample.phase || next.step != sample.step {
                assert!(
                    sample.com.velocity.norm() < 1e-12,
                    "{name} sample {k}: not at rest at a phase change"
                );
            }
        }
    }
    // The jerk bound: no two successive accelerations differ by more than `max_jerk` times
    // the time between them, at the changes of phase too.
    for (k, pair) in p.samples.windows(2).enumerate() {
        let (a, b) = (&pair[0], &pair[1]);
        let change = (b.com.acceleration - a.com.acceleration).norm();
        assert!(
            change <= s.gait.max_jerk * (b.t - a.t) * (1.0 + 1e-9) + 1e-12,
            "{name} sample {k} ({:?}): the acceleration changes by {change} m/s² in {} s",
            a.phase,
            b.t - a.t
        );
    }
    // A late landing: the steps of the transfer after a swing that start within the set-down's
    // time of its start are stable on the foot that stood through the swing alone as well.
    let late = s.gait.landing_time();
    let mut stood: Option<(usize, f64)> = None;
    let mut tested = 0;
    for (k, sample) in p.samples.iter().enumerate() {
        match (sample.phase, sample.left_foothold, sample.right_foothold) {
            (Phase::Swing, Some(i), None) | (Phase::Swing, None, Some(i)) => {
                stood = Some((i, f64::NAN));
                continue;
            }
            (Phase::Swing, ..) => continue,
            _ => {}
        }
        let Some((foothold, start)) = stood.as_mut() else {
            continue;
        };
        if start.is_nan() {
            // The swing's last sample (landed) is the transfer's first.
            *start = p.samples[k - 1].t;
        }
        if sample.t - *start >= late - 1e-12 {
            stood = None;
            continue;
        }
        let contacts = &p.footholds[*foothold].contacts;
        let cone = WrenchCone::about_centroid(contacts, FrictionModel::Exact).unwrap();
        let state = CentroidalState {
            mass: p.mass,
            com: sample.com.position,
            acceleration: sample.com.acceleration,
            angular_momentum_rate: sample.angular_momentum_rate,
        };
        let demand = dynamic_demand(&state, &cone.reference()).unwrap();
        let answer = clarabel.project(&cone, &demand).unwrap();
        tested += 1;
        assert!(
            answer.is_inside(&demand),
            "{name} sample {k} ({:?}, step {}, {:.3} s after the landing): outside the stance \
             foot's cone by {:e}",
            sample.phase,
            sample.step,
            sample.t - *start,
            answer.distance
        );
    }
    let swings = p
        .samples
        .windows(2)
        .filter(|w| w[0].phase == Phase::Swing && w[1].phase != Phase::Swing)
        .count();
    assert!(
        late == 0.0 || tested >= swings,
        "{name}: {tested} late-landing samples after {swings} swings"
    );
    // The swing margin floor: every tenth single-support sample keeps, on every axis, at
    // least the default fraction of the margin the weight alone has there, measured by ray
    // intervals (the generator tests containment of pushed demands instead).
    let fraction = Options::default().swing_margin;
    let rays = AutoProjector::default();
    for (k, sample) in p.samples.iter().enumerate().step_by(10) {
        if sample.phase != Phase::Swing
            || (sample.left_foothold.is_some() && sample.right_foothold.is_some())
        {
            continue;
        }
        let (cone, demand) = sample_demand(p, sample).unwrap();
        let weight = static_demand(p.mass, &sample.com.position, &cone.reference()).unwrap();
        let (have, still) = (
            margin(&rays, &cone, &demand).unwrap(),
            margin(&rays, &cone, &weight).unwrap(),
        );
        // Ray intervals end at the cone's boundary to within the solver's tolerance.
        let slack = 1e-3;
        assert!(
            have.force >= fraction * still.force - slack
                && have.moment >= fraction * still.moment - slack,
            "{name} sample {k} (step {}): swing margin {have:?} under {fraction} of {still:?}",
            sample.step
        );
    }
    // Swing clearance: the sole's box over each swing stays clear of the terrain.
    let half = Vector3::new(0.155, 0.07, 0.055);
    let mut swing: Vec<Isometry3<f64>> = Vec::new();
    for sample in &p.samples {
        let side = match (sample.left_foothold, sample.right_foothold) {
            (None, _) => Some(0),
            (_, None) => Some(1),
            _ => None,
        };
        if let Some(side) = side {
            swing.push(sample.soles[side] * Isometry3::translation(0.0, 0.0, half.z));
        } else if !swing.is_empty() {
            // Skip the lift-off and touch-down tenth at each end (the sole leaves its own face).
            let n = swing.len();
            let mid = &swing[n / 5..n - n / 5];
            let c = s.terrain.clearance(mid, &half).unwrap();
            assert!(
                c.first_contact.is_none() && c.distance > 0.0,
                "{name}: swing clearance {c:?}"
            );
            swing.clear();
        }
    }
}

/// The default projector, counting which solver answered.
#[derive(Default)]
struct Counting {
    inner: AutoProjector,
    native: Cell<usize>,
    clarabel: Cell<usize>,
}

impl Counting {
    fn count(&self, p: Projection) -> Projection {
        let slot = match p.solver {
            SolverKind::Native => &self.native,
            _ => &self.clarabel,
        };
        slot.set(slot.get() + 1);
        p
    }
}

impl ConeProjector for Counting {
    fn project(&self, cone: &WrenchCone, point: &Wrench) -> Projected {
        self.inner.project(cone, point).map(|p| self.count(p))
    }

    fn project_warm(&self, cone: &WrenchCone, point: &Wrench, warm: &mut WarmStart) -> Projected {
        self.inner
            .project_warm(cone, point, warm)
            .map(|p| self.count(p))
    }

    fn tolerance(&self) -> f64 {
        self.inner.tolerance()
    }

    fn resolution(&self) -> f64 {
        self.inner.resolution()
    }
}

macro_rules! scenario_test {
    ($test:ident, $file:literal) => {
        #[test]
        fn $test() {
            let s = scenario($file);
            let projector = Counting::default();
            let g = generate(&s, &projector, &Options::default()).unwrap();
            check_pattern($file, &s, &g);
            // Every query of the bundled walks is one the native solver certifies: a fallback
            // to Clarabel costs ~100x a native answer (once, a round-off defect of the native
            // support generator sent 2600 of slope set 1's queries there, a third of its time).
            assert!(projector.native.get() > 1000, "{}", projector.native.get());
            assert_eq!(
                projector.clarabel.get(),
                0,
                "{}: {} of {} queries fell back to Clarabel",
                $file,
                projector.clarabel.get(),
                projector.native.get() + projector.clarabel.get()
            );
        }
    };
}

scenario_test!(flat_ground_walks_and_every_sample_checks, "flat");
scenario_test!(slope_set_1_walks_and_every_sample_checks, "slope-set-1");
scenario_test!(slope_set_2_walks_and_every_sample_checks, "slope-set-2");
scenario_test!(cylinders_walk_and_every_sample_checks, "cylinders-60deg");

/// On flat ground without `w_A`, a transfer's acceleration never exceeds the closed-form ZMP
/// (cart-table) bound, with or without a jerk bound, and reaches it at k = 1 without one.
#[test]
fn flat_transfer_respects_and_reaches_the_zmp_bound() {
    let s = scenario("flat");
    let plan = s.place_footsteps().unwrap();
    let (l, r) = plan.stance_after(0);
    let contacts: Vec<_> = [l.contacts(0.5).unwrap(), r.contacts(0.5).unwrap()].concat();
    let cone = WrenchCone::about_centroid(&contacts, FrictionModel::Exact).unwrap();
    let (g, h, mu) = (9.81, 0.72, 0.5);
    let from = Vector3::new(0.0, 0.0, h);
    let to = Vector3::new(0.0, -0.1, h);
    for (k, max_jerk) in [0.3, 1.0]
        .into_iter()
        .flat_map(|k| [(k, f64::INFINITY), (k, 20.0)])
    {
        let settings = TransferSettings {
            k,
            time_step: 0.005,
            max_samples: 100_000,
            max_speed: f64::INFINITY,
            max_jerk,
        };
        let samples = transfer(
            &ZhengChew::default(),
            &cone,
            75.0,
            from,
            to,
            &settings,
            &mut PointMass,
        )
        .unwrap();
        let mut reached = false;
        for ts in &samples {
            let a = ts.state.acceleration;
            if a.norm() == 0.0 {
                continue;
            }
            // The ZMP must stay in the support polygon along the direction of the acceleration;
            // for motion along −y the polygon's edge at the CoM's x is the outer edge of the
            // left sole (y = 0.17) when accelerating, the right sole's (y = −0.17) when braking.
            let p = ts.state.position;
            let edge = if a.y < 0.0 { 0.17 } else { -0.17 };
            let bound = (g * (edge - p.y).abs() / h).min(mu * g);
            assert!(
                a.norm() <= bound * (1.0 + 1e-7),
                "k = {k}, jerk {max_jerk}: |a| = {} > ZMP bound {bound}",
                a.norm()
            );
            if k == 1.0 && (a.norm() - bound).abs() <= 1e-6 * bound {
                reached = true;
            }
        }
        let last = samples.last().unwrap().state;
        assert!((last.position - to).norm() < 1e-9 && last.velocity.norm() == 0.0);
        // (With the jerk bound the 10 cm transfer must start braking before its acceleration
        // has ramped up to the bound.)
        if k == 1.0 && max_jerk.is_infinite() {
            assert!(reached, "at k = 1 the acceleration reaches the bound");
        }
    }
    // The same bound from the ray interval directly.
    let c = cone.reference();
    let origin = static_demand(75.0, &from, &c).unwrap();
    let push = linear_inertia_wrench(75.0, &from, &-Vector3::y(), &c).unwrap();
    let RayInterval::Bounded { max, .. } =
        ray_interval(&ZhengChew::default(), &cone, &origin, &push).unwrap()
    else {
        panic!()
    };
    assert!((max - g * 0.17 / h).abs() < 1e-7 * max);
    let _ = ComState::at_rest(from);
}

/// Infeasible requests give one error naming the step.
#[test]
fn infeasible_footholds_are_named() {
    // Slippery ground: with μ = 0.2 (friction angle 11.3°) the slope set's 20° face holds
    // nothing still; the terrain accepts the foothold (30° limit), the generator must refuse.
    let mut s = scenario("slope-set-1");
    s.gait.friction = 0.2;
    let e = generate(&s, &AutoProjector::default(), &Options::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("step") && e.contains("slope-set-1.toml"), "{e}");
    // A CoM too high for the legs: the start squat cannot even begin.
    let mut s = scenario("flat");
    s.gait.com_height = wrenchwalk_pattern::ComHeight::Constant(1.2);
    let e = generate(&s, &AutoProjector::default(), &Options::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("start") || e.contains("reach"), "{e}");
}

/// A late landing on slippery ground: the foot that stood through the swing has μ = 0.1, the
/// landed one μ = 0.5. On both, the CoM could accelerate sideways at up to ~0.5 g; should the
/// landing be late, the stance foot alone bears at most μ g = 0.98 m/s² (its friction), so the
/// steps within the window keep to that, and the transfer without the window does not.
#[test]
fn a_late_landing_keeps_the_first_steps_within_the_stance_foots_friction() {
    use wrenchwalk_cone::FlatSole;
    use wrenchwalk_pattern::{LateLanding, transfer_after_landing};
    let sole = FlatSole::new(0.31, 0.14).unwrap();
    let stood = sole
        .contacts(&Isometry3::translation(0.0, 0.1, 0.0), 0.1)
        .unwrap();
    let landed = sole
        .contacts(&Isometry3::translation(0.0, -0.1, 0.0), 0.5)
        .unwrap();
    let both = WrenchCone::about_centroid(&[stood, landed].concat(), FrictionModel::Exact).unwrap();
    let alone = WrenchCone::about_centroid(&stood, FrictionModel::Exact).unwrap();
    let (from, to) = (Vector3::new(0.0, 0.1, 0.72), Vector3::new(0.0, -0.1, 0.72));
    let window = 0.2;
    for max_jerk in [f64::INFINITY, 200.0] {
        let settings = TransferSettings {
            k: 1.0,
            time_step: 0.005,
            max_samples: 100_000,
            max_speed: f64::INFINITY,
            max_jerk,
        };
        let late = LateLanding {
            cone: &alone,
            duration: window,
        };
        let run = |late| {
            transfer_after_landing(
                &ZhengChew::default(),
                (&both, late),
                75.0,
                (from, to),
                &settings,
                &mut PointMass,
            )
            .unwrap()
        };
        let fastest_early = |samples: &[wrenchwalk_pattern::TransferSample]| {
            let mut t = 0.0;
            let mut fastest: f64 = 0.0;
            for ts in samples {
                t += ts.dt;
                if t < window - 1e-12 {
                    fastest = fastest.max(ts.state.acceleration.norm());
                }
            }
            fastest
        };
        let (guarded, plain) = (run(Some(late)), run(None));
        let bound = 0.1 * 9.81;
        assert!(
            fastest_early(&guarded) <= bound * (1.0 + 1e-6),
            "jerk {max_jerk}: {} m/s² within the window",
            fastest_early(&guarded)
        );
        assert!(
            fastest_early(&plain) > 1.1 * bound,
            "jerk {max_jerk}: without the window {} m/s²",
            fastest_early(&plain)
        );
        for samples in [&guarded, &plain] {
            let last = samples.last().unwrap().state;
            assert!((last.position - to).norm() < 1e-9 && last.velocity.norm() == 0.0);
        }
    }
}
