//! A small TOML writer: comments, blank lines, `key = value` lines, `[table]` and
//! `[[array.of.tables]]` headers, with strings escaped and keys quoted where TOML needs it.
//!
//! wrenchwalk's TOML files (the terrain, footstep-plan and scenario fixtures, and the scenario
//! files a user starts a robot from) are read and edited by people: their comments explain the
//! values, and each number keeps the precision it was given (`0.350`, a table's three digits).
//! A serializer drops both, so these files are written line by line, in the order given.
//!
//! Numbers are written one of two ways: [`TomlValue::fixed`] with a chosen number of decimals,
//! and [`TomlValue::shortest`] with the fewest digits that read back to the same `f64` (Rust's
//! `{}`). Either way `-0` is written `0`, and a whole number without a fraction is a TOML
//! integer (`60`), which wrenchwalk's readers take for a number like any other; beyond TOML's
//! integers (2^63) such a number is written in exponent form (`1e20`), a TOML float. TOML has
//! `inf` and `nan`, but a wrenchwalk file never holds them: a non-finite number is refused, its
//! line left out, and [`TomlWriter::finish`] returns the error naming the key.
//!
//! ```
//! use wrenchwalk_io::{InlineTable, TomlValue, TomlWriter};
//!
//! let mut doc = TomlWriter::new("scenario.toml");
//! doc.comment("Written by the example.\n")
//!     .key("name", "my robot")
//!     .blank_line()
//!     .table(&["robot"])
//!     .key_commented("sole_length", TomlValue::fixed(0.31, 3), "metres")
//!     .key("toes", TomlValue::array([0.1, -0.0]))
//!     .blank_line()
//!     .array_table_commented(&["step"], "the first step")
//!     .key("foot", "left")
//!     .key("at", InlineTable::new().key("x", TomlValue::fixed(0.25, 2)).key("yaw deg", 5));
//! assert_eq!(
//!     doc.finish()?,
//!     "# Written by the example.\n#\nname = \"my robot\"\n\n[robot]\n\
//!      sole_length = 0.310 # metres\ntoes = [0.1, 0]\n\n[[step]] # the first step\n\
//!      foot = \"left\"\nat = { x = 0.25, \"yaw deg\" = 5 }\n"
//! );
//!
//! let mut bad = TomlWriter::new("scenario.toml");
//! bad.table(&["gait"]).key("friction", f64::NAN);
//! assert_eq!(
//!     bad.finish().unwrap_err().to_string(),
//!     "scenario.toml: gait.friction: NaN is not a finite number, and a wrenchwalk file holds \
//!      finite numbers only"
//! );
//! # Ok::<(), wrenchwalk_io::IoError>(())
//! ```

use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;

use crate::IoError;

/// 2^63: a whole number below it in magnitude is written as a TOML integer (an `i64`), one at or
/// beyond it in exponent form.
const INTEGER_LIMIT: f64 = 9_223_372_036_854_775_808.0;

/// A value on the right of `key = `: a string, an integer, a boolean, a number, an array or an
/// inline table. Numbers are checked when the value is written ([`TomlWriter::key`]), so that
/// the error can name the key.
#[derive(Debug, Clone, PartialEq)]
pub struct TomlValue(Repr);

#[derive(Debug, Clone, PartialEq)]
enum Repr {
    String(String),
    Integer(i64),
    Bool(bool),
    Number { value: f64, decimals: Option<usize> },
    Array(Vec<TomlValue>),
    Table(InlineTable),
}

impl TomlValue {
    /// A string, written as a basic string (`"…"`) with `"`, `\` and control characters escaped.
    pub fn string(text: impl Into<String>) -> Self {
        Self(Repr::String(text.into()))
    }

    /// An integer.
    pub fn integer(value: impl Into<i64>) -> Self {
        Self(Repr::Integer(value.into()))
    }

    /// `true` or `false`.
    pub fn bool(value: bool) -> Self {
        Self(Repr::Bool(value))
    }

    /// `value` rounded to `decimals` places (`fixed(0.35, 3)` is `0.350`), `-0` written `0`:
    /// the precision a source gave, kept visible. With no decimals the number is a TOML integer.
    pub fn fixed(value: f64, decimals: usize) -> Self {
        Self(Repr::Number {
            value,
            decimals: Some(decimals),
        })
    }

