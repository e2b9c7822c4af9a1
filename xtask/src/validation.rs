//! `docs/validation.md` and its figures: each shipped scenario's pattern audited by the
//! independent checker (`wrenchwalk check`) and replayed on rapier (`wrenchwalk replay`), with
//! the whole-body CoM tracking on (the default) and off (the paper's CoM fixed at the hip);
//! then the MuJoCo section ([`crate::validation_mujoco`]).

use std::fmt::Write as _;

use wrenchwalk::{AuditReport, AuditSettings, Figure, audit, torque_figures};
use wrenchwalk_distance::AutoProjector;
use wrenchwalk_io::{LoadedScenario, com_tracking, load_scenario, read_pattern, reference, to_csv};
use wrenchwalk_pattern::{Options, Pattern, generate};
use wrenchwalk_sim::{ReplayReport, SimSettings, replay};

use crate::generated::{GeneratedFile, workspace_root};
use crate::walks::SCENARIOS;

/// This generator, as generated files name it.
const SOURCE: &str = "xtask/src/validation.rs";

/// The scenario whose torques the page draws, as `check --out` does.
const TORQUE_PICTURES: &str = "flat";

/// Where a torque picture of `check --out` named `file` goes.
fn torque_figure_name(slug: &str, file: &str) -> String {
    format!("docs/figures/check-{slug}-{file}")
}

/// One scenario in one CoM model: its audit and, where replayed, its replay.
struct Run {
    slug: &'static str,
    title: String,
    tracked: bool,
    audit: AuditReport,
    replay: Option<ReplayReport>,
    /// The torque pictures of the audit (flat ground, whole-body CoM only): file name, SVG.
    torque_figures: Vec<Figure>,
}

fn pattern(loaded: &LoadedScenario, tracked: bool) -> Result<Pattern, String> {
    let options = Options {
        whole_body_com: tracked,
        ..Options::default()
    };
    generate(&loaded.scenario, &AutoProjector::default(), &options)
        .map(|g| g.pattern)
        .map_err(|e| e.to_string())
}

fn run(slug: &'static str, tracked: bool, replayed: bool) -> Result<Run, String> {
    let path = workspace_root().join(format!("fixtures/scenarios/{slug}.toml"));
    let loaded =
        load_scenario(path.to_str().ok_or("non-UTF-8 path")?).map_err(|e| e.to_string())?;
    let table =
        read_pattern(&to_csv(&pattern(&loaded, tracked)?), slug).map_err(|e| e.to_string())?;
    let audit = audit(&table, &loaded, &AuditSettings::default()).map_err(|e| e.to_string())?;
    let title = loaded
        .scenario
        .name
        .clone()
        .unwrap_or_else(|| slug.to_string());
    let torque_figures = match (&audit.torques, slug == TORQUE_PICTURES && tracked) {
        (Some(torques), true) => {
            torque_figures(&table, &loaded, torques, &title).map_err(|e| e.to_string())?
        }
        _ => Vec::new(),
    };
    let replay = if replayed {
        let spec = &loaded.scenario.robot;
        let reference = reference(&table, [spec.left_sole.clone(), spec.right_sole.clone()]);
        Some(
            replay(
                &loaded.robot,
                &loaded.scenario.terrain,
                loaded.scenario.gait.friction,
                &reference,
                &SimSettings::ideal(),
            )
            .map_err(|e| format!("{slug}: {e}"))?,
        )
    } else {
        None
    };
    Ok(Run {
        slug,
        title,
        tracked,
        audit,
        replay,
        torque_figures,
    })
}

fn model(tracked: bool) -> &'static str {
    if tracked {
        "whole-body CoM"
    } else {
        "CoM fixed at the hip"
    }
}

fn mm(v: &nalgebra::Vector3<f64>) -> String {
    format!("{:.1} / {:.1} / {:.1}", v.x * 1e3, v.y * 1e3, v.z * 1e3)
}

