//! Helpers shared by the export tests: an MJCF reader built on quick-xml (an independent
//! parser, not the writer under test) and forward kinematics of an MJCF body tree.

#![allow(dead_code)]

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Quaternion, Translation3, Unit, UnitQuaternion, Vector3};
use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};

/// An XML element: its name, attributes and child elements (text and comments dropped).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Node {
    pub name: String,
    pub attrs: BTreeMap<String, String>,
    pub children: Vec<Node>,
}

fn node(e: &BytesStart) -> Node {
    let mut attrs = BTreeMap::new();
    for a in e.attributes() {
        let a = a.expect("well-formed attribute");
        let key = String::from_utf8(a.key.as_ref().to_vec()).unwrap();
        let value = a.unescape_value().expect("attribute value").into_owned();
        assert!(
            attrs.insert(key.clone(), value).is_none(),
            "repeated attribute {key}"
        );
    }
    Node {
        name: String::from_utf8(e.name().as_ref().to_vec()).unwrap(),
        attrs,
        children: Vec::new(),
    }
}

/// Parses `xml`, panicking unless it is well formed with exactly one root element.
pub(crate) fn parse(xml: &str) -> Node {
    let mut reader = Reader::from_str(xml);
    reader.config_mut().check_end_names = true;
    let mut stack: Vec<Node> = Vec::new();
    let mut roots: Vec<Node> = Vec::new();
    let mut attach = |stack: &mut Vec<Node>, n: Node| match stack.last_mut() {
        Some(parent) => parent.children.push(n),
        None => roots.push(n),
    };
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Start(e) => stack.push(node(&e)),
            Event::Empty(e) => attach(&mut stack, node(&e)),
            Event::End(e) => {
                let done = stack.pop().expect("an end tag closes an open element");
                assert_eq!(e.name().as_ref(), done.name.as_bytes());
                attach(&mut stack, done);
            }
            Event::Text(t) => assert!(
                t.iter().all(|b| b.is_ascii_whitespace()),
                "no text content in MJCF"
            ),
            Event::Eof => break,
            _ => {}
        }
    }
    assert!(stack.is_empty(), "unclosed elements: {stack:?}");
    assert_eq!(roots.len(), 1, "one root element");
    roots.pop().unwrap()
}

impl Node {
    pub(crate) fn attr(&self, key: &str) -> Option<&str> {
        self.attrs.get(key).map(String::as_str)
    }

    /// The numbers of attribute `key` (`default` when absent).
    pub(crate) fn nums_or(&self, key: &str, default: &[f64]) -> Vec<f64> {
        match self.attr(key) {
            Some(s) => s
                .split_whitespace()
                .map(|x| {
                    x.parse()
                        .unwrap_or_else(|_| panic!("{key}: `{x}` is not a number"))
                })
                .collect(),
            None => default.to_vec(),
        }
    }

    pub(crate) fn nums(&self, key: &str) -> Vec<f64> {
        assert!(self.attr(key).is_some(), "<{}> has no `{key}`", self.name);
        self.nums_or(key, &[])
    }

    /// Direct children called `name`.
    pub(crate) fn children_named<'a, 'n>(
        &'a self,
        name: &'n str,
    ) -> impl Iterator<Item = &'a Node> + 'n
    where
        'a: 'n,
    {
        self.children.iter().filter(move |c| c.name == name)
    }

    pub(crate) fn child(&self, name: &str) -> &Node {
        self.children
            .iter()
            .find(|c| c.name == name)
            .unwrap_or_else(|| panic!("<{}> has no <{name}>", self.name))
    }

