//! `wrenchwalk domain`: the statically stable CoM region over a set of contacts (paper §5).

use serde::Deserialize;
use serde_json::{Value, json};
use wrenchwalk_distance::AutoProjector;
use wrenchwalk_pattern::static_domain;

use super::cone::{ContactIn, build_contacts};
use crate::error::CliError;

/// Input of `domain`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainQuery {
    /// The contacts (as for the cone queries).
    pub contacts: Vec<ContactIn>,
    /// Robot mass, kg (default 75; the domain does not depend on it).
    #[serde(default = "default_mass")]
    pub mass: f64,
    /// Number of ray directions `K` (default 64).
    #[serde(default = "default_directions")]
    pub directions: usize,
}

fn default_mass() -> f64 {
    75.0
}

fn default_directions() -> usize {
    64
}

/// Runs `domain`: `{"empty", "interior", "center", "polygon"}`.
pub fn domain(query: &DomainQuery, source: &str) -> Result<Value, CliError> {
    let contacts = build_contacts(&query.contacts, source)?;
    if !(query.mass.is_finite() && query.mass > 0.0) {
        return Err(CliError::Invalid {
            file: source.into(),
            field: "mass".into(),
            message: format!("must be positive, got {}", query.mass),
        });
    }
    if !(3..=100_000).contains(&query.directions) {
        return Err(CliError::Invalid {
            file: source.into(),
            field: "directions".into(),
            message: format!("must be between 3 and 100000, got {}", query.directions),
        });
    }
    let centroid = wrenchwalk_cone::centroid(&contacts);
    Ok(
        match static_domain(
            &AutoProjector::default(),
            &contacts,
            query.mass,
            query.directions,
        )? {
            Some(d) => json!({
                "empty": false,
                "interior": [d.interior.x, d.interior.y],
                "center": [d.center.x, d.center.y],
                "polygon": d.polygon.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(),
            }),
            None => json!({
                "empty": true,
                "interior": [centroid.x, centroid.y],
                "center": null,
                "polygon": [],
            }),
        },
    )
}
