//! The walks of the shipped scenarios: each one's CoM plot and top view
//! (`docs/figures/walk-*.svg`, the same pictures `wrenchwalk walk` writes) and the page that
//! shows them with their statistics, `docs/walks.md`.

use std::fmt::Write as _;

use wrenchwalk_distance::AutoProjector;
use wrenchwalk_io::{MARGIN_DEFINITION, com_plot, top_view};
use wrenchwalk_pattern::{Generated, Options, Phase, Scenario, generate};

use crate::generated::{GeneratedFile, workspace_root};

/// This generator, as generated files name it.
const SOURCE: &str = "xtask/src/walks.rs";

/// The shipped scenarios, in the order the page shows them (the default first).
pub(crate) const SCENARIOS: [&str; 4] = ["slope-set-1", "slope-set-2", "cylinders-60deg", "flat"];

/// One generated walk.
struct Walk {
    slug: &'static str,
    title: String,
    generated: Generated,
}

/// Generates every shipped scenario's walk as `wrenchwalk walk` does (the default solver and
/// options).
fn walks() -> Result<Vec<Walk>, String> {
    let root = workspace_root();
    SCENARIOS
        .iter()
        .map(|&slug| {
            let path = root.join(format!("fixtures/scenarios/{slug}.toml"));
            let scenario = Scenario::from_file(&path).map_err(|e| e.to_string())?;
            let generated = generate(&scenario, &AutoProjector::default(), &Options::default())
                .map_err(|e| format!("{slug}: {e}"))?;
            Ok(Walk {
                slug,
                title: scenario.name.clone().unwrap_or_else(|| slug.to_string()),
                generated,
            })
        })
        .collect()
}

/// The anchor a Markdown renderer (GitHub's) gives a heading: lower case, spaces to
/// hyphens, punctuation dropped.
fn anchor(heading: &str) -> String {
    heading
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// `docs/walks.md`: a table over all walks, then each walk's two figures.
fn page(walks: &[Walk]) -> String {
    let mut s = String::from(
        "# The shipped scenarios, walked\n\n\
         Each walk below is exactly what `wrenchwalk walk <scenario>` generates with the default\n\
         options (the native solver with its Clarabel fallback, the full criterion with `w_A`,\n\
         the whole-body CoM on the plan, T = 5 ms); the pictures are the `com.svg` and\n\
         `top.svg` it writes. The scenario files\n\
         are described in [scenarios.md](scenarios.md), the method in\n\
         [algorithm.md](algorithm.md).\n\n\
         | scenario | steps | CoM path | motion | samples | smallest margin in transfer | in swing | λ range in transfers (m/s²) |\n\
         |---|---:|---:|---:|---:|---:|---:|---|\n",
    );
    for w in walks {
        let p = &w.generated.pattern;
        let stats = |phase| w.generated.stats.get(&phase);
        let margin = |phase| stats(phase).map_or("–".into(), |s| format!("{:.1}", s.min_margin));
        let lambda = stats(Phase::Transfer).map_or("–".into(), |s| {
            format!("[{:.2}, {:.2}]", s.lambda_range.0, s.lambda_range.1)
        });
        let _ = writeln!(
            s,
            "| [{}](#{}) | {} | {:.2} m | {:.1} s | {} | {} | {} | {lambda} |",
            w.title,
            anchor(&w.title),
            p.steps,
            p.walked_distance(),
            p.duration(),
            p.samples.len(),
            margin(Phase::Transfer),
            margin(Phase::Swing),
        );
    }
    let _ = write!(
        s,
        "\nCoM path: the horizontal length of the CoM's path (it sways between the feet). The \
         margin is the {MARGIN_DEFINITION}; in N or N·m, whichever is smaller. λ range: the \
         smallest `λmin` and the largest `λmax` of the feasible accelerations met while the CoM \
         transfers accelerate (§6), towards which the generator moves at the jerk bound \
         (`gait.max_jerk`), targeting `λ = (1 − k) λmin + k λmax` (braking onto the target \
         follows a jerk-bounded stop, within the braking capacity).\n"
    );
    for w in walks {
        let _ = write!(
            s,
            "\n## {}\n\n`wrenchwalk walk {}`; CoM x, y and z against time, \
             and the top view with the footholds, each support foot's static CoM domain and \
             the CoM path.\n\n\
             ![{0}: CoM against time](figures/walk-{1}-com.svg)\n\n\
             ![{0}: top view](figures/walk-{1}-top.svg)\n",
            w.title, w.slug
        );
    }
    s
}

/// The walk figures and `docs/walks.md`.
pub(crate) fn docs() -> Result<Vec<GeneratedFile>, String> {
    let walks = walks()?;
    let mut files = Vec::new();
    for w in &walks {
        let p = &w.generated.pattern;
        files.push(GeneratedFile::svg(
            format!("docs/figures/walk-{}-com.svg", w.slug),
            &com_plot(p, &w.title),
            "docs",
            SOURCE,
        ));
        files.push(GeneratedFile::svg(
            format!("docs/figures/walk-{}-top.svg", w.slug),
            &top_view(p, &w.title),
            "docs",
            SOURCE,
        ));
    }
    files.push(GeneratedFile::markdown(
        "docs/walks.md",
        &page(&walks),
        "docs",
        SOURCE,
    ));
    Ok(files)
}