    /// `value` in the fewest digits that read back to the same `f64` (`0.1 + 0.2` is
    /// `0.30000000000000004`, `60.0` is `60`), `-0` written `0`.
    pub fn shortest(value: f64) -> Self {
        Self(Repr::Number {
            value,
            decimals: None,
        })
    }

    /// An array of `items`, on one line (`[1, 2, 3]`).
    pub fn array<T: Into<TomlValue>>(items: impl IntoIterator<Item = T>) -> Self {
        Self(Repr::Array(items.into_iter().map(Into::into).collect()))
    }

    /// An inline table (`{ x = 0.25, y = 0.1 }`).
    pub fn inline(table: InlineTable) -> Self {
        Self(Repr::Table(table))
    }
}

/// `From` the types a value is most often written from, so that `key("name", "x")`,
/// `key("directions", 64)` and `key("friction", 0.5)` need no constructor; an `f64` is written
/// in its shortest form.
macro_rules! value_from {
    ($($source:ty => $make:path),* $(,)?) => {
        $(impl From<$source> for TomlValue {
            fn from(value: $source) -> Self {
                $make(value)
            }
        })*
    };
}

value_from! {
    &str => TomlValue::string,
    String => TomlValue::string,
    i64 => TomlValue::integer,
    i32 => TomlValue::integer,
    bool => TomlValue::bool,
    f64 => TomlValue::shortest,
    InlineTable => TomlValue::inline,
}

/// A table written on one line, `{ x = 0.25, y = 0.1 }`: for small records such as a foothold.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct InlineTable {
    entries: Vec<(String, TomlValue)>,
}

impl InlineTable {
    /// A table with no keys (`{}`).
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds `key = value` (a key given twice is refused when the table is written).
    pub fn key(mut self, key: impl Into<String>, value: impl Into<TomlValue>) -> Self {
        self.entries.push((key.into(), value.into()));
        self
    }
}

/// Why a line was left out; [`TomlWriter`] turns it into an [`IoError`] naming the key.
enum Refusal {
    NotFinite(f64),
    DuplicateKey,
    DuplicateTable,
    UnnamedTable,
}

impl Refusal {
    fn message(&self) -> String {
        match self {
            Refusal::NotFinite(x) => format!(
                "{x} is not a finite number, and a wrenchwalk file holds finite numbers only"
            ),
            Refusal::DuplicateKey => "the key is written twice in its table".into(),
            Refusal::DuplicateTable => "the table is written twice".into(),
            Refusal::UnnamedTable => "a table header needs at least one name".into(),
        }
    }
}

/// A refusal and where, below the line's key, it was (`[1]`, `.x`).
struct Refused {
    refusal: Refusal,
    within: String,
}

impl From<Refusal> for Refused {
    fn from(refusal: Refusal) -> Self {
        Self {
            refusal,
            within: String::new(),
        }
    }
}

/// Whether a header was `[table]` or `[[array.of.tables]]`: a table may be written once, an
/// array of tables as often as it has elements, and never both under one name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Header {
    Table,
    ArrayOfTables,
}

/// A TOML document being written, line by line in the order of the calls.
///
/// Each call returns the writer, so that calls chain. A line the writer must refuse (a
/// non-finite number, a key written twice in its table, a `[table]` written twice, a header
/// with no name) is left out and the first such refusal is returned by
/// [`TomlWriter::finish`]. Not checked: that a key and a table do not share a name, and that
/// keys come before the first table header.
#[derive(Debug)]
pub struct TomlWriter {
    file: String,
    out: String,
    comment_column: Option<usize>,
    /// The current table's header path as written (`slopes.piece`), empty at the top.
    section: String,
    keys: HashSet<String>,
    headers: HashMap<String, Header>,
    error: Option<IoError>,
}

impl TomlWriter {
    /// An empty document; `file` is the name the text will be saved as, for the errors.
    pub fn new(file: impl Into<String>) -> Self {
        Self {
            file: file.into(),
            out: String::new(),
            comment_column: None,
            section: String::new(),
            keys: HashSet::new(),
            headers: HashMap::new(),
            error: None,
        }
    }

