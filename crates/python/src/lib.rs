//! The Python package `wrenchwalk`: the contact wrench cone and its certified distance and
//! ray queries (one wrench or a whole `(n, 6)` array per call, looping in Rust with the GIL
//! released), static CoM domains, URDF kinematics, and the walking-pattern generator with its
//! auditor and physics replay, all thin over the Rust crates: each answer is the one the
//! command line gives for the same input, to the bit.
//!
//! Built by maturin (`pip install ./crates/python`); its tests are `tests/*.py` (pytest).
//!
//! ```python
//! import numpy as np
//! import wrenchwalk
//!
//! corners = np.array([[0.1, 0.05, 0], [-0.1, 0.05, 0], [-0.1, -0.05, 0], [0.1, -0.05, 0]])
//! contacts = wrenchwalk.Contacts(corners, np.tile([0, 0, 1.0], (4, 1)), friction=0.5)
//! cone = wrenchwalk.WrenchCone(contacts)
//! assert cone.contains([0, 0, 735.75, 0, 0, 0])
//! ```

mod cone;
mod domain;
mod errors;
mod json;
mod robot;
mod scenario;
mod walk;

use pyo3::prelude::*;

/// The extension module, `wrenchwalk._native`; `wrenchwalk/__init__.py` re-exports it.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<cone::Contacts>()?;
    m.add_class::<cone::WrenchCone>()?;
    m.add_class::<robot::Robot>()?;
    m.add_class::<walk::Pattern>()?;
    m.add_function(wrap_pyfunction!(domain::static_domain, m)?)?;
    m.add_function(wrap_pyfunction!(robot::pose_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(walk::walk, m)?)?;
    m.add_function(wrap_pyfunction!(walk::walk_many, m)?)?;
    m.add_function(wrap_pyfunction!(walk::check, m)?)?;
    m.add_function(wrap_pyfunction!(walk::replay, m)?)?;
    m.add(
        "BUILT_IN",
        wrenchwalk_io::BUILT_IN
            .iter()
            .map(|(name, _)| *name)
            .collect::<Vec<_>>(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
