//! `Robot`: a URDF's kinematic tree, its whole-body CoM, forward kinematics and leg inverse
//! kinematics, with poses as 4×4 homogeneous matrices and configurations in `dof_names` order.

use nalgebra::{DVector, Isometry3, Matrix3, Matrix4, Rotation3, Translation3, UnitQuaternion};
use numpy::ndarray::{Array2, Array3, Axis};
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLike1, PyArrayLike2, PyArrayLikeDyn,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use wrenchwalk_kinematics::{IkMethod, LegSpec, Robot as KRobot};

use crate::errors::{input, invalid};

/// A robot read from its URDF, unmodified.
#[pyclass(frozen, module = "wrenchwalk")]
pub(crate) struct Robot {
    robot: KRobot,
}

/// A 4×4 homogeneous matrix as a pose (its rotation orthonormalised), or a `ValueError`.
fn pose(what: &str, m: Option<PyArrayLike2<'_, f64, AllowTypeChange>>) -> PyResult<Isometry3<f64>> {
    let Some(m) = m else {
        return Ok(Isometry3::identity());
    };
    let a = m.as_array();
    if a.shape() != [4, 4] {
        return Err(invalid(format!(
            "{what}: must be a 4×4 homogeneous matrix, got shape {:?}",
            a.shape()
        )));
    }
    if a.iter().any(|x| !x.is_finite()) {
        return Err(invalid(format!("{what}: must be finite")));
    }
    let r = Matrix3::from_fn(|i, j| a[[i, j]]);
    let bottom = [a[[3, 0]], a[[3, 1]], a[[3, 2]], a[[3, 3]]];
    if bottom != [0.0, 0.0, 0.0, 1.0] || (r.transpose() * r - Matrix3::identity()).amax() > 1e-6 {
        return Err(invalid(format!(
            "{what}: must be a rigid transform (an orthonormal rotation, bottom row 0 0 0 1)"
        )));
    }
    Ok(Isometry3::from_parts(
        Translation3::new(a[[0, 3]], a[[1, 3]], a[[2, 3]]),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&r)),
    ))
}

/// The 4×4 homogeneous matrix of a pattern's pose columns `x y z qw qx qy qz` (a unit
/// quaternion, within the pattern file's tolerance), or a `ValueError`.
fn seven_columns(row: &[f64]) -> PyResult<Matrix4<f64>> {
    if row.iter().any(|x| !x.is_finite()) {
        return Err(invalid("pose: must be finite".to_string()));
    }
    let q = nalgebra::Quaternion::new(row[3], row[4], row[5], row[6]);
    if (q.norm() - 1.0).abs() > wrenchwalk_io::QUATERNION_TOLERANCE {
        return Err(invalid(format!(
            "pose: the quaternion (qw qx qy qz) must have unit norm (within {:e}), got {}",
            wrenchwalk_io::QUATERNION_TOLERANCE,
            q.norm()
        )));
    }
    let pose = Isometry3::from_parts(
        Translation3::new(row[0], row[1], row[2]),
        UnitQuaternion::new_normalize(q),
    );
    Ok(pose.to_homogeneous())
}

/// The 4×4 matrix of a pose given as a pattern's seven columns `x y z qw qx qy qz` (the
/// `pelvis`, `left_sole` and `right_sole` of a `Pattern`): `(4, 4)` for `(7,)`, `(n, 4, 4)`
/// for `(n, 7)`. `Robot` takes and gives poses as such matrices.
#[pyfunction]
pub(crate) fn pose_matrix<'py>(
    py: Python<'py>,
    pose: PyArrayLikeDyn<'py, f64, AllowTypeChange>,
) -> PyResult<Py<PyAny>> {
    let a = pose.as_array();
    match a.shape() {
        [7] => {
            let row: Vec<f64> = a.iter().copied().collect();
            let m = seven_columns(&row)?;
            Ok(Array2::from_shape_fn((4, 4), |(i, j)| m[(i, j)])
                .into_pyarray(py)
                .into_any()
                .unbind())
        }
        [n, 7] => {
            let mut out = Array3::zeros((*n, 4, 4));
            for (k, row) in a.axis_iter(Axis(0)).enumerate() {
                let row: Vec<f64> = row.iter().copied().collect();
                let m = seven_columns(&row)?;
                for i in 0..4 {
                    for j in 0..4 {
                        out[[k, i, j]] = m[(i, j)];
                    }
                }
            }
            Ok(out.into_pyarray(py).into_any().unbind())
        }
        shape => Err(invalid(format!(
            "pose: must have shape (7,) or (n, 7) (x y z qw qx qy qz), got {shape:?}"
        ))),
    }
}

/// A pose as a 4×4 homogeneous matrix.
fn matrix<'py>(py: Python<'py>, p: &Isometry3<f64>) -> Bound<'py, PyArray2<f64>> {
    let m: Matrix4<f64> = p.to_homogeneous();
    Array2::from_shape_fn((4, 4), |(i, j)| m[(i, j)]).into_pyarray(py)
}