fn figure_name(r: &Run) -> String {
    format!(
        "docs/figures/replay-{}-{}.svg",
        r.slug,
        if r.tracked { "tracked" } else { "hip" }
    )
}

fn page(runs: &[Run]) -> String {
    let ideal = SimSettings::ideal();
    let mut s = String::from(
        "# Validation: the auditor and physics replay\n\n\
         Two checks that do not trust the generator. **`wrenchwalk check`** recomputes every\n\
         sample from the pattern's pelvis poses and joint angles alone — forward kinematics for\n\
         the whole-body CoM and the soles, finite differences for the CoM's acceleration and\n\
         the joints' speeds, eq. (6) for the centroidal angular momentum and its rate — and\n\
         decides `−w_G + w_L + w_A ∈ W_c` with Clarabel, besides feet below the terrain, support\n\
         feet lifting or sliding, and joints beyond their URDF limits or speeds.\n\
         **`wrenchwalk replay`** plays the joint angles on a rapier multibody (free pelvis,\n\
         force-based joint servos, the scenario's friction) and measures whether the robot\n\
         falls, how far the support feet slide and how far the simulated CoM strays from the\n\
         plan — the paper's §8 evidence (Fig. 6).\n\n\
         Each scenario is generated twice: with the whole-body CoM on the plan (the default:\n\
         the pelvis is placed so that the CoM of the whole posture, swinging leg included, is\n\
         the planned CoM) and with the paper's model (the CoM a point fixed in the pelvis frame,\n\
         §8.3; `wrenchwalk walk --pelvis-com`).\n\n\
         ## The auditor\n\n\
         | scenario | CoM model | verdict | failures | smallest margin, transfer | swing | planned vs whole-body CoM, max x / y / z (mm) | highest τ / effort limit | largest jerk (m/s³) |\n\
         |---|---|---|---:|---:|---:|---|---|---:|\n",
    );
    for r in runs {
        let a = &r.audit;
        let margin = |phase: &str| {
            a.phases
                .get(phase)
                .map_or("–".into(), |p| format!("{:.1}", p.min_margin))
        };
        let torque = a.torques.as_ref().and_then(|t| {
            t.joints
                .iter()
                .filter_map(|j| j.ratio().map(|r| (r, j)))
                .max_by(|x, y| x.0.total_cmp(&y.0))
                .map(|(r, j)| format!("{:.0} % ({}, {:.0} N·m)", 100.0 * r, j.joint, j.peak))
        });
        let kinds: std::collections::BTreeSet<&str> =
            a.failures.iter().map(|f| f.kind.name()).collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {:.0} |",
            r.title,
            model(r.tracked),
            if a.passed() {
                "passed".to_string()
            } else {
                format!(
                    "**failed** ({})",
                    kinds.into_iter().collect::<Vec<_>>().join(", ")
                )
            },
            a.failures.len(),
            margin("transfer"),
            margin("swing"),
            mm(&a.com_deviation_max),
            torque.unwrap_or_else(|| "–".into()),
            a.jerk.max,
        );
    }
    let mut t = String::new();
    for r in runs.iter().filter(|r| !r.torque_figures.is_empty()) {
        let _ = write!(
            t,
            "\n### Joint torques, {}, {}\n\n\
             As `wrenchwalk check --out DIR` draws them (the Fig. 6 style of the CoM pictures):\n\
             each joint's torque over its URDF effort limit against time, the limits ±1 dashed, the\n\
             swing phases shaded; the legs, then the joints off the legs that carry a torque.\n",
            r.title,
            model(r.tracked)
        );
        for (file, _) in &r.torque_figures {
            let _ = write!(
                t,
                "\n![{}: joint torques ({file})]({})\n",
                r.title,
                torque_figure_name(r.slug, file).trim_start_matches("docs/"),
            );
        }
    }
    let _ = write!(
        s,
        "\nMargins as the auditor measures them: the {}; in N or N·m, whichever is smaller.\n\
         With the whole-body CoM on the plan the auditor's CoM and the plan agree to well under\n\
         a millimetre; with the CoM fixed at the hip they differ by centimetres: the legs move\n\
         the true CoM, as the paper's §8.3 says.\n\n\
         {}{}{}\n\
         ## Replay on rapier\n\n\
         The ideal robot (`wrenchwalk replay --ideal`), which judges the pattern's balance alone:\n\
         1 ms steps with {} substeps, stiff servos ({:.0e} N·m/rad, damping {:.0e} N·m·s/rad)\n\
         without torque limits, the joints the pattern holds still welded, open loop; a fall when\n\
         the pelvis tilts more than 30° from the plan, drops 0.2 m below it, or a link other than\n\
         a foot touches the terrain. The robot as built, replay's default, is the next section's.\n\n\
         | scenario | CoM model | fell | slip left / right (mm) | CoM − plan max x / y / z (mm) | RMS x / y / z (mm) |\n\
         |---|---|---|---|---|---|\n",
        AuditReport::MARGIN_DEFINITION,
        limits_today(runs),
        AuditSettings::documentation(),
        t,
        ideal.substeps,
        ideal.stiffness,
        ideal.damping,
    );
    for r in runs {
        let Some(p) = &r.replay else { continue };
        let fell = p.fell.as_ref().map_or("no".to_string(), |f| {
            format!("**at {:.2} s**: {}", f.time, f.reason)
        });
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.1} / {:.1} | {} | {} |",
            r.title,
            model(r.tracked),
            fell,
            p.slip[0].max * 1e3,
            p.slip[1].max * 1e3,
            mm(&p.com_vs_plan.max),
            mm(&p.com_vs_plan.rms),
        );
    }
    s.push_str(
        "\nSlip: the largest horizontal travel of a sole while in support, from where it \
         touched down. The figures show the CoM against time as the paper's Fig. 6 does: \
         planned dashed, the whole-body CoM of the commanded joint angles thin, simulated \
         solid.\n",
    );
    for r in runs.iter().filter(|r| r.replay.is_some()) {
        let _ = write!(
            s,
            "\n### {}, {}\n\n![{0}: planned and simulated CoM]({})\n",
            r.title,
            model(r.tracked),
            figure_name(r).trim_start_matches("docs/"),
        );
    }
    s.push_str(&closed_loop_section());
    s.push_str(&crate::validation_mujoco::section());
    s
}

