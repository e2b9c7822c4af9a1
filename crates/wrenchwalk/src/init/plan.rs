//! The footholds `wrenchwalk init` writes for a robot on each built-in terrain, and the
//! scenario file that ties robot, terrain, footholds and gait together.

use wrenchwalk_io::{InlineTable, TomlValue, TomlWriter, built_in_files};
use wrenchwalk_pattern::{Foot, FootstepPlan};
use wrenchwalk_terrain::Foothold;

use crate::error::CliError;

/// The built-in terrains `init` can place a robot on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum TerrainChoice {
    /// Flat ground, a straight walk of six steps.
    Flat,
    /// The paper's first set of connected slopes (Table 1).
    #[value(name = "slope-set-1")]
    SlopeSet1,
    /// The paper's second set of connected slopes (Table 1).
    #[value(name = "slope-set-2")]
    SlopeSet2,
    /// Twelve sloped-top cylinders on a 60° arc (Table 2).
    #[value(name = "cylinders-60deg")]
    Cylinders,
}

impl TerrainChoice {
    /// The built-in's name (also the file names `init` writes).
    pub(crate) fn name(self) -> &'static str {
        match self {
            TerrainChoice::Flat => "flat",
            TerrainChoice::SlopeSet1 => "slope-set-1",
            TerrainChoice::SlopeSet2 => "slope-set-2",
            TerrainChoice::Cylinders => "cylinders-60deg",
        }
    }

    /// The built-in terrain file's text.
    pub(crate) fn terrain_text(self) -> Result<&'static str, CliError> {
        self.built_in_file("terrains")
    }

    fn built_in_file(self, folder: &str) -> Result<&'static str, CliError> {
        let wanted = format!("{folder}/{}.toml", self.name());
        built_in_files(self.name())?
            .into_iter()
            .find(|(path, _)| *path == wanted)
            .map(|(_, text)| text)
            .ok_or_else(|| CliError::Invalid {
                file: wanted,
                field: "terrain".into(),
                message: "not among the built-in files".into(),
            })
    }

    /// Whether the CoM height follows the feet (the cylinders' tops rise and fall) rather
    /// than staying at one height above the start.
    pub(crate) fn com_follows_feet(self) -> bool {
        self == TerrainChoice::Cylinders
    }
}

/// How the footholds are spaced for a robot.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Spacing {
    /// Distance between consecutive footholds along the walk on flat ground, m.
    pub(crate) step: f64,
    /// Distance between the feet across the walk, m.
    pub(crate) across: f64,
}

/// The footholds for `terrain`: on flat ground six steps of `spacing.step` and a closing step
/// beside; on the slope sets the built-in footholds along the walk (centred on each slope, so
/// that no sole straddles a crease) with the feet `spacing.across` apart; on the cylinders the
/// built-in footholds as they are (one per top). Returns the plan's file text and the plan.
pub(crate) fn footsteps(terrain: TerrainChoice, spacing: Spacing) -> Result<String, CliError> {
    let half = 0.5 * spacing.across;
    let file = format!("footsteps/{}.toml", terrain.name());
    let (comment, plan) = match terrain {
        TerrainChoice::Flat => {
            let mut steps = Vec::new();
            for i in 1..=6 {
                let foot = if i % 2 == 1 { Foot::Left } else { Foot::Right };
                steps.push((foot, at(i as f64 * spacing.step, side(foot) * half)));
            }
            steps.push((Foot::Left, at(6.0 * spacing.step, half)));
            (
                format!(
                    "Straight walk on flat ground: {:.3} m between consecutive footholds, feet \
                     {:.3} m apart, starting and ending side by side.",
                    spacing.step, spacing.across
                ),
                Plan {
                    start: [at(0.0, half), at(0.0, -half)],
                    steps,
                    max_step_length: 1.5 * spacing.step.max(0.3),
                },
            )
        }
        TerrainChoice::SlopeSet1 | TerrainChoice::SlopeSet2 => {
            let built_in = built_in_plan(terrain)?;
            let across = |f: Foothold| Foothold {
                y: f.y.signum() * half,
                ..f
            };
            (
                format!(
                    "The built-in footholds along the slopes (each sole centred on its slope), \
                     feet {:.3} m apart.",
                    spacing.across
                ),
                Plan {
                    start: [across(built_in.start_left), across(built_in.start_right)],
                    steps: built_in
                        .steps
                        .iter()
                        .map(|s| (s.foot, across(s.foothold)))
                        .collect(),
                    max_step_length: built_in.max_step_length,
                },
            )
        }
        TerrainChoice::Cylinders => {
            let built_in = built_in_plan(terrain)?;
            (
                "The built-in footholds, one on each cylinder's top (the terrain fixes them)."
                    .to_string(),
                Plan {
                    start: [built_in.start_left, built_in.start_right],
                    steps: built_in
                        .steps
                        .iter()
                        .map(|s| (s.foot, s.foothold))
                        .collect(),
                    max_step_length: built_in.max_step_length,
                },
            )
        }
    };
    plan.write(&file, &comment)
}

fn built_in_plan(terrain: TerrainChoice) -> Result<FootstepPlan, CliError> {
    let text = terrain.built_in_file("footsteps")?;
    Ok(FootstepPlan::from_toml_str(
        text,
        &format!("built-in footsteps/{}.toml", terrain.name()),
    )?)
}

fn at(x: f64, y: f64) -> Foothold {
    Foothold { x, y, yaw: 0.0 }
}

fn side(foot: Foot) -> f64 {
    match foot {
        Foot::Left => 1.0,
        Foot::Right => -1.0,
    }
}

struct Plan {
    start: [Foothold; 2],
    steps: Vec<(Foot, Foothold)>,
    max_step_length: f64,
}

impl Plan {
    fn write(&self, file: &str, comment: &str) -> Result<String, CliError> {
        let foothold = |f: &Foothold| {
            TomlValue::inline(
                InlineTable::new()
                    .key("x", TomlValue::fixed(f.x, 6))
                    .key("y", TomlValue::fixed(f.y, 6))
                    .key("yaw_deg", TomlValue::fixed(f.yaw.to_degrees(), 4)),
            )
        };
        let mut w = TomlWriter::new(file);
        w.comment("Written by `wrenchwalk init` for this robot; edit freely.")
            .comment("")
            .comment(comment)
            .key("name", "init")
            .comment("Largest horizontal distance between consecutive footholds, metres.")
            .key("max_step_length", TomlValue::fixed(self.max_step_length, 3))
            .blank_line()
            .table(&["start"])
            .key("left", foothold(&self.start[0]))
            .key("right", foothold(&self.start[1]));
        for (i, (foot, f)) in self.steps.iter().enumerate() {
            w.blank_line()
                .array_table_commented(&["step"], &format!("step {}", i + 1))
                .key("foot", foot.to_string())
                .key("x", TomlValue::fixed(f.x, 6))
                .key("y", TomlValue::fixed(f.y, 6))
                .key("yaw_deg", TomlValue::fixed(f.yaw.to_degrees(), 4));
        }
        Ok(w.finish()?)
    }
}
