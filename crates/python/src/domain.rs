//! `static_domain`: the statically stable CoM region over a set of contacts (paper §5), as
//! `wrenchwalk domain` computes it.

use pyo3::prelude::*;
use wrenchwalk_io::query::{DomainQuery, domain};

use crate::cone::Contacts;
use crate::errors::io;
use crate::json::to_python;

/// The statically stable CoM region of a robot of `mass` kg standing on `contacts`, sampled
/// along `directions` rays: a dict with `empty`, `polygon` `(k, 2)`, `center`, `interior`,
/// `clipped` and `clip_radius`, as `wrenchwalk domain` answers.
#[pyfunction]
#[pyo3(signature = (contacts, mass = 75.0, directions = 64))]
pub(crate) fn static_domain<'py>(
    py: Python<'py>,
    contacts: &Contacts,
    mass: f64,
    directions: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let query = DomainQuery {
        contacts: contacts.contacts.clone(),
        mass,
        directions,
    };
    let answer = py
        .detach(|| domain(&query, crate::cone::SOURCE))
        .map_err(io)?;
    let d = to_python(py, &answer)?;
    let numpy = py.import("numpy")?;
    for key in ["polygon", "center", "interior"] {
        let v = d.get_item(key)?;
        if !v.is_none() {
            let mut a = numpy.call_method1("asarray", (v, "float64"))?;
            if key == "polygon" {
                // (k, 2) also when k is 0.
                a = a.call_method1("reshape", (-1, 2))?;
            }
            d.set_item(key, a)?;
        }
    }
    Ok(d)
}
