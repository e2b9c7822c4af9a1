//! `wrenchwalk init URDF --out DIR`: a ready scenario folder for a robot as it comes.
//!
//! It surveys the robot ([`survey`]: root, legs, soles, mass, standing CoM height, reach),
//! scales the gait to it (step length, swing height and duration from the standing CoM height,
//! against the paper's robot), and then tries: for each candidate CoM height, from just below
//! standing down to 70 % of it, shorter steps, lower swings and slower swings, it generates the
//! walk and audits it with `wrenchwalk check`'s auditor, and keeps the first that passes. So the folder it writes is one
//! that `wrenchwalk walk` walks and `wrenchwalk check` passes, with no edits; when no candidate
//! does, it stops with what ruled each out.

mod feet;
mod plan;
mod survey;

use std::path::{Path, PathBuf};

use wrenchwalk_io::{InlineTable, LoadedScenario, PatternTable, TomlValue, TomlWriter};
use wrenchwalk_kinematics::{Robot, SoleFrame};
use wrenchwalk_pattern::{Generated, Options, PatternError, Phase, Scenario, generate};
use wrenchwalk_terrain::InMemory;

pub(crate) use plan::TerrainChoice;
use plan::{Spacing, footsteps};
use survey::{RootAxis, Survey};

use crate::error::CliError;
use crate::outdir::OutputFolder;
use wrenchwalk_io::check::{AuditSettings, FailureKind, audit, audit_torques};

/// The standing CoM height of the paper's robot (our fixture, legs straight), m: the scale
/// the built-in gaits were chosen at.
const PAPER_STANDING_COM: f64 = 0.84;
/// The fixture gait's step length on flat ground, m, at [`PAPER_STANDING_COM`].
const PAPER_STEP: f64 = 0.25;
/// The fixture gait's swing apex, m.
const PAPER_SWING_HEIGHT: f64 = 0.06;
/// The fixture gait's swing duration, s.
const PAPER_SWING_DURATION: f64 = 0.8;
/// CoM heights tried, as fractions of the standing CoM height, highest first.
const COM_FRACTIONS: [f64; 13] = [
    0.95, 0.94, 0.93, 0.92, 0.91, 0.9, 0.89, 0.88, 0.86, 0.83, 0.8, 0.75, 0.7,
];
/// Step lengths tried at each CoM height, as fractions of the scaled step, longest first: a
/// high CoM leaves the legs little reach for long steps.
const STEP_FRACTIONS: [f64; 4] = [1.0, 0.75, 0.5, 0.35];
/// Swing heights tried at each CoM height and step, as fractions of the scaled swing height,
/// highest first. The swing lifts the sole flat, straight up from where it stood: the rear
/// foot, behind the hip, folds its knee as it rises and tilts the shank forward over the flat
/// foot, so the lift sets how far the rear ankle must dorsiflex. Ankles with little
/// dorsiflexion (Romeo's 30°) need a low lift (a step shorter than the leg's reach is not
/// enough: the rear foot still rises behind the hip).
const SWING_HEIGHT_FRACTIONS: [f64; 3] = [1.0, 0.6, 0.4];
/// Swing slowdowns tried at each CoM height, step and swing height (joint speed limits),
/// fastest first.
const SWING_SLOWDOWNS: [f64; 3] = [1.0, 1.6, 2.5];

/// What `wrenchwalk init` was asked for.
#[derive(Debug, Clone)]
pub(crate) struct InitRequest {
    /// The robot's URDF.
    pub(crate) urdf: PathBuf,
    /// The folder to write.
    pub(crate) out: PathBuf,
    /// The terrain.
    pub(crate) terrain: TerrainChoice,
}

/// One gait tried.
#[derive(Debug, Clone, Copy)]
struct Choice {
    com_height: f64,
    spacing: Spacing,
    swing_height: f64,
    swing_duration: f64,
}

