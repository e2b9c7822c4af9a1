//! `wrenchwalk domain`: the statically stable CoM region over a set of contacts (paper §5).

use nalgebra::Vector2;
use serde::Deserialize;
use serde_json::{Value, json};
use wrenchwalk_cone::Contact;
use wrenchwalk_distance::AutoProjector;
use wrenchwalk_pattern::{UNBOUNDED_RADIUS, static_domain};

use super::bounds::within;
use super::cone::{ContactIn, build_contacts};
use super::output::Answer;
use crate::error::IoError;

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

/// Runs `domain`: `{"empty", "interior", "center", "polygon", "clipped", "clip_radius"}`.
///
/// The domain is computed for the contacts moved so that their centroid is at the origin and
/// moved back: its area centroid (`center`) sums products of coordinates, which 1e6 m from the
/// origin lost 700 m to round-off.
pub fn domain(query: &DomainQuery, source: &str) -> Result<Value, IoError> {
    let contacts = build_contacts(&query.contacts, source)?;
    within(
        &[query.mass],
        DomainQuery::MAX_MASS,
        source,
        "mass",
        "DomainQuery::MAX_MASS, kg",
    )?;
    if !(query.mass > 0.0) {
        return Err(IoError::Invalid {
            file: source.into(),
            field: "mass".into(),
            message: format!("must be positive, got {}", query.mass),
        });
    }
    let range = DomainQuery::MIN_DIRECTIONS..=DomainQuery::MAX_DIRECTIONS;
    if !range.contains(&query.directions) {
        return Err(IoError::Invalid {
            file: source.into(),
            field: "directions".into(),
            message: format!(
                "must be between {} and {} (DomainQuery::MAX_DIRECTIONS), got {}",
                range.start(),
                range.end(),
                query.directions
            ),
        });
    }
    let centroid = wrenchwalk_cone::centroid(&contacts);
    let local = contacts
        .iter()
        .map(|c| Contact::new(c.position() - centroid, c.normal(), c.friction()))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| IoError::Cone {
            file: source.into(),
            field: "contacts".into(),
            source: e,
        })?;
    let back = |p: &Vector2<f64>| [p.x + centroid.x, p.y + centroid.y];
    let out = Answer { source };
    let answer = static_domain(
        &AutoProjector::default(),
        &local,
        query.mass,
        query.directions,
    )?;
    let at_centroid = Vector2::zeros();
    Ok(match answer {
        Some(d) => json!({
            "empty": false,
            "interior": out.numbers("interior", back(&d.interior))?,
            "center": out.numbers("center", back(&d.center))?,
            "polygon": d
                .polygon
                .iter()
                .map(|p| out.numbers("polygon", back(p)))
                .collect::<Result<Vec<_>, _>>()?,
            "clipped": d.clipped,
            "clip_radius": UNBOUNDED_RADIUS,
        }),
        None => json!({
            "empty": true,
            "interior": out.numbers("interior", back(&at_centroid))?,
            "center": null,
            "polygon": [],
            "clipped": false,
            "clip_radius": UNBOUNDED_RADIUS,
        }),
    })
}