    /// All descendants called `name`, in document order.
    pub(crate) fn descendants<'a>(&'a self, name: &str) -> Vec<&'a Node> {
        let mut out = Vec::new();
        for c in &self.children {
            if c.name == name {
                out.push(c);
            }
            out.extend(c.descendants(name));
        }
        out
    }

    /// The element's `pos` / `quat` as a pose (MJCF defaults: origin, identity).
    pub(crate) fn pose(&self) -> Isometry3<f64> {
        let p = self.nums_or("pos", &[0.0, 0.0, 0.0]);
        let q = self.nums_or("quat", &[1.0, 0.0, 0.0, 0.0]);
        Isometry3::from_parts(
            Translation3::new(p[0], p[1], p[2]),
            UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])),
        )
    }
}

/// World poses of the bodies and sites of an MJCF `<worldbody>` at `qpos`, and the
/// whole-body mass and centre of mass from the `<inertial>` elements.
#[derive(Debug, Default)]
pub(crate) struct MjcfState {
    pub bodies: BTreeMap<String, Isometry3<f64>>,
    pub sites: BTreeMap<String, Isometry3<f64>>,
    pub mass: f64,
    pub moment: Vector3<f64>,
}

impl MjcfState {
    pub(crate) fn com(&self) -> Vector3<f64> {
        self.moment / self.mass
    }
}

/// MuJoCo's kinematics on the XML alone: a body is its parent's pose times its `pos`/`quat`,
/// then each of its joints in order (free: the pose from `qpos`; hinge: a rotation about
/// `axis` through `pos`; slide: a translation along `axis`), `qpos` consumed in document order.
pub(crate) fn mjcf_state(worldbody: &Node, qpos: &[f64]) -> MjcfState {
    let mut state = MjcfState::default();
    let mut at = 0;
    for b in worldbody.children_named("body") {
        body_state(b, &Isometry3::identity(), qpos, &mut at, &mut state);
    }
    assert_eq!(at, qpos.len(), "qpos has one entry per joint coordinate");
    state
}

fn body_state(b: &Node, parent: &Isometry3<f64>, qpos: &[f64], at: &mut usize, s: &mut MjcfState) {
    let mut pose = parent * b.pose();
    for j in &b.children {
        match j.name.as_str() {
            "freejoint" => {
                let q = &qpos[*at..*at + 7];
                pose = Isometry3::from_parts(
                    Translation3::new(q[0], q[1], q[2]),
                    UnitQuaternion::from_quaternion(Quaternion::new(q[3], q[4], q[5], q[6])),
                );
                *at += 7;
            }
            "joint" => {
                let axis =
                    Unit::new_normalize(Vector3::from_vec(j.nums_or("axis", &[0.0, 0.0, 1.0])));
                let p = Vector3::from_vec(j.nums_or("pos", &[0.0, 0.0, 0.0]));
                let v = qpos[*at];
                *at += 1;
                let motion = match j.attr("type").unwrap_or("hinge") {
                    "hinge" => {
                        Isometry3::from_parts(Translation3::from(p), UnitQuaternion::identity())
                            * Isometry3::from_parts(
                                Translation3::identity(),
                                UnitQuaternion::from_axis_angle(&axis, v),
                            )
                            * Isometry3::from_parts(
                                Translation3::from(-p),
                                UnitQuaternion::identity(),
                            )
                    }
                    "slide" => Isometry3::from_parts(
                        Translation3::from(axis.into_inner() * v),
                        UnitQuaternion::identity(),
                    ),
                    other => panic!("unexpected joint type {other}"),
                };
                pose *= motion;
            }
            _ => {}
        }
    }
    let name = b.attr("name").expect("named body").to_string();
    for c in &b.children {
        match c.name.as_str() {
            "inertial" => {
                let m = c.nums("mass")[0];
                s.mass += m;
                s.moment += m * (pose * c.pose()).translation.vector;
            }
            "site" => {
                s.sites
                    .insert(c.attr("name").unwrap().to_string(), pose * c.pose());
            }
            "body" => body_state(c, &pose, qpos, at, s),
            _ => {}
        }
    }
    s.bodies.insert(name, pose);
}

/// The angle between two rotations, radians.
pub(crate) fn angle(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    a.rotation.angle_to(&b.rotation)
}
