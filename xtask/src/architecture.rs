//! The crate graph of docs/architecture.md, drawn from the crates' own manifests so that the
//! page cannot drift from the build, and the rule that an arrow needs permission.
//!
//! Each `crates/*/Cargo.toml` is read for its package name and its `[dependencies]` (not dev- or
//! build-dependencies: those never reach a user). The section lists, per crate, the workspace
//! crates it uses and its external dependencies, and draws the workspace arrows as a Mermaid
//! graph (rendered by the usual Markdown viewers, readable as text).

use std::fmt::Write as _;
use std::path::Path;

use crate::generated::{self, GeneratedFile};

/// The page and the name of its generated section.
const PAGE: &str = "docs/architecture.md";
const SECTION: &str = "crate-graph";
const SOURCE: &str = "xtask/src/architecture.rs";

/// One crate of the workspace: its package name, the folder it lives in, and what it uses.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CrateNode {
    /// The package name (`wrenchwalk-cone`).
    name: String,
    /// The folder under `crates/` (`cone`).
    folder: String,
    /// Workspace crates among its `[dependencies]`, sorted.
    internal: Vec<String>,
    /// Other `[dependencies]`, sorted, with ` (optional)` for optional ones.
    external: Vec<String>,
}

/// The workspace crates below the generator: what the pattern crate and the physics replay may
/// use.
const BELOW_PATTERN: [&str; 4] = [
    "wrenchwalk-cone",
    "wrenchwalk-distance",
    "wrenchwalk-terrain",
    "wrenchwalk-kinematics",
];

/// What the crate `name` may use among the workspace's crates (DESIGN.md's allowed arrows), or
/// `None` for a crate the rules do not know. The graph test fails when a manifest gains an arrow
/// these rules do not allow.
pub(crate) fn allowed(name: &str) -> Option<Vec<&'static str>> {
    let files = [
        &BELOW_PATTERN[..],
        &["wrenchwalk-pattern", "wrenchwalk-sim"],
    ]
    .concat();
    Some(match name {
        "wrenchwalk-cone" | "wrenchwalk-kinematics" => Vec::new(),
        "wrenchwalk-distance" | "wrenchwalk-terrain" => vec!["wrenchwalk-cone"],
        "wrenchwalk-pattern" | "wrenchwalk-sim" => BELOW_PATTERN.to_vec(),
        "wrenchwalk-io" => files,
        "wrenchwalk" | "wrenchwalk-python" => [&files[..], &["wrenchwalk-io"]].concat(),
        _ => return None,
    })
}

/// Reads every crate under `root/crates`, sorted by folder.
pub(crate) fn crates(root: &Path) -> Result<Vec<CrateNode>, String> {
    let dir = root.join("crates");
    let mut folders: Vec<String> = std::fs::read_dir(&dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|entry| entry.ok())
        .filter(|entry| entry.path().join("Cargo.toml").is_file())
        .filter_map(|entry| entry.file_name().into_string().ok())
        .collect();
    folders.sort();
    let mut manifests = Vec::new();
    for folder in folders {
        let path = dir.join(&folder).join("Cargo.toml");
        let text =
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let manifest: toml::Table = text
            .parse()
            .map_err(|e| format!("{}: {e}", path.display()))?;
        manifests.push((folder, manifest));
    }
    let names: Vec<String> = manifests
        .iter()
        .map(|(folder, m)| package_name(m).unwrap_or_else(|| folder.clone()))
        .collect();
    Ok(manifests
        .iter()
        .zip(&names)
        .map(|((folder, m), name)| {
            let deps = m.get("dependencies").and_then(|d| d.as_table());
            let mut internal = Vec::new();
            let mut external = Vec::new();
            for (dep, spec) in deps.into_iter().flatten() {
                if names.contains(dep) {
                    internal.push(dep.clone());
                } else {
                    let optional = spec.get("optional").and_then(|o| o.as_bool()) == Some(true);
                    external.push(if optional {
                        format!("{dep} (optional)")
                    } else {
                        dep.clone()
                    });
                }
            }
            internal.sort();
            external.sort();
            CrateNode {
                name: name.clone(),
                folder: folder.clone(),
                internal,
                external,
            }
        })
        .collect())
}

fn package_name(manifest: &toml::Table) -> Option<String> {
    Some(manifest.get("package")?.get("name")?.as_str()?.to_string())
}

