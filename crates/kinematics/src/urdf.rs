//! The one conversion from URDF (as read by `urdf-rs`) to the kinematic model.
//!
//! Everything the model needs is taken from `<link>` (inertial, visual, collision) and `<joint>`
//! (type, origin, parent, child, axis, limit, mimic); everything else a real robot description
//! carries (`<gazebo>`, `<transmission>`, `<ros2_control>`, materials and textures, sensors) is
//! dropped before `urdf-rs` reads the file (the `urdf_xml` pass), so it can neither matter nor
//! stop the robot from loading. What is malformed is an error naming the element (and its
//! line); what is repaired (a near-zero or slightly indefinite inertia) is a [`UrdfWarning`].

use std::collections::BTreeMap;
use std::path::Path;

use nalgebra::{Isometry3, Matrix3, SymmetricEigen, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::{KinematicsError, Result, SharedError};
use crate::model::{
    Geometry, Inertial, Joint, JointKind, Limits, Link, Mimic, Robot, Shape, UrdfWarning,
};
use crate::urdf_xml;

impl Robot {
    /// Reads a robot from URDF text. `source_name` only labels error messages.
    ///
    /// ```
    /// use wrenchwalk_kinematics::Robot;
    /// let err = Robot::from_urdf_str("<robot name='r'><link name='a'/><joint name='j' type='fixed'>\
    ///     <parent link='a'/><child link='b'/></joint></robot>").unwrap_err();
    /// assert!(err.to_string().contains("`b`"));
    /// ```
    pub fn from_urdf_str(text: &str) -> Result<Robot> {
        Self::from_urdf_str_named(text, "<string>")
    }

    /// Reads a robot from a URDF file.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Robot> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| KinematicsError::Io {
            path: path.display().to_string(),
            source: SharedError::new(e),
        })?;
        let text = String::from_utf8(bytes).map_err(|e| KinematicsError::NotText {
            path: path.display().to_string(),
            offset: e.utf8_error().valid_up_to(),
        })?;
        Self::from_urdf_str_named(&text, &path.display().to_string())
    }

    /// Reads a robot from URDF text, naming the source `source_name` in errors.
    pub fn from_urdf_str_named(text: &str, source_name: &str) -> Result<Robot> {
        let kept = urdf_xml::keep(text, source_name)?;
        let parsed = parse(&kept.text).map_err(|whole| {
            // urdf-rs reads a re-serialised document and says no position: find the first
            // element it refuses on its own, and name it with its line in the file.
            let alone =
                (0..kept.elements.len()).find_map(|i| parse(&kept.alone(i)).err().map(|e| (i, e)));
            let (element, source) = match alone {
                Some((i, e)) => (Some(kept.elements[i].0.clone()), e),
                None => (None, whole),
            };
            KinematicsError::UrdfParse {
                source_name: source_name.to_owned(),
                element,
                source: SharedError::new(source),
            }
        })?;
        convert(&parsed)
    }
}

/// Parses with urdf-rs. The XML layers below it are third-party code: a panic there on odd
/// input is turned into a parse error, so that no user text can abort the caller.
fn parse(text: &str) -> std::result::Result<urdf_rs::Robot, urdf_rs::UrdfError> {
    let owned = text.to_owned();
    std::panic::catch_unwind(move || urdf_rs::read_from_string(&owned))
        .unwrap_or_else(|_| Err("the XML parser failed on this text".into()))
}

fn finite3(v: &[f64; 3]) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn non_finite(element: &str, name: &str, field: &str) -> KinematicsError {
    KinematicsError::NonFiniteValue {
        element: element.to_owned(),
        name: name.to_owned(),
        field: field.to_owned(),
    }
}

/// URDF `xyz` + `rpy` (fixed-axis roll about x, then pitch about y, then yaw about z).
fn pose(p: &urdf_rs::Pose, element: &str, name: &str, field: &str) -> Result<Isometry3<f64>> {
    if !finite3(&p.xyz) || !finite3(&p.rpy) {
        return Err(non_finite(element, name, field));
    }
    Ok(Isometry3::from_parts(
        Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]),
    ))
}