/// Surveys the robot, finds a gait that walks and passes the audit, and writes the folder;
/// `say` gets each line to print as it is found (the survey first, so that it is there when
/// no gait works).
pub(crate) fn run(request: &InitRequest, say: &mut dyn FnMut(&str)) -> Result<(), CliError> {
    let urdf = std::path::absolute(&request.urdf)
        .map_err(|e| wrenchwalk_io::IoError::file(&request.urdf, e))?;
    let file = urdf.display().to_string();
    let text =
        std::fs::read_to_string(&urdf).map_err(|e| wrenchwalk_io::IoError::file(&urdf, e))?;
    // Named by the file even where the model's own message is not.
    let robot = Robot::from_urdf_str_named(&text, &file).map_err(|e| CliError::Init {
        file: file.clone(),
        message: format!("not a robot the generator can load: {e}"),
    })?;
    crate::console::robot_warnings(&urdf, &robot);
    let survey = Survey::of(&robot, &file)?;
    for line in survey_lines(&survey, &robot) {
        say(&line);
    }
    // The robot's size against the paper's: steps, swings and their duration scale with it.
    let scale = survey.standing_com / PAPER_STANDING_COM;
    let across = survey.foot_spacing.max(survey.sole.width + 0.04);
    let terrain = request.terrain;
    let mut ruled_out: Vec<Tried> = Vec::new();
    let mut found = None;
    // Only flat ground's footholds follow the step length; the others are the terrain's.
    let steps: &'static [f64] = if terrain == TerrainChoice::Flat {
        &STEP_FRACTIONS
    } else {
        &STEP_FRACTIONS[..1]
    };
    let tries = COM_FRACTIONS.into_iter().flat_map(|c| {
        steps.iter().flat_map(move |&s| {
            SWING_HEIGHT_FRACTIONS
                .into_iter()
                .flat_map(move |h| SWING_SLOWDOWNS.into_iter().map(move |w| (c, s, h, w)))
        })
    });
    // A gait one of whose postures a leg cannot take (out of reach, past a joint limit) is
    // not tried slower: a slower swing passes through the same postures (and the generator
    // already slows each swing for its momentum).
    let mut same_postures: Option<(f64, f64, f64)> = None;
    // A gait whose squat needs more torque than a joint has is not tried with other steps or
    // swings: the squat (straight down over the feet to the CoM height) is the same for all.
    let mut same_squat: Option<f64> = None;
    for (fraction, step, lift, slowdown) in tries {
        if same_postures == Some((fraction, step, lift)) || same_squat == Some(fraction) {
            continue;
        }
        let choice = Choice {
            com_height: fraction * survey.standing_com,
            spacing: Spacing {
                step: PAPER_STEP * scale * step,
                across,
            },
            swing_height: PAPER_SWING_HEIGHT * scale * lift,
            swing_duration: PAPER_SWING_DURATION * scale.sqrt() * slowdown,
        };
        let files = Files::new(&survey, &urdf, &text, terrain, choice)?;
        match files.try_walk() {
            Ok(generated) => {
                found = Some(([fraction, step, lift, slowdown], choice, files, generated));
                break;
            }
            Err(failure) if failure.every_gait => {
                return Err(CliError::Init {
                    file,
                    message: format!("no gait can pass the audit: {}", failure.why),
                });
            }
            Err(failure) => {
                if failure.posture {
                    same_postures = Some((fraction, step, lift));
                }
                if failure.squat {
                    same_squat = Some(fraction);
                }
                ruled_out.push(Tried {
                    at: [fraction, step, lift, slowdown],
                    why: format!(
                        "CoM {:.3} m, step {:.3} m, swing height {:.3} m, swing {:.2} s: {}",
                        choice.com_height,
                        choice.spacing.step,
                        choice.swing_height,
                        choice.swing_duration,
                        failure.why
                    ),
                    squat_torque: failure.squat,
                });
            }
        }
    }
    let Some((at, choice, files, generated)) = found else {
        let (highest, lowest) = (
            ruled_out.first().map_or("", |t| t.why.as_str()),
            ruled_out.last().map_or("", |t| t.why.as_str()),
        );
        return Err(CliError::Init {
            file,
            message: format!(
                "none of the {} gaits tried walks {} and passes the audit (CoM heights from {:.0} \
                 to {:.0} % of standing, shorter steps, lower and slower swings). The highest \
                 CoM fails \
                 as: {highest}. The lowest fails as: {lowest}. A joint limit or the reach named \
                 there is what rules it out: footholds closer together, or a wider joint range, \
                 would make it feasible{}",
                ruled_out.len(),
                terrain.name(),
                100.0 * COM_FRACTIONS[0],
                100.0 * COM_FRACTIONS[COM_FRACTIONS.len() - 1],
                torque_clause(&ruled_out),
            ),
        });
    };
    say(&format!(
        "chosen: CoM height {:.3} m ({:.0} % of standing), step {:.3} m, feet {:.3} m apart, \
         swing height {:.3} m, swing {:.2} s (scaled by {:.2} from the paper's robot)",
        choice.com_height,
        100.0 * choice.com_height / survey.standing_com,
        choice.spacing.step,
        choice.spacing.across,
        choice.swing_height,
        choice.swing_duration,
        scale
    ));
    if let Some(first) = ruled_out.first() {
        say(&format!(
            "ruled out first ({} gaits), the highest: {}",
            ruled_out.len(),
            first.why
        ));
    }
    // Why the step and the swing are below their scaled values: the same gait with the next
    // longer step, or the next higher swing, at its fastest.
    let [fraction, step, lift, _] = at;
    let failed = |at: [f64; 4]| ruled_out.iter().find(|t| t.at == at);
    let longer = STEP_FRACTIONS.iter().rev().find(|&&s| s > step);
    if let Some(t) = longer.and_then(|&s| failed([fraction, s, lift, SWING_SLOWDOWNS[0]])) {
        say(&format!("a longer step fails: {}", t.why));
    }
    let higher = SWING_HEIGHT_FRACTIONS.iter().rev().find(|&&h| h > lift);
    if let Some(t) = higher.and_then(|&h| failed([fraction, step, h, SWING_SLOWDOWNS[0]])) {
        say(&format!("a higher swing fails: {}", t.why));
    }
    for line in limit_lines(&robot, &generated) {
        say(&line);
    }
    let written = files.write(&request.out, &survey.feet_svg)?;
    say(&format!(
        "feet: {} (both feet from above: collision outlines, sole rectangles and frames; check \
         the soles there)",
        request.out.join(FEET_SVG).display()
    ));
    say(&format!(
        "wrote {} (walk it: wrenchwalk walk {})",
        request.out.display(),
        written.display()
    ));
    Ok(())
}

