//! A small XML writer: elements, attributes and comments, escaped, indented two spaces.
//!
//! MuJoCo scenes and the fixture robot's URDF are written, never read, by this project, so a
//! writer of a few dozen lines serves better than an XML library. Numbers go through [`num`]: Rust's shortest
//! representation that reads back to the same `f64`, so a value survives the file exactly and
//! the same inputs give the same bytes.

use std::fmt::Write as _;

/// One element's name and attributes, in the order they are written.
#[derive(Debug, Clone)]
pub struct Element {
    name: &'static str,
    attrs: Vec<(&'static str, String)>,
}

impl Element {
    /// An element with no attributes.
    pub fn new(name: &'static str) -> Self {
        Self {
            name,
            attrs: Vec::new(),
        }
    }

    /// The element's name.
    pub fn name(&self) -> &str {
        self.name
    }

    /// Adds the attribute `key="value"` (escaped when written).
    pub fn attr(mut self, key: &'static str, value: impl Into<String>) -> Self {
        self.attrs.push((key, value.into()));
        self
    }
}

/// An XML document being written.
#[derive(Debug, Default)]
pub struct XmlWriter {
    out: String,
    open: Vec<&'static str>,
}

impl XmlWriter {
    /// A document with its XML declaration.
    pub fn new() -> Self {
        Self::with_declaration("<?xml version=\"1.0\" encoding=\"UTF-8\"?>")
    }

    /// A document that opens with `declaration` (e.g. `<?xml version="1.0"?>`) on a line of its
    /// own.
    pub fn with_declaration(declaration: &str) -> Self {
        Self {
            out: format!("{declaration}\n"),
            open: Vec::new(),
        }
    }

    fn indent(&mut self) {
        for _ in 0..self.open.len() {
            self.out.push_str("  ");
        }
    }

    fn start(&mut self, element: &Element) {
        self.indent();
        let _ = write!(self.out, "<{}", element.name);
        for (k, v) in &element.attrs {
            let _ = write!(self.out, " {k}=\"{}\"", escape(v));
        }
    }

    /// Opens `element`; its children follow until [`XmlWriter::close`].
    pub fn open(&mut self, element: Element) {
        self.start(&element);
        self.out.push_str(">\n");
        self.open.push(element.name);
    }

    /// Writes `element` with no children (`<name …/>`).
    pub fn leaf(&mut self, element: Element) {
        self.start(&element);
        self.out.push_str("/>\n");
    }

    /// Closes the innermost open element (does nothing when none is open).
    pub fn close(&mut self) {
        if let Some(name) = self.open.pop() {
            self.indent();
            let _ = writeln!(self.out, "</{name}>");
        }
    }

    /// `outer` holding the single childless element `inner`, on one line
    /// (`<geometry><box …/></geometry>`).
    pub fn wrapped_leaf(&mut self, outer: Element, inner: Element) {
        self.start(&outer);
        self.out.push('>');
        let depth = std::mem::take(&mut self.open);
        self.start(&inner);
        self.open = depth;
        let _ = writeln!(self.out, "/></{}>", outer.name);
    }

    /// An empty line, to set blocks apart.
    pub fn blank_line(&mut self) {
        self.out.push('\n');
    }

    /// A comment of several lines, unindented: `<!--`, `text` as given (ending in a newline),
    /// `-->`; `--` becomes `- -` as in [`XmlWriter::comment`].
    pub fn comment_block(&mut self, text: &str) {
        let _ = writeln!(self.out, "<!--\n{}-->", text.replace("--", "- -"));
    }

    /// A comment on its own line; `--`, which a comment may not contain, becomes `- -`.
    pub fn comment(&mut self, text: &str) {
        self.indent();
        // The space before `-->` keeps a trailing `-` from forming `--->`.
        let safe = text.replace("--", "- -");
        let _ = writeln!(self.out, "<!-- {safe} -->");
    }

    /// The document, every open element closed.
    pub fn finish(mut self) -> String {
        while !self.open.is_empty() {
            self.close();
        }
        self.out
    }
}

/// `text` with the five XML special characters replaced by entities.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// A number as written in scene files: the shortest decimal that reads back to `x` exactly,
/// never in exponent form, with `-0` written `0`.
pub fn num(x: f64) -> String {
    if x == 0.0 { "0".into() } else { format!("{x}") }
}

/// Numbers separated by single spaces (a vector or a list attribute).
pub fn nums(values: impl IntoIterator<Item = f64>) -> String {
    let mut out = String::new();
    for (i, x) in values.into_iter().enumerate() {
        if i > 0 {
            out.push(' ');
        }
        out.push_str(&num(x));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_special_characters_in_attributes() {
        let mut w = XmlWriter::new();
        w.leaf(Element::new("a").attr("name", "x<y & \"z\" 'w'>"));
        let text = w.finish();
        assert!(text.contains(r#"<a name="x&lt;y &amp; &quot;z&quot; &apos;w&apos;&gt;"/>"#));
    }

    #[test]
    fn nests_and_closes_everything_left_open() {
        let mut w = XmlWriter::new();
        w.open(Element::new("outer"));
        w.open(Element::new("inner").attr("k", "v"));
        w.comment("a -- b-");
        let text = w.finish();
        let body: Vec<&str> = text.lines().skip(1).collect();
        assert_eq!(
            body,
            [
                "<outer>",
                "  <inner k=\"v\">",
                "    <!-- a - - b- -->",
                "  </inner>",
                "</outer>"
            ]
        );
    }

    #[test]
    fn declarations_blank_lines_comment_blocks_and_wrapped_leaves() {
        let mut w = XmlWriter::with_declaration("<?xml version=\"1.0\"?>");
        w.comment_block("  two\n  lines\n");
        w.open(Element::new("robot"));
        w.blank_line();
        w.wrapped_leaf(
            Element::new("geometry"),
            Element::new("box").attr("size", "1 2 3"),
        );
        let text = w.finish();
        assert_eq!(
            text,
            "<?xml version=\"1.0\"?>\n<!--\n  two\n  lines\n-->\n<robot>\n\n  \
             <geometry><box size=\"1 2 3\"/></geometry>\n</robot>\n"
        );
    }

    #[test]
    fn numbers_read_back_exactly_without_exponents() {
        for x in [0.1 + 0.2, 1e-12, -3.5e7, 1.0 / 3.0, 2.0] {
            let s = num(x);
            assert!(!s.contains('e'), "{s}");
            assert_eq!(s.parse::<f64>().unwrap(), x);
        }
        assert_eq!(num(-0.0), "0");
        assert_eq!(nums([1.0, -0.0, 0.25]), "1 0 0.25");
    }
}