/// Radius of gyration of the eigenvalue floor of a repaired inertia, m: a repaired tensor's
/// eigenvalues are at least the link's mass at this distance. 1 mm is below any real link's
/// radius of gyration (a 10 g connector's is some 5 mm), so the floor never adds inertia a real
/// link could lack, and `m·(1 mm)²` is ten orders above the round-off of a tensor's entries, so
/// the repaired tensor is positive definite beyond doubt.
const FLOOR_RADIUS: f64 = 1e-3;

/// A negative eigenvalue down to this fraction of the tensor's largest is round-off. Entries
/// written with six significant digits (the `%g` of most exporters) move the eigenvalues by up
/// to `3 × 5e-7` of the largest (the Frobenius bound of the rounding); ten times that is still
/// far from a real error (a tensor written wrong is wrong by percent, not by ppm).
const ROUND_OFF: f64 = 1e-5;

/// A link is negligible when its mass is below this fraction of the robot's (9 g of TALOS' 90
/// kg, 0.1 g of a 1 kg robot): a dummy frame, an antenna. Its tensor is repaired whatever it is
/// as long as what the repair removes is below the robot's mass at [`FLOOR_RADIUS`], 1e-4 or
/// less of a walking robot's inertia about its CoM (its mass at 10 cm or more).
const NEGLIGIBLE_MASS_FRACTION: f64 = 1e-4;

/// The link's mass properties; a near-zero or slightly indefinite tensor is repaired with a
/// warning, a clearly indefinite one on a link that matters is an error (the thresholds above).
fn inertial(link: &urdf_rs::Link, robot_mass: f64) -> Result<(Inertial, Option<UrdfWarning>)> {
    let name = &link.name;
    let i = &link.inertial;
    let mass = i.mass.value;
    if !mass.is_finite() {
        return Err(non_finite("link", name, "mass"));
    }
    if mass < 0.0 {
        return Err(KinematicsError::NegativeMass {
            link: name.clone(),
            mass,
        });
    }
    let frame = pose(&i.origin, "link", name, "inertial origin")?;
    let t = &i.inertia;
    let mut local = Matrix3::new(
        t.ixx, t.ixy, t.ixz, //
        t.ixy, t.iyy, t.iyz, //
        t.ixz, t.iyz, t.izz,
    );
    if !local.iter().all(|x| x.is_finite()) {
        return Err(non_finite("link", name, "inertia"));
    }
    let mut warning = None;
    // A zero tensor is a point mass, as written; a positive definite one is kept as written.
    if local != Matrix3::zeros() && local.cholesky().is_none() {
        let eigen = SymmetricEigen::new(local);
        let mut eigenvalues = [
            eigen.eigenvalues[0],
            eigen.eigenvalues[1],
            eigen.eigenvalues[2],
        ];
        eigenvalues.sort_by(f64::total_cmp);
        let smallest = eigenvalues[0];
        let largest = eigenvalues.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let floor = mass * FLOOR_RADIUS * FLOOR_RADIUS;
        let round_off = smallest >= -(ROUND_OFF * largest).max(floor);
        let negligible = mass <= NEGLIGIBLE_MASS_FRACTION * robot_mass
            && -smallest <= robot_mass * FLOOR_RADIUS * FLOOR_RADIUS;
        if !(round_off || negligible) {
            return Err(KinematicsError::InertiaNotPositiveDefinite {
                link: name.clone(),
                mass,
                eigenvalues,
            });
        }
        let raised = eigen.eigenvalues.map(|l| l.max(floor));
        local =
            eigen.eigenvectors * Matrix3::from_diagonal(&raised) * eigen.eigenvectors.transpose();
        warning = Some(UrdfWarning::InertiaRepaired {
            link: name.clone(),
            mass,
            eigenvalues,
            floor,
        });
    }
    let r = frame.rotation.to_rotation_matrix();
    let inertia = r.matrix() * local * r.matrix().transpose();
    Ok((
        Inertial {
            mass,
            com: frame.translation.vector,
            inertia: (inertia + inertia.transpose()) * 0.5,
        },
        warning,
    ))
}

