//! `reference.csv`: the joint references of every sample, in the scene's actuator order, and
//! the pelvis pose to compare a simulation with.

use crate::export::xml::num;
use crate::walk::{FIXED_COLUMNS, PatternTable};

/// Where the pelvis pose starts among the pattern's fixed columns.
fn pelvis_at() -> usize {
    FIXED_COLUMNS
        .iter()
        .position(|c| *c == "pelvis_x")
        .unwrap_or(0)
}

/// The pelvis pose columns (`pelvis_x` … `pelvis_qz`), as the pattern file names them.
pub fn pelvis_columns() -> &'static [&'static str] {
    &FIXED_COLUMNS[pelvis_at()..pelvis_at() + 7]
}

/// The pelvis pose of sample `row` exactly as the pattern file has it (position, then the
/// quaternion `w x y z`, not normalised).
pub fn pelvis_values(table: &PatternTable, row: usize) -> [f64; 7] {
    let at = pelvis_at();
    let mut out = [0.0; 7];
    out.copy_from_slice(&table.rows[row][at..at + 7]);
    out
}

/// The CSV: `t`, one column per actuator (`actuators`, the values taken from the pattern's
/// joint columns `columns`), then the pelvis pose columns as the pattern has them. Numbers
/// read back exactly.
pub fn reference_csv(table: &PatternTable, actuators: &[&str], columns: &[usize]) -> String {
    let mut out = String::from("t");
    for name in actuators.iter().chain(pelvis_columns()) {
        out.push(',');
        out.push_str(name);
    }
    out.push('\n');
    for row in 0..table.len() {
        let joints = table.joints(row);
        out.push_str(&num(table.time(row)));
        for x in columns
            .iter()
            .map(|&c| joints[c])
            .chain(pelvis_values(table, row))
        {
            out.push(',');
            out.push_str(&num(x));
        }
        out.push('\n');
    }
    out
}