/// The section on the robot as built, `wrenchwalk replay`'s default: its settings, what the
/// stabiliser does and what it measured. The figures are measured by hand (`wrenchwalk
/// replay`, release build, the built-in patterns and TALOS's from `init`), not replayed here:
/// each replay with every joint servoed takes minutes. The flat walk's pair and the push are
/// CI tests (`closing_the_loop_walks_a_robot_as_built_that_falls_open_loop`,
/// `closing_the_loop_recovers_from_a_push_mid_double_support`).
fn closed_loop_section() -> String {
    let g = wrenchwalk_sim::Stabiliser::default();
    let d = SimSettings::default();
    format!(
        "\n## The robot as built, closed loop (replay's default)\n\n\
         By default `wrenchwalk replay` simulates the robot the way a real humanoid executes a \
         pattern. **Rapier settings:** {dt} ms steps, {sub} solver substeps, contacts \
         re-detected every step, friction in the position-correction pass, rapier 0.36's \
         default soft contact (against the fixed terrain: natural frequency 60 Hz, damping \
         ratio 10, 5 mm allowed penetration), restitution 0, the scenario's μ. **Servos:** \
         every joint servoed (arms, waist, head and toes too), `τ = k (q* − q) + d (q̇* − q̇)` \
         at k = {k} N·m/rad and d = {dm} N·m·s/rad — the order of the position servos of \
         humanoids simulated with mc_rtc (JVRC-1: hip 5000, knee 6000, ankle 3000 N·m/rad) — \
         each capped at its URDF effort limit. **Stabiliser** (`wrenchwalk-sim`, after Caron \
         et al. 2019 with exact cones): at every physics step the contact wrench the \
         reference needs plus a CoM feedback force `m (k_p (c* − c) + k_d (ċ* − ċ))` at the \
         measured CoM (k_p = {kp} s⁻², k_d = {kd} s⁻¹), projected onto the exact contact \
         wrench cone of the feet's contact points as rapier found them (moments weighed by \
         ℓ = {l} m), its forces the ones nearest the least-squares forces of the same wrench \
         (each contact asked for friction in proportion to its load) with every contact \
         keeping {reserve:.0} % of its friction in reserve where the wrench allows it (the \
         least share that makes the wrench where it needs more), turned into joint torques by inverse dynamics and \
         fed forward to the servos as target offsets τ/k. Every commanded force is checked \
         inside its friction cone (the report's `stabiliser` line). `--open-loop` plays the \
         same robot without the stabiliser; `--ideal` is the previous section's robot.\n\n\
         Measured (release build):\n\n\
         | walk | closed loop: fell | slip left / right (mm) | CoM − plan max x / y / z (mm) | open loop, same servos |\n\
         |---|---|---|---|---|\n\
         | flat | no | 1.6 / 1.7 | 5.2 / 5.8 / 2.3 | **falls at 5.19 s** (first single support) |\n\
         | slope set 1 | no | 2.7 / 1.0 | 9.0 / 7.9 / 3.5 | **falls at 8.53 s** |\n\
         | slope set 2 | no | 2.2 / 1.8 | 9.7 / 9.1 / 3.5 | **falls at 8.78 s** |\n\
         | cylinders, 60° | no | 3.1 / 2.4 | 11.3 / 8.3 / 4.5 | **falls at 10.89 s** |\n\
         | TALOS, flat | no | 1.8 / 1.8 | 4.4 / 11.7 / 1.8 | **falls at 2.73 s** |\n\n\
         Closed loop every walk goes to the end, the feet slipping under 5 mm and the CoM \
         within 12 mm of the plan on every axis, every commanded force inside its cone; the \
         wishes are feasible at almost every step (49 of 57 530 projected on the cylinders, \
         none elsewhere). The slip was the last bound met. Where it happened was measured \
         step by step: a support foot bearing under a tenth of the weight, mostly the one \
         the CoM is leaving in the last tenths of a second of a transfer (the paper's \
         transfer ends with the CoM over the next foot), slid at the friction limit \
         (tangential force μ times its normal force, read from rapier's contact impulses): \
         the projection's certificate, fed forward as it was, held that foot at its \
         friction limit with the feet squeezed together. Spread among the contacts that push \
         (each asked for friction in proportion to its load) the same wrench leaves it \
         unloaded: before, the slip was 3.4 / 6.2 (flat), 6.0 / 5.8, 6.4 / 3.2, 3.8 / 7.5 \
         and 12.2 / 6.1 mm (TALOS), the CoM up to 21.6 mm off the plan (TALOS sideways). \
         That spread still started from the certificate and went toward the even sharing \
         only until a friction cone stopped it, leaving a contact at its limit, and the \
         certificate jumped by tens to hundreds of newtons between physics steps as rapier's \
         contact points came and went: the slip depended on round-off. Slope set 2's pattern \
         with 1e-8 of noise added (five seeds) slid between 1.4 and 7.5 mm, and the pattern of \
         the exact ray exits (Newton's finish, moving it by 5e-8 m/s² at most) 3.6 mm (5.3 mm \
         with an earlier build of them). The \
         forces are now the ones nearest the even sharing that keep the reserve, a strictly \
         convex problem solved by Newton's method on its six-dimensional dual: unique and \
         continuous in the wish. The unperturbed pattern, four of the noisy ones and Newton's \
         then slid 1.7 to 2.2 mm, and the table is \
         the walks with Newton's exits. At most 81 % of μ was asked of any contact except \
         at the cylinders' 49 projected steps, where the wish was beyond the cone itself.\n\n\
         **Pushes** (`--push T,IX,IY,IZ`, 0.1 s at the pelvis), flat walk, 30 N·s at 4.0 s, \
         mid double support while the CoM moves onto the left foot: to the right (toward \
         the foot being left) the stabiliser brings the CoM back over the left foot before \
         the right one lifts and the robot walks to the end (CoM within 23 mm of the plan \
         during the push, within 10 mm from half a second after it); open loop it falls, as it does unpushed \
         at these servo gains. To the left (toward the next support) the push puts the \
         capture point `c + ċ/ω` about 19 cm to the left, beyond the left sole's outer edge \
         (17 cm): no ankle strategy recovers that without a step, and the robot falls at \
         5.10 s, closed loop too.\n",
        dt = d.time_step * 1e3,
        sub = d.substeps,
        k = d.stiffness,
        dm = d.damping,
        kp = g.com_stiffness,
        kd = g.com_damping,
        l = g.moment_length,
        reserve = 100.0 * (1.0 - wrenchwalk_sim::FRICTION_RESERVE),
    )
}

