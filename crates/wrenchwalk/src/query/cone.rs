//! `wrenchwalk cone nearest` and `wrenchwalk cone ray`.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};
use wrenchwalk_cone::{ConeError, Contact, FrictionModel, Wrench, WrenchCone};
use wrenchwalk_distance::{
    AutoProjector, ClarabelProjector, ConeProjector, RayInterval, ZhengChew, ray_interval,
};

use super::bounds::within;
use super::output::Answer;
use crate::error::CliError;

/// Which projector answers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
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
    /// The names a query may give, as JSON strings.
    pub const NAMES: [&'static str; 3] = ["auto", "native", "clarabel"];

    fn projector(self) -> Box<dyn ConeProjector> {
        match self {
            SolverChoice::Auto => Box::new(AutoProjector::default()),
            SolverChoice::Native => Box::new(ZhengChew::default()),
            SolverChoice::Clarabel => Box::new(ClarabelProjector::default()),
        }
    }
}

/// Accepts exactly the three names; anything else (null, a number, another string) is an
/// error that lists them, where serde_json's own says only "expected value" for null.
impl<'de> Deserialize<'de> for SolverChoice {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Names;
        impl serde::de::Visitor<'_> for Names {
            type Value = SolverChoice;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(r#"one of the solver names "auto", "native", "clarabel""#)
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<SolverChoice, E> {
                match v {
                    "auto" => Ok(SolverChoice::Auto),
                    "native" => Ok(SolverChoice::Native),
                    "clarabel" => Ok(SolverChoice::Clarabel),
                    other => Err(E::invalid_value(serde::de::Unexpected::Str(other), &self)),
                }
            }
        }
        deserializer.deserialize_any(Names)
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
    if contacts.len() > ContactIn::MAX_COUNT {
        return Err(invalid(
            source,
            "contacts".into(),
            &format!(
                "{} contacts, at most {} are accepted (ContactIn::MAX_COUNT)",
                contacts.len(),
                ContactIn::MAX_COUNT
            ),
        ));
    }
    contacts
        .iter()
        .enumerate()
        .map(|(i, c)| {
            within(
                &c.position,
                ContactIn::MAX_COORDINATE,
                source,
                &format!("contacts[{i}].position"),
                "ContactIn::MAX_COORDINATE, metres",
            )?;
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
                    ConeError::InvalidFriction { .. } | ConeError::FrictionAboveBound { .. } => {
                        "friction"
                    }
                    _ => "normal",
                };
                refused(source, format!("contacts[{i}].{field}"), e)
            })
        })
        .collect()
}

/// The cone about the world origin or the requested reference; inputs are wrenches about that
/// reference, so the cone uses it directly. Internally the cone's own reference is the
/// requested one, which keeps results in the caller's frame (the distance crate decides
/// membership and rays about the contacts' centroid, whatever the reference).
fn cone_of(
    contacts: &[ContactIn],
    reference: Option<[f64; 3]>,
    source: &str,
) -> Result<WrenchCone, CliError> {
    let contacts = build_contacts(contacts, source)?;
    let reference = reference.unwrap_or([0.0; 3]);
    within(
        &reference,
        ContactIn::MAX_COORDINATE,
        source,
        "reference",
        "ContactIn::MAX_COORDINATE, metres",
    )?;
    WrenchCone::new(&contacts, Vector3::from(reference), FrictionModel::Exact)
        .map_err(|e| refused(source, "reference".into(), e))
}

/// A wrench of the query: finite, within [`ConeQuery::MAX_COMPONENT`].
fn wrench_field(values: &[f64; 6], source: &str, field: &str) -> Result<Wrench, CliError> {
    within(
        values,
        ConeQuery::MAX_COMPONENT,
        source,
        field,
        "ConeQuery::MAX_COMPONENT, N and N·m",
    )?;
    Ok(Wrench::from(*values))
}

/// Runs `cone nearest`: the nearest point of the contacts' wrench cone to `point`.
pub fn nearest(query: &ConeQuery, source: &str) -> Result<Value, CliError> {
    let cone = cone_of(&query.contacts, query.reference, source)?;
    let point = wrench_field(&query.point, source, "point")?;
    if let Some((i, c)) = cone
        .contacts()
        .iter()
        .enumerate()
        .find(|(_, c)| !((c.position() - cone.reference()).norm() <= ConeQuery::MAX_LEVER))
    {
        return Err(invalid(
            source,
            "reference".into(),
            &format!(
                "contacts[{i}] is {:.3e} m from it, at most {:e} is accepted \
                 (ConeQuery::MAX_LEVER): the distance is measured about the reference (default \
                 the world origin); give one near the contacts",
                (c.position() - cone.reference()).norm(),
                ConeQuery::MAX_LEVER
            ),
        ));
    }
    let projector = query.solver.projector();
    let p = projector.project(&cone, &point)?;
    // Membership does not depend on the reference; the distance crate decides it about the
    // contacts' centroid, where its tolerance means the same for forces and moments.
    let inside = projector.contains(&cone, &point)?;
    let out = Answer { source };
    Ok(json!({
        "nearest": out.numbers("nearest", p.nearest.iter().copied())?,
        "distance": out.number("distance", p.distance)?,
        "inside": inside,
        "forces": p
            .forces
            .iter()
            .map(|f| out.numbers("forces", f.iter().copied()))
            .collect::<Result<Vec<_>, _>>()?,
        "iterations": p.iterations,
        "solver": p.solver.name(),
    }))
}

/// Runs `cone ray`: the interval of λ ≥ 0 with `origin + λ direction` in the cone.
pub fn ray(query: &RayQuery, source: &str) -> Result<Value, CliError> {
    let cone = cone_of(&query.contacts, query.reference, source)?;
    let origin = wrench_field(&query.origin, source, "origin")?;
    let direction = wrench_field(&query.direction, source, "direction")?;
    if direction.amax() == 0.0 {
        return Err(invalid(source, "direction".into(), "must be non-zero"));
    }
    if direction.amax() < ConeQuery::MIN_DIRECTION {
        return Err(invalid(
            source,
            "direction".into(),
            &format!(
                "its largest component must be at least {:e} (ConeQuery::MIN_DIRECTION): λ is \
                 in units of the direction",
                ConeQuery::MIN_DIRECTION
            ),
        ));
    }
    let projector = query.solver.projector();
    let interval = ray_interval(projector.as_ref(), &cone, &origin, &direction)?;
    let out = Answer { source };
    Ok(match interval {
        RayInterval::Empty { separator } => json!({
            "lambda_min": null, "lambda_max": null, "empty": true,
            "separator": out.numbers("separator", separator.iter().copied())?,
        }),
        RayInterval::Bounded { min, max } => json!({
            "lambda_min": out.number("lambda_min", min)?,
            "lambda_max": out.number("lambda_max", max)?,
            "empty": false,
        }),
        RayInterval::Unbounded { min } => json!({
            "lambda_min": out.number("lambda_min", min)?,
            "lambda_max": null,
            "empty": false,
        }),
    })
}
