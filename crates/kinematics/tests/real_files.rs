//! Real robot files as they come (issue #13, item 4): what does not matter to walking
//! (textures, gazebo, transmissions, sensors) is ignored, a near-zero or slightly indefinite
//! inertia is repaired with a warning naming the link, and what is not a URDF is an error
//! naming the file. The published humanoids of example-robot-data load (CI-only test).

use nalgebra::{Matrix3, SymmetricEigen, UnitQuaternion, Vector3};
use proptest::prelude::*;
use wrenchwalk_kinematics::{KinematicsError, Robot, UrdfWarning};

/// A two-link robot: `base` (10 kg) and `b` with the given `<inertial>` body, joined by a
/// revolute joint; `extra_link`, `extra_joint` and `extra_top` are spliced into the link `b`,
/// the joint and the robot.
fn robot(inertial_b: &str, extra_link: &str, extra_joint: &str, extra_top: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="r">
  {extra_top}
  <link name="base">
    <inertial><mass value="10"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="b">
    <inertial>{inertial_b}</inertial>
    <visual><origin xyz="0 0 -0.1"/><geometry><box size="0.1 0.1 0.2"/></geometry>{extra_link}</visual>
    <collision><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <joint name="j" type="revolute">
    <parent link="base"/><child link="b"/><origin xyz="0 0 -0.2"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="2"/>{extra_joint}
  </joint>
</robot>"#
    )
}

