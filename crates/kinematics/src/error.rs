//! The crate's one error type, with the typed reason a leg has no closed form and the shared
//! wrapper that keeps a cause from below (the operating system, the URDF parser) cloneable.

use std::fmt;
use std::sync::Arc;

/// Everything that can go wrong in `wrenchwalk-kinematics`: a URDF that cannot be turned into a
/// kinematic tree, a call with values that do not fit the model, or a leg pose that cannot be
/// reached. Every variant names the element (link, joint, leg) it is about.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// The URDF file could not be read from disk.
    #[error("{path}: cannot read file: {source}")]
    Io {
        /// The path that was opened.
        path: String,
        /// The operating system's error.
        #[source]
        source: SharedError<std::io::Error>,
    },
    /// The file is not UTF-8 text (a URDF is an XML text file).
    #[error(
        "{path}: not a URDF: the file is not UTF-8 text (invalid byte at offset {offset}); \
         give the robot's .urdf file (run xacro first on a .xacro)"
    )]
    NotText {
        /// The path that was read.
        path: String,
        /// The byte offset of the first byte that is not UTF-8.
        offset: usize,
    },
    /// The text is not well-formed XML.
    #[error(
        "{source_name}: not a URDF: not well-formed XML at line {line}, column {column}: {}",
        xml_reason(source)
    )]
    NotXml {
        /// The file name, or `"<string>"` for text given directly.
        source_name: String,
        /// Line of the error, from 1.
        line: u64,
        /// Column of the error, from 1.
        column: u64,
        /// The XML reader's error.
        #[source]
        source: SharedError<xml::reader::Error>,
    },
    /// Well-formed XML whose root element is not `<robot>`.
    #[error(
        "{source_name}: not a URDF: the root element is <{found}> (line {line}); a URDF's root \
         element is <robot>"
    )]
    NotUrdf {
        /// The file name, or `"<string>"` for text given directly.
        source_name: String,
        /// The root element found (with its namespace prefix, if any).
        found: String,
        /// Its line, from 1.
        line: u64,
    },
    /// A mesh file a URDF names is in none of the places [`crate::PackagePaths`] searches
    /// (boxed: the list of places is long, and errors travel by value).
    #[error("{0}")]
    MeshNotFound(Box<MissingMesh>),
    /// A kept element (see the `urdf` module: links, joints and what the model reads of them)
    /// does not follow the URDF schema, e.g. a `<mesh>` without `filename`.
    #[error("{source_name}: cannot parse URDF{}: {source}", at_element(element))]
    UrdfParse {
        /// The file name, or `"<string>"` for text given directly.
        source_name: String,
        /// The top-level element refused, when it could be told.
        element: Option<UrdfElement>,
        /// The parser's error.
        #[source]
        source: SharedError<urdf_rs::UrdfError>,
    },
    /// The robot has no `<link>`.
    #[error("robot `{robot}` has no links")]
    NoLinks {
        /// The robot's name.
        robot: String,
    },
    /// Two links share a name.
    #[error("link `{link}` is defined more than once")]
    DuplicateLink {
        /// The repeated name.
        link: String,
    },
    /// Two joints share a name.
    #[error("joint `{joint}` is defined more than once")]
    DuplicateJoint {
        /// The repeated name.
        joint: String,
    },
    /// A joint names a parent or child link that is not defined.
    #[error("joint `{joint}`: its {role} link `{link}` does not exist")]
    MissingLink {
        /// The joint's name.
        joint: String,
        /// `"parent"` or `"child"`.
        role: String,
        /// The link name that was not found.
        link: String,
    },
    /// A link is the child of more than one joint.
    #[error("link `{link}` is the child of two joints, `{first}` and `{second}`")]
    MultipleParents {
        /// The link's name.
        link: String,
        /// The first joint naming it as child.
        first: String,
        /// The second joint naming it as child.
        second: String,
    },
    /// More than one link has no parent joint: the URDF is not a single tree.
    #[error("links {links:?} have no parent joint; a URDF must be one tree with one root link")]
    MultipleRoots {
        /// The parentless links, in file order.
        links: Vec<String>,
    },
    /// The joints form a loop (every link has a parent, or a link is unreachable from the root).
    #[error("the joints form a cycle through link `{link}`")]
    Cycle {
        /// A link on the cycle.
        link: String,
    },
    /// A link has a negative mass.
    #[error("link `{link}` has a negative mass ({mass} kg)")]
    NegativeMass {
        /// The link's name.
        link: String,
        /// The mass read.
        mass: f64,
    },
    /// A link's inertia tensor has a clearly negative eigenvalue: more than round-off of its
    /// own size, on a link whose mass matters (a zero tensor, a point mass, is allowed; a
    /// slightly indefinite one is repaired with a [`crate::UrdfWarning`]).
    #[error(
        "link `{link}` ({mass} kg): inertia tensor is not positive definite: eigenvalues \
         {} kg m², the smallest beyond round-off; fix ixx..izz of its <inertia>",
        eigenvalue_list(eigenvalues)
    )]
    InertiaNotPositiveDefinite {
        /// The link's name.
        link: String,
        /// Its mass, kg.
        mass: f64,
        /// The tensor's eigenvalues, ascending, kg m².
        eigenvalues: [f64; 3],
    },
    /// A number in the URDF is NaN or infinite where a finite value is needed.
    #[error("{element} `{name}`: {field} is not finite")]
    NonFiniteValue {
        /// `"link"` or `"joint"`.
        element: String,
        /// The element's name.
        name: String,
        /// Which value, e.g. `"origin"`, `"mass"`, `"axis"`.
        field: String,
    },
    /// A movable joint's axis is the zero vector.
    #[error("joint `{joint}` has a zero axis")]
    ZeroAxis {
        /// The joint's name.
        joint: String,
    },
    /// A joint's lower limit exceeds its upper limit.
    #[error("joint `{joint}`: lower limit {lower} exceeds upper limit {upper}")]
    InvalidLimits {
        /// The joint's name.
        joint: String,
        /// The lower limit read.
        lower: f64,
        /// The upper limit read.
        upper: f64,
    },
    /// A joint type this crate does not model (floating, planar) inside the tree.
    #[error("joint `{joint}` has type `{kind}`, which is not supported inside the tree")]
    UnsupportedJoint {
        /// The joint's name.
        joint: String,
        /// The URDF type.
        kind: String,
    },
    /// A `<mimic>` names a joint that is missing, fixed, or itself a mimic.
    #[error("joint `{joint}` mimics `{master}`, which is not an independent movable joint")]
    InvalidMimic {
        /// The mimicking joint.
        joint: String,
        /// The joint it names.
        master: String,
    },
    /// A link name that the model does not have.
    #[error("unknown link `{link}`")]
    UnknownLink {
        /// The name asked for.
        link: String,
    },
    /// A joint name that is not a degree of freedom of the model.
    #[error("unknown joint `{joint}` (not a movable, independent joint of the robot)")]
    UnknownJoint {
        /// The name asked for.
        joint: String,
    },
    /// A joint vector whose length is not the number of degrees of freedom.
    #[error("{what}: expected {expected} values (one per degree of freedom), got {got}")]
    WrongLength {
        /// Which argument.
        what: String,
        /// The robot's degrees of freedom.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// An input value is NaN or infinite.
    #[error("{what} is not finite")]
    NonFiniteInput {
        /// Which argument (and which entry).
        what: String,
    },
    /// The robot's total mass is zero, so it has no centre of mass.
    #[error("robot `{robot}` has zero total mass")]
    Massless {
        /// The robot's name.
        robot: String,
    },
    /// No sole link of a default name was found for a leg.
    #[error("no {side} sole link found; tried {tried:?}; name it in a LegSpec")]
    NoDefaultSole {
        /// `"left"` or `"right"`.
        side: String,
        /// The names looked for.
        tried: Vec<String>,
    },
    /// A leg specification that does not describe a usable chain.
    #[error("leg `{leg}`: {reason}")]
    InvalidLeg {
        /// The leg's name.
        leg: String,
        /// What is wrong.
        reason: String,
    },
    /// The leg does not have the structure the closed-form solver needs.
    #[error("leg `{leg}` has no closed-form solution: {reason}")]
    NotClosedForm {
        /// The leg's name.
        leg: String,
        /// Which structural condition fails.
        reason: NotClosedForm,
    },
    /// The sole pose cannot be reached by the leg whatever the joint limits.
    #[error("leg `{leg}`: sole pose out of reach (at joint `{joint}`): {detail}")]
    OutOfReach {
        /// The leg's name.
        leg: String,
        /// The joint at which reach fails (the knee for a stretched leg).
        joint: String,
        /// A human-readable explanation with numbers.
        detail: String,
    },
    /// The sole pose needs a joint angle outside the joint's limits.
    #[error("leg `{leg}`: joint `{joint}` would need {value:.6} (limits [{lower}, {upper}])")]
    JointLimit {
        /// The leg's name.
        leg: String,
        /// The joint whose limit is violated.
        joint: String,
        /// The value the pose needs.
        value: f64,
        /// The joint's lower limit.
        lower: f64,
        /// The joint's upper limit.
        upper: f64,
    },
    /// An argument that does not fit the robot (an index out of range, a value prepared for
    /// another robot).
    #[error("{what}: {reason}")]
    InvalidArgument {
        /// The argument.
        what: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A sampled trajectory that finite differences cannot use.
    #[error("trajectory: {reason}")]
    InvalidTrajectory {
        /// What is wrong.
        reason: String,
    },
}

/// A top-level element of a URDF file (a `<link>` or a `<joint>`), for errors.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UrdfElement {
    /// `"link"` or `"joint"`.
    pub kind: String,
    /// Its `name` attribute (empty when it has none).
    pub name: String,
    /// The line of its start tag, from 1.
    pub line: u64,
}

