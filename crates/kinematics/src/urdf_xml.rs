//! The XML pass in front of `urdf-rs`: checks that the text is XML whose root element is
//! `<robot>`, and keeps only the elements the kinematic model is built from, so that nothing
//! else a published robot description carries can stop it from loading.
//!
//! Kept, with their attributes: `<robot>`; its `<link>` and `<joint>`; a link's `<inertial>`
//! (`<origin>`, `<mass>`, `<inertia>`), `<visual>` and `<collision>` (`<origin>`, `<geometry>`
//! and the shape inside it); a joint's `<origin>`, `<parent>`, `<child>`, `<axis>`, `<limit>`
//! and `<mimic>`. Everything else is dropped unread: materials (colours, textures, an empty
//! `<texture/>`), `<gazebo>`, `<transmission>`, `<ros2_control>`, sensors, a joint's
//! `<dynamics>`, `<calibration>` and `<safety_controller>`, text, comments, and any element or
//! attribute with a namespace prefix (`xacro:`). None of these changes how the robot walks.
//!
//! The pass reads the original text, so its errors give the original line and column; and each
//! kept top-level element remembers its line, so that an error `urdf-rs` reports on the kept
//! document (which has no positions of its own) is traced to the link or joint it is about.

use xml::common::Position;
use xml::reader::{ParserConfig2, XmlEvent};

use crate::error::{KinematicsError, SharedError, UrdfElement};

/// The document `urdf-rs` reads, and where its top-level elements came from.
pub(crate) struct Kept {
    /// `<robot …>` with only the kept elements, re-serialised.
    pub(crate) text: String,
    /// The root's start tag with its attributes (`version` decides how `urdf-rs` reads
    /// limits), to wrap one element alone.
    pub(crate) robot_open: String,
    /// The kept `<link>` and `<joint>` elements, in file order.
    pub(crate) elements: Vec<(UrdfElement, String)>,
}

impl Kept {
    /// Element `i` alone in a `<robot>`, for finding which element `urdf-rs` refuses.
    pub(crate) fn alone(&self, i: usize) -> String {
        format!("{}{}</robot>", self.robot_open, self.elements[i].1)
    }
}

/// Whether a `child` element of a kept `parent` element is kept.
fn kept_child(parent: &str, child: &str) -> bool {
    matches!(
        (parent, child),
        ("robot", "link" | "joint")
            | ("link", "inertial" | "visual" | "collision")
            | ("inertial", "origin" | "mass" | "inertia")
            | ("visual" | "collision", "origin" | "geometry")
            | ("geometry", _)
            | (
                "joint",
                "origin" | "parent" | "child" | "axis" | "limit" | "mimic"
            )
    )
}

/// Escapes an attribute value for a double-quoted attribute.
fn escape_attribute(value: &str, out: &mut String) {
    for c in value.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            c => out.push(c),
        }
    }
}

fn start_tag(name: &str, attributes: &[xml::attribute::OwnedAttribute], out: &mut String) {
    out.push('<');
    out.push_str(name);
    for a in attributes.iter().filter(|a| a.name.prefix.is_none()) {
        out.push(' ');
        out.push_str(&a.name.local_name);
        out.push_str("=\"");
        escape_attribute(&a.value, out);
        out.push('"');
    }
    out.push('>');
}

/// One open element: its name and whether it is kept.
struct Open {
    name: String,
    kept: bool,
}

/// Reads `text` (named `source_name` in errors) and keeps what the model needs. The XML reader
/// is third-party code: a panic in it on odd input is turned into an error at the start of the
/// text, so that no user text can abort the caller.
pub(crate) fn keep(text: &str, source_name: &str) -> Result<Kept, KinematicsError> {
    std::panic::catch_unwind(|| keep_unguarded(text, source_name)).unwrap_or_else(|_| {
        let start = xml::common::TextPosition::new();
        Err(KinematicsError::NotXml {
            source_name: source_name.to_owned(),
            line: 1,
            column: 1,
            source: SharedError::new(xml::reader::Error::from((
                &start,
                "the XML reader failed on this text",
            ))),
        })
    })
}

