//! Pickling `Robot`: `__reduce__` returns `(denavit._core._robot_from_bytes, (bytes,))`, the bytes
//! being [`crate::Model::to_bytes`] (a lossless serde encoding: every number bit for bit,
//! `+-inf` limits included, gravity and end effector as set). Unpickling validates the model, so
//! corrupt or hostile bytes give `InvalidParameterError`, never a crash. `copy.copy` and
//! `copy.deepcopy` go through the same path.

use super::declare::robot_methods;
use super::errors::{guard, IntoPyResult};
use super::robot::PyRobot;
use crate::model::Model;
use pyo3::prelude::*;
use pyo3::types::PyBytes;

robot_methods! {
    section "pickle";

    /// The robot as bytes: a versioned, lossless encoding of the model (every number bit for
    /// bit, +-inf limits, gravity and end effector as set). What pickle stores.
    stub "(self) -> bytes";
    fn to_bytes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        Ok(PyBytes::new(py, &self.model().to_bytes().py()?))
    }

    /// A robot from ``to_bytes()`` output; corrupt or foreign bytes raise InvalidParameterError.
    @staticmethod stub "(data: bytes) -> Robot";
    #[staticmethod]
    fn from_bytes(data: &[u8]) -> PyResult<Self> {
        Ok(PyRobot::new(Model::from_bytes(data).py()?))
    }

    stub "(self) -> tuple[Any, tuple[bytes]]";
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let f = py.import("denavit._core")?.getattr("_robot_from_bytes")?;
        Ok((f, (PyBytes::new(py, &self.model().to_bytes().py()?),)))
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
