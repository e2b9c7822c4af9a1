//! Reading a pattern file back: the CSV that `wrenchwalk walk` writes (or another tool writes
//! with the same columns), for the commands that audit, replay or export a pattern.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

use crate::error::CliError;

/// The columns every pattern file has before the joint columns, in order.
pub const FIXED_COLUMNS: [&str; 38] = [
    "t",
    "phase",
    "step",
    "left_foothold",
    "right_foothold",
    "com_x",
    "com_y",
    "com_z",
    "com_vx",
    "com_vy",
    "com_vz",
    "com_ax",
    "com_ay",
    "com_az",
    "ldot_x",
    "ldot_y",
    "ldot_z",
    "pelvis_x",
    "pelvis_y",
    "pelvis_z",
    "pelvis_qw",
    "pelvis_qx",
    "pelvis_qy",
    "pelvis_qz",
    "left_sole_x",
    "left_sole_y",
    "left_sole_z",
    "left_sole_qw",
    "left_sole_qx",
    "left_sole_qy",
    "left_sole_qz",
    "right_sole_x",
    "right_sole_y",
    "right_sole_z",
    "right_sole_qw",
    "right_sole_qx",
    "right_sole_qy",
    "right_sole_qz",
];

/// A pattern file as a table: the header, each row's phase name, and its numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct PatternTable {
    /// The file it was read from (for messages).
    pub file: String,
    /// The header: [`FIXED_COLUMNS`] then the joint names.
    pub columns: Vec<String>,
    /// Each row's phase name (`start`, `transfer`, `swing`, `end`).
    pub phases: Vec<String>,
    /// Each row's values, one per column (the phase column holds `NaN`).
    pub rows: Vec<Vec<f64>>,
}

/// The phase names a pattern file may use.
pub const PHASES: [&str; 4] = ["start", "transfer", "swing", "end"];

fn bad(file: &str, line: usize, field: impl Into<String>, message: impl Into<String>) -> CliError {
    CliError::Invalid {
        file: format!("{file}:{line}"),
        field: field.into(),
        message: message.into(),
    }
}

/// Reads a pattern CSV. Checks the fixed columns' names and order, that every row has every
/// column, that numbers are finite, phases known, foothold indices whole numbers ≥ −1 and
/// times strictly increasing; errors name the file, line and column.
pub fn read_pattern(text: &str, file: &str) -> Result<PatternTable, CliError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, head)) = lines.next() else {
        return Err(bad(file, 1, "header", "the file is empty"));
    };
    let columns: Vec<String> = head.split(',').map(|c| c.trim().to_string()).collect();
    for (k, want) in FIXED_COLUMNS.iter().enumerate() {
        match columns.get(k) {
            Some(c) if c == want => {}
            Some(c) => {
                return Err(bad(
                    file,
                    1,
                    format!("column {}", k + 1),
                    format!("expected `{want}`, found `{c}` (see `wrenchwalk walk --help`)"),
                ));
            }
            None => {
                return Err(bad(
                    file,
                    1,
                    "header",
                    format!(
                        "has {} columns; a pattern has {} before its joints",
                        columns.len(),
                        FIXED_COLUMNS.len()
                    ),
                ));
            }
        }
    }
    if columns.len() == FIXED_COLUMNS.len() {
        return Err(bad(file, 1, "header", "names no joint columns"));
    }
    let mut phases = Vec::new();
    let mut rows = Vec::new();
    for (i, line) in lines {
        let n = i + 1;
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != columns.len() {
            return Err(bad(
                file,
                n,
                "row",
                format!("has {} fields, the header {}", fields.len(), columns.len()),
            ));
        }
        let mut row = Vec::with_capacity(fields.len());
        for (k, f) in fields.iter().enumerate() {
            if k == 1 {
                if !PHASES.contains(f) {
                    return Err(bad(
                        file,
                        n,
                        "phase",
                        format!("`{f}` is not one of {}", PHASES.join(", ")),
                    ));
                }
                phases.push(f.to_string());
                row.push(f64::NAN);
                continue;
            }
            let v: f64 = f
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite())
                .ok_or_else(|| {
                    bad(
                        file,
                        n,
                        &columns[k],
                        format!("`{f}` is not a finite number"),
                    )
                })?;
            row.push(v);
        }
        for k in [2, 3, 4] {
            let v = row[k];
            if v.fract() != 0.0 || v < if k == 2 { 0.0 } else { -1.0 } {
                return Err(bad(
                    file,
                    n,
                    &columns[k],
                    format!("`{v}` is not a valid index"),
                ));
            }
        }
        if let Some(prev) = rows.last().map(|r: &Vec<f64>| r[0]) {
            if !(row[0] > prev) {
                return Err(bad(
                    file,
                    n,
                    "t",
                    format!("{} does not follow {prev}", row[0]),
                ));
            }
        }
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(bad(file, 2, "rows", "the pattern has no samples"));
    }
    Ok(PatternTable {
        file: file.to_string(),
        columns,
        phases,
        rows,
    })
}

