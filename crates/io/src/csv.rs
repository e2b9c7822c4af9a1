//! The pattern as CSV: one header line, then one row per sample. Written and read by the
//! same schema ([`crate::FIXED_COLUMNS`] and [`PatternRow`]); numbers are written with Rust's
//! `{}` of f64, which reads back to the same bits.

use csv::{ReaderBuilder, StringRecord, Trim, WriterBuilder};
use wrenchwalk_pattern::Pattern;

use crate::error::IoError;
use crate::row::{FIXED_COLUMNS, LEADING, NUMBERS, PHASES, PatternRow, phase_named};
use crate::table::{PatternTable, header};

/// The CSV header: `t, phase, step, left_foothold, right_foothold`, the CoM's position,
/// velocity and acceleration, the angular momentum rate used, the pelvis and both sole poses
/// (position and unit quaternion), then one column per joint under its URDF name.
pub fn csv_header(pattern: &Pattern) -> Vec<String> {
    header(&pattern.joint_names)
}

/// The whole pattern as CSV text.
pub fn to_csv(pattern: &Pattern) -> String {
    write_csv(&PatternTable::from_pattern(pattern, ""))
}

/// A table as CSV text.
pub fn write_csv(table: &PatternTable) -> String {
    let mut out = WriterBuilder::new().from_writer(Vec::new());
    let mut record = Vec::with_capacity(FIXED_COLUMNS.len() + table.joint_names.len());
    let mut write = |record: &mut Vec<String>| {
        // Writing to memory cannot fail.
        let _ = out.write_record(record.iter());
        record.clear();
    };
    record.extend(table.columns());
    write(&mut record);
    for row in &table.rows {
        record.extend([
            row.t.to_string(),
            row.phase.name().to_string(),
            row.step.to_string(),
            PatternRow::foothold_cell(row.footholds[0]).to_string(),
            PatternRow::foothold_cell(row.footholds[1]).to_string(),
        ]);
        record.extend(row.numbers().iter().map(f64::to_string));
        record.extend(row.joints.iter().map(f64::to_string));
        write(&mut record);
    }
    let bytes = out.into_inner().unwrap_or_default();
    String::from_utf8(bytes).unwrap_or_default()
}

fn bad(file: &str, line: usize, field: impl Into<String>, message: impl Into<String>) -> IoError {
    IoError::Invalid {
        file: format!("{file}:{line}"),
        field: field.into(),
        message: message.into(),
    }
}

/// A record's line in the file (1 for the first).
fn line_of(record: &StringRecord) -> usize {
    record.position().map_or(1, |p| p.line() as usize)
}

/// Checks the header: the fixed columns' names and order, and at least one joint column.
fn check_header(columns: &[String], file: &str) -> Result<(), IoError> {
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
    Ok(())
}

/// How far from 1 the norm of a pose's quaternion may be in a pattern file. wrenchwalk writes
/// them to within 1e-15; 1e-6 also admits a tool that writes seven significant digits, and
/// refuses anything a reader would have to renormalise by guesswork (a zero quaternion, a
/// scaled one).
pub const QUATERNION_TOLERANCE: f64 = 1e-6;

