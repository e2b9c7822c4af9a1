//! Malformed URDFs and bad inputs give typed errors naming the element, never panics.

use crate::common;

use nalgebra::{DVector, Isometry3, Vector3};
use proptest::prelude::*;
use wrenchwalk_kinematics::{KinematicsError, Robot, RobotState, Twist};

const INERTIA: &str = r#"<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>"#;

fn two_links(link_b: &str, joint: &str) -> String {
    format!(r#"<robot name="t"><link name="a"/>{link_b}{joint}</robot>"#)
}

fn revolute(extra: &str) -> String {
    format!(r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/>{extra}</joint>"#)
}

#[test]
fn malformed_urdfs_name_the_element() {
    let b = r#"<link name="b"/>"#;
    let lim = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;
    let cases: Vec<(String, KinematicsError)> = vec![
        (
            two_links(
                b,
                r#"<joint name="j" type="fixed"><parent link="ghost"/><child link="b"/></joint>"#,
            ),
            KinematicsError::MissingLink {
                joint: "j".into(),
                role: "parent".into(),
                link: "ghost".into(),
            },
        ),
        (
            two_links(
                &format!(
                    r#"<link name="b"><inertial><mass value="-2"/>{INERTIA}</inertial></link>"#
                ),
                &revolute(lim),
            ),
            KinematicsError::NegativeMass {
                link: "b".into(),
                mass: -2.0,
            },
        ),
        (
            two_links(
                r#"<link name="b"><inertial><mass value="1"/><inertia ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#,
                &revolute(lim),
            ),
            // Eigenvalues -1, 1, 3 on the robot's only mass: clearly wrong, not round-off.
            KinematicsError::InertiaNotPositiveDefinite {
                link: "b".into(),
                mass: 1.0,
                eigenvalues: [-1.0, 1.0, 3.0],
            },
        ),
        (
            two_links(
                &format!(
                    r#"<link name="b"><inertial><mass value="nan"/>{INERTIA}</inertial></link>"#
                ),
                &revolute(lim),
            ),
            KinematicsError::NonFiniteValue {
                element: "link".into(),
                name: "b".into(),
                field: "mass".into(),
            },
        ),
        (
            two_links(b, &revolute(&format!(r#"<axis xyz="0 0 0"/>{lim}"#))),
            KinematicsError::ZeroAxis { joint: "j".into() },
        ),
        (
            two_links(
                b,
                &revolute(r#"<limit lower="1" upper="-1" effort="1" velocity="1"/>"#),
            ),
            KinematicsError::InvalidLimits {
                joint: "j".into(),
                lower: 1.0,
                upper: -1.0,
            },
        ),
        (
            two_links(b, &revolute(&format!(r#"<origin xyz="0 inf 0"/>{lim}"#))),
            KinematicsError::NonFiniteValue {
                element: "joint".into(),
                name: "j".into(),
                field: "origin".into(),
            },
        ),
        (
            two_links(
                b,
                r#"<joint name="j" type="floating"><parent link="a"/><child link="b"/></joint>"#,
            ),
            KinematicsError::UnsupportedJoint {
                joint: "j".into(),
                kind: "floating".into(),
            },
        ),
        (
            two_links(r#"<link name="b"/><link name="b"/>"#, ""),
            KinematicsError::DuplicateLink { link: "b".into() },
        ),
        (
            two_links(r#"<link name="b"/><link name="c"/>"#, &revolute(lim)),
            KinematicsError::MultipleRoots {
                links: vec!["a".into(), "c".into()],
            },
        ),
        (
            two_links(
                b,
                r#"<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
                   <joint name="k" type="fixed"><parent link="b"/><child link="a"/></joint>"#,
            ),
            KinematicsError::Cycle { link: "a".into() },
        ),
        (
            two_links(
                r#"<link name="b"/><link name="c"/>"#,
                r#"<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
                   <joint name="k" type="fixed"><parent link="a"/><child link="b"/></joint>"#,
            ),
            KinematicsError::MultipleParents {
                link: "b".into(),
                first: "j".into(),
                second: "k".into(),
            },
        ),
        (
            two_links(b, &revolute(&format!(r#"{lim}<mimic joint="nothing"/>"#))),
            KinematicsError::InvalidMimic {
                joint: "j".into(),
                master: "nothing".into(),
            },
        ),
        (
            r#"<robot name="empty"></robot>"#.to_owned(),
            KinematicsError::NoLinks {
                robot: "empty".into(),
            },
        ),
    ];
    for (text, expected) in cases {
        let got = Robot::from_urdf_str(&text);
        assert_eq!(got.as_ref().err(), Some(&expected), "for {text}");
        // The message names the element.
        let msg = expected.to_string();
        assert!(msg.contains('`') || msg.contains('"'), "{msg}");
    }
}

#[test]
fn xml_errors_name_the_source() {
    let e =
        Robot::from_urdf_str_named("<robot name='x'><link name='a'>", "broken.urdf").unwrap_err();
    assert!(
        matches!(&e, KinematicsError::NotXml { source_name, line: 1, .. } if source_name == "broken.urdf"),
        "{e}"
    );
    // The reader's error is kept as the source, not only as text.
    assert!(std::error::Error::source(&e).is_some());
    // Well-formed, but a kept element urdf-rs refuses: named, with its line in the file.
    let e = Robot::from_urdf_str_named(
        "<robot name='x'>\n<link name='a'/>\n<link name='b'>\n<visual><geometry><mesh/></geometry>\
         </visual></link></robot>",
        "broken.urdf",
    )
    .unwrap_err();
    match &e {
        KinematicsError::UrdfParse {
            source_name,
            element: Some(element),
            ..
        } => {
            assert_eq!(source_name, "broken.urdf");
            assert_eq!(
                (element.kind.as_str(), element.name.as_str()),
                ("link", "b")
            );
            assert_eq!(element.line, 3);
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("link `b` (line 3)"), "{e}");
    let source = std::error::Error::source(&e).expect("a source");
    assert!(e.to_string().ends_with(&source.to_string()), "{e}");
    let e = Robot::from_urdf_file("/nonexistent/robot.urdf").unwrap_err();
    assert!(matches!(e, KinematicsError::Io { .. }));
    match &e {
        KinematicsError::Io { source, .. } => {
            assert_eq!(source.get().kind(), std::io::ErrorKind::NotFound);
            assert_eq!(e, e.clone());
        }
        other => panic!("{other}"),
    }
}

#[test]
fn zero_mass_robot_has_no_com() {
    let r = Robot::from_urdf_str(r#"<robot name="ghost"><link name="a"/></robot>"#).unwrap();
    assert!(matches!(
        r.center_of_mass(&Isometry3::identity(), &r.zero_configuration()),
        Err(KinematicsError::Massless { .. })
    ));
    assert!(r.default_legs().is_err());
}

/// One random edit of a text: delete, duplicate or replace a span, or insert junk.
fn mutate(text: &str, op: u8, at: f64, len: usize, junk: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let i = ((chars.len() as f64) * at) as usize % chars.len().max(1);
    let j = (i + len).min(chars.len());
    let (head, tail): (String, String) = (chars[..i].iter().collect(), chars[j..].iter().collect());
    let span: String = chars[i..j].iter().collect();
    match op % 4 {
        0 => format!("{head}{tail}"),
        1 => format!("{head}{span}{span}{tail}"),
        2 => format!("{head}{junk}{tail}"),
        _ => format!("{head}{junk}{span}{tail}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Mutated URDF text loads or fails with an error; a robot that loads computes FK, CoM,
    /// momentum and legs (or fails with an error) without panicking.
    #[test]
    fn mutated_urdf_never_panics(
        which in 0..2usize,
        edits in prop::collection::vec((0..4u8, 0.0..1.0f64, 0..40usize,
            prop::sample::select(vec!["", "-", "nan", "inf", "0", "1e308", "<", ">", "\"", "/>",
                "<link name=\"x\"/>", "</joint>", "<joint", "type=\"floating\"", " -1 ", "&amp;", "é"])), 1..4),
    ) {
        let base = if which == 0 {
            std::fs::read_to_string(common::fixture_path()).unwrap()
        } else {
            common::data("ros_biped.urdf")
        };
        let mut text = base;
        for (op, at, len, junk) in &edits {
            text = mutate(&text, *op, *at, *len, junk);
        }
        if let Ok(r) = Robot::from_urdf_str(&text) {
            let q = r.zero_configuration();
            let root = Isometry3::identity();
            let _ = r.forward_kinematics(&root, &q);
            let _ = r.center_of_mass(&root, &q);
            let _ = r.centroidal_angular_momentum(RobotState::new(&root, &Twist::zero(), &q, &q));
            if let Ok(legs) = r.default_legs() {
                for leg in &legs {
                    let mut q2 = q.clone();
                    let _ = leg.solve(&r, &root, &Isometry3::translation(0.0, 0.0, -0.7), &mut q2);
                }
            }
        }
    }

    /// Random joint values, NaN and infinities included: finite inputs give finite outputs,
    /// others a NonFiniteInput error.
    #[test]
    fn random_joint_values_never_panic(
        q in prop::collection::vec(prop::num::f64::ANY, 30),
        qd in prop::collection::vec(prop::num::f64::ANY, 30),
        w in prop::array::uniform3(prop::num::f64::ANY),
    ) {
        let r = common::paper_robot();
        let (q, qd) = (DVector::from_vec(q), DVector::from_vec(qd));
        let twist = Twist::new(Vector3::zeros(), Vector3::from(w));
        let root = common::standing_root();
        let finite = q.iter().all(|x| x.is_finite());
        match r.center_of_mass(&root, &q) {
            Ok(c) => prop_assert!(finite && c.iter().all(|x| x.is_finite())),
            Err(e) => {
                let typed = matches!(e, KinematicsError::NonFiniteInput { .. });
                prop_assert!(!finite && typed, "{}", e);
            }
        }
        let all = finite && qd.iter().all(|x| x.is_finite()) && w.iter().all(|x| x.is_finite());
        match r.centroidal_angular_momentum(RobotState::new(&root, &twist, &q, &qd)) {
            Ok(_) => prop_assert!(all),
            Err(e) => {
                let typed = matches!(e, KinematicsError::NonFiniteInput { .. });
                prop_assert!(!all && typed, "{}", e);
            }
        }
        let legs = r.default_legs().unwrap();
        let mut q2 = q.clone();
        let res = legs[0].solve(&r, &root, &Isometry3::translation(0.0, 0.09, -0.7), &mut q2);
        let typed = matches!(res, Err(KinematicsError::JointLimit { .. } | KinematicsError::OutOfReach { .. }));
        prop_assert!(finite == res.is_ok() || typed, "{:?}", res);
    }
}
