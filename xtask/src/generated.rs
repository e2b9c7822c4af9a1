//! Files produced by generators: written in place, or compared for `--check`.

use std::path::{Path, PathBuf};

/// One file a generator produces: its path relative to the workspace root and its contents.
pub struct GeneratedFile {
    /// Path relative to the workspace root, with `/` separators.
    pub path: String,
    /// The full contents.
    pub contents: Vec<u8>,
}

impl GeneratedFile {
    /// A text file.
    #[allow(dead_code)]
    pub fn text(path: impl Into<String>, contents: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            contents: contents.into().into_bytes(),
        }
    }
}

/// The workspace root (the parent of this crate's directory).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives one level below the workspace root")
        .to_path_buf()
}

/// Paths whose committed contents differ from what would be written.
pub fn stale(root: &Path, files: &[GeneratedFile]) -> Vec<String> {
    files
        .iter()
        .filter(|f| std::fs::read(root.join(&f.path)).ok().as_deref() != Some(&f.contents[..]))
        .map(|f| f.path.clone())
        .collect()
}

/// Writes every file that differs; returns how many were written.
pub fn write_all(root: &Path, files: &[GeneratedFile]) -> Result<usize, String> {
    let changed = stale(root, files);
    for f in files.iter().filter(|f| changed.contains(&f.path)) {
        let path = root.join(&f.path);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        std::fs::write(&path, &f.contents).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(changed.len())
}