/// One data row: every field a finite number (the phase a known name), the step and the
/// footholds whole numbers (≥ 0, ≥ −1), every pose's quaternion of unit norm.
fn parse_row(record: &StringRecord, columns: &[String], file: &str) -> Result<PatternRow, IoError> {
    let n = line_of(record);
    if record.len() != columns.len() {
        return Err(bad(
            file,
            n,
            "row",
            format!("has {} fields, the header {}", record.len(), columns.len()),
        ));
    }
    let mut phase = None;
    let mut values = Vec::with_capacity(record.len());
    for (k, f) in record.iter().enumerate() {
        if k == 1 {
            phase = Some(phase_named(f).ok_or_else(|| {
                let names: Vec<&str> = PHASES.iter().map(|p| p.name()).collect();
                bad(
                    file,
                    n,
                    "phase",
                    format!("`{f}` is not one of {}", names.join(", ")),
                )
            })?);
            values.push(f64::NAN);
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
        values.push(v);
    }
    let index = |k: usize, least: f64| -> Result<Option<usize>, IoError> {
        let v = values[k];
        if v.fract() != 0.0 || v < least {
            return Err(bad(
                file,
                n,
                &columns[k],
                format!("`{v}` is not a valid index"),
            ));
        }
        Ok((v >= 0.0).then_some(v as usize))
    };
    for k in (0..columns.len().min(FIXED_COLUMNS.len())).filter(|&k| columns[k].ends_with("_qw")) {
        let norm = values[k..k + 4].iter().map(|x| x * x).sum::<f64>().sqrt();
        if !((norm - 1.0).abs() <= QUATERNION_TOLERANCE) {
            return Err(bad(
                file,
                n,
                format!("{}..{}", columns[k], columns[k + 3]),
                format!(
                    "not a unit quaternion (norm {norm:?}, tolerance {QUATERNION_TOLERANCE:?}); a \
                     pose's rotation is w, x, y, z of norm 1"
                ),
            ));
        }
    }
    let step = index(2, 0.0)?.unwrap_or(0);
    let footholds = [index(3, -1.0)?, index(4, -1.0)?];
    let mut numbers = [0.0; NUMBERS];
    numbers.copy_from_slice(&values[LEADING..FIXED_COLUMNS.len()]);
    Ok(PatternRow::from_numbers(
        (values[0], phase.unwrap_or(PHASES[0]), step, footholds),
        &numbers,
        values[FIXED_COLUMNS.len()..].to_vec(),
    ))
}

/// Reads a pattern CSV. Checks the fixed columns' names and order, that every row has every
/// column, that numbers are finite, phases known, foothold indices whole numbers ≥ −1, pose
/// quaternions of unit norm (within [`QUATERNION_TOLERANCE`]) and times strictly increasing; errors name the file, line and column. A UTF-8 byte-order mark
/// before the header is accepted.
pub fn read_pattern(text: &str, file: &str) -> Result<PatternTable, IoError> {
    let mut reader = ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(Trim::All)
        .from_reader(text.as_bytes());
    // Lines of white space alone are no records (the csv crate skips only empty lines).
    let mut records = reader.records().filter(|r| {
        r.as_ref()
            .map_or(true, |r| !(r.len() == 1 && r[0].is_empty()))
    });
    let csv_error = |e: csv::Error| IoError::Csv {
        file: file.to_string(),
        source: e.into(),
    };
    let Some(head) = records.next().transpose().map_err(csv_error)? else {
        return Err(bad(file, 1, "header", "the file is empty"));
    };
    let columns: Vec<String> = head.iter().map(str::to_string).collect();
    check_header(&columns, file)?;
    let mut rows: Vec<PatternRow> = Vec::new();
    for record in records {
        let record = record.map_err(csv_error)?;
        let row = parse_row(&record, &columns, file)?;
        if let Some(prev) = rows.last().map(|r| r.t)
            && !(row.t > prev)
        {
            return Err(bad(
                file,
                line_of(&record),
                "t",
                format!("{} does not follow {prev}", row.t),
            ));
        }
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(bad(file, 2, "rows", "the pattern has no samples"));
    }
    Ok(PatternTable {
        file: file.to_string(),
        joint_names: columns[FIXED_COLUMNS.len()..].to_vec(),
        rows,
    })
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;
    use wrenchwalk_pattern::Phase;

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
            } else if [20, 27, 34].iter().any(|&w| (w + 1..w + 4).contains(&k)) {
                "0".into()
            } else {
                format!("{}", k as f64 * 0.5)
            }
        }));
        v.push("0.25".into());
        v.join(",")
    }

    /// `row` with the quaternion starting at column `k` zeroed.
    fn zero_quaternion(row: &str, k: usize) -> String {
        let mut cells: Vec<&str> = row.split(',').collect();
        cells[k..k + 4].fill("0");
        cells.join(",")
    }

    /// A file of the header and `rows`, one per line.
    fn file(header: String, rows: &[String]) -> String {
        let mut text = header + "\n";
        for r in rows {
            text += r;
            text.push('\n');
        }
        text
    }

    #[test]
    fn reads_what_it_should() {
        let text = file(header("hip"), &[row(0.0, "start"), row(0.005, "swing")]);
        let t = read_pattern(&text, "p.csv").unwrap();
        assert_eq!(t.len(), 2);
        assert_eq!(t.joint_names, ["hip".to_string()]);
        assert_eq!(t.rows[1].joints, [0.25]);
        assert_eq!(t.rows[0].footholds, [Some(0), None]);
        assert_eq!(t.rows[0].com, Vector3::new(2.5, 3.0, 3.5));
        assert_eq!(t.rows[0].pelvis.position, Vector3::new(8.5, 9.0, 9.5));
        assert_eq!(t.rows[1].phase, Phase::Swing);
    }

    #[test]
    fn a_byte_order_mark_and_quotes_are_read_as_csv() {
        let quoted = row(0.0, "start").replacen("start", "\"start\"", 1);
        let text = file(format!("\u{feff}{}", header("\"hip\"")), &[quoted]);
        let t = read_pattern(&text, "p.csv").unwrap();
        assert_eq!(t.joint_names, ["hip".to_string()]);
        assert_eq!(t.rows[0].phase, Phase::Start);
    }

    #[test]
    fn what_is_written_reads_back_to_the_same_bits() {
        let rows = [row(0.1, "transfer"), row(0.30000000000000004, "end")];
        let text = file(header("hip"), &rows);
        let t = read_pattern(&text, "p.csv").unwrap();
        assert_eq!(write_csv(&t), text);
        assert_eq!(read_pattern(&write_csv(&t), "p.csv").unwrap(), t);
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
            (
                format!("{h}\n{}\n", zero_quaternion(&row(0.0, "start"), 20)),
                "p.csv:2: pelvis_qw..pelvis_qz: not a unit quaternion (norm 0",
            ),
            (
                format!("{h}\n{}\n", zero_quaternion(&row(0.0, "start"), 34)),
                "p.csv:2: right_sole_qw..right_sole_qz",
            ),
            (format!("{}\n", FIXED_COLUMNS.join(",")), "no joint"),
        ];
        for (text, want) in cases {
            let e = read_pattern(&text, "p.csv").unwrap_err().to_string();
            assert!(e.contains(want), "{e:?} should contain {want:?}");
        }
    }
}