fn inertia(ixx: f64, ixy: f64, ixz: f64, iyy: f64, iyz: f64, izz: f64) -> String {
    format!(r#"<inertia ixx="{ixx}" ixy="{ixy}" ixz="{ixz}" iyy="{iyy}" iyz="{iyz}" izz="{izz}"/>"#)
}

fn with_mass(mass: f64, tensor: &Matrix3<f64>) -> String {
    let t = tensor;
    format!(
        r#"<mass value="{mass}"/>{}"#,
        inertia(
            t[(0, 0)],
            t[(0, 1)],
            t[(0, 2)],
            t[(1, 1)],
            t[(1, 2)],
            t[(2, 2)]
        )
    )
}

const SANE: &str =
    r#"<mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.015"/>"#;

#[test]
fn textures_gazebo_transmissions_and_sensors_are_ignored() {
    let plain = robot(SANE, "", "", "");
    let decorated = robot(
        SANE,
        // An empty texture (iCub writes these), inside a visual's material.
        r#"<material name="grey"><color rgba="0.5 0.5 0.5 1"/><texture/></material>"#,
        r#"<dynamics damping="0.1" friction="0"/><safety_controller soft_lower_limit="-0.9"/>
           <calibration rising="0.0"/>"#,
        r#"<material name="grey"><texture/></material>
  <gazebo reference="b"><mu1>0.9</mu1><selfCollide>false</selfCollide>
    <sensor type="imu" name="imu"><always_on>1</always_on><update_rate>100</update_rate></sensor>
  </gazebo>
  <gazebo><plugin name="ros_control" filename="libgazebo_ros_control.so"/></gazebo>
  <transmission name="j_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="j"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="j_motor"><mechanicalReduction>100</mechanicalReduction></actuator>
  </transmission>
  <ros2_control name="hw" type="system"><joint name="j"><command_interface name="position"/></joint></ros2_control>
  <sensor name="camera" update="30"><parent link="b"/><camera><image width="640"/></camera></sensor>"#,
    );
    // The case is one urdf-rs alone refuses ("missing field `filename`").
    assert!(urdf_rs::read_from_string(&decorated).is_err());
    let a = Robot::from_urdf_str(&plain).unwrap();
    let b = Robot::from_urdf_str(&decorated).unwrap();
    // The same model, to the bit, and nothing to warn about.
    assert_eq!(a, b);
    assert!(b.warnings().is_empty());
    assert_eq!(b.links().len(), 2);
    assert_eq!(b.total_mass(), 11.5);
    assert_eq!(b.joints()[0].velocity_limit, Some(2.0));
}

/// iCub's leg links carry tensors of ±1e-20 kg m²: round-off around zero, slightly indefinite.
#[test]
fn a_1e20_inertia_loads_with_a_warning_naming_the_link() {
    let tiny = format!(
        r#"<origin xyz="0 0 -0.05" rpy="0.3 0 0"/><mass value="0.27"/>{}"#,
        inertia(1e-20, 2e-20, 0.0, 1e-20, 0.0, 1e-20)
    );
    let r = Robot::from_urdf_str_named(&robot(&tiny, "", "", ""), "tiny.urdf").unwrap();
    let floor = 0.27 * 1e-6;
    match r.warnings() {
        [
            UrdfWarning::InertiaRepaired {
                link,
                mass,
                eigenvalues,
                floor: f,
            },
        ] => {
            assert_eq!((link.as_str(), *mass), ("b", 0.27));
            assert!(
                eigenvalues[0] < 0.0 && eigenvalues[0] > -2e-20,
                "{eigenvalues:?}"
            );
            assert!((f - floor).abs() < 1e-21);
        }
        other => panic!("{other:?}"),
    }
    let text = r.warnings()[0].to_string();
    assert!(
        text.contains("link `b`") && text.contains("2.70e-7"),
        "{text}"
    );
    // The repaired tensor: positive definite, every eigenvalue the floor (all were below it),
    // so isotropic, whatever the rotation of the inertial frame.
    let i = r.links()[r.link_index("b").unwrap()].inertial.inertia;
    assert!(
        (i - Matrix3::identity() * floor).norm() < 1e-12 * floor,
        "{i}"
    );
    assert!(i.cholesky().is_some());
}

#[test]
fn a_grossly_wrong_inertia_stays_an_error() {
    // A clearly negative eigenvalue (−0.1 of 2 kg m²) on a link of 1.5 kg in 11.5.
    let bad = Matrix3::from_diagonal(&Vector3::new(-0.1, 1.0, 2.0));
    let e = Robot::from_urdf_str(&robot(&with_mass(1.5, &bad), "", "", "")).unwrap_err();
    assert_eq!(
        e,
        KinematicsError::InertiaNotPositiveDefinite {
            link: "b".into(),
            mass: 1.5,
            eigenvalues: [-0.1, 1.0, 2.0],
        }
    );
    assert!(e.to_string().contains("link `b`") && e.to_string().contains("-1.00e-1"));
    // The same shape on a negligible link (1 mg of 10 kg; an antenna, a dummy frame), scaled
    // so that what the repair removes is below the robot's mass at 1 mm: repaired.
    let r = Robot::from_urdf_str(&robot(&with_mass(1e-6, &(bad * 1e-7)), "", "", "")).unwrap();
    assert_eq!(r.warnings().len(), 1);
    // ... but not when the removed part is large for the whole robot.
    let e = Robot::from_urdf_str(&robot(&with_mass(1e-6, &bad), "", "", "")).unwrap_err();
    assert!(matches!(
        e,
        KinematicsError::InertiaNotPositiveDefinite { .. }
    ));
    // A negative mass is an error however small.
    let e = Robot::from_urdf_str(&robot(
        r#"<mass value="-1e-9"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>"#,
        "",
        "",
        "",
    ))
    .unwrap_err();
    assert!(matches!(e, KinematicsError::NegativeMass { .. }), "{e}");
}

#[test]
fn sound_tensors_and_point_masses_are_taken_as_written() {
    for inertial in [
        SANE.to_owned(),
        // A point mass: a zero tensor with a mass.
        r#"<mass value="2"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>"#.into(),
    ] {
        let r = Robot::from_urdf_str(&robot(&inertial, "", "", "")).unwrap();
        assert!(r.warnings().is_empty(), "{inertial}");
    }
    let r = Robot::from_urdf_str(&robot(SANE, "", "", "")).unwrap();
    assert_eq!(
        r.links()[1].inertial.inertia,
        Matrix3::from_diagonal(&Vector3::new(0.01, 0.02, 0.015))
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// A tensor indefinite by round-off (a negative eigenvalue down to 1e-6 of the largest) in
    /// any orientation: repaired in its own eigenvectors, the negative eigenvalue raised to the
    /// floor and the two others unchanged, i.e. `I + (floor − λ) v vᵀ`.
    #[test]
    fn round_off_repair_moves_one_eigenvalue_to_the_floor(
        a in 1e-3..1.0f64,
        b in 1e-3..1.0f64,
        eps in 0.0..1e-6f64,
        rpy in prop::array::uniform3(-3.0..3.0f64),
        mass in 0.1..5.0f64,
    ) {
        let rot = UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]).to_rotation_matrix();
        let lambda = -eps * a.max(b);
        let written = rot.matrix() * Matrix3::from_diagonal(&Vector3::new(lambda, a, b))
            * rot.matrix().transpose();
        let written = (written + written.transpose()) * 0.5;
        let r = Robot::from_urdf_str(&robot(&with_mass(mass, &written), "", "", "")).unwrap();
        let got = r.links()[1].inertial.inertia;
        let floor = mass * 1e-6;
        // The tensor as read (entries written in full by `{}`): its own eigen-decomposition.
        let eigen = SymmetricEigen::new(written);
        let k = eigen.eigenvalues.imin();
        let smallest = eigen.eigenvalues[k];
        let v = eigen.eigenvectors.column(k).into_owned();
        if smallest > 0.0 {
            // Positive after rounding the entries: taken as written.
            prop_assert!(r.warnings().is_empty());
            prop_assert_eq!(got, written);
        } else {
            prop_assert_eq!(r.warnings().len(), 1);
            let expect = written + (floor - smallest) * v * v.transpose();
            prop_assert!((got - expect).norm() <= 1e-12 * a.max(b), "{} vs {}", got, expect);
            prop_assert!(got.cholesky().is_some());
        }
    }
}

