//! `Contacts` and `WrenchCone`: a contact set and its contact wrench cone, asked for the
//! nearest wrench, membership and ray intervals, one wrench at a time or a whole `(n, 6)`
//! array in one call (the loop in Rust, the GIL released).

use numpy::ndarray::{Array1, Array2, ArrayView2, Axis};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLike1, PyArrayLike2, PyArrayLikeDyn};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wrenchwalk_cone::FrictionModel;
use wrenchwalk_distance::RayInterval;
use wrenchwalk_io::query::{ContactIn, Nearest, PreparedCone, SolverChoice};

use crate::errors::{invalid, io};

/// The name queries give in error messages (where the command line gives the input file).
pub(crate) const SOURCE: &str = "wrenchwalk";

/// Contact points with their inward normals and Coulomb friction coefficients.
#[pyclass(frozen, module = "wrenchwalk")]
pub(crate) struct Contacts {
    pub(crate) contacts: Vec<ContactIn>,
    pub(crate) reference: Option<[f64; 3]>,
}

/// The rows of an `(m, 3)` array, or a `ValueError` naming `what`.
fn rows3(what: &str, a: ArrayView2<'_, f64>) -> PyResult<Vec<[f64; 3]>> {
    if a.ncols() != 3 {
        return Err(invalid(format!(
            "{what}: must have shape (m, 3), got {:?}",
            a.shape()
        )));
    }
    Ok(a.rows().into_iter().map(|r| [r[0], r[1], r[2]]).collect())
}

#[pymethods]
impl Contacts {
    /// `positions` and `normals` of shape `(m, 3)` (metres, world frame; normals point into
    /// the robot and are normalised), `friction` one μ for all or one per contact; `reference`
    /// the point wrench moments are taken about (default the world origin, as on the command
    /// line).
    #[new]
    #[pyo3(signature = (positions, normals, friction, reference = None))]
    fn new(
        positions: PyArrayLike2<'_, f64, AllowTypeChange>,
        normals: PyArrayLike2<'_, f64, AllowTypeChange>,
        friction: &Bound<'_, PyAny>,
        reference: Option<[f64; 3]>,
    ) -> PyResult<Self> {
        let positions = rows3("positions", positions.as_array())?;
        let normals = rows3("normals", normals.as_array())?;
        if positions.len() != normals.len() {
            return Err(invalid(format!(
                "normals: {} rows for {} positions",
                normals.len(),
                positions.len()
            )));
        }
        let mu: Vec<f64> = if let Ok(mu) = friction.extract::<f64>() {
            vec![mu; positions.len()]
        } else {
            let mu: PyArrayLike1<'_, f64, AllowTypeChange> = friction.extract().map_err(|_| {
                invalid("friction: must be a number or an array of one per contact".into())
            })?;
            let mu = mu.as_array().to_vec();
            if mu.len() != positions.len() {
                return Err(invalid(format!(
                    "friction: {} values for {} contacts",
                    mu.len(),
                    positions.len()
                )));
            }
            mu
        };
        let contacts = positions
            .into_iter()
            .zip(normals)
            .zip(mu)
            .map(|((position, normal), friction)| ContactIn {
                position,
                normal,
                friction,
            })
            .collect();
        Ok(Self {
            contacts,
            reference,
        })
    }

    /// The contact positions, `(m, 3)`.
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        table(self.contacts.iter().map(|c| c.position.to_vec()), 3).into_pyarray(py)
    }

    /// The contact normals as given, `(m, 3)`.
    #[getter]
    fn normals<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray2<f64>> {
        table(self.contacts.iter().map(|c| c.normal.to_vec()), 3).into_pyarray(py)
    }

    /// The friction coefficients, `(m,)`.
    #[getter]
    fn friction<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        Array1::from_iter(self.contacts.iter().map(|c| c.friction)).into_pyarray(py)
    }

    /// The point moments are taken about.
    #[getter]
    fn reference(&self) -> [f64; 3] {
        self.reference.unwrap_or([0.0; 3])
    }

    fn __len__(&self) -> usize {
        self.contacts.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Contacts({} contacts, reference {:?})",
            self.contacts.len(),
            self.reference()
        )
    }
}

/// Rows of equal length as a 2-D array.
fn table(rows: impl Iterator<Item = Vec<f64>>, width: usize) -> Array2<f64> {
    let flat: Vec<f64> = rows.flatten().collect();
    Array2::from_shape_vec((flat.len() / width, width), flat)
        .expect("every row has `width` numbers")
}

