//! `reference.csv`: the joint references of every sample, in the scene's actuator order, and
//! the pelvis pose to compare a simulation with.

use crate::export::pattern_table::{PELVIS_COLUMNS, PatternTable};
use crate::export::xml::num;

/// The CSV: `t`, one column per actuator (`actuators`, the values taken from the pattern's
/// columns `columns`), then the pelvis pose columns. Numbers read back exactly.
pub fn reference_csv(table: &PatternTable, actuators: &[&str], columns: &[usize]) -> String {
    let mut out = String::from("t");
    for name in actuators.iter().chain(PELVIS_COLUMNS.iter()) {
        out.push(',');
        out.push_str(name);
    }
    out.push('\n');
    for row in &table.rows {
        out.push_str(&num(row.t));
        for x in columns.iter().map(|&c| row.q[c]).chain(row.pelvis) {
            out.push(',');
            out.push_str(&num(x));
        }
        out.push('\n');
    }
    out
}
