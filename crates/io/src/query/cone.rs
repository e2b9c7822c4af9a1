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
use crate::error::IoError;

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

    fn projector(self) -> Box<dyn ConeProjector + Send + Sync> {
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

fn invalid(source: &str, field: String, message: &str) -> IoError {
    IoError::Invalid {
        file: source.to_string(),
        field,
        message: message.to_string(),
    }
}

fn refused(source: &str, field: String, e: ConeError) -> IoError {
    IoError::Cone {
        file: source.to_string(),
        field,
        source: e,
    }
}

/// Builds the contacts, naming the field of the first invalid one.
pub(crate) fn build_contacts(
    contacts: &[ContactIn],
    source: &str,
) -> Result<Vec<Contact>, IoError> {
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

/// A wrench of the query: finite, within [`ConeQuery::MAX_COMPONENT`].
fn wrench_field(values: &[f64; 6], source: &str, field: &str) -> Result<Wrench, IoError> {
    within(
        values,
        ConeQuery::MAX_COMPONENT,
        source,
        field,
        "ConeQuery::MAX_COMPONENT, N and N·m",
    )?;
    Ok(Wrench::from(*values))
}

/// The contacts, reference and solver of a cone query, validated once: what `cone nearest`
/// and `cone ray` answer from, for a caller that asks many questions of one cone (the Python
/// package's batched queries answer each point exactly as `cone nearest` answers one).
pub struct PreparedCone {
    cone: WrenchCone,
    projector: Box<dyn ConeProjector + Send + Sync>,
    /// The query's name in error messages (its file, or the caller's label).
    source: String,
}

/// The answer of `cone nearest`, every number finite.
#[derive(Debug, Clone, PartialEq)]
pub struct Nearest {
    /// The nearest wrench of the cone, moment about the query's reference.
    pub nearest: Wrench,
    /// Distance from the point to it.
    pub distance: f64,
    /// Whether the point is in the cone (decided about the contacts' centroid).
    pub inside: bool,
    /// One force per contact, in its friction cone, making `nearest`.
    pub forces: Vec<Vector3<f64>>,
    /// The answering solver's iterations.
    pub iterations: usize,
    /// `"native"` or `"clarabel"`.
    pub solver: &'static str,
}

impl Nearest {
    /// The answer as `cone nearest` prints it.
    pub fn to_json(&self) -> Value {
        json!({
            "nearest": self.nearest.as_slice(),
            "distance": self.distance,
            "inside": self.inside,
            "forces": self.forces.iter().map(|f| f.as_slice().to_vec()).collect::<Vec<_>>(),
            "iterations": self.iterations,
            "solver": self.solver,
        })
    }
}

impl PreparedCone {
    /// The cone of `contacts` about `reference` (default: the world origin) with each contact's
    /// friction as `model` (the command line's queries: [`FrictionModel::Exact`]), answered by
    /// `solver`; errors name the field of the first invalid contact, as `cone nearest` does.
    /// Internally the cone's own reference is the requested one, which keeps results in the
    /// caller's frame (the distance crate decides membership and rays about the contacts'
    /// centroid, whatever the reference).
    pub fn new(
        contacts: &[ContactIn],
        reference: Option<[f64; 3]>,
        solver: SolverChoice,
        model: FrictionModel,
        source: &str,
    ) -> Result<Self, IoError> {
        let contacts = build_contacts(contacts, source)?;
        let reference = reference.unwrap_or([0.0; 3]);
        within(
            &reference,
            ContactIn::MAX_COORDINATE,
            source,
            "reference",
            "ContactIn::MAX_COORDINATE, metres",
        )?;
        model
            .validate()
            .map_err(|e| refused(source, "model".into(), e))?;
        let cone = WrenchCone::new(&contacts, Vector3::from(reference), model)
            .map_err(|e| refused(source, "reference".into(), e))?;
        Ok(Self {
            cone,
            projector: solver.projector(),
            source: source.to_string(),
        })
    }

    /// The cone.
    pub fn cone(&self) -> &WrenchCone {
        &self.cone
    }

    /// The nearest point of the cone to `point` (`cone nearest`), with whether `point` is in it.
    pub fn nearest(&self, point: &[f64; 6]) -> Result<Nearest, IoError> {
        let source = self.source.as_str();
        let cone = &self.cone;
        let point = wrench_field(point, source, "point")?;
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
                     (ConeQuery::MAX_LEVER): the distance is measured about the reference \
                     (default the world origin); give one near the contacts",
                    (c.position() - cone.reference()).norm(),
                    ConeQuery::MAX_LEVER
                ),
            ));
        }
        let p = self.projector.project(cone, &point)?;
        // Membership does not depend on the reference; the distance crate decides it about the
        // contacts' centroid, where its tolerance means the same for forces and moments.
        let inside = self.projector.contains(cone, &point)?;
        let out = Answer { source };
        out.finite("nearest", p.nearest.iter().copied())?;
        out.finite("distance", [p.distance])?;
        out.finite("forces", p.forces.iter().flat_map(|f| f.iter().copied()))?;
        Ok(Nearest {
            nearest: p.nearest,
            distance: p.distance,
            inside,
            forces: p.forces,
            iterations: p.iterations,
            solver: p.solver.name(),
        })
    }

    /// Whether `point` is in the cone (the `inside` of [`PreparedCone::nearest`], without the
    /// projection).
    pub fn contains(&self, point: &[f64; 6]) -> Result<bool, IoError> {
        let point = wrench_field(point, &self.source, "point")?;
        Ok(self.projector.contains(&self.cone, &point)?)
    }

    /// The interval of λ ≥ 0 with `origin + λ direction` in the cone (`cone ray`); its bounds
    /// and separator are finite.
    pub fn ray(&self, origin: &[f64; 6], direction: &[f64; 6]) -> Result<RayInterval, IoError> {
        let source = self.source.as_str();
        let origin = wrench_field(origin, source, "origin")?;
        let direction = wrench_field(direction, source, "direction")?;
        if direction.amax() == 0.0 {
            return Err(invalid(source, "direction".into(), "must be non-zero"));
        }
        if direction.amax() < ConeQuery::MIN_DIRECTION {
            return Err(invalid(
                source,
                "direction".into(),
                &format!(
                    "its largest component must be at least {:e} (ConeQuery::MIN_DIRECTION): \
                     λ is in units of the direction",
                    ConeQuery::MIN_DIRECTION
                ),
            ));
        }
        let interval = ray_interval(self.projector.as_ref(), &self.cone, &origin, &direction)?;
        let out = Answer { source };
        match &interval {
            RayInterval::Empty { separator } => {
                out.finite("separator", separator.iter().copied())?
            }
            RayInterval::Bounded { min, max } => {
                out.finite("lambda_min", [*min])?;
                out.finite("lambda_max", [*max])?;
            }
            RayInterval::Unbounded { min } => out.finite("lambda_min", [*min])?,
        }
        Ok(interval)
    }
}