/// The solver a Python caller names: `"auto"`, `"native"` or `"clarabel"`.
pub(crate) fn solver_named(name: &str) -> PyResult<SolverChoice> {
    match name {
        "auto" => Ok(SolverChoice::Auto),
        "native" => Ok(SolverChoice::Native),
        "clarabel" => Ok(SolverChoice::Clarabel),
        other => Err(invalid(format!(
            "solver: must be one of \"auto\", \"native\", \"clarabel\", got {other:?}"
        ))),
    }
}

/// The contact wrench cone of a set of contacts (exact friction cones by default).
#[pyclass(frozen, module = "wrenchwalk")]
pub(crate) struct WrenchCone {
    cone: PreparedCone,
    model: FrictionModel,
}

/// `answer` of each wrench of a batch, the GIL released meanwhile; the first error raised.
fn each<T: Send>(
    py: Python<'_>,
    ps: &[[f64; 6]],
    answer: impl Fn(&[f64; 6]) -> Result<T, wrenchwalk_io::IoError> + Sync,
) -> PyResult<Vec<T>> {
    py.detach(|| ps.iter().map(&answer).collect::<Result<Vec<_>, _>>())
        .map_err(io)
}

/// One wrench or a batch of them: a `(6,)` array is one, `(n, 6)` is `n`.
enum Wrenches {
    One([f64; 6]),
    Many(Vec<[f64; 6]>),
}

fn wrenches(what: &str, w: &PyArrayLikeDyn<'_, f64, AllowTypeChange>) -> PyResult<Wrenches> {
    let a = w.as_array();
    match a.shape() {
        [6] => Ok(Wrenches::One(std::array::from_fn(|i| a[[i]]))),
        [_, 6] => Ok(Wrenches::Many(
            a.axis_iter(Axis(0))
                .map(|r| std::array::from_fn(|i| r[[i]]))
                .collect(),
        )),
        shape => Err(invalid(format!(
            "{what}: must have shape (6,) or (n, 6), got {shape:?}"
        ))),
    }
}

/// `nearest`'s answer as a dict.
fn nearest_dict<'py>(py: Python<'py>, n: &Nearest) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(
        "nearest",
        Array1::from_iter(n.nearest.iter().copied()).into_pyarray(py),
    )?;
    d.set_item("distance", n.distance)?;
    d.set_item("inside", n.inside)?;
    d.set_item(
        "forces",
        table(n.forces.iter().map(|f| f.as_slice().to_vec()), 3).into_pyarray(py),
    )?;
    d.set_item("iterations", n.iterations)?;
    d.set_item("solver", n.solver)?;
    Ok(d)
}

/// `(λmin, λmax or inf)`, or `None` for a ray that misses the cone.
fn interval(r: &RayInterval) -> Option<(f64, f64)> {
    match *r {
        RayInterval::Empty { .. } => None,
        RayInterval::Bounded { min, max } => Some((min, max)),
        RayInterval::Unbounded { min } => Some((min, f64::INFINITY)),
    }
}

#[pymethods]
impl WrenchCone {
    /// The cone of `contacts`: `model` is `"exact"` (the exact friction cones, the default) or
    /// a number of pyramid edges (an inscribed pyramid, for comparison with tools that
    /// linearise); `solver` is `"auto"` (native, falling back to Clarabel), `"native"` or
    /// `"clarabel"`.
    #[new]
    #[pyo3(signature = (contacts, model = None, solver = "auto"))]
    fn new(contacts: &Contacts, model: Option<&Bound<'_, PyAny>>, solver: &str) -> PyResult<Self> {
        let model = match model {
            None => FrictionModel::Exact,
            Some(m) if m.extract::<String>().is_ok_and(|s| s == "exact") => FrictionModel::Exact,
            Some(m) => match m.extract::<usize>() {
                Ok(edges) => FrictionModel::inscribed(edges),
                Err(_) => {
                    return Err(invalid(format!(
                        "model: must be \"exact\" or a number of pyramid edges, got {m}"
                    )));
                }
            },
        };
        let solver = solver_named(solver)?;
        let cone = PreparedCone::new(
            &contacts.contacts,
            contacts.reference,
            solver,
            model,
            SOURCE,
        )
        .map_err(io)?;
        Ok(Self { cone, model })
    }