/// The survey, one line per finding.
fn survey_lines(s: &Survey, robot: &Robot) -> Vec<String> {
    let mut lines = vec![match s.root_axes() {
        None => format!("root link `{}`: {}", s.root, s.axes_text()),
        Some(_) => format!(
            "root link `{}`: {} (from the feet: the soles' normals and their spacing; written \
             as robot.root_forward, robot.root_up)",
            s.root,
            s.axes_text()
        ),
    }];
    for leg in &s.legs {
        lines.push(format!(
            "{} leg: {} joints ({}); IK: {}",
            leg.side,
            leg.joints.len(),
            leg.joints.join(", "),
            match &leg.not_closed_form {
                None => "closed form".to_string(),
                Some(why) => format!("damped least squares (no closed form: {why})"),
            }
        ));
        let p = leg.sole_pose.translation.vector;
        let (r, pi, y) = leg.sole_pose.rotation.euler_angles();
        lines.push(format!(
            "{} sole: {} ({}), at [{:.3}, {:.3}, {:.3}] m, rpy [{:.1}, {:.1}, {:.1}]° in the \
             root frame; {:.3} × {:.3} m, {}",
            leg.side,
            if leg.sole.is_link_frame() {
                format!("link `{}`", leg.sole.link)
            } else {
                leg.sole.to_string()
            },
            leg.sole_source,
            p.x,
            p.y,
            p.z,
            r.to_degrees(),
            pi.to_degrees(),
            y.to_degrees(),
            s.sole.length,
            s.sole.width,
            s.sole.source
        ));
    }
    lines.push(format!(
        "mass {:.2} kg over {} links; standing CoM {:.3} m above the soles, {:.3} m ahead of \
         them; leg reach {:.3} m; feet {:.3} m apart",
        s.mass,
        robot.links().len(),
        s.standing_com,
        s.com_ahead,
        s.reach,
        s.foot_spacing
    ));
    lines
}

