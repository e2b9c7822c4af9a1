//! The crate's one error type.

use wrenchwalk_kinematics::KinematicsError;

/// Everything that can stop a replay before it runs: settings out of range, a reference that
/// does not fit the robot, a robot or terrain the simulator cannot be built from. A fall is not
/// an error; it is a result ([`crate::ReplayReport::fell`]).
#[derive(Debug, Clone, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A simulation setting is out of its range.
    #[error("setting `{field}`: {message}")]
    InvalidSetting {
        /// The field of [`crate::SimSettings`].
        field: &'static str,
        /// What is wrong with its value.
        message: String,
    },
    /// The reference (what to play) is malformed.
    #[error("reference: {field}: {message}")]
    InvalidReference {
        /// The field or sample it is about, e.g. `q[12]`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// A joint of the robot is not in the reference, or the other way round.
    #[error("joint `{joint}`: {message}")]
    JointMismatch {
        /// The joint's name.
        joint: String,
        /// What does not match.
        message: String,
    },
    /// A foot cannot be simulated as the pattern's contact model.
    #[error("foot `{link}`: {message}")]
    Foot {
        /// The sole link.
        link: String,
        /// What is wrong.
        message: String,
    },
    /// The robot model cannot be simulated (no mass, a degenerate shape).
    #[error("robot: {0}")]
    Robot(String),
    /// A terrain solid cannot be turned into a collider.
    #[error("terrain solid `{solid}`: {message}")]
    Terrain {
        /// The solid's name or kind.
        solid: String,
        /// What is wrong.
        message: String,
    },
    /// rapier refused the triangles of a terrain solid.
    #[error("terrain solid `{solid}`: rapier rejected {what}: {source:?}")]
    TerrainMesh {
        /// The solid's name or kind.
        solid: String,
        /// Which triangles (`its triangles`, `the triangles of its hull`).
        what: &'static str,
        /// rapier's reason.
        #[source]
        source: rapier3d_f64::parry::shape::TriMeshBuilderError,
    },
    /// The kinematic model refused a query (a bad configuration, an unknown link).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// The stabiliser's support cone refused the feet's contacts.
    #[error("stabiliser: the support's contact wrench cone: {0}")]
    Cone(#[from] wrenchwalk_cone::ConeError),
    /// The stabiliser's projection onto the support's cone failed.
    #[error("stabiliser: the projection onto the support's cone: {0}")]
    Projection(#[from] wrenchwalk_distance::DistanceError),
}

/// Results of this crate.
pub type Result<T> = std::result::Result<T, SimError>;

#[cfg(test)]
mod tests {
    use super::*;
    use rapier3d_f64::parry::shape::TriMeshBuilderError;

    #[test]
    fn a_mesh_error_keeps_rapiers_reason_and_reads_as_before() {
        let source = TriMeshBuilderError::EmptyIndices;
        let e = SimError::TerrainMesh {
            solid: "mesh".into(),
            what: "the triangles of its hull",
            source,
        };
        // The message the variant replaced: `Terrain { message: format!(..{e:?}) }`.
        let before = SimError::Terrain {
            solid: "mesh".into(),
            message: format!("rapier rejected the triangles of its hull: {source:?}"),
        };
        assert_eq!(e.to_string(), before.to_string());
        let cause = std::error::Error::source(&e).expect("a source");
        assert_eq!(cause.to_string(), source.to_string());
    }
}
