//! Friction models: the exact circular cone of eq. (2), or a linearised pyramid for comparison
//! with tools that linearise.

use std::f64::consts::PI;

use crate::error::ConeError;

/// How a contact's friction cone is represented.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum FrictionModel {
    /// The exact second-order cone `‖f_t‖ ≤ μ f_n` (eq. 2). The default.
    #[default]
    Exact,
    /// A pyramid with `edges` edges, inscribed in or circumscribed about the exact cone.
    Pyramid {
        /// Number of edges, at least 3.
        edges: usize,
        /// Whether the pyramid lies inside the cone or contains it.
        fit: PyramidFit,
    },
}

/// How a friction pyramid relates to the exact cone.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PyramidFit {
    /// Edges on the cone: the pyramid is inside the cone (conservative).
    Inscribed,
    /// Faces tangent to the cone: the pyramid contains the cone (optimistic).
    Circumscribed,
}

impl FrictionModel {
    /// A pyramid inscribed in the exact cone, the conservative linearisation.
    pub fn inscribed(edges: usize) -> Self {
        FrictionModel::Pyramid {
            edges,
            fit: PyramidFit::Inscribed,
        }
    }

    /// A pyramid circumscribed about the exact cone.
    pub fn circumscribed(edges: usize) -> Self {
        FrictionModel::Pyramid {
            edges,
            fit: PyramidFit::Circumscribed,
        }
    }

    /// Checks the model's parameters.
    pub fn validate(&self) -> Result<(), ConeError> {
        match *self {
            FrictionModel::Exact => Ok(()),
            FrictionModel::Pyramid { edges, .. } if edges >= 3 => Ok(()),
            FrictionModel::Pyramid { edges, .. } => Err(ConeError::InvalidPyramid { edges }),
        }
    }

    /// The number of pyramid edges, or `None` for the exact cone.
    pub fn edges(&self) -> Option<usize> {
        match *self {
            FrictionModel::Exact => None,
            FrictionModel::Pyramid { edges, .. } => Some(edges),
        }
    }

    /// The tangential reach of an edge per unit normal force: `μ` for the exact cone and the
    /// inscribed pyramid, `μ / cos(π/k)` for the circumscribed one.
    pub fn edge_reach(&self, mu: f64) -> f64 {
        match *self {
            FrictionModel::Pyramid {
                edges,
                fit: PyramidFit::Circumscribed,
            } => mu / (PI / edges as f64).cos(),
            _ => mu,
        }
    }
}