fn geometry(g: &urdf_rs::Geometry) -> Geometry {
    match g {
        urdf_rs::Geometry::Box { size } => Geometry::Box {
            size: Vector3::new(size[0], size[1], size[2]),
        },
        urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
        urdf_rs::Geometry::Mesh { filename, scale } => Geometry::Mesh {
            filename: filename.clone(),
            scale: scale.map_or(Vector3::new(1.0, 1.0, 1.0), |s| {
                Vector3::new(s[0], s[1], s[2])
            }),
        },
    }
}

fn shapes<'a>(
    items: impl Iterator<Item = (&'a urdf_rs::Pose, &'a urdf_rs::Geometry)>,
    link: &str,
    field: &str,
) -> Result<Vec<Shape>> {
    items
        .map(|(o, g)| {
            Ok(Shape {
                origin: pose(o, "link", link, field)?,
                geometry: geometry(g),
            })
        })
        .collect()
}

fn joint_kind(j: &urdf_rs::Joint) -> Result<JointKind> {
    Ok(match j.joint_type {
        urdf_rs::JointType::Fixed => JointKind::Fixed,
        urdf_rs::JointType::Revolute => JointKind::Revolute,
        urdf_rs::JointType::Continuous => JointKind::Continuous,
        urdf_rs::JointType::Prismatic => JointKind::Prismatic,
        ref other => {
            return Err(KinematicsError::UnsupportedJoint {
                joint: j.name.clone(),
                kind: format!("{other:?}").to_lowercase(),
            });
        }
    })
}

/// Limits of a revolute or prismatic joint. URDF 1.0 files without a `<limit>` read as
/// `lower = upper = 0`; that is taken as "no limits" rather than a locked joint.
/// A speed or effort bound of a movable joint; URDF writes 0 (or leaves it out) for "none".
fn positive_limit(value: f64, kind: JointKind) -> Option<f64> {
    (kind.is_movable() && value.is_finite() && value > 0.0).then_some(value)
}

fn limits(j: &urdf_rs::Joint, kind: JointKind) -> Result<Option<Limits>> {
    if !matches!(kind, JointKind::Revolute | JointKind::Prismatic) {
        return Ok(None);
    }
    let (lower, upper) = (j.limit.lower, j.limit.upper);
    if lower.is_nan() || upper.is_nan() {
        return Err(non_finite("joint", &j.name, "limit"));
    }
    if lower > upper {
        return Err(KinematicsError::InvalidLimits {
            joint: j.name.clone(),
            lower,
            upper,
        });
    }
    if (lower == 0.0 && upper == 0.0) || (lower == f64::NEG_INFINITY && upper == f64::INFINITY) {
        return Ok(None);
    }
    Ok(Some(Limits { lower, upper }))
}