/// The arrows of `crates` that [`allowed`] does not permit, and crates it does not know, as
/// messages.
pub(crate) fn forbidden(crates: &[CrateNode]) -> Vec<String> {
    let mut wrong = Vec::new();
    for c in crates {
        match allowed(&c.name) {
            None if c.internal.is_empty() => {}
            None => wrong.push(format!(
                "{} uses {} but has no entry in the allowed arrows",
                c.name,
                c.internal.join(", ")
            )),
            Some(ok) => {
                for dep in c.internal.iter().filter(|d| !ok.contains(&d.as_str())) {
                    wrong.push(format!("{} -> {dep} is not an allowed arrow", c.name));
                }
            }
        }
    }
    wrong
}

/// A Mermaid node id for a package name (`wrenchwalk-cone` → `cone`, `wrenchwalk` → `cli`).
fn node_id(name: &str) -> String {
    match name.strip_prefix("wrenchwalk-") {
        Some(rest) => rest.replace('-', "_"),
        None if name == "wrenchwalk" => "cli".to_string(),
        None => name.replace('-', "_"),
    }
}

/// The generated section: a Mermaid graph of the workspace arrows and a table of every crate's
/// dependencies.
pub(crate) fn section(crates: &[CrateNode]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Drawn from the crates' manifests (`[dependencies]` only); an arrow points to what a \
         crate uses.\n"
    );
    let _ = writeln!(s, "```mermaid\ngraph TD");
    for c in crates {
        let _ = writeln!(s, "  {}[\"{}\"]", node_id(&c.name), c.name);
    }
    for c in crates {
        for dep in &c.internal {
            let _ = writeln!(s, "  {} --> {}", node_id(&c.name), node_id(dep));
        }
    }
    let _ = writeln!(s, "```\n");
    let _ = writeln!(s, "| crate | folder | uses (workspace) | uses (external) |");
    let _ = writeln!(s, "|---|---|---|---|");
    for c in crates {
        let list = |v: &[String]| {
            if v.is_empty() {
                "—".to_string()
            } else {
                v.iter()
                    .map(|d| format!("`{d}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        };
        let _ = writeln!(
            s,
            "| `{}` | `crates/{}` | {} | {} |",
            c.name,
            c.folder,
            list(&c.internal),
            list(&c.external)
        );
    }
    s
}

/// docs/architecture.md with its crate graph regenerated; an error if an arrow is not allowed.
pub(crate) fn docs(root: &Path) -> Result<Vec<GeneratedFile>, String> {
    let crates = crates(root)?;
    let wrong = forbidden(&crates);
    if !wrong.is_empty() {
        return Err(format!(
            "the crate graph breaks its rules: {} (xtask/src/architecture.rs, allowed)",
            wrong.join("; ")
        ));
    }
    Ok(vec![generated::splice(
        root,
        PAGE,
        SECTION,
        SOURCE,
        &section(&crates),
    )?])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_workspace_keeps_to_its_allowed_arrows() {
        let crates = crates(&generated::workspace_root()).unwrap();
        assert!(crates.iter().any(|c| c.name == "wrenchwalk-cone"));
        assert_eq!(forbidden(&crates), Vec::<String>::new());
        // Nothing below the pattern crate knows about walking.
        for low in [
            "wrenchwalk-cone",
            "wrenchwalk-distance",
            "wrenchwalk-terrain",
        ] {
            let c = crates.iter().find(|c| c.name == low).unwrap();
            assert!(!c.internal.iter().any(|d| d == "wrenchwalk-pattern"));
        }
    }

    #[test]
    fn a_new_arrow_upwards_is_refused() {
        let mut crates = crates(&generated::workspace_root()).unwrap();
        let cone = crates
            .iter_mut()
            .find(|c| c.name == "wrenchwalk-cone")
            .unwrap();
        cone.internal.push("wrenchwalk-pattern".into());
        assert_eq!(
            forbidden(&crates),
            ["wrenchwalk-cone -> wrenchwalk-pattern is not an allowed arrow"]
        );
    }

    #[test]
    fn the_section_draws_every_arrow_once() {
        let crates = vec![
            CrateNode {
                name: "wrenchwalk-cone".into(),
                folder: "cone".into(),
                internal: vec![],
                external: vec!["nalgebra".into()],
            },
            CrateNode {
                name: "wrenchwalk".into(),
                folder: "wrenchwalk".into(),
                internal: vec!["wrenchwalk-cone".into()],
                external: vec![],
            },
        ];
        let s = section(&crates);
        assert_eq!(s.matches("-->").count(), 1);
        assert!(s.contains("  cli --> cone\n"));
        assert!(s.contains("| `wrenchwalk-cone` | `crates/cone` | — | `nalgebra` |"));
    }
}