impl PatternTable {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether there are no samples (never, for a table [`read_pattern`] returned).
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The joint columns' names, in file order.
    pub fn joint_names(&self) -> &[String] {
        &self.columns[FIXED_COLUMNS.len()..]
    }

    /// The joint angles of a row, in [`PatternTable::joint_names`] order.
    pub fn joints(&self, row: usize) -> &[f64] {
        &self.rows[row][FIXED_COLUMNS.len()..]
    }

    /// Sample time of a row, s.
    pub fn time(&self, row: usize) -> f64 {
        self.rows[row][0]
    }

    /// Step index of a row.
    pub fn step(&self, row: usize) -> usize {
        self.rows[row][2] as usize
    }

    /// The foothold index of the left (`0`) or right (`1`) foot, `None` in the air.
    pub fn foothold(&self, row: usize, side: usize) -> Option<usize> {
        let v = self.rows[row][3 + side];
        (v >= 0.0).then_some(v as usize)
    }

    /// Three consecutive values starting at fixed column `first` (e.g. 5 for the CoM).
    fn vector(&self, row: usize, first: usize) -> Vector3<f64> {
        let r = &self.rows[row];
        Vector3::new(r[first], r[first + 1], r[first + 2])
    }

    /// CoM position.
    pub fn com(&self, row: usize) -> Vector3<f64> {
        self.vector(row, 5)
    }

    /// CoM velocity.
    pub fn com_velocity(&self, row: usize) -> Vector3<f64> {
        self.vector(row, 8)
    }

    /// CoM acceleration.
    pub fn com_acceleration(&self, row: usize) -> Vector3<f64> {
        self.vector(row, 11)
    }

    /// The centroidal angular momentum rate the generator used.
    pub fn angular_momentum_rate(&self, row: usize) -> Vector3<f64> {
        self.vector(row, 14)
    }

    fn pose(&self, row: usize, first: usize) -> Isometry3<f64> {
        let r = &self.rows[row];
        let q = Quaternion::new(r[first + 3], r[first + 4], r[first + 5], r[first + 6]);
        Isometry3::from_parts(
            Translation3::new(r[first], r[first + 1], r[first + 2]),
            UnitQuaternion::from_quaternion(q),
        )
    }

    /// Pelvis pose (the quaternion normalised).
    pub fn pelvis(&self, row: usize) -> Isometry3<f64> {
        self.pose(row, 17)
    }

    /// Sole pose of the left (`0`) or right (`1`) foot.
    pub fn sole(&self, row: usize, side: usize) -> Isometry3<f64> {
        self.pose(row, 24 + 7 * side)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(joints: &str) -> String {
        format!("{},{joints}", FIXED_COLUMNS.join(","))
    }

    fn row(t: f64, phase: &str) -> String {
        let mut v = vec![
            t.to_string(),
            phase.to_string(),
            "0".into(),
            "0".into(),
            "-1".into(),
        ];
        v.extend((5..FIXED_COLUMNS.len()).map(|k| {
            if [20, 27, 34].contains(&k) {
                "1".into()
            } else {
                format!("{}", k as f64 * 0.5)
            }
        }));
        v.push("0.25".into());
        v.join(",")
    }

    #[test]
    fn reads_what_it_should() {
        let text = format!(
            "{}\n{}\n{}\n",
            header("hip"),
            row(0.0, "start"),
            row(0.005, "swing")
        );
        let t = read_pattern(&text, "p.csv").unwrap();
        assert_eq!(t.len(), 2);
        assert_eq!(t.joint_names(), ["hip".to_string()]);
        assert_eq!(t.joints(1), [0.25]);
        assert_eq!(t.foothold(0, 0), Some(0));
        assert_eq!(t.foothold(0, 1), None);
        assert_eq!(t.com(0), Vector3::new(2.5, 3.0, 3.5));
        assert_eq!(t.pelvis(0).translation.vector, Vector3::new(8.5, 9.0, 9.5));
        assert_eq!(t.phases[1], "swing");
    }

    #[test]
    fn errors_name_line_and_column() {
        let h = header("hip");
        let cases = [
            (String::new(), "empty"),
            (format!("{}\n", h.replace("com_y", "com_q")), "column 7"),
            (format!("{h}\n{}\n", row(0.0, "walk")), "p.csv:2: phase"),
            (
                format!("{h}\n{}\n", row(0.0, "start").replace(",0.25", ",nan")),
                "p.csv:2: hip",
            ),
            (
                format!("{h}\n{}\n{}\n", row(0.1, "start"), row(0.1, "start")),
                "p.csv:3: t",
            ),
            (format!("{h}\n{},1\n", row(0.0, "start")), "fields"),
            (format!("{h}\n"), "no samples"),
            (format!("{}\n", FIXED_COLUMNS.join(",")), "no joint"),
        ];
        for (text, want) in cases {
            let e = read_pattern(&text, "p.csv").unwrap_err().to_string();
            assert!(e.contains(want), "{e:?} should contain {want:?}");
        }
    }
}
