//! Where loaders read files from, and the two errors that name a file: one that could not be
//! read ([`ReadError`]) and one whose content is wrong at a line and field ([`FileError`]).
//!
//! Terrain, footstep-plan and scenario files name other files by paths relative to their own
//! directory. The loaders resolve those paths exactly as on disk and then ask a [`FileSource`]
//! for the bytes, so the same files can come from the disk ([`FileSystem`]), from memory
//! ([`InMemory`]: files embedded in a program, or written by a caller that has no directory),
//! or from anything else that implements the trait.
//!
//! ```
//! use std::path::Path;
//! use wrenchwalk_terrain::{FileSource, InMemory, Surface, Terrain};
//!
//! let files = InMemory::new().with("ground/flat.toml", "[flat]\nheight = 0.1\n");
//! let t = Terrain::from_source(&files, "ground/flat.toml")?;
//! assert!((t.height_at(0.0, 0.0).unwrap() - 0.1).abs() < 1e-12);
//! assert!(files.is_file(Path::new("ground/./flat.toml")));
//! # Ok::<(), wrenchwalk_terrain::TerrainError>(())
//! ```

use std::collections::BTreeMap;
use std::io;
use std::ops::Range;
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

use thiserror::Error;

use crate::toml_location::{key_at, line_col};

/// A place files are read from. Paths arrive resolved (relative ones against the directory of
/// the file that names them), as they would be opened on disk.
pub trait FileSource {
    /// The bytes of the file at `path`.
    fn read(&self, path: &Path) -> io::Result<Vec<u8>>;

    /// The file at `path` as UTF-8 text (an [`io::ErrorKind::InvalidData`] error if it is not).
    fn read_to_string(&self, path: &Path) -> io::Result<String> {
        String::from_utf8(self.read(path)?)
            .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))
    }

    /// Whether `path` is a file this source can read: loaders ask before reading a file
    /// another file names, so that a wrong name is reported at the line that gives it.
    fn is_file(&self, path: &Path) -> bool {
        self.read(path).is_ok()
    }
}

/// The file system: paths are opened as given (relative ones against the working directory).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FileSystem;

impl FileSource for FileSystem {
    fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        std::fs::read(path)
    }

    fn read_to_string(&self, path: &Path) -> io::Result<String> {
        std::fs::read_to_string(path)
    }

    fn is_file(&self, path: &Path) -> bool {
        path.is_file()
    }
}

/// Files held in memory, by path. Paths are compared after lexical normalisation (`.` dropped,
/// `dir/..` folded), so that `scenarios/../terrains/flat.toml` finds `terrains/flat.toml`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct InMemory {
    files: BTreeMap<PathBuf, Vec<u8>>,
}

impl InMemory {
    /// No files.
    pub fn new() -> Self {
        Self::default()
    }

    /// These files and one more (replacing a file of the same path).
    pub fn with(mut self, path: impl AsRef<Path>, contents: impl Into<Vec<u8>>) -> Self {
        self.insert(path, contents);
        self
    }

    /// Adds a file, or replaces the one of the same path.
    pub fn insert(&mut self, path: impl AsRef<Path>, contents: impl Into<Vec<u8>>) {
        self.files.insert(normal(path.as_ref()), contents.into());
    }

    /// The paths held, normalised, in order.
    pub fn paths(&self) -> impl Iterator<Item = &Path> {
        self.files.keys().map(PathBuf::as_path)
    }
}

impl FileSource for InMemory {
    fn read(&self, path: &Path) -> io::Result<Vec<u8>> {
        self.files
            .get(&normal(path))
            .cloned()
            .ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, "no such file in memory"))
    }

    fn is_file(&self, path: &Path) -> bool {
        self.files.contains_key(&normal(path))
    }
}

