//! Reads back what an export needs from a `pattern.csv` written by `wrenchwalk walk`: each
//! sample's time, pelvis pose and joint values, with the joint columns' names.

use nalgebra::{DVector, Isometry3, Quaternion, Translation3, UnitQuaternion};

use crate::error::CliError;

/// The pose columns of the pelvis, in file order.
pub const PELVIS_COLUMNS: [&str; 7] = [
    "pelvis_x",
    "pelvis_y",
    "pelvis_z",
    "pelvis_qw",
    "pelvis_qx",
    "pelvis_qy",
    "pelvis_qz",
];

/// The last column before the joints.
const LAST_POSE_COLUMN: &str = "right_sole_qz";

/// One sample of a pattern.
#[derive(Debug, Clone, PartialEq)]
pub struct PatternRow {
    /// Time, seconds.
    pub t: f64,
    /// The pelvis pose as written: position, then quaternion `w x y z`.
    pub pelvis: [f64; 7],
    /// Joint values, in the order of [`PatternTable::joint_names`].
    pub q: Vec<f64>,
}

impl PatternRow {
    /// The pelvis pose (its quaternion normalised).
    pub fn pelvis_pose(&self) -> Isometry3<f64> {
        let p = &self.pelvis;
        Isometry3::from_parts(
            Translation3::new(p[0], p[1], p[2]),
            UnitQuaternion::from_quaternion(Quaternion::new(p[3], p[4], p[5], p[6])),
        )
    }

    /// The joint values as a configuration vector.
    pub fn configuration(&self) -> DVector<f64> {
        DVector::from_column_slice(&self.q)
    }
}

/// The samples of a pattern file.
#[derive(Debug, Clone, PartialEq)]
pub struct PatternTable {
    /// The joint columns' names (URDF joint names), in file order.
    pub joint_names: Vec<String>,
    /// The samples, in file order.
    pub rows: Vec<PatternRow>,
}

/// Reads `text`, the contents of `file`. Errors name the file, the line and the column.
pub fn read_pattern_table(text: &str, file: &str) -> Result<PatternTable, CliError> {
    let invalid = |field: String, message: String| CliError::Invalid {
        file: file.to_string(),
        field,
        message,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines
        .next()
        .ok_or_else(|| invalid("header".into(), "the file is empty".into()))?;
    let header: Vec<&str> = header.split(',').map(str::trim).collect();
    let column = |name: &str| {
        header.iter().position(|h| *h == name).ok_or_else(|| {
            invalid(
                "header".into(),
                format!("no column `{name}`: not a pattern.csv written by `wrenchwalk walk`"),
            )
        })
    };
    let t = column("t")?;
    let pelvis = PELVIS_COLUMNS
        .iter()
        .map(|c| column(c))
        .collect::<Result<Vec<_>, _>>()?;
    let first_joint = column(LAST_POSE_COLUMN)? + 1;
    let joint_names: Vec<String> = header[first_joint..]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let mut rows = Vec::new();
    for (n, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let at = |c: usize| format!("line {}, column `{}`", n + 1, header[c]);
        if fields.len() != header.len() {
            return Err(invalid(
                format!("line {}", n + 1),
                format!("{} fields, the header has {}", fields.len(), header.len()),
            ));
        }
        let value = |c: usize| match fields[c].parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(invalid(
                at(c),
                format!("`{}` is not a finite number", fields[c]),
            )),
        };
        let mut pose = [0.0; 7];
        for (p, &c) in pose.iter_mut().zip(&pelvis) {
            *p = value(c)?;
        }
        rows.push(PatternRow {
            t: value(t)?,
            pelvis: pose,
            q: (first_joint..header.len())
                .map(value)
                .collect::<Result<_, _>>()?,
        });
    }
    if rows.is_empty() {
        return Err(invalid("rows".into(), "the pattern has no samples".into()));
    }
    Ok(PatternTable { joint_names, rows })
}