/// The joints whose limits the chosen walk comes near: within 10 % of the range from a
/// position limit, or above 70 % of a speed limit.
fn limit_lines(robot: &Robot, generated: &Generated) -> Vec<String> {
    let samples = &generated.pattern.samples;
    let mut lines = Vec::new();
    for joint in robot.joints() {
        let Some(dof) = joint.dof else { continue };
        let values: Vec<f64> = samples.iter().map(|s| s.q[dof]).collect();
        let (lo, hi) = values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let mut notes = Vec::new();
        if let Some(l) = joint.limits {
            let range = l.upper - l.lower;
            if range > 0.0 && (lo - l.lower < 0.1 * range || l.upper - hi < 0.1 * range) {
                notes.push(if lo == hi {
                    format!(
                        "held at {lo:.3}, at the edge of [{:.3}, {:.3}]",
                        l.lower, l.upper
                    )
                } else {
                    format!(
                        "moves in [{lo:.3}, {hi:.3}] of [{:.3}, {:.3}]",
                        l.lower, l.upper
                    )
                });
            }
        }
        if let Some(v) = joint.velocity_limit.filter(|v| *v > 0.0) {
            let fastest = samples
                .windows(2)
                .map(|w| ((w[1].q[dof] - w[0].q[dof]) / (w[1].t - w[0].t)).abs())
                .filter(|r| r.is_finite())
                .fold(0.0, f64::max);
            if fastest > 0.7 * v {
                notes.push(format!("reaches {fastest:.3} of {v:.3} rad/s"));
            }
        }
        if !notes.is_empty() {
            lines.push(format!(
                "limit: joint `{}` {}",
                joint.name,
                notes.join(", ")
            ));
        }
    }
    if lines.is_empty() {
        lines.push(
            "limits: no joint comes within 10 % of a position limit or 70 % of a speed limit"
                .into(),
        );
    }
    lines
}

/// Whether the generator stopped because the squat (the start phase) needs more torque than a
/// joint's effort limit: the same for every gait of that CoM height.
fn squat_torque(e: &PatternError) -> bool {
    match e {
        PatternError::AtStep { source, .. } => squat_torque(source),
        PatternError::InPhase { phase, source, .. } => {
            *phase == Phase::Start.name() && matches!(**source, PatternError::JointTorque { .. })
        }
        _ => false,
    }
}

/// What the message of a failed search adds when squats needed more torque than a joint has:
/// how many CoM heights, and the first.
fn torque_clause(ruled_out: &[Tried]) -> String {
    let squats: Vec<&Tried> = ruled_out.iter().filter(|t| t.squat_torque).collect();
    match squats.first() {
        None => String::new(),
        Some(first) => format!(
            ". The squat of {} CoM heights needs more torque than a joint's URDF effort limit, \
             the first: {}",
            squats.len(),
            first.why
        ),
    }
}

/// A gait tried and ruled out.
struct Tried {
    /// Its CoM height, step, swing height and swing duration factors.
    at: [f64; 4],
    /// The gait and why it failed.
    why: String,
    /// Whether its squat needs more torque than a joint's effort limit.
    squat_torque: bool,
}

/// Why a gait was ruled out.
struct Failure {
    /// The reason, as one clause.
    why: String,
    /// Whether a leg cannot take one of the walk's postures (out of reach, past a joint
    /// limit): the same gait played slower fails the same.
    posture: bool,
    /// Whether the first sample's posture is past a joint limit: every gait starts from it
    /// (upright over the feet, the joints off the legs held where the URDF's zero puts them).
    every_gait: bool,
    /// Whether the squat fails (a joint torque in the `start` phase): every gait of the same
    /// CoM height squats the same.
    squat: bool,
}