impl Robot {
    /// A configuration: an array of one angle per degree of freedom, in `dof_names` order.
    fn configuration(&self, q: PyArrayLike1<'_, f64, AllowTypeChange>) -> PyResult<DVector<f64>> {
        let q = DVector::from_iterator(q.as_array().len(), q.as_array().iter().copied());
        self.robot
            .check_vector("configuration", &q)
            .map_err(input)?;
        Ok(q)
    }
}

#[pymethods]
impl Robot {
    /// Reads the URDF at `path` (meshes are not loaded; a warning about the file is kept in
    /// `warnings`).
    #[staticmethod]
    fn from_urdf(path: std::path::PathBuf) -> PyResult<Self> {
        let robot = KRobot::from_urdf_file(path).map_err(input)?;
        Ok(Self { robot })
    }

    /// The robot's name in its URDF.
    #[getter]
    fn name(&self) -> &str {
        self.robot.name()
    }

    /// The movable joints, in the order of a configuration's entries.
    #[getter]
    fn dof_names(&self) -> Vec<String> {
        self.robot.dof_names().map(str::to_string).collect()
    }

    /// Every link's name, the root first.
    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.robot.links().iter().map(|l| l.name.clone()).collect()
    }

    /// Total mass, kg.
    #[getter]
    fn mass(&self) -> f64 {
        self.robot.total_mass()
    }

    /// What the URDF reader noticed and worked around, one line each.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.robot
            .warnings()
            .iter()
            .map(|w| w.to_string())
            .collect()
    }

    /// The zero configuration (every joint at 0), `(dof,)`.
    fn zero_configuration<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.robot
            .zero_configuration()
            .as_slice()
            .to_vec()
            .into_pyarray(py)
    }

    /// The whole-body centre of mass, `(3,)`, at configuration `q` with the root link at
    /// `root_pose` (a 4×4 matrix, default the identity).
    #[pyo3(signature = (q, root_pose = None))]
    fn com<'py>(
        &self,
        py: Python<'py>,
        q: PyArrayLike1<'py, f64, AllowTypeChange>,
        root_pose: Option<PyArrayLike2<'py, f64, AllowTypeChange>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let q = self.configuration(q)?;
        let root = pose("root_pose", root_pose)?;
        let c = self.robot.center_of_mass(&root, &q).map_err(input)?;
        Ok(vec![c.x, c.y, c.z].into_pyarray(py))
    }

    /// The world pose of `link` (a 4×4 matrix) at configuration `q`, the root at `root_pose`.
    #[pyo3(signature = (q, link, root_pose = None))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: PyArrayLike1<'py, f64, AllowTypeChange>,
        link: &str,
        root_pose: Option<PyArrayLike2<'py, f64, AllowTypeChange>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let q = self.configuration(q)?;
        let root = pose("root_pose", root_pose)?;
        let p = self.robot.link_pose(&root, &q, link).map_err(input)?;
        Ok(matrix(py, &p))
    }

    /// The angles that put the sole of leg `side` (`"left"` or `"right"`) at `sole_pose` with
    /// the root at `root_pose`: closed form for the common 6-DoF leg, damped least squares
    /// otherwise. `q` seeds the solve (the branch to stay near) and holds every other joint.
    /// The sole link is found by its usual names (`l_sole`, `left_sole_link`, …) unless
    /// `sole_link` names it. Returns `(q, report)`: the new configuration and a dict with
    /// `method`, `iterations`, `position_error` (m) and `orientation_error` (rad).
    #[pyo3(signature = (side, sole_pose, q, root_pose = None, sole_link = None))]
    fn leg_ik<'py>(
        &self,
        py: Python<'py>,
        side: &str,
        sole_pose: PyArrayLike2<'py, f64, AllowTypeChange>,
        q: PyArrayLike1<'py, f64, AllowTypeChange>,
        root_pose: Option<PyArrayLike2<'py, f64, AllowTypeChange>>,
        sole_link: Option<&str>,
    ) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyDict>)> {
        let index = match side {
            "left" => 0,
            "right" => 1,
            other => {
                return Err(invalid(format!(
                    "side: must be \"left\" or \"right\", got {other:?}"
                )));
            }
        };
        let mut q = self.configuration(q)?;
        let root = pose("root_pose", root_pose)?;
        let sole = pose("sole_pose", Some(sole_pose))?;
        let leg = match sole_link {
            Some(link) => self.robot.leg(&LegSpec::new(side, link)).map_err(input)?,
            None => {
                let [left, right] = self.robot.default_legs().map_err(input)?;
                [left, right].into_iter().nth(index).expect("two legs")
            }
        };
        let report = leg
            .solve(&self.robot, &root, &sole, &mut q)
            .map_err(input)?;
        let d = PyDict::new(py);
        d.set_item(
            "method",
            match report.method {
                IkMethod::ClosedForm => "closed_form",
                IkMethod::DampedLeastSquares => "damped_least_squares",
            },
        )?;
        d.set_item("iterations", report.iterations)?;
        d.set_item("position_error", report.position_error)?;
        d.set_item("orientation_error", report.orientation_error)?;
        Ok((q.as_slice().to_vec().into_pyarray(py), d))
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot({:?}, {} degrees of freedom, {:.2} kg)",
            self.robot.name(),
            self.robot.dof_count(),
            self.robot.total_mass()
        )
    }
}