impl fmt::Display for UrdfElement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} `{}` (line {})", self.kind, self.name, self.line)
    }
}

fn at_element(element: &Option<UrdfElement>) -> String {
    element
        .as_ref()
        .map_or_else(String::new, |e| format!(" at {e}"))
}

/// The XML reader's message without the position it starts with (the error says it).
fn xml_reason(e: &SharedError<xml::reader::Error>) -> String {
    use xml::common::Position;
    let text = e.to_string();
    let position = format!("{} ", e.get().position());
    text.strip_prefix(&position).unwrap_or(&text).to_owned()
}

/// Eigenvalues as `a, b, c` in three significant digits.
pub(crate) fn eigenvalue_list(values: &[f64; 3]) -> String {
    let v: Vec<String> = values.iter().map(|x| format!("{x:.2e}")).collect();
    v.join(", ")
}

/// `Result` with [`KinematicsError`].
pub type Result<T> = std::result::Result<T, KinematicsError>;

/// Why a leg has no closed-form IK: which structural condition of the common 6-DoF leg (three
/// hip axes through one point, a knee, two ankle axes through one point) its chain fails.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum NotClosedForm {
    /// The chain does not have six joints to solve for.
    JointCount {
        /// How many it has.
        count: usize,
    },
    /// A free joint is prismatic.
    Prismatic {
        /// The joint.
        joint: String,
    },
    /// Two axes that must meet (or, for the second and third hip axes, must not be parallel)
    /// are parallel.
    ParallelAxes {
        /// The first joint.
        first: String,
        /// The second joint.
        second: String,
    },
    /// Two axes that must meet pass each other at a distance.
    AxesApart {
        /// The first joint.
        first: String,
        /// The second joint.
        second: String,
        /// Their distance, m.
        gap: f64,
    },
    /// The third hip axis misses the point where the first two meet.
    HipAxisMisses {
        /// The third hip joint.
        joint: String,
        /// The first hip joint.
        first: String,
        /// The second hip joint.
        second: String,
    },
    /// The knee axis passes through the hip or the ankle point.
    KneeThroughHipOrAnkle {
        /// The knee joint.
        joint: String,
    },
    /// The leg was built for another robot than the one given.
    OtherRobot,
}