    /// Starts the comments after keys and headers at `column` (counted in characters from 0),
    /// or two spaces after a line that reaches it, so that a block of `key = value  # why`
    /// lines reads as a table. Without it a comment follows its line after one space.
    pub fn align_comments(&mut self, column: usize) -> &mut Self {
        self.comment_column = Some(column);
        self
    }

    /// Comment lines: each line of `text` (split at `\n`) as `# line`, an empty one as `#`.
    /// Control characters, which a TOML comment may not hold (tab aside), become `�`.
    pub fn comment(&mut self, text: &str) -> &mut Self {
        for line in text.split('\n') {
            if line.is_empty() {
                self.out.push_str("#\n");
            } else {
                let _ = writeln!(self.out, "# {}", comment_text(line));
            }
        }
        self
    }

    /// An empty line, to set blocks apart.
    pub fn blank_line(&mut self) -> &mut Self {
        self.out.push('\n');
        self
    }

    /// `key = value` in the current table.
    pub fn key(&mut self, key: &str, value: impl Into<TomlValue>) -> &mut Self {
        self.key_line(key, &value.into(), None)
    }

    /// `key = value # comment` in the current table.
    pub fn key_commented(
        &mut self,
        key: &str,
        value: impl Into<TomlValue>,
        comment: &str,
    ) -> &mut Self {
        self.key_line(key, &value.into(), Some(comment))
    }

    /// `[path]`: the keys that follow belong to this table.
    pub fn table(&mut self, path: &[&str]) -> &mut Self {
        self.header(path, Header::Table, None)
    }

    /// `[path] # comment`.
    pub fn table_commented(&mut self, path: &[&str], comment: &str) -> &mut Self {
        self.header(path, Header::Table, Some(comment))
    }

    /// `[[path]]`: a new element of the array of tables `path`; the keys that follow belong to
    /// it.
    pub fn array_table(&mut self, path: &[&str]) -> &mut Self {
        self.header(path, Header::ArrayOfTables, None)
    }

    /// `[[path]] # comment`.
    pub fn array_table_commented(&mut self, path: &[&str], comment: &str) -> &mut Self {
        self.header(path, Header::ArrayOfTables, Some(comment))
    }

    /// The document's text, or the first line refused (naming the file and the key).
    pub fn finish(self) -> Result<String, IoError> {
        match self.error {
            Some(e) => Err(e),
            None => Ok(self.out),
        }
    }

    fn key_line(&mut self, key: &str, value: &TomlValue, comment: Option<&str>) -> &mut Self {
        let name = render_key(key);
        let mut line = format!("{name} = ");
        let written = if self.keys.contains(&name) {
            Err(Refused::from(Refusal::DuplicateKey))
        } else {
            write_value(&mut line, value)
        };
        match written {
            Ok(()) => {
                self.keys.insert(name);
                self.end_line(line, comment);
            }
            Err(refused) => {
                let field = if self.section.is_empty() {
                    name
                } else {
                    format!("{}.{name}", self.section)
                };
                self.refuse(field + &refused.within, &refused.refusal);
            }
        }
        self
    }

    fn header(&mut self, path: &[&str], kind: Header, comment: Option<&str>) -> &mut Self {
        let joined = path
            .iter()
            .map(|segment| render_key(segment))
            .collect::<Vec<_>>()
            .join(".");
        if path.is_empty() {
            self.refuse("[]".into(), &Refusal::UnnamedTable);
            return self;
        }
        if let Some(&seen) = self.headers.get(&joined)
            && (seen != kind || kind == Header::Table)
        {
            self.refuse(joined, &Refusal::DuplicateTable);
            return self;
        }
        let line = match kind {
            Header::Table => format!("[{joined}]"),
            Header::ArrayOfTables => format!("[[{joined}]]"),
        };
        self.end_line(line, comment);
        self.headers.insert(joined.clone(), kind);
        self.section = joined;
        self.keys.clear();
        self
    }

    fn end_line(&mut self, line: String, comment: Option<&str>) {
        self.out.push_str(&line);
        if let Some(comment) = comment {
            let gap = match self.comment_column {
                Some(column) => column.saturating_sub(line.chars().count()).max(2),
                None => 1,
            };
            let _ = write!(
                self.out,
                "{:gap$}# {}",
                "",
                comment_text(comment),
                gap = gap
            );
        }
        self.out.push('\n');
    }

