//! Output folders written whole or not at all, for `walk`, `replay` and `export`.
//!
//! A command writes every file into a temporary folder beside `--out` (same parent, so that a
//! rename moves it without copying) and renames it into place once all are written. An error
//! midway removes the temporary folder; the previous `--out`, if any, is untouched until the
//! swap, and a reused folder keeps nothing of an earlier run. Ctrl-C while writing leaves only
//! the hidden temporary folder (`.NAME.wrenchwalk-partial-PID`), which the next run into the
//! same `--out` removes.
//!
//! `--out` is replaced whole, so wrenchwalk replaces only folders it wrote: a [`MARKER`] file
//! lists every file of the folder with a hash of its contents. An existing `--out` is replaced
//! only if it is empty, or holds nothing but wrenchwalk outputs (the folder `replay --out
//! new/replay` created above its output), or carries the marker of the same command and holds
//! nothing else: no
//! file the marker does not list, no file changed since, no link. Folders inside it that are
//! wrenchwalk outputs themselves (`export mjcf --out walk/mjcf`) go with it. Anything else (a
//! typo such as `--out ~`, a folder of your own, a walk's folder given to `replay`) is refused
//! with the reason, and nothing is written.

use std::collections::BTreeMap;
use std::path::{Component, Path, PathBuf};

use serde_json::{Value, json};
use wrenchwalk_io::IoError;

use crate::error::CliError;

/// The marker file of a folder wrenchwalk wrote: which command wrote it and, per file (path
/// relative to the folder), a hash of its contents.
pub(crate) const MARKER: &str = ".wrenchwalk";

/// What the marker holds instead of a hash for a file whose contents differ from run to run
/// (`timing.json`), so that the marker itself stays the same.
const VARYING: &str = "varying";

/// The infix of a temporary folder being written.
const PARTIAL: &str = "wrenchwalk-partial";
/// The infix of a previous folder set aside during the swap.
const REPLACED: &str = "wrenchwalk-replaced";

/// A 64-bit FNV-1a hash: enough to notice a file edited by hand, not a defence.
fn hash(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("fnv1a64:{h:016x}")
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> CliError + '_ {
    move |e| IoError::file(path, e).into()
}

fn refuse(out: &Path, message: String) -> CliError {
    CliError::Invalid {
        file: out.display().to_string(),
        field: "--out".into(),
        message,
    }
}

/// The name of a sibling of `out` called `.NAME.INFIX-PID`.
fn sibling(out: &Path, name: &str, infix: &str) -> PathBuf {
    out.with_file_name(format!(".{name}.{infix}-{}", std::process::id()))
}

/// Whether `name` is a temporary or set-aside folder of an output called `of` (any output
/// when `of` is `None`).
fn is_leftover(name: &str, of: Option<&str>) -> bool {
    let Some(rest) = name.strip_prefix('.') else {
        return false;
    };
    [PARTIAL, REPLACED].iter().any(|infix| {
        rest.rsplit_once(&format!(".{infix}-"))
            .is_some_and(|(base, pid)| {
                of.is_none_or(|o| o == base) && pid.bytes().all(|b| b.is_ascii_digit())
            })
    })
}

/// The marker of `dir`: the command that wrote it and its files' hashes.
fn marker(dir: &Path) -> Result<(String, BTreeMap<String, String>), String> {
    let text = std::fs::read_to_string(dir.join(MARKER))
        .map_err(|_| format!("has no {MARKER} marker file, so wrenchwalk did not write it"))?;
    let value: Value = serde_json::from_str(&text)
        .map_err(|_| format!("its {MARKER} is not a marker wrenchwalk wrote"))?;
    let by = value["written_by"].as_str().map(str::to_owned);
    let files = value["files"].as_object().map(|files| {
        files
            .iter()
            .filter_map(|(k, v)| Some((k.clone(), v.as_str()?.to_owned())))
            .collect()
    });
    match (by, files) {
        (Some(by), Some(files)) => Ok((by, files)),
        _ => Err(format!("its {MARKER} is not a marker wrenchwalk wrote")),
    }
}