/// `path` without `.` components and with `name/..` folded (a leading `..` stays).
fn normal(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir
                if matches!(out.components().next_back(), Some(Component::Normal(_))) =>
            {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

/// `rel` relative to `dir` unless absolute: how every loader finds a file another file names
/// (`dir` is the naming file's directory).
pub fn resolve(dir: &Path, rel: &str) -> PathBuf {
    let p = Path::new(rel);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        dir.join(p)
    }
}

/// A file that could not be read at all (absent, unreadable, not UTF-8).
#[derive(Debug, Clone, Error)]
#[error("{file}: {source}")]
pub struct ReadError {
    /// The file, as given.
    pub file: String,
    /// Why it could not be read.
    #[source]
    pub source: Arc<io::Error>,
}

impl ReadError {
    /// Names the file `path` in `source`.
    pub fn new(path: &Path, source: io::Error) -> Self {
        Self {
            file: path.display().to_string(),
            source: Arc::new(source),
        }
    }
}

/// Two read errors are equal when they name the same file and say the same (the operating
/// system's errors have no equality of their own).
impl PartialEq for ReadError {
    fn eq(&self, other: &Self) -> bool {
        self.file == other.file
            && self.source.kind() == other.source.kind()
            && self.source.to_string() == other.source.to_string()
    }
}

/// Reads `path` from `source` as text.
pub fn read_text(source: &dyn FileSource, path: &Path) -> Result<String, ReadError> {
    source
        .read_to_string(path)
        .map_err(|e| ReadError::new(path, e))
}

/// A file whose content is wrong: names the file, the line and column (1-based; 0 when
/// unknown) and the field at fault.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("{file}:{line}:{column}: {field}: {message}")]
pub struct FileError {
    /// The file, as given.
    pub file: String,
    /// 1-based line, 0 if unknown.
    pub line: usize,
    /// 1-based column, 0 if unknown.
    pub column: usize,
    /// The field (dotted TOML key, or the OBJ/STL keyword) at fault.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

/// TOML text and the file it came from: turns byte spans into the line, column and field of a
/// [`FileError`].
#[derive(Debug, Clone, Copy)]
pub struct TomlText<'a> {
    /// The file, as errors name it.
    pub file: &'a str,
    /// Its text.
    pub text: &'a str,
}

impl<'a> TomlText<'a> {
    /// `text`, read from `file`.
    pub fn new(file: &'a str, text: &'a str) -> Self {
        Self { file, text }
    }

    /// An error about `field` at the start of `span`.
    pub fn error(
        &self,
        span: &Range<usize>,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> FileError {
        let (line, column) = line_col(self.text, span.start);
        FileError {
            file: self.file.to_string(),
            line,
            column,
            field: field.into(),
            message: message.into(),
        }
    }

    /// toml's error as a [`FileError`]: the field is the unknown or missing one a serde message
    /// names, else the key of the line the error is on.
    pub fn toml_error(&self, err: &toml::de::Error) -> FileError {
        let span = err.span();
        let (line, column) = span
            .as_ref()
            .map_or((0, 0), |s| line_col(self.text, s.start));
        let message = err.message().trim().to_string();
        let field = if message.starts_with("unknown field") || message.starts_with("missing field")
        {
            backticked(&message).unwrap_or_default()
        } else {
            key_at(self.text, span.map_or(0, |s| s.start))
        };
        FileError {
            file: self.file.to_string(),
            line,
            column,
            field,
            message,
        }
    }

    /// The 1-based line `span` starts on.
    pub fn line(&self, span: &Range<usize>) -> usize {
        line_col(self.text, span.start).0
    }
}

/// The first backticked name in a serde message (`unknown field `x``, `missing field `x``).
fn backticked(message: &str) -> Option<String> {
    let a = message.find('`')?;
    let b = message[a + 1..].find('`')?;
    Some(message[a + 1..a + 1 + b].to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn memory_paths_are_normalised() {
        let m = InMemory::new().with("a/b/../c.toml", "x");
        assert!(m.is_file(Path::new("a/./c.toml")));
        assert!(m.is_file(Path::new("a/d/../c.toml")));
        assert!(!m.is_file(Path::new("c.toml")));
        assert_eq!(normal(Path::new("../a/./b/..")), PathBuf::from("../a"));
        let e = m.read(Path::new("a/none.toml")).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::NotFound);
    }

    #[test]
    fn text_that_is_not_utf8_is_invalid_data() {
        let m = InMemory::new().with("bin", vec![0xff, 0xfe]);
        let e = read_text(&m, Path::new("bin")).unwrap_err();
        assert_eq!(e.source.kind(), io::ErrorKind::InvalidData);
        assert!(e.to_string().starts_with("bin: "), "{e}");
    }
}
