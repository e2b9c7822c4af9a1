//! `wrenchwalk cone nearest` and `wrenchwalk cone ray`.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};
use wrenchwalk_cone::{ConeError, Contact, FrictionModel, Wrench, WrenchCone};
use wrenchwalk_distance::{
    AutoProjector, ClarabelProjector, ConeProjector, RayInterval, ZhengChew, ray_interval,
};

use crate::error::CliError;

/// Which projector answers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SolverChoice {
    /// Native, falling back to Clarabel (the default).
    #[default]
    Auto,
    /// The native Zheng–Chew solver only.
    Native,
    /// Clarabel only.
    Clarabel,
}

impl SolverChoice {
    fn projector(self) -> Box<dyn ConeProjector> {
        match self {
            SolverChoice::Auto => Box::new(AutoProjector::default()),
            SolverChoice::Native => Box::new(ZhengChew::default()),
            SolverChoice::Clarabel => Box::new(ClarabelProjector::default()),
        }
    }
}

/// One contact as JSON.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactIn {
    /// `[x, y, z]`, metres, world frame.
    pub position: [f64; 3],
    /// `[x, y, z]`, inward normal (normalised on input).
    pub normal: [f64; 3],
    /// Coulomb coefficient μ > 0.
    pub friction: f64,
}

/// Input of `cone nearest`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConeQuery {
    /// The contacts.
    pub contacts: Vec<ContactIn>,
    /// The wrench `[fx, fy, fz, mx, my, mz]`, moment about `reference`.
    pub point: [f64; 6],
    /// The solver (default `auto`).
    #[serde(default)]
    pub solver: SolverChoice,
    /// The point moments are taken about (default: the world origin).
    #[serde(default)]
    pub reference: Option<[f64; 3]>,
}

/// Input of `cone ray`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RayQuery {
    /// The contacts.
    pub contacts: Vec<ContactIn>,
    /// The ray's origin `w0` (moment about `reference`).
    pub origin: [f64; 6],
    /// The ray's direction `ū` (moment about `reference`).
    pub direction: [f64; 6],
    /// The solver (default `auto`).
    #[serde(default)]
    pub solver: SolverChoice,
    /// The point moments are taken about (default: the world origin).
    #[serde(default)]
    pub reference: Option<[f64; 3]>,
}

fn invalid(source: &str, field: String, message: &str) -> CliError {
    CliError::Invalid {
        file: source.to_string(),
        field,
        message: message.to_string(),
    }
}

fn refused(source: &str, field: String, e: ConeError) -> CliError {
    CliError::Cone {
        file: source.to_string(),
        field,
        source: e,
    }
}

/// Builds the contacts, naming the field of the first invalid one.
pub(crate) fn build_contacts(
    contacts: &[ContactIn],
    source: &str,
) -> Result<Vec<Contact>, CliError> {
    if contacts.is_empty() {
        return Err(refused(source, "contacts".into(), ConeError::NoContacts));
    }
    contacts
        .iter()
        .enumerate()
        .map(|(i, c)| {
            Contact::new(
                Vector3::from(c.position),
                Vector3::from(c.normal),
                c.friction,
            )
            .map_err(|e| {
                let field = match e {
                    ConeError::NonFinite {
                        what: "contact position",
                    } => "position",
                    ConeError::InvalidFriction { .. } => "friction",
                    _ => "normal",
                };
                refused(source, format!("contacts[{i}].{field}"), e)
            })
        })
        .collect()
}

/// The cone about the world origin or the requested reference; inputs are wrenches about that
/// reference, so the cone uses it directly. Internally the cone's own reference is the
/// requested one, which keeps results in the caller's frame.
fn cone_of(
    contacts: &[ContactIn],
    reference: Option<[f64; 3]>,
    source: &str,
) -> Result<WrenchCone, CliError> {
    let contacts = build_contacts(contacts, source)?;
    let reference = Vector3::from(reference.unwrap_or([0.0; 3]));
    WrenchCone::new(&contacts, reference, FrictionModel::Exact)
        .map_err(|e| refused(source, "reference".into(), e))
}

fn finite(values: &[f64], source: &str, field: &str) -> Result<(), CliError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(invalid(source, field.into(), "must be finite numbers"))
    }
}

/// Runs `cone nearest`: the nearest point of the contacts' wrench cone to `point`.
pub fn nearest(query: &ConeQuery, source: &str) -> Result<Value, CliError> {
    let cone = cone_of(&query.contacts, query.reference, source)?;
    finite(&query.point, source, "point")?;
    let point = Wrench::from(query.point);
    let projector = query.solver.projector();
    let p = projector.project(&cone, &point)?;
    Ok(json!({
        "nearest": p.nearest.as_slice(),
        "distance": p.distance,
        "inside": p.is_inside(&point),
        "forces": p.forces.iter().map(|f| [f.x, f.y, f.z]).collect::<Vec<_>>(),
        "iterations": p.iterations,
        "solver": p.solver.name(),
    }))
}

/// Runs `cone ray`: the interval of λ ≥ 0 with `origin + λ direction` in the cone.
pub fn ray(query: &RayQuery, source: &str) -> Result<Value, CliError> {
    let cone = cone_of(&query.contacts, query.reference, source)?;
    finite(&query.origin, source, "origin")?;
    finite(&query.direction, source, "direction")?;
    let direction = Wrench::from(query.direction);
    if direction.norm() == 0.0 {
        return Err(invalid(source, "direction".into(), "must be non-zero"));
    }
    let projector = query.solver.projector();
    let interval = ray_interval(
        projector.as_ref(),
        &cone,
        &Wrench::from(query.origin),
        &direction,
    )?;
    Ok(match interval {
        RayInterval::Empty { separator } => json!({
            "lambda_min": null, "lambda_max": null, "empty": true,
            "separator": separator.as_slice(),
        }),
        RayInterval::Bounded { min, max } => {
            json!({"lambda_min": min, "lambda_max": max, "empty": false})
        }
        RayInterval::Unbounded { min } => {
            json!({"lambda_min": min, "lambda_max": null, "empty": false})
        }
    })
}