/// Why `dir` is not, whole, an output of `command` (of any command when `None`), if it is not.
fn not_ours(dir: &Path, command: Option<&str>) -> Option<String> {
    let (by, files) = match marker(dir) {
        Ok(m) => m,
        // A folder holding only outputs (`replay --out new/replay` created `new`) is theirs.
        Err(why) => return (!holds_only_outputs(dir)).then_some(why),
    };
    if let Some(c) = command
        && by != c
    {
        return Some(format!(
            "holds the output of `{by}`, which `{c}` would replace; give another folder"
        ));
    }
    let mut pending = vec![PathBuf::new()];
    while let Some(rel) = pending.pop() {
        let entries = match std::fs::read_dir(dir.join(&rel)) {
            Ok(e) => e,
            Err(e) => return Some(format!("`{}` cannot be listed: {e}", rel.display())),
        };
        let mut names: Vec<_> = entries
            .filter_map(Result::ok)
            .map(|e| e.file_name())
            .collect();
        names.sort();
        for name in names {
            let path = rel.join(&name);
            let shown = path.to_string_lossy().replace('\\', "/");
            let full = dir.join(&path);
            let Ok(meta) = std::fs::symlink_metadata(&full) else {
                return Some(format!("`{shown}` cannot be read"));
            };
            if meta.is_dir() {
                let leftover =
                    is_leftover(&name.to_string_lossy(), None) && full.join(MARKER).is_file();
                if !(leftover || not_ours(&full, None).is_none()) {
                    pending.push(path);
                }
            } else if !meta.is_file() {
                return Some(format!("`{shown}` is a link or a special file"));
            } else if !(rel.as_os_str().is_empty() && name == MARKER) {
                let Some(want) = files.get(&shown) else {
                    return Some(format!("`{shown}` is not a file wrenchwalk wrote there"));
                };
                match std::fs::read(&full) {
                    Ok(_) if want == VARYING => {}
                    Ok(bytes) if hash(&bytes) == *want => {}
                    _ => return Some(format!("`{shown}` was changed since wrenchwalk wrote it")),
                }
            }
        }
    }
    None
}

/// Whether every entry of `dir` is a folder that is a wrenchwalk output (there is one).
fn holds_only_outputs(dir: &Path) -> bool {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return false;
    };
    let mut any = false;
    for entry in entries {
        let Ok(entry) = entry else { return false };
        let path = entry.path();
        let is_dir = std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_dir());
        if !is_dir || not_ours(&path, None).is_some() {
            return false;
        }
        any = true;
    }
    any
}

/// What is at `--out` now.
enum Existing {
    /// Nothing.
    Nothing,
    /// An empty folder.
    Empty,
    /// A folder this command wrote, to be replaced.
    Ours,
}

/// What is at `out`, or why it may not be replaced.
fn existing(out: &Path, command: &str) -> Result<Existing, CliError> {
    let meta = match std::fs::symlink_metadata(out) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Existing::Nothing),
        other => other.map_err(io(out))?,
    };
    if meta.file_type().is_symlink() {
        return Err(refuse(
            out,
            "is a symbolic link; give the folder itself (wrenchwalk replaces --out whole)".into(),
        ));
    }
    if !meta.is_dir() {
        return Err(refuse(out, "exists and is not a folder".into()));
    }
    let mut entries = std::fs::read_dir(out).map_err(io(out))?;
    if entries.next().is_none() {
        return Ok(Existing::Empty);
    }
    match not_ours(out, Some(command)) {
        None => Ok(Existing::Ours),
        Some(why) => Err(refuse(
            out,
            format!(
                "exists and {why}; wrenchwalk replaces --out whole, so it writes only into a \
                 new or empty folder or one it wrote"
            ),
        )),
    }
}

/// An output folder being written: files go into a temporary folder beside `--out` until
/// [`OutputFolder::commit`] renames it into place. Dropped uncommitted, it removes the
/// temporary folder and leaves `--out` as it was.
pub(crate) struct OutputFolder {
    out: PathBuf,
    tmp: PathBuf,
    /// The folders above `out` this run created, innermost first.
    created: Vec<PathBuf>,
    command: &'static str,
    /// Per file written, its path relative to the folder and the hash of its contents.
    files: BTreeMap<String, String>,
    committed: bool,
}

impl OutputFolder {
    /// Starts an output of `command` (e.g. `wrenchwalk walk`) into `out`: refuses an `out`
    /// that may not be replaced (see the module's documentation), creates `out`'s parent if
    /// missing, removes leftovers of interrupted runs into `out` and creates the temporary
    /// folder.
    pub(crate) fn create(out: &Path, command: &'static str) -> Result<Self, CliError> {
        let name = match out.components().next_back() {
            Some(Component::Normal(name)) => name.to_string_lossy().into_owned(),
            _ => {
                return Err(refuse(
                    out,
                    "must end in a folder name (not `.`, `..` or a root), since it is replaced \
                     whole"
                        .into(),
                ));
            }
        };
        existing(out, command)?;
        let parent = match out.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        // The folders this run creates above `out`, removed again if it fails.
        let created: Vec<PathBuf> = parent
            .ancestors()
            .take_while(|a| !a.as_os_str().is_empty() && !a.exists())
            .map(Path::to_path_buf)
            .collect();
        std::fs::create_dir_all(&parent).map_err(io(&parent))?;
        if let Ok(entries) = std::fs::read_dir(&parent) {
            for entry in entries.filter_map(Result::ok) {
                let path = entry.path();
                if is_leftover(&entry.file_name().to_string_lossy(), Some(&name))
                    && path.join(MARKER).is_file()
                {
                    let _ = std::fs::remove_dir_all(&path);
                }
            }
        }
        let tmp = sibling(out, &name, PARTIAL);
        if let Err(e) = std::fs::create_dir(&tmp) {
            for dir in &created {
                let _ = std::fs::remove_dir(dir);
            }
            return Err(io(&tmp)(e));
        }
        let folder = OutputFolder {
            out: out.to_path_buf(),
            tmp,
            created,
            command,
            files: BTreeMap::new(),
            committed: false,
        };
        // Marked from the start, so that a run killed midway leaves a folder known as ours.
        folder.write_marker(true)?;
        Ok(folder)
    }