/// A ray interval as `cone ray` prints it.
pub fn ray_json(interval: &RayInterval) -> Value {
    match interval {
        RayInterval::Empty { separator } => json!({
            "lambda_min": null, "lambda_max": null, "empty": true,
            "separator": separator.as_slice(),
        }),
        RayInterval::Bounded { min, max } => json!({
            "lambda_min": min,
            "lambda_max": max,
            "empty": false,
        }),
        RayInterval::Unbounded { min } => json!({
            "lambda_min": min,
            "lambda_max": null,
            "empty": false,
        }),
    }
}

/// The cone of a command-line query: exact friction cones.
fn exact(
    contacts: &[ContactIn],
    reference: Option<[f64; 3]>,
    solver: SolverChoice,
    source: &str,
) -> Result<PreparedCone, IoError> {
    PreparedCone::new(contacts, reference, solver, FrictionModel::Exact, source)
}

/// Runs `cone nearest`: the nearest point of the contacts' wrench cone to `point`.
pub fn nearest(query: &ConeQuery, source: &str) -> Result<Value, IoError> {
    let cone = exact(&query.contacts, query.reference, query.solver, source)?;
    Ok(cone.nearest(&query.point)?.to_json())
}

/// Runs `cone ray`: the interval of λ ≥ 0 with `origin + λ direction` in the cone.
pub fn ray(query: &RayQuery, source: &str) -> Result<Value, IoError> {
    let cone = exact(&query.contacts, query.reference, query.solver, source)?;
    Ok(ray_json(&cone.ray(&query.origin, &query.direction)?))
}
