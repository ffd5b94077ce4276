//! Pickling `Robot`: `__reduce__` returns `(denavit._core._robot_from_bytes, (bytes,))`, the bytes
//! being [`crate::Model::to_bytes`] (a lossless serde encoding: every number bit for bit,
//! `+-inf` limits included, gravity and end effector as set). Unpickling validates the model, so
//! corrupt or hostile bytes give `InvalidParameterError`, never a crash. `copy.copy` and
//! `copy.deepcopy` go through the same path.

use super::errors::{guard, IntoPyResult};
use super::robot::PyRobot;
use crate::model::Model;
use pyo3::prelude::*;
use pyo3::types::PyBytes;

#[pymethods]
impl PyRobot {
    /// The robot as bytes (a versioned, lossless encoding of the model); `Robot.from_bytes`
    /// gives it back. This is what pickle stores.
    fn to_bytes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        guard(|| Ok(PyBytes::new(py, &self.model().to_bytes().py()?)))
    }

    /// A robot from `Robot.to_bytes()` output (checked: corrupt bytes raise
    /// `InvalidParameterError`).
    #[staticmethod]
    fn from_bytes(data: &[u8]) -> PyResult<Self> {
        guard(|| Ok(PyRobot::new(Model::from_bytes(data).py()?)))
    }

    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        guard(|| {
            let f = py.import("denavit._core")?.getattr("_robot_from_bytes")?;
            Ok((f, (PyBytes::new(py, &self.model().to_bytes().py()?),)))
        })
    }
}

/// Unpickle a `Robot` (the callable `Robot.__reduce__` names).
#[pyfunction]
fn _robot_from_bytes(data: &[u8]) -> PyResult<PyRobot> {
    guard(|| Ok(PyRobot::new(Model::from_bytes(data).py()?)))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_robot_from_bytes, m)?)?;
    Ok(())
}