    fn refuse(&mut self, field: String, refusal: &Refusal) {
        if self.error.is_none() {
            self.error = Some(IoError::Invalid {
                file: self.file.clone(),
                field,
                message: refusal.message(),
            });
        }
    }
}

/// Characters TOML allows in neither comments nor strings unescaped: the C0 controls but tab,
/// and DEL.
fn is_control(c: char) -> bool {
    matches!(c, '\0'..='\x08' | '\n'..='\x1f' | '\x7f')
}

fn comment_text(text: &str) -> String {
    text.chars()
        .map(|c| if is_control(c) { '\u{fffd}' } else { c })
        .collect()
}

/// A key as written: bare when TOML allows (`A-Za-z0-9_-`, not empty), else quoted.
fn render_key(key: &str) -> String {
    let bare = !key.is_empty()
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if bare {
        key.to_string()
    } else {
        let mut out = String::new();
        write_string(&mut out, key);
        out
    }
}

/// `text` as a TOML basic string.
fn write_string(out: &mut String, text: &str) {
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            '\u{8}' => out.push_str("\\b"),
            '\u{c}' => out.push_str("\\f"),
            c if is_control(c) => {
                let _ = write!(out, "\\u{:04X}", u32::from(c));
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

fn write_value(out: &mut String, value: &TomlValue) -> Result<(), Refused> {
    match &value.0 {
        Repr::String(text) => write_string(out, text),
        Repr::Integer(i) => {
            let _ = write!(out, "{i}");
        }
        Repr::Bool(b) => {
            let _ = write!(out, "{b}");
        }
        Repr::Number { value, decimals } => out.push_str(&number(*value, *decimals)?),
        Repr::Array(items) => {
            out.push('[');
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                write_value(out, item).map_err(|mut e| {
                    e.within.insert_str(0, &format!("[{i}]"));
                    e
                })?;
            }
            out.push(']');
        }
        Repr::Table(table) => {
            if table.entries.is_empty() {
                out.push_str("{}");
                return Ok(());
            }
            let mut seen = HashSet::new();
            out.push_str("{ ");
            for (i, (key, item)) in table.entries.iter().enumerate() {
                let name = render_key(key);
                let within = |mut e: Refused| {
                    e.within.insert_str(0, &format!(".{name}"));
                    e
                };
                if !seen.insert(name.clone()) {
                    return Err(within(Refusal::DuplicateKey.into()));
                }
                if i > 0 {
                    out.push_str(", ");
                }
                let _ = write!(out, "{name} = ");
                write_value(out, item).map_err(within)?;
            }
            out.push_str(" }");
        }
    }
    Ok(())
}

/// A finite number as TOML: with `decimals` places (`-0` as `0`) or, without, its shortest
/// round-trip form; whole numbers of 2^63 and beyond in exponent form, which TOML reads as
/// floats where an integer that long would overflow.
fn number(x: f64, decimals: Option<usize>) -> Result<String, Refusal> {
    if !x.is_finite() {
        return Err(Refusal::NotFinite(x));
    }
    let text = match decimals {
        _ if x.abs() >= INTEGER_LIMIT && decimals.unwrap_or(0) == 0 => format!("{x:e}"),
        Some(d) => format!("{x:.d$}"),
        None => format!("{x}"),
    };
    let zero = text.bytes().all(|b| matches!(b, b'-' | b'0' | b'.'));
    Ok(match text.strip_prefix('-') {
        Some(unsigned) if zero => unsigned.to_string(),
        _ => text,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The text parsed back by the parser wrenchwalk's readers use.
    fn parse(text: &str) -> ::toml::Table {
        text.parse::<::toml::Table>()
            .unwrap_or_else(|e| panic!("{e}\n{text}"))
    }

    fn written(value: impl Into<TomlValue>) -> String {
        let mut doc = TomlWriter::new("t.toml");
        doc.key("v", value);
        let text = doc.finish().unwrap();
        text.strip_prefix("v = ").unwrap().trim_end().to_string()
    }

    /// Every character TOML must escape in a string, and some it need not.
    const AWKWARD: &str = "\"quoted\" back\\slash \\n tab\t cr\r lf\n nul\0 bell\u{7} \
                           esc\u{1b} del\u{7f} c1\u{85} unicode λ ✓ \u{10ffff} '''";

    #[test]
    fn strings_and_keys_read_back_as_written() {
        let mut doc = TomlWriter::new("t.toml");
        doc.key("s", AWKWARD).key(AWKWARD, "as a key");
        for key in ["", "a.b", "with space", "λ", "-_Az09", "[x]", "#"] {
            doc.key(key, key);
        }
        doc.table(&["t", AWKWARD, "b.c"]).key("k", 1);
        let text = doc.finish().unwrap();
        let t = parse(&text);
        assert_eq!(t["s"].as_str(), Some(AWKWARD));
        assert_eq!(t[AWKWARD].as_str(), Some("as a key"));
        for key in ["", "a.b", "with space", "λ", "-_Az09", "[x]", "#"] {
            assert_eq!(t[key].as_str(), Some(key), "{text}");
        }
        assert_eq!(t["t"][AWKWARD]["b.c"]["k"].as_integer(), Some(1));
        assert!(
            text.contains("\n-_Az09 = "),
            "a bare key stays bare: {text}"
        );
    }

    #[test]
    fn fixed_decimals_write_minus_zero_as_zero() {
        assert_eq!(written(TomlValue::fixed(0.35, 3)), "0.350");
        assert_eq!(written(TomlValue::fixed(-0.6, 3)), "-0.600");
        assert_eq!(written(TomlValue::fixed(-0.0, 3)), "0.000");
        assert_eq!(written(TomlValue::fixed(-0.0001, 3)), "0.000");
        assert_eq!(written(TomlValue::fixed(-0.0006, 3)), "-0.001");
        assert_eq!(written(TomlValue::fixed(-0.4, 0)), "0");
        assert_eq!(written(TomlValue::fixed(-20.0, 0)), "-20");
        assert_eq!(written(TomlValue::fixed(9.52727, 4)), "9.5273");
        assert_eq!(written(TomlValue::fixed(1.0, 1)), "1.0");
        // Past TOML's integers, no decimals means exponent form; with decimals it stays fixed.
        assert_eq!(written(TomlValue::fixed(-1e20, 0)), "-1e20");
        assert_eq!(
            written(TomlValue::fixed(1e20, 1)),
            "100000000000000000000.0"
        );
    }

    #[test]
    fn shortest_numbers_read_back_to_the_same_bits() {
        assert_eq!(written(60.0), "60");
        assert_eq!(written(-0.0), "0");
        assert_eq!(written(0.1 + 0.2), "0.30000000000000004");
        assert_eq!(written(1e20), "1e20");
        for x in [
            0.1 + 0.2,
            1e-12,
            -3.5e7,
            1.0 / 3.0,
            2.0,
            1e20,
            -2e300,
            5e-324,
            f64::MAX,
        ] {
            let text = format!("v = {}\n", written(x));
            let back = match &parse(&text)["v"] {
                ::toml::Value::Integer(i) => *i as f64,
                ::toml::Value::Float(f) => *f,
                other => panic!("{other:?}"),
            };
            assert_eq!(back.to_bits(), x.to_bits(), "{text}");
        }
    }

    #[test]
    fn non_finite_numbers_are_refused_naming_the_key() {
        for (x, shown) in [
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            let mut doc = TomlWriter::new("plan.toml");
            doc.key("fine", 1.0)
                .array_table(&["step"])
                .key("x", TomlValue::fixed(x, 6))
                .key("ok", true);
            let e = doc.finish().unwrap_err();
            assert_eq!(
                e.to_string(),
                format!(
                    "plan.toml: step.x: {shown} is not a finite number, and a wrenchwalk file \
                     holds finite numbers only"
                )
            );
        }
        let mut doc = TomlWriter::new("t.toml");
        let nested = InlineTable::new().key("a b", TomlValue::array([1.0, f64::NAN]));
        doc.key("ok", 1).key("start", TomlValue::array([nested]));
        let e = doc.finish().unwrap_err();
        assert!(
            e.to_string()
                .starts_with("t.toml: start[0].\"a b\"[1]: NaN "),
            "{e}"
        );
    }

    /// What a document built by `build` is refused for, if it is.
    fn refusal(build: impl FnOnce(&mut TomlWriter)) -> Option<String> {
        let mut doc = TomlWriter::new("t.toml");
        build(&mut doc);
        doc.finish().err().map(|e| e.to_string())
    }

    #[test]
    fn keys_and_tables_written_twice_are_refused() {
        let twice = "the key is written twice in its table";
        let again = |d: &mut TomlWriter| {
            d.key("a", 1).key("a", 2);
        };
        assert_eq!(refusal(again), Some(format!("t.toml: a: {twice}")));
        let inline = |d: &mut TomlWriter| {
            d.key("in", InlineTable::new().key("x", 1).key("x", 2));
        };
        assert_eq!(refusal(inline), Some(format!("t.toml: in.x: {twice}")));
        let table = |d: &mut TomlWriter| {
            d.table(&["t"])
                .key("a", 1)
                .table(&["u"])
                .key("a", 1)
                .table(&["t"]);
        };
        assert_eq!(
            refusal(table),
            Some("t.toml: t: the table is written twice".into())
        );
        let mixed = |d: &mut TomlWriter| {
            d.array_table(&["s"]).table(&["s"]);
        };
        assert!(refusal(mixed).is_some());
        let unnamed = |d: &mut TomlWriter| {
            d.array_table(&[]);
        };
        assert_eq!(
            refusal(unnamed),
            Some("t.toml: []: a table header needs at least one name".into())
        );
        // Elements of an array of tables each have their own keys.
        let mut doc = TomlWriter::new("t.toml");
        doc.array_table(&["s"])
            .key("a", 1)
            .array_table(&["s"])
            .key("a", 2);
        let t = parse(&doc.finish().unwrap());
        assert_eq!(t["s"].as_array().map(Vec::len), Some(2));
    }

    #[test]
    fn comments_blank_lines_headers_and_alignment() {
        let mut doc = TomlWriter::new("t.toml");
        doc.comment("two\n\nlines\twith tab, cr\r")
            .key("name", "n")
            .blank_line()
            .table_commented(&["gait"], "gait")
            .align_comments(12)
            .key_commented("k", 0.3, "short")
            .key_commented("long_name_x", 1, "long\nline")
            .key("no_comment", false)
            .array_table_commented(&["a", "b c"], "x");
        let text = doc.finish().unwrap();
        assert_eq!(
            text,
            "# two\n#\n# lines\twith tab, cr\u{fffd}\nname = \"n\"\n\n[gait] # gait\n\
             k = 0.3     # short\nlong_name_x = 1  # long\u{fffd}line\nno_comment = false\n\
             [[a.\"b c\"]]  # x\n"
        );
        parse(&text);
    }

    /// A value of the random documents, with what it must read back as.
    #[derive(Debug, Clone)]
    enum Model {
        Str(String),
        Int(i64),
        Bool(bool),
        Shortest(f64),
        Fixed(f64, usize),
        Array(Vec<Model>),
        Table(Vec<(String, Model)>),
    }

    impl Model {
        fn value(&self) -> TomlValue {
            match self {
                Model::Str(s) => TomlValue::string(s.as_str()),
                Model::Int(i) => TomlValue::integer(*i),
                Model::Bool(b) => TomlValue::bool(*b),
                Model::Shortest(x) => TomlValue::shortest(*x),
                Model::Fixed(x, d) => TomlValue::fixed(*x, *d),
                Model::Array(items) => TomlValue::array(items.iter().map(Model::value)),
                Model::Table(entries) => TomlValue::inline(
                    entries
                        .iter()
                        .fold(InlineTable::new(), |t, (k, v)| t.key(k.as_str(), v.value())),
                ),
            }
        }

        fn matches(&self, got: &::toml::Value) -> bool {
            use ::toml::Value as V;
            let number = |expected: f64| match got {
                V::Integer(i) => *i as f64 == expected,
                V::Float(f) => *f == expected,
                _ => false,
            };
            match (self, got) {
                (Model::Str(s), V::String(g)) => s == g,
                (Model::Int(i), V::Integer(g)) => i == g,
                (Model::Bool(b), V::Boolean(g)) => b == g,
                (Model::Shortest(x), _) => number(*x),
                (Model::Fixed(x, d), _) => number(format!("{x:.d$}").parse().unwrap()),
                (Model::Array(items), V::Array(g)) => {
                    items.len() == g.len() && items.iter().zip(g).all(|(m, g)| m.matches(g))
                }
                (Model::Table(entries), V::Table(g)) => table_matches(entries, g),
                _ => false,
            }
        }
    }

    fn table_matches(entries: &[(String, Model)], got: &::toml::Table) -> bool {
        entries.len() == got.len()
            && entries
                .iter()
                .all(|(k, m)| got.get(k).is_some_and(|g| m.matches(g)))
    }

    fn finite() -> impl Strategy<Value = f64> {
        any::<f64>().prop_filter("finite", |x| x.is_finite())
    }

    /// Keys unique within their table, as TOML requires.
    fn entries(value: impl Strategy<Value = Model>) -> impl Strategy<Value = Vec<(String, Model)>> {
        prop::collection::vec((any::<String>(), value), 0..5).prop_map(|mut v| {
            let mut seen = HashSet::new();
            v.retain(|(k, _)| seen.insert(k.clone()));
            v
        })
    }

    fn model() -> impl Strategy<Value = Model> {
        let leaf = prop_oneof![
            any::<String>().prop_map(Model::Str),
            any::<i64>().prop_map(Model::Int),
            any::<bool>().prop_map(Model::Bool),
            finite().prop_map(Model::Shortest),
            (finite(), 0..10usize).prop_map(|(x, d)| Model::Fixed(x, d)),
        ];
        leaf.prop_recursive(3, 24, 4, |inner| {
            prop_oneof![
                prop::collection::vec(inner.clone(), 0..4).prop_map(Model::Array),
                entries(inner).prop_map(Model::Table),
            ]
        })
    }

    /// A document: keys at the top, tables, and an array of tables, with comments anywhere.
    #[derive(Debug, Clone)]
    struct Document {
        top: Vec<(String, Model)>,
        tables: Vec<(String, Vec<(String, Model)>)>,
        rows: (String, Vec<Vec<(String, Model)>>),
        comment: String,
    }

    fn document() -> impl Strategy<Value = Document> {
        (
            entries(model()),
            prop::collection::vec((any::<String>(), entries(model())), 0..3),
            (
                any::<String>(),
                prop::collection::vec(entries(model()), 0..3),
            ),
            any::<String>(),
        )
            .prop_map(|(mut top, mut tables, rows, comment)| {
                // The tables live under "tables" and "rows": no key at the top may take those.
                top.retain(|(k, _)| k != "tables" && k != "rows");
                let mut seen = HashSet::new();
                tables.retain(|(k, _)| seen.insert(k.clone()));
                Document {
                    top,
                    tables,
                    rows,
                    comment,
                }
            })
    }

    fn write(doc: &Document) -> String {
        let mut w = TomlWriter::new("random.toml");
        w.comment(&doc.comment).align_comments(20);
        for (k, m) in &doc.top {
            w.key_commented(k, m.value(), &doc.comment);
        }
        for (name, entries) in &doc.tables {
            w.blank_line()
                .table_commented(&["tables", name], &doc.comment);
            for (k, m) in entries {
                w.key(k, m.value());
            }
        }
        for entries in &doc.rows.1 {
            w.comment(&doc.comment).array_table(&["rows", &doc.rows.0]);
            for (k, m) in entries {
                w.key(k, m.value());
            }
        }
        w.finish().unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        #[test]
        fn every_document_reads_back_to_the_values_written(doc in document()) {
            let text = write(&doc);
            let t = text.parse::<::toml::Table>();
            prop_assert!(t.is_ok(), "{:?}\n{text}", t.err());
            let t = t.unwrap();
            let top: Vec<_> = t.iter().filter(|(k, _)| *k != "tables" && *k != "rows").collect();
            prop_assert_eq!(top.len(), doc.top.len());
            for (k, m) in &doc.top {
                prop_assert!(t.get(k).is_some_and(|g| m.matches(g)), "{k:?}\n{text}");
            }
            for (name, entries) in &doc.tables {
                let got = t["tables"][name.as_str()].as_table();
                prop_assert!(got.is_some_and(|g| table_matches(entries, g)), "{name:?}\n{text}");
            }
            if !doc.rows.1.is_empty() {
                let got = t["rows"][doc.rows.0.as_str()].as_array();
                prop_assert!(got.is_some_and(|g| g.len() == doc.rows.1.len()
                    && doc.rows.1.iter().zip(g).all(|(e, g)| g.as_table()
                        .is_some_and(|g| table_matches(e, g)))), "{text}");
            }
        }
    }
}
