//! The built-in scenarios' files in memory, to be edited field by field and walked through the
//! library (`Scenario::from_source` and `generate`), as `wrenchwalk walk` does.

#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::Path;

use wrenchwalk_distance::AutoProjector;
use wrenchwalk_pattern::{Generated, Options, PatternError, Scenario, generate};
use wrenchwalk_terrain::InMemory;

/// The fixture files (scenarios, terrains, footsteps, robots), by path relative to
/// `fixtures/`.
#[derive(Clone)]
pub(crate) struct Files {
    pub(crate) files: BTreeMap<String, String>,
}

impl Files {
    /// Every fixture file a built-in scenario reads.
    pub(crate) fn fixtures() -> Self {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures");
        let mut files = BTreeMap::new();
        for dir in ["scenarios", "terrains", "footsteps", "robots"] {
            for entry in std::fs::read_dir(root.join(dir)).unwrap() {
                let path = entry.unwrap().path();
                let name = format!("{dir}/{}", path.file_name().unwrap().to_str().unwrap());
                files.insert(name, std::fs::read_to_string(&path).unwrap());
            }
        }
        Self { files }
    }

    /// The text of `file`, to edit.
    pub(crate) fn text(&mut self, file: &str) -> &mut String {
        self.files
            .get_mut(file)
            .unwrap_or_else(|| panic!("no fixture {file}"))
    }

    /// Sets `key = value` in `file`: the first line assigning `key` (at the start of a line)
    /// is replaced; a new line at the end of `[table]` when there is none (`table` empty: the
    /// top, before any table).
    pub(crate) fn set(&mut self, file: &str, table: &str, key: &str, value: &str) -> &mut Self {
        let text = self.text(file);
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        let header = format!("[{table}]");
        let mut in_table = table.is_empty();
        let mut end = None;
        let mut found = false;
        for (i, line) in lines.iter_mut().enumerate() {
            let t = line.trim_start();
            if t.starts_with('[') {
                if in_table && end.is_none() {
                    end = Some(i);
                }
                in_table = t == header;
                continue;
            }
            let assigned = t
                .strip_prefix(key)
                .is_some_and(|rest| rest.trim_start().starts_with('='));
            if in_table && assigned {
                *line = format!("{key} = {value}");
                found = true;
                break;
            }
        }
        if !found {
            let at = if in_table && end.is_none() {
                lines.len()
            } else {
                end.unwrap_or(lines.len())
            };
            lines.insert(at, format!("{key} = {value}"));
        }
        *text = lines.join("\n") + "\n";
        self
    }

    /// Removes the line assigning `key` in `[table]` of `file`.
    pub(crate) fn remove(&mut self, file: &str, table: &str, key: &str) -> &mut Self {
        let text = self.text(file);
        let header = format!("[{table}]");
        let mut in_table = table.is_empty();
        let mut out = Vec::new();
        for line in text.lines() {
            let t = line.trim_start();
            if t.starts_with('[') {
                in_table = t == header;
            } else if in_table
                && t.strip_prefix(key)
                    .is_some_and(|rest| rest.trim_start().starts_with('='))
            {
                continue;
            }
            out.push(line);
        }
        *text = out.join("\n") + "\n";
        self
    }

    /// These files in memory, each under `fixtures/`.
    pub(crate) fn memory(&self) -> InMemory {
        let mut memory = InMemory::new();
        for (path, text) in &self.files {
            memory.insert(format!("fixtures/{path}"), text.as_bytes());
        }
        memory
    }

    /// The scenario `scenarios/<name>.toml` loaded from these files.
    pub(crate) fn load(&self, name: &str) -> Result<Scenario, PatternError> {
        Scenario::from_source(&self.memory(), format!("fixtures/scenarios/{name}.toml"))
    }

    /// Loads and walks `scenarios/<name>.toml` as `wrenchwalk walk` does.
    pub(crate) fn walk(&self, name: &str) -> Result<Generated, PatternError> {
        generate(
            &self.load(name)?,
            &AutoProjector::default(),
            &Options::default(),
        )
    }
}

/// What a walk must be when it succeeds: finite samples at strictly increasing times.
pub(crate) fn assert_sane(g: &Generated, what: &str) {
    let samples = &g.pattern.samples;
    assert!(!samples.is_empty(), "{what}: no samples");
    for (k, s) in samples.iter().enumerate() {
        let finite = s.t.is_finite()
            && s.com.position.iter().all(|x| x.is_finite())
            && s.com.velocity.iter().all(|x| x.is_finite())
            && s.com.acceleration.iter().all(|x| x.is_finite())
            && s.q.iter().all(|x| x.is_finite())
            && s.angular_momentum_rate.iter().all(|x| x.is_finite())
            && s.pelvis.translation.vector.iter().all(|x| x.is_finite());
        assert!(finite, "{what}: sample {k} is not finite: {s:?}");
        if k > 0 {
            assert!(
                s.t > samples[k - 1].t,
                "{what}: sample {k} at t = {} does not follow t = {}",
                s.t,
                samples[k - 1].t
            );
        }
    }
}