    fn write_marker(&self, partial: bool) -> Result<(), CliError> {
        let mut value = json!({"written_by": self.command, "files": self.files});
        if partial {
            value["partial"] = Value::Bool(true);
        }
        let path = self.tmp.join(MARKER);
        std::fs::write(&path, format!("{value:#}\n")).map_err(io(&path))
    }

    /// Writes `bytes` as `name` (a relative path, `/`-separated; folders created as needed).
    /// Returns the path the file will have in `--out`.
    pub(crate) fn write(
        &mut self,
        name: &str,
        bytes: impl AsRef<[u8]>,
    ) -> Result<PathBuf, CliError> {
        let bytes = bytes.as_ref();
        self.put(name, bytes, hash(bytes))
    }

    /// As [`OutputFolder::write`], for a file whose contents differ from run to run (the time
    /// a run took): the marker records no hash for it, so that it stays the same.
    pub(crate) fn write_varying(
        &mut self,
        name: &str,
        bytes: impl AsRef<[u8]>,
    ) -> Result<PathBuf, CliError> {
        self.put(name, bytes.as_ref(), VARYING.into())
    }

    fn put(&mut self, name: &str, bytes: &[u8], hash: String) -> Result<PathBuf, CliError> {
        let rel = Path::new(name);
        let plain = rel.components().all(|c| matches!(c, Component::Normal(_)));
        if !plain || name.is_empty() || name == MARKER || self.files.contains_key(name) {
            return Err(refuse(
                &self.out,
                format!("`{name}` cannot be written there (not a plain relative path, or twice)"),
            ));
        }
        let target = self.tmp.join(rel);
        if let Some(dir) = target.parent() {
            std::fs::create_dir_all(dir).map_err(io(dir))?;
        }
        std::fs::write(&target, bytes).map_err(io(&target))?;
        self.files.insert(name.to_owned(), hash);
        Ok(self.out.join(rel))
    }

    /// Puts the folder in place of `--out` (replacing a previous output, checked again) and
    /// returns the files written, in `--out`.
    pub(crate) fn commit(mut self) -> Result<Vec<PathBuf>, CliError> {
        self.write_marker(false)?;
        let name = self
            .out
            .file_name()
            .map(|n| n.to_string_lossy().into_owned());
        let name = name.unwrap_or_default();
        match existing(&self.out, self.command)? {
            Existing::Nothing => {}
            Existing::Empty => std::fs::remove_dir(&self.out).map_err(io(&self.out))?,
            Existing::Ours => {
                // Two renames: the old folder aside, the new one in; between them `--out` is
                // briefly absent, never mixed.
                let aside = sibling(&self.out, &name, REPLACED);
                std::fs::rename(&self.out, &aside).map_err(io(&self.out))?;
                if let Err(e) = std::fs::rename(&self.tmp, &self.out) {
                    let _ = std::fs::rename(&aside, &self.out);
                    return Err(io(&self.out)(e));
                }
                self.committed = true;
                let _ = std::fs::remove_dir_all(&aside);
            }
        }
        if !self.committed {
            std::fs::rename(&self.tmp, &self.out).map_err(io(&self.out))?;
            self.committed = true;
        }
        Ok(self.files.keys().map(|f| self.out.join(f)).collect())
    }
}