#[test]
fn what_is_not_a_urdf_is_an_error_naming_the_file_and_what_was_found() {
    let e = Robot::from_urdf_str_named("<?xml version='1.0'?>\n<robox name='r'/>", "r.urdf")
        .unwrap_err();
    assert!(
        matches!(&e, KinematicsError::NotUrdf { found, line: 2, .. } if found == "robox"),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(
        text.starts_with("r.urdf: ") && text.contains("<robox>"),
        "{text}"
    );
    // An MJCF given for a URDF says what it is.
    let e = Robot::from_urdf_str_named("<mujoco model='m'/>", "m.xml").unwrap_err();
    assert!(e.to_string().contains("<mujoco>"), "{e}");
    // Not XML at all: an STL, a xacro's unexpanded text is XML but this is not.
    let e =
        Robot::from_urdf_str_named("solid cube\n  facet normal 0 0 1\n", "foot.stl").unwrap_err();
    assert!(
        matches!(e, KinematicsError::NotXml { line: 1, .. }),
        "{e:?}"
    );
    assert!(e.to_string().starts_with("foot.stl: not a URDF"), "{e}");
    // Not UTF-8 text, read from a file.
    let dir = std::env::temp_dir().join(format!("wrenchwalk-kin-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("latin1.urdf");
    std::fs::write(&path, b"<robot name='\xe9'/>").unwrap();
    let e = Robot::from_urdf_file(&path).unwrap_err();
    assert!(
        matches!(e, KinematicsError::NotText { offset: 13, .. }),
        "{e:?}"
    );
    assert!(e.to_string().contains("latin1.urdf"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The example-robot-data `robots/` directory, or a failure saying how to get it.
pub(crate) fn example_robot_data() -> std::path::PathBuf {
    let Some(dir) = std::env::var_os("WRENCHWALK_EXAMPLE_ROBOT_DATA") else {
        panic!(
            "WRENCHWALK_EXAMPLE_ROBOT_DATA is not set: point it at the robots/ directory of \
             example-robot-data 6.0.0 (pip download example-robot-data==6.0.0, unzip, \
             cmeel.prefix/share/example-robot-data/robots)"
        );
    };
    let dir = std::path::PathBuf::from(dir);
    assert!(
        dir.is_dir(),
        "WRENCHWALK_EXAMPLE_ROBOT_DATA={} is not a directory",
        dir.display()
    );
    dir
}

#[test]
#[ignore = "needs example-robot-data: CI-only stage (cargo test --workspace --release -- --ignored)"]
fn the_published_humanoids_load_unmodified() {
    let dir = example_robot_data();
    // (file, links, mass range in kg)
    let robots = [
        ("talos_data/robots/talos_reduced.urdf", 60, (85.0, 95.0)),
        ("romeo_description/urdf/romeo.urdf", 82, (38.0, 43.0)),
        // (Its `world` link is commented out in the file.)
        (
            "g1_description/urdf/g1_29dof_rev_1_0.urdf",
            39,
            (30.0, 36.0),
        ),
        (
            "icub_description/robots/icub_reduced.urdf",
            56,
            (25.0, 32.0),
        ),
    ];
    for (file, links, (lo, hi)) in robots {
        let path = dir.join(file);
        let r = Robot::from_urdf_file(&path).unwrap_or_else(|e| panic!("{e}"));
        for w in r.warnings() {
            println!("warning: {file}: {w}");
        }
        println!(
            "{file}: {} links, {} dof, {:.2} kg, {} warnings",
            r.links().len(),
            r.dof_count(),
            r.total_mass(),
            r.warnings().len()
        );
        assert_eq!(r.links().len(), links, "{file}");
        assert!(
            (lo..hi).contains(&r.total_mass()),
            "{file}: {} kg",
            r.total_mass()
        );
        if file.starts_with("icub") {
            // Refused before issue #13 as "inertia tensor is not positive definite".
            assert!(
                r.warnings()
                    .iter()
                    .any(|w| w.to_string().contains("`l_ankle_2`")),
                "{file}: {:?}",
                r.warnings()
            );
        }
        // Every link ends up with a usable tensor: a point mass, or positive definite.
        for l in r.links() {
            let i = l.inertial.inertia;
            assert!(
                i == Matrix3::zeros() || i.cholesky().is_some(),
                "{file}: {}",
                l.name
            );
        }
    }
}
