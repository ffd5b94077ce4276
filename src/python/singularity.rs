//! The singularity report's causes, generic rank and structural directions (`SingularityCause`,
//! more getters of `SingularityReport`), and `Robot.operational_space_inertia`. The report
//! class itself, `manipulability` and the search live in `jacobian.rs`.

use super::convert;
use super::declare::{getters, robot_methods};
use super::errors::{guard, IntoPyResult};
use super::jacobian::PySingularityReport;
use super::robot::PyRobot;
use crate::algorithm::singularity::{self as sing, Cause};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// One geometric cause of a singularity (see `SingularityReport.causes`).
#[pyclass(name = "SingularityCause", module = "denavit._core", frozen)]
pub struct PySingularityCause {
    cause: Cause,
    joint_names: Vec<String>,
}

getters! {
    const STUBS_SINGULARITY_CAUSE;
    class PySingularityCause as "SingularityCause";
    section "singularity:SingularityCause";

    /// "collinear", "parallel", "coplanar", "concurrent", "point_on_axis", "point_in_plane"
    /// or "dependent".
    relation: &'static str as "str" = |s| s.cause.relation.as_str();
}

#[pymethods]
impl PySingularityCause {
    /// The joints of the dependent set, 0-based, increasing.
    #[getter]
    fn joints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        guard(|| PyTuple::new(py, self.cause.joints.iter().copied()))
    }
    /// Their names.
    #[getter]
    fn joint_names(&self) -> PyResult<Vec<String>> {
        guard(|| {
            Ok(self
                .cause
                .joints
                .iter()
                .map(|&j| self.joint_names.get(j).cloned().unwrap_or_default())
                .collect())
        })
    }
    /// For point relations: the joints whose axes meet in the point (empty: the frame origin).
    #[getter]
    fn point_joints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        guard(|| PyTuple::new(py, self.cause.point_axes.iter().copied()))
    }
    /// For point relations: the axis (point_on_axis) or the two axes spanning the plane.
    #[getter]
    fn axes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        guard(|| PyTuple::new(py, self.cause.axes.iter().copied()))
    }
    /// The point of a point relation or where concurrent axes meet, (3,) world, or None.
    #[getter]
    fn point<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        guard(|| {
            self.cause
                .point
                .map(|p| convert::array(py, &[3], p.as_slice().to_vec()))
                .transpose()
        })
    }
    fn __str__(&self) -> PyResult<String> {
        guard(|| Ok(self.cause.to_string()))
    }
    fn __repr__(&self) -> PyResult<String> {
        guard(|| {
            Ok(format!(
                "SingularityCause(joints={:?}, relation='{}')",
                self.cause.joints,
                self.cause.relation.as_str()
            ))
        })
    }
}

#[pymethods]
impl PySingularityReport {
    /// Singular values of the unit-free Jacobian, descending (those the rank counts).
    #[getter]
    fn unit_free_singular_values<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let s = &self.report.unit_free_singular_values;
            convert::array(py, &[s.len()], s.clone())
        })
    }
    /// Directions these rows never produce, shape (rows, rows - generic_rank).
    #[getter]
    fn structural_directions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| convert::dmatrix(py, &self.report.structural_directions))
    }
    /// The geometric causes (empty when not singular).
    #[getter]
    fn causes(&self) -> PyResult<Vec<PySingularityCause>> {
        guard(|| {
            Ok(self
                .report
                .causes
                .iter()
                .map(|c| PySingularityCause {
                    cause: c.clone(),
                    joint_names: self.joint_names.clone(),
                })
                .collect())
        })
    }
    /// The number of independent self-motions here (dof - rank).
    #[getter]
    fn self_motion_dimension(&self) -> PyResult<usize> {
        guard(|| Ok(self.report.self_motions.ncols()))
    }
}

robot_methods! {
    section "singularity";

    /// Operational-space inertia (J M^-1 J^T)^-1, (6, 6) world axes at the frame origin, rows
    /// [linear; angular]; the pseudo-inverse (eigenvalues below 1e-10 of the largest dropped)
    /// at singularities. q of shape (N, dof) gives (N, 6, 6).
    stub "(self, q: ArrayLike, frame: Optional[str] = None) -> FloatArray";
    #[pyo3(signature = (q, frame=None))]
    fn operational_space_inertia<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        frame: Option<&str>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let f = self.model().frame_or_ee(frame).py()?;
        self.map_joint_rows(
            py,
            &[(q, "q")],
            None,
            &[6, 6],
            None,
            move |m, d, ins, out| {
                let l = sing::operational_space_inertia_unchecked(m, d, ins[0], f)?;
                convert::write_row_major(&l, out);
                Ok(())
            },
        )
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySingularityCause>()
}
