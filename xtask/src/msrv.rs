//! `cargo xtask msrv`: the minimum supported Rust version stated in the workspace manifest is
//! one the whole dependency graph accepts.
//!
//! No second toolchain can be installed on the machines this project builds on, so the MSRV is
//! checked from both sides with the toolchain at hand: every package of the resolved graph
//! (dependencies of every kind, as `cargo metadata` lists them) must declare a `rust-version` no
//! newer than the workspace's, and clippy's `incompatible_msrv` lint (on by default, run with
//! `-D warnings` in CI) refuses standard-library items newer than it in our own code.

use std::process::Command;

use serde_json::Value;

/// A version `major.minor` (patch ignored: Cargo compares MSRVs at that precision here).
fn major_minor(v: &str) -> Option<(u64, u64)> {
    let mut parts = v.split('.');
    let major = parts.next()?.trim().parse().ok()?;
    let minor = parts.next().map_or(Some(0), |m| m.trim().parse().ok())?;
    Some((major, minor))
}

/// The packages of `metadata` (the JSON of `cargo metadata --format-version 1`) whose declared
/// `rust-version` is newer than `msrv`, as `name version (rust-version R)`.
pub(crate) fn too_new(metadata: &Value, msrv: &str) -> Result<Vec<String>, String> {
    let limit = major_minor(msrv).ok_or_else(|| format!("`{msrv}` is not a Rust version"))?;
    let packages = metadata["packages"]
        .as_array()
        .ok_or("cargo metadata listed no packages")?;
    let mut found: Vec<String> = packages
        .iter()
        .filter_map(|p| {
            let declared = p["rust_version"].as_str()?;
            let newer = major_minor(declared).is_none_or(|v| v > limit);
            newer.then(|| {
                format!(
                    "{} {} (rust-version {declared})",
                    p["name"].as_str().unwrap_or("?"),
                    p["version"].as_str().unwrap_or("?")
                )
            })
        })
        .collect();
    found.sort();
    Ok(found)
}

/// The workspace's own `rust-version` (`[workspace.package]`), read from the root manifest.
pub(crate) fn workspace_msrv(root: &std::path::Path) -> Result<String, String> {
    let path = root.join("Cargo.toml");
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let manifest: toml::Table = text
        .parse()
        .map_err(|e| format!("{}: {e}", path.display()))?;
    manifest
        .get("workspace")
        .and_then(|w| w.get("package"))
        .and_then(|p| p.get("rust-version"))
        .and_then(|v| v.as_str())
        .map(str::to_string)
        .ok_or_else(|| format!("{}: no [workspace.package] rust-version", path.display()))
}

/// Runs the check: `Ok` with a line to print, or the offending packages.
pub(crate) fn run(root: &std::path::Path) -> Result<String, String> {
    let msrv = workspace_msrv(root)?;
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let output = Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--locked"])
        .current_dir(root)
        .output()
        .map_err(|e| format!("cargo metadata: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "cargo metadata failed: {}",
            String::from_utf8_lossy(&output.stderr).trim()
        ));
    }
    let metadata: Value =
        serde_json::from_slice(&output.stdout).map_err(|e| format!("cargo metadata: {e}"))?;
    let newer = too_new(&metadata, &msrv)?;
    if newer.is_empty() {
        let count = metadata["packages"].as_array().map_or(0, Vec::len);
        Ok(format!(
            "xtask: rust-version {msrv} is accepted by all {count} packages of the graph"
        ))
    } else {
        Err(format!(
            "rust-version {msrv} (Cargo.toml) is older than these packages need: {}",
            newer.join(", ")
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_packages_newer_than_the_msrv() {
        let metadata = serde_json::json!({"packages": [
            {"name": "a", "version": "1.0.0", "rust_version": "1.85"},
            {"name": "b", "version": "2.0.0", "rust_version": "1.89.0"},
            {"name": "c", "version": "0.1.0", "rust_version": null},
            {"name": "d", "version": "0.1.0", "rust_version": "2"},
        ]});
        assert_eq!(
            too_new(&metadata, "1.89").unwrap(),
            ["d 0.1.0 (rust-version 2)"]
        );
        assert_eq!(
            too_new(&metadata, "1.85").unwrap(),
            ["b 2.0.0 (rust-version 1.89.0)", "d 0.1.0 (rust-version 2)"]
        );
        assert!(too_new(&metadata, "one").is_err());
    }

    #[test]
    fn the_workspace_states_an_msrv() {
        let msrv = workspace_msrv(&crate::generated::workspace_root()).unwrap();
        assert!(major_minor(&msrv).is_some(), "{msrv}");
    }
}