impl Failure {
    fn other(why: impl std::fmt::Display) -> Self {
        Failure {
            why: why.to_string(),
            posture: false,
            every_gait: false,
            squat: false,
        }
    }
}

/// The scenario folder's files for one choice, in memory (the URDF by its absolute path).
struct Files {
    terrain: TerrainChoice,
    scenario: String,
    footsteps: String,
    terrain_text: &'static str,
    urdf: PathBuf,
    urdf_text: String,
}

impl Files {
    fn new(
        survey: &Survey,
        urdf: &Path,
        urdf_text: &str,
        terrain: TerrainChoice,
        choice: Choice,
    ) -> Result<Self, CliError> {
        Ok(Files {
            terrain,
            scenario: scenario_text(survey, urdf, terrain, choice)?,
            footsteps: footsteps(terrain, choice.spacing)?,
            terrain_text: terrain.terrain_text()?,
            urdf: urdf.to_path_buf(),
            urdf_text: urdf_text.to_owned(),
        })
    }

    fn scenario_path(&self) -> PathBuf {
        PathBuf::from(format!("scenarios/{}.toml", self.terrain.name()))
    }

    fn source(&self) -> InMemory {
        let name = self.terrain.name();
        InMemory::new()
            .with(self.scenario_path(), self.scenario.as_str())
            .with(format!("terrains/{name}.toml"), self.terrain_text)
            .with(format!("footsteps/{name}.toml"), self.footsteps.as_str())
            .with(&self.urdf, self.urdf_text.as_str())
    }

    /// Generates the walk and audits it as `wrenchwalk check` would; why, when either fails.
    fn try_walk(&self) -> Result<Generated, Failure> {
        let source = self.source();
        let scenario =
            Scenario::from_source(&source, self.scenario_path()).map_err(Failure::other)?;
        let generated = generate(
            &scenario,
            &wrenchwalk_distance::AutoProjector::default(),
            &Options::default(),
        )
        .map_err(|e| Failure {
            posture: matches!(e, PatternError::Reach { .. }),
            why: e.to_string(),
            every_gait: false,
            squat: squat_torque(&e),
        })?;
        let table = PatternTable::from_pattern(&generated.pattern, "pattern.csv");
        let loaded = LoadedScenario::from_source(&source, &self.scenario_path(), "init")
            .map_err(Failure::other)?;
        // The torque pass (inverse dynamics per sample, about 1 ms per double-support sample)
        // only for a gait that passes everything else: most candidates fail sooner.
        let cheap = AuditSettings {
            torques: false,
            ..AuditSettings::default()
        };
        let mut report = audit(&table, &loaded, &cheap).map_err(Failure::other)?;
        if report.passed() {
            let (torques, failures) = audit_torques(&table, &loaded, &AuditSettings::default())
                .map_err(Failure::other)?;
            report.torques = Some(torques);
            report.failures = failures;
            if let Some(first) = report.failures.first()
                && first.phase == Phase::Start.name()
            {
                return Err(Failure {
                    why: format!(
                        "the audit fails {} times, first {} in the squat at t = {:.3} s: {} \
                         (every step and swing of this CoM height squats so)",
                        report.failures.len(),
                        first.kind.name(),
                        first.t,
                        first.message
                    ),
                    posture: false,
                    every_gait: false,
                    squat: true,
                });
            }
        }
        // The first sample is the upright posture every gait starts from: a joint past its
        // limit there rules them all out.
        let at_start = report
            .failures
            .iter()
            .find(|f| f.sample == 0 && f.kind == FailureKind::JointLimit);
        if let Some(first) = at_start {
            return Err(Failure {
                why: format!(
                    "the audit fails the first sample (t = {:.3} s), the upright posture every \
                     gait starts from (legs straight, the other joints held at the URDF's \
                     zero): {}",
                    first.t, first.message
                ),
                posture: true,
                every_gait: true,
                squat: false,
            });
        }
        match report.failures.first() {
            None => Ok(generated),
            Some(first) => Err(Failure::other(format!(
                "the audit fails {} times, first {} at t = {:.3} s: {}",
                report.failures.len(),
                first.kind.name(),
                first.t,
                first.message
            ))),
        }
    }