/// What the table's torque and jerk columns say today, in words: which walks fail
/// `joint_torque` and why, and whether any scenario bounds the jerk.
fn limits_today(runs: &[Run]) -> String {
    let mut over: Vec<String> = Vec::new();
    for r in runs.iter().filter(|r| r.tracked) {
        let joints: std::collections::BTreeSet<&str> = r
            .audit
            .torques
            .iter()
            .flat_map(|t| t.over_limit().map(|j| j.joint.as_str()))
            .collect();
        if !joints.is_empty() {
            over.push(format!(
                "{} ({})",
                r.title,
                joints.into_iter().collect::<Vec<_>>().join(", ")
            ));
        }
    }
    let mut s = String::new();
    if !over.is_empty() {
        let _ = write!(
            s,
            "Walks that fail `joint_torque`, with the joints over their URDF effort limit: {}. The\n\
             generator keeps within them unless the scenario turns gait.torque_limits off.",
            over.join("; ")
        );
    }
    if runs.iter().all(|r| !r.audit.jerk.bounded()) {
        s.push_str(if s.is_empty() { "" } else { " " });
        s.push_str(
            "No scenario bounds the jerk (`gait.max_jerk`): the jerks are reported, the paper's\n\
             λ switching at once on time steps as short as the generator's segment ends.",
        );
    }
    if s.is_empty() { s } else { s + "\n\n" }
}

/// The validation page and its replay figures.
pub(crate) fn docs() -> Result<Vec<GeneratedFile>, String> {
    // Each scenario's two runs, one thread each (their generation, audit and replay are
    // independent); kept in this order. The paper's model is replayed on flat ground only, for
    // the comparison; audited on all.
    let runs = crate::generated::in_parallel(
        SCENARIOS
            .iter()
            .flat_map(|&slug| [(slug, true, true), (slug, false, slug == "flat")])
            .map(|(slug, tracked, replayed)| move || run(slug, tracked, replayed)),
    )?;
    let mut files = Vec::new();
    for r in &runs {
        for (file, svg) in &r.torque_figures {
            files.push(GeneratedFile::svg(
                torque_figure_name(r.slug, file),
                svg,
                "docs",
                SOURCE,
            ));
        }
        if let Some(p) = &r.replay {
            let label = format!("{}, {}", r.title, model(r.tracked));
            files.push(GeneratedFile::svg(
                figure_name(r),
                &com_tracking(p, &label),
                "docs",
                SOURCE,
            ));
        }
    }
    files.push(GeneratedFile::markdown(
        "docs/validation.md",
        &page(&runs),
        "docs",
        SOURCE,
    ));
    Ok(files)
}