fn keep_unguarded(text: &str, source_name: &str) -> Result<Kept, KinematicsError> {
    // The text is a Rust string, so UTF-8 whatever the declaration says; one root element.
    let mut config = ParserConfig2::new();
    config.override_encoding = Some(xml::Encoding::Utf8);
    config.ignore_invalid_encoding_declarations = true;
    config.allow_multiple_root_elements = false;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut reader = config.create_reader(text.as_bytes());
    let mut out = String::with_capacity(text.len() / 2);
    let mut robot_open = String::new();
    let mut stack: Vec<Open> = Vec::new();
    let mut elements: Vec<(UrdfElement, String)> = Vec::new();
    // The start of the top-level element being written, in `out`.
    let mut top_start: Option<usize> = None;
    loop {
        let event = reader.next().map_err(|e| {
            let p = e.position();
            KinematicsError::NotXml {
                source_name: source_name.to_owned(),
                line: p.row + 1,
                column: p.column + 1,
                source: SharedError::new(e),
            }
        })?;
        match event {
            XmlEvent::StartElement {
                name, attributes, ..
            } => {
                let line = reader.position().row + 1;
                let local = name.local_name.as_str();
                let kept = match stack.last() {
                    None => {
                        if local != "robot" || name.prefix.is_some() {
                            return Err(KinematicsError::NotUrdf {
                                source_name: source_name.to_owned(),
                                found: name.to_string(),
                                line,
                            });
                        }
                        start_tag("robot", &attributes, &mut robot_open);
                        out.push_str(&robot_open);
                        true
                    }
                    Some(parent) => {
                        parent.kept && name.prefix.is_none() && kept_child(&parent.name, local)
                    }
                };
                if kept && stack.len() == 1 {
                    top_start = Some(out.len());
                    let element_name = attributes
                        .iter()
                        .find(|a| a.name.prefix.is_none() && a.name.local_name == "name")
                        .map(|a| a.value.clone())
                        .unwrap_or_default();
                    elements.push((
                        UrdfElement {
                            kind: local.to_owned(),
                            name: element_name,
                            line,
                        },
                        String::new(),
                    ));
                }
                if kept && !stack.is_empty() {
                    start_tag(local, &attributes, &mut out);
                }
                stack.push(Open {
                    name: name.local_name,
                    kept,
                });
            }
            XmlEvent::EndElement { .. } => {
                let Some(open) = stack.pop() else { continue };
                if open.kept {
                    out.push_str("</");
                    out.push_str(&open.name);
                    out.push('>');
                }
                if stack.len() == 1
                    && open.kept
                    && let (Some(start), Some(last)) = (top_start.take(), elements.last_mut())
                {
                    last.1 = out[start..].to_owned();
                }
            }
            XmlEvent::EndDocument => break,
            _ => {}
        }
    }
    Ok(Kept {
        text: out,
        robot_open,
        elements,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_the_model_and_drops_the_rest() {
        let text = r#"<?xml version="1.0" encoding="ISO-8859-1"?>
<robot name="r" xmlns:xacro="http://ros.org/wiki/xacro">
  <material name="blue"><color rgba="0 0 1 1"/><texture/></material>
  <gazebo reference="a"><mu1>0.9</mu1></gazebo>
  <link name="a" xacro:extra="1">
    <visual><geometry><box size="1 2 3"/></geometry><material name="x"><texture/></material></visual>
    <sensor name="imu"/>
  </link>
  <xacro:macro name="m"/>
  <joint name="j" type="fixed"><parent link="a"/><child link="b&amp;c"/><dynamics damping="x"/></joint>
  <transmission name="t"><type>SimpleTransmission</type></transmission>
</robot>"#;
        let kept = keep(text, "t.urdf").unwrap();
        assert_eq!(
            kept.text,
            "<robot name=\"r\"><link name=\"a\"><visual><geometry><box size=\"1 2 3\"></box>\
             </geometry></visual></link><joint name=\"j\" type=\"fixed\"><parent link=\"a\">\
             </parent><child link=\"b&amp;c\"></child></joint></robot>"
        );
        let lines: Vec<(&str, &str, u64)> = kept
            .elements
            .iter()
            .map(|(e, _)| (e.kind.as_str(), e.name.as_str(), e.line))
            .collect();
        assert_eq!(lines, [("link", "a", 5), ("joint", "j", 10)]);
        assert_eq!(
            kept.alone(1),
            "<robot name=\"r\"><joint name=\"j\" type=\"fixed\"><parent link=\"a\"></parent>\
             <child link=\"b&amp;c\"></child></joint></robot>"
        );
    }

    #[test]
    fn not_xml_and_not_urdf_say_where() {
        match keep("<robot name='r'>\n  <link name='a'>\n</robot>", "x.urdf") {
            Err(KinematicsError::NotXml { line, .. }) => assert_eq!(line, 3),
            other => panic!("{:?}", other.err()),
        }
        match keep("\n<robox name='r'/>", "x.urdf") {
            Err(KinematicsError::NotUrdf { found, line, .. }) => {
                assert_eq!((found.as_str(), line), ("robox", 2));
            }
            other => panic!("{:?}", other.err()),
        }
        for text in ["", "{\"robot\": 1}", "<robot/><robot/>"] {
            assert!(
                matches!(keep(text, "x"), Err(KinematicsError::NotXml { .. })),
                "{text}"
            );
        }
    }
}