impl Drop for OutputFolder {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.tmp);
            for dir in &self.created {
                // Only while empty: nothing but this run's own folders goes.
                let _ = std::fs::remove_dir(dir);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("wrenchwalk-outdir-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// The names in `dir`, sorted.
    fn listing(dir: &Path) -> Vec<String> {
        let entries = std::fs::read_dir(dir).unwrap().flatten();
        let names: std::collections::BTreeSet<String> = entries
            .map(|e| e.file_name().to_string_lossy().into())
            .collect();
        names.into_iter().collect()
    }

    fn write(out: &Path, files: &[(&str, &str)]) -> Result<Vec<PathBuf>, CliError> {
        let mut folder = OutputFolder::create(out, "wrenchwalk test")?;
        for (name, text) in files {
            folder.write(name, text)?;
        }
        folder.commit()
    }

    #[test]
    fn a_reused_folder_keeps_nothing_of_the_earlier_run() {
        let root = scratch("reuse");
        let out = root.join("out");
        write(&out, &[("pattern.csv", "a"), ("scenario/x.toml", "b")]).unwrap();
        write(&out, &[("pattern.json", "c")]).unwrap();
        assert_eq!(listing(&out), [MARKER, "pattern.json"]);
        assert_eq!(listing(&root), ["out"], "no temporary folder left beside");
    }

    #[test]
    fn a_failing_write_leaves_the_previous_folder_as_it_was() {
        let root = scratch("fail");
        // Folders created above a first output that fails go again.
        let deep = root.join("new/deeper/out");
        assert!(write(&deep, &[("bad\0name", "x")]).is_err());
        assert!(listing(&root).is_empty(), "{:?}", listing(&root));
        let out = root.join("out");
        write(&out, &[("pattern.csv", "old")]).unwrap();
        // A file name no file system accepts, after one that succeeded.
        let e = write(&out, &[("summary.json", "new"), ("bad\0name", "x")]);
        assert!(e.is_err());
        assert_eq!(listing(&out), [MARKER, "pattern.csv"]);
        assert_eq!(
            std::fs::read_to_string(out.join("pattern.csv")).unwrap(),
            "old"
        );
        assert_eq!(listing(&root), ["out"], "the temporary folder is removed");
    }

    #[test]
    fn folders_wrenchwalk_did_not_write_are_never_replaced() {
        let root = scratch("refuse");
        // No marker: a home directory, say.
        let home = root.join("home");
        std::fs::create_dir_all(&home).unwrap();
        std::fs::write(home.join("notes.txt"), "mine").unwrap();
        let e = write(&home, &[("pattern.csv", "x")])
            .unwrap_err()
            .to_string();
        assert!(e.contains("--out") && e.contains(MARKER), "{e}");
        // Ours, but with a file of the user's added, or one of ours edited.
        let out = root.join("out");
        write(&out, &[("pattern.csv", "a")]).unwrap();
        std::fs::write(out.join("mine.txt"), "mine").unwrap();
        let e = write(&out, &[("pattern.csv", "b")])
            .unwrap_err()
            .to_string();
        assert!(e.contains("mine.txt"), "{e}");
        std::fs::remove_file(out.join("mine.txt")).unwrap();
        std::fs::write(out.join("pattern.csv"), "edited").unwrap();
        let e = write(&out, &[("pattern.csv", "b")])
            .unwrap_err()
            .to_string();
        assert!(e.contains("changed"), "{e}");
        // Another command's output.
        let other = root.join("other");
        let mut folder = OutputFolder::create(&other, "wrenchwalk walk").unwrap();
        folder.write("pattern.csv", "a").unwrap();
        folder.commit().unwrap();
        let e = write(&other, &[("replay.json", "b")])
            .unwrap_err()
            .to_string();
        assert!(e.contains("wrenchwalk walk"), "{e}");
        // A file, and a path that names no folder.
        let file = root.join("file");
        std::fs::write(&file, "x").unwrap();
        assert!(write(&file, &[]).is_err());
        assert!(write(&root.join(".."), &[]).is_err());
        for (dir, names) in [
            (&home, vec!["notes.txt"]),
            (&out, vec![MARKER, "pattern.csv"]),
        ] {
            assert_eq!(listing(dir), names);
        }
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
        assert_eq!(listing(&root), ["file", "home", "other", "out"]);
    }

    #[test]
    fn nested_outputs_and_leftovers_go_with_their_folder() {
        let root = scratch("nested");
        let out = root.join("out");
        write(&out, &[("pattern.csv", "a")]).unwrap();
        write(&out.join("mjcf"), &[("scene.xml", "b")]).unwrap();
        // A run killed midway: its partial folder (marked) beside `out/mjcf` and beside `out`.
        let killed = OutputFolder::create(&out.join("mjcf"), "wrenchwalk test").unwrap();
        std::mem::forget(killed);
        let killed = OutputFolder::create(&out, "wrenchwalk test").unwrap();
        std::mem::forget(killed);
        write(&out, &[("pattern.csv", "c")]).unwrap();
        assert_eq!(listing(&out), [MARKER, "pattern.csv"]);
        assert_eq!(listing(&root), ["out"]);
        // A folder created for a nested output alone holds only outputs.
        let fresh = root.join("fresh");
        write(&fresh.join("replay"), &[("replay.json", "d")]).unwrap();
        write(&fresh, &[("pattern.csv", "e")]).unwrap();
        assert_eq!(listing(&fresh), [MARKER, "pattern.csv"]);
    }
}