fn convert(r: &urdf_rs::Robot) -> Result<Robot> {
    if r.links.is_empty() {
        return Err(KinematicsError::NoLinks {
            robot: r.name.clone(),
        });
    }
    // Links by name, in file order.
    let mut by_name: BTreeMap<&str, usize> = BTreeMap::new();
    for (i, l) in r.links.iter().enumerate() {
        if by_name.insert(l.name.as_str(), i).is_some() {
            return Err(KinematicsError::DuplicateLink {
                link: l.name.clone(),
            });
        }
    }
    // Joints: validate, and find each link's parent joint.
    let mut joint_names: BTreeMap<&str, usize> = BTreeMap::new();
    let mut parent_of: Vec<Option<usize>> = vec![None; r.links.len()];
    let mut children_of: Vec<Vec<usize>> = vec![Vec::new(); r.links.len()];
    for (k, j) in r.joints.iter().enumerate() {
        if joint_names.insert(j.name.as_str(), k).is_some() {
            return Err(KinematicsError::DuplicateJoint {
                joint: j.name.clone(),
            });
        }
        let find = |role: &str, link: &str| {
            by_name
                .get(link)
                .copied()
                .ok_or_else(|| KinematicsError::MissingLink {
                    joint: j.name.clone(),
                    role: role.to_owned(),
                    link: link.to_owned(),
                })
        };
        let p = find("parent", &j.parent.link)?;
        let c = find("child", &j.child.link)?;
        if let Some(first) = parent_of[c] {
            return Err(KinematicsError::MultipleParents {
                link: j.child.link.clone(),
                first: r.joints[first].name.clone(),
                second: j.name.clone(),
            });
        }
        if p == c {
            return Err(KinematicsError::Cycle {
                link: j.child.link.clone(),
            });
        }
        parent_of[c] = Some(k);
        children_of[p].push(k);
    }
    let roots: Vec<usize> = (0..r.links.len())
        .filter(|&i| parent_of[i].is_none())
        .collect();
    let root = match roots.as_slice() {
        [] => {
            return Err(KinematicsError::Cycle {
                link: r.links[0].name.clone(),
            });
        }
        [one] => *one,
        many => {
            return Err(KinematicsError::MultipleRoots {
                links: many.iter().map(|&i| r.links[i].name.clone()).collect(),
            });
        }
    };
    // Depth-first preorder from the root; children in file order.
    let mut order: Vec<usize> = Vec::with_capacity(r.links.len());
    let mut stack = vec![root];
    while let Some(l) = stack.pop() {
        order.push(l);
        for &k in children_of[l].iter().rev() {
            let c = by_name[r.joints[k].child.link.as_str()];
            stack.push(c);
        }
    }
    if order.len() != r.links.len() {
        let reached: std::collections::BTreeSet<usize> = order.iter().copied().collect();
        let missing = (0..r.links.len())
            .find(|i| !reached.contains(i))
            .unwrap_or(0);
        return Err(KinematicsError::Cycle {
            link: r.links[missing].name.clone(),
        });
    }
    let mut new_index = vec![0usize; r.links.len()];
    for (n, &old) in order.iter().enumerate() {
        new_index[old] = n;
    }
    // Links in the new order. The robot's mass (of the valid masses; an invalid one is an
    // error below) scales what counts as a negligible link.
    let robot_mass: f64 = r
        .links
        .iter()
        .map(|l| l.inertial.mass.value)
        .filter(|m| m.is_finite() && *m > 0.0)
        .sum();
    let mut links = Vec::with_capacity(order.len());
    let mut warnings = Vec::new();
    for &old in &order {
        let l = &r.links[old];
        let (inertial, warning) = inertial(l, robot_mass)?;
        warnings.extend(warning);
        links.push(Link {
            name: l.name.clone(),
            inertial,
            visuals: shapes(
                l.visual.iter().map(|v| (&v.origin, &v.geometry)),
                &l.name,
                "visual origin",
            )?,
            collisions: shapes(
                l.collision.iter().map(|v| (&v.origin, &v.geometry)),
                &l.name,
                "collision origin",
            )?,
            parent_joint: None,
            child_joints: Vec::new(),
        });
    }
    // Joints in the order of their child links: joint i has child link i + 1.
    let mut joints: Vec<Joint> = Vec::with_capacity(order.len() - 1);
    let mut joint_new_index: BTreeMap<usize, usize> = BTreeMap::new();
    for &old_child in order.iter().skip(1) {
        let Some(k) = parent_of[old_child] else {
            continue;
        };
        let j = &r.joints[k];
        let kind = joint_kind(j)?;
        let origin = pose(&j.origin, "joint", &j.name, "origin")?;
        let axis_v = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
        if !axis_v.iter().all(|x| x.is_finite()) {
            return Err(non_finite("joint", &j.name, "axis"));
        }
        let axis = match Unit::try_new(axis_v, 1e-12) {
            Some(a) => a,
            None if kind.is_movable() => {
                return Err(KinematicsError::ZeroAxis {
                    joint: j.name.clone(),
                });
            }
            None => Vector3::x_axis(),
        };
        let limits = limits(j, kind)?;
        joint_new_index.insert(k, joints.len());
        joints.push(Joint {
            name: j.name.clone(),
            kind,
            parent: new_index[by_name[j.parent.link.as_str()]],
            child: new_index[old_child],
            origin,
            axis,
            limits,
            velocity_limit: positive_limit(j.limit.velocity, kind),
            effort_limit: positive_limit(j.limit.effort, kind),
            dof: None,
            mimic: None,
        });
    }
    // Mimic joints, then degrees of freedom.
    for (k, j) in r.joints.iter().enumerate() {
        let Some(m) = &j.mimic else { continue };
        let me = joint_new_index[&k];
        if !joints[me].kind.is_movable() {
            continue;
        }
        let bad = || KinematicsError::InvalidMimic {
            joint: j.name.clone(),
            master: m.joint.clone(),
        };
        let master_old = *joint_names.get(m.joint.as_str()).ok_or_else(bad)?;
        let master = joint_new_index[&master_old];
        let master_urdf = &r.joints[master_old];
        if master == me || master_urdf.mimic.is_some() || !joints[master].kind.is_movable() {
            return Err(bad());
        }
        let multiplier = m.multiplier.unwrap_or(1.0);
        let offset = m.offset.unwrap_or(0.0);
        if !multiplier.is_finite() || !offset.is_finite() {
            return Err(non_finite("joint", &j.name, "mimic"));
        }
        joints[me].mimic = Some(Mimic {
            master,
            multiplier,
            offset,
        });
    }
    let mut dofs = Vec::new();
    for (i, j) in joints.iter_mut().enumerate() {
        if j.kind.is_movable() && j.mimic.is_none() {
            j.dof = Some(dofs.len());
            dofs.push(i);
        }
    }
    for (i, j) in joints.iter().enumerate() {
        links[j.child].parent_joint = Some(i);
        links[j.parent].child_joints.push(i);
    }
    let link_index = links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.clone(), i))
        .collect();
    let joint_index = joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.clone(), i))
        .collect();
    let total_mass = links.iter().map(|l| l.inertial.mass).sum();
    Ok(Robot {
        name: r.name.clone(),
        links,
        joints,
        dofs,
        link_index,
        joint_index,
        total_mass,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn one_joint(limit: &str) -> Robot {
        Robot::from_urdf_str(&format!(
            r#"<robot name="r"><link name="a"/><link name="b"/>
               <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
               <axis xyz="0 0 2"/>{limit}</joint></robot>"#
        ))
        .unwrap()
    }

    #[test]
    fn limits_and_axes() {
        let r = one_joint(r#"<limit lower="-1" upper="2" effort="30" velocity="4"/>"#);
        let j = &r.joints()[0];
        assert_eq!((j.velocity_limit, j.effort_limit), (Some(4.0), Some(30.0)));
        assert_eq!(
            j.limits,
            Some(Limits {
                lower: -1.0,
                upper: 2.0
            })
        );
        assert_eq!(j.axis.into_inner(), Vector3::z());
        // URDF 1.0 without <limit>: read as 0, 0 and taken as unlimited.
        assert_eq!(one_joint("").joints()[0].limits, None);
        assert_eq!(one_joint("").joints()[0].velocity_limit, None);
    }

    #[test]
    fn links_are_ordered_parent_first() {
        let r = Robot::from_urdf_str(
            r#"<robot name="r"><link name="c"/><link name="b"/><link name="a"/>
               <joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint>
               <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint></robot>"#,
        )
        .unwrap();
        let names: Vec<&str> = r.links().iter().map(|l| l.name.as_str()).collect();
        assert_eq!(names, ["a", "b", "c"]);
        for (i, j) in r.joints().iter().enumerate() {
            assert_eq!(j.child, i + 1);
            assert!(j.parent < j.child);
        }
        assert_eq!(r.chain_to(2), vec![0, 1]);
    }
}
