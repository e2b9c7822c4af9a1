//! A pattern file in memory: its joint columns and its typed rows.

use wrenchwalk_pattern::Pattern;

use crate::row::{FIXED_COLUMNS, PatternRow};

/// A pattern file as typed rows, read by [`crate::read_pattern`] or made from a generated
/// pattern by [`PatternTable::from_pattern`].
#[derive(Debug, Clone, PartialEq)]
pub struct PatternTable {
    /// The file it was read from (for messages).
    pub file: String,
    /// The joint columns' names, in file order.
    pub joint_names: Vec<String>,
    /// The samples.
    pub rows: Vec<PatternRow>,
}

impl PatternTable {
    /// A generated pattern's table, as `wrenchwalk walk` writes it.
    pub fn from_pattern(pattern: &Pattern, file: &str) -> Self {
        Self {
            file: file.to_string(),
            joint_names: pattern.joint_names.clone(),
            rows: pattern
                .samples
                .iter()
                .map(PatternRow::from_sample)
                .collect(),
        }
    }

    /// The header: [`FIXED_COLUMNS`], then the joint names.
    pub fn columns(&self) -> Vec<String> {
        header(&self.joint_names)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there are no samples (never, for a table [`crate::read_pattern`] returned).
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The sample times, s.
    pub fn times(&self) -> Vec<f64> {
        self.rows.iter().map(|r| r.t).collect()
    }
}

/// A pattern file's header for these joints.
pub(crate) fn header(joint_names: &[String]) -> Vec<String> {
    FIXED_COLUMNS
        .iter()
        .map(|c| c.to_string())
        .chain(joint_names.iter().cloned())
        .collect()
}