impl fmt::Display for NotClosedForm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::JointCount { count } => write!(f, "it has {count} joints to solve for, not 6"),
            Self::Prismatic { joint } => write!(f, "joint `{joint}` is prismatic"),
            Self::ParallelAxes { first, second } => {
                write!(f, "axes of `{first}` and `{second}` are parallel")
            }
            Self::AxesApart { first, second, gap } => {
                write!(
                    f,
                    "axes of `{first}` and `{second}` do not meet ({gap:.3e} m apart)"
                )
            }
            Self::HipAxisMisses {
                joint,
                first,
                second,
            } => write!(
                f,
                "axis of `{joint}` misses the point where `{first}` and `{second}` meet"
            ),
            Self::KneeThroughHipOrAnkle { joint } => {
                write!(
                    f,
                    "the axis of `{joint}` passes through the hip or the ankle"
                )
            }
            Self::OtherRobot => write!(f, "it was built for another robot"),
        }
    }
}

impl std::error::Error for NotClosedForm {}

/// An error from a lower layer, shared so that [`KinematicsError`] stays `Clone`. Two are equal
/// when their messages are (the lower error types are not comparable themselves).
#[derive(Debug)]
pub struct SharedError<E>(Arc<E>);

impl<E> SharedError<E> {
    /// Wraps `error`.
    pub fn new(error: E) -> Self {
        Self(Arc::new(error))
    }

    /// The wrapped error.
    pub fn get(&self) -> &E {
        &self.0
    }
}

impl<E> Clone for SharedError<E> {
    fn clone(&self) -> Self {
        Self(Arc::clone(&self.0))
    }
}

impl<E: fmt::Display> fmt::Display for SharedError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

impl<E: fmt::Display> PartialEq for SharedError<E> {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0) || self.0.to_string() == other.0.to_string()
    }
}

impl<E: std::error::Error> std::error::Error for SharedError<E> {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.0.source()
    }
}

/// What [`KinematicsError::MeshNotFound`] reports: the mesh, whose it is, where it was looked
/// for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MissingMesh {
    /// The URDF file.
    pub urdf: String,
    /// The link whose collision names it.
    pub link: String,
    /// The file name as the URDF writes it.
    pub mesh: String,
    /// Every candidate path, in search order.
    pub looked: Vec<String>,
}

impl fmt::Display for MissingMesh {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: link `{}`: mesh `{}` not found; looked at {}; give its package's folder with \
             --package-path DIR (or ROS_PACKAGE_PATH), or use --no-meshes",
            self.urdf,
            self.link,
            self.mesh,
            self.looked.join(", ")
        )
    }
}