    /// The nearest wrench of the cone to `w` (`(6,)`, `[f; m]`, moment about the contacts'
    /// reference): a dict with `distance`, `nearest` `(6,)`, `forces` `(m, 3)` (one per
    /// contact, in its friction cone, making `nearest`), `inside`, `iterations` and `solver`.
    /// For `w` of shape `(n, 6)`: the same keys, each an array over the `n` wrenches.
    fn nearest<'py>(
        &self,
        py: Python<'py>,
        w: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyDict>> {
        match wrenches("w", &w)? {
            Wrenches::One(p) => nearest_dict(py, &self.cone.nearest(&p).map_err(io)?),
            Wrenches::Many(ps) => {
                let answers = each(py, &ps, |p| self.cone.nearest(p))?;
                let m = self.cone.cone().contacts().len();
                let d = PyDict::new(py);
                let n = answers.len();
                let nearest = table(answers.iter().map(|a| a.nearest.as_slice().to_vec()), 6);
                let forces: Vec<f64> = answers
                    .iter()
                    .flat_map(|a| a.forces.iter().flat_map(|f| f.iter().copied()))
                    .collect();
                let forces = numpy::ndarray::Array3::from_shape_vec((n, m, 3), forces)
                    .expect("m forces of 3 per answer");
                d.set_item("nearest", nearest.into_pyarray(py))?;
                d.set_item(
                    "distance",
                    Array1::from_iter(answers.iter().map(|a| a.distance)).into_pyarray(py),
                )?;
                d.set_item(
                    "inside",
                    Array1::from_iter(answers.iter().map(|a| a.inside)).into_pyarray(py),
                )?;
                d.set_item("forces", forces.into_pyarray(py))?;
                d.set_item(
                    "iterations",
                    Array1::from_iter(answers.iter().map(|a| a.iterations as u64)).into_pyarray(py),
                )?;
                d.set_item(
                    "solver",
                    answers.iter().map(|a| a.solver).collect::<Vec<_>>(),
                )?;
                Ok(d)
            }
        }
    }

    /// Whether `w` is in the cone: a bool for `(6,)`, a bool array for `(n, 6)`.
    fn contains<'py>(
        &self,
        py: Python<'py>,
        w: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    ) -> PyResult<Py<PyAny>> {
        match wrenches("w", &w)? {
            Wrenches::One(p) => Ok(self
                .cone
                .contains(&p)
                .map_err(io)?
                .into_pyobject(py)?
                .to_owned()
                .into_any()
                .unbind()),
            Wrenches::Many(ps) => {
                let inside = each(py, &ps, |p| self.cone.contains(p))?;
                Ok(Array1::from(inside).into_pyarray(py).into_any().unbind())
            }
        }
    }

    /// The interval of λ ≥ 0 with `origin + λ direction` in the cone: `(λmin, λmax)` (`λmax`
    /// is `inf` when the direction itself is in the cone), or `None` when the ray misses it.
    /// With `origin` of shape `(n, 6)` (and `direction` `(6,)` or `(n, 6)`): an `(n, 2)` array,
    /// NaN rows for the rays that miss.
    fn ray<'py>(
        &self,
        py: Python<'py>,
        origin: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
        direction: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
    ) -> PyResult<Py<PyAny>> {
        match (
            wrenches("origin", &origin)?,
            wrenches("direction", &direction)?,
        ) {
            (Wrenches::One(o), Wrenches::One(u)) => {
                let r = self.cone.ray(&o, &u).map_err(io)?;
                Ok(interval(&r).into_pyobject(py)?.into_any().unbind())
            }
            (origins, directions) => {
                let (origins, directions) = match (origins, directions) {
                    (Wrenches::Many(o), Wrenches::Many(u)) if o.len() == u.len() => (o, u),
                    (Wrenches::Many(o), Wrenches::One(u)) => {
                        let n = o.len();
                        (o, vec![u; n])
                    }
                    (Wrenches::One(o), Wrenches::Many(u)) => {
                        let n = u.len();
                        (vec![o; n], u)
                    }
                    _ => {
                        return Err(invalid(
                            "direction: must have the origin's number of rows, or shape (6,)"
                                .into(),
                        ));
                    }
                };
                let rows = py
                    .detach(|| {
                        origins
                            .iter()
                            .zip(&directions)
                            .map(|(o, u)| self.cone.ray(o, u).map(|r| interval(&r)))
                            .collect::<Result<Vec<_>, _>>()
                    })
                    .map_err(io)?;
                let out = table(
                    rows.iter().map(|r| {
                        let (a, b) = r.unwrap_or((f64::NAN, f64::NAN));
                        vec![a, b]
                    }),
                    2,
                );
                Ok(out.into_pyarray(py).into_any().unbind())
            }
        }
    }

    /// Number of contacts.
    fn __len__(&self) -> usize {
        self.cone.cone().contacts().len()
    }

    fn __repr__(&self) -> String {
        let model = match self.model.edges() {
            None => "exact".to_string(),
            Some(k) => format!("{k}-edge pyramid"),
        };
        format!(
            "WrenchCone({} contacts, {model} friction)",
            self.cone.cone().contacts().len()
        )
    }
}
