//! The pattern as JSON: `{"columns": [...], "rows": [[...], ...]}`, the same columns as the
//! CSV with the phase as its name.

use serde_json::{Value, json};
use wrenchwalk_pattern::Pattern;

use crate::row::PatternRow;
use crate::table::PatternTable;

/// The whole pattern as JSON.
pub fn to_json(pattern: &Pattern) -> Value {
    write_json(&PatternTable::from_pattern(pattern, ""))
}

/// A table as JSON.
pub fn write_json(table: &PatternTable) -> Value {
    let rows: Vec<Value> = table
        .rows
        .iter()
        .map(|r| {
            let mut row = vec![
                json!(r.t),
                json!(r.phase.name()),
                json!(r.step),
                json!(PatternRow::foothold_cell(r.footholds[0])),
                json!(PatternRow::foothold_cell(r.footholds[1])),
            ];
            row.extend(r.numbers().iter().map(|x| json!(x)));
            row.extend(r.joints.iter().map(|x| json!(x)));
            Value::Array(row)
        })
        .collect();
    json!({"columns": table.columns(), "rows": rows})
}
