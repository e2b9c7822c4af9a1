//! `reference.csv`: the joint references of every sample, in the scene's actuator order, and
//! the pelvis pose to compare a simulation with.

use wrenchwalk_io::{FIXED_COLUMNS, PatternTable};

use wrenchwalk_io::xml::num;

/// The pelvis pose columns (`pelvis_x` … `pelvis_qz`), as the pattern file names them.
fn pelvis_columns() -> &'static [&'static str] {
    let at = FIXED_COLUMNS
        .iter()
        .position(|c| *c == "pelvis_x")
        .unwrap_or(0);
    &FIXED_COLUMNS[at..at + 7]
}

/// The CSV: `t`, one column per actuator (`actuators`, the values taken from the pattern's
/// joint columns `columns`), then the pelvis pose exactly as the pattern has it (the quaternion
/// not normalised). Numbers read back exactly.
pub(crate) fn reference_csv(table: &PatternTable, actuators: &[&str], columns: &[usize]) -> String {
    let mut out = String::from("t");
    for name in actuators.iter().chain(pelvis_columns()) {
        out.push(',');
        out.push_str(name);
    }
    out.push('\n');
    for row in &table.rows {
        out.push_str(&num(row.t));
        for x in columns
            .iter()
            .map(|&c| row.joints[c])
            .chain(row.pelvis.values())
        {
            out.push(',');
            out.push_str(&num(x));
        }
        out.push('\n');
    }
    out
}