    /// Writes the folder whole (as every output: into a temporary folder renamed into place),
    /// with the picture of the feet `feet_svg`; returns the scenario file's path.
    fn write(&self, out: &Path, feet_svg: &str) -> Result<PathBuf, CliError> {
        let mut folder = OutputFolder::create(out, "wrenchwalk init")?;
        folder.write(FEET_SVG, feet_svg)?;
        let name = self.terrain.name();
        folder.write(&format!("scenarios/{name}.toml"), &self.scenario)?;
        folder.write(&format!("terrains/{name}.toml"), self.terrain_text)?;
        folder.write(&format!("footsteps/{name}.toml"), &self.footsteps)?;
        folder.commit()?;
        Ok(out.join(self.scenario_path()))
    }
}

/// The picture of the feet in init's folder.
const FEET_SVG: &str = "feet.svg";

/// A sole in a scenario: the link's name, or `{ link, xyz, rpy }` (m, rad) for an offset.
fn sole_value(sole: &SoleFrame) -> TomlValue {
    if sole.is_link_frame() {
        return TomlValue::string(sole.link.as_str());
    }
    let t = sole.offset.translation.vector;
    let (r, p, y) = sole.offset.rotation.euler_angles();
    let clean = |v: f64| if v.abs() < 1e-12 { 0.0 } else { v };
    TomlValue::inline(
        InlineTable::new()
            .key("link", sole.link.as_str())
            .key(
                "xyz",
                TomlValue::array(t.iter().map(|c| TomlValue::fixed(clean(*c), 4))),
            )
            .key(
                "rpy",
                TomlValue::array([r, p, y].map(|a| TomlValue::fixed(clean(a), 6))),
            ),
    )
}

/// The scenario file: the robot by the URDF's absolute path, the survey's soles, the gait.
fn scenario_text(
    survey: &Survey,
    urdf: &Path,
    terrain: TerrainChoice,
    choice: Choice,
) -> Result<String, CliError> {
    let name = terrain.name();
    let file = format!("scenarios/{name}.toml");
    let mut w = TomlWriter::new(&file);
    w.comment("Written by `wrenchwalk init` for this robot; fields in docs/scenarios.md.")
        .comment(&format!("Sole size {}.", survey.sole.source))
        .key("name", format!("{name} ({})", survey.root))
        .key("terrain", format!("../terrains/{name}.toml"))
        .key("footsteps", format!("../footsteps/{name}.toml"))
        .blank_line()
        .table(&["robot"])
        .key("urdf", urdf.display().to_string())
        .key("root_link", survey.root.as_str())
        .key("left_sole", sole_value(&survey.legs[0].sole))
        .key("right_sole", sole_value(&survey.legs[1].sole));
    if let Some(axes) = survey.root_axes() {
        for (key, axis) in ["root_forward", "root_up"].into_iter().zip(axes) {
            w.key(
                key,
                match axis {
                    RootAxis::Named(n) => TomlValue::string(n),
                    RootAxis::Vector(v) => {
                        TomlValue::array(v.iter().map(|c| TomlValue::fixed(*c, 6)))
                    }
                },
            );
        }
    }
    w.key("sole_length", TomlValue::fixed(survey.sole.length, 3))
        .key("sole_width", TomlValue::fixed(survey.sole.width, 3))
        .blank_line()
        .table(&["gait"]);
    let height = TomlValue::fixed(choice.com_height, 3);
    if terrain.com_follows_feet() {
        w.key("com_height_above_feet", height);
    } else {
        w.key("com_height", height);
    }
    w.key("swing_height", TomlValue::fixed(choice.swing_height, 3))
        .key("swing_duration", TomlValue::fixed(choice.swing_duration, 2));
    Ok(w.finish()?)
}
